/*
 * plant.c — the public plant_* API (plant.h): the settings table, the checks every value
 * passes before a model sees it, and dispatch by model_variant to the model that runs:
 *   0 thesis, 1 corrected → thesis.c (thesis.h): Kalolia's bond graph, two states;
 *   2 road               → road.c (road.h): a bike on a real road.
 * Both read the one settings array below (set[], in the units of PLANT_SETTINGS) and share
 * the integrator (hybrid.h) and the distance tables (grade.h).
 *
 * Each model keeps its own state. Settings changes go to the model that runs; switching
 * model_variant between the thesis family and road restarts the newly chosen model from
 * the settings (t = 0: there is no state to carry across), as plant_reset would. The grade
 * table goes to both models; heading, surface and stop tables only to the road model.
 */
#include "plant.h"
#include "road.h"
#include "road_steady.h"
#include "thesis.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct plant {
  double set[PLANT_NSETTINGS];
  thesis *th;
  road *rd;
  char err[200];
  char road_err_seen[200]; /* the road's last message already copied into err */
};

/* ---- the settings table ---------------------------------------------------- */

static const char *const setting_names[] = {
#define X_(id, name, def, lo, hi, unit, models, group, desc) #name,
    PLANT_SETTINGS(X_)
#undef X_
};
static const char *const setting_units[] = {
#define X_(id, name, def, lo, hi, unit, models, group, desc) unit,
    PLANT_SETTINGS(X_)
#undef X_
};
static const char *const setting_descs[] = {
#define X_(id, name, def, lo, hi, unit, models, group, desc) desc,
    PLANT_SETTINGS(X_)
#undef X_
};
static const double setting_defaults[] = {
#define X_(id, name, def, lo, hi, unit, models, group, desc) def,
    PLANT_SETTINGS(X_)
#undef X_
};
static const double setting_mins[] = {
#define X_(id, name, def, lo, hi, unit, models, group, desc) lo,
    PLANT_SETTINGS(X_)
#undef X_
};
static const double setting_maxs[] = {
#define X_(id, name, def, lo, hi, unit, models, group, desc) hi,
    PLANT_SETTINGS(X_)
#undef X_
};
static const int setting_models[] = {
#define X_(id, name, def, lo, hi, unit, models, group, desc) models,
    PLANT_SETTINGS(X_)
#undef X_
};
static const char *const setting_groups[] = {
#define X_(id, name, def, lo, hi, unit, models, group, desc) group,
    PLANT_SETTINGS(X_)
#undef X_
};
static const char *const series_names[] = {
#define X_(id, name) #name,
    PLANT_SERIES(X_)
#undef X_
};
static const char *const output_names[] = {
#define X_(id, name) #name,
    PLANT_OUTPUTS(X_)
#undef X_
};

int plant_setting_count(void) { return PLANT_NSETTINGS; }
int plant_output_count(void) { return PLANT_NOUTPUTS; }
static int valid_setting(int id) { return id >= 0 && id < PLANT_NSETTINGS; }
const char *plant_setting_name(int id) { return valid_setting(id) ? setting_names[id] : ""; }
int plant_setting_by_name(const char *name) {
  for (int i = 0; name && i < PLANT_NSETTINGS; ++i)
    if (strcmp(setting_names[i], name) == 0) return i;
  return -1;
}
const char *plant_setting_unit(int id) { return valid_setting(id) ? setting_units[id] : ""; }
const char *plant_setting_description(int id) { return valid_setting(id) ? setting_descs[id] : ""; }
double plant_setting_default(int id) { return valid_setting(id) ? setting_defaults[id] : 0.0; }
double plant_setting_min(int id) { return valid_setting(id) ? setting_mins[id] : 0.0; }
double plant_setting_max(int id) { return valid_setting(id) ? setting_maxs[id] : 0.0; }
int plant_setting_models(int id) { return valid_setting(id) ? setting_models[id] : 0; }
const char *plant_setting_group(int id) { return valid_setting(id) ? setting_groups[id] : ""; }
const char *plant_output_name(int id) { return (id >= 0 && id < PLANT_NOUTPUTS) ? output_names[id] : ""; }

static int is_road(const plant *p) { return p->set[PLANT_S_MODEL] == PLANT_MODEL_ROAD; }

/* Choices and counts: an "enum" or "bool" setting, and a number of cells, strings or assist
 * levels, takes whole numbers only. */
static int is_whole_number_setting(int id) {
  const char *unit = setting_units[id];
  return strcmp(unit, "enum") == 0 || strcmp(unit, "bool") == 0 || id == PLANT_S_BATT_SERIES ||
         id == PLANT_S_BATT_PARALLEL || id == PLANT_S_PAS_LEVEL;
}

/* A road message not yet reported becomes plant_error's (the road keeps its own buffer). */
static void take_road_error(plant *p) {
  const char *e = road_error(p->rd);
  if (!e || !e[0] || strcmp(e, p->road_err_seen) == 0) return;
  snprintf(p->road_err_seen, sizeof p->road_err_seen, "%s", e);
  snprintf(p->err, sizeof p->err, "%s", e);
}

/* ---- lifecycle and settings --------------------------------------------------- */

plant *plant_create(void) {
  plant *p = (plant *)calloc(1, sizeof(plant));
  if (!p) return NULL;
  for (int k = 0; k < PLANT_NSETTINGS; ++k) p->set[k] = setting_defaults[k];
  p->th = thesis_create(p->set, p->err, sizeof p->err);
  p->rd = road_create(p->set);
  if (!p->th || !p->rd) {
    plant_destroy(p);
    return NULL;
  }
  plant_reset(p);
  return p;
}

void plant_destroy(plant *p) {
  if (!p) return;
  thesis_destroy(p->th);
  road_destroy(p->rd);
  free(p);
}

void plant_reset(plant *p) {
  p->err[0] = 0;
  p->road_err_seen[0] = 0;
  if (is_road(p)) {
    road_reset(p->rd);
    take_road_error(p);
  } else {
    thesis_reset(p->th);
  }
}

/* One value against its own range and kind: 0, or −1 with p->err naming the setting. */
static int check_value(plant *p, int id, double value) {
  if (!valid_setting(id)) {
    snprintf(p->err, sizeof p->err, "setting id %d does not exist (0..%d)", id, PLANT_NSETTINGS - 1);
    return -1;
  }
  const char *name = setting_names[id];
  if (!isfinite(value)) {
    snprintf(p->err, sizeof p->err, "%s: %g is not a finite number", name, value);
    return -1;
  }
  if (value < setting_mins[id] || value > setting_maxs[id]) {
    const char *unit = setting_units[id];
    if (strcmp(unit, "1") == 0 || strcmp(unit, "enum") == 0 || strcmp(unit, "bool") == 0) unit = "";
    snprintf(p->err, sizeof p->err, "%s: %g%s%s is outside the allowed range %g to %g", name, value, *unit ? " " : "",
             unit, setting_mins[id], setting_maxs[id]);
    return -1;
  }
  if (is_whole_number_setting(id) && value != floor(value)) {
    const char *unit = setting_units[id];
    if (strcmp(unit, "enum") == 0 || strcmp(unit, "bool") == 0)
      snprintf(p->err, sizeof p->err, "%s: %g is not one of the whole-number choices", name, value);
    else
      snprintf(p->err, sizeof p->err, "%s: %g is not a whole number", name, value);
    return -1;
  }
  return 0;
}

int plant_set(plant *p, int id, double value) { return plant_set_many(p, &id, &value, 1); }

/*
 * Every value is checked, and the road model's cross-field rules are checked on the settings as
 * they will be once all are stored, before any is stored; then the model that runs sees one
 * change. So nothing (a stop rule, a classification) ever sees part of the old combination with
 * part of the new: a preset that changes the chemistry, the cell count and the cut-off together
 * is judged as the new bike.
 */
int plant_set_many(plant *p, const int *ids, const double *values, int n) {
  if (n < 0 || (n > 0 && (!ids || !values))) {
    snprintf(p->err, sizeof p->err, "settings batch: %d settings without their ids and values", n);
    return -1;
  }
  if (n == 0) return 0;
  int touches_road = 0;
  for (int k = 0; k < n; ++k) {
    if (check_value(p, ids[k], values[k]) != 0) return -1;
    touches_road |= (setting_models[ids[k]] & PLANT_MODELS_ROAD) != 0;
  }
  double trial[PLANT_NSETTINGS];
  memcpy(trial, p->set, sizeof trial);
  for (int k = 0; k < n; ++k) trial[ids[k]] = values[k];
  const int was_road = is_road(p);
  const int now_road = trial[PLANT_S_MODEL] == PLANT_MODEL_ROAD;
  /* The road model's cross-field checks, on the settings as they would be. */
  if (now_road && touches_road && road_check_settings(trial, p->err, sizeof p->err) != 0) return -1;
  const double jr_old = p->set[PLANT_S_JR];
  memcpy(p->set, trial, sizeof trial);
  if (was_road != now_road) {
    if (now_road) {
      road_reset(p->rd);
      take_road_error(p);
    } else {
      thesis_reset(p->th);
    }
  } else if (now_road) {
    int wind = 0;
    for (int k = 0; k < n; ++k) wind |= ids[k] == PLANT_S_WIND_FROM;
    road_settings_changed(p->rd, wind);
    take_road_error(p);
  } else {
    thesis_settings_changed(p->th, jr_old);
  }
  return 0;
}

double plant_get(const plant *p, int id) { return valid_setting(id) ? p->set[id] : 0.0; }

const double *plant_settings(const plant *p) { return p->set; }
int plant_status_of(const plant *p) { return is_road(p) ? road_status(p->rd) : thesis_status(p->th); }
const double *plant_outputs(const plant *p) { return is_road(p) ? road_outputs(p->rd) : thesis_outputs(p->th); }
const char *plant_error(const plant *p) { return p->err; }

/* ---- route tables --------------------------------------------------------------- */

/* The thesis validates the grade table (its ±0.6 rad limit holds for both models); the
 * road's own verdict counts only while the road model runs. */
int plant_set_grade_table(plant *p, const double *x_m, const double *angle_rad, int n) {
  if (thesis_set_grade_table(p->th, x_m, angle_rad, n) != 0) return -1;
  const int r = road_set_grade_table(p->rd, x_m, angle_rad, n);
  if (!is_road(p)) return 0;
  take_road_error(p);
  return r;
}

/* Road-only tables: the thesis variants accept and ignore them (plant.h), but the road
 * model keeps them for when it runs. */
static int road_table_result(plant *p, int r) {
  if (!is_road(p)) return 0;
  take_road_error(p);
  return r;
}
int plant_set_heading_table(plant *p, const double *x_m, const double *heading_rad, int n) {
  return road_table_result(p, road_set_heading_table(p->rd, x_m, heading_rad, n));
}
int plant_set_surface_table(plant *p, const double *x_m, const double *crr, int n) {
  return road_table_result(p, road_set_surface_table(p->rd, x_m, crr, n));
}
int plant_set_stops(plant *p, const double *x_m, int n) {
  return road_table_result(p, road_set_stops(p->rd, x_m, n));
}

/* The pack and the motor are road-model elements, whatever model runs. */
double plant_battery_ocv(const plant *p, double soc) { return road_battery_ocv(p->rd, soc); }
void plant_motor_point(const plant *p, double omega_radps, double current_a, double *out4) {
  road_motor_point(p->rd, omega_radps, current_a, out4);
}

/* Performance curves (road_steady.h): the road model's right-hand side at one speed. */
static int steady_refused(plant *p, double v) {
  if (!is_road(p)) {
    snprintf(p->err, sizeof p->err, "performance curves need the road model (model_variant 2)");
    return 1;
  }
  if (!(v > 0.0) || !isfinite(v) || v > 100.0) {
    snprintf(p->err, sizeof p->err, "speed %g m/s for a performance curve is not in (0, 100]", v);
    return 1;
  }
  return 0;
}
int plant_steady_point(plant *p, double speed_mps, int flags, double *out) {
  if (steady_refused(p, speed_mps)) return -1;
  road_steady_point(p->rd, p->set, speed_mps, flags, out);
  return 0;
}
int plant_steady_speed(plant *p, double v_max_mps, int flags, double *out) {
  if (steady_refused(p, v_max_mps)) return -1;
  return road_steady_speed(p->rd, p->set, v_max_mps, flags, out);
}
int plant_steady_count(void) { return ROAD_NSTEADY; }
const char *plant_steady_name(int k) { return road_steady_name(k); }

/* ---- stepping and recording ------------------------------------------------------- */

/* The road's own status, or numeric-error when it reports a failure without one. */
static int road_result(plant *p, int r) {
  take_road_error(p);
  return r < 0 ? PLANT_NUMERIC_ERROR : road_status(p->rd);
}

int plant_step_fixed(plant *p, double dt) { return plant_advance_fixed(p, dt, 1); }

int plant_advance_fixed(plant *p, double dt, int n) {
  if (is_road(p)) return road_result(p, road_advance_fixed(p->rd, dt, n));
  return thesis_advance_fixed(p->th, dt, n);
}

int plant_advance_adaptive(plant *p, double t_end) {
  if (is_road(p)) return road_result(p, road_advance_adaptive(p->rd, t_end));
  return thesis_advance_adaptive(p->th, t_end);
}

int plant_hold_stalled(plant *p, double dt_s) {
  if (is_road(p)) return road_result(p, road_hold_stalled(p->rd, dt_s));
  return thesis_hold_stalled(p->th, dt_s);
}

int plant_record(plant *p, double interval_s) {
  if (!is_road(p)) return thesis_record(p->th, interval_s);
  const int r = road_record(p->rd, interval_s);
  take_road_error(p);
  return r;
}

const double *plant_series(const plant *p) { return is_road(p) ? road_series(p->rd) : thesis_series(p->th); }
int plant_series_rows(const plant *p) { return is_road(p) ? road_series_rows(p->rd) : thesis_series_rows(p->th); }
int plant_series_cols(void) { return PLANT_NSERIES; }
const char *plant_series_col_name(int c) { return (c >= 0 && c < PLANT_NSERIES) ? series_names[c] : ""; }
