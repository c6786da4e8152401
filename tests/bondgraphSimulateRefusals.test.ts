/**
 * Bad graphs are refused by the simulator with the element named: an algebraic loop, a causal
 * conflict, a law that does not parse or reads an unknown name, a law whose causality is the other
 * way, laws that depend on each other in a cycle, a law that fails while running, a plant source
 * without a plant run, and a graph over the size limit (refused by the parser before any work).
 */
import { describe, expect, it } from 'vitest';
import { BondGraphError, BondGraphLimitError } from '../src/sim/bondgraph/index.ts';
import { parseBondGraph } from '../src/sim/bondgraph/parse.ts';
import { simulateBondGraph, SimulationError } from '../src/sim/bondgraph/simulate/index.ts';

type El = [string, string, Record<string, number>?, Record<string, unknown>?];
const doc = (elements: El[], bonds: [number, string, string][]) => ({
  format: 'ebike-bondgraph/1',
  elements: elements.map(([id, type, parameters, extra], k) => ({ id, type, parameters: parameters ?? {}, position: { x: k, y: 0 }, ...(extra ?? {}) })),
  bonds: bonds.map(([number, from, to]) => ({ number, from, to })),
});

function refusal(run: () => unknown): BondGraphError {
  try {
    run();
  } catch (e) {
    expect(e).toBeInstanceOf(BondGraphError);
    return e as BondGraphError;
  }
  throw new Error('was not refused');
}

describe('the simulator refuses bad graphs, naming the element', () => {
  it('an algebraic loop: the R whose causality was chosen arbitrarily', () => {
    const g = parseBondGraph(
      doc([['Se1', 'Se'], ['J1', '1'], ['Ra', 'R', { resistance: 2 }], ['J0', '0'], ['Rb', 'R', { resistance: 3 }], ['Rc', 'R', { resistance: 6 }]],
        [[1, 'Se1', 'J1'], [2, 'J1', 'Ra'], [3, 'J1', 'J0'], [4, 'J0', 'Rb'], [5, 'J0', 'Rc']]),
      'loop.json',
    );
    const e = refusal(() => simulateBondGraph(g, { t_end_s: 1 }));
    expect(e).toBeInstanceOf(SimulationError);
    expect(e.subject).toBe('Ra');
    expect(e.message).toMatch(/algebraic loop at Ra \(bond 2\)/);
  });

  it('a causal conflict: the over-constrained junction', () => {
    const g = parseBondGraph(doc([['SeA', 'Se'], ['SeB', 'Se'], ['J0', '0'], ['R3', 'R', { resistance: 2 }]], [[1, 'SeA', 'J0'], [2, 'SeB', 'J0'], [3, 'J0', 'R3']]), 'conflict.json');
    const e = refusal(() => simulateBondGraph(g, { t_end_s: 1 }));
    expect(e.subject).toBe('J0');
    expect(e.message).toMatch(/causal conflict at J0/);
  });

  const mass = (law: string, extra: Record<string, unknown> = {}) =>
    doc([['Se1', 'Se'], ['J', '1'], ['I2', 'I', { inertance: 1 }], ['R3', 'R', { resistance: 0, Fc: 1 }, { law, ...extra }]], [[1, 'Se1', 'J'], [2, 'J', 'I2'], [3, 'J', 'R3']]);

  it('a law that does not parse: refused by the parser with the element and column', () => {
    const e = refusal(() => parseBondGraph(mass('Fc * sign(f'), 'bad-law.json'));
    expect(e.subject).toBe('R3');
    expect(e.message).toMatch(/element R3: its law "Fc \* sign\(f" does not parse/);
    expect(e.message).toMatch(/column \d+/);
  });

  it('a law naming something that is not a variable, or reaching for the host', () => {
    expect(refusal(() => parseBondGraph(mass('Fc * sign(f) * mu'), 'x.json')).message).toMatch(/R3.*unknown variable 'mu'/);
    expect(refusal(() => parseBondGraph(mass('constructor(f)'), 'x.json')).subject).toBe('R3');
    expect(refusal(() => parseBondGraph(mass('f'.repeat(401)), 'x.json')).message).toMatch(/R3: the law has 401 characters; the limit is 400/);
  });

  it('a law written for the other causality', () => {
    const g = parseBondGraph(mass('sign(e)', { lawOf: 'e' }), 'other-way.json');
    const e = refusal(() => simulateBondGraph(g, { t_end_s: 1 }));
    expect(e.subject).toBe('R3');
    expect(e.message).toMatch(/R3's law gives its flow from its effort, but causality makes R3 receive flow/);
  });

  it('laws that depend on each other in a cycle (a nonlinear algebraic loop)', () => {
    // two nonlinear resistors on one 1-junction, each reading the other's effort: e3 depends on e4 and e4 on e3
    const g = parseBondGraph(
      doc([['Se1', 'Se'], ['J', '1'], ['I2', 'I', { inertance: 1 }], ['R3', 'R', { resistance: 1 }, { law: 'f + 0.1 * e4' }], ['R4', 'R', { resistance: 1 }, { law: 'f + 0.1 * e3' }]],
        [[1, 'Se1', 'J'], [2, 'J', 'I2'], [3, 'J', 'R3'], [4, 'J', 'R4']]),
      'cycle.json',
    );
    const e = refusal(() => simulateBondGraph(g, { t_end_s: 1 }));
    expect(e.message).toMatch(/the law of R[34] depends on itself through R[34]/);
    expect(['R3', 'R4']).toContain(e.subject);
  });

  it('a law that fails while running names the element and the time', () => {
    const g = parseBondGraph(mass('sqrt(f) * Fc'), 'sqrt.json');
    const e = refusal(() => simulateBondGraph(g, { t_end_s: 2, sources: { Se1: { kind: 'constant', value: -1 } }, initial: { p2: 0.5 } }));
    expect(e.subject).toBe('R3');
    expect(e.message).toMatch(/R3's law "sqrt\(f\) \* Fc" failed at t = .* s: sqrt of a negative number/);
  });

  it('a plant source without a plant run', () => {
    const g = parseBondGraph(doc([['Se1', 'Se', {}, { source: { kind: 'plant', output: 'e4' } }], ['J', '1'], ['I2', 'I', { inertance: 1 }]], [[1, 'Se1', 'J'], [2, 'J', 'I2']]), 'p.json');
    const e = refusal(() => simulateBondGraph(g, { t_end_s: 1 }));
    expect(e.subject).toBe('Se1');
    expect(e.message).toMatch(/source Se1 needs the plant output "e4"/);
  });

  it('bad source fields and initial states', () => {
    expect(refusal(() => parseBondGraph(doc([['Se1', 'Se', {}, { source: { kind: 'table', t_s: [0, 0], values: [1, 2] } }], ['J', '1'], ['I2', 'I', { inertance: 1 }]], [[1, 'Se1', 'J'], [2, 'J', 'I2']]), 't.json')).message).toMatch(/Se1: table times must increase/);
    expect(refusal(() => parseBondGraph(doc([['R1', 'R', { resistance: 1 }, { source: { kind: 'constant', value: 1 } }], ['J', '1'], ['I2', 'I', { inertance: 1 }]], [[1, 'R1', 'J'], [2, 'J', 'I2']]), 't.json')).subject).toBe('R1');
    const g = parseBondGraph(mass('Fc * sign(f)'), 'm.json');
    expect(refusal(() => simulateBondGraph(g, { t_end_s: 1, initial: { q9: 1 } })).message).toMatch(/q9, which is not a state \(states: p2\)/);
  });

  it('a graph over the size limit is refused before it is read element by element', () => {
    const elements: El[] = Array.from({ length: 501 }, (_, k) => [`J${k}`, '1']);
    const e = refusal(() => parseBondGraph(doc(elements, []), 'huge.json'));
    expect(e).toBeInstanceOf(BondGraphLimitError);
    expect(e.message).toMatch(/the graph has 501 elements; the limit is 500 elements/);
  });
});
