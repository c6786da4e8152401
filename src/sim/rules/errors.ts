/**
 * The one error the rule and expression language throws: the problem in words and where it is
 * (1-based line and column of the source; 0:0 for a problem with no place, such as an input
 * missing at evaluation).
 */

export type RuleErrorKind =
  | 'syntax' // malformed source
  | 'name' // an unknown input or function, or a reach outside the inputs
  | 'type' // a number where a condition belongs, or the reverse
  | 'unit' // a speed compared with a voltage, or an unknown unit
  | 'limit' // source size, token count, rule count or nesting depth over its limit
  | 'budget' // evaluation ran past its step budget
  | 'value'; // evaluation met a value it cannot use (division by zero, a missing or non-finite input)

export class RuleError extends Error {
  readonly line: number;
  readonly column: number;
  readonly kind: RuleErrorKind;
  /** The message without its position. */
  readonly problem: string;

  constructor(kind: RuleErrorKind, problem: string, line: number, column: number) {
    super(line > 0 ? `${problem} at ${line}:${column}` : problem);
    this.name = 'RuleError';
    this.kind = kind;
    this.problem = problem;
    this.line = line;
    this.column = column;
  }
}

export interface SourcePos {
  readonly line: number;
  readonly column: number;
}
