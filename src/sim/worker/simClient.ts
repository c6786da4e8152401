/**
 * The page's handle on the simulation Worker: typed commands that return promises
 * (settled by the worker's reply), callbacks for snapshots, status and errors, and
 * the frame clock.
 *
 * The clock is the page's requestAnimationFrame, not a timer in the worker, because
 * (1) snapshots then arrive once per displayed frame, never piling up between
 * paints; (2) a hidden tab gets no frames, so the ride pauses with it instead of
 * racing ahead unseen; (3) only one tick is in flight at a time, and the wall time of
 * frames skipped meanwhile goes with the next tick, so a slow worker makes frames
 * coarser, never a backlog, and sim time still follows the wall clock.
 */
import type { Settings } from '../plant.ts';
import type { GradeTable } from '../routes.ts';
import type { FirmwareOptions, RideSpec, SchedulerOptions } from '../scheduler.ts';
import type { ErrorEvent, SimCommand, SimEvent, SnapshotEvent, StatusEvent } from '../schedulerProtocol.ts';

export interface SimClientHandlers {
  onSnapshot?(snapshot: SnapshotEvent): void;
  onStatus?(status: StatusEvent): void;
  /** Errors no promise waits for: the wasm failed to load, the plant hit a numeric error. */
  onError?(error: ErrorEvent): void;
}

/** A command the worker refused; field names the setting or argument. */
export class SimCommandError extends Error {
  override name = 'SimCommandError';
  readonly command: ErrorEvent['command'];
  readonly field?: string;
  constructor(event: ErrorEvent) {
    super(event.message);
    this.command = event.command;
    this.field = event.field;
  }
}

/** Distributes Omit over the union, so each command keeps its own fields. */
type Body<C> = C extends unknown ? Omit<C, 'id'> : never;

/** A tab back from the background should not be asked for minutes of ride in one frame. */
const MAX_TICK_WALL_S = 0.25;

export class SimClient {
  private readonly worker: Worker;
  private nextId = 1;
  private readonly waiting = new Map<number, { resolve(s: StatusEvent): void; reject(e: Error): void }>();
  private playing = false;
  private frame = 0;
  private lastFrame_ms: number | undefined;
  private owedWall_s = 0;
  private tickInFlight: number | undefined;

  constructor(
    private readonly handlers: SimClientHandlers = {},
    worker: Worker = new Worker(new URL('./simWorker.ts', import.meta.url), { type: 'module' }),
  ) {
    this.worker = worker;
    this.worker.onmessage = (e: MessageEvent<SimEvent>) => this.receive(e.data);
    this.worker.onerror = (e) => {
      e.preventDefault();
      this.fail({ type: 'error', command: 'init', message: `simulation worker failed: ${e.message || 'could not start'}` });
    };
  }

  load(settings: Settings, grade: GradeTable, options?: SchedulerOptions): Promise<StatusEvent> {
    return this.loadRide({ settings, grade }, options);
  }
  /** A ride of a model (models.ts) on a road (rideRoad.ts), with its preset and route recorded in the summary. */
  loadRide(ride: RideSpec, options?: SchedulerOptions): Promise<StatusEvent> {
    return this.command({ type: 'load', ...ride, ...(options ? { options } : {}) });
  }
  play = (): Promise<StatusEvent> => this.command({ type: 'play' });
  pause = (): Promise<StatusEvent> => this.command({ type: 'pause' });
  step = (): Promise<StatusEvent> => this.command({ type: 'step' });
  reset = (): Promise<StatusEvent> => this.command({ type: 'reset' });
  runToEnd = (): Promise<StatusEvent> => this.command({ type: 'runToEnd' });
  setWarp = (warp: number): Promise<StatusEvent> => this.command({ type: 'setWarp', warp });
  /** With preset, the inputs are that preset's settings, marked on the charts as one change. */
  setInputs = (inputs: Settings, preset?: string): Promise<StatusEvent> =>
    this.command({ type: 'setInputs', inputs, ...(preset !== undefined ? { preset } : {}) });
  /**
   * Attaches the prototype board to the ride (a power-on reset with these options), or detaches it.
   * While attached its relays and CVT actuator set drive_mode and gear_ratio, and every snapshot
   * carries `board` with the bytes it sent; it stays attached across load().
   */
  setFirmware = (opts: FirmwareOptions): Promise<StatusEvent> => this.command({ type: 'setFirmware', ...opts });
  /** Bytes for the board's UART (at most 64 KiB per call); copied, so the caller may reuse its buffer. */
  boardWrite = (bytes: Uint8Array): Promise<StatusEvent> => this.command({ type: 'boardRx', bytes });

  terminate(): void {
    this.stopFrames();
    this.worker.terminate();
    for (const w of this.waiting.values()) w.reject(new Error('simulation worker terminated'));
    this.waiting.clear();
  }

  private command(body: Body<SimCommand>): Promise<StatusEvent> {
    const id = this.nextId++;
    return new Promise<StatusEvent>((resolve, reject) => {
      this.waiting.set(id, { resolve, reject });
      this.worker.postMessage({ ...body, id });
    });
  }

  private receive(event: SimEvent): void {
    if (event.replyTo !== undefined && event.replyTo === this.tickInFlight && event.type !== 'status') {
      this.tickInFlight = undefined;
    }
    if (event.type === 'snapshot') {
      this.handlers.onSnapshot?.(event);
      return;
    }
    const waiter = event.replyTo === undefined ? undefined : this.waiting.get(event.replyTo);
    if (event.replyTo !== undefined) this.waiting.delete(event.replyTo);
    if (event.type === 'status') {
      this.follow(event.playing);
      this.handlers.onStatus?.(event);
      waiter?.resolve(event);
    } else if (waiter) {
      waiter.reject(new SimCommandError(event));
    } else {
      this.handlers.onError?.(event);
    }
  }

  private fail(event: ErrorEvent): void {
    this.stopFrames();
    for (const w of this.waiting.values()) w.reject(new SimCommandError(event));
    this.waiting.clear();
    this.handlers.onError?.(event);
  }

  private follow(playing: boolean): void {
    if (playing && !this.playing) {
      this.playing = true;
      // The paused interval is not ride time.
      this.lastFrame_ms = undefined;
      this.owedWall_s = 0;
      this.frame = requestAnimationFrame(this.onFrame);
    } else if (!playing) {
      this.stopFrames();
    }
  }

  private stopFrames(): void {
    this.playing = false;
    cancelAnimationFrame(this.frame);
  }

  private readonly onFrame = (now_ms: number): void => {
    if (!this.playing) return;
    if (this.lastFrame_ms !== undefined) this.owedWall_s += (now_ms - this.lastFrame_ms) / 1000;
    this.lastFrame_ms = now_ms;
    if (this.tickInFlight === undefined && this.owedWall_s > 0) {
      const id = this.nextId++;
      this.tickInFlight = id;
      this.worker.postMessage({ type: 'tick', wallDt_s: Math.min(this.owedWall_s, MAX_TICK_WALL_S), id } satisfies SimCommand);
      this.owedWall_s = 0;
    }
    this.frame = requestAnimationFrame(this.onFrame);
  };
}
