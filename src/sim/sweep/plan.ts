/**
 * A sweep's points, in a fixed order that every host and every shard agrees on:
 * a grid is the product of its axes, the first axis varying slowest; a random or
 * Latin-hypercube sample draws `count` points from the seeded generator (src/sim/seededRandom.ts),
 * each crossed with the grid of its fixed axes (the fixed axes varying fastest, so the
 * same sampled bike is ridden with every strategy side by side). A shard i/n keeps the
 * points whose index ≡ i − 1 (mod n), so n shards together are the whole sweep, each
 * point once, with its global index.
 *
 * Cost is linear in the points; MAX_SWEEP_POINTS bounds a plan so a typo in a step
 * cannot ask for a billion runs.
 */
import { SETTINGS } from '../plantLayout.generated.ts';
import { mulberry32 } from '../seededRandom.ts';
import { SPECIAL_AXES, type SweepAxis, type SweepPoint, type SweepShard, type SweepSpec, type SweepValue } from './types.ts';

export const MAX_SWEEP_POINTS = 1_000_000;

/** A spec that cannot be planned; field names the part at fault (e.g. "sampling.axes[1].values"). */
export class SweepSpecError extends Error {
  override name = 'SweepSpecError';
  constructor(
    readonly field: string,
    message: string,
  ) {
    super(message);
  }
}

const SETTING_NAMES = new Set<string>(SETTINGS.map((s) => s.name));
const SPECIAL = new Set<string>(SPECIAL_AXES);

export function isSweepInputName(name: string): boolean {
  return SETTING_NAMES.has(name) || SPECIAL.has(name);
}

function checkName(field: string, name: unknown): void {
  if (typeof name !== 'string' || !isSweepInputName(name)) {
    throw new SweepSpecError(field, `${field}: ${JSON.stringify(name)} is neither a plant setting (docs/parameters.md) nor one of ${SPECIAL_AXES.join(', ')}`);
  }
}

function checkAxes(field: string, axes: unknown): SweepAxis[] {
  if (!Array.isArray(axes)) throw new SweepSpecError(field, `${field} must be an array of { name, values }`);
  const seen = new Set<string>();
  axes.forEach((a: SweepAxis, k) => {
    const f = `${field}[${k}]`;
    checkName(`${f}.name`, a?.name);
    if (seen.has(a.name)) throw new SweepSpecError(`${f}.name`, `${f}.name: "${a.name}" is swept twice`);
    seen.add(a.name);
    if (!Array.isArray(a.values) || a.values.length === 0) throw new SweepSpecError(`${f}.values`, `${f}.values: "${a.name}" needs at least one value`);
    a.values.forEach((v, j) => {
      if (!(typeof v === 'string' || (typeof v === 'number' && Number.isFinite(v)))) {
        throw new SweepSpecError(`${f}.values`, `${f}.values[${j}]: ${JSON.stringify(v)} is neither a finite number nor a name`);
      }
    });
  });
  return axes as SweepAxis[];
}

function gridSize(axes: SweepAxis[], field: string): number {
  let n = 1;
  for (const a of axes) {
    n *= a.values.length;
    if (n > MAX_SWEEP_POINTS) throw new SweepSpecError(field, `${field}: more than ${MAX_SWEEP_POINTS.toLocaleString('en-US')} points`);
  }
  return n;
}

/** The k-th grid point, first axis slowest. */
function gridPoint(axes: SweepAxis[], k: number, into: Record<string, SweepValue>): void {
  const at = new Array<number>(axes.length);
  for (let a = axes.length - 1; a >= 0; a--) {
    const len = axes[a].values.length;
    at[a] = k % len;
    k = Math.floor(k / len);
  }
  axes.forEach((axis, a) => (into[axis.name] = axis.values[at[a]]));
}

/** Unit-cube samples, count × dims: independent uniforms, or a Latin hypercube (one per stratum in every dimension). */
function unitSamples(kind: 'random' | 'lhs', count: number, dims: number, seed: number): number[][] {
  const rnd = mulberry32(seed);
  const out = Array.from({ length: count }, () => new Array<number>(dims));
  for (let d = 0; d < dims; d++) {
    if (kind === 'random') {
      for (let k = 0; k < count; k++) out[k][d] = rnd();
      continue;
    }
    const perm = Array.from({ length: count }, (_, k) => k);
    for (let k = count - 1; k > 0; k--) {
      const j = Math.floor(rnd() * (k + 1));
      [perm[k], perm[j]] = [perm[j], perm[k]];
    }
    for (let k = 0; k < count; k++) out[k][d] = (perm[k] + rnd()) / count;
  }
  return out;
}

function checkShard(shard: SweepShard | undefined): void {
  if (!shard) return;
  const { i, n } = shard;
  if (!Number.isInteger(n) || n < 1 || !Number.isInteger(i) || i < 1 || i > n) {
    throw new SweepSpecError('shard', `shard: ${i}/${n} is not i/n with whole numbers 1 ≤ i ≤ n`);
  }
}

/** Every point of the sweep (or of one shard), each with its global index. */
export function planSweep(spec: SweepSpec, shard?: SweepShard): SweepPoint[] {
  if (typeof spec !== 'object' || spec === null) throw new SweepSpecError('spec', 'a sweep spec must be an object');
  if (spec.version !== 1) {
    throw new SweepSpecError('version', `version: ${JSON.stringify(spec.version)} is not a sweep spec version this build reads (1)`);
  }
  checkShard(shard);
  const s = spec.sampling;
  const keep = (index: number) => !shard || index % shard.n === shard.i - 1;
  const points: SweepPoint[] = [];
  if (s?.kind === 'grid') {
    const axes = checkAxes('sampling.axes', s.axes);
    const total = gridSize(axes, 'sampling.axes');
    for (let k = 0; k < total; k++) {
      if (!keep(k)) continue;
      const inputs: Record<string, SweepValue> = {};
      gridPoint(axes, k, inputs);
      points.push({ index: k, inputs });
    }
    return points;
  }
  if (s?.kind !== 'random' && s?.kind !== 'lhs') {
    throw new SweepSpecError('sampling.kind', `sampling.kind: ${JSON.stringify((s as { kind?: unknown })?.kind)} is not grid, random or lhs`);
  }
  if (!Array.isArray(s.ranges) || s.ranges.length === 0) throw new SweepSpecError('sampling.ranges', 'sampling.ranges: give at least one { name, lo, hi }');
  s.ranges.forEach((r, k) => {
    const f = `sampling.ranges[${k}]`;
    checkName(`${f}.name`, r?.name);
    if (!(Number.isFinite(r.lo) && Number.isFinite(r.hi) && r.lo <= r.hi)) {
      throw new SweepSpecError(f, `${f}: "${r.name}" needs finite lo ≤ hi (got ${r.lo}, ${r.hi})`);
    }
  });
  checkCountAndSeed(s);
  const fixed = checkAxes('sampling.fixed', s.fixed ?? []);
  for (const a of fixed) {
    if (s.ranges.some((r) => r.name === a.name)) throw new SweepSpecError('sampling.fixed', `sampling.fixed: "${a.name}" is also a range`);
  }
  const per = gridSize(fixed, 'sampling.fixed');
  if (per * s.count > MAX_SWEEP_POINTS) throw new SweepSpecError('sampling.count', `sampling.count: more than ${MAX_SWEEP_POINTS.toLocaleString('en-US')} points`);
  const unit = unitSamples(s.kind, s.count, s.ranges.length, s.seed);
  for (let k = 0; k < s.count; k++) {
    for (let f = 0; f < per; f++) {
      const index = k * per + f;
      if (!keep(index)) continue;
      const inputs: Record<string, SweepValue> = {};
      s.ranges.forEach((r, d) => (inputs[r.name] = r.lo + (r.hi - r.lo) * unit[k][d]));
      gridPoint(fixed, f, inputs);
      points.push({ index, inputs });
    }
  }
  return points;
}

/** A sample's count and seed, checked alike by the planner and the size (the page's form asks the size only). */
function checkCountAndSeed(s: { count: number; seed: number }): void {
  if (!Number.isInteger(s.count) || s.count < 1) throw new SweepSpecError('sampling.count', `sampling.count: ${s.count} is not a whole number ≥ 1`);
  if (!Number.isInteger(s.seed)) throw new SweepSpecError('sampling.seed', `sampling.seed: ${s.seed} is not a whole number`);
}

/** How many points the whole sweep has (no shard), without listing them; throws where planSweep would. */
export function sweepSize(spec: SweepSpec): number {
  const s = spec.sampling;
  if (s.kind === 'grid') return gridSize(checkAxes('sampling.axes', s.axes), 'sampling.axes');
  checkCountAndSeed(s);
  return s.count * gridSize(checkAxes('sampling.fixed', s.fixed ?? []), 'sampling.fixed');
}
