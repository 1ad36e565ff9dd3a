/* A very small assertion harness for the host tests. */
#ifndef DDC_TEST_H
#define DDC_TEST_H

#include <math.h>
#include <stdio.h>

extern int ddc_test_case_failed;

#define DDC_FAIL_AT(...)                                                                   \
    do {                                                                                   \
        ddc_test_case_failed = 1;                                                          \
        fprintf(stderr, "  %s:%d: ", __FILE__, __LINE__);                                   \
        fprintf(stderr, __VA_ARGS__);                                                      \
        fprintf(stderr, "\n");                                                             \
    } while (0)

#define CHECK(cond)                                                                        \
    do {                                                                                   \
        if (!(cond)) {                                                                     \
            DDC_FAIL_AT("CHECK(%s) failed", #cond);                                        \
        }                                                                                  \
    } while (0)

/* |actual - expected| <= atol + rtol * |expected| (infinities must match exactly). */
#define CHECK_CLOSE(actual, expected, atol, rtol)                                          \
    do {                                                                                   \
        double a_ = (double)(actual);                                                      \
        double e_ = (double)(expected);                                                    \
        int ok_ = isinf(e_) ? (a_ == e_) : (fabs(a_ - e_) <= (atol) + (rtol)*fabs(e_));    \
        if (!ok_) {                                                                        \
            DDC_FAIL_AT("%s = %.9g, expected %.9g (diff %.3g)", #actual, a_, e_, a_ - e_); \
        }                                                                                  \
    } while (0)

/* Angles [rad] compared through their wrapped difference. */
#define CHECK_ANGLE_CLOSE(actual, expected, atol)                                          \
    do {                                                                                   \
        double d_ = remainder((double)(actual) - (double)(expected), 2.0 * M_PI_D);         \
        if (!(fabs(d_) <= (atol))) {                                                       \
            DDC_FAIL_AT("angle %s = %.9g, expected %.9g (wrapped diff %.3g)", #actual,     \
                        (double)(actual), (double)(expected), d_);                         \
        }                                                                                  \
    } while (0)

#define M_PI_D 3.14159265358979323846

#endif /* DDC_TEST_H */
