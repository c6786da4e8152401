/**
 * The expression core shared by regeneration rules (issue 10) and nonlinear bond-graph laws
 * (issue 13): a recursive-descent parser from tokens to a typed syntax tree. Names are resolved and
 * types and dimensions checked here, at parse time, so evaluation (evaluate.ts) cannot meet an
 * unknown name, and nothing outside the caller's names is reachable: there is no property access,
 * no indexing, no strings, no calls but the fixed table in functions.ts.
 *
 * Grammar (lowest precedence first):
 *   expr    := or
 *   or      := and ('or' and)*
 *   and     := not ('and' not)*
 *   not     := 'not' not | compare
 *   compare := sum (('<' | '<=' | '>' | '>=' | '==' | '!=') sum)*     a < b < c means a < b and b < c
 *   sum     := product (('+' | '-') product)*
 *   product := unary (('*' | '/') unary)*
 *   unary   := ('-' | '+') unary | power
 *   power   := primary ('^' unary)?                                   right-associative; -2^2 = -(2^2)
 *   primary := NUMBER [UNIT] | NAME | NAME '(' expr (',' expr)* ')' | '(' expr ')' | 'true' | 'false'
 */
import { RuleError, type SourcePos } from './errors.ts';
import { FUNCTIONS } from './functions.ts';
import { MAX_CALL_ARGS, MAX_NESTING_DEPTH } from './limits.ts';
import { tokenize, type Token } from './tokens.ts';
import { describeDimension, type Dimension } from './units.ts';

export type CompareOp = '<' | '<=' | '>' | '>=' | '==' | '!=';
export type ArithOp = '+' | '-' | '*' | '/';
export type ValueType = 'number' | 'boolean';

interface NodeBase {
  readonly pos: SourcePos;
  readonly type: ValueType;
  /** Dimension of a number ('any' for booleans). */
  readonly dim: Dimension;
}
export type ExprNode =
  | (NodeBase & { readonly k: 'num'; readonly value: number })
  | (NodeBase & { readonly k: 'bool'; readonly value: boolean })
  | (NodeBase & { readonly k: 'var'; readonly name: string })
  | (NodeBase & { readonly k: 'neg'; readonly arg: ExprNode })
  | (NodeBase & { readonly k: 'not'; readonly arg: ExprNode })
  | (NodeBase & { readonly k: 'arith'; readonly first: ExprNode; readonly rest: readonly { readonly op: ArithOp; readonly arg: ExprNode; readonly pos: SourcePos }[] })
  | (NodeBase & { readonly k: 'pow'; readonly base: ExprNode; readonly exponent: ExprNode })
  | (NodeBase & { readonly k: 'cmp'; readonly args: readonly ExprNode[]; readonly ops: readonly CompareOp[] })
  | (NodeBase & { readonly k: 'logic'; readonly op: 'and' | 'or'; readonly args: readonly ExprNode[] })
  | (NodeBase & { readonly k: 'call'; readonly fn: string; readonly args: readonly ExprNode[] });

/** Words of the language; none can be a variable name. */
export const KEYWORDS: ReadonlySet<string> = new Set(['and', 'or', 'not', 'true', 'false', 'regen', 'no', 'off', 'else']);

/** Names that reach for the host; refused as variable names and named as such in errors. */
const HOST_NAMES: ReadonlySet<string> = new Set([
  'window', 'globalThis', 'global', 'self', 'this', 'document', 'constructor', '__proto__', 'prototype',
  'eval', 'Function', 'process', 'require', 'import', 'Object', 'Reflect', 'Proxy', 'Symbol', 'toString',
  'valueOf', 'hasOwnProperty', '__defineGetter__', '__lookupGetter__', 'arguments', 'new', 'return',
]);

const NAME_RE = /^[A-Za-z_][A-Za-z0-9_]*$/;

/** A variable the parser accepts: its name and, if it has one, its dimension. */
export interface VariableDef {
  readonly name: string;
  readonly dim?: Dimension;
  readonly type?: ValueType;
}

/** What names an expression may use. A plain list gives dimensionless numbers. */
export type AllowedNames = readonly (string | VariableDef)[];

export function variableTable(allowed: AllowedNames): ReadonlyMap<string, Required<VariableDef>> {
  const table = new Map<string, Required<VariableDef>>();
  for (const entry of allowed) {
    const def = typeof entry === 'string' ? { name: entry } : entry;
    const name = def.name;
    if (typeof name !== 'string' || !NAME_RE.test(name) || KEYWORDS.has(name) || FUNCTIONS.has(name) || HOST_NAMES.has(name)) {
      throw new RuleError('name', `'${String(name)}' cannot be a variable name`, 0, 0);
    }
    table.set(name, { name, dim: def.dim ?? 'any', type: def.type ?? 'number' });
  }
  return table;
}

const COMPARE_OPS: ReadonlySet<string> = new Set(['<', '<=', '>', '>=', '==', '!=']);

function describeToken(tok: Token): string {
  if (tok.t === 'eof') return `the ${tok.text}`;
  if (tok.t === 'newline') return 'the end of the line';
  if (tok.t === 'num') return `the number ${tok.text}`;
  if (tok.t === 'name') return `'${tok.text}'`;
  return `'${tok.text}'`;
}

function combineDims(a: Dimension, b: Dimension, what: string, pos: SourcePos): Dimension {
  if (a === 'any') return b;
  if (b === 'any' || a === b) return a;
  throw new RuleError('unit', `${what} ${describeDimension(a)} and ${describeDimension(b)}`, pos.line, pos.column);
}

/**
 * A cursor over tokens. Rule programs (ruleProgram.ts) drive it line by line; parseExpression below
 * uses it for a single expression.
 */
export class ExprParser {
  private i = 0;
  private depth = 0;

  constructor(
    private readonly tokens: readonly Token[],
    private readonly vars: ReadonlyMap<string, Required<VariableDef>>,
    /** Word listing the names in an unknown-name message ("input", "variable"). */
    private readonly nameWord: string = 'variable',
  ) {}

  peek(): Token {
    return this.tokens[this.i];
  }
  next(): Token {
    const tok = this.tokens[this.i];
    if (tok.t !== 'eof') this.i++;
    return tok;
  }
  isOp(text: string): boolean {
    const tok = this.peek();
    return tok.t === 'op' && tok.text === text;
  }
  isWord(text: string): boolean {
    const tok = this.peek();
    return tok.t === 'name' && tok.text === text;
  }
  fail(problem: string, tok: Token = this.peek()): never {
    throw new RuleError('syntax', problem, tok.pos.line, tok.pos.column);
  }
  expectOp(text: string, context: string): Token {
    if (!this.isOp(text)) this.fail(`expected '${text}' ${context}, found ${describeToken(this.peek())}`);
    return this.next();
  }

  private enter(tok: Token): void {
    if (++this.depth > MAX_NESTING_DEPTH) {
      throw new RuleError('limit', `nested deeper than ${MAX_NESTING_DEPTH} levels`, tok.pos.line, tok.pos.column);
    }
  }
  private leave(): void {
    this.depth--;
  }

  /** expr, type-checked to be of the given type. */
  parseTyped(type: ValueType, role: string): ExprNode {
    const start = this.peek();
    const node = this.parseExpr();
    if (node.type !== type) {
      const found = node.type === 'number' ? 'a number' : 'a condition';
      const want = type === 'number' ? 'a number' : 'a condition (a comparison such as speed > 12 mph)';
      throw new RuleError('type', `${role} must be ${want}, not ${found}`, start.pos.line, start.pos.column);
    }
    return node;
  }

  parseExpr(): ExprNode {
    return this.parseLogic('or');
  }

  private parseLogic(op: 'and' | 'or'): ExprNode {
    const sub = () => (op === 'or' ? this.parseLogic('and') : this.parseNot());
    const first = sub();
    if (!this.isWord(op)) return first;
    const args = [first];
    while (this.isWord(op)) {
      const opTok = this.next();
      args.push(sub());
      for (const a of [args[0], args[args.length - 1]]) {
        if (a.type !== 'boolean') {
          throw new RuleError('type', `'${op}' joins conditions, not numbers`, opTok.pos.line, opTok.pos.column);
        }
      }
    }
    return { k: 'logic', op, args, pos: first.pos, type: 'boolean', dim: 'any' };
  }

  private parseNot(): ExprNode {
    if (this.isWord('not')) {
      const tok = this.next();
      this.enter(tok);
      const arg = this.parseNot();
      this.leave();
      if (arg.type !== 'boolean') throw new RuleError('type', "'not' applies to a condition, not a number", tok.pos.line, tok.pos.column);
      return { k: 'not', arg, pos: tok.pos, type: 'boolean', dim: 'any' };
    }
    return this.parseCompare();
  }

  private parseCompare(): ExprNode {
    const first = this.parseSum();
    let tok = this.peek();
    if (!(tok.t === 'op' && COMPARE_OPS.has(tok.text))) return first;
    const args = [first];
    const ops: CompareOp[] = [];
    let dim: Dimension = 'any';
    while (tok.t === 'op' && COMPARE_OPS.has(tok.text)) {
      this.next();
      const rhs = this.parseSum();
      const lhs = args[args.length - 1];
      if (lhs.type !== 'number' || rhs.type !== 'number') {
        throw new RuleError('type', `'${tok.text}' compares numbers, not conditions`, tok.pos.line, tok.pos.column);
      }
      dim = combineDims(combineDims(dim, lhs.dim, 'cannot compare', tok.pos), rhs.dim, 'cannot compare', tok.pos);
      ops.push(tok.text as CompareOp);
      args.push(rhs);
      tok = this.peek();
    }
    return { k: 'cmp', args, ops, pos: first.pos, type: 'boolean', dim: 'any' };
  }

  private parseSum(): ExprNode {
    return this.parseArith(['+', '-'], () => this.parseProduct());
  }
  private parseProduct(): ExprNode {
    return this.parseArith(['*', '/'], () => this.parseUnary());
  }

  private parseArith(opsHere: readonly ArithOp[], sub: () => ExprNode): ExprNode {
    const first = sub();
    const rest: { op: ArithOp; arg: ExprNode; pos: SourcePos }[] = [];
    let dim = first.dim;
    for (;;) {
      const tok = this.peek();
      if (!(tok.t === 'op' && (opsHere as readonly string[]).includes(tok.text))) break;
      this.next();
      const arg = sub();
      const op = tok.text as ArithOp;
      if (first.type !== 'number' || arg.type !== 'number') {
        throw new RuleError('type', `'${op}' works on numbers, not conditions`, tok.pos.line, tok.pos.column);
      }
      if (op === '+' || op === '-') dim = combineDims(dim, arg.dim, op === '+' ? 'cannot add' : 'cannot subtract', tok.pos);
      else if (op === '*') dim = dim === 'any' ? arg.dim : arg.dim === 'any' ? dim : 'any';
      else dim = arg.dim === 'any' ? dim : dim === arg.dim ? 'ratio' : 'any';
      rest.push({ op, arg, pos: tok.pos });
    }
    if (rest.length === 0) return first;
    return { k: 'arith', first, rest, pos: first.pos, type: 'number', dim };
  }

  private parseUnary(): ExprNode {
    if (this.isOp('-') || this.isOp('+')) {
      const tok = this.next();
      this.enter(tok);
      const arg = this.parseUnary();
      this.leave();
      if (arg.type !== 'number') throw new RuleError('type', `'${tok.text}' applies to a number, not a condition`, tok.pos.line, tok.pos.column);
      if (tok.text === '+') return arg;
      return { k: 'neg', arg, pos: tok.pos, type: 'number', dim: arg.dim };
    }
    return this.parsePower();
  }

  private parsePower(): ExprNode {
    const base = this.parsePrimary();
    if (!this.isOp('^')) return base;
    const tok = this.next();
    this.enter(tok);
    const exponent = this.parseUnary();
    this.leave();
    if (base.type !== 'number' || exponent.type !== 'number') {
      throw new RuleError('type', "'^' works on numbers, not conditions", tok.pos.line, tok.pos.column);
    }
    return { k: 'pow', base, exponent, pos: base.pos, type: 'number', dim: 'any' };
  }

  private parsePrimary(): ExprNode {
    const tok = this.peek();
    if (tok.t === 'num') {
      this.next();
      return { k: 'num', value: tok.value, pos: tok.pos, type: 'number', dim: tok.dim };
    }
    if (tok.t === 'op' && tok.text === '(') {
      this.next();
      this.enter(tok);
      const inner = this.parseExpr();
      this.leave();
      this.expectOp(')', `to close the '(' at ${tok.pos.line}:${tok.pos.column}`);
      return inner;
    }
    if (tok.t === 'name') {
      this.next();
      const name = tok.text;
      if (name === 'true' || name === 'false') return { k: 'bool', value: name === 'true', pos: tok.pos, type: 'boolean', dim: 'any' };
      if (this.isOp('(')) return this.parseCall(tok);
      if (KEYWORDS.has(name)) this.fail(`'${name}' cannot start a value here`, tok);
      const def = this.vars.get(name);
      if (!def) throw this.unknownName(tok);
      return { k: 'var', name, pos: tok.pos, type: def.type, dim: def.type === 'number' ? def.dim : 'any' };
    }
    this.fail(tok.t === 'eof' || tok.t === 'newline' ? `expected a value, found ${describeToken(tok)}` : `unexpected ${describeToken(tok)}`);
  }

  private parseCall(nameTok: Token & { t: 'name' }): ExprNode {
    const def = FUNCTIONS.get(nameTok.text);
    if (!def) {
      const known = [...FUNCTIONS.keys()].join(', ');
      throw new RuleError('name', `unknown function '${nameTok.text}' (functions: ${known})`, nameTok.pos.line, nameTok.pos.column);
    }
    const open = this.next();
    this.enter(open);
    const args: ExprNode[] = [];
    if (!this.isOp(')')) {
      for (;;) {
        if (args.length >= MAX_CALL_ARGS) this.fail(`more than ${MAX_CALL_ARGS} arguments`);
        args.push(this.parseExpr());
        if (!this.isOp(',')) break;
        this.next();
      }
    }
    this.expectOp(')', `to close the call of ${nameTok.text} at ${nameTok.pos.line}:${nameTok.pos.column}`);
    this.leave();
    const name = nameTok.text;
    const where = nameTok.pos;
    if (args.length < def.minArgs || args.length > def.maxArgs) {
      const want = def.minArgs === def.maxArgs ? `${def.minArgs}` : `${def.minArgs} to ${def.maxArgs}`;
      throw new RuleError('syntax', `${name} takes ${want} argument${def.maxArgs === 1 ? '' : 's'}, not ${args.length}`, where.line, where.column);
    }
    let dim: Dimension = 'any';
    let type: ValueType = 'number';
    if (def.dims === 'branch') {
      if (args[0].type !== 'boolean') throw new RuleError('type', 'the first argument of if must be a condition', args[0].pos.line, args[0].pos.column);
      if (args[1].type !== args[2].type) throw new RuleError('type', 'both branches of if must be numbers or both conditions', where.line, where.column);
      type = args[1].type;
      dim = combineDims(args[1].dim, args[2].dim, 'if mixes', where);
    } else {
      for (const a of args) {
        if (a.type !== 'number') throw new RuleError('type', `${name} takes numbers, not conditions`, a.pos.line, a.pos.column);
      }
      if (def.dims === 'same') for (const a of args) dim = combineDims(dim, a.dim, `${name} mixes`, a.pos);
      else if (def.dims === 'keep') dim = args[0].dim;
    }
    return { k: 'call', fn: name, args, pos: where, type, dim };
  }

  private unknownName(tok: Token & { t: 'name' }): RuleError {
    const name = tok.text;
    const known = [...this.vars.keys()].join(', ') || 'none';
    const host = HOST_NAMES.has(name) ? `: nothing outside the ${this.nameWord}s can be reached` : '';
    if (FUNCTIONS.has(name)) return new RuleError('syntax', `the function '${name}' needs its arguments in parentheses`, tok.pos.line, tok.pos.column);
    return new RuleError('name', `unknown ${this.nameWord} '${name}'${host} (${this.nameWord}s: ${known})`, tok.pos.line, tok.pos.column);
  }
}

/** A parsed expression: its tree and the names it reads. */
export interface Expression {
  readonly root: ExprNode;
  readonly names: readonly string[];
  readonly source: string;
}

export function namesIn(node: ExprNode, into: Set<string> = new Set()): Set<string> {
  switch (node.k) {
    case 'var':
      into.add(node.name);
      break;
    case 'neg':
    case 'not':
      namesIn(node.arg, into);
      break;
    case 'arith':
      namesIn(node.first, into);
      for (const r of node.rest) namesIn(r.arg, into);
      break;
    case 'pow':
      namesIn(node.base, into);
      namesIn(node.exponent, into);
      break;
    case 'cmp':
    case 'logic':
    case 'call':
      for (const a of node.args) namesIn(a, into);
      break;
    default:
      break;
  }
  return into;
}

/**
 * One numeric expression over the given names (a list of names, or of { name, dim } for unit
 * checks), e.g. for a bond-graph law: parseExpression('mu * sign(f) * N', ['mu', 'f', 'N']).
 * Line breaks are plain whitespace here. Options: type 'boolean' for a condition.
 */
export function parseExpression(source: string, allowedNames: AllowedNames, options: { type?: ValueType } = {}): Expression {
  const vars = variableTable(allowedNames);
  const tokens = tokenize(source).filter((t) => t.t !== 'newline');
  const parser = new ExprParser(tokens, vars, 'variable');
  if (parser.peek().t === 'eof') parser.fail('the expression is empty');
  const root = parser.parseTyped(options.type ?? 'number', 'the expression');
  const end = parser.peek();
  if (end.t !== 'eof') parser.fail(`unexpected ${describeToken(end)} after the expression`);
  return { root, names: [...namesIn(root)], source };
}

export { describeToken };
