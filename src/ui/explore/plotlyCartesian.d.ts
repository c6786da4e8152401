// The cartesian Plotly bundle (heatmap, contour) ships without types; these are the calls the explorer makes.
declare module 'plotly.js-cartesian-dist-min' {
  export interface PlotlyPoint { pointIndex?: number; pointNumber?: number | number[]; curveNumber: number; customdata?: unknown }
  export interface ExplorerPlot extends HTMLElement {
    on(event: 'plotly_click' | 'plotly_hover', handler: (e: { points: PlotlyPoint[] }) => void): void;
    removeAllListeners?(event: string): void;
  }
  const Plotly: {
    newPlot(el: HTMLElement, data: object[], layout?: object, config?: object): Promise<ExplorerPlot>;
    react(el: HTMLElement, data: object[], layout?: object, config?: object): Promise<ExplorerPlot>;
    purge(el: HTMLElement): void;
    toImage(el: HTMLElement, opts: { format: 'png' | 'svg'; width?: number; height?: number }): Promise<string>;
    downloadImage(el: HTMLElement, opts: { format: 'png' | 'svg'; filename: string; width?: number; height?: number }): Promise<string>;
  };
  export default Plotly;
}
