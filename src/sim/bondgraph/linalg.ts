/**
 * Small dense linear algebra for the derivation: the d×d system of the dependent storages
 * (Woodbury, derive.ts) and products with it. The bond equations themselves are sparse and go to
 * sparseSolve.ts. Gaussian elimination with partial pivoting is exact enough here (the tests ask
 * 1e-12 relative) without a library; d is at most a few hundred under the element limit.
 */
export type Matrix = number[][];

export function zeros(rows: number, cols: number): Matrix {
  return Array.from({ length: rows }, () => new Array<number>(cols).fill(0));
}

export function identity(n: number): Matrix {
  const m = zeros(n, n);
  for (let i = 0; i < n; i++) m[i][i] = 1;
  return m;
}

export function multiply(a: Matrix, b: Matrix, cols = b[0]?.length ?? 0): Matrix {
  const out = zeros(a.length, cols);
  for (let i = 0; i < a.length; i++) {
    for (let k = 0; k < b.length; k++) {
      const aik = a[i][k];
      if (aik === 0) continue;
      for (let j = 0; j < cols; j++) out[i][j] += aik * b[k][j];
    }
  }
  return out;
}

export function add(a: Matrix, b: Matrix): Matrix {
  return a.map((row, i) => row.map((v, j) => v + b[i][j]));
}

export function scale(a: Matrix, s: number): Matrix {
  return a.map((row) => row.map((v) => v * s));
}

export function maxAbs(a: Matrix): number {
  let m = 0;
  for (const row of a) for (const v of row) m = Math.max(m, Math.abs(v));
  return m;
}

export class SingularMatrixError extends Error {
  constructor(readonly row: number) {
    super(`singular matrix at row ${row}`);
  }
}

/** Solves a·X = b (b has any number of columns). Throws SingularMatrixError with the failing pivot's column. */
export function solve(a: Matrix, b: Matrix, cols = b[0]?.length ?? 0): Matrix {
  const n = a.length;
  const m = a.map((row) => [...row]);
  const x = b.map((row) => [...row]);
  const scaleOf = Math.max(maxAbs(a), 1e-300);
  for (let c = 0; c < n; c++) {
    let p = c;
    for (let r = c + 1; r < n; r++) if (Math.abs(m[r][c]) > Math.abs(m[p][c])) p = r;
    if (Math.abs(m[p][c]) <= 1e-13 * scaleOf) throw new SingularMatrixError(c);
    [m[c], m[p]] = [m[p], m[c]];
    [x[c], x[p]] = [x[p], x[c]];
    for (let r = c + 1; r < n; r++) {
      const f = m[r][c] / m[c][c];
      if (f === 0) continue;
      for (let k = c; k < n; k++) m[r][k] -= f * m[c][k];
      for (let k = 0; k < cols; k++) x[r][k] -= f * x[c][k];
    }
  }
  for (let c = n - 1; c >= 0; c--) {
    for (let k = 0; k < cols; k++) {
      let s = x[c][k];
      for (let j = c + 1; j < n; j++) s -= m[c][j] * x[j][k];
      x[c][k] = s / m[c][c];
    }
  }
  return x;
}
