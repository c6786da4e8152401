/**
 * Evaluation of a syntax tree from expression.ts: a walk that counts one step a node and stops with
 * a RuleError ('budget') past the budget, and that checks every arithmetic result, so no NaN or
 * infinity comes out: division by zero, 0^-1, sqrt(-1), log(0), an overflow, a missing or
 * non-finite input each stop with the place named ('value').
 *
 * Variables are read from a Map or from an object's own properties only (never its prototype), and
 * only the names the parser accepted can be asked for.
 */
import { RuleError, type SourcePos } from './errors.ts';
import type { Expression, ExprNode } from './expression.ts';
import { FUNCTIONS } from './functions.ts';
import { DEFAULT_STEP_BUDGET } from './limits.ts';

export type EnvValue = number | boolean;
export type Environment = ReadonlyMap<string, EnvValue> | Readonly<Record<string, EnvValue>>;

/** A resolved environment: values by name, in a prototype-free map. */
export type Scope = ReadonlyMap<string, EnvValue>;

/**
 * The value of one name in env: a Map entry, or an own data property of an object. Never the
 * prototype chain, never a getter (which would run caller code), and a Proxy that throws is
 * reported as a RuleError like any other bad input.
 */
export function readInput(env: unknown, name: string, what: string): unknown {
  try {
    if (env instanceof Map) return env.get(name);
    if (env === null || typeof env !== 'object') throw new RuleError('value', `the ${what}s must be an object or a Map`, 0, 0);
    const desc = Object.getOwnPropertyDescriptor(env, name);
    if (desc === undefined) return undefined;
    if (!('value' in desc)) throw new RuleError('value', `${what} '${name}' is an accessor, not a value`, 0, 0);
    return desc.value;
  } catch (e) {
    if (e instanceof RuleError) throw e;
    throw new RuleError('value', `${what} '${name}' could not be read`, 0, 0);
  }
}

/** Reads the names the program uses out of env, refusing missing and non-finite ones. */
export function scopeOf(names: readonly string[], env: Environment, what = 'variable'): Scope {
  const scope = new Map<string, EnvValue>();
  for (const name of names) {
    const v = readInput(env, name, what);
    if (v === undefined) throw new RuleError('value', `${what} '${name}' was not given`, 0, 0);
    if (typeof v === 'boolean') scope.set(name, v);
    else if (typeof v === 'number' && Number.isFinite(v)) scope.set(name, v);
    else throw new RuleError('value', `${what} '${name}' is not a finite number (${typeof v === 'number' ? String(v) : typeof v})`, 0, 0);
  }
  return scope;
}

export class Evaluator {
  private steps = 0;
  constructor(
    private readonly scope: Scope,
    private readonly budget: number,
  ) {
    if (!(budget >= 0) || !Number.isFinite(budget)) throw new RuleError('budget', `step budget ${budget} is not a finite number ≥ 0`, 0, 0);
  }

  get stepsTaken(): number {
    return this.steps;
  }

  private finite(x: number, what: string, pos: SourcePos): number {
    if (Number.isFinite(x)) return x === 0 ? 0 : x; // -0 compares and prints as 0
    throw new RuleError('value', `${what} is not a finite number (${x})`, pos.line, pos.column);
  }

  num(node: ExprNode): number {
    const v = this.visit(node);
    if (typeof v !== 'number') throw new RuleError('type', 'expected a number, found a condition', node.pos.line, node.pos.column);
    return v;
  }
  bool(node: ExprNode): boolean {
    const v = this.visit(node);
    if (typeof v !== 'boolean') throw new RuleError('type', 'expected a condition, found a number', node.pos.line, node.pos.column);
    return v;
  }

  visit(node: ExprNode): EnvValue {
    if (++this.steps > this.budget) {
      throw new RuleError('budget', `evaluation ran past its step budget of ${this.budget} steps`, node.pos.line, node.pos.column);
    }
    switch (node.k) {
      case 'num':
      case 'bool':
        return node.value;
      case 'var': {
        const v = this.scope.get(node.name);
        if (v === undefined) throw new RuleError('value', `'${node.name}' was not given`, node.pos.line, node.pos.column);
        return v;
      }
      case 'neg':
        return this.finite(-this.num(node.arg), 'the negation', node.pos);
      case 'not':
        return !this.bool(node.arg);
      case 'arith': {
        let acc = this.num(node.first);
        for (const { op, arg, pos } of node.rest) {
          const b = this.num(arg);
          if (op === '+') acc = this.finite(acc + b, 'the sum', pos);
          else if (op === '-') acc = this.finite(acc - b, 'the difference', pos);
          else if (op === '*') acc = this.finite(acc * b, 'the product', pos);
          else {
            if (b === 0) throw new RuleError('value', 'division by zero', pos.line, pos.column);
            acc = this.finite(acc / b, 'the quotient', pos);
          }
        }
        return acc;
      }
      case 'pow': {
        const a = this.num(node.base);
        const b = this.num(node.exponent);
        if (a === 0 && b < 0) throw new RuleError('value', 'zero to a negative power', node.pos.line, node.pos.column);
        if (a < 0 && !Number.isInteger(b)) {
          throw new RuleError('value', `a negative number (${a}) to a fractional power (${b})`, node.pos.line, node.pos.column);
        }
        return this.finite(a ** b, 'the power', node.pos);
      }
      case 'cmp': {
        let lhs = this.num(node.args[0]);
        for (let k = 0; k < node.ops.length; k++) {
          const rhs = this.num(node.args[k + 1]);
          if (!compare(node.ops[k], lhs, rhs)) return false;
          lhs = rhs;
        }
        return true;
      }
      case 'logic': {
        // Short-circuit, so a later term that would divide by zero is not reached once decided.
        const stopAt = node.op === 'or';
        for (const a of node.args) if (this.bool(a) === stopAt) return stopAt;
        return !stopAt;
      }
      case 'call': {
        if (node.fn === 'if') return this.bool(node.args[0]) ? this.visit(node.args[1]) : this.visit(node.args[2]);
        const def = FUNCTIONS.get(node.fn);
        if (!def) throw new RuleError('name', `unknown function '${node.fn}'`, node.pos.line, node.pos.column);
        const args = node.args.map((a) => this.num(a));
        const r = def.apply(args);
        if (typeof r === 'string') throw new RuleError('value', r, node.pos.line, node.pos.column);
        return this.finite(r, `${node.fn}(…)`, node.pos);
      }
    }
  }
}

function compare(op: string, a: number, b: number): boolean {
  switch (op) {
    case '<':
      return a < b;
    case '<=':
      return a <= b;
    case '>':
      return a > b;
    case '>=':
      return a >= b;
    case '==':
      return a === b;
    default:
      return a !== b;
  }
}

/**
 * The value of a parsed expression with the variables in env (a Map, or an object whose own
 * properties are read). budget: most nodes visited (default DEFAULT_STEP_BUDGET).
 */
export function evaluateExpression(expr: Expression, env: Environment, budget: number = DEFAULT_STEP_BUDGET): number {
  const ev = new Evaluator(scopeOf(expr.names, env), budget);
  const v = ev.visit(expr.root);
  if (typeof v !== 'number') throw new RuleError('type', 'the expression is a condition, not a number', expr.root.pos.line, expr.root.pos.column);
  return v;
}

/** The same for a condition (parseExpression(source, names, { type: 'boolean' })). */
export function evaluateCondition(expr: Expression, env: Environment, budget: number = DEFAULT_STEP_BUDGET): boolean {
  const ev = new Evaluator(scopeOf(expr.names, env), budget);
  const v = ev.visit(expr.root);
  if (typeof v !== 'boolean') throw new RuleError('type', 'the expression is a number, not a condition', expr.root.pos.line, expr.root.pos.column);
  return v;
}
