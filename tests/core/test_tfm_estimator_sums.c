/* tfm_est_scalars (core/tfm_estimator_tables.c) has three forms of the
 * trilinear sums: Cortex-M4 DSP (SMLAD on the pressure pairs), x86-64 SSE2
 * (PMADDWD over four tables at once) and the portable C sums (every other
 * target).  The M4 form is checked against the host by the shared vector
 * digests (tests/target, host = m4-soft = m4-hard); this test compiles the
 * portable form here (the source included with TFM_EST_PORTABLE_SUMS and its
 * two functions renamed) and requires raw[] identical to the library's form
 * of this build (SSE2 on x86-64) for every slot, on the synthetic and the
 * built-in table sets, in configurations where the optional tables (relaxation
 * lengths, rolling radius) are present and absent (absent slots must be 0),
 * at every cell corner and edge fraction and at 10^6 pseudo-random cells and
 * fractions (fixed seed); and the conversion of a sum to Q16.16
 * (est_sum_q16 with constants from init) equals est_rsh32 for every slot,
 * and the input shift onto the axes (est_shift_axis) equals est_shift_cal. */
/* the portable form, renamed (the library's tfm_est_scalars is the one under
 * test); before cmocka.h, whose fail() macro the source's own fail() would hit */
#define TFM_EST_PORTABLE_SUMS 1
#define tfm_est_scalars portable_est_scalars
#define tfm_est_parse_tables portable_est_parse_tables
#define tfm_est_table_name portable_est_table_name
#include "../../core/tfm_estimator_tables.c"
#undef tfm_est_scalars
#undef tfm_est_parse_tables
#undef tfm_est_table_name
void tfm_est_scalars(const tfm_est_tables_t *set, const tfm_prelookup_t *p_pressure,
                     est_wheel_work_t *wk);

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include "tfm_blob.h"
#include "tfm_default_calibration.h"
#include "tfm_estimator.h"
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

static void check_cell(const tfm_est_tables_t *set, uint32_t il, uint32_t fl, uint32_t im, uint32_t fm,
                       uint32_t ip, uint32_t fp, uint32_t *absent_seen)
{
    const tfm_prelookup_t pl = {il, fl, 0u};
    const tfm_prelookup_t pm = {im, fm, 0u};
    const tfm_prelookup_t pp = {ip, fp, 0u};
    est_wheel_work_t lib_wk;
    est_wheel_work_t ref_wk;
    int32_t *lib = lib_wk.raw;
    int32_t *ref = ref_wk.raw;
    for (uint32_t s = 0; s < EST_SCALAR_SLOTS; s++) {
        lib[s] = (int32_t)0x5A5A5A5A;
        ref[s] = (int32_t)0x3C3C3C3C;
    }
    est_lm_cell(&pl, &pm, set->n_mu, &lib_wk.lm);
    ref_wk.lm = lib_wk.lm;
    tfm_est_scalars(set, &pp, &lib_wk);
    portable_est_scalars(set, &pp, &ref_wk);
    for (uint32_t s = 0; s < EST_SCALAR_SLOTS; s++) {
        if (lib[s] != ref[s]) {
            fail_msg("slot %u at cell (%u %u, %u %u, %u %u): %d, portable %d", s, il, fl, im, fm, ip, fp,
                     lib[s], ref[s]);
        }
        if (set->data[s] == NULL) {
            assert_int_equal(lib[s], 0);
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
     * radius (its sum is kept): sums of the range |raw| <= 2^30, the edges
     * and every value around each rounding step of small sums */
    for (uint32_t slot = 0; slot < EST_SCALAR_SLOTS; slot++) {
        const uint32_t r = (slot == EST_SLOT(TFM_TABLE_ROLLING_RADIUS))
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
