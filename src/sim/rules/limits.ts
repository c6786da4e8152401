/**
 * Limits on what a rule or expression may cost. Parsing is linear in the source, so bounding the
 * source bounds the parse; the syntax tree has at most one node a token, and evaluation visits each
 * node at most once (there are no loops or user functions), so the step budget is never reached by a
 * program within these limits at the default budget: it is the hard stop for a caller that lowers
 * it, and for any construct added later.
 */

/** Longest source accepted, in UTF-16 code units (a screenful of rules is about 2 000). */
export const MAX_SOURCE_CHARS = 10_000;
/** Most tokens in one source. */
export const MAX_TOKENS = 2_000;
/** Most rules (non-empty lines) in one rule program. */
export const MAX_RULES = 100;
/** Deepest nesting of parentheses, function calls, `not` and unary signs. */
export const MAX_NESTING_DEPTH = 32;
/** Most arguments of one function call. */
export const MAX_CALL_ARGS = 8;
/** Steps (syntax-tree nodes visited) one evaluation may take unless the caller says otherwise. */
export const DEFAULT_STEP_BUDGET = 10_000;
