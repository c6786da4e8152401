/**
 * Time as the serial module sees it, injected so tests run the 1.5 s watchdog, the 500 ms
 * retries, the 10 s give-up and replay timing on a fake clock, with no real waiting and
 * no dependence on machine speed.
 */
export type TimerHandle = unknown;

export interface Clock {
  /** Milliseconds on a monotonic clock (the page's performance.now()). */
  now(): number;
  setTimeout(fn: () => void, delay_ms: number): TimerHandle;
  clearTimeout(handle: TimerHandle): void;
}

export const systemClock: Clock = {
  now: () => performance.now(),
  setTimeout: (fn, delay_ms) => globalThis.setTimeout(fn, delay_ms),
  clearTimeout: (handle) => globalThis.clearTimeout(handle as ReturnType<typeof globalThis.setTimeout>),
};
