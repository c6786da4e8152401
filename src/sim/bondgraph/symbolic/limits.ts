/**
 * The sizes the symbolic derivation accepts, apart from the derivation itself so the page can state
 * them without loading mathjs (which is only fetched when symbols or the analysis are opened).
 * Why these numbers: docs/bondgraph.md, "Symbolic equations and linear analysis".
 */
export const SYMBOLIC_LIMITS = {
  /** Elements of a graph written symbolically. */
  elements: 60,
  /** States (rows of A). */
  states: 10,
  /** Dependent storages solved by symbolic elimination. */
  dependentStorages: 6,
  /** Nodes of one coefficient before simplify; larger ones are not simplified (still exact). */
  simplifyNodes: 4000,
} as const;
