/**
 * The sweep pool in Chromium, offline (src/sim/sweep/browserPool.ts: module Workers, roads
 * fetched from the app): its outcomes equal Node's single-thread runs bit for bit, bad points
 * fail with their reason, and cancel terminates every Worker at once, done settling within 200 ms.
 */
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { nodeRoads } from '../../src/sim/sweep/nodePool.ts';
import { planSweep } from '../../src/sim/sweep/plan.ts';
import { runSweepPoint } from '../../src/sim/sweep/runPoint.ts';
import type { SweepOutcome, SweepRoads, SweepSpec } from '../../src/sim/sweep/types.ts';
import { core } from '../helpers.ts';
import { browserTestsEnabled, startBrowserHarness, type BrowserHarness } from './harness.ts';

/** Counts Workers made and terminated, so the test sees that cancel ends every one. */
const COUNT_WORKERS = `
  (() => {
    const W = window.Worker;
    window.__workers = { made: 0, terminated: 0 };
    window.Worker = class extends W {
      constructor(...a) { super(...a); window.__workers.made++; }
      terminate() { window.__workers.terminated++; super.terminate(); }
    };
  })();
`;

async function sweepInPage(page: Page, spec: SweepSpec, cancelAfter?: number, roads?: SweepRoads) {
  return page.evaluate(
    async ({ spec, cancelAfter, roads }) => {
      const { startSweep } = (window as unknown as { __pool: typeof import('../../src/sim/sweep/browserPool.ts') }).__pool;
      let results = 0;
      let afterCancel = 0;
      let cancelledAt = 0;
      const handle = startSweep(spec, {
        ...(roads ? { roads } : {}),
        onResult: () => {
          results++;
          if (cancelledAt) afterCancel++;
          if (cancelAfter !== undefined && results === cancelAfter && !cancelledAt) {
            cancelledAt = performance.now();
            handle.cancel();
          }
        },
      });
      const outcomes = await handle.done;
      const settle_ms = cancelledAt ? performance.now() - cancelledAt : null;
      await new Promise((r) => setTimeout(r, 300));
      return { outcomes, settle_ms, afterCancel, workers: (window as unknown as { __workers: { made: number; terminated: number } }).__workers };
    },
    { spec, cancelAfter, roads },
  );
}

describe.skipIf(!browserTestsEnabled)('sweep pool in Chromium', () => {
  let h: BrowserHarness;
  let page: Page;
  beforeAll(async () => {
    h = await startBrowserHarness({ dev: true });
    ({ page } = await h.openPage({ path: '/routes/thesis-s3.json', waitForReady: false, initScript: COUNT_WORKERS }));
    // The pool as the page would import it (a module script: the test file's own import() is rewritten by vitest).
    // A dynamic import from the app's own origin (an inline module script would break the page's CSP),
    // as a string so that it reaches the page untransformed.
    await page.evaluate("import('/src/sim/sweep/browserPool.ts').then((m) => { window.__pool = m; })");
    await page.waitForFunction(() => (window as unknown as { __pool?: unknown }).__pool !== undefined, undefined, { timeout: 60_000 });
  });
  afterAll(async () => h?.close());

  it('module Workers give what Node gives in one thread, bit for bit, and bad points fail with their reason', async () => {
    const spec: SweepSpec = {
      version: 1,
      base: { route: 'reconstructed-test-drive-1', settings: { rider_speed_limit_mps: 7 } },
      sampling: {
        kind: 'grid',
        axes: [
          { name: 'strategy', values: ['always', 'stops', 'rule:r', 'sometimes'] },
          { name: 'preset', values: ['dd-500w-48v-regen', 'prototype'] },
          { name: 'rider_mass_kg', values: [70, 400] },
        ],
      },
      rules: { r: 'grade < -1% -> regen 5 A' },
    };
    // With Node's roads the wasm plant, the pool and the Workers give Node's results exactly.
    const roads = nodeRoads(spec);
    const { outcomes, workers } = await sweepInPage(page, spec, undefined, roads);
    const local = planSweep(spec).map((p) => runSweepPoint(core, spec, p, roads));
    const want = JSON.parse(JSON.stringify(local)) as SweepOutcome[];
    expect(outcomes).toEqual(want);
    // With roads the page parses itself: a points route's grade comes from the engine's Math.sin,
    // cos, asin and atan2, which differ from Node's in the last bit on a few segments, so the
    // rides agree closely but not to the bit (docs/sweeps.md).
    const fetched = (await sweepInPage(page, spec)).outcomes;
    fetched.forEach((o, k) => {
      const w = want[k];
      expect(o.ok).toBe(w.ok);
      if (o.ok && w.ok) expect(Math.abs(o.metrics.energy_wh - w.metrics.energy_wh) / w.metrics.energy_wh).toBeLessThan(1e-6);
    });
    expect(outcomes.filter((o) => o.ok)).toHaveLength(6);
    expect(outcomes.find((o) => o.inputs.rider_mass_kg === 400)).toMatchObject({ ok: false, field: 'rider_mass_kg' });
    expect(workers.made).toBeGreaterThanOrEqual(1);
    expect(workers.terminated).toBe(workers.made);
  });

  it('cancel terminates every Worker at once: done settles within 200 ms, nothing is reported after', async () => {
    const spec: SweepSpec = {
      version: 1,
      base: { route: 'reconstructed-test-drive-1', preset: 'dd-500w-48v-regen' },
      sampling: { kind: 'grid', axes: [{ name: 'rider_mass_kg', values: Array.from({ length: 200 }, (_, k) => 50 + k / 2) }] },
    };
    const before = await page.evaluate(() => ({ ...(window as unknown as { __workers: { made: number; terminated: number } }).__workers }));
    const r = await sweepInPage(page, spec, 2);
    expect(r.settle_ms).not.toBeNull();
    expect(r.settle_ms!).toBeLessThan(200);
    expect(r.afterCancel).toBe(0);
    expect(r.outcomes.length).toBeGreaterThanOrEqual(2);
    expect(r.outcomes.length).toBeLessThan(200);
    expect(r.workers.made - before.made).toBeGreaterThanOrEqual(1);
    expect(r.workers.terminated - before.terminated).toBe(r.workers.made - before.made);
  });
});
