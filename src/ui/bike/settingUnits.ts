/**
 * A setting's value in the page's unit system: the plant is SI, the field may be
 * imperial. Only units with an everyday other form convert; the rest show as the
 * settings table states them.
 */
import { M_PER_FOOT, M_PER_MILE, MPS_PER_MPH } from '../../sim/units.ts';
import type { UnitSystem } from '../unitSystem.ts';

export interface FieldUnit {
  label: string;
  /** SI → shown. */
  toView(v: number): number;
  /** shown → SI. */
  fromView(v: number): number;
}

const KG_PER_LB = 0.45359237;
const linear = (label: string, factor: number): FieldUnit => ({ label, toView: (v) => v / factor, fromView: (v) => v * factor });
const same = (label: string): FieldUnit => ({ label, toView: (v) => v, fromView: (v) => v });

/** Distances shorter than this read in feet (a wheel radius, an altitude), longer in miles. */
const FEET_BELOW_M = 10_000;

export function fieldUnit(unit: string, system: UnitSystem, max: number): FieldUnit {
  if (system === 'si') {
    if (unit === 'm/s') return linear('km/h', 1 / 3.6);
    return same(unit === '1' ? '' : unit);
  }
  switch (unit) {
    case 'kg':
      return linear('lb', KG_PER_LB);
    case 'm/s':
      return linear('mph', MPS_PER_MPH);
    case 'm':
      return max > FEET_BELOW_M ? linear('mi', M_PER_MILE) : linear('ft', M_PER_FOOT);
    case '°C':
      return { label: '°F', toView: (c) => c * 1.8 + 32, fromView: (f) => (f - 32) / 1.8 };
    case '1':
      return same('');
    default:
      return same(unit);
  }
}

/** Enough digits to show a table value without inventing precision. */
export function shown(v: number): string {
  if (v === 0) return '0';
  const a = Math.abs(v);
  if (a >= 1e6 || a < 1e-4) return v.toPrecision(4);
  return String(Number(v.toPrecision(6)));
}
