/**
 * A self-contained HTML report of a sweep or a comparison: its charts, every input, the
 * model and its version, the data as CSV and JSON, with nothing fetched when it opens (the
 * Plotly bundle and the data are inline, so it opens offline, from a file, years later).
 *
 * Pure: text in, text out. Markup is escaped; inline JSON has `<`, U+2028 and U+2029
 * escaped so no value can close its script element; the bundle is refused if it holds a
 * `</script` (a bundle that did would cut the page short).
 */
import type { Figure } from './figures.ts';

export interface ReportModel {
  id: string;
  label: string;
  caveat: string;
  /** SHA-256 of the plant's wasm that computed the runs, hex. */
  wasm_sha256: string;
  /** package.json's version of the app. */
  app_version: string;
}

export interface ReportTable {
  title: string;
  header: string[];
  rows: string[][];
  note?: string;
}

export interface ReportInput {
  title: string;
  kind: 'sweep' | 'comparison';
  /** ISO time of generation. */
  generated_at: string;
  model: ReportModel;
  /** Every input: name → value text, in sections (the base ride, the sampling, each run). */
  inputs: { section: string; rows: [string, string][] }[];
  figures: Figure[];
  tables: ReportTable[];
  csv: string;
  json: string;
  /** The page link that reproduces the view, when there is one. */
  share_url?: string;
}

export const escapeHtml = (s: string): string =>
  s.replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;').replace(/"/g, '&quot;').replace(/'/g, '&#39;');

/** JSON safe inside a <script> element. */
export const scriptJson = (v: unknown): string =>
  JSON.stringify(v).replace(/</g, '\\u003c').replace(/\u2028/g, '\\u2028').replace(/\u2029/g, '\\u2029');

const STYLE = `
body{font-family:system-ui,sans-serif;color:#1b1f24;max-width:1100px;margin:0 auto;padding:1rem}
h1{font-size:1.35rem}h2{font-size:1.05rem;margin-top:1.6rem;border-bottom:1px solid #d6dbe2}
table{border-collapse:collapse;font-size:.85rem;font-variant-numeric:tabular-nums;margin:.4rem 0}
td,th{padding:.2rem .6rem;border-bottom:1px solid #e1e5ea;text-align:left;vertical-align:top}
.report-chart{width:100%;min-height:200px;margin:.6rem 0}.meta td:first-child{color:#4a5360}
button{font:inherit;margin:.2rem .3rem .2rem 0;padding:.25rem .5rem}.note{color:#4a5360;font-size:.82rem}
`;

function table(t: ReportTable, testid: string): string {
  const head = `<tr>${t.header.map((h) => `<th>${escapeHtml(h)}</th>`).join('')}</tr>`;
  const body = t.rows.map((r) => `<tr>${r.map((c) => `<td>${escapeHtml(c)}</td>`).join('')}</tr>`).join('');
  return `<h2>${escapeHtml(t.title)}</h2>${t.note ? `<p class="note">${escapeHtml(t.note)}</p>` : ''}<table data-testid="${testid}">${head}${body}</table>`;
}

/** The whole report; plotlyJs is the Plotly bundle's source, inlined. */
export function buildReportHtml(r: ReportInput, plotlyJs: string): string {
  if (/<\/script/i.test(plotlyJs)) throw new Error('the Plotly bundle contains "</script" and cannot be inlined');
  if (!/Plotly/.test(plotlyJs)) throw new Error('the given Plotly bundle does not define Plotly');
  const m = r.model;
  const meta: [string, string][] = [
    ['report of', r.kind === 'sweep' ? 'a sweep' : 'a comparison of runs'],
    ['generated', r.generated_at],
    ['model', `${m.id}: ${m.label}`],
    ['what the model leaves out', m.caveat],
    ['plant (wasm) SHA-256', m.wasm_sha256],
    ['simulator version', m.app_version],
  ];
  const charts = r.figures
    .map((f, k) => `<section><h2>${escapeHtml(f.title)}</h2><div class="report-chart" id="chart-${k}" data-chart="${k}"></div>
<button type="button" data-png="${k}">PNG</button><button type="button" data-svg="${k}">SVG</button></section>`)
    .join('\n');
  const inputs = r.inputs.map((s, k) => table({ title: `Inputs: ${s.section}`, header: ['input', 'value'], rows: s.rows }, `report-inputs-${k}`)).join('\n');
  const tables = r.tables.map((t, k) => table(t, `report-table-${k}`)).join('\n');
  const share = r.share_url ? `<p class="note">Reproduce this view in the simulator: <a href="${escapeHtml(r.share_url)}">${escapeHtml(r.share_url)}</a> (needs the app; this file does not).</p>` : '';
  return `<!doctype html>
<html lang="en"><head><meta charset="utf-8"><meta name="viewport" content="width=device-width, initial-scale=1">
<title>${escapeHtml(r.title)}</title><style>${STYLE}</style>
<script>${plotlyJs}</script>
</head><body>
<h1>${escapeHtml(r.title)}</h1>
<table class="meta" data-testid="report-meta">${meta.map(([k, v]) => `<tr><td>${escapeHtml(k)}</td><td>${escapeHtml(v)}</td></tr>`).join('')}</table>
${share}
<p><button type="button" id="dl-csv">Data as CSV</button><button type="button" id="dl-json">Data as JSON</button></p>
${charts}
${tables}
${inputs}
<script type="application/json" id="report-figures">${scriptJson(r.figures.map((f) => ({ data: f.data, layout: f.layout, title: f.title })))}</script>
<script type="application/json" id="report-csv">${scriptJson(r.csv)}</script>
<script type="application/json" id="report-json">${scriptJson(r.json)}</script>
<script>
(function () {
  var read = function (id) { return JSON.parse(document.getElementById(id).textContent); };
  var figures = read('report-figures');
  var save = function (name, type, text) {
    var a = document.createElement('a');
    a.href = URL.createObjectURL(new Blob([text], { type: type }));
    a.download = name; document.body.appendChild(a); a.click(); a.remove();
  };
  document.getElementById('dl-csv').onclick = function () { save('report-data.csv', 'text/csv', read('report-csv')); };
  document.getElementById('dl-json').onclick = function () { save('report-data.json', 'application/json', read('report-json')); };
  var rendered = 0;
  figures.forEach(function (f, k) {
    var el = document.getElementById('chart-' + k);
    Plotly.newPlot(el, f.data, f.layout, { displaylogo: false, responsive: true }).then(function () {
      el.setAttribute('data-rendered', 'true');
      rendered += 1;
      if (rendered === figures.length) document.body.setAttribute('data-charts-rendered', String(rendered));
    });
    var img = function (format) { Plotly.downloadImage(el, { format: format, filename: 'chart-' + (k + 1), width: 1100, height: (f.layout && f.layout.height) || 500 }); };
    document.querySelector('[data-png="' + k + '"]').onclick = function () { img('png'); };
    document.querySelector('[data-svg="' + k + '"]').onclick = function () { img('svg'); };
  });
  if (figures.length === 0) document.body.setAttribute('data-charts-rendered', '0');
})();
</script>
</body></html>
`;
}
