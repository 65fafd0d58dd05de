/* Unit tests of the ECU application logic firmware/tfm_app.c.
 *
 * The source is included directly so that its private constants (signal
 * positions in the generated descriptors, input scale factors) can be checked
 * against the descriptors generated from can/tirefm.dbc; the library's
 * tfm_app.o is then not pulled in by the linker (every symbol is defined here).
 *
 * Inputs come from tests/target/vec_firmware_stim.h (the same frame factory
 * the M4 vector program uses); the calibration is the built-in default
 * (firmware/tfm_default_calibration.c). One input round = the six messages
 * (plus the optional TFM_RoadMuWheels when its inputs_on bit 6 is set),
 * sent every 10 cycles at cycle % 10 == 0 (the DBC period). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <stdlib.h>
#include <setjmp.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "tfm_app.c"

#include "tfm_blob.h"
#include "tfm_can_codec.h"
#include "tfm_can_e2e.h"
#include "tfm_can_msgs.h"
#include "tfm_crc32.h"
#include "tfm_default_calibration.h"
#include "../target/vec_firmware_stim.h"
#include "dbc_reader.h"
#include <stdlib.h>

typedef struct {
    tfm_app_t app;
    tfm_blob_t blob;
    stim_t stim;
    stim_values_t v;
    /* output frames of the last cycle */
    tfm_can_frame_t tx[TFM_APP_TX_MAX];
    uint32_t ntx;
    /* last frame per output message (index into tfm_can_messages) */
    tfm_can_frame_t last[TFM_CAN_MESSAGE_COUNT];
    uint32_t seen[TFM_CAN_MESSAGE_COUNT];
    int32_t last_counter[TFM_CAN_MESSAGE_COUNT];
    uint32_t counter_errors;
    uint32_t crc_errors;
    uint32_t inputs_on;   /* bit i: message i is sent */
} fx_t;

static fx_t g;

/* The legacy fixture: the bus of before the vehicle-state estimators (every
 * hint sent, static values that are no physical motion), with them disabled;
 * fx_init_vse runs them (the tests of the estimated sources below). */
static uint32_t g_vse_enable;

/* The optional inputs the legacy fixture never sends: TFM_RoadMuWheels unless
 * asked, TFM_BrakePressure, TFM_BrakeMaster, TFM_DriveTorque. */
#define TORQUE_INPUTS ((1u << TFM_CAN_BRAKE_PRESSURE_RX_SLOT) | (1u << TFM_CAN_BRAKE_MASTER_RX_SLOT) | \
                       (1u << TFM_CAN_DRIVE_TORQUE_RX_SLOT))
#define NEVER_SENT ((1u << TFM_CAN_ROAD_MU_WHEELS_RX_SLOT) | TORQUE_INPUTS)

static void fx_init(fx_t *x)
{
    (void)memset(x, 0, sizeof *x);
    assert_int_equal(tfm_blob_validate(tfm_default_calibration, tfm_default_calibration_size, &x->blob), TFM_BLOB_OK);
    tfm_app_config_t cfg;
    tfm_app_default_config(&cfg);
    cfg.vse_enable = g_vse_enable;
    tfm_est_detail_t detail;
    assert_int_equal(tfm_app_init(&x->app, &x->blob, &cfg, &detail), TFM_EST_OK);
    stim_init(&x->stim);
    stim_default_values(&x->v);
    x->inputs_on = (1u << STIM_MESSAGES) - 1u;
    for (uint32_t i = 0; i < TFM_CAN_MESSAGE_COUNT; i++) {
        x->last_counter[i] = -1;
    }
}

static int32_t msg_index(uint32_t id)
{
    for (uint32_t i = 0; i < TFM_CAN_MESSAGE_COUNT; i++) {
        if (tfm_can_messages[i].frame_id == id) {
            return (int32_t)i;
        }
    }
    return -1;
}

static void fx_cycle_inner(fx_t *x, int any);

/* Feed this cycle's inputs (every 10 cycles), run one cycle, check and record
 * every output frame. */
static void fx_cycle(fx_t *x)
{
    fx_cycle_inner(x, 0);
}

/* The same, without requiring the inputs to be accepted (an attacker shares the bus). */
static void fx_cycle_any(fx_t *x)
{
    fx_cycle_inner(x, 1);
}

static void fx_cycle_inner(fx_t *x, int any)
{
    if ((x->app.cycle % 10u) == 0u) {
        for (uint32_t i = 0; i < STIM_ALL_MESSAGES; i++) {
            if ((x->inputs_on >> i) & 1u) {
                tfm_can_frame_t f = stim_frame(&x->stim, i, &x->v);
                tfm_can_rx_result_t r = tfm_app_receive(&x->app, &f);
                assert_true(any || r == TFM_CAN_RX_ACCEPTED || r == TFM_CAN_RX_SYNC || r == TFM_CAN_RX_PROBATION);
            }
        }
    }
    x->ntx = tfm_app_cycle(&x->app, x->tx);
    assert_true(x->ntx <= TFM_APP_TX_MAX);
    for (uint32_t k = 0; k < x->ntx; k++) {
        const tfm_can_frame_t *f = &x->tx[k];
        int32_t mi = msg_index(f->id);
        assert_true(mi >= 0);
        const tfm_can_message_t *m = &tfm_can_messages[mi];
        assert_int_equal(m->is_input, 0);
        assert_int_equal(f->len, 8);
        assert_int_equal(f->flags, 0);
        if (!tfm_can_e2e_crc_ok(m->data_id, f->data)) {
            x->crc_errors++;
        }
        const int32_t c = (int32_t)tfm_can_e2e_counter(f->data);
        if (x->last_counter[mi] >= 0 && c != ((x->last_counter[mi] + 1) % 15)) {
            x->counter_errors++;
        }
        if (x->last_counter[mi] < 0 && c != 0) {
            x->counter_errors++; /* the first frame of each message carries counter 0 */
        }
        x->last_counter[mi] = c;
        x->last[mi] = *f;
        x->seen[mi]++;
    }
}

static void fx_run(fx_t *x, uint32_t cycles)
{
    for (uint32_t i = 0; i < cycles; i++) {
        fx_cycle(x);
    }
}

/* Run until the next cycle that is due to emit the 10 ms frames has run. */
static void fx_run_to_forces(fx_t *x)
{
    do {
        fx_cycle(x);
    } while (x->ntx != TFM_APP_WHEEL_FRAMES);
}

static int64_t sig(const fx_t *x, uint32_t msg, const char *name)
{
    const tfm_can_message_t *m = &tfm_can_messages[msg];
    for (uint32_t s = 0; s < m->signal_count; s++) {
        if (strcmp(m->signals[s].name, name) == 0) {
            return tfm_can_signal_get(x->last[msg].data, &m->signals[s]);
        }
    }
    fail_msg("no signal %s in %s", name, m->name);
    return 0;
}

/* ---- generated constants vs descriptors ------------------------------------ */

/* emit_wheel_frames packs every wheel's TFM_Forces<W> / TFM_Limits<W> with
 * the generated family API (tfm_can_forces_t: can/dbc2c.py groups the four
 * wheel messages only when their layouts are identical): each wheel's message
 * has the FL message's signals exactly (name, position, size, order, sign,
 * scaling, range), checked here independently of the generator. */
/* index of the first signal of message other that differs from message ref's
 * (or the count when the lengths / counts differ), -1 if none */
static int32_t first_layout_difference(uint32_t ref, uint32_t other)
{
    const tfm_can_message_t *a = &tfm_can_messages[ref];
    const tfm_can_message_t *b = &tfm_can_messages[other];
    if (a->length != b->length || a->signal_count != b->signal_count) {
        return (int32_t)a->signal_count;
    }
    for (uint32_t i = 0; i < a->signal_count; i++) {
        const tfm_can_signal_t *x = &a->signals[i];
        const tfm_can_signal_t *y = &b->signals[i];
        if (strcmp(x->name, y->name) != 0 || x->start_bit != y->start_bit || x->bit_len != y->bit_len ||
            x->byte_order != y->byte_order || x->is_signed != y->is_signed || x->role != y->role ||
            x->phys_exp != y->phys_exp || x->factor_num != y->factor_num ||
            x->offset_num != y->offset_num || x->min_phys != y->min_phys || x->max_phys != y->max_phys ||
            x->raw_min != y->raw_min || x->raw_max != y->raw_max) {
            return (int32_t)i;
        }
    }
    return -1;
}

static void wheel_messages_share_the_fl_layout(void **state)
{
    (void)state;
    for (uint32_t w = 1; w < TFM_EST_WHEELS; w++) {
        assert_int_equal(first_layout_difference(TFM_CAN_FORCES_FL_INDEX, TFM_CAN_FORCES_FL_INDEX + w), -1);
        assert_int_equal(first_layout_difference(TFM_CAN_LIMITS_FL_INDEX, TFM_CAN_LIMITS_FL_INDEX + w), -1);
    }
    /* the check tells other layouts apart: Forces (7 signals) vs Limits (8),
     * and TFM_Health vs TFM_HealthCalib (first difference at signal 2) */
    assert_int_equal(first_layout_difference(TFM_CAN_FORCES_FL_INDEX, TFM_CAN_LIMITS_FL_INDEX), 7);
    assert_true(first_layout_difference(TFM_CAN_HEALTH_INDEX, TFM_CAN_HEALTH_CALIB_INDEX) >= 2);
}

static void wheel_families_and_rx_slots(void **state)
{
    (void)state;
    assert_ptr_equal(tfm_can_forces_signals, tfm_can_forces_fl_signals);
    assert_ptr_equal(tfm_can_limits_signals, tfm_can_limits_fl_signals);
    for (uint32_t w = 0; w < TFM_EST_WHEELS; w++) {
        assert_int_equal(tfm_can_messages[TFM_CAN_FORCES_FIRST_INDEX + w].frame_id, 0x200u + w);
        assert_int_equal(tfm_can_messages[TFM_CAN_LIMITS_FIRST_INDEX + w].frame_id, 0x210u + w);
    }
    /* TFM_Health Timeout<Msg> is bit rx slot of tfm_can_rx_fault_mask: the
     * signal named after the input message of that slot */
    /* (the torque-balance inputs, slots 7..9: in TFM_HealthVse) */
    static const uint32_t timeout_sig[TFM_CAN_RX_INPUT_COUNT] = {
        TFM_CAN_HEALTH_TIMEOUT_WHEEL_SPEED_FRONT_SIGNAL, TFM_CAN_HEALTH_TIMEOUT_WHEEL_SPEED_REAR_SIGNAL,
        TFM_CAN_HEALTH_TIMEOUT_VEHICLE_MOTION_SIGNAL, TFM_CAN_HEALTH_TIMEOUT_ACCEL_SIGNAL,
        TFM_CAN_HEALTH_TIMEOUT_WHEEL_LOADS_SIGNAL, TFM_CAN_HEALTH_TIMEOUT_ROAD_TIRE_SIGNAL,
        TFM_CAN_HEALTH_TIMEOUT_ROAD_MU_WHEELS_SIGNAL, TFM_CAN_HEALTH_VSE_TIMEOUT_BRAKE_PRESSURE_SIGNAL,
        TFM_CAN_HEALTH_VSE_TIMEOUT_BRAKE_MASTER_SIGNAL, TFM_CAN_HEALTH_VSE_TIMEOUT_DRIVE_TORQUE_SIGNAL};
    for (uint32_t i = 0; i < TFM_CAN_RX_INPUT_COUNT; i++) {
        char want[64];
        (void)snprintf(want, sizeof want, "Timeout%s", tfm_can_rx_inputs[i].desc->name + 4);
        const tfm_can_signal_t *hs = (i > TFM_CAN_ROAD_MU_WHEELS_RX_SLOT) ? tfm_can_health_vse_signals : tfm_can_health_signals;
        assert_string_equal(hs[timeout_sig[i]].name, want);
    }
    assert_int_equal(TFM_CAN_ROAD_MU_WHEELS_RX_SLOT, STIM_MU_WHEELS);
    assert_int_equal(tfm_can_rx_inputs[TFM_CAN_ROAD_MU_WHEELS_RX_SLOT].frame_id, 0x0C2u);
}

static const tfm_can_signal_t *find_sig(uint32_t msg, const char *name)
{
    const tfm_can_message_t *m = &tfm_can_messages[msg];
    for (uint32_t s = 0; s < m->signal_count; s++) {
        if (strcmp(m->signals[s].name, name) == 0) {
            return &m->signals[s];
        }
    }
    fail_msg("no signal %s", name);
    return NULL;
}

/* DBC factor x 2^(16 + frac) (the Q16.16 multiplier of raw -> Q(frac)),
 * rounded to nearest: factor = factor_num / 10^phys_exp. */
static int64_t k_of(const tfm_can_signal_t *s, uint32_t frac, int exact)
{
    int64_t p10 = 1;
    for (uint32_t i = 0; i < s->phys_exp; i++) {
        p10 *= 10;
    }
    const int64_t num = (int64_t)s->factor_num << (16u + frac);
    if (exact) {
        assert_int_equal(num % p10, 0);
    }
    assert_int_equal(s->offset_num, 0);
    return (num + p10 / 2) / p10;
}

/* round(raw x K16 / 2^16), half up: tfm_mul_q16(raw, K16) without saturation */
static int32_t q_by(int64_t raw, int64_t k16)
{
    return (int32_t)((raw * k16 + 32768) >> 16);
}

/* The generated raw -> Q conversions (firmware/tfm_app_signals.h) against the
 * descriptors' DBC factor (k_of, independent of the generator) over the whole
 * raw range of each signal, and the raw <- Q ones against the descriptor
 * encode of round(q 10^e / 2^frac) over the estimator values of a range. */
#define CHECK_IN_Q(msg, MSG, field, FIELD, frac)                                                      \
    do {                                                                                            \
        const tfm_can_signal_t *sg = &tfm_can_##msg##_signals[TFM_CAN_##MSG##_##FIELD##_SIGNAL];      \
        const int64_t k16 = k_of(sg, frac, 0);                                                       \
        for (int64_t r = sg->raw_min; r <= sg->raw_max; r++) {                                        \
            assert_int_equal(tfm_app_##msg##_##field##_q##frac((__typeof__(((tfm_can_##msg##_t *)0)->field))r), q_by(r, k16)); \
        }                                                                                           \
    } while (0)
#define CHECK_OUT_Q(grp, GRP, field, FIELD, frac, lo, hi)                                             \
    do {                                                                                            \
        const tfm_can_signal_t *sg = &tfm_can_##grp##_signals[TFM_CAN_##GRP##_##FIELD##_SIGNAL];      \
        int64_t p10 = 1;                                                                            \
        for (uint32_t e = 0; e < sg->phys_exp; e++) {                                               \
            p10 *= 10;                                                                              \
        }                                                                                           \
        for (int64_t q = (lo); q <= (hi); q += 997) {                                               \
            const int64_t phys = (q * p10 * 65536 / (1 << (frac)) + 32768) >> 16;                    \
            assert_int_equal(tfm_app_##grp##_##field##_from_q##frac((int32_t)q),                   \
                             tfm_can_signal_encode(sg, phys));                                      \
        }                                                                                           \
    } while (0)

static void input_scales_match_dbc_factors(void **state)
{
    (void)state;
    CHECK_IN_Q(wheel_speed_front, WHEEL_SPEED_FRONT, omega_fl, OMEGA_FL, 16);
    CHECK_IN_Q(wheel_speed_front, WHEEL_SPEED_FRONT, omega_fr, OMEGA_FR, 16);
    CHECK_IN_Q(wheel_speed_rear, WHEEL_SPEED_REAR, omega_rl, OMEGA_RL, 16);
    CHECK_IN_Q(wheel_speed_rear, WHEEL_SPEED_REAR, omega_rr, OMEGA_RR, 16);
    CHECK_IN_Q(vehicle_motion, VEHICLE_MOTION, vehicle_speed, VEHICLE_SPEED, 16);
    CHECK_IN_Q(vehicle_motion, VEHICLE_MOTION, yaw_rate, YAW_RATE, 16);
    CHECK_IN_Q(vehicle_motion, VEHICLE_MOTION, steer_angle, STEER_ANGLE, 16);
    CHECK_IN_Q(accel, ACCEL, lat_speed, LAT_SPEED, 16);
    CHECK_IN_Q(wheel_loads, WHEEL_LOADS, fz_fl, FZ_FL, 12);
    CHECK_IN_Q(wheel_loads, WHEEL_LOADS, fz_rr, FZ_RR, 12);
    CHECK_IN_Q(road_tire, ROAD_TIRE, mu_road, MU_ROAD, 16);
    CHECK_IN_Q(road_tire, ROAD_TIRE, pressure_fl, PRESSURE_FL, 16);
    CHECK_IN_Q(road_tire, ROAD_TIRE, pressure_rr, PRESSURE_RR, 16);
    CHECK_IN_Q(road_mu_wheels, ROAD_MU_WHEELS, mu_fl, MU_FL, 16);
    CHECK_IN_Q(road_mu_wheels, ROAD_MU_WHEELS, mu_rr, MU_RR, 16);
    /* outputs: Q20.12 forces over +-20 kN (beyond the DBC range: clamped),
     * Q16.16 ratios / angles over -2..2 */
    CHECK_OUT_Q(forces, FORCES, fx, FX, 12, -20000 * 4096, 20000 * 4096);
    CHECK_OUT_Q(forces, FORCES, fy, FY, 12, -20000 * 4096, 20000 * 4096);
    CHECK_OUT_Q(forces, FORCES, mz, MZ, 12, -2000 * 4096, 2000 * 4096);
    CHECK_OUT_Q(forces, FORCES, utilization, UTILIZATION, 16, -131072, 131072);
    CHECK_OUT_Q(limits, LIMITS, fx_max_brake, FX_MAX_BRAKE, 12, -1000 * 4096, 25000 * 4096);
    CHECK_OUT_Q(limits, LIMITS, fy_max, FY_MAX, 12, -1000 * 4096, 25000 * 4096);
    CHECK_OUT_Q(limits, LIMITS, slip_peak_brake, SLIP_PEAK_BRAKE, 16, -131072, 131072);
    CHECK_OUT_Q(limits, LIMITS, slip_peak_drive, SLIP_PEAK_DRIVE, 16, -131072, 131072);
    CHECK_OUT_Q(limits, LIMITS, alpha_peak, ALPHA_PEAK, 16, -131072, 131072);
    CHECK_OUT_Q(drive_limits, DRIVE_LIMITS, fx_max_drive_fl, FX_MAX_DRIVE_FL, 12, -1000 * 4096, 25000 * 4096);
    CHECK_OUT_Q(drive_limits, DRIVE_LIMITS, fx_max_drive_rr, FX_MAX_DRIVE_RR, 12, -1000 * 4096, 25000 * 4096);

    /* and the decoded inputs use them: one round of the default values */
    fx_init(&g);
    g.v.omega[0] = 8333;
    g.v.steer = -1234;
    g.v.yaw = 2222;
    g.v.mu = 87;
    g.v.vy = -321;
    fx_run(&g, 11); /* cycle 0: sync only; cycle 10: accepted */
    const tfm_est_input_t *in = tfm_app_inputs(&g.app);
    assert_int_equal(in->wheel[0].omega_q16, q_by(8333, k_of(find_sig(TFM_CAN_WHEEL_SPEED_FRONT_INDEX, "OmegaFL"), 16u, 0)));
    assert_int_equal(in->wheel[0].omega_q16, 5461115); /* 83.33 rad/s */
    assert_int_equal(in->wheel[0].fz_q12, 800 * 5 * 4096);
    assert_int_equal(in->wheel[2].pressure_q16, 230 * 65536);
    assert_int_equal(in->vehicle_vx_q16, 25 * 65536);
    assert_int_equal(in->vehicle_vy_q16, q_by(-321, k_of(find_sig(TFM_CAN_ACCEL_INDEX, "LatSpeed"), 16u, 0)));
    assert_int_equal(in->vehicle_valid, TFM_IN_VEH_VX | TFM_IN_VEH_VY | TFM_IN_YAW_RATE);
    assert_int_equal(in->wheel[0].steer_q16, q_by(-1234, k_of(find_sig(TFM_CAN_VEHICLE_MOTION_INDEX, "SteerAngle"), 16u, 0)));
    assert_int_equal(in->wheel[2].steer_q16, 0); /* rear not steered */
    assert_int_equal(in->yaw_rate_q16, q_by(2222, k_of(find_sig(TFM_CAN_VEHICLE_MOTION_INDEX, "YawRate"), 16u, 0)));
    assert_int_equal(in->wheel[3].mu_road_q16, q_by(87, k_of(find_sig(TFM_CAN_ROAD_TIRE_INDEX, "MuRoad"), 16u, 0)));
    const uint32_t all = TFM_IN_OMEGA | TFM_IN_STEER | TFM_IN_FZ | TFM_IN_CAMBER | TFM_IN_PRESSURE | TFM_IN_MU_ROAD;
    for (uint32_t w = 0; w < 4; w++) {
        assert_int_equal(in->wheel[w].valid, all);
    }
}

/* ---- schedule, counters, CRC --------------------------------------------------- */

static void schedule_forces_every_10_health_every_100(void **state)
{
    (void)state;
    fx_init(&g);
    for (uint32_t c = 0; c < 1000u; c++) {
        fx_cycle(&g);
        const uint32_t slot = c % 100u;
        if ((c % 10u) == 0u) {
            assert_int_equal(g.ntx, 9);
            for (uint32_t w = 0; w < 4; w++) {
                assert_int_equal(g.tx[w].id, 0x200u + w);
                assert_int_equal(g.tx[4u + w].id, 0x210u + w);
            }
            assert_int_equal(g.tx[8].id, 0x220u);
        } else if ((c % 10u) == TFM_APP_VSE_SLOT) {
            assert_int_equal(g.ntx, TFM_APP_VSE_FRAMES);
            for (uint32_t w = 0; w < 4; w++) {
                assert_int_equal(g.tx[w].id, 0x230u + w);
            }
            assert_int_equal(g.tx[4].id, 0x240u);
        } else if (slot >= TFM_APP_HEALTH_SLOT && slot < TFM_APP_HEALTH_SLOT + TFM_APP_HEALTH_FRAMES) {
            assert_int_equal(g.ntx, 1);
            assert_int_equal(g.tx[0].id, 0x300u + (slot - TFM_APP_HEALTH_SLOT));
        } else {
            assert_int_equal(g.ntx, 0);
        }
    }
    for (uint32_t i = TFM_CAN_FORCES_FL_INDEX; i < TFM_CAN_HEALTH_INDEX; i++) {
        assert_int_equal(g.seen[i], 100); /* 1000 cycles / 10 */
    }
    for (uint32_t i = TFM_CAN_HEALTH_INDEX; i < TFM_CAN_MESSAGE_COUNT; i++) {
        /* 1000 cycles / 100; TFM_HealthSecurity only with SecOC on (test_tfm_app_security.c) */
        assert_int_equal(g.seen[i], (i == TFM_CAN_HEALTH_SECURITY_INDEX) ? 0 : 10);
    }
    /* the DBC periods agree */
    assert_int_equal(tfm_can_messages[TFM_CAN_FORCES_FL_INDEX].cycle_time_ms, TFM_APP_OUTPUT_PERIOD_CYCLES);
    assert_int_equal(tfm_can_messages[TFM_CAN_HEALTH_INDEX].cycle_time_ms, TFM_APP_HEALTH_PERIOD_CYCLES);
}

/* The schedule does not glitch when the 32-bit cycle count wraps (2^32 is
 * not a multiple of 10 or 100). */
static void schedule_survives_cycle_wrap(void **state)
{
    (void)state;
    fx_init(&g);
    fx_run(&g, 100);                 /* slot counters at 0 again */
    g.app.cycle = 0xFFFFFFFFu - 149u; /* wraps after 150 more cycles */
    uint32_t wheel_rounds = 0, health = 0;
    for (uint32_t k = 0; k < 300u; k++) {
        fx_cycle(&g);
        if ((k % 10u) == 0u) {
            assert_int_equal(g.ntx, TFM_APP_WHEEL_FRAMES);
            wheel_rounds++;
        } else if ((k % 100u) == TFM_APP_HEALTH_SLOT) {
            assert_int_equal(g.ntx, 1);
            assert_int_equal(g.tx[0].id, 0x300u);
            health++;
        }
    }
    assert_int_equal(g.app.cycle, 150u);
    assert_int_equal(wheel_rounds, 30);
    assert_int_equal(health, 3);
}

static void counters_step_by_one_and_crc_valid(void **state)
{
    (void)state;
    fx_init(&g);
    fx_run(&g, 3000); /* 300 frames per 10 ms message: the counter wraps 18 times */
    assert_int_equal(g.crc_errors, 0);
    assert_int_equal(g.counter_errors, 0);
    assert_int_equal(g.seen[TFM_CAN_FORCES_FL_INDEX], 300);
    assert_int_equal(g.last_counter[TFM_CAN_FORCES_FL_INDEX], 299 % 15);
    assert_int_equal(g.last_counter[TFM_CAN_HEALTH_INDEX], 29 % 15);
    /* a corrupted output would be caught by the same check */
    tfm_can_frame_t f = g.last[TFM_CAN_FORCES_FL_INDEX];
    f.data[3] ^= 0x10u;
    assert_false(tfm_can_e2e_crc_ok(tfm_can_messages[TFM_CAN_FORCES_FL_INDEX].data_id, f.data));
}

/* ---- states, timeout, safe values ------------------------------------------------- */

static void forces_valid(const fx_t *x, uint32_t w, uint32_t want_status)
{
    assert_int_equal(sig(x, TFM_CAN_FORCES_FL_INDEX + w, "Status"), want_status);
    assert_int_equal(sig(x, TFM_CAN_LIMITS_FL_INDEX + w, "Status"), want_status);
}

static void forces_safe(const fx_t *x, uint32_t w)
{
    const uint32_t f = TFM_CAN_FORCES_FL_INDEX + w;
    const uint32_t l = TFM_CAN_LIMITS_FL_INDEX + w;
    assert_int_equal(sig(x, f, "Status"), 4); /* SafeValue */
    assert_int_equal(sig(x, f, "Fx"), 0);
    assert_int_equal(sig(x, f, "Fy"), 0);
    assert_int_equal(sig(x, f, "Mz"), 0);
    assert_int_equal(sig(x, f, "Utilization"), 0);
    assert_int_equal(sig(x, l, "Status"), 4);
    assert_int_equal(sig(x, l, "FxMaxBrake"), 0);
    static const char *const drive[4] = {"FxMaxDriveFL", "FxMaxDriveFR", "FxMaxDriveRL", "FxMaxDriveRR"};
    assert_int_equal(sig(x, TFM_CAN_DRIVE_LIMITS_INDEX, drive[w]), 0);
    assert_int_equal(sig(x, TFM_CAN_DRIVE_LIMITS_INDEX, "Status"), 4); /* the worst wheel */
    assert_int_equal(sig(x, l, "FyMax"), 0);
}

static void braking_values(fx_t *x)
{
    stim_manoeuvre(1000u, &x->v); /* braking: non-zero Fx on every wheel */
}

static void state_init_run_degraded_safe(void **state)
{
    (void)state;
    fx_init(&g);
    braking_values(&g);
    /* Init: five of six messages -> Init, outputs safe (Accel missing is not
     * needed by the estimator, but Init waits for every input once) */
    g.inputs_on = 0x37u; /* all but Accel (bit 3) */
    fx_run(&g, 100);
    assert_int_equal(g.app.state, TFM_APP_STATE_INIT);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX, "State"), 0);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX, "TimeoutAccel"), 1);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX, "TimeoutWheelSpeedFront"), 0);
    /* Run */
    g.inputs_on = 0x3Fu;
    fx_run(&g, 100);
    assert_int_equal(g.app.state, TFM_APP_STATE_RUN);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX, "State"), 1);
    for (uint32_t w = 0; w < 4; w++) {
        forces_valid(&g, w, 2);
        assert_true(sig(&g, TFM_CAN_FORCES_FL_INDEX + w, "Fx") < -100); /* braking, > 200 N */
    }
    /* Degraded: the front wheel speeds stop -> FL, FR safe; RL, RR valid */
    g.inputs_on = 0x3Eu;
    fx_run(&g, 100);
    assert_int_equal(g.app.state, TFM_APP_STATE_DEGRADED);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX, "State"), 2);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX, "TimeoutWheelSpeedFront"), 1);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX, "TimeoutWheelSpeedRear"), 0);
    forces_safe(&g, 0);
    forces_safe(&g, 1);
    forces_valid(&g, 2, 2);
    forces_valid(&g, 3, 2);
    /* Safe: everything stops */
    g.inputs_on = 0u;
    fx_run(&g, 100);
    assert_int_equal(g.app.state, TFM_APP_STATE_SAFE);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX, "State"), 3);
    for (uint32_t w = 0; w < 4; w++) {
        forces_safe(&g, w);
    }
    /* every Timeout* flag but that of the optional TFM_RoadMuWheels: never
     * sent here, it is absent, not timed out */
    for (uint32_t i = 0; i <= TFM_CAN_ROAD_MU_WHEELS_RX_SLOT; i++) {
        assert_int_equal(tfm_can_signal_get(g.last[TFM_CAN_HEALTH_INDEX].data,
                                            &tfm_can_health_signals[TFM_CAN_HEALTH_TIMEOUT_WHEEL_SPEED_FRONT_SIGNAL + i]),
                         (i == TFM_CAN_ROAD_MU_WHEELS_INDEX) ? 0 : 1);
    }
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX, "TimeoutRoadMuWheels"), 0);
    /* the front, then all six; nothing for the never sent TFM_RoadMuWheels */
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX + 2u, "Timeouts"), 1 + 6);
    assert_int_equal(g.app.rx.slots[TFM_CAN_ROAD_MU_WHEELS_INDEX].counters.timeouts, 0);
    /* Recovery: inputs return -> first frame only re-synchronises, the second is accepted -> Run */
    g.inputs_on = 0x3Fu;
    fx_run(&g, 30);
    assert_int_equal(g.app.state, TFM_APP_STATE_RUN);
    fx_run_to_forces(&g);
    for (uint32_t w = 0; w < 4; w++) {
        forces_valid(&g, w, 2);
    }
}

static void timeout_within_three_periods_then_safe_value(void **state)
{
    (void)state;
    fx_init(&g);
    braking_values(&g);
    fx_run(&g, 500); /* cycles 0..499; inputs at 0, 10, ..., 490 */
    assert_int_equal(g.app.state, TFM_APP_STATE_RUN);
    g.inputs_on = 0u;    /* the last round was at cycle 490 */
    const uint32_t last = 490u;
    /* HOLD: the last good value is used while age <= 3 periods (30 ms) */
    while (g.app.cycle <= last + 30u) {
        fx_cycle(&g);
        assert_int_equal(tfm_can_rx_invalid_mask(&g.app.rx), NEVER_SENT); /* only the optional, never sent inputs */
        assert_int_equal(tfm_can_rx_fault_mask(&g.app.rx), 0u);      /* ... which is absent, not a fault */
        if (g.ntx == TFM_APP_WHEEL_FRAMES) {
            forces_valid(&g, 0, 2);
        }
    }
    /* cycle last + 31: age 31 ms > 30 ms -> every input timed out */
    assert_int_equal(g.app.cycle, last + 31u);
    fx_cycle(&g);
    assert_int_equal(tfm_can_rx_invalid_mask(&g.app.rx), 0x3FFu);
    assert_int_equal(g.app.state, TFM_APP_STATE_SAFE);
    assert_int_equal(tfm_can_rx_fault_mask(&g.app.rx), 0x3Fu);
    assert_int_equal(g.app.rx.total.timeouts, 6); /* the six; the never sent TFM_RoadMuWheels not counted */
    /* the next 10 ms frames (cycle 530, 3 periods + 1 cycle after the last input
     * was due at 500) carry the safe value: status 4, zero forces */
    fx_run_to_forces(&g);
    assert_int_equal(g.app.cycle - 1u, 530u);
    for (uint32_t w = 0; w < 4; w++) {
        forces_safe(&g, w);
    }
}

static void quality_invalid_makes_that_wheel_safe(void **state)
{
    (void)state;
    fx_init(&g);
    braking_values(&g);
    g.v.qual_omega[2] = 0u; /* RL Invalid */
    g.v.qual_omega[1] = 1u; /* FR Init: not usable either */
    fx_run(&g, 200);
    forces_valid(&g, 0, 2);
    forces_safe(&g, 1);
    forces_safe(&g, 2);
    forces_valid(&g, 3, 2);
    assert_int_equal(g.app.state, TFM_APP_STATE_DEGRADED);
    assert_int_equal(tfm_can_rx_invalid_mask(&g.app.rx), NEVER_SENT); /* only the optional, never sent inputs */
    g.v.qual_omega[1] = 2u; /* Degraded quality is usable */
    g.v.qual_omega[2] = 2u;
    fx_run(&g, 100);
    for (uint32_t w = 0; w < 4; w++) {
        forces_valid(&g, w, 2);
    }
    assert_int_equal(g.app.state, TFM_APP_STATE_RUN);
}


/* ---- per-wheel road friction (TFM_RoadMuWheels) ------------------------------------ */

#define ALL_INPUTS 0x7Fu /* the six inputs + TFM_RoadMuWheels */

/* mu_road_q16 of raw r at 0.002: round(r x 0.002 x 2^16) */
static int32_t mu_wheel_q16(uint32_t raw)
{
    return (int32_t)(((uint64_t)raw * 131072u + 500u) / 1000u);
}

static void split_mu_values(fx_t *x)
{
    braking_values(x);
    x->v.mu = 20u; /* MuRoad 0.20: the vehicle-wide (lowest) value */
    x->v.mu_wheel[0] = 500u; /* FL 1.00 */
    x->v.mu_wheel[1] = 100u; /* FR 0.20 */
    x->v.mu_wheel[2] = 450u; /* RL 0.90 */
    x->v.mu_wheel[3] = 150u; /* RR 0.30 */
}

static void check_mu(const fx_t *x, int32_t fl, int32_t fr, int32_t rl, int32_t rr)
{
    const tfm_est_input_t *in = tfm_app_inputs(&x->app);
    assert_int_equal(in->wheel[0].mu_road_q16, fl);
    assert_int_equal(in->wheel[1].mu_road_q16, fr);
    assert_int_equal(in->wheel[2].mu_road_q16, rl);
    assert_int_equal(in->wheel[3].mu_road_q16, rr);
    for (uint32_t w = 0; w < 4; w++) {
        assert_true((in->wheel[w].valid & (uint32_t)TFM_IN_MU_ROAD) != 0u);
    }
}

static void mu_wheels_map_into_the_estimator_per_wheel(void **state)
{
    (void)state;
    fx_init(&g);
    split_mu_values(&g);
    g.inputs_on = ALL_INPUTS;
    fx_run(&g, 200);
    fx_run_to_forces(&g);
    check_mu(&g, 65536, 13107, 58982, 19661);
    assert_int_equal(mu_wheel_q16(100u), 13107);
    assert_int_equal(mu_wheel_q16(150u), 19661);
    assert_int_equal(g.app.mu_fallback, 0);
    assert_int_equal(g.app.state, TFM_APP_STATE_RUN);
    for (uint32_t w = 0; w < 4; w++) {
        forces_valid(&g, w, 2);
    }
    /* the limits follow each wheel's friction: high side > low side */
    assert_true(sig(&g, TFM_CAN_LIMITS_FL_INDEX, "FxMaxBrake") > 3 * sig(&g, TFM_CAN_LIMITS_FR_INDEX, "FxMaxBrake"));
    assert_true(sig(&g, TFM_CAN_LIMITS_RL_INDEX, "FxMaxBrake") > 2 * sig(&g, TFM_CAN_LIMITS_RR_INDEX, "FxMaxBrake"));
    fx_run(&g, 100); /* a health frame */
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX, "TimeoutRoadMuWheels"), 0);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX, "MuFallback"), 0);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX, "State"), 1);
    /* the extremes of the range: 0 and 2.0 (with plausible neighbours) */
    g.v.mu_wheel[0] = 0u;
    g.v.mu_wheel[1] = 1000u;
    g.v.mu_wheel[2] = 50u;
    g.v.mu_wheel[3] = 950u;
    fx_run(&g, 20);
    check_mu(&g, 0, 131072, mu_wheel_q16(50u), mu_wheel_q16(950u));
}

static void mu_wheels_absent_falls_back_to_mu_road_without_degrading(void **state)
{
    (void)state;
    fx_init(&g);
    split_mu_values(&g); /* TFM_RoadMuWheels not sent (inputs_on = the six) */
    fx_run(&g, 200);
    fx_run_to_forces(&g);
    const int32_t mu_road = 13107; /* 0.20 in Q16.16 (raw 20 x 0.01) */
    check_mu(&g, mu_road, mu_road, mu_road, mu_road);
    assert_int_equal(g.app.mu_fallback, 0x0F);
    assert_int_equal(g.app.mu_degraded, 0);
    assert_int_equal(g.app.state, TFM_APP_STATE_RUN);
    for (uint32_t w = 0; w < 4; w++) {
        forces_valid(&g, w, 2);
    }
    fx_run(&g, 100);
    /* never received: absent, not timed out, not counted; MuFallback says the
     * wheels use MuRoad */
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX, "TimeoutRoadMuWheels"), 0);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX, "MuFallback"), 1);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX, "State"), 1);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX + 2u, "Timeouts"), 0);
    assert_int_equal(g.app.rx.slots[TFM_CAN_ROAD_MU_WHEELS_INDEX].counters.timeouts, 0);
    /* neither source valid: the wheels output their safe value */
    g.v.qual_mu = 0u;
    fx_run(&g, 100);
    fx_run_to_forces(&g);
    for (uint32_t w = 0; w < 4; w++) {
        forces_safe(&g, w);
        assert_int_equal(tfm_app_inputs(&g.app)->wheel[w].valid & (uint32_t)TFM_IN_MU_ROAD, 0u);
    }
    assert_int_equal(g.app.mu_fallback, 0);
}

/* 20 cycles on: the split-mu per-wheel values are used again (no fallback),
 * State Run and every wheel's forces Valid. */
static void expect_per_wheel_mu_back(int after_timeout)
{
    if (after_timeout) {
        /* sync, 10 probation frames (DBC TfmRxProbationFrames), then the commit */
        fx_run(&g, 100);
        check_mu(&g, 29491, 29491, 29491, 29491);
        assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX + 3u, "ProbationMask"), 1 << TFM_CAN_ROAD_MU_WHEELS_RX_SLOT);
        fx_run(&g, 10);
    }
    fx_run(&g, 20);
    fx_run_to_forces(&g);
    check_mu(&g, 65536, 13107, 58982, 19661);
    assert_int_equal(g.app.mu_fallback, 0);
    assert_int_equal(g.app.state, TFM_APP_STATE_RUN);
    for (uint32_t w = 0; w < 4; w++) {
        forces_valid(&g, w, 2);
    }
}

static void mu_wheel_quality_invalid_falls_back_for_that_wheel(void **state)
{
    (void)state;
    fx_init(&g);
    split_mu_values(&g);
    g.inputs_on = ALL_INPUTS;
    g.v.qual_mu_wheel[1] = 0u; /* FR Invalid */
    g.v.qual_mu_wheel[3] = 1u; /* RR Init: not usable either */
    g.v.qual_mu_wheel[2] = 2u; /* RL Degraded: usable */
    fx_run(&g, 200);
    fx_run_to_forces(&g);
    check_mu(&g, 65536, 13107, 58982, 13107);
    assert_int_equal(g.app.mu_fallback, 0x0A);
    assert_int_equal(g.app.mu_degraded, 0x0A);
    forces_valid(&g, 0, 2);
    forces_valid(&g, 1, 3); /* Degraded: per-wheel source lost for this wheel */
    forces_valid(&g, 2, 2);
    forces_valid(&g, 3, 3);
    assert_int_equal(sig(&g, TFM_CAN_DRIVE_LIMITS_INDEX, "Status"), 3);
    assert_int_equal(g.app.state, TFM_APP_STATE_DEGRADED);
    fx_run(&g, 100);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX, "TimeoutRoadMuWheels"), 0);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX, "MuFallback"), 1);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX, "State"), 2);
    /* qualities back to Valid -> per-wheel values again, Run */
    g.v.qual_mu_wheel[1] = 3u;
    g.v.qual_mu_wheel[3] = 3u;
    expect_per_wheel_mu_back(0);
}

static void mu_wheels_timeout_falls_back_within_three_periods(void **state)
{
    (void)state;
    fx_init(&g);
    split_mu_values(&g);
    g.v.mu = 45u; /* MuRoad 0.45 */
    g.inputs_on = ALL_INPUTS;
    fx_run(&g, 500); /* rounds at 0, 10, ..., 490 */
    check_mu(&g, 65536, 13107, 58982, 19661);
    g.inputs_on = 0x3Fu; /* TFM_RoadMuWheels stops; its last frame at cycle 490 */
    const uint32_t last = 490u;
    while (g.app.cycle <= last + 30u) { /* HOLD: the last good per-wheel values */
        fx_cycle(&g);
        assert_int_equal(tfm_can_rx_invalid_mask(&g.app.rx), TORQUE_INPUTS);
        check_mu(&g, 65536, 13107, 58982, 19661);
    }
    fx_cycle(&g); /* cycle last + 31: timed out -> MuRoad for every wheel */
    assert_int_equal(tfm_can_rx_invalid_mask(&g.app.rx), 0x40u | TORQUE_INPUTS);
    const int32_t mu_road = 29491; /* 0.45 x 2^16 = 29491.2 */
    check_mu(&g, mu_road, mu_road, mu_road, mu_road);
    assert_int_equal(g.app.mu_fallback, 0x0F);
    assert_int_equal(g.app.mu_degraded, 0x0F);
    assert_int_equal(g.app.state, TFM_APP_STATE_DEGRADED);
    fx_run_to_forces(&g);
    for (uint32_t w = 0; w < 4; w++) {
        forces_valid(&g, w, 3); /* Degraded, not safe: the fallback is a valid friction */
        assert_true(sig(&g, TFM_CAN_FORCES_FL_INDEX + w, "Fx") < -100);
    }
    fx_run(&g, 100);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX, "TimeoutRoadMuWheels"), 1);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX, "MuFallback"), 1);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX, "State"), 2);
    assert_int_equal(g.app.rx.slots[TFM_CAN_ROAD_MU_WHEELS_INDEX].counters.timeouts, 1);
    /* the message returns: the first frame re-synchronises, the second is
     * committed -> per-wheel values, Run, Status Valid */
    g.inputs_on = ALL_INPUTS;
    expect_per_wheel_mu_back(1);
}

static void mu_wheels_e2e_faults_refused_then_tripped(void **state)
{
    (void)state;
    fx_init(&g);
    split_mu_values(&g);
    g.inputs_on = ALL_INPUTS;
    fx_run(&g, 201); /* round at 200 processed */
    check_mu(&g, 65536, 13107, 58982, 19661);
    const uint32_t i = TFM_CAN_ROAD_MU_WHEELS_INDEX;
    stim_values_t bad = g.v;
    bad.mu_wheel[0] = 50u; /* 0.1: must never reach the estimator */
    const uint32_t last = g.app.rx.slots[i].e2e.counter;
    stim_t s = g.stim;
    /* bad CRC */
    s.counter[i] = (uint8_t)((last + 1u) % TFM_CAN_E2E_COUNTER_MOD);
    tfm_can_frame_t f = stim_frame(&s, i, &bad);
    f.data[0] ^= 0x80u;
    assert_int_equal(tfm_app_receive(&g.app, &f), TFM_CAN_RX_REJECT_CRC);
    /* the data id of another message (masquerade: TFM_RoadTire's protection) */
    s.counter[i] = (uint8_t)((last + 1u) % TFM_CAN_E2E_COUNTER_MOD);
    f = stim_frame(&s, i, &bad);
    f.data[0] = tfm_can_e2e_crc(TFM_CAN_ROAD_TIRE_DATA_ID, f.data);
    assert_int_equal(tfm_app_receive(&g.app, &f), TFM_CAN_RX_REJECT_CRC);
    /* repeated counter */
    s.counter[i] = (uint8_t)last;
    f = stim_frame(&s, i, &bad);
    assert_int_equal(tfm_app_receive(&g.app, &f), TFM_CAN_RX_REJECT_REPEATED);
    /* tripped after 3 refusals (score 3): fallback to MuRoad at the next cycle */
    assert_int_equal(g.app.rx.slots[i].tripped, 1);
    fx_cycle(&g);
    check_mu(&g, 13107, 13107, 13107, 13107);
    assert_int_equal(g.app.mu_degraded, 0x0F);
    /* out of range (raw 1001 > 2.0) with a good CRC and the next counter,
     * in the next round's cycle (earlier it would be refused as too fast) */
    while ((g.app.cycle % 10u) != 0u) {
        (void)tfm_app_cycle(&g.app, g.tx);
    }
    bad.mu_wheel[0] = 1001u;
    s.counter[i] = (uint8_t)((g.app.rx.slots[i].e2e.counter + 1u) % TFM_CAN_E2E_COUNTER_MOD);
    f = stim_frame(&s, i, &bad);
    assert_int_equal(tfm_app_receive(&g.app, &f), TFM_CAN_RX_REJECT_RANGE);
    /* wrong length */
    f = stim_frame(&s, i, &g.v);
    f.len = 7u;
    assert_int_equal(tfm_app_receive(&g.app, &f), TFM_CAN_RX_REJECT_DLC);
    assert_int_equal(g.app.rx.slots[i].counters.crc, 2);
    assert_int_equal(g.app.rx.slots[i].counters.repeated, 1);
    assert_int_equal(g.app.rx.slots[i].counters.range, 1);
    assert_int_equal(g.app.rx.slots[i].counters.dlc, 1);
    assert_int_equal(g.app.rx.total.crc, 2);
    /* no refused frame was committed: the slot still holds the round of cycle 200 */
    tfm_can_road_mu_wheels_t mw;
    assert_int_equal(tfm_can_road_mu_wheels_unpack(&mw, g.app.rx.slots[i].data, 8u), 0);
    assert_int_equal(mw.mu_fl, 500);
    /* good frames untrip it (score back to 0) and the per-wheel values return */
    (void)tfm_app_cycle(&g.app, g.tx);
    g.stim.counter[i] = (uint8_t)((g.app.rx.slots[i].e2e.counter + 1u) % TFM_CAN_E2E_COUNTER_MOD);
    fx_run(&g, 100);
    fx_run_to_forces(&g);
    assert_int_equal(g.app.rx.slots[i].tripped, 0);
    check_mu(&g, 65536, 13107, 58982, 19661);
    fx_run(&g, 100);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX + 2u, "CrcErrors"), 2);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX + 2u, "CounterErrors"), 1);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX + 2u, "RangeErrors"), 1);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX + 2u, "DlcErrors"), 1);
    /* the one trip (after the three refusals) is published */
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX + 2u, "Trips"), 1);
}

/* ---- refused frames -------------------------------------------------------------- */

static void bad_crc_and_counter_refused_and_counted(void **state)
{
    (void)state;
    fx_init(&g);
    braking_values(&g);
    fx_run(&g, 201); /* cycles 0..200; round at 200 processed */
    const int32_t omega0 = tfm_app_inputs(&g.app)->wheel[0].omega_q16;
    assert_int_equal(g.app.rx.total.crc, 0);
    uint8_t good[8];
    memcpy(good, g.app.rx.slots[0].data, 8);

    /* every refused frame carries omega 1 rad/s: the inputs must not change */
    stim_values_t bad = g.v;
    bad.omega[0] = 100;
    const uint32_t last = g.app.rx.slots[0].e2e.counter; /* of the round at cycle 200 */
    stim_t s = g.stim;
    /* bad CRC: the next counter, one CRC bit flipped */
    s.counter[0] = (uint8_t)((last + 1u) % TFM_CAN_E2E_COUNTER_MOD);
    tfm_can_frame_t f = stim_frame(&s, TFM_CAN_WHEEL_SPEED_FRONT_INDEX, &bad);
    f.data[0] ^= 0x01u;
    assert_int_equal(tfm_app_receive(&g.app, &f), TFM_CAN_RX_REJECT_CRC);
    /* repeated counter: the last accepted counter again (valid CRC) */
    s.counter[0] = (uint8_t)last;
    f = stim_frame(&s, TFM_CAN_WHEEL_SPEED_FRONT_INDEX, &bad);
    assert_int_equal(tfm_app_receive(&g.app, &f), TFM_CAN_RX_REJECT_REPEATED);
    /* counter jump: +5 (more than max delta 2) -> refused, reference resynchronised */
    s.counter[0] = (uint8_t)((last + 5u) % TFM_CAN_E2E_COUNTER_MOD);
    f = stim_frame(&s, TFM_CAN_WHEEL_SPEED_FRONT_INDEX, &bad);
    assert_int_equal(tfm_app_receive(&g.app, &f), TFM_CAN_RX_REJECT_JUMP);
    /* wrong length (rear wheel speeds, 7 bytes) */
    stim_t s2 = g.stim;
    f = stim_frame(&s2, TFM_CAN_WHEEL_SPEED_REAR_INDEX, &g.v);
    f.len = 7u;
    assert_int_equal(tfm_app_receive(&g.app, &f), TFM_CAN_RX_REJECT_DLC);
    /* none of them touched the last good payload */
    assert_memory_equal(g.app.rx.slots[0].data, good, 8);
    assert_true(omega0 > 0);
    fx_cycle(&g); /* cycle 201: three rejects tripped the front slot (score 3) */
    assert_int_equal(tfm_can_rx_invalid_mask(&g.app.rx), 0x01u | NEVER_SENT); /* + the never sent optional inputs */
    assert_int_equal(tfm_app_inputs(&g.app)->wheel[0].valid & TFM_IN_OMEGA, 0u);
    assert_int_equal(g.app.state, TFM_APP_STATE_DEGRADED);
    /* the stimulus continues from the resynchronised reference (last + 5);
     * the slot stays tripped until three accepted frames bring the score to 0 */
    g.stim.counter[0] = (uint8_t)((last + 6u) % TFM_CAN_E2E_COUNTER_MOD);
    fx_run_to_forces(&g); /* cycle 210: one accepted, score 2 */
    forces_safe(&g, 0);
    forces_safe(&g, 1);
    forces_valid(&g, 2, 2);

    while ((g.app.cycle % 100u) != 0u) {
        fx_cycle(&g);
    }
    fx_run(&g, 100); /* a full health round */
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX + 2u, "CrcErrors"), 1);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX + 2u, "CounterErrors"), 2);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX + 2u, "DlcErrors"), 1);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX + 2u, "Timeouts"), 0); /* the never sent TFM_RoadMuWheels is not counted */
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX + 2u, "RangeErrors"), 0);
    /* TFM_HealthFaults Trips: the front slot tripped once */
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX + 2u, "Trips"), 1);
    assert_int_equal(g.app.rx.total.trips, 1);
    /* three accepted frames brought the score back to 0: untripped */
    assert_int_equal(g.app.state, TFM_APP_STATE_RUN);
    /* Trips saturates at its DBC maximum (15) */
    g.app.rx.total.trips = 40u;
    fx_run(&g, 100);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX + 2u, "Trips"), 15);
    g.app.rx.total.trips = 15u;
    fx_run(&g, 100);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX + 2u, "Trips"), 15);
    g.app.rx.total.trips = 1u;

    /* a range error: omega 400 rad/s (raw 40000 > 30000) */
    stim_values_t r = g.v;
    r.omega[0] = (int16_t)32000;
    tfm_can_frame_t rf = stim_frame(&g.stim, TFM_CAN_WHEEL_SPEED_FRONT_INDEX, &r);
    assert_int_equal(tfm_app_receive(&g.app, &rf), TFM_CAN_RX_REJECT_RANGE);
    assert_int_equal(g.app.rx.total.range, 1);
}


/* ---- the vehicle-state estimators' sources (tfm_app.h "Sources") ------------------ */

#define ALL_TEN ((1u << TFM_CAN_RX_INPUT_COUNT) - 1u)

/* Steady cruise (the stimulus's default values are a consistent straight run
 * at 25 m/s) with the torque-balance inputs, the estimators on. */
static void fx_init_vse(fx_t *x)
{
    g_vse_enable = 1u;
    fx_init(x);
    g_vse_enable = 0u;
    for (uint32_t w = 0; w < 4; w++) {
        x->v.brake[w] = 0u;
    }
    x->v.qual_brake = 3u;
    x->v.mc = 0u;
    x->v.qual_mc = 3u;
    x->v.drive[0] = 200; /* 100 N m at the front wheels */
    x->v.drive[1] = 0;
    x->v.qual_drive = 3u;
    x->inputs_on = ALL_TEN & ~(1u << TFM_CAN_ROAD_MU_WHEELS_RX_SLOT);
}

/* The bus of a real car: no loads, no friction, no speeds of the sender. */
static void withdraw_hints(fx_t *x)
{
    x->inputs_on &= ~(1u << TFM_CAN_WHEEL_LOADS_RX_SLOT);
    x->v.qual_mu = 0u;
    x->v.mu = 0u;
    x->v.qual_vy = 0u;
    x->v.vy = 0;
    x->v.vx_unavailable = 1u;
    x->v.vx = 0;
}

static void estimated_sources_fill_what_the_bus_lacks(void **state)
{
    (void)state;
    fx_init_vse(&g);
    withdraw_hints(&g);
    fx_run(&g, 300);
    fx_run_to_forces(&g);
    assert_int_equal(g.app.state, TFM_APP_STATE_RUN);
    for (uint32_t w = 0; w < 4; w++) {
        /* no valid external value, yet every wheel estimates: Valid, or
         * Degraded where mu_hat is off the table (TABLE_EDGE) */
        const int64_t st = sig(&g, TFM_CAN_FORCES_FL_INDEX + w, "Status");
        assert_true(st == 2 || st == 3);
    }
    const tfm_est_input_t *in = tfm_app_inputs(&g.app);
    const tfm_vse_output_t *vo = tfm_app_vse_outputs(&g.app);
    assert_int_equal(g.app.vx_estimated, 1);
    assert_int_equal(g.app.vy_estimated, 1);
    assert_int_equal(g.app.mu_estimated, 0x0F);
    assert_int_equal(g.app.fz_estimated, 0x0F);
    assert_int_equal(in->vehicle_vx_q16, vo->v_ref_q16);
    assert_int_equal(in->vehicle_vy_q16, vo->vy_q16);
    assert_true(abs(vo->v_ref_q16 - 25 * 65536) < 65536 / 2); /* 81.70 rad/s x the table's radius */
    for (uint32_t w = 0; w < 4; w++) {
        assert_int_equal(in->wheel[w].fz_q12, vo->wheel[w].fz_q12);
        /* confidence below 0.5: mu_init + (mu_hat - mu_init) conf / 0.5 */
        const int32_t wgt = tfm_min_s32(tfm_mul_q16(vo->wheel[w].mu_conf_q16, 131072), 65536);
        assert_int_equal(in->wheel[w].mu_road_q16,
                         65536 + tfm_mul_q16(vo->wheel[w].mu_hat_q16 - 65536, wgt));
        assert_true((in->wheel[w].valid & ((uint32_t)TFM_IN_FZ | (uint32_t)TFM_IN_MU_ROAD)) ==
                    ((uint32_t)TFM_IN_FZ | (uint32_t)TFM_IN_MU_ROAD));
    }
    /* the static loads on the C-segment car: 1450 kg x g x 1.55 / 2.65 / 2 front */
    assert_true(abs(vo->wheel[0].fz_q12 / 4096 - 4159) <= 2);
    /* the drive torque of the front axle split over its wheels, 50 N m each */
    assert_int_equal(tfm_app_vse_inputs(&g.app)->drive_nm_q12[0], 50 * 4096);
    assert_int_equal(tfm_app_vse_inputs(&g.app)->drive_nm_q12[2], 0);
    /* the frames */
    fx_run(&g, 100);
    assert_int_equal(sig(&g, TFM_CAN_VEHICLE_STATE_INDEX, "Status"), 2);
    assert_int_equal(sig(&g, TFM_CAN_VEHICLE_STATE_INDEX, "VxSource"), 0);
    assert_int_equal(sig(&g, TFM_CAN_VEHICLE_STATE_INDEX, "VySource"), 0);
    assert_true(llabs(sig(&g, TFM_CAN_VEHICLE_STATE_INDEX, "VRef") - 2500) < 50);
    for (uint32_t w = 0; w < 4; w++) {
        assert_int_equal(sig(&g, TFM_CAN_WHEEL_STATE_FL_INDEX + w, "SpeedFault"), 0);
        assert_true(sig(&g, TFM_CAN_WHEEL_STATE_FL_INDEX + w, "MuSource") >= 1); /* Estimated or Held */
        assert_true(llabs(sig(&g, TFM_CAN_WHEEL_STATE_FL_INDEX + w, "FzEst") * 5 - vo->wheel[w].fz_q12 / 4096) <= 5);
    }
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_VSE_INDEX, "MuEstimated"), 15);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_VSE_INDEX, "VxEstimated"), 1);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_VSE_INDEX, "VyEstimated"), 1);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_VSE_INDEX, "LoadsEstimated"), 1);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_VSE_INDEX, "VseDisabled"), 0);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_VSE_INDEX, "SpeedFaults"), 0);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_VSE_INDEX, "TimeoutBrakePressure"), 0);
    /* the torque inputs stop: they time out like any input received once,
     * and tfm_vse gets no ax (no bias learning without brake / drive torque) */
    assert_true((tfm_app_vse_inputs(&g.app)->valid & TFM_VSE_IN_AX) != 0u);
    g.inputs_on &= ~TORQUE_INPUTS;
    fx_run(&g, 100);
    assert_int_equal(tfm_app_vse_inputs(&g.app)->valid & TFM_VSE_IN_AX, 0u);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_VSE_INDEX, "NoAx"), 1);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_VSE_INDEX, "TimeoutBrakePressure"), 1);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_VSE_INDEX, "TimeoutBrakeMaster"), 1);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_VSE_INDEX, "TimeoutDriveTorque"), 1);
    assert_int_equal(g.app.state, TFM_APP_STATE_DEGRADED);
}

static void external_hints_take_precedence(void **state)
{
    (void)state;
    fx_init_vse(&g);
    fx_run(&g, 300);
    fx_run_to_forces(&g);
    const tfm_est_input_t *in = tfm_app_inputs(&g.app);
    assert_int_equal(g.app.vx_estimated, 0);
    assert_int_equal(g.app.vy_estimated, 0);
    assert_int_equal(g.app.mu_estimated, 0);
    assert_int_equal(g.app.fz_estimated, 0); /* the hints are within -50 / +50 % of the model */
    assert_int_equal(in->vehicle_vx_q16, tfm_app_vehicle_motion_vehicle_speed_q16(2500));
    assert_int_equal(in->wheel[0].fz_q12, tfm_app_wheel_loads_fz_fl_q12(800u));
    assert_int_equal(in->wheel[2].fz_q12, tfm_app_wheel_loads_fz_rl_q12(640u));
    assert_int_equal(in->wheel[0].mu_road_q16, 65536); /* MuRoad 1.00 */
    fx_run(&g, 100);
    assert_int_equal(sig(&g, TFM_CAN_WHEEL_STATE_FL_INDEX, "MuSource"), 0);
    assert_int_equal(sig(&g, TFM_CAN_VEHICLE_STATE_INDEX, "VxSource"), 1);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_VSE_INDEX, "LoadsEstimated"), 0);
    assert_int_equal(g.app.state, TFM_APP_STATE_RUN);
    /* an implausible load hint (1000 N on a 4160 N front wheel) is refused per wheel */
    g.v.fz[0] = 200u;
    fx_run(&g, 100);
    assert_true((tfm_app_vse_outputs(&g.app)->wheel[0].status & (uint32_t)TFM_VSE_W_FZ_REJECTED) != 0u);
    assert_int_equal(tfm_app_inputs(&g.app)->wheel[0].fz_q12, tfm_app_vse_outputs(&g.app)->wheel[0].fz_q12);
    assert_true(tfm_app_inputs(&g.app)->wheel[0].fz_q12 > 3000 * 4096);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_VSE_INDEX, "FzRejected"), 1);
    assert_int_equal(g.app.fz_estimated, 0x01);
}

static void estimators_wait_for_every_required_input(void **state)
{
    (void)state;
    fx_init_vse(&g);
    withdraw_hints(&g);
    g.inputs_on &= ~(1u << TFM_CAN_ACCEL_RX_SLOT);
    fx_run(&g, 100);
    assert_int_equal(g.app.state, TFM_APP_STATE_INIT);
    assert_int_equal(g.app.vse_started, 0);
    assert_int_equal(sig(&g, TFM_CAN_VEHICLE_STATE_INDEX, "Status"), 1); /* Init */
    assert_int_equal(sig(&g, TFM_CAN_WHEEL_STATE_FL_INDEX, "Status"), 1);
    forces_safe(&g, 0); /* no speed: nothing estimated yet */
    g.inputs_on |= 1u << TFM_CAN_ACCEL_RX_SLOT;
    fx_run(&g, 100);
    assert_int_equal(g.app.vse_started, 1);
    assert_int_equal(g.app.vse_running, 1);
    assert_int_equal(g.app.state, TFM_APP_STATE_RUN);
    /* a wheel speed invalid: the estimators pause (no dropout latched), the
     * wheels without an external value output their safe value */
    g.v.qual_omega[0] = 0u;
    fx_run(&g, 100);
    assert_int_equal(g.app.vse_running, 0);
    assert_int_equal(sig(&g, TFM_CAN_WHEEL_STATE_FR_INDEX, "Status"), 4);
    assert_int_equal(sig(&g, TFM_CAN_VEHICLE_STATE_INDEX, "Status"), 4);
    forces_safe(&g, 1); /* no vehicle speed without the estimators on this bus */
    g.v.qual_omega[0] = 3u;
    fx_run(&g, 100);
    assert_int_equal(g.app.vse_running, 1);
    for (uint32_t w = 0; w < 4; w++) {
        assert_int_equal(tfm_app_vse_outputs(&g.app)->wheel[w].status & (uint32_t)TFM_VSE_W_SPEED_FAULT, 0u);
        assert_int_equal(sig(&g, TFM_CAN_WHEEL_STATE_FL_INDEX + w, "SpeedFault"), 0);
    }
    assert_int_equal(g.app.state, TFM_APP_STATE_RUN);
}

static void vse_configuration_refused_or_disabled(void **state)
{
    (void)state;
    tfm_blob_t blob;
    assert_int_equal(tfm_blob_validate(tfm_default_calibration, tfm_default_calibration_size, &blob), TFM_BLOB_OK);
    static tfm_app_t app;
    tfm_app_config_t cfg;
    tfm_est_detail_t d;
    tfm_app_default_config(&cfg);
    assert_int_equal(cfg.vse_enable, 1u);
    assert_int_equal(cfg.vse.filter_shift, 3u);
    cfg.differential = 1u;
    assert_int_equal(tfm_app_init(&app, &blob, &cfg, &d), TFM_EST_ERR_CONFIG);
    assert_int_equal(d.field, 20u);
    tfm_app_default_config(&cfg);
    cfg.mu_conf_min_q16 = 65537;
    assert_int_equal(tfm_app_init(&app, &blob, &cfg, &d), TFM_EST_ERR_CONFIG);
    assert_int_equal(d.field, 21u);
    tfm_app_default_config(&cfg);
    cfg.vse_enable = 2u;
    assert_int_equal(tfm_app_init(&app, &blob, &cfg, &d), TFM_EST_ERR_CONFIG);
    assert_int_equal(d.field, 22u);
    tfm_app_default_config(&cfg);
    cfg.vse.mass_kg = 100; /* below 300 kg: tfm_vse field 1 */
    assert_int_equal(tfm_app_init(&app, &blob, &cfg, &d), TFM_EST_ERR_CONFIG);
    assert_int_equal(d.field, 101u);
    assert_int_equal(app.state, TFM_APP_STATE_CALIBRATION_FAULT);
    /* disabled: SafeValue estimates, VseDisabled, the external values only */
    fx_init(&g);
    fx_run(&g, 100);
    assert_int_equal(g.app.vse_ok, 0);
    assert_int_equal(sig(&g, TFM_CAN_WHEEL_STATE_FL_INDEX, "Status"), 4);
    assert_int_equal(sig(&g, TFM_CAN_VEHICLE_STATE_INDEX, "Status"), 4);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_VSE_INDEX, "VseDisabled"), 1);
    assert_int_equal(sig(&g, TFM_CAN_WHEEL_STATE_FL_INDEX, "MuSource"), 0); /* MuRoad, external */
}

static void health_content(void **state)
{
    (void)state;
    fx_init(&g);
    tfm_app_report_timing(&g.app, 123u, 7u);
    tfm_app_report_timing(&g.app, 45u, 300u); /* max step kept, overruns saturate at 255 */
    fx_run(&g, 200);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX, "CycleCount"), 155);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX, "Overruns"), 255);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX, "MaxStepTime"), 123);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX + 1u, "TableStatus"), 1);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX + 1u, "TableCrc"), TFM_DEFAULT_CALIBRATION_CRC);
    const char *id = g.blob.tire_id;
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX + 1u, "TableId"),
                     tfm_crc32((const uint8_t *)id, strlen(id)) & 0xFFFFu);
    assert_string_equal(id, "p205-55r16");
}

static void init_refuses_null(void **state)
{
    (void)state;
    tfm_app_config_t cfg;
    tfm_app_default_config(&cfg);
    assert_int_equal(cfg.estimator.velocity_source, TFM_EST_VEL_VEHICLE);
    assert_int_equal(tfm_app_init(NULL, &g.blob, &cfg, NULL), TFM_EST_ERR_NULL);
    assert_int_equal(tfm_app_init(&g.app, NULL, &cfg, NULL), TFM_EST_ERR_NULL);
    assert_int_equal(tfm_app_init(&g.app, &g.blob, NULL, NULL), TFM_EST_ERR_NULL);
    cfg.estimator.v_low_q16 = 0; /* out of range */
    tfm_blob_t blob;
    assert_int_equal(tfm_blob_validate(tfm_default_calibration, tfm_default_calibration_size, &blob), TFM_BLOB_OK);
    tfm_est_detail_t detail;
    assert_int_equal(tfm_app_init(&g.app, &blob, &cfg, &detail), TFM_EST_ERR_CONFIG);
    assert_int_equal(g.app.state, TFM_APP_STATE_CALIBRATION_FAULT);
}

/* Same inputs -> same outputs, bit for bit (the basis of the host == VM == M4 comparisons). */
static void deterministic(void **state)
{
    (void)state;
    uint32_t crc[2];
    for (int run = 0; run < 2; run++) {
        fx_init(&g);
        uint32_t reg = TFM_CRC32_INIT;
        for (uint32_t c = 0; c < 1000u; c++) {
            stim_manoeuvre(c, &g.v);
            fx_cycle(&g);
            for (uint32_t k = 0; k < g.ntx; k++) {
                reg = tfm_crc32_update(reg, g.tx[k].data, 8u);
            }
        }
        crc[run] = tfm_crc32_final(reg);
    }
    assert_int_equal(crc[0], crc[1]);
}

/* ---- trust: an optional input injected mid-drive (issue 20) ------------------------ */

/* A car that never sends TFM_RoadMuWheels, braking on ice (MuRoad 0.1); a
 * node starts sending it mid-drive with mu 1.0 on every wheel, valid CRC and
 * counter. It is on probation first (ProbationMask), then refused as
 * implausible against MuRoad (MuImplausible): no wheel ever uses it, the
 * limits stay those of ice, State Degraded. */
static void injected_mu_wheels_mid_drive_is_not_believed(void **state)
{
    (void)state;
    fx_init(&g);
    braking_values(&g);
    g.v.mu = 10u; /* MuRoad 0.10: ice */
    for (uint32_t w = 0; w < 4; w++) {
        g.v.mu_wheel[w] = 500u; /* the injected 1.0 */
    }
    fx_run(&g, 500);
    fx_run_to_forces(&g);
    const int64_t slip_ice = sig(&g, TFM_CAN_LIMITS_FL_INDEX, "SlipPeakBrake");
    const int64_t fxmax_ice = sig(&g, TFM_CAN_LIMITS_FL_INDEX, "FxMaxBrake");
    assert_int_equal(g.app.state, TFM_APP_STATE_RUN);
    g.inputs_on = ALL_INPUTS; /* the injection starts */
    fx_run(&g, 100);
    assert_true(g.app.rx.slots[TFM_CAN_ROAD_MU_WHEELS_RX_SLOT].in_probation != 0u);
    assert_int_equal(tfm_can_rx_probation_mask(&g.app.rx), 1u << TFM_CAN_ROAD_MU_WHEELS_RX_SLOT);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX + 3u, "ProbationMask"), 1 << TFM_CAN_ROAD_MU_WHEELS_RX_SLOT);
    for (uint32_t n = 0; n < 1000u; n++) {
        fx_cycle(&g);
        for (uint32_t w = 0; w < 4; w++) {
            assert_int_equal(tfm_app_inputs(&g.app)->wheel[w].mu_road_q16, 6554); /* 0.1: MuRoad, always */
        }
    }
    assert_int_equal(g.app.mu_implausible, 1);
    assert_int_equal(g.app.mu_fallback, 0x0F);
    assert_int_equal(g.app.state, TFM_APP_STATE_DEGRADED);
    fx_run_to_forces(&g);
    assert_int_equal(sig(&g, TFM_CAN_LIMITS_FL_INDEX, "SlipPeakBrake"), slip_ice);
    assert_int_equal(sig(&g, TFM_CAN_LIMITS_FL_INDEX, "FxMaxBrake"), fxmax_ice);
    fx_run(&g, 100);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX + 3u, "MuImplausible"), 1);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX + 3u, "ProbationMask"), 0);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX, "State"), 2);
    /* plausible per-wheel values (one wheel path on 0.1, the other on 0.3,
     * MuRoad 0.1 the lowest) are used */
    g.v.mu_wheel[0] = g.v.mu_wheel[2] = 50u;
    g.v.mu_wheel[1] = g.v.mu_wheel[3] = 150u;
    fx_run(&g, 20);
    assert_int_equal(g.app.mu_implausible, 0);
    assert_int_equal(tfm_app_inputs(&g.app)->wheel[1].mu_road_q16, 19661);
    /* a front wheel 0.4 away from its rear wheel: the road while the car
     * moves less than one wheelbase + 1 m (2.7 + 1 m at 21 m/s: 176 ms; the
     * front wheels reach a change of surface before the rear ones), then
     * implausible; agreeing again clears it, and a new difference has its
     * transit again */
    g.v.mu_wheel[1] = 350u;
    fx_run(&g, 150);
    assert_int_equal(g.app.mu_implausible, 0);
    assert_int_equal(tfm_app_inputs(&g.app)->wheel[1].mu_road_q16, 45875); /* 0.7: its own */
    assert_true(g.app.mu_transit_q16[1] > 140 * 1376 && g.app.mu_transit_q16[1] < 151 * 1377);
    assert_int_equal(g.app.mu_transit_q16[0], 0);
    fx_run(&g, 40);
    assert_int_equal(g.app.mu_implausible, 1);
    assert_int_equal(tfm_app_inputs(&g.app)->wheel[1].mu_road_q16, 6554); /* MuRoad */
    g.v.mu_wheel[3] = 350u;
    fx_run(&g, 20);
    assert_int_equal(g.app.mu_implausible, 0);
    assert_int_equal(g.app.mu_transit_q16[1], 0);
    g.v.mu_wheel[3] = 150u;
    fx_run(&g, 150);
    assert_int_equal(g.app.mu_implausible, 0);
    fx_run(&g, 40);
    assert_int_equal(g.app.mu_implausible, 1);
}

/* The vehicle speed moved to the time of each axle's wheel speeds: the
 * frames in the bus schedule of a real car (one input message per 1 ms slot:
 * TFM_WheelSpeedFront at cycle % 10 == 0, ...Rear at 1, TFM_VehicleMotion at
 * 2, TFM_Accel at 3, ...), braking at LongAccel -8 m/s^2 with VehicleSpeed
 * 21 m/s.  VehicleSpeed itself is passed as received (through the filter
 * of vehicle_speed_between_its_steps below: the stim's speed stays constant
 * under -8 m/s^2, so it sits at the edge of its band, half a step below);
 * the estimator adds ax (t_axle - t_vx) per axle (axle_dvx_q16), 0 when all
 * arrive in one cycle or LongAccel is not valid. */
static void fx_cycle_scheduled(fx_t *x)
{
    const uint32_t slot = x->app.cycle % 10u;
    if (slot < STIM_ALL_MESSAGES && ((x->inputs_on >> slot) & 1u) != 0u) {
        tfm_can_frame_t f = stim_frame(&x->stim, slot, &x->v);
        tfm_can_rx_result_t r = tfm_app_receive(&x->app, &f);
        assert_true(r == TFM_CAN_RX_ACCEPTED || r == TFM_CAN_RX_SYNC || r == TFM_CAN_RX_PROBATION);
    }
    x->ntx = tfm_app_cycle(&x->app, x->tx);
}

static void assert_axle_offsets(const fx_t *x, int32_t front_q16, int32_t rear_q16)
{
    const tfm_est_input_t *in = tfm_app_inputs(&x->app);
    const int32_t band = (x->v.qual_ax >= 2u && x->v.vx_unavailable == 0u) ? TFM_APP_VX_FILTER_BAND_Q16 : 0;
    assert_int_equal(in->vehicle_vx_q16, 1376256 - band); /* 21 m/s as received, less the band under -8 m/s^2 */
    assert_int_equal(in->axle_dvx_q16[0], front_q16);
    assert_int_equal(in->axle_dvx_q16[1], rear_q16);
}

static void vehicle_speed_is_aligned_with_each_axle(void **state)
{
    (void)state;
    fx_init(&g);
    braking_values(&g);
    fx_run(&g, 300); /* every input once, the same cycle: no difference in time */
    assert_axle_offsets(&g, 0, 0);
    for (uint32_t n = 0; n < 300u; n++) {
        fx_cycle_scheduled(&g);
    }
    while ((g.app.cycle % 10u) != 0u) {
        fx_cycle_scheduled(&g);
    }
    /* -8 m/s^2 x 65536 x dt: 8 ms -4194.304, -1 ms 524.288, 9 ms -4718.592, -2 ms 1048.576 */
    fx_cycle_scheduled(&g); /* the front wheel speeds arrive: 8 ms after VehicleSpeed, the rear 1 ms before */
    assert_axle_offsets(&g, -4194, 524);
    fx_cycle_scheduled(&g); /* the rear ones: 9 ms after VehicleSpeed */
    assert_axle_offsets(&g, -4194, -4719);
    fx_cycle_scheduled(&g); /* VehicleSpeed: 2 ms and 1 ms after the wheel speeds */
    assert_axle_offsets(&g, 1049, 524);
    g.v.qual_ax = 0u; /* LongAccel Invalid: no offset */
    for (uint32_t n = 0; n < 10u; n++) {
        fx_cycle_scheduled(&g);
    }
    assert_int_equal(g.app.cycle % 10u, 3u);
    assert_axle_offsets(&g, 0, 0);
    g.v.qual_ax = 3u;
    g.v.vx_unavailable = 1u; /* no vehicle speed on the bus: the reference speed, never moved */
    for (uint32_t n = 0; n < 10u; n++) {
        fx_cycle_scheduled(&g);
    }
    assert_int_equal(tfm_app_inputs(&g.app)->axle_dvx_q16[0], 0);
    assert_int_equal(tfm_app_inputs(&g.app)->axle_dvx_q16[1], 0);
    g.v.vx_unavailable = 0u; /* and back: moved again */
    for (uint32_t n = 0; n < 10u; n++) {
        fx_cycle_scheduled(&g);
    }
    assert_axle_offsets(&g, 1049, 524);
}

/* VehicleSpeed between its 0.01 m/s steps (tfm_app.c vehicle_speed_filter):
 * a launch at 0.5 m/s^2 from 2.5 m/s (TCS on ice, where a slip step of the
 * signal's resolution is a third of mu Fz), the frames in the bus schedule,
 * VehicleSpeed rounded to 0.01 m/s as a sender does, LongAccel exact: once
 * settled the estimator's speed is within 1.5 mm/s of the true speed at the
 * frame's time where the frames are up to 5 mm/s off; with a LongAccel
 * bias of +1 m/s^2 (or a 10 % grade) it stays within the half step of each
 * frame; with LongAccel invalid the frame's value is taken as it is. */
static double ramp_speed(uint32_t cycle)
{
    return 2.5 + 0.47 * (double)cycle / 1000.0;
}

static void ramp_cycles(fx_t *x, uint32_t n, int16_t ax_raw, double *err_filt, double *err_raw)
{
    *err_filt = 0.0;
    *err_raw = 0.0;
    for (uint32_t k = 0; k < n; k++) {
        const uint32_t c = x->app.cycle;
        x->v.vx = (int16_t)lrint(ramp_speed(c) * 100.0);
        x->v.ax = ax_raw;
        fx_cycle_scheduled(x);
        if ((c % 10u) >= 2u && (c % 10u) < 9u) { /* VehicleMotion of cycle c - c % 10 + 2 in force */
            const uint32_t cf = c - (c % 10u) + 2u;
            const double v_in = tfm_app_inputs(&x->app)->vehicle_vx_q16 / 65536.0;
            *err_filt = fmax(*err_filt, fabs(v_in - ramp_speed(cf)));
            *err_raw = fmax(*err_raw, fabs((double)lrint(ramp_speed(cf) * 100.0) / 100.0 - ramp_speed(cf)));
        }
    }
}

static void vehicle_speed_between_its_steps(void **state)
{
    (void)state;
    fx_init(&g);
    stim_default_values(&g.v);
    g.v.qual_ax = 3u;
    double ef, er;
    ramp_cycles(&g, 500u, 47, &ef, &er);   /* settle: every input received, the filter started */
    ramp_cycles(&g, 1000u, 47, &ef, &er);
    print_message("exact LongAccel: filtered speed within %.4f m/s of the truth, the frames %.4f\n", ef, er);
    assert_true(er > 0.0045);
    assert_true(ef < 0.0015);
    ramp_cycles(&g, 1000u, 147, &ef, &er); /* LongAccel 1 m/s^2 high */
    print_message("LongAccel +1 m/s^2: within %.4f m/s\n", ef);
    assert_true(ef <= er + (TFM_APP_VX_FILTER_BAND_Q16 + 1) / 65536.0); /* the band, and the frame value in Q16.16 */
    assert_true(ef > 0.0015); /* the bias shows, but only within the band */
    g.v.qual_ax = 0u;                      /* LongAccel Invalid: the frames as they are */
    ramp_cycles(&g, 20u, 47, &ef, &er);    /* (the Accel frame that says so arrives) */
    ramp_cycles(&g, 100u, 47, &ef, &er);
    assert_true(fabs(ef - er) <= 1.0 / 65536.0); /* the frame value in Q16.16 */
}

/* A second sender of TFM_WheelLoads 0.3 ms ahead of (here: in the same 1 ms
 * cycle as) every genuine frame: detected, the input INVALID (TimeoutWheelLoads,
 * SecondSenders, SecondSenderMask) within 100 ms. */
/* The attack on input slot `li` with the values `fake`, predicted counters:
 * the input faulted within 100 ms, one second-sender detection; then `keep`
 * more cycles of the attack (the input stays faulted while it lasts). */
static void second_sender_attack(uint32_t li, const stim_values_t *fake, uint32_t keep)
{
    const uint32_t start = g.app.cycle;
    uint32_t faulted = 0u;
    uint32_t after = 0u;
    for (uint32_t n = 0; n < 500u && after <= keep; n++) {
        if ((g.app.cycle % 10u) == 0u) {
            stim_t ahead = g.stim; /* the attacker predicts the counter */
            tfm_can_frame_t f = stim_frame(&ahead, li, fake);
            assert_int_equal(tfm_app_receive(&g.app, &f), TFM_CAN_RX_ACCEPTED);
        }
        fx_cycle_any(&g);
        const uint32_t now = (tfm_can_rx_fault_mask(&g.app.rx) >> li) & 1u;
        assert_true(now >= faulted); /* once faulted, faulted while the attack lasts */
        faulted = now;
        after += faulted;
    }
    assert_int_equal(faulted, 1u);
    assert_true(g.app.cycle - start - keep <= 100u);
    assert_int_equal(g.app.rx.total.second_sender, 1);
}

static void second_sender_escalates_to_a_supervision_fault(void **state)
{
    (void)state;
    fx_init(&g);
    braking_values(&g);
    fx_run(&g, 300);
    assert_int_equal(g.app.state, TFM_APP_STATE_RUN);
    stim_values_t fake = g.v;
    fake.fz[0] = 100u;
    second_sender_attack(TFM_CAN_WHEEL_LOADS_RX_SLOT, &fake, 0u);
    fx_run(&g, 100);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX, "TimeoutWheelLoads"), 1);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX + 3u, "SecondSenders"), 1);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX + 3u, "SecondSenderMask"), 1 << TFM_CAN_WHEEL_LOADS_RX_SLOT);
}

/* The same on the highest rx slot, TFM_DriveTorque (slot 9 of the ten
 * inputs): the 12-bit masks of TFM_HealthTrust cover every input, and the
 * faulted optional input shows in TFM_HealthVse TimeoutDriveTorque. */
static void second_sender_on_the_last_input_slot(void **state)
{
    (void)state;
    assert_true(((1u << TFM_CAN_RX_INPUT_COUNT) - 1u) <= TFM_CAN_HEALTH_TRUST_SECOND_SENDER_MASK_RAW_MAX);
    assert_true(((1u << TFM_CAN_RX_INPUT_COUNT) - 1u) <= TFM_CAN_HEALTH_TRUST_PROBATION_MASK_RAW_MAX);
    fx_init(&g);
    braking_values(&g);
    g.inputs_on |= 1u << TFM_CAN_DRIVE_TORQUE_RX_SLOT;
    fx_run(&g, 300);
    assert_int_equal(g.app.state, TFM_APP_STATE_RUN);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_VSE_INDEX, "TimeoutDriveTorque"), 0);
    stim_values_t fake = g.v;
    fake.drive[0] = 4000;
    /* the attack goes on for 100 cycles: the health frames of them show it */
    second_sender_attack(TFM_CAN_DRIVE_TORQUE_RX_SLOT, &fake, 100u);
    assert_int_equal(g.app.state, TFM_APP_STATE_DEGRADED);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_VSE_INDEX, "TimeoutDriveTorque"), 1);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX + 3u, "SecondSenders"), 1);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX + 3u, "SecondSenderMask"), 1 << TFM_CAN_DRIVE_TORQUE_RX_SLOT);
}

/* ---- docs match behaviour: the start values the DBC comments state ------------------ */

/* The first integer after "starts at" / "Starts at" in a DBC comment. */
static int64_t stated_start(const dbc_file_t *dbc, uint32_t id, const char *signal)
{
    const dbc_message_t *m = dbc_find_message(dbc, id);
    assert_non_null(m);
    const dbc_signal_t *sg = dbc_find_signal(m, signal);
    assert_non_null(sg);
    assert_non_null(sg->comment);
    const char *p = strstr(sg->comment, "starts at ");
    p = (p != NULL) ? p : strstr(sg->comment, "Starts at ");
    assert_non_null(p);
    return strtoll(p + strlen("starts at "), NULL, 10);
}

static void dbc_stated_start_values_match_the_ecu(void **state)
{
    (void)state;
    const char *path = getenv("TFM_DBC");
    dbc_file_t dbc;
    char err[256];
    assert_int_equal(dbc_read_file((path != NULL) ? path : "can/tirefm.dbc", &dbc, err, sizeof err), 0);
    /* a car without TFM_RoadMuWheels, every other input from the start:
     * the values one second after start */
    fx_init(&g);
    braking_values(&g);
    fx_run(&g, 1000);
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX, "TimeoutRoadMuWheels"),
                     stated_start(&dbc, TFM_CAN_HEALTH_FRAME_ID, "TimeoutRoadMuWheels"));
    assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX + 2u, "Timeouts"),
                     stated_start(&dbc, TFM_CAN_HEALTH_FAULTS_FRAME_ID, "Timeouts"));
    static const char *const trust[] = {"SecondSenders", "RateErrors", "StaleErrors", "ProbationMask",
                                        "SecondSenderMask", "MuImplausible"};
    for (size_t k = 0; k < sizeof trust / sizeof trust[0]; k++) {
        assert_int_equal(sig(&g, TFM_CAN_HEALTH_INDEX + 3u, trust[k]),
                         stated_start(&dbc, TFM_CAN_HEALTH_TRUST_FRAME_ID, trust[k]));
    }
    dbc_free(&dbc);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(wheel_families_and_rx_slots),
        cmocka_unit_test(wheel_messages_share_the_fl_layout),
        cmocka_unit_test(input_scales_match_dbc_factors),
        cmocka_unit_test(schedule_forces_every_10_health_every_100),
        cmocka_unit_test(schedule_survives_cycle_wrap),
        cmocka_unit_test(counters_step_by_one_and_crc_valid),
        cmocka_unit_test(state_init_run_degraded_safe),
        cmocka_unit_test(timeout_within_three_periods_then_safe_value),
        cmocka_unit_test(quality_invalid_makes_that_wheel_safe),
        cmocka_unit_test(bad_crc_and_counter_refused_and_counted),
        cmocka_unit_test(mu_wheels_map_into_the_estimator_per_wheel),
        cmocka_unit_test(mu_wheels_absent_falls_back_to_mu_road_without_degrading),
        cmocka_unit_test(mu_wheel_quality_invalid_falls_back_for_that_wheel),
        cmocka_unit_test(mu_wheels_timeout_falls_back_within_three_periods),
        cmocka_unit_test(mu_wheels_e2e_faults_refused_then_tripped),
        cmocka_unit_test(estimated_sources_fill_what_the_bus_lacks),
        cmocka_unit_test(external_hints_take_precedence),
        cmocka_unit_test(estimators_wait_for_every_required_input),
        cmocka_unit_test(vse_configuration_refused_or_disabled),
        cmocka_unit_test(health_content),
        cmocka_unit_test(init_refuses_null),
        cmocka_unit_test(deterministic),
        cmocka_unit_test(injected_mu_wheels_mid_drive_is_not_believed),
        cmocka_unit_test(vehicle_speed_is_aligned_with_each_axle),
        cmocka_unit_test(vehicle_speed_between_its_steps),
        cmocka_unit_test(second_sender_escalates_to_a_supervision_fault),
        cmocka_unit_test(second_sender_on_the_last_input_slot),
        cmocka_unit_test(dbc_stated_start_values_match_the_ecu),
    };
    return cmocka_run_group_tests_name("tfm_app", tests, NULL, NULL);
}
