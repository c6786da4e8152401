/**
 * The messages between the page and the simulation Worker, and the Worker side's
 * handling of them as a plain object (SchedulerSession): a command in, events and
 * their transferables out (each event with its own transfer list). Keeping it free of Worker globals lets Node tests drive
 * it exactly as the Worker does, and lets a worker pool reuse it.
 *
 * Every command may carry an id; its reply (status, or error) carries it back as
 * replyTo, so the page can turn commands into promises. Refused input never throws
 * out of handle(): it becomes an error event naming the field, and the ride goes on.
 *
 * The frame clock is the page's: it sends `tick` once per animation frame with the
 * wall time since the last one (see worker/simClient.ts for why).
 *
 * The prototype board (firmware in the loop): `setFirmware` attaches or detaches it, and
 * stays in force across `load`s; `boardRx` carries bytes from the page's transport to its
 * UART; every snapshot then carries `board`, with the bytes it sent since the last one.
 */
import { PlantInputError, type PlantStatus, type SeriesColumn, type SettingName, type Settings } from './plant.ts';
import { RouteFormatError } from './routes.ts';
import type { Integrator, RideMark } from './run.ts';
import {
  RideScheduler,
  SchedulerInputError,
  type BoardSnapshot,
  type FirmwareOptions,
  type FirmwareStatus,
  type RideSnapshot,
  type RideSpec,
  type SchedulerOptions,
} from './scheduler.ts';
import type { EbikeCore } from './wasm/ebikeCore.ts';

interface Tagged {
  /** Echoed as replyTo on the reply. */
  id?: number;
}

export type SimCommand = Tagged &
  (
    | ({ type: 'load'; options?: SchedulerOptions } & RideSpec)
    | { type: 'play' }
    | { type: 'pause' }
    | { type: 'step' }
    | { type: 'reset' }
    | { type: 'setWarp'; warp: number }
    | { type: 'setInputs'; inputs: Settings; preset?: string }
    | { type: 'runToEnd' }
    | { type: 'tick'; wallDt_s: number }
    | ({ type: 'setFirmware' } & FirmwareOptions)
    | { type: 'boardRx'; bytes: Uint8Array }
  );

export type SimCommandType = SimCommand['type'];

export const COMMAND_TYPES: readonly SimCommandType[] = [
  'load',
  'play',
  'pause',
  'step',
  'reset',
  'setWarp',
  'setInputs',
  'runToEnd',
  'tick',
  'setFirmware',
  'boardRx',
];

export interface SnapshotEvent {
  type: 'snapshot';
  replyTo?: number;
  /** Counts snapshots since the worker started, so the page can tell a lost or reordered one. */
  seq: number;
  restart: boolean;
  integrator: Integrator;
  columns: readonly SeriesColumn[];
  rows: number;
  /** Row-major rows × columns.length (transferred). */
  data: Float64Array;
  /** Every output in OUTPUTS order (transferred). */
  outputs: Float64Array;
  /** While the firmware is attached: the board's state and the bytes it sent (board.tx, transferred). */
  board?: BoardSnapshot;
  /** Changes applied mid-ride since the last snapshot, for the charts. */
  marks: RideMark[];
}

export interface StatusEvent {
  type: 'status';
  replyTo?: number;
  playing: boolean;
  warp: number;
  dt_s: number;
  time_s: number;
  plantStatus: PlantStatus;
  accumulator_s: number;
  /** What the plant uses now, so controls can follow a reset. */
  settings: Partial<Record<SettingName, number>>;
  /** The ride's model (models.ts) and the preset in force. */
  model: string;
  preset?: string;
  pendingInputs: Settings;
  /** Present while the board is attached: which settings it owns (inputs for them are ignored) and why. */
  firmware?: FirmwareStatus;
}

export interface ErrorEvent {
  type: 'error';
  replyTo?: number;
  /** The command refused, or 'message' for one that could not be read, 'plant' for a failed run, 'init'. */
  command: SimCommandType | 'message' | 'plant' | 'init';
  /** The setting or argument at fault, when there is one. */
  field?: string;
  message: string;
}

export type SimEvent = SnapshotEvent | StatusEvent | ErrorEvent;

/** One event to post, with the buffers that go with it (transferred, not copied). */
export interface Posted<E = SimEvent> {
  event: E;
  transfer: ArrayBuffer[];
}

/**
 * What one command gives back: each event carries its own transfer list, so whoever posts it
 * (a Worker, a test, a pool) passes exactly those buffers and nobody works them out again.
 */
export class Outgoing<E = SimEvent> {
  readonly posts: Posted<E>[] = [];
  push(event: E, transfer: ArrayBuffer[] = []): void {
    this.posts.push({ event, transfer });
  }
  get events(): E[] {
    return this.posts.map((p) => p.event);
  }
  /** Every buffer of every event, in order. */
  get transfer(): ArrayBuffer[] {
    return this.posts.flatMap((p) => p.transfer);
  }
}

/** A plant message starts with the setting's name ("drive_mode: 3 is outside …"). */
function fieldOf(e: PlantInputError): string | undefined {
  return /^unknown setting "([^"]+)"/.exec(e.message)?.[1] ?? /^([a-z_][a-z0-9_.]*):/i.exec(e.message)?.[1];
}

export function errorEvent(command: ErrorEvent['command'], e: unknown, replyTo?: number): ErrorEvent {
  const base = { type: 'error' as const, command, ...(replyTo === undefined ? {} : { replyTo }) };
  if (e instanceof SchedulerInputError) return { ...base, field: e.field, message: e.message };
  if (e instanceof PlantInputError) {
    const field = fieldOf(e);
    return { ...base, ...(field ? { field } : {}), message: e.message };
  }
  if (e instanceof RouteFormatError) return { ...base, field: 'grade', message: e.message };
  const message = e instanceof Error ? e.message : String(e);
  return { ...base, message: `${command} failed: ${message}` };
}

function isCommand(msg: unknown): msg is SimCommand {
  return (
    typeof msg === 'object' &&
    msg !== null &&
    COMMAND_TYPES.includes((msg as { type?: unknown }).type as SimCommandType) &&
    ((msg as Tagged).id === undefined || typeof (msg as Tagged).id === 'number')
  );
}

/** One ride at a time, as one Worker holds it. */
export class SchedulerSession {
  private scheduler: RideScheduler | undefined;
  private seq = 0;
  private reportedNumericError = false;
  private lastReported = '';
  /** The board stays attached across loads (undefined: as the load's own options say). */
  private firmware: FirmwareOptions | undefined;

  constructor(readonly core: EbikeCore) {}

  handle(msg: unknown): Outgoing {
    const out = new Outgoing();
    if (!isCommand(msg)) {
      const type = typeof msg === 'object' && msg !== null ? JSON.stringify((msg as { type?: unknown }).type) : typeof msg;
      out.push({ type: 'error', command: 'message', message: `not a simulator command (type ${type})` });
      return out;
    }
    try {
      this.dispatch(msg, out);
    } catch (e) {
      out.push(errorEvent(msg.type, e, msg.id));
    }
    return out;
  }

  private dispatch(cmd: SimCommand, out: Outgoing): void {
    if (cmd.type === 'load') return this.load(cmd, out);
    const s = this.scheduler;
    if (!s) {
      const reply = cmd.id === undefined ? {} : { replyTo: cmd.id };
      out.push({ type: 'error', command: cmd.type, ...reply, message: `${cmd.type}: no ride loaded yet (send load first)` });
      return;
    }
    switch (cmd.type) {
      case 'tick':
        this.pushSnapshot(out, s.advance(cmd.wallDt_s), cmd.id);
        // A ride that ends or stops playing inside a frame tells the page without being asked.
        if (this.statusKey(s) !== this.lastReported) this.pushStatus(out);
        return;
      case 'play':
        s.play();
        break;
      case 'pause':
        s.pause();
        break;
      case 'setWarp':
        s.setWarp(cmd.warp);
        break;
      case 'setInputs':
        s.setInputs(cmd.inputs, cmd.preset);
        break;
      case 'step':
        this.pushSnapshot(out, s.step());
        break;
      case 'reset':
        this.reportedNumericError = false;
        this.pushSnapshot(out, s.reset());
        break;
      case 'runToEnd':
        this.pushSnapshot(out, s.runToEnd());
        break;
      case 'setFirmware': {
        const { type: _type, id: _id, ...options } = cmd;
        this.pushSnapshot(out, s.setFirmware(options));
        this.firmware = options;
        break;
      }
      case 'boardRx':
        s.boardRx(cmd.bytes);
        // An answer (Q, P) is queued at once: deliver it without waiting for a frame.
        this.pushSnapshot(out, s.flush());
        break;
    }
    this.pushStatus(out, cmd.id);
  }

  private load(cmd: Extract<SimCommand, { type: 'load' }>, out: Outgoing): void {
    const firmware = cmd.options?.firmware ?? this.firmware;
    const { type: _type, id: _id, options: _options, ...ride } = cmd;
    const next = new RideScheduler(this.core, ride, {
      ...(cmd.options ?? {}),
      ...(firmware ? { firmware } : {}),
    });
    this.firmware = firmware;
    if (this.scheduler) {
      next.setWarp(this.scheduler.warp);
      this.scheduler.destroy();
    }
    this.scheduler = next;
    this.reportedNumericError = false;
    this.pushSnapshot(out, next.current());
    this.pushStatus(out, cmd.id);
  }

  private pushSnapshot(out: Outgoing, snap: RideSnapshot, replyTo?: number): void {
    out.push(
      {
        type: 'snapshot',
        ...(replyTo === undefined ? {} : { replyTo }),
        seq: this.seq++,
        restart: snap.restart,
        integrator: snap.integrator,
        columns: snap.columns,
        rows: snap.rows,
        data: snap.data,
        outputs: snap.outputs,
        ...(snap.board ? { board: snap.board } : {}),
        marks: snap.marks,
      },
      [snap.data.buffer as ArrayBuffer, snap.outputs.buffer as ArrayBuffer, ...(snap.board ? [snap.board.tx.buffer as ArrayBuffer] : [])],
    );
    if (snap.status === 'numeric-error' && !this.reportedNumericError) {
      this.reportedNumericError = true;
      out.push({ type: 'error', command: 'plant', message: this.scheduler?.plantError ?? 'numeric error' });
    }
  }

  private statusKey(s: RideScheduler): string {
    return `${s.playing}|${s.status}|${s.warp}`;
  }

  private pushStatus(out: Outgoing, replyTo?: number): void {
    const s = this.scheduler!;
    const reply = replyTo === undefined ? {} : { replyTo };
    this.lastReported = this.statusKey(s);
    out.push({
      type: 'status',
      ...reply,
      playing: s.playing,
      warp: s.warp,
      dt_s: s.dt_s,
      time_s: s.time_s,
      plantStatus: s.status,
      accumulator_s: s.accumulator_s,
      settings: s.settings(),
      model: s.model.id,
      ...(s.presetId !== undefined ? { preset: s.presetId } : {}),
      pendingInputs: s.pendingInputs(),
      ...(s.firmware ? { firmware: s.firmware } : {}),
    });
  }

  destroy(): void {
    this.scheduler?.destroy();
    this.scheduler = undefined;
  }
}
