/**
 * @file tfm_app.c
 * @brief ECU application logic: supervision -> estimator -> output frames.
 *        See tfm_app.h. Integer only; constant work per cycle for a given
 *        schedule slot (which frames are due depends on the cycle count only).
 */
#include "tfm_app.h"

#include <string.h>

#include "tfm_app_signals.h"
#include "tfm_can_e2e.h"
#include "tfm_can_msgs.h"
#include "tfm_crc32.h"
#include "tfm_fixp.h"

/* Output status values (DBC VAL_ 512 Status). */
enum { OUT_INIT = 1u, OUT_VALID = 2u, OUT_DEGRADED = 3u, OUT_SAFE_VALUE = 4u };
/* Input quality values (DBC VAL_ 160 QualFL...): 2 Degraded and 3 Valid are usable. */
#define QUAL_USABLE_MIN 2u

/* The scale factors DBC raw <-> the estimator's Q formats are generated from
 * the DBC (factor and the signal attribute TfmQFormat) by can/dbc2c.py into
 * tfm_app_signals.h: tfm_app_<msg>_<sig>_q<n>(raw) for the inputs,
 * tfm_app_<msg>_<sig>_from_q<n>(q) for the outputs. */

/* Stack of the 1 kHz path: the input decoding and the frame packing keep
 * their locals in their own frames, popped before / pushed after
 * tfm_est_step, instead of being inlined into tfm_app_cycle's frame (which is
 * live during the whole step). GCC extension; elsewhere a plain function. */
#if defined(__GNUC__)
#define TFM_APP_NOINLINE __attribute__((noinline))
#else
#define TFM_APP_NOINLINE
#endif

void tfm_app_default_config(tfm_app_config_t *cfg)
{
    (void)memset(cfg, 0, sizeof *cfg);
    tfm_est_default_config(&cfg->estimator);
    cfg->estimator.velocity_source = (uint32_t)TFM_EST_VEL_VEHICLE;
    tfm_vse_default_config(&cfg->vse);
    /* the wheel speeds arrive every 10 ms (TFM_WheelSpeed*): the dOmega/dt
     * filter of the torque balance at tau = 8 ms smooths the 10 ms steps */
    cfg->vse.filter_shift = 3u;
    cfg->vse_enable = 1u;
    cfg->differential = (uint32_t)TFM_APP_DIFF_OPEN;
    cfg->mu_conf_min_q16 = 32768; /* 0.5 */
}

/* The vehicle-state estimators on blob: 0 running, 1 disabled (the blob lacks
 * their tables), -1 a configuration field out of range (*field). */
static int32_t vse_start(tfm_app_t *app, const tfm_blob_t *blob, uint32_t *field)
{
    uint32_t detail = 0u;
    const tfm_vse_status_t vs = tfm_vse_init(&app->vse, blob, &app->cfg.vse, &detail);
    int32_t rc = 0;
    app->vse_ok = 0u;
    if (vs == TFM_VSE_OK) {
        app->vse_ok = 1u;
    } else if (vs == TFM_VSE_ERR_TABLE) {
        rc = 1;
    } else {
        *field = 100u + detail;
        rc = -1;
    }
    return rc;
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
    uint32_t field = 0u;
    /* 1 / conf_min, Q16.16 (saturated: conf_min 0 weighs mu_hat fully) */
    app->inv_conf_min_q16 = (cfg->mu_conf_min_q16 > 0) ? tfm_div_q16(65536, cfg->mu_conf_min_q16) : INT32_MAX;
    if (cfg->differential != (uint32_t)TFM_APP_DIFF_OPEN) {
        field = 20u;
    } else if ((cfg->mu_conf_min_q16 < 0) || (cfg->mu_conf_min_q16 > 65536)) {
        field = 21u;
    } else if (cfg->vse_enable > 1u) {
        field = 22u;
    } else if ((cfg->vse_enable != 0u) && (vse_start(app, blob, &field) < 0)) {
        /* field set by vse_start */
    } else {
        field = 0u;
        /* power-up: the estimators' background part at once (tfm_vse_background) */
        (void)tfm_vse_background(&app->vse);
    }
    if (field != 0u) {
        if (detail != NULL) {
            (void)memset(detail, 0, sizeof *detail);
            detail->field = field;
        }
        app->state = (uint8_t)TFM_APP_STATE_CALIBRATION_FAULT;
        return TFM_EST_ERR_CONFIG;
    }
    if (tfm_can_rx_init(&app->rx, tfm_can_rx_inputs, TFM_CAN_RX_INPUT_COUNT, 0u) != 0) {
        return TFM_EST_ERR_CONFIG;
    }
    app->table_crc = blob->crc;
    app->table_id = tire_id_hash(blob->tire_id);
    app->table_status = (uint8_t)TFM_CAN_HEALTH_CALIB_TABLE_STATUS_VALID_CHOICE;
    app->state = (uint8_t)TFM_APP_STATE_INIT;
    return TFM_EST_OK;
}

tfm_est_status_t tfm_app_calibrate(tfm_app_t *app, const tfm_blob_t *blob, tfm_est_detail_t *detail)
{
    tfm_est_status_t st = tfm_est_calibrate(&app->est, blob, detail);
    if (st == TFM_EST_OK) {
        app->table_crc = blob->crc;
        app->table_id = tire_id_hash(blob->tire_id);
        app->vse_pending = blob; /* tfm_app_background, the next slice */
    }
    return st;
}

uint32_t tfm_app_background(tfm_app_t *app)
{
    uint32_t did = 0u;
    const tfm_blob_t *blob = app->vse_pending;
    if (blob != NULL) {
        uint32_t field = 0u;
        app->vse_pending = NULL;
        did = 1u;
        if (app->vse_ok != 0u) {
            /* the friction model of the new tables; the vehicle state (v_ref,
             * mu_hat, radii, faults) carries on across the switch */
            if (tfm_vse_recalibrate(&app->vse, blob, &app->cfg.vse) != TFM_VSE_OK) {
                app->vse_ok = 0u;
            }
        } else if (app->cfg.vse_enable != 0u) {
            (void)vse_start(app, blob, &field); /* the configuration was checked by init */
        } else {
            /* the estimators are off */
        }
    } else {
        /* the slice after a switch: the estimators' own background part
         * (the gentle-braking cue's grids of the new tables) */
        did = tfm_vse_background(&app->vse);
    }
    return did;
}

static uint32_t now_us(const tfm_app_t *app)
{
    return app->cycle * TFM_APP_CYCLE_US; /* wraps modulo 2^32 by design */
}

void tfm_app_attach_secoc(tfm_app_t *app, tfm_can_secoc_t *secoc)
{
    app->secoc = secoc;
}

void tfm_app_report_calibration(tfm_app_t *app, uint32_t table_status, uint32_t is_signed, uint32_t version)
{
    app->table_status = (uint8_t)(table_status & 0x0Fu);
    if (table_status == (uint32_t)TFM_CAN_HEALTH_CALIB_TABLE_STATUS_VALID_CHOICE) {
        app->cal_signed = (uint8_t)(is_signed != 0u);
        app->cal_version = version;
    } else {
        app->cal_refusals = (app->cal_refusals == UINT32_MAX) ? app->cal_refusals : (app->cal_refusals + 1u);
    }
}

tfm_can_rx_result_t tfm_app_receive(tfm_app_t *app, const tfm_can_frame_t *frame)
{
    tfm_can_frame_t authenticated;
    if (app->secoc != NULL) {
        /* SecOC first: an input frame is supervised only once authenticated */
        const tfm_can_secoc_result_t sr = tfm_can_secoc_receive(app->secoc, frame, now_us(app), &authenticated);
        if ((sr != TFM_SECOC_PASS) && (sr != TFM_SECOC_RELEASED)) {
            return TFM_CAN_RX_IGNORED;
        }
        frame = &authenticated;
    }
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
const tfm_vse_input_t *tfm_app_vse_inputs(const tfm_app_t *app) { return &app->vse_in; }
const tfm_vse_output_t *tfm_app_vse_outputs(const tfm_app_t *app) { return &app->vse_out; }

/* bit mask helper: all ones when cond != 0 */
static uint32_t mask_if(uint32_t cond)
{
    return 0u - (uint32_t)(cond != 0u);
}

/* a where mask m is set, else b (m: mask_if) */
static uint32_t sel_mask(uint32_t m, uint32_t a, uint32_t b)
{
    return (a & m) | (b & ~m);
}

static int32_t abs_diff_q16(int32_t a, int32_t b)
{
    return (a > b) ? (a - b) : (b - a);
}

/* 1 when the per-wheel friction mu_q16[] (Q16.16, each in [0, 2]) does not
 * fit the vehicle-wide mu_road_q16 (Q16.16, [0, 2.55]): MuRoad outside
 * [lowest wheel - TFM_APP_MU_VEHICLE_TOL_Q16, highest wheel +
 * TFM_APP_MU_VEHICLE_TOL_Q16] (the vehicle value is one of the wheels' or
 * between them, normally the lowest), or a front wheel more than
 * TFM_APP_MU_AXLE_TOL_Q16 from the rear wheel of its side for longer than
 * the car takes to move one wheelbase + TFM_APP_MU_TRANSIT_MARGIN_Q16 (a
 * wheel path is one surface, split-mu is left / right; at a change of
 * surface across the path the front wheels reach it one wheelbase before
 * the rear ones, so a difference younger than that transit is the road,
 * not a fault).  app->mu_transit_q16[side] is the path travelled since the
 * side's difference appeared, updated here once per cycle at |vx| (vx_q16,
 * m/s, Q16.16) and cleared while the side agrees or the values are not used
 * (valid = 0).
 * Not (yet) against the module's own friction estimate: mu_hat of tfm_vse
 * holds its last value while a wheel is unexcited (it would refuse a true
 * friction drop reported before the wheel saturates) and its confident value
 * can lie below the truth (tests/host_sim/test_vse_harness.c: the "no false
 * low friction" goal is not met), so either direction would refuse correct
 * values; the sound check is against the per-sample lower bound
 * mu(peak = (|Fx| - e) / Fz) of core/tfm_vse.h item 4 (a), which is not an
 * output of tfm_vse yet. */
static uint32_t mu_wheels_implausible(tfm_app_t *app, const int32_t mu_q16[TFM_EST_WHEELS], int32_t mu_road_q16,
                                      uint32_t valid, int32_t vx_q16)
{
    int32_t lowest = mu_q16[0];
    int32_t highest = mu_q16[0];
    for (uint32_t w = 1u; w < TFM_EST_WHEELS; w++) {
        lowest = (mu_q16[w] < lowest) ? mu_q16[w] : lowest;
        highest = (mu_q16[w] > highest) ? mu_q16[w] : highest;
    }
    uint32_t bad = (uint32_t)(mu_road_q16 < (lowest - TFM_APP_MU_VEHICLE_TOL_Q16));
    bad |= (uint32_t)(mu_road_q16 > (highest + TFM_APP_MU_VEHICLE_TOL_Q16));
    /* path per 1 ms cycle: |vx| / 1000 rounded half up (|vx| <= 2^31 / 1000 by the clamp) */
    const int32_t v_abs = tfm_min_s32((vx_q16 < 0) ? tfm_sat_sub_s32(0, vx_q16) : vx_q16, 2000000000);
    const int32_t step_q16 = (int32_t)(((uint32_t)v_abs + 500u) / 1000u);
    const int32_t wb = app->cfg.estimator.wheel_x_q16[0] - app->cfg.estimator.wheel_x_q16[2];
    const int32_t transit_q16 = tfm_sat_add_s32((wb < 0) ? -wb : wb, TFM_APP_MU_TRANSIT_MARGIN_Q16);
    for (uint32_t side = 0u; side < 2u; side++) {
        const uint32_t differ = valid & (uint32_t)(abs_diff_q16(mu_q16[side], mu_q16[side + 2u]) > TFM_APP_MU_AXLE_TOL_Q16);
        const int32_t path = tfm_sat_add_s32(app->mu_transit_q16[side], step_q16);
        app->mu_transit_q16[side] = (int32_t)((uint32_t)path & mask_if(differ));
        bad |= (uint32_t)(app->mu_transit_q16[side] > transit_q16);
    }
    return bad;
}

/* The torque-balance inputs of tfm_vse: wheel-circuit and master-cylinder
 * pressures (TFM_BrakePressure, TFM_BrakeMaster), the drive torque per axle
 * (TFM_DriveTorque) split over the axle's wheels (open differential: half
 * each, the exact halving of the Q20.12 value rounded half up). */
TFM_APP_NOINLINE static void map_torque_inputs(tfm_app_t *app)
{
    tfm_vse_input_t *vi = &app->vse_in;
    uint32_t ok;
    const tfm_can_brake_pressure_t *b =
        &tfm_can_rx_committed(&app->rx, TFM_CAN_BRAKE_PRESSURE_RX_SLOT, &ok)->brake_pressure;
    const uint32_t b_ok = mask_if(ok & (uint32_t)(b->qual_brake >= QUAL_USABLE_MIN));
    vi->brake_kpa_q16[0] = tfm_app_brake_pressure_brake_press_fl_q16(b->brake_press_fl);
    vi->brake_kpa_q16[1] = tfm_app_brake_pressure_brake_press_fr_q16(b->brake_press_fr);
    vi->brake_kpa_q16[2] = tfm_app_brake_pressure_brake_press_rl_q16(b->brake_press_rl);
    vi->brake_kpa_q16[3] = tfm_app_brake_pressure_brake_press_rr_q16(b->brake_press_rr);

    const tfm_can_brake_master_t *mc =
        &tfm_can_rx_committed(&app->rx, TFM_CAN_BRAKE_MASTER_RX_SLOT, &ok)->brake_master;
    vi->mc_kpa_q16 = tfm_app_brake_master_master_cyl_pressure_q16(mc->master_cyl_pressure);
    vi->valid |= TFM_VSE_IN_MC & mask_if(ok & (uint32_t)(mc->qual_mc >= QUAL_USABLE_MIN));

    const tfm_can_drive_torque_t *d =
        &tfm_can_rx_committed(&app->rx, TFM_CAN_DRIVE_TORQUE_RX_SLOT, &ok)->drive_torque;
    const uint32_t d_ok = mask_if(ok & (uint32_t)(d->qual_drive >= QUAL_USABLE_MIN));
    const int32_t axle_q12[2] = {tfm_app_drive_torque_drive_torque_front_q12(d->drive_torque_front),
                                 tfm_app_drive_torque_drive_torque_rear_q12(d->drive_torque_rear)};
    for (uint32_t w = 0u; w < TFM_VSE_WHEELS; w++) {
        vi->drive_nm_q12[w] = tfm_sat_shift_s32(axle_q12[w >> 1], -1);
        vi->valid |= (TFM_VSE_IN_BRAKE(w) & b_ok) | (TFM_VSE_IN_DRIVE(w) & d_ok);
    }
    /* without the brake (wheel circuits or master cylinder) and drive torques
     * the estimators cannot tell braking or driving from free rolling, where
     * they learn the accelerometer bias: ax only with both */
    const uint32_t torques_ok = (b_ok | mask_if((vi->valid & TFM_VSE_IN_MC) != 0u)) & d_ok;
    vi->valid &= ~(TFM_VSE_IN_AX & ~torques_ok);
}

/* The speed change ax dt, m/s Q16.16, of ax (m/s^2 Q16.16, clamped to
 * +-100) over d_us (clamped to +-TFM_APP_VX_FILTER_GAP_US), in 0.1 ms steps
 * (truncated), rounded to nearest (ties away from zero, as tfm_div_q): one
 * 32-bit division, |ax dt| <= 6553600 x 300 < 2^31. */
static int32_t speed_change_q16(int32_t ax_q16, int32_t d_us)
{
    const int32_t ax = tfm_clamp_s32(ax_q16, -100 * 65536, 100 * 65536);
    const int32_t gap = (int32_t)TFM_APP_VX_FILTER_GAP_US;
    const int32_t num = ax * (tfm_clamp_s32(d_us, -gap, gap) / 100); /* Q16.16 x 0.1 ms */
    return (num >= 0) ? ((num + 5000) / 10000) : -((5000 - num) / 10000);
}

/* The vehicle speed's change from the time of VehicleSpeed to the time of
 * each axle's wheel speeds (the estimator's axle_dvx_q16, m/s, Q16.16):
 * the slips compare each wheel speed with the vehicle speed of the same
 * instant, and the three arrive in different frames (TFM_WheelSpeedFront,
 * ...Rear and TFM_VehicleMotion in the 1 ms slots 0, 1 and 2 of the 10 ms
 * schedule): at the output cycle, right after the front wheel speeds,
 * VehicleSpeed is 8 ms older than they are and 1 ms newer than the rear
 * ones, and braking at 3.5 m/s^2 that is 0.028 m/s, a slip error of 0.003
 * at 10 m/s, 15 % of the force in the linear range.  For axle a:
 * ax (t_a - t_v), t_a the commit time of its wheel-speed frame, t_v that of
 * TFM_VehicleMotion (the cycles they were received in), the difference
 * clamped to +-TFM_APP_VX_ALIGN_MAX_US,
 * ax the LongAccel of TFM_Accel when ax_ok, else 0 (speed_change_q16). */
static void axle_speed_offsets(const tfm_app_t *app, int32_t ax_q16, uint32_t ax_ok, int32_t dvx_q16[2])
{
    static const uint32_t speed_slot[2] = {TFM_CAN_WHEEL_SPEED_FRONT_RX_SLOT, TFM_CAN_WHEEL_SPEED_REAR_RX_SLOT};
    const uint32_t t_v = app->rx.slots[TFM_CAN_VEHICLE_MOTION_RX_SLOT].last_good_us;
    for (uint32_t a = 0u; a < 2u; a++) {
        /* the modulo-2^32 difference read as signed */
        const int32_t d_us = tfm_clamp_s32((int32_t)(app->rx.slots[speed_slot[a]].last_good_us - t_v),
                                           -TFM_APP_VX_ALIGN_MAX_US, TFM_APP_VX_ALIGN_MAX_US);
        const int32_t dv = speed_change_q16(ax_q16, d_us);
        dvx_q16[a] = (int32_t)((uint32_t)dv & mask_if(ax_ok));
    }
}

/* VehicleSpeed between its 0.01 m/s steps: a complementary filter of the
 * frames with LongAccel (the speed signal's low frequencies, the
 * accelerometer's high ones: Higgins 1975, "A comparison of complementary
 * and Kalman filtering", IEEE Trans. AES-11(3)): at each new TFM_VehicleMotion frame the filtered speed,
 * moved by ax over the time since the last frame, goes 1 / 2^SHIFT of the
 * way to the frame's value vb and is held within half a step of vb (the
 * interval the sender's rounded value stands for, so an accelerometer bias
 * or a road grade cannot move it further than the step itself).  At a
 * speed ramp the frames' steps (a slip step of 4e-3 at 2.5 m/s, a third of
 * mu Fz on ice) are then spread over the frames.  The filtered speed
 * refers to the frame's time, as the frame's value (axle_speed_offsets
 * moves it to the wheel speeds' instants).  Restarts at the frame's value
 * when the speed or ax is invalid (VxUnavailable included) or two frames
 * are more than TFM_APP_VX_FILTER_GAP_US apart.  Returns the speed the
 * estimator takes. */
static int32_t vehicle_speed_filter(tfm_app_t *app, int32_t vb_q16, int32_t ax_q16, uint32_t use)
{
    const uint32_t t_v = app->rx.slots[TFM_CAN_VEHICLE_MOTION_RX_SLOT].last_good_us;
    const uint32_t d_us = t_v - app->vx_filt_us; /* modulo 2^32 */
    /* both paths computed, one taken by masks: the same instructions on every input */
    const uint32_t restart = mask_if((uint32_t)(use == 0u) | (uint32_t)(app->vx_filt_on == 0u) |
                                     (uint32_t)(d_us > TFM_APP_VX_FILTER_GAP_US));
    const uint32_t fresh = mask_if(d_us != 0u);
    const int32_t d_s = (int32_t)(d_us & ~restart);                 /* <= TFM_APP_VX_FILTER_GAP_US when used */
    const int32_t pred = tfm_sat_add_s32(app->vx_filt_q16, speed_change_q16(ax_q16, d_s));
    const int32_t corr = tfm_mul_q(tfm_sat_sub_s32(vb_q16, pred), (int32_t)(65536u >> TFM_APP_VX_FILTER_SHIFT), 16u);
    const int32_t upd = tfm_clamp_s32(tfm_sat_add_s32(pred, corr), vb_q16 - TFM_APP_VX_FILTER_BAND_Q16,
                                      vb_q16 + TFM_APP_VX_FILTER_BAND_Q16);
    /* restart: the frame's value; a new frame: the update; the same frame: hold */
    const uint32_t take = restart | fresh;
    const uint32_t v = sel_mask(restart, (uint32_t)vb_q16, sel_mask(fresh, (uint32_t)upd, (uint32_t)app->vx_filt_q16));
    app->vx_filt_q16 = (int32_t)v;
    app->vx_filt_us = sel_mask(take, t_v, app->vx_filt_us);
    app->vx_filt_on = (uint8_t)sel_mask(restart, use & 1u, app->vx_filt_on);
    return (int32_t)sel_mask(mask_if(use), v, (uint32_t)vb_q16);
}

/* Decode the supervised inputs into the estimator's input struct: the raw
 * values the receive supervision decoded and committed (tfm_can_rx_committed:
 * all zero for an INVALID message), converted to the estimator's Q formats. */
TFM_APP_NOINLINE static void map_inputs(tfm_app_t *app)
{
    tfm_est_input_t *in = &app->in;
    tfm_vse_input_t *vi = &app->vse_in;
    uint32_t wheel_valid[TFM_EST_WHEELS] = {0u, 0u, 0u, 0u};
    (void)memset(in, 0, sizeof *in);
    (void)memset(vi, 0, sizeof *vi);

    /* wheel speeds */
    {
        uint32_t ok_f;
        uint32_t ok_r;
        const tfm_can_wheel_speed_front_t *f =
            &tfm_can_rx_committed(&app->rx, TFM_CAN_WHEEL_SPEED_FRONT_RX_SLOT, &ok_f)->wheel_speed_front;
        const tfm_can_wheel_speed_rear_t *r =
            &tfm_can_rx_committed(&app->rx, TFM_CAN_WHEEL_SPEED_REAR_RX_SLOT, &ok_r)->wheel_speed_rear;
        in->wheel[0].omega_q16 = tfm_app_wheel_speed_front_omega_fl_q16(f->omega_fl);
        in->wheel[1].omega_q16 = tfm_app_wheel_speed_front_omega_fr_q16(f->omega_fr);
        in->wheel[2].omega_q16 = tfm_app_wheel_speed_rear_omega_rl_q16(r->omega_rl);
        in->wheel[3].omega_q16 = tfm_app_wheel_speed_rear_omega_rr_q16(r->omega_rr);
        const uint32_t qual[TFM_EST_WHEELS] = {f->qual_fl, f->qual_fr, r->qual_rl, r->qual_rr};
        const uint32_t ok[TFM_EST_WHEELS] = {ok_f, ok_f, ok_r, ok_r};
        for (uint32_t w = 0u; w < TFM_EST_WHEELS; w++) {
            const uint32_t om_ok = mask_if(ok[w] & (uint32_t)(qual[w] >= QUAL_USABLE_MIN));
            wheel_valid[w] |= (uint32_t)TFM_IN_OMEGA & om_ok;
            vi->omega_q16[w] = in->wheel[w].omega_q16;
            vi->valid |= TFM_VSE_IN_OMEGA(w) & om_ok;
        }
    }
    /* vehicle motion: speed, yaw rate, steer */
    {
        uint32_t ok;
        const tfm_can_vehicle_motion_t *m =
            &tfm_can_rx_committed(&app->rx, TFM_CAN_VEHICLE_MOTION_RX_SLOT, &ok)->vehicle_motion;
        const uint32_t motion_ok = ok & (uint32_t)(m->qual_motion >= QUAL_USABLE_MIN);
        const uint32_t steer_ok = ok & (uint32_t)(m->qual_steer >= QUAL_USABLE_MIN);
        in->vehicle_vx_q16 = tfm_app_vehicle_motion_vehicle_speed_q16(m->vehicle_speed);
        in->yaw_rate_q16 = tfm_app_vehicle_motion_yaw_rate_q16(m->yaw_rate);
        in->vehicle_valid = ((uint32_t)TFM_IN_VEH_VX | (uint32_t)TFM_IN_YAW_RATE) & mask_if(motion_ok);
        const int32_t steer_q16 = tfm_app_vehicle_motion_steer_angle_q16(m->steer_angle);
        vi->yaw_q16 = in->yaw_rate_q16;
        vi->steer_q16 = steer_q16;
        vi->valid |= (TFM_VSE_IN_YAW & mask_if(motion_ok)) | (TFM_VSE_IN_STEER & mask_if(steer_ok));
        for (uint32_t w = 0u; w < TFM_EST_WHEELS; w++) {
            const uint32_t front = (uint32_t)(w < 2u);
            in->wheel[w].steer_q16 = (int32_t)((uint32_t)steer_q16 & mask_if(front));
            /* rear wheels are not steered: their (zero) angle is always valid */
            wheel_valid[w] |= (uint32_t)TFM_IN_STEER & mask_if(steer_ok | (front ^ 1u));
        }
    }
    /* lateral speed of the reference point (TFM_Accel LatSpeed, QualVy), the
     * accelerations, and whether VehicleSpeed is a speed at all (VxUnavailable) */
    {
        uint32_t ok;
        const tfm_can_accel_t *a = &tfm_can_rx_committed(&app->rx, TFM_CAN_ACCEL_RX_SLOT, &ok)->accel;
        const uint32_t vy_ok = ok & (uint32_t)(a->qual_vy >= QUAL_USABLE_MIN);
        in->vehicle_vy_q16 = tfm_app_accel_lat_speed_q16(a->lat_speed);
        in->vehicle_valid |= (uint32_t)TFM_IN_VEH_VY & mask_if(vy_ok);
        in->vehicle_valid &= ~((uint32_t)TFM_IN_VEH_VX & mask_if(ok & (uint32_t)a->vx_unavailable));
        vi->ax_q16 = tfm_app_accel_long_accel_q16(a->long_accel);
        vi->ay_q16 = tfm_app_accel_lat_accel_q16(a->lat_accel);
        const uint32_t ax_ok = ok & (uint32_t)(a->qual_ax >= QUAL_USABLE_MIN);
        vi->valid |= (TFM_VSE_IN_AX & mask_if(ax_ok)) |
                     (TFM_VSE_IN_AY & mask_if(ok & (uint32_t)(a->qual_ay >= QUAL_USABLE_MIN)));
        axle_speed_offsets(app, vi->ax_q16, ax_ok, in->axle_dvx_q16);
        const uint32_t vx_ok = (uint32_t)((in->vehicle_valid & (uint32_t)TFM_IN_VEH_VX) != 0u);
        in->vehicle_vx_q16 = vehicle_speed_filter(app, in->vehicle_vx_q16, vi->ax_q16, vx_ok & ax_ok);
    }
    /* wheel loads */
    {
        uint32_t ok;
        const tfm_can_wheel_loads_t *l = &tfm_can_rx_committed(&app->rx, TFM_CAN_WHEEL_LOADS_RX_SLOT, &ok)->wheel_loads;
        const uint32_t load_ok = ok & (uint32_t)(l->qual_load >= QUAL_USABLE_MIN);
        in->wheel[0].fz_q12 = tfm_app_wheel_loads_fz_fl_q12(l->fz_fl);
        in->wheel[1].fz_q12 = tfm_app_wheel_loads_fz_fr_q12(l->fz_fr);
        in->wheel[2].fz_q12 = tfm_app_wheel_loads_fz_rl_q12(l->fz_rl);
        in->wheel[3].fz_q12 = tfm_app_wheel_loads_fz_rr_q12(l->fz_rr);
        for (uint32_t w = 0u; w < TFM_EST_WHEELS; w++) {
            wheel_valid[w] |= (uint32_t)TFM_IN_FZ & mask_if(load_ok);
            vi->fz_q12[w] = in->wheel[w].fz_q12;
            vi->valid |= TFM_VSE_IN_FZ(w) & mask_if(load_ok);
        }
    }
    /* road friction and tire pressures */
    {
        uint32_t ok;
        const tfm_can_road_tire_t *t = &tfm_can_rx_committed(&app->rx, TFM_CAN_ROAD_TIRE_RX_SLOT, &ok)->road_tire;
        const uint32_t mu_ok = ok & (uint32_t)(t->qual_mu >= QUAL_USABLE_MIN);
        const uint32_t p_ok = ok & (uint32_t)(t->qual_pressure >= QUAL_USABLE_MIN);
        const int32_t mu_q16 = tfm_app_road_tire_mu_road_q16(t->mu_road);
        in->wheel[0].pressure_q16 = tfm_app_road_tire_pressure_fl_q16(t->pressure_fl);
        in->wheel[1].pressure_q16 = tfm_app_road_tire_pressure_fr_q16(t->pressure_fr);
        in->wheel[2].pressure_q16 = tfm_app_road_tire_pressure_rl_q16(t->pressure_rl);
        in->wheel[3].pressure_q16 = tfm_app_road_tire_pressure_rr_q16(t->pressure_rr);

        /* per-wheel road friction (TFM_RoadMuWheels, optional): wheel w uses
         * its own Mu<w> when the message is OK / HOLD and QualMu<w> is Valid
         * or Degraded, else the vehicle-wide MuRoad above (the fallback) */
        uint32_t ok_w = 0u;
        const tfm_can_road_mu_wheels_t *mw =
            &tfm_can_rx_committed(&app->rx, TFM_CAN_ROAD_MU_WHEELS_RX_SLOT, &ok_w)->road_mu_wheels;
        const int32_t muw_q16[TFM_EST_WHEELS] = {
            tfm_app_road_mu_wheels_mu_fl_q16(mw->mu_fl), tfm_app_road_mu_wheels_mu_fr_q16(mw->mu_fr),
            tfm_app_road_mu_wheels_mu_rl_q16(mw->mu_rl), tfm_app_road_mu_wheels_mu_rr_q16(mw->mu_rr)};
        const uint32_t muw_qual[TFM_EST_WHEELS] = {mw->qual_mu_fl, mw->qual_mu_fr, mw->qual_mu_rl, mw->qual_mu_rr};
        /* plausibility against the other inputs (DBC TFM_HealthTrust
         * MuImplausible): the vehicle-wide MuRoad within the wheels' range,
         * each front wheel near the rear wheel of its side; implausible
         * per-wheel values are not used (every wheel falls back to MuRoad) */
        /* the vehicle speed: VehicleSpeed when valid, else the last reference speed */
        const uint32_t vx_ext = mask_if((in->vehicle_valid & (uint32_t)TFM_IN_VEH_VX) != 0u);
        const int32_t vx_q16 = (int32_t)(((uint32_t)in->vehicle_vx_q16 & vx_ext) | ((uint32_t)app->vse_out.v_ref_q16 & ~vx_ext));
        const uint32_t implausible = ok_w & mu_ok & mu_wheels_implausible(app, muw_q16, mu_q16, ok_w & mu_ok, vx_q16);
        ok_w &= implausible ^ 1u;
        app->mu_implausible = (uint8_t)implausible;
        /* once received, losing the per-wheel values degrades the wheels that fall back */
        const uint32_t muw_seen = mask_if(app->seen_inputs & (1u << TFM_CAN_ROAD_MU_WHEELS_RX_SLOT));
        uint32_t fallback = 0u;
        for (uint32_t w = 0u; w < TFM_EST_WHEELS; w++) {
            const uint32_t own = ok_w & (uint32_t)(muw_qual[w] >= QUAL_USABLE_MIN);
            const uint32_t own_mask = mask_if(own);
            in->wheel[w].mu_road_q16 = (int32_t)(((uint32_t)muw_q16[w] & own_mask) | ((uint32_t)mu_q16 & ~own_mask));
            wheel_valid[w] |= ((uint32_t)TFM_IN_MU_ROAD & mask_if(own | mu_ok)) |
                              ((uint32_t)TFM_IN_PRESSURE & mask_if(p_ok));
            fallback |= ((own ^ 1u) & mu_ok) << w;
        }
        app->mu_fallback = (uint8_t)fallback;
        app->mu_degraded = (uint8_t)(fallback & muw_seen);
        for (uint32_t w = 0u; w < TFM_EST_WHEELS; w++) {
            vi->tire_kpa_q16[w] = in->wheel[w].pressure_q16;
            vi->valid |= TFM_VSE_IN_TIRE_P(w) & mask_if(p_ok);
        }
    }
    map_torque_inputs(app);
    for (uint32_t w = 0u; w < TFM_EST_WHEELS; w++) {
        in->wheel[w].camber_q16 = app->cfg.camber_q16[w];
        in->wheel[w].valid = wheel_valid[w] | (uint32_t)TFM_IN_CAMBER;
    }
}

/* The force estimator's inputs from the vehicle-state estimates wherever no
 * valid external value arrived (tfm_app.h "Sources"). */
TFM_APP_NOINLINE static void merge_estimates(tfm_app_t *app)
{
    tfm_est_input_t *in = &app->in;
    const tfm_vse_output_t *vo = &app->vse_out;
    const uint32_t on = mask_if(app->vse_running);
    const uint32_t wheels_ok = on & mask_if((vo->status & (uint32_t)TFM_VSE_V_NO_WHEELS) == 0u);
    const uint32_t vx_ext = mask_if((in->vehicle_valid & (uint32_t)TFM_IN_VEH_VX) != 0u);
    const uint32_t vy_ext = mask_if((in->vehicle_valid & (uint32_t)TFM_IN_VEH_VY) != 0u);
    in->vehicle_vx_q16 = (int32_t)(((uint32_t)in->vehicle_vx_q16 & vx_ext) | ((uint32_t)vo->v_ref_q16 & ~vx_ext));
    /* the reference speed is computed from the latest wheel speeds every
     * cycle: not moved */
    in->axle_dvx_q16[0] = (int32_t)((uint32_t)in->axle_dvx_q16[0] & vx_ext);
    in->axle_dvx_q16[1] = (int32_t)((uint32_t)in->axle_dvx_q16[1] & vx_ext);
    in->vehicle_vy_q16 = (int32_t)(((uint32_t)in->vehicle_vy_q16 & vy_ext) | ((uint32_t)vo->vy_q16 & ~vy_ext));
    in->vehicle_valid |= ((uint32_t)TFM_IN_VEH_VX | (uint32_t)TFM_IN_VEH_VY) & wheels_ok;
    app->vx_estimated = (uint8_t)(wheels_ok & ~vx_ext & 1u);
    app->vy_estimated = (uint8_t)(wheels_ok & ~vy_ext & 1u);
    uint32_t mu_est = 0u;
    uint32_t fz_est = 0u;
    for (uint32_t w = 0u; w < TFM_EST_WHEELS; w++) {
        tfm_est_wheel_input_t *wi = &in->wheel[w];
        const tfm_vse_wheel_out_t *o = &vo->wheel[w];
        /* loads: the model's (which takes a plausible hint as it is) */
        wi->fz_q12 = (int32_t)(((uint32_t)o->fz_q12 & on) | ((uint32_t)wi->fz_q12 & ~on));
        const uint32_t fz_model = on & mask_if((o->status & (uint32_t)TFM_VSE_W_FZ_INPUT) == 0u);
        wi->valid |= (uint32_t)TFM_IN_FZ & on;
        fz_est |= (fz_model & 1u) << w;
        /* road friction: mu_hat where no valid external value; below the
         * confidence threshold blended toward mu_init (the fallback):
         * mu = mu_init + (mu_hat - mu_init) min(1, conf / conf_min) */
        const uint32_t mu_ext = mask_if((wi->valid & (uint32_t)TFM_IN_MU_ROAD) != 0u);
        const uint32_t use_hat = on & ~mu_ext;
        const int32_t weight = tfm_min_s32(tfm_mul_q16(o->mu_conf_q16, app->inv_conf_min_q16), 65536);
        const int32_t mu_init = app->cfg.vse.mu_init_q16;
        const int32_t mu_used = tfm_sat_add_s32(mu_init, tfm_mul_q16(tfm_sat_sub_s32(o->mu_hat_q16, mu_init), weight));
        wi->mu_road_q16 = (int32_t)(((uint32_t)mu_used & use_hat) | ((uint32_t)wi->mu_road_q16 & ~use_hat));
        wi->valid |= (uint32_t)TFM_IN_MU_ROAD & use_hat;
        mu_est |= (use_hat & 1u) << w;
        /* a faulted wheel speed is no input of the force estimate */
        wi->valid &= ~((uint32_t)TFM_IN_OMEGA & on & mask_if((o->status & (uint32_t)TFM_VSE_W_SPEED_FAULT) != 0u));
    }
    app->mu_estimated = (uint8_t)mu_est;
    app->fz_estimated = (uint8_t)fz_est;
}

/* ---- output frames ---------------------------------------------------------- */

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

/* Every frame is built one way: the generated struct of its message, raw
 * values from the generated conversions (tfm_app_signals.h: encode with
 * the DBC's constants) or counts saturated at the signal's DBC raw maximum,
 * the generated pack, then tfm_can_e2e_protect (Crc8 and AliveCounter, left
 * 0 by init). The four TFM_Forces<W> (TFM_Limits<W>) messages are one
 * generated family (one layout, can/dbc2c.py): tfm_can_forces_t and its
 * functions serve every wheel, with the wheel's own frame id. */
TFM_APP_NOINLINE static uint32_t emit_wheel_frames(tfm_app_t *app, tfm_can_frame_t tx[TFM_APP_TX_MAX])
{
    /* driving maxima's status: the worst wheel (numerically largest of
     * Valid 2 < Degraded 3 < SafeValue 4) */
    uint32_t worst = OUT_VALID;
    for (uint32_t w = 0u; w < TFM_EST_WHEELS; w++) {
        const tfm_est_wheel_output_t *o = &app->out.wheel[w];
        const uint32_t st = wheel_status(o, (uint32_t)app->mu_degraded >> w);
        const uint8_t status = (uint8_t)st;
        worst = (st > worst) ? st : worst;

        tfm_can_forces_t fm;
        (void)tfm_can_forces_init(&fm);
        fm.status = status;
        fm.fx = tfm_app_forces_fx_from_q12(o->fx_q12);
        fm.fy = tfm_app_forces_fy_from_q12(o->fy_q12);
        fm.mz = tfm_app_forces_mz_from_q12(o->mz_q12);
        fm.utilization = tfm_app_forces_utilization_from_q16(o->utilization_q16);
        const tfm_can_message_t *fmsg = &tfm_can_messages[TFM_CAN_FORCES_FIRST_INDEX + w];
        tfm_can_frame_t *f = &tx[w];
        begin_frame(f, fmsg);
        (void)tfm_can_forces_pack(f->data, &fm, sizeof f->data);
        end_frame(app, f, fmsg, w);

        tfm_can_limits_t lm;
        (void)tfm_can_limits_init(&lm);
        lm.status = status;
        lm.fx_max_brake = tfm_app_limits_fx_max_brake_from_q12(o->fx_max_brake_q12);
        lm.fy_max = tfm_app_limits_fy_max_from_q12(o->fy_max_q12);
        lm.slip_peak_brake = tfm_app_limits_slip_peak_brake_from_q16(tfm_sat_abs_s32(o->slip_ratio_peak_brake_q16));
        lm.slip_peak_drive = tfm_app_limits_slip_peak_drive_from_q16(o->slip_ratio_peak_drive_q16);
        lm.alpha_peak = tfm_app_limits_alpha_peak_from_q16(o->slip_angle_peak_q16);
        const tfm_can_message_t *lmsg = &tfm_can_messages[TFM_CAN_LIMITS_FIRST_INDEX + w];
        tfm_can_frame_t *l = &tx[TFM_EST_WHEELS + w];
        begin_frame(l, lmsg);
        (void)tfm_can_limits_pack(l->data, &lm, sizeof l->data);
        end_frame(app, l, lmsg, TFM_EST_WHEELS + w);
    }
    /* driving maxima of the four wheels */
    const tfm_est_wheel_output_t *ow = app->out.wheel;
    tfm_can_drive_limits_t dm;
    (void)tfm_can_drive_limits_init(&dm);
    dm.status = (uint8_t)worst;
    dm.fx_max_drive_fl = tfm_app_drive_limits_fx_max_drive_fl_from_q12(ow[0].fx_max_drive_q12);
    dm.fx_max_drive_fr = tfm_app_drive_limits_fx_max_drive_fr_from_q12(ow[1].fx_max_drive_q12);
    dm.fx_max_drive_rl = tfm_app_drive_limits_fx_max_drive_rl_from_q12(ow[2].fx_max_drive_q12);
    dm.fx_max_drive_rr = tfm_app_drive_limits_fx_max_drive_rr_from_q12(ow[3].fx_max_drive_q12);
    const tfm_can_message_t *dmsg = &tfm_can_messages[TFM_CAN_DRIVE_LIMITS_INDEX];
    tfm_can_frame_t *d = &tx[2u * TFM_EST_WHEELS];
    begin_frame(d, dmsg);
    (void)tfm_can_drive_limits_pack(d->data, &dm, sizeof d->data);
    end_frame(app, d, dmsg, 2u * TFM_EST_WHEELS);
    return TFM_APP_WHEEL_FRAMES;
}

/* Bit w of mask m as a 0/1 count. */
static uint32_t bit_of(uint32_t m, uint32_t w)
{
    return (m >> w) & 1u;
}

/* The vehicle-state frames: TFM_WheelState<W> x4 (one generated family) and
 * TFM_VehicleState, built like the 10 ms frames above. */
TFM_APP_NOINLINE static uint32_t emit_vse_frames(tfm_app_t *app, tfm_can_frame_t tx[TFM_APP_TX_MAX])
{
    const tfm_vse_output_t *vo = &app->vse_out;
    const uint32_t on = (uint32_t)app->vse_ok;
    const uint32_t init = on & ((uint32_t)app->vse_started ^ 1u); /* not yet started: Status Init */
    const uint32_t paused = on & (uint32_t)app->vse_started & ((uint32_t)app->vse_running ^ 1u); /* SafeValue */
    for (uint32_t w = 0u; w < TFM_EST_WHEELS; w++) {
        const tfm_vse_wheel_out_t *o = &vo->wheel[w];
        const uint32_t speed_fault = (uint32_t)((o->status & (uint32_t)TFM_VSE_W_SPEED_FAULT) != 0u);
        const uint32_t fx_invalid = (uint32_t)((o->status & (uint32_t)TFM_VSE_W_FX_INVALID) != 0u);
        const uint32_t ext = (uint32_t)(((app->in.wheel[w].valid & (uint32_t)TFM_IN_MU_ROAD) != 0u) &&
                                        (bit_of(app->mu_estimated, w) == 0u));
        const uint32_t confident = (uint32_t)(o->mu_conf_q16 >= app->cfg.mu_conf_min_q16);
        uint32_t src = (uint32_t)TFM_CAN_WHEEL_STATE_FL_MU_SOURCE_NONE_CHOICE;
        if (ext != 0u) {
            src = (uint32_t)TFM_CAN_WHEEL_STATE_FL_MU_SOURCE_EXTERNAL_CHOICE;
        } else if (on == 0u) {
            src = (uint32_t)TFM_CAN_WHEEL_STATE_FL_MU_SOURCE_NONE_CHOICE;
        } else if (confident != 0u) {
            src = (uint32_t)TFM_CAN_WHEEL_STATE_FL_MU_SOURCE_ESTIMATED_CHOICE;
        } else {
            src = (uint32_t)TFM_CAN_WHEEL_STATE_FL_MU_SOURCE_HELD_CHOICE;
        }
        uint32_t st = OUT_VALID;
        if (init != 0u) {
            st = OUT_INIT;
        } else if ((on == 0u) || (paused != 0u) || (speed_fault != 0u)) {
            st = OUT_SAFE_VALUE;
        } else if (fx_invalid != 0u) {
            st = OUT_DEGRADED;
        } else {
            st = OUT_VALID;
        }
        tfm_can_wheel_state_t m;
        (void)tfm_can_wheel_state_init(&m);
        m.status = (uint8_t)st;
        m.mu_hat = tfm_app_wheel_state_mu_hat_from_q16(o->mu_hat_q16);
        m.mu_conf = tfm_app_wheel_state_mu_conf_from_q16(o->mu_conf_q16);
        m.fz_est = tfm_app_wheel_state_fz_est_from_q12(o->fz_q12);
        m.fx_torque = tfm_app_wheel_state_fx_torque_from_q12(o->fx_q12);
        m.mu_source = (uint8_t)src;
        m.speed_fault = (uint8_t)speed_fault;
        m.brake_fault = (uint8_t)((o->status & (uint32_t)TFM_VSE_W_BRAKE_FAULT) != 0u);
        const tfm_can_message_t *msg = &tfm_can_messages[TFM_CAN_WHEEL_STATE_FIRST_INDEX + w];
        tfm_can_frame_t *f = &tx[w];
        begin_frame(f, msg);
        (void)tfm_can_wheel_state_pack(f->data, &m, sizeof f->data);
        end_frame(app, f, msg, TFM_APP_WHEEL_FRAMES + TFM_APP_HEALTH_FRAMES + w);
    }
    const uint32_t no_wheels = (uint32_t)((vo->status & (uint32_t)TFM_VSE_V_NO_WHEELS) != 0u);
    tfm_can_vehicle_state_t v;
    (void)tfm_can_vehicle_state_init(&v);
    v.status = (uint8_t)((init != 0u) ? OUT_INIT
                                      : (((on == 0u) || (paused != 0u)) ? OUT_SAFE_VALUE
                                                                        : ((no_wheels != 0u) ? OUT_DEGRADED : OUT_VALID)));
    v.v_ref = tfm_app_vehicle_state_v_ref_from_q16(vo->v_ref_q16);
    v.lat_speed = tfm_app_vehicle_state_lat_speed_from_q16(vo->vy_q16);
    v.vy_quality = tfm_app_vehicle_state_vy_quality_from_q16(vo->vy_quality_q16);
    v.vx_source = (uint8_t)((app->vx_estimated ^ 1u) & 1u);
    v.vy_source = (uint8_t)((app->vy_estimated ^ 1u) & 1u);
    v.all_wheels_slip = (uint8_t)((vo->status & (uint32_t)TFM_VSE_V_ALL_SLIP) != 0u);
    v.drive_mode = (uint8_t)((vo->status & (uint32_t)TFM_VSE_V_DRIVE) != 0u);
    v.free_rolling = (uint8_t)((vo->status & (uint32_t)TFM_VSE_V_FREE_ROLL) != 0u);
    v.no_wheels = (uint8_t)no_wheels;
    const tfm_can_message_t *vm = &tfm_can_messages[TFM_CAN_VEHICLE_STATE_INDEX];
    tfm_can_frame_t *f = &tx[TFM_EST_WHEELS];
    begin_frame(f, vm);
    (void)tfm_can_vehicle_state_pack(f->data, &v, sizeof f->data);
    end_frame(app, f, vm, TFM_APP_WHEEL_FRAMES + TFM_APP_HEALTH_FRAMES + TFM_EST_WHEELS);
    return TFM_APP_VSE_FRAMES;
}

/* Latched plausibility faults of tfm_vse per wheel: bit w of the mask of
 * wheel-status bit `flag`. */
static uint32_t vse_wheel_mask(const tfm_vse_output_t *vo, uint32_t flag)
{
    uint32_t m = 0u;
    for (uint32_t w = 0u; w < TFM_VSE_WHEELS; w++) {
        m |= (uint32_t)((vo->wheel[w].status & flag) != 0u) << w;
    }
    return m;
}

/* A count saturated at the signal's DBC raw maximum. */
static uint32_t sat_raw(uint32_t v, uint32_t raw_max)
{
    return (v > raw_max) ? raw_max : v;
}

/* Bit slot of a receive mask (0 or 1). */
static uint8_t mask_bit(uint32_t mask, uint32_t slot)
{
    return (uint8_t)((mask >> slot) & 1u);
}

TFM_APP_NOINLINE static uint32_t emit_health(tfm_app_t *app, uint32_t which, tfm_can_frame_t tx[TFM_APP_TX_MAX])
{
    tfm_can_frame_t *f = &tx[0];
    const tfm_can_message_t *m;
    if (which == 0u) {
        /* Timeout* = INVALID, except the optional TFM_RoadMuWheels before it
         * has been received once (absent, not a fault) */
        const uint32_t invalid = tfm_can_rx_fault_mask(&app->rx);
        tfm_can_health_t h;
        (void)tfm_can_health_init(&h);
        h.state = app->state;
        h.cycle_count = (uint16_t)(app->cycle & 0xFFFFu);
        h.overruns = (uint8_t)sat_raw(app->overruns, TFM_CAN_HEALTH_OVERRUNS_RAW_MAX);
        h.max_step_time = (uint16_t)sat_raw(app->max_step_us, TFM_CAN_HEALTH_MAX_STEP_TIME_RAW_MAX);
        h.timeout_wheel_speed_front = mask_bit(invalid, TFM_CAN_WHEEL_SPEED_FRONT_RX_SLOT);
        h.timeout_wheel_speed_rear = mask_bit(invalid, TFM_CAN_WHEEL_SPEED_REAR_RX_SLOT);
        h.timeout_vehicle_motion = mask_bit(invalid, TFM_CAN_VEHICLE_MOTION_RX_SLOT);
        h.timeout_accel = mask_bit(invalid, TFM_CAN_ACCEL_RX_SLOT);
        h.timeout_wheel_loads = mask_bit(invalid, TFM_CAN_WHEEL_LOADS_RX_SLOT);
        h.timeout_road_tire = mask_bit(invalid, TFM_CAN_ROAD_TIRE_RX_SLOT);
        h.timeout_road_mu_wheels = mask_bit(invalid, TFM_CAN_ROAD_MU_WHEELS_RX_SLOT);
        h.mu_fallback = (uint8_t)(app->mu_fallback != 0u);
        m = &tfm_can_messages[TFM_CAN_HEALTH_INDEX];
        begin_frame(f, m);
        (void)tfm_can_health_pack(f->data, &h, sizeof f->data);
    } else if (which == 1u) {
        tfm_can_health_calib_t h;
        (void)tfm_can_health_calib_init(&h);
        h.table_status = app->table_status; /* the last calibration load (Valid after init) */
        h.table_id = app->table_id;
        h.table_crc = app->table_crc;
        m = &tfm_can_messages[TFM_CAN_HEALTH_CALIB_INDEX];
        begin_frame(f, m);
        (void)tfm_can_health_calib_pack(f->data, &h, sizeof f->data);
    } else if (which == 3u) {
        const tfm_can_rx_counters_t *c = &app->rx.total;
        tfm_can_health_trust_t h;
        (void)tfm_can_health_trust_init(&h);
        h.second_senders = (uint8_t)sat_raw(c->second_sender, TFM_CAN_HEALTH_TRUST_SECOND_SENDERS_RAW_MAX);
        h.rate_errors = (uint8_t)sat_raw(c->rate, TFM_CAN_HEALTH_TRUST_RATE_ERRORS_RAW_MAX);
        h.stale_errors = (uint8_t)sat_raw(c->stale, TFM_CAN_HEALTH_TRUST_STALE_ERRORS_RAW_MAX);
        h.probation_mask = (uint16_t)(tfm_can_rx_probation_mask(&app->rx) & TFM_CAN_HEALTH_TRUST_PROBATION_MASK_RAW_MAX);
        h.second_sender_mask =
            (uint16_t)(tfm_can_rx_second_sender_mask(&app->rx) & TFM_CAN_HEALTH_TRUST_SECOND_SENDER_MASK_RAW_MAX);
        h.mu_implausible = (uint8_t)(app->mu_implausible != 0u);
        m = &tfm_can_messages[TFM_CAN_HEALTH_TRUST_INDEX];
        begin_frame(f, m);
        (void)tfm_can_health_trust_pack(f->data, &h, sizeof f->data);
    } else if (which == 4u) {
        const uint32_t invalid = tfm_can_rx_fault_mask(&app->rx);
        const tfm_vse_output_t *vo = &app->vse_out;
        tfm_can_health_vse_t h;
        (void)tfm_can_health_vse_init(&h);
        h.speed_faults = (uint8_t)vse_wheel_mask(vo, (uint32_t)TFM_VSE_W_SPEED_FAULT);
        h.brake_faults = (uint8_t)vse_wheel_mask(vo, (uint32_t)TFM_VSE_W_BRAKE_FAULT);
        h.fz_rejected = (uint8_t)vse_wheel_mask(vo, (uint32_t)TFM_VSE_W_FZ_REJECTED);
        h.mu_estimated = app->mu_estimated;
        h.ax_bias_fault = (uint8_t)((vo->status & (uint32_t)TFM_VSE_V_AX_BIAS) != 0u);
        h.no_ax = (uint8_t)((vo->status & (uint32_t)TFM_VSE_V_NO_AX) != 0u);
        h.no_wheels = (uint8_t)((vo->status & (uint32_t)TFM_VSE_V_NO_WHEELS) != 0u);
        h.vy_open = (uint8_t)((vo->status & (uint32_t)TFM_VSE_V_VY_OPEN) != 0u);
        h.timeout_brake_pressure = mask_bit(invalid, TFM_CAN_BRAKE_PRESSURE_RX_SLOT);
        h.timeout_brake_master = mask_bit(invalid, TFM_CAN_BRAKE_MASTER_RX_SLOT);
        h.timeout_drive_torque = mask_bit(invalid, TFM_CAN_DRIVE_TORQUE_RX_SLOT);
        h.loads_estimated = (uint8_t)(app->fz_estimated != 0u);
        h.vx_estimated = app->vx_estimated;
        h.vy_estimated = app->vy_estimated;
        h.vse_disabled = (uint8_t)(app->vse_ok ^ 1u);
        h.ax_bias = tfm_app_health_vse_ax_bias_from_q16(vo->ax_bias_q16);
        m = &tfm_can_messages[TFM_CAN_HEALTH_VSE_INDEX];
        begin_frame(f, m);
        (void)tfm_can_health_vse_pack(f->data, &h, sizeof f->data);
    } else {
        const tfm_can_rx_counters_t *c = &app->rx.total;
        tfm_can_health_faults_t h;
        (void)tfm_can_health_faults_init(&h);
        h.crc_errors = (uint8_t)sat_raw(c->crc, TFM_CAN_HEALTH_FAULTS_CRC_ERRORS_RAW_MAX);
        h.counter_errors = (uint8_t)sat_raw((uint32_t)c->repeated + (uint32_t)c->jumped,
                                            TFM_CAN_HEALTH_FAULTS_COUNTER_ERRORS_RAW_MAX);
        h.lost_frames = (uint8_t)sat_raw(c->lost, TFM_CAN_HEALTH_FAULTS_LOST_FRAMES_RAW_MAX);
        h.dlc_errors = (uint8_t)sat_raw(c->dlc, TFM_CAN_HEALTH_FAULTS_DLC_ERRORS_RAW_MAX);
        h.timeouts = (uint8_t)sat_raw(c->timeouts, TFM_CAN_HEALTH_FAULTS_TIMEOUTS_RAW_MAX);
        h.range_errors = (uint8_t)sat_raw(c->range, TFM_CAN_HEALTH_FAULTS_RANGE_ERRORS_RAW_MAX);
        h.trips = (uint8_t)sat_raw(c->trips, TFM_CAN_HEALTH_FAULTS_TRIPS_RAW_MAX);
        m = &tfm_can_messages[TFM_CAN_HEALTH_FAULTS_INDEX];
        begin_frame(f, m);
        (void)tfm_can_health_faults_pack(f->data, &h, sizeof f->data);
    }
    end_frame(app, f, m, TFM_APP_WHEEL_FRAMES + which);
    return 1u;
}

/* Latched plausibility faults of tfm_vse (wheel speed, brake pressure, ax bias). */
static uint32_t vse_faults(const tfm_app_t *app)
{
    const tfm_vse_output_t *vo = &app->vse_out;
    uint32_t f = vo->status & (uint32_t)TFM_VSE_V_AX_BIAS;
    for (uint32_t w = 0u; w < TFM_VSE_WHEELS; w++) {
        f |= vo->wheel[w].status & ((uint32_t)TFM_VSE_W_SPEED_FAULT | (uint32_t)TFM_VSE_W_BRAKE_FAULT);
    }
    return f;
}

/* The input messages that are not optional (DBC TfmOptional): the optional
 * ones neither hold the state in Init nor degrade it until received once
 * (the fault mask leaves them out while they are absent). */
static uint32_t required_inputs(const tfm_app_t *app)
{
    return ((1u << TFM_CAN_RX_INPUT_COUNT) - 1u) & ~tfm_can_rx_optional_mask(&app->rx);
}

TFM_APP_NOINLINE static void update_state(tfm_app_t *app)
{
    const uint32_t required = required_inputs(app);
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
    } else if ((faults != 0u) || (safe_wheels != 0u) || (app->mu_degraded != 0u) || (app->mu_implausible != 0u) ||
               (vse_faults(app) != 0u)) {
        state = (uint8_t)TFM_APP_STATE_DEGRADED;
    } else {
        state = (uint8_t)TFM_APP_STATE_RUN;
    }
    app->state = state;
}

TFM_APP_NOINLINE static uint32_t emit_security(tfm_app_t *app, tfm_can_frame_t tx[TFM_APP_TX_MAX])
{
    const tfm_can_secoc_counters_t *c = &app->secoc->c;
    tfm_can_health_security_t h;
    (void)tfm_can_health_security_init(&h);
    h.sec_oc_mode = (uint8_t)(app->secoc->mode & 3u);
    h.trip_synced = (uint8_t)(app->secoc->trip_known != 0u);
    h.cal_signed = app->cal_signed;
    h.mac_errors = (uint8_t)sat_raw(c->mac, TFM_CAN_HEALTH_SECURITY_MAC_ERRORS_RAW_MAX);
    h.freshness_errors = (uint8_t)sat_raw(c->freshness, TFM_CAN_HEALTH_SECURITY_FRESHNESS_ERRORS_RAW_MAX);
    h.unauthenticated = (uint8_t)sat_raw(c->unauthenticated + c->nosync, TFM_CAN_HEALTH_SECURITY_UNAUTHENTICATED_RAW_MAX);
    h.cal_refusals = (uint8_t)sat_raw(app->cal_refusals, TFM_CAN_HEALTH_SECURITY_CAL_REFUSALS_RAW_MAX);
    h.cal_version = (uint16_t)(app->cal_version & 0xFFFFu);
    const tfm_can_message_t *m = &tfm_can_messages[TFM_CAN_HEALTH_SECURITY_INDEX];
    tfm_can_frame_t *f = &tx[0];
    begin_frame(f, m);
    (void)tfm_can_health_security_pack(f->data, &h, sizeof f->data);
    end_frame(app, f, m, TFM_APP_TX_COUNTERS - 1u);
    return 1u;
}

uint32_t tfm_app_cycle(tfm_app_t *app, tfm_can_frame_t tx[TFM_APP_TX_MAX])
{
    if (app->secoc != NULL) {
        tfm_can_secoc_tick(app->secoc, now_us(app));
    }
    tfm_can_rx_tick(&app->rx, now_us(app));
    map_inputs(app);
    /* the vehicle-state estimators start once every required input has been
     * received (State leaves Init): their filters and the reference start on
     * a complete set of wheel speeds, not on the first axle's frame */
    const uint32_t required = required_inputs(app);
    /* ... and pause (hold their state; the force estimate takes the external
     * values only) while a wheel speed is invalid: tfm_vse takes a missing
     * wheel speed for a sensor dropout and latches it */
    const uint32_t all_omega = (uint32_t)((app->vse_in.valid & 0xFu) == 0xFu);
    app->vse_started |= (uint8_t)(app->vse_ok & (uint32_t)((app->seen_inputs & required) == required) & all_omega);
    app->vse_running = (uint8_t)(app->vse_started & all_omega);
    if (app->vse_running != 0u) {
        tfm_vse_step(&app->vse, &app->vse_in, &app->vse_out);
    }
    merge_estimates(app);
    tfm_est_step(&app->est, &app->in, &app->out);
    update_state(app);

    uint32_t n = 0u;
    /* the schedule runs on its own modulo-100 counter, so it keeps its 10 ms /
     * 100 ms pattern when the 32-bit cycle count wraps (after 49.7 days) */
    const uint32_t slot100 = app->slot100;
    const uint32_t slot10 = slot100 % TFM_APP_OUTPUT_PERIOD_CYCLES;
    if (slot10 == 0u) {
        n = emit_wheel_frames(app, tx);
    } else if (slot10 == TFM_APP_VSE_SLOT) {
        n = emit_vse_frames(app, tx);
    } else if ((slot100 >= TFM_APP_HEALTH_SLOT) && (slot100 < (TFM_APP_HEALTH_SLOT + TFM_APP_HEALTH_FRAMES))) {
        n = emit_health(app, slot100 - TFM_APP_HEALTH_SLOT, tx);
    } else if ((slot100 == TFM_APP_SECURITY_SLOT) && (app->secoc != NULL)) {
        n = emit_security(app, tx);
    } else {
        n = 0u;
    }
    app->cycle++;
    app->slot100 = (uint8_t)((slot100 + 1u) % TFM_APP_HEALTH_PERIOD_CYCLES);
    return n;
}
