/**
 * Tokenizer of the rule and expression language. Linear in the source; refuses at once, with the
 * line and column, anything the language does not have: strings, property access (`.`), indexing
 * (`[`), braces, assignment, JavaScript's `&&`/`||`/`!`.
 */
import { RuleError, type SourcePos } from './errors.ts';
import { MAX_SOURCE_CHARS, MAX_TOKENS } from './limits.ts';
import { UNITS, UNIT_SPELLINGS, type Dimension } from './units.ts';

export type Token =
  | { readonly t: 'num'; readonly value: number; readonly dim: Dimension; readonly text: string; readonly pos: SourcePos }
  | { readonly t: 'name'; readonly text: string; readonly pos: SourcePos }
  | { readonly t: 'op'; readonly text: string; readonly pos: SourcePos }
  | { readonly t: 'newline'; readonly text: string; readonly pos: SourcePos }
  | { readonly t: 'eof'; readonly text: string; readonly pos: SourcePos };

const OPERATORS = ['->', '<=', '>=', '==', '!=', '<', '>', '+', '-', '*', '/', '^', '(', ')', ','];
/** Typographic spellings some users will paste. */
const ALIASES: ReadonlyMap<string, string> = new Map([
  ['≤', '<='],
  ['≥', '>='],
  ['≠', '!='],
  ['→', '->'],
  ['−', '-'],
  ['×', '*'],
  ['÷', '/'],
]);
const REFUSED: ReadonlyMap<string, string> = new Map([
  ['.', "property access ('.') is not part of the language: a rule reads only its inputs"],
  ['[', "indexing ('[') is not part of the language: a rule reads only its inputs"],
  [']', "indexing (']') is not part of the language"],
  ['{', "braces are not part of the language"],
  ['}', "braces are not part of the language"],
  ['"', 'strings are not part of the language'],
  ["'", 'strings are not part of the language'],
  ['`', 'strings are not part of the language'],
  [';', "';' is not part of the language: write one rule a line"],
  ['=', "'=' is not an operator: compare with '=='"],
  ['&', "write 'and' instead of '&&'"],
  ['|', "write 'or' instead of '||'"],
  ['!', "write 'not' instead of '!'"],
  ['%', "'%' must follow a number (it is the percent unit; there is no modulo)"],
]);

const isDigit = (c: string) => c >= '0' && c <= '9';
const isNameStart = (c: string) => (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c === '_';
const isNameChar = (c: string) => isNameStart(c) || isDigit(c);

export function tokenize(source: string): Token[] {
  if (typeof source !== 'string') throw new RuleError('syntax', 'the source must be text', 0, 0);
  if (source.length > MAX_SOURCE_CHARS) {
    throw new RuleError('limit', `the source is ${source.length} characters, over the limit of ${MAX_SOURCE_CHARS}`, 0, 0);
  }
  const tokens: Token[] = [];
  let i = 0;
  let line = 1;
  let lineStart = 0;
  const pos = (at: number): SourcePos => ({ line, column: at - lineStart + 1 });
  const push = (tok: Token) => {
    if (tokens.length >= MAX_TOKENS) {
      throw new RuleError('limit', `more than ${MAX_TOKENS} tokens`, tok.pos.line, tok.pos.column);
    }
    tokens.push(tok);
  };
  const n = source.length;
  while (i < n) {
    const c = source[i];
    if (c === '\n') {
      push({ t: 'newline', text: '\n', pos: pos(i) });
      i++;
      line++;
      lineStart = i;
      continue;
    }
    if (c === ' ' || c === '\t' || c === '\r') {
      i++;
      continue;
    }
    if (c === '#' || (c === '/' && source[i + 1] === '/')) {
      while (i < n && source[i] !== '\n') i++;
      continue;
    }
    if (isDigit(c) || (c === '.' && isDigit(source[i + 1] ?? ''))) {
      const start = i;
      while (i < n && isDigit(source[i])) i++;
      if (source[i] === '.') {
        i++;
        while (i < n && isDigit(source[i])) i++;
      }
      if ((source[i] === 'e' || source[i] === 'E') && (isDigit(source[i + 1] ?? '') || ((source[i + 1] === '+' || source[i + 1] === '-') && isDigit(source[i + 2] ?? '')))) {
        i += 2;
        while (i < n && isDigit(source[i])) i++;
      }
      const text = source.slice(start, i);
      const raw = Number(text);
      if (!Number.isFinite(raw)) throw new RuleError('syntax', `the number ${text} is too large`, line, start - lineStart + 1);
      const unit = readUnit(source, i);
      if (unit) {
        const def = UNITS.get(unit.spelling)!;
        push({ t: 'num', value: raw * def.factor, dim: def.dim, text: source.slice(start, unit.end), pos: pos(start) });
        i = unit.end;
      } else {
        push({ t: 'num', value: raw, dim: 'any', text, pos: pos(start) });
      }
      continue;
    }
    if (isNameStart(c)) {
      const start = i;
      while (i < n && isNameChar(source[i])) i++;
      push({ t: 'name', text: source.slice(start, i), pos: pos(start) });
      continue;
    }
    const op = OPERATORS.find((o) => source.startsWith(o, i));
    if (op) {
      push({ t: 'op', text: op, pos: pos(i) });
      i += op.length;
      continue;
    }
    const alias = ALIASES.get(c);
    if (alias) {
      push({ t: 'op', text: alias, pos: pos(i) });
      i++;
      continue;
    }
    const refused = REFUSED.get(c);
    const p = pos(i);
    if (refused) throw new RuleError('syntax', refused, p.line, p.column);
    const code = c.codePointAt(0)!;
    const shown = code < 0x20 || code === 0x7f ? `U+${code.toString(16).toUpperCase().padStart(4, '0')}` : `'${String.fromCodePoint(code)}'`;
    throw new RuleError('syntax', `unexpected character ${shown}`, p.line, p.column);
  }
  push({ t: 'eof', text: 'end of input', pos: pos(i) });
  return tokens;
}

/** A unit right after a number (spaces allowed between, not a line break). */
function readUnit(source: string, from: number): { spelling: string; end: number } | null {
  let j = from;
  while (source[j] === ' ' || source[j] === '\t') j++;
  for (const spelling of UNIT_SPELLINGS) {
    if (!source.startsWith(spelling, j)) continue;
    const end = j + spelling.length;
    const after = source[end] ?? '';
    // A unit is a whole word: "5 min" is minutes, "5 minx" is not.
    if (isNameChar(after)) continue;
    return { spelling, end };
  }
  // "12 MPH", "50 v": a unit in the wrong case is more likely than a stray name.
  let k = j;
  while (k < source.length && (isNameChar(source[k]) || source[k] === '/')) k++;
  const word = source.slice(j, k);
  if (word) {
    const match = UNIT_SPELLINGS.find((u) => u.toLowerCase() === word.toLowerCase());
    if (match && match !== word) {
      const before = source.lastIndexOf('\n', j - 1);
      throw new RuleError('unit', `unknown unit '${word}': write '${match}'`, lineOf(source, j), j - before);
    }
  }
  return null;
}

function lineOf(source: string, at: number): number {
  let line = 1;
  for (let k = 0; k < at; k++) if (source[k] === '\n') line++;
  return line;
}
