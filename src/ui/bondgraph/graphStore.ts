/**
 * Where the panel's graphs come from: the shipped files in public/bondgraphs (fetched from the
 * app's own origin) and one edited graph kept in localStorage with the selection, so an edit
 * survives a reload. What is read back is shape-checked and held to the graph limits
 * (src/sim/bondgraph/limits.ts) before anything else reads it; anything unusable is dropped and
 * `dropped` says what and why, so a saved graph can never stop the page from starting.
 */
import { toEditable, type EditableDoc } from '../../sim/bondgraph/editableGraph.ts';
import { TEXTBOOK_CATALOGUE } from '../../sim/bondgraph/textbook/catalogue.ts';
import { BOND_GRAPH_LIMITS, BondGraphLimitError, checkDocumentCounts, checkElementSizes } from '../../sim/bondgraph/limits.ts';

export const SHIPPED_GRAPHS = [
  { id: 'fig4-15', label: 'Figure 4.15: the e-bike (the running plant)' },
  { id: 'fig4-16', label: 'Figure 4.16: regeneration (electrical side drawn charging)' },
  { id: 'fig4-11', label: 'Figure 4.11: DC motor' },
  { id: 'fig4-3', label: 'Figure 4.3: wheel on a slope' },
] as const;

/** The textbook graphs (src/sim/bondgraph/textbook), bundled rather than fetched, after the figures. */
export const TEXTBOOK_OPTIONS = TEXTBOOK_CATALOGUE.map((g) => ({ id: g.id, label: `Textbook: ${g.label}` }));

/** Built from the ride's settings (src/sim/bondgraph/roadGraph.ts), not fetched. */
export const ROAD = 'road';
export const ROAD_LABEL = 'Road model (elements on)';

export const EDITED = 'edited';
const KEY = 'ebike-bondgraph/1';

export interface StoredGraphs {
  selected: string;
  edited?: { basedOn: string; doc: EditableDoc };
}

export interface LoadedGraphs extends StoredGraphs {
  /** Why a saved edited graph was not restored, when one was there. */
  dropped?: string;
}

/** The stored text may exceed the graph's own JSON limit by the wrapper and the indentation. */
const MAX_STORED_CHARS = 2 * BOND_GRAPH_LIMITS.jsonChars;
const WHERE = 'the saved edited graph';

export async function fetchShipped(id: string): Promise<string> {
  const response = await fetch(`${import.meta.env.BASE_URL}bondgraphs/${id}.json`);
  if (!response.ok) throw new Error(`bond graph ${id}: HTTP ${response.status}`);
  return response.text();
}

const known = (id: unknown): id is string => typeof id === 'string' && (id === ROAD || [...SHIPPED_GRAPHS, ...TEXTBOOK_OPTIONS].some((g) => g.id === id));

export function loadStored(storage: Storage = localStorage): LoadedGraphs {
  const fallback: StoredGraphs = { selected: SHIPPED_GRAPHS[0].id };
  let text: string | null;
  try {
    text = storage.getItem(KEY);
  } catch {
    return fallback;
  }
  if (text === null) return fallback;
  if (text.length > MAX_STORED_CHARS) {
    return { ...fallback, dropped: `${WHERE} was dropped: it is ${text.length.toLocaleString('en-US')} characters; the limit is ${MAX_STORED_CHARS.toLocaleString('en-US')} characters` };
  }
  let raw: unknown;
  try {
    raw = JSON.parse(text);
  } catch {
    return { ...fallback, dropped: 'the saved bond-graph state was not valid JSON and was dropped' };
  }
  if (typeof raw !== 'object' || raw === null) return fallback;
  const r = raw as Record<string, unknown>;
  const e = r.edited as Record<string, unknown> | undefined;
  let dropped: string | undefined;
  let doc: EditableDoc | undefined;
  if (e && typeof e === 'object' && typeof e.doc === 'object' && e.doc !== null) {
    try {
      const d = e.doc as Record<string, unknown>;
      checkDocumentCounts(d, WHERE);
      if (Array.isArray(d.elements)) {
        d.elements.forEach((el: unknown, k) => {
          const x = el as Record<string, unknown> | null;
          if (x && typeof x.id === 'string') checkElementSizes({ id: x.id, label: x.label, parameters: x.parameters }, k, WHERE);
        });
      }
      doc = toEditable(d);
      if (!doc) dropped = `${WHERE} was not a graph document and was dropped`;
    } catch (err) {
      if (!(err instanceof BondGraphLimitError)) throw err;
      dropped = `${err.message}; it was dropped`;
    }
  }
  const edited = doc && known(e!.basedOn) ? { basedOn: e!.basedOn as string, doc } : undefined;
  const selected = r.selected === EDITED && edited ? EDITED : known(r.selected) ? r.selected : fallback.selected;
  return { selected, ...(edited ? { edited } : {}), ...(dropped ? { dropped } : {}) };
}

/** Forgets the edited graph (it could not be restored); the selection goes back to the default. */
export function dropStoredEdit(storage: Storage = localStorage): void {
  saveStored({ selected: SHIPPED_GRAPHS[0].id }, storage);
}

export function saveStored(s: StoredGraphs, storage: Storage = localStorage): void {
  try {
    storage.setItem(KEY, JSON.stringify(s));
  } catch {
    // A full or disabled storage only costs persistence; the graph on screen is unaffected.
  }
}
