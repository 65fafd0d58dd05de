/* tfm_est_scalars (core/tfm_estimator_tables.c) has the portable C form of
 * the trilinear sums on every target but the Cortex-M4, which keeps SMLAD
 * (tfm_estimator_sums.h says why; its bits equal the portable form's by the
 * host = m4-soft = m4-hard digests of tests/target and make bench-core); the
 * x86-64 SSE2 form was removed (issue 18).  This test requires the
 * portable form's raw[] (every slot's value in Q16.16; the sums of the
 * rolling radius and of the optional ROLLING_RADIUS_SPEED, in the slot
 * EST_RRS, kept) identical to a plain 64-bit trilinear sum over the 8
 * corners addressed by the table's 3-D index (load slowest) with the cell's
 * corner weights recomputed here (est_lm_cell, split by the pressure
 * fraction), converted by est_rsh64, on the synthetic and the built-in
 * table sets, in configurations where the optional tables (relaxation
 * lengths, rolling radius) are present and absent (absent slots must be 0),
 * at every cell corner and edge fraction and at 10^6 pseudo-random cells
 * and fractions (fixed seed); and the conversion of a sum to Q16.16
 * (est_sum_q16 with constants from init) equals est_rsh32 for every slot,
 * and the input shift onto the axes (est_shift_axis, constants from init)
 * equals est_shift_cal. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include "tfm_blob.h"
#include "tfm_default_calibration.h"
#include "tfm_estimator.h"
#include "tfm_estimator_priv.h"
#include "tfm_estimator_sums.h"
#include "tfm_synth_tables.h"

#if defined(TFM_TEST_SANITIZED)
#define N_RANDOM 100000L
#else
#define N_RANDOM 1000000L
#endif

static uint64_t g_lcg = 0x5EED5u;
static uint32_t g_shifts_seen = 0u;
static uint32_t rnd32(void)
{
    g_lcg = (g_lcg * 6364136223846793005ull) + 1442695040888963407ull;
    return (uint32_t)(g_lcg >> 32);
}

/* the value of slot s at the cell, plain 64-bit form */
static int32_t ref_value(const tfm_est_tables_t *set, uint32_t s, const est_lm_cell_t *lm, uint32_t il,
                         uint32_t im, uint32_t ip, uint32_t fp)
{
    const int16_t *d = (s == EST_RRS) ? set->opt_data[0] : set->data[s];
    if (d == NULL) {
        return 0;
    }
    /* the corner weights: the (load, mu) weights of the cell (est_lm_cell)
     * split by the pressure fraction, h = round(w f / 2^16) ties up, c = w - h */
    const int32_t w2[2][2] = {{est_lm_w00(lm), (int32_t)lm->w01}, {(int32_t)lm->w10, (int32_t)lm->w11}};
    int32_t w[2][2][2];
    for (uint32_t a = 0; a < 2u; a++) {
        for (uint32_t b = 0; b < 2u; b++) {
            const int32_t h = (int32_t)est_rsh64((int64_t)w2[a][b] * (int64_t)fp, 16u);
            w[a][b][1] = h;
            w[a][b][0] = w2[a][b] - h;
        }
    }
    const uint32_t nm = set->n_mu;
    const uint32_t np = set->n_pressure;
    int64_t sum = 0;
    for (uint32_t a = 0; a < 2u; a++) {
        for (uint32_t b = 0; b < 2u; b++) {
            for (uint32_t c = 0; c < 2u; c++) {
                sum += (int64_t)d[((((il + a) * nm) + (im + b)) * np) + (ip + c)] * w[a][b][c];
            }
        }
    }
    if ((s == EST_SLOT(TFM_TABLE_ROLLING_RADIUS)) || (s == EST_RRS)) {
        return (int32_t)sum;   /* kept (exact: |sum| <= 2^30) */
    }
    return (int32_t)est_rsh64(sum, (uint32_t)(15 - (int32_t)set->shift[s]));
}

static void check_cell(const tfm_est_tables_t *set, uint32_t il, uint32_t fl, uint32_t im, uint32_t fm,
                       uint32_t ip, uint32_t fp, uint32_t *absent_seen)
{
    const tfm_prelookup_t pl = {il, fl, 0u};
    const tfm_prelookup_t pm = {im, fm, 0u};
    const tfm_prelookup_t pp = {ip, fp, 0u};
    est_wheel_work_t wk;
    for (uint32_t s = 0; s < EST_SCALAR_SLOTS; s++) {
        wk.raw[s] = (int32_t)0x5A5A5A5A;
    }
    est_lm_cell(&pl, &pm, set->n_mu, &wk.lm);
    tfm_est_scalars(set, &pp, &wk);
    for (uint32_t s = 0; s < EST_SCALAR_SLOTS; s++) {
        int32_t ref = ref_value(set, s, &wk.lm, il, im, ip, fp);
        if (wk.raw[s] != ref) {
            fail_msg("slot %u at cell (%u %u, %u %u, %u %u): %d, reference %d", s, il, fl, im, fm, ip, fp,
                     wk.raw[s], ref);
        }
        if (set->data[s] == NULL) {
            assert_int_equal(wk.raw[s], 0);
            *absent_seen |= 1u << s;
        }
    }
}

static void check_set(const tfm_blob_t *blob, const tfm_est_config_t *cfg, uint32_t expect_absent,
                      uint32_t *shifts_seen)
{
    static tfm_est_t est;
    tfm_est_detail_t d;
    assert_int_equal(tfm_est_init(&est, blob, cfg, &d), TFM_EST_OK);
    const tfm_est_tables_t *set = &est.set[est.active];
    const uint32_t nl = set->axis[TFM_EST_AXIS_LOAD].length;
    const uint32_t nm = set->n_mu;
    const uint32_t np = set->n_pressure;
    uint32_t absent_seen = 0u;
    /* every cell, fractions at both ends and the middle */
    static const uint32_t fr[3] = {0u, 32768u, 65536u};
    for (uint32_t il = 0; il + 1u < nl; il++) {
        for (uint32_t im = 0; im + 1u < nm; im++) {
            for (uint32_t ip = 0; ip + 1u < np; ip++) {
                for (uint32_t k = 0; k < 27u; k++) {
                    check_cell(set, il, fr[k % 3u], im, fr[(k / 3u) % 3u], ip, fr[k / 9u], &absent_seen);
                }
            }
        }
    }
    for (long i = 0; i < N_RANDOM; i++) {
        check_cell(set, rnd32() % (nl - 1u), rnd32() % 65537u, rnd32() % (nm - 1u), rnd32() % 65537u,
                   rnd32() % (np - 1u), rnd32() % 65537u, &absent_seen);
    }
    /* the conversion of every slot's sum to Q16.16 (est_sum_q16: constants
     * from init) is est_rsh32(raw, 15 - shift), the identity for the rolling
     * radius and the slot of the optional ROLLING_RADIUS_SPEED (EST_RRS: their
     * sums are kept): sums of the range |raw| <= 2^30, the edges and every
     * value around each rounding step of small sums */
    for (uint32_t slot = 0; slot < EST_SCALAR_SLOTS; slot++) {
        const uint32_t r = ((slot == EST_SLOT(TFM_TABLE_ROLLING_RADIUS)) || (slot == EST_RRS))
                               ? 0u : (uint32_t)(15 - (int32_t)set->shift[slot]);
        for (long i = -70000; i < 200000; i++) {
            int32_t x;
            if (i < 70000) {
                x = (int32_t)i;
            } else if (i < 70010) {
                static const int32_t edge[10] = {1 << 30, -(1 << 30), (1 << 30) - 1, -(1 << 30) + 1, 0,
                                                 1, -1, 32767, -32768, 16384};
                x = edge[i - 70000];
            } else {
                x = (int32_t)(rnd32() % (2u * (1u << 30) + 1u)) - (1 << 30);
            }
            if (est_sum_q16(set, slot, x) != est_rsh32(x, r)) {
                fail_msg("slot %u: est_sum_q16(%d) = %d, est_rsh32(.., %u) = %d", slot, x,
                         est_sum_q16(set, slot, x), r, est_rsh32(x, r));
            }
        }
    }
    /* the inputs' shift onto the scalar axes (est_shift_axis: constants from init)
     * is est_shift_cal with the axis's shift, for every x of 18 bits, the
     * int32 edges and 10^5 random values */
    for (uint32_t a = 0; a < 3u; a++) {
        for (long i = -(1L << 17); i < (1L << 17) + 100010L; i++) {
            int32_t x;
            if (i < (1L << 17)) {
                x = (int32_t)i;
            } else if (i < (1L << 17) + 10L) {
                static const int32_t edge[10] = {INT32_MIN, INT32_MIN + 1, INT32_MAX, INT32_MAX - 1,
                                                 1 << 30, -(1 << 30), 1 << 24, -(1 << 24), 0x7FFF0000, 0};
                x = edge[i - (1L << 17)];
            } else {
                x = (int32_t)rnd32();
            }
            if (est_shift_axis(set, a, x) != est_shift_cal(x, set->axis_shift[a])) {
                fail_msg("axis %u (shift %d): est_shift_axis(%d) = %d, est_shift_cal %d", a,
                         set->axis_shift[a], x, est_shift_axis(set, a, x),
                         est_shift_cal(x, set->axis_shift[a]));
            }
        }
        *shifts_seen |= (set->axis_shift[a] >= 0) ? 1u : 2u;
    }
    /* the configuration's absent tables are the ones expected (slot 10,
     * HALF_LENGTH, is never read by the step and always 0) */
    assert_int_equal(absent_seen & expect_absent, expect_absent);
}

#define SLOT_BIT(id) (1u << EST_SLOT(id))

static void sums_equal_on_synthetic_tables(void **state)
{
    (void)state;
    tfm_synth_t syn;
    tfm_blob_t blob;
    assert_int_equal(tfm_synth_build(NULL, &syn), 0);
    assert_int_equal(tfm_blob_validate(syn.blob, (uint32_t)syn.len, &blob), TFM_BLOB_OK);
    tfm_est_config_t cfg;
    tfm_est_default_config(&cfg);
    /* relaxation off: the relaxation-length tables absent */
    check_set(&blob, &cfg, SLOT_BIT(TFM_TABLE_RELAX_X) | SLOT_BIT(TFM_TABLE_RELAX_Y), &g_shifts_seen);
    /* relaxation on and configured radii: the radius table absent */
    cfg.relaxation = 1u;
    for (uint32_t w = 0; w < TFM_EST_WHEELS; w++) {
        cfg.rolling_radius_q28[w] = 84557005; /* 0.315 m */
    }
    check_set(&blob, &cfg, SLOT_BIT(TFM_TABLE_ROLLING_RADIUS), &g_shifts_seen);
    tfm_synth_free(&syn);
}

static void sums_equal_on_the_built_in_calibration(void **state)
{
    (void)state;
    tfm_blob_t blob;
    assert_int_equal(tfm_blob_validate(tfm_default_calibration, tfm_default_calibration_size, &blob),
                     TFM_BLOB_OK);
    tfm_est_config_t cfg;
    tfm_est_default_config(&cfg);
    cfg.relaxation = 1u;
    check_set(&blob, &cfg, 0u, &g_shifts_seen);
    /* both forms of the input shift were exercised (left >= 0, right < 0) */
    assert_int_equal(g_shifts_seen, 3u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sums_equal_on_synthetic_tables),
        cmocka_unit_test(sums_equal_on_the_built_in_calibration),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
