/*
 * road.h — the road model (model_variant 2): a bike on a real road.
 *
 * Internal interface between plant.c (which owns the settings table, validates every value
 * against its range and dispatches the public plant_* API by model_variant) and road.c.
 * The road model reads the plant's settings array live: `set` stays valid for the road's
 * lifetime, and plant.c calls road_settings_changed after every accepted plant_set or
 * plant_set_many (a batch is one call, so nothing is judged on a half-changed combination).
 *
 * Equations, states and units: see road.c and docs/model.md ("The road model").
 */
#ifndef EBIKE_ROAD_H
#define EBIKE_ROAD_H

#include <stddef.h>

typedef struct road road;

road *road_create(const double *set);
void road_destroy(road *r);

/* Cross-field checks a single range cannot make (e.g. cadence band lo < hi); 0, or −1 with
 * a message naming the field. Called by plant.c before it accepts a value. */
int road_check_settings(const double *set, char *err, size_t errlen);
/* After plant.c has stored one or several settings as one change (wind_from_changed: the wind's
 * direction among them): mid-ride changes take effect here, and the stop rules are checked once,
 * on the new combination. */
void road_settings_changed(road *r, int wind_from_changed);

void road_reset(road *r);
int road_set_grade_table(road *r, const double *x_m, const double *angle_rad, int n);
int road_set_heading_table(road *r, const double *x_m, const double *heading_rad, int n);
int road_set_surface_table(road *r, const double *x_m, const double *crr, int n);
int road_set_stops(road *r, const double *x_m, int n);

int road_advance_fixed(road *r, double dt_s, int n);
int road_advance_adaptive(road *r, double t_end_s);
int road_hold_stalled(road *r, double dt_s);
int road_record(road *r, double interval_s);

const double *road_series(const road *r);
int road_series_rows(const road *r);
int road_status(const road *r);
const double *road_outputs(const road *r); /* PLANT_NOUTPUTS values */
const char *road_error(const road *r);

/* Where a run's work went (bench_plant prints it): step attempts, rejections, event-cut steps,
 * events by guard (road.c's G_* order), element evaluations of any kind (right-hand sides,
 * guards, classification, outputs) and guard evaluations in event location. */
#define ROAD_PROFILE_GUARDS 32
typedef struct {
  long attempts, rejected, event_steps, evals_all, probes, restarts, stand_jumps, level_quads;
  long events_by_guard[ROAD_PROFILE_GUARDS];
} road_profile;
const road_profile *road_get_profile(const road *r);
const char *road_guard_name(int k);

double road_battery_ocv(const road *r, double soc);
void road_motor_point(const road *r, double omega_radps, double current_a, double *out4);

#endif
