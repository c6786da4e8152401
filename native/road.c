/*
 * road.c — the road model (model_variant 2). STUB: every entry point exists so plant.c
 * can link; the physics arrives in the following commits (road_*.c per element).
 */
#include "road.h"
#include "plant.h"

#include <stdlib.h>
#include <string.h>
#include <stdio.h>

struct road {
  const double *set;
  double out[PLANT_NOUTPUTS];
  int status;
  char err[160];
};

static const char *k_not_built = "road model not built yet";

road *road_create(const double *set) {
  road *r = calloc(1, sizeof *r);
  if (!r) return NULL;
  r->set = set;
  snprintf(r->err, sizeof r->err, "%s", k_not_built);
  return r;
}

void road_destroy(road *r) { free(r); }

int road_check_settings(const double *set, char *err, size_t errlen) {
  (void)set;
  if (err && errlen) snprintf(err, errlen, "%s", k_not_built);
  return -1;
}

void road_setting_changed(road *r, int id, double old) { (void)r; (void)id; (void)old; }

void road_reset(road *r) { memset(r->out, 0, sizeof r->out); r->status = PLANT_RUNNING; }

static int not_built(road *r) { snprintf(r->err, sizeof r->err, "%s", k_not_built); return -1; }

int road_set_grade_table(road *r, const double *x_m, const double *a, int n) { (void)x_m; (void)a; (void)n; return not_built(r); }
int road_set_heading_table(road *r, const double *x_m, const double *h, int n) { (void)x_m; (void)h; (void)n; return not_built(r); }
int road_set_surface_table(road *r, const double *x_m, const double *c, int n) { (void)x_m; (void)c; (void)n; return not_built(r); }
int road_set_stops(road *r, const double *x_m, int n) { (void)x_m; (void)n; return not_built(r); }

int road_advance_fixed(road *r, double dt_s, int n) { (void)dt_s; (void)n; not_built(r); return -1; }
int road_advance_adaptive(road *r, double t_end_s) { (void)t_end_s; not_built(r); return -1; }
int road_hold_stalled(road *r, double dt_s) { (void)dt_s; not_built(r); return -1; }
int road_record(road *r, double interval_s) { (void)interval_s; return not_built(r); }

const double *road_series(const road *r) { (void)r; return NULL; }
int road_series_rows(const road *r) { (void)r; return 0; }
int road_status(const road *r) { return r->status; }
const double *road_outputs(const road *r) { return r->out; }
const char *road_error(const road *r) { return r->err; }

double road_battery_ocv(const road *r, double soc) { (void)r; (void)soc; return 0.0; }
void road_motor_point(const road *r, double omega_radps, double current_a, double *out4) {
  (void)r; (void)omega_radps; (void)current_a;
  for (int i = 0; i < 4; i++) out4[i] = 0.0;
}
