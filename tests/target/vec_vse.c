/**
 * @file vec_vse.c
 * @brief Test vectors of the vehicle-state estimators (core/tfm_vse.c,
 *        tfm_vse_mu.c) on the built-in calibration: the scripted steps of
 *        vec_vse_script.h (every output word of every step folded into a
 *        CRC-32), a reset and a second pass, and friction samples over a
 *        grid of load, slip, force and pressure.
 *
 * Prints `vse.<case> <count> <crc32-hex>` lines, identical on the host and on
 * Cortex-M4 (soft and hard float; scripts/run_target_tests.sh compares them),
 * then `vse.selfcheck <failures>`; exits 1 if a known-answer check fails
 * (init, the dropout and stuck-at-zero flags of the script, the bias flag).
 */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "tfm_blob.h"
#include "tfm_crc32.h"
#include "tfm_default_calibration.h"
#include "tfm_vse.h"
#include "vec_vse_script.h"

#define VEC_PREFIX "vse"
#define VEC_RNG_SEED 0x5EEDF00Du
#define VEC_COUNT_WORDS 1
#include "vec_digest.h"

static tfm_vse_t g_est;

static void dg_out(digest_t *d, const tfm_vse_output_t *o)
{
    for (uint32_t w = 0u; w < TFM_VSE_WHEELS; w++) {
        const tfm_vse_wheel_out_t *x = &o->wheel[w];
        dg_s32(d, x->fz_q12);
        dg_s32(d, x->fx_q12);
        dg_s32(d, x->domega_q16);
        dg_s32(d, x->slip_q16);
        dg_s32(d, x->radius_q28);
        dg_s32(d, x->mu_hat_q16);
        dg_s32(d, x->mu_conf_q16);
        dg_u32(d, x->status);
    }
    dg_s32(d, o->v_ref_q16);
    dg_s32(d, o->ax_q16);
    dg_s32(d, o->ax_bias_q16);
    dg_s32(d, o->vy_q16);
    dg_s32(d, o->vy_quality_q16);
    dg_u32(d, o->status);
}

int main(void)
{
    uint32_t failures = 0u;
    tfm_blob_t blob;
    tfm_vse_config_t cfg;
    uint32_t detail = 0u;
    tfm_vse_default_config(&cfg);
    if ((tfm_blob_validate(tfm_default_calibration, tfm_default_calibration_size, &blob) != TFM_BLOB_OK) ||
        (tfm_vse_init(&g_est, &blob, &cfg, &detail) != TFM_VSE_OK)) {
        printf("vse.init failed\n");
        return 1;
    }
    (void)tfm_vse_background(&g_est); /* the gentle-braking cue's grids */
    static tfm_vse_input_t in;
    static tfm_vse_output_t out;
    uint32_t flags_seen[TFM_VSE_WHEELS] = {0u, 0u, 0u, 0u};
    uint32_t vehicle_seen = 0u;
    for (uint32_t pass = 0u; pass < 2u; pass++) {
        digest_t d;
        dg_start(&d);
        vse_script_rng = 0x0DDC0FFEu;
        for (uint32_t k = 0u; k < VSE_SCRIPT_STEPS; k++) {
            vse_script_input(k, &in);
            tfm_vse_step(&g_est, &in, &out);
            dg_out(&d, &out);
            if (k < 2700u) {
                for (uint32_t w = 0u; w < TFM_VSE_WHEELS; w++) {
                    flags_seen[w] |= out.wheel[w].status;
                }
                vehicle_seen |= out.status;
            }
        }
        dg_print((pass == 0u) ? "script" : "script_after_reset", &d);
        tfm_vse_reset(&g_est);
    }
    /* known answers of the script: dropout of wheel 1, stuck-at-zero
     * pressure of wheel 2, the learnt +1 m/s^2 bias, a rejected load hint */
    failures += ((flags_seen[1] & (uint32_t)TFM_VSE_W_SPEED_FAULT) != 0u) ? 0u : 1u;
    failures += ((flags_seen[0] & (uint32_t)TFM_VSE_W_SPEED_FAULT) == 0u) ? 0u : 1u;
    failures += ((flags_seen[2] & (uint32_t)TFM_VSE_W_BRAKE_FAULT) != 0u) ? 0u : 1u;
    failures += ((vehicle_seen & (uint32_t)TFM_VSE_V_AX_BIAS) != 0u) ? 0u : 1u;
    failures += ((flags_seen[3] & (uint32_t)TFM_VSE_W_FZ_REJECTED) != 0u) ? 0u : 1u;

    /* friction samples over a grid, and random ones */
    {
        digest_t d;
        dg_start(&d);
        for (int32_t fz = 500; fz <= 9500; fz += 1500) {
            for (int32_t ks = -40; ks <= 40; ks += 3) {
                for (int32_t u = 0; u <= 12; u++) {
                    int32_t weight = 0;
                    uint32_t fl = 0u;
                    const int32_t kappa = ks * 655;              /* -26 % .. 26 % */
                    const int32_t fx = (fz * u / 10) * 4096 * ((ks < 0) ? -1 : 1);
                    const int32_t p = (200 + (u * 7)) * 65536;
                    int32_t mu = tfm_vse_mu_sample(&g_est.mu, fx, fz * 4096, kappa, p, cfg.tire_kpa_nom_q16,
                                                   (uint32_t)u & 1u, &weight, &fl);
                    dg_s32(&d, mu);
                    dg_s32(&d, weight);
                    dg_u32(&d, fl);
                }
            }
        }
        for (uint32_t i = 0u; i < 2000u; i++) {
            int32_t weight = 0;
            uint32_t fl = 0u;
            /* one draw per statement: argument evaluation order is unspecified */
            const int32_t fx = (int32_t)xs32();
            const int32_t fz = (int32_t)(xs32() >> 2);
            const int32_t kappa = (int32_t)xs32();
            const int32_t p = (int32_t)xs32();
            const uint32_t axle = xs32();
            int32_t mu = tfm_vse_mu_sample(&g_est.mu, fx, fz, kappa, p, cfg.tire_kpa_nom_q16, axle, &weight, &fl);
            dg_s32(&d, mu);
            dg_s32(&d, weight);
            dg_u32(&d, fl);
        }
        dg_print("mu_sample", &d);
    }
    printf("vse.selfcheck %lu\n", (unsigned long)failures);
    printf("vse.flags %lx %lx %lx %lx %lx\n", (unsigned long)flags_seen[0], (unsigned long)flags_seen[1], (unsigned long)flags_seen[2], (unsigned long)flags_seen[3], (unsigned long)vehicle_seen);
    return (failures == 0u) ? 0 : 1;
}
