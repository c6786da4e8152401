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

/**
 * A range end as the range hint shows it: 4 significant digits where the unit's conversion gave
 * a long figure (30 m/s reads "67.11 mph", not "67.1081"), the value as the table has it where it is
 * short and exact in the shown unit (an SI 0.58115 N·m or 12345 s is not rounded to something it is
 * not). parseField takes this figure, typed back, as exactly that end.
 */
export function shownRangeEnd(v: number): string {
  if (v === 0 || !Number.isFinite(v)) return shown(v);
  const a = Math.abs(v);
  if (a >= 1e6 || a < 1e-4) return shown(v);
  const six = Number(v.toPrecision(6));
  // "exact": the 6-digit figure is the value up to the conversion's round-off (50 m/s = 180.00000000000003 km/h)
  if (Math.abs(six - v) <= 1e-12 * a) return String(six);
  return String(Number(v.toPrecision(4)));
}
