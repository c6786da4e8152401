/**
 * The bond-graph size limits (src/sim/bondgraph/limits.ts): each one refuses a graph just over it
 * with a message naming the quantity, the value and the limit, and accepts a graph at it. Graphs
 * come from the chain generator (tests/fixtures/bondgraphs/generateChain.ts), so sizes are exact.
 */
import { execFile } from 'node:child_process';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { afterAll, describe, expect, it } from 'vitest';
import { assignCausality } from '../src/sim/bondgraph/causality.ts';
import { deriveStateSpace } from '../src/sim/bondgraph/derive.ts';
import { BOND_GRAPH_LIMITS, BondGraphLimitError } from '../src/sim/bondgraph/limits.ts';
import { parseBondGraph } from '../src/sim/bondgraph/parse.ts';
import { chainGraph, type ChainDoc } from './fixtures/bondgraphs/generateChain.ts';

const L = BOND_GRAPH_LIMITS;
const n = (x: number) => x.toLocaleString('en-US');

function refusal(doc: unknown): BondGraphLimitError {
  try {
    parseBondGraph(doc, 'big.json');
  } catch (e) {
    expect(e).toBeInstanceOf(BondGraphLimitError);
    return e as BondGraphLimitError;
  }
  throw new Error('the graph was accepted');
}

const small = (): ChainDoc => chainGraph(12);

describe('bond-graph limits: each named in the refusal', () => {
  it('the generator makes graphs of exactly the asked size, valid and derivable', () => {
    for (const size of [4, 5, 12, 101, 500]) {
      const doc = chainGraph(size, { rigidEvery: 3 });
      expect(doc.elements.length).toBe(size);
      const g = parseBondGraph(doc, 'chain.json');
      const c = assignCausality(g);
      expect(c.conflicts).toEqual([]);
      expect(() => deriveStateSpace(g, c)).not.toThrow();
    }
  });

  it(`elements: ${L.elements} accepted, ${L.elements + 1} refused naming both`, () => {
    expect(parseBondGraph(chainGraph(L.elements), 'at.json').elements.length).toBe(L.elements);
    const e = refusal(chainGraph(L.elements + 1));
    expect(e.limit).toBe('elements');
    expect(e.message).toBe(`big.json: the graph has ${n(L.elements + 1)} elements; the limit is ${n(L.elements)} elements`);
    // The 3,000-element graph: refused by count, before any element is read.
    expect(refusal(chainGraph(3000)).message).toContain(`has 3,000 elements; the limit is ${n(L.elements)}`);
  });

  it(`bonds: ${L.bonds} accepted, ${L.bonds + 1} refused`, () => {
    const base = chainGraph(L.elements);
    const extra = L.bonds - base.bonds.length;
    const at = chainGraph(L.elements, { extraLinks: extra });
    expect(at.bonds.length).toBe(L.bonds);
    expect(parseBondGraph(at, 'at.json').bonds.length).toBe(L.bonds);
    const over = chainGraph(L.elements, { extraLinks: extra + 1 });
    expect(over.bonds.length).toBe(L.bonds + 1);
    const e = refusal(over);
    expect(e.limit).toBe('bonds');
    expect(e.message).toBe(`big.json: the graph has ${n(L.bonds + 1)} bonds; the limit is ${n(L.bonds)} bonds`);
  });

  it('parameters per element, parameter-name and id length', () => {
    const doc = small();
    doc.elements[2].parameters = Object.fromEntries(Array.from({ length: L.parametersPerElement }, (_, k) => [k ? `p${k}` : 'inertance', 1]));
    expect(() => parseBondGraph(doc, 'ok.json')).not.toThrow();
    doc.elements[2].parameters.one_more = 2;
    const e = refusal(doc);
    expect(e.limit).toBe('parametersPerElement');
    expect(e.message).toBe(`big.json: element ${doc.elements[2].id} has ${L.parametersPerElement + 1} parameters; the limit is ${L.parametersPerElement} parameters`);
    expect(e.subject).toBe(doc.elements[2].id);

    const named = small();
    named.elements[2].parameters['x'.repeat(L.idChars + 1)] = 1;
    expect(refusal(named).message).toContain(`the parameter name "${'x'.repeat(24)}…" has ${L.idChars + 1} characters; the limit is ${L.idChars} characters`);

    const id = small();
    const long = 'J'.repeat(5_000_000);
    id.elements[1].id = long;
    const m = refusal(id).message;
    expect(m).toContain(`the id "${'J'.repeat(24)}…" has 5,000,000 characters; the limit is ${L.idChars} characters`);
    expect(m.length).toBeLessThan(200);
    id.elements[1].id = 'J'.repeat(L.idChars);
    for (const b of id.bonds) for (const k of ['from', 'to'] as const) if (b[k] === 'J1_0') b[k] = id.elements[1].id;
    expect(() => parseBondGraph(id, 'ok.json')).not.toThrow();
  });

  it('label, name and notes lengths', () => {
    const label = small();
    label.elements[2].label = 'a'.repeat(L.labelChars);
    expect(() => parseBondGraph(label, 'ok.json')).not.toThrow();
    label.elements[2].label += 'a';
    expect(refusal(label)).toMatchObject({ limit: 'labelChars', message: `big.json: element I_0: the label has ${L.labelChars + 1} characters; the limit is ${L.labelChars} characters` });

    const name = { ...small(), name: 'n'.repeat(5_000_000) };
    expect(refusal(name)).toMatchObject({ limit: 'nameChars', message: `big.json: the graph's name has 5,000,000 characters; the limit is ${L.nameChars} characters` });
    const notes = { ...small(), notes: 'n'.repeat(L.notesChars + 1) };
    expect(refusal(notes).limit).toBe('notesChars');
    expect(() => parseBondGraph({ ...small(), notes: 'n'.repeat(L.notesChars) }, 'ok.json')).not.toThrow();
  });

  it('outputs, bond numbers and positions', () => {
    const doc = small();
    const names = doc.bonds.flatMap((b) => [`e${b.number}`, `f${b.number}`]);
    const outputs = Array.from({ length: L.outputs + 1 }, (_, k) => names[k % names.length]);
    expect(() => parseBondGraph({ ...doc, outputs: outputs.slice(0, L.outputs) }, 'ok.json')).not.toThrow();
    expect(refusal({ ...doc, outputs })).toMatchObject({ limit: 'outputs', message: `big.json: the graph lists ${L.outputs + 1} outputs; the limit is ${L.outputs} outputs` });

    const numbered = small();
    numbered.bonds[3].number = L.bondNumber;
    expect(() => parseBondGraph(numbered, 'ok.json')).not.toThrow();
    numbered.bonds[3].number = L.bondNumber + 1;
    expect(refusal(numbered)).toMatchObject({ limit: 'bondNumber', message: `big.json: bonds[3]: its number is ${n(L.bondNumber + 1)}; the limit is ${n(L.bondNumber)}` });

    const far = small();
    far.elements[4].position = { x: L.position, y: -L.position };
    expect(() => parseBondGraph(far, 'ok.json')).not.toThrow();
    far.elements[4].position = { x: 0, y: -1e9 };
    expect(refusal(far).message).toBe(`big.json: element ${far.elements[4].id}: its position is 1,000,000,000 grid units from the origin; the limit is ${n(L.position)} grid units from the origin`);
  });

  it('JSON size: the text is measured before it is parsed', () => {
    const text = JSON.stringify({ ...small(), notes: '' }) + ' '.repeat(L.jsonChars);
    expect(refusal(text)).toMatchObject({ limit: 'jsonChars', message: `big.json: the file has ${n(text.length)} characters; the limit is ${n(L.jsonChars)} characters` });
    // A graph at the element limit, pretty-printed as the editor exports it, is well inside.
    expect(JSON.stringify(chainGraph(L.elements), null, 2).length).toBeLessThan(L.jsonChars / 2);
  });

  it('elimination fill: a derivation that would hold more non-zeros than allowed is stopped, naming the limit', () => {
    const g = parseBondGraph(chainGraph(200, { rigidEvery: 2 }), 'fill.json');
    const c = assignCausality(g);
    expect(() => deriveStateSpace(g, c)).not.toThrow();
    let err: unknown;
    try {
      deriveStateSpace(g, c, { maxNonzeros: 500 });
    } catch (e) {
      err = e;
    }
    expect(err).toBeInstanceOf(BondGraphLimitError);
    expect((err as BondGraphLimitError).limit).toBe('eliminationNonzeros');
    expect((err as Error).message).toMatch(/^fill\.json: the equations couple too many bond variables: the elimination held [\d,]+ non-zeros; the limit is 500 non-zeros$/);
  });
});

describe.concurrent('the CLI at and over the limits', () => {
  const root = fileURLToPath(new URL('..', import.meta.url));
  const dir = mkdtempSync(join(tmpdir(), 'ebike-bglimits-cli-'));
  afterAll(() => rmSync(dir, { recursive: true, force: true }));
  const cli = (file: string) =>
    new Promise<{ code: number; out: string; err: string }>((resolve) => {
      execFile('npx', ['tsx', 'src/cli/bondgraph.ts', 'derive', file, '--json'], { cwd: root, encoding: 'utf8', maxBuffer: 256 << 20 }, (error, out, err) =>
        resolve({ code: error ? Number(error.code) : 0, out, err }),
      );
    });

  it('refuses the 3,000-element graph of the issue with exit code 2, naming the limit', async () => {
    const file = join(dir, 'ladder-3000.json');
    writeFileSync(file, JSON.stringify(chainGraph(3000), null, 2));
    const r = await cli(file);
    expect(r.code).toBe(2);
    expect(r.err.trim()).toBe(`${file}: the graph has 3,000 elements; the limit is ${n(L.elements)} elements`);
  });

  it('refuses a file too large to be read, before reading it', async () => {
    const file = join(dir, 'huge.json');
    writeFileSync(file, ' '.repeat(4 * L.jsonChars + 1));
    const r = await cli(file);
    expect(r.code).toBe(2);
    expect(r.err.trim()).toBe(`${file}: the file has ${n(4 * L.jsonChars + 1)} bytes; the limit is ${n(L.jsonChars)} characters`);
  });

  it(`derives a graph at the element limit: the closed-form states, every bond stroked`, async () => {
    const doc = chainGraph(L.elements, { rigidEvery: 10 });
    const file = join(dir, 'ladder-at-limit.json');
    writeFileSync(file, JSON.stringify(doc, null, 2));
    const r = await cli(file);
    expect(r.code).toBe(0);
    const j = JSON.parse(r.out) as { states: string[]; causalStrokes: unknown[]; derivativeCausality: string[]; A: number[][] };
    const dependent = doc.elements.filter((e) => e.id.startsWith('Ib_')).map((e) => e.id);
    expect(j.derivativeCausality).toEqual(dependent);
    expect(j.states.length).toBe(doc.elements.filter((e) => e.type === 'I' || e.type === 'C').length - dependent.length);
    expect(j.causalStrokes.length).toBe(doc.bonds.length);
    expect(j.A.length).toBe(j.states.length);
  });
});
