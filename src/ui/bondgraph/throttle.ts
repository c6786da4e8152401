/**
 * At most one call per interval, and always a last one: a ride streams snapshots at frame rate,
 * Plotly and table redraws should not follow every frame, but the state shown after a pause must
 * be the final one.
 */
export class Throttle {
  private last_ms = -Infinity;
  private timer: ReturnType<typeof setTimeout> | undefined;

  constructor(
    private readonly interval_ms: number,
    private readonly fn: () => void,
  ) {}

  request(): void {
    if (this.timer !== undefined) return;
    const wait = this.last_ms + this.interval_ms - performance.now();
    if (wait <= 0) return this.run();
    this.timer = setTimeout(() => this.run(), wait);
  }

  private run(): void {
    this.timer = undefined;
    this.last_ms = performance.now();
    this.fn();
  }
}
