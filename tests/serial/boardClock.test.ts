import { describe, expect, it } from 'vitest';
import { BOARD_CLOCK_WRAP_MS, boardClockStep } from '../../src/serial/boardClock.ts';

describe("the board's clock step", () => {
  it('forward, wrapped and restarted', () => {
    expect(boardClockStep(1000, 1100)).toEqual({ step_ms: 100, restart: false });
    expect(boardClockStep(1000, 1000)).toEqual({ step_ms: 0, restart: false });
    // 2³² − 50 → 50: a wrap, 100 ms on.
    expect(boardClockStep(BOARD_CLOCK_WRAP_MS - 50, 50)).toEqual({ step_ms: 100, restart: false });
    // Back by less than half the range: the board restarted, no time implied.
    expect(boardClockStep(700_000, 20)).toEqual({ step_ms: 0, restart: true });
    expect(boardClockStep(BOARD_CLOCK_WRAP_MS / 2, 0)).toEqual({ step_ms: 0, restart: true });
    expect(boardClockStep(BOARD_CLOCK_WRAP_MS / 2 + 1, 0)).toEqual({ step_ms: BOARD_CLOCK_WRAP_MS / 2 - 1, restart: false });
  });
});
