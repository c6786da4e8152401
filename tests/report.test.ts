/**
 * The report's pure parts: CSV that reads back to the same doubles and quotes what must be
 * quoted; share links that survive a round trip and refuse tampered, newer or oversized
 * state by name; the sweep tables (slice, grid, regeneration gain) against hand-worked
 * values; and the HTML builder, whose output fetches nothing and lets no value out of its
 * element.
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { csvField, outcomesToCsv, outcomesToJson } from '../src/sim/report/csv.ts';
import { defaultView, fixedInputs, sweepFigure } from '../src/sim/report/figures.ts';
import { buildReportHtml, escapeHtml, scriptJson, type ReportInput } from '../src/sim/report/reportHtml.ts';
import { decodeShareState, encodeShareState, MAX_SHARED_POINTS, ShareLinkError, type ExploreShare } from '../src/sim/report/shareState.ts';
import { grid2d, metricOf, regenGain, slice, varyingInputs } from '../src/sim/report/sweepTable.ts';
import type { SweepMetrics, SweepOutcome, SweepSpec } from '../src/sim/sweep/types.ts';
import { mulberry32 } from '../src/sim/seededRandom.ts';

const metrics = (distance_mi: number, extra: Partial<SweepMetrics> = {}): SweepMetrics => ({
  distance_mi, time_s: 100 * distance_mi, energy_wh: 20 * distance_mi, wh_per_mi: 20, regenerated_wh: 1, final_voltage_v: 40, stop_reason: 'voltage-low', ...extra,
});
const ok = (index: number, inputs: Record<string, number | string>, m: SweepMetrics): SweepOutcome => ({ index, inputs, ok: true, metrics: m, summary: {} as never });

/** mass × strategy; range = 20 − mass/10, and regeneration adds 5 % on "always". */
const massStrategy: SweepOutcome[] = [];
for (const [i, mass] of [60, 80, 100].entries()) {
  for (const [j, strategy] of ['off', 'always'].entries()) {
    const base = 20 - mass / 10;
    massStrategy.push(ok(i * 2 + j, { rider_mass_kg: mass, strategy }, metrics(strategy === 'off' ? base : base * 1.05)));
  }
}

describe('CSV and JSON', () => {
  it('quote commas, quotes, line breaks and edge spaces, and nothing else', () => {
    expect(csvField('plain')).toBe('plain');
    expect(csvField('a,b')).toBe('"a,b"');
    expect(csvField('say "hi"')).toBe('"say ""hi"""');
    expect(csvField('two\nlines')).toBe('"two\nlines"');
    expect(csvField(' pad')).toBe('" pad"');
    expect(csvField(null)).toBe('');
    expect(csvField(Number.NaN)).toBe('');
  });

  it('write one row per outcome, failures with their reason, numbers that read back bit for bit', () => {
    const rnd = mulberry32(7);
    const values = Array.from({ length: 20 }, () => rnd() * 1e3 - 500);
    const outcomes: SweepOutcome[] = values.map((v, k) => ok(k, { gear_ratio: v, strategy: k % 2 ? 'off' : 'rule:a,b' }, metrics(v, { wh_per_mi: k === 3 ? null : v / 7 })));
    outcomes.push({ index: 20, inputs: { gear_ratio: 9, strategy: 'off' }, ok: false, error: 'gear_ratio: 9 is outside 1.2 to 4.6 "1"', field: 'gear_ratio' });
    const csv = outcomesToCsv(outcomes);
    const lines = csv.split('\r\n');
    expect(lines.at(-1)).toBe('');
    expect(lines[0]).toBe('index,gear_ratio,strategy,ok,distance_mi,time_s,energy_wh,wh_per_mi,regenerated_wh,final_voltage_v,stop_reason,error,error_field');
    expect(lines).toHaveLength(outcomes.length + 2);
    values.forEach((v, k) => {
      const cells = lines[k + 1].split(/,(?=(?:[^"]*"[^"]*")*[^"]*$)/);
      expect(Number(cells[1])).toBe(v);
      expect(Number(cells[4])).toBe(v);
      expect(cells[2]).toBe(k % 2 ? 'off' : '"rule:a,b"');
      expect(cells[7]).toBe(k === 3 ? '' : String(v / 7));
    });
    expect(lines[21]).toBe('20,9,off,false,,,,,,,,"gear_ratio: 9 is outside 1.2 to 4.6 ""1""",gear_ratio');
    const json = JSON.parse(outcomesToJson({ version: 1, base: {}, sampling: { kind: 'grid', axes: [] } }, outcomes));
    expect(json.outcomes).toHaveLength(21);
    expect(json.outcomes[0]).not.toHaveProperty('summary');
    expect(json.outcomes[20].error).toMatch(/outside/);
  });
});

const spec: SweepSpec = {
  version: 1,
  base: { scenario: 'thesis-s3-regen', model: 'thesis' },
  sampling: { kind: 'grid', axes: [{ name: 'rider_weight_n', values: [600, 700, 800] }, { name: 'drive_mode', values: ['battery', 'regen'] }] },
};
const share: ExploreShare = { v: 1, spec, view: { chart: 'gain', metric: 'distance_mi', x: 'rider_weight_n', fixed: { gear_ratio: 1.4 } } };
const raw = (o: unknown) => Buffer.from(JSON.stringify(o)).toString('base64url');
const refused = (param: string): string => {
  try {
    decodeShareState(param);
  } catch (e) {
    expect(e).toBeInstanceOf(ShareLinkError);
    return (e as Error).message;
  }
  throw new Error('accepted');
};

describe('share links', () => {
  it('round-trip the spec and the view', () => {
    const text = encodeShareState(share);
    expect(text).toMatch(/^[A-Za-z0-9_-]+$/);
    expect(decodeShareState(text)).toEqual(share);
    // A custom rule, and non-ASCII text, survive.
    const s2 = { ...share, spec: { ...spec, rules: { mine: 'grade < -1.5% and speed > 12 mph -> regen 8 A' } }, view: { ...share.view, fixed: { route: 'départ' } } };
    expect(decodeShareState(encodeShareState(s2))).toEqual(s2);
  });

  it('refuse cut, tampered, newer and oversized state, naming the problem', () => {
    const text = encodeShareState(share);
    expect(refused(text.slice(0, text.length - 7))).toMatch(/could not be read/);
    expect(refused('%%%')).toMatch(/not base64url/);
    expect(refused(raw({ ...share, v: 2 }))).toMatch(/newer version \(2\)/);
    expect(refused(raw({ ...share, view: { ...share.view, chart: 'pie' } }))).toMatch(/^view\.chart/);
    expect(refused(raw({ ...share, view: { ...share.view, metric: 'fun' } }))).toMatch(/^view\.metric/);
    expect(refused(raw({ ...share, view: { ...share.view, x: 'constructor' } }))).toMatch(/^view\.x/);
    expect(refused(raw({ ...share, spec: { ...spec, base: { scenario: 'nope' } } }))).toMatch(/spec\.base\.scenario/);
    expect(refused(raw({ ...share, spec: { ...spec, base: { settings: { gear_ratio: 99 } } } }))).toMatch(/gear_ratio: 99 is outside/);
    expect(refused(raw({ ...share, spec: { ...spec, sampling: { kind: 'grid', axes: [{ name: '__proto__', values: [1] }] } } }))).toMatch(/neither a plant setting/);
    const big = { kind: 'grid', axes: [{ name: 'rider_mass_kg', values: Array.from({ length: 200 }, (_, k) => k) }, { name: 'gear_ratio', values: Array.from({ length: 101 }, (_, k) => 1.2 + k / 100) }] };
    expect(refused(raw({ ...share, spec: { ...spec, sampling: big } }))).toContain(`at most ${MAX_SHARED_POINTS}`);
    expect(refused(raw({ ...share, spec: { ...spec, rules: { mine: 'constructor.x > 1 -> regen' } } }))).toMatch(/^spec\.rules\.mine: .* at 1:\d+$/);
    expect(refused(raw({ ...share, spec: { ...spec, sampling: { kind: 'lhs', ranges: [{ name: 'gear_ratio', lo: 2, hi: 1 }], count: 5, seed: 1 } } }))).toMatch(/lo ≤ hi/);
  });
});

describe('sweep tables', () => {
  it('find the varying inputs and slice through the rest', () => {
    const three = massStrategy.map((o) => ({ ...o, inputs: { ...o.inputs, preset: 'prototype' } }));
    expect(varyingInputs(three)).toEqual(['rider_mass_kg', 'strategy']);
    expect(slice(three, { strategy: 'off' }).map((o) => o.index)).toEqual([0, 2, 4]);
    expect(fixedInputs(three, { chart: 'lines', metric: 'distance_mi', x: 'rider_mass_kg' })).toEqual({ strategy: 'off' });
  });

  it('lay a grid out as z[y][x] with holes for failed points', () => {
    const withFail = massStrategy.map((o) => (o.index === 3 ? { index: 3, inputs: o.inputs, ok: false as const, error: 'x' } : o));
    const g = grid2d(withFail, 'rider_mass_kg', 'strategy', (o) => metricOf(o, 'distance_mi'));
    expect(g.xs).toEqual([60, 80, 100]);
    expect(g.ys).toEqual(['always', 'off']);
    expect(g.z[1]).toEqual([14, 12, 10]);
    expect(g.z[0][0]).toBeCloseTo(14.7, 12);
    expect(g.z[0][1]).toBeNull();
    expect(g.index).toEqual([[1, 3, 5], [0, 2, 4]]);
  });

  it('compute the regeneration gain against the same point without regeneration', () => {
    const gain = regenGain(massStrategy, 'distance_mi', 0.5)!;
    expect(gain.input).toBe('strategy');
    expect(gain.off).toBe('off');
    expect(gain.points.map((p) => [p.index, p.partner])).toEqual([[1, 0], [3, 2], [5, 4]]);
    for (const p of gain.points) expect(p.gain_pct).toBeCloseTo(5, 10);
    // By drive mode, and against a near-zero baseline no percentage.
    const modes = [ok(0, { drive_mode: 0 }, metrics(0.2)), ok(1, { drive_mode: 1 }, metrics(0.3))];
    const g2 = regenGain(modes, 'distance_mi', 0.5)!;
    expect(g2.input).toBe('drive_mode');
    expect(g2.points[0].gain_pct).toBeNull();
    expect(regenGain(massStrategy.filter((o) => o.inputs.strategy === 'always'), 'distance_mi', 0.5)).toBeUndefined();
  });

  it('draw each chart kind with every point indexed for hover and click', () => {
    const view = defaultView(massStrategy);
    expect(view).toEqual({ chart: 'lines', metric: 'distance_mi', x: 'rider_mass_kg', y: 'strategy' });
    const lines = sweepFigure(massStrategy, view);
    // Five metrics × two strategies.
    expect(lines.data).toHaveLength(10);
    const heat = sweepFigure(massStrategy, { ...view, chart: 'heatmap' }).data[0] as { type: string; z: number[][]; customdata: number[][] };
    expect(heat.type).toBe('heatmap');
    expect(heat.customdata).toEqual([[1, 3, 5], [0, 2, 4]]);
    // A heatmap's numeric axis is ticked at its cells only (Plotly's own ticks run half a cell past the ends, to 50 and 110 kg here); names stay Plotly's.
    const heatLayout = sweepFigure(massStrategy, { ...view, chart: 'heatmap' }).layout as { xaxis: { tickvals?: number[]; ticktext?: string[] }; yaxis: { tickvals?: unknown } };
    expect(heatLayout.xaxis).toMatchObject({ tickmode: 'array', tickvals: [60, 80, 100], ticktext: ['60', '80', '100'] });
    expect(heatLayout.yaxis.tickvals).toBeUndefined();
    expect((sweepFigure(massStrategy, { ...view, chart: 'contour' }).layout as { xaxis: { tickvals?: unknown } }).xaxis.tickvals).toBeUndefined();
    const gain = sweepFigure(massStrategy, { chart: 'gain', metric: 'distance_mi', x: 'rider_mass_kg' }).data as { y: number[]; customdata: number[] }[];
    expect(gain).toHaveLength(1);
    expect(gain[0].customdata).toEqual([1, 3, 5]);
    gain[0].y.forEach((y) => expect(y).toBeCloseTo(5, 10));
  });

  it('ticks a regeneration-gain map at its cells: the controller on (1) against rider speed limits 0 and 6.7 m/s, not a scale from −2 to 10 m/s', () => {
    const runs: SweepOutcome[] = [];
    for (const [k, [regen, limit]] of [[0, 0], [0, 6.7], [1, 0], [1, 6.7]].entries()) runs.push(ok(k, { ctrl_regen_on: regen, rider_speed_limit_mps: limit }, metrics(20 + k)));
    const fig = sweepFigure(runs, { chart: 'gain', metric: 'distance_mi', x: 'ctrl_regen_on', y: 'rider_speed_limit_mps' });
    const layout = fig.layout as { xaxis: { tickvals: number[] }; yaxis: { tickvals: number[]; ticktext: string[] } };
    expect(layout.xaxis.tickvals).toEqual([1]);
    expect(layout.yaxis).toMatchObject({ tickvals: [0, 6.7], ticktext: ['0', '6.7'] });
    // (20 + 2 − 20) / 20 and (20 + 3 − 21) / 21: each point against its partner without regeneration.
    const z = (fig.data[0] as { z: number[][] }).z;
    expect(z[0][0]).toBeCloseTo(10, 10);
    expect(z[1][0]).toBeCloseTo((2 / 21) * 100, 10);
  });
});

const report = (extra: Partial<ReportInput> = {}): ReportInput => ({
  title: 'Sweep </script><script>alert(1)</script>',
  kind: 'sweep',
  generated_at: '2026-12-16T09:00:00Z',
  model: { id: 'thesis', label: 'Thesis <b>', caveat: 'no drag', wasm_sha256: 'ab'.repeat(32), app_version: '0.1.0' },
  inputs: [{ section: 'base ride', rows: [['scenario', 'thesis-s3-regen'], ['note', '<img src=x onerror=alert(1)>']] }],
  figures: [sweepFigure(massStrategy, defaultView(massStrategy)), sweepFigure(massStrategy, { chart: 'heatmap', metric: 'distance_mi', x: 'rider_mass_kg', y: 'strategy' })],
  tables: [],
  csv: outcomesToCsv(massStrategy),
  json: '{"a":"</script>"}',
  ...extra,
});

describe('the report HTML', () => {
  const plotly = readFileSync('node_modules/plotly.js-cartesian-dist-min/plotly-cartesian.min.js', 'utf8');

  it('escapes markup and keeps inline JSON inside its element', () => {
    expect(escapeHtml('<a href="x">&\'')).toBe('&lt;a href=&quot;x&quot;&gt;&amp;&#39;');
    expect(scriptJson('</script>\u2028')).toBe('"\\u003c/script>\\u2028"');
    const html = buildReportHtml(report(), 'var Plotly = {};');
    // The builder's own script elements only: the bundle, three data blocks, the renderer.
    expect(html.match(/<\/script>/g)).toHaveLength(5);
    expect(html).not.toContain('<img src=x');
    expect(html).toContain('&lt;img src=x onerror=alert(1)&gt;');
    expect(html).toContain('Thesis &lt;b&gt;');
  });

  it('names the model, its wasm hash and version, and every input', () => {
    const html = buildReportHtml(report(), 'var Plotly = {};');
    expect(html).toContain('ab'.repeat(32));
    expect(html).toContain('0.1.0');
    expect(html).toContain('thesis-s3-regen');
    expect(html.match(/class="report-chart"/g)).toHaveLength(2);
  });

  it('fetches nothing: no src, href or url() to anywhere, with the real bundle inlined', () => {
    const html = buildReportHtml(report(), plotly);
    expect(html.length).toBeGreaterThan(plotly.length);
    expect(html).not.toMatch(/<script[^>]*\ssrc=/i);
    expect(html).not.toMatch(/<link[^>]*\shref=/i);
    expect(html.replace(plotly, '')).not.toMatch(/https?:\/\//);
  });

  it('refuses a bundle that would end its script element early', () => {
    expect(() => buildReportHtml(report(), 'var Plotly; "</script>"')).toThrow(/<\/script/);
    expect(() => buildReportHtml(report(), 'var x;')).toThrow(/does not define Plotly/);
  });
});

describe('the sweep form\'s value lists', () => {
  it('read ranges with both ends, rounded to the step, and lists of numbers and names', async () => {
    const { parseAxisValues, parseRange } = await import('../src/ui/explore/axisText.ts');
    expect(parseAxisValues('1.2:1.8:0.2')).toEqual([1.2, 1.4, 1.6, 1.8]);
    expect(parseAxisValues('50:120:5')).toHaveLength(15);
    expect(parseAxisValues('0.1:0.3:0.1')).toEqual([0.1, 0.2, 0.3]);
    expect(parseAxisValues('60, 80,100')).toEqual([60, 80, 100]);
    expect(parseAxisValues('off, descent:2%, keypad:0.5/1.5, rule:mine')).toEqual(['off', 'descent:2%', 'keypad:0.5/1.5', 'rule:mine']);
    expect(parseAxisValues('5:1:1')).toMatch(/backwards/);
    expect(parseAxisValues('1:5:0')).toMatch(/step .* above 0/);
    expect(parseAxisValues('0:1e9:1')).toMatch(/at most 10000/);
    expect(parseAxisValues('1,,2')).toMatch(/empty item/);
    expect(parseAxisValues('1, 1')).toMatch(/twice/);
    expect(parseAxisValues('a b')).toMatch(/neither a number nor a name/);
    expect(parseRange(' 50 : 120 ')).toEqual({ lo: 50, hi: 120 });
    expect(parseRange('120:50')).toMatch(/lo must not be above hi/);
  });
});
