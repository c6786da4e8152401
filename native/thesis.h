/*
 * thesis.h — the thesis plant (model_variant 0 thesis, 1 corrected): internal interface
 * between plant.c, which owns the settings array and the message buffer and dispatches
 * the public plant_* API by model_variant, and thesis.c. States, equations and units:
 * plant.h and thesis.c.
 *
 * `set` and `err` stay plant.c's and must outlive the thesis; plant.c calls
 * thesis_settings_changed after every accepted plant_set or plant_set_many while a thesis
 * variant is active, and clears err before thesis_reset.
 */
#ifndef EBIKE_THESIS_H
#define EBIKE_THESIS_H

#include <stddef.h>

typedef struct thesis thesis;

thesis *thesis_create(const double *set, char *err, size_t errlen);
void thesis_destroy(thesis *p);
void thesis_reset(thesis *p);
/* After plant.c has stored one or several settings as one change (Jr was jr_before): mid-ride
 * changes take effect here. */
void thesis_settings_changed(thesis *p, double jr_before);
int thesis_set_grade_table(thesis *p, const double *x_m, const double *angle_rad, int n);

int thesis_advance_fixed(thesis *p, double dt_s, int n);
int thesis_advance_adaptive(thesis *p, double t_end_s);
int thesis_hold_stalled(thesis *p, double dt_s);
int thesis_record(thesis *p, double interval_s);

const double *thesis_series(const thesis *p);
int thesis_series_rows(const thesis *p);
int thesis_status(const thesis *p);
const double *thesis_outputs(const thesis *p);

#endif
