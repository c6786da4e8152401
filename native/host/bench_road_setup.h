/*
 * bench_road_setup.h — the road model's bench ride (bench_plant.c, road_checks.c; bench/bench.ts
 * mirrors it): reconstructed test drive 1 with every element on, and the fixture reader.
 */
#ifndef EBIKE_BENCH_ROAD_SETUP_H
#define EBIKE_BENCH_ROAD_SETUP_H

#include "../plant.h"
#include "../road.h"

#include <stdio.h>
#include <stdlib.h>

/* Every element on: regeneration through the chain at stops and on descents (speed limit),
 * a rider at 100 W with pedal assist, shifting and a target speed, wind with a heading that
 * turns through the compass, two surfaces, the route's 20 stop signs. */
static inline void bench_road_setup(plant *p, const double *gx, const double *ga, int gn, const double *st, int ns,
                             double length_m) {
  double hx[32], hh[32];
  for (int k = 0; k < 32; ++k) {
    hx[k] = length_m * k / 31.0;
    hh[k] = 0.37 * k;
  }
  const double sx[] = {3000.0, 9000.0, 12000.0}, sc[] = {0.009, 0.005, 0.012};
  static const struct {
    const char *name;
    double v;
  } s[] = {{"model_variant", 2}, {"drive_mode", 1}, {"headwind_mps", 1}, {"wind_speed_mps", 3},
           {"wind_from_deg", 250}, {"rider_power_w", 100}, {"pas_level", 1}, {"rider_shifts_cvt", 1},
           {"rider_speed_limit_mps", 8}, {"rider_target_speed_mps", 8.5}};
  for (size_t k = 0; k < sizeof s / sizeof s[0]; ++k) plant_set(p, plant_setting_by_name(s[k].name), s[k].v);
  plant_set(p, PLANT_S_MAX_DISTANCE, length_m);
  plant_set_grade_table(p, gx, ga, gn);
  plant_set_stops(p, st, ns);
  plant_set_heading_table(p, hx, hh, 32);
  plant_set_surface_table(p, sx, sc, 3);
}

/* The fixture: "grade N" + N rows, "stops N" + N rows, "length L". 0 or −1. */
static inline int read_road_fixture(const char *path, double **gx, double **ga, int *gn, double **st, int *ns, double *len) {
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  char line[256];
  int n, ok = 1;
  *gn = *ns = 0;
  *gx = *ga = *st = NULL;
  *len = 0.0;
  while (ok && fgets(line, sizeof line, f)) {
    if (line[0] == '#') continue;
    if (sscanf(line, "grade %d", &n) == 1 && n > 0) {
      *gx = malloc(sizeof(double) * (size_t)n);
      *ga = malloc(sizeof(double) * (size_t)n);
      for (int k = 0; ok && k < n; ++k) ok = fgets(line, sizeof line, f) && sscanf(line, "%lf %lf", &(*gx)[k], &(*ga)[k]) == 2;
      *gn = n;
    } else if (sscanf(line, "stops %d", &n) == 1 && n > 0) {
      *st = malloc(sizeof(double) * (size_t)n);
      for (int k = 0; ok && k < n; ++k) ok = fgets(line, sizeof line, f) && sscanf(line, "%lf", &(*st)[k]) == 1;
      *ns = n;
    } else {
      sscanf(line, "length %lf", len);
    }
  }
  fclose(f);
  return ok && *gn > 0 ? 0 : -1;
}

/* The same tables on a road object of its own (the plant keeps its road private). */
static inline void bench_road_tables(road *rd, const double *gx, const double *ga, int gn, const double *st, int ns,
                                     double length_m) {
  double hx[32], hh[32];
  for (int k = 0; k < 32; ++k) hx[k] = length_m * k / 31.0, hh[k] = 0.37 * k;
  const double sx[] = {3000.0, 9000.0, 12000.0}, sc[] = {0.009, 0.005, 0.012};
  road_set_grade_table(rd, gx, ga, gn);
  road_set_stops(rd, st, ns);
  road_set_heading_table(rd, hx, hh, 32);
  road_set_surface_table(rd, sx, sc, 3);
}

#endif
