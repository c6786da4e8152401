/**
 * Typed face of native/actuatorLoop.c: chapter VII's step response of the firmware
 * PID closing the loop on the CVT actuator. The whole run happens in one wasm call;
 * the series buffer is allocated once per ActuatorLoop, so repeated runs (a gain
 * sweep) allocate only the copy they return.
 */
import type { EbikeCore } from './wasm/ebikeCore.ts';

export const ADC_BITS = [8, 10] as const;
export type AdcBits = (typeof ADC_BITS)[number];

/** Appendix C's SumE limit when none is given (FW_SUME_MAX_DEFAULT in native/firmware.h). */
export const SUM_E_MAX_DEFAULT = 32000;
export const DEFAULT_DURATION_S = 30;
/** loop_check's ceiling; bounds the series buffer. */
export const MAX_DURATION_S = 3600;

export const LOOP_COLUMNS = ['time_s', 'setpoint_adc', 'adc', 'duty', 'direction', 'brake'] as const;
export type LoopColumn = (typeof LOOP_COLUMNS)[number];

export interface StepConfig {
  /** Appendix C's integer gains; ki is fractional in the thesis and held by the PIC as thousandths. */
  kp: number;
  ki: number;
  kd: number;
  adcBits: AdcBits;
  from_adc: number;
  to_adc: number;
  duration_s?: number;
  sumEMax?: number;
  quirks?: number;
}

export interface StepResult {
  settling_time_s: number;
  overshoot_pct: number;
  /** null when the reading never gets from 10 % to 90 % of the step. */
  rise_time_s: number | null;
  final_adc: number;
  peak_adc: number;
  samples: number;
}

export interface StepSeries {
  columns: readonly LoopColumn[];
  rows: number;
  /** Row-major: column c of row r is data[r * columns.length + c]. */
  data: Float64Array;
}

/** A refused config; field is the StepConfig key at fault. */
export class LoopInputError extends Error {
  override name = 'LoopInputError';
  constructor(
    readonly field: keyof StepConfig,
    message: string,
  ) {
    super(message);
  }
}

const INT16_MIN = -32768;
const INT16_MAX = 32767;

export const adcTop = (bits: AdcBits): number => 2 ** bits - 1;

function int16(field: keyof StepConfig, value: number): number {
  if (!Number.isInteger(value) || value < INT16_MIN || value > INT16_MAX) {
    throw new LoopInputError(field, `${value} is not an integer from ${INT16_MIN} to ${INT16_MAX}`);
  }
  return value;
}

/** ki in thousandths, exactly, since the firmware cannot hold anything finer. */
export function kiMilli(ki: number): number {
  const milli = Math.round(ki * 1000);
  if (!Number.isFinite(ki) || Math.abs(ki * 1000 - milli) > 1e-6) {
    throw new LoopInputError('ki', `${ki} is not a multiple of 0.001 (the firmware holds ki in thousandths)`);
  }
  return int16('ki', milli);
}

/** Throws LoopInputError for the first field loop_check (or the int16 gains) would refuse. */
export function checkStepConfig(c: StepConfig): void {
  int16('kp', c.kp);
  kiMilli(c.ki);
  int16('kd', c.kd);
  if (c.sumEMax !== undefined && int16('sumEMax', c.sumEMax) < 0) {
    throw new LoopInputError('sumEMax', `${c.sumEMax} is negative`);
  }
  if (!(ADC_BITS as readonly number[]).includes(c.adcBits)) {
    throw new LoopInputError('adcBits', `${c.adcBits} is not one of ${ADC_BITS.join(', ')}`);
  }
  const top = adcTop(c.adcBits);
  for (const field of ['from_adc', 'to_adc'] as const) {
    const v = c[field];
    if (!Number.isInteger(v) || v < 0 || v > top) {
      throw new LoopInputError(field, `${v} is outside the ${c.adcBits}-bit ADC range 0 to ${top} (whole counts)`);
    }
  }
  const d = c.duration_s ?? DEFAULT_DURATION_S;
  if (!(d >= 0.05 && d <= MAX_DURATION_S)) {
    throw new LoopInputError('duration_s', `${d} is outside 0.05 to ${MAX_DURATION_S} s`);
  }
}

const NFIELDS = 6;

export class ActuatorLoop {
  readonly control_period_s: number;
  private readonly cap: number;
  private seriesPtr: number;
  private resultPtr: number;

  /** Room for runs up to maxDuration_s; longer ones still return their result, with a truncated series. */
  constructor(
    private readonly core: EbikeCore,
    maxDuration_s: number = DEFAULT_DURATION_S,
  ) {
    const x = core.exports;
    if (x.loop_ncols() !== LOOP_COLUMNS.length) throw new Error('ebike.wasm: loop series columns differ from LOOP_COLUMNS');
    this.control_period_s = x.loop_control_period_s();
    this.cap = x.loop_rows_for(Math.min(maxDuration_s, MAX_DURATION_S));
    this.seriesPtr = x.malloc(this.cap * LOOP_COLUMNS.length * 8);
    this.resultPtr = x.malloc(NFIELDS * 8);
  }

  run(c: StepConfig, withSeries: false): { result: StepResult };
  run(c: StepConfig, withSeries?: true): { result: StepResult; series: StepSeries };
  run(c: StepConfig, withSeries = true): { result: StepResult; series?: StepSeries } {
    if (!this.resultPtr) throw new Error('ActuatorLoop used after destroy()');
    checkStepConfig(c);
    const x = this.core.exports;
    const rows = x.loop_run(
      c.kp,
      kiMilli(c.ki),
      c.kd,
      c.sumEMax ?? SUM_E_MAX_DEFAULT,
      c.quirks ?? 0,
      c.adcBits,
      c.from_adc,
      c.to_adc,
      c.duration_s ?? DEFAULT_DURATION_S,
      withSeries ? this.seriesPtr : 0,
      withSeries ? this.cap : 0,
      this.resultPtr,
    );
    if (rows < 0) throw new Error(`loop_run refused a checked config (code ${rows})`);
    const r = this.core.f64(this.resultPtr, NFIELDS);
    const result: StepResult = {
      settling_time_s: r[0],
      overshoot_pct: r[1],
      rise_time_s: r[2] < 0 ? null : r[2],
      final_adc: r[3],
      peak_adc: r[4],
      samples: r[5],
    };
    if (!withSeries) return { result };
    const kept = Math.min(rows, this.cap);
    const data = this.core.f64(this.seriesPtr, kept * LOOP_COLUMNS.length).slice();
    return { result, series: { columns: LOOP_COLUMNS, rows: kept, data } };
  }

  destroy(): void {
    this.core.exports.free(this.seriesPtr);
    this.core.exports.free(this.resultPtr);
    this.seriesPtr = this.resultPtr = 0;
  }
}

/** The series as CSV; time is k·period, printed to the µs so 0.15 is not 0.15000000000000002. */
export function loopSeriesToCsv(s: StepSeries): string {
  const lines = [s.columns.join(',')];
  for (let r = 0; r < s.rows; r++) {
    const row = s.data.subarray(r * s.columns.length, (r + 1) * s.columns.length);
    lines.push(Array.from(row, (v, c) => String(c === 0 ? Number(v.toFixed(6)) : v)).join(','));
  }
  return lines.join('\n') + '\n';
}
