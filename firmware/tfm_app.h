/**
 * @file tfm_app.h
 * @brief The tirefm ECU application logic: CAN inputs in, estimator step,
 *        estimates and health out. No I/O, no allocation, no floating point:
 *        the same code runs in the Linux ECU (firmware/tirefm_ecu_main.c),
 *        in the simulator and log replay (in-process, virtual time), and on a
 *        Cortex-M4 (loopback CAN driver, SysTick loop; tests/target).
 *
 * One control cycle = 1 ms = one call of tfm_app_cycle(), after the frames
 * received during the cycle have been passed to tfm_app_receive().
 *
 *   tfm_app_receive(frame)  receive supervision (can/tfm_can_rx.h): DLC, E2E
 *                           CRC-8, alive counter, DBC range; only good frames
 *                           are committed, decoded once (the generated
 *                           struct of the message).
 *   tfm_app_cycle(tx)       1. timeouts (3 periods) and status snapshot;
 *                           2. inputs: the committed decoded values of every
 *                              OK / HOLD input message, converted to the
 *                              estimators' Q formats (tfm_app_signals.h,
 *                              generated from the DBC's factors and
 *                              TfmQFormat); fields of an INVALID message (never
 *                              received, timed out, tripped) or with a quality
 *                              signal "Invalid"/"Init" are marked invalid;
 *                           3. tfm_vse_step() (core/tfm_vse.h: reference
 *                              speed, loads, torque-balance Fx, mu_hat, vy,
 *                              plausibility) on the bus values, from the
 *                              first cycle in which every required input has
 *                              been received (before: TFM_WheelState* /
 *                              TFM_VehicleState Status Init, external values
 *                              only), paused (state held, external values
 *                              only, Status SafeValue) in every cycle in which
 *                              a wheel speed is invalid: tfm_vse would take
 *                              the missing speed for a sensor dropout;
 *                           4. the force estimator's inputs: every external
 *                              value that is valid, else the vehicle-state
 *                              estimate (see "Sources" below);
 *                           5. tfm_est_step() for the four wheels;
 *                           6. outputs due in this cycle, each the generated
 *                              struct of its message and its pack: TFM_Forces* and
 *                              TFM_Limits*, TFM_DriveLimits every 10 ms
 *                              (cycle % 10 == 0); TFM_WheelState* and
 *                              TFM_VehicleState every 10 ms in cycle % 10 ==
 *                              TFM_APP_VSE_SLOT (3);
 *                              TFM_Health, _HealthCalib, _HealthFaults,
 *                              _HealthTrust, _HealthVse every 100 ms (cycle %
 *                              100 == 55, 56, 57, 58, 59: never in a cycle of
 *                              the 10 ms or the vehicle-state frames);
 *                              with SecOC attached, TFM_HealthSecurity
 *                              every 100 ms (cycle % 100 ==
 *                              TFM_APP_SECURITY_SLOT, 61); each with its own
 *                              alive counter and E2E CRC-8.
 *
 * Time is the cycle count (now_us = 1000 x cycle, wrapping modulo 2^32):
 * the application is deterministic for a given sequence of (cycle, frame)
 * and bit-identical on every target.
 *
 * Sources (what a car's bus does not carry is estimated, core/tfm_vse.h;
 * the external values are optional hints, used when valid):
 *   vehicle speed  TFM_VehicleMotion VehicleSpeed when QualMotion is usable
 *                  and TFM_Accel VxUnavailable is 0 (for each axle's slips
 *                  moved with LongAccel, when QualAx is usable, to the time
 *                  of that axle's wheel-speed frame: the estimator's
 *                  axle_dvx_q16), else the reference speed VRef (invalid only
 *                  while no wheel speed is plausible);
 *   lateral speed  TFM_Accel LatSpeed with QualVy usable, else the observer's
 *                  vy;
 *   wheel loads    the load model (static + load transfer of ax, ay), or the
 *                  TFM_WheelLoads value (QualLoad usable) of a wheel when it
 *                  is within -50 % / +50 % of the model (tfm_vse: FZ_INPUT);
 *   road friction  the external value below when valid, else mu_hat of the
 *                  wheel; while its confidence c is below
 *                  c_min = tfm_app_config_t.mu_conf_min_q16 (0.5) the
 *                  fallback: mu_init + (mu_hat - mu_init) c / c_min (mu_init =
 *                  1.0, the tables' reference: toward it as the estimate
 *                  ages), MuSource Held (Status of TFM_Forces* is not
 *                  degraded by it);
 *   wheel speed    a wheel whose speed tfm_vse faults (dropout, stuck) is
 *                  invalid for the force estimator (SafeValue).
 * Brake torque: TFM_BrakePressure per wheel (QualBrake), the master cylinder
 * (TFM_BrakeMaster) as its fallback; drive torque: TFM_DriveTorque per axle,
 * split over the axle's wheels by tfm_app_config_t.differential (open: half
 * each). All three are optional inputs (TfmOptional): without them the
 * torque balance has no brake / drive torque and mu_hat holds, and tfm_vse
 * gets no ax (it could not tell braking from free rolling, where it learns
 * the accelerometer bias: its reference then uses fixed 1 g slopes).
 * If the calibration lacks the tables of tfm_vse (the mu-slip curves), the
 * vehicle-state estimators are disabled: external values only (as before
 * them), TFM_WheelState* / TFM_VehicleState SafeValue, TFM_HealthVse
 * VseDisabled. Inputs the DBC does not carry: camber (the configured static
 * camber).
 *
 * Road friction per wheel (split-mu): wheel w's mu_road is TFM_RoadMuWheels
 * Mu<w> when that message is OK / HOLD and QualMu<w> is Valid or Degraded;
 * otherwise (message absent, never received, timed out, tripped, or that
 * wheel's quality Invalid / Init) the vehicle-wide TFM_RoadTire MuRoad (with
 * QualMu) is the fallback; with neither the wheel has no valid friction input
 * and outputs its safe value. Flags: TFM_Health TimeoutRoadMuWheels (the
 * message INVALID after it has been received once: an optional input that
 * was never sent is absent, neither timed out nor counted in
 * TFM_HealthFaults Timeouts), MuFallback (some wheel uses MuRoad); Status
 * of TFM_Forces* / TFM_Limits* is Degraded for a wheel that uses MuRoad after
 * TFM_RoadMuWheels has been received once (a lost per-wheel
 * source). A vehicle that never sends TFM_RoadMuWheels runs as with MuRoad
 * alone: Status and State are not degraded by it, only MuFallback shows it.
 * Steer angle is the road-wheel angle of both front wheels.
 * TFM_Limits* FxMaxBrake = fx_max_brake; TFM_DriveLimits FxMaxDrive* =
 * fx_max_drive of each wheel, Status = the worst of the four wheels.
 *
 * Health: State Init until every input message except the optional ones
 * (TfmOptional: TFM_WheelLoads, TFM_RoadMuWheels, TFM_BrakePressure,
 * TFM_BrakeMaster, TFM_DriveTorque) has been received once, Run, Degraded
 * while some input message is INVALID (an optional one only once it has been
 * received), some wheel outputs its safe value (e.g. a quality signal
 * "Invalid"), some wheel uses the MuRoad fallback after TFM_RoadMuWheels was
 * received, or tfm_vse reports a latched plausibility fault (wheel speed,
 * brake pressure, accelerometer bias), SafeState while every wheel
 * outputs its safe value; TableId = low 16 bits of the CRC-32 of the blob's tire id
 * string, TableCrc = the blob's CRC-32, TableStatus the last calibration load
 * (tfm_app_report_calibration; Valid after init); fault counters saturate at 255.
 */
#ifndef TFM_APP_H
#define TFM_APP_H

#include <stdint.h>

#include "tfm_blob.h"
#include "tfm_can_frame.h"
#include "tfm_can_rx.h"
#include "tfm_can_secoc.h"
#include "tfm_estimator.h"
#include "tfm_vse.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Frames of a 10 ms output cycle: TFM_Forces* x4, TFM_Limits* x4, TFM_DriveLimits. */
#define TFM_APP_WHEEL_FRAMES 9u
/** Frames of the vehicle-state cycle: TFM_WheelState* x4, TFM_VehicleState. */
#define TFM_APP_VSE_FRAMES 5u
/** Most frames one cycle can emit (the 10 ms frames, the vehicle-state frames or one health frame). */
#define TFM_APP_TX_MAX TFM_APP_WHEEL_FRAMES
/** Health frames per 100 ms: TFM_Health, _HealthCalib, _HealthFaults, _HealthTrust, _HealthVse. */
#define TFM_APP_HEALTH_FRAMES 5u
#define TFM_APP_CYCLE_US 1000u
#define TFM_APP_OUTPUT_PERIOD_CYCLES 10u
#define TFM_APP_HEALTH_PERIOD_CYCLES 100u
/** cycle % 100 of TFM_Health; _HealthCalib, _HealthFaults, _HealthTrust and _HealthVse follow in the next four cycles (55..59: cycle % 10 is 5..9, never the 10 ms frames' 0 nor TFM_APP_VSE_SLOT). */
#define TFM_APP_HEALTH_SLOT 55u
/** cycle % 10 of TFM_WheelState* and TFM_VehicleState. */
#define TFM_APP_VSE_SLOT 3u
/** Alive-counter slots: the 10 ms frames, the health frames, the vehicle-state frames, TFM_HealthSecurity. */
#define TFM_APP_TX_COUNTERS (TFM_APP_WHEEL_FRAMES + TFM_APP_HEALTH_FRAMES + TFM_APP_VSE_FRAMES + 1u)
/** Plausibility of TFM_RoadMuWheels (Q16.16): the vehicle-wide MuRoad within
 *  [lowest wheel - 0.15, highest wheel + 0.15], each front wheel within 0.3
 *  of the rear wheel of its side once the car has moved one wheelbase
 *  (estimator geometry wheel_x FL - RL) + 1 m since they differ (split-mu is
 *  left / right; a wheel path is one surface, which the rear wheels reach a
 *  wheelbase after the front ones). */
#define TFM_APP_MU_VEHICLE_TOL_Q16 9830   /* 0.15 */
#define TFM_APP_MU_AXLE_TOL_Q16    19661  /* 0.3 */
#define TFM_APP_MU_TRANSIT_MARGIN_Q16 65536 /* 1 m, m Q16.16 */
/** Largest time difference (us) between VehicleSpeed and an axle's wheel
 *  speeds that the vehicle speed is moved by (two frame periods). */
#define TFM_APP_VX_ALIGN_MAX_US 20000
/** VehicleSpeed between its steps (tfm_app.c vehicle_speed_filter): at
 *  each new TFM_VehicleMotion frame the speed predicted with LongAccel over
 *  the time since the last one moves 1 / 2^TFM_APP_VX_FILTER_SHIFT of the
 *  way to the frame's value, held within TFM_APP_VX_FILTER_BAND_Q16 of it. */
#define TFM_APP_VX_FILTER_SHIFT 3u
/** Half the signal's step (0.01 m/s: DBC VehicleSpeed), m/s Q16.16, rounded down: the
 *  filtered speed never leaves the interval the sender's value stands for. */
#define TFM_APP_VX_FILTER_BAND_Q16 327
/** Frames further apart than this (us) restart the filter at the frame's value. */
#define TFM_APP_VX_FILTER_GAP_US 30000u

/** Differential of the driven axles (tfm_app_config_t.differential). */
enum {
    TFM_APP_DIFF_OPEN = 0  /**< open differential: each wheel of an axle takes half its drive torque */
};

/** Health State values (DBC VAL_ 768 State). */
enum {
    TFM_APP_STATE_INIT = 0,
    TFM_APP_STATE_RUN = 1,
    TFM_APP_STATE_DEGRADED = 2,
    TFM_APP_STATE_SAFE = 3,
    TFM_APP_STATE_CALIBRATION_FAULT = 4
};

typedef struct {
    tfm_est_config_t estimator;  /**< model, geometry, thresholds (velocity_source is forced to VEHICLE) */
    int32_t camber_q16[TFM_EST_WHEELS]; /**< static camber, rad, Q16.16 */
    tfm_vse_config_t vse;        /**< vehicle-state estimators: mass, geometry, brake gains, ... (core/tfm_vse.h) */
    uint32_t vse_enable;         /**< 1 (default): run them; 0: external values only (the bus before them) */
    uint32_t differential;       /**< TFM_APP_DIFF_OPEN (the only one; others are refused: detail.field 20) */
    int32_t mu_conf_min_q16;     /**< mu_hat confidence below which it counts as held, Q16.16, 0..1 (0.5) */
} tfm_app_config_t;

/** The application (caller-owned, about 4 KiB). Fields are private. */
typedef struct {
    tfm_est_t est;
    tfm_vse_t vse;
    tfm_vse_input_t vse_in;
    tfm_vse_output_t vse_out;
    tfm_can_rx_t rx;
    tfm_app_config_t cfg;
    tfm_est_input_t in;
    tfm_est_output_t out;
    uint32_t cycle;                 /**< cycles since init */
    uint32_t seen_inputs;           /**< bit i: input message i received once */
    uint32_t overruns;              /**< reported by the loop */
    uint32_t max_step_us;           /**< reported by the loop */
    uint32_t table_crc;
    uint16_t table_id;
    uint8_t tx_counter[TFM_APP_TX_COUNTERS]; /**< E2E P11 counters: forces x4, limits x4, drive limits, health x5, wheel state x4, vehicle state, security */
    uint8_t vse_ok;                 /**< 1: the vehicle-state estimators exist (the calibration has their tables) */
    const tfm_blob_t *vse_pending;  /**< the blob tfm_app_background switches them to; NULL: none */
    uint8_t vse_started;            /**< 1: ... and have started (every required input received once) */
    uint8_t vse_running;            /**< 1: ... and run in this cycle (every wheel speed valid) */
    int32_t inv_conf_min_q16;       /**< 1 / mu_conf_min, Q16.16 */
    uint8_t mu_estimated;           /**< bit w: wheel w's force estimate uses mu_hat (no valid external friction) */
    uint8_t fz_estimated;           /**< bit w: wheel w uses the load model (no plausible TFM_WheelLoads value) */
    uint8_t vx_estimated;           /**< 1: the vehicle speed is the reference speed */
    uint8_t vy_estimated;           /**< 1: the lateral speed is the observer's */
    uint8_t state;
    uint8_t mu_fallback;            /**< bit w: wheel w uses TFM_RoadTire MuRoad (no valid per-wheel value) */
    uint8_t mu_degraded;            /**< bit w: ... after TFM_RoadMuWheels was received once (Status Degraded) */
    uint8_t mu_implausible;         /**< TFM_RoadMuWheels refused by its plausibility check (all wheels use MuRoad) */
    uint8_t slot100;                /**< cycle modulo 100 (own counter: 2^32 is no multiple of 100) */
    /* security (docs/SECURITY.md) */
    tfm_can_secoc_t *secoc;         /**< SecOC receiver of the inputs (tfm_app_attach_secoc); NULL: off, the classic bus */
    uint32_t cal_version;           /**< the running calibration's signed version (0: unsigned) */
    uint32_t cal_refusals;          /**< calibrations refused since start */
    uint8_t table_status;           /**< TFM_HealthCalib TableStatus: the last calibration load (DBC VAL_ 769) */
    uint8_t cal_signed;             /**< 1: the running calibration's signature was verified */
    int32_t mu_transit_q16[2];      /**< path travelled (m, Q16.16) since the left / right front and rear
                                         TFM_RoadMuWheels values differ by more than TFM_APP_MU_AXLE_TOL_Q16 */
    int32_t vx_filt_q16;            /**< VehicleSpeed filtered with LongAccel, at its frame's time, m/s Q16.16 */
    uint32_t vx_filt_us;            /**< receive time of the TFM_VehicleMotion frame it belongs to */
    uint8_t vx_filt_on;             /**< 1: vx_filt_q16 follows the frames (0: restart at the next one) */
} tfm_app_t;

/** TFM_HealthSecurity goes out in this slot (cycle % 100), with SecOC on only:
 *  61 (cycle % 10 = 1: never the 10 ms frames' 0, TFM_APP_VSE_SLOT nor the
 *  health frames' 55..59). */
#define TFM_APP_SECURITY_SLOT 61u

/** Defaults: the estimator's defaults (vehicle velocities), camber 0, the
 *  vehicle-state estimators' defaults (tfm_vse_default_config) with the
 *  dOmega/dt filter at tau = 8 ms (the wheel speeds arrive every 10 ms),
 *  open differential, mu confidence threshold 0.5. */
void tfm_app_default_config(tfm_app_config_t *cfg);

/** Initialize with a validated blob. Returns TFM_EST_OK or the estimator's
 *  error (detail says which table / field); a vehicle-state configuration
 *  field out of range is TFM_EST_ERR_CONFIG with detail.field = 100 + the
 *  tfm_vse_init detail (1 mass ... 13 filter), differential 20, mu_conf_min
 *  21, vse_enable 22. A blob without the tables of tfm_vse is accepted (estimators disabled). */
tfm_est_status_t tfm_app_init(tfm_app_t *app, const tfm_blob_t *blob,
                              const tfm_app_config_t *cfg, tfm_est_detail_t *detail);

/** Supervise one received frame (at the current cycle's time). */
tfm_can_rx_result_t tfm_app_receive(tfm_app_t *app, const tfm_can_frame_t *frame);

/** Run one 1 ms cycle; writes the frames to send into tx[0..TFM_APP_TX_MAX-1]
 *  and returns how many. */
uint32_t tfm_app_cycle(tfm_app_t *app, tfm_can_frame_t tx[TFM_APP_TX_MAX]);

/** The loop reports its timing: the last step's execution time and the
 *  overrun count so far (shown in TFM_Health). */
void tfm_app_report_timing(tfm_app_t *app, uint32_t step_us, uint32_t overruns);

/** Switch to another validated blob: the force estimator takes it at the
 *  next cycle boundary (tfm_est_calibrate); the vehicle-state estimators read
 *  its friction model in the next tfm_app_background call (a slice of its
 *  own: each stays within a background slice's budget) and keep their state
 *  (reference speed, mu_hat, radii) across the switch.  The blob must outlive
 *  its use, as for tfm_est_calibrate. */
tfm_est_status_t tfm_app_calibrate(tfm_app_t *app, const tfm_blob_t *blob, tfm_est_detail_t *detail);

/** The background work tfm_app_calibrate left, one part per call: the
 *  vehicle-state estimators' switch to the new blob, then in the next call
 *  their own background part (tfm_vse_background: the gentle-braking cue's
 *  grids).  Call it after the cycle, before any other background work of the
 *  slice; returns 1 when it did work (the slice is used), 0 when nothing was
 *  pending. */
uint32_t tfm_app_background(tfm_app_t *app);

/** Authenticated inputs (can/tfm_can_secoc.h): every received frame goes
 *  through the SecOC receiver first (inputs are held until their
 *  authenticator verifies, then supervised as before), and TFM_HealthSecurity
 *  is sent every 100 ms (slot TFM_APP_SECURITY_SLOT). NULL detaches (the
 *  classic bus). The receiver stays the caller's. */
void tfm_app_attach_secoc(tfm_app_t *app, tfm_can_secoc_t *secoc);

/** The outcome of a calibration load for the health frames: table_status
 *  (DBC VAL_ 769 TableStatus: 1 Valid, else why it was refused) and, for a
 *  calibration now running, whether it is signed and its version. A refusal
 *  (table_status != 1) counts in TFM_HealthSecurity CalRefusals and leaves
 *  the running calibration's figures. */
void tfm_app_report_calibration(tfm_app_t *app, uint32_t table_status, uint32_t is_signed, uint32_t version);

/** Last estimator inputs / outputs (for tools and tests). */
const tfm_est_input_t *tfm_app_inputs(const tfm_app_t *app);
const tfm_est_output_t *tfm_app_outputs(const tfm_app_t *app);
/** Last vehicle-state estimator inputs / outputs (zero while disabled). */
const tfm_vse_input_t *tfm_app_vse_inputs(const tfm_app_t *app);
const tfm_vse_output_t *tfm_app_vse_outputs(const tfm_app_t *app);

#ifdef __cplusplus
}
#endif

#endif /* TFM_APP_H */
