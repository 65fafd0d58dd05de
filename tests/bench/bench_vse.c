/**
 * @file bench_vse.c
 * @brief Benchmark of the vehicle-state estimators (core/tfm_vse.h): cost of
 *        one tfm_vse_step (every estimator of the 1 ms step: reference speed,
 *        loads, torque-balance Fx, one wheel's friction update, vy,
 *        plausibility) over the scripted inputs of
 *        tests/target/vec_vse_script.h (3,000 steps: cruising, ABS-like
 *        braking, sensor faults, driving, random / clamped / invalid inputs).
 *
 * Cortex-M4 (build/m4-{soft,hard}/tests/bench/bench_vse.elf): every step in
 * the measurement window tfm_icount_begin_vse / _end_vse
 * (tfm_icount_marker.h); min == max is the constant instruction count.
 * Host: ns per step (best of 9 rounds) on stderr.  Both print the same
 * digest line and the state size.
 */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "tfm_blob.h"
#include "tfm_crc32.h"
#include "tfm_default_calibration.h"
#include "tfm_icount_marker.h"
#include "tfm_vse.h"
#include "../target/vec_vse_script.h"
#if !defined(TFM_TARGET_M4)
#include <time.h>
#endif

TFM_ICOUNT_MARKERS(vse)

static tfm_vse_t g_est;
static tfm_vse_input_t g_in[VSE_SCRIPT_STEPS];
static tfm_vse_output_t g_out;

static uint32_t run_once(void)
{
    uint32_t crc = TFM_CRC32_INIT;
    tfm_vse_reset(&g_est);
    for (uint32_t k = 0u; k < VSE_SCRIPT_STEPS; k++) {
        tfm_icount_begin_vse();
        tfm_vse_step(&g_est, &g_in[k], &g_out);
        tfm_icount_end_vse();
        crc = tfm_crc32_update(crc, (const uint8_t *)&g_out.v_ref_q16, sizeof g_out.v_ref_q16);
        crc = tfm_crc32_update(crc, (const uint8_t *)&g_out.wheel[k & 3u].mu_hat_q16, sizeof(int32_t));
    }
    return tfm_crc32_final(crc);
}

int main(void)
{
    tfm_blob_t blob;
    tfm_vse_config_t cfg;
    tfm_vse_default_config(&cfg);
    if ((tfm_blob_validate(tfm_default_calibration, tfm_default_calibration_size, &blob) != TFM_BLOB_OK) ||
        (tfm_vse_init(&g_est, &blob, &cfg, NULL) != TFM_VSE_OK)) {
        printf("bench-vse: init failed\n");
        return 1;
    }
    (void)tfm_vse_background(&g_est); /* the gentle-braking cue's grids */
    vse_script_rng = 0x0DDC0FFEu;
    for (uint32_t k = 0u; k < VSE_SCRIPT_STEPS; k++) {
        vse_script_input(k, &g_in[k]);
    }
    uint32_t dig = run_once();
    printf("vse digest %08lx steps %lu state_bytes %lu\n", (unsigned long)dig, (unsigned long)VSE_SCRIPT_STEPS,
           (unsigned long)sizeof g_est);
#if !defined(TFM_TARGET_M4)
    double best = 1e30;
    for (int r = 0; r < 9; r++) {
        struct timespec a, b;
        clock_gettime(CLOCK_MONOTONIC, &a);
        (void)run_once();
        clock_gettime(CLOCK_MONOTONIC, &b);
        double ns = ((double)(b.tv_sec - a.tv_sec) * 1e9 + (double)(b.tv_nsec - a.tv_nsec)) / VSE_SCRIPT_STEPS;
        best = ns < best ? ns : best;
    }
    fprintf(stderr, "host vse ns_per_step %.1f\n", best);
#endif
    return 0;
}
