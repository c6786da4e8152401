/**
 * The page's one Plotly: the cartesian bundle (heatmap and contour besides scatter, bar and
 * pie), for the dashboard's charts, the board's and the bond graph's as well as the explorer's.
 * index.html runs it as a deferred script ahead of the app's module (vite.config.ts, plotly-first),
 * so it is there when the app mounts; views draw through `Plotly` below, whose calls wait for the
 * bundle, in order, wherever it has not run yet (a page without that tag loads it on first use).
 *
 * One copy serves every use: the bundle ships once as a file of the app's own origin. The page
 * runs it as a classic script from that URL, which defines window.Plotly (an inline script would
 * break the Content-Security-Policy, script-src 'self': docs/security.md), and a report inlines
 * the text fetched from the same URL. Importing the bundle as a module as well would ship it
 * twice (the dashboard used to import the basic bundle as a module, beside the explorer's: 0.37 MB
 * of gzipped JavaScript shipped twice).
 */
import bundleUrl from 'plotly.js-cartesian-dist-min/plotly-cartesian.min.js?url';

export type PlotlyModule = typeof import('plotly.js-cartesian-dist-min').default;
export type { PlotlyHTMLElement } from 'plotly.js-cartesian-dist-min';

let plotly: Promise<PlotlyModule> | undefined;
let loaded: PlotlyModule | undefined;

/** Now if the bundle has run, else once it has (in call order: the promise's callbacks run in order). */
function whenLoaded<T>(call: (P: PlotlyModule) => Promise<T>): Promise<T> {
  return loaded ? call(loaded) : loadPlotly().then(call);
}

/** The calls the views make, each as Plotly's own once the bundle has run. */
export const Plotly: PlotlyModule = {
  newPlot: (...a) => whenLoaded((P) => P.newPlot(...a)),
  react: (...a) => whenLoaded((P) => P.react(...a)),
  extendTraces: (...a) => whenLoaded((P) => P.extendTraces(...a)),
  relayout: (...a) => whenLoaded((P) => P.relayout(...a)),
  restyle: (...a) => whenLoaded((P) => P.restyle(...a)),
  toImage: (...a) => whenLoaded((P) => P.toImage(...a)),
  downloadImage: (...a) => whenLoaded((P) => P.downloadImage(...a)),
  // A chart not drawn yet is purged after its queued draw; purging never starts a load (a chart
  // never drawn has nothing to purge), and hover exists only on drawn charts.
  purge: (el) => (loaded ? loaded.purge(el) : void plotly?.then((P) => P.purge(el), () => undefined)),
  Fx: {
    hover: (el, points) => loaded?.Fx.hover(el, points),
    unhover: (el) => loaded?.Fx.unhover(el),
  },
};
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
    // index.html runs the bundle ahead of the app (vite.config.ts, plotly-first): it is there.
    if (w.Plotly && typeof w.Plotly.newPlot === 'function') {
      loaded = w.Plotly;
      resolve(w.Plotly);
      return;
    }
    const before = w.Plotly;
    const script = document.createElement('script');
    script.src = bundleUrl;
    script.onload = () => {
      script.remove();
      const P = w.Plotly;
      if (!P || P === before || typeof P.newPlot !== 'function') reject(new Error('the Plotly bundle did not define window.Plotly'));
      else {
        loaded = P;
        resolve(P);
      }
    };
    script.onerror = () => {
      script.remove();
      reject(new Error('the Plotly bundle could not be loaded'));
    };
    document.head.append(script);
  });
  return plotly;
}

/**
 * Fits the drawn charts inside `container` to their boxes now, for a view just shown. A chart
 * drawn while its view was hidden measured no box and took Plotly's default 700 px width; Plotly's
 * own responsive resize runs 100 ms after the window's resize event, and until then a phone's
 * Board view was 717 px wide at 390 px. A chart still hidden (a closed <details>) keeps its size:
 * it has no box to fit yet.
 */
export function fitCharts(container: HTMLElement): void {
  if (!loaded) return;
  for (const el of container.querySelectorAll<HTMLElement>('.js-plotly-plot')) {
    const drawn_px = Number(el.querySelector('svg.main-svg')?.getAttribute('width'));
    const box_px = el.clientWidth;
    if (box_px > 0 && Number.isFinite(drawn_px) && Math.abs(drawn_px - box_px) >= 1) void loaded.relayout(el, { autosize: true });
  }
}

export const PLOT_CONFIG = { responsive: true, displaylogo: false, modeBarButtonsToRemove: ['select2d', 'lasso2d'] };
