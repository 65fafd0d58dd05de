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
} hs_sensors_t;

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
    double fx_rms_pct_mufz;               /**< worst wheel, % of mean mu Fz */
    double fy_rms_pct_mufz;
    double fx_rms_aligned_pct_mufz;       /**< the same against the truth at the estimate's sample time (bus latency removed) */
    double fy_rms_aligned_pct_mufz;
    double yaw_rate_dev_max_rps;
    double yaw_rate_dev_moving_max_rps;   /**< the same while vx > 2 m/s (ABS / TCS active range; the lowest-speed
                                               end, where the wheels lock below the ABS speed, left out) */
    double max_lock_time_s;               /**< longest continuous wheel lock above 2 m/s */
    int estimate_samples;                 /**< periods that entered the error statistics */
    int periods;
    int aborted;                          /**< the ECU link failed */
} hs_sim_result_t;

void hs_sim_options_default(hs_sim_options_t *o);

/** Run one scenario to its end (duration or standstill). Returns 0, or -1 if
 *  the ECU link aborted (result->aborted set). */
int hs_sim_run(const hs_scenario_t *sc, const hs_vehicle_params_t *veh,
               const hs_sim_options_t *opt, hs_sim_result_t *result);

/** Column header of the per-period CSV (one line, no newline). */
const char *hs_sim_csv_header(void);

#ifdef __cplusplus
}
#endif

#endif /* HS_SIM_H */
