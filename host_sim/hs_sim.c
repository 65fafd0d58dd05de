/**
 * @file hs_sim.c
 * @brief Closed-loop ABS/TCS simulation and its metrics; see hs_sim.h.
 */
#include "hs_sim.h"

#include <math.h>
#include <string.h>

#define HS_GRAVITY 9.80665
#define HS_PERIOD_S 0.001
#define HS_STATS_MIN_SPEED_MPS 2.0
#define HS_STOP_SPEED_MPS 0.1

void hs_sim_options_default(hs_sim_options_t *o)
{
    memset(o, 0, sizeof *o);
    o->substeps = 5;
    o->pressure_kpa = 230.0;
    o->csv_decimation = 1;
    o->force_controller = -1;
}

const char *hs_sim_csv_header(void)
{
    return "time_s,x_m,vx_mps,vy_mps,yaw_rate_rps,"
           "wheel_speed_fl_mps,wheel_speed_fr_mps,wheel_speed_rl_mps,wheel_speed_rr_mps,"
           "slip_fl,slip_fr,slip_rl,slip_rr,"
           "brake_fl_bar,brake_fr_bar,brake_rl_bar,brake_rr_bar,drive_torque_nm,"
           "fz_fl_n,fz_fr_n,fz_rl_n,fz_rr_n,"
           "fx_true_fl_n,fx_true_fr_n,fx_true_rl_n,fx_true_rr_n,"
           "fx_est_fl_n,fx_est_fr_n,fx_est_rl_n,fx_est_rr_n,"
           "fy_true_fl_n,fy_true_fr_n,fy_true_rl_n,fy_true_rr_n,"
           "fy_est_fl_n,fy_est_fr_n,fy_est_rl_n,fy_est_rr_n,"
           "utilization_fl,utilization_fr,utilization_rl,utilization_rr,"
           "target_slip_fl,target_slip_fr,target_slip_rl,target_slip_rr,"
           "mu_fl,mu_fr,mu_rl,mu_rr,"
           "slip_angle_fl_rad,slip_angle_fr_rad,slip_angle_rl_rad,slip_angle_rr_rad";
}

typedef struct {
    const hs_scenario_t *sc;
} road_ctx_t;

static double road_mu(void *ctx, int wheel, double x_m, double y_m)
{
    (void)y_m;
    const road_ctx_t *r = ctx;
    return hs_scenario_mu(r->sc, wheel, x_m);
}

static void write_csv_row(FILE *f, const hs_vehicle_state_t *s,
                          const hs_vehicle_truth_t *truth, const hs_estimates_t *est,
                          double drive_torque, int controller)
{
    fprintf(f, "%.4f,%.3f,%.4f,%.4f,%.5f", s->time_s, s->x_m, s->vx_mps, s->vy_mps, s->yaw_rate_rps);
    for (int w = 0; w < HS_WHEELS; w++) fprintf(f, ",%.4f", s->omega_rps[w] * s->rolling_radius_m[w]);
    for (int w = 0; w < HS_WHEELS; w++) fprintf(f, ",%.5f", truth->tire_in[w].slip_ratio);
    for (int w = 0; w < HS_WHEELS; w++) fprintf(f, ",%.2f", s->brake_bar[w]);
    fprintf(f, ",%.1f", drive_torque);
    for (int w = 0; w < HS_WHEELS; w++) fprintf(f, ",%.1f", truth->tire_in[w].fz_n);
    for (int w = 0; w < HS_WHEELS; w++) fprintf(f, ",%.1f", truth->tire_out[w].fx_n);
    for (int w = 0; w < HS_WHEELS; w++) fprintf(f, ",%.1f", est->valid[w] ? est->fx_n[w] : NAN);
    for (int w = 0; w < HS_WHEELS; w++) fprintf(f, ",%.1f", truth->tire_out[w].fy_n);
    for (int w = 0; w < HS_WHEELS; w++) fprintf(f, ",%.1f", est->valid[w] ? est->fy_n[w] : NAN);
    for (int w = 0; w < HS_WHEELS; w++) fprintf(f, ",%.4f", est->valid[w] ? est->utilization[w] : NAN);
    for (int w = 0; w < HS_WHEELS; w++) {
        double target = controller == HS_CTRL_TCS ? est->peak_slip_drive[w] : -est->peak_slip_brake[w];
        fprintf(f, ",%.4f", est->valid[w] ? target : NAN);
    }
    for (int w = 0; w < HS_WHEELS; w++) fprintf(f, ",%.3f", truth->tire_in[w].road_mu);
    for (int w = 0; w < HS_WHEELS; w++) fprintf(f, ",%.5f", truth->tire_in[w].slip_angle_rad);
    fputc('\n', f);
}

int hs_sim_run(const hs_scenario_t *sc, const hs_vehicle_params_t *veh,
               const hs_sim_options_t *opt, hs_sim_result_t *res)
{
    memset(res, 0, sizeof *res);
    res->stop_distance_m = -1.0;
    res->stop_time_s = -1.0;

    const int controller = opt->force_controller >= 0 ? opt->force_controller : (int)sc->controller;
    const double brake_demand = opt->brake_bar_override > 0.0 ? opt->brake_bar_override : sc->brake_bar;
    const int braking_run = brake_demand > 0.0;
    const double wheelbase = veh->cg_to_front_m + veh->cg_to_rear_m;

    hs_vehicle_state_t st;
    hs_vehicle_init(veh, sc->initial_speed_mps, &st);
    road_ctx_t road = {sc};

    hs_abs_params_t abs_p;
    hs_abs_params_default(&abs_p);
    abs_p.wheel_radius_m = veh->wheel_radius_m;
    abs_p.wheel_inertia_kgm2 = veh->wheel_inertia_kgm2;
    hs_abs_state_t abs_s;
    hs_tcs_params_t tcs_p;
    hs_tcs_params_default(&tcs_p);
    tcs_p.rear_wheel_drive = veh->rear_wheel_drive;
    hs_tcs_state_t tcs_s;
    hs_tcs_reset(&tcs_s);

    /* truth at the start: one zero-length evaluation fills the loads */
    hs_vehicle_truth_t truth;
    memset(&truth, 0, sizeof truth);
    {
        hs_vehicle_input_t idle;
        memset(&idle, 0, sizeof idle);
        hs_vehicle_state_t probe = st;
        hs_vehicle_step(veh, &probe, &idle, 1e-9, 1, opt->tire, opt->tire_ctx, road_mu, &road, &truth);
        for (int w = 0; w < HS_WHEELS; w++) { /* start free rolling on the tire's own radius */
            st.rolling_radius_m[w] = probe.rolling_radius_m[w];
            st.omega_rps[w] = st.vx_mps / st.rolling_radius_m[w];
        }
    }
    double mu0 = 0.0;
    for (int w = 0; w < HS_WHEELS; w++) {
        mu0 += 0.25 * truth.tire_in[w].road_mu;
    }
    res->mu_g_bound_m = sc->initial_speed_mps * sc->initial_speed_mps / (2.0 * mu0 * HS_GRAVITY);

    hs_estimates_t est;
    memset(&est, 0, sizeof est);
    for (int w = 0; w < HS_WHEELS; w++) {
        est.sample_period[w] = -1;
    }
    int abs_started = 0;
    double brake_x0 = 0.0, drive_x0 = 0.0;
    double path_m = 0.0, brake_path0 = 0.0; /* distance along the path */
    double slip_sum = 0.0;
    long slip_n = 0;
    double fx_sq[HS_WHEELS] = {0}, fy_sq[HS_WHEELS] = {0}, mufz_sum[HS_WHEELS] = {0};
    double fx_sq_al[HS_WHEELS] = {0}, fy_sq_al[HS_WHEELS] = {0};
    long al_n[HS_WHEELS] = {0};
    enum { HISTORY = 64 };
    static double hist_fx[HISTORY][HS_WHEELS], hist_fy[HISTORY][HS_WHEELS];
    double lock_time[HS_WHEELS] = {0};
    long est_n[HS_WHEELS] = {0};
    const long n_periods = (long)ceil(sc->duration_s / HS_PERIOD_S);

    for (long k = 0; k < n_periods; k++) {
        const double t = (double)k * HS_PERIOD_S;
        hs_vehicle_input_t in;
        memset(&in, 0, sizeof in);
        in.steer_rad = t >= sc->steer_start_s ? sc->steer_rad : 0.0;
        if (sc->steer_rad == 0.0) {
            /* straight-line scenarios: a driver who holds the lane (heading
             * and yaw-rate feedback, +-0.15 rad at the road wheels), as a test
             * driver does on split-mu */
            const double steer = -(1.2 * st.yaw_rad + 0.25 * st.yaw_rate_rps + 0.05 * st.y_m);
            in.steer_rad = fmax(-0.15, fmin(0.15, steer));
        }
        in.driver_brake_bar = (braking_run && t >= sc->brake_start_s) ? brake_demand : 0.0;
        const double driver_torque = t >= sc->drive_start_s ? sc->drive_torque_nm : 0.0;
        if (braking_run && t >= sc->brake_start_s && brake_x0 == 0.0) {
            brake_x0 = st.x_m + 1e-12;
            brake_path0 = path_m;
        }
        if (sc->drive_torque_nm > 0.0 && t >= sc->drive_start_s && drive_x0 == 0.0) {
            drive_x0 = st.x_m + 1e-12;
        }

        /* sensors: truth sampled at t */
        hs_sensors_t sens;
        memset(&sens, 0, sizeof sens);
        sens.time_s = t;
        sens.vehicle_speed_mps = st.vx_mps;
        sens.lateral_speed_mps = st.vy_mps;
        sens.yaw_rate_rps = st.yaw_rate_rps;
        sens.long_accel_mps2 = st.ax_mps2;
        sens.lat_accel_mps2 = st.ay_mps2;
        sens.steer_rad = in.steer_rad;
        sens.road_mu = 10.0;
        for (int w = 0; w < HS_WHEELS; w++) {
            sens.wheel_omega_rps[w] = st.omega_rps[w];
            sens.fz_n[w] = truth.tire_in[w].fz_n;
            sens.pressure_kpa[w] = opt->pressure_kpa;
            sens.road_mu = fmin(sens.road_mu, truth.tire_in[w].road_mu);
            sens.road_mu_wheel[w] = truth.tire_in[w].road_mu; /* the road model's friction under the wheel */
        }
        sens.road_mu_wheel_valid = opt->vehicle_mu_only ? 0 : 1;
        if (opt->ecu.exchange != NULL) {
            if (opt->ecu.exchange(opt->ecu.ctx, &sens, &est) < 0) {
                res->aborted = 1;
                return -1;
            }
        }

        for (int w = 0; w < HS_WHEELS; w++) {
            hist_fx[k % HISTORY][w] = truth.tire_out[w].fx_n;
            hist_fy[k % HISTORY][w] = truth.tire_out[w].fy_n;
        }
        /* statistics of the estimate against the truth at the same instant */
        if (opt->ecu.exchange != NULL && fabs(st.vx_mps) > HS_STATS_MIN_SPEED_MPS) {
            for (int w = 0; w < HS_WHEELS; w++) {
                if (!est.valid[w]) {
                    continue;
                }
                const double dfx = est.fx_n[w] - truth.tire_out[w].fx_n;
                const double dfy = est.fy_n[w] - truth.tire_out[w].fy_n;
                fx_sq[w] += dfx * dfx;
                fy_sq[w] += dfy * dfy;
                res->fx_max_n[w] = fmax(res->fx_max_n[w], fabs(dfx));
                res->fy_max_n[w] = fmax(res->fy_max_n[w], fabs(dfy));
                mufz_sum[w] += truth.tire_in[w].road_mu * truth.tire_in[w].fz_n;
                est_n[w]++;
                const long sp = est.sample_period[w];
                if (sp >= 0 && sp <= k && k - sp < HISTORY) {
                    const double ax = est.fx_n[w] - hist_fx[sp % HISTORY][w];
                    const double ay = est.fy_n[w] - hist_fy[sp % HISTORY][w];
                    fx_sq_al[w] += ax * ax;
                    fy_sq_al[w] += ay * ay;
                    al_n[w]++;
                }
            }
        }

        /* controllers */
        hs_control_input_t ci;
        memset(&ci, 0, sizeof ci);
        ci.vehicle_speed_mps = st.vx_mps;
        for (int w = 0; w < HS_WHEELS; w++) {
            ci.wheel_speed_mps[w] = st.omega_rps[w] * st.rolling_radius_m[w];
            ci.peak_slip_brake[w] = est.peak_slip_brake[w];
            ci.peak_slip_drive[w] = est.peak_slip_drive[w];
            ci.max_fx_n[w] = est.max_fx_brake_n[w];
            ci.fz_n[w] = sens.fz_n[w];
            ci.estimate_valid[w] = opt->ecu.exchange != NULL && est.valid[w];
            in.valve[w] = HS_VALVE_BUILD;
        }
        if (controller == HS_CTRL_ABS) {
            if (!abs_started) {
                hs_abs_reset(&abs_s, &ci);
                abs_started = 1;
            }
            hs_abs_step(&abs_p, &abs_s, &ci, HS_PERIOD_S, in.valve);
        }
        in.drive_torque_nm = driver_torque;
        if (controller == HS_CTRL_TCS) {
            in.drive_torque_nm = hs_tcs_step(&tcs_p, &tcs_s, &ci, driver_torque, HS_PERIOD_S);
        }

        hs_vehicle_step(veh, &st, &in, HS_PERIOD_S, opt->substeps, opt->tire, opt->tire_ctx,
                        road_mu, &road, &truth);
        res->periods++;
        path_m += HS_PERIOD_S * hypot(st.vx_mps, st.vy_mps);

        const double v = st.vx_mps;
        for (int w = 0; w < HS_WHEELS; w++) {
            const int locked = v > HS_STATS_MIN_SPEED_MPS && st.omega_rps[w] * st.rolling_radius_m[w] < 0.1 * v;
            lock_time[w] = locked ? lock_time[w] + HS_PERIOD_S : 0.0;
            res->max_lock_time_s = fmax(res->max_lock_time_s, lock_time[w]);
        }
        if (v > HS_STATS_MIN_SPEED_MPS) {
            const int driven_first = veh->rear_wheel_drive ? HS_RL : HS_FL;
            for (int w = 0; w < HS_WHEELS; w++) {
                const double kappa = truth.tire_in[w].slip_ratio;
                int counted = 0;
                if (braking_run && t >= sc->brake_start_s) {
                    counted = 1;
                } else if (!braking_run && sc->drive_torque_nm > 0.0 && t >= sc->drive_start_s &&
                           w >= driven_first && w < driven_first + 2) {
                    counted = 1;
                }
                if (counted) {
                    slip_sum += fabs(kappa);
                    slip_n++;
                    res->peak_slip = fmax(res->peak_slip, fabs(kappa));
                }
            }
        }
        const double yaw_ref = st.vx_mps * in.steer_rad / wheelbase;
        res->yaw_rate_dev_max_rps = fmax(res->yaw_rate_dev_max_rps, fabs(st.yaw_rate_rps - yaw_ref));
        if (v > HS_STATS_MIN_SPEED_MPS) {
            res->yaw_rate_dev_moving_max_rps = fmax(res->yaw_rate_dev_moving_max_rps, fabs(st.yaw_rate_rps - yaw_ref));
        }

        if (opt->csv != NULL && (k % (opt->csv_decimation > 0 ? opt->csv_decimation : 1)) == 0) {
            write_csv_row(opt->csv, &st, &truth, &est, in.drive_torque_nm, controller);
        }
        if (braking_run && t >= sc->brake_start_s && v <= HS_STOP_SPEED_MPS) {
            res->stop_distance_m = path_m - brake_path0;
            res->stop_time_s = st.time_s - sc->brake_start_s;
            break;
        }
    }
    res->final_speed_mps = st.vx_mps;
    res->distance_m = st.x_m - (braking_run ? brake_x0 : drive_x0);
    res->mean_slip = slip_n > 0 ? slip_sum / (double)slip_n : 0.0;
    for (int w = 0; w < HS_WHEELS; w++) {
        if (est_n[w] > 0) {
            res->fx_rms_n[w] = sqrt(fx_sq[w] / (double)est_n[w]);
            res->fy_rms_n[w] = sqrt(fy_sq[w] / (double)est_n[w]);
            const double mufz = mufz_sum[w] / (double)est_n[w];
            res->mufz_mean_n[w] = mufz;
            if (mufz > 0.0) {
                res->fx_rms_pct_wheel[w] = 100.0 * res->fx_rms_n[w] / mufz;
                res->fx_max_pct_wheel[w] = 100.0 * res->fx_max_n[w] / mufz;
                res->fy_rms_pct_wheel[w] = 100.0 * res->fy_rms_n[w] / mufz;
                res->fy_max_pct_wheel[w] = 100.0 * res->fy_max_n[w] / mufz;
                res->fx_rms_pct_mufz = fmax(res->fx_rms_pct_mufz, res->fx_rms_pct_wheel[w]);
                res->fy_rms_pct_mufz = fmax(res->fy_rms_pct_mufz, res->fy_rms_pct_wheel[w]);
                if (al_n[w] > 0) {
                    res->fx_rms_aligned_pct_mufz = fmax(res->fx_rms_aligned_pct_mufz,
                                                        100.0 * sqrt(fx_sq_al[w] / (double)al_n[w]) / mufz);
                    res->fy_rms_aligned_pct_mufz = fmax(res->fy_rms_aligned_pct_mufz,
                                                        100.0 * sqrt(fy_sq_al[w] / (double)al_n[w]) / mufz);
                }
            }
            res->estimate_samples += (int)est_n[w];
        }
    }
    return 0;
}
