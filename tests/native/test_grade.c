/*
 * C unit tests of native/grade.c (distance tables): segments against a plain linear scan
 * (the search plant.c used before), hinted lookups against direct interpolation, steps at
 * repeated distances, validation messages.
 */
#include "grade.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "check.h"

/* The thesis plant's original search, kept here as the independent expectation. */
static int scan_segment(const double *gx, int n, double x, int dir) {
  if (n == 0) return -1;
  int k = 0;
  if (dir >= 0) {
    if (x < gx[0]) return -1;
    while (k + 1 < n && gx[k + 1] <= x) ++k;
    return k;
  }
  if (x <= gx[0]) return -1;
  while (k + 1 < n && gx[k + 1] < x) ++k;
  return k;
}

static double urand(unsigned *s) {
  *s = *s * 1103515245u + 12345u;
  return (double)((*s >> 8) & 0xFFFFFF) / 16777216.0;
}

/* A route-like table: a row about every 10 m, some repeated distances (steps). */
static int make_table(double *x, double *a, int n, unsigned *seed) {
  double pos = 0.0;
  for (int k = 0; k < n; ++k) {
    if (k > 1 && x[k - 1] != x[k - 2] && urand(seed) < 0.05)
      x[k] = x[k - 1];
    else
      x[k] = pos += 1.0 + 18.0 * urand(seed);
    a[k] = 0.2 * (urand(seed) - 0.5);
  }
  return n;
}

static void test_segments_match_scan(void) {
  enum { N = 400 };
  double x[N], a[N];
  unsigned seed = 7;
  make_table(x, a, N, &seed);
  dist_table t = {0};
  char err[200];
  CHECK(dist_table_set(&t, x, a, N, &GRADE_SPEC, err, sizeof err) == 0, "a valid table is accepted: %s", err);
  int bad = 0;
  for (int i = 0; i < 20000; ++i) {
    /* Half the probes on breakpoints, where the ties are decided. */
    const double q = (i & 1) ? x[i % N] : -50.0 + (x[N - 1] + 100.0) * urand(&seed);
    for (int dir = -1; dir <= 1; dir += 2)
      if (dist_table_segment(&t, q, dir) != scan_segment(x, N, q, dir)) ++bad;
  }
  CHECK(bad == 0, "binary-search segments differ from the linear scan %d times", bad);
  dist_table_free(&t);
}

static double interp(const double *x, const double *a, int n, double q) {
  if (q < x[0]) return a[0];
  if (q >= x[n - 1]) return a[n - 1];
  int k = 0;
  while (x[k + 1] <= q) ++k;
  return a[k] + (a[k + 1] - a[k]) / (x[k + 1] - x[k]) * (q - x[k]);
}

static void test_lookup(void) {
  enum { N = 1900 };
  static double x[N], a[N];
  unsigned seed = 11;
  make_table(x, a, N, &seed);
  dist_table t = {0};
  char err[200];
  dist_table_set(&t, x, a, N, &GRADE_SPEC, err, sizeof err);
  int hint = DIST_HINT_START, bad = 0;
  /* Forward in small steps, with stage-like jitter back and forth, then random jumps. */
  for (double q = -20.0; q < x[N - 1] + 20.0; q += 0.7) {
    const double probes[3] = {q, q + 0.3, q - 0.1};
    for (int j = 0; j < 3; ++j)
      if (dist_table_linear(&t, &hint, probes[j]) != interp(x, a, N, probes[j])) ++bad;
  }
  for (int i = 0; i < 5000; ++i) {
    const double q = x[N - 1] * urand(&seed);
    if (dist_table_linear(&t, &hint, q) != interp(x, a, N, q)) ++bad;
  }
  CHECK(bad == 0, "hinted lookups differ from direct interpolation %d times", bad);
  /* Amortised O(1): a forward ride over the route at 1 cm a probe, 190,000+ lookups,
   * takes well under the time a scan from row 0 each time would (≈ 1e9 row reads). */
  hint = DIST_HINT_START;
  const clock_t c0 = clock();
  double sum = 0.0;
  for (int rep = 0; rep < 10; ++rep)
    for (double q = 0.0; q < x[N - 1]; q += 0.01) sum += dist_table_linear(&t, &hint, q);
  const double secs = (double)(clock() - c0) / CLOCKS_PER_SEC;
  CHECK(secs < 1.0 && isfinite(sum), "19 M forward lookups took %.3f s", secs);
  double th, s, c;
  grade_at(&t, &hint, 123.4, &th, &s, &c);
  CHECK(fabs(s - sin(th)) < 3e-16 && fabs(c - cos(th)) < 3e-16, "grade_at's sine and cosine");
  dist_table_free(&t);
}

static void test_steps_and_surface(void) {
  /* crr 0.004 from 100 m, 0.02 from 300 m (gravel); the setting's 0.0065 before. */
  const double x[] = {100.0, 300.0}, crr[] = {0.004, 0.02};
  const dist_table_spec spec = {"surface table", "crr", "", 0.0, 0.5};
  dist_table t = {0};
  char err[200];
  CHECK(dist_table_set(&t, x, crr, 2, &spec, err, sizeof err) == 0, "surface table accepted");
  int h = DIST_HINT_START;
  CHECK(dist_table_step(&t, &h, 50.0, 0.0065) == 0.0065, "before the first row the default applies");
  CHECK(dist_table_step(&t, &h, 100.0, 0.0065) == 0.004, "a row holds from its own distance");
  CHECK(dist_table_step(&t, &h, 299.9, 0.0065) == 0.004, "up to the next row");
  CHECK(dist_table_step(&t, &h, 1e6, 0.0065) == 0.02, "the last row holds to the end");
  CHECK(dist_table_next_x(&t, &h, 150.0) == 300.0, "next breakpoint after 150 m is 300 m");
  CHECK(isinf(dist_table_next_x(&t, &h, 300.0)), "no breakpoint beyond the last");
  /* A grade step: two rows at 200 m; the lookup takes the value beyond it. */
  const double gx[] = {0.0, 200.0, 200.0, 400.0}, ga[] = {0.0, 0.0, 0.05, 0.05};
  dist_table g = {0};
  dist_table_set(&g, gx, ga, 4, &GRADE_SPEC, err, sizeof err);
  h = DIST_HINT_START;
  CHECK(dist_table_linear(&g, &h, 199.999) == 0.0 && dist_table_linear(&g, &h, 200.0) == 0.05,
        "a repeated distance is a step, taken forward");
  CHECK(dist_table_segment(&g, 200.0, 1) == 2 && dist_table_segment(&g, 200.0, -1) == 0,
        "on the step, ties go the way of travel");
  grade_line gl;
  grade_line_of(&g, 2, &gl);
  CHECK(gl.flat && gl.a0 == 0.05, "segment 2 is flat at 0.05 rad");
  dist_table_free(&t);
  dist_table_free(&g);
}

static void test_validation(void) {
  dist_table t = {0};
  char err[200] = "";
  const double x[] = {0, 10, 5}, a[] = {0, 0.7, 0};
  CHECK(dist_table_set(&t, x, a, 2, &GRADE_SPEC, err, sizeof err) == -1 && strstr(err, "point 1 has angle 0.7 rad"),
        "an angle beyond 0.6 rad is refused with its row named: %s", err);
  const double a2[] = {0, 0, 0};
  CHECK(dist_table_set(&t, x, a2, 3, &GRADE_SPEC, err, sizeof err) == -1 && strstr(err, "decreases at point 2"),
        "a decreasing distance is refused: %s", err);
  const double x3[] = {1, 1, 1};
  CHECK(dist_table_set(&t, x3, a2, 3, &GRADE_SPEC, err, sizeof err) == -1 && strstr(err, "more than two points"),
        "three rows at one distance are refused: %s", err);
  const double xn[] = {0, NAN};
  CHECK(dist_table_set(&t, xn, a2, 2, &GRADE_SPEC, err, sizeof err) == -1 && strstr(err, "not a finite number"),
        "NaN is refused: %s", err);
  const dist_table_spec spec = {"surface table", "crr", "", 0.0, 0.5};
  const double c[] = {0.01, -0.1};
  CHECK(dist_table_set(&t, x, c, 2, &spec, err, sizeof err) == -1 && strstr(err, "surface table: point 1 has crr"),
        "a negative crr is refused: %s", err);
  CHECK(t.n == 0, "a refused table leaves the old one");
}

int main(void) {
  test_segments_match_scan();
  test_lookup();
  test_steps_and_surface();
  test_validation();
  return check_summary("test_grade");
}
