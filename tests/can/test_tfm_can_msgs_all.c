/* Exhaustive test of the generated per-message codec can/tfm_can_msgs.c:
 * pack / unpack / init of every message (NULL and short-buffer errors,
 * round trips at raw_min / raw_max / mid, bytes identical to the reference
 * tfm_can_signal_put of the descriptors) and encode / decode / is_in_range of
 * every signal (encode(decode(raw)) == raw in range, decode == raw * factor +
 * offset, saturation at the DBC min / max, range flag inside / outside).
 * Message level uses TFM_CAN_MESSAGE_LIST / TFM_CAN_<MSG>_SIGNALS; the
 * signal list below (needed for the per-signal function names) was produced
 * from those X-macros and is checked against the descriptor table at run time
 * (count per message), so a regenerated DBC that adds a signal fails here. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <string.h>
#include <cmocka.h>

#include "tfm_can_codec.h"
#include "tfm_can_msgs.h"

/* ---- per signal ---------------------------------------------------------- */
typedef struct {
    const char *name;
    const tfm_can_signal_t *sig;
    int64_t (*enc)(int64_t phys);
    int64_t (*dec)(int64_t raw);
    int (*inr)(int64_t raw);
    int64_t raw_tmin, raw_tmax;   /* range of the raw C type */
    int64_t phys_tmin, phys_tmax; /* range of the physical C type */
} sig_case_t;

#define TYPE_MIN(t) _Generic((t)0, uint8_t: (int64_t)0, uint16_t: (int64_t)0, uint32_t: (int64_t)0, \
    int8_t: (int64_t)INT8_MIN, int16_t: (int64_t)INT16_MIN, int32_t: (int64_t)INT32_MIN, int64_t: INT64_MIN)
#define TYPE_MAX(t) _Generic((t)0, uint8_t: (int64_t)UINT8_MAX, uint16_t: (int64_t)UINT16_MAX, \
    uint32_t: (int64_t)UINT32_MAX, int8_t: (int64_t)INT8_MAX, int16_t: (int64_t)INT16_MAX, \
    int32_t: (int64_t)INT32_MAX, int64_t: INT64_MAX)
#define PHYS_T(msg, field) __typeof__(tfm_can_##msg##_##field##_decode(0))

#define S(msg, field, type, idx)                                                         \
    static int64_t enc_##msg##_##field(int64_t p)                                          \
    {                                                                                       \
        return (int64_t)tfm_can_##msg##_##field##_encode((PHYS_T(msg, field))p);           \
    }                                                                                       \
    static int64_t dec_##msg##_##field(int64_t r)                                          \
    {                                                                                       \
        return (int64_t)tfm_can_##msg##_##field##_decode((type)r);                         \
    }                                                                                       \
    static int inr_##msg##_##field(int64_t r)                                              \
    {                                                                                       \
        return tfm_can_##msg##_##field##_is_in_range((type)r);                             \
    }
#define SIG_LIST(S) \
    S(wheel_speed_front, crc8, uint8_t, 0) \
    S(wheel_speed_front, alive_counter, uint8_t, 1) \
    S(wheel_speed_front, qual_fl, uint8_t, 2) \
    S(wheel_speed_front, qual_fr, uint8_t, 3) \
    S(wheel_speed_front, omega_fl, int16_t, 4) \
    S(wheel_speed_front, omega_fr, int16_t, 5) \
    S(wheel_speed_rear, crc8, uint8_t, 0) \
    S(wheel_speed_rear, alive_counter, uint8_t, 1) \
    S(wheel_speed_rear, qual_rl, uint8_t, 2) \
    S(wheel_speed_rear, qual_rr, uint8_t, 3) \
    S(wheel_speed_rear, omega_rl, int16_t, 4) \
    S(wheel_speed_rear, omega_rr, int16_t, 5) \
    S(vehicle_motion, crc8, uint8_t, 0) \
    S(vehicle_motion, alive_counter, uint8_t, 1) \
    S(vehicle_motion, qual_motion, uint8_t, 2) \
    S(vehicle_motion, qual_steer, uint8_t, 3) \
    S(vehicle_motion, vehicle_speed, int16_t, 4) \
    S(vehicle_motion, yaw_rate, int16_t, 5) \
    S(vehicle_motion, steer_angle, int16_t, 6) \
    S(accel, crc8, uint8_t, 0) \
    S(accel, alive_counter, uint8_t, 1) \
    S(accel, qual_ax, uint8_t, 2) \
    S(accel, qual_ay, uint8_t, 3) \
    S(accel, long_accel, int16_t, 4) \
    S(accel, lat_accel, int16_t, 5) \
    S(accel, lat_speed, int16_t, 6) \
    S(accel, qual_vy, uint8_t, 7) \
    S(wheel_loads, crc8, uint8_t, 0) \
    S(wheel_loads, alive_counter, uint8_t, 1) \
    S(wheel_loads, qual_load, uint8_t, 2) \
    S(wheel_loads, load_source, uint8_t, 3) \
    S(wheel_loads, fz_fl, uint16_t, 4) \
    S(wheel_loads, fz_fr, uint16_t, 5) \
    S(wheel_loads, fz_rl, uint16_t, 6) \
    S(wheel_loads, fz_rr, uint16_t, 7) \
    S(road_tire, crc8, uint8_t, 0) \
    S(road_tire, alive_counter, uint8_t, 1) \
    S(road_tire, qual_mu, uint8_t, 2) \
    S(road_tire, qual_pressure, uint8_t, 3) \
    S(road_tire, mu_road, uint8_t, 4) \
    S(road_tire, pressure_fl, uint16_t, 5) \
    S(road_tire, pressure_fr, uint16_t, 6) \
    S(road_tire, pressure_rl, uint16_t, 7) \
    S(road_tire, pressure_rr, uint16_t, 8) \
    S(road_mu_wheels, crc8, uint8_t, 0) \
    S(road_mu_wheels, alive_counter, uint8_t, 1) \
    S(road_mu_wheels, qual_mu_fl, uint8_t, 2) \
    S(road_mu_wheels, qual_mu_fr, uint8_t, 3) \
    S(road_mu_wheels, mu_fl, uint16_t, 4) \
    S(road_mu_wheels, mu_fr, uint16_t, 5) \
    S(road_mu_wheels, mu_rl, uint16_t, 6) \
    S(road_mu_wheels, mu_rr, uint16_t, 7) \
    S(road_mu_wheels, qual_mu_rl, uint8_t, 8) \
    S(road_mu_wheels, qual_mu_rr, uint8_t, 9) \
    S(forces_fl, crc8, uint8_t, 0) \
    S(forces_fl, alive_counter, uint8_t, 1) \
    S(forces_fl, status, uint8_t, 2) \
    S(forces_fl, fx, int16_t, 3) \
    S(forces_fl, fy, int16_t, 4) \
    S(forces_fl, mz, int16_t, 5) \
    S(forces_fl, utilization, uint8_t, 6) \
    S(forces_fr, crc8, uint8_t, 0) \
    S(forces_fr, alive_counter, uint8_t, 1) \
    S(forces_fr, status, uint8_t, 2) \
    S(forces_fr, fx, int16_t, 3) \
    S(forces_fr, fy, int16_t, 4) \
    S(forces_fr, mz, int16_t, 5) \
    S(forces_fr, utilization, uint8_t, 6) \
    S(forces_rl, crc8, uint8_t, 0) \
    S(forces_rl, alive_counter, uint8_t, 1) \
    S(forces_rl, status, uint8_t, 2) \
    S(forces_rl, fx, int16_t, 3) \
    S(forces_rl, fy, int16_t, 4) \
    S(forces_rl, mz, int16_t, 5) \
    S(forces_rl, utilization, uint8_t, 6) \
    S(forces_rr, crc8, uint8_t, 0) \
    S(forces_rr, alive_counter, uint8_t, 1) \
    S(forces_rr, status, uint8_t, 2) \
    S(forces_rr, fx, int16_t, 3) \
    S(forces_rr, fy, int16_t, 4) \
    S(forces_rr, mz, int16_t, 5) \
    S(forces_rr, utilization, uint8_t, 6) \
    S(limits_fl, crc8, uint8_t, 0) \
    S(limits_fl, alive_counter, uint8_t, 1) \
    S(limits_fl, status, uint8_t, 2) \
    S(limits_fl, fx_max_brake, uint16_t, 3) \
    S(limits_fl, fy_max, uint16_t, 4) \
    S(limits_fl, slip_peak_brake, uint8_t, 5) \
    S(limits_fl, slip_peak_drive, uint8_t, 6) \
    S(limits_fl, alpha_peak, uint8_t, 7) \
    S(limits_fr, crc8, uint8_t, 0) \
    S(limits_fr, alive_counter, uint8_t, 1) \
    S(limits_fr, status, uint8_t, 2) \
    S(limits_fr, fx_max_brake, uint16_t, 3) \
    S(limits_fr, fy_max, uint16_t, 4) \
    S(limits_fr, slip_peak_brake, uint8_t, 5) \
    S(limits_fr, slip_peak_drive, uint8_t, 6) \
    S(limits_fr, alpha_peak, uint8_t, 7) \
    S(limits_rl, crc8, uint8_t, 0) \
    S(limits_rl, alive_counter, uint8_t, 1) \
    S(limits_rl, status, uint8_t, 2) \
    S(limits_rl, fx_max_brake, uint16_t, 3) \
    S(limits_rl, fy_max, uint16_t, 4) \
    S(limits_rl, slip_peak_brake, uint8_t, 5) \
    S(limits_rl, slip_peak_drive, uint8_t, 6) \
    S(limits_rl, alpha_peak, uint8_t, 7) \
    S(limits_rr, crc8, uint8_t, 0) \
    S(limits_rr, alive_counter, uint8_t, 1) \
    S(limits_rr, status, uint8_t, 2) \
    S(limits_rr, fx_max_brake, uint16_t, 3) \
    S(limits_rr, fy_max, uint16_t, 4) \
    S(limits_rr, slip_peak_brake, uint8_t, 5) \
    S(limits_rr, slip_peak_drive, uint8_t, 6) \
    S(limits_rr, alpha_peak, uint8_t, 7) \
    S(drive_limits, crc8, uint8_t, 0) \
    S(drive_limits, alive_counter, uint8_t, 1) \
    S(drive_limits, status, uint8_t, 2) \
    S(drive_limits, fx_max_drive_fl, uint16_t, 3) \
    S(drive_limits, fx_max_drive_fr, uint16_t, 4) \
    S(drive_limits, fx_max_drive_rl, uint16_t, 5) \
    S(drive_limits, fx_max_drive_rr, uint16_t, 6) \
    S(health, crc8, uint8_t, 0) \
    S(health, alive_counter, uint8_t, 1) \
    S(health, state, uint8_t, 2) \
    S(health, cycle_count, uint16_t, 3) \
    S(health, overruns, uint8_t, 4) \
    S(health, max_step_time, uint16_t, 5) \
    S(health, timeout_wheel_speed_front, uint8_t, 6) \
    S(health, timeout_wheel_speed_rear, uint8_t, 7) \
    S(health, timeout_vehicle_motion, uint8_t, 8) \
    S(health, timeout_accel, uint8_t, 9) \
    S(health, timeout_wheel_loads, uint8_t, 10) \
    S(health, timeout_road_tire, uint8_t, 11) \
    S(health, timeout_road_mu_wheels, uint8_t, 12) \
    S(health, mu_fallback, uint8_t, 13) \
    S(health_calib, crc8, uint8_t, 0) \
    S(health_calib, alive_counter, uint8_t, 1) \
    S(health_calib, table_status, uint8_t, 2) \
    S(health_calib, table_id, uint16_t, 3) \
    S(health_calib, table_crc, uint32_t, 4) \
    S(health_faults, crc8, uint8_t, 0) \
    S(health_faults, alive_counter, uint8_t, 1) \
    S(health_faults, crc_errors, uint8_t, 2) \
    S(health_faults, counter_errors, uint8_t, 3) \
    S(health_faults, lost_frames, uint8_t, 4) \
    S(health_faults, dlc_errors, uint8_t, 5) \
    S(health_faults, timeouts, uint8_t, 6) \
    S(health_faults, range_errors, uint8_t, 7)

SIG_LIST(S)
#undef S

#define S(msg, field, type, idx)                                                          \
    { #msg "." #field, &tfm_can_##msg##_signals[idx], enc_##msg##_##field,                \
      dec_##msg##_##field, inr_##msg##_##field, TYPE_MIN(type), TYPE_MAX(type),           \
      TYPE_MIN(PHYS_T(msg, field)), TYPE_MAX(PHYS_T(msg, field)) },
static const sig_case_t sig_cases[] = { SIG_LIST(S) };
#undef S
#define SIG_CASE_COUNT (sizeof(sig_cases) / sizeof(sig_cases[0]))

static void check_in_range_raw(const sig_case_t *c, int64_t raw)
{
    const tfm_can_signal_t *s = c->sig;
    const int64_t phys = c->dec(raw);
    assert_true(c->inr(raw) == 1);
    assert_true(phys == raw * (int64_t)s->factor_num + (int64_t)s->offset_num);
    assert_true(phys >= s->min_phys && phys <= s->max_phys);
    assert_true(c->enc(phys) == raw);
    /* less than half a step away still rounds back to raw */
    if (s->factor_num >= 3) {
        const int64_t h = ((int64_t)s->factor_num - 1) / 2;
        if (phys + h <= s->max_phys) {
            assert_true(c->enc(phys + h) == raw);
        }
        if (phys - h >= s->min_phys) {
            assert_true(c->enc(phys - h) == raw);
        }
    }
}

static void test_every_signal(void **state)
{
    (void)state;
    assert_int_equal(SIG_CASE_COUNT, 148); /* 136 + TFM_RoadMuWheels (10) + 2 TFM_Health flags */
    for (size_t i = 0; i < SIG_CASE_COUNT; i++) {
        const sig_case_t *c = &sig_cases[i];
        const tfm_can_signal_t *s = c->sig;
        assert_true(s->raw_min <= s->raw_max);
        assert_true(s->raw_min >= c->raw_tmin && s->raw_max <= c->raw_tmax);
        const int64_t mid = s->raw_min + (s->raw_max - s->raw_min) / 2;
        const int64_t raws[6] = { s->raw_min, s->raw_min + 1, mid, s->raw_max - 1, s->raw_max,
                                  (s->raw_min <= 0 && s->raw_max >= 0) ? 0 : mid };
        for (size_t k = 0; k < 6u; k++) {
            check_in_range_raw(c, raws[k]);
        }
        /* outside the DBC range (when the raw C type can hold it) */
        if (s->raw_min - 1 >= c->raw_tmin) {
            assert_int_equal(c->inr(s->raw_min - 1), 0);
            assert_int_equal(c->inr(c->raw_tmin), 0);
        }
        if (s->raw_max + 1 <= c->raw_tmax) {
            assert_int_equal(c->inr(s->raw_max + 1), 0);
            assert_int_equal(c->inr(c->raw_tmax), 0);
        }
        /* encode saturates at the DBC min / max */
        assert_true(c->enc(s->min_phys) == s->raw_min);
        assert_true(c->enc(s->max_phys) == s->raw_max);
        if (s->min_phys - 1 >= c->phys_tmin) {
            assert_true(c->enc(s->min_phys - 1) == s->raw_min);
        }
        if (s->max_phys + 1 <= c->phys_tmax) {
            assert_true(c->enc(s->max_phys + 1) == s->raw_max);
        }
        assert_true(c->enc(c->phys_tmin) == s->raw_min);
        assert_true(c->enc(c->phys_tmax) == s->raw_max);
    }
}

/* The generated per-signal encoders are tfm_can_signal_encode's steps with
 * the signal's constants (can/dbc2c.py): the same value for every physical
 * input.  Per signal: both sides of every rounding boundary of the raw range
 * (all raws when the range has <= 70,000 values, else 20,000 spread over it),
 * the DBC limits +- 2, the C type's limits, and 10^4 pseudo-random values of
 * the physical C type (fixed seed). */
static uint64_t lcg_next(uint64_t *x)
{
    *x = (*x * 6364136223846793005ull) + 1442695040888963407ull;
    return *x >> 11;
}

static void check_encode_same(const sig_case_t *c, int64_t phys)
{
    if (phys < c->phys_tmin || phys > c->phys_tmax) {
        return;
    }
    if (c->enc(phys) != tfm_can_signal_encode(c->sig, phys)) {
        fail_msg("%s: encode(%lld) = %lld, descriptor encode %lld", c->name, (long long)phys,
                 (long long)c->enc(phys), (long long)tfm_can_signal_encode(c->sig, phys));
    }
}

static void test_generated_encode_equals_descriptor(void **state)
{
    (void)state;
    uint64_t seed = 0x7466u;
    for (size_t i = 0; i < SIG_CASE_COUNT; i++) {
        const sig_case_t *c = &sig_cases[i];
        const tfm_can_signal_t *s = c->sig;
        const int64_t span = s->raw_max - s->raw_min;
        const int64_t step = (span <= 70000) ? 1 : (span / 20000) + 1;
        const int64_t h = (int64_t)s->factor_num / 2;
        for (int64_t raw = s->raw_min; raw <= s->raw_max; raw += step) {
            const int64_t phys = raw * (int64_t)s->factor_num + (int64_t)s->offset_num;
            const int64_t probes[7] = { phys, phys - 1, phys + 1, phys - h, phys - h - 1, phys + h,
                                        phys + h + 1 };
            for (size_t k = 0; k < 7u; k++) {
                check_encode_same(c, probes[k]);
            }
        }
        for (int64_t d = -2; d <= 2; d++) {
            check_encode_same(c, s->min_phys + d);
            check_encode_same(c, s->max_phys + d);
        }
        check_encode_same(c, c->phys_tmin);
        check_encode_same(c, c->phys_tmax);
        for (int k = 0; k < 10000; k++) {
            const uint64_t u = lcg_next(&seed);
            const int64_t phys = (c->phys_tmax > INT32_MAX) ? (int64_t)(u >> 10) - (int64_t)(1ull << 42)
                                                           : (int64_t)(int32_t)(uint32_t)u;
            check_encode_same(c, phys);
        }
    }
}

/* tfm_can_msgs_range_errors (generated, the message's constants) counts what
 * the descriptor loop tfm_can_message_range_errors counts, for every message:
 * all-zero / all-one payloads, each signal alone at raw_min - 1, raw_min,
 * raw_max, raw_max + 1 (where its field holds them) in a mid-range frame, and
 * 10^5 random payloads; a descriptor outside the table takes the loop. */
static void range_errors_equal_descriptor_loop(void **state)
{
    (void)state;
    uint64_t seed = 0x52414E47u;
    for (uint32_t mi = 0; mi < TFM_CAN_MESSAGE_COUNT; mi++) {
        const tfm_can_message_t *m = &tfm_can_messages[mi];
        uint8_t d[8];
        memset(d, 0x00, sizeof d);
        assert_int_equal(tfm_can_msgs_range_errors(m, d), tfm_can_message_range_errors(m, d));
        memset(d, 0xFF, sizeof d);
        assert_int_equal(tfm_can_msgs_range_errors(m, d), tfm_can_message_range_errors(m, d));
        uint8_t mid[8];
        memset(mid, 0, sizeof mid);
        for (uint32_t si = 0; si < m->signal_count; si++) {
            const tfm_can_signal_t *sg = &m->signals[si];
            tfm_can_signal_put(mid, sg, sg->raw_min + (sg->raw_max - sg->raw_min) / 2);
        }
        assert_int_equal(tfm_can_message_range_errors(m, mid), 0u);
        for (uint32_t si = 0; si < m->signal_count; si++) {
            const tfm_can_signal_t *sg = &m->signals[si];
            const int64_t probes[4] = { sg->raw_min - 1, sg->raw_min, sg->raw_max, sg->raw_max + 1 };
            for (size_t k = 0; k < 4u; k++) {
                memcpy(d, mid, sizeof d);
                tfm_can_signal_put(d, sg, probes[k]);
                assert_int_equal(tfm_can_msgs_range_errors(m, d), tfm_can_message_range_errors(m, d));
            }
        }
        for (int k = 0; k < 100000; k++) {
            const uint64_t u = lcg_next(&seed) ^ (lcg_next(&seed) << 21);
            memcpy(d, &u, sizeof d);
            const uint32_t want = tfm_can_message_range_errors(m, d);
            if (tfm_can_msgs_range_errors(m, d) != want) {
                fail_msg("%s: generated range check %u, descriptor loop %u", m->name,
                         tfm_can_msgs_range_errors(m, d), want);
            }
        }
    }
    /* a copy of a descriptor is not one of the table's: the loop, same count */
    const tfm_can_message_t copy = tfm_can_messages[0];
    uint8_t bad[8] = {0u, 0u, 0u, 0x80u, 0u, 0x80u, 0u, 0u};
    assert_int_equal(tfm_can_msgs_range_errors(&copy, bad), tfm_can_message_range_errors(&copy, bad));
    assert_true(tfm_can_msgs_range_errors(&copy, bad) > 0u);
    assert_int_equal(tfm_can_msgs_range_errors(NULL, bad), 1u);
    assert_int_equal(tfm_can_msgs_range_errors(&copy, NULL), 1u);
}

/* ---- per message --------------------------------------------------------- */
enum { PAT_MIN = 0, PAT_MAX = 1, PAT_MID = 2, PAT_ALT = 3 };

static int64_t pat_raw(const tfm_can_signal_t *s, int pat, size_t i)
{
    const int64_t mid = s->raw_min + (s->raw_max - s->raw_min) / 2;
    switch (pat) {
    case PAT_MIN: return s->raw_min;
    case PAT_MAX: return s->raw_max;
    case PAT_MID: return mid;
    default: return ((i & 1u) != 0u) ? s->raw_max : s->raw_min;
    }
}

#define F_COUNT(field, type) n++;
#define F_SET(field, type)                                                    \
    m.field = (type)pat_raw(&sigs[i], pat, i);                                \
    tfm_can_signal_put(ref, &sigs[i], (int64_t)m.field);                      \
    i++;
#define F_CHECK(field, type)                                                  \
    assert_true((int64_t)u.field == (int64_t)m.field);                       \
    assert_true(tfm_can_signal_get(buf, &sigs[i]) == (int64_t)m.field);      \
    i++;

#define MSG_TEST(msg, MSG)                                                                   \
    static void test_msg_##msg(void **state)                                                 \
    {                                                                                        \
        (void)state;                                                                         \
        const tfm_can_signal_t *sigs = tfm_can_##msg##_signals;                              \
        const tfm_can_message_t *d = &tfm_can_messages[TFM_CAN_##MSG##_INDEX];               \
        size_t n = 0;                                                                        \
        TFM_CAN_##MSG##_SIGNALS(F_COUNT)                                                     \
        assert_int_equal(n, d->signal_count);                                                \
        assert_ptr_equal(d->signals, sigs);                                                  \
        assert_int_equal(d->frame_id, TFM_CAN_##MSG##_FRAME_ID);                             \
        assert_int_equal(d->length, TFM_CAN_##MSG##_LENGTH);                                 \
        size_t listed = 0;                                                                   \
        for (size_t k = 0; k < SIG_CASE_COUNT; k++) {                                        \
            if ((sig_cases[k].sig >= sigs) && (sig_cases[k].sig < sigs + n)) {               \
                listed++;                                                                    \
            }                                                                                \
        }                                                                                    \
        assert_int_equal(listed, n);                                                         \
        tfm_can_##msg##_t m;                                                                 \
        tfm_can_##msg##_t u;                                                                 \
        tfm_can_##msg##_t zero;                                                              \
        uint8_t buf[16];                                                                     \
        uint8_t ref[8];                                                                      \
        memset(&zero, 0, sizeof zero);                                                       \
        /* init */                                                                           \
        assert_int_equal(tfm_can_##msg##_init(NULL), TFM_CAN_ERR_ARG);                       \
        memset(&m, 0xA5, sizeof m);                                                          \
        assert_int_equal(tfm_can_##msg##_init(&m), TFM_CAN_OK);                              \
        assert_memory_equal(&m, &zero, sizeof m);                                            \
        /* argument and size errors leave the buffers untouched */                           \
        memset(buf, 0x5A, sizeof buf);                                                       \
        assert_int_equal(tfm_can_##msg##_pack(NULL, &m, 8u), TFM_CAN_ERR_ARG);               \
        assert_int_equal(tfm_can_##msg##_pack(buf, NULL, 8u), TFM_CAN_ERR_ARG);              \
        assert_int_equal(tfm_can_##msg##_pack(buf, &m, 7u), TFM_CAN_ERR_SIZE);               \
        assert_int_equal(tfm_can_##msg##_pack(buf, &m, 0u), TFM_CAN_ERR_SIZE);               \
        assert_int_equal(buf[0], 0x5A);                                                      \
        assert_int_equal(buf[7], 0x5A);                                                      \
        memset(&u, 0xA5, sizeof u);                                                          \
        memset(&m, 0xA5, sizeof m);                                                          \
        assert_int_equal(tfm_can_##msg##_unpack(NULL, buf, 8u), TFM_CAN_ERR_ARG);            \
        assert_int_equal(tfm_can_##msg##_unpack(&u, NULL, 8u), TFM_CAN_ERR_ARG);             \
        assert_int_equal(tfm_can_##msg##_unpack(&u, buf, 7u), TFM_CAN_ERR_SIZE);             \
        assert_memory_equal(&u, &m, sizeof u);                                               \
        /* round trips, bytes equal to the descriptor reference */                           \
        for (int pat = PAT_MIN; pat <= PAT_ALT; pat++) {                                     \
            size_t i = 0;                                                                    \
            assert_int_equal(tfm_can_##msg##_init(&m), TFM_CAN_OK);                          \
            memset(ref, 0, sizeof ref);                                                      \
            TFM_CAN_##MSG##_SIGNALS(F_SET)                                                   \
            memset(buf, 0xFF, sizeof buf);                                                   \
            assert_int_equal(tfm_can_##msg##_pack(buf, &m, sizeof buf), 8);                  \
            assert_memory_equal(buf, ref, 8u);                                               \
            assert_int_equal(buf[8], 0xFF);                                                  \
            assert_int_equal(tfm_can_##msg##_init(&u), TFM_CAN_OK);                          \
            assert_int_equal(tfm_can_##msg##_unpack(&u, buf, 8u), TFM_CAN_OK);               \
            i = 0;                                                                           \
            TFM_CAN_##MSG##_SIGNALS(F_CHECK)                                                 \
            /* bytes past 8 are ignored */                                                   \
            assert_int_equal(tfm_can_##msg##_unpack(&u, buf, sizeof buf), TFM_CAN_OK);       \
            i = 0;                                                                           \
            TFM_CAN_##MSG##_SIGNALS(F_CHECK)                                                 \
        }                                                                                    \
    }
TFM_CAN_MESSAGE_LIST(MSG_TEST)

#define MSG_ENTRY(msg, MSG) cmocka_unit_test(test_msg_##msg),

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_signal),
        cmocka_unit_test(test_generated_encode_equals_descriptor),
        cmocka_unit_test(range_errors_equal_descriptor_loop),
        TFM_CAN_MESSAGE_LIST(MSG_ENTRY)
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
