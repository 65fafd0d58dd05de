/* Tests of core/tfm_estimator: init checks (each missing table, wrong unit,
 * wrong dims, bad configuration), step before init, clamping and flagging of
 * every input, invalid inputs (safe zero output), physical properties
 * (odd symmetry of Fy, Fx monotone up to the peak slip, friction ellipse,
 * zero load, force bound), low-speed continuity through standstill and
 * reversing, relaxation, reset, the atomic calibration switch and vehicle-mode
 * kinematics against the double reference. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "tfm_blob.h"
#include "tfm_crc32.h"
#include "tfm_estimator.h"
#include "tfm_reference.h"
#include "tfm_synth_tables.h"

static tfm_synth_t g_syn;
static tfm_blob_t g_blob;

static int setup(void **st)
{
    (void)st;
    if (tfm_synth_build(NULL, &g_syn) != 0) {
        return -1;
    }
    return tfm_blob_validate(g_syn.blob, (uint32_t)g_syn.len, &g_blob) == TFM_BLOB_OK ? 0 : -1;
}

static int teardown(void **st)
{
    (void)st;
    tfm_synth_free(&g_syn);
    return 0;
}

static int32_t q16(double x) { return (int32_t)lround(x * 65536.0); }
static int32_t q12(double x) { return (int32_t)lround(x * 4096.0); }

static void nominal_wheel(tfm_est_wheel_input_t *w, double vx, double kappa, double alpha)
{
    memset(w, 0, sizeof *w);
    w->vx_q16 = q16(vx);
    w->vy_q16 = q16(fabs(vx) * tan(alpha));
    w->omega_q16 = q16((vx + fabs(vx) * kappa) / 0.31);
    w->fz_q12 = q12(4000.0);
    w->camber_q16 = 0;
    w->pressure_q16 = q16(230.0);
    w->mu_road_q16 = q16(0.9);
    w->valid = 0xFFFFFFFFu;
}

static void nominal_input(tfm_est_input_t *in)
{
    memset(in, 0, sizeof *in);
    for (int w = 0; w < 4; w++) {
        nominal_wheel(&in->wheel[w], 20.0, -0.05, 0.03);
    }
    in->vehicle_vx_q16 = q16(20.0);
    in->vehicle_valid = 0xFFFFFFFFu;
}

static void init_cfg(tfm_est_t *est, const tfm_est_config_t *cfg)
{
    tfm_est_detail_t d;
    assert_int_equal(tfm_est_init(est, &g_blob, cfg, &d), TFM_EST_OK);
}

static void init_default(tfm_est_t *est, uint32_t model)
{
    tfm_est_config_t cfg;
    tfm_est_default_config(&cfg);
    cfg.model = model;
    for (int w = 0; w < 4; w++) {
        cfg.rolling_radius_q28[w] = (int32_t)lround(0.31 * 268435456.0);
    }
    init_cfg(est, &cfg);
}

/* ---- init ---------------------------------------------------------------- */

static void init_rejects_null(void **st)
{
    (void)st;
    tfm_est_t est;
    tfm_est_config_t cfg;
    tfm_est_default_config(&cfg);
    assert_int_equal(tfm_est_init(NULL, &g_blob, &cfg, NULL), TFM_EST_ERR_NULL);
    assert_int_equal(tfm_est_init(&est, NULL, &cfg, NULL), TFM_EST_ERR_NULL);
    assert_int_equal(tfm_est_init(&est, &g_blob, NULL, NULL), TFM_EST_ERR_NULL);
    assert_string_equal(tfm_est_status_name(TFM_EST_ERR_MISSING_TABLE), "missing table");
    assert_string_equal(tfm_est_table_name(TFM_TABLE_CX_NORM), "CX_NORM");
    assert_string_equal(tfm_est_table_name(99u), "unknown");
}

static void init_rejects_bad_config_fields(void **st)
{
    (void)st;
    struct { int field; } cases[] = {{1}, {2}, {3}, {4}, {5}, {6}, {7}, {8}};
    for (unsigned i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        tfm_est_t est;
        tfm_est_config_t cfg;
        tfm_est_detail_t d;
        tfm_est_default_config(&cfg);
        switch (cases[i].field) {
        case 1: cfg.model = 3u; break;
        case 2: cfg.combine = 3u; break;
        case 3: cfg.velocity_source = 2u; break;
        case 4: cfg.wheel_y_q16[2] = q16(11.0); break;
        case 5: cfg.rolling_radius_q28[1] = (int32_t)lround(0.05 * 268435456.0); break;
        case 6: cfg.v_low_q16 = q16(0.1); break;
        case 7: cfg.relaxation = 2u; break;
        default: cfg.relax_min_q16 = q16(2.0); break;
        }
        assert_int_equal(tfm_est_init(&est, &g_blob, &cfg, &d), TFM_EST_ERR_CONFIG);
        assert_int_equal(d.field, (uint32_t)cases[i].field);
    }
}

/* every table the configuration needs is reported by id when absent */
static void init_names_each_missing_table(void **st)
{
    (void)st;
    for (uint32_t id = 1u; id <= 35u; id++) {
        if (id > 16u && id < 32u) {
            continue;
        }
        tfm_synth_opts_t o = {id, 0u, 0u, 1.0, NULL, 0};
        tfm_synth_t s;
        tfm_blob_t b;
        assert_int_equal(tfm_synth_build(&o, &s), 0);
        assert_int_equal(tfm_blob_validate(s.blob, (uint32_t)s.len, &b), TFM_BLOB_OK);
        for (uint32_t model = 0u; model < 3u; model++) {
            for (uint32_t relax = 0u; relax < 2u; relax++) {
                for (uint32_t cfg_radius = 0u; cfg_radius < 2u; cfg_radius++) {
                    tfm_est_t est;
                    tfm_est_config_t cfg;
                    tfm_est_detail_t d;
                    tfm_est_default_config(&cfg);
                    cfg.model = model;
                    cfg.relaxation = relax;
                    if (cfg_radius) {
                        for (int w = 0; w < 4; w++) {
                            cfg.rolling_radius_q28[w] = 83214991; /* 0.31 m */
                        }
                    }
                    int needed = id <= 10u ||
                                 (id == TFM_TABLE_ROLLING_RADIUS && !cfg_radius) ||
                                 ((id == TFM_TABLE_RELAX_X || id == TFM_TABLE_RELAX_Y) && relax) ||
                                 (id == TFM_TABLE_MU_STATIC && model != TFM_EST_MODEL_TABLE) ||
                                 id == TFM_TABLE_FRICTION_DECAY ||
                                 (id >= 32u && model == TFM_EST_MODEL_TABLE);
                    tfm_est_status_t r = tfm_est_init(&est, &b, &cfg, &d);
                    if (needed) {
                        assert_int_equal(r, TFM_EST_ERR_MISSING_TABLE);
                        assert_int_equal(d.table_id, id);
                    } else {
                        assert_int_equal(r, TFM_EST_OK);
                    }
                }
            }
        }
        tfm_synth_free(&s);
    }
}

static void init_rejects_wrong_unit_and_dims(void **st)
{
    (void)st;
    tfm_synth_opts_t o1 = {0u, TFM_TABLE_CY_NORM, 0u, 1.0, NULL, 0};
    tfm_synth_opts_t o2 = {0u, 0u, TFM_TABLE_MU_STATIC, 1.0, NULL, 0};
    tfm_synth_t s;
    tfm_blob_t b;
    tfm_est_t est;
    tfm_est_config_t cfg;
    tfm_est_detail_t d;
    tfm_est_default_config(&cfg);
    assert_int_equal(tfm_synth_build(&o1, &s), 0);
    assert_int_equal(tfm_blob_validate(s.blob, (uint32_t)s.len, &b), TFM_BLOB_OK);
    assert_int_equal(tfm_est_init(&est, &b, &cfg, &d), TFM_EST_ERR_TABLE_UNIT);
    assert_int_equal(d.table_id, TFM_TABLE_CY_NORM);
    tfm_synth_free(&s);
    assert_int_equal(tfm_synth_build(&o2, &s), 0);
    assert_int_equal(tfm_blob_validate(s.blob, (uint32_t)s.len, &b), TFM_BLOB_OK);
    assert_int_equal(tfm_est_init(&est, &b, &cfg, &d), TFM_EST_ERR_TABLE_DIMS);
    assert_int_equal(d.table_id, TFM_TABLE_MU_STATIC);
    tfm_synth_free(&s);
}

static void step_before_init_is_safe(void **st)
{
    (void)st;
    tfm_est_t est;
    tfm_est_input_t in;
    tfm_est_output_t out;
    memset(&est, 0, sizeof est);
    nominal_input(&in);
    memset(&out, 0x5A, sizeof out);
    tfm_est_step(&est, &in, &out);
    for (int w = 0; w < 4; w++) {
        assert_int_equal(out.wheel[w].fx_q12, 0);
        assert_int_equal(out.wheel[w].status, TFM_ST_INPUT_INVALID);
    }
    tfm_est_step(&est, NULL, &out); /* no crash */
    tfm_est_step(NULL, &in, &out);
}

/* ---- clamping and invalid inputs ---------------------------------------- */

typedef struct {
    uint32_t bit;
    int32_t *field;
    int32_t beyond, limit;
} clamp_case_t;

static void each_input_is_clamped_and_flagged(void **st)
{
    (void)st;
    for (uint32_t mode = 0u; mode < 2u; mode++) {
        tfm_est_t est;
        tfm_est_config_t cfg;
        tfm_est_default_config(&cfg);
        cfg.velocity_source = mode;
        init_cfg(&est, &cfg);
        tfm_est_input_t in;
        nominal_input(&in);
        tfm_est_wheel_input_t *w = &in.wheel[1];
        clamp_case_t cases[] = {
            {TFM_IN_OMEGA, &w->omega_q16, TFM_EST_OMEGA_MAX_Q16 + 5, TFM_EST_OMEGA_MAX_Q16},
            {TFM_IN_OMEGA, &w->omega_q16, INT32_MIN, -TFM_EST_OMEGA_MAX_Q16},
            {TFM_IN_FZ, &w->fz_q12, -100, 0},
            {TFM_IN_FZ, &w->fz_q12, INT32_MAX, TFM_EST_FZ_MAX_Q12},
            {TFM_IN_CAMBER, &w->camber_q16, -TFM_EST_CAMBER_MAX_Q16 - 1, -TFM_EST_CAMBER_MAX_Q16},
            {TFM_IN_PRESSURE, &w->pressure_q16, 0, TFM_EST_PRESSURE_MIN_Q16},
            {TFM_IN_PRESSURE, &w->pressure_q16, TFM_EST_PRESSURE_MAX_Q16 + 1, TFM_EST_PRESSURE_MAX_Q16},
            {TFM_IN_MU_ROAD, &w->mu_road_q16, -1, 0},
            {TFM_IN_MU_ROAD, &w->mu_road_q16, INT32_MAX, TFM_EST_MU_ROAD_MAX_Q16},
            {TFM_IN_VX, &w->vx_q16, TFM_EST_SPEED_MAX_Q16 + 1, TFM_EST_SPEED_MAX_Q16},
            {TFM_IN_VY, &w->vy_q16, -TFM_EST_SPEED_MAX_Q16 - 1, -TFM_EST_SPEED_MAX_Q16},
            {TFM_IN_STEER, &w->steer_q16, TFM_EST_STEER_MAX_Q16 + 1, TFM_EST_STEER_MAX_Q16},
            {TFM_IN_VEH_VX, &in.vehicle_vx_q16, INT32_MAX, TFM_EST_SPEED_MAX_Q16},
            {TFM_IN_VEH_VX, &in.axle_dvx_q16[0], TFM_EST_AXLE_DVX_MAX_Q16 + 1, TFM_EST_AXLE_DVX_MAX_Q16},
            {TFM_IN_VEH_VX, &in.axle_dvx_q16[0], INT32_MIN, -TFM_EST_AXLE_DVX_MAX_Q16},
            {TFM_IN_VEH_VY, &in.vehicle_vy_q16, INT32_MIN, -TFM_EST_SPEED_MAX_Q16},
            {TFM_IN_YAW_RATE, &in.yaw_rate_q16, TFM_EST_YAW_MAX_Q16 + 1, TFM_EST_YAW_MAX_Q16},
        };
        for (unsigned i = 0; i < sizeof cases / sizeof cases[0]; i++) {
            uint32_t used = mode == 0u ? (cases[i].bit & ~(uint32_t)(TFM_IN_STEER | TFM_IN_VEH_VX | TFM_IN_VEH_VY | TFM_IN_YAW_RATE))
                                       : (cases[i].bit & ~(uint32_t)(TFM_IN_VX | TFM_IN_VY));
            if (used == 0u) {
                continue;
            }
            tfm_est_output_t a, b;
            int32_t saved = *cases[i].field;
            *cases[i].field = cases[i].beyond;
            tfm_est_reset(&est);
            tfm_est_step(&est, &in, &a);
            *cases[i].field = cases[i].limit;
            tfm_est_step(&est, &in, &b);
            *cases[i].field = saved;
            assert_true((a.wheel[1].status & TFM_ST_INPUT_CLAMPED) != 0u);
            assert_int_equal(a.wheel[1].clamped_inputs, cases[i].bit);
            assert_int_equal(b.wheel[1].status & TFM_ST_INPUT_CLAMPED, 0u);
            /* clamped input behaves exactly as the limit value */
            assert_int_equal(a.wheel[1].fx_q12, b.wheel[1].fx_q12);
            assert_int_equal(a.wheel[1].fy_q12, b.wheel[1].fy_q12);
            assert_int_equal(a.wheel[1].mz_q12, b.wheel[1].mz_q12);
            assert_int_equal(a.wheel[1].invalid_inputs, 0u);
        }
    }
}

static void each_invalid_input_gives_zero_output(void **st)
{
    (void)st;
    const uint32_t wheel_bits[] = {TFM_IN_OMEGA, TFM_IN_VX, TFM_IN_VY, TFM_IN_FZ, TFM_IN_CAMBER,
                                   TFM_IN_PRESSURE, TFM_IN_MU_ROAD};
    const uint32_t veh_bits[] = {TFM_IN_STEER, TFM_IN_VEH_VX, TFM_IN_VEH_VY, TFM_IN_YAW_RATE};
    for (uint32_t mode = 0u; mode < 2u; mode++) {
        tfm_est_t est;
        tfm_est_config_t cfg;
        tfm_est_default_config(&cfg);
        cfg.velocity_source = mode;
        cfg.relaxation = 1u;
        init_cfg(&est, &cfg);
        const uint32_t *bits = mode ? veh_bits : wheel_bits;
        unsigned n = mode ? 4u : 7u;
        for (unsigned i = 0; i < n; i++) {
            tfm_est_input_t in;
            tfm_est_output_t out;
            nominal_input(&in);
            in.wheel[2].omega_q16 = INT32_MIN; /* garbage values too */
            in.wheel[2].fz_q12 = INT32_MAX;
            if (bits[i] >= TFM_IN_VEH_VX) {
                in.vehicle_valid &= ~bits[i];
            } else {
                in.wheel[2].valid &= ~bits[i];
            }
            tfm_est_step(&est, &in, &out);
            const tfm_est_wheel_output_t *o = &out.wheel[2];
            assert_true((o->status & TFM_ST_INPUT_INVALID) != 0u);
            assert_int_equal(o->invalid_inputs, bits[i]);
            assert_int_equal(o->fx_q12, 0);
            assert_int_equal(o->fy_q12, 0);
            assert_int_equal(o->mz_q12, 0);
            assert_int_equal(o->utilization_q16, 0);
            assert_int_equal(o->fx_max_brake_q12, 0);
            assert_int_equal(o->fy_max_q12, 0);
            assert_int_equal(o->slip_ratio_q16, 0);
            assert_int_equal(o->cx_n, 0);
            if (bits[i] < TFM_IN_VEH_VX) {
                /* other wheels unaffected */
                assert_int_equal(out.wheel[0].status & TFM_ST_INPUT_INVALID, 0u);
                assert_true(out.wheel[0].fx_q12 != 0);
            }
        }
    }
}

/* ---- properties ------------------------------------------------------------ */

static void step_one(tfm_est_t *est, const tfm_est_wheel_input_t *w, tfm_est_wheel_output_t *o)
{
    tfm_est_input_t in;
    tfm_est_output_t out;
    nominal_input(&in);
    in.wheel[0] = *w;
    tfm_est_step(est, &in, &out);
    *o = out.wheel[0];
}

static void fy_is_odd_in_alpha(void **st)
{
    (void)st;
    for (uint32_t model = 0u; model < 3u; model++) {
        for (uint32_t combine = 0u; combine < 3u; combine++) {
            tfm_est_t est;
            tfm_est_config_t cfg;
            tfm_est_default_config(&cfg);
            cfg.model = model;
            cfg.combine = combine;
            init_cfg(&est, &cfg);
            for (int k = -40; k <= 40; k += 4) {
                for (int a = 1; a <= 60; a++) {
                    tfm_est_wheel_input_t w;
                    tfm_est_wheel_output_t p, n;
                    nominal_wheel(&w, 25.0, k / 100.0, 0.0);
                    w.vy_q16 = q16(a * 0.25);
                    step_one(&est, &w, &p);
                    w.vy_q16 = -w.vy_q16;
                    step_one(&est, &w, &n);
                    /* the one rounding rule (ties toward +infinity,
                     * tfm_fixp.h) makes a product of -a differ from the
                     * negated product of a by 1 LSB at a tie; through the
                     * model's divisions (relative precision 2^-15 each, up
                     * to two in series) that stays within 1 LSB + 2^-14 of
                     * the force's magnitude (a component is the magnitude
                     * times its direction), and of Mz (a product of three
                     * rounded factors: l_n^3, r, the trail) within
                     * 1 LSB + 2^-13 */
                    int tfy = 1 + ((abs(p.fx_q12) + abs(p.fy_q12)) / 16384);
                    int tfx = tfy;
                    int tmz = 1 + (abs(p.mz_q12) / 8192);
                    if (abs(p.fy_q12 + n.fy_q12) > tfy || abs(p.fx_q12 - n.fx_q12) > tfx ||
                        abs(p.mz_q12 + n.mz_q12) > tmz) {
                        printf("model %u combine %u k %d a %d: fy %d %d fx %d %d mz %d %d\n", model, combine, k, a,
                               p.fy_q12, n.fy_q12, p.fx_q12, n.fx_q12, p.mz_q12, n.mz_q12);
                    }
                    assert_true(abs(p.fy_q12 + n.fy_q12) <= tfy);
                    assert_true(abs(p.fx_q12 - n.fx_q12) <= tfx);
                    assert_true(abs(p.mz_q12 + n.mz_q12) <= tmz);
                    assert_true(p.fy_q12 < 0); /* ISO: Fy opposes vy > 0 */
                }
            }
        }
    }
}

/* Issue 15: a locked (kappa = -1) or spinning (kappa = 2, 4) wheel slides
 * over its whole contact, so its friction force opposes the sliding velocity
 * (Vsx, Vsy) ~ (-kappa, tan alpha) (Coulomb friction, Pacejka 2012 sec.
 * 3.2.3): in ISO output axes (Fx, Fy) along (kappa, -tan alpha).  Every
 * model (the table model's sliding part along the velocity, its magnitude
 * from its anisotropic friction ellipse), default combination, slip angles
 * up to 70 deg, road friction 0.1 .. 1.2: within 2 degrees (the ELLIPSE
 * form is checked to be far off, so the test can fail).  Every shipped
 * tire's table set: test_tfm_estimator_lutgen.c. */
static void sliding_force_opposes_sliding_velocity(void **st)
{
    (void)st;
    static const double kappas[] = {-1.0, 2.0, 4.0};
    double worst_ellipse = 0.0;
    for (uint32_t model = 0u; model < 3u; model++) {
        for (uint32_t combine = 0u; combine < 3u; combine += 2u) {
            tfm_est_t est;
            tfm_est_config_t cfg;
            tfm_est_default_config(&cfg);
            cfg.model = model;
            cfg.combine = combine;
            for (int w = 0; w < 4; w++) {
                cfg.rolling_radius_q28[w] = 83214991; /* 0.31 m: kappa as scripted */
            }
            init_cfg(&est, &cfg);
            double worst = 0.0;
            for (unsigned ik = 0; ik < 3u; ik++) {
                for (double a = 0.02; a < 1.23; a += 0.05) {
                    for (double mu = 0.1; mu < 1.25; mu += 0.22) {
                        tfm_est_wheel_input_t w;
                        tfm_est_wheel_output_t o;
                        nominal_wheel(&w, 15.0, kappas[ik], a);
                        w.mu_road_q16 = q16(mu);
                        step_one(&est, &w, &o);
                        double want = atan2(-tan(a), kappas[ik]);
                        double got = atan2(o.fy_q12 / 4096.0, o.fx_q12 / 4096.0);
                        double d = fabs(remainder(got - want, 2.0 * 3.14159265358979)) * 180.0 / 3.14159265358979;
                        worst = fmax(worst, d);
                        assert_true(hypot(o.fx_q12, o.fy_q12) > 0.05 * mu * 4000.0 * 4096.0);
                    }
                }
            }
            printf("  model %u combine %u: worst angle to the sliding velocity %.3f deg\n", model, combine, worst);
            if (combine == (uint32_t)TFM_EST_COMBINE_BRUSH) {
                assert_true(worst <= 2.0);
            } else {
                worst_ellipse = fmax(worst_ellipse, worst);
            }
        }
    }
    assert_true(worst_ellipse > 10.0);
}

/* Issue 15: a locked wheel at 100 m/s still brakes (Dugoff's decay floored at
 * 0.6: mu >= 0.6 mu0), and a wheel without load uses no friction. */
static void locked_wheel_at_100_mps_brakes_and_zero_load_uses_nothing(void **st)
{
    (void)st;
    for (uint32_t model = 0u; model < 2u; model++) {
        tfm_est_t est;
        tfm_est_config_t cfg;
        tfm_est_wheel_input_t w;
        tfm_est_wheel_output_t o;
        tfm_est_default_config(&cfg);
        cfg.model = model;
        init_cfg(&est, &cfg);
        nominal_wheel(&w, 100.0, -1.0, 0.0);
        step_one(&est, &w, &o);
        double mu0 = o.mu_peak_brake_q16 / 65536.0;
        printf("  model %u: locked at 100 m/s: Fx %.1f N, mu %.3f, utilization %.3f\n", model,
               o.fx_q12 / 4096.0, o.mu_q16 / 65536.0, o.utilization_q16 / 65536.0);
        assert_true(o.fx_q12 / 4096.0 < -0.5 * mu0 * 4000.0);
        assert_true(o.mu_q16 > 0);
        assert_true(o.utilization_q16 > 32768);
        nominal_wheel(&w, 20.0, -0.1, 0.05);
        w.fz_q12 = 0;
        step_one(&est, &w, &o);
        assert_int_equal(o.utilization_q16, 0);
        assert_int_equal(o.fx_q12, 0);
        assert_int_equal(o.fy_q12, 0);
    }
}

/* Dugoff and Gim without friction decay rise monotonically to the locked
 * wheel; with decay their own peak comes before the table's peak slip, so
 * they are checked on a set with As = 0; the table model on the normal set. */
static void fx_grows_with_slip_up_to_peak(void **st)
{
    (void)st;
    tfm_synth_opts_t nd = {0u, 0u, 0u, 1.0, NULL, 1};
    tfm_synth_t s;
    tfm_blob_t b;
    assert_int_equal(tfm_synth_build(&nd, &s), 0);
    assert_int_equal(tfm_blob_validate(s.blob, (uint32_t)s.len, &b), TFM_BLOB_OK);
    for (uint32_t model = 0u; model < 3u; model++) {
        tfm_est_t est;
        tfm_est_config_t cfg;
        tfm_est_detail_t d;
        tfm_est_default_config(&cfg);
        cfg.model = model;
        for (int w = 0; w < 4; w++) {
            cfg.rolling_radius_q28[w] = 83214991; /* 0.31 m: kappa as scripted */
        }
        assert_int_equal(tfm_est_init(&est, model == TFM_EST_MODEL_TABLE ? &g_blob : &b, &cfg, &d),
                         TFM_EST_OK);
        for (int dir = -1; dir <= 1; dir += 2) {
            for (double mu = 0.2; mu <= 1.2; mu += 0.5) {
                int32_t prev = 0;
                tfm_est_wheel_input_t w;
                tfm_est_wheel_output_t o;
                nominal_wheel(&w, 20.0, 0.0, 0.0);
                w.mu_road_q16 = q16(mu);
                step_one(&est, &w, &o);
                double peak = dir < 0 ? -o.slip_ratio_peak_brake_q16 / 65536.0
                                      : o.slip_ratio_peak_drive_q16 / 65536.0;
                assert_true(peak > 0.05 && peak < 0.3);
                /* table model: linear interpolation between the curve
                 * breakpoints moves the peak onto the grid point below
                 * the true peak (0.10 for a 0.106 peak): check to 0.9 peak */
                double upto = model == TFM_EST_MODEL_TABLE ? 0.9 * peak : peak;
                for (int i = 0; i <= 200; i++) {
                    double k = dir * upto * i / 200.0;
                    nominal_wheel(&w, 20.0, k, 0.0);
                    w.mu_road_q16 = q16(mu);
                    step_one(&est, &w, &o);
                    int32_t mag = dir * o.fx_q12;
                    if (mag < prev - (prev >> 13) - 1) {
                        printf("model %u dir %d mu %.2f i %d k %.4f: %d < %d (peak %.4f)\n", model, dir, mu, i, k, mag, prev, peak);
                    }
                    /* monotone to within the relative precision of the
                     * ellipse arithmetic (2^-13 of F): on the ellipse plateau
                     * F is flat, clipped */
                    assert_true(mag >= prev - (prev >> 13) - 1);
                    prev = mag;
                }
                assert_true(prev > 0);
            }
        }
    }
    tfm_synth_free(&s);
}

static void forces_stay_inside_ellipse_and_bound(void **st)
{
    (void)st;
    uint32_t seed = 7u;
    for (uint32_t model = 0u; model < 3u; model++) {
        for (uint32_t combine = 0u; combine < 3u; combine++) {
            tfm_est_t est;
            tfm_est_config_t cfg;
            tfm_est_default_config(&cfg);
            cfg.model = model;
            cfg.combine = combine;
            init_cfg(&est, &cfg);
            for (int i = 0; i < 20000; i++) {
                tfm_est_wheel_input_t w;
                tfm_est_wheel_output_t o;
                seed = seed * 1664525u + 1013904223u;
                double k = ((seed >> 8) % 2001) / 1000.0 - 1.0;
                seed = seed * 1664525u + 1013904223u;
                double a = ((seed >> 8) % 1201) / 1000.0 - 0.6;
                seed = seed * 1664525u + 1013904223u;
                nominal_wheel(&w, 1.0 + (seed >> 8) % 40, k, a);
                w.mu_road_q16 = q16(0.05 + ((seed >> 4) % 1300) / 1000.0);
                w.fz_q12 = q12((seed >> 3) % 15000);
                w.camber_q16 = q16(((seed >> 5) % 601) / 1000.0 - 0.3);
                step_one(&est, &w, &o);
                double fx = o.fx_q12 / 4096.0, fy = o.fy_q12 / 4096.0;
                double lx = (fx < 0 ? o.fx_max_brake_q12 : o.fx_max_drive_q12) / 4096.0;
                double ly = o.fy_max_q12 / 4096.0;
                double e = (lx > 0 ? (fx / lx) * (fx / lx) : 0) + (ly > 0 ? (fy / ly) * (fy / ly) : 0);
                double lsb = 2.0 / 4096.0;
                /* inside to within one LSB of the Q16.16 normalized force */
                /* and of the Q19.12 outputs (0.5 LSB each of fx, fy and the limits) */
                double etol = 1.0 + (2.0 * (w.fz_q12 / 4096.0 / 65536.0) + 2.0 * lsb) / fmax(fmin(lx, ly), 1e-9);
                if (!(e <= etol || hypot(fx, fy) <= lsb)) {
                    printf("model %u combine %u: e %.6f fx %.4f fy %.4f lx %.4f ly %.4f util %d\n", model, combine, e, fx, fy, lx, ly, o.utilization_q16);
                }
                assert_true(e <= etol || hypot(fx, fy) <= lsb);
                double fz = w.fz_q12 / 4096.0;
                double mu = fmax(o.mu_peak_brake_q16, fmax(o.mu_peak_drive_q16, o.mu_peak_lateral_q16)) / 65536.0;
                assert_true(hypot(fx, fy) <= 1.05 * mu * fz + lsb);
                assert_true(o.utilization_q16 >= 0 && o.utilization_q16 <= 65536);
            }
        }
    }
}

static void zero_load_gives_zero_force(void **st)
{
    (void)st;
    for (uint32_t model = 0u; model < 3u; model++) {
        tfm_est_t est;
        init_default(&est, model);
        for (int k = -10; k <= 10; k++) {
            tfm_est_wheel_input_t w;
            tfm_est_wheel_output_t o;
            nominal_wheel(&w, 15.0, k / 10.0, k / 30.0);
            w.fz_q12 = 0;
            w.camber_q16 = q16(0.1);
            step_one(&est, &w, &o);
            assert_int_equal(o.fx_q12, 0);
            assert_int_equal(o.fy_q12, 0);
            assert_int_equal(o.mz_q12, 0);
            assert_int_equal(o.fx_max_brake_q12, 0);
            assert_int_equal(o.status & TFM_ST_INPUT_INVALID, 0u);
        }
    }
}

static void zero_friction_gives_zero_force(void **st)
{
    (void)st;
    for (uint32_t model = 0u; model < 3u; model++) {
        tfm_est_t est;
        init_default(&est, model);
        tfm_est_wheel_input_t w;
        tfm_est_wheel_output_t o;
        nominal_wheel(&w, 15.0, -0.2, 0.1);
        w.mu_road_q16 = 0;
        step_one(&est, &w, &o);
        assert_int_equal(o.fx_q12, 0);
        assert_int_equal(o.fy_q12, 0);
        assert_int_equal(o.fy_max_q12, 0);
    }
}

/* slips and forces continuous through standstill and reversing */
static void low_speed_is_continuous(void **st)
{
    (void)st;
    for (uint32_t model = 0u; model < 3u; model++) {
        tfm_est_t est;
        init_default(&est, model);
        int32_t prev_fx = 0, prev_fy = 0;
        for (int i = -2000; i <= 2000; i++) {
            tfm_est_wheel_input_t w;
            tfm_est_wheel_output_t o;
            double vx = i / 1000.0; /* -2 .. 2 m/s */
            nominal_wheel(&w, 0.0, 0.0, 0.0);
            w.vx_q16 = q16(vx);
            w.vy_q16 = q16(0.02);
            w.omega_q16 = q16(vx / 0.31 + 0.01);
            step_one(&est, &w, &o);
            assert_true(((o.status & TFM_ST_LOW_SPEED) != 0u) == (fabs(vx) < 1.0));
            assert_true(abs(o.slip_ratio_q16) < 65536 / 10);
            if (i > -2000) {
                assert_true(abs(o.fx_q12 - prev_fx) < q12(20.0));
                assert_true(abs(o.fy_q12 - prev_fy) < q12(20.0));
            }
            prev_fx = o.fx_q12;
            prev_fy = o.fy_q12;
        }
        /* at standstill with a turning wheel: finite slip */
        tfm_est_wheel_input_t w;
        tfm_est_wheel_output_t o;
        nominal_wheel(&w, 0.0, 0.0, 0.0);
        w.omega_q16 = q16(1.0);
        step_one(&est, &w, &o);
        /* D(0) = v_low / 2 = 0.5 m/s: kappa = Omega re / D */
        assert_true(abs(o.slip_ratio_q16 - (int32_t)lround(0.31 / 0.5 * 65536.0)) <= 4);
    }
}

static void relaxation_converges_and_resets(void **st)
{
    (void)st;
    tfm_est_t est, ref_est;
    tfm_est_config_t cfg;
    tfm_est_default_config(&cfg);
    cfg.relaxation = 1u;
    init_cfg(&est, &cfg);
    cfg.relaxation = 0u;
    init_cfg(&ref_est, &cfg);
    cfg.relaxation = 1u;
    tfm_est_wheel_input_t w;
    tfm_est_wheel_output_t o, target;
    nominal_wheel(&w, 20.0, -0.08, 0.05);
    step_one(&ref_est, &w, &target);
    tfm_ref_state_t rs = {0.0, 0.0};
    int32_t prev = 0;
    for (int i = 0; i < 400; i++) {
        step_one(&est, &w, &o);
        tfm_ref_wheel_in_t ri;
        tfm_ref_wheel_out_t ro;
        tfm_ref_from_fixed(&w, &ri);
        tfm_ref_wheel(&g_syn.ref, &cfg, 0, &ri, NULL, &rs, &ro);
        assert_true(fabs(o.slip_ratio_q16 / 65536.0 - ro.kappa) < 1e-4);
        assert_true(o.slip_ratio_q16 <= prev); /* monotone approach to -0.08 */
        prev = o.slip_ratio_q16;
        if (i == 0) {
            assert_true(o.slip_ratio_q16 > target.slip_ratio_q16 / 2);
        }
    }
    assert_true(abs(o.slip_ratio_q16 - target.slip_ratio_q16) <= 2);
    assert_true(abs(o.fx_q12 - target.fx_q12) < q12(2.0));
    tfm_est_reset(&est);
    step_one(&est, &w, &o);
    assert_true(o.slip_ratio_q16 > target.slip_ratio_q16 / 2);
}

static void calibration_switch_at_step_boundary(void **st)
{
    (void)st;
    tfm_synth_opts_t o2 = {0u, 0u, 0u, 0.5, "synth-b", 0};
    tfm_synth_opts_t bad = {TFM_TABLE_CX_NORM, 0u, 0u, 1.0, NULL, 0};
    tfm_synth_t s2, s3;
    tfm_blob_t b2, b3;
    assert_int_equal(tfm_synth_build(&o2, &s2), 0);
    assert_int_equal(tfm_synth_build(&bad, &s3), 0);
    assert_int_equal(tfm_blob_validate(s2.blob, (uint32_t)s2.len, &b2), TFM_BLOB_OK);
    assert_int_equal(tfm_blob_validate(s3.blob, (uint32_t)s3.len, &b3), TFM_BLOB_OK);
    tfm_est_t est, est2;
    tfm_est_config_t cfg;
    tfm_est_detail_t d;
    tfm_est_default_config(&cfg);
    init_cfg(&est, &cfg);
    assert_int_equal(tfm_est_init(&est2, &b2, &cfg, &d), TFM_EST_OK);
    tfm_est_input_t in;
    tfm_est_output_t a, b, c;
    nominal_input(&in);
    for (int w = 0; w < 4; w++) {
        nominal_wheel(&in.wheel[w], 20.0, -0.3, 0.1); /* friction-limited */
    }
    tfm_est_step(&est, &in, &a);
    /* a bad blob changes nothing */
    assert_int_equal(tfm_est_calibrate(&est, &b3, &d), TFM_EST_ERR_MISSING_TABLE);
    assert_int_equal(d.table_id, TFM_TABLE_CX_NORM);
    tfm_est_step(&est, &in, &b);
    assert_memory_equal(&a, &b, sizeof a);
    /* a good one takes effect at the next step, not before */
    assert_int_equal(tfm_est_calibrate(&est, &b2, &d), TFM_EST_OK);
    assert_int_equal(tfm_est_calibrate(&est, &b2, &d), TFM_EST_ERR_BUSY);
    tfm_est_step(&est, &in, &b);
    tfm_est_step(&est2, &in, &c);
    assert_memory_equal(&b, &c, sizeof b);
    assert_true(abs(b.wheel[0].fx_q12) < abs(a.wheel[0].fx_q12) * 6 / 10);
    /* and back */
    assert_int_equal(tfm_est_calibrate(&est, &g_blob, &d), TFM_EST_OK);
    tfm_est_step(&est, &in, &b);
    assert_memory_equal(&a, &b, sizeof a);
    tfm_synth_free(&s2);
    tfm_synth_free(&s3);
}

/* The default configuration with the velocity from the vehicle inputs. */
static void init_vehicle_mode(tfm_est_t *est, tfm_est_config_t *cfg)
{
    tfm_est_default_config(cfg);
    cfg->velocity_source = TFM_EST_VEL_VEHICLE;
    init_cfg(est, cfg);
}

static void vehicle_mode_matches_reference(void **st)
{
    (void)st;
    tfm_est_t est;
    tfm_est_config_t cfg;
    init_vehicle_mode(&est, &cfg);
    for (int i = 0; i < 200; i++) {
        tfm_est_input_t in;
        tfm_est_output_t out;
        nominal_input(&in);
        double V = 5.0 + i * 0.2, vy = 0.3 * sin(i * 0.1), yaw = 0.5 * cos(i * 0.07);
        in.vehicle_vx_q16 = q16(V);
        in.vehicle_vy_q16 = q16(vy);
        in.yaw_rate_q16 = q16(yaw);
        for (int w = 0; w < 4; w++) {
            in.wheel[w].steer_q16 = w < 2 ? q16(0.3 * sin(i * 0.05 + w)) : 0;
            in.wheel[w].omega_q16 = q16(V / 0.31 * (1.0 - 0.02 * w));
        }
        tfm_est_step(&est, &in, &out);
        tfm_ref_vehicle_t veh = {in.vehicle_vx_q16 / 65536.0, in.vehicle_vy_q16 / 65536.0,
                                 in.yaw_rate_q16 / 65536.0};
        for (int w = 0; w < 4; w++) {
            tfm_ref_wheel_in_t ri;
            tfm_ref_wheel_out_t ro;
            tfm_ref_from_fixed(&in.wheel[w], &ri);
            tfm_ref_wheel(&g_syn.ref, &cfg, w, &ri, &veh, NULL, &ro);
            double tol = 0.005 * ro.mu_force * ri.fz + 0.001;
            assert_true(fabs(out.wheel[w].fx_q12 / 4096.0 - ro.fx) <= tol);
            assert_true(fabs(out.wheel[w].fy_q12 / 4096.0 - ro.fy) <= tol);
            assert_true(fabs(out.wheel[w].slip_angle_q16 / 65536.0 - ro.alpha) <= 2e-4);
        }
    }
}

/* The axle offsets of the vehicle speed (axle_dvx_q16): each axle's wheels
 * give exactly the outputs of a vehicle speed moved by its offset, the other
 * axle's are unchanged. */
static void axle_speed_offset_moves_that_axle_only(void **st)
{
    (void)st;
    tfm_est_t est;
    tfm_est_config_t cfg;
    init_vehicle_mode(&est, &cfg);
    for (uint32_t axle = 0u; axle < 2u; axle++) {
        for (int i = 0; i < 20; i++) {
            tfm_est_input_t in;
            tfm_est_output_t moved, same, plain;
            nominal_input(&in);
            in.yaw_rate_q16 = q16(0.2);
            for (int w = 0; w < 4; w++) {
                in.wheel[w].steer_q16 = w < 2 ? q16(0.05) : 0;
                in.wheel[w].omega_q16 = q16(20.0 / 0.31 * (1.0 - 0.01 * w));
            }
            const int32_t d = q16(-0.1 + 0.01 * i);
            in.axle_dvx_q16[axle] = d;
            tfm_est_reset(&est);
            tfm_est_step(&est, &in, &moved);
            in.axle_dvx_q16[axle] = 0;
            tfm_est_reset(&est);
            tfm_est_step(&est, &in, &plain);
            in.vehicle_vx_q16 += d;
            tfm_est_reset(&est);
            tfm_est_step(&est, &in, &same);
            for (uint32_t w = 0u; w < 4u; w++) {
                const tfm_est_wheel_output_t *ref = ((w >> 1u) == axle) ? &same.wheel[w] : &plain.wheel[w];
                assert_int_equal(moved.wheel[w].fx_q12, ref->fx_q12);
                assert_int_equal(moved.wheel[w].fy_q12, ref->fy_q12);
                assert_int_equal(moved.wheel[w].slip_ratio_q16, ref->slip_ratio_q16);
                assert_int_equal(moved.wheel[w].clamped_inputs, 0u);
            }
            assert_true(d == 0 || moved.wheel[2u * axle].slip_ratio_q16 != plain.wheel[2u * axle].slip_ratio_q16);
        }
    }
}

/* A forged blob (valid CRC, structure fine, physically absurd values: the
 * host tools load blobs without the ECU's range policy) with the largest
 * cornering and camber stiffnesses its int16 tables can hold, at the
 * largest slip angle and camber the inputs allow, on every model: the step
 * saturates and stays defined (host-san: UBSan aborts on any overflow). */
static void forged_extreme_stiffness_saturates(void **st)
{
    (void)st;
    uint8_t *buf = malloc(g_syn.len);
    assert_non_null(buf);
    memcpy(buf, g_syn.blob, g_syn.len);
    static const uint32_t ids[2] = {TFM_TABLE_CY_NORM, TFM_TABLE_CGAMMA_NORM};
    for (int k = 0; k < 2; k++) {
        tfm_blob_table_t t;
        assert_int_equal(tfm_blob_find_table(&g_blob, ids[k], &t), 0);
        size_t off = (size_t)((const uint8_t *)t.data - g_syn.blob);
        size_t n = (size_t)t.length[0] * t.length[1] * t.length[2];
        for (size_t i = 0; i < n; i++) {
            const int16_t v = 32767;
            memcpy(&buf[off + 2u * i], &v, 2u);
        }
        /* its descriptor (core/tfm_blob.h: id u16 at 0, frac_bits u8 at 3,
         * data offset u32 at 12): Q format 1, the coarsest the estimator
         * takes (values up to 16383 per unit load) */
        int found = 0;
        for (size_t q = 0; q + 16u <= g_syn.len; q += 4u) {
            uint16_t id16;
            uint32_t doff;
            memcpy(&id16, &buf[q], 2u);
            memcpy(&doff, &buf[q + 12u], 4u);
            if ((id16 == ids[k]) && (doff == off)) {
                buf[q + 3u] = 1u;
                found++;
            }
        }
        assert_int_equal(found, 1);
    }
    const uint32_t crc = tfm_crc32(buf, g_syn.len - 4u);
    memcpy(&buf[g_syn.len - 4u], &crc, 4u);
    tfm_blob_t forged;
    assert_int_equal(tfm_blob_validate(buf, (uint32_t)g_syn.len, &forged), TFM_BLOB_OK);
    static const uint32_t models[3] = {TFM_EST_MODEL_DUGOFF, TFM_EST_MODEL_GIM, TFM_EST_MODEL_TABLE};
    for (int m = 0; m < 3; m++) {
        for (int c = 0; c < 3; c++) {
            tfm_est_config_t cfg;
            tfm_est_default_config(&cfg);
            cfg.model = models[m];
            cfg.combine = (uint32_t)c;
            static tfm_est_t est;
            tfm_est_detail_t d;
            if (tfm_est_init(&est, &forged, &cfg, &d) != TFM_EST_OK) {
                continue; /* a model this table set cannot run */
            }
            for (int sgn = -1; sgn <= 1; sgn += 2) {
                tfm_est_input_t in;
                nominal_input(&in);
                for (int w = 0; w < 4; w++) {
                    in.wheel[w].vy_q16 = q16(-100.0 * sgn);
                    in.wheel[w].vx_q16 = q16(1.0);
                    in.wheel[w].camber_q16 = q16(0.35 * sgn);
                    in.wheel[w].fz_q12 = q12(30000.0);
                }
                tfm_est_output_t out;
                tfm_est_step(&est, &in, &out);
                for (int w = 0; w < 4; w++) {
                    assert_true(out.wheel[w].utilization_q16 >= 0);
                }
            }
        }
    }
    free(buf);
}

static void outputs_peak_and_stiffness(void **st)
{
    (void)st;
    tfm_est_t est;
    init_default(&est, TFM_EST_MODEL_DUGOFF);
    tfm_est_wheel_input_t w;
    tfm_est_wheel_output_t o;
    nominal_wheel(&w, 20.0, 0.0, 0.0);
    step_one(&est, &w, &o);
    tfm_ref_params_t p;
    tfm_ref_params(&g_syn.ref, 4000.0, 0.9, 230.0, &p);
    assert_true(fabs(o.cx_n - p.v[TFM_TABLE_CX_NORM - 1] * 4000.0) <= 2.0);
    assert_true(fabs(o.cy_n_per_rad - p.v[TFM_TABLE_CY_NORM - 1] * 4000.0) <= 2.0);
    /* the peaks (tables at zero sliding speed) at 20 m/s: friction g mu0,
     * slip g^2 s0, g = max(1 - As V s0, 0.6) (est_wheel_speed) */
    double as = p.v[TFM_TABLE_FRICTION_DECAY - 1];
    double s0[3] = {p.v[TFM_TABLE_SLIP_PEAK_BRAKE - 1], p.v[TFM_TABLE_SLIP_PEAK_DRIVE - 1],
                    p.v[TFM_TABLE_ALPHA_PEAK - 1]};
    double g[3];
    for (int i = 0; i < 3; i++) {
        g[i] = fmax(1.0 - as * 20.0 * s0[i], 0.6);
    }
    assert_true(as > 0.0 && g[0] < 1.0);
    assert_true(fabs(-o.slip_ratio_peak_brake_q16 / 65536.0 - s0[0] * g[0] * g[0]) < 1e-4);
    assert_true(fabs(o.slip_ratio_peak_drive_q16 / 65536.0 - s0[1] * g[1] * g[1]) < 1e-4);
    assert_true(fabs(o.slip_angle_peak_q16 / 65536.0 - s0[2] * g[2] * g[2]) < 1e-4);
    assert_true(fabs(o.fx_max_brake_q12 / 4096.0 - p.v[0] * g[0] * 4000.0) < 0.5);
    assert_true(fabs(o.fy_max_q12 / 4096.0 - p.v[2] * g[2] * 4000.0) < 0.5);
    assert_true(fabs(o.mu_peak_brake_q16 / 65536.0 - p.v[0] * g[0]) < 1e-4);
    assert_int_equal(o.status, 0u);
    /* faster: lower peak friction and peak slip */
    tfm_est_wheel_output_t o60;
    nominal_wheel(&w, 60.0, 0.0, 0.0);
    step_one(&est, &w, &o60);
    assert_true(o60.mu_peak_brake_q16 < o.mu_peak_brake_q16 && o60.mu_peak_lateral_q16 < o.mu_peak_lateral_q16);
    assert_true(o60.slip_ratio_peak_brake_q16 > o.slip_ratio_peak_brake_q16); /* negative: smaller |kappa| */
    nominal_wheel(&w, 20.0, 0.0, 0.0);
    /* beyond the load axis: flagged */
    w.fz_q12 = q12(13000.0);
    step_one(&est, &w, &o);
    assert_true((o.status & TFM_ST_TABLE_EDGE) != 0u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(init_rejects_null),
        cmocka_unit_test(init_rejects_bad_config_fields),
        cmocka_unit_test(init_names_each_missing_table),
        cmocka_unit_test(init_rejects_wrong_unit_and_dims),
        cmocka_unit_test(step_before_init_is_safe),
        cmocka_unit_test(each_input_is_clamped_and_flagged),
        cmocka_unit_test(each_invalid_input_gives_zero_output),
        cmocka_unit_test(fy_is_odd_in_alpha),
        cmocka_unit_test(sliding_force_opposes_sliding_velocity),
        cmocka_unit_test(locked_wheel_at_100_mps_brakes_and_zero_load_uses_nothing),
        cmocka_unit_test(fx_grows_with_slip_up_to_peak),
        cmocka_unit_test(forces_stay_inside_ellipse_and_bound),
        cmocka_unit_test(zero_load_gives_zero_force),
        cmocka_unit_test(zero_friction_gives_zero_force),
        cmocka_unit_test(low_speed_is_continuous),
        cmocka_unit_test(relaxation_converges_and_resets),
        cmocka_unit_test(calibration_switch_at_step_boundary),
        cmocka_unit_test(vehicle_mode_matches_reference),
        cmocka_unit_test(outputs_peak_and_stiffness),
        cmocka_unit_test(axle_speed_offset_moves_that_axle_only),
        cmocka_unit_test(forged_extreme_stiffness_saturates),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
