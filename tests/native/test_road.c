/*
 * C unit tests of the road model (model_variant 2: native/road.c and native/road_*.c)
 * through the public plant API, against closed forms, conservation of energy, the thesis's
 * generator curves and physical sanity. Run from native/ (reads ../tests/fixtures/road/).
 * Prints "N passed, N failed" and exits non-zero on any failure.
 */
#include "detmath.h"
#include "hybrid.h"
#include "plant.h"
#include "road_battery.h"
#include "road_blend.h"
#include "road_controller.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

static const double MPH = 0.44704; /* m/s */
static const double TWO_PI = 6.283185307179586;

static double rel(double a, double b) { return fabs(a - b) / fmax(fabs(b), 1e-300); }
static double out(const plant *p, int id) { return plant_outputs(p)[id]; }

static int set(plant *p, const char *name, double v) {
  const int id = plant_setting_by_name(name);
  if (id < 0 || plant_set(p, id, v) != 0) {
    printf("setup: %s = %g refused: %s\n", name, v, plant_error(p));
    return -1;
  }
  return 0;
}

static plant *road_plant(void) {
  plant *p = plant_create();
  set(p, "model_variant", 2);
  return p;
}

/* ---- the route fixture ---------------------------------------------------------------- */

typedef struct {
  double *gx, *ga, *st;
  int gn, ns;
  double length;
} fixture;

static int load_fixture(const char *path, fixture *f) {
  FILE *fp = fopen(path, "r");
  memset(f, 0, sizeof *f);
  if (!fp) return -1;
  char line[256];
  int ok = 1;
  while (ok && fgets(line, sizeof line, fp)) {
    int n;
    if (line[0] == '#') continue;
    if (sscanf(line, "grade %d", &n) == 1) {
      f->gn = n;
      f->gx = malloc(sizeof(double) * (size_t)(n ? n : 1));
      f->ga = malloc(sizeof(double) * (size_t)(n ? n : 1));
      for (int k = 0; k < n && ok; ++k) ok = fgets(line, sizeof line, fp) && sscanf(line, "%lf %lf", &f->gx[k], &f->ga[k]) == 2;
    } else if (sscanf(line, "stops %d", &n) == 1) {
      f->ns = n;
      f->st = malloc(sizeof(double) * (size_t)(n ? n : 1));
      for (int k = 0; k < n && ok; ++k) ok = fgets(line, sizeof line, fp) && sscanf(line, "%lf", &f->st[k]) == 1;
    } else {
      sscanf(line, "length %lf", &f->length);
    }
  }
  fclose(fp);
  return ok && f->gn > 0 ? 0 : -1;
}

static void free_fixture(fixture *f) {
  free(f->gx);
  free(f->ga);
  free(f->st);
}

/* ---- deterministic maths ------------------------------------------------------------------ */

static void test_detmath(void) {
  double we = 0, wl = 0, wc = 0;
  for (double x = -700.0; x < 700.0; x += 0.0731) we = fmax(we, rel(det_exp(x), exp(x)));
  for (double x = 1e-300; x < 1e300; x *= 1.37) wl = fmax(wl, fabs(det_log(x) - log(x)) / fmax(1.0, fabs(log(x))));
  for (double x = -40.0; x < 40.0; x += 0.0123) wc = fmax(wc, fabs(det_cos_any(x) - cos(x)));
  CHECK(we < 1e-15, "det_exp off libm by %g relative", we);
  CHECK(wl < 1e-15, "det_log off libm by %g (relative, absolute below 1)", wl);
  CHECK(wc < 1e-14, "det_cos_any off libm by %g", wc);
  CHECK(det_exp(-800.0) == 0.0 && isfinite(det_exp(800.0)) && isfinite(det_log(0.0)), "det_exp/det_log clamp");
  /* Peukert's factor from its tables (road_battery.h rb_peukert) against libm's pow, for lead-acid's
   * k and beyond, z = I/I_rated from 1 to past its table (2^24). */
  double set[PLANT_NSETTINGS];
  plant *p = plant_create();
  for (int id = 0; id < PLANT_NSETTINGS; ++id) set[id] = plant_get(p, id);
  plant_destroy(p);
  const double ks[] = {1.0001, 1.05, 1.15, 1.3, 1.5};
  double wp = 0.0;
  for (int q = 0; q < 5; ++q) {
    set[PLANT_S_PEUKERT] = ks[q];
    rb_params bp;
    rb_derive(&bp, set);
    for (double z = 1.0; z < 1e8; z *= 1.0007) wp = fmax(wp, rel(rb_peukert(&bp, z), pow(z, ks[q] - 1.0)));
  }
  CHECK(wp < 2e-15, "Peukert's (I/I_rated)^(k−1) off libm's pow by %g relative (k 1.0001–1.5, z 1–1e8)", wp);
}

/* ---- closed forms --------------------------------------------------------------------------- */

/* Motor open, flat, no bearings, no iron loss, still air of fixed density:
 * m_eff·v̇ = −crr·m·g − ½ρCdA·v², so v(t) = √(a/b)·tan(atan(v0·√(b/a)) − √(ab)·t). */
static void test_coast_down(void) {
  plant *p = road_plant();
  set(p, "drive_mode", PLANT_MODE_OPEN);
  set(p, "tfr_nm", 0);
  set(p, "tff_nm", 0);
  set(p, "motor_loss_const_nm", 0);
  set(p, "motor_loss_visc_nms", 0);
  set(p, "air_density_auto", 0);
  set(p, "start_speed_mps", 10.0);
  set(p, "rtol", 1e-12);
  set(p, "atol_scale", 1e-14);
  plant_reset(p);
  const double r = 0.3345, m = 40.257 + 75.0, m_eff = m + (0.1194 + 0.1012) / (r * r);
  const double a = 0.0065 * m * 9.81 / m_eff, b = 0.5 * 1.204 * 0.55 / m_eff;
  const double k = sqrt(a / b), w = sqrt(a * b), phi = atan(10.0 * sqrt(b / a));
  const double t_stop = phi / w;
  double worst = 0.0;
  for (int j = 1; j <= 20; ++j) {
    const double t = t_stop * j / 21.0;
    plant_advance_adaptive(p, t);
    const double v_cf = k * tan(phi - w * t);
    worst = fmax(worst, rel(out(p, PLANT_O_SPEED), v_cf));
  }
  CHECK(worst < 1e-8, "coast-down speed off the tan closed form by %g relative", worst);
  plant_advance_adaptive(p, 2.0 * t_stop);
  CHECK(plant_status_of(p) == PLANT_STALLED, "coast-down ends stalled (status %d)", plant_status_of(p));
  CHECK(rel(out(p, PLANT_O_TIME), t_stop) < 1e-8, "comes to rest at %.10g s, closed form %.10g s", out(p, PLANT_O_TIME),
        t_stop);
  CHECK(out(p, PLANT_O_BALANCE) < 1e-9, "coast-down ledger closes (%g)", out(p, PLANT_O_BALANCE));
  CHECK(out(p, PLANT_O_BATT_OUT) == 0.0 && out(p, PLANT_O_BATT_IN) == 0.0, "open circuit: no battery energy");
  plant_destroy(p);
}

/* Motor open on a steady descent: m·g·sinθ = crr·m·g·cosθ + (Tfr + Tff + T0 + Kv·v/r)/r + ½ρCdA·v². */
static void test_terminal_descent(void) {
  plant *p = road_plant();
  const double theta = -0.06;
  const double gx[] = {0.0}, ga[] = {theta};
  plant_set_grade_table(p, gx, ga, 1);
  set(p, "drive_mode", PLANT_MODE_OPEN);
  set(p, "air_density_auto", 0);
  plant_reset(p);
  plant_advance_adaptive(p, 3000.0);
  const double r = 0.3345, m = 40.257 + 75.0, g = 9.81;
  const double qa = 0.5 * 1.204 * 0.55, qb = 0.00666 / (r * r);
  const double qc = 0.0065 * m * g * cos(theta) + (0.2806 + 0.58115 + 0.26) / r - m * g * sin(-theta);
  const double v_cf = (-qb + sqrt(qb * qb - 4.0 * qa * qc)) / (2.0 * qa);
  CHECK(rel(out(p, PLANT_O_SPEED), v_cf) < 1e-9, "terminal descent speed %.12g vs closed form %.12g",
        out(p, PLANT_O_SPEED), v_cf);
  CHECK(rel(out(p, PLANT_O_ELEVATION), out(p, PLANT_O_DISTANCE) * sin(theta)) < 1e-9, "elevation = x·sinθ");
  CHECK(out(p, PLANT_O_BALANCE) < 1e-9, "descent ledger closes (%g)", out(p, PLANT_O_BALANCE));
  plant_destroy(p);
}

/* Fixed throttle on the flat with a pack too big to drain: the speed settles where the motor
 * force balances the resistances, with I_m = (d·V_e − E)/(R_w + d²·R0/η), I_b = d·I_m/η. */
static void test_cruise_current(void) {
  plant *p = road_plant();
  const double d = 0.6;
  set(p, "throttle", d);
  set(p, "battery_capacity_ah", 1000.0);
  set(p, "battery_parallel_strings", 100.0);
  set(p, "motor_temp_coeff_per_k", 0.0);
  set(p, "air_density_auto", 0);
  set(p, "rtol", 1e-12);
  plant_reset(p);
  plant_advance_adaptive(p, 1500.0);
  const double r = 0.3345, m = 40.257 + 75.0, ke = 1.295, rw = 0.5, eta = 0.95;
  const double ocv = out(p, PLANT_O_BATT_OCV), soc = out(p, PLANT_O_SOC);
  /* R0 with the knee's polarization resistance K/soc (soc stays near 1 on this pack). */
  const double r0 = 24.0 * (0.003 + 0.001875 / soc) / 100.0, r1 = 24.0 * 0.002 / 100.0;
  /* Steady: v_rc = R1·I_b. Bisection on v for the force balance, independent of the model code. */
  double lo = 0.1, hi = 30.0, ib = 0.0;
  for (int it = 0; it < 200; ++it) {
    const double v = 0.5 * (lo + hi), w = v / r;
    /* I_b depends on v_rc = R1·I_b: iterate the fixed point (contracting: R1 is tiny). */
    double im = 0.0;
    ib = 0.0;
    for (int j = 0; j < 50; ++j) {
      const double ve = ocv - r1 * ib;
      im = (d * ve - ke * w) / (rw + d * d * r0 / eta);
      ib = d * im / eta;
    }
    const double f = ke * im / r - 0.5 * 1.204 * 0.55 * v * v - 0.0065 * m * 9.81 - (0.2806 + 0.58115 + 0.26 + 0.00666 * w) / r;
    if (f > 0.0) lo = v;
    else hi = v;
  }
  CHECK(rel(out(p, PLANT_O_SPEED), lo) < 1e-7, "cruise speed %.10g vs force balance %.10g", out(p, PLANT_O_SPEED), lo);
  CHECK(rel(out(p, PLANT_O_CURRENT), ib) < 1e-6, "cruise current %.10g A vs force balance %.10g A",
        out(p, PLANT_O_CURRENT), ib);
  CHECK(out(p, PLANT_O_CLAMPED) == 0.0, "no controller limit at throttle %.1f", d);
  plant_destroy(p);
}

/* The end-of-discharge knee (road_battery.h): a nearly empty pack cruising at a fixed throttle on the
 * flat carries a steady current I_b; its terminal voltage is E(soc) − (R0 + K/soc)·I_b − v_rc with
 * v_rc = R1·I_b, from the table's OCV (VRLA: 1.950 V a cell at soc 0, 1.975 V at 0.1, linear between). */
static void test_knee_voltage(void) {
  const double ks[2] = {0.001875, 0.0};
  double v_bus[2];
  for (int c = 0; c < 2; ++c) {
    plant *p = road_plant();
    set(p, "throttle", 0.5);
    set(p, "battery_capacity_ah", 1e3);
    set(p, "battery_cell_rpol_ohm", ks[c]);
    set(p, "start_soc", 0.05);
    set(p, "stop_below_on", 0);
    set(p, "air_density_auto", 0);
    set(p, "rtol", 1e-12);
    plant_reset(p);
    plant_advance_adaptive(p, 1500.0); /* 25 RC time constants: v_rc = R1·I_b to e^−25 */
    const double soc = out(p, PLANT_O_SOC), ib = out(p, PLANT_O_CURRENT);
    const double e_cf = 24.0 * (1.950 + (1.975 - 1.950) * soc / 0.1);
    const double vrc = out(p, PLANT_O_BATT_RC_V);
    const double v_cf = e_cf - 24.0 * (0.003 + ks[c] / soc) * ib - vrc;
    /* v_rc follows R1·I_b but lags the slow fall of the current by about τ·dI/dt: 1e-3 relative */
    CHECK(rel(vrc, 24.0 * 0.002 * ib) < 1e-3, "knee: v_rc %.6g V ≈ R1·I_b %.6g V", vrc, 24.0 * 0.002 * ib);
    v_bus[c] = out(p, PLANT_O_VOLTAGE);
    CHECK(rel(out(p, PLANT_O_BATT_OCV), e_cf) < 1e-12, "knee: OCV %.12g vs table %.12g", out(p, PLANT_O_BATT_OCV), e_cf);
    CHECK(rel(v_bus[c], v_cf) < 1e-9, "knee K = %g: V_bus %.12g vs E − (R0 + K/soc)·I − R1·I = %.12g (I %.4g A, soc %.5f)",
          ks[c], v_bus[c], v_cf, ib, soc);
    CHECK(out(p, PLANT_O_BALANCE) < 1e-9, "knee ledger closes (%g)", out(p, PLANT_O_BALANCE));
    plant_destroy(p);
  }
  CHECK(v_bus[0] < v_bus[1] - 1.0, "the knee sags the loaded pack near empty: %.4g V vs %.4g V without", v_bus[0], v_bus[1]);
}

/* The cut-off ends a ride on the knee: the prototype's pack (10 A·h) at half throttle on the flat (about
 * 2.9 A, C/3.5) falls to 43.6 V (1.817 V a cell) before it runs empty (at soc ≈ 0.04 after ≈ 7.4 A·h);
 * without the knee (K = 0) it runs empty first, still at 46.7 V. The
 * pack's rated charge bounds the soc spent: ∫I dt ≤ Q at rates above the rated (Peukert k > 1). */
static void test_knee_cutoff(void) {
  const double ks[2] = {0.001875, 0.0};
  for (int c = 0; c < 2; ++c) {
    plant *p = road_plant();
    set(p, "throttle", 0.5);
    set(p, "battery_cell_rpol_ohm", ks[c]);
    set(p, "stop_below_v", 43.6);
    set(p, "air_density_auto", 0);
    plant_reset(p);
    plant_advance_adaptive(p, 6.0 * 3600.0);
    const double soc = out(p, PLANT_O_SOC), q = out(p, PLANT_O_CHARGE_OUT);
    if (c == 0) {
      CHECK(out(p, PLANT_O_STATUS) == PLANT_STOP_VOLTAGE_LOW && soc > 0.0, "knee: the 43.6 V cut-off ends the ride at soc %.4f (status %g)",
            soc, out(p, PLANT_O_STATUS));
      CHECK(fabs(out(p, PLANT_O_VOLTAGE) - 43.6) < 1e-6, "knee: ends at the cut-off (%.9g V)", out(p, PLANT_O_VOLTAGE));
    } else {
      CHECK(out(p, PLANT_O_STATUS) != PLANT_STOP_VOLTAGE_LOW, "no knee: no cut-off at a few amperes (status %g, soc %.4f, min %.4g V)",
            out(p, PLANT_O_STATUS), soc, out(p, PLANT_O_MIN_VOLTAGE));
    }
    CHECK(q <= 10.0 * 3600.0 * (1.0 + 1e-12), "charge out %.6g C within the rated 36000 C", q);
    CHECK(out(p, PLANT_O_BALANCE) < 1e-9, "knee cut-off ledger closes (%g)", out(p, PLANT_O_BALANCE));
    plant_destroy(p);
  }
}

/* ---- the ledger with every element on --------------------------------------------------------- */

static void every_element(plant *p, const fixture *f) {
  plant_set_grade_table(p, f->gx, f->ga, f->gn);
  plant_set_stops(p, f->st, f->ns);
  /* A heading that turns through the compass, and two surfaces. */
  double hx[64], hh[64];
  for (int k = 0; k < 64; ++k) {
    hx[k] = f->length * k / 63.0;
    hh[k] = 0.37 * k;
  }
  plant_set_heading_table(p, hx, hh, 64);
  const double sx[] = {3000.0, 9000.0, 12000.0}, sc[] = {0.009, 0.005, 0.012};
  plant_set_surface_table(p, sx, sc, 3);
  set(p, "max_distance_m", f->length);
  set(p, "drive_mode", PLANT_MODE_REGEN);
  set(p, "headwind_mps", 1.0);
  set(p, "wind_speed_mps", 3.0);
  set(p, "wind_from_deg", 250.0);
  set(p, "rider_power_w", 100.0);
  set(p, "pas_level", 1.0);
  set(p, "rider_shifts_cvt", 1.0);
  set(p, "rider_speed_limit_mps", 8.0);
  set(p, "rider_target_speed_mps", 8.5);
  set(p, "battery_capacity_ah", 4.0); /* runs low on the way: the rider then pedals and walks the climbs */
  set(p, "stop_below_on", 0.0);
  set(p, "rider_walk_speed_mps", 1.6);
}

static void test_ledger_every_element(const fixture *f) {
  for (int fixed = 0; fixed <= 1; ++fixed) {
    plant *p = road_plant();
    every_element(p, f);
    plant_reset(p);
    if (fixed)
      plant_advance_fixed(p, 0.05, 400000);
    else
      plant_advance_adaptive(p, 1e6);
    const char *how = fixed ? "fixed 0.05 s" : "adaptive";
    CHECK(plant_status_of(p) == PLANT_STOP_DISTANCE, "%s: rides to the route end (status %d, x = %g m: %s)", how,
          plant_status_of(p), out(p, PLANT_O_DISTANCE), plant_error(p));
    CHECK(out(p, PLANT_O_BALANCE) < 1e-9, "%s: ledger closes with every element on (%g)", how, out(p, PLANT_O_BALANCE));
    static const int on[] = {PLANT_O_DRAG_LOSS,   PLANT_O_ROLLING,   PLANT_O_FRIC_REAR, PLANT_O_FRIC_FRONT,
                             PLANT_O_IRON_LOSS,   PLANT_O_COPPER_LOSS, PLANT_O_CTRL_LOSS, PLANT_O_RECT_LOSS,
                             PLANT_O_CONV_LOSS,   PLANT_O_BATT_LOSS, PLANT_O_BRAKE_LOSS, PLANT_O_DRIVETRAIN_LOSS,
                             PLANT_O_PEDAL_WORK,  PLANT_O_BATT_OUT,  PLANT_O_BATT_IN,   PLANT_O_WALK_WORK,
                             PLANT_O_REGEN_ENERGY};
    for (size_t k = 0; k < sizeof on / sizeof on[0]; ++k)
      CHECK(out(p, on[k]) > 0.0, "%s: ledger term %s is in play (%g J)", how, plant_output_name(on[k]), out(p, on[k]));
    CHECK(out(p, PLANT_O_STOPS_MADE) == f->ns, "%s: made all %d stops (%g)", how, f->ns, out(p, PLANT_O_STOPS_MADE));
    CHECK(out(p, PLANT_O_WALK_COUNT) >= 1.0 && out(p, PLANT_O_WALK_DISTANCE) > 0.0, "%s: walked (%g times, %g m)", how,
          out(p, PLANT_O_WALK_COUNT), out(p, PLANT_O_WALK_DISTANCE));
    CHECK(out(p, PLANT_O_MIN_SPEED) >= 0.0, "%s: never backwards", how);
    CHECK(out(p, PLANT_O_MAX_SPEED) <= 8.0 * (1.0 + 1e-6) || out(p, PLANT_O_BRAKE_LOSS) > 0.0, "%s: speed limit", how);
    printf("  ledger %s: balance %.2e, %g steps, %g events, %.0f s, walked %g m, max %.2f m/s\n", how,
           out(p, PLANT_O_BALANCE), out(p, PLANT_O_STEPS), out(p, PLANT_O_EVENTS), out(p, PLANT_O_TIME),
           out(p, PLANT_O_WALK_DISTANCE), out(p, PLANT_O_MAX_SPEED));
    plant_destroy(p);
  }
}

/* ---- the prototype's regeneration chain against figures 6.4/6.5 ------------------------------ */

static void test_chain_figures(void) {
  plant *p = road_plant();
  /* Figures 6.4/6.5, digitised from their axes only (no data table in the thesis): the
   * fastest curve, 23.05 mph (≈ 294 rpm), reaches the top of the 0–40 V axis open-circuit;
   * the power axis ends at 70 W with 15 Ω the top curve at 300 rpm; the current axis at
   * 2.5 A. §6.5 and the conclusion: 10 V of generator output at 6–7 mph. Tolerances are
   * what reading an axis allows: ±10 % on voltage and power, within the current axis. */
  const double ke = plant_get(p, plant_setting_by_name("motor_ke_vs_per_rad"));
  const double vd2 = 2.0 * plant_get(p, plant_setting_by_name("rectifier_diode_drop_v"));
  const double rs = plant_get(p, plant_setting_by_name("motor_r_ohm")) + plant_get(p, plant_setting_by_name("rectifier_source_r_ohm"));
  const double r = 0.3345;
  const double voc_23 = ke * 23.05 * MPH / r - vd2;
  CHECK(fabs(voc_23 - 40.0) < 4.0, "open-circuit rectified voltage at 23.05 mph %.2f V (figure 6.4: ≈ 40 V)", voc_23);
  const double w300 = 300.0 * TWO_PI / 60.0, voc300 = ke * w300 - vd2;
  const double i15 = voc300 / (rs + 15.0), p15 = i15 * i15 * 15.0;
  CHECK(i15 <= 2.5 && i15 > 1.5, "current into 15 Ω at 300 rpm %.2f A (figure 6.4's axis: ≤ 2.5 A)", i15);
  CHECK(p15 > 0.9 * 65.0 && p15 < 1.1 * 70.0, "power into 15 Ω at 300 rpm %.1f W (figure 6.5: 65–70 W)", p15);
  const double p95 = pow(voc300 / (rs + 95.0), 2) * 95.0;
  CHECK(p95 < p15, "less power into 95 Ω (%.1f W) than 15 Ω at 300 rpm", p95);
  const double v10 = (10.0 + vd2) / ke * r / MPH; /* the speed where the rectifier gives 10 V */
  CHECK(v10 > 5.5 && v10 < 7.5, "10 V of rectified output at %.2f mph (§6.5: 6–7 mph)", v10);
  printf("  chain: %.1f V open circuit at 23.05 mph, %.2f A / %.1f W into 15 Ω at 300 rpm, 10 V at %.2f mph\n", voc_23,
         i15, p15, v10);
  /* The chain in the plant: pedal charging at a steady speed under the 10 V threshold gives
   * no charge, above it does. */
  set(p, "drive_mode", PLANT_MODE_MANUAL);
  set(p, "rider_power_w", 60.0);
  set(p, "start_soc", 0.5);
  set(p, "rider_target_speed_mps", 0.95 * v10 * MPH);
  plant_reset(p);
  plant_advance_adaptive(p, 600.0);
  CHECK(out(p, PLANT_O_BATT_IN) == 0.0 && out(p, PLANT_O_REGEN_ENERGY) == 0.0,
        "below the boost's minimum input no charge flows (%g J)", out(p, PLANT_O_BATT_IN));
  set(p, "rider_target_speed_mps", 1.6 * v10 * MPH);
  set(p, "rider_power_w", 400.0);
  plant_reset(p);
  plant_advance_adaptive(p, 600.0);
  CHECK(out(p, PLANT_O_BATT_IN) > 0.0 && out(p, PLANT_O_SOC) > 0.5, "above it the pedals charge the pack (%g J, soc %g)",
        out(p, PLANT_O_BATT_IN), out(p, PLANT_O_SOC));
  CHECK(out(p, PLANT_O_BALANCE) < 1e-9, "pedal charging ledger closes (%g)", out(p, PLANT_O_BALANCE));
  /* Near full the boost's 52 V caps the charge current: I ≤ (52 − OCV + v_rc... )/R0. */
  set(p, "start_soc", 0.999);
  plant_reset(p);
  plant_advance_adaptive(p, 30.0);
  const double r0 = 24.0 * 0.003;
  const double i_cap = (52.0 - (out(p, PLANT_O_BATT_OCV) - out(p, PLANT_O_BATT_RC_V))) / r0;
  CHECK(-out(p, PLANT_O_CURRENT) <= i_cap * (1.0 + 1e-9) && out(p, PLANT_O_VOLTAGE) <= 52.0 + 1e-9,
        "near full the charge current %.3f A stays under the taper %.3f A (terminal %.4f V)", -out(p, PLANT_O_CURRENT),
        i_cap, out(p, PLANT_O_VOLTAGE));
  plant_destroy(p);
}

/* ---- the dwell in closed form ------------------------------------------------------------------ */

/* Standing, the drive off: v̇_rc = −v_rc/τ and C_th·Ṫ_w = −(T_w − T_air)/R_th, integrated here
 * independently (hybrid.h, rtol 1e-13) for the plant's closed-form jump to compare with. */
typedef struct {
  double inv_tau, inv_tth, t_air;
} stand_ode;
static void stand_rhs(void *ctx, const double *x, double *dx) {
  const stand_ode *o = (const stand_ode *)ctx;
  dx[0] = -x[0] * o->inv_tau;
  dx[1] = -(x[1] - o->t_air) * o->inv_tth;
}
static void stand_guards(void *ctx, double t, const double *x, double *g) { (void)ctx, (void)t, (void)x, (void)g; }
static int stand_running(void *ctx) { return ctx != NULL; }
static void stand_events(void *ctx, hy_state *y, const int *c) { (void)ctx, (void)y, (void)c; }
static const hy_system STAND_SYSTEM = {2, 0, 2, stand_rhs, stand_guards, NULL, NULL, stand_running, stand_events, 0};

static void stand_integrated(const plant *p, double vrc0, double tw0, double dt, double *vrc, double *tw) {
  stand_ode o = {1.0 / plant_get(p, plant_setting_by_name("battery_rc_tau_s")),
                 1.0 / (plant_get(p, plant_setting_by_name("motor_rth_kpw")) *
                        plant_get(p, plant_setting_by_name("motor_cth_jpk"))),
                 plant_get(p, plant_setting_by_name("air_temp_c"))};
  hy_state y;
  memset(&y, 0, sizeof y);
  y.x[0] = vrc0;
  y.x[1] = tw0;
  y.rtol = 1e-13;
  y.atol[0] = y.atol[1] = 1e-15;
  hy_advance_adaptive(&STAND_SYSTEM, &o, &y, dt, 1e300, 1000000L);
  *vrc = y.x[0];
  *tw = y.x[1];
}

/* Rides adaptively until the bike stands at its first sign (within 0.25 s of arriving). */
static int ride_to_stand(plant *p) {
  for (double t = 0.25; t < 2000.0; t += 0.25) {
    plant_advance_adaptive(p, t);
    if (out(p, PLANT_O_RIDER_STATE) == 2.0) return 1;
  }
  return 0;
}

static void test_stand_closed_form(void) {
  plant *p = road_plant();
  const double st[] = {600.0};
  plant_set_stops(p, st, 1);
  set(p, "max_distance_m", 1500.0);
  set(p, "rider_stop_dwell_s", 40.0);
  set(p, "battery_rc_tau_s", 15.0); /* relaxing visibly within the dwell */
  plant_reset(p);
  CHECK(ride_to_stand(p), "the bike stands at its sign");
  const double t0 = out(p, PLANT_O_TIME), vrc0 = out(p, PLANT_O_BATT_RC_V), tw0 = out(p, PLANT_O_MOTOR_TEMP);
  const double soc0 = out(p, PLANT_O_SOC), x0 = out(p, PLANT_O_DISTANCE), e0 = out(p, PLANT_O_BATT_OUT),
               cu0 = out(p, PLANT_O_COPPER_LOSS), steps0 = out(p, PLANT_O_STEPS);
  CHECK(vrc0 > 0.1 && tw0 > plant_get(p, plant_setting_by_name("air_temp_c")) + 0.01,
        "standing after a ride: v_rc %.4g V, T_w %.4g °C", vrc0, tw0);
  /* Mid-dwell (a run that ends inside it) and at its end, against the integrated dwell. */
  plant_advance_adaptive(p, t0 + 5.0);
  double vrc, tw;
  stand_integrated(p, vrc0, tw0, 5.0, &vrc, &tw);
  CHECK(out(p, PLANT_O_RIDER_STATE) == 2.0 && out(p, PLANT_O_TIME) == t0 + 5.0, "still standing 5 s on");
  CHECK(fabs(out(p, PLANT_O_BATT_RC_V) - vrc) <= 1e-12 * fabs(vrc0), "v_rc %.15g V, integrated %.15g V",
        out(p, PLANT_O_BATT_RC_V), vrc);
  CHECK(fabs(out(p, PLANT_O_MOTOR_TEMP) - tw) <= 1e-12 * fabs(tw0), "T_w %.15g °C, integrated %.15g °C",
        out(p, PLANT_O_MOTOR_TEMP), tw);
  CHECK(out(p, PLANT_O_SOC) == soc0 && out(p, PLANT_O_DISTANCE) == x0 && out(p, PLANT_O_BATT_OUT) == e0 &&
            out(p, PLANT_O_COPPER_LOSS) == cu0 && out(p, PLANT_O_SPEED) == 0.0,
        "standing: no charge, distance, energy or speed moves");
  CHECK(out(p, PLANT_O_STEPS) == steps0 + 1.0, "one exact step for the 5 s (%g)", out(p, PLANT_O_STEPS) - steps0);
  /* Ride on past the dwell's end: where the pull-away starts, the state is the 40 s closed form
   * (t_stand ≤ t0 is when the bike came to rest). */
  for (double t = t0 + 5.25; out(p, PLANT_O_RIDER_STATE) == 2.0 && t < t0 + 60.0; t += 0.25) plant_advance_adaptive(p, t);
  CHECK(out(p, PLANT_O_RIDER_STATE) == 0.0 && out(p, PLANT_O_TIME) > t0 + 39.0 - 0.25,
        "riding again after the 40 s dwell (t %.3f, came to rest by %.3f)", out(p, PLANT_O_TIME), t0);
  CHECK(out(p, PLANT_O_BALANCE) < 1e-9, "dwell ledger closes (%g)", out(p, PLANT_O_BALANCE));
  plant_destroy(p);

  /* The relaxing terminal voltage crossing a limit during the dwell ends the run there. */
  p = road_plant();
  plant_set_stops(p, st, 1);
  set(p, "max_distance_m", 1500.0);
  set(p, "rider_stop_dwell_s", 40.0);
  set(p, "battery_rc_tau_s", 15.0);
  plant_reset(p);
  ride_to_stand(p);
  const double t1 = out(p, PLANT_O_TIME), vrc1 = out(p, PLANT_O_BATT_RC_V), ocv = out(p, PLANT_O_BATT_OCV);
  const double lim = ocv - 0.5 * vrc1; /* halfway: v_rc has halved, τ·ln 2 after t1 */
  set(p, "stop_above_v", lim);
  set(p, "stop_above_on", 1.0);
  CHECK(plant_status_of(p) == PLANT_RUNNING, "the limit is above the terminal voltage now (%g < %g V)",
        out(p, PLANT_O_VOLTAGE), lim);
  plant_advance_adaptive(p, t1 + 60.0);
  CHECK(plant_status_of(p) == PLANT_STOP_VOLTAGE_HIGH, "the dwell ends the run at the upper limit (status %d)",
        plant_status_of(p));
  CHECK(fabs(out(p, PLANT_O_TIME) - (t1 + 15.0 * log(2.0))) < 1e-9 * t1, "at %.12g s, closed form %.12g s",
        out(p, PLANT_O_TIME), t1 + 15.0 * log(2.0));
  CHECK(fabs(out(p, PLANT_O_VOLTAGE) - lim) < 1e-9, "at %.12g V (limit %.12g V)", out(p, PLANT_O_VOLTAGE), lim);
  plant_destroy(p);
}

/* ---- stops, walking, rollback, stalls ---------------------------------------------------------- */

static void test_stops(void) {
  plant *p = road_plant();
  const double st[] = {400.0, 900.0, 905.0};
  plant_set_stops(p, st, 3);
  set(p, "max_distance_m", 1500.0);
  set(p, "rider_stop_dwell_s", 7.0);
  plant_reset(p);
  plant_record(p, 0.25);
  plant_advance_adaptive(p, 1e5);
  CHECK(plant_status_of(p) == PLANT_STOP_DISTANCE, "rides to the end (status %d)", plant_status_of(p));
  CHECK(out(p, PLANT_O_STOPS_MADE) == 3.0, "three stops (%g)", out(p, PLANT_O_STOPS_MADE));
  /* The series shows the bike standing still at each sign for the dwell. */
  const double *s = plant_series(p);
  const int n = plant_series_rows(p), nc = plant_series_cols();
  double stood = 0.0, x_stand = -1.0;
  int bad = 0;
  for (int k = 1; k < n; ++k) {
    const double *row = s + (size_t)k * nc;
    if (row[PLANT_C_RIDER_STATE] == 2.0) {
      stood += 0.25;
      if (row[PLANT_C_SPEED] != 0.0) bad++;
      x_stand = row[PLANT_C_DISTANCE];
      int near = 0;
      for (int j = 0; j < 3; ++j) near |= fabs(x_stand - st[j]) < 0.06 || (x_stand < st[j] && x_stand > st[j] - 2.0);
      if (!near) bad++;
    }
  }
  CHECK(bad == 0, "standing rows are at rest, at a sign (%d bad)", bad);
  CHECK(fabs(stood - 21.0) <= 0.75, "stood %.2f s at three 7 s stops", stood);
  CHECK(out(p, PLANT_O_BALANCE) < 1e-9, "stops ledger closes (%g)", out(p, PLANT_O_BALANCE));
  /* Series columns equal the outputs of the same name at the run's last instant. */
  const double *last = s + (size_t)(n - 1) * nc;
  CHECK(last[PLANT_C_TIME] == out(p, PLANT_O_TIME) && last[PLANT_C_SPEED] == out(p, PLANT_O_SPEED) &&
            last[PLANT_C_VOLTAGE] == out(p, PLANT_O_VOLTAGE) && last[PLANT_C_SOC] == out(p, PLANT_O_SOC) &&
            last[PLANT_C_MOTOR_TEMP] == out(p, PLANT_O_MOTOR_TEMP) && last[PLANT_C_GEAR] == out(p, PLANT_O_GEAR) &&
            last[PLANT_C_RIDER_POWER] == out(p, PLANT_O_RIDER_POWER_OUT) &&
            last[PLANT_C_MOTOR_POWER] == out(p, PLANT_O_MOTOR_POWER) &&
            last[PLANT_C_BRAKE_POWER] == out(p, PLANT_O_BRAKE_POWER) &&
            last[PLANT_C_RIDER_STATE] == out(p, PLANT_O_RIDER_STATE),
        "last series row equals the outputs");
  plant_destroy(p);
}

static void test_walk_and_rollback(void) {
  /* A 15 % wall after 200 m of flat: the motor alone cannot climb it at walking pace. */
  const double gx[] = {0.0, 200.0, 200.0, 600.0, 600.0}, ga[] = {0.0, 0.0, 0.149, 0.149, 0.0};
  for (int walks = 0; walks <= 1; ++walks) {
    plant *p = road_plant();
    plant_set_grade_table(p, gx, ga, 5);
    set(p, "ctrl_phase_current_max_a", 8.0);
    set(p, "rider_walks", walks);
    set(p, "max_distance_m", 800.0);
    plant_reset(p);
    plant_advance_adaptive(p, 1e5);
    if (walks) {
      CHECK(plant_status_of(p) == PLANT_STOP_DISTANCE, "walks up and rides on (status %d)", plant_status_of(p));
      CHECK(out(p, PLANT_O_WALK_COUNT) >= 1.0 && out(p, PLANT_O_WALK_DISTANCE) > 300.0,
            "walked the wall (%g m)", out(p, PLANT_O_WALK_DISTANCE));
      CHECK(out(p, PLANT_O_WALK_WORK) > 0.0 && out(p, PLANT_O_BALANCE) < 1e-9, "walking work %g J, ledger %g",
            out(p, PLANT_O_WALK_WORK), out(p, PLANT_O_BALANCE));
      CHECK(rel(out(p, PLANT_O_WALK_TIME), out(p, PLANT_O_WALK_DISTANCE) / 1.3) < 1e-6, "walk time = distance / 1.3 m/s");
    } else {
      CHECK(plant_status_of(p) == PLANT_STOP_WALK, "without walking the ride ends at the wall (status %d)",
            plant_status_of(p));
      CHECK(out(p, PLANT_O_DISTANCE) > 200.0 && out(p, PLANT_O_DISTANCE) < 600.0, "on the wall (%g m)",
            out(p, PLANT_O_DISTANCE));
    }
    CHECK(out(p, PLANT_O_MIN_SPEED) >= 0.0, "never backwards");
    plant_destroy(p);
  }
  /* Motor open, no rider, on a climb, rollback allowed: it rolls back, and the ledger holds. */
  plant *p = road_plant();
  const double cx[] = {0.0}, ca[] = {0.05};
  plant_set_grade_table(p, cx, ca, 1);
  set(p, "drive_mode", PLANT_MODE_OPEN);
  set(p, "allow_rollback", 1);
  set(p, "start_speed_mps", 3.0);
  set(p, "max_time_s", 60.0);
  plant_reset(p);
  plant_advance_adaptive(p, 1e5);
  CHECK(out(p, PLANT_O_SPEED) < 0.0 && out(p, PLANT_O_DISTANCE) < 0.0, "rolls back (v %g, x %g)", out(p, PLANT_O_SPEED),
        out(p, PLANT_O_DISTANCE));
  CHECK(out(p, PLANT_O_BALANCE) < 1e-9, "rollback ledger closes (%g)", out(p, PLANT_O_BALANCE));
  set(p, "allow_rollback", 0);
  plant_reset(p);
  plant_advance_adaptive(p, 1e5);
  CHECK(out(p, PLANT_O_MIN_SPEED) >= 0.0 && out(p, PLANT_O_DISTANCE) > 0.0, "held instead (x %g)",
        out(p, PLANT_O_DISTANCE));
  plant_destroy(p);
  /* Nothing can move it: rider 0, motor open, at rest on the flat. */
  p = road_plant();
  set(p, "drive_mode", PLANT_MODE_OPEN);
  plant_reset(p);
  CHECK(plant_status_of(p) == PLANT_STALLED && out(p, PLANT_O_RIDER_STATE) == 3.0, "stalled at rest (status %d)",
        plant_status_of(p));
  plant_destroy(p);
}

/* ---- the speed rules, held exactly ---------------------------------------------------------------- */

/* A rider with a target, on a route of flat, a climb too steep to hold it, flat, a descent past a
 * higher limit and flat again: held exactly on the target (v = v_t to rounding, not approached),
 * the full drive below it on the climb, coasting from the target up to the limit on the descent and
 * braking there only (the target lies below the limit), then back on the target. */
static void test_speed_hold(void) {
  const double vt = 6.0, vl = 9.0;
  const double gx[] = {0.0, 600.0, 600.0, 1400.0, 1400.0, 2200.0, 2200.0, 3000.0, 3000.0};
  const double ga[] = {0.0, 0.0, 0.15, 0.15, 0.0, 0.0, -0.06, -0.06, 0.0};
  plant *p = road_plant();
  plant_set_grade_table(p, gx, ga, 9);
  set(p, "rider_power_w", 100.0);
  set(p, "rider_target_speed_mps", vt);
  set(p, "rider_speed_limit_mps", vl);
  set(p, "max_distance_m", 4000.0);
  plant_reset(p);
  double hold_err = 0.0, climb_min = 1e9, desc_max = 0.0, back_err = 0.0;
  int brakes_on_limit = 0;
  for (int k = 1; k <= 4000 && plant_status_of(p) == PLANT_RUNNING; ++k) {
    plant_advance_adaptive(p, k * 0.5);
    const double x = out(p, PLANT_O_DISTANCE), v = out(p, PLANT_O_SPEED);
    if (x > 300.0 && x < 590.0) hold_err = fmax(hold_err, fabs(v - vt));
    if (x > 700.0 && x < 1390.0) climb_min = fmin(climb_min, v);
    if (x > 2300.0 && x < 2990.0) desc_max = fmax(desc_max, v);
    if (x > 2600.0 && x < 2990.0 && v == vl && (out(p, PLANT_O_BRAKE_POWER) > 0.0 || out(p, PLANT_O_CURRENT) < 0.0)) brakes_on_limit = 1;
    if (x > 3700.0) back_err = fmax(back_err, fabs(v - vt));
  }
  CHECK(hold_err < 1e-12, "held on the target on the flat: |v − v_t| ≤ %g", hold_err);
  CHECK(climb_min < vt - 0.5, "a 15 %% climb beyond the full drive: the speed falls to %.3f m/s", climb_min);
  CHECK(desc_max <= vl * (1.0 + 1e-9) && desc_max > vl * (1.0 - 1e-9), "a 6 %% descent: coasts up to the limit and holds it (max %.15g)", desc_max);
  CHECK(brakes_on_limit, "on the limit the rider brakes (regeneration or friction)");
  CHECK(back_err < 1e-12, "back on the target after the descent: |v − v_t| ≤ %g", back_err);
  CHECK(out(p, PLANT_O_BALANCE) < 1e-9, "the ledger closes through the holds (%g)", out(p, PLANT_O_BALANCE));
  CHECK(out(p, PLANT_O_MIN_SPEED) >= 0.0 && out(p, PLANT_O_MAX_SPEED) <= vl * (1.0 + 1e-9), "speed in [0, v_lim]: %.6g–%.15g",
        out(p, PLANT_O_MIN_SPEED), out(p, PLANT_O_MAX_SPEED));
  plant_destroy(p);
  /* The limit below the target: the full drive up to the limit, held there, braking on the descent. */
  p = road_plant();
  plant_set_grade_table(p, gx, ga, 9);
  set(p, "rider_power_w", 100.0);
  set(p, "rider_target_speed_mps", 12.0);
  set(p, "rider_speed_limit_mps", 5.0);
  set(p, "max_distance_m", 4000.0);
  plant_reset(p);
  double lim_err = 0.0;
  for (int k = 1; k <= 4000 && plant_status_of(p) == PLANT_RUNNING; ++k) {
    plant_advance_adaptive(p, k * 0.5);
    const double x = out(p, PLANT_O_DISTANCE), v = out(p, PLANT_O_SPEED);
    if ((x > 300.0 && x < 590.0) || (x > 2300.0 && x < 2990.0)) lim_err = fmax(lim_err, fabs(v - 5.0));
  }
  CHECK(lim_err < 1e-12, "held on the limit below the target, on the flat and braking downhill: |v − v_lim| ≤ %g", lim_err);
  CHECK(out(p, PLANT_O_BALANCE) < 1e-9, "the ledger closes on the limit (%g)", out(p, PLANT_O_BALANCE));
  plant_destroy(p);
  /* Starting above the limit: brakes down to it at the stop-sign deceleration, then holds. */
  p = road_plant();
  set(p, "start_speed_mps", 10.0);
  set(p, "rider_speed_limit_mps", 6.0);
  set(p, "rider_stop_decel_mps2", 2.0);
  plant_reset(p);
  plant_advance_adaptive(p, 1.0);
  CHECK(fabs(out(p, PLANT_O_SPEED) - 8.0) < 1e-9, "from 10 m/s above a 6 m/s limit: 8 m/s after 1 s at 2 m/s² (%.12g)",
        out(p, PLANT_O_SPEED));
  plant_advance_adaptive(p, 30.0);
  CHECK(out(p, PLANT_O_SPEED) == 6.0, "then on the limit exactly (%.17g)", out(p, PLANT_O_SPEED));
  CHECK(out(p, PLANT_O_BALANCE) < 1e-9, "the ledger closes braking to the limit (%g)", out(p, PLANT_O_BALANCE));
  plant_destroy(p);
  /* A reset forgets the last ride: the hold's start, predicted from the steps before it, is the
   * same on a fresh plant and on one that rode before (a sweep resets one plant per ride). */
  double first[2], steps[2], rhs[2];
  for (int rode = 0; rode < 2; ++rode) {
    p = road_plant();
    set(p, "rider_target_speed_mps", 6.0);
    set(p, "rtol", 3e-5);
    set(p, "atol_scale", 3e-5);
    if (rode) {
      set(p, "start_speed_mps", 0.0);
      plant_reset(p);
      plant_advance_adaptive(p, 40.0);
    }
    set(p, "start_speed_mps", 5.9999);
    plant_reset(p);
    plant_advance_adaptive(p, 30.0);
    first[rode] = out(p, PLANT_O_DISTANCE);
    steps[rode] = out(p, PLANT_O_STEPS);
    rhs[rode] = out(p, PLANT_O_RHS_EVALS);
    plant_destroy(p);
  }
  CHECK(first[0] == first[1] && steps[0] == steps[1] && rhs[0] == rhs[1],
        "a reset ride is the same run whatever the plant rode before: %.17g vs %.17g m, %g vs %g steps, %g vs %g right-hand sides",
        first[0], first[1], steps[0], steps[1], rhs[0], rhs[1]);
}

/* ---- smooth limits (road_blend.h) and the controller's blended limits ------------------------- */

/* A run that ends at any time ends there, and a run advanced in the dashboard's frame windows is the
 * run advanced at once (to the integrator's tolerance): the landed hold start may move the state back
 * along its rates but never on past the end asked for, and an event inside a window's clipped step
 * still limits the next step. A 100 W rider with pedal assist pulls away from two stop signs up to
 * an 8 m/s limit (as the bench's ride), at the bench's rtol 3e-5, against an rtol 1e-12 run. */
static plant *pull_away_plant(double rtol) {
  plant *p = road_plant();
  const double st[] = {400.0, 900.0};
  plant_set_stops(p, st, 2);
  set(p, "max_distance_m", 1400.0);
  set(p, "rider_power_w", 100.0);
  set(p, "pas_level", 1.0);
  set(p, "rider_shifts_cvt", 1.0);
  set(p, "rider_speed_limit_mps", 8.0);
  set(p, "rider_target_speed_mps", 8.5);
  set(p, "rtol", rtol);
  set(p, "atol_scale", rtol);
  plant_reset(p);
  return p;
}

static void test_run_ends(void) {
  plant *tight = pull_away_plant(1e-12), *p = pull_away_plant(3e-5);
  /* Where the speed first reaches the limit, from a fine scan of the tight run. */
  double t_level = 0.0;
  for (int k = 1; k <= 4000 && t_level == 0.0; ++k) {
    plant_advance_adaptive(tight, k * 0.01);
    if (out(tight, PLANT_O_SPEED) >= 8.0) t_level = k * 0.01;
  }
  CHECK(t_level > 1.0, "the tight run reaches the limit at %.2f s", t_level);
  double worst_dt = 0.0, worst_dx = 0.0;
  for (int k = -100; k <= 100; ++k) {
    const double t = t_level + 0.002 * k;
    plant_reset(tight);
    plant_advance_adaptive(tight, t);
    plant_reset(p);
    plant_advance_adaptive(p, t);
    worst_dt = fmax(worst_dt, fabs(out(p, PLANT_O_TIME) - t));
    worst_dx = fmax(worst_dx, fabs(out(p, PLANT_O_DISTANCE) - out(tight, PLANT_O_DISTANCE)));
  }
  CHECK(worst_dt == 0.0, "201 runs ending within 0.2 s of the hold's start each end at their time (worst %g s off)", worst_dt);
  /* (A hold started a landing's 10 ms on would put the bike 8 cm on.) */
  CHECK(worst_dx < 1e-3, "and their distance is the tight run's to %.2g mm (< 1 mm)", 1e3 * worst_dx);
  /* Frame windows of 1/60 s at 100× (1.667 s of ride each) against one call, through both pull-aways. */
  plant_reset(tight);
  plant_advance_adaptive(tight, 150.0);
  plant_reset(p);
  for (int k = 1; k <= 90; ++k) plant_advance_adaptive(p, k * (100.0 / 60.0));
  const double windows = fabs(out(p, PLANT_O_DISTANCE) - out(tight, PLANT_O_DISTANCE));
  CHECK(out(p, PLANT_O_TIME) == 150.0 && windows < 1e-3, "advanced in 90 frame windows to 150 s: distance within %.2g mm of the tight run",
        1e3 * windows);
  plant_destroy(p);
  plant_destroy(tight);
}

static void test_blends(void) {
  const double w = 0.7;
  int exact = 1, bounded = 1;
  for (int i = -400; i <= 400; ++i) {
    const double a = 3.0 + i * 0.00731, b = 3.0;
    const double lo = bl_min(a, b, w);
    if (fabs(a - b) >= w) exact &= lo == fmin(a, b);
    bounded &= lo <= fmin(a, b) && lo >= fmin(a, b) - 0.1875 * w - 1e-15;
  }
  CHECK(exact, "bl_min is exactly min where |a − b| ≥ w");
  CHECK(bounded, "bl_min ≤ min, at most 3w/16 below it");
  /* C²: the blend meets |d| with value, slope and curvature at d = ±w, so what is left just inside
   * is third order: A(w − ε) − (w − ε) = ε³/(2w²) + O(ε⁴). */
  const double eps = 1e-3 * w, r3 = bl_excess(w - eps, w) / (eps * eps * eps) * 2.0 * w * w;
  CHECK(fabs(r3 - 1.0) < 2e-3 && bl_excess(w, w) == 0.0 && bl_excess(-w - eps, w) == 0.0,
        "blend C² at its edge: excess/(ε³/2w²) = %.6f", r3);
  CHECK(fabs(bl_excess(0.0, w) - 0.375 * w) < 1e-16, "A(0) = 3w/8");

  /* The controller's battery limit, blended: at every back EMF through the limit the power balance
   * η·V_bus·I_b = V_m·I_m holds, I_b never exceeds the limit, and it is the unlimited closed form
   * wherever that is a width below it (the phase limit holds I_m at 35 A from a large command). */
  plant *pl = road_plant();
  double set_v[PLANT_NSETTINGS];
  for (int id = 0; id < PLANT_NSETTINGS; ++id) set_v[id] = plant_get(pl, id);
  plant_destroy(pl);
  rc_params cp;
  rc_derive(&cp, set_v);
  const double ve = 50.0, rw = 0.5, r0 = 0.1, eta = cp.eta;
  int balance = 1, below = 1, open = 1, flag = 1, smooth = 1, at = 1, blended = 0;
  double ib_prev = NAN, dib_prev = NAN;
  for (int k = 0; k <= 2000; ++k) {
    const double e = k * 0.01;
    rc_out o, oa;
    rc_motoring(&cp, ve, e, rw, r0, 100.0, &o);
    const double im = 35.0, pm = (e + rw * im) * im;
    const double ib_raw = 2.0 * pm / eta / (ve + sqrt(ve * ve - 4.0 * r0 * pm / eta));
    balance &= fabs(eta * o.v_bus * o.i_b - o.v_m * o.i_m) < 1e-11 * o.v_m * o.i_m && fabs(o.v_m - (e + rw * o.i_m)) < 1e-12;
    below &= o.i_b <= cp.ib_max && o.i_b <= ib_raw * (1.0 + 1e-15);
    if (ib_raw <= cp.ib_max - cp.w_ib) open &= fabs(o.i_b - ib_raw) < 1e-13 * ib_raw && o.i_m == 35.0;
    if (ib_raw >= cp.ib_max + cp.w_ib) open &= o.i_b == cp.ib_max;
    if (fabs(ib_raw - cp.ib_max) < cp.w_ib) blended++;
    flag &= o.limited == 1; /* phase-limited throughout (35 A from a 100 A command) */
    /* I_b(e) continuous with a continuous slope: second differences stay small. */
    if (k > 0) {
      const double dib = o.i_b - ib_prev;
      if (k > 1) smooth &= fabs(dib - dib_prev) < 2e-4;
      dib_prev = dib;
    }
    ib_prev = o.i_b;
    rc_motoring_at(&cp, ve, e, rw, r0, o.i_m, &oa);
    at &= fabs(oa.i_b - o.i_b) < 1e-12 * fmax(1.0, o.i_b) && oa.limited == 0;
  }
  CHECK(blended > 50, "the sweep crosses the battery limit's blend (%d points in it)", blended);
  CHECK(balance, "power balance η·V_bus·I_b = V_m·I_m through the blended battery limit");
  CHECK(below, "I_b never above the limit nor above the unlimited closed form");
  CHECK(open, "exact closed form a width below the limit, exactly the limit a width above it");
  CHECK(flag, "limited reported while a limit (or its blend) holds");
  CHECK(smooth, "I_b continuous in slope through the blend");
  CHECK(at, "rc_motoring_at at rc_motoring's own I_m gives its I_b");
  /* Far from every limit (a small command), limited is 0 and I_m is the command exactly. */
  rc_out o;
  rc_motoring(&cp, ve, 20.0, rw, r0, 5.0, &o);
  CHECK(o.i_m == 5.0 && o.limited == 0, "a small command is served exactly (I_m %.17g, limited %d)", o.i_m, o.limited);
  rc_motoring(&cp, ve, 20.0, rw, r0, 0.95 * cp.iph_max, &o);
  CHECK(o.limited == 1 && o.i_m < 0.95 * cp.iph_max, "within the phase limit's blend: limited, I_m %.6f < the command", o.i_m);
}

/* ---- battery, motor and controller pieces -------------------------------------------------------- */

static void test_elements(void) {
  plant *p = road_plant();
  CHECK(fabs(plant_battery_ocv(p, 1.0) - 51.5) < 0.01, "VRLA pack full at rest %.3f V (road tests: 51.5 V)",
        plant_battery_ocv(p, 1.0));
  int mono = 1;
  for (int chem = 0; chem <= 2; ++chem) {
    set(p, "battery_chemistry", chem);
    for (double s = 0.0; s < 1.0; s += 0.01) mono &= plant_battery_ocv(p, s + 0.01) >= plant_battery_ocv(p, s);
  }
  CHECK(mono, "open-circuit voltage rises with the state of charge, every chemistry");
  set(p, "battery_chemistry", 2);
  CHECK(fabs(plant_battery_ocv(p, 0.5) / 24.0 - 3.30) < 0.02, "LFP plateau ≈ 3.3 V a cell");
  set(p, "battery_chemistry", 0);
  double pt[4];
  plant_motor_point(p, 30.0, 10.0, pt);
  CHECK(pt[3] > 0.5 && pt[3] < 1.0 && pt[1] < pt[2], "motoring efficiency %.3f in (0.5, 1), mechanical < electrical",
        pt[3]);
  plant_motor_point(p, 30.0, -5.0, pt);
  CHECK(pt[3] > 0.0 && pt[3] < 1.0 && pt[2] < 0.0, "generating efficiency %.3f", pt[3]);
  /* Peukert: at 20 A a 10 Ah VRLA pack gives less than 10 Ah; at its 20 h rate all of it. */
  set(p, "drive_mode", PLANT_MODE_BATTERY);
  set(p, "ctrl_batt_current_max_a", 20.0);
  set(p, "stop_below_on", 0.0);
  plant_reset(p);
  plant_advance_adaptive(p, 1e5);
  const double ah = out(p, PLANT_O_CHARGE_OUT) / 3600.0;
  CHECK(ah < 10.0 && ah > 4.0 && out(p, PLANT_O_SOC) <= 1e-9, "the pack empties after %.2f Ah at ~%g A", ah,
        out(p, PLANT_O_MEAN_CURRENT));
  /* The winding heats on a long ride and its resistance with it. */
  CHECK(out(p, PLANT_O_MAX_MOTOR_TEMP) > 30.0, "the motor warms (max %.1f °C)", out(p, PLANT_O_MAX_MOTOR_TEMP));
  plant_destroy(p);
}

/* ---- settings refused ------------------------------------------------------------------------------ */

static void expect_refused(plant *p, const char *name, double v, const char *field) {
  const int id = plant_setting_by_name(name);
  const double before = plant_get(p, id);
  const int rc = plant_set(p, id, v);
  CHECK(rc != 0 && strstr(plant_error(p), field) != NULL && plant_get(p, id) == before,
        "%s = %g refused naming %s (rc %d: \"%s\")", name, v, field, rc, plant_error(p));
}

static void test_refusals(void) {
  plant *p = road_plant();
  expect_refused(p, "cda_m2", -0.1, "cda_m2");
  expect_refused(p, "battery_capacity_ah", 0.0, "battery_capacity_ah");
  expect_refused(p, "ctrl_efficiency", 1.1, "ctrl_efficiency");
  expect_refused(p, "battery_series_cells", 0.0, "battery_series_cells");
  expect_refused(p, "rider_cadence_lo_rpm", 95.0, "rider_cadence_lo_rpm");
  expect_refused(p, "rider_cadence_hi_rpm", 50.0, "rider_cadence_lo_rpm");
  expect_refused(p, "boost_vin_min_v", 70.0, "boost_vin_min_v");
  expect_refused(p, "boost_vin_max_v", 5.0, "boost_vin_min_v");
  const double bad_x[] = {0.0, 10.0, 5.0}, any[] = {0.0, 0.0, 0.0};
  CHECK(plant_set_stops(p, bad_x, 3) != 0 && strstr(plant_error(p), "stops") != NULL, "decreasing stops refused: %s",
        plant_error(p));
  const double crr_bad[] = {0.01, 0.7, 0.01};
  CHECK(plant_set_surface_table(p, any, crr_bad, 1) == 0, "a one-row surface table is fine");
  const double sx[] = {0.0, 10.0, 20.0};
  CHECK(plant_set_surface_table(p, sx, crr_bad, 3) != 0 && strstr(plant_error(p), "surface") != NULL,
        "crr 0.7 refused: %s", plant_error(p));
  plant_destroy(p);
}

/* ---- the freewheel: cadence is the rider's, not the wheel's -------------------------------------------- */

static double wheel_rpm_over_gear(const plant *p) { return out(p, PLANT_O_WHEEL_OMEGA) / out(p, PLANT_O_GEAR) * 60.0 / TWO_PI; }

/* road_rider.h: pedal_rpm = ω/g·60/2π while the rider pushes (τ > 0), 0 while coasting. */
static void test_cadence_freewheel(const fixture *f) {
  const double n0 = 130.0; /* rider_cadence_max_rpm: the legs' zero-torque cadence */
  /* A long 8 % descent, pedalling 150 W: the wheel would turn the cranks at over twice n0. */
  plant *p = road_plant();
  const double gx[] = {0.0}, down[] = {-0.08};
  plant_set_grade_table(p, gx, down, 1);
  set(p, "rider_power_w", 150.0);
  set(p, "drive_mode", PLANT_MODE_OPEN);
  plant_reset(p);
  plant_advance_adaptive(p, 120.0);
  CHECK(wheel_rpm_over_gear(p) > 2.0 * n0, "descent: the wheel is at %.1f rpm of crank (ω/g)", wheel_rpm_over_gear(p));
  CHECK(out(p, PLANT_O_PEDAL_RPM) == 0.0 && out(p, PLANT_O_F1) == 0.0 && out(p, PLANT_O_RIDER_POWER_OUT) == 0.0,
        "descent: the rider coasts, cadence %g rpm, crank flow %g, crank power %g W", out(p, PLANT_O_PEDAL_RPM),
        out(p, PLANT_O_F1), out(p, PLANT_O_RIDER_POWER_OUT));
  CHECK(out(p, PLANT_O_MAX_PEDAL_RPM) < n0 && out(p, PLANT_O_MAX_PEDAL_RPM) > 0.0,
        "descent: the most cadence is the pedalling start's, %.3f rpm < %g", out(p, PLANT_O_MAX_PEDAL_RPM), n0);
  plant_destroy(p);

  /* A 3 % climb on the rider alone (no motor current): cadence is ω/g exactly. */
  p = road_plant();
  const double up[] = {0.03};
  plant_set_grade_table(p, gx, up, 1);
  set(p, "rider_power_w", 150.0);
  set(p, "throttle", 0.0);
  plant_reset(p);
  plant_advance_adaptive(p, 300.0);
  CHECK(plant_status_of(p) == PLANT_RUNNING && out(p, PLANT_O_RIDER_STATE) == 0.0, "climb: riding (status %d)",
        plant_status_of(p));
  CHECK(out(p, PLANT_O_PEDAL_RPM) > 20.0 && out(p, PLANT_O_PEDAL_RPM) == wheel_rpm_over_gear(p) &&
            out(p, PLANT_O_F1) == out(p, PLANT_O_WHEEL_OMEGA) / out(p, PLANT_O_GEAR),
        "climb: cadence %.6f rpm = ω/g %.6f rpm", out(p, PLANT_O_PEDAL_RPM), wheel_rpm_over_gear(p));
  plant_destroy(p);

  /* The throttle alone (no effort): the cranks stand still at any speed. */
  p = road_plant();
  plant_reset(p);
  plant_advance_adaptive(p, 60.0);
  CHECK(out(p, PLANT_O_SPEED) > 5.0 && out(p, PLANT_O_PEDAL_RPM) == 0.0 && out(p, PLANT_O_MAX_PEDAL_RPM) == 0.0,
        "throttle only: %.2f m/s with cadence %g, most %g", out(p, PLANT_O_SPEED), out(p, PLANT_O_PEDAL_RPM),
        out(p, PLANT_O_MAX_PEDAL_RPM));
  plant_destroy(p);

  if (!f) return;
  /* Test drive 1 pedalling, every stop: the series and the statistic never pass n0; every row is ω/g or 0,
   * 0 while braking for a sign, standing or walking. */
  p = road_plant();
  plant_set_grade_table(p, f->gx, f->ga, f->gn);
  plant_set_stops(p, f->st, f->ns);
  set(p, "max_distance_m", f->length);
  set(p, "rider_power_w", 120.0);
  plant_reset(p);
  plant_record(p, 0.5);
  plant_advance_adaptive(p, 1e6);
  const double *rows = plant_series(p);
  const int n = plant_series_rows(p), nc = plant_series_cols();
  int bad = 0, pedalling = 0, coasting = 0;
  double most = 0.0;
  for (int k = 0; k < n; ++k) {
    const double *row = rows + (size_t)k * nc;
    const double rpm = row[PLANT_C_PEDAL_RPM], wheel = row[PLANT_C_SPEED] / 0.3345 / row[PLANT_C_GEAR] * 60.0 / TWO_PI;
    most = fmax(most, rpm);
    if (rpm == 0.0) {
      coasting += row[PLANT_C_SPEED] > 0.0;
      continue;
    }
    pedalling++;
    if (row[PLANT_C_RIDER_STATE] != 0.0 || rel(rpm, wheel) > 1e-12 || rpm >= n0 || row[PLANT_C_RIDER_POWER] <= 0.0) bad++;
  }
  CHECK(bad == 0 && pedalling > 100 && coasting > 10, "test drive 1: %d rows pedalling at ω/g, %d coasting, %d bad",
        pedalling, coasting, bad);
  CHECK(most < n0 && out(p, PLANT_O_MAX_PEDAL_RPM) < n0 && out(p, PLANT_O_MAX_PEDAL_RPM) >= most,
        "test drive 1: most cadence %.3f rpm (series %.3f) under %g", out(p, PLANT_O_MAX_PEDAL_RPM), most, n0);
  plant_destroy(p);
}

/* ---- several settings as one change (plant_set_many) ------------------------------------------------- */

/* A 14s NMC pack with its 42 V cut-off (the 750 W preset's battery) put back to the prototype's 24 VRLA
 * cells and 43.6 V mid-ride. One setting at a time, in table order, the cut-off and the chemistry
 * arrive before the cell count: 14 VRLA cells read about 29 V, under 43.6 V, and the ride ended
 * (walkout a11). As one change the new pack, about 50 V, rides on. */
static void test_set_many(void) {
  const char *names[] = {"stop_below_v", "battery_chemistry", "battery_series_cells", "battery_parallel_strings",
                         "battery_capacity_ah"};
  const double nmc[] = {42.0, 1.0, 14.0, 5.0, 3.4}, vrla[] = {43.6, 0.0, 24.0, 1.0, 10.0};
  int ids[5];
  for (int k = 0; k < 5; ++k) ids[k] = plant_setting_by_name(names[k]);
  plant *one = road_plant(), *many = road_plant();
  plant *both[2] = {one, many};
  for (int j = 0; j < 2; ++j) {
    set(both[j], "rider_power_w", 100.0);
    CHECK(plant_set_many(both[j], ids, nmc, 5) == 0, "the NMC pack taken: %s", plant_error(both[j]));
    plant_reset(both[j]);
    plant_advance_fixed(both[j], 0.05, 2000);
    CHECK(plant_status_of(both[j]) == PLANT_RUNNING, "riding on the NMC pack (status %d)", plant_status_of(both[j]));
  }
  for (int k = 0; k < 5; ++k) plant_set(one, ids[k], vrla[k]);
  CHECK(plant_status_of(one) == PLANT_STOP_VOLTAGE_LOW, "one at a time: the half-changed pack trips the cut-off");
  CHECK(plant_set_many(many, ids, vrla, 5) == 0, "the VRLA pack taken as one change: %s", plant_error(many));
  CHECK(plant_status_of(many) == PLANT_RUNNING, "as one change the ride goes on (status %d, %.3f V)",
        plant_status_of(many), out(many, PLANT_O_VOLTAGE));
  CHECK(out(many, PLANT_O_VOLTAGE) > 43.6 && out(many, PLANT_O_VOLTAGE) < 52.0, "the VRLA pack reads %.3f V",
        out(many, PLANT_O_VOLTAGE));
  plant_advance_fixed(many, 0.05, 200);
  CHECK(plant_status_of(many) == PLANT_RUNNING, "and keeps riding (status %d)", plant_status_of(many));

  /* One setting through the batch is plant_set, bit for bit. */
  plant *a = road_plant(), *b = road_plant();
  plant_advance_fixed(a, 0.05, 400);
  plant_advance_fixed(b, 0.05, 400);
  const int mass = plant_setting_by_name("rider_mass_kg");
  const double m90 = 90.0;
  plant_set(a, mass, m90);
  plant_set_many(b, &mass, &m90, 1);
  plant_advance_fixed(a, 0.05, 400);
  plant_advance_fixed(b, 0.05, 400);
  CHECK(memcmp(plant_outputs(a), plant_outputs(b), sizeof(double) * PLANT_NOUTPUTS) == 0,
        "a batch of one is plant_set bit for bit");

  /* All or nothing, a bad value named; cross-field rules on the whole combination. */
  const int band[] = {plant_setting_by_name("rider_cadence_lo_rpm"), plant_setting_by_name("rider_cadence_hi_rpm")};
  const double wide[] = {95.0, 120.0}, crossed[] = {130.0, 125.0};
  CHECK(plant_set(a, band[0], 95.0) != 0, "alone, 95 rpm is above the old band's 90 rpm top");
  CHECK(plant_set_many(a, band, wide, 2) == 0 && plant_get(a, band[0]) == 95.0 && plant_get(a, band[1]) == 120.0,
        "the band 95–120 rpm taken as one change: %s", plant_error(a));
  CHECK(plant_set_many(a, band, crossed, 2) != 0 && strstr(plant_error(a), "rider_cadence_lo_rpm") != NULL &&
            plant_get(a, band[0]) == 95.0 && plant_get(a, band[1]) == 120.0,
        "a crossed band refused whole: %s", plant_error(a));
  const int mixed[] = {mass, plant_setting_by_name("battery_series_cells")};
  const double mixed_v[] = {70.0, 2.5};
  CHECK(plant_set_many(a, mixed, mixed_v, 2) != 0 && strstr(plant_error(a), "battery_series_cells") != NULL &&
            plant_get(a, mass) == 90.0,
        "a bad value refuses the batch, the good one not stored: %s", plant_error(a));
  CHECK(plant_set_many(a, NULL, NULL, 0) == 0 && plant_set_many(a, NULL, NULL, 3) != 0, "empty batch; missing arrays");
  plant_destroy(a);
  plant_destroy(b);
  plant_destroy(one);
  plant_destroy(many);
}

/* ---- regeneration adds range, never cuts it ---------------------------------------------------------- */

static void test_regen_fair(const fixture *f) {
  double x_end[2], soc_end[2], regen[2];
  for (int mode = 0; mode <= 1; ++mode) {
    plant *p = road_plant();
    plant_set_grade_table(p, f->gx, f->ga, f->gn);
    plant_set_stops(p, f->st, f->ns);
    set(p, "drive_mode", mode == 0 ? PLANT_MODE_BATTERY : PLANT_MODE_REGEN);
    set(p, "max_distance_m", f->length);
    set(p, "rider_speed_limit_mps", 7.0);
    set(p, "battery_capacity_ah", 20.0);
    plant_reset(p);
    plant_advance_adaptive(p, 1e6);
    x_end[mode] = out(p, PLANT_O_DISTANCE);
    soc_end[mode] = out(p, PLANT_O_SOC);
    regen[mode] = out(p, PLANT_O_REGEN_ENERGY);
    plant_destroy(p);
  }
  CHECK(x_end[1] >= x_end[0] - 1e-6 && soc_end[1] >= soc_end[0], "regeneration keeps the range (%.0f m, soc %.4f) vs battery (%.0f m, soc %.4f)",
        x_end[1], soc_end[1], x_end[0], soc_end[0]);
  CHECK(regen[0] == 0.0 && regen[1] > 0.0, "the chain charged %.0f J on the stops and descents", regen[1]);
  printf("  regen on test drive 1 (20 Ah, 7 m/s limit): soc %.4f → %.4f at the end, %.0f J recovered\n", soc_end[0],
         soc_end[1], regen[1]);
}

/* ---- random parameter sets --------------------------------------------------------------------------- */

static uint64_t rng_state = 0x9e3779b97f4a7c15ULL;
static double urand(void) {
  rng_state ^= rng_state << 13;
  rng_state ^= rng_state >> 7;
  rng_state ^= rng_state << 17;
  return (double)(rng_state >> 11) / 9007199254740992.0;
}

static void test_random_sets(int n_sets) {
  int nonfinite = 0, open_ledger = 0, backwards = 0, errors = 0, refused = 0;
  double worst = 0.0;
  const double gx[] = {0.0, 50.0, 120.0, 120.0, 300.0}, st[] = {80.0};
  for (int k = 0; k < n_sets; ++k) {
    plant *p = road_plant();
    for (int id = 0; id < plant_setting_count(); ++id) {
      if (!(plant_setting_models(id) & PLANT_MODELS_ROAD)) continue;
      const char *nm = plant_setting_name(id);
      if (!strcmp(nm, "model_variant") || !strcmp(nm, "rtol") || !strcmp(nm, "atol_scale") || !strcmp(nm, "max_step_s") ||
          !strcmp(nm, "max_time_s") || !strcmp(nm, "max_distance_m"))
        continue;
      const double lo = plant_setting_min(id), hi = plant_setting_max(id);
      double v = lo + (hi - lo) * urand();
      if (hi / fmax(lo, 1e-300) > 1e3 && lo > 0.0) v = lo * pow(hi / lo, urand()); /* log-uniform over wide ranges */
      const char *u = plant_setting_unit(id);
      if (!strcmp(u, "enum") || !strcmp(u, "bool") || !strcmp(nm, "battery_series_cells") ||
          !strcmp(nm, "battery_parallel_strings") || !strcmp(nm, "pas_level"))
        v = floor(lo + (hi - lo + 1.0) * urand());
      if (v > hi) v = hi;
      if (plant_set(p, id, v) != 0) refused++;
    }
    set(p, "model_variant", 2);
    const double ga[] = {0.3 * (urand() - 0.5), 0.3 * (urand() - 0.5), 0.3 * (urand() - 0.5), 0.2 * (urand() - 0.5), 0.0};
    plant_set_grade_table(p, gx, ga, 5);
    plant_set_stops(p, st, 1);
    set(p, "max_time_s", 40.0);
    /* Random sets reach corners (a 0.1 s RC pair on a 30 kg·m² wheel, a 0.01 Ω winding) where
     * the default 1e-10 leaves the balance at ~2e-9; a tighter tolerance is the fair test. */
    set(p, "rtol", 1e-11);
    set(p, "atol_scale", 1e-12);
    plant_reset(p);
    plant_advance_adaptive(p, 1e3);
    const double *o = plant_outputs(p);
    if (plant_status_of(p) == PLANT_NUMERIC_ERROR && getenv("ROAD_DEBUG")) ((double *)o)[PLANT_O_BALANCE] += 1.0;
    for (int j = 0; j < plant_output_count(); ++j)
      if (!isfinite(o[j])) {
        nonfinite++;
        break;
      }
    if (plant_status_of(p) == PLANT_NUMERIC_ERROR) {
      if (errors < 3) printf("  random set %d: %s\n", k, plant_error(p));
      errors++;
      o = plant_outputs(p);
    }
    worst = fmax(worst, o[PLANT_O_BALANCE]);
    if (!(o[PLANT_O_BALANCE] < 1e-9)) {
      if ((o[PLANT_O_BALANCE] > 1e-8 || plant_status_of(p) == PLANT_NUMERIC_ERROR) && getenv("ROAD_DEBUG")) {
        printf("  grade %.17g,%.17g,%.17g,%.17g\n", ga[0], ga[1], ga[2], ga[3]);
        printf("  open ledger, set %d: balance %g, status %d, t %g, x %g, v %g, rs %g, steps %g\n", k, o[PLANT_O_BALANCE],
               plant_status_of(p), o[PLANT_O_TIME], o[PLANT_O_DISTANCE], o[PLANT_O_SPEED], o[PLANT_O_RIDER_STATE], o[PLANT_O_STEPS]);
        for (int id = 0; id < plant_setting_count(); ++id)
          if (plant_setting_models(id) & PLANT_MODELS_ROAD) printf(" %s=%g", plant_setting_name(id), plant_get(p, id));
        printf("\n");
        for (int j = PLANT_O_BATT_OUT; j < plant_output_count(); ++j) printf(" %s=%g", plant_output_name(j), o[j]);
        printf("\n");
      }
      open_ledger++;
    }
    if (plant_get(p, plant_setting_by_name("allow_rollback")) == 0.0 && (o[PLANT_O_MIN_SPEED] < 0.0 || o[PLANT_O_SPEED] < 0.0))
      backwards++;
    plant_destroy(p);
  }
  CHECK(nonfinite == 0, "%d of %d random sets gave a non-finite output", nonfinite, n_sets);
  CHECK(errors == 0, "%d of %d random sets ended in a numeric error", errors, n_sets);
  CHECK(open_ledger == 0, "%d of %d random sets left the ledger open (worst %g)", open_ledger, n_sets, worst);
  CHECK(backwards == 0, "%d of %d random sets went backwards without allow_rollback", backwards, n_sets);
  printf("  %d random sets: worst ledger %.2e, %d cross-field refusals\n", n_sets, worst, refused);
}

int main(int argc, char **argv) {
  fixture f;
  const int have_route = load_fixture("../tests/fixtures/road/test-drive-1.txt", &f) == 0;
  CHECK(have_route, "fixture tests/fixtures/road/test-drive-1.txt loads (run from native/)");
  test_detmath();
  test_coast_down();
  test_terminal_descent();
  test_cruise_current();
  test_knee_voltage();
  test_knee_cutoff();
  test_chain_figures();
  test_stops();
  test_stand_closed_form();
  test_walk_and_rollback();
  test_elements();
  test_speed_hold();
  test_run_ends();
  test_blends();
  test_refusals();
  test_set_many();
  test_cadence_freewheel(have_route ? &f : NULL);
  if (have_route) {
    test_ledger_every_element(&f);
    test_regen_fair(&f);
  }
  test_random_sets(argc > 1 ? atoi(argv[1]) : 10000);
  free_fixture(&f);
  return check_summary("road model");
}
