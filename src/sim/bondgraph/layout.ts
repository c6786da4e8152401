/**
 * Drawing geometry of a bond graph from the grid positions in its file: where each element's
 * glyph sits, where a bond leaves and meets the glyphs, the half-arrow at its "to" end (the
 * direction of positive power), the causal stroke across the end at the element that receives
 * effort, and where its number and live value go. Pure numbers in SVG user units (px), so the
 * renderer only places them and the geometry is testable without a DOM.
 */
import type { Bond, BondElement } from './types.ts';

export interface Point {
  x: number;
  y: number;
}

export interface LayoutOptions {
  /** Grid spacing: one unit of a file's position in px. */
  unitX_px: number;
  unitY_px: number;
  margin_px: number;
  /** Estimated advance of one glyph character (the renderer uses this font size). */
  charWidth_px: number;
  glyphHeight_px: number;
}

export const DEFAULT_LAYOUT: LayoutOptions = { unitX_px: 125, unitY_px: 105, margin_px: 60, charWidth_px: 8.4, glyphHeight_px: 24 };

/** Half-arrow barb length and spread, causal-stroke half length, gap between glyph and bond (px). */
const HARPOON_BACK_PX = 11;
const HARPOON_SIDE_PX = 7;
const STROKE_HALF_PX = 8;
const GAP_PX = 3;
/** Distance of the bond number and the live value from the bond's line (px). */
const LABEL_OFFSET_PX = 10;

export interface Box {
  center: Point;
  halfWidth_px: number;
  halfHeight_px: number;
}

export function elementBox(e: BondElement, glyph: string, opt: LayoutOptions = DEFAULT_LAYOUT): Box {
  return {
    center: { x: opt.margin_px + e.position.x * opt.unitX_px, y: opt.margin_px + e.position.y * opt.unitY_px },
    halfWidth_px: Math.max(opt.glyphHeight_px, glyph.length * opt.charWidth_px + 10) / 2,
    halfHeight_px: opt.glyphHeight_px / 2,
  };
}

/** The drawing's size: every glyph inside, with the margin around. */
export function canvasSize(boxes: Box[], opt: LayoutOptions = DEFAULT_LAYOUT): { width_px: number; height_px: number; minX_px: number; minY_px: number } {
  if (boxes.length === 0) return { width_px: 2 * opt.margin_px, height_px: 2 * opt.margin_px, minX_px: 0, minY_px: 0 };
  // A loop, not Math.min(...list): spreading thousands of arguments can overflow the stack.
  let minX = Infinity, minY = Infinity, maxX = -Infinity, maxY = -Infinity;
  for (const b of boxes) {
    minX = Math.min(minX, b.center.x - b.halfWidth_px);
    minY = Math.min(minY, b.center.y - b.halfHeight_px);
    maxX = Math.max(maxX, b.center.x + b.halfWidth_px);
    maxY = Math.max(maxY, b.center.y + b.halfHeight_px);
  }
  minX -= opt.margin_px;
  minY -= opt.margin_px;
  maxX += opt.margin_px;
  maxY += opt.margin_px;
  return { width_px: maxX - minX, height_px: maxY - minY, minX_px: minX, minY_px: minY };
}

/** Where the ray from the box's centre towards `toward` leaves the box. */
export function exitPoint(box: Box, toward: Point): Point {
  const dx = toward.x - box.center.x;
  const dy = toward.y - box.center.y;
  if (dx === 0 && dy === 0) return { ...box.center };
  const tx = dx === 0 ? Infinity : box.halfWidth_px / Math.abs(dx);
  const ty = dy === 0 ? Infinity : box.halfHeight_px / Math.abs(dy);
  const t = Math.min(tx, ty);
  return { x: box.center.x + dx * t, y: box.center.y + dy * t };
}

export interface BondGeometry {
  start: Point;
  end: Point;
  /** Unit vector from start to end (the half-arrow's direction). */
  dir: Point;
  /** Unit normal, on the side the half-arrow's barb is drawn. */
  normal: Point;
  /** The barb of the half-arrow: from the tip at `end` back and to the normal side. */
  harpoon: [Point, Point];
  mid: Point;
  /** Bond number, on the side away from the barb. */
  numberAt: Point;
  /** Live value, on the barb's side. */
  valueAt: Point;
  /** SVG text-anchor for the two labels, so text beside a vertical bond grows away from it. */
  numberAnchor: TextAnchor;
  valueAnchor: TextAnchor;
}

export type TextAnchor = 'start' | 'middle' | 'end';

/** Anchor for text placed at `side` (a unit vector) from a line. */
function anchorToward(side: Point): TextAnchor {
  if (Math.abs(side.x) < 0.5) return 'middle';
  return side.x < 0 ? 'end' : 'start';
}

/**
 * A bond from one box to the other. `offset_px` shifts it sideways so that several bonds between
 * the same two elements stay apart.
 */
export function bondGeometry(from: Box, to: Box, offset_px = 0): BondGeometry {
  const dx = to.center.x - from.center.x;
  const dy = to.center.y - from.center.y;
  const len = Math.hypot(dx, dy) || 1;
  const dir = { x: dx / len, y: dy / len };
  // Rotated −90° in screen coordinates: for a bond to the right the barb is above, as in fig. 4.15.
  const normal = { x: dir.y, y: -dir.x };
  const shift = (p: Point, k: number): Point => ({ x: p.x + normal.x * k, y: p.y + normal.y * k });
  const a = exitPoint(from, to.center);
  const b = exitPoint(to, from.center);
  const start = shift({ x: a.x + dir.x * GAP_PX, y: a.y + dir.y * GAP_PX }, offset_px);
  const end = shift({ x: b.x - dir.x * GAP_PX, y: b.y - dir.y * GAP_PX }, offset_px);
  const mid = { x: (start.x + end.x) / 2, y: (start.y + end.y) / 2 };
  const back = { x: end.x - dir.x * HARPOON_BACK_PX, y: end.y - dir.y * HARPOON_BACK_PX };
  return {
    start,
    end,
    dir,
    normal,
    harpoon: [end, shift(back, HARPOON_SIDE_PX)],
    mid,
    numberAt: shift(mid, -LABEL_OFFSET_PX),
    valueAt: shift(mid, LABEL_OFFSET_PX + 4),
    numberAnchor: anchorToward({ x: -normal.x, y: -normal.y }),
    valueAnchor: anchorToward(normal),
  };
}

/** The causal stroke: a short line across the bond at the end of the element that receives effort. */
export function causalStroke(g: BondGeometry, atEnd: boolean): [Point, Point] {
  const p = atEnd ? g.end : g.start;
  return [
    { x: p.x + g.normal.x * STROKE_HALF_PX, y: p.y + g.normal.y * STROKE_HALF_PX },
    { x: p.x - g.normal.x * STROKE_HALF_PX, y: p.y - g.normal.y * STROKE_HALF_PX },
  ];
}

/** Sideways offsets for bonds that join the same pair of elements: 0 for a single bond. */
export function parallelOffsets(bonds: Bond[], spacing_px = 10): Map<number, number> {
  const groups = new Map<string, Bond[]>();
  for (const b of bonds) {
    const key = [b.from, b.to].sort().join('\u0000');
    const list = groups.get(key);
    if (list) list.push(b);
    else groups.set(key, [b]);
  }
  const out = new Map<number, number>();
  for (const list of groups.values()) {
    list.forEach((b, i) => {
      // Offsets are along each bond's own normal, which flips with its direction.
      const sign = b.from < b.to ? 1 : -1;
      out.set(b.number, sign * (i - (list.length - 1) / 2) * spacing_px);
    });
  }
  return out;
}
