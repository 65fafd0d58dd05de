/**
 * @file hs_sim.h
 * @brief Closed-loop simulation: vehicle + truth tires -> sensors -> the ECU
 *        under test (through an exchange function, normally CAN frames per
 *        can/tirefm.dbc) -> estimates -> reference ABS/TCS -> actuators.
 *
 * Timing: one control period is 1 ms. In period k the sim samples the sensors
 * at t_k, hands them to the ECU link, receives the newest estimates the ECU
 * has published, runs the controller, and integrates the vehicle to t_{k+1}.
 * The ECU link decides what the bus does (frame periods, latency).
 *
 * Driver: the scenario's steer angle; in straight-line scenarios (steer 0) a
 * lane-holding driver (heading, yaw-rate and lateral-offset feedback,
 * +-0.15 rad) as a test driver on split-mu.
 *
 * Metrics (one summary row per run; see hs_sim_result_t): stopping distance
 * (along the path) and time from brake onset to vx <= 0.1 m/s, against the mu g bound
 * v0^2 / (2 mu g) (mu = mean road friction under the wheels at the start) and,
 * when the caller runs it, a locked-wheel reference; mean and peak braking
 * (or driving) slip while |vx| > 2 m/s; estimator error against truth
 * (RMS and max of Fx and Fy per wheel, in N and in % of the wheel's mean
 * mu Fz, mu being the road friction under that wheel (on split-mu the low
 * side is measured against its own 0.2 Fz, not the vehicle's), over the
 * periods where the estimate is valid and |vx| > 2 m/s; also "aligned":
 * against the truth of the period whose wheel-speed sample the estimate was
 * computed from, which removes the 10 ms frame schedule's latency and leaves
 * the estimator's own error); peak yaw-rate
 * deviation from the kinematic reference v delta / L; the longest time a
 * wheel stayed locked (omega re < 0.1 v) above 2 m/s.
 *
 * Ownership: caller-owned structs; the CSV file (optional) is opened and
 * closed by hs_sim_run.
 */
#ifndef HS_SIM_H
#define HS_SIM_H

#include <stdio.h>

#include "hs_control.h"
#include "hs_scenario.h"
#include "hs_sensors.h"
#include "hs_vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

/** What the sensors report each period (truth, quantized by the CAN link). */
typedef struct {
    double time_s;
    double wheel_omega_rps[HS_WHEELS];
    double vehicle_speed_mps;
    double lateral_speed_mps;        /**< at the reference point (a side-slip observer; truth here) */
    double yaw_rate_rps;
    double long_accel_mps2, lat_accel_mps2;
    double steer_rad;
    double fz_n[HS_WHEELS];          /**< wheel loads (from a load estimator; truth here) */
    double road_mu;                  /**< vehicle-wide road friction potential (TFM_RoadTire MuRoad): the lowest under the
                                          wheels (the module's fallback when no per-wheel value is valid) */
    double road_mu_wheel[HS_WHEELS]; /**< road friction potential under each wheel (TFM_RoadMuWheels; truth here) */
    int road_mu_wheel_valid;         /**< 1: send TFM_RoadMuWheels with road_mu_wheel; 0: do not send it (a vehicle
                                          without per-wheel friction: the module uses road_mu for every wheel) */
    double pressure_kpa[HS_WHEELS];
    /* the torque-balance inputs (TFM_BrakePressure, TFM_BrakeMaster, TFM_DriveTorque) */
    int torque_inputs;               /**< 1: send the three messages below; 0: not (a bus without them) */
    double brake_kpa[HS_WHEELS];     /**< wheel-circuit brake pressures */
    double master_kpa;               /**< master-cylinder pressure */
    double drive_axle_nm[2];         /**< drive torque at the wheels of the front / rear axle */
    unsigned hints_absent;           /**< HS_HINT_* bits of the hints NOT on the bus (0: every hint sent, with
                                          the values above) */
} hs_sensors_t;

/** Diagnosis (hs_sim_options_t.exact, tirefm_sim --exact): single signals of the
 *  estimated / mu-free mode taken exact from the plant, to measure what each
 *  real sensor or estimate costs.  ECU side: the bus signals as the truth-fed
 *  mode sends them; ABS side: the reference ABS's inputs as in truth-fed (it
 *  then uses the truth: a diagnosis, never a mode of the product). */
enum {
    HS_EXACT_TONE = 1u << 0,      /**< wheel speeds on the bus: the plant's Omega (no tone wheel) */
    HS_EXACT_ACCEL = 1u << 1,     /**< ax, ay, yaw rate: no noise (nor bias) */
    HS_EXACT_BRAKE = 1u << 2,     /**< wheel-circuit pressures: no gain error, no noise */
    HS_EXACT_DRIVE = 1u << 3,     /**< master-cylinder pressure and drive torque: no noise, no torque error */
    HS_EXACT_ABS_WHEEL = 1u << 4, /**< the ABS's wheel speeds: Omega x the rolling radius, differentiated per
                                       period by the ABS (no tone wheel, no conditioning) */
    HS_EXACT_ABS_VX = 1u << 5,    /**< the ABS's speed reference: the vehicle speed (not the module's v_ref) */
    HS_EXACT_ABS_FZ = 1u << 6,    /**< the ABS's wheel loads: the truth (not the module's estimate) */
    HS_EXACT_ALL = 0x7Fu
};

/** The optional hints of the bus (hs_sensors_t.hints_absent, hs_sim_options_t.truth_hints). */
enum {
    HS_HINT_VX = 1u << 0,     /**< TFM_VehicleMotion VehicleSpeed (absent: VxUnavailable 1, VehicleSpeed 0) */
    HS_HINT_VY = 1u << 1,     /**< TFM_Accel LatSpeed (absent: QualVy Invalid, LatSpeed 0) */
    HS_HINT_LOADS = 1u << 2,  /**< TFM_WheelLoads (absent: not sent) */
    HS_HINT_MU = 1u << 3,     /**< TFM_RoadTire MuRoad and TFM_RoadMuWheels (absent: QualMu Invalid, MuRoad 0,
                                   TFM_RoadMuWheels not sent) */
    HS_HINT_ALL = 0xFu
};

/** How the simulated car's bus is fed (hs_sim_options_t.mode). */
typedef enum {
    HS_MODE_ESTIMATED = 0,  /**< real sensors, no truth on the bus (except the scenario's truth_on_bus);
                                 the ABS / TCS on the module's reference speed, loads and limits */
    HS_MODE_TRUTH_FED = 1,  /**< exact sensors and every hint from the truth (the bus before issue 17);
                                 the controllers on the truth speed and loads */
    HS_MODE_MU_FREE = 2     /**< real sensors, no truth; a threshold ABS that uses no friction
                                 (hs_control.h, hs_abs_threshold_step) */
} hs_mode_t;

/** What the ECU publishes (decoded from its output frames). */
typedef struct {
    int valid[HS_WHEELS];            /**< the wheel's estimate is usable (status not invalid) */
    double fx_n[HS_WHEELS], fy_n[HS_WHEELS], mz_nm[HS_WHEELS];
    double utilization[HS_WHEELS];
    double peak_slip_brake[HS_WHEELS];   /**< |kappa| of the braking peak (> 0) */
    double peak_slip_drive[HS_WHEELS];   /**< kappa of the driving peak (> 0) */
    double max_fx_brake_n[HS_WHEELS], max_fx_drive_n[HS_WHEELS], max_fy_n[HS_WHEELS];
    unsigned status[HS_WHEELS];
    long sample_period[HS_WHEELS];   /**< period whose wheel-speed sample the estimate was computed from (-1 unknown) */
    /* vehicle-state estimates (TFM_WheelState*, TFM_VehicleState) */
    int vse_valid[HS_WHEELS];        /**< TFM_WheelState<w> status Valid or Degraded */
    double mu_hat[HS_WHEELS], mu_conf[HS_WHEELS];
    double fz_est_n[HS_WHEELS], fx_torque_n[HS_WHEELS];
    unsigned mu_source[HS_WHEELS];   /**< 0 External, 1 Estimated, 2 Held, 3 None */
    int v_ref_valid;                 /**< TFM_VehicleState status Valid or Degraded */
    double v_ref_mps, vy_mps, vy_quality;
    int vehicle_state_new;           /**< 1: a TFM_VehicleState frame arrived in this period */
    int wheel_state_new;             /**< 1: TFM_WheelState frames arrived in this period */
} hs_estimates_t;

/** The ECU under test. exchange() is called once per period; returns 0, or
 *  a negative value to abort the run (error text in the link's own log). */
typedef struct {
    void *ctx;
    int (*exchange)(void *ctx, const hs_sensors_t *sensors, hs_estimates_t *estimates);
} hs_ecu_link_t;

typedef struct {
    hs_tire_fn tire;                 /**< truth tire forces */
    void *tire_ctx;
    hs_ecu_link_t ecu;               /**< exchange == NULL: no ECU, controllers use fallbacks */
    int substeps;                    /**< vehicle sub-steps per 1 ms (5: 0.2 ms, stable for the wheel spin mode above 1 m/s) */
    double pressure_kpa;             /**< tire pressure reported by the sensors */
    FILE *csv;                       /**< per-period trace, or NULL */
    int csv_decimation;              /**< write every Nth period (>= 1) */
    int force_controller;            /**< -1: the scenario's; else hs_controller_t */
    double brake_bar_override;       /**< > 0: replaces the scenario's brake demand */
    int vehicle_mu_only;             /**< 1: do not send the per-wheel road friction (TFM_RoadMuWheels), only the
                                          vehicle-wide lowest MuRoad (the bus before per-wheel friction) */
    int mode;                        /**< hs_mode_t (HS_MODE_ESTIMATED) */
    unsigned truth_hints;            /**< HS_HINT_* sent from the truth in the estimated and mu-free modes (the
                                          scenario's truth_on_bus; every hint in truth-fed) */
    hs_sensor_config_t sensors;      /**< the real sensors of the estimated and mu-free modes */
    unsigned exact;                  /**< HS_EXACT_* (0): diagnosis, single signals of those modes exact */
    int axle_only;                   /**< -1 both axles brake; 0 / 1: only the front / rear axle (the other's
                                          valves dump; the constant-pressure runs of the adhesion search) */
} hs_sim_options_t;

typedef struct {
    double stop_distance_m, stop_time_s;  /**< from brake onset; < 0 if not stopped */
    double mu_g_bound_m;                  /**< v0^2 / (2 mu g) */
    double distance_m;                    /**< travelled in the run (TCS: from drive onset) */
    double final_speed_mps;
    double mean_slip, peak_slip;          /**< braking runs: |kappa| of braked wheels; TCS: driven wheels */
    double fx_rms_n[HS_WHEELS], fx_max_n[HS_WHEELS];
    double fy_rms_n[HS_WHEELS], fy_max_n[HS_WHEELS];
    double mufz_mean_n[HS_WHEELS];        /**< mean of the wheel's own road mu x Fz over the error statistics */
    double fx_rms_pct_wheel[HS_WHEELS], fx_max_pct_wheel[HS_WHEELS]; /**< fx_rms_n, fx_max_n in % of mufz_mean_n */
    double fy_rms_pct_wheel[HS_WHEELS], fy_max_pct_wheel[HS_WHEELS];
    double fx_rms_pct_mufz;               /**< worst wheel, % of mean mu Fz (the force statistics above leave out
                                               the 30 ms after any wheel's road friction changed) */
    double fy_rms_pct_mufz;
    double fx_rms_aligned_pct_mufz;       /**< the same against the truth at the estimate's sample time (bus latency removed) */
    double fy_rms_aligned_pct_mufz;
    double yaw_rate_dev_max_rps;
    double yaw_rate_dev_moving_max_rps;   /**< the same while vx > 2 m/s (ABS / TCS active range; the lowest-speed
                                               end, where the wheels lock below the ABS speed, left out) */
    double max_lock_time_s;               /**< longest continuous wheel lock above 2 m/s */
    int estimate_samples;                 /**< periods that entered the error statistics */
    /* vehicle-state estimates against the truth (from the TFM_WheelState* / TFM_VehicleState frames) */
    double mu_hat_rms_error[HS_WHEELS];   /**< while |vx| > 2 m/s; -1 without samples */
    double mu_step_detect_ms[HS_WHEELS];  /**< from the wheel reaching a new surface until |mu_hat - mu| <= 0.1
                                               for good (while |vx| > 2 m/s); -1 no step under that wheel,
                                               -2 not settled by the end */
    double mu_brake_detect_ms[HS_WHEELS]; /**< braking runs: from the brake onset until |mu_hat - mu| <= 0.1 for
                                               good (the split-mu goal: within 300 ms); 0 right from the onset,
                                               -1 no braking run, -2 not settled by the end */
    double mu_min_ratio_confident;        /**< min mu_hat / mu while the confidence >= 0.5 (-1 none) */
    double mu_class_error;                /**< share of braking samples whose mu_hat >= 0.8 differs from mu >= 0.8
                                               (the high / low classification; -1 none) */
    double v_ref_max_error_mps;           /**< |VRef - vx| while vx > 2 m/s (-1 none) */
    double v_ref_goal_ratio;              /**< max of that error / max(2 % vx (3 % when mu < 0.3), 0.3 m/s) */
    double fz_max_error_pct;              /**< |FzEst - Fz| in % of the axle's static wheel load, max (-1 none) */
    double t_45_15_s;                     /**< braking time from 45 to 15 km/h (-1 not reached) */
    double t_40_20_s;                     /**< from 40 to 20 km/h (-1 not reached) */
    double abs_cycles_per_s;              /**< mu-free mode: DUMP phases per wheel and second of ABS braking */
    int periods;
    int aborted;                          /**< the ECU link failed */
} hs_sim_result_t;

void hs_sim_options_default(hs_sim_options_t *o);

/** Run one scenario to its end (duration or standstill). Returns 0, or -1 if
 *  the ECU link aborted (result->aborted set). */
int hs_sim_run(const hs_scenario_t *sc, const hs_vehicle_params_t *veh,
               const hs_sim_options_t *opt, hs_sim_result_t *result);

/**
 * Adhesion utilisation (UN ECE R13-H, Annex 6, Appendix 2): the same car's
 * best non-locking braking of each axle alone on a uniform road of friction
 * mu, found by a search over constant pressures: from 50 km/h, only that
 * axle braked, the pressure bisected (10 steps in 0 .. brake_max_bar) for the
 * highest one at which no wheel locks (omega re < 0.1 v above 2 m/s); z =
 * 0.566 / t with t the 40 -> 20 km/h time, the best z of the non-locking
 * runs. Then k_f = (z_f P g - 0.015 F_r) / (F_f + h/E z_f P g),
 * k_r = (z_r P g - 0.015 F_f) / (F_r - h/E z_r P g) (the regulation's
 * formulae: P mass, F_f / F_r static axle loads, h CG height, E wheelbase).
 * opt: the plant (tire, substeps); its ECU is not used.
 */
typedef struct {
    double z_front, z_rear;        /**< best non-locking deceleration ratio of each axle alone */
    double p_front_bar, p_rear_bar;/**< the pressures of those runs */
    double k_front, k_rear;        /**< the adhesion coefficients of the axles */
    int runs;
} hs_adhesion_ref_t;

int hs_adhesion_reference(const hs_vehicle_params_t *veh, const hs_sim_options_t *opt, double mu,
                          hs_adhesion_ref_t *ref);

/** epsilon = z_AL / k_M with z_AL = 0.849 / t_45_15 of an ABS stop and
 *  k_M = (k_f F_fdyn + k_r F_rdyn) / (P g), F_fdyn = F_f + h/E z_AL P g,
 *  F_rdyn = F_r - h/E z_AL P g. -1 if t_45_15 <= 0. *k_m_out may be NULL. */
double hs_adhesion_utilisation(const hs_vehicle_params_t *veh, const hs_adhesion_ref_t *ref, double t_45_15_s,
                               double *k_m_out);

/** Column header of the per-period CSV (one line, no newline). */
const char *hs_sim_csv_header(void);

#ifdef __cplusplus
}
#endif

#endif /* HS_SIM_H */
