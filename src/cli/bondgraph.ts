/**
 * npm run bondgraph -- derive FILE [--json]: causality (SCAP, §3.4) and state equations of a bond
 * graph file. --json prints one object (states, derivativeCausality, algebraicLoops, conflicts, log,
 * A, B, C, D, inputs, outputs, …) for scripts; without it a readable report. Exit codes: 0 derived,
 * 1 the graph is well formed but has causal conflicts (no equations exist), 2 a bad file or usage,
 * including a graph over a size limit (src/sim/bondgraph/limits.ts), refused before it is derived.
 */
import { readFileSync, statSync } from 'node:fs';
import { analyseBondGraph, BondGraphError } from '../sim/bondgraph/index.ts';
import { BOND_GRAPH_LIMITS } from '../sim/bondgraph/limits.ts';
import { runBondGraphCommand } from './bondgraphRun.ts';

const USAGE = `usage: npm run --silent bondgraph -- derive FILE [--json]      (derive --help)
       npm run --silent bondgraph -- simulate FILE [--t-end S] [--json]   (simulate --help)
       npm run --silent bondgraph -- export FILE --format python|octave   (export --help)

FILE is a bond graph (JSON, as public/bondgraphs/*.json or the panel's export). derive assigns
causality and derives the state equations; simulate runs them; export writes them as a script.`;

const DERIVE_USAGE = `usage: npm run --silent bondgraph -- derive FILE [--json]

Assigns causality (SCAP, thesis §3.4) to the bond graph in FILE (JSON, as public/bondgraphs/*.json or
the panel's export) and derives its state equations.
  --json     one JSON object (states, causality log, A, B, C, D, inputs, outputs, equations)
  --help     this text
Exit codes: 0 derived, 1 causal conflicts (no equations exist), 2 a bad file or usage.`;

function fail(message: string): never {
  process.stderr.write(`${message}\n`);
  process.exit(2);
}

const args = process.argv.slice(2);
if (args[0] === 'simulate' || args[0] === 'export') {
  process.exitCode = runBondGraphCommand(args[0], args.slice(1), (file) => readGraphFile(file));
} else {
  derive();
}

/** The file's text, refused unread if it cannot be within the size limit. */
function readGraphFile(file: string): string {
  try {
    // A file too large to be within the character limit even at one byte per character is refused
    // before it is read, so a huge file costs neither the time nor the memory of reading it.
    const bytes = statSync(file).size;
    const most = 4 * BOND_GRAPH_LIMITS.jsonChars;
    if (bytes > most) fail(`${file}: the file has ${bytes.toLocaleString('en-US')} bytes; the limit is ${BOND_GRAPH_LIMITS.jsonChars.toLocaleString('en-US')} characters`);
    return readFileSync(file, 'utf8');
  } catch (e) {
    fail(`${file}: cannot read (${(e as NodeJS.ErrnoException).code ?? (e as Error).message})`);
  }
}

function derive(): void {
  if (args.includes('--help') || args.includes('-h')) {
    process.stdout.write(`${args[0] === 'derive' ? DERIVE_USAGE : USAGE}\n`);
    process.exit(0);
  }
  const json = args.includes('--json');
  const positional = args.filter((a) => a !== '--json');
  const unknown = positional.find((a) => a.startsWith('--'));
  if (unknown) fail(`unknown option ${unknown}\n${positional[0] === 'derive' ? DERIVE_USAGE : USAGE}`);
  if (positional[0] !== 'derive' || positional.length !== 2) fail(positional[0] === 'derive' ? DERIVE_USAGE : USAGE);
  const file = positional[1];

  const text = readGraphFile(file);

  try {
    const { graph, causality, stateSpace } = analyseBondGraph(text, file);
    const out = {
      file,
      name: graph.name,
      states: stateSpace?.states ?? [],
      stateElements: stateSpace?.stateElements ?? [],
      derivativeCausality: causality.derivativeCausality,
      algebraicLoops: causality.algebraicLoops,
      conflicts: causality.conflicts,
      log: causality.log,
      causalStrokes: causality.bonds.map((b) => ({ bond: b.number, strokeAt: b.strokeAt })),
      inputs: stateSpace?.inputs ?? [],
      inputElements: stateSpace?.inputElements ?? [],
      outputs: stateSpace?.outputs ?? [],
      A: stateSpace?.A ?? null,
      B: stateSpace?.B ?? null,
      C: stateSpace?.C ?? null,
      D: stateSpace?.D ?? null,
      effectiveInertia: stateSpace?.effectiveInertia ?? null,
      stateEquations: stateSpace?.stateEquations ?? [],
      equations: stateSpace?.equations ?? [],
    };
    if (json) {
      process.stdout.write(`${JSON.stringify(out, null, 2)}\n`);
    } else {
      const lines = [`${graph.name} (${file})`, '', 'Causality (SCAP, thesis §3.4):'];
      for (const s of causality.log) lines.push(`  [${s.step}] bond ${s.bond}, ${s.element}: ${s.explanation}`);
      lines.push('', `States: ${out.states.join(', ') || 'none'}`);
      lines.push(`Derivative causality: ${out.derivativeCausality.join(', ') || 'none'}`);
      lines.push(`Algebraic loops: ${out.algebraicLoops.map((l) => l.element).join(', ') || 'none'}`);
      for (const c of out.conflicts) lines.push(`Conflict at ${c.element}: ${c.explanation}`);
      if (stateSpace) {
        lines.push(`Inputs: ${out.inputs.join(', ')}   Outputs: ${out.outputs.join(', ')}`, '', ...stateSpace.stateEquations);
        lines.push('', 'Equations used:', ...stateSpace.equations.map((e) => `  ${e}`));
      }
      process.stdout.write(`${lines.join('\n')}\n`);
    }
    // exitCode, not exit(): exit() can cut a large report short while a pipe is still draining it.
    process.exitCode = causality.conflicts.length > 0 ? 1 : 0;
  } catch (e) {
    if (e instanceof BondGraphError) fail(e.message);
    throw e;
  }
}
