/* wall.c: the wall clock of progress reports and wall-time columns (wall.h). */
#include <time.h>

#include "wall.h"

double dg_wall_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}
