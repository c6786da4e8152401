/**
 * A source's signal u(t) (types.ts SourceSignal) and the times where it is not smooth, which the
 * integrator must step to exactly: the step time, the ramp's start, a table's points. Tables are
 * searched by bisection, O(log points) a value; outside their range they hold the end values.
 */
import type { SourceSignal } from '../types.ts';

/** u(t); `left` asks for the limit from the left, for a step that ends on a discontinuity. */
export type Signal = (t: number, left?: boolean) => number;

/** A plant run's columns, for sources of kind "plant": times (s) and one array per output name. */
export interface PlantColumns {
  t_s: ArrayLike<number>;
  columns: Readonly<Record<string, ArrayLike<number>>>;
}

function tableSignal(ts: ArrayLike<number>, vs: ArrayLike<number>, hold: boolean, scale = 1): Signal {
  const n = ts.length;
  return (t, left) => {
    if (t < ts[0] || (t === ts[0] && left)) return scale * vs[0];
    if (t >= ts[n - 1]) return scale * vs[n - 1];
    let lo = 0, hi = n - 1;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (ts[mid] <= t) lo = mid;
      else hi = mid;
    }
    if (hold) return scale * (left && t === ts[lo] && lo > 0 ? vs[lo - 1] : vs[lo]);
    const w = (t - ts[lo]) / (ts[hi] - ts[lo]);
    return scale * (vs[lo] + w * (vs[hi] - vs[lo]));
  };
}

/** The signal and its breakpoints; throws an Error naming the missing plant column. */
export function compileSignal(s: SourceSignal, plant: PlantColumns | undefined): { signal: Signal; breaks: number[] } {
  switch (s.kind) {
    case 'constant':
      return { signal: () => s.value, breaks: [] };
    case 'step':
      return { signal: (t, left) => (t < s.at_s || (left && t === s.at_s) ? s.before : s.after), breaks: [s.at_s] };
    case 'ramp':
      return { signal: (t) => (t < s.at_s ? s.start : s.start + s.slope_per_s * (t - s.at_s)), breaks: [s.at_s] };
    case 'sine': {
      const w = 2 * Math.PI * s.frequency_hz;
      return { signal: (t) => (s.offset ?? 0) + s.amplitude * Math.sin(w * t + (s.phase_rad ?? 0)), breaks: [] };
    }
    case 'table':
      return { signal: tableSignal(s.t_s, s.values, s.interpolation === 'hold'), breaks: [...s.t_s] };
    case 'plant': {
      const col = plant?.columns[s.output];
      if (!plant || !col) throw new Error(`needs the plant output "${s.output}", and no plant run with it was given`);
      if (col.length !== plant.t_s.length || col.length === 0) throw new Error(`the plant output "${s.output}" has ${col.length} values for ${plant.t_s.length} times`);
      return { signal: tableSignal(plant.t_s, col, false, s.scale ?? 1), breaks: Array.from(plant.t_s) };
    }
  }
}
