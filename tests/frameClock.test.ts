/**
 * The ride's frame clock (src/sim/worker/frameClock.ts), apart from the messaging client, driven
 * by hand-made frames: one tick in flight at a time, the wall time of frames skipped meanwhile
 * carried into the next tick, at most MAX_TICK_WALL_S a tick, the paused interval not ride time.
 */
import { describe, expect, it } from 'vitest';
import { FrameClock, MAX_TICK_WALL_S, type FrameSource } from '../src/sim/worker/frameClock.ts';

function frames() {
  let pending: ((now_ms: number) => void) | undefined;
  const source: FrameSource = {
    request: (cb) => {
      pending = cb;
      return 1;
    },
    cancel: () => (pending = undefined),
  };
  return { source, frame: (now_ms: number) => pending?.(now_ms), get waiting() { return pending !== undefined; } };
}

describe('FrameClock', () => {
  it('sends one tick per frame with the wall time since the last, and waits for its answer', () => {
    const f = frames();
    const ticks: number[] = [];
    const clock = new FrameClock((dt) => ticks.push(dt), f.source);
    clock.follow(true);
    f.frame(1000); // the first frame only starts the clock
    f.frame(1016);
    expect(ticks).toEqual([0.016]);
    f.frame(1032); // tick still in flight: the time is owed, not sent
    f.frame(1048);
    expect(ticks).toHaveLength(1);
    clock.tickAnswered();
    f.frame(1064);
    expect(ticks[1]).toBeCloseTo(0.048, 12);
  });

  it('caps a tick at MAX_TICK_WALL_S, and a pause is not ride time', () => {
    const f = frames();
    const ticks: number[] = [];
    const clock = new FrameClock((dt) => ticks.push(dt), f.source);
    clock.follow(true);
    f.frame(0);
    f.frame(5000);
    expect(ticks).toEqual([MAX_TICK_WALL_S]);
    clock.tickAnswered();
    clock.follow(false);
    expect(f.waiting).toBe(false);
    clock.follow(true);
    f.frame(60_000);
    f.frame(60_010);
    expect(ticks[1]).toBeCloseTo(0.01, 12);
    clock.stop();
    expect(clock.running).toBe(false);
  });
});
