/**
 * Chapter VII's gain sets (§7.1, figures 7.1–7.9) with the settling times read from
 * the thesis, the same table tests/pid.test.ts checks the wasm loop against.
 * "Open loop" is Appendix C with no gain (kp 1), as native/firmware.h takes it.
 */
export interface PidPreset {
  id: string;
  label: string;
  kp: number;
  ki: number;
  kd: number;
  /** Settling time the thesis reports for the 8-bit 100 → 150 step. */
  thesis_settling_s: number;
  /** How the thesis states it ("≈ 10 s" is read off a plot, the rest are quoted). */
  thesis_text: string;
}

export const PID_PRESETS: readonly PidPreset[] = [
  { id: 'open', label: 'Open loop (kp 1)', kp: 1, ki: 0, kd: 0, thesis_settling_s: 10, thesis_text: '≈ 10 s' },
  { id: 'p10', label: 'Kp 10', kp: 10, ki: 0, kd: 0, thesis_settling_s: 2.4, thesis_text: '2.4 s' },
  { id: 'p20i10', label: 'Kp 20, Ki 0.01', kp: 20, ki: 0.01, kd: 0, thesis_settling_s: 1.56, thesis_text: '1.56 s' },
  { id: 'p20i1d10', label: 'Kp 20, Ki 0.001, Kd 10', kp: 20, ki: 0.001, kd: 10, thesis_settling_s: 1.9, thesis_text: '1.9 s' },
  { id: 'p32i2d4', label: 'Kp 32, Ki 0.002, Kd 4', kp: 32, ki: 0.002, kd: 4, thesis_settling_s: 1.21, thesis_text: '1.21 s' },
];

/** The step every thesis figure shows: 8-bit ADC, set point 100 → 150 counts. */
export const THESIS_STEP = { adcBits: 8, from_adc: 100, to_adc: 150 } as const;
