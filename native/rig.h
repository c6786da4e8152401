/*
 * rig.h — the board in the loop with the bike: a plant (plant.h) and a board (board.h)
 * stepped together in fixed steps, as the prototype rode (figure 6.17's loop on the
 * bike of figures 4.15/4.16).
 *
 * Each fixed step of dt_s, at rig time t = t0 + k·dt_s:
 *   while a pass is due (pass m is due at m·FW_CONTROL_PERIOD_S ≤ t):
 *     board_step(sensors = the plant's voltage_v, current_a, speed_mps now,
 *                key = the next local key (rig_press_key), held back while the board
 *                      still has remote keys queued, so neither is lost)
 *     drive_mode ← board_plant_mode   (relays: battery, regeneration or open circuit)
 *     gear_ratio ← board_cvt_ratio    (the actuator's measured position, not the gear asked for)
 *     each written only when it differs from the plant's setting: a write re-classifies the
 *     plant's modes and restarts its step cache, so an unchanged one is skipped
 *   then the plant takes one fixed step (plant_step_fixed), or, while stalled (at rest,
 *   no current, nothing changing until the board changes an input), only its clock runs
 *   (plant_hold_stalled), so sim time and the board's passes stay in step.
 *
 * Why passes are counted and not accumulated: m·P and k·dt are each one rounding from
 * exact, so a pass is never a step late after hours of 0.05 s additions; with dt = P
 * there is exactly one pass per step. A step longer than P runs every pass it owes
 * (sensors held at the step's start). Splitting a ride into rig_advance calls of any
 * sizes gives the same result bit for bit (the scheduler's frames rely on this).
 *
 * Pure C: no I/O. The rig holds only its clock and the local key queue; the plant and
 * the board are the caller's and may be used between calls (board_rx, plant_set).
 */
#ifndef EBIKE_RIG_H
#define EBIKE_RIG_H

#include "board.h"
#include "plant.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { RIG_KEYQ_CAP = 16 };

typedef struct rig rig;

rig *rig_create(void);
void rig_destroy(rig *r);
/* Clock to 0, no keys queued; the next step runs pass 0 at once. */
void rig_reset(rig *r);
/* A press on the board's own keypad ('0'..'9', '*', '#'), read by a later pass.
 * Returns 0, or −1 for another character or a full queue. */
int rig_press_key(rig *r, char key);
int rig_keys_pending(const rig *r);
/* n fixed steps of dt_s; stops early when the plant's run ends (any status but running
 * or stalled). Returns the plant's status, as plant_advance_fixed does. */
int rig_advance(rig *r, plant *p, board *b, double dt_s, int n);
double rig_time_s(const rig *r);
double rig_passes(const rig *r); /* passes run since reset (a double: exact to 2^53) */
double rig_steps(const rig *r);

#ifdef __cplusplus
}
#endif
#endif
