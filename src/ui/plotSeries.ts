/**
 * Speed (mph) and battery voltage (V) against time (min) on a canvas: a stand-in
 * until the Plotly live charts of the dashboard.
 */
import type { Series } from '../sim/plant.ts';
import { mpsToMph } from '../sim/units.ts';

export function plotSeries(canvas: HTMLCanvasElement, series: Series): void {
  const ctx = canvas.getContext('2d');
  if (!ctx || series.rows < 2) return;
  const n = series.columns.length;
  const col = (name: string) => series.columns.indexOf(name as never);
  const get = (r: number, c: number) => series.data[r * n + c];
  const [ct, cv, cu] = [col('time_s'), col('speed_mps'), col('voltage_v')];
  const W = canvas.width, H = canvas.height, pad = 44;
  const tMax = get(series.rows - 1, ct) / 60;
  let vMax = 1, uMin = Infinity, uMax = -Infinity;
  for (let r = 0; r < series.rows; r++) {
    vMax = Math.max(vMax, mpsToMph(Math.abs(get(r, cv))));
    uMin = Math.min(uMin, get(r, cu));
    uMax = Math.max(uMax, get(r, cu));
  }
  if (uMax - uMin < 1e-9) uMax = uMin + 1;
  ctx.clearRect(0, 0, W, H);
  ctx.font = '12px system-ui, sans-serif';
  ctx.strokeStyle = '#c9ced6';
  ctx.strokeRect(pad, 10, W - 2 * pad, H - pad - 10);
  const x = (t: number) => pad + ((W - 2 * pad) * t) / tMax;
  const line = (color: string, y: (r: number) => number) => {
    ctx.strokeStyle = color;
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    for (let r = 0; r < series.rows; r++) {
      const px = x(get(r, ct) / 60);
      if (r === 0) ctx.moveTo(px, y(r));
      else ctx.lineTo(px, y(r));
    }
    ctx.stroke();
  };
  const plotH = H - pad - 20;
  line('#0b5cad', (r) => 10 + plotH * (1 - mpsToMph(Math.abs(get(r, cv))) / vMax));
  line('#c2410c', (r) => 10 + plotH * (1 - (get(r, cu) - uMin) / (uMax - uMin)));
  ctx.fillStyle = '#1b1f24';
  ctx.fillText(`time (min), 0 – ${tMax.toFixed(0)}`, W / 2 - 50, H - 12);
  ctx.fillStyle = '#0b5cad';
  ctx.fillText(`speed 0 – ${vMax.toFixed(1)} mph`, pad + 6, 26);
  ctx.fillStyle = '#c2410c';
  ctx.fillText(`voltage ${uMin.toFixed(1)} – ${uMax.toFixed(1)} V`, pad + 6, 42);
}
