/*
 * C unit tests of native/plant.c against closed forms and conservation laws.
 * Prints "N passed, N failed" and exits non-zero on any failure.
 */
#include "plant.h"
#include "detmath.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"

static double rel(double a, double b) { return fabs(a - b) / fmax(fabs(b), 1e-300); }
static const double MILE = 1609.344;

static double out(const plant *p, int id) { return plant_outputs(p)[id]; }

/* Scenario 3 of Appendix B.3: flat to 2 mi, −2 % to 5 mi, +2 % to 7 mi, flat. */
static void set_s3(plant *p) {
  const double x[] = {0, 2 * MILE, 2 * MILE, 5 * MILE, 5 * MILE, 7 * MILE, 7 * MILE};
  const double a[] = {0, 0, -0.02, -0.02, 0.02, 0.02, 0};
  plant_set_grade_table(p, x, a, 7);
}

static void test_detmath(void) {
  double worst_s = 0, worst_c = 0, worst_p = 0;
  for (int k = -600; k <= 600; ++k) {
    const double x = k * 0.001;
    worst_s = fmax(worst_s, fabs(det_sin(x) - sin(x)));
    worst_c = fmax(worst_c, fabs(det_cos(x) - cos(x)));
  }
  for (double x = 1e-20; x < 1e20; x *= 3.7) worst_p = fmax(worst_p, rel(det_pow_m1_5(x), pow(x, -0.2)));
  CHECK(worst_s < 3e-16, "det_sin off libm by %g", worst_s);
  CHECK(worst_c < 3e-16, "det_cos off libm by %g", worst_c);
  CHECK(worst_p < 1e-14, "det_pow_m1_5 off pow by %g relative", worst_p);
  /* Degenerate error norms must not hang the step-size controller. */
  CHECK(det_pow_m1_5(INFINITY) > 0.0 && det_pow_m1_5(0.0) > 0.0 && det_pow_m1_5(NAN) > 0.0,
        "det_pow_m1_5 returns for inf, 0 and NaN");
}

/* With a battery too large to discharge, the flat ride settles where the motor
 * torque balances the resisting torques: i = ΣT/α and ω = (V − Re·i)/α. */
static void test_flat_steady_state(int model) {
  plant *p = plant_create();
  plant_set(p, PLANT_S_MODEL, model);
  plant_set(p, PLANT_S_CB, 1e9);
  plant_set(p, PLANT_S_STOP_LOW_ON, 0);
  plant_reset(p);
  plant_advance_adaptive(p, 20000.0);
  const double M = 40.257 * 9.81 + 700.0;
  const double t_res = 0.2806 + 0.58115 + 0.3345 * M * 0.0045;
  const double i_cf = t_res / 4.971;
  const double V = out(p, PLANT_O_VOLTAGE);
  const double w_cf = (V - 20.0853 * i_cf) / 4.971;
  CHECK(rel(out(p, PLANT_O_CURRENT), i_cf) < 1e-6, "model %d: steady current %.12g vs closed form %.12g", model,
        out(p, PLANT_O_CURRENT), i_cf);
  CHECK(rel(out(p, PLANT_O_WHEEL_OMEGA), w_cf) < 1e-6, "model %d: steady ω %.12g vs closed form %.12g", model,
        out(p, PLANT_O_WHEEL_OMEGA), w_cf);
  CHECK(fabs(i_cf - 0.505) < 0.001, "closed-form current %.6g should be the notes' 0.505 A", i_cf);
  plant_destroy(p);
}

/* Figure 5.6: the 70 kg rider peaks near 6 mph after the launch, then slows as
 * the voltage falls; the run's minimum after the launch is its last speed. */
static void test_launch_peak(void) {
  plant *p = plant_create();
  plant_reset(p);
  plant_advance_adaptive(p, 1e9);
  const double mph = 3600.0 / MILE;
  CHECK(out(p, PLANT_O_MAX_SPEED) * mph > 5.8 && out(p, PLANT_O_MAX_SPEED) * mph < 6.1, "peak %g mph",
        out(p, PLANT_O_MAX_SPEED) * mph);
  CHECK(out(p, PLANT_O_MIN_SPEED) == out(p, PLANT_O_SPEED), "min after launch %g = final %g",
        out(p, PLANT_O_MIN_SPEED), out(p, PLANT_O_SPEED));
  CHECK(fabs(out(p, PLANT_O_SPEED) * mph - 4.5) < 0.1, "final speed %g mph (notes: 4.5 at 40 V)",
        out(p, PLANT_O_SPEED) * mph);
  plant_destroy(p);
}

static void test_battery_stop_exact(void) {
  plant *p = plant_create();
  plant_reset(p);
  const int st = plant_advance_adaptive(p, 1e9);
  CHECK(st == PLANT_STOP_VOLTAGE_LOW, "stops on low voltage, status %d", st);
  CHECK(fabs(out(p, PLANT_O_VOLTAGE) - 40.0) < 1e-9, "stops at 40 V exactly, got %.15g", out(p, PLANT_O_VOLTAGE));
  CHECK(fabs(out(p, PLANT_O_CHARGE_OUT) - 8640.0) < 1e-6, "uses Cb·10 V = 8640 C, got %.12g",
        out(p, PLANT_O_CHARGE_OUT));
  const double minutes = out(p, PLANT_O_TIME) / 60.0;
  CHECK(fabs(minutes / 277.0 - 1.0) < 0.05, "Table 5.1 duration 277 min ±5 %%, got %.2f", minutes);
  CHECK(out(p, PLANT_O_BALANCE) < 1e-9, "energy balance %g", out(p, PLANT_O_BALANCE));
  plant_destroy(p);
}

/* Coulomb friction alone (battery mode, empty battery): ω falls linearly and the
 * bike stops at t = J·ω0/T after rolling r·J·ω0²/(2T). */
static void test_coast_to_rest(void) {
  plant *p = plant_create();
  plant_set(p, PLANT_S_START_VOLTAGE, 0.0);
  plant_set(p, PLANT_S_STOP_LOW_ON, 0);
  plant_set(p, PLANT_S_MODEL, PLANT_MODEL_CORRECTED);
  plant_set(p, PLANT_S_START_SPEED, 3.0);
  plant_reset(p);
  const int st = plant_advance_adaptive(p, 1e9);
  const double M = 40.257 * 9.81 + 700.0, r = 0.3345;
  const double J = 0.1194 + (M / 9.81) * r * r + 0.1012;
  const double T = 0.2806 + 0.58115 + r * M * 0.0045;
  const double w0 = 3.0 / r;
  CHECK(st == PLANT_STALLED, "coasting ends stalled, status %d", st);
  CHECK(rel(out(p, PLANT_O_TIME), J * w0 / T) < 1e-9, "stop time %.12g vs %.12g", out(p, PLANT_O_TIME), J * w0 / T);
  CHECK(rel(out(p, PLANT_O_DISTANCE), r * J * w0 * w0 / (2 * T)) < 1e-9, "stop distance %.12g vs %.12g",
        out(p, PLANT_O_DISTANCE), r * J * w0 * w0 / (2 * T));
  CHECK(out(p, PLANT_O_SPEED) == 0.0, "at rest exactly, speed %g", out(p, PLANT_O_SPEED));
  CHECK(out(p, PLANT_O_BALANCE) < 1e-9, "energy balance %g", out(p, PLANT_O_BALANCE));
  plant_destroy(p);
}

/* Static friction holds the bike on a gentle slope; on a steep one it rolls back. */
static void test_hold_and_roll_back(void) {
  const double x[] = {0.0}, gentle[] = {0.001}, steep[] = {0.05};
  plant *p = plant_create();
  plant_set(p, PLANT_S_MODE, PLANT_MODE_MANUAL);
  plant_set(p, PLANT_S_STOP_LOW_ON, 0);
  plant_set_grade_table(p, x, gentle, 1);
  plant_reset(p);
  CHECK(plant_status_of(p) == PLANT_STALLED, "held on 0.1 %% slope, status %d", plant_status_of(p));
  plant_set_grade_table(p, x, steep, 1);
  plant_reset(p);
  plant_advance_adaptive(p, 60.0);
  CHECK(out(p, PLANT_O_SPEED) < -0.1, "rolls back on a 5 %% slope, speed %g", out(p, PLANT_O_SPEED));
  CHECK(out(p, PLANT_O_CURRENT) <= 0.0, "manual mode never draws current, i = %g", out(p, PLANT_O_CURRENT));
  CHECK(out(p, PLANT_O_BALANCE) < 1e-9, "energy balance %g", out(p, PLANT_O_BALANCE));
  plant_destroy(p);
}

/* The mode clamps hold over a whole hilly ride, sampled every second. */
static void test_mode_clamps(void) {
  for (int mode = 0; mode < 3; ++mode) {
    plant *p = plant_create();
    set_s3(p);
    plant_set(p, PLANT_S_MODE, mode);
    if (mode == PLANT_MODE_MANUAL) {
      plant_set(p, PLANT_S_PEDAL_TORQUE, 20);
      plant_set(p, PLANT_S_MAX_TIME, 4000);
    }
    plant_reset(p);
    plant_record(p, 1.0);
    plant_advance_adaptive(p, 1e9);
    const double *s = plant_series(p);
    const int rows = plant_series_rows(p), cols = plant_series_cols();
    double imin = 1e9, imax = -1e9;
    for (int r = 0; r < rows; ++r) {
      imin = fmin(imin, s[r * cols + PLANT_C_CURRENT]);
      imax = fmax(imax, s[r * cols + PLANT_C_CURRENT]);
    }
    if (mode == PLANT_MODE_BATTERY) CHECK(imin >= 0.0, "battery mode: min current %g", imin);
    if (mode == PLANT_MODE_MANUAL) CHECK(imax <= 0.0, "manual mode: max current %g", imax);
    if (mode == PLANT_MODE_REGEN) CHECK(imin < -0.5 && imax > 0.5, "regen: current %g..%g both ways", imin, imax);
    CHECK(rows > 100, "mode %d: %d rows recorded", mode, rows);
    CHECK(out(p, PLANT_O_BALANCE) < 1e-8, "mode %d: energy balance %g", mode, out(p, PLANT_O_BALANCE));
    plant_destroy(p);
  }
}

/* Recording the series reads the dense output and leaves the run untouched. */
static void test_recording_does_not_perturb(void) {
  plant *a = plant_create(), *b = plant_create();
  set_s3(a);
  set_s3(b);
  plant_reset(a);
  plant_reset(b);
  plant_record(b, 7.0);
  plant_advance_adaptive(a, 1e9);
  plant_advance_adaptive(b, 1e9);
  CHECK(out(a, PLANT_O_DISTANCE) == out(b, PLANT_O_DISTANCE), "same final distance with and without recording");
  /* A row at t = 700 s against a run that stops exactly there. */
  plant *c = plant_create();
  set_s3(c);
  plant_set(c, PLANT_S_RTOL, 1e-12);
  plant_reset(c);
  plant_advance_adaptive(c, 700.0);
  const double *row = plant_series(b) + 100 * plant_series_cols();
  CHECK(row[PLANT_C_TIME] == 700.0, "row 100 at t = 700 s, got %g", row[PLANT_C_TIME]);
  CHECK(rel(row[PLANT_C_DISTANCE], out(c, PLANT_O_DISTANCE)) < 1e-8, "dense distance %.12g vs %.12g",
        row[PLANT_C_DISTANCE], out(c, PLANT_O_DISTANCE));
  CHECK(rel(row[PLANT_C_SPEED], out(c, PLANT_O_SPEED)) < 1e-7, "dense speed %.12g vs %.12g", row[PLANT_C_SPEED],
        out(c, PLANT_O_SPEED));
  plant_destroy(a);
  plant_destroy(b);
  plant_destroy(c);
}

/* Plants share nothing: interleaving two gives what each gives alone. */
static void test_independent_instances(void) {
  plant *a = plant_create(), *b = plant_create(), *solo = plant_create();
  plant_set(b, PLANT_S_RIDER_WEIGHT, 800.0);
  plant_reset(a);
  plant_reset(b);
  plant_reset(solo);
  for (int k = 0; k < 20000; ++k) {
    plant_step_fixed(a, 0.05);
    plant_step_fixed(b, 0.05);
    plant_step_fixed(solo, 0.05);
  }
  CHECK(memcmp(plant_outputs(a), plant_outputs(solo), sizeof(double) * PLANT_NOUTPUTS) == 0,
        "interleaved plant equals a solo plant bit for bit");
  CHECK(out(b, PLANT_O_DISTANCE) != out(a, PLANT_O_DISTANCE), "the other plant went its own way");
  plant_destroy(a);
  plant_destroy(b);
  plant_destroy(solo);
}

/* Fixed steps also stop exactly on events and split at grade steps, so they
 * agree with the adaptive run. */
static void test_fixed_matches_adaptive(void) {
  plant *a = plant_create(), *f = plant_create();
  set_s3(a);
  set_s3(f);
  plant_reset(a);
  plant_reset(f);
  plant_advance_adaptive(a, 1e9);
  while (plant_status_of(f) == PLANT_RUNNING) plant_advance_fixed(f, 0.1, 1000);
  CHECK(rel(out(f, PLANT_O_DISTANCE), out(a, PLANT_O_DISTANCE)) < 1e-7, "fixed %.12g vs adaptive %.12g m",
        out(f, PLANT_O_DISTANCE), out(a, PLANT_O_DISTANCE));
  CHECK(fabs(out(f, PLANT_O_VOLTAGE) - 40.0) < 1e-9, "fixed run ends at 40 V: %.15g", out(f, PLANT_O_VOLTAGE));
  plant_destroy(a);
  plant_destroy(f);
}

/* Many short constant-angle segments (a route's derived grade): every breakpoint is
 * an event, and the adaptive run must match one with a single long segment. Once
 * the step grew without bound here and root-finding ping-ponged between guards. */
static void test_many_short_segments(void) {
  enum { N = 1500 };
  static double x[N + 2], a[N + 2];
  for (int k = 0; k <= N; ++k) {
    x[k] = 10.0 * k;
    a[k] = -0.02;
  }
  x[N + 1] = 10.0 * N;
  a[N + 1] = 0.0;
  const double x2[] = {0.0, 10.0 * N, 10.0 * N}, a2[] = {-0.02, -0.02, 0.0};
  plant *p = plant_create(), *q = plant_create();
  plant_set_grade_table(p, x, a, N + 2);
  plant_set_grade_table(q, x2, a2, 3);
  plant_reset(p);
  plant_reset(q);
  plant_advance_adaptive(p, 1e9);
  plant_advance_adaptive(q, 1e9);
  CHECK(rel(out(p, PLANT_O_DISTANCE), out(q, PLANT_O_DISTANCE)) < 1e-8, "segmented %.12g vs single %.12g m",
        out(p, PLANT_O_DISTANCE), out(q, PLANT_O_DISTANCE));
  CHECK(out(p, PLANT_O_EVENTS) >= N, "every breakpoint is an event: %g", out(p, PLANT_O_EVENTS));
  CHECK(out(p, PLANT_O_BALANCE) < 1e-9, "energy balance %g", out(p, PLANT_O_BALANCE));
  plant_destroy(p);
  plant_destroy(q);
}

static void test_bad_input(void) {
  plant *p = plant_create();
  CHECK(plant_set(p, PLANT_S_GEAR, 5.0) == -1 && strstr(plant_error(p), "gear_ratio"), "gear 5: %s",
        plant_error(p));
  CHECK(plant_set(p, PLANT_S_RIDER_WEIGHT, NAN) == -1 && strstr(plant_error(p), "rider_weight_n"), "NaN: %s",
        plant_error(p));
  CHECK(plant_set(p, PLANT_S_RIDER_WEIGHT, -1.0) == -1, "negative weight refused");
  CHECK(plant_set(p, PLANT_S_MODE, 1.5) == -1 && strstr(plant_error(p), "drive_mode"), "mode 1.5: %s",
        plant_error(p));
  CHECK(plant_get(p, PLANT_S_GEAR) == 1.4, "a refused value leaves the old one");
  /* A limit moved behind the present state ends the run instead of never firing. */
  plant_reset(p);
  plant_advance_fixed(p, 0.1, 100);
  plant_set(p, PLANT_S_MAX_DISTANCE, 1.0);
  CHECK(plant_status_of(p) == PLANT_STOP_DISTANCE, "max distance behind the bike stops it, status %d",
        plant_status_of(p));
  plant_set(p, PLANT_S_START_VOLTAGE, 38.0);
  plant_set(p, PLANT_S_MAX_DISTANCE, 1e9);
  plant_reset(p);
  CHECK(plant_status_of(p) == PLANT_STOP_VOLTAGE_LOW, "a start below the lower limit ends at once, status %d",
        plant_status_of(p));
  plant_set(p, PLANT_S_START_VOLTAGE, 50.0);
  const double xs[] = {0, 10, 5}, as[] = {0, 0, 0};
  CHECK(plant_set_grade_table(p, xs, as, 3) == -1 && strstr(plant_error(p), "decreases at point 2"), "%s",
        plant_error(p));
  const double xn[] = {0, NAN}, an[] = {0, 0};
  CHECK(plant_set_grade_table(p, xn, an, 2) == -1 && strstr(plant_error(p), "point 1"), "%s", plant_error(p));
  const double xa[] = {0}, aa[] = {1.0};
  CHECK(plant_set_grade_table(p, xa, aa, 1) == -1 && strstr(plant_error(p), "angle"), "%s", plant_error(p));
  /* A violently unstable fixed step: whatever happens, no output is ever non-finite. */
  plant_set(p, PLANT_S_MODEL, PLANT_MODEL_CORRECTED);
  plant_set(p, PLANT_S_JR, 1e-6);
  plant_set(p, PLANT_S_JF, 0.0);
  plant_set(p, PLANT_S_BIKE_MASS, 0.0);
  plant_set(p, PLANT_S_RIDER_WEIGHT, 0.0);
  plant_reset(p);
  for (int k = 0; k < 2000 && plant_status_of(p) == PLANT_RUNNING; ++k) plant_step_fixed(p, 1.0);
  int finite = 1;
  for (int k = 0; k < PLANT_NOUTPUTS; ++k) finite &= isfinite(plant_outputs(p)[k]) ? 1 : 0;
  CHECK(finite, "outputs stay finite after a numeric error");
  plant_destroy(p);
}

/* ---- open circuit (drive mode 3, the board's relays all open) ---------------- */

/* With the relays open no current flows whatever the battery holds: the full battery
 * coasts down exactly as the empty one of test_coast_to_rest (t = J·ω0/T, x = r·J·ω0²/2T),
 * and not one coulomb or joule leaves it. */
static void test_open_circuit_coast(int adaptive) {
  plant *p = plant_create();
  plant_set(p, PLANT_S_MODE, PLANT_MODE_OPEN);
  plant_set(p, PLANT_S_MODEL, PLANT_MODEL_CORRECTED);
  plant_set(p, PLANT_S_START_SPEED, 3.0);
  plant_reset(p);
  plant_record(p, 0.5);
  int st;
  if (adaptive)
    st = plant_advance_adaptive(p, 1e9);
  else
    while ((st = plant_advance_fixed(p, 0.05, 100)) == PLANT_RUNNING) {
    }
  const double M = 40.257 * 9.81 + 700.0, r = 0.3345;
  const double J = 0.1194 + (M / 9.81) * r * r + 0.1012;
  const double T = 0.2806 + 0.58115 + r * M * 0.0045;
  const double w0 = 3.0 / r;
  const char *how = adaptive ? "adaptive" : "fixed";
  CHECK(st == PLANT_STALLED, "%s: open-circuit coast ends stalled, status %d", how, st);
  CHECK(rel(out(p, PLANT_O_TIME), J * w0 / T) < 1e-9, "%s: stop time %.12g vs %.12g", how, out(p, PLANT_O_TIME),
        J * w0 / T);
  CHECK(rel(out(p, PLANT_O_DISTANCE), r * J * w0 * w0 / (2 * T)) < 1e-9, "%s: stop distance %.12g vs %.12g", how,
        out(p, PLANT_O_DISTANCE), r * J * w0 * w0 / (2 * T));
  const double *s = plant_series(p);
  const int rows = plant_series_rows(p), cols = plant_series_cols();
  int nonzero = 0;
  for (int k = 0; k < rows; ++k) nonzero += s[k * cols + PLANT_C_CURRENT] != 0.0;
  CHECK(rows > 20 && nonzero == 0, "%s: current exactly 0 in all %d rows (%d not)", how, rows, nonzero);
  CHECK(out(p, PLANT_O_VOLTAGE) == 50.0 && out(p, PLANT_O_CHARGE_OUT) == 0.0, "%s: battery untouched, %.17g V",
        how, out(p, PLANT_O_VOLTAGE));
  CHECK(out(p, PLANT_O_BATT_OUT) == 0.0 && out(p, PLANT_O_BATT_IN) == 0.0 && out(p, PLANT_O_RE_LOSS) == 0.0,
        "%s: no battery exchange and no Re loss: %g %g %g", how, out(p, PLANT_O_BATT_OUT), out(p, PLANT_O_BATT_IN),
        out(p, PLANT_O_RE_LOSS));
  CHECK(out(p, PLANT_O_CLAMPED) == 1.0 && out(p, PLANT_O_MODE) == PLANT_MODE_OPEN, "open mode reports the clamp");
  /* All the kinetic energy went into friction and rolling. */
  const double lost = out(p, PLANT_O_FRIC_REAR) + out(p, PLANT_O_FRIC_FRONT) + out(p, PLANT_O_ROLLING);
  CHECK(rel(lost, 0.5 * J * w0 * w0) < 1e-9, "%s: frictions took ½Jω0² = %.12g J, got %.12g", how,
        0.5 * J * w0 * w0, lost);
  plant_destroy(p);
}

/* Into and out of the open circuit mid-ride, from each other mode: while open the
 * current is 0 at every step and the charge frozen bit for bit; on the flat the wheel
 * slows linearly, ω(t) = ω1 − T·t/J (thesis variant, the state the ride had); the
 * mode after it takes over at the next step; the ledger balances throughout. */
static void test_open_circuit_switching(void) {
  const double dt = 0.05;
  const double M = 40.257 * 9.81 + 700.0, r = 0.3345;
  const double J = 0.1194 * (1.0 + M * r * r / 0.1194 + 0.1012 / 0.1194);
  const double T = 0.2806 + 0.58115 + r * M * 0.0045;
  for (int from = 0; from < 3; ++from) {
    plant *p = plant_create();
    plant_set(p, PLANT_S_MODE, from);
    plant_set(p, PLANT_S_START_SPEED, 2.5);
    if (from == PLANT_MODE_MANUAL) {
      plant_set(p, PLANT_S_PEDAL_TORQUE, 20.0);
      plant_set(p, PLANT_S_START_VOLTAGE, 45.0);
      plant_set(p, PLANT_S_STOP_LOW_ON, 0);
    }
    plant_reset(p);
    plant_advance_fixed(p, dt, 2000);
    const double i_before = out(p, PLANT_O_CURRENT);
    CHECK(i_before != 0.0, "mode %d: current before the switch %g", from, i_before);
    if (from == PLANT_MODE_MANUAL) plant_set(p, PLANT_S_PEDAL_TORQUE, 0.0);
    const double events0 = out(p, PLANT_O_EVENTS);
    plant_set(p, PLANT_S_MODE, PLANT_MODE_OPEN);
    CHECK(out(p, PLANT_O_CURRENT) == 0.0, "mode %d → open: current 0 at once, %g", from, out(p, PLANT_O_CURRENT));
    const double q = out(p, PLANT_O_CHARGE_OUT), w1 = out(p, PLANT_O_WHEEL_OMEGA), t1 = out(p, PLANT_O_TIME);
    const double bout = out(p, PLANT_O_BATT_OUT), bin = out(p, PLANT_O_BATT_IN);
    int bad = 0;
    for (int k = 0; k < 100; ++k) {
      plant_step_fixed(p, dt);
      bad += out(p, PLANT_O_CURRENT) != 0.0 || out(p, PLANT_O_CHARGE_OUT) != q;
    }
    CHECK(bad == 0, "mode %d → open: %d of 100 steps had current or a charge change", from, bad);
    CHECK(out(p, PLANT_O_BATT_OUT) == bout && out(p, PLANT_O_BATT_IN) == bin, "mode %d: ledger's battery side frozen",
          from);
    CHECK(out(p, PLANT_O_EVENTS) == events0, "mode %d: no event while coasting open (%g → %g)", from, events0,
          out(p, PLANT_O_EVENTS));
    const double w_cf = w1 - T * (out(p, PLANT_O_TIME) - t1) / J;
    CHECK(rel(out(p, PLANT_O_WHEEL_OMEGA), w_cf) < 1e-12, "mode %d: open coast ω %.15g vs closed form %.15g", from,
          out(p, PLANT_O_WHEEL_OMEGA), w_cf);
    CHECK(out(p, PLANT_O_BALANCE) < 1e-9, "mode %d: balance while open %g", from, out(p, PLANT_O_BALANCE));
    /* Out again into the mode it came from: its current returns at the next step. */
    if (from == PLANT_MODE_MANUAL) plant_set(p, PLANT_S_PEDAL_TORQUE, 20.0);
    plant_set(p, PLANT_S_MODE, from);
    plant_step_fixed(p, dt);
    const double i_after = out(p, PLANT_O_CURRENT);
    CHECK(from == PLANT_MODE_MANUAL ? i_after < 0.0 : i_after > 0.0, "open → mode %d: current %g", from, i_after);
    CHECK(out(p, PLANT_O_CHARGE_OUT) != q, "open → mode %d: the battery is back in the circuit", from);
    plant_advance_fixed(p, dt, 2000);
    CHECK(out(p, PLANT_O_BALANCE) < 1e-9, "mode %d: balance after leaving open %g", from, out(p, PLANT_O_BALANCE));
    plant_destroy(p);
  }
}

/* Downhill, regeneration charges; opened, the bike runs free (no motor braking) with
 * the constant acceleration r·(M·sin|θ| − friction/r…)/J of a 1-DOF slope; back in
 * regeneration it charges again. */
static void test_open_circuit_descent(void) {
  const double x[] = {0.0}, a[] = {-0.03};
  plant *p = plant_create();
  plant_set_grade_table(p, x, a, 1);
  plant_set(p, PLANT_S_MODE, PLANT_MODE_REGEN);
  plant_set(p, PLANT_S_MODEL, PLANT_MODEL_CORRECTED);
  plant_set(p, PLANT_S_STOP_LOW_ON, 0);
  plant_reset(p);
  plant_advance_adaptive(p, 300.0);
  CHECK(out(p, PLANT_O_CURRENT) < 0.0, "regeneration on the descent charges: %g A", out(p, PLANT_O_CURRENT));
  plant_set(p, PLANT_S_MODE, PLANT_MODE_OPEN);
  const double w1 = out(p, PLANT_O_WHEEL_OMEGA), t1 = out(p, PLANT_O_TIME), bin = out(p, PLANT_O_BATT_IN);
  plant_advance_adaptive(p, 310.0);
  const double M = 40.257 * 9.81 + 700.0, r = 0.3345;
  const double J = 0.1194 + (M / 9.81) * r * r + 0.1012;
  const double T = 0.2806 + 0.58115 + r * M * 0.0045 * det_cos(-0.03) - r * M * det_sin(0.03);
  const double w_cf = w1 - T * (out(p, PLANT_O_TIME) - t1) / J;
  CHECK(out(p, PLANT_O_TIME) == 310.0, "adaptive run reaches 310 s: %.17g", out(p, PLANT_O_TIME));
  CHECK(rel(out(p, PLANT_O_WHEEL_OMEGA), w_cf) < 1e-9, "free run ω %.15g vs %.15g", out(p, PLANT_O_WHEEL_OMEGA),
        w_cf);
  CHECK(out(p, PLANT_O_WHEEL_OMEGA) > w1, "opened on the descent, the bike speeds up");
  CHECK(out(p, PLANT_O_BATT_IN) == bin && out(p, PLANT_O_CURRENT) == 0.0, "no charge while open");
  plant_set(p, PLANT_S_MODE, PLANT_MODE_REGEN);
  plant_advance_adaptive(p, 320.0);
  CHECK(out(p, PLANT_O_CURRENT) < 0.0 && out(p, PLANT_O_BATT_IN) > bin, "regeneration again: %g A",
        out(p, PLANT_O_CURRENT));
  CHECK(out(p, PLANT_O_BALANCE) < 1e-9, "balance %g", out(p, PLANT_O_BALANCE));
  plant_destroy(p);
}

/* Stalled, only the clock moves (plant_hold_stalled), up to max_time_s. */
static void test_hold_stalled(void) {
  plant *p = plant_create();
  plant_set(p, PLANT_S_MODE, PLANT_MODE_OPEN);
  plant_set(p, PLANT_S_MAX_TIME, 1.0);
  plant_reset(p);
  CHECK(plant_status_of(p) == PLANT_STALLED, "open at rest on the flat stalls at once, status %d", plant_status_of(p));
  double before[PLANT_NOUTPUTS];
  memcpy(before, plant_outputs(p), sizeof before);
  plant_record(p, 0.25);
  for (int k = 0; k < 15; ++k) plant_hold_stalled(p, 0.05);
  CHECK(fabs(out(p, PLANT_O_TIME) - 0.75) < 1e-12, "clock at %.17g after 15 × 0.05 s", out(p, PLANT_O_TIME));
  int same = 1;
  for (int k = 0; k < PLANT_NOUTPUTS; ++k)
    if (k != PLANT_O_TIME) same &= before[k] == plant_outputs(p)[k];
  CHECK(same, "every other output unchanged while held");
  CHECK(plant_series_rows(p) == 4, "rows at 0, 0.25, 0.5, 0.75 s: %d", plant_series_rows(p));
  for (int k = 0; k < 10; ++k) plant_hold_stalled(p, 0.05);
  CHECK(plant_status_of(p) == PLANT_STOP_TIME && out(p, PLANT_O_TIME) == 1.0, "ends at max_time: status %d t %.17g",
        plant_status_of(p), out(p, PLANT_O_TIME));
  plant_destroy(p);
  plant *q = plant_create();
  plant_reset(q);
  plant_hold_stalled(q, 1.0);
  CHECK(out(q, PLANT_O_TIME) == 0.0, "a running plant is not held");
  CHECK(plant_set(q, PLANT_S_MODE, 4.0) == -1 && strstr(plant_error(q), "0 to 3"), "mode 4 refused: %s",
        plant_error(q));
  plant_destroy(q);
}

/* ---- the dispatcher (plant.c): checks before any model, and model switching ---------- */

/* Choices and counts take whole numbers only, with the field named and the old value kept. */
static void test_whole_numbers(void) {
  plant *p = plant_create();
  const int ids[] = {PLANT_S_BATT_SERIES, PLANT_S_BATT_PARALLEL, PLANT_S_PAS_LEVEL, PLANT_S_STOP_LOW_ON,
                     PLANT_S_MODEL, PLANT_S_BATT_CHEM, PLANT_S_CHAIN_ON};
  for (unsigned k = 0; k < sizeof ids / sizeof ids[0]; ++k) {
    const int id = ids[k];
    const double before = plant_get(p, id);
    const double v = plant_setting_min(id) + 0.5;
    CHECK(plant_set(p, id, v) == -1 && strstr(plant_error(p), plant_setting_name(id)),
          "%s = %g is refused with its name: %s", plant_setting_name(id), v, plant_error(p));
    CHECK(plant_get(p, id) == before, "%s keeps its old value", plant_setting_name(id));
  }
  CHECK(plant_set(p, PLANT_S_BATT_SERIES, 2.5) == -1 && strstr(plant_error(p), "whole number"),
        "2.5 cells: %s", plant_error(p));
  CHECK(plant_set(p, PLANT_S_BATT_SERIES, 12.0) == 0, "12 cells accepted");
  CHECK(plant_set(p, PLANT_S_GEAR, 2.5) == 0, "a ratio is not a count: 2.5 accepted");
  plant_destroy(p);
}

static void ride_s3(plant *p, int fixed) {
  set_s3(p);
  plant_reset(p);
  if (fixed)
    plant_advance_fixed(p, 0.1, 1000000);
  else
    plant_advance_adaptive(p, 1e9);
}

/* A plant that has run the road model and come back gives the thesis bit for bit, and the
 * road tables it was given in between leave the thesis alone. */
static void test_switch_models(void) {
  for (int fixed = 0; fixed < 2; ++fixed) {
    plant *ref = plant_create();
    ride_s3(ref, fixed);
    plant *p = plant_create();
    CHECK(plant_set(p, PLANT_S_MODEL, PLANT_MODEL_ROAD) == 0, "road model accepted: %s", plant_error(p));
    const double hx[] = {0.0, 1000.0}, hv[] = {0.0, 1.0}, cx[] = {0.0}, cv[] = {0.02}, stops[] = {500.0};
    plant_set_heading_table(p, hx, hv, 2);
    plant_set_surface_table(p, cx, cv, 1);
    plant_set_stops(p, stops, 1);
    ride_s3(p, fixed);
    CHECK(plant_outputs(p)[PLANT_O_MODE] == plant_get(p, PLANT_S_MODE), "road outputs are the road's");
    CHECK(plant_set(p, PLANT_S_MODEL, PLANT_MODEL_THESIS) == 0, "back to the thesis");
    CHECK(plant_outputs(p)[PLANT_O_TIME] == 0.0 && plant_status_of(p) == PLANT_RUNNING,
          "switching family restarts the thesis at t = 0 (t = %g)", plant_outputs(p)[PLANT_O_TIME]);
    ride_s3(p, fixed);
    int same = 1;
    for (int k = 0; k < PLANT_NOUTPUTS; ++k) same &= plant_outputs(p)[k] == plant_outputs(ref)[k] ||
                                                     (isnan(plant_outputs(p)[k]) && isnan(plant_outputs(ref)[k]));
    CHECK(same, "%s: the thesis after a road ride equals a fresh plant bit for bit (distance %.17g vs %.17g)",
          fixed ? "fixed" : "adaptive", out(p, PLANT_O_DISTANCE), out(ref, PLANT_O_DISTANCE));
    CHECK(plant_set_heading_table(p, hx, hv, 2) == 0, "the thesis accepts and ignores a heading table");
    plant_destroy(p);
    plant_destroy(ref);
  }
}

/* The grade table goes to both models: the road model sees the grade the thesis does. */
static void test_grade_to_both(void) {
  plant *p = plant_create();
  const double x[] = {0.0, 100.0}, a[] = {0.03, 0.03};
  CHECK(plant_set_grade_table(p, x, a, 2) == 0, "grade table accepted");
  CHECK(plant_set(p, PLANT_S_MODEL, PLANT_MODEL_ROAD) == 0, "road: %s", plant_error(p));
  plant_reset(p);
  CHECK(out(p, PLANT_O_GRADE) == 0.03, "road grade at the start %g, table 0.03", out(p, PLANT_O_GRADE));
  /* A road cross-field rule refuses the value that breaks it, naming the field; the old value stays. */
  const double hi = plant_get(p, PLANT_S_CADENCE_HI);
  CHECK(plant_set(p, PLANT_S_CADENCE_LO, hi + 5.0) == -1 && strstr(plant_error(p), "rider_cadence_lo_rpm"),
        "cadence band inverted: %s", plant_error(p));
  CHECK(plant_get(p, PLANT_S_CADENCE_LO) < hi, "the refused value left the old one");
  plant_destroy(p);
}

int main(void) {
  test_detmath();
  test_flat_steady_state(PLANT_MODEL_THESIS);
  test_flat_steady_state(PLANT_MODEL_CORRECTED);
  test_launch_peak();
  test_battery_stop_exact();
  test_coast_to_rest();
  test_hold_and_roll_back();
  test_mode_clamps();
  test_recording_does_not_perturb();
  test_independent_instances();
  test_fixed_matches_adaptive();
  test_many_short_segments();
  test_bad_input();
  test_open_circuit_coast(1);
  test_open_circuit_coast(0);
  test_open_circuit_switching();
  test_open_circuit_descent();
  test_hold_stalled();
  test_whole_numbers();
  test_switch_models();
  test_grade_to_both();
  return check_summary("native plant");
}
