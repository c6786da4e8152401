/**
 * The board's millisecond clock, as its telemetry stamps it: an unsigned 32-bit count that wraps
 * at 2³² ms (49.7 days) and starts again from zero when the board restarts. One rule, for the log
 * replay's timing and the telemetry chart's time axis alike: a step back by more than half the
 * range is a wrap (the clock went on by the time the wrap implies); a smaller step back is a
 * restart (no time is implied: the next sample follows straight on).
 */
export const BOARD_CLOCK_WRAP_MS = 2 ** 32;

export interface BoardClockStep {
  /** How far the board's time moved, ms (≥ 0; 0 at a restart). */
  step_ms: number;
  restart: boolean;
}

export function boardClockStep(last_ms: number, t_ms: number): BoardClockStep {
  const back_ms = last_ms - t_ms;
  if (back_ms <= 0) return { step_ms: t_ms - last_ms, restart: false };
  if (back_ms > BOARD_CLOCK_WRAP_MS / 2) return { step_ms: BOARD_CLOCK_WRAP_MS - back_ms, restart: false };
  return { step_ms: 0, restart: true };
}
