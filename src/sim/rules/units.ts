/**
 * Units a number in a rule or expression may carry, and the SI factor each converts by.
 *
 *   value_SI = value_written · factor
 *
 * A dimension travels with every number so that `speed > 12 V` is refused at parse time. A bare
 * number has dimension 'any' (it fits everything: it is taken as already SI). Grade and state of
 * charge are ratios, so `%` (× 0.01) is the unit for both.
 */

export type Dimension = 'any' | 'ratio' | 'speed' | 'length' | 'time' | 'voltage' | 'current' | 'power' | 'temperature';

export interface UnitDef {
  readonly factor: number;
  readonly dim: Dimension;
}

/** Unit spellings, case-sensitive (V and A are volts and amps; m is metres, min minutes). */
export const UNITS: ReadonlyMap<string, UnitDef> = new Map<string, UnitDef>([
  ['%', { factor: 0.01, dim: 'ratio' }],
  ['mph', { factor: 0.44704, dim: 'speed' }],
  ['km/h', { factor: 1 / 3.6, dim: 'speed' }],
  ['kph', { factor: 1 / 3.6, dim: 'speed' }],
  ['m/s', { factor: 1, dim: 'speed' }],
  ['V', { factor: 1, dim: 'voltage' }],
  ['A', { factor: 1, dim: 'current' }],
  ['W', { factor: 1, dim: 'power' }],
  ['kW', { factor: 1000, dim: 'power' }],
  ['mi', { factor: 1609.344, dim: 'length' }],
  ['km', { factor: 1000, dim: 'length' }],
  ['ft', { factor: 0.3048, dim: 'length' }],
  ['m', { factor: 1, dim: 'length' }],
  ['s', { factor: 1, dim: 'time' }],
  ['min', { factor: 60, dim: 'time' }],
  ['h', { factor: 3600, dim: 'time' }],
]);

/** Longest first, so `mph` wins over `m` and `km/h` over `km`. */
export const UNIT_SPELLINGS: readonly string[] = [...UNITS.keys()].sort((a, b) => b.length - a.length);

const DIM_WORDS: Record<Dimension, string> = {
  any: 'a plain number',
  ratio: 'a ratio (%)',
  speed: 'a speed',
  length: 'a distance',
  time: 'a time',
  voltage: 'a voltage',
  current: 'a current',
  power: 'a power',
  temperature: 'a temperature',
};

export function describeDimension(dim: Dimension): string {
  return DIM_WORDS[dim];
}
