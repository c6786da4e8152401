/* rig.c — see rig.h for the order of a step and why passes are counted. */
#include "rig.h"

#include <math.h>
#include <stdlib.h>

/* A pass due a hair after the step start (m·P a rounding above k·dt) still runs now. */
#define PASS_SLACK (1e-9 * FW_CONTROL_PERIOD_S)

struct rig {
  double t0_s;    /* clock at the last change of dt */
  double dt_s;    /* step length since then (0 before the first step) */
  double steps;   /* steps of dt_s since t0_s */
  double steps_total;
  double passes;  /* passes run; pass m is due at m·FW_CONTROL_PERIOD_S */
  char keys[RIG_KEYQ_CAP];
  int key_head, key_count;
};

rig *rig_create(void) {
  rig *r = (rig *)calloc(1, sizeof(rig));
  return r;
}

void rig_destroy(rig *r) { free(r); }

void rig_reset(rig *r) {
  r->t0_s = r->dt_s = r->steps = r->steps_total = r->passes = 0.0;
  r->key_head = r->key_count = 0;
}

int rig_press_key(rig *r, char key) {
  const int ok = (key >= '0' && key <= '9') || key == '*' || key == '#';
  if (!ok || r->key_count == RIG_KEYQ_CAP) return -1;
  r->keys[(r->key_head + r->key_count++) % RIG_KEYQ_CAP] = key;
  return 0;
}

int rig_keys_pending(const rig *r) { return r->key_count; }

double rig_time_s(const rig *r) { return r->t0_s + r->steps * r->dt_s; }
double rig_passes(const rig *r) { return r->passes; }
double rig_steps(const rig *r) { return r->steps_total; }

static int live(int status) { return status == PLANT_RUNNING || status == PLANT_STALLED; }

static void pass(rig *r, plant *p, board *b) {
  const double *o = plant_outputs(p);
  const board_sensors s = {o[PLANT_O_VOLTAGE], o[PLANT_O_CURRENT], o[PLANT_O_SPEED]};
  char key = 0;
  if (r->key_count > 0 && board_keys_pending(b) == 0) {
    key = r->keys[r->key_head];
    r->key_head = (r->key_head + 1) % RIG_KEYQ_CAP;
    --r->key_count;
  }
  board_step(b, &s, key);
  r->passes += 1.0;
  const int mode = board_plant_mode(b);
  if (plant_get(p, PLANT_S_MODE) != mode) plant_set(p, PLANT_S_MODE, mode);
  const double ratio = board_cvt_ratio(b);
  if (plant_get(p, PLANT_S_GEAR) != ratio) plant_set(p, PLANT_S_GEAR, ratio);
}

int rig_advance(rig *r, plant *p, board *b, double dt_s, int n) {
  if (!(dt_s > 0.0) || !isfinite(dt_s)) return plant_status_of(p);
  if (dt_s != r->dt_s) {
    r->t0_s = rig_time_s(r);
    r->dt_s = dt_s;
    r->steps = 0.0;
  }
  for (int k = 0; k < n && live(plant_status_of(p)); ++k) {
    const double t = rig_time_s(r);
    while (r->passes * FW_CONTROL_PERIOD_S <= t + PASS_SLACK) pass(r, p, b);
    if (plant_status_of(p) == PLANT_STALLED)
      plant_hold_stalled(p, dt_s);
    else
      plant_step_fixed(p, dt_s);
    r->steps += 1.0;
    r->steps_total += 1.0;
  }
  return plant_status_of(p);
}
