/**
 * The explorer's Plotly: the cartesian bundle (heatmap and contour besides scatter), loaded
 * the first time a chart is drawn, so an explorer nobody opens costs the page nothing.
 *
 * One copy serves both uses: the bundle's source text (a lazy chunk) is what reports inline,
 * and the page runs that same text as a classic script, which defines window.Plotly. Importing
 * the bundle as a module as well would ship it twice (about 450 kB gzipped more).
 */
type PlotlyModule = typeof import('plotly.js-cartesian-dist-min').default;

let plotly: Promise<PlotlyModule> | undefined;
let source: Promise<string> | undefined;

export function plotlySource(): Promise<string> {
  source ??= import('plotly.js-cartesian-dist-min/plotly-cartesian.min.js?raw').then((m) => m.default);
  return source;
}

export function loadPlotly(): Promise<PlotlyModule> {
  plotly ??= plotlySource().then((text) => {
    const w = window as unknown as { Plotly?: PlotlyModule & { newPlot?: unknown } };
    const before = w.Plotly;
    const script = document.createElement('script');
    script.textContent = text;
    document.head.append(script);
    script.remove();
    const P = w.Plotly;
    if (!P || P === before || typeof P.newPlot !== 'function') throw new Error('the Plotly bundle did not define window.Plotly');
    return P;
  });
  return plotly;
}

/** Runs fn with Plotly only if it is loaded already (disposing a chart never drawn loads nothing). */
export function withLoadedPlotly(fn: (P: PlotlyModule) => void): void {
  void plotly?.then(fn, () => undefined);
}

export const PLOT_CONFIG = { responsive: true, displaylogo: false, modeBarButtonsToRemove: ['select2d', 'lasso2d'] };
