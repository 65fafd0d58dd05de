/**
 * @file hs_sim.c
 * @brief Closed-loop ABS/TCS simulation and its metrics; see hs_sim.h.
 */
#include "hs_sim.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define HS_GRAVITY 9.80665
#define HS_PERIOD_S 0.001
#define HS_STATS_MIN_SPEED_MPS 2.0
/* the force-error statistics leave out every wheel's samples for this long
 * after a wheel's road friction changed (the truth steps at once, with the
 * load transfer it causes on the other axle; the bus carries the new surface
 * and loads within a frame period and the estimate follows; issue 16 states
 * the mu-step accuracy "outside the 30 ms after a step") */
#define HS_STATS_STEP_HOLD_S 0.030
#define HS_STOP_SPEED_MPS 0.1

void hs_sim_options_default(hs_sim_options_t *o)
{
    memset(o, 0, sizeof *o);
    o->substeps = 5;
    o->pressure_kpa = 230.0;
    o->csv_decimation = 1;
    o->force_controller = -1;
    o->mode = HS_MODE_ESTIMATED;
    o->truth_hints = 0u;
    hs_sensor_config_default(&o->sensors);
    o->axle_only = -1;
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
           "slip_angle_fl_rad,slip_angle_fr_rad,slip_angle_rl_rad,slip_angle_rr_rad,"
           "v_ref_mps,mu_hat_fl,mu_hat_fr,mu_hat_rl,mu_hat_rr,"
           "mu_conf_fl,mu_conf_fr,mu_conf_rl,mu_conf_rr,"
           "fx_torque_fl_n,fx_torque_fr_n,fx_torque_rl_n,fx_torque_rr_n,"
           "fz_est_fl_n,fz_est_fr_n,fz_est_rl_n,fz_est_rr_n";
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
    fprintf(f, ",%.4f", est->v_ref_valid ? est->v_ref_mps : NAN);
    for (int w = 0; w < HS_WHEELS; w++) fprintf(f, ",%.4f", est->vse_valid[w] ? est->mu_hat[w] : NAN);
    for (int w = 0; w < HS_WHEELS; w++) fprintf(f, ",%.4f", est->vse_valid[w] ? est->mu_conf[w] : NAN);
    for (int w = 0; w < HS_WHEELS; w++) fprintf(f, ",%.1f", est->vse_valid[w] ? est->fx_torque_n[w] : NAN);
    for (int w = 0; w < HS_WHEELS; w++) fprintf(f, ",%.1f", est->vse_valid[w] ? est->fz_est_n[w] : NAN);
    fputc('\n', f);
}

/* The time from t0 until |mu_hat - mu| <= 0.1 for good, ms (summary's
 * mu_step_detect_ms, mu_brake_detect_ms): last_bad the last sample outside
 * 0.1, last the last sample; -1 no origin (t0 < 0), -2 not settled by the
 * end, 0 within 0.1 from t0 on. */
static double settle_ms(double t0, double last_bad, double last)
{
    double ms;
    if (t0 < 0.0) {
        ms = -1.0;
    } else if (last_bad >= last && last_bad >= t0) {
        ms = -2.0;
    } else {
        ms = last_bad < t0 ? 0.0 : 1000.0 * (last_bad - t0) + 1.0;
    }
    return ms;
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
    const int truth_fed = opt->mode == HS_MODE_TRUTH_FED;
    const int mu_free = opt->mode == HS_MODE_MU_FREE;
    hs_sensor_state_t sensor;
    {
        double om0[HS_WHEELS];
        for (int w = 0; w < HS_WHEELS; w++) {
            om0[w] = st.omega_rps[w];
        }
        hs_sensor_init(&sensor, &opt->sensors, om0);
    }
    hs_abs_threshold_params_t thr_p;
    hs_abs_threshold_params_default(&thr_p);
    hs_abs_threshold_state_t thr_s;
    memset(&thr_s, 0, sizeof thr_s);
    double drive_axle_prev[2] = {0.0, 0.0};   /* the torque the powertrain produced last period */
    /* the controllers' wheel speeds in the estimated mode: conditioned as an
     * ABS unit does (hs_sensors.h hs_abs_speed_t: two 4 ms stages at speed,
     * the period-time measurement of the edges at low speed) */
    hs_abs_speed_t abs_speed[HS_WHEELS];
    for (int w = 0; w < HS_WHEELS; w++) {
        hs_abs_speed_init(&abs_speed[w], st.omega_rps[w] * veh->wheel_radius_m);
    }
    double fz_static[2];
    fz_static[0] = veh->mass_kg * HS_GRAVITY * veh->cg_to_rear_m / wheelbase / 2.0;
    fz_static[1] = veh->mass_kg * HS_GRAVITY * veh->cg_to_front_m / wheelbase / 2.0;
    double mu_sq[HS_WHEELS] = {0};
    long mu_n[HS_WHEELS] = {0};
    double t_surface[HS_WHEELS] = {-1.0, -1.0, -1.0, -1.0}, last_bad[HS_WHEELS] = {0}, last_sample[HS_WHEELS] = {0};
    double mu_prev[HS_WHEELS];
    for (int w = 0; w < HS_WHEELS; w++) {
        mu_prev[w] = truth.tire_in[w].road_mu;
    }
    long class_n = 0, class_bad = 0;
    double t45 = -1.0, t15 = -1.0, t40 = -1.0, t20 = -1.0;
    res->mu_min_ratio_confident = -1.0;
    res->v_ref_max_error_mps = -1.0;
    res->fz_max_error_pct = -1.0;
    res->t_45_15_s = res->t_40_20_s = -1.0;
    int abs_started = 0;
    double brake_x0 = 0.0, drive_x0 = 0.0;
    double path_m = 0.0, brake_path0 = 0.0; /* distance along the path */
    double slip_sum = 0.0;
    long slip_n = 0;
    double fx_sq[HS_WHEELS] = {0}, fy_sq[HS_WHEELS] = {0}, mufz_sum[HS_WHEELS] = {0};
    double t_step = -1.0, mu_stat_prev[HS_WHEELS];
    for (int w = 0; w < HS_WHEELS; w++) {
        mu_stat_prev[w] = truth.tire_in[w].road_mu;
    }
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

        /* sensors: truth sampled at t (truth-fed), or the real sensors */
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
            sens.brake_kpa[w] = 100.0 * st.brake_bar[w];
        }
        sens.road_mu_wheel_valid = opt->vehicle_mu_only ? 0 : 1;
        sens.torque_inputs = 1;
        sens.master_kpa = 100.0 * in.driver_brake_bar;
        sens.drive_axle_nm[0] = drive_axle_prev[0];
        sens.drive_axle_nm[1] = drive_axle_prev[1];
        if (!truth_fed) {
            hs_sensor_reading_t rd;
            hs_sensor_read(&sensor, &opt->sensors, &st, in.driver_brake_bar, drive_axle_prev, &rd);
            for (int w = 0; w < HS_WHEELS; w++) {
                sens.wheel_omega_rps[w] = rd.omega_rps[w];
                sens.brake_kpa[w] = 100.0 * rd.brake_bar[w];
            }
            sens.long_accel_mps2 = rd.ax_mps2;
            sens.lat_accel_mps2 = rd.ay_mps2;
            sens.yaw_rate_rps = rd.yaw_rate_rps;
            sens.master_kpa = 100.0 * rd.master_bar;
            sens.drive_axle_nm[0] = rd.drive_axle_nm[0];
            sens.drive_axle_nm[1] = rd.drive_axle_nm[1];
            sens.hints_absent = HS_HINT_ALL & ~opt->truth_hints;
            /* diagnosis (HS_EXACT_*): single bus signals as the truth-fed mode sends them */
            for (int w = 0; w < HS_WHEELS; w++) {
                sens.wheel_omega_rps[w] = (opt->exact & HS_EXACT_TONE) != 0u ? st.omega_rps[w] : sens.wheel_omega_rps[w];
                sens.brake_kpa[w] = (opt->exact & HS_EXACT_BRAKE) != 0u ? 100.0 * st.brake_bar[w] : sens.brake_kpa[w];
            }
            if ((opt->exact & HS_EXACT_ACCEL) != 0u) {
                sens.long_accel_mps2 = st.ax_mps2;
                sens.lat_accel_mps2 = st.ay_mps2;
                sens.yaw_rate_rps = st.yaw_rate_rps;
            }
            if ((opt->exact & HS_EXACT_DRIVE) != 0u) {
                sens.master_kpa = 100.0 * in.driver_brake_bar;
                sens.drive_axle_nm[0] = drive_axle_prev[0];
                sens.drive_axle_nm[1] = drive_axle_prev[1];
            }
        }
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
        for (int w = 0; w < HS_WHEELS; w++) {
            if (truth.tire_in[w].road_mu != mu_stat_prev[w]) {
                t_step = t;
                mu_stat_prev[w] = truth.tire_in[w].road_mu;
            }
        }
        const int after_step = t_step >= 0.0 && t - t_step < HS_STATS_STEP_HOLD_S;
        if (opt->ecu.exchange != NULL && fabs(st.vx_mps) > HS_STATS_MIN_SPEED_MPS && !after_step) {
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

        /* the vehicle-state estimates against the truth */
        if (opt->ecu.exchange != NULL && fabs(st.vx_mps) > HS_STATS_MIN_SPEED_MPS) {
            const int brake_phase = braking_run && t >= sc->brake_start_s;
            for (int w = 0; w < HS_WHEELS; w++) {
                const double mu_t = truth.tire_in[w].road_mu;
                if (mu_t != mu_prev[w]) {
                    t_surface[w] = t;
                    mu_prev[w] = mu_t;
                }
                if (!est.vse_valid[w]) {
                    continue;
                }
                const double e = est.mu_hat[w] - mu_t;
                mu_sq[w] += e * e;
                mu_n[w]++;
                last_sample[w] = t;
                if (fabs(e) > 0.1) {
                    last_bad[w] = t;
                }
                if (est.mu_conf[w] >= 0.5) {
                    const double r = est.mu_hat[w] / mu_t;
                    res->mu_min_ratio_confident = res->mu_min_ratio_confident < 0.0 ? r : fmin(res->mu_min_ratio_confident, r);
                }
                if (brake_phase) {
                    class_n++;
                    class_bad += (est.mu_hat[w] >= 0.8) != (mu_t >= 0.8);
                }
                if (est.wheel_state_new) {
                    const double ef = 100.0 * fabs(est.fz_est_n[w] - truth.tire_in[w].fz_n) / fz_static[w >> 1];
                    res->fz_max_error_pct = fmax(res->fz_max_error_pct, ef);
                }
            }
            if (est.vehicle_state_new && est.v_ref_valid) {
                const double ev = fabs(est.v_ref_mps - st.vx_mps);
                const double allowed = fmax((mu0 < 0.3 ? 0.03 : 0.02) * st.vx_mps, 0.3);
                res->v_ref_max_error_mps = fmax(res->v_ref_max_error_mps, ev);
                res->v_ref_goal_ratio = fmax(res->v_ref_goal_ratio, ev / allowed);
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
            if (!truth_fed) {
                /* only what the bus and the module provide: the sensed wheel
                 * speeds on the nominal radius (filtered, except for the
                 * threshold ABS, which filters them itself), the module's
                 * loads and speed */
                const double vw = sens.wheel_omega_rps[w] * veh->wheel_radius_m;
                double v_abs = 0.0, a_abs = 0.0;
                hs_abs_speed_step(&abs_speed[w], &sensor, &opt->sensors, w, veh->wheel_radius_m, t, &v_abs, &a_abs);
                ci.wheel_accel_mps2[w] = a_abs;
                ci.wheel_accel_valid = !mu_free;
                ci.wheel_speed_mps[w] = mu_free ? vw : v_abs;
                ci.fz_n[w] = (opt->ecu.exchange != NULL && est.vse_valid[w]) ? est.fz_est_n[w] : fz_static[w >> 1];
                ci.estimate_valid[w] = ci.estimate_valid[w] && !mu_free;
            }
        }
        if (!truth_fed) {
            double vmax = 0.0;
            for (int w = 0; w < HS_WHEELS; w++) {
                vmax = fmax(vmax, ci.wheel_speed_mps[w]);
            }
            ci.vehicle_speed_mps = (opt->ecu.exchange != NULL && est.v_ref_valid && !mu_free) ? est.v_ref_mps : vmax;
            /* diagnosis (HS_EXACT_ABS_*): single ABS inputs as in the truth-fed mode */
            for (int w = 0; w < HS_WHEELS; w++) {
                if ((opt->exact & HS_EXACT_ABS_WHEEL) != 0u) {
                    ci.wheel_speed_mps[w] = st.omega_rps[w] * st.rolling_radius_m[w];
                    ci.wheel_accel_valid = 0;
                }
                ci.fz_n[w] = (opt->exact & HS_EXACT_ABS_FZ) != 0u ? sens.fz_n[w] : ci.fz_n[w];
            }
            ci.vehicle_speed_mps = (opt->exact & HS_EXACT_ABS_VX) != 0u ? st.vx_mps : ci.vehicle_speed_mps;
        }
        if (controller == HS_CTRL_ABS && mu_free) {
            if (!abs_started) {
                hs_abs_threshold_reset(&thr_s, &thr_p, ci.wheel_speed_mps);
                abs_started = 1;
            }
            hs_abs_threshold_step(&thr_p, &thr_s, ci.wheel_speed_mps, HS_PERIOD_S, in.valve);
        } else if (controller == HS_CTRL_ABS) {
            if (!abs_started) {
                hs_abs_reset(&abs_s, &ci);
                abs_started = 1;
            }
            hs_abs_step(&abs_p, &abs_s, &ci, HS_PERIOD_S, in.valve);
        }
        if (opt->axle_only >= 0) {
            for (int w = 0; w < HS_WHEELS; w++) {
                in.valve[w] = ((w >> 1) == opt->axle_only) ? in.valve[w] : HS_VALVE_DUMP;
            }
        }
        in.drive_torque_nm = driver_torque;
        if (controller == HS_CTRL_TCS) {
            in.drive_torque_nm = hs_tcs_step(&tcs_p, &tcs_s, &ci, driver_torque, HS_PERIOD_S);
        }

        double om_before[HS_WHEELS];
        for (int w = 0; w < HS_WHEELS; w++) {
            om_before[w] = st.omega_rps[w];
        }
        hs_vehicle_step(veh, &st, &in, HS_PERIOD_S, opt->substeps, opt->tire, opt->tire_ctx,
                        road_mu, &road, &truth);
        res->periods++;
        {
            double om_mean[HS_WHEELS];
            for (int w = 0; w < HS_WHEELS; w++) {
                om_mean[w] = 0.5 * (om_before[w] + st.omega_rps[w]);
            }
            hs_sensor_advance(&sensor, &opt->sensors, t, HS_PERIOD_S, om_mean);
            const double t_drive = fmin(fmax(in.drive_torque_nm, 0.0), veh->drive_torque_max_nm);
            drive_axle_prev[0] = veh->rear_wheel_drive ? 0.0 : t_drive;
            drive_axle_prev[1] = veh->rear_wheel_drive ? t_drive : 0.0;
        }
        if (braking_run && t >= sc->brake_start_s) {
            const double kph = st.vx_mps * 3.6, t1 = t + HS_PERIOD_S;
            t45 = (t45 < 0.0 && kph <= 45.0) ? t1 : t45;
            t15 = (t15 < 0.0 && kph <= 15.0) ? t1 : t15;
            t40 = (t40 < 0.0 && kph <= 40.0) ? t1 : t40;
            t20 = (t20 < 0.0 && kph <= 20.0) ? t1 : t20;
        }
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
    for (int w = 0; w < HS_WHEELS; w++) {
        res->mu_hat_rms_error[w] = mu_n[w] > 0 ? sqrt(mu_sq[w] / (double)mu_n[w]) : -1.0;
        const double t_brake = (braking_run && last_sample[w] >= sc->brake_start_s) ? sc->brake_start_s : -1.0;
        res->mu_brake_detect_ms[w] = settle_ms(t_brake, last_bad[w], last_sample[w]);
        res->mu_step_detect_ms[w] = settle_ms(t_surface[w], last_bad[w], last_sample[w]);
    }
    res->mu_class_error = class_n > 0 ? (double)class_bad / (double)class_n : -1.0;
    res->t_45_15_s = (t45 >= 0.0 && t15 >= 0.0) ? t15 - t45 : -1.0;
    res->t_40_20_s = (t40 >= 0.0 && t20 >= 0.0) ? t20 - t40 : -1.0;
    if (mu_free && res->stop_time_s > 0.0) {
        res->abs_cycles_per_s = (double)thr_s.dumps / (double)HS_WHEELS / res->stop_time_s;
    }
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

/* ---- adhesion utilisation (UN ECE R13-H Annex 6 Appendix 2), see hs_sim.h ---- */

#define ADH_ITERATIONS 10
#define ADH_ROLLING 0.015 /* the regulation's rolling-resistance allowance of the unbraked axle */

/* One constant-pressure stop of axle `axle` alone: z = 0.566 / t(40 -> 20 km/h), or -1 when a wheel locked. */
static double adhesion_run(const hs_vehicle_params_t *veh, const hs_sim_options_t *base, double mu, int axle,
                           double p_bar)
{
    hs_scenario_t sc;
    memset(&sc, 0, sizeof sc);
    snprintf(sc.name, sizeof sc.name, "adhesion");
    sc.controller = HS_CTRL_NONE;
    sc.initial_speed_mps = 50.0 / 3.6;
    sc.duration_s = 20.0;
    sc.brake_bar = p_bar;
    sc.brake_start_s = 0.1;
    sc.mu_left = sc.mu_right = mu;
    hs_sim_options_t o = *base;
    o.ecu.exchange = NULL;
    o.csv = NULL;
    o.force_controller = HS_CTRL_NONE;
    o.brake_bar_override = p_bar;
    o.axle_only = axle;
    o.mode = HS_MODE_TRUTH_FED;
    hs_sim_result_t r;
    if (hs_sim_run(&sc, veh, &o, &r) != 0 || r.max_lock_time_s > 0.0 || r.t_40_20_s <= 0.0) {
        return -1.0;
    }
    return 0.566 / r.t_40_20_s;
}

int hs_adhesion_reference(const hs_vehicle_params_t *veh, const hs_sim_options_t *opt, double mu,
                          hs_adhesion_ref_t *ref)
{
    memset(ref, 0, sizeof *ref);
    const double wb = veh->cg_to_front_m + veh->cg_to_rear_m;
    const double pg = veh->mass_kg * HS_GRAVITY;
    const double ff = pg * veh->cg_to_rear_m / wb, fr = pg * veh->cg_to_front_m / wb;
    const double he = veh->cg_height_m / wb;
    for (int axle = 0; axle < 2; axle++) {
        double lo = 0.0, hi = veh->brake_max_bar, best_z = -1.0, best_p = 0.0;
        double z = adhesion_run(veh, opt, mu, axle, hi);
        ref->runs++;
        if (z > 0.0) {
            best_z = z;
            best_p = hi;
        } else {
            for (int i = 0; i < ADH_ITERATIONS; i++) {
                const double p = 0.5 * (lo + hi);
                z = adhesion_run(veh, opt, mu, axle, p);
                ref->runs++;
                if (z > 0.0) {
                    lo = p;
                    if (z > best_z) {
                        best_z = z;
                        best_p = p;
                    }
                } else {
                    hi = p;
                }
            }
        }
        if (best_z <= 0.0) {
            return -1;
        }
        if (axle == 0) {
            ref->z_front = best_z;
            ref->p_front_bar = best_p;
            ref->k_front = (best_z * pg - ADH_ROLLING * fr) / (ff + he * best_z * pg);
        } else {
            ref->z_rear = best_z;
            ref->p_rear_bar = best_p;
            ref->k_rear = (best_z * pg - ADH_ROLLING * ff) / (fr - he * best_z * pg);
        }
    }
    return 0;
}

double hs_adhesion_utilisation(const hs_vehicle_params_t *veh, const hs_adhesion_ref_t *ref, double t_45_15_s,
                               double *k_m_out)
{
    if (t_45_15_s <= 0.0) {
        return -1.0;
    }
    const double wb = veh->cg_to_front_m + veh->cg_to_rear_m;
    const double pg = veh->mass_kg * HS_GRAVITY;
    const double ff = pg * veh->cg_to_rear_m / wb, fr = pg * veh->cg_to_front_m / wb;
    const double he = veh->cg_height_m / wb;
    const double z_al = 0.849 / t_45_15_s;
    const double k_m = (ref->k_front * (ff + he * z_al * pg) + ref->k_rear * (fr - he * z_al * pg)) / pg;
    if (k_m_out != NULL) {
        *k_m_out = k_m;
    }
    return k_m > 0.0 ? z_al / k_m : -1.0;
}
