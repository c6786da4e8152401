/*
 * The step-response loop natively, for tests/pid.test.ts to compare with wasm bit
 * for bit. argv: kp ki_milli kd adc_bits from to duration_s. Prints the result
 * fields as "name value" with %.17g, which round-trips every double.
 */
#include "../actuatorLoop.h"

#include <stdio.h>
#include <stdlib.h>

int main(int argc, char **argv) {
  if (argc != 8) {
    fprintf(stderr, "usage: loop_host kp ki_milli kd adc_bits from to duration_s\n");
    return 2;
  }
  double r[LOOP_RESULT_FIELDS];
  const int rows = loop_run(atoi(argv[1]), atoi(argv[2]), atoi(argv[3]), FW_SUME_MAX_DEFAULT, 0, atoi(argv[4]),
                            atoi(argv[5]), atoi(argv[6]), atof(argv[7]), NULL, 0, r);
  if (rows < 0) {
    printf("error %d\n", rows);
    return 1;
  }
  static const char *const names[LOOP_RESULT_FIELDS] = {"settling_time_s", "overshoot_pct", "rise_time_s",
                                                        "final_adc",       "peak_adc",      "samples"};
  for (int i = 0; i < LOOP_RESULT_FIELDS; ++i) printf("%s %.17g\n", names[i], r[i]);
  return 0;
}
