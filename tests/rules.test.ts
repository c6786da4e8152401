/**
 * The rule language (src/sim/rules): the corpus in tests/fixtures/rules (refused sources with
 * their line and column, accepted sources with inputs and expected actions, evaluation errors),
 * units against their definitions, the built-in strategies, and the expression core for
 * bond-graph laws.
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import {
  builtinStrategy,
  BUILTIN_STRATEGIES,
  BUILTIN_STRATEGY_IDS,
  evaluateCondition,
  evaluateExpression,
  evaluateRule,
  parseExpression,
  parseRule,
  RuleError,
  ruleInputNames,
  ruleThresholds,
  StrategyParamError,
} from '../src/sim/rules/index.ts';

const fixture = (name: string) => JSON.parse(readFileSync(new URL(`./fixtures/rules/${name}`, import.meta.url), 'utf8'));

interface Refused {
  group: string;
  source: string;
  kind: string;
  line: number;
  column: number;
  message: string;
}
interface Accepted {
  source: string;
  inputs: Record<string, number>;
  action: { regen: boolean; regen_current_a?: number; line: number } | null;
  thresholds: { input: string; value: number }[] | null;
}
interface Runtime {
  source: string;
  inputs: Record<string, unknown>;
  kind: string;
  message: string;
  line: number | null;
  column: number | null;
}

/** The error a call throws (the test fails if it throws none). */
function thrown(f: () => unknown): unknown {
  try {
    f();
  } catch (e) {
    return e;
  }
  throw new Error('expected an error, none was thrown');
}

const revive = (v: unknown): unknown => (v !== null && typeof v === 'object' && '$number' in v ? Number((v as { $number: string }).$number) : v);

describe('refused sources name the problem, its line and its column', () => {
  const cases: Refused[] = fixture('refused.json');
  it('the corpus covers every group', () => {
    const groups = new Set(cases.map((c) => c.group));
    expect([...groups].sort()).toEqual(['reach', 'syntax', 'units']);
    expect(cases.length).toBeGreaterThanOrEqual(80);
  });
  for (const c of cases) {
    it(`${c.group}: ${JSON.stringify(c.source)}`, () => {
      const e = thrown(() => parseRule(c.source));
      expect(e).toBeInstanceOf(RuleError);
      const r = e as RuleError;
      expect({ kind: r.kind, line: r.line, column: r.column }).toEqual({ kind: c.kind, line: c.line, column: c.column });
      expect(r.message).toContain(c.message);
      expect(r.message.endsWith(` at ${c.line}:${c.column}`)).toBe(true);
    });
  }
});

describe('accepted sources decide as written', () => {
  const cases: Accepted[] = fixture('accepted.json');
  for (const c of cases) {
    it(`${JSON.stringify(c.source)} with ${JSON.stringify(c.inputs)}`, () => {
      const program = parseRule(c.source);
      const action = evaluateRule(program, c.inputs);
      if (c.action === null) {
        expect(action).toBeNull();
      } else {
        expect(action).not.toBeNull();
        expect(action!.regen).toBe(c.action.regen);
        expect(action!.line).toBe(c.action.line);
        if (c.action.regen_current_a === undefined) expect(action!.regen_current_a).toBeUndefined();
        else expect(action!.regen_current_a).toBeCloseTo(c.action.regen_current_a, 12);
      }
      if (c.thresholds) {
        const got = ruleThresholds(program);
        expect(got.map((t) => t.input)).toEqual(c.thresholds.map((t) => t.input));
        got.forEach((t, k) => expect(t.value).toBeCloseTo(c.thresholds![k].value, 12));
      }
      // Only the inputs the program reads are asked for.
      for (const name of program.inputs) expect(Object.keys(c.inputs)).toContain(name);
    });
  }
});

describe('evaluation errors are RuleErrors with the place', () => {
  const cases: Runtime[] = fixture('runtime.json');
  for (const c of cases) {
    it(`${JSON.stringify(c.source)} with ${JSON.stringify(c.inputs)}`, () => {
      const program = parseRule(c.source);
      const inputs = Object.fromEntries(Object.entries(c.inputs).map(([k, v]) => [k, revive(v)]));
      const e = thrown(() => evaluateRule(program, inputs as Record<string, number>));
      expect(e).toBeInstanceOf(RuleError);
      const r = e as RuleError;
      expect(r.kind).toBe(c.kind);
      expect(r.message).toContain(c.message);
      if (c.line !== null) expect([r.line, r.column]).toEqual([c.line, c.column]);
    });
  }
});

describe('units convert to SI by their definitions', () => {
  // Exact definitions: 1 mi = 1609.344 m, 1 mph = 0.44704 m/s, 1 ft = 0.3048 m (international yard, 1959).
  const table: [string, string, number][] = [
    ['12 mph', 'speed', 12 * 0.44704],
    ['36 km/h', 'speed', 10],
    ['36 kph', 'speed', 10],
    ['7 m/s', 'speed', 7],
    ['-1.5%', 'grade', -0.015],
    ['80 %', 'soc', 0.8],
    ['3 mi', 'distance', 3 * 1609.344],
    ['2.5 km', 'distance', 2500],
    ['100 ft', 'distance', 30.48],
    ['40 m', 'distance', 40],
    ['90 s', 'time', 90],
    ['2 min', 'time', 120],
    ['1.5 h', 'time', 5400],
    ['48 V', 'voltage', 48],
    ['8 A', 'current', 8],
    ['250 W', 'power', 250],
    ['0.75 kW', 'power', 750],
    ['1e3 m', 'distance', 1000],
    ['.5 km', 'distance', 500],
  ];
  for (const [text, input, si] of table) {
    it(`${text} is ${si} in SI`, () => {
      const [t] = ruleThresholds(parseRule(`${input} > ${text} -> regen`));
      expect(t.input).toBe(input);
      expect(t.value).toBeCloseTo(si, 12);
    });
  }
  it('a ratio compared with a bare number beyond ±1 is warned about, where it stands', () => {
    expect(parseRule('grade < -1.5 -> regen').warnings).toEqual([
      { line: 1, column: 9, message: 'grade is a ratio: -1.5 means -150 %; write -1.5% for -1.5 %' },
    ]);
    expect(parseRule('speed > 0 -> regen\n80 < soc -> no regen').warnings.map((w) => [w.line, w.column])).toEqual([[2, 1]]);
    expect(parseRule('grade < -1.5% and soc < 0.9 and speed > 12 -> regen').warnings).toEqual([]);
  });
  it('rules after one that always holds are warned about', () => {
    expect(parseRule('speed > 1 -> regen\nelse -> off\ngrade < 0 -> regen').warnings).toEqual([
      { line: 3, column: 1, message: 'this rule is never reached: the rule on line 2 always holds' },
    ]);
    expect(parseRule('speed > 1 -> regen\nelse -> off').warnings).toEqual([]);
  });
  it('a unit in the wrong case is named with its spelling', () => {
    expect(() => parseRule('speed > 12 Mph -> regen')).toThrow("unknown unit 'Mph': write 'mph' at 1:12");
  });
  it('the input list is documented and SI', () => {
    expect(ruleInputNames).toEqual(expect.arrayContaining(['speed', 'grade', 'soc', 'voltage', 'distance', 'time', 'current', 'braking', 'stopping']));
  });
});

describe('built-in strategies', () => {
  it('every built-in parses and lists its parameters', () => {
    expect(BUILTIN_STRATEGIES.map((s) => s.id)).toEqual([...BUILTIN_STRATEGY_IDS]);
    for (const id of BUILTIN_STRATEGY_IDS) expect(builtinStrategy(id).program.rules.length).toBeGreaterThan(0);
  });
  const at = (id: Parameters<typeof builtinStrategy>[0], params: Parameters<typeof builtinStrategy>[1], inputs: Record<string, number>) =>
    evaluateRule(builtinStrategy(id, params).program, inputs)?.regen ?? false;
  const ride = { speed: 5, grade: 0, distance: 0, braking: 0, stopping: 0 };

  it('off never, always always', () => {
    expect(at('off', {}, ride)).toBe(false);
    expect(at('always', {}, ride)).toBe(true);
  });
  it('keypad: the mode toggles at each distance, starting in battery mode', () => {
    const switches = [1000, 2000, 3000];
    const expected: [number, boolean][] = [
      [0, false], [999.999, false], [1000, true], [1999.999, true], [2000, false], [2999, false], [3000, true], [1e6, true],
    ];
    for (const [d, on] of expected) expect([d, at('keypad', { switch_at_m: switches }, { ...ride, distance: d })]).toEqual([d, on]);
    const t = ruleThresholds(builtinStrategy('keypad', { switch_at_m: switches }).program);
    expect(t).toEqual(switches.map((value) => ({ input: 'distance', value })));
  });
  it('above a speed, on descents, at stops, holding a limit', () => {
    expect(at('above-speed', { speed_mps: 4 }, { ...ride, speed: 4.01 })).toBe(true);
    expect(at('above-speed', { speed_mps: 4 }, { ...ride, speed: 4 })).toBe(false);
    expect(at('descent', { grade: 0.02 }, { ...ride, grade: -0.021 })).toBe(true);
    expect(at('descent', { grade: 0.02 }, { ...ride, grade: -0.019 })).toBe(false);
    expect(at('stops', {}, { ...ride, stopping: 1 })).toBe(true);
    expect(at('stops', {}, { ...ride, braking: 1 })).toBe(false);
    const lim = builtinStrategy('speed-limit', { limit_mps: 8, margin_mps: 0.5 });
    expect(lim.settings).toEqual({ rider_speed_limit_mps: 8 });
    expect(evaluateRule(lim.program, { grade: -0.03, speed: 7.6 })!.regen).toBe(true);
    expect(evaluateRule(lim.program, { grade: -0.03, speed: 7.4 })!.regen).toBe(false);
    expect(evaluateRule(lim.program, { grade: 0.01, speed: 9 })!.regen).toBe(false);
  });
  it('defaults are the thesis numbers: 6 mph, 1.5 %', () => {
    expect(builtinStrategy('above-speed').params.speed_mps).toBeCloseTo(6 * 0.44704, 12);
    expect(builtinStrategy('descent').params.grade).toBe(0.015);
  });
  it('bad parameters are refused by name', () => {
    expect(() => builtinStrategy('descent', { grade: -1 })).toThrow(StrategyParamError);
    expect(() => builtinStrategy('descent', { grade: Number.NaN })).toThrow(/grade/);
    expect(() => builtinStrategy('keypad', { switch_at_m: [10, 5] })).toThrow(/switch_at_m\[1\]/);
    expect(() => builtinStrategy('always', { speed_mps: 3 })).toThrow(/has no parameter "speed_mps"/);
    expect(() => builtinStrategy('nope' as never)).toThrow(/unknown strategy/);
  });
});

describe('the expression core for bond-graph laws (issue 13)', () => {
  it('Coulomb friction, a saturating resistor, a modulated transformer', () => {
    const coulomb = parseExpression('mu * N * sign(f)', ['mu', 'N', 'f']);
    expect(evaluateExpression(coulomb, { mu: 0.3, N: 10, f: -2 })).toBe(-3);
    expect(evaluateExpression(coulomb, new Map([['mu', 0.3], ['N', 10], ['f', 0]]))).toBe(0);
    const satR = parseExpression('sat(R * f, e_max)', ['R', 'f', 'e_max']);
    expect(evaluateExpression(satR, { R: 2, f: 10, e_max: 5 })).toBe(5);
    expect(evaluateExpression(satR, { R: 2, f: -1, e_max: 5 })).toBe(-2);
    const mtf = parseExpression('if(x > 0, tanh(x) * e, 0)', ['x', 'e']);
    expect(evaluateExpression(mtf, { x: 1, e: 2 })).toBeCloseTo(Math.tanh(1) * 2, 15);
    expect(evaluateExpression(mtf, { x: -1, e: 2 })).toBe(0);
    expect(parseExpression('clamp(q / C, -V, V)', ['q', 'C', 'V']).names).toEqual(['q', 'C', 'V']);
  });
  it('conditions, line breaks as whitespace, names checked', () => {
    expect(evaluateCondition(parseExpression('a > 1 and\n b < 2', ['a', 'b'], { type: 'boolean' }), { a: 2, b: 1 })).toBe(true);
    expect(() => parseExpression('a + z', ['a'])).toThrow("unknown variable 'z'");
    expect(() => parseExpression('a > 1', ['a'])).toThrow('must be a number');
    expect(() => parseExpression('', ['a'])).toThrow('empty');
    expect(() => parseExpression('a b', ['a', 'b'])).toThrow("unexpected 'b' after the expression at 1:3");
    for (const bad of ['__proto__', 'constructor', 'prototype', 'and', 'min', '1a', 'a.b', '']) {
      expect(() => parseExpression('1', [bad])).toThrow(RuleError);
    }
  });
  it('dimensions given with the names are checked', () => {
    expect(() => parseExpression('e + f', [{ name: 'e', dim: 'voltage' }, { name: 'f', dim: 'current' }])).toThrow('cannot add a voltage and a current');
    expect(evaluateExpression(parseExpression('e * f', [{ name: 'e', dim: 'voltage' }, { name: 'f', dim: 'current' }]), { e: 2, f: 3 })).toBe(6);
  });
});
