/**
 * Sparse Gaussian elimination for the derivation's system G·v = R·[x; u; w]: one row per junction,
 * two-port or constitutive law, one unknown per bond effort and flow. Rows and right-hand sides
 * are maps (column → coefficient), so a bond graph's few couplings per row cost memory and time
 * in proportion to themselves, not to (2·bonds)².
 *
 * Pivots follow Markowitz's rule restricted to the shortest active row: a row with one unknown is
 * solved first (in a graph without algebraic loops every step is such a row, because causality
 * orders the equations, so there is no fill-in at all and the cost is O(non-zeros)); otherwise the
 * shortest row is pivoted on its entry, among those within 10× of the row's largest (threshold
 * partial pivoting, for stability), whose column occurs in the fewest other rows. Worst case (a
 * graph coupling everything) it is dense elimination, O(N³) for N = 2·bonds, which is why the
 * non-zeros held at once are bounded (limits.ts) and the caller can pass a budget check.
 */
import { BOND_GRAPH_LIMITS } from './limits.ts';

export type SparseRow = Map<number, number>;

export class SparseSingularError extends Error {
  constructor(readonly unknown: number) {
    super(`singular system: unknown ${unknown} is not determined`);
  }
}

export class SparseFillError extends Error {
  constructor(readonly nonzeros: number) {
    super(`the elimination holds ${nonzeros} non-zeros`);
  }
}

export interface SparseSolveOptions {
  /** Called every `progressEvery` pivots with (done, total). */
  onProgress?(done: number, total: number): void;
  progressEvery?: number;
  /** Called as often as onProgress; throws to stop (a budget or a cancel). */
  check?(): void;
  maxNonzeros?: number;
}

/**
 * Solves a·v = b for a square system of `n` unknowns given as sparse rows; returns, for each
 * unknown, its value as a sparse row over b's columns. Consumes (mutates) a and b.
 */
export function solveSparse(a: SparseRow[], b: SparseRow[], n: number, opt: SparseSolveOptions = {}): SparseRow[] {
  const maxNonzeros = opt.maxNonzeros ?? BOND_GRAPH_LIMITS.eliminationNonzeros;
  const every = opt.progressEvery ?? 64;
  let scale = 0;
  for (const r of a) for (const v of r.values()) scale = Math.max(scale, Math.abs(v));
  const pivotFloor = 1e-13 * Math.max(scale, 1e-300);

  const colRows: Set<number>[] = Array.from({ length: n }, () => new Set<number>());
  let nonzeros = 0;
  a.forEach((r, i) => {
    for (const j of r.keys()) colRows[j].add(i);
    nonzeros += r.size + b[i].size;
  });
  // Active rows bucketed by length; a row's bucket changes as elimination fills or empties it.
  const buckets: Set<number>[] = Array.from({ length: n + 1 }, () => new Set<number>());
  const active = new Uint8Array(a.length);
  a.forEach((r, i) => {
    buckets[Math.min(r.size, n)].add(i);
    active[i] = 1;
  });
  const rebucket = (i: number, before: number) => {
    buckets[Math.min(before, n)].delete(i);
    buckets[Math.min(a[i].size, n)].add(i);
  };
  const pivots: { row: number; col: number }[] = [];

  for (let step = 0; step < n; step++) {
    if (step % every === 0) {
      opt.onProgress?.(step, n);
      opt.check?.();
    }
    let len = 0;
    while (len <= n && buckets[len].size === 0) len++;
    if (len === 0 || len > n) {
      // An active row with no unknowns left: the system is singular. Name an unknown no row determines.
      const pivoted = new Set(pivots.map((p) => p.col));
      let free = 0;
      while (pivoted.has(free)) free++;
      throw new SparseSingularError(free);
    }
    const p: number = buckets[len].values().next().value!;
    const row = a[p];
    let rowMax = 0;
    for (const v of row.values()) rowMax = Math.max(rowMax, Math.abs(v));
    if (rowMax <= pivotFloor) throw new SparseSingularError(row.keys().next().value!);
    let col = -1;
    let best = Infinity;
    for (const [j, v] of row) {
      if (Math.abs(v) < 0.1 * rowMax) continue;
      const c = colRows[j].size;
      if (c < best) {
        best = c;
        col = j;
      }
    }
    const pv = row.get(col)!;
    const rhs = b[p];
    buckets[len].delete(p);
    active[p] = 0;
    for (const j of row.keys()) colRows[j].delete(p);
    for (const r of colRows[col]) {
      const target = a[r];
      const before = target.size;
      const f = target.get(col)! / pv;
      for (const [j, v] of row) {
        if (j === col) continue;
        const old = target.get(j);
        const nv = (old ?? 0) - f * v;
        if (Math.abs(nv) <= 1e-14 * Math.max(Math.abs(old ?? 0), Math.abs(f * v))) {
          if (old !== undefined) {
            target.delete(j);
            colRows[j].delete(r);
            nonzeros--;
          }
        } else {
          if (old === undefined) {
            colRows[j].add(r);
            nonzeros++;
          }
          target.set(j, nv);
        }
      }
      target.delete(col);
      nonzeros--;
      const tr = b[r];
      for (const [j, v] of rhs) {
        const old = tr.get(j);
        const nv = (old ?? 0) - f * v;
        if (Math.abs(nv) <= 1e-14 * Math.max(Math.abs(old ?? 0), Math.abs(f * v))) {
          if (old !== undefined) {
            tr.delete(j);
            nonzeros--;
          }
        } else {
          if (old === undefined) nonzeros++;
          tr.set(j, nv);
        }
      }
      rebucket(r, before);
    }
    colRows[col].clear();
    if (nonzeros > maxNonzeros) throw new SparseFillError(nonzeros);
    pivots.push({ row: p, col });
  }
  opt.onProgress?.(n, n);

  // Back substitution in reverse pivot order: a pivot row's other unknowns were pivoted later.
  const x: SparseRow[] = new Array(n);
  for (let k = pivots.length - 1; k >= 0; k--) {
    const { row: p, col } = pivots[k];
    const out: SparseRow = new Map(b[p]);
    for (const [j, v] of a[p]) {
      if (j === col) continue;
      for (const [c, s] of x[j]) {
        const nv = (out.get(c) ?? 0) - v * s;
        if (nv === 0) out.delete(c);
        else out.set(c, nv);
      }
    }
    const pv = a[p].get(col)!;
    for (const [c, s] of out) out.set(c, s / pv);
    x[col] = out;
    if (k % every === 0) opt.check?.();
  }
  return x;
}
