/**
 * The IndexedDB log store in Chromium (Node has no IndexedDB): batches in order, the bound
 * with the oldest dropped (whole batch rows, and the oldest survivor cut), a batch over the bound, records surviving a reopen, and the error when there is no IndexedDB.
 * Skipped where Chromium is missing, except under CI, which installs it.
 */
import { describe, expect, it } from 'vitest';
import { browserTestsEnabled, useBrowserHarness } from '../browser/harness.ts';

describe.runIf(browserTestsEnabled)('IndexedDbLogStore in Chromium', () => {
  // The dev server: the page imports the store's modules themselves (/src/…), which a build does not serve.
  const harness = useBrowserHarness({ dev: true });

  it('stores batches in order, keeps the newest maxRecords, survives a reopen, reports no IndexedDB', async () => {
    // Any same-origin document will do; this one does not start the app.
    const { page, errors } = await harness.openPage({ waitForReady: false, path: '/src/serial/messages.ts' });
    // A string, not a function: vitest would rewrite a function's import() for Node.
    const result = (await page.evaluate(`(async () => {
      const { IndexedDbLogStore } = await import('/src/serial/indexedDbLogStore.ts');
      const { TelemetryLog } = await import('/src/serial/telemetryLog.ts');
      const rec = (i) => ({ time_ms: i, direction: i % 2 ? 'in' : 'out', raw: '$EBQ*56#' + i });
      const store = await IndexedDbLogStore.open({ dbName: 'test-log', maxRecords: 25 });
      await store.clear();
      for (let b = 0; b < 4; ++b) await store.append(Array.from({ length: 10 }, (_, k) => rec(b * 10 + k)));
      const afterBatches = (await store.load()).map((r) => r.time_ms);
      await store.append([rec(40)]);
      const afterOne = (await store.load()).map((r) => r.time_ms);
      store.close();
      const again = await IndexedDbLogStore.open({ dbName: 'test-log', maxRecords: 25 });
      const log = await TelemetryLog.restore({ store: again });
      const restored = log.records.slice(0, 2);
      log.record('in', 99, '$EBQ*56');
      await log.flush();
      const last = (await again.load()).at(-1);
      const count = (await again.load()).length;
      await again.clear();
      await again.append(Array.from({ length: 30 }, (_, k) => rec(100 + k)));
      const oversized = (await again.load()).map((r) => r.time_ms);
      await again.clear();
      again.close();
      let missing = '';
      Object.defineProperty(globalThis, 'indexedDB', { value: undefined, configurable: true });
      try {
        await IndexedDbLogStore.open({ dbName: 'x' });
      } catch (e) {
        missing = e.kind + ': ' + e.message;
      }
      return { afterBatches, afterOne, restored, last, count, oversized, missing };
    })()`)) as {
      afterBatches: number[];
      afterOne: number[];
      restored: unknown[];
      last: unknown;
      count: number;
      oversized: number[];
      missing: string;
    };
    expect(result.afterBatches).toEqual(Array.from({ length: 25 }, (_, i) => 15 + i));
    expect(result.afterOne).toEqual(Array.from({ length: 25 }, (_, i) => 16 + i));
    expect(result.restored).toEqual([
      { time_ms: 16, direction: 'out', raw: '$EBQ*56#16' },
      { time_ms: 17, direction: 'in', raw: '$EBQ*56#17' },
    ]);
    expect(result.last).toEqual({ time_ms: 99, direction: 'in', raw: '$EBQ*56' });
    expect(result.count).toBe(25);
    // One batch larger than the bound keeps its newest records.
    expect(result.oversized).toEqual(Array.from({ length: 25 }, (_, i) => 105 + i));
    expect(result.missing).toBe('unavailable: this browser offers no IndexedDB: the serial log is kept in memory only');
    expect(errors).toEqual([]);
  });
});
