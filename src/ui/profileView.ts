/**
 * Elevation and grade against distance (Plotly), with hover linked to the map, a
 * marker that follows the ride, and the stop signs and surfaces placed along it (a
 * click on the plot reports its distance, for placing them).
 */
import { Plotly, type PlotlyHTMLElement } from './plotly.ts';
import { drawnRows, type Profile } from './profileRows.ts';
import { attachHandleDrag, editAt, elevationAxisRange, handleDistances_m, plotAreaPoint, profileElevationAt, type ElevationEdit } from './elevationEditor.ts';
import type { Units } from './unitSystem.ts';

export type { Profile };

const CONFIG = { responsive: true, displaylogo: false };

/**
 * Each Plotly redraw takes tens of ms (hundreds on a loaded machine); run in the task
 * of whatever called it, a route change would chain the map, the profile, its features
 * and the charts' reset into one long task. Yielding first gives each its own.
 */
const nextTask = (): Promise<void> => new Promise((resolve) => setTimeout(resolve, 0));


export class ProfileView {
  private profile: Profile = { distance_m: [], elevation_m: [], grade_pct: [] };
  private ready: Promise<PlotlyHTMLElement>;
  /** The profile rows the traces show, in order: drawn point j is profile row rows[j]. */
  private rows: number[] = [];

  constructor(private readonly el: HTMLElement, private units: Units, onHover: (k: number) => void) {
    this.ready = Plotly.newPlot(el, [], this.layout(), CONFIG);
    void this.ready.then((plot) => {
      plot.on('plotly_hover', (e) => onHover(this.rows[e.points[0]?.pointIndex ?? -1] ?? -1));
      plot.on('plotly_unhover', () => onHover(-1));
    });
  }

  private layout(): object {
    const u = this.units;
    return {
      margin: { l: 50, r: 50, t: 10, b: 40 },
      showlegend: true,
      legend: { orientation: 'h', y: 1.12 },
      // Labels stay inside the margins: Plotly's default overflow check measures every label on every draw.
      xaxis: { title: { text: `distance (${u.distanceLabel})` }, ticklabeloverflow: 'allow' },
      yaxis: { title: { text: `elevation (${u.elevationLabel})` }, ticklabeloverflow: 'allow', ...this.yRange() },
      yaxis2: { title: { text: 'grade (%)' }, overlaying: 'y', side: 'right', zeroline: false, ticklabeloverflow: 'allow' },
      shapes: this.shapes(),
      annotations: this.featureLabels(),
      dragmode: this.dragOn ? false : 'zoom',
    };
  }

  /** Shown elevations (page units) of the drawn rows: the axis spans them, and at least MIN_SPAN. */
  private shownElevation: number[] = [];

  private yRange(): object {
    const range = elevationAxisRange(this.shownElevation, this.units, this.dragOn);
    return range ? { range, autorange: false } : { autorange: true };
  }

  /** The edit handles: distances (m) and the profile's elevation (m) there. */
  private handles: { x_m: number[]; h_m: number[] } = { x_m: [], h_m: [] };

  private handleTrace(): object {
    const u = this.units;
    return {
      x: this.handles.x_m.map((x) => u.distance(x)),
      y: this.handles.h_m.map((h) => u.elevation(h)),
      name: 'drag a handle up or down',
      type: 'scatter',
      mode: 'markers',
      hoverinfo: 'skip',
      marker: { size: 13, color: '#ffffff', line: { color: '#0b5cad', width: 2.5 } },
      visible: this.dragOn,
    };
  }

  async show(profile: Profile, units: Units): Promise<void> {
    this.profile = profile;
    this.units = units;
    await nextTask();
    if (this.profile !== profile) return; // a newer profile came meanwhile
    const rows = drawnRows(profile);
    this.rows = rows;
    const x = rows.map((k) => units.distance(profile.distance_m[k]));
    const y = rows.map((k) => units.elevation(profile.elevation_m[k]));
    this.shownElevation = y;
    const xs_m = handleDistances_m(profile);
    this.handles = { x_m: xs_m, h_m: xs_m.map((x_m) => profileElevationAt(profile, x_m)) };
    const t0 = performance.now();
    const drawn = Plotly.react(
      this.el,
      [
        { x, y, name: 'elevation', type: 'scatter', mode: 'lines', line: { color: '#0b5cad' } },
        { x, y: rows.map((k) => profile.grade_pct[k]), name: 'grade', type: 'scatter', mode: 'lines', yaxis: 'y2', line: { color: '#64748b', dash: 'dot', shape: 'hv' } },
        this.handleTrace(),
      ],
      this.layout(),
      CONFIG,
    );
    performance.measure('route:profile', { start: t0, end: performance.now() });
    await drawn;
    // And the caller's next redraw (the charts' reset) in a task of its own too.
    await nextTask();
  }

  private position_m: number | undefined;
  private features: { stops_m: number[]; surfaces: { from_m: number; label: string }[] } = { stops_m: [], surfaces: [] };

  private shapes(): object[] {
    const x = (m: number) => this.units.distance(m);
    const out: object[] = this.features.stops_m.map((m) => ({ type: 'line', xref: 'x', yref: 'paper', x0: x(m), x1: x(m), y0: 0, y1: 1, line: { color: '#dc2626', width: 1.5, dash: 'dash' } }));
    for (const s of this.features.surfaces) out.push({ type: 'line', xref: 'x', yref: 'paper', x0: x(s.from_m), x1: x(s.from_m), y0: 0, y1: 0.12, line: { color: '#a16207', width: 3 } });
    if (this.position_m !== undefined) out.push({ type: 'line', xref: 'x', yref: 'paper', x0: x(this.position_m), x1: x(this.position_m), y0: 0, y1: 1, line: { color: '#c2410c', width: 2 } });
    return out;
  }

  private featureLabels(): object[] {
    const x = (m: number) => this.units.distance(m);
    return [
      ...this.features.stops_m.map((m) => ({ x: x(m), xref: 'x', yref: 'paper', y: 1, yanchor: 'bottom', text: 'STOP', showarrow: false, font: { size: 9, color: '#dc2626' } })),
      ...this.features.surfaces.map((s) => ({ x: x(s.from_m), xref: 'x', yref: 'paper', y: 0.13, xanchor: 'left', yanchor: 'bottom', text: s.label, showarrow: false, font: { size: 9, color: '#a16207' } })),
    ];
  }

  /** A vertical line where the bike is. */
  async showPosition(distance_m: number | undefined): Promise<void> {
    this.position_m = distance_m;
    await nextTask();
    await Plotly.relayout(this.el, { shapes: this.shapes() });
  }

  /** Stop signs (dashed red lines) and where surfaces start (short brown ticks). */
  async showFeatures(stops_m: number[], surfaces: { from_m: number; label: string }[]): Promise<void> {
    this.features = { stops_m, surfaces };
    await this.ready;
    await nextTask();
    await Plotly.relayout(this.el, { shapes: this.shapes(), annotations: this.featureLabels() });
  }

  /** Reports the distance (m) under a click inside the plot area; not while editing elevations. */
  onPick(fn: (distance_m: number) => void): void {
    type Axis = { p2l(px: number): number; _length: number };
    this.el.addEventListener('click', (e) => {
      if (this.dragOn) return;
      const L = (this.el as unknown as { _fullLayout?: { xaxis: Axis; yaxis: Axis } })._fullLayout;
      const at = plotAreaPoint(this.el, e);
      if (!L || !at) return;
      const { px, py } = at;
      if (px < 0 || px > L.xaxis._length || py < 0 || py > L.yaxis._length) return;
      fn(L.xaxis.p2l(px) / this.units.distance(1));
    });
  }

  /**
   * Editing the elevation (the manual fallback): round handles appear along the
   * profile, a drag moves one up or down (it follows the pointer), and the release
   * reports the edit, placed at the handle, in metres (elevationEditor.ts). While
   * editing, Plotly's own drag (zoom) is off and the axis has room above and below.
   */
  enableDrag(on: boolean, onEdit: (edit: ElevationEdit) => void): void {
    this.dragHandler?.();
    this.dragHandler = undefined;
    this.dragOn = on;
    void this.ready.then(() => Plotly.relayout(this.el, { dragmode: on ? false : 'zoom', yaxis: { ...(this.layout() as { yaxis: object }).yaxis } })).then(() => Plotly.restyle(this.el, { visible: on }, [2]));
    if (!on) return;
    this.dragHandler = attachHandleDrag(this.el, {
      handles: () => this.handles,
      units: () => this.units,
      onMove: (j, elevation_m) => {
        const y = this.handles.h_m.map((h, i) => this.units.elevation(i === j ? elevation_m : h));
        void Plotly.restyle(this.el, { y: [y] }, [2]);
      },
      onRelease: (j, elevation_m) => onEdit(editAt(this.profile, this.handles.x_m, j, elevation_m, this.units)),
    });
  }

  private dragHandler?: () => void;
  private dragOn = false;

  get points(): Profile {
    return this.profile;
  }

  highlight(k: number): void {
    if (k < 0 || k >= this.profile.distance_m.length || this.rows.length === 0) return Plotly.Fx.unhover(this.el);
    // The drawn point nearest row k (rows is ascending).
    let lo = 0, hi = this.rows.length - 1;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (this.rows[mid] <= k) lo = mid;
      else hi = mid;
    }
    const j = Math.abs(this.rows[hi] - k) < Math.abs(this.rows[lo] - k) ? hi : lo;
    Plotly.Fx.hover(this.el, [{ curveNumber: 0, pointNumber: j }]);
  }
}
