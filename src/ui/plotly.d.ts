// The partial Plotly bundle ships without types; these are the calls the views make.
declare module 'plotly.js-basic-dist-min' {
  type Datum = number | null;
  export interface PlotlyHTMLElement extends HTMLElement {
    on(event: 'plotly_hover' | 'plotly_unhover', handler: (e: { points: { pointIndex: number; curveNumber: number }[] }) => void): void;
  }
  const Plotly: {
    newPlot(el: HTMLElement, data: object[], layout?: object, config?: object): Promise<PlotlyHTMLElement>;
    react(el: HTMLElement, data: object[], layout?: object, config?: object): Promise<PlotlyHTMLElement>;
    extendTraces(el: HTMLElement, update: { x: Datum[][]; y: Datum[][] }, indices: number[], maxPoints?: number): Promise<void>;
    relayout(el: HTMLElement, update: object): Promise<void>;
    restyle(el: HTMLElement, update: object, indices?: number[]): Promise<void>;
    Fx: { hover(el: HTMLElement, points: { curveNumber: number; pointNumber: number }[]): void; unhover(el: HTMLElement): void };
    purge(el: HTMLElement): void;
  };
  export default Plotly;
}
