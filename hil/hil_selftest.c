/* Harness self-test on one firmware ELF, no plant: the encoder interrupts fire exactly once
 * per driven edge and never without one, the firmware sleeps between control ticks, and
 * the control ticks come every period. Prints the cycle figures it measures.
 *
 *   hil_selftest ELF [tick_ms]
 */
#include "hil.h"

#include <stdio.h>
#include <stdlib.h>

#define INT0_VECT 1
#define INT1_VECT 2
#define TIMER2_COMPA_VECT 7

static int failures;

static void expect(int ok, const char *what)
{
    printf("%s: %s\n", ok ? "ok  " : "FAIL", what);
    if (!ok) {
        ++failures;
    }
}

int main(int argc, char **argv)
{
    hil_stats_t st;
    hil_burst_t bursts[256];
    uint32_t nb;
    unsigned tick_ms = argc > 2 ? (unsigned)atoi(argv[2]) : 100u;
    hil_t *h;

    if (argc < 2) {
        fprintf(stderr, "usage: %s ELF [tick_ms]\n", argv[0]);
        return 2;
    }
    h = hil_open(argv[1], 16000000u, 5000u, 200u);
    if (h == NULL) {
        fprintf(stderr, "hil_open: %s\n", hil_last_error());
        return 1;
    }
    /* 2 s standing still: no edges, so no encoder interrupt at all */
    for (int ms = 0; ms < 2000; ++ms) {
        if (hil_step(h, 0, 0, 0) != 0) {
            fprintf(stderr, "hil_step: %s\n", hil_last_error());
            return 1;
        }
    }
    hil_stats(h, &st);
    expect(st.isr_entries[INT0_VECT] == 0 && st.isr_entries[INT1_VECT] == 0,
           "no encoder interrupt without an edge (no phantom ticks)");
    expect(st.isr_entries[TIMER2_COMPA_VECT] >= 1990, "Timer2 ticks every millisecond");
    expect(st.sleep_cycles > st.cycle / 2, "the firmware sleeps between ticks");
    nb = hil_take_bursts(h, bursts, 256);
    /* the first burst is start-up; then one control step per period */
    expect(nb >= 2000u / tick_ms, "one recorded burst per control period");

    /* 1 s with 1 count per ms on the left and 3 per ms on the right */
    for (int ms = 0; ms < 1000; ++ms) {
        hil_step(h, 1, 3, 0);
    }
    hil_stats(h, &st);
    expect(st.edges_left == 1000 && st.edges_right == 3000, "all edges driven");
    expect(st.isr_entries[INT1_VECT] == st.edges_left, "INT1 entries == left edges");
    expect(st.isr_entries[INT0_VECT] == st.edges_right, "INT0 entries == right edges");
    printf("cycles %llu, asleep %llu, main %llu, INT0 %llu cycles in %llu entries, "
           "INT1 %llu in %llu, TIMER2_COMPA %llu in %llu\n",
           (unsigned long long)st.cycle, (unsigned long long)st.sleep_cycles,
           (unsigned long long)st.main_cycles, (unsigned long long)st.isr_cycles[INT0_VECT],
           (unsigned long long)st.isr_entries[INT0_VECT],
           (unsigned long long)st.isr_cycles[INT1_VECT],
           (unsigned long long)st.isr_entries[INT1_VECT],
           (unsigned long long)st.isr_cycles[TIMER2_COMPA_VECT],
           (unsigned long long)st.isr_entries[TIMER2_COMPA_VECT]);
    for (uint32_t i = 0; i < nb && i < 4; ++i) {
        printf("burst %u: start %llu, main %llu cycles, span %llu\n", (unsigned)i,
               (unsigned long long)bursts[i].start, (unsigned long long)bursts[i].main_cycles,
               (unsigned long long)(bursts[i].end - bursts[i].start));
    }
    hil_close(h);
    printf("%s\n", failures ? "selftest FAILED" : "selftest passed");
    return failures ? 1 : 0;
}
