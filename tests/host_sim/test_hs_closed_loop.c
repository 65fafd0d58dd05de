/* Closed-loop test of host_sim with the ECU logic in the loop over the
 * virtual CAN bus: ABS braking must beat locked wheels, stay steerable, stay
 * near the mu g bound, and the estimator must track the truth tire. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "hs_ecu.h"
#include "hs_sim.h"
#include "hs_truth.h"
#include "tfm_default_calibration.h"

static hs_truth_t truth;
static hs_ecu_t ecu;

static int setup(void **state)
{
    (void)state;
    char err[256];
    if (hs_truth_init_tire(&truth, "lut_gen/tires/p205-55r16.tire", 240.0, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    hs_ecu_close(&ecu);
    hs_truth_free(&truth);
    return 0;
}

static hs_scenario_t straight(double kph, double mu)
{
    hs_scenario_t sc;
    memset(&sc, 0, sizeof sc);
    snprintf(sc.name, sizeof sc.name, "test");
    sc.controller = HS_CTRL_ABS;
    sc.initial_speed_mps = kph / 3.6;
    sc.duration_s = 8.0;
    sc.brake_bar = 160.0;
    sc.brake_start_s = 0.1;
    sc.mu_left = sc.mu_right = mu;
    return sc;
}

static int g_vehicle_mu_only; /* 1: do not send TFM_RoadMuWheels */
static int g_combine = -1;     /* tfm_est_combine_t of the ECU, -1: its default */
static int g_mode = HS_MODE_TRUTH_FED; /* the figures below are those of the truth-fed bus */

static void run(const hs_scenario_t *sc, int model, int with_ecu, int locked, hs_sim_result_t *r)
{
    hs_vehicle_params_t veh;
    hs_vehicle_params_default(&veh);
    char err[256];
    hs_ecu_close(&ecu);
    assert_int_equal(hs_ecu_init(&ecu, tfm_default_calibration, tfm_default_calibration_size, model, g_combine, &veh, err, sizeof err), 0);
    hs_sim_options_t o;
    hs_sim_options_default(&o);
    o.tire = hs_truth_tire;
    o.tire_ctx = &truth;
    if (with_ecu) {
        o.ecu.ctx = &ecu;
        o.ecu.exchange = hs_ecu_exchange;
    }
    o.vehicle_mu_only = g_vehicle_mu_only;
    o.mode = g_mode;
    if (locked) {
        o.force_controller = HS_CTRL_NONE;
        o.brake_bar_override = 250.0;
    }
    assert_int_equal(hs_sim_run(sc, &veh, &o, r), 0);
}

static void abs_beats_locked_wheels_and_stays_near_the_bound(void **state)
{
    (void)state;
    const hs_scenario_t sc = straight(60.0, 0.8);
    hs_sim_result_t abs_run, locked_run;
    run(&sc, -1, 1, 0, &abs_run);
    run(&sc, -1, 0, 1, &locked_run);
    print_message("ABS %.2f m, locked %.2f m, bound %.2f m, lock %.3f s, Fx rms %.2f %% (dugoff)\n",
                  abs_run.stop_distance_m, locked_run.stop_distance_m, abs_run.mu_g_bound_m,
                  abs_run.max_lock_time_s, abs_run.fx_rms_pct_mufz);
    assert_true(abs_run.stop_distance_m > 0.0);
    assert_true(abs_run.stop_distance_m < locked_run.stop_distance_m);
    assert_true(abs_run.stop_distance_m <= 1.15 * abs_run.mu_g_bound_m);
    assert_true(abs_run.max_lock_time_s <= 0.150);
    assert_true(locked_run.max_lock_time_s > 0.5); /* the reference really locks */
    assert_true(abs_run.estimate_samples > 1000);
}

static void estimates_track_the_truth_tire(void **state)
{
    (void)state;
    const hs_scenario_t sc = straight(60.0, 0.8);
    hs_sim_result_t r;
    run(&sc, TFM_EST_MODEL_GIM, 1, 0, &r);
    print_message("Gim: Fx rms %.2f %% of mu Fz (aligned %.2f %%)\n", r.fx_rms_pct_mufz, r.fx_rms_aligned_pct_mufz);
    assert_true(r.fx_rms_pct_mufz < 5.0);
    run(&sc, TFM_EST_MODEL_DUGOFF, 1, 0, &r);
    print_message("Dugoff: Fx rms %.2f %% of mu Fz (aligned %.2f %%)\n", r.fx_rms_pct_mufz, r.fx_rms_aligned_pct_mufz);
    assert_true(r.fx_rms_pct_mufz < 12.0);
}

static void without_the_module_the_abs_falls_back_and_still_stops(void **state)
{
    (void)state;
    const hs_scenario_t sc = straight(60.0, 0.8);
    hs_sim_result_t r;
    run(&sc, -1, 0, 0, &r);
    assert_true(r.stop_distance_m > 0.0);
    assert_int_equal(r.estimate_samples, 0);
}

/* Split-mu (left 1.0, right 0.2): with each wheel's friction on the bus
 * (TFM_RoadMuWheels) the high side brakes to its own peak-slip target, so
 * the stop is much shorter than with the vehicle-wide lowest MuRoad alone
 * (the fallback), with no wheel locked; the fallback run is bit-identical in
 * the estimator inputs to the bus before the per-wheel message existed. */
static void split_mu_per_wheel_friction_shortens_the_stop(void **state)
{
    (void)state;
    hs_scenario_t sc = straight(80.0, 1.0);
    sc.mu_right = 0.2;
    sc.duration_s = 12.0; /* the vehicle-wide run needs about 9 s */
    hs_sim_result_t per_wheel, vehicle;
    g_vehicle_mu_only = 0;
    run(&sc, -1, 1, 0, &per_wheel);
    const tfm_est_input_t *in = tfm_app_inputs(&ecu.app);
    /* the ECU used each side's own friction (0.002 steps: 1.0 and 0.2) */
    assert_int_equal(in->wheel[0].mu_road_q16, 65536);
    assert_int_equal(in->wheel[1].mu_road_q16, 13107);
    assert_int_equal(in->wheel[2].mu_road_q16, 65536);
    assert_int_equal(in->wheel[3].mu_road_q16, 13107);
    assert_int_equal(ecu.app.mu_fallback, 0);
    g_vehicle_mu_only = 1;
    run(&sc, -1, 1, 0, &vehicle);
    g_vehicle_mu_only = 0;
    in = tfm_app_inputs(&ecu.app);
    for (int w = 0; w < 4; w++) {
        assert_int_equal(in->wheel[w].mu_road_q16, 13107); /* MuRoad 0.20 everywhere */
    }
    assert_int_equal(ecu.app.mu_fallback, 0x0F);
    print_message("split-mu 80 km/h: per-wheel %.2f m, vehicle-wide %.2f m, bound %.2f m, lock %.3f s, yaw dev %.3f rad/s\n",
                  per_wheel.stop_distance_m, vehicle.stop_distance_m, per_wheel.mu_g_bound_m,
                  per_wheel.max_lock_time_s, per_wheel.yaw_rate_dev_moving_max_rps);
    assert_true(per_wheel.stop_distance_m > 0.0 && vehicle.stop_distance_m > 0.0);
    /* the ABS's yaw-moment mitigation (hs_control.h, GMA) trades stop
     * distance for yaw: 57.95 m / yaw dev 0.456 rad/s without it, 75.28 m /
     * 0.148 rad/s with it (dp rate 10 bar/s, cap 30 bar) */
    assert_true(per_wheel.stop_distance_m < 0.9 * vehicle.stop_distance_m);
    assert_true(per_wheel.yaw_rate_dev_moving_max_rps < 0.25);
    assert_true(per_wheel.max_lock_time_s <= 0.150);
    assert_true(vehicle.max_lock_time_s <= 0.150);
}

/* Split-mu estimator error, per wheel in % of the wheel's own mu Fz. The
 * low-mu wheels brake beyond their peak slip while the lane-holding driver
 * and the side slip give them a small slip angle: the brush truth's force
 * then points along the sliding velocity (mostly Fx), which the model's own
 * combined-slip form (TFM_EST_COMBINE_NATIVE) follows; the default friction
 * ellipse scales the pure-slip Fx(kappa) and Fy(alpha) radially and keeps
 * their direction, so it over-states |Fy| on the low side (and under-states
 * |Fx| with it). The error is the estimator's: it is the same with the exact
 * truth slips, loads and friction as inputs (README, split-mu figures). */
static void split_mu_estimate_error_is_the_combined_slip_form(void **state)
{
    (void)state;
    hs_scenario_t sc = straight(80.0, 1.0);
    sc.mu_right = 0.2;
    sc.duration_s = 12.0;
    hs_sim_result_t ellipse, native;
    g_combine = TFM_EST_COMBINE_ELLIPSE;
    run(&sc, TFM_EST_MODEL_DUGOFF, 1, 0, &ellipse);
    g_combine = TFM_EST_COMBINE_NATIVE;
    run(&sc, TFM_EST_MODEL_DUGOFF, 1, 0, &native);
    g_combine = -1;
    for (int w = 0; w < 4; w++) {
        print_message("split-mu 80 km/h wheel %d: mu Fz %.0f N; ellipse Fx %.2f %% Fy %.2f %%; native Fx %.2f %% Fy %.2f %%\n",
                      w, native.mufz_mean_n[w], ellipse.fx_rms_pct_wheel[w], ellipse.fy_rms_pct_wheel[w],
                      native.fx_rms_pct_wheel[w], native.fy_rms_pct_wheel[w]);
        /* normalized by the wheel's own friction: the right (0.2) side's mu Fz is about a fifth of the left's */
        assert_true(native.mufz_mean_n[w] > 0.0);
        assert_true(fabs(100.0 * native.fx_rms_n[w] / native.mufz_mean_n[w] - native.fx_rms_pct_wheel[w]) < 1e-9);
    }
    assert_true(native.mufz_mean_n[HS_FR] < 0.3 * native.mufz_mean_n[HS_FL]);
    assert_true(native.mufz_mean_n[HS_RR] < 0.3 * native.mufz_mean_n[HS_RL]);
    /* the stop does not depend on the force estimate (the ABS reads peak slips and limits) */
    assert_true(fabs(native.stop_distance_m - ellipse.stop_distance_m) < 1e-9);
    /* low side: the native combined slip tracks the truth (2.3 % / 5.0 % front,
     * 2.3 % / 2.4 % rear; with the ellipse 13.0 % / 23.4 % and 12.6 % / 19.2 %) */
    assert_true(native.fx_rms_pct_wheel[HS_FR] < 4.0 && native.fy_rms_pct_wheel[HS_FR] < 7.0);
    assert_true(native.fx_rms_pct_wheel[HS_RR] < 4.0 && native.fy_rms_pct_wheel[HS_RR] < 7.0);
}

/* ---- the modes (hs_sim.h hs_mode_t) and the vehicle-state figures ---- */

static void estimated_mode_stops_on_what_the_bus_carries(void **state)
{
    (void)state;
    const hs_scenario_t sc = straight(100.0, 1.0);
    hs_sim_result_t est, tf;
    g_mode = HS_MODE_ESTIMATED;
    run(&sc, TFM_EST_MODEL_DUGOFF, 1, 0, &est);
    g_mode = HS_MODE_TRUTH_FED;
    run(&sc, TFM_EST_MODEL_DUGOFF, 1, 0, &tf);
    print_message("estimated: stop %.1f m, v_ref err %.3f m/s, Fz err %.2f %%, mu_hat rms %.3f %.3f %.3f %.3f; "
                  "truth-fed: stop %.1f m, mu_hat rms %.3f\n", est.stop_distance_m, est.v_ref_max_error_mps,
                  est.fz_max_error_pct, est.mu_hat_rms_error[0], est.mu_hat_rms_error[1], est.mu_hat_rms_error[2],
                  est.mu_hat_rms_error[3], tf.stop_distance_m, tf.mu_hat_rms_error[0]);
    assert_true(est.stop_distance_m > 0.0 && est.max_lock_time_s <= 0.150);
    assert_true(est.stop_distance_m != tf.stop_distance_m); /* other inputs, another stop */
    /* the goals of the reference speed and the loads (issue 17) */
    assert_true(est.v_ref_max_error_mps > 0.0 && est.v_ref_goal_ratio <= 1.0);
    assert_true(est.fz_max_error_pct > 0.0 && est.fz_max_error_pct <= 5.0);
    assert_true(tf.v_ref_max_error_mps >= 0.0 && tf.fz_max_error_pct <= 5.0);
    for (int w = 0; w < HS_WHEELS; w++) {
        assert_true(est.mu_hat_rms_error[w] >= 0.0 && est.mu_hat_rms_error[w] < 1.0);
        assert_true(est.mu_step_detect_ms[w] == -1.0); /* no step on this road */
        /* a braking run: the time from the onset is measured (>= 0) or "never" (-2), never "none" (-1) */
        assert_true(est.mu_brake_detect_ms[w] >= 0.0 || est.mu_brake_detect_ms[w] == -2.0);
    }
    assert_true(est.t_45_15_s > 0.0 && tf.t_45_15_s > 0.0);
    assert_true(est.mu_class_error >= 0.0 && est.mu_class_error <= 1.0);
    assert_true(est.abs_cycles_per_s == 0.0); /* counted by the threshold ABS only */
}

static void mu_free_threshold_abs_cycles(void **state)
{
    (void)state;
    hs_scenario_t sc = straight(100.0, 0.6);
    sc.duration_s = 10.0;
    hs_sim_result_t r;
    g_mode = HS_MODE_MU_FREE;
    run(&sc, TFM_EST_MODEL_DUGOFF, 1, 0, &r);
    g_mode = HS_MODE_TRUTH_FED;
    print_message("mu-free wet: stop %.1f m in %.2f s, %.1f pressure cycles per s, lock %.3f s\n", r.stop_distance_m,
                  r.stop_time_s, r.abs_cycles_per_s, r.max_lock_time_s);
    assert_true(r.stop_distance_m > 0.0 && r.max_lock_time_s <= 0.150);
    assert_true(r.stop_distance_m < 1.25 * r.mu_g_bound_m);
    assert_true(r.abs_cycles_per_s >= 4.0 && r.abs_cycles_per_s <= 12.0);
}

static void adhesion_utilisation_r13h(void **state)
{
    (void)state;
    hs_vehicle_params_t veh;
    hs_vehicle_params_default(&veh);
    hs_sim_options_t o;
    hs_sim_options_default(&o);
    o.tire = hs_truth_tire;
    o.tire_ctx = &truth;
    hs_adhesion_ref_t ref;
    assert_int_equal(hs_adhesion_reference(&veh, &o, 1.0, &ref), 0);
    print_message("mu 1.0: front z %.3f at %.1f bar (k %.3f), rear z %.3f at %.1f bar (k %.3f), %d runs\n", ref.z_front,
                  ref.p_front_bar, ref.k_front, ref.z_rear, ref.p_rear_bar, ref.k_rear, ref.runs);
    assert_true(ref.z_front > 0.3 && ref.z_rear > 0.15 && ref.z_front > ref.z_rear);
    assert_true(ref.k_front > 0.8 && ref.k_front < 1.3 && ref.k_rear > 0.8 && ref.k_rear < 1.3);
    assert_true(ref.p_front_bar > 0.0 && ref.p_front_bar < veh.brake_max_bar);
    assert_true(ref.runs == 2 * (1 + 10));
    /* epsilon of z_AL = 0.849 / t: k_M between k_f and k_r */
    double k_m = 0.0;
    const double eps = hs_adhesion_utilisation(&veh, &ref, 0.849 / 0.9, &k_m);
    assert_true(k_m >= fmin(ref.k_front, ref.k_rear) - 1e-9 && k_m <= fmax(ref.k_front, ref.k_rear) + 1e-9);
    assert_true(fabs(eps - 0.9 / k_m) < 1e-12);
    assert_true(hs_adhesion_utilisation(&veh, &ref, -1.0, NULL) == -1.0);
    /* the truth-fed ABS on the same road is near the best constant pressure */
    const hs_scenario_t sc = straight(100.0, 1.0);
    hs_sim_result_t r;
    run(&sc, TFM_EST_MODEL_DUGOFF, 1, 0, &r);
    const double e = hs_adhesion_utilisation(&veh, &ref, r.t_45_15_s, NULL);
    print_message("truth-fed dry ABS: epsilon %.3f\n", e);
    assert_true(e > 0.85 && e < 1.1);
}

static void mu_step_detection_is_timed(void **state)
{
    (void)state;
    hs_scenario_t sc = straight(100.0, 1.0);
    sc.n_steps = 1;
    sc.steps[0].x_from_m = 20.0;
    sc.steps[0].mu_left = sc.steps[0].mu_right = 0.15;
    sc.duration_s = 20.0;
    hs_sim_result_t r;
    g_mode = HS_MODE_ESTIMATED;
    run(&sc, TFM_EST_MODEL_DUGOFF, 1, 0, &r);
    g_mode = HS_MODE_TRUTH_FED;
    print_message("dry -> ice: detect %.0f %.0f %.0f %.0f ms\n", r.mu_step_detect_ms[0], r.mu_step_detect_ms[1],
                  r.mu_step_detect_ms[2], r.mu_step_detect_ms[3]);
    for (int w = 0; w < HS_WHEELS; w++) {
        /* a step under every wheel, detected within the goal of issue 17 (150 ms) */
        assert_true(r.mu_step_detect_ms[w] >= 0.0 && r.mu_step_detect_ms[w] <= 150.0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(abs_beats_locked_wheels_and_stays_near_the_bound),
        cmocka_unit_test(estimates_track_the_truth_tire),
        cmocka_unit_test(without_the_module_the_abs_falls_back_and_still_stops),
        cmocka_unit_test(split_mu_per_wheel_friction_shortens_the_stop),
        cmocka_unit_test(split_mu_estimate_error_is_the_combined_slip_form),
        cmocka_unit_test(estimated_mode_stops_on_what_the_bus_carries),
        cmocka_unit_test(mu_free_threshold_abs_cycles),
        cmocka_unit_test(adhesion_utilisation_r13h),
        cmocka_unit_test(mu_step_detection_is_timed),
    };
    return cmocka_run_group_tests_name("hs_closed_loop", tests, setup, teardown);
}
