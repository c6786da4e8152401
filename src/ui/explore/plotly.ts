/**
 * The explorer's Plotly: the cartesian bundle (heatmap and contour besides scatter), loaded
 * the first time a chart is drawn, so an explorer nobody opens costs the page nothing.
 *
 * One copy serves both uses: the bundle ships once as a file of the app's own origin. The page
 * runs it as a classic script from that URL, which defines window.Plotly (an inline script would
 * break the Content-Security-Policy, script-src 'self': docs/security.md), and reports inline the
 * text fetched from the same URL. Importing the bundle as a module as well would ship it twice.
 */
import bundleUrl from 'plotly.js-cartesian-dist-min/plotly-cartesian.min.js?url';

type PlotlyModule = typeof import('plotly.js-cartesian-dist-min').default;

let plotly: Promise<PlotlyModule> | undefined;
let source: Promise<string> | undefined;

export function plotlySource(): Promise<string> {
  source ??= fetch(bundleUrl).then((r) => {
    if (!r.ok) throw new Error(`the Plotly bundle could not be read for the report (HTTP ${r.status})`);
    return r.text();
  });
  return source;
}

export function loadPlotly(): Promise<PlotlyModule> {
  plotly ??= new Promise<PlotlyModule>((resolve, reject) => {
    const w = window as unknown as { Plotly?: PlotlyModule & { newPlot?: unknown } };
    const before = w.Plotly;
    const script = document.createElement('script');
    script.src = bundleUrl;
    script.onload = () => {
      script.remove();
      const P = w.Plotly;
      if (!P || P === before || typeof P.newPlot !== 'function') reject(new Error('the Plotly bundle did not define window.Plotly'));
      else resolve(P);
    };
    script.onerror = () => {
      script.remove();
      reject(new Error('the Plotly bundle could not be loaded'));
    };
    document.head.append(script);
  });
  return plotly;
}

/** Runs fn with Plotly only if it is loaded already (disposing a chart never drawn loads nothing). */
export function withLoadedPlotly(fn: (P: PlotlyModule) => void): void {
  void plotly?.then(fn, () => undefined);
}

export const PLOT_CONFIG = { responsive: true, displaylogo: false, modeBarButtonsToRemove: ['select2d', 'lasso2d'] };
