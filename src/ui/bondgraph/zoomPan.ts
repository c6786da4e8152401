/**
 * Zoom and pan of the bond-graph drawing by its viewBox. The drawing's box on the page keeps the
 * graph's aspect ratio and fits the panel's width (never wider than the graph's own size); zoom
 * shows a smaller part of the graph in that same box, from 1× (the whole graph, the default) to
 * MAX_ZOOM×, and pan moves that part, never past the graph's edges.
 *
 * Input: the wheel and a trackpad pinch (Chrome sends it as a ctrl-wheel) zoom about the pointer;
 * a drag pans (it starts after DRAG_START_PX, so a click still selects an element); two fingers
 * pinch and pan; the toolbar buttons and the keys + − 0 and the arrows (with the focus in the
 * drawing) do the same for a keyboard. At 1× a wheel turned outwards scrolls the page as usual.
 */
import { h } from './dom.ts';

export interface ViewBox {
  x: number;
  y: number;
  width: number;
  height: number;
}

export const MAX_ZOOM = 8;
const BUTTON_STEP = 1.5;
/** A pan button or arrow key moves a fifth of what is on screen. */
const PAN_STEP = 0.2;
const DRAG_START_PX = 4;
/** Zoom per pixel of wheel travel: about 1.16× per notch of 100 px. */
const WHEEL_RATE = 0.0015;

/** The part of `full` shown at `zoom` about (cx, cy), clamped inside `full`. */
export function zoomedBox(full: ViewBox, view: ViewBox, factor: number, cx: number, cy: number): ViewBox {
  const zoom = Math.min(MAX_ZOOM, Math.max(1, (full.width / view.width) * factor));
  const width = full.width / zoom, height = full.height / zoom;
  // The graph point under (cx, cy) stays under it.
  const x = cx - ((cx - view.x) * width) / view.width;
  const y = cy - ((cy - view.y) * height) / view.height;
  return clampBox(full, { x, y, width, height });
}

export function clampBox(full: ViewBox, v: ViewBox): ViewBox {
  return {
    x: Math.min(full.x + full.width - v.width, Math.max(full.x, v.x)),
    y: Math.min(full.y + full.height - v.height, Math.max(full.y, v.y)),
    width: v.width,
    height: v.height,
  };
}

export class ZoomPan {
  readonly toolbar: HTMLElement;
  private full: ViewBox | undefined;
  private view: ViewBox | undefined;
  private readonly pointers = new Map<number, { x: number; y: number }>();
  private drag: { id: number; x: number; y: number; moved: boolean } | undefined;
  private pinch: { distance: number } | undefined;
  private readonly zoomText: HTMLOutputElement;

  constructor(private readonly svg: SVGSVGElement) {
    const button = (testid: string, text: string, label: string, go: () => void) => {
      const b = h('button', { type: 'button', class: 'secondary small', 'data-testid': testid, 'aria-label': label, title: label, text });
      b.addEventListener('click', go);
      return b;
    };
    this.zoomText = h('output', { class: 'bg-zoom-level', 'data-testid': 'bg-zoom-level', 'aria-live': 'polite', text: '1×' });
    this.toolbar = h('div', { class: 'bg-zoom', role: 'toolbar', 'aria-label': 'Zoom and pan the drawing' },
      button('bg-zoom-in', '+', 'Zoom in', () => this.zoomBy(BUTTON_STEP)),
      button('bg-zoom-out', '−', 'Zoom out', () => this.zoomBy(1 / BUTTON_STEP)),
      button('bg-zoom-fit', 'Fit width', 'Show the whole graph, fitting the width', () => this.fit()),
      button('bg-pan-left', '←', 'Pan left', () => this.panBy(-PAN_STEP, 0)),
      button('bg-pan-up', '↑', 'Pan up', () => this.panBy(0, -PAN_STEP)),
      button('bg-pan-down', '↓', 'Pan down', () => this.panBy(0, PAN_STEP)),
      button('bg-pan-right', '→', 'Pan right', () => this.panBy(PAN_STEP, 0)),
      this.zoomText);
    svg.addEventListener('wheel', (e) => this.onWheel(e), { passive: false });
    svg.addEventListener('pointerdown', (e) => this.onDown(e));
    svg.addEventListener('pointermove', (e) => this.onMove(e));
    svg.addEventListener('pointerup', (e) => this.onUp(e));
    svg.addEventListener('pointercancel', (e) => this.onUp(e));
    // A drag that panned is not a click on the element it started on.
    svg.addEventListener('click', (e) => {
      if (this.suppressClick) {
        this.suppressClick = false;
        e.stopPropagation();
        e.preventDefault();
      }
    }, true);
    svg.addEventListener('keydown', (e) => this.onKey(e));
  }

  private suppressClick = false;

  /** A newly drawn graph: the same box keeps the zoom, another one starts at the whole graph. */
  setGraph(full: ViewBox): void {
    const same = this.full && ['x', 'y', 'width', 'height'].every((k) => this.full![k as keyof ViewBox] === full[k as keyof ViewBox]);
    this.full = full;
    if (!same || !this.view) this.view = { ...full };
    this.apply();
  }

  get zoom(): number {
    return this.full && this.view ? this.full.width / this.view.width : 1;
  }

  fit(): void {
    if (!this.full) return;
    this.view = { ...this.full };
    this.apply();
  }

  zoomBy(factor: number, cx?: number, cy?: number): boolean {
    if (!this.full || !this.view) return false;
    const before = this.view;
    this.view = zoomedBox(this.full, before, factor, cx ?? before.x + before.width / 2, cy ?? before.y + before.height / 2);
    this.apply();
    return this.view.width !== before.width;
  }

  /** Moves by fractions of what is on screen. */
  panBy(fx: number, fy: number): void {
    if (!this.full || !this.view) return;
    this.view = clampBox(this.full, { ...this.view, x: this.view.x + fx * this.view.width, y: this.view.y + fy * this.view.height });
    this.apply();
  }

  private apply(): void {
    const v = this.view;
    if (!v) return;
    this.svg.setAttribute('viewBox', `${v.x.toFixed(1)} ${v.y.toFixed(1)} ${v.width.toFixed(1)} ${v.height.toFixed(1)}`);
    const zoom = this.zoom;
    this.svg.dataset.zoom = zoom.toFixed(3);
    this.zoomText.textContent = `${zoom < 10 ? zoom.toFixed(1).replace(/\.0$/, '') : zoom.toFixed(0)}×`;
    this.svg.classList.toggle('bg-zoomed', zoom > 1);
  }

  /** A point on the page in the graph's coordinates. */
  private toGraph(clientX: number, clientY: number): { x: number; y: number } {
    const r = this.svg.getBoundingClientRect();
    const v = this.view!;
    return { x: v.x + ((clientX - r.left) / Math.max(1, r.width)) * v.width, y: v.y + ((clientY - r.top) / Math.max(1, r.height)) * v.height };
  }

  private onWheel(e: WheelEvent): void {
    if (!this.view || e.deltaY === 0) return;
    const p = this.toGraph(e.clientX, e.clientY);
    const pixels = e.deltaMode === 1 ? e.deltaY * 16 : e.deltaMode === 2 ? e.deltaY * 400 : e.deltaY;
    // Only a wheel that zoomed is kept from the page: at 1× an outward turn scrolls on.
    if (this.zoomBy(Math.exp(-pixels * WHEEL_RATE * (e.ctrlKey ? 4 : 1)), p.x, p.y)) e.preventDefault();
  }

  private onDown(e: PointerEvent): void {
    if (!this.view || (e.pointerType === 'mouse' && e.button !== 0)) return;
    this.pointers.set(e.pointerId, { x: e.clientX, y: e.clientY });
    if (this.pointers.size === 1) this.drag = { id: e.pointerId, x: e.clientX, y: e.clientY, moved: false };
    else if (this.pointers.size === 2) {
      const [a, b] = [...this.pointers.values()];
      this.pinch = { distance: Math.hypot(a.x - b.x, a.y - b.y) };
      this.drag = undefined;
    }
  }

  private onMove(e: PointerEvent): void {
    const last = this.pointers.get(e.pointerId);
    if (!last || !this.view) return;
    this.pointers.set(e.pointerId, { x: e.clientX, y: e.clientY });
    if (this.pinch && this.pointers.size === 2) {
      const [a, b] = [...this.pointers.values()];
      const distance = Math.hypot(a.x - b.x, a.y - b.y);
      const mid = this.toGraph((a.x + b.x) / 2, (a.y + b.y) / 2);
      if (this.pinch.distance > 0) this.zoomBy(distance / this.pinch.distance, mid.x, mid.y);
      this.pinch.distance = distance;
      return;
    }
    const d = this.drag;
    if (!d || d.id !== e.pointerId) return;
    if (!d.moved && Math.hypot(e.clientX - d.x, e.clientY - d.y) < DRAG_START_PX) return;
    if (!d.moved) {
      d.moved = true;
      this.svg.setPointerCapture(e.pointerId);
      this.svg.classList.add('bg-panning');
    }
    const r = this.svg.getBoundingClientRect();
    this.panBy(-(e.clientX - last.x) / Math.max(1, r.width), -(e.clientY - last.y) / Math.max(1, r.height));
  }

  private onUp(e: PointerEvent): void {
    this.pointers.delete(e.pointerId);
    if (this.pointers.size < 2) this.pinch = undefined;
    if (this.drag?.id === e.pointerId) {
      if (this.drag.moved) {
        this.suppressClick = e.type === 'pointerup';
        // The click (if any) comes in this same task; after it, clicks select again.
        setTimeout(() => (this.suppressClick = false));
        this.svg.classList.remove('bg-panning');
      }
      this.drag = undefined;
    }
  }

  private onKey(e: KeyboardEvent): void {
    const go: Record<string, () => void> = {
      '+': () => this.zoomBy(BUTTON_STEP),
      '=': () => this.zoomBy(BUTTON_STEP),
      '-': () => this.zoomBy(1 / BUTTON_STEP),
      '0': () => this.fit(),
      ArrowLeft: () => this.panBy(-PAN_STEP, 0),
      ArrowRight: () => this.panBy(PAN_STEP, 0),
      ArrowUp: () => this.panBy(0, -PAN_STEP),
      ArrowDown: () => this.panBy(0, PAN_STEP),
    };
    const f = go[e.key];
    // Arrows scroll the page as usual until there is something to pan.
    if (!f || e.altKey || e.ctrlKey || e.metaKey || (e.key.startsWith('Arrow') && this.zoom <= 1)) return;
    e.preventDefault();
    f();
  }
}
