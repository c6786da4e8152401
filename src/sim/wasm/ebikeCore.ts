/**
 * The wasm module built from native/ (public/wasm/ebike.wasm), instantiated by our
 * own loader: Emscripten's standalone output needs only one import, and this works
 * the same in Node, a Worker and the page.
 */

/**
 * The C functions the module exports (see native/plant.h, native/actuatorLoop.h, native/board.h
 * and native/rig.h). Pointers are numbers; a C char is passed as its character code; uint32_t
 * results arrive as signed 32-bit numbers (read them with >>> 0).
 */
export interface EbikeExports {
  memory: WebAssembly.Memory;
  _initialize(): void;
  malloc(bytes: number): number;
  free(ptr: number): void;
  plant_create(): number;
  plant_destroy(p: number): void;
  plant_set(p: number, id: number, value: number): number;
  plant_set_many(p: number, idsPtr: number, valuesPtr: number, n: number): number;
  plant_get(p: number, id: number): number;
  plant_settings(p: number): number;
  plant_set_grade_table(p: number, xPtr: number, aPtr: number, n: number): number;
  plant_reset(p: number): void;
  plant_step_fixed(p: number, dt: number): number;
  plant_advance_fixed(p: number, dt: number, n: number): number;
  plant_hold_stalled(p: number, dt: number): number;
  plant_advance_adaptive(p: number, tEnd: number): number;
  plant_record(p: number, interval: number): number;
  plant_series(p: number): number;
  plant_series_rows(p: number): number;
  plant_series_cols(): number;
  plant_series_col_name(c: number): number;
  plant_status_of(p: number): number;
  plant_outputs(p: number): number;
  plant_error(p: number): number;
  plant_setting_count(): number;
  plant_setting_name(id: number): number;
  plant_setting_unit(id: number): number;
  plant_setting_description(id: number): number;
  plant_setting_default(id: number): number;
  plant_setting_min(id: number): number;
  plant_setting_max(id: number): number;
  plant_setting_models(id: number): number;
  plant_setting_group(id: number): number;
  plant_set_heading_table(p: number, xPtr: number, hPtr: number, n: number): number;
  plant_set_surface_table(p: number, xPtr: number, cPtr: number, n: number): number;
  plant_set_stops(p: number, xPtr: number, n: number): number;
  plant_battery_ocv(p: number, soc: number): number;
  plant_motor_point(p: number, omega_radps: number, current_a: number, outPtr: number): void;
  plant_steady_point(p: number, speed_mps: number, flags: number, outPtr: number): number;
  plant_steady_speed(p: number, v_max_mps: number, flags: number, outPtr: number): number;
  plant_steady_count(): number;
  plant_steady_name(k: number): number;
  plant_output_count(): number;
  plant_output_name(id: number): number;
  loop_check(configPtr: number): number;
  loop_step_response(configPtr: number, seriesPtr: number, cap: number, resultPtr: number): number;
  loop_run(
    kp: number,
    kiMilli: number,
    kd: number,
    sumEMax: number,
    quirks: number,
    adcBits: number,
    fromAdc: number,
    toAdc: number,
    duration_s: number,
    seriesPtr: number,
    cap: number,
    resultPtr: number,
  ): number;
  loop_rows_for(duration_s: number): number;
  loop_ncols(): number;
  loop_col_name(col: number): number;
  loop_control_period_s(): number;
  board_create(): number;
  board_destroy(b: number): void;
  board_reset(b: number, adcBits: number, startGear: number): number;
  board_rx(b: number, bytesPtr: number, n: number): void;
  board_step(b: number, sensorsPtr: number, key: number): void;
  board_step_values(b: number, battery_v: number, battery_a: number, wheel_speed_mps: number, key: number): void;
  board_tx_take(b: number, outPtr: number, cap: number): number;
  board_tx_pending(b: number): number;
  board_tx_dropped_lines(b: number): number;
  board_keys_pending(b: number): number;
  board_lcd_row(b: number, row: number): number;
  board_mode(b: number): number;
  board_portb(b: number): number;
  board_screen(b: number): number;
  board_gear(b: number): number;
  board_setpoint_adc(b: number): number;
  board_position_adc(b: number): number;
  board_cvt_ratio(b: number): number;
  board_plant_mode(b: number): number;
  board_ratio_for_position(position_adc: number, adc_bits: number): number;
  board_plant_mode_for_portb(portb: number): number;
  board_wait(b: number): number;
  board_adc_bits(b: number): number;
  board_passes(b: number): number;
  board_set_gains(b: number, kp: number, kiMilli: number, kd: number): number;
  board_gain_kp(b: number): number;
  board_gain_ki_milli(b: number): number;
  board_gain_kd(b: number): number;
  board_rx_bad(b: number): number;
  board_rx_lines_ok(b: number): number;
  board_protocol_version(b: number): number;
  rig_create(): number;
  rig_destroy(r: number): void;
  rig_reset(r: number): void;
  rig_press_key(r: number, key: number): number;
  rig_keys_pending(r: number): number;
  rig_advance(r: number, p: number, b: number, dt_s: number, n: number): number;
  rig_time_s(r: number): number;
  rig_passes(r: number): number;
  rig_steps(r: number): number;
}

const decoder = new TextDecoder();

export class EbikeCore {
  readonly exports: EbikeExports;

  constructor(instance: WebAssembly.Instance) {
    this.exports = instance.exports as unknown as EbikeExports;
    this.exports._initialize();
  }

  get memory(): ArrayBuffer {
    return this.exports.memory.buffer;
  }

  cString(ptr: number): string {
    const bytes = new Uint8Array(this.memory);
    let end = ptr;
    while (bytes[end] !== 0) end++;
    return decoder.decode(bytes.subarray(ptr, end));
  }

  /** A Float64Array over wasm memory; invalid once memory grows, so callers re-fetch by buffer identity. */
  f64(ptr: number, length: number): Float64Array {
    return new Float64Array(this.memory, ptr, length);
  }
}

const imports: WebAssembly.Imports = {
  // Memory growth needs no action here: views are re-created when the buffer changes.
  env: { emscripten_notify_memory_growth: () => undefined },
};

export async function instantiateEbike(bytes: BufferSource): Promise<EbikeCore> {
  const { instance } = await WebAssembly.instantiate(bytes, imports);
  return new EbikeCore(instance);
}

export function instantiateEbikeSync(module: WebAssembly.Module): EbikeCore {
  return new EbikeCore(new WebAssembly.Instance(module, imports));
}
