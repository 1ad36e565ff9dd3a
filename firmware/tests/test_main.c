/* Host test runner: runs every case, prints each failure, closes with "N passed, N failed"
 * and exits non-zero if any case failed. */
#include <stdio.h>

#include "ddc_test.h"
#include "tests.h"

int ddc_test_case_failed = 0;

typedef struct {
    const char *name;
    void (*run)(void);
} test_case_t;

#define DDC_TEST_ENTRY(name) {#name, name},
static const test_case_t cases[] = {DDC_TEST_CASES(DDC_TEST_ENTRY)};

int main(void)
{
    unsigned passed = 0;
    unsigned failed = 0;
    size_t i;
    for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        ddc_test_case_failed = 0;
        cases[i].run();
        if (ddc_test_case_failed) {
            ++failed;
            printf("FAIL %s\n", cases[i].name);
        } else {
            ++passed;
            printf("ok   %s\n", cases[i].name);
        }
    }
    printf("%u passed, %u failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}
