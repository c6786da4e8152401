/**
 * The road model's rider_state output as words, and the moments it changes: the
 * stops, walks and stalls the charts mark and the summary counts. The numbering is
 * road.c's (native/road.h documents it); the thesis variants always report 0.
 */
// road.c: RS_RIDE, RS_WALK, RS_STAND (at a stop sign), RS_HELD (the rider holds a stalled bike from rolling back).
export const RIDER_STATES = ['riding', 'walking', 'at a stop sign', 'stalled'] as const;

export const riderStateText = (v: number): string => RIDER_STATES[v] ?? `state ${v}`;

export interface RideEvent {
  time_s: number;
  distance_m: number;
  label: string;
  kind: 'change' | 'stop' | 'walk' | 'stall';
}

const KIND: Record<number, RideEvent['kind'] | undefined> = { 1: 'walk', 2: 'stop', 3: 'stall' };

/** Rows where the rider_state enters walking, a stop sign or a stall; `last` is the state before the first row. */
export function riderEvents(rows: { time_s: number; distance_m: number; rider_state: number }[], last: number): { events: RideEvent[]; last: number } {
  const events: RideEvent[] = [];
  for (const r of rows) {
    if (r.rider_state !== last) {
      const kind = KIND[r.rider_state];
      if (kind) events.push({ time_s: r.time_s, distance_m: r.distance_m, label: riderStateText(r.rider_state), kind });
      last = r.rider_state;
    }
  }
  return { events, last };
}
