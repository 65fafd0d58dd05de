/* Codec tests: hand-computed frames (bit positions worked out by hand from
 * the DBC layout and cross-checked with an independent DBC tool), both byte
 * orders, signals crossing byte boundaries, signed signals, rounding and
 * saturation of the fixed-point physical helpers, argument errors, and a
 * pack/unpack round trip of every signal of every message. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <string.h>
#include <cmocka.h>

#include "tfm_can_codec.h"
#include "tfm_fixp.h"
#include "tfm_can_msgs.h"

/* Motorola, 16-bit signed signals each spanning two bytes (MSB first),
 * 2-bit fields at bits 13..12 and 15..14. */
static void vehicle_motion_motorola_frame(void **state)
{
    (void)state;
    tfm_can_vehicle_motion_t m;
    assert_int_equal(tfm_can_vehicle_motion_init(&m), TFM_CAN_OK);
    m.alive_counter = 7;
    m.qual_motion = 3;
    m.qual_steer = 2;
    m.vehicle_speed = 2778;   /* 27.78 m/s = 0x0ADA */
    m.yaw_rate = -1234;       /* -0.1234 rad/s = 0xFB2E */
    m.steer_angle = 500;      /* 0.05 rad = 0x01F4 */
    uint8_t f[8];
    const uint8_t want[8] = { 0x00, 0xB7, 0x0A, 0xDA, 0xFB, 0x2E, 0x01, 0xF4 };
    assert_int_equal(tfm_can_vehicle_motion_pack(f, &m, sizeof f), 8);
    assert_memory_equal(f, want, 8);
    tfm_can_vehicle_motion_t u;
    memset(&u, 0, sizeof u);
    assert_int_equal(tfm_can_vehicle_motion_unpack(&u, want, 8), TFM_CAN_OK);
    assert_memory_equal(&u, &m, sizeof m);
}

/* Motorola 12-bit signed signals not aligned to bytes: LongAccel = byte 2
 * and the high nibble of byte 3, LatAccel = low nibble of byte 3 and byte 4. */
static void accel_motorola_12bit_frame(void **state)
{
    (void)state;
    tfm_can_accel_t m;
    tfm_can_accel_init(&m);
    m.alive_counter = 3;
    m.qual_ax = 3;
    m.qual_ay = 3;
    m.long_accel = -100;  /* -1.00 m/s^2: 12-bit 0xF9C */
    m.lat_accel = 250;    /* 2.50 m/s^2: 0x0FA */
    uint8_t f[8];
    const uint8_t want[8] = { 0x00, 0xF3, 0xF9, 0xC0, 0xFA, 0x00, 0x00, 0x00 };
    assert_int_equal(tfm_can_accel_pack(f, &m, 8), 8);
    assert_memory_equal(f, want, 8);
    tfm_can_accel_t u;
    memset(&u, 0, sizeof u);
    tfm_can_accel_unpack(&u, want, 8);
    assert_int_equal(u.long_accel, -100);
    assert_int_equal(u.lat_accel, 250);
    /* LatSpeed: Motorola 16-bit at bytes 5..6, QualVy at bits 63..62 */
    m.lat_speed = -1234; /* -1.234 m/s = 0xFB2E */
    m.qual_vy = 3;
    const uint8_t want2[8] = { 0x00, 0xF3, 0xF9, 0xC0, 0xFA, 0xFB, 0x2E, 0xC0 };
    assert_int_equal(tfm_can_accel_pack(f, &m, 8), 8);
    assert_memory_equal(f, want2, 8);
    memset(&u, 0, sizeof u);
    tfm_can_accel_unpack(&u, want2, 8);
    assert_memory_equal(&u, &m, sizeof m);
    assert_int_equal(tfm_can_accel_lat_speed_decode(u.lat_speed), -1234); /* mm/s */
    /* extremes of a 12-bit signed field */
    const uint8_t ext[8] = { 0x00, 0x00, 0x80, 0x07, 0xFF, 0x00, 0x00, 0x00 };
    tfm_can_accel_unpack(&u, ext, 8);
    assert_int_equal(u.long_accel, -2048);
    assert_int_equal(u.lat_accel, 2047);
}

/* Intel 12-bit unsigned signals not aligned to bytes. */
static void wheel_loads_intel_12bit_frame(void **state)
{
    (void)state;
    tfm_can_wheel_loads_t m;
    tfm_can_wheel_loads_init(&m);
    m.alive_counter = 5;
    m.qual_load = 3;
    m.load_source = 1;
    m.fz_fl = 800;   /* 4000 N */
    m.fz_fr = 900;   /* 4500 N */
    m.fz_rl = 600;   /* 3000 N */
    m.fz_rr = 4000;  /* 20000 N */
    uint8_t f[8];
    const uint8_t want[8] = { 0x00, 0x75, 0x20, 0x43, 0x38, 0x58, 0x02, 0xFA };
    assert_int_equal(tfm_can_wheel_loads_pack(f, &m, 8), 8);
    assert_memory_equal(f, want, 8);
    tfm_can_wheel_loads_t u;
    memset(&u, 0, sizeof u);
    tfm_can_wheel_loads_unpack(&u, want, 8);
    assert_memory_equal(&u, &m, sizeof m);
}

/* TFM_RoadMuWheels: Intel 10-bit signals crossing byte boundaries, computed
 * by hand: byte1 = counter 9 | QualMuFL 3 << 4 | QualMuFR 2 << 6; MuFL 500
 * (1.0) at bits 16..25, MuFR 100 (0.2) at 26..35, MuRL 450 (0.9) at 36..45,
 * MuRR 1000 (2.0) at 46..55, QualMuRL 1 at 56, QualMuRR 0 at 58. */
static void road_mu_wheels_intel_10bit_frame(void **state)
{
    (void)state;
    tfm_can_road_mu_wheels_t m;
    tfm_can_road_mu_wheels_init(&m);
    m.alive_counter = 9;
    m.qual_mu_fl = 3;
    m.qual_mu_fr = 2;
    m.qual_mu_rl = 1;
    m.qual_mu_rr = 0;
    m.mu_fl = 500;
    m.mu_fr = 100;
    m.mu_rl = 450;
    m.mu_rr = 1000;
    uint8_t f[8];
    const uint8_t want[8] = { 0x00, 0xB9, 0xF4, 0x91, 0x21, 0x1C, 0xFA, 0x01 };
    assert_int_equal(tfm_can_road_mu_wheels_pack(f, &m, 8), 8);
    assert_memory_equal(f, want, 8);
    tfm_can_road_mu_wheels_t u;
    memset(&u, 0, sizeof u);
    assert_int_equal(tfm_can_road_mu_wheels_unpack(&u, want, 8), 0);
    assert_memory_equal(&u, &m, sizeof m);
    /* physical values in 10^-3: 0.002 per raw step, range [0, 2] */
    assert_int_equal(tfm_can_road_mu_wheels_mu_fl_decode(500), 1000);
    assert_int_equal(tfm_can_road_mu_wheels_mu_rr_decode(1000), 2000);
    assert_int_equal(tfm_can_road_mu_wheels_mu_fr_encode(200), 100);
    assert_int_equal(tfm_can_road_mu_wheels_mu_fr_encode(201), 101); /* 100.5 rounds away from zero */
    assert_int_equal(tfm_can_road_mu_wheels_mu_fr_encode(199), 100); /* 99.5 rounds away from zero */
    assert_int_equal(tfm_can_road_mu_wheels_mu_rl_encode(2500), 1000); /* saturates at 2.0 */
    assert_int_equal(tfm_can_road_mu_wheels_mu_rl_encode(-5), 0);
    assert_int_equal(tfm_can_road_mu_wheels_mu_rl_is_in_range(1000), 1);
    assert_int_equal(tfm_can_road_mu_wheels_mu_rl_is_in_range(1001), 0);
    assert_int_equal(tfm_can_message_range_errors(&tfm_can_messages[TFM_CAN_ROAD_MU_WHEELS_INDEX], want), 0u);
}

/* Intel signed 14- and 12-bit signals crossing byte boundaries. */
static void forces_intel_signed_frame(void **state)
{
    (void)state;
    tfm_can_forces_fl_t m;
    tfm_can_forces_fl_init(&m);
    m.alive_counter = 9;
    m.status = 2;
    m.fx = -1000;        /* -2000 N */
    m.fy = 617;          /* 1234 N */
    m.mz = -101;         /* -50.5 N.m */
    m.utilization = 100; /* 0.5 */
    uint8_t f[8];
    const uint8_t want[8] = { 0x00, 0x29, 0x18, 0x7C, 0x9A, 0xB0, 0xF9, 0x64 };
    assert_int_equal(tfm_can_forces_fl_pack(f, &m, 8), 8);
    assert_memory_equal(f, want, 8);
    tfm_can_forces_fl_t u;
    memset(&u, 0, sizeof u);
    tfm_can_forces_fl_unpack(&u, want, 8);
    assert_memory_equal(&u, &m, sizeof m);
}

/* Intel 12-bit unsigned, four per frame. */
static void drive_limits_intel_frame(void **state)
{
    (void)state;
    tfm_can_drive_limits_t m;
    tfm_can_drive_limits_init(&m);
    m.alive_counter = 4;
    m.status = 2;
    m.fx_max_drive_fl = 1000; /* 5000 N */
    m.fx_max_drive_fr = 1001;
    m.fx_max_drive_rl = 2;
    m.fx_max_drive_rr = 4000;
    uint8_t f[8];
    const uint8_t want[8] = { 0x00, 0x24, 0xE8, 0x93, 0x3E, 0x02, 0x00, 0xFA };
    assert_int_equal(tfm_can_drive_limits_pack(f, &m, 8), 8);
    assert_memory_equal(f, want, 8);
    assert_int_equal(tfm_can_drive_limits_fx_max_drive_fr_decode(1001), 5005000); /* mN */
}

/* 32-bit unsigned Intel signal. */
static void health_calib_32bit_frame(void **state)
{
    (void)state;
    tfm_can_health_calib_t m;
    tfm_can_health_calib_init(&m);
    m.alive_counter = 1;
    m.table_status = 1;
    m.table_id = 0x1234;
    m.table_crc = 0xDEADBEEFu;
    uint8_t f[8];
    const uint8_t want[8] = { 0x00, 0x11, 0x34, 0x12, 0xEF, 0xBE, 0xAD, 0xDE };
    assert_int_equal(tfm_can_health_calib_pack(f, &m, 8), 8);
    assert_memory_equal(f, want, 8);
    tfm_can_health_calib_t u;
    memset(&u, 0, sizeof u);
    tfm_can_health_calib_unpack(&u, want, 8);
    assert_int_equal(u.table_crc, 0xDEADBEEFu);
    assert_true(tfm_can_health_calib_table_crc_decode(0xDEADBEEFu) == INT64_C(3735928559));
    assert_int_equal(tfm_can_health_calib_table_crc_encode(INT64_C(4294967295)), 0xFFFFFFFFu);
    assert_int_equal(tfm_can_health_calib_table_crc_encode(INT64_C(99999999999)), 0xFFFFFFFFu);
    assert_int_equal(tfm_can_health_calib_table_crc_encode(-1), 0u);
}

static void pack_truncates_raw_to_width(void **state)
{
    (void)state;
    tfm_can_accel_t m;
    tfm_can_accel_init(&m);
    m.alive_counter = 0x13; /* 5 bits: only 0x3 fits */
    uint8_t f[8];
    assert_int_equal(tfm_can_accel_pack(f, &m, 8), 8);
    assert_int_equal(f[1], 0x03);
    for (int i = 2; i < 8; i++) {
        assert_int_equal(f[i], 0);
    }
}

static void argument_errors(void **state)
{
    (void)state;
    tfm_can_wheel_loads_t m;
    uint8_t f[8];
    memset(f, 0xAA, sizeof f);
    tfm_can_wheel_loads_init(&m);
    assert_int_equal(tfm_can_wheel_loads_pack(f, &m, 7), TFM_CAN_ERR_SIZE);
    assert_int_equal(f[0], 0xAA); /* nothing written */
    assert_int_equal(tfm_can_wheel_loads_pack(NULL, &m, 8), TFM_CAN_ERR_ARG);
    assert_int_equal(tfm_can_wheel_loads_pack(f, NULL, 8), TFM_CAN_ERR_ARG);
    assert_int_equal(tfm_can_wheel_loads_unpack(&m, f, 7), TFM_CAN_ERR_SIZE);
    assert_int_equal(tfm_can_wheel_loads_unpack(&m, f, 0), TFM_CAN_ERR_SIZE);
    assert_int_equal(tfm_can_wheel_loads_unpack(NULL, f, 8), TFM_CAN_ERR_ARG);
    assert_int_equal(tfm_can_wheel_loads_unpack(&m, NULL, 8), TFM_CAN_ERR_ARG);
    assert_int_equal(tfm_can_wheel_loads_init(NULL), TFM_CAN_ERR_ARG);
    assert_int_equal(tfm_can_wheel_loads_unpack(&m, f, 12), TFM_CAN_OK); /* longer buffer ok */
}

/* NULL descriptors / buffers: the helpers write nothing and return their
 * neutral value (0, NULL, 1 range error); an unusable width reads as 0; bits
 * of a signal that run past byte 7 are neither written nor read (they read
 * as 0), the bits inside the frame still are. */
static void null_arguments_and_bits_past_the_frame(void **state)
{
    (void)state;
    const tfm_can_message_t *m = tfm_can_message_by_id(TFM_CAN_WHEEL_LOADS_FRAME_ID);
    assert_non_null(m);
    const tfm_can_signal_t *s0 = &m->signals[0];
    uint8_t f[8];
    memset(f, 0x5A, sizeof f);
    tfm_can_signal_put(NULL, s0, 1);
    tfm_can_signal_put(f, NULL, 1);
    for (int i = 0; i < 8; i++) { assert_int_equal(f[i], 0x5A); }
    assert_int_equal(tfm_can_signal_get(NULL, s0), 0);
    assert_int_equal(tfm_can_signal_get(f, NULL), 0);
    tfm_can_signal_t w = *s0;
    w.bit_len = 0u;
    assert_int_equal(tfm_can_signal_get(f, &w), 0);
    w.bit_len = 33u;
    assert_int_equal(tfm_can_signal_get(f, &w), 0);
    assert_int_equal(tfm_can_signal_encode(NULL, 5), 0);
    assert_int_equal(tfm_can_signal_decode(NULL, 5), 0);
    assert_int_equal(tfm_can_signal_in_range(NULL, 0), 0);
    assert_null(tfm_can_signal_choice(NULL, 0));
    assert_int_equal(tfm_can_message_range_errors(m, NULL), 1);
    assert_int_equal(tfm_can_message_range_errors(NULL, NULL), 1);

    /* Intel, start bit 60, 8 bits: bits 60..63 land in byte 7 (high nibble),
     * bits 64..67 are outside the classic frame. */
    tfm_can_signal_t past = *s0;
    past.start_bit = 60u;
    past.bit_len = 8u;
    past.byte_order = (uint8_t)TFM_CAN_INTEL;
    past.is_signed = 0u;
    memset(f, 0, sizeof f);
    tfm_can_signal_put(f, &past, 0xFF);
    for (int i = 0; i < 7; i++) { assert_int_equal(f[i], 0); }
    assert_int_equal(f[7], 0xF0);
    assert_int_equal(tfm_can_signal_get(f, &past), 0x0F);
}

/* Physical helpers: milli-units (10^-3 of the DBC unit) unless the header
 * says otherwise; round to nearest, ties away from zero; saturate at the
 * DBC range. */
static void encode_rounds_and_saturates(void **state)
{
    (void)state;
    /* OmegaFL: factor 0.01 rad/s, physical in mrad/s (factor_num 10) */
    assert_int_equal(tfm_can_wheel_speed_front_omega_fl_encode(12344), 1234);
    assert_int_equal(tfm_can_wheel_speed_front_omega_fl_encode(12345), 1235);
    assert_int_equal(tfm_can_wheel_speed_front_omega_fl_encode(12346), 1235);
    assert_int_equal(tfm_can_wheel_speed_front_omega_fl_encode(-12345), -1235);
    assert_int_equal(tfm_can_wheel_speed_front_omega_fl_encode(-12344), -1234);
    assert_int_equal(tfm_can_wheel_speed_front_omega_fl_encode(-4), 0);
    assert_int_equal(tfm_can_wheel_speed_front_omega_fl_encode(-5), -1);
    /* saturation exactly at and around the DBC limits +-300 rad/s */
    assert_int_equal(tfm_can_wheel_speed_front_omega_fl_encode(300000), 30000);
    assert_int_equal(tfm_can_wheel_speed_front_omega_fl_encode(300001), 30000);
    assert_int_equal(tfm_can_wheel_speed_front_omega_fl_encode(299994), 29999);
    assert_int_equal(tfm_can_wheel_speed_front_omega_fl_encode(INT32_MAX), 30000);
    assert_int_equal(tfm_can_wheel_speed_front_omega_fl_encode(INT32_MIN), -30000);
    assert_int_equal(tfm_can_wheel_speed_front_omega_fl_encode(-300001), -30000);
    assert_int_equal(tfm_can_wheel_speed_front_omega_fl_decode(-30000), -300000);
    assert_int_equal(tfm_can_wheel_speed_front_omega_fl_decode(INT16_MIN), -327680);
    assert_false(tfm_can_wheel_speed_front_omega_fl_is_in_range(30001));
    assert_true(tfm_can_wheel_speed_front_omega_fl_is_in_range(30000));
    assert_true(tfm_can_wheel_speed_front_omega_fl_is_in_range(-30000));
    assert_false(tfm_can_wheel_speed_front_omega_fl_is_in_range(-30001));
    /* FzFL: factor 5 N, physical in mN (factor_num 5000) */
    assert_int_equal(tfm_can_wheel_loads_fz_fl_encode(4002499), 800);
    assert_int_equal(tfm_can_wheel_loads_fz_fl_encode(4002500), 801);
    assert_int_equal(tfm_can_wheel_loads_fz_fl_encode(-1), 0);
    assert_int_equal(tfm_can_wheel_loads_fz_fl_encode(20000000), 4000);
    assert_int_equal(tfm_can_wheel_loads_fz_fl_encode(20002500), 4000);
    assert_int_equal(tfm_can_wheel_loads_fz_fl_decode(4095), 20475000);
    assert_false(tfm_can_wheel_loads_fz_fl_is_in_range(4001));
    assert_true(tfm_can_wheel_loads_fz_fl_is_in_range(4000));
    /* YawRate: factor 0.0001 rad/s, physical in 10^-4 rad/s */
    assert_int_equal(tfm_can_vehicle_motion_yaw_rate_encode(-12345), -12345);
    assert_int_equal(tfm_can_vehicle_motion_yaw_rate_encode(30001), 30000);
    assert_int_equal(tfm_can_vehicle_motion_yaw_rate_decode(-30000), -30000);
    /* Mz: factor 0.5 N.m, physical in mN.m */
    assert_int_equal(tfm_can_forces_fl_mz_encode(-50500), -101);
    assert_int_equal(tfm_can_forces_fl_mz_encode(-50250), -101); /* -100.5 -> -101 */
    assert_int_equal(tfm_can_forces_fl_mz_encode(-50249), -100);
    assert_int_equal(tfm_can_forces_fl_mz_decode(-101), -50500);
    /* Utilization: factor 0.005, max 1.25 */
    assert_int_equal(tfm_can_forces_fl_utilization_encode(1250), 250);
    assert_int_equal(tfm_can_forces_fl_utilization_encode(1300), 250);
    assert_int_equal(tfm_can_forces_fl_utilization_encode(2), 0);
    assert_int_equal(tfm_can_forces_fl_utilization_encode(3), 1);
    assert_false(tfm_can_forces_fl_utilization_is_in_range(251));
    /* VehicleSpeed: asymmetric range -30..100 m/s */
    assert_int_equal(tfm_can_vehicle_motion_vehicle_speed_encode(-40000), -3000);
    assert_int_equal(tfm_can_vehicle_motion_vehicle_speed_encode(100005), 10000);
    assert_false(tfm_can_vehicle_motion_vehicle_speed_is_in_range(-3001));
    assert_false(tfm_can_vehicle_motion_vehicle_speed_is_in_range(10001));
    /* PressureFL: factor 0.5 kPa */
    assert_int_equal(tfm_can_road_tire_pressure_fl_encode(230250), 461);
    assert_int_equal(tfm_can_road_tire_pressure_fl_decode(1023), 511500);
}

/* Every signal of every message: encode(decode(raw)) == raw over its range,
 * and put/get round-trips while leaving every other signal untouched. */
static uint32_t lcg(uint32_t *s)
{
    *s = *s * 1664525u + 1013904223u;
    return *s;
}

static void roundtrip_every_signal(void **state)
{
    (void)state;
    uint32_t seed = 12345u;
    for (uint32_t mi = 0; mi < TFM_CAN_MESSAGE_COUNT; mi++) {
        const tfm_can_message_t *m = &tfm_can_messages[mi];
        for (uint32_t rep = 0; rep < 200u; rep++) {
            int64_t raw[32];
            uint8_t f[8];
            memset(f, 0, sizeof f);
            for (uint32_t i = 0; i < m->signal_count; i++) {
                const tfm_can_signal_t *s = &m->signals[i];
                uint64_t span = (uint64_t)(s->raw_max - s->raw_min) + 1u;
                uint64_t r = ((uint64_t)lcg(&seed) << 16) ^ lcg(&seed);
                raw[i] = s->raw_min + (int64_t)(r % span);
                if (rep == 0u) {
                    raw[i] = s->raw_min;
                } else if (rep == 1u) {
                    raw[i] = s->raw_max;
                }
                tfm_can_signal_put(f, s, raw[i]);
            }
            for (uint32_t i = 0; i < m->signal_count; i++) {
                const tfm_can_signal_t *s = &m->signals[i];
                assert_true(tfm_can_signal_get(f, s) == raw[i]);
                const int64_t phys = tfm_can_signal_decode(s, raw[i]);
                assert_true(tfm_can_signal_encode(s, phys) == raw[i]);
            }
            assert_int_equal(tfm_can_message_range_errors(m, f), 0);
        }
    }
}

/* encode's rounding division (one 32-bit UDIV) equals tfm_div_q(d, f, 0) for
 * every factor >= 2 and every int32 (phys - offset), including the extremes and
 * exact ties; out-of-contract factors (<= 0) still go through tfm_div_q. */
static void encode_division_matches_div_q(void **state)
{
    (void)state;
    tfm_can_signal_t s;
    memset(&s, 0, sizeof s);
    s.bit_len = 32u;
    s.is_signed = 1u;
    s.min_phys = INT32_MIN;
    s.max_phys = INT32_MAX;
    s.raw_min = INT32_MIN;
    s.raw_max = INT32_MAX;
    const int32_t factors[] = { 2, 3, 5, 7, 10, 16, 25, 100, 1000, 4096, 65535, 1000000, 999999937,
                                INT32_MAX - 1, INT32_MAX, 0, -1, -10 };
    uint32_t seed = 99u;
    for (size_t k = 0; k < sizeof factors / sizeof factors[0]; k++) {
        s.factor_num = factors[k];
        const int32_t f = factors[k];
        const int32_t fixed[] = { 0, 1, -1, INT32_MAX, INT32_MIN, INT32_MIN + 1, f, -f, f / 2, -(f / 2),
                                  (f / 2) + 1, -((f / 2) + 1), f - 1, -(f - 1) };
        for (size_t i = 0; i < sizeof fixed / sizeof fixed[0]; i++) {
            assert_true(tfm_can_signal_encode(&s, fixed[i]) == tfm_div_q(fixed[i], f, 0u));
        }
        for (uint32_t rep = 0; rep < 20000u; rep++) {
            const int32_t d = (int32_t)lcg(&seed);
            const int32_t small = (int32_t)(lcg(&seed) % 20001u) - 10000;
            assert_true(tfm_can_signal_encode(&s, d) == tfm_div_q(d, f, 0u));
            assert_true(tfm_can_signal_encode(&s, small) == tfm_div_q(small, f, 0u));
        }
    }
}

static void range_errors_are_counted(void **state)
{
    (void)state;
    uint8_t f[8] = { 0 };
    const tfm_can_message_t *m = tfm_can_message_by_id(TFM_CAN_WHEEL_LOADS_FRAME_ID);
    assert_non_null(m);
    assert_int_equal(tfm_can_message_range_errors(m, f), 0);
    f[7] = 0xFF; /* FzRR raw 0xFF0 = 4080 > 4000 */
    assert_int_equal(tfm_can_message_range_errors(m, f), 1);
    assert_int_equal(tfm_can_message_range_errors(NULL, f), 1);
}

static void choices(void **state)
{
    (void)state;
    const tfm_can_message_t *m = tfm_can_message_by_id(TFM_CAN_FORCES_FL_FRAME_ID);
    const tfm_can_signal_t *st = &m->signals[2];
    assert_string_equal(st->name, "Status");
    assert_string_equal(tfm_can_signal_choice(st, 4), "SafeValue");
    assert_null(tfm_can_signal_choice(st, 9));
    assert_null(tfm_can_signal_choice(&m->signals[3], 0));
    assert_int_equal(TFM_CAN_FORCES_FL_STATUS_SAFE_VALUE_CHOICE, 4);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(vehicle_motion_motorola_frame),
        cmocka_unit_test(accel_motorola_12bit_frame),
        cmocka_unit_test(wheel_loads_intel_12bit_frame),
        cmocka_unit_test(road_mu_wheels_intel_10bit_frame),
        cmocka_unit_test(forces_intel_signed_frame),
        cmocka_unit_test(drive_limits_intel_frame),
        cmocka_unit_test(health_calib_32bit_frame),
        cmocka_unit_test(pack_truncates_raw_to_width),
        cmocka_unit_test(argument_errors),
        cmocka_unit_test(null_arguments_and_bits_past_the_frame),
        cmocka_unit_test(encode_rounds_and_saturates),
        cmocka_unit_test(roundtrip_every_signal),
        cmocka_unit_test(encode_division_matches_div_q),
        cmocka_unit_test(range_errors_are_counted),
        cmocka_unit_test(choices),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
