/**
 * The ride's clock: the page's requestAnimationFrame, not a timer in the worker, because
 * (1) snapshots then arrive once per displayed frame, never piling up between paints;
 * (2) a hidden tab gets no frames, so the ride pauses with it instead of racing ahead
 * unseen; (3) only one tick is in flight at a time, and the wall time of frames skipped
 * meanwhile goes with the next tick, so a slow worker makes frames coarser, never a
 * backlog, and sim time still follows the wall clock.
 *
 * It knows nothing of messages: it calls `tick(wallDt_s)` and is told when that tick's
 * reply came (`tickAnswered`). The frame source is injectable so tests drive it by hand.
 */

/** A tab back from the background should not be asked for minutes of ride in one frame. */
export const MAX_TICK_WALL_S = 0.25;

export interface FrameSource {
  request(callback: (now_ms: number) => void): number;
  cancel(handle: number): void;
}

export const ANIMATION_FRAMES: FrameSource = {
  request: (cb) => requestAnimationFrame(cb),
  cancel: (h) => cancelAnimationFrame(h),
};

export class FrameClock {
  private playing = false;
  private frame = 0;
  private lastFrame_ms: number | undefined;
  private owedWall_s = 0;
  private waiting = false;

  /** tick sends one tick with the wall time owed (s); it is not sent again until tickAnswered(). */
  constructor(
    private readonly tick: (wallDt_s: number) => void,
    private readonly frames: FrameSource = ANIMATION_FRAMES,
  ) {}

  get running(): boolean {
    return this.playing;
  }

  /** Follows the worker's playing flag (from its status events). */
  follow(playing: boolean): void {
    if (playing && !this.playing) {
      this.playing = true;
      // The paused interval is not ride time.
      this.lastFrame_ms = undefined;
      this.owedWall_s = 0;
      this.frame = this.frames.request(this.onFrame);
    } else if (!playing) {
      this.stop();
    }
  }

  /** The tick in flight was answered; the next frame may send another. */
  tickAnswered(): void {
    this.waiting = false;
  }

  stop(): void {
    this.playing = false;
    this.frames.cancel(this.frame);
  }

  private readonly onFrame = (now_ms: number): void => {
    if (!this.playing) return;
    if (this.lastFrame_ms !== undefined) this.owedWall_s += (now_ms - this.lastFrame_ms) / 1000;
    this.lastFrame_ms = now_ms;
    if (!this.waiting && this.owedWall_s > 0) {
      this.waiting = true;
      this.tick(Math.min(this.owedWall_s, MAX_TICK_WALL_S));
      this.owedWall_s = 0;
    }
    this.frame = this.frames.request(this.onFrame);
  };
}
