/**
 * The SVG drawing of a bond graph: element glyphs at their file positions, bonds with their
 * numbers and half-arrows, and the causal strokes that have been assigned so far. Geometry comes
 * from src/sim/bondgraph/layout.ts; this file only places it. Bonds and elements carry data
 * attributes (data-bond, data-element, data-stroke-at, data-derivative) that the live overlay
 * sets values on and tests read. It fits the panel's width and zooms and pans (zoomPan.ts; its
 * toolbar is `zoomBar`, placed by the panel).
 */
import { bondGeometry, canvasSize, causalStroke, elementBox, parallelOffsets, type BondGeometry, type Box } from '../../sim/bondgraph/layout.ts';
import { elementGlyph } from '../../sim/bondgraph/symbols.ts';
import type { Bond, BondElement } from '../../sim/bondgraph/types.ts';
import { s } from './dom.ts';
import { ZoomPan } from './zoomPan.ts';

export interface DrawnBond {
  bond: Bond;
  group: SVGGElement;
  line: SVGLineElement;
  value: SVGTextElement;
  arrow: SVGPathElement;
  title: SVGTitleElement;
  geometry: BondGeometry;
}

export interface Drawable {
  elements: BondElement[];
  bonds: Bond[];
}

/** Bonds and elements drawn per macrotask: about 10 ms of DOM building each on a slow machine. */
const SLICE = 120;

const pts = (list: { x: number; y: number }[]) => list.map((p) => `${p.x.toFixed(1)},${p.y.toFixed(1)}`).join(' ');

export class BondGraphSvg {
  readonly el: SVGSVGElement;
  readonly bonds = new Map<number, DrawnBond>();
  private readonly elements = new Map<string, SVGGElement>();
  private strokeAt = new Map<number, string>();
  private readonly zoomPan: ZoomPan;
  /** Zoom in, out, fit and pan buttons, for the keyboard and for anyone without a wheel. */
  readonly zoomBar: HTMLElement;

  constructor(private readonly onSelect: (elementId: string) => void) {
    this.el = s('svg', { class: 'bg-svg', 'data-testid': 'bg-svg', role: 'img' });
    this.zoomPan = new ZoomPan(this.el);
    this.zoomBar = this.zoomPan.toolbar;
  }

  /** Bumped by each render, so the slices of an older one stop. */
  private renderToken = 0;

  /**
   * Draws the graph, `SLICE` bonds and elements per macrotask so a large graph never holds the
   * main thread for long, off the page until it is complete (the previous drawing stays until
   * then); `done` runs once everything is drawn, just before it is attached (at once for a small
   * graph), so what it marks costs no second layout.
   */
  render(graph: Drawable, strokeAt: Map<number, string> | undefined, title: string, done?: () => void): void {
    const token = ++this.renderToken;
    const titleEl = s('title', {}, title);
    this.bonds.clear();
    this.elements.clear();
    this.strokeAt = strokeAt ?? new Map();
    const boxes = new Map<string, Box>(graph.elements.map((e) => [e.id, elementBox(e, elementGlyph(e))]));
    const size = canvasSize([...boxes.values()]);
    const show = () => {
      this.el.replaceChildren(titleEl, bondLayer, elementLayer);
      this.el.setAttribute('aria-label', title);
      this.zoomPan.setGraph({ x: Math.round(size.minX_px), y: Math.round(size.minY_px), width: Math.round(size.width_px), height: Math.round(size.height_px) });
      this.el.style.setProperty('--bg-width', `${size.width_px.toFixed(0)}px`);
    };
    const offsets = parallelOffsets(graph.bonds);
    const bondLayer = s('g', { class: 'bg-bonds' });
    const elementLayer = s('g', { class: 'bg-elements' });
    const sorted = [...graph.bonds].sort((x, y) => x.number - y.number);
    const drawBond = (b: Bond) => {
      const from = boxes.get(b.from);
      const to = boxes.get(b.to);
      if (!from || !to) return;
      const g = bondGeometry(from, to, offsets.get(b.number) ?? 0);
      const title = s('title', {}, `bond ${b.number}: ${b.from} → ${b.to}`);
      const line = s('line', { class: 'bg-bond-line', x1: g.start.x, y1: g.start.y, x2: g.end.x, y2: g.end.y });
      const group = s(
        'g',
        { class: 'bg-bond', 'data-bond': b.number, 'data-from': b.from, 'data-to': b.to, 'data-stroke-at': this.strokeAt.get(b.number) },
        title,
        s('line', { class: 'bg-halo', x1: g.start.x, y1: g.start.y, x2: g.end.x, y2: g.end.y }),
        line,
        s('polyline', { class: 'bg-harpoon', points: pts(g.harpoon) }),
        s('text', { class: 'bg-bond-number', x: g.numberAt.x, y: g.numberAt.y, 'text-anchor': g.numberAnchor }, String(b.number)),
      );
      const arrow = s('path', { class: 'bg-flow-arrow', d: '' });
      const value = s('text', { class: 'bg-bond-value', x: g.valueAt.x, y: g.valueAt.y, 'text-anchor': g.valueAnchor });
      group.append(arrow, value);
      bondLayer.append(group);
      this.bonds.set(b.number, { bond: b, group, line, value, arrow, title, geometry: g });
    };
    const drawElement = (e: BondElement) => {
      const box = boxes.get(e.id)!;
      const glyph = elementGlyph(e);
      const group = s(
        'g',
        { class: 'bg-element', 'data-element': e.id, 'data-type': e.type, tabindex: 0, role: 'button', 'aria-label': `${e.id}${e.label ? `: ${e.label}` : ''}` },
        s('title', {}, e.label ? `${e.id}: ${e.label}` : e.id),
        s('rect', {
          x: box.center.x - box.halfWidth_px,
          y: box.center.y - box.halfHeight_px,
          width: 2 * box.halfWidth_px,
          height: 2 * box.halfHeight_px,
          rx: 4,
        }),
        s('text', { x: box.center.x, y: box.center.y }, glyph),
        s('text', { class: 'bg-derivative-tag', x: box.center.x, y: box.center.y - box.halfHeight_px - 5 }, 'derivative'),
      );
      group.addEventListener('click', () => this.onSelect(e.id));
      group.addEventListener('keydown', (ev) => {
        if (ev.key === 'Enter' || ev.key === ' ') {
          ev.preventDefault();
          this.onSelect(e.id);
        }
      });
      elementLayer.append(group);
      this.elements.set(e.id, group);
    };
    const total = sorted.length + graph.elements.length;
    let next = 0;
    const slice = () => {
      if (token !== this.renderToken) return;
      const end = Math.min(total, next + SLICE);
      for (; next < end; next++) {
        if (next < sorted.length) drawBond(sorted[next]);
        else drawElement(graph.elements[next - sorted.length]);
      }
      if (next < total) {
        setTimeout(slice, 0);
        return;
      }
      // Strokes, marks and live values go on before the drawing is attached, complete: one layout
      // and paint of it, not one per slice or per mark.
      done?.();
      show();
      this.el.dataset.complete = 'true';
    };
    delete this.el.dataset.complete;
    slice();
  }

  /** Draws the strokes of `stroked` bonds, highlights `current`, marks the derivative storages. */
  showCausality(stroked: Set<number>, current: number | undefined, derivative: Set<string>): void {
    for (const [k, d] of this.bonds) {
      d.group.querySelector('.bg-causal-stroke')?.remove();
      d.group.classList.toggle('bg-current', k === current);
      const at = this.strokeAt.get(k);
      if (!stroked.has(k) || at === undefined) continue;
      const [p, q] = causalStroke(d.geometry, at === d.bond.to);
      d.group.insertBefore(s('line', { class: 'bg-causal-stroke', 'data-at': at, x1: p.x, y1: p.y, x2: q.x, y2: q.y }), d.arrow);
    }
    for (const [id, g] of this.elements) {
      if (derivative.has(id)) g.setAttribute('data-derivative', 'true');
      else g.removeAttribute('data-derivative');
    }
  }

  select(id: string | undefined): void {
    for (const [k, g] of this.elements) g.classList.toggle('bg-selected', k === id);
  }

  /** Marks the element or bond a problem is about ("R15", "bond 7"). */
  markProblem(subject: string | undefined): void {
    for (const [k, g] of this.elements) g.classList.toggle('bg-problem', k === subject);
    for (const [k, d] of this.bonds) d.group.classList.toggle('bg-problem', subject === `bond ${k}`);
  }
}
