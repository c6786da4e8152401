/*
 * grade.c — distance tables (grade.h): validation, segments for event-locked models and
 * hinted lookups for models that read a table inside their right-hand side.
 *
 * θ(x) = v[k] + (v[k+1] − v[k])/(x[k+1] − x[k])·(x − x[k])  for x[k] ≤ x < x[k+1] (rad, m);
 * constant v[0] before x[0] and v[n−1] from x[n−1] on.
 */
#include "grade.h"
#include "detmath.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const dist_table_spec GRADE_SPEC = {"grade table", "angle", "rad", -GRADE_MAX_ANGLE_RAD, GRADE_MAX_ANGLE_RAD};

int dist_table_set(dist_table *t, const double *x_m, const double *v, int n, const dist_table_spec *spec, char *err,
                   size_t errlen) {
  if (n < 0 || n > DIST_TABLE_MAX_ROWS) {
    snprintf(err, errlen, "%s: point count %d is out of range", spec->table, n);
    return -1;
  }
  if (n > 0 && (!x_m || !v)) {
    snprintf(err, errlen, "%s: %d points but no data", spec->table, n);
    return -1;
  }
  for (int k = 0; k < n; ++k) {
    if (!isfinite(x_m[k]) || !isfinite(v[k])) {
      snprintf(err, errlen, "%s: point %d is not a finite number", spec->table, k);
      return -1;
    }
    if (v[k] < spec->lo || v[k] > spec->hi) {
      if (spec->lo == -spec->hi)
        snprintf(err, errlen, "%s: point %d has %s %g %s, beyond the ±%g %s the plant accepts", spec->table, k,
                 spec->value, v[k], spec->unit, spec->hi, spec->unit);
      else
        snprintf(err, errlen, "%s: point %d has %s %g%s%s, outside the allowed %g to %g", spec->table, k, spec->value,
                 v[k], *spec->unit ? " " : "", spec->unit, spec->lo, spec->hi);
      return -1;
    }
    if (k > 0 && x_m[k] < x_m[k - 1]) {
      snprintf(err, errlen, "%s: distance decreases at point %d (%g m after %g m)", spec->table, k, x_m[k],
               x_m[k - 1]);
      return -1;
    }
    if (k > 1 && x_m[k] == x_m[k - 2]) {
      snprintf(err, errlen, "%s: more than two points share distance %g m (point %d)", spec->table, x_m[k], k);
      return -1;
    }
  }
  double *tx = NULL, *tv = NULL;
  if (n > 0) {
    tx = (double *)malloc(sizeof(double) * (size_t)n);
    tv = (double *)malloc(sizeof(double) * (size_t)n);
    if (!tx || !tv) {
      free(tx);
      free(tv);
      snprintf(err, errlen, "%s: out of memory for %d points", spec->table, n);
      return -1;
    }
    memcpy(tx, x_m, sizeof(double) * (size_t)n);
    memcpy(tv, v, sizeof(double) * (size_t)n);
  }
  dist_table_free(t);
  t->x = tx;
  t->v = tv;
  t->n = n;
  return 0;
}

void dist_table_free(dist_table *t) {
  free(t->x);
  free(t->v);
  t->x = t->v = NULL;
  t->n = 0;
}

/* The number of rows with x[i] ≤ xq (or < xq when strict): a binary search. */
static int rows_at_or_before(const dist_table *t, double xq, int strict) {
  int lo = 0, hi = t->n;
  while (lo < hi) {
    const int mid = lo + (hi - lo) / 2;
    const int before = strict ? t->x[mid] < xq : t->x[mid] <= xq;
    if (before)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo;
}

int dist_table_segment(const dist_table *t, double x, int dir) {
  if (t->n == 0) return -1;
  if (x != x) return 0;
  /* Forward, x on a breakpoint belongs to the segment beyond it; backward, to the one before. */
  return rows_at_or_before(t, x, dir < 0) - 1;
}

void grade_line_of(const dist_table *t, int k, grade_line *c) {
  const int n = t->n;
  c->x0 = 0.0;
  c->slope = 0.0;
  if (n == 0)
    c->a0 = 0.0;
  else if (k < 0)
    c->a0 = t->v[0];
  else if (k >= n - 1)
    c->a0 = t->v[n - 1];
  else {
    c->x0 = t->x[k];
    c->a0 = t->v[k];
    c->slope = (t->v[k + 1] - t->v[k]) / (t->x[k + 1] - t->x[k]);
  }
  c->flat = c->slope == 0.0;
  c->sin_a = det_sin(c->a0);
  c->cos_a = det_cos(c->a0);
}

/* The forward segment of x, walking a few rows from the hint before falling back to a
 * binary search: the stages of one step stay within a row or two of each other. */
static int walk(const dist_table *t, int *hint, double x) {
  const int n = t->n;
  int k = *hint;
  if (k < -1 || k > n - 1 || x != x) k = -1;
  int moves = 0;
  while (k + 1 < n && t->x[k + 1] <= x && moves < 8) ++k, ++moves;
  while (k >= 0 && x < t->x[k] && moves < 8) --k, ++moves;
  if (moves == 8) k = dist_table_segment(t, x, 1);
  *hint = k;
  return k;
}

double dist_table_linear(const dist_table *t, int *hint, double x) {
  const int n = t->n;
  if (n == 0) return 0.0;
  const int k = walk(t, hint, x);
  if (k < 0) return t->v[0];
  if (k >= n - 1) return t->v[n - 1];
  const double slope = (t->v[k + 1] - t->v[k]) / (t->x[k + 1] - t->x[k]);
  return t->v[k] + slope * (x - t->x[k]);
}

double dist_table_step(const dist_table *t, int *hint, double x, double before) {
  if (t->n == 0) return before;
  const int k = walk(t, hint, x);
  return k < 0 ? before : t->v[k];
}

void grade_at(const dist_table *t, int *hint, double x, double *theta, double *sin_t, double *cos_t) {
  const double a = dist_table_linear(t, hint, x);
  *theta = a;
  *sin_t = det_sin(a);
  *cos_t = det_cos(a);
}

double dist_table_next_x(const dist_table *t, int *hint, double x) {
  if (t->n == 0) return INFINITY;
  const int k = walk(t, hint, x);
  return k + 1 < t->n ? t->x[k + 1] : INFINITY;
}
