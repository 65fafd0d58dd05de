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

static void run(const hs_scenario_t *sc, int model, int with_ecu, int locked, hs_sim_result_t *r)
{
    hs_vehicle_params_t veh;
    hs_vehicle_params_default(&veh);
    char err[256];
    hs_ecu_close(&ecu);
    assert_int_equal(hs_ecu_init(&ecu, tfm_default_calibration, tfm_default_calibration_size, model, &veh, err, sizeof err), 0);
    hs_sim_options_t o;
    hs_sim_options_default(&o);
    o.tire = hs_truth_tire;
    o.tire_ctx = &truth;
    if (with_ecu) {
        o.ecu.ctx = &ecu;
        o.ecu.exchange = hs_ecu_exchange;
    }
    o.vehicle_mu_only = g_vehicle_mu_only;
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(abs_beats_locked_wheels_and_stays_near_the_bound),
        cmocka_unit_test(estimates_track_the_truth_tire),
        cmocka_unit_test(without_the_module_the_abs_falls_back_and_still_stops),
        cmocka_unit_test(split_mu_per_wheel_friction_shortens_the_stop),
    };
    return cmocka_run_group_tests_name("hs_closed_loop", tests, setup, teardown);
}
