/**
 * The main thread's long tasks (over 50 ms, the browser's own threshold), as the browser tests that
 * bound them read them: OBSERVE_LONG_TASKS, given as a page's init script, records every 'longtask'
 * entry from the page's start (buffered) in window.__longtasks; the readers below take them back.
 * A page opened without the script makes the readers throw rather than report no tasks, so a test
 * cannot pass by not observing.
 */
import type { Page } from 'playwright-core';

export const OBSERVE_LONG_TASKS = `
  window.__longtasks = [];
  new PerformanceObserver((list) => {
    for (const e of list.getEntries()) window.__longtasks.push({ start: e.startTime, duration: e.duration });
  }).observe({ type: 'longtask', buffered: true });
`;

/** One long task, in the page's clock (performance.now(), ms). */
export type LongTask = { start: number; duration: number };

/** The page's clock now, to mark where a measured window begins. */
export const pageNow = (page: Page): Promise<number> => page.evaluate(() => performance.now());

/** The long tasks that end at or after t0 (page clock, ms). */
export const longTasksSince = (page: Page, t0: number): Promise<LongTask[]> =>
  page.evaluate((t) => (window as unknown as { __longtasks: LongTask[] }).__longtasks.filter((x) => x.start + x.duration >= t), t0);

/** Forgets the tasks recorded so far. */
export const clearLongTasks = (page: Page): Promise<void> =>
  page.evaluate(() => {
    (window as unknown as { __longtasks: LongTask[] }).__longtasks = [];
  });

/** The longest task's duration, ms; 0 for none. */
export const longest = (tasks: LongTask[]): number => Math.max(0, ...tasks.map((t) => t.duration));
