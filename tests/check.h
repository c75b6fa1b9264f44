/* check.h: the test harness. Each check prints one line, "PASS name" or "FAIL name: why";
 * tests/run.sh counts them. A test program returns nonzero when any check failed. */
#ifndef DG_CHECK_H
#define DG_CHECK_H
#include <math.h>
#include <stdio.h>

static int check_failures;

/* CHECK(cond, name, fmt, ...): `fmt` describes the measured values, printed on failure and
 * also on success, so the log shows what was measured. */
#define CHECK(cond, name, ...)                                                           \
  do {                                                                                   \
    int ok_ = (cond);                                                                    \
    printf("%s %s: ", ok_ ? "PASS" : "FAIL", name);                                      \
    printf(__VA_ARGS__);                                                                 \
    printf("\n");                                                                        \
    fflush(stdout);                                                                      \
    if (!ok_) check_failures++;                                                          \
  } while (0)

/* |a - b| <= tol * |b| (relative), with the values printed. */
#define CHECK_REL(a, b, tol, name)                                                       \
  do {                                                                                   \
    double a_ = (a), b_ = (b);                                                           \
    CHECK(fabs(a_ - b_) <= (tol) * fabs(b_), name, "got %.17g want %.17g rel %.3g tol %.3g", \
          a_, b_, fabs(a_ - b_) / fabs(b_), (double)(tol));                              \
  } while (0)

#define CHECK_DONE() return check_failures ? 1 : 0
#endif
