/**
 * Plotly figures (data + layout, plain JSON) of a sweep, built the same way for the page
 * and for the report:
 * - lines: range, time, energy, Wh/mi and regenerated Wh against one input, one line per
 *   value of a second input (if chosen), stacked;
 * - heatmap and contour of one metric against two inputs (a grid); a random or Latin-hypercube
 *   sample, which has no grid, is drawn as markers coloured by the metric;
 * - the regeneration gain in % as its own map (or line, with one input).
 * Inputs not on an axis are held at `fixed` (their first value by default): a figure is a slice.
 * Every point carries its outcome index in customdata, for hover text and click-to-open.
 */
import type { SweepOutcome, SweepValue } from '../sweep/types.ts';
import { METRICS, metricInfo, type MetricKey } from '../scenarioSets/diffTable.ts';
import { drawnSeries, flatRange as flatRangeOf, flatValue, gainColourRange } from './flatValues.ts';
import { grid2d, inputValues, metricOf, REGEN_OFF_TEXT, regenGain, regenSwitch, slice, sortValues, varyingInputs } from './sweepTable.ts';

export type ChartKind = 'lines' | 'heatmap' | 'contour' | 'gain';
export const CHART_KINDS: readonly ChartKind[] = ['lines', 'heatmap', 'contour', 'gain'];

export interface ExploreView {
  chart: ChartKind;
  /** The map's colour and the gain's metric (lines show all five). */
  metric: MetricKey;
  x: string;
  /** The second axis of a map, or the input that makes one line per value. */
  y?: string;
  /** Values of the inputs on no axis. */
  fixed?: Record<string, SweepValue>;
}

export interface Figure {
  title: string;
  data: object[];
  layout: object;
}

/** The five metrics the lines show. */
export const LINE_METRICS: readonly MetricKey[] = ['distance_mi', 'time_s', 'energy_wh', 'wh_per_mi', 'regenerated_wh'];
/** Lines drawn per chart at most: beyond, the second input is better a map. */
export const MAX_LINES = 12;
const PALETTE = ['#0b5cad', '#c2410c', '#15803d', '#7c3aed', '#b45309', '#0e7490', '#be123c', '#4d7c0f', '#1e3a8a', '#a16207', '#334155', '#9d174d'];

const fmt = (v: SweepValue) => (typeof v === 'number' ? String(Number(v.toPrecision(6))) : v);

/** Up to this many cells an axis is ticked at its cells' values only; more are dense enough for Plotly's own ticks. */
const MAX_CELL_TICKS = 20;

/**
 * A heatmap's axis: a numeric one ticked at its cells' values. Plotly's own ticks fall between and
 * beyond the cells, which reach half a cell past the end values: cells at 0 and 6.7 m/s read as a
 * scale from −2 to 10, a speed limit no sweep had (and no setting allows).
 */
function cellAxis(title: string, values: readonly SweepValue[]): Record<string, unknown> {
  const axis = { title: { text: title } };
  if (values.length > MAX_CELL_TICKS || !values.every((v) => typeof v === 'number')) return axis;
  return { ...axis, tickmode: 'array', tickvals: [...values], ticktext: values.map(fmt) };
}

/** "name = value" lines of a point's inputs, for its hover text. */
export const inputsText = (inputs: Record<string, SweepValue>) => Object.entries(inputs).map(([k, v]) => `${k} = ${fmt(v)}`).join('<br>');

/** The slice's fixed values: the view's, else each off-axis input's first value. */
export function fixedInputs(outcomes: readonly SweepOutcome[], view: ExploreView): Record<string, SweepValue> {
  const axes = new Set([view.x, view.y]);
  const out: Record<string, SweepValue> = {};
  const gainInput = view.chart === 'gain' ? regenSwitch(outcomes)?.input : undefined;
  for (const [k, vs] of inputValues(outcomes)) {
    if (axes.has(k) || vs.length < 2) continue;
    // The gain's own on/off input is not held: the gain pairs its two values.
    if (k === gainInput) continue;
    out[k] = view.fixed?.[k] !== undefined && vs.includes(view.fixed[k]) ? view.fixed[k] : vs[0];
  }
  return out;
}

const isGrid = (outcomes: readonly SweepOutcome[], x: string, y: string) => {
  const v = inputValues(outcomes);
  return (v.get(x)?.length ?? 0) * (v.get(y)?.length ?? 0) <= 4 * outcomes.length;
};

function sliceTitle(fixed: Record<string, SweepValue>): string {
  const parts = Object.entries(fixed).map(([k, v]) => `${k} = ${fmt(v)}`);
  return parts.length ? ` (${parts.join(', ')})` : '';
}

function linesFigure(outcomes: readonly SweepOutcome[], view: ExploreView, fixed: Record<string, SweepValue>): Figure {
  const s = slice(outcomes, fixed);
  const groups = view.y ? sortValues(inputValues(s).get(view.y) ?? []).slice(0, MAX_LINES) : [undefined];
  const data: object[] = [];
  const ranges: ([number, number] | undefined)[] = [];
  LINE_METRICS.forEach((key, m) => {
    const info = metricInfo(key);
    const traces: { y: (number | null)[] }[] = [];
    groups.forEach((g, k) => {
      const pts = s.filter((o) => g === undefined || o.inputs[view.y!] === g).sort((a, b) => {
        const xa = a.inputs[view.x], xb = b.inputs[view.x];
        return typeof xa === 'number' && typeof xb === 'number' ? xa - xb : String(xa).localeCompare(String(xb));
      });
      const trace = {
        type: 'scatter',
        mode: 'lines+markers',
        name: g === undefined ? info.label : `${view.y} = ${fmt(g)}`,
        legendgroup: String(k),
        showlegend: m === 0 && g !== undefined,
        x: pts.map((o) => o.inputs[view.x]),
        y: pts.map((o) => {
          const v = metricOf(o, key);
          return v === null ? null : v * info.scale;
        }),
        customdata: pts.map((o) => o.index),
        text: pts.map((o) => inputsText(o.inputs)),
        hovertemplate: `${info.label}: %{y:.4g} ${info.unit}<br>%{text}<extra></extra>`,
        line: { color: PALETTE[k % PALETTE.length] },
        xaxis: 'x',
        yaxis: m === 0 ? 'y' : `y${m + 1}`,
      };
      traces.push(trace);
      data.push(trace);
    });
    // Values the same but for round-off (flatValues.ts) are one flat line, across every line of the panel.
    const drawn = drawnSeries(traces.flatMap((t) => t.y));
    let at = 0;
    for (const t of traces) t.y = drawn.values.slice(at, (at += t.y.length));
    ranges.push(drawn.range);
  });
  const n = LINE_METRICS.length;
  const gap = 0.03;
  const h = (1 - gap * (n - 1)) / n;
  const layout: Record<string, unknown> = {
    title: { text: `Against ${view.x}${sliceTitle(fixed)}`, font: { size: 14 } },
    margin: { l: 70, r: 20, t: 40, b: 45 },
    xaxis: { title: { text: view.x }, anchor: `y${n}` },
    legend: { orientation: 'h', y: -0.08 },
    hovermode: 'closest',
    height: 180 * n,
  };
  LINE_METRICS.forEach((key, m) => {
    const info = metricInfo(key);
    const top = 1 - m * (h + gap);
    // '.4~g': a metric that hardly varies reads 108, not 108.0000001.
    const range = ranges[m];
    layout[m === 0 ? 'yaxis' : `yaxis${m + 1}`] = { title: { text: `${info.label} (${info.unit})`, font: { size: 11 } }, domain: [top - h, top], tickformat: '.4~g', ...(range ? { range, autorange: false } : {}) };
  });
  return { title: `Range, time, energy, Wh/mi and regenerated Wh against ${view.x}`, data, layout };
}

function mapFigure(outcomes: readonly SweepOutcome[], view: ExploreView, fixed: Record<string, SweepValue>): Figure {
  const info = metricInfo(view.metric);
  const y = view.y!;
  const s = slice(outcomes, fixed);
  const value = (o: SweepOutcome) => {
    const v = metricOf(o, view.metric);
    return v === null ? null : v * info.scale;
  };
  const title = `${info.label} (${info.unit}) against ${view.x} and ${y}${sliceTitle(fixed)}`;
  const layout = { title: { text: title, font: { size: 14 } }, margin: { l: 70, r: 20, t: 40, b: 50 }, xaxis: { title: { text: view.x } }, yaxis: { title: { text: y } }, height: 460 };
  if (!isGrid(s, view.x, y)) {
    const ok = s.filter((o) => value(o) !== null);
    return {
      title,
      layout,
      data: [{
        type: 'scatter', mode: 'markers',
        x: ok.map((o) => o.inputs[view.x]), y: ok.map((o) => o.inputs[y]),
        marker: { color: ok.map(value), colorscale: 'Viridis', showscale: true, colorbar: { title: { text: info.unit } }, size: 9 },
        customdata: ok.map((o) => o.index), text: ok.map((o) => inputsText(o.inputs)),
        hovertemplate: `${info.label}: %{marker.color:.4g} ${info.unit}<br>%{text}<extra></extra>`,
      }],
    };
  }
  const g = grid2d(s, view.x, y, value);
  if (view.chart === 'heatmap') Object.assign(layout, { xaxis: cellAxis(view.x, g.xs), yaxis: cellAxis(y, g.ys) });
  // A metric the same at every cell but for round-off is one colour, not a scale stretched over the noise.
  const flat = flatValue(g.z.flat());
  if (flat !== undefined) g.z = g.z.map((row) => row.map((v) => (v === null ? null : flat)));
  const flatScale = flat === undefined ? {} : { zmin: flatRangeOf(flat)[0], zmax: flatRangeOf(flat)[1] };
  const byIndex = new Map(s.map((o) => [o.index, o]));
  const text = g.index.map((row) => row.map((k) => (k >= 0 ? inputsText(byIndex.get(k)!.inputs) : 'no run here')));
  return {
    title,
    layout,
    data: [{
      type: view.chart === 'contour' ? 'contour' : 'heatmap',
      x: g.xs, y: g.ys, z: g.z, customdata: g.index, text,
      colorscale: 'Viridis', colorbar: { title: { text: info.unit } }, ...flatScale,
      hovertemplate: `${info.label}: %{z:.4g} ${info.unit}<br>%{text}<extra></extra>`,
      ...(view.chart === 'contour' ? { contours: { showlabels: true }, connectgaps: false } : {}),
    }],
  };
}

function gainFigure(outcomes: readonly SweepOutcome[], view: ExploreView, fixed: Record<string, SweepValue>): Figure {
  const info = metricInfo(view.metric);
  const gain = regenGain(slice(outcomes, fixed), view.metric, info.nearZero / info.scale);
  const what = `regeneration gain in ${info.label} (%)`;
  if (!gain) {
    return { title: what, data: [], layout: { title: { text: `${what}: the sweep needs ${REGEN_OFF_TEXT}` }, height: 200 } };
  }
  const title = `${what}: ${gain.input} ≠ ${fmt(gain.off)} against ${gain.input} = ${fmt(gain.off)}${sliceTitle(fixed)}`;
  const pts = gain.points.map((p) => ({ index: p.index, inputs: p.inputs, ok: true as const, metrics: undefined as never, gain: p }));
  const text = (p: (typeof pts)[number]) =>
    `${inputsText(p.inputs)}<br>with: ${fmt(p.gain.with * info.scale)} ${info.unit}, without: ${fmt(p.gain.without * info.scale)} ${info.unit}` +
    (p.gain.gain_pct === null ? `<br>baseline under ${info.nearZero} ${info.unit}: no %` : '');
  // Several "on" values (strategies) each get their own line or map row via the y input.
  const y = view.y && view.y !== view.x ? view.y : undefined;
  if (!y) {
    const onValues = sortValues([...new Set(pts.map((p) => p.inputs[gain.input]))]);
    const data = onValues.map((on, k) => {
      const mine = pts.filter((p) => p.inputs[gain.input] === on).sort((a, b) => Number(a.inputs[view.x]) - Number(b.inputs[view.x]) || String(a.inputs[view.x]).localeCompare(String(b.inputs[view.x])));
      return {
        type: 'scatter', mode: 'lines+markers', name: `${gain.input} = ${fmt(on)}`,
        x: mine.map((p) => p.inputs[view.x]), y: mine.map((p) => p.gain.gain_pct),
        customdata: mine.map((p) => p.index), text: mine.map(text),
        hovertemplate: `gain: %{y:.3g} %<br>%{text}<extra></extra>`, line: { color: PALETTE[k % PALETTE.length] },
      };
    });
    // Every gain 0 % (the runs the same but for round-off): a flat line at 0 on a ±1 % axis, not an axis zoomed into nothing.
    const allZero = pts.length > 0 && pts.every((p) => p.gain.gain_pct === null || p.gain.gain_pct === 0);
    return { title, data, layout: { title: { text: title, font: { size: 13 } }, xaxis: { title: { text: view.x } }, yaxis: { title: { text: 'gain (%)' }, zeroline: true, ...(allZero ? { range: [-1, 1], autorange: false } : {}) }, height: 400, margin: { l: 70, r: 20, t: 40, b: 50 } } };
  }
  const on = [...new Set(pts.map((p) => p.inputs[gain.input]))];
  const chosen = pts.filter((p) => p.inputs[gain.input] === (y === gain.input ? p.inputs[gain.input] : on[0]));
  const fake = chosen.map((p) => ({ index: p.index, inputs: p.inputs, ok: true, metrics: {} } as unknown as SweepOutcome));
  const byIndex = new Map(chosen.map((p) => [p.index, p]));
  const g = grid2d(fake, view.x, y, (o) => byIndex.get(o.index)!.gain.gain_pct);
  const [zmin, zmax] = gainColourRange(g.z.flat());
  return {
    title,
    data: [{
      type: 'heatmap', x: g.xs, y: g.ys, z: g.z, customdata: g.index, zmin, zmax, colorscale: 'RdBu', reversescale: false,
      text: g.index.map((row) => row.map((k) => (k >= 0 ? text(byIndex.get(k)!) : 'no pair here'))),
      colorbar: { title: { text: '%' } }, hovertemplate: `gain: %{z:.3g} %<br>%{text}<extra></extra>`,
    }],
    layout: { title: { text: `${title}${y === gain.input ? '' : `, ${gain.input} = ${fmt(on[0])}`}`, font: { size: 13 } }, xaxis: cellAxis(view.x, g.xs), yaxis: cellAxis(y, g.ys), height: 460, margin: { l: 70, r: 20, t: 40, b: 50 } },
  };
}

export function sweepFigure(outcomes: readonly SweepOutcome[], view: ExploreView): Figure {
  const fixed = fixedInputs(outcomes, view);
  if (view.chart === 'lines') return linesFigure(outcomes, view, fixed);
  if (view.chart === 'gain') return gainFigure(outcomes, view, fixed);
  if (!view.y || view.y === view.x) {
    return { title: 'a map needs two inputs', data: [], layout: { title: { text: 'A heatmap or contour needs a second input: choose one for y.' }, height: 200 } };
  }
  return mapFigure(outcomes, view, fixed);
}

/** A sensible first view of a sweep: lines against its first varying input, or a map of range against its first two. */
export function defaultView(outcomes: readonly SweepOutcome[]): ExploreView {
  const vary = varyingInputs(outcomes);
  const numeric = vary.filter((k) => inputValues(outcomes).get(k)!.every((v) => typeof v === 'number'));
  const x = numeric[0] ?? vary[0] ?? 'index';
  const y = vary.find((k) => k !== x);
  return { chart: 'lines', metric: 'distance_mi', x, ...(y ? { y } : {}) };
}

export { METRICS };
