/**
 * Regeneration rules: one rule a line, `condition -> action`, the first whose condition holds
 * decides; when none holds the result is null (the strategy's caller keeps its default, which for
 * the built-ins is no regeneration). A line with only an action, or `else -> action`, always holds.
 *
 *   program := line ('\n' line)*
 *   line    := [ (condition | 'else') '->' action | action ]  [comment]
 *   action  := 'regen' [amount] | 'no' 'regen' | 'off'
 *   amount  := number expression in amps (e.g. `8 A`, `min(10 A, 2 * speed)`); must be ≥ 0
 *
 * Inputs are SI (RULE_INPUTS below); numbers carry units (units.ts) converted to SI, so
 * `speed > 12 mph` compares metres per second with 5.364 m/s. A line break inside parentheses
 * continues the line. Comments run from `#` or `//` to the end of the line.
 */
import { RuleError, type SourcePos } from './errors.ts';
import { Evaluator, readInput } from './evaluate.ts';
import { describeToken, ExprParser, namesIn, variableTable, type ExprNode, type VariableDef } from './expression.ts';
import { DEFAULT_STEP_BUDGET, MAX_RULES } from './limits.ts';
import { tokenize, type Token } from './tokens.ts';

/** The inputs a rule may read, all SI. Booleans are given as numbers (0 false, anything else true). */
export const RULE_INPUTS: readonly (Required<VariableDef> & { readonly unit: string; readonly description: string })[] = [
  { name: 'speed', dim: 'speed', type: 'number', unit: 'm/s', description: 'road speed' },
  { name: 'grade', dim: 'ratio', type: 'number', unit: '1', description: 'grade as rise over run (tan θ), positive uphill: write 3% or 0.03' },
  { name: 'soc', dim: 'ratio', type: 'number', unit: '1', description: 'battery state of charge 0–1: write 80% or 0.8' },
  { name: 'voltage', dim: 'voltage', type: 'number', unit: 'V', description: 'battery terminal voltage' },
  { name: 'current', dim: 'current', type: 'number', unit: 'A', description: 'battery current, positive discharging, negative charging' },
  { name: 'power', dim: 'power', type: 'number', unit: 'W', description: 'battery power, positive discharging' },
  { name: 'distance', dim: 'length', type: 'number', unit: 'm', description: 'distance ridden from the start' },
  { name: 'time', dim: 'time', type: 'number', unit: 's', description: 'time since the start' },
  { name: 'elevation', dim: 'length', type: 'number', unit: 'm', description: 'elevation relative to the start' },
  { name: 'accel', dim: 'any', type: 'number', unit: 'm/s²', description: 'acceleration' },
  { name: 'motor_temp', dim: 'temperature', type: 'number', unit: '°C', description: 'motor winding temperature (write plain numbers: 80 means 80 °C)' },
  { name: 'next_stop', dim: 'length', type: 'number', unit: 'm', description: 'distance to the next stop sign (1e9 when there is none)' },
  { name: 'braking', dim: 'any', type: 'boolean', unit: 'bool', description: 'the rider brakes (for a stop sign or a speed limit)' },
  { name: 'stopping', dim: 'any', type: 'boolean', unit: 'bool', description: 'the rider brakes for a stop sign' },
];

export const ruleInputNames: readonly string[] = RULE_INPUTS.map((d) => d.name);

const INPUT_TABLE = variableTable(RULE_INPUTS);

export type RuleActionNode =
  | { readonly kind: 'regen'; readonly amount: ExprNode | null; readonly pos: SourcePos }
  | { readonly kind: 'off'; readonly pos: SourcePos };

export interface Rule {
  /** null: always holds (`else`, or an action alone). */
  readonly condition: ExprNode | null;
  readonly action: RuleActionNode;
  readonly line: number;
}

/** Something that parses but is probably not what was meant, e.g. `grade < -1.5` (−150 %). */
export interface RuleWarning {
  readonly line: number;
  readonly column: number;
  readonly message: string;
}

export interface RuleProgram {
  readonly rules: readonly Rule[];
  /** Likely mistakes that still parse; a page shows them beside the rule. */
  readonly warnings: readonly RuleWarning[];
  /** The inputs the program reads; only these must be given to evaluateRule. */
  readonly inputs: readonly string[];
  readonly source: string;
}

export interface RuleAction {
  regen: boolean;
  /** The regeneration current asked for (battery side, A, ≥ 0); absent: as much as the chain or controller gives. */
  regen_current_a?: number;
  /** Index of the rule that decided, and its source line. */
  rule: number;
  line: number;
}

/** Splits the token stream into lines, joining lines inside parentheses. */
function lines(tokens: readonly Token[]): Token[][] {
  const out: Token[][] = [];
  let cur: Token[] = [];
  let depth = 0;
  for (const tok of tokens) {
    if (tok.t === 'op' && tok.text === '(') depth++;
    if (tok.t === 'op' && tok.text === ')' && depth > 0) depth--;
    if (tok.t === 'newline' && depth > 0) continue;
    if (tok.t === 'newline' || tok.t === 'eof') {
      if (cur.length > 0) out.push([...cur, { t: 'eof', text: 'end of the line', pos: tok.pos }]);
      cur = [];
      continue;
    }
    cur.push(tok);
  }
  return out;
}

function parseAction(p: ExprParser): RuleActionNode {
  const tok = p.peek();
  if (p.isWord('off')) {
    p.next();
    return { kind: 'off', pos: tok.pos };
  }
  if (p.isWord('no')) {
    p.next();
    if (!p.isWord('regen')) p.fail(`expected 'regen' after 'no', found ${describeToken(p.peek())}`);
    p.next();
    return { kind: 'off', pos: tok.pos };
  }
  if (p.isWord('regen')) {
    p.next();
    if (p.peek().t === 'eof') return { kind: 'regen', amount: null, pos: tok.pos };
    const amount = p.parseTyped('number', 'the regeneration current');
    if (amount.dim !== 'any' && amount.dim !== 'current') {
      throw new RuleError('unit', `the regeneration current must be in amps (A), not ${amount.dim}`, amount.pos.line, amount.pos.column);
    }
    if (namesIn(amount).size === 0) {
      const v = new Evaluator(new Map(), DEFAULT_STEP_BUDGET).visit(amount);
      if (typeof v === 'number' && v < 0) {
        throw new RuleError('value', `the regeneration current must be ≥ 0 (it is ${v} A)`, amount.pos.line, amount.pos.column);
      }
    }
    return { kind: 'regen', amount, pos: tok.pos };
  }
  p.fail(`expected an action ('regen', 'regen 8 A', 'no regen' or 'off'), found ${describeToken(tok)}`);
}

const isActionStart = (p: ExprParser) => p.isWord('regen') || p.isWord('no') || p.isWord('off');

/** Parses a rule program; every problem is a RuleError with its line and column. */
export function parseRule(source: string): RuleProgram {
  const all = lines(tokenize(source));
  if (all.length > MAX_RULES) {
    const t = all[MAX_RULES][0];
    throw new RuleError('limit', `more than ${MAX_RULES} rules`, t.pos.line, t.pos.column);
  }
  const rules: Rule[] = [];
  const used = new Set<string>();
  for (const toks of all) {
    const p = new ExprParser(toks, INPUT_TABLE, 'input');
    let condition: ExprNode | null = null;
    if (p.isWord('else')) {
      p.next();
      p.expectOp('->', "after 'else'");
    } else if (!isActionStart(p)) {
      condition = p.parseTyped('boolean', 'the condition before ->');
      p.expectOp('->', 'after the condition');
    }
    const action = parseAction(p);
    const end = p.peek();
    if (end.t !== 'eof') p.fail(`unexpected ${describeToken(end)} after the action (one rule a line)`);
    if (condition) namesIn(condition, used);
    if (action.kind === 'regen' && action.amount) namesIn(action.amount, used);
    rules.push({ condition, action, line: toks[0].pos.line });
    // A constant part that cannot be evaluated (1/0) is refused now, not mid-ride.
    for (const node of [condition, action.kind === 'regen' ? action.amount : null]) if (node) checkConstants(node);
  }
  if (rules.length === 0) throw new RuleError('syntax', 'the rule is empty: write e.g. "grade < -1.5% -> regen"', 1, 1);
  const warnings = ratioWarnings(rules);
  const always = rules.findIndex((r) => r.condition === null);
  if (always >= 0 && always < rules.length - 1) {
    const next = rules[always + 1];
    warnings.push({ line: next.line, column: 1, message: `this rule is never reached: the rule on line ${rules[always].line} always holds` });
  }
  return { rules, warnings, inputs: ruleInputNames.filter((n) => used.has(n)), source };
}

/** A ratio input (grade, soc) compared with a bare number beyond ±1 was most likely meant in %. */
function ratioWarnings(rules: readonly Rule[]): RuleWarning[] {
  const out: RuleWarning[] = [];
  const visit = (node: ExprNode) => {
    if (node.k === 'cmp') {
      for (let k = 0; k < node.ops.length; k++) {
        const pair = [node.args[k], node.args[k + 1]];
        const v = pair.find((n) => n.k === 'var' && n.dim === 'ratio');
        const c = pair.find((n) => n !== v && n.dim === 'any' && n.type === 'number' && namesIn(n).size === 0);
        if (!v || !c || v.k !== 'var') continue;
        const value = new Evaluator(new Map(), DEFAULT_STEP_BUDGET).visit(c);
        if (typeof value === 'number' && Math.abs(value) > 1) {
          out.push({
            line: c.pos.line,
            column: c.pos.column,
            message: `${v.name} is a ratio: ${value} means ${value * 100} %; write ${value}% for ${value} %`,
          });
        }
      }
    }
    for (const child of childrenOf(node)) visit(child);
  };
  for (const r of rules) if (r.condition) visit(r.condition);
  return out;
}

/** Evaluates every input-free subtree once, so a constant division by zero is a parse error. */
function checkConstants(node: ExprNode): void {
  if (namesIn(node).size === 0) {
    new Evaluator(new Map(), DEFAULT_STEP_BUDGET).visit(node);
    return;
  }
  for (const child of childrenOf(node)) checkConstants(child);
}

function childrenOf(node: ExprNode): readonly ExprNode[] {
  switch (node.k) {
    case 'neg':
    case 'not':
      return [node.arg];
    case 'arith':
      return [node.first, ...node.rest.map((r) => r.arg)];
    case 'pow':
      return [node.base, node.exponent];
    case 'cmp':
    case 'logic':
    case 'call':
      return node.args;
    default:
      return [];
  }
}

/**
 * The action of the first rule that holds, or null when none does. inputs: the program's inputs
 * (program.inputs) in SI, as own properties of an object or entries of a Map; a missing or
 * non-finite input is a RuleError. stepBudget bounds the nodes visited over the whole program.
 */
export function evaluateRule(
  program: RuleProgram,
  inputs: Readonly<Record<string, number>> | ReadonlyMap<string, number>,
  options: { stepBudget?: number } = {},
): RuleAction | null {
  const scope = new Map<string, number | boolean>();
  for (const name of program.inputs) {
    const v = readInput(inputs, name, 'input');
    if (v === undefined) throw new RuleError('value', `input '${name}' was not given`, 0, 0);
    if (typeof v !== 'number' || !Number.isFinite(v)) {
      throw new RuleError('value', `input '${name}' is not a finite number (${typeof v === 'number' ? String(v) : typeof v})`, 0, 0);
    }
    scope.set(name, INPUT_TABLE.get(name)!.type === 'boolean' ? v !== 0 : v);
  }
  const ev = new Evaluator(scope, options.stepBudget ?? DEFAULT_STEP_BUDGET);
  for (let k = 0; k < program.rules.length; k++) {
    const rule = program.rules[k];
    if (rule.condition && !ev.bool(rule.condition)) continue;
    if (rule.action.kind === 'off') return { regen: false, rule: k, line: rule.line };
    if (!rule.action.amount) return { regen: true, rule: k, line: rule.line };
    const a = ev.num(rule.action.amount);
    if (a < 0) {
      const pos = rule.action.amount.pos;
      throw new RuleError('value', `the regeneration current came out negative (${a} A)`, pos.line, pos.column);
    }
    return { regen: true, regen_current_a: a, rule: k, line: rule.line };
  }
  return null;
}

/**
 * Where a rule's decision can change: every comparison of a bare input with an input-free
 * expression, as { input, value } in SI (deduplicated, in source order). A boolean input appears
 * with value 0.5 (it switches between 0 and 1). Comparisons of computed quantities (speed * 2 >
 * voltage) are not listed: an event-located caller must sample those.
 */
export function ruleThresholds(program: RuleProgram): { input: string; value: number }[] {
  const out: { input: string; value: number }[] = [];
  const seen = new Set<string>();
  const add = (input: string, value: number) => {
    const key = `${input}\u0000${value}`;
    if (seen.has(key)) return;
    seen.add(key);
    out.push({ input, value });
  };
  const constant = (node: ExprNode): number | null => {
    if (node.type !== 'number' || namesIn(node).size > 0) return null;
    const v = new Evaluator(new Map(), DEFAULT_STEP_BUDGET).visit(node);
    return typeof v === 'number' ? v : null;
  };
  const walk = (node: ExprNode) => {
    if (node.k === 'var' && node.type === 'boolean') add(node.name, 0.5);
    if (node.k === 'cmp') {
      for (let k = 0; k < node.ops.length; k++) {
        const a = node.args[k];
        const b = node.args[k + 1];
        if (a.k === 'var') {
          const c = constant(b);
          if (c !== null) add(a.name, c);
        }
        if (b.k === 'var') {
          const c = constant(a);
          if (c !== null) add(b.name, c);
        }
      }
    }
    for (const child of childrenOf(node)) walk(child);
  };
  for (const rule of program.rules) if (rule.condition) walk(rule.condition);
  return out;
}
