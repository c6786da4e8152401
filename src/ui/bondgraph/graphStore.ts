/**
 * Where the panel's graphs come from: the shipped files in public/bondgraphs (fetched from the
 * app's own origin) and one edited graph kept in localStorage with the selection, so an edit
 * survives a reload. What is read back is shape-checked; anything unusable is dropped.
 */
import { toEditable, type EditableDoc } from '../../sim/bondgraph/editableGraph.ts';

export const SHIPPED_GRAPHS = [
  { id: 'fig4-15', label: 'Figure 4.15: the e-bike (the running plant)' },
  { id: 'fig4-16', label: 'Figure 4.16: regeneration (electrical side drawn charging)' },
  { id: 'fig4-11', label: 'Figure 4.11: DC motor' },
  { id: 'fig4-3', label: 'Figure 4.3: wheel on a slope' },
] as const;

/** Built from the ride's settings (src/sim/bondgraph/roadGraph.ts), not fetched. */
export const ROAD = 'road';
export const ROAD_LABEL = 'Road model (elements on)';

export const EDITED = 'edited';
const KEY = 'ebike-bondgraph/1';

export interface StoredGraphs {
  selected: string;
  edited?: { basedOn: string; doc: EditableDoc };
}

export async function fetchShipped(id: string): Promise<string> {
  const response = await fetch(`${import.meta.env.BASE_URL}bondgraphs/${id}.json`);
  if (!response.ok) throw new Error(`bond graph ${id}: HTTP ${response.status}`);
  return response.text();
}

const known = (id: unknown): id is string => typeof id === 'string' && (id === ROAD || SHIPPED_GRAPHS.some((g) => g.id === id));

export function loadStored(storage: Storage = localStorage): StoredGraphs {
  let raw: unknown;
  try {
    raw = JSON.parse(storage.getItem(KEY) ?? 'null');
  } catch {
    raw = null;
  }
  const fallback: StoredGraphs = { selected: SHIPPED_GRAPHS[0].id };
  if (typeof raw !== 'object' || raw === null) return fallback;
  const r = raw as Record<string, unknown>;
  const e = r.edited as Record<string, unknown> | undefined;
  const doc = e && typeof e === 'object' ? toEditable(e.doc) : undefined;
  const edited = doc && known(e!.basedOn) ? { basedOn: e!.basedOn as string, doc } : undefined;
  const selected = r.selected === EDITED && edited ? EDITED : known(r.selected) ? r.selected : fallback.selected;
  return { selected, ...(edited ? { edited } : {}) };
}

export function saveStored(s: StoredGraphs, storage: Storage = localStorage): void {
  try {
    storage.setItem(KEY, JSON.stringify(s));
  } catch {
    // A full or disabled storage only costs persistence; the graph on screen is unaffected.
  }
}
