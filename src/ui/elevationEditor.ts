/**
 * Editing a route's elevation on its profile: round handles spaced evenly along
 * the route, dragged up or down with a mouse, pen or finger. A drag changes the
 * height at its handle and tapers to the neighbouring handles (dragElevation.ts),
 * so the edit lands at the handle that was pressed, whatever the route's points.
 *
 * The elevation axis spans at least 50 m (150 ft on an imperial page): on a flat
 * route Plotly's autorange would stretch centimetres of noise over the whole plot,
 * and there would be no room to drag a real hill into. While editing, a quarter of
 * the span is added above and below for the same reason.
 *
 * Pixels to data: Plotly's axes (p2l/l2p) count from the plot area's corner, which
 * sits _size.l, _size.t inside the plot's SVG.
 */
import { profileAt } from '../sim/elevation/dragElevation.ts';
import type { Profile } from './profileRows.ts';
import type { Units } from './unitSystem.ts';

export const MIN_SPAN_M = 50;
export const MIN_SPAN_FT = 150;
/** About this many handles along a route, at a round spacing. */
const HANDLES_TARGET = 30;
/** The height a handle can be dragged to: the importer's plausible range (docs/elevation.md). */
const LOWEST_M = -500;
const HIGHEST_M = 9000;

export interface ElevationEdit {
  left_m: number;
  at_m: number;
  right_m: number;
  /** Change at the handle (m): the new height minus the profile's there. */
  delta_m: number;
  elevation_m: number;
  /** The place in the page's units, for the route's note. */
  where: string;
}

/** The elevation axis range in the page's units: at least the minimum span, centred on the data. */
export function elevationAxisRange(shown: readonly number[], units: Units, editing = false): [number, number] | undefined {
  if (shown.length === 0) return undefined;
  let lo = Infinity, hi = -Infinity;
  for (const v of shown) {
    if (v < lo) lo = v;
    if (v > hi) hi = v;
  }
  const minSpan = units.elevationLabel === 'ft' ? MIN_SPAN_FT : MIN_SPAN_M;
  const span = Math.max(minSpan, (hi - lo) * 1.1);
  const pad = editing ? span / 4 : 0;
  const mid = (hi + lo) / 2;
  return [mid - span / 2 - pad, mid + span / 2 + pad];
}

/** A round spacing (1, 2 or 5 × 10ⁿ m, at least 20 m) giving about HANDLES_TARGET handles. */
export function handleSpacing_m(length_m: number): number {
  const raw = Math.max(20, length_m / HANDLES_TARGET);
  const decade = 10 ** Math.floor(Math.log10(raw));
  for (const m of [1, 2, 5, 10]) if (m * decade >= raw) return m * decade;
  return 10 * decade;
}

/** The profile's elevation at distance x (linear between rows; ends held). */
export const profileElevationAt = (profile: Profile, x_m: number): number => (profile.distance_m.length ? profileAt(profile, x_m) : 0);

/** Handle distances: 0, s, 2s, … and the end. */
export function handleDistances_m(profile: Profile): number[] {
  const n = profile.distance_m.length;
  if (n < 2) return [];
  const x0 = profile.distance_m[0];
  const x1 = profile.distance_m[n - 1];
  const s = handleSpacing_m(x1 - x0);
  const out: number[] = [];
  for (let x = x0; x < x1 - s / 4; x += s) out.push(x);
  out.push(x1);
  return out;
}

export function editAt(profile: Profile, handles_m: readonly number[], j: number, target_m: number, units: Units): ElevationEdit {
  const elevation_m = Math.min(HIGHEST_M, Math.max(LOWEST_M, target_m));
  const at_m = handles_m[j];
  return {
    left_m: handles_m[Math.max(0, j - 1)],
    at_m,
    right_m: handles_m[Math.min(handles_m.length - 1, j + 1)],
    delta_m: elevation_m - profileElevationAt(profile, at_m),
    elevation_m,
    where: `${units.distance(at_m).toFixed(2)} ${units.distanceLabel}`,
  };
}

type Axis = { l2p(v: number): number; p2l(px: number): number };
export type PlotGeometry = { _fullLayout?: { xaxis: Axis; yaxis: Axis; _size: { l: number; t: number } } };

/** The pointer's place in the plot area, in pixels from its top-left corner. */
export function plotAreaPoint(el: HTMLElement, e: { clientX: number; clientY: number }): { px: number; py: number } | undefined {
  const L = (el as unknown as PlotGeometry)._fullLayout;
  const svg = el.querySelector('svg.main-svg') ?? el;
  if (!L) return undefined;
  const box = svg.getBoundingClientRect();
  return { px: e.clientX - box.left - L._size.l, py: e.clientY - box.top - L._size.t };
}

/**
 * Pointer handling for the handles: a press within HIT_PX of a handle picks it, moves
 * follow the pointer (onMove, for the handle to be redrawn there), the release reports
 * the edit. Returns the function that removes the listeners.
 */
export function attachHandleDrag(
  el: HTMLElement,
  hooks: {
    handles(): { x_m: readonly number[]; h_m: readonly number[] };
    units(): Units;
    onMove(j: number, elevation_m: number): void;
    onRelease(j: number, elevation_m: number): void;
  },
): () => void {
  const HIT_PX = 16;
  let picked = -1;
  let pointer = -1;
  const heightAt = (e: PointerEvent): number | undefined => {
    const L = (el as unknown as PlotGeometry)._fullLayout;
    const p = plotAreaPoint(el, e);
    if (!L || !p) return undefined;
    return L.yaxis.p2l(p.py) / hooks.units().elevation(1);
  };
  const down = (e: PointerEvent) => {
    const L = (el as unknown as PlotGeometry)._fullLayout;
    const p = plotAreaPoint(el, e);
    if (!L || !p) return;
    const { x_m, h_m } = hooks.handles();
    const u = hooks.units();
    let best = HIT_PX;
    picked = -1;
    x_m.forEach((x, j) => {
      const d = Math.hypot(L.xaxis.l2p(u.distance(x)) - p.px, L.yaxis.l2p(u.elevation(h_m[j])) - p.py);
      if (d < best) {
        best = d;
        picked = j;
      }
    });
    if (picked < 0) return;
    pointer = e.pointerId;
    el.setPointerCapture?.(e.pointerId);
    e.preventDefault();
    e.stopPropagation();
  };
  const move = (e: PointerEvent) => {
    if (picked < 0 || e.pointerId !== pointer) return;
    const h = heightAt(e);
    if (h !== undefined) hooks.onMove(picked, h);
    e.preventDefault();
  };
  const up = (e: PointerEvent) => {
    if (picked < 0 || e.pointerId !== pointer) return;
    const j = picked;
    picked = -1;
    const h = heightAt(e);
    if (h !== undefined) hooks.onRelease(j, h);
  };
  el.addEventListener('pointerdown', down, true);
  el.addEventListener('pointermove', move, true);
  window.addEventListener('pointerup', up);
  // A finger must drag the handle, not scroll the page.
  el.style.touchAction = 'none';
  return () => {
    el.removeEventListener('pointerdown', down, true);
    el.removeEventListener('pointermove', move, true);
    window.removeEventListener('pointerup', up);
    el.style.touchAction = '';
  };
}
