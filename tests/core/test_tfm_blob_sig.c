/* Attack tests of the signed calibration (core/tfm_blob_sig.h) and the
 * physical range checks (core/tfm_blob.h), on the built-in calibration
 * signed by lut_gen (keys/dev-calibration-ed25519.pem, OpenSSL) and blobs
 * signed here by lut_gen's signer:
 *   - the signed built-in calibration is accepted (detached and contiguous),
 *     in one call and in bounded steps;
 *   - forged: 150 single-byte changes of the payload with the CRC recomputed
 *     (the attack that the CRC alone let through 149 times in 150) are all
 *     refused (bad signature), and so is a change of the signed trailer
 *     header (version raised);
 *   - truncated: the trailer cut at every length, or extended -> bad trailer;
 *     the blob cut short -> the validator's refusal;
 *   - replayed: an older validly signed version below the anti-rollback
 *     floor -> rollback; the same version is accepted;
 *   - unsigned: refused in production, accepted in development mode;
 *   - wrongly keyed: signed by another key -> wrong key; another key's
 *     signature under the right key id -> bad signature;
 *   - physical ranges: rolling radius 0.99 m, peak slip 0.6, a zero peak
 *     slip, negative stiffnesses and lengths, peak mu above a configured
 *     mu_max (a Q2.14 table cannot hold 2 or more) -> refused with the table and grid point named,
 *     signed or not; the shipped tables pass. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "lg_blob_sign.h"
#include "tfm_blob.h"
#include "tfm_blob_sig.h"
#include "tfm_crc32.h"
#include "tfm_default_calibration.h"
#include "tfm_tables.h"

#define DEV_KEY "keys/dev-calibration-ed25519.pem"
#define OTHER_KEY "keys/test-other-ed25519.pem"
#define N_BLOB TFM_DEFAULT_CALIBRATION_SIZE
#define N_SIGNED (N_BLOB + TFM_BLOB_SIG_SIZE)

static uint8_t g_pub[32];
static uint8_t g_other_pub[32];
static _Alignas(4) uint8_t g_buf[N_SIGNED + 64];
static _Alignas(4) uint8_t g_signed[N_SIGNED];

static void policy(tfm_cal_policy_t *p, const uint8_t *pub, uint32_t min_version, uint32_t dev)
{
    memset(p, 0, sizeof *p);
    p->public_key = pub;
    p->min_version = min_version;
    p->allow_unsigned = dev;
    tfm_blob_default_limits(&p->limits);
}

static int setup(void **state)
{
    (void)state;
    char err[256];
    if (lg_key_public(DEV_KEY, g_pub, err, sizeof err) != 0 || lg_key_public(OTHER_KEY, g_other_pub, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    memcpy(g_signed, tfm_default_calibration, N_BLOB);
    memcpy(&g_signed[N_BLOB], tfm_default_calibration_trailer, TFM_BLOB_SIG_SIZE);
    return 0;
}

static void put32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    p[2] = (uint8_t)(v >> 16);
    p[3] = (uint8_t)(v >> 24);
}

static void recompute_crc(uint8_t *b, uint32_t n)
{
    put32(&b[n - 4u], tfm_crc32(b, n - 4u));
}

/* re-sign g_buf[0, N_BLOB) with key and version: trailer at N_BLOB */
static void sign_buf(const char *key, uint32_t version)
{
    char err[256];
    assert_int_equal(lg_blob_sign(g_buf, N_BLOB, key, version, &g_buf[N_BLOB], err, sizeof err), 0);
}

static void builtin_calibration_is_signed(void **state)
{
    (void)state;
    tfm_cal_policy_t p;
    tfm_cal_result_t r;
    tfm_blob_t b;
    assert_int_equal(TFM_DEFAULT_CALIBRATION_SIGNED, 1);
    policy(&p, g_pub, 1u, 0u);
    assert_int_equal(tfm_cal_check_detached(tfm_default_calibration, N_BLOB, tfm_default_calibration_trailer, &p, &b, &r),
                     TFM_CAL_OK);
    assert_int_equal(r.is_signed, 1u);
    assert_int_equal(r.cal_version, TFM_DEFAULT_CALIBRATION_VERSION);
    assert_int_equal(b.size, N_BLOB);
    assert_int_equal(b.crc, TFM_DEFAULT_CALIBRATION_CRC);
    assert_int_equal(tfm_cal_check(g_signed, N_SIGNED, &p, &b, &r), TFM_CAL_OK);
    assert_int_equal(tfm_blob_sig_blob_size(g_signed, N_SIGNED), N_BLOB);
    assert_int_equal(tfm_blob_sig_blob_size(g_signed, N_BLOB), N_BLOB);
    /* in steps: hash slices + Ed25519 steps + validation + one per table, each bounded */
    static tfm_cal_check_t c;
    tfm_cal_check_start(&c, g_signed, N_SIGNED, &p);
    uint32_t steps = 0u;
    while (tfm_cal_check_step(&c) == 0u) {
        steps++;
        assert_true(steps < tfm_cal_check_max_steps(N_SIGNED)); /* the documented bound */
    }
    /* parse, hash slices, Ed25519, validate, the range slices of each table, the closing step */
    uint32_t ranges = 0u;
    for (uint32_t i = 0u; i < b.table_count; i++) {
        tfm_blob_table_t t;
        assert_int_equal(tfm_blob_table_at(&b, i, &t), 0);
        ranges += (t.length[0] * t.length[1] * t.length[2] + TFM_CAL_RANGE_SLICE - 1u) / TFM_CAL_RANGE_SLICE;
    }
    const uint32_t want = 1u + (N_BLOB + TFM_CAL_SLICE - 1u) / TFM_CAL_SLICE + TFM_ED25519_STEPS + 1u + ranges + 1u;
    assert_int_equal(steps + 1u, want);
    assert_true(want <= tfm_cal_check_max_steps(N_SIGNED));
    assert_int_equal(tfm_cal_check_result(&c, &b)->status, TFM_CAL_OK);
}

static void forged_payload_refused(void **state)
{
    (void)state;
    tfm_cal_policy_t p;
    tfm_cal_result_t r;
    tfm_blob_t b;
    policy(&p, g_pub, 1u, 0u);
    uint32_t rng = 12345u, refused = 0u;
    for (int n = 0; n < 150; n++) {
        memcpy(g_buf, g_signed, N_SIGNED);
        rng = rng * 1103515245u + 12345u;
        const uint32_t at = 512u + (rng >> 8) % (N_BLOB - 600u); /* in the arrays, past the directories */
        g_buf[at] ^= (uint8_t)(1u + ((rng >> 3) % 255u));
        recompute_crc(g_buf, N_BLOB); /* what a forger does; the trailer's CRC copy is changed too */
        memcpy(&g_buf[N_BLOB + 12u], &g_buf[N_BLOB - 4u], 4u);
        refused += (tfm_cal_check(g_buf, N_SIGNED, &p, &b, &r) == TFM_CAL_BAD_SIGNATURE);
        assert_null(b.base);
    }
    assert_int_equal(refused, 150u);
    /* the signed header: a raised version is a forged trailer */
    memcpy(g_buf, g_signed, N_SIGNED);
    put32(&g_buf[N_BLOB + 16u], 99u);
    assert_int_equal(tfm_cal_check(g_buf, N_SIGNED, &p, &b, &r), TFM_CAL_BAD_SIGNATURE);
    /* the signature itself */
    memcpy(g_buf, g_signed, N_SIGNED);
    g_buf[N_SIGNED - 1u] ^= 0x40u;
    assert_int_equal(tfm_cal_check(g_buf, N_SIGNED, &p, &b, &r), TFM_CAL_BAD_SIGNATURE);
}

static void truncated_refused(void **state)
{
    (void)state;
    tfm_cal_policy_t p;
    tfm_cal_result_t r;
    tfm_blob_t b;
    policy(&p, g_pub, 1u, 1u); /* even in development mode */
    for (uint32_t cut = 1u; cut < TFM_BLOB_SIG_SIZE; cut++) {
        assert_int_equal(tfm_cal_check(g_signed, N_SIGNED - cut, &p, &b, &r), TFM_CAL_BAD_TRAILER);
    }
    memcpy(g_buf, g_signed, N_SIGNED);
    memset(&g_buf[N_SIGNED], 0, 8);
    assert_int_equal(tfm_cal_check(g_buf, N_SIGNED + 8u, &p, &b, &r), TFM_CAL_BAD_TRAILER); /* extended */
    assert_int_equal(tfm_cal_check(g_signed, N_BLOB - 100u, &p, &b, &r), TFM_CAL_BLOB); /* the blob cut short */
    assert_int_equal(r.blob_status, TFM_BLOB_ERR_BAD_HEADER);
    assert_int_equal(tfm_cal_check(g_signed, 10u, &p, &b, &r), TFM_CAL_BLOB);
    assert_int_equal(r.blob_status, TFM_BLOB_ERR_TOO_SHORT);
    /* a trailer that does not belong to the blob: another CRC, another size */
    memcpy(g_buf, g_signed, N_SIGNED);
    g_buf[N_BLOB + 12u] ^= 1u;
    assert_int_equal(tfm_cal_check(g_buf, N_SIGNED, &p, &b, &r), TFM_CAL_BAD_TRAILER);
    memcpy(g_buf, g_signed, N_SIGNED);
    g_buf[N_BLOB + 24u] = 1u; /* reserved */
    assert_int_equal(tfm_cal_check(g_buf, N_SIGNED, &p, &b, &r), TFM_CAL_BAD_TRAILER);
    static const uint8_t zero[TFM_BLOB_SIG_SIZE] = {0};
    assert_int_equal(tfm_cal_check_detached(tfm_default_calibration, N_BLOB, zero, &p, &b, &r), TFM_CAL_BAD_TRAILER);
}

static void replayed_older_version_refused(void **state)
{
    (void)state;
    tfm_cal_policy_t p;
    tfm_cal_result_t r;
    tfm_blob_t b;
    memcpy(g_buf, tfm_default_calibration, N_BLOB);
    sign_buf(DEV_KEY, 4u);
    policy(&p, g_pub, 5u, 0u); /* the ECU runs version 5 */
    assert_int_equal(tfm_cal_check(g_buf, N_SIGNED, &p, &b, &r), TFM_CAL_ROLLBACK);
    assert_int_equal(r.cal_version, 4u);
    sign_buf(DEV_KEY, 5u);
    assert_int_equal(tfm_cal_check(g_buf, N_SIGNED, &p, &b, &r), TFM_CAL_OK);
    sign_buf(DEV_KEY, 6u);
    assert_int_equal(tfm_cal_check(g_buf, N_SIGNED, &p, &b, &r), TFM_CAL_OK);
    assert_int_equal(r.cal_version, 6u);
}

static void unsigned_needs_development_mode(void **state)
{
    (void)state;
    tfm_cal_policy_t p;
    tfm_cal_result_t r;
    tfm_blob_t b;
    policy(&p, g_pub, 1u, 0u);
    assert_int_equal(tfm_cal_check(tfm_default_calibration, N_BLOB, &p, &b, &r), TFM_CAL_UNSIGNED);
    assert_null(b.base);
    policy(&p, g_pub, 1u, 1u);
    assert_int_equal(tfm_cal_check(tfm_default_calibration, N_BLOB, &p, &b, &r), TFM_CAL_OK);
    assert_int_equal(r.is_signed, 0u);
    /* development mode keeps the CRC check of an unsigned blob */
    memcpy(g_buf, tfm_default_calibration, N_BLOB);
    g_buf[1000] ^= 1u;
    assert_int_equal(tfm_cal_check(g_buf, N_BLOB, &p, &b, &r), TFM_CAL_BLOB);
    assert_int_equal(r.blob_status, TFM_BLOB_ERR_BAD_CRC);
    assert_int_equal(tfm_cal_check(NULL, N_BLOB, &p, &b, &r), TFM_CAL_NULL);
}

static void wrong_key_refused(void **state)
{
    (void)state;
    tfm_cal_policy_t p;
    tfm_cal_result_t r;
    tfm_blob_t b;
    policy(&p, g_pub, 1u, 0u);
    memcpy(g_buf, tfm_default_calibration, N_BLOB);
    sign_buf(OTHER_KEY, 7u);
    assert_int_equal(tfm_cal_check(g_buf, N_SIGNED, &p, &b, &r), TFM_CAL_WRONG_KEY);
    /* another key's signature under our key id: the signature decides */
    put32(&g_buf[N_BLOB + 20u], tfm_blob_sig_key_id(g_pub));
    assert_int_equal(tfm_cal_check(g_buf, N_SIGNED, &p, &b, &r), TFM_CAL_BAD_SIGNATURE);
    /* the ECU that trusts the other key accepts its blob */
    sign_buf(OTHER_KEY, 7u);
    policy(&p, g_other_pub, 1u, 0u);
    assert_int_equal(tfm_cal_check(g_buf, N_SIGNED, &p, &b, &r), TFM_CAL_OK);
}

/* value of table id at flat index e set to v (Q16.16 converted to its Q format) */
static uint32_t set_value(uint8_t *blob, uint32_t id, uint32_t e, double v)
{
    tfm_blob_t b;
    tfm_blob_table_t t;
    assert_int_equal(tfm_blob_validate(blob, N_BLOB, &b), TFM_BLOB_OK);
    assert_int_equal(tfm_blob_find_table(&b, id, &t), 0);
    int16_t *d = (int16_t *)(uintptr_t)t.data;
    d[e] = (int16_t)(v * (double)(1u << t.frac_bits) + (v < 0 ? -0.5 : 0.5));
    recompute_crc(blob, N_BLOB);
    return t.length[1] * t.length[2];
}

static void physical_ranges(void **state)
{
    (void)state;
    tfm_cal_policy_t p;
    tfm_cal_result_t r;
    tfm_blob_t b;
    tfm_blob_range_detail_t d;
    tfm_blob_limits_t lim;
    tfm_blob_default_limits(&lim);
    /* the shipped tables pass */
    assert_int_equal(tfm_blob_validate(tfm_default_calibration, N_BLOB, &b), TFM_BLOB_OK);
    assert_int_equal(tfm_blob_check_ranges(&b, &lim, &d), 0);
    static const struct {
        uint32_t id;
        double v;
        uint32_t above;
    } cases[] = {
        {TFM_TABLE_ROLLING_RADIUS, 0.99, 1u},  /* the forged radius that turned braking Fx positive */
        {TFM_TABLE_SLIP_PEAK_BRAKE, 0.6, 1u},
        {TFM_TABLE_SLIP_PEAK_DRIVE, 0.0, 0u},
        {TFM_TABLE_MU_PEAK_BRAKE, 1.999, 2u}, /* within range: the signature's job, not the range's */
        {TFM_TABLE_CX_NORM, -3.0, 0u},
        {TFM_TABLE_CY_NORM, 0.0, 0u},
        {TFM_TABLE_HALF_LENGTH, -0.01, 0u},
        {TFM_TABLE_MUX_BRAKE_CURVE, -0.1, 0u},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        memcpy(g_buf, tfm_default_calibration, N_BLOB);
        const uint32_t e = 2u * set_value(g_buf, cases[k].id, 0u, 0.0) + 7u; /* grid point [2, 0, 7] */
        memcpy(g_buf, tfm_default_calibration, N_BLOB);
        (void)set_value(g_buf, cases[k].id, e, cases[k].v);
        assert_int_equal(tfm_blob_validate(g_buf, N_BLOB, &b), TFM_BLOB_OK); /* the structure is fine */
        const int32_t rc = tfm_blob_check_ranges(&b, &lim, &d);
        if (cases[k].above == 2u) {
            assert_int_equal(rc, 0);
            continue;
        }
        assert_int_equal(rc, -1);
        assert_int_equal(d.table_id, cases[k].id);
        assert_int_equal(d.index[0], 2u);
        assert_int_equal(d.index[1], 0u);
        assert_int_equal(d.index[2], 7u);
        assert_int_equal(d.dims, 3u);
        assert_int_equal(d.above, cases[k].above);
        /* the check refuses it (development mode: unsigned), naming the same place */
        policy(&p, g_pub, 1u, 1u);
        assert_int_equal(tfm_cal_check(g_buf, N_BLOB, &p, &b, &r), TFM_CAL_RANGE);
        assert_int_equal(r.range.table_id, cases[k].id);
        assert_int_equal(r.range.index[2], 7u);
        /* and validly signed, too: a signature does not make bad values good */
        sign_buf(DEV_KEY, 3u);
        policy(&p, g_pub, 1u, 0u);
        assert_int_equal(tfm_cal_check(g_buf, N_SIGNED, &p, &b, &r), TFM_CAL_RANGE);
    }
    assert_string_equal(tfm_blob_table_name(TFM_TABLE_ROLLING_RADIUS), "ROLLING_RADIUS");
    assert_string_equal(tfm_blob_table_name(TFM_TABLE_TRAIL_CURVE), "TRAIL_CURVE");
    assert_string_equal(tfm_blob_table_name(TFM_TABLE_ROLLING_RADIUS_SPEED), "ROLLING_RADIUS_SPEED");
    assert_string_equal(tfm_blob_table_name(TFM_TABLE_FY_BRAKE_CURVE), "FY_BRAKE_CURVE");
    assert_string_equal(tfm_blob_table_name(TFM_TABLE_FY_DRIVE_CURVE), "FY_DRIVE_CURVE");
    assert_string_equal(tfm_blob_table_name(TFM_TABLE_SLIDE_TURN), "SLIDE_TURN");
    assert_string_equal(tfm_blob_table_name(19u), "?");
    assert_string_equal(tfm_blob_table_name(38u), "?");
    assert_string_equal(tfm_blob_table_name(99u), "?");
    /* the configurable bounds: a smaller unloaded radius refuses the shipped radius (0.29..0.32 m) */
    lim.unloaded_radius_q16 = 19661; /* 0.3 m */
    assert_int_equal(tfm_blob_validate(tfm_default_calibration, N_BLOB, &b), TFM_BLOB_OK);
    assert_int_equal(tfm_blob_check_ranges(&b, &lim, &d), -1);
    assert_int_equal(d.table_id, TFM_TABLE_ROLLING_RADIUS);
    assert_int_equal(d.limit_q16, 19661);
    tfm_blob_default_limits(&lim);
    lim.mu_max_q16 = 65536; /* 1.0: the shipped peak mu (up to 1.17) is above */
    assert_int_equal(tfm_blob_check_ranges(&b, &lim, &d), -1);
    assert_int_equal(d.table_id, TFM_TABLE_MU_PEAK_BRAKE);
    assert_int_equal(d.above, 1u);
    assert_true(d.value_q16 > 65536);
    tfm_blob_default_limits(&lim);
    lim.slip_max_q16 = 6554; /* 0.1: the shipped braking peak slip (up to 0.146) is above */
    assert_int_equal(tfm_blob_check_ranges(&b, &lim, &d), -1);
    assert_int_equal(d.table_id, TFM_TABLE_SLIP_PEAK_BRAKE);
    assert_int_equal(tfm_blob_check_ranges(NULL, &lim, &d), -1);
    assert_int_equal(tfm_blob_check_table_range(&b, 0u, NULL, &d), -1);
    /* the other argument refusals, an index past the tables, a slice past a table's end */
    tfm_blob_default_limits(&lim);
    assert_int_equal(tfm_blob_check_ranges(&b, &lim, NULL), -1);
    assert_int_equal(tfm_blob_check_table_range(&b, 0u, &lim, NULL), -1);
    assert_int_equal(tfm_blob_check_table_range(&b, b.table_count, &lim, &d), -1);
    assert_int_equal(tfm_blob_check_table_range_part(&b, 0u, 1000000u, 16u, &lim, &d), 0);
    assert_string_equal(tfm_blob_table_name(0u), "?");
    assert_string_equal(tfm_blob_table_name(20u), "?");
}

static void status_names(void **state)
{
    (void)state;
    for (int s = 0; s < TFM_CAL_STATUS_COUNT; s++) {
        assert_string_not_equal(tfm_cal_status_name((tfm_cal_status_t)s), "unknown status");
    }
    assert_string_equal(tfm_cal_status_name(TFM_CAL_STATUS_COUNT), "unknown status");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(builtin_calibration_is_signed),
        cmocka_unit_test(forged_payload_refused),
        cmocka_unit_test(truncated_refused),
        cmocka_unit_test(replayed_older_version_refused),
        cmocka_unit_test(unsigned_needs_development_mode),
        cmocka_unit_test(wrong_key_refused),
        cmocka_unit_test(physical_ranges),
        cmocka_unit_test(status_names),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
