/**
 * The size limits of a bond graph, checked before anything else reads it (parse.ts, the stored
 * working copy, the CLI) so that no file, saved state or share link can make the derivation, the
 * drawing or the editor take unbounded time or memory. Each refusal names the quantity, its value
 * and the limit, e.g. "the graph has 3,214 elements; the limit is 500 elements".
 *
 * Why these numbers (docs/bondgraph.md, "Limits"): a graph at every limit at once derives in well
 * under a second in the worker on a slow machine, and the page draws it without a main-thread task
 * over 200 ms. The road model, the largest graph the project ships, has 36 bonds; a textbook graph
 * rarely has 100 elements, so 500 leaves room for generated ladders without letting a file
 * freeze the page: drawing and laying out the graph is what the element count bounds on the page
 * (about 12 SVG nodes per element and bond), and the browser test measures it at the limit. The fill-in bound stops the one cost the element count cannot bound alone: a
 * graph whose equations couple everything to everything (the sparse elimination would go dense).
 */
import { BondGraphError } from './errors.ts';

export const BOND_GRAPH_LIMITS = {
  /** Characters of a graph file or stored working copy (the JSON text). */
  jsonChars: 1_000_000,
  elements: 500,
  bonds: 750,
  /** Named numbers on one element (a storage needs one; a source may add a "value"). */
  parametersPerElement: 8,
  /** Characters of an element id or a parameter name. */
  idChars: 64,
  /** Characters of an element's label (free text shown beside it). */
  labelChars: 200,
  /** Characters of the graph's name. */
  nameChars: 200,
  /** Characters of the graph's notes. */
  notesChars: 5_000,
  /** Entries of "outputs" (rows of C and D). */
  outputs: 200,
  /** Largest bond number (it is written into variable names: e999999). */
  bondNumber: 999_999,
  /** Largest |x| or |y| of a position, in grid units (the drawing is 125 px per unit). */
  position: 10_000,
  /** Non-zeros the sparse elimination may hold at once before it gives up (bounds its memory). */
  eliminationNonzeros: 2_000_000,
} as const;

export type BondGraphLimit = keyof typeof BOND_GRAPH_LIMITS;

const count = (n: number) => n.toLocaleString('en-US');

/** A refusal because of a limit: `limit` says which, for callers that react to it. */
export class BondGraphLimitError extends BondGraphError {
  override name = 'BondGraphLimitError';
  constructor(
    message: string,
    readonly limit: BondGraphLimit,
    subject?: string,
  ) {
    super(message, subject);
  }
}

/** "FILE: the graph has 3,214 elements; the limit is 1,000 elements" as a BondGraphLimitError. */
export function overLimit(where: string, what: string, value: number, unit: string, limit: BondGraphLimit, subject?: string): BondGraphLimitError {
  const max = BOND_GRAPH_LIMITS[limit];
  const u = unit ? ` ${unit}` : '';
  return new BondGraphLimitError(`${where}: ${what} ${count(value)}${u}; the limit is ${count(max)}${u}`, limit, subject);
}

/** Throws unless `text` is within the JSON size limit (checked before JSON.parse). */
export function checkJsonSize(text: string, where: string): void {
  if (text.length > BOND_GRAPH_LIMITS.jsonChars) throw overLimit(where, 'the file has', text.length, 'characters', 'jsonChars');
}

/**
 * The counts and lengths of a raw document (before parsing), so a huge file is refused before
 * any per-element work: elements, bonds, outputs, and the name and notes.
 */
export function checkDocumentCounts(doc: { elements?: unknown; bonds?: unknown; outputs?: unknown; name?: unknown; notes?: unknown }, where: string): void {
  const L = BOND_GRAPH_LIMITS;
  if (Array.isArray(doc.elements) && doc.elements.length > L.elements) throw overLimit(where, 'the graph has', doc.elements.length, 'elements', 'elements');
  if (Array.isArray(doc.bonds) && doc.bonds.length > L.bonds) throw overLimit(where, 'the graph has', doc.bonds.length, 'bonds', 'bonds');
  if (Array.isArray(doc.outputs) && doc.outputs.length > L.outputs) throw overLimit(where, 'the graph lists', doc.outputs.length, 'outputs', 'outputs');
  if (typeof doc.name === 'string' && doc.name.length > L.nameChars) throw overLimit(where, "the graph's name has", doc.name.length, 'characters', 'nameChars');
  if (typeof doc.notes === 'string' && doc.notes.length > L.notesChars) throw overLimit(where, "the graph's notes have", doc.notes.length, 'characters', 'notesChars');
}

/** An id for a message: long ones cut, so the refusal of a 5 MB id is not 5 MB long. */
export const shortText = (s: string, max = 24) => (s.length > max ? `${s.slice(0, max)}…` : s);

/** One element's id, label and parameters (before the element is parsed). */
export function checkElementSizes(raw: { id: string; label?: unknown; parameters?: unknown }, k: number, where: string): void {
  const L = BOND_GRAPH_LIMITS;
  if (raw.id.length > L.idChars) throw overLimit(where, `elements[${k}]: the id "${shortText(raw.id)}" has`, raw.id.length, 'characters', 'idChars', shortText(raw.id));
  if (typeof raw.label === 'string' && raw.label.length > L.labelChars) {
    throw overLimit(where, `element ${raw.id}: the label has`, raw.label.length, 'characters', 'labelChars', raw.id);
  }
  if (typeof raw.parameters === 'object' && raw.parameters !== null) {
    const names = Object.keys(raw.parameters);
    if (names.length > L.parametersPerElement) throw overLimit(where, `element ${raw.id} has`, names.length, 'parameters', 'parametersPerElement', raw.id);
    const long = names.find((n) => n.length > L.idChars);
    if (long !== undefined) throw overLimit(where, `element ${raw.id}: the parameter name "${shortText(long)}" has`, long.length, 'characters', 'idChars', raw.id);
  }
}
