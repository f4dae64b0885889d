/* A minimal test harness: CHECK-style macros that count, report the failing line, and a
 * summary line "N passed, M failed" from check_finish(), whose value is the exit code. */
#ifndef CAUSTICS_TEST_CHECK_H
#define CAUSTICS_TEST_CHECK_H

#include <math.h>
#include <stdio.h>

static int check_passed, check_failed;

#define CHECK(cond)                                                                        \
    do {                                                                                   \
        if (cond) {                                                                        \
            check_passed++;                                                                \
        } else {                                                                           \
            check_failed++;                                                                \
            fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond);        \
        }                                                                                  \
    } while (0)

/* |a − b| <= tol, with both values printed on failure. */
#define CHECK_NEAR(a, b, tol)                                                              \
    do {                                                                                   \
        double check_a_ = (a), check_b_ = (b), check_t_ = (tol);                           \
        if (fabs(check_a_ - check_b_) <= check_t_) {                                       \
            check_passed++;                                                                \
        } else {                                                                           \
            check_failed++;                                                                \
            fprintf(stderr, "%s:%d: CHECK_NEAR failed: %s = %.17g, %s = %.17g, tol %g\n",  \
                    __FILE__, __LINE__, #a, check_a_, #b, check_b_, check_t_);             \
        }                                                                                  \
    } while (0)

/* |a − b| <= rel · max(|a|, |b|) */
#define CHECK_REL(a, b, rel)                                                               \
    do {                                                                                   \
        double check_a_ = (a), check_b_ = (b), check_r_ = (rel);                           \
        double check_s_ = fmax(fabs(check_a_), fabs(check_b_));                            \
        if (fabs(check_a_ - check_b_) <= check_r_ * check_s_) {                            \
            check_passed++;                                                                \
        } else {                                                                           \
            check_failed++;                                                                \
            fprintf(stderr, "%s:%d: CHECK_REL failed: %s = %.17g, %s = %.17g, rel %g\n",   \
                    __FILE__, __LINE__, #a, check_a_, #b, check_b_, check_r_);             \
        }                                                                                  \
    } while (0)

static inline int check_finish(void)
{
    printf("%d passed, %d failed\n", check_passed, check_failed);
    return check_failed == 0 ? 0 : 1;
}

#endif
