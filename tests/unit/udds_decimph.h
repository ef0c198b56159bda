/* Test helper: the UDDS of data/cycles/udds.csv in whole 0.1 mph, as firmware/tools/cycle_pack.c
 * derives it (the speed's double / CYCLE_IMAGE_MPS_PER_RAW, 0.1 mph, rounded half up). Include
 * after <cmocka.h>. */
#ifndef TEST_UDDS_DECIMPH_H
#define TEST_UDDS_DECIMPH_H

#include <stdint.h>
#include <stdio.h>

#include "common/vehicle/cycle_image.h"

/* The samples into v[0..cap); their count (asserts the file is there, 1 Hz from 0 s). */
static uint16_t udds_decimph(uint16_t *v, uint16_t cap)
{
    FILE *f = fopen("data/cycles/udds.csv", "r");
    assert_non_null(f);
    char line[128];
    uint16_t n = 0;
    assert_non_null(fgets(line, sizeof line, f)); /* header */
    double t, mps;
    while (fgets(line, sizeof line, f) && sscanf(line, "%lf,%lf", &t, &mps) == 2) {
        assert_true(t == (double)n && n < cap);
        v[n++] = (uint16_t)(mps / CYCLE_IMAGE_MPS_PER_RAW + 0.5);
    }
    fclose(f);
    return n;
}

#endif
