/**
 * @file tfm_app.c
 * @brief ECU application logic: supervision -> estimator -> output frames.
 *        See tfm_app.h. Integer only; constant work per cycle for a given
 *        schedule slot (which frames are due depends on the cycle count only).
 */
#include "tfm_app.h"

#include <string.h>

#include "tfm_can_e2e.h"
#include "tfm_can_msgs.h"
#include "tfm_crc32.h"
#include "tfm_fixp.h"

/* ---- signal positions in the generated descriptors (DBC order; checked by
 *      tests/firmware/test_tfm_app.c against the names) ---------------------- */
enum { SIG_STATUS = 2 };
enum { FORCES_FX = 3, FORCES_FY = 4, FORCES_MZ = 5, FORCES_UTIL = 6 };
enum { LIMITS_FX_MAX_BRAKE = 3, LIMITS_FY_MAX = 4, LIMITS_SLIP_BRAKE = 5, LIMITS_SLIP_DRIVE = 6, LIMITS_ALPHA = 7 };
enum { DRIVE_FX_MAX0 = 3 }; /* FxMaxDriveFL, FR, RL, RR follow */
enum { HEALTH_STATE = 2, HEALTH_CYCLES = 3, HEALTH_OVERRUNS = 4, HEALTH_MAX_STEP = 5, HEALTH_TIMEOUT0 = 6,
       HEALTH_MU_FALLBACK = 13 };
enum { CALIB_STATUS = 2, CALIB_ID = 3, CALIB_CRC = 4 };
enum { FAULT_CRC = 2, FAULT_COUNTER = 3, FAULT_LOST = 4, FAULT_DLC = 5, FAULT_TIMEOUT = 6, FAULT_RANGE = 7 };

/* Output status values (DBC VAL_ 512 Status). */
enum { OUT_VALID = 2u, OUT_DEGRADED = 3u, OUT_SAFE_VALUE = 4u };
/* Input quality values (DBC VAL_ 160 QualFL...): 2 Degraded and 3 Valid are usable. */
#define QUAL_USABLE_MIN 2u

/* ---- input scale factors: DBC raw LSB -> the estimator's Q formats ---------
 * Each is (DBC factor) x 2^frac, as a Q16.16 multiplier for tfm_mul_q16(raw, k)
 * (= tfm_mul_q(raw, k, 16): the same rounding and saturation, at about a
 * quarter of the general shift's cost on Cortex-M4). */
#define K_OMEGA_Q16      42949673  /* 0.01 rad/s   -> Q16.16: 655.36 in Q16.16 */
#define K_SPEED_Q16      42949673  /* 0.01 m/s     -> Q16.16 */
#define K_YAW_Q16        429497    /* 0.0001 rad/s -> Q16.16: 6.5536 in Q16.16 */
#define K_STEER_Q16      429497    /* 0.0001 rad   -> Q16.16 */
#define K_VY_Q16         4294967   /* 0.001 m/s    -> Q16.16: 65.536 in Q16.16 */
#define K_MU_Q16         42949673  /* 0.01         -> Q16.16 */
#define K_MU_WHEEL_Q16   8589935   /* 0.002        -> Q16.16: 131.072 in Q16.16 */
#define K_FZ_Q12         20480     /* 5 N          -> Q20.12: exact integer multiplier */
#define K_PRESSURE_Q16   32768     /* 0.5 kPa      -> Q16.16: exact integer multiplier */

/* Stack of the 1 kHz path: the input decoding and the frame packing keep
 * their locals in their own frames, popped before / pushed after
 * tfm_est_step, instead of being inlined into tfm_app_cycle's frame (which is
 * live during the whole step). GCC extension; elsewhere a plain function. */
#if defined(__GNUC__)
#define TFM_APP_NOINLINE __attribute__((noinline))
#else
#define TFM_APP_NOINLINE
#endif

static const int32_t POW10[7] = {1, 10, 100, 1000, 10000, 100000, 1000000};

void tfm_app_default_config(tfm_app_config_t *cfg)
{
    (void)memset(cfg, 0, sizeof *cfg);
    tfm_est_default_config(&cfg->estimator);
    cfg->estimator.velocity_source = (uint32_t)TFM_EST_VEL_VEHICLE;
}

static uint16_t tire_id_hash(const char *tire_id)
{
    size_t n = 0u;
    while ((n < TFM_BLOB_TIRE_ID_SIZE) && (tire_id[n] != '\0')) {
        n++;
    }
    return (uint16_t)(tfm_crc32((const uint8_t *)tire_id, n) & 0xFFFFu);
}

tfm_est_status_t tfm_app_init(tfm_app_t *app, const tfm_blob_t *blob,
                              const tfm_app_config_t *cfg, tfm_est_detail_t *detail)
{
    if ((app == NULL) || (blob == NULL) || (cfg == NULL)) {
        return TFM_EST_ERR_NULL;
    }
    (void)memset(app, 0, sizeof *app);
    app->cfg = *cfg;
    app->cfg.estimator.velocity_source = (uint32_t)TFM_EST_VEL_VEHICLE;
    tfm_est_status_t st = tfm_est_init(&app->est, blob, &app->cfg.estimator, detail);
    if (st != TFM_EST_OK) {
        app->state = (uint8_t)TFM_APP_STATE_CALIBRATION_FAULT;
        return st;
    }
    if (tfm_can_rx_init(&app->rx, tfm_can_rx_inputs, TFM_CAN_RX_INPUT_COUNT, 0u) != 0) {
        return TFM_EST_ERR_CONFIG;
    }
    app->table_crc = blob->crc;
    app->table_id = tire_id_hash(blob->tire_id);
    app->state = (uint8_t)TFM_APP_STATE_INIT;
    return TFM_EST_OK;
}

tfm_est_status_t tfm_app_calibrate(tfm_app_t *app, const tfm_blob_t *blob, tfm_est_detail_t *detail)
{
    tfm_est_status_t st = tfm_est_calibrate(&app->est, blob, detail);
    if (st == TFM_EST_OK) {
        app->table_crc = blob->crc;
        app->table_id = tire_id_hash(blob->tire_id);
    }
    return st;
}

static uint32_t now_us(const tfm_app_t *app)
{
    return app->cycle * TFM_APP_CYCLE_US; /* wraps modulo 2^32 by design */
}

tfm_can_rx_result_t tfm_app_receive(tfm_app_t *app, const tfm_can_frame_t *frame)
{
    tfm_can_rx_result_t r = tfm_can_rx_frame(&app->rx, frame, now_us(app));
    if (r == TFM_CAN_RX_ACCEPTED) {
        int32_t index = tfm_can_rx_index(&app->rx, frame->id);
        if (index >= 0) {
            app->seen_inputs |= 1u << (uint32_t)index;
        }
    }
    return r;
}

void tfm_app_report_timing(tfm_app_t *app, uint32_t step_us, uint32_t overruns)
{
    app->max_step_us = (step_us > app->max_step_us) ? step_us : app->max_step_us;
    app->overruns = overruns;
}

const tfm_est_input_t *tfm_app_inputs(const tfm_app_t *app) { return &app->in; }
const tfm_est_output_t *tfm_app_outputs(const tfm_app_t *app) { return &app->out; }

/* bit mask helper: all ones when cond != 0 */
static uint32_t mask_if(uint32_t cond)
{
    return 0u - (uint32_t)(cond != 0u);
}

/* Decode the supervised inputs into the estimator's input struct. */
TFM_APP_NOINLINE static void map_inputs(tfm_app_t *app)
{
    uint8_t payload[8];
    tfm_est_input_t *in = &app->in;
    uint32_t wheel_valid[TFM_EST_WHEELS] = {0u, 0u, 0u, 0u};
    (void)memset(in, 0, sizeof *in);

    /* wheel speeds */
    {
        tfm_can_wheel_speed_front_t f;
        tfm_can_wheel_speed_rear_t r;
        uint32_t ok_f = (uint32_t)(tfm_can_rx_get(&app->rx, TFM_CAN_WHEEL_SPEED_FRONT_INDEX, payload) != TFM_CAN_RX_INVALID);
        (void)memset(&f, 0, sizeof f);
        if (ok_f != 0u) {
            (void)tfm_can_wheel_speed_front_unpack(&f, payload, sizeof payload);
        }
        uint32_t ok_r = (uint32_t)(tfm_can_rx_get(&app->rx, TFM_CAN_WHEEL_SPEED_REAR_INDEX, payload) != TFM_CAN_RX_INVALID);
        (void)memset(&r, 0, sizeof r);
        if (ok_r != 0u) {
            (void)tfm_can_wheel_speed_rear_unpack(&r, payload, sizeof payload);
        }
        const int16_t omega_raw[TFM_EST_WHEELS] = {f.omega_fl, f.omega_fr, r.omega_rl, r.omega_rr};
        const uint32_t qual[TFM_EST_WHEELS] = {f.qual_fl, f.qual_fr, r.qual_rl, r.qual_rr};
        const uint32_t ok[TFM_EST_WHEELS] = {ok_f, ok_f, ok_r, ok_r};
        for (uint32_t w = 0u; w < TFM_EST_WHEELS; w++) {
            in->wheel[w].omega_q16 = tfm_mul_q16((int32_t)omega_raw[w], K_OMEGA_Q16);
            wheel_valid[w] |= (uint32_t)TFM_IN_OMEGA & mask_if(ok[w] & (uint32_t)(qual[w] >= QUAL_USABLE_MIN));
        }
    }
    /* vehicle motion: speed, yaw rate, steer */
    {
        tfm_can_vehicle_motion_t m;
        uint32_t ok = (uint32_t)(tfm_can_rx_get(&app->rx, TFM_CAN_VEHICLE_MOTION_INDEX, payload) != TFM_CAN_RX_INVALID);
        (void)memset(&m, 0, sizeof m);
        if (ok != 0u) {
            (void)tfm_can_vehicle_motion_unpack(&m, payload, sizeof payload);
        }
        const uint32_t motion_ok = ok & (uint32_t)(m.qual_motion >= QUAL_USABLE_MIN);
        const uint32_t steer_ok = ok & (uint32_t)(m.qual_steer >= QUAL_USABLE_MIN);
        in->vehicle_vx_q16 = tfm_mul_q16((int32_t)m.vehicle_speed, K_SPEED_Q16);
        in->yaw_rate_q16 = tfm_mul_q16((int32_t)m.yaw_rate, K_YAW_Q16);
        in->vehicle_valid = ((uint32_t)TFM_IN_VEH_VX | (uint32_t)TFM_IN_YAW_RATE) & mask_if(motion_ok);
        const int32_t steer_q16 = tfm_mul_q16((int32_t)m.steer_angle, K_STEER_Q16);
        for (uint32_t w = 0u; w < TFM_EST_WHEELS; w++) {
            const uint32_t front = (uint32_t)(w < 2u);
            in->wheel[w].steer_q16 = (int32_t)((uint32_t)steer_q16 & mask_if(front));
            /* rear wheels are not steered: their (zero) angle is always valid */
            wheel_valid[w] |= (uint32_t)TFM_IN_STEER & mask_if(steer_ok | (front ^ 1u));
        }
    }
    /* lateral speed of the reference point (TFM_Accel LatSpeed, QualVy) */
    {
        tfm_can_accel_t a;
        uint32_t ok = (uint32_t)(tfm_can_rx_get(&app->rx, TFM_CAN_ACCEL_INDEX, payload) != TFM_CAN_RX_INVALID);
        (void)memset(&a, 0, sizeof a);
        if (ok != 0u) {
            (void)tfm_can_accel_unpack(&a, payload, sizeof payload);
        }
        const uint32_t vy_ok = ok & (uint32_t)(a.qual_vy >= QUAL_USABLE_MIN);
        in->vehicle_vy_q16 = tfm_mul_q16((int32_t)a.lat_speed, K_VY_Q16);
        in->vehicle_valid |= (uint32_t)TFM_IN_VEH_VY & mask_if(vy_ok);
    }
    /* wheel loads */
    {
        tfm_can_wheel_loads_t l;
        uint32_t ok = (uint32_t)(tfm_can_rx_get(&app->rx, TFM_CAN_WHEEL_LOADS_INDEX, payload) != TFM_CAN_RX_INVALID);
        (void)memset(&l, 0, sizeof l);
        if (ok != 0u) {
            (void)tfm_can_wheel_loads_unpack(&l, payload, sizeof payload);
        }
        const uint16_t fz_raw[TFM_EST_WHEELS] = {l.fz_fl, l.fz_fr, l.fz_rl, l.fz_rr};
        const uint32_t load_ok = ok & (uint32_t)(l.qual_load >= QUAL_USABLE_MIN);
        for (uint32_t w = 0u; w < TFM_EST_WHEELS; w++) {
            in->wheel[w].fz_q12 = (int32_t)fz_raw[w] * K_FZ_Q12; /* <= 4000 x 20480, fits */
            wheel_valid[w] |= (uint32_t)TFM_IN_FZ & mask_if(load_ok);
        }
    }
    /* road friction and tire pressures */
    {
        tfm_can_road_tire_t t;
        uint32_t ok = (uint32_t)(tfm_can_rx_get(&app->rx, TFM_CAN_ROAD_TIRE_INDEX, payload) != TFM_CAN_RX_INVALID);
        (void)memset(&t, 0, sizeof t);
        if (ok != 0u) {
            (void)tfm_can_road_tire_unpack(&t, payload, sizeof payload);
        }
        const uint16_t p_raw[TFM_EST_WHEELS] = {t.pressure_fl, t.pressure_fr, t.pressure_rl, t.pressure_rr};
        const uint32_t mu_ok = ok & (uint32_t)(t.qual_mu >= QUAL_USABLE_MIN);
        const uint32_t p_ok = ok & (uint32_t)(t.qual_pressure >= QUAL_USABLE_MIN);
        const int32_t mu_q16 = tfm_mul_q16((int32_t)t.mu_road, K_MU_Q16);

        /* per-wheel road friction (TFM_RoadMuWheels, optional): wheel w uses
         * its own Mu<w> when the message is OK / HOLD and QualMu<w> is Valid
         * or Degraded, else the vehicle-wide MuRoad above (the fallback) */
        tfm_can_road_mu_wheels_t mw;
        const uint32_t ok_w = (uint32_t)(tfm_can_rx_get(&app->rx, TFM_CAN_ROAD_MU_WHEELS_INDEX, payload) != TFM_CAN_RX_INVALID);
        (void)memset(&mw, 0, sizeof mw);
        if (ok_w != 0u) {
            (void)tfm_can_road_mu_wheels_unpack(&mw, payload, sizeof payload);
        }
        const uint16_t muw_raw[TFM_EST_WHEELS] = {mw.mu_fl, mw.mu_fr, mw.mu_rl, mw.mu_rr};
        const uint32_t muw_qual[TFM_EST_WHEELS] = {mw.qual_mu_fl, mw.qual_mu_fr, mw.qual_mu_rl, mw.qual_mu_rr};
        /* once received, losing the per-wheel values degrades the wheels that fall back */
        const uint32_t muw_seen = mask_if(app->seen_inputs & (1u << TFM_CAN_ROAD_MU_WHEELS_INDEX));
        uint32_t fallback = 0u;
        for (uint32_t w = 0u; w < TFM_EST_WHEELS; w++) {
            const uint32_t own = ok_w & (uint32_t)(muw_qual[w] >= QUAL_USABLE_MIN);
            const uint32_t own_mask = mask_if(own);
            const int32_t muw_q16 = tfm_mul_q16((int32_t)muw_raw[w], K_MU_WHEEL_Q16); /* <= 1000 -> 2.0 */
            in->wheel[w].mu_road_q16 = (int32_t)(((uint32_t)muw_q16 & own_mask) | ((uint32_t)mu_q16 & ~own_mask));
            in->wheel[w].pressure_q16 = (int32_t)p_raw[w] * K_PRESSURE_Q16; /* <= 1000 x 32768 */
            wheel_valid[w] |= ((uint32_t)TFM_IN_MU_ROAD & mask_if(own | mu_ok)) |
                              ((uint32_t)TFM_IN_PRESSURE & mask_if(p_ok));
            fallback |= ((own ^ 1u) & mu_ok) << w;
        }
        app->mu_fallback = (uint8_t)fallback;
        app->mu_degraded = (uint8_t)(fallback & muw_seen);
    }
    for (uint32_t w = 0u; w < TFM_EST_WHEELS; w++) {
        in->wheel[w].camber_q16 = app->cfg.camber_q16[w];
        in->wheel[w].valid = wheel_valid[w] | (uint32_t)TFM_IN_CAMBER;
    }
}

/* ---- output frames ---------------------------------------------------------- */

static int64_t clamp_raw(const tfm_can_signal_t *sig, int64_t raw)
{
    return (raw < sig->raw_min) ? sig->raw_min : ((raw > sig->raw_max) ? sig->raw_max : raw);
}

/** Put a raw integer value (clamped to the signal's range). */
static void put_raw(uint8_t *data, const tfm_can_signal_t *sig, int64_t raw)
{
    tfm_can_signal_put(data, sig, clamp_raw(sig, raw));
}

static void begin_frame(tfm_can_frame_t *fr, const tfm_can_message_t *msg)
{
    (void)memset(fr, 0, sizeof *fr);
    fr->id = msg->frame_id;
    fr->len = msg->length;
}

static void end_frame(tfm_app_t *app, tfm_can_frame_t *fr, const tfm_can_message_t *msg, uint32_t counter_slot)
{
    tfm_can_e2e_protect(fr->data, msg->data_id, app->tx_counter[counter_slot]);
    app->tx_counter[counter_slot] = (uint8_t)((app->tx_counter[counter_slot] + 1u) % TFM_CAN_E2E_COUNTER_MOD);
}

/* mu_degraded: the wheel uses the MuRoad fallback after TFM_RoadMuWheels was received */
static uint32_t wheel_status(const tfm_est_wheel_output_t *o, uint32_t mu_degraded)
{
    const uint32_t invalid = (uint32_t)((o->status & (uint32_t)TFM_ST_INPUT_INVALID) != 0u);
    const uint32_t degraded = (uint32_t)((o->status & ((uint32_t)TFM_ST_INPUT_CLAMPED | (uint32_t)TFM_ST_TABLE_EDGE)) != 0u) |
                              (mu_degraded & 1u);
    return (invalid != 0u) ? OUT_SAFE_VALUE : ((degraded != 0u) ? OUT_DEGRADED : OUT_VALID);
}

/** x (Q with frac_bits <= 16) in the signal's physical units (x 10^phys_exp,
 *  rounded): the input of its generated _encode. */
static int32_t phys_fixed(const tfm_can_signal_t *sig, int32_t x, uint32_t frac_bits)
{
    /* round(x 10^e / 2^frac) = round(x (10^e 2^(16 - frac)) / 2^16) for
     * frac <= 16 (the same integer product, rounded at the same bit): one
     * tfm_mul_q16 (10^e 2^4 <= 1.6e7 fits int32) instead of the general shift */
    return tfm_mul_q16(x, POW10[sig->phys_exp] * (int32_t)(1u << (16u - frac_bits)));
}

/* The wheel frames are encoded by the generated per-signal encoders (the DBC
 * constants folded: clamp, rounded division by a constant) and packed by the
 * generated per-message pack.  The four TFM_Forces<W> (TFM_Limits<W>)
 * messages have one signal layout and range (tests/firmware/test_tfm_app.c
 * compares their descriptors field by field), so every wheel uses the FL
 * encoders and pack, with its own frame id.  Status (2..4) and the zeroed
 * Crc8 / AliveCounter are inside their raw ranges; tfm_can_e2e_protect then
 * writes those two. */
TFM_APP_NOINLINE static uint32_t emit_wheel_frames(tfm_app_t *app, tfm_can_frame_t tx[TFM_APP_TX_MAX])
{
    const tfm_can_signal_t *const fs = tfm_can_forces_fl_signals;
    const tfm_can_signal_t *const ls = tfm_can_limits_fl_signals;
    const tfm_can_signal_t *const ds = tfm_can_drive_limits_signals;
    /* driving maxima's status: the worst wheel (numerically largest of
     * Valid 2 < Degraded 3 < SafeValue 4) */
    uint32_t worst = OUT_VALID;
    for (uint32_t w = 0u; w < TFM_EST_WHEELS; w++) {
        const tfm_est_wheel_output_t *o = &app->out.wheel[w];
        const uint32_t st = wheel_status(o, (uint32_t)app->mu_degraded >> w);
        const uint8_t status = (uint8_t)st;
        worst = (st > worst) ? st : worst;

        tfm_can_forces_fl_t fm;
        (void)tfm_can_forces_fl_init(&fm);
        fm.status = status;
        fm.fx = tfm_can_forces_fl_fx_encode(phys_fixed(&fs[FORCES_FX], o->fx_q12, 12u));
        fm.fy = tfm_can_forces_fl_fy_encode(phys_fixed(&fs[FORCES_FY], o->fy_q12, 12u));
        fm.mz = tfm_can_forces_fl_mz_encode(phys_fixed(&fs[FORCES_MZ], o->mz_q12, 12u));
        fm.utilization = tfm_can_forces_fl_utilization_encode(
            phys_fixed(&fs[FORCES_UTIL], o->utilization_q16, 16u));
        const tfm_can_message_t *fmsg = &tfm_can_messages[TFM_CAN_FORCES_FL_INDEX + w];
        tfm_can_frame_t *f = &tx[w];
        begin_frame(f, fmsg);
        (void)tfm_can_forces_fl_pack(f->data, &fm, sizeof f->data);
        end_frame(app, f, fmsg, w);

        tfm_can_limits_fl_t lm;
        (void)tfm_can_limits_fl_init(&lm);
        lm.status = status;
        lm.fx_max_brake = tfm_can_limits_fl_fx_max_brake_encode(
            phys_fixed(&ls[LIMITS_FX_MAX_BRAKE], o->fx_max_brake_q12, 12u));
        lm.fy_max = tfm_can_limits_fl_fy_max_encode(phys_fixed(&ls[LIMITS_FY_MAX], o->fy_max_q12, 12u));
        lm.slip_peak_brake = tfm_can_limits_fl_slip_peak_brake_encode(
            phys_fixed(&ls[LIMITS_SLIP_BRAKE], tfm_sat_abs_s32(o->slip_ratio_peak_brake_q16), 16u));
        lm.slip_peak_drive = tfm_can_limits_fl_slip_peak_drive_encode(
            phys_fixed(&ls[LIMITS_SLIP_DRIVE], o->slip_ratio_peak_drive_q16, 16u));
        lm.alpha_peak = tfm_can_limits_fl_alpha_peak_encode(
            phys_fixed(&ls[LIMITS_ALPHA], o->slip_angle_peak_q16, 16u));
        const tfm_can_message_t *lmsg = &tfm_can_messages[TFM_CAN_LIMITS_FL_INDEX + w];
        tfm_can_frame_t *l = &tx[TFM_EST_WHEELS + w];
        begin_frame(l, lmsg);
        (void)tfm_can_limits_fl_pack(l->data, &lm, sizeof l->data);
        end_frame(app, l, lmsg, TFM_EST_WHEELS + w);
    }
    /* driving maxima of the four wheels */
    const tfm_est_wheel_output_t *ow = app->out.wheel;
    tfm_can_drive_limits_t dm;
    (void)tfm_can_drive_limits_init(&dm);
    dm.status = (uint8_t)worst;
    dm.fx_max_drive_fl = tfm_can_drive_limits_fx_max_drive_fl_encode(
        phys_fixed(&ds[DRIVE_FX_MAX0], ow[0].fx_max_drive_q12, 12u));
    dm.fx_max_drive_fr = tfm_can_drive_limits_fx_max_drive_fr_encode(
        phys_fixed(&ds[DRIVE_FX_MAX0 + 1], ow[1].fx_max_drive_q12, 12u));
    dm.fx_max_drive_rl = tfm_can_drive_limits_fx_max_drive_rl_encode(
        phys_fixed(&ds[DRIVE_FX_MAX0 + 2], ow[2].fx_max_drive_q12, 12u));
    dm.fx_max_drive_rr = tfm_can_drive_limits_fx_max_drive_rr_encode(
        phys_fixed(&ds[DRIVE_FX_MAX0 + 3], ow[3].fx_max_drive_q12, 12u));
    const tfm_can_message_t *dmsg = &tfm_can_messages[TFM_CAN_DRIVE_LIMITS_INDEX];
    tfm_can_frame_t *d = &tx[2u * TFM_EST_WHEELS];
    begin_frame(d, dmsg);
    (void)tfm_can_drive_limits_pack(d->data, &dm, sizeof d->data);
    end_frame(app, d, dmsg, 2u * TFM_EST_WHEELS);
    return TFM_APP_WHEEL_FRAMES;
}

static uint32_t sat255(uint32_t v)
{
    return (v > 255u) ? 255u : v;
}

TFM_APP_NOINLINE static uint32_t emit_health(tfm_app_t *app, uint32_t which, tfm_can_frame_t tx[TFM_APP_TX_MAX])
{
    const tfm_can_message_t *m = &tfm_can_messages[TFM_CAN_HEALTH_INDEX + which];
    tfm_can_frame_t *f = &tx[0];
    begin_frame(f, m);
    if (which == 0u) {
        /* Timeout* = INVALID, except the optional TFM_RoadMuWheels before it
         * has been received once (absent, not a fault) */
        const uint32_t invalid = tfm_can_rx_fault_mask(&app->rx);
        put_raw(f->data, &m->signals[HEALTH_STATE], (int64_t)app->state);
        put_raw(f->data, &m->signals[HEALTH_CYCLES], (int64_t)(app->cycle & 0xFFFFu));
        put_raw(f->data, &m->signals[HEALTH_OVERRUNS], (int64_t)sat255(app->overruns));
        put_raw(f->data, &m->signals[HEALTH_MAX_STEP], (int64_t)app->max_step_us);
        for (uint32_t i = 0u; i < TFM_CAN_RX_INPUT_COUNT; i++) {
            put_raw(f->data, &m->signals[HEALTH_TIMEOUT0 + (int32_t)i], (int64_t)((invalid >> i) & 1u));
        }
        put_raw(f->data, &m->signals[HEALTH_MU_FALLBACK], (int64_t)(app->mu_fallback != 0u));
    } else if (which == 1u) {
        put_raw(f->data, &m->signals[CALIB_STATUS], 1); /* Valid: init refused any other blob */
        put_raw(f->data, &m->signals[CALIB_ID], (int64_t)app->table_id);
        put_raw(f->data, &m->signals[CALIB_CRC], (int64_t)app->table_crc);
    } else {
        const tfm_can_rx_counters_t *c = &app->rx.total;
        put_raw(f->data, &m->signals[FAULT_CRC], (int64_t)sat255(c->crc));
        put_raw(f->data, &m->signals[FAULT_COUNTER], (int64_t)sat255((uint32_t)c->repeated + (uint32_t)c->jumped));
        put_raw(f->data, &m->signals[FAULT_LOST], (int64_t)sat255(c->lost));
        put_raw(f->data, &m->signals[FAULT_DLC], (int64_t)sat255(c->dlc));
        put_raw(f->data, &m->signals[FAULT_TIMEOUT], (int64_t)sat255(c->timeouts));
        put_raw(f->data, &m->signals[FAULT_RANGE], (int64_t)sat255(c->range));
    }
    end_frame(app, f, m, TFM_APP_WHEEL_FRAMES + which);
    return 1u;
}

TFM_APP_NOINLINE static void update_state(tfm_app_t *app)
{
    /* the optional TFM_RoadMuWheels (DBC TfmOptional) neither holds the state
     * in Init nor degrades it until it has been received once: the fault mask
     * leaves it out while it is absent */
    const uint32_t optional = tfm_can_rx_optional_mask(&app->rx);
    const uint32_t required = ((1u << TFM_CAN_RX_INPUT_COUNT) - 1u) & ~optional;
    uint32_t safe_wheels = 0u;
    for (uint32_t w = 0u; w < TFM_EST_WHEELS; w++) {
        safe_wheels += (uint32_t)((app->out.wheel[w].status & (uint32_t)TFM_ST_INPUT_INVALID) != 0u);
    }
    const uint32_t faults = tfm_can_rx_fault_mask(&app->rx);
    uint8_t state = (uint8_t)TFM_APP_STATE_RUN;
    if ((app->seen_inputs & required) != required) {
        state = (uint8_t)TFM_APP_STATE_INIT;
    } else if (safe_wheels == TFM_EST_WHEELS) {
        state = (uint8_t)TFM_APP_STATE_SAFE;
    } else if ((faults != 0u) || (safe_wheels != 0u) || (app->mu_degraded != 0u)) {
        state = (uint8_t)TFM_APP_STATE_DEGRADED;
    } else {
        state = (uint8_t)TFM_APP_STATE_RUN;
    }
    app->state = state;
}

uint32_t tfm_app_cycle(tfm_app_t *app, tfm_can_frame_t tx[TFM_APP_TX_MAX])
{
    tfm_can_rx_tick(&app->rx, now_us(app));
    map_inputs(app);
    tfm_est_step(&app->est, &app->in, &app->out);
    update_state(app);

    uint32_t n = 0u;
    /* the schedule runs on its own modulo-100 counter, so it keeps its 10 ms /
     * 100 ms pattern when the 32-bit cycle count wraps (after 49.7 days) */
    const uint32_t slot100 = app->slot100;
    const uint32_t slot10 = slot100 % TFM_APP_OUTPUT_PERIOD_CYCLES;
    if (slot10 == 0u) {
        n = emit_wheel_frames(app, tx);
    } else if ((slot100 >= TFM_APP_HEALTH_SLOT) && (slot100 < (TFM_APP_HEALTH_SLOT + 3u))) {
        n = emit_health(app, slot100 - TFM_APP_HEALTH_SLOT, tx);
    } else {
        n = 0u;
    }
    app->cycle++;
    app->slot100 = (uint8_t)((slot100 + 1u) % TFM_APP_HEALTH_PERIOD_CYCLES);
    return n;
}
