/**
 * The step response as chapter VII plots it: the position ADC against time, the set
 * point, and the ±2 % band of the step that the settling time is measured against.
 * Only draws what the wasm loop returned (src/sim/actuatorLoop.ts).
 */
import { Plotly } from '../plotly.ts';
import type { StepSeries } from '../../sim/actuatorLoop.ts';

const CONFIG = { responsive: true, displaylogo: false };
/** The band the loop's settling time uses (native/actuatorLoop.h): 2 % of |to − from|. */
const BAND_FRACTION = 0.02;

export interface StepPlotInput {
  series: StepSeries;
  from_adc: number;
  to_adc: number;
  adcBits: number;
  settling_time_s: number;
  label: string;
}

export class StepPlot {
  constructor(private readonly el: HTMLElement) {}

  async show(p: StepPlotInput): Promise<void> {
    const { series } = p;
    const n = series.columns.length;
    const ct = series.columns.indexOf('time_s'), cy = series.columns.indexOf('adc');
    const time_s: number[] = [], adc: number[] = [];
    for (let r = 0; r < series.rows; r++) {
      time_s.push(series.data[r * n + ct]);
      adc.push(series.data[r * n + cy]);
    }
    const tEnd_s = time_s.length ? time_s[time_s.length - 1] : 1;
    const band_adc = BAND_FRACTION * Math.abs(p.to_adc - p.from_adc);
    const flat = (y: number, name: string, dash: string, color: string, show = true) => ({
      x: [0, tEnd_s], y: [y, y], name, type: 'scatter', mode: 'lines', line: { dash, color, width: 1 }, showlegend: show, hoverinfo: 'skip', legendgroup: name,
    });
    const data = [
      flat(p.to_adc + band_adc, '±2 % band', 'dot', '#9aa4b1'),
      flat(p.to_adc - band_adc, '±2 % band', 'dot', '#9aa4b1', false),
      flat(p.to_adc, `set point ${p.to_adc}`, 'dash', '#c2410c'),
      { x: time_s, y: adc, name: `position (${p.label})`, type: 'scatter', mode: 'lines', line: { color: '#0b5cad', width: 2, shape: 'hv' } },
    ];
    const layout = {
      margin: { l: 55, r: 10, t: 10, b: 40 },
      xaxis: { title: { text: 'time (s)' } },
      yaxis: { title: { text: `position (${p.adcBits}-bit ADC counts)` } },
      legend: { orientation: 'h', y: -0.22 },
      shapes: p.settling_time_s < tEnd_s ? [{ type: 'line', x0: p.settling_time_s, x1: p.settling_time_s, yref: 'paper', y0: 0, y1: 1, line: { color: '#15803d', width: 1, dash: 'dash' } }] : [],
      annotations: p.settling_time_s < tEnd_s
        ? [{ x: p.settling_time_s, yref: 'paper', y: 1, text: `settled ${p.settling_time_s.toFixed(2)} s`, showarrow: false, xanchor: 'left', yanchor: 'top', font: { size: 11, color: '#15803d' } }]
        : [],
    };
    await Plotly.react(this.el, data, layout, CONFIG);
  }
}
