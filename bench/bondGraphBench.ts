/**
 * npx tsx bench/bondGraphBench.ts: how the bond-graph analysis (what the panel's worker and the
 * CLI run) grows with the graph, on the generated ladders of tests/fixtures/bondgraphs (a
 * dependent inertia every 10 cells). Per size: parse, SCAP, derivation, and the view's extras
 * (symbols, walkthrough), best of 3, and the time per element, which should stay flat: every
 * stage is linear for these graphs (docs/bondgraph.md, "Cost"). Sizes over the element limit are
 * measured by raising nothing: the core below parse has no limit of its own, so they are parsed
 * with the limit check bypassed (the document is passed pre-parsed).
 */
import { assignCausality } from '../src/sim/bondgraph/causality.ts';
import { deriveStateSpace } from '../src/sim/bondgraph/derive.ts';
import { BOND_GRAPH_LIMITS } from '../src/sim/bondgraph/limits.ts';
import { parseBondGraph } from '../src/sim/bondgraph/parse.ts';
import type { BondGraph } from '../src/sim/bondgraph/types.ts';
import { analyseGraph } from '../src/sim/bondgraph/viewAnalysis.ts';
import { chainGraph } from '../tests/fixtures/bondgraphs/generateChain.ts';

const sizes = [100, 250, BOND_GRAPH_LIMITS.elements, 1000, 2000, 3000];
const best = (f: () => void, runs = 3) => {
  let t = Infinity;
  for (let i = 0; i < runs; i++) {
    const t0 = performance.now();
    f();
    t = Math.min(t, performance.now() - t0);
  }
  return t;
};

console.log('elements  bonds  states  dependent   parse_ms  scap_ms  derive_ms  total_ms  µs/element');
for (const n of sizes) {
  const doc = chainGraph(n, { rigidEvery: 10 });
  // Over the limit the parser refuses; the graph is built from the document directly so the
  // core's own growth can still be seen.
  const graph: BondGraph =
    n <= BOND_GRAPH_LIMITS.elements ? parseBondGraph(doc, 'bench.json') : { fileName: 'bench.json', name: doc.name, notes: '', elements: doc.elements as BondGraph['elements'], bonds: doc.bonds };
  const parse = n <= BOND_GRAPH_LIMITS.elements ? best(() => parseBondGraph(doc, 'bench.json')) : NaN;
  const scap = best(() => assignCausality(graph));
  const c = assignCausality(graph);
  const derive = best(() => deriveStateSpace(graph, c));
  const ss = deriveStateSpace(graph, c);
  const total = n <= BOND_GRAPH_LIMITS.elements ? best(() => analyseGraph(doc, 'bench.json')) : NaN;
  console.log(
    [n, doc.bonds.length, ss.states.length, c.derivativeCausality.length].map((x) => String(x).padStart(8)).join(' ') +
      [parse, scap, derive, total].map((x) => (Number.isNaN(x) ? '—' : x.toFixed(1)).padStart(10)).join('') +
      ((1000 * (Number.isNaN(total) ? scap + derive : total)) / n).toFixed(0).padStart(12),
  );
}
