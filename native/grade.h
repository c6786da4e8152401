/*
 * grade.h — tables of a quantity against distance along the route, shared by both models:
 * the grade θ(x) (rad, piecewise linear, constant beyond the ends; a repeated x makes a
 * step), the road model's heading (rad, piecewise linear) and surface crr (piecewise
 * constant: v[k] holds from x[k] to x[k+1], the last to the end).
 *
 * Distances x in m, non-decreasing; at most two rows share one x.
 *
 * Two ways to read a table:
 *   - Segments, for a model that locks the segment as a discrete mode and has an event at
 *     each breakpoint (the thesis): dist_table_segment finds the segment that holds x
 *     moving in a direction; grade_line_of gives its line θ = a0 + slope·(x − x0).
 *     Segment k ∈ [0, n−2] lies between x[k] and x[k+1]; −1 is before x[0]; n−1 after x[n−1].
 *   - Lookups with a hint, for a model that reads the table inside its right-hand side (the
 *     road model: a route has a row every ~10 m, far too many for an event each): the hint is
 *     the last segment found and the lookup walks from it, so monotone x costs amortised O(1)
 *     and a jump costs a binary search, never a scan from row 0 (issue 11 found a quadratic
 *     search in src/sim/gradeProfile.ts). A hint is any int, initialised with
 *     DIST_HINT_START; each caller keeps its own (e.g. one for stages, one for outputs).
 *     At a step (two rows at one x) the lookup takes the value beyond it.
 */
#ifndef EBIKE_GRADE_H
#define EBIKE_GRADE_H

#include <stddef.h>

/* The thesis plant accepts |θ| ≤ 0.6 rad (a 68 % grade): det_sin/det_cos are exact there. */
#define GRADE_MAX_ANGLE_RAD 0.6
#define DIST_TABLE_MAX_ROWS 10000000
#define DIST_HINT_START (-1)

typedef struct {
  double *x; /* m */
  double *v; /* the tabled quantity */
  int n;
} dist_table;

/* What a table accepts, for its error messages: "grade table: point 3 has angle …". */
typedef struct {
  const char *table; /* "grade table" */
  const char *value; /* "angle" */
  const char *unit;  /* "rad" */
  double lo, hi;     /* allowed values (lo = −hi: reported as ±hi) */
} dist_table_spec;

extern const dist_table_spec GRADE_SPEC;

/* Validate and copy (the table keeps its own copy; the old one is freed only on success).
 * Returns 0, or −1 with a message naming the row in err. */
int dist_table_set(dist_table *t, const double *x_m, const double *v, int n, const dist_table_spec *spec, char *err,
                   size_t errlen);
void dist_table_free(dist_table *t);

/* The segment holding x when moving in direction dir (≥ 0 forward; ties go the way of travel). */
int dist_table_segment(const dist_table *t, double x, int dir);

/* The grade of a locked segment as a line, and sin/cos when it is flat (every thesis profile),
 * so a right-hand side evaluates no series then. Within a segment the line is extrapolated,
 * so a stage that overshoots a breakpoint sees a smooth right-hand side. */
typedef struct {
  double x0, a0, slope, sin_a, cos_a;
  int flat;
} grade_line;
void grade_line_of(const dist_table *t, int seg, grade_line *c);

/* Lookups with a hint (see above). Linear: constant beyond the ends, 0 for an empty table.
 * Step: `before` before x[0] and for an empty table (crr: the setting's default surface). */
double dist_table_linear(const dist_table *t, int *hint, double x);
double dist_table_step(const dist_table *t, int *hint, double x, double before);
/* θ(x) with its sine and cosine (detmath: bit-identical native and wasm). */
void grade_at(const dist_table *t, int *hint, double x, double *theta, double *sin_t, double *cos_t);
/* The next breakpoint strictly beyond x moving forward (for an event at a surface change);
 * +inf when none. */
double dist_table_next_x(const dist_table *t, int *hint, double x);

#endif
