/** The board's wheel speed reads in the page's units, and below what its Hall sensor can see it says so instead of 0. */
import { describe, expect, it } from 'vitest';
import { WHEEL_CIRCUMFERENCE_M } from '../src/serial/codec.ts';
import { SLOWEST_SEEN_MPS, wheelSpeedText } from '../src/ui/board/boardStatusView.ts';
import { UNITS } from '../src/ui/unitSystem.ts';

describe('wheelSpeedText', () => {
  it('the slowest speed seen is one wheel turn in 2 s (one magnet, 2 s timeout)', () => {
    expect(SLOWEST_SEEN_MPS).toBeCloseTo((2 * Math.PI * 0.3345) / 2, 12);
    expect(SLOWEST_SEEN_MPS).toBeCloseTo(WHEEL_CIRCUMFERENCE_M / 2, 12);
  });
  it('imperial: mph to a tenth; SI: the page speaks m/s', () => {
    expect(wheelSpeedText(4.4704, UNITS.imperial)).toBe('10.0 mph');
    expect(wheelSpeedText(4.4704, UNITS.si)).toBe(`4.5 ${UNITS.si.speedLabel}`);
  });
  it('below one turn in 2 s (0 from the board included) it reads "<", never 0.00', () => {
    expect(wheelSpeedText(0, UNITS.imperial)).toBe(`< ${(SLOWEST_SEEN_MPS / 0.44704).toFixed(1)} mph`);
    expect(wheelSpeedText(0.9, UNITS.imperial)).toMatch(/^< 2\.4 mph$/);
  });
});
