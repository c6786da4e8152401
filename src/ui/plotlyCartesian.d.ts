// The cartesian Plotly bundle (the page's one Plotly: src/ui/plotly.ts) ships without types;
// these are the calls the views make.
declare module 'plotly.js-cartesian-dist-min' {
  type Datum = number | null;
  export interface PlotlyPoint { pointIndex?: number; pointNumber?: number | number[]; curveNumber: number; customdata?: unknown }
  export interface PlotlyHTMLElement extends HTMLElement {
    on(event: 'plotly_click' | 'plotly_hover' | 'plotly_unhover', handler: (e: { points: PlotlyPoint[] }) => void): void;
    removeAllListeners?(event: string): void;
  }
  export type ExplorerPlot = PlotlyHTMLElement;
  const Plotly: {
    newPlot(el: HTMLElement, data: object[], layout?: object, config?: object): Promise<PlotlyHTMLElement>;
    react(el: HTMLElement, data: object[], layout?: object, config?: object): Promise<PlotlyHTMLElement>;
    extendTraces(el: HTMLElement, update: { x: Datum[][]; y: Datum[][] }, indices: number[], maxPoints?: number): Promise<void>;
    relayout(el: HTMLElement, update: object): Promise<void>;
    restyle(el: HTMLElement, update: object, indices?: number[]): Promise<void>;
    Fx: { hover(el: HTMLElement, points: { curveNumber: number; pointNumber: number }[]): void; unhover(el: HTMLElement): void };
    purge(el: HTMLElement): void;
    toImage(el: HTMLElement, opts: { format: 'png' | 'svg'; width?: number; height?: number }): Promise<string>;
    downloadImage(el: HTMLElement, opts: { format: 'png' | 'svg'; filename: string; width?: number; height?: number }): Promise<string>;
  };
  export default Plotly;
}
