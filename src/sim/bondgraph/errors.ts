/**
 * The one error type of the bond-graph code: parsing and derivation report every problem as a
 * BondGraphError whose message names the file and the element or bond, so callers (the CLI, a
 * future editor) can show it as is and never have to catch anything else.
 */
export class BondGraphError extends Error {
  override name = 'BondGraphError';
  constructor(
    message: string,
    /** The element id or bond ("bond 7") the problem is about, when there is one. */
    readonly subject?: string,
  ) {
    super(message);
  }
}
