/*
 * C tests of the road model's performance curves (native/road_steady.c through plant_steady_*):
 * the load line against its closed form, the balance m_eff·v̇ = F_drive − F_load, a settled
 * fixed-throttle run and a target-speed run against the curve's point and steady speed, and that
 * asking for a curve leaves a run bit for bit unchanged.
 */
#include "plant.h"
#include "road_steady.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"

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

/* A road plant on a constant grade (rise over run) whose slow states hardly drift: a pack of
 * 100 × 1000 A·h, fixed air density, a winding that settles in 100 s. */
static plant *steady_plant(double grade, double throttle) {
  plant *p = plant_create();
  set(p, "model_variant", 2);
  set(p, "throttle", throttle);
  set(p, "air_density_auto", 0);
  set(p, "battery_capacity_ah", 1000);
  set(p, "battery_parallel_strings", 100);
  set(p, "motor_cth_jpk", 66.0);
  set(p, "stop_below_on", 0);
  const double x = 0.0, a = atan(grade);
  plant_set_grade_table(p, &x, &a, 1);
  plant_reset(p);
  return p;
}

static void test_load_line(void) {
  plant *p = steady_plant(0.03, 1.0);
  double o[ROAD_NSTEADY];
  const double rho = plant_get(p, plant_setting_by_name("air_density_kgm3"));
  const double cda = plant_get(p, plant_setting_by_name("cda_m2"));
  const double crr = plant_get(p, plant_setting_by_name("crr"));
  const double m = plant_get(p, plant_setting_by_name("bike_mass_kg")) + plant_get(p, plant_setting_by_name("rider_mass_kg"));
  const double g = plant_get(p, plant_setting_by_name("gravity_mps2"));
  const double th = atan(0.03);
  double ratio0 = 0.0;
  for (double v = 1.0; v <= 12.0; v += 1.0) {
    CHECK(plant_steady_point(p, v, 0, o) == 0, "point at %g refused: %s", v, plant_error(p));
    CHECK(rel(o[ROAD_ST_DRAG], 0.5 * rho * cda * v * v) < 1e-12, "drag at %g: %.15g vs %.15g", v, o[ROAD_ST_DRAG], 0.5 * rho * cda * v * v);
    CHECK(rel(o[ROAD_ST_ROLLING], crr * m * g * cos(th)) < 1e-12, "rolling at %g: %.15g", v, o[ROAD_ST_ROLLING]);
    CHECK(rel(o[ROAD_ST_GRADE], m * g * sin(th)) < 1e-12, "grade force at %g: %.15g vs %.15g", v, o[ROAD_ST_GRADE], m * g * sin(th));
    const double load = o[ROAD_ST_DRAG] + o[ROAD_ST_ROLLING] + o[ROAD_ST_GRADE] + o[ROAD_ST_BEARING];
    CHECK(rel(o[ROAD_ST_LOAD], load) < 1e-15 && rel(o[ROAD_ST_LOAD_POWER], load * v) < 1e-15, "load at %g", v);
    /* One effective mass at every speed: m_eff·v̇ = F_drive − F_load. */
    const double ratio = (o[ROAD_ST_DRIVE] - o[ROAD_ST_LOAD]) / o[ROAD_ST_ACCEL];
    if (v == 1.0) ratio0 = ratio;
    CHECK(rel(ratio, ratio0) < 1e-9 && ratio > m && ratio < 1.2 * m, "m_eff at %g: %.12g (at 1 m/s %.12g, m %g)", v, ratio, ratio0, m);
    CHECK(rel(o[ROAD_ST_WHEEL_TORQUE], o[ROAD_ST_MOTOR_THRUST] * plant_get(p, plant_setting_by_name("wheel_radius_m"))) < 1e-15, "torque");
    CHECK(o[ROAD_ST_MOTOR_EFF] >= 0.0 && o[ROAD_ST_MOTOR_EFF] <= 1.0 && o[ROAD_ST_SYSTEM_EFF] >= 0.0 &&
              o[ROAD_ST_SYSTEM_EFF] <= o[ROAD_ST_MOTOR_EFF] + 1e-12,
          "efficiencies at %g: motor %g system %g", v, o[ROAD_ST_MOTOR_EFF], o[ROAD_ST_SYSTEM_EFF]);
  }
  plant_destroy(p);
}

/* Full throttle on 2 %: the run settles where the curve's drive meets its load. */
static void test_settled_run(void) {
  plant *p = steady_plant(0.02, 0.7);
  plant_advance_adaptive(p, 4000.0);
  const double v_run = out(p, PLANT_O_SPEED);
  double o[ROAD_NSTEADY];
  CHECK(plant_steady_point(p, v_run, ROAD_STEADY_RC_PRESENT, o) == 0, "point refused: %s", plant_error(p));
  CHECK(rel(o[ROAD_ST_BATT_CURRENT], out(p, PLANT_O_CURRENT)) < 1e-12, "current %.15g vs run %.15g", o[ROAD_ST_BATT_CURRENT], out(p, PLANT_O_CURRENT));
  CHECK(rel(o[ROAD_ST_BATT_VOLTAGE], out(p, PLANT_O_VOLTAGE)) < 1e-12, "voltage");
  CHECK(rel(o[ROAD_ST_MOTOR_THRUST] * plant_get(p, plant_setting_by_name("wheel_radius_m")), out(p, PLANT_O_MOTOR_TORQUE)) < 1e-12,
        "wheel torque %.15g vs run's motor torque %.15g", o[ROAD_ST_WHEEL_TORQUE], out(p, PLANT_O_MOTOR_TORQUE));
  CHECK(rel(o[ROAD_ST_MOTOR_CURRENT], out(p, PLANT_O_MOTOR_CURRENT)) < 1e-12, "motor current");
  CHECK(rel(o[ROAD_ST_MOTOR_EFF], out(p, PLANT_O_MOTOR_EFF)) < 1e-12, "motor efficiency");
  CHECK(rel(o[ROAD_ST_DRAG], out(p, PLANT_O_DRAG_FORCE)) < 1e-12, "drag");
  CHECK(fabs(o[ROAD_ST_ACCEL] - out(p, PLANT_O_ACCEL)) < 1e-15, "accel %g vs %g", o[ROAD_ST_ACCEL], out(p, PLANT_O_ACCEL));
  double s[ROAD_NSTEADY];
  const int found = plant_steady_speed(p, 40.0, 0, s);
  CHECK(found == ROAD_STEADY_FOUND, "steady speed not found (%d)", found);
  /* The pack still drains (9 A of 100 000 A·h), so the run lags its quasi-steady speed by
   * v̇·τ ≈ 1e-8 relative: the curve and the run agree far inside the 1e-6 the issue asks. */
  CHECK(rel(s[ROAD_ST_SPEED], v_run) < 1e-6, "steady speed %.15g vs run %.15g (diff %.3g)", s[ROAD_ST_SPEED], v_run, s[ROAD_ST_SPEED] - v_run);
  CHECK(rel(s[ROAD_ST_BATT_CURRENT], out(p, PLANT_O_CURRENT)) < 1e-6, "steady current %.15g vs run %.15g", s[ROAD_ST_BATT_CURRENT], out(p, PLANT_O_CURRENT));
  CHECK(fabs(s[ROAD_ST_ACCEL]) < 1e-12, "accel at the steady speed %g", s[ROAD_ST_ACCEL]);
  CHECK(fabs(s[ROAD_ST_RC_V] - out(p, PLANT_O_BATT_RC_V)) < 1e-9, "settled RC %.12g vs run %.12g", s[ROAD_ST_RC_V], out(p, PLANT_O_BATT_RC_V));
  printf("settled run: v %.12f m/s, steady %.12f (diff %.2e), I %.9f A\n", v_run, s[ROAD_ST_SPEED], s[ROAD_ST_SPEED] - v_run, out(p, PLANT_O_CURRENT));
  plant_destroy(p);
}

/* A rider holding 5 m/s: the hold point at 5 m/s is the run's cruise. */
static void test_target_run(void) {
  plant *p = steady_plant(0.01, 1.0);
  set(p, "rider_target_speed_mps", 5.0);
  plant_reset(p);
  plant_advance_adaptive(p, 600.0);
  CHECK(fabs(out(p, PLANT_O_SPEED) - 5.0) < 1e-8, "target run at %.12g", out(p, PLANT_O_SPEED));
  const double i_run = out(p, PLANT_O_CURRENT);
  double o[ROAD_NSTEADY], h[ROAD_NSTEADY];
  plant_steady_point(p, out(p, PLANT_O_SPEED), ROAD_STEADY_RC_PRESENT, o);
  CHECK(rel(o[ROAD_ST_BATT_CURRENT], out(p, PLANT_O_CURRENT)) < 1e-12, "current %.15g vs %.15g", o[ROAD_ST_BATT_CURRENT], out(p, PLANT_O_CURRENT));
  /* The same rider with no target, asked to hold 5 m/s. */
  set(p, "rider_target_speed_mps", 0.0);
  plant_steady_point(p, 5.0, ROAD_STEADY_RC_PRESENT | ROAD_STEADY_HOLD, h);
  CHECK(rel(h[ROAD_ST_BATT_CURRENT], i_run) < 1e-8, "hold current %.15g vs %.15g", h[ROAD_ST_BATT_CURRENT], i_run);
  CHECK(fabs(h[ROAD_ST_ACCEL]) < 1e-12 && fabs(h[ROAD_ST_DRIVE] - h[ROAD_ST_LOAD]) < 1e-9, "hold balances: accel %g", h[ROAD_ST_ACCEL]);
  /* Downhill the hold brakes: regeneration first where the chain conducts. */
  plant_destroy(p);
  p = steady_plant(-0.06, 1.0);
  set(p, "drive_mode", 1);
  plant_reset(p);
  plant_steady_point(p, 8.0, ROAD_STEADY_HOLD, h);
  CHECK(fabs(h[ROAD_ST_ACCEL]) < 1e-12, "downhill hold accel %g", h[ROAD_ST_ACCEL]);
  CHECK(h[ROAD_ST_BATT_CURRENT] < 0.0 && h[ROAD_ST_MOTOR_THRUST] < 0.0, "downhill hold regenerates: I_b %g thrust %g", h[ROAD_ST_BATT_CURRENT], h[ROAD_ST_MOTOR_THRUST]);
  CHECK(h[ROAD_ST_SYSTEM_EFF] > 0.0 && h[ROAD_ST_SYSTEM_EFF] < 1.0, "regen system efficiency %g", h[ROAD_ST_SYSTEM_EFF]);
  plant_destroy(p);
}

/* Curves asked for mid-run change nothing in the run. */
static void test_no_side_effects(void) {
  plant *a = steady_plant(0.02, 0.8), *b = steady_plant(0.02, 0.8);
  set(a, "rider_target_speed_mps", 6.0);
  set(b, "rider_target_speed_mps", 6.0);
  plant_reset(a);
  plant_reset(b);
  double o[ROAD_NSTEADY];
  for (int k = 1; k <= 20; ++k) {
    plant_advance_adaptive(a, 10.0 * k);
    plant_advance_adaptive(b, 10.0 * k);
    for (double v = 0.5; v < 15.0; v += 0.7) plant_steady_point(b, v, k & 3, o);
    plant_steady_speed(b, 30.0, 0, o);
  }
  CHECK(memcmp(plant_outputs(a), plant_outputs(b), sizeof(double) * PLANT_NOUTPUTS) == 0, "outputs changed by curve calls");
  plant_destroy(a);
  plant_destroy(b);
}

/* The RC pair settles at R1·I_b, by iteration, or by bisection when R1 is too large to iterate. */
static void test_rc_settled(void) {
  const double r1s[] = {0.002, 0.05, 1.0};
  for (int k = 0; k < 3; ++k) {
    plant *p = steady_plant(0.02, 1.0);
    set(p, "battery_cell_r1_ohm", r1s[k]);
    set(p, "battery_parallel_strings", 1);
    set(p, "battery_capacity_ah", 10);
    plant_reset(p);
    double o[ROAD_NSTEADY];
    plant_steady_point(p, 4.0, 0, o);
    const double r1 = r1s[k] * plant_get(p, plant_setting_by_name("battery_series_cells"));
    CHECK(fabs(o[ROAD_ST_RC_V] - r1 * o[ROAD_ST_BATT_CURRENT]) <= 1e-12 * fmax(1.0, fabs(o[ROAD_ST_RC_V])),
          "R1 %g: v_rc %.15g vs R1·I_b %.15g", r1, o[ROAD_ST_RC_V], r1 * o[ROAD_ST_BATT_CURRENT]);
    for (int j = 0; j < ROAD_NSTEADY; ++j) CHECK(isfinite(o[j]), "R1 %g: %s not finite", r1, plant_steady_name(j));
    plant_destroy(p);
  }
}

static void test_refusals(void) {
  plant *p = plant_create();
  double o[ROAD_NSTEADY];
  CHECK(plant_steady_point(p, 5.0, 0, o) == -1 && strstr(plant_error(p), "road model"), "thesis refused: %s", plant_error(p));
  set(p, "model_variant", 2);
  CHECK(plant_steady_point(p, 0.0, 0, o) == -1 && strstr(plant_error(p), "speed"), "0 m/s refused: %s", plant_error(p));
  CHECK(plant_steady_point(p, NAN, 0, o) == -1, "NaN refused");
  /* A 40 % climb at no throttle: no forward speed is steady. */
  set(p, "throttle", 0.0);
  const double x = 0.0, a = atan(0.4);
  plant_set_grade_table(p, &x, &a, 1);
  plant_reset(p);
  CHECK(plant_steady_speed(p, 30.0, 0, o) == ROAD_STEADY_NONE, "no steady speed on a 40 %% climb");
  /* A 30 % descent coasting: faster than 10 m/s. */
  const double d = atan(-0.3);
  plant_set_grade_table(p, &x, &d, 1);
  plant_reset(p);
  CHECK(plant_steady_speed(p, 10.0, 0, o) == ROAD_STEADY_ABOVE && o[ROAD_ST_SPEED] == 10.0, "above 10 m/s on a 30 %% descent");
  CHECK(plant_steady_count() == ROAD_NSTEADY && strcmp(plant_steady_name(0), "speed_mps") == 0 && plant_steady_name(ROAD_NSTEADY)[0] == 0, "names");
  for (int k = 0; k < ROAD_NSTEADY; ++k) CHECK(isfinite(o[k]), "field %s not finite", plant_steady_name(k));
  plant_destroy(p);
}

int main(void) {
  test_load_line();
  test_settled_run();
  test_target_run();
  test_no_side_effects();
  test_rc_settled();
  test_refusals();
  return check_summary("test_road_steady");
}
