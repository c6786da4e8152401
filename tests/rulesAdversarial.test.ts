/**
 * The rule language under attack: size, depth and step limits (each named, each at its edge),
 * inputs that try to smuggle code in (getters, prototypes, proxies), the source itself free of
 * eval and Function, and seeded fuzzing: random token soup and random characters never throw
 * anything but RuleError, never return NaN, and never hang (each case is bounded by the limits,
 * and the whole run finishes).
 */
import { readdirSync, readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import {
  DEFAULT_STEP_BUDGET,
  evaluateExpression,
  evaluateRule,
  MAX_CALL_ARGS,
  MAX_NESTING_DEPTH,
  MAX_RULES,
  MAX_SOURCE_CHARS,
  MAX_TOKENS,
  parseExpression,
  parseRule,
  RuleError,
  ruleInputNames,
  ruleThresholds,
  type RuleErrorKind,
} from '../src/sim/rules/index.ts';
import { seeded } from './seeded.ts';

function errorOf(f: () => unknown): RuleError {
  try {
    f();
  } catch (e) {
    if (e instanceof RuleError) return e;
    throw e;
  }
  throw new Error('expected a RuleError, none was thrown');
}
const kindOf = (f: () => unknown): RuleErrorKind => errorOf(f).kind;

describe('limits, each at its edge', () => {
  it(`source size: ${MAX_SOURCE_CHARS} characters pass, one more is refused`, () => {
    const pad = (n: number) => `regen # ${'x'.repeat(n - 8)}`;
    expect(pad(MAX_SOURCE_CHARS)).toHaveLength(MAX_SOURCE_CHARS);
    expect(() => parseRule(pad(MAX_SOURCE_CHARS))).not.toThrow();
    const e = errorOf(() => parseRule(pad(MAX_SOURCE_CHARS + 1)));
    expect(e.kind).toBe('limit');
    expect(e.message).toContain(`over the limit of ${MAX_SOURCE_CHARS}`);
  });
  it(`tokens: more than ${MAX_TOKENS} are refused with the place`, () => {
    const sum = (terms: number) => `${Array(terms).fill('1').join('+')} > 0 -> regen`;
    // n terms are 2n − 1 tokens, then '>', '0', '->', 'regen' and the end: 2n + 4.
    const most = (MAX_TOKENS - 4) / 2;
    expect(() => parseRule(sum(most))).not.toThrow();
    const e = errorOf(() => parseRule(sum(most + 1)));
    expect(e.kind).toBe('limit');
    expect(e.message).toMatch(new RegExp(`more than ${MAX_TOKENS} tokens at 1:\\d+`));
  });
  it(`rules: ${MAX_RULES} pass, one more is refused on its line`, () => {
    const rules = (n: number) => Array.from({ length: n }, (_, k) => `speed > ${k} -> regen`).join('\n');
    expect(parseRule(rules(MAX_RULES)).rules).toHaveLength(MAX_RULES);
    const e = errorOf(() => parseRule(rules(MAX_RULES + 1)));
    expect([e.kind, e.line, e.column]).toEqual(['limit', MAX_RULES + 1, 1]);
  });
  it(`nesting: ${MAX_NESTING_DEPTH} parentheses pass, one more is refused where it opens`, () => {
    const nest = (d: number) => `${'('.repeat(d)}speed${')'.repeat(d)} > 1 -> regen`;
    expect(() => parseRule(nest(MAX_NESTING_DEPTH))).not.toThrow();
    const e = errorOf(() => parseRule(nest(MAX_NESTING_DEPTH + 1)));
    expect([e.kind, e.line, e.column]).toEqual(['limit', 1, MAX_NESTING_DEPTH + 1]);
    expect(e.message).toContain(`nested deeper than ${MAX_NESTING_DEPTH} levels`);
  });
  it('nesting counts not, signs, powers and calls too', () => {
    const deep = MAX_NESTING_DEPTH + 1;
    expect(kindOf(() => parseRule(`${'not '.repeat(deep)}braking -> regen`))).toBe('limit');
    expect(kindOf(() => parseRule(`${'- '.repeat(deep)}speed > 1 -> regen`))).toBe('limit');
    expect(kindOf(() => parseRule(`2${' ^ 2'.repeat(deep)} > speed -> regen`))).toBe('limit');
    expect(kindOf(() => parseRule(`${'abs('.repeat(deep)}speed${')'.repeat(deep)} > 1 -> regen`))).toBe('limit');
    expect(() => parseRule(`${'not '.repeat(MAX_NESTING_DEPTH)}braking -> regen`)).not.toThrow();
  });
  it(`calls: ${MAX_CALL_ARGS} arguments pass, more are refused`, () => {
    const call = (n: number) => `max(${Array(n).fill('speed').join(', ')}) > 1 -> regen`;
    expect(() => parseRule(call(MAX_CALL_ARGS))).not.toThrow();
    expect(errorOf(() => parseRule(call(MAX_CALL_ARGS + 1))).message).toContain(`more than ${MAX_CALL_ARGS} arguments`);
  });
  it('a 1000-token chain parses and evaluates without deep recursion', () => {
    const long = `${Array(500).fill('speed').join(' + ')} > 1 -> regen`;
    expect(evaluateRule(parseRule(long), { speed: 1 })!.regen).toBe(true);
  });
});

describe('the step budget', () => {
  const big = parseRule(`${Array(400).fill('speed').join(' + ')} > 1e9 -> regen\nelse -> off`);
  it('a program within the limits fits the default budget', () => {
    expect(evaluateRule(big, { speed: 1 })).toMatchObject({ regen: false, line: 2 });
  });
  it('evaluation stops at the budget with a RuleError naming it', () => {
    const e = errorOf(() => evaluateRule(big, { speed: 1 }, { stepBudget: 100 }));
    expect(e.kind).toBe('budget');
    expect(e.message).toMatch(/ran past its step budget of 100 steps at 1:\d+/);
  });
  it('the budget counts nodes: exactly enough passes, one fewer fails', () => {
    const p = parseRule('speed > 1 -> regen'); // cmp, var, num: 3 steps
    expect(evaluateRule(p, { speed: 2 }, { stepBudget: 3 })!.regen).toBe(true);
    expect(kindOf(() => evaluateRule(p, { speed: 2 }, { stepBudget: 2 }))).toBe('budget');
    expect(kindOf(() => evaluateRule(p, { speed: 2 }, { stepBudget: 0 }))).toBe('budget');
    expect(kindOf(() => evaluateRule(p, { speed: 2 }, { stepBudget: Number.NaN }))).toBe('budget');
    expect(kindOf(() => evaluateRule(p, { speed: 2 }, { stepBudget: Number.POSITIVE_INFINITY }))).toBe('budget');
  });
  it('the worst program the limits allow stays far inside the default budget', () => {
    // Every token a node at most, each node visited at most once: MAX_TOKENS < DEFAULT_STEP_BUDGET.
    expect(MAX_TOKENS).toBeLessThan(DEFAULT_STEP_BUDGET);
    const worst = parseRule(`${Array(990).fill('speed').join('+')} > 1e9 -> regen`);
    expect(evaluateRule(worst, { speed: 1 }, { stepBudget: MAX_TOKENS })).toBeNull();
  });
  it('expressions share it', () => {
    const e = parseExpression(Array(50).fill('x').join(' * '), ['x']);
    expect(evaluateExpression(e, { x: 1 })).toBe(1);
    expect(kindOf(() => evaluateExpression(e, { x: 1 }, 10))).toBe('budget');
  });
});

describe('inputs cannot carry code in', () => {
  const p = parseRule('speed > 5 -> regen');
  it('a getter is refused without being called', () => {
    let called = false;
    const inputs = Object.defineProperty({}, 'speed', {
      get() {
        called = true;
        return 10;
      },
      enumerable: true,
    });
    expect(errorOf(() => evaluateRule(p, inputs)).message).toContain("input 'speed' is an accessor, not a value");
    expect(called).toBe(false);
  });
  it('the prototype chain is not read', () => {
    const inherited = Object.create({ speed: 10 }) as Record<string, number>;
    expect(errorOf(() => evaluateRule(p, inherited)).message).toContain("input 'speed' was not given");
    const polluted = JSON.parse('{"__proto__": {"speed": 10}}') as Record<string, number>;
    expect(kindOf(() => evaluateRule(p, polluted))).toBe('value');
  });
  it('a throwing Proxy becomes a RuleError', () => {
    const trap = new Proxy({}, { getOwnPropertyDescriptor: () => { throw new TypeError('gotcha'); } });
    expect(errorOf(() => evaluateRule(p, trap as Record<string, number>)).message).toContain("input 'speed' could not be read");
  });
  it('objects and strings that coerce to numbers are refused', () => {
    for (const v of [{ valueOf: () => 10 }, '10', 10n, [10], true]) {
      expect(kindOf(() => evaluateRule(p, { speed: v as unknown as number }))).toBe('value');
    }
  });
  it('a Map works; null and primitives are refused', () => {
    expect(evaluateRule(p, new Map([['speed', 6]]))!.regen).toBe(true);
    expect(kindOf(() => evaluateRule(p, null as never))).toBe('value');
    expect(kindOf(() => evaluateRule(p, 5 as never))).toBe('value');
  });
  it('evaluation leaves the inputs and the global object alone', () => {
    const inputs = Object.freeze({ speed: 6 });
    const before = Object.getOwnPropertyNames(globalThis).length;
    evaluateRule(parseRule('speed > 5 -> regen'), inputs);
    expect(Object.getOwnPropertyNames(globalThis).length).toBe(before);
  });
});

describe('the implementation itself', () => {
  it('has no eval, no Function constructor, no dynamic import', () => {
    const dir = new URL('../src/sim/rules/', import.meta.url);
    const files = readdirSync(dir).filter((f) => f.endsWith('.ts'));
    expect(files.length).toBeGreaterThanOrEqual(8);
    for (const f of files) {
      const code = readFileSync(new URL(f, dir), 'utf8').replace(/\/\*[\s\S]*?\*\/|\/\/.*$/gm, '');
      expect([f, /\beval\s*\(|\bnew\s+Function\b|\bFunction\s*\(|\bimport\s*\(|\bwith\s*\(/.test(code)]).toEqual([f, false]);
    }
  });
});

// ---- fuzzing ------------------------------------------------------------------------------------

const VOCAB = [
  ...ruleInputNames, 'and', 'or', 'not', 'regen', 'no', 'off', 'else', 'true', 'false', '->', '<', '<=', '>', '>=', '==', '!=',
  '+', '-', '*', '/', '^', '(', ')', ',', '%', 'mph', 'km/h', 'm/s', 'V', 'A', 'W', 'mi', 'km', 'm', 's', 'min', 'h',
  'min(', 'max(', 'abs(', 'sign(', 'sqrt(', 'exp(', 'log(', 'tanh(', 'clamp(', 'sat(', 'if(', '0', '1', '12', '1.5', '-3', '1e308',
  '1e-320', '0.000', '.5', '9e999', '\n', '#', '//', 'window', 'globalThis', 'constructor', '__proto__', 'prototype', '.', '[', ']',
  '"', "'", '`', '{', '}', ';', '=', '&&', '||', '!', 'x', 'speed.constructor', 'a["b"]', '\u0000', '\u2028', '→', '≤', '−', '🚲',
];

function soup(rand: () => number, n: number): string {
  const parts: string[] = [];
  for (let k = 0; k < n; k++) parts.push(VOCAB[Math.floor(rand() * VOCAB.length)]);
  return parts.join(rand() < 0.5 ? ' ' : '');
}

function charSoup(rand: () => number, n: number): string {
  let s = '';
  for (let k = 0; k < n; k++) {
    const r = rand();
    s += r < 0.7 ? String.fromCharCode(32 + Math.floor(rand() * 95)) : r < 0.9 ? '\n' : String.fromCodePoint(Math.floor(rand() * 0x2ffff));
  }
  return s;
}

function randomInputs(rand: () => number): Record<string, number> {
  const specials = [0, -0, 1, -1, 1e308, -1e308, 5e-324, 0.5];
  return Object.fromEntries(ruleInputNames.map((n) => [n, rand() < 0.3 ? specials[Math.floor(rand() * specials.length)] : (rand() - 0.5) * 100]));
}

/** Parses and, if it parses, evaluates: the outcome must be a program, an action or null, or a RuleError. */
function probe(source: string, inputs: Record<string, number>): 'parsed' | 'refused' | 'evaluated' {
  let program;
  try {
    program = parseRule(source);
  } catch (e) {
    if (!(e instanceof RuleError)) throw new Error(`parseRule threw ${String(e)} for ${JSON.stringify(source)}`, { cause: e });
    expect(e.line).toBeGreaterThanOrEqual(0);
    expect(e.message.length).toBeGreaterThan(0);
    return 'refused';
  }
  for (const t of ruleThresholds(program)) expect(Number.isFinite(t.value)).toBe(true);
  try {
    const a = evaluateRule(program, inputs);
    if (a && a.regen_current_a !== undefined) expect(Number.isFinite(a.regen_current_a) && a.regen_current_a >= 0).toBe(true);
    return 'evaluated';
  } catch (e) {
    if (!(e instanceof RuleError)) throw new Error(`evaluateRule threw ${String(e)} for ${JSON.stringify(source)}`, { cause: e });
    return 'parsed';
  }
}

describe('fuzz: random input never throws anything but RuleError, and never hangs', () => {
  it('20 000 token soups', () => {
    const rand = seeded(0x5eed);
    const tally = { parsed: 0, refused: 0, evaluated: 0 };
    for (let k = 0; k < 20_000; k++) tally[probe(soup(rand, 1 + Math.floor(rand() * 25)), randomInputs(rand))]++;
    // The soup reaches every outcome: it is not all refused at the first token.
    expect(tally.evaluated + tally.parsed).toBeGreaterThan(10);
    expect(tally.refused).toBeGreaterThan(10_000);
  });
  it('5 000 sources shaped like rules, with mutations', () => {
    const rand = seeded(0xfa11);
    const base = ['grade < -1.5% and speed > 12 mph -> regen 8 A', '(speed > 5 or not braking) and soc < 90% -> regen min(10 A, current)', 'else -> no regen'];
    const tally = { parsed: 0, refused: 0, evaluated: 0 };
    for (let k = 0; k < 5_000; k++) {
      let s = base[Math.floor(rand() * base.length)];
      const edits = 1 + Math.floor(rand() * 3);
      for (let e = 0; e < edits; e++) {
        const at = Math.floor(rand() * (s.length + 1));
        const tok = VOCAB[Math.floor(rand() * VOCAB.length)];
        s = rand() < 0.5 ? s.slice(0, at) + tok + s.slice(at) : s.slice(0, at) + s.slice(at + 1 + Math.floor(rand() * 3));
      }
      tally[probe(s, randomInputs(rand))]++;
    }
    expect(tally.evaluated).toBeGreaterThan(100);
    expect(tally.refused).toBeGreaterThan(1_000);
  });
  it('2 000 character soups, and the largest sources the limits allow', () => {
    const rand = seeded(0xc4a5);
    for (let k = 0; k < 2_000; k++) probe(charSoup(rand, 1 + Math.floor(rand() * 80)), randomInputs(rand));
    for (let k = 0; k < 20; k++) probe(soup(rand, 3000).slice(0, MAX_SOURCE_CHARS), randomInputs(rand));
    probe('('.repeat(MAX_SOURCE_CHARS), {});
    probe('-'.repeat(MAX_SOURCE_CHARS - 1) + '1', {});
    probe('not '.repeat(MAX_SOURCE_CHARS / 4), {});
  });
  it('expressions for bond-graph laws: the same guarantee, and never NaN', () => {
    const rand = seeded(0xb0d);
    const names = ['e', 'f', 'q', 'p'];
    const vocab = [...names, '+', '-', '*', '/', '^', '(', ')', ',', 'min(', 'max(', 'sat(', 'clamp(', 'sqrt(', 'exp(', 'log(', 'tanh(', 'sign(', 'abs(', 'if(', '>', 'and', '0', '1', '2.5', '1e300'];
    for (let k = 0; k < 10_000; k++) {
      const src = Array.from({ length: 1 + Math.floor(rand() * 15) }, () => vocab[Math.floor(rand() * vocab.length)]).join(' ');
      try {
        const ex = parseExpression(src, names);
        const v = evaluateExpression(ex, { e: (rand() - 0.5) * 10, f: rand() < 0.2 ? 0 : rand() - 0.5, q: 0, p: 1e300 });
        expect(Number.isFinite(v)).toBe(true);
      } catch (e) {
        if (!(e instanceof RuleError)) throw new Error(`threw ${String(e)} for ${JSON.stringify(src)}`, { cause: e });
      }
    }
  });
});
