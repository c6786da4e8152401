/*
 * plant_commands.h — the plant commands both line-protocol hosts read (plant_host.c,
 * rig_host.c), so the golden tests drive a plant the same way through either:
 *   set NAME VALUE          a setting by its name in PLANT_SETTINGS
 *   grade N, then N lines   "distance_m angle_rad": the grade table
 *   heading N, then N lines "distance_m heading_rad" (road model)
 *   surface N, then N lines "distance_m crr" (road model)
 *   stops N, then N lines   "distance_m" (road model)
 * Host-only (stdio); the library in native/ has no I/O.
 */
#ifndef EBIKE_HOST_PLANT_COMMANDS_H
#define EBIKE_HOST_PLANT_COMMANDS_H

#include "../plant.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { HOST_GRADE_MAX = 100000 };

/* 1: word was a plant command and succeeded; 0: not a plant command; −1: it failed
 * (the message, naming the line, is on stderr). *lineno advances over the grade rows. */
static int host_plant_command(plant *p, const char *word, const char *line, FILE *in, int *lineno) {
  char name[128], row[512];
  if (strcmp(word, "set") == 0) {
    double v;
    if (sscanf(line, "%*s %127s %lf", name, &v) != 2) {
      fprintf(stderr, "line %d: cannot parse: %s", *lineno, line);
      return -1;
    }
    const int id = plant_setting_by_name(name);
    if (id < 0 || plant_set(p, id, v) != 0) {
      fprintf(stderr, "line %d: %s%s\n", *lineno, id < 0 ? "unknown setting " : "", id < 0 ? name : plant_error(p));
      return -1;
    }
    return 1;
  }
  const int table = strcmp(word, "grade") == 0 ? 0 : strcmp(word, "heading") == 0 ? 1 : strcmp(word, "surface") == 0 ? 2
                    : strcmp(word, "stops") == 0 ? 3 : -1;
  if (table < 0) return 0;
  int n;
  if (sscanf(line, "%*s %d", &n) != 1 || n < 0 || n > HOST_GRADE_MAX) {
    fprintf(stderr, "line %d: cannot parse: %s", *lineno, line);
    return -1;
  }
  double *x = malloc(sizeof(double) * (size_t)(n + 1)), *a = malloc(sizeof(double) * (size_t)(n + 1));
  int rc = x && a ? 0 : -1;
  for (int k = 0; rc == 0 && k < n; ++k) {
    ++*lineno;
    if (!fgets(row, sizeof row, in) || sscanf(row, "%lf %lf", &x[k], &a[k]) != (table == 3 ? 1 : 2)) {
      fprintf(stderr, "line %d: cannot parse a %s row\n", *lineno, word);
      rc = -1;
    }
  }
  if (rc == 0 && table > 0) {
    const int r = table == 1 ? plant_set_heading_table(p, x, a, n)
                  : table == 2 ? plant_set_surface_table(p, x, a, n)
                               : plant_set_stops(p, x, n);
    if (r != 0) {
      fprintf(stderr, "line %d: %s\n", *lineno, plant_error(p));
      rc = -1;
    }
  } else if (rc == 0 && plant_set_grade_table(p, x, a, n) != 0) {
    fprintf(stderr, "line %d: %s\n", *lineno, plant_error(p));
    rc = -1;
  }
  free(x);
  free(a);
  return rc == 0 ? 1 : -1;
}

#endif
