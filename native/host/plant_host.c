/*
 * plant_host — the native build of the plant behind a line protocol on stdin,
 * so tests can run the very same scenario natively and in wasm and compare.
 *
 *   set NAME VALUE       a setting, by its name in plant.h
 *   grade N              followed by N lines "x_m angle_rad"
 *   record INTERVAL_S    record the time series
 *   reset
 *   fixed DT_S           fixed steps until the run ends
 *   adaptive [T_END_S]   adaptive integration until the run ends (or T_END_S)
 *   print                every output as "name value" (%.17g), then the series
 *
 * Errors go to stderr with the line number, and the exit code is 1.
 */
#include "../plant.h"
#include "plant_commands.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int main(void) {
  plant *p = plant_create();
  char line[512], word[64];
  int lineno = 0;
  if (!p) return 1;
  while (fgets(line, sizeof line, stdin)) {
    ++lineno;
    if (sscanf(line, "%63s", word) != 1 || word[0] == '#') continue;
    const int handled = host_plant_command(p, word, line, stdin, &lineno);
    if (handled < 0) return 1;
    if (handled > 0) continue;
    if (strcmp(word, "record") == 0) {
      double dt;
      if (sscanf(line, "%*s %lf", &dt) != 1) goto syntax;
      if (plant_record(p, dt) != 0) goto plant_err;
    } else if (strcmp(word, "reset") == 0) {
      plant_reset(p);
    } else if (strcmp(word, "fixed") == 0) {
      double dt;
      if (sscanf(line, "%*s %lf", &dt) != 1 || !(dt > 0)) goto syntax;
      while (plant_status_of(p) == PLANT_RUNNING) plant_advance_fixed(p, dt, 1000);
    } else if (strcmp(word, "adaptive") == 0) {
      double t_end = 1e300;
      sscanf(line, "%*s %lf", &t_end);
      plant_advance_adaptive(p, t_end);
    } else if (strcmp(word, "print") == 0) {
      const double *o = plant_outputs(p);
      for (int i = 0; i < plant_output_count(); ++i) printf("%s %.17g\n", plant_output_name(i), o[i]);
      const int rows = plant_series_rows(p), cols = plant_series_cols();
      const double *s = plant_series(p);
      printf("series %d %d\n", rows, cols);
      for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) printf("%.17g%c", s[r * cols + c], c + 1 == cols ? '\n' : ' ');
      printf("error %s\n", plant_error(p));
    } else {
      goto syntax;
    }
  }
  plant_destroy(p);
  return 0;
syntax:
  fprintf(stderr, "line %d: cannot parse: %s", lineno, line);
  return 1;
plant_err:
  fprintf(stderr, "line %d: %s\n", lineno, plant_error(p));
  return 1;
}
