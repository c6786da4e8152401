/*
 * check.h — the C tests' harness: CHECK counts and reports, check_summary prints
 * the closing "N passed, N failed" line CI reads and gives the exit code.
 * Included once per test program.
 */
#ifndef EBIKE_CHECK_H
#define EBIKE_CHECK_H

#include <stdio.h>

static int passed, failed;

#define CHECK(cond, ...)                                                                                               \
  do {                                                                                                                 \
    if (cond) {                                                                                                        \
      ++passed;                                                                                                        \
    } else {                                                                                                           \
      ++failed;                                                                                                        \
      printf("FAIL %s:%d: ", __FILE__, __LINE__);                                                                      \
      printf(__VA_ARGS__);                                                                                             \
      printf("\n");                                                                                                    \
    }                                                                                                                  \
  } while (0)

static inline int check_summary(const char *suite) {
  printf("%s: %d passed, %d failed\n", suite, passed, failed);
  return failed ? 1 : 0;
}

#endif
