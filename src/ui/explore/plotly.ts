/**
 * The explorer's Plotly: the cartesian bundle (heatmap and contour besides scatter), loaded
 * the first time a chart is drawn, so an explorer nobody opens costs the page nothing; and the
 * same bundle's source text, for inlining in reports (loaded only when a report is made).
 */
type PlotlyModule = typeof import('plotly.js-cartesian-dist-min').default;

let plotly: Promise<PlotlyModule> | undefined;
let source: Promise<string> | undefined;

export function loadPlotly(): Promise<PlotlyModule> {
  plotly ??= import('plotly.js-cartesian-dist-min').then((m) => m.default);
  return plotly;
}

/** Runs fn with Plotly only if it is loaded already (disposing a chart never drawn loads nothing). */
export function withLoadedPlotly(fn: (P: PlotlyModule) => void): void {
  void plotly?.then(fn);
}

export function plotlySource(): Promise<string> {
  source ??= import('plotly.js-cartesian-dist-min/plotly-cartesian.min.js?raw').then((m) => m.default);
  return source;
}

export const PLOT_CONFIG = { responsive: true, displaylogo: false, modeBarButtonsToRemove: ['select2d', 'lasso2d'] };
