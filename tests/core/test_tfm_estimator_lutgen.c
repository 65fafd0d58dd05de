/* Table-curve mode of core/tfm_estimator against lut_gen's brush model
 * (lut_gen/lg_tire_model.h, the model the tables were generated from) at the
 * table grid points: the firmware's default calibration (lut_gen, tire
 * p205-55r16) read through tfm_est_step at every (load, road friction, slip)
 * breakpoint of the curve tables, pure braking / driving slip and pure side
 * slip at the nominal pressure and the tables' reference speed (20 m/s).
 * Bound: |dFx|, |dFy| <= 2 % of mu Fz (mu: the largest peak friction at that
 * load and road). Also: the default model (Dugoff + ellipse) initializes on
 * every lut_gen table set shipped in firmware. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "lg_mf.h"
#include "lg_tables.h"
#include "lg_tir.h"
#include "lg_tire.h"
#include "lg_tire_model.h"
#include "tfm_blob.h"
#include "tfm_crc32.h"
#include "tfm_default_calibration.h"
#include "tfm_estimator.h"

static int axis_of(const tfm_blob_t *b, uint32_t table_id, uint32_t k, double *bp, uint32_t *n)
{
    tfm_blob_table_t t;
    tfm_blob_axis_t a;
    if (tfm_blob_find_table(b, table_id, &t) != 0 || tfm_blob_axis(b, t.axis_index[k], &a) != 0) {
        return -1;
    }
    for (uint32_t i = 0; i < a.axis.length; i++) {
        bp[i] = ldexp((double)a.axis.breakpoints[i], -(int)a.frac_bits);
    }
    *n = a.axis.length;
    return 0;
}

/* The default calibration's tire (lut_gen/tires/p205-55r16.tire) and the
 * built-in calibration generated from it, validated. */
static void load_p205(lg_tire_t *tire, tfm_blob_t *b)
{
    char err[256];
    assert_int_equal(lg_tire_load("lut_gen/tires/p205-55r16.tire", tire, err, sizeof err), 0);
    assert_int_equal(tfm_blob_validate(tfm_default_calibration, tfm_default_calibration_size, b), TFM_BLOB_OK);
}

/* One step of wheel 0 at speed vx, slip ratio kappa, slip angle alpha (wheel
 * mode, rolling radius 0.25 m as configured by the callers), load fz,
 * pressure p, road friction mu; its outputs in *out. */
static const tfm_est_wheel_output_t *step_wheel(tfm_est_t *est, tfm_est_output_t *out, double vx, double kappa,
                                                double alpha, double fz, double p, double mu)
{
    const double re = 0.25;
    tfm_est_input_t in;
    memset(&in, 0, sizeof in);
    tfm_est_wheel_input_t *x = &in.wheel[0];
    x->vx_q16 = (int32_t)lround(vx * 65536.0);
    x->vy_q16 = (int32_t)lround(vx * tan(alpha) * 65536.0);
    x->omega_q16 = (int32_t)lround((vx + vx * kappa) / re * 65536.0);
    x->fz_q12 = (int32_t)lround(fz * 4096.0);
    x->pressure_q16 = (int32_t)lround(p * 65536.0);
    x->mu_road_q16 = (int32_t)lround(mu * 65536.0);
    x->valid = 0xFFFFFFFFu;
    tfm_est_step(est, &in, out);
    return &out->wheel[0];
}

/* est initialized on blob b with the model and combination, rolling radius
 * 0.25 m on every wheel (step_wheel's). */
static void init_est(tfm_est_t *est, const tfm_blob_t *b, uint32_t model, uint32_t combine)
{
    tfm_est_config_t cfg;
    tfm_est_detail_t d;
    tfm_est_default_config(&cfg);
    cfg.model = model;
    cfg.combine = combine;
    for (int w = 0; w < 4; w++) {
        cfg.rolling_radius_q28[w] = 1 << 26; /* 0.25 m, exact */
    }
    assert_int_equal(tfm_est_init(est, b, &cfg, &d), TFM_EST_OK);
}

/* The 2-D brush of the combined-slip oracles: 100 x 2 elements. */
static void brush_2d(lg_tire_state_t *ts)
{
    ts->brush.model = LG_BRUSH_2D;
    ts->brush.n_x = 100;
    ts->brush.n_y = 2;
}

static void every_model_accepts_lut_gen_set(void **st)
{
    (void)st;
    tfm_blob_t b;
    assert_int_equal(tfm_blob_validate(tfm_default_calibration, tfm_default_calibration_size, &b),
                     TFM_BLOB_OK);
    for (uint32_t model = 0u; model < 3u; model++) {
        for (uint32_t relax = 0u; relax < 2u; relax++) {
            tfm_est_t est;
            tfm_est_config_t cfg;
            tfm_est_detail_t d;
            tfm_est_default_config(&cfg);
            cfg.model = model;
            cfg.relaxation = relax;
            tfm_est_status_t r = tfm_est_init(&est, &b, &cfg, &d);
            if (r != TFM_EST_OK) {
                printf("  model %u: %s %s\n", model, tfm_est_status_name(r), tfm_est_table_name(d.table_id));
            }
            assert_int_equal(r, TFM_EST_OK);
        }
    }
}

static void table_mode_matches_brush_at_grid_points(void **st)
{
    (void)st;
    lg_tire_t tire;
    char err[256];
    tfm_blob_t b;
    load_p205(&tire, &b);
    double load[64], mu[64], sr[64], sa[64];
    uint32_t nl, nm, nsr, nsa;
    assert_int_equal(axis_of(&b, TFM_TABLE_MUX_BRAKE_CURVE, 0, load, &nl), 0);
    assert_int_equal(axis_of(&b, TFM_TABLE_MUX_BRAKE_CURVE, 1, mu, &nm), 0);
    assert_int_equal(axis_of(&b, TFM_TABLE_MUX_BRAKE_CURVE, 2, sr, &nsr), 0);
    assert_int_equal(axis_of(&b, TFM_TABLE_MUY_CURVE, 2, sa, &nsa), 0);
    tfm_est_t est;
    init_est(&est, &b, (uint32_t)TFM_EST_MODEL_TABLE, (uint32_t)TFM_EST_COMBINE_BRUSH);
    const double vx = 20.0, p = tire.nominal_pressure_kpa;
    double worst = 0.0;
    unsigned n = 0, sign_errors = 0;
    for (uint32_t i = 0; i < nl; i++) {
        if (load[i] <= 0.0) {
            continue;
        }
        lg_tire_state_t ts;
        assert_int_equal(lg_tire_state(&tire, load[i], p, NULL, &ts, err, sizeof err), 0);
        for (uint32_t j = 0; j < nm; j++) {
            for (int dir = 0; dir < 3; dir++) {
                uint32_t ns = dir == 2 ? nsa : nsr;
                for (uint32_t k = 0; k < ns; k++) {
                    double kappa = dir == 0 ? -sr[k] : (dir == 1 ? sr[k] : 0.0);
                    double alpha = dir == 2 ? sa[k] : 0.0;
                    if (kappa <= -1.0) {
                        continue; /* locked wheel: omega = 0, see below */
                    }
                    lg_brush_output_t bo;
                    memset(&bo, 0, sizeof bo);
                    int rc = lg_tire_forces(&ts, kappa, alpha, 0.0, mu[j], vx, &bo);
                    assert_true(rc >= 0);
                    tfm_est_output_t out;
                    const tfm_est_wheel_output_t *o = step_wheel(&est, &out, vx, kappa, alpha, load[i], p, mu[j]);
                    double mup = fmax(o->mu_peak_brake_q16, fmax(o->mu_peak_drive_q16, o->mu_peak_lateral_q16)) / 65536.0;
                    double scale = mup * load[i];
                    double dfx = fabs(o->fx_q12 / 4096.0 - bo.fx_n) / scale;
                    double dfy = fabs(o->fy_q12 / 4096.0 - bo.fy_n) / scale;
                    if ((fabs(bo.fy_n) > 0.01 * scale && (o->fy_q12 > 0) != (bo.fy_n > 0)) ||
                        (fabs(bo.fx_n) > 0.01 * scale && (o->fx_q12 > 0) != (bo.fx_n > 0))) {
                        sign_errors++;
                    }
                    if (fmax(dfx, dfy) > worst) {
                        worst = fmax(dfx, dfy);
                        if (worst > 0.02) {
                            printf("  Fz %.0f mu %.2f kappa %.4f alpha %.4f: est %.1f %.1f brush %.1f %.1f\n",
                                   load[i], mu[j], kappa, alpha, o->fx_q12 / 4096.0, o->fy_q12 / 4096.0,
                                   bo.fx_n, bo.fy_n);
                        }
                    }
                    n++;
                }
            }
        }
    }
    printf("  table mode vs lut_gen brush: %u grid points, worst |dF| %.3f %% of mu Fz, %u sign errors\n",
           n, 100.0 * worst, sign_errors);
    assert_int_equal(sign_errors, 0u);
    assert_true(worst <= 0.02);
}

/* Issue 15, combined slip: every model against lut_gen's 2-D brush (the
 * same tire, p205-55r16, 100 x 2 grid, rigid carcass as the tables, at the
 * tables' reference speed 20 m/s) over |kappa| <= 1, |alpha| <= 0.35 rad,
 * loads 0.5 / 1.0 / 1.5 x rated, road friction 0.1 .. 1.2: worst |dF| =
 * |(dFx, dFy)| in % of mu Fz for each combination.
 *   table: its curves are the brush's own pure-slip curves (at zero
 *   sliding speed, the friction at the wheel's sliding speed applied by
 *   similarity), so its error is the combination's: bound 3 % (issue 15).
 *   The worst point's magnitude and direction parts are printed.
 *   Dugoff, Gim: their own pure-slip shape differs from the brush's (peak
 *   and decline), measured on the pure-slip points of the same grid; the
 *   combined-slip error may exceed that by at most 1 % of mu Fz (Dugoff)
 *   and 3 % (Gim: its sliding part along the slips, without the tread's
 *   anisotropy).
 *   Every model: the default at most 0.3 x the ellipse's error. */
static void combined_slip_against_2d_brush(void **st)
{
    (void)st;
    lg_tire_t tire;
    char err[256];
    tfm_blob_t b;
    load_p205(&tire, &b);
    static const double loads[3] = {0.5, 1.0, 1.5};
    static const double mus[5] = {0.1, 0.3, 0.6, 0.9, 1.2};
    static const double alphas[8] = {0.0, 0.01, 0.03, 0.06, 0.1, 0.15, 0.25, 0.35};
    const double vx = 20.0, p = tire.nominal_pressure_kpa;
    double worst[3][3];
    double pure[3];
    double at[5] = {0.0, 0.0, 0.0, 0.0, 0.0}; /* table's worst: Fz, mu, kappa, alpha, e */
    double split[2] = {0.0, 0.0};              /* its magnitude and direction parts */
    memset(worst, 0, sizeof worst);
    memset(pure, 0, sizeof pure);
    for (int li = 0; li < 3; li++) {
        double fz = loads[li] * tire.rated_load_n;
        lg_tire_state_t ts;
        assert_int_equal(lg_tire_state(&tire, fz, p, NULL, &ts, err, sizeof err), 0);
        brush_2d(&ts);
        for (int mi = 0; mi < 5; mi++) {
            for (int ai = 0; ai < 8; ai++) {
                for (int ki = -20; ki <= 20; ki++) {
                    double kappa = (ki < 0 ? -1.0 : 1.0) * pow(abs(ki) / 20.0, 2.0);
                    double alpha = alphas[ai];
                    lg_brush_output_t bo;
                    memset(&bo, 0, sizeof bo);
                    assert_true(lg_tire_forces(&ts, kappa, alpha, 0.0, mus[mi], vx, &bo) >= 0);
                    for (uint32_t model = 0u; model < 3u; model++) {
                        for (uint32_t combine = 0u; combine < 3u; combine++) {
                            tfm_est_t est;
                            init_est(&est, &b, model, combine);
                            tfm_est_output_t out;
                            const tfm_est_wheel_output_t *o = step_wheel(&est, &out, vx, kappa, alpha, fz, p, mus[mi]);
                            double mup = fmax(o->mu_peak_brake_q16,
                                              fmax(o->mu_peak_drive_q16, o->mu_peak_lateral_q16)) / 65536.0;
                            double ex = o->fx_q12 / 4096.0, ey = o->fy_q12 / 4096.0;
                            double e = hypot(ex - bo.fx_n, ey - bo.fy_n) / (mup * fz);
                            if (combine == 0u && e > worst[model][0] && model == 2u) {
                                double m0 = hypot(ex, ey), m1 = hypot(bo.fx_n, bo.fy_n);
                                at[0] = fz;
                                at[1] = mus[mi];
                                at[2] = kappa;
                                at[3] = alpha;
                                split[0] = fabs(m0 - m1) / (mup * fz);
                                split[1] = fabs(remainder(atan2(ey, ex) - atan2(bo.fy_n, bo.fx_n),
                                                          2.0 * 3.14159265358979)) * 180.0 / 3.14159265358979;
                            }
                            worst[model][combine] = fmax(worst[model][combine], e);
                            if (combine == 0u && (ai == 0 || ki == 0)) {
                                pure[model] = fmax(pure[model], e);
                            }
                        }
                    }
                }
            }
        }
    }
    static const char *const mn[3] = {"dugoff", "gim", "table"};
    for (int m = 0; m < 3; m++) {
        printf("  %s vs 2-D brush, combined slip: worst |dF| brush %.2f %% (pure slip alone %.2f %%), native "
               "%.2f %%, ellipse %.2f %% of mu Fz\n",
               mn[m], 100.0 * worst[m][0], 100.0 * pure[m], 100.0 * worst[m][1], 100.0 * worst[m][2]);
        assert_true(worst[m][0] <= 0.3 * worst[m][2]);
    }
    {
        printf("  table's worst at Fz %.0f N, mu %.1f, kappa %.3f, alpha %.2f: |F| part %.2f %%, direction "
               "%.2f deg\n", at[0], at[1], at[2], at[3], 100.0 * split[0], split[1]);
    }
    assert_true(worst[2][0] <= 0.03);
    assert_true(worst[0][0] <= pure[0] + 0.01);
    assert_true(worst[1][0] <= pure[1] + 0.03);
}

/* Issue 15, speed: the tables hold the brush at zero sliding speed and the
 * estimator applies the sliding-speed friction at the wheel's speed
 * (est_wheel_speed, tfm_estimator_curve.c).  Against lut_gen's brush at
 * 5 / 20 / 40 / 60 m/s (p205-55r16, 0.5 / 1.0 / 1.5 x rated load, road
 * friction 0.3 / 0.6 / 1.0, braking, driving, lateral): the peak outputs
 * within 2 % of mu Fz (peak friction) and 10 % (peak slip), and the table
 * model's force at the brush's peak slip within 2 % of mu Fz. */
static void speed_against_brush(void **st)
{
    (void)st;
    lg_tire_t tire;
    char err[256];
    tfm_blob_t b;
    load_p205(&tire, &b);
    static const double speeds[4] = {5.0, 20.0, 40.0, 60.0};
    static const double loads[3] = {0.5, 1.0, 1.5};
    static const double mus[3] = {0.3, 0.6, 1.0};
    const double p = tire.nominal_pressure_kpa;
    double wmu = 0.0, wslip = 0.0, wf = 0.0;
    tfm_est_t est;
    init_est(&est, &b, (uint32_t)TFM_EST_MODEL_TABLE, (uint32_t)TFM_EST_COMBINE_BRUSH);
    for (int li = 0; li < 3; li++) {
        double fz = loads[li] * tire.rated_load_n;
        lg_tire_state_t ts;
        assert_int_equal(lg_tire_state(&tire, fz, p, NULL, &ts, err, sizeof err), 0);
        for (int mi = 0; mi < 3; mi++) {
            for (int vi = 0; vi < 4; vi++) {
                double v = speeds[vi];
                for (int dir = 0; dir < 3; dir++) {
                    double pk = 0.0, ps = 0.0;
                    lg_tables_peak(&ts, dir, dir == 2 ? 1.0 : tire.tables.slip_ratio_max, mus[mi], v, &pk, &ps);
                    double kappa = dir == 0 ? -ps : (dir == 1 ? ps : 0.0);
                    double alpha = dir == 2 ? ps : 0.0;
                    tfm_est_output_t out;
                    const tfm_est_wheel_output_t *o = step_wheel(&est, &out, v, kappa, alpha, fz, p, mus[mi]);
                    double mu_e = (dir == 0 ? o->mu_peak_brake_q16 : (dir == 1 ? o->mu_peak_drive_q16
                                                                               : o->mu_peak_lateral_q16)) / 65536.0;
                    double s_e = fabs((dir == 0 ? o->slip_ratio_peak_brake_q16
                                                : (dir == 1 ? o->slip_ratio_peak_drive_q16 : o->slip_angle_peak_q16)) /
                                      65536.0);
                    double f_e = fabs((dir == 2 ? o->fy_q12 : o->fx_q12) / 4096.0) / fz;
                    wmu = fmax(wmu, fabs(mu_e - pk) / pk);
                    wslip = fmax(wslip, fabs(s_e - ps) / ps);
                    wf = fmax(wf, fabs(f_e - pk) / pk);
                }
            }
        }
    }
    printf("  speed 5 .. 60 m/s vs lut_gen brush: peak friction worst %.2f %% of mu Fz, peak slip worst %.2f %%, "
           "table model's force at the peak slip %.2f %% of mu Fz\n", 100.0 * wmu, 100.0 * wslip, 100.0 * wf);
    assert_true(wmu <= 0.02);
    assert_true(wslip <= 0.10);
    assert_true(wf <= 0.02);
}

/* Issue 15, combined slip: a locked (kappa = -1) or spinning (kappa = 2, 4)
 * wheel slides over its whole contact, so its force opposes the sliding
 * velocity (Vsx, Vsy) ~ (-kappa, tan alpha) (Coulomb friction, Pacejka 2012
 * sec. 3.2.3): in ISO output axes along (kappa, -tan alpha).  On the table
 * set of every shipped tire (lut_gen/tires/: the four .tire files and the
 * Magic Formula .tir), generated here on the coarse grid at tolerance 0.1
 * (quick; the direction is the combined form's, the table accuracy only
 * moves the magnitude), every model in its default combination, loads 0.5 /
 * 1.0 / 1.5 x rated, road friction 0.1 .. 1.2, slip angles 0.02 .. 1.22 rad:
 * within 2 degrees.  One physical exception is allowed and counted: a
 * spinning wheel whose tread still turns its elements' force away from the
 * sliding velocity in lut_gen's own 2-D brush of that tire (a rolling tread
 * carries its deflection change into each tip's sliding velocity, which
 * with kx != ky is not along the deflection: the soft, anisotropic
 * mrf-4.00-8 at high load) may lie beyond 2 degrees on the brush's side and
 * not beyond it.  A locked wheel (no rolling) has no exception.  The worst
 * angles are printed. */
static void sliding_direction_on_every_shipped_tire(void **st)
{
    (void)st;
    static const char *const files[] = {"lut_gen/tires/p205-55r16.tire", "lut_gen/tires/jr78-15.tire",
                                        "lut_gen/tires/mrf-4.00-8.tire", "lut_gen/tires/racing-slick.tire",
                                        "lut_gen/tires/tno-205-60r15-mf61.tir"};
    static const double kappas[3] = {-1.0, 2.0, 4.0};
    static const double loads[3] = {0.5, 1.0, 1.5};
    static const double mus[5] = {0.1, 0.3, 0.6, 0.9, 1.2};
    const double deg = 180.0 / 3.14159265358979;
    static lg_tir_t mf;
    double worst_locked = 0.0;
    unsigned beyond = 0, beyond_bad = 0;
    for (size_t fi = 0; fi < sizeof files / sizeof files[0]; fi++) {
        lg_tire_t tire;
        char err[512];
        int is_tir = lg_tir_file_is_tir(files[fi]);
        if (is_tir) {
            assert_int_equal(lg_tir_load(files[fi], &mf, err, sizeof err), 0);
            lg_mf_tire(&mf, files[fi], &tire);
        } else {
            assert_int_equal(lg_tire_load(files[fi], &tire, err, sizeof err), 0);
        }
        lg_table_set_t set;
        lg_tables_options_t opt = {1, 0, 0.1, NULL};
        assert_int_equal(lg_tables_generate(&tire, &opt, &set, err, sizeof err), 0);
        uint8_t *blob = aligned_alloc(8, (set.blob_len + 7u) / 8u * 8u);
        assert_non_null(blob);
        memcpy(blob, set.blob, set.blob_len);
        tfm_blob_t b;
        assert_int_equal(tfm_blob_validate(blob, (uint32_t)set.blob_len, &b), TFM_BLOB_OK);
        double worst[3][2]; /* model, locked / spinning */
        double worst_brush = 0.0;
        memset(worst, 0, sizeof worst);
        for (int li = 0; li < 3; li++) {
            double fz = loads[li] * tire.rated_load_n;
            lg_tire_state_t ts;
            memset(&ts, 0, sizeof ts);
            if (!is_tir) {
                assert_int_equal(lg_tire_state(&tire, fz, tire.nominal_pressure_kpa, NULL, &ts, err, sizeof err), 0);
                brush_2d(&ts);
            }
            for (uint32_t model = 0u; model < 3u; model++) {
                tfm_est_t est;
                init_est(&est, &b, model, (uint32_t)TFM_EST_COMBINE_BRUSH);
                for (int mi = 0; mi < 5; mi++) {
                    for (int ik = 0; ik < 3; ik++) {
                        for (double a = 0.02; a < 1.23; a += 0.05) {
                            tfm_est_output_t out;
                            const tfm_est_wheel_output_t *o =
                                step_wheel(&est, &out, 15.0, kappas[ik], a, fz, tire.nominal_pressure_kpa, mus[mi]);
                            double want = atan2(-tan(a), kappas[ik]);
                            double e = remainder(atan2(o->fy_q12 / 4096.0, o->fx_q12 / 4096.0) - want,
                                                 2.0 * 3.14159265358979) * deg;
                            int spin = ik > 0;
                            worst[model][spin] = fmax(worst[model][spin], fabs(e));
                            assert_true(hypot(o->fx_q12, o->fy_q12) > 0.05 * mus[mi] * fz * 4096.0);
                            if (fabs(e) > 2.0) {
                                /* the brush's own angle to the sliding velocity at that point */
                                double eb = 0.0;
                                if (spin && !is_tir) {
                                    lg_brush_output_t bo;
                                    memset(&bo, 0, sizeof bo);
                                    assert_true(lg_tire_forces(&ts, kappas[ik], a, 0.0, mus[mi], 15.0, &bo) >= 0);
                                    eb = remainder(atan2(bo.fy_n, bo.fx_n) - want, 2.0 * 3.14159265358979) * deg;
                                }
                                beyond++;
                                worst_brush = fmax(worst_brush, fabs(eb));
                                if (!(e * eb > 0.0 && fabs(e) <= fabs(eb))) {
                                    beyond_bad++;
                                    printf("  %s model %u Fz %.0f mu %.1f kappa %.0f alpha %.2f: %.2f deg (brush "
                                           "%.2f deg)\n", tire.id, model, fz, mus[mi], kappas[ik], a, e, eb);
                                }
                            }
                        }
                    }
                }
            }
        }
        printf("  %s: worst angle to the sliding velocity, locked / spinning: dugoff %.3f / %.3f, gim %.3f / "
               "%.3f, table %.3f / %.3f deg", tire.id, worst[0][0], worst[0][1], worst[1][0], worst[1][1],
               worst[2][0], worst[2][1]);
        printf(worst_brush > 0.0 ? " (beyond 2 deg only where the brush turns further: up to %.2f deg)\n" : "\n",
               worst_brush);
        worst_locked = fmax(worst_locked, fmax(worst[0][0], fmax(worst[1][0], worst[2][0])));
        free(blob);
        lg_table_set_free(&set);
    }
    printf("  every shipped tire: locked worst %.3f deg; %u spinning points beyond 2 deg, %u of them not "
           "within the brush's own angle\n", worst_locked, beyond, beyond_bad);
    assert_true(worst_locked <= 2.0);
    assert_int_equal(beyond_bad, 0u);
}

/* One step of wheels 0 (left) and 1 (right) at the same speed vx, slip
 * ratio kappa (by the estimator's own radius re), slip angle alpha, load,
 * pressure and road friction (wheel mode, table radius). */
static void step_pair(tfm_est_t *est, tfm_est_output_t *out, double vx, double re, double kappa, double alpha,
                      double fz, double mu)
{
    tfm_est_input_t in;
    memset(&in, 0, sizeof in);
    for (int w = 0; w < 2; w++) {
        tfm_est_wheel_input_t *x = &in.wheel[w];
        x->vx_q16 = (int32_t)lround(vx * 65536.0);
        x->vy_q16 = (int32_t)lround(vx * tan(alpha) * 65536.0);
        x->omega_q16 = (int32_t)lround((vx + vx * kappa) / re * 65536.0);
        x->fz_q12 = (int32_t)lround(fz * 4096.0);
        x->pressure_q16 = (int32_t)lround(200.0 * 65536.0);
        x->mu_road_q16 = (int32_t)lround(mu * 65536.0);
        x->valid = 0xFFFFFFFFu;
    }
    tfm_est_step(est, &in, out);
}

/* The shipped .tir into p and its coarse table set into set, validated into b. */
static void mf_coarse_set(lg_tir_t *p, lg_table_set_t *set, tfm_blob_t *b)
{
    lg_tire_t tire;
    char err[256];
    assert_int_equal(lg_tir_load("lut_gen/tires/tno-205-60r15-mf61.tir", p, err, sizeof err), 0);
    lg_mf_tire(p, "tno-205-60r15-mf61.tir", &tire);
    lg_tables_options_t o = {1, 0, 0.0, NULL};
    assert_int_equal(lg_tables_generate(&tire, &o, set, err, sizeof err), 0);
    assert_int_equal(tfm_blob_validate(set->blob, (uint32_t)set->blob_len, b), TFM_BLOB_OK);
}

/* The blob's CRC-32 (its last 4 bytes) recomputed after an edit. */
static void reseal(uint8_t *blob, size_t len)
{
    const uint32_t crc = tfm_crc32(blob, (uint32_t)len - 4u);
    for (int k = 0; k < 4; k++) {
        blob[len - 4u + (size_t)k] = (uint8_t)(crc >> (8 * k));
    }
}

/* The optional tables of a Magic Formula set (tfm_tables.h), read by the
 * default model: the rolling radius at the wheel's speed is the file's
 * (MF-Tyre 6.1 free radius, qV1), the lateral force at zero slip angle the
 * file's ply-steer / conicity / SVyk force (mirrored on the right wheel),
 * faded out beyond the lateral peak (Fy odd in alpha there again). */
static void mf_offsets_and_radius_speed(void **st)
{
    (void)st;
    static lg_tir_t p;
    static lg_table_set_t set;
    tfm_blob_t b;
    tfm_est_t est;
    tfm_est_output_t out;
    tfm_est_config_t cfg;
    tfm_est_detail_t d;
    mf_coarse_set(&p, &set, &b);
    tfm_est_default_config(&cfg);
    assert_int_equal(tfm_est_init(&est, &b, &cfg, &d), TFM_EST_OK);
    const double fz = 4000.0;
    double worst_re = 0.0, worst_fy = 0.0;
    for (int iv = 0; iv < 3; iv++) {
        const double vx = (iv == 0) ? 3.0 : (iv == 1) ? 16.7 : 40.0;
        step_pair(&est, &out, vx, 0.3, 0.0, 0.0, fz, 1.0);
        const double re = out.wheel[0].rolling_radius_q16 / 65536.0;
        lg_mf_input_t in = lg_mf_input(&p, fz, 0.0, 0.0, 0.0);
        lg_mf_output_t m;
        in.pressure_pa = 200e3;
        in.vx_mps = vx;
        assert_int_equal(lg_mf_eval(&p, &in, &m), 0);
        worst_re = fmax(worst_re, fabs(re - m.re_m));
        for (int im = 0; im < 2; im++) {
            const double mu = (im == 0) ? 1.0 : 0.3;
            for (int ik = 0; ik < 3; ik++) {
                const double kappa = (ik == 0) ? 0.0 : (ik == 1) ? -0.05 : 0.03;
                step_pair(&est, &out, vx, re, kappa, 0.0, fz, mu);
                in.kappa = kappa;
                in.road_mu = mu;
                assert_int_equal(lg_mf_eval(&p, &in, &m), 0);
                const double fy_l = out.wheel[0].fy_q12 / 4096.0, fy_r = out.wheel[1].fy_q12 / 4096.0;
                assert_int_equal(out.wheel[0].fy_q12, -out.wheel[1].fy_q12);
                worst_fy = fmax(worst_fy, fabs(fy_l - m.fy_n) / (mu * fz));
                (void)fy_r;
            }
        }
    }
    /* beyond the lateral peak slip angle the force is odd in alpha again */
    step_pair(&est, &out, 20.0, 0.3, -0.05, 0.3, fz, 1.0);
    const int32_t fy_pos = out.wheel[0].fy_q12;
    step_pair(&est, &out, 20.0, 0.3, -0.05, -0.3, fz, 1.0);
    assert_int_equal(out.wheel[0].fy_q12, -fy_pos);
    printf("  Magic Formula set: rolling radius within %.1f um of the file's at 3 .. 40 m/s; Fy at zero slip "
           "angle within %.2f %% of mu Fz\n", 1e6 * worst_re, 100.0 * worst_fy);
    assert_true(worst_re <= 5e-5);    /* the table's LSB 3.1e-5 m plus the Q16.16 output */
    assert_true(worst_fy <= 0.01);
    /* an optional table is checked like the others: FY_DRIVE_CURVE renamed to
     * an unknown id leaves FY_BRAKE_CURVE without its pair (MISSING_TABLE),
     * ROLLING_RADIUS_SPEED in another unit is refused (TABLE_UNIT), with
     * frac_bits 0 (TABLE_QFORMAT), as a 2-D table (TABLE_DIMS) */
    static const tfm_est_status_t k_want[4] = {TFM_EST_ERR_MISSING_TABLE, TFM_EST_ERR_TABLE_UNIT,
                                               TFM_EST_ERR_TABLE_QFORMAT, TFM_EST_ERR_TABLE_DIMS};
    for (int c = 0; c < 4; c++) {
        uint8_t *copy = malloc(set.blob_len);
        assert_non_null(copy);
        memcpy(copy, set.blob, set.blob_len);
        const uint32_t dir = (uint32_t)copy[20] | ((uint32_t)copy[21] << 8) | ((uint32_t)copy[22] << 16) |
                             ((uint32_t)copy[23] << 24);
        const uint32_t want = (c == 0) ? TFM_TABLE_FY_DRIVE_CURVE : TFM_TABLE_ROLLING_RADIUS_SPEED;
        int found = 0;
        for (uint32_t i = 0; i < b.table_count; i++) {
            uint8_t *t = copy + dir + 20u * i;
            if (((uint32_t)t[0] | ((uint32_t)t[1] << 8)) == want) {
                if (c == 0) {
                    t[0] = 38u; /* not a table of tfm_tables.h */
                } else if (c == 1) {
                    t[4] = (uint8_t)TFM_UNIT_NONE;
                } else if (c == 2) {
                    t[3] = 0u;
                } else {
                    /* the first two axes only: element_count n0 n1, axis 2 unused */
                    tfm_blob_table_t ot;
                    assert_int_equal(tfm_blob_find_table(&b, want, &ot), 0);
                    const uint32_t n01 = ot.length[0] * ot.length[1];
                    t[2] = 2u;
                    t[8] = 0xFFu;
                    for (int k = 0; k < 4; k++) {
                        t[16 + k] = (uint8_t)(n01 >> (8 * k));
                    }
                }
                found = 1;
            }
        }
        assert_true(found);
        reseal(copy, set.blob_len);
        tfm_blob_t bc;
        assert_int_equal(tfm_blob_validate(copy, (uint32_t)set.blob_len, &bc), TFM_BLOB_OK);
        assert_int_equal(tfm_est_init(&est, &bc, &cfg, &d), k_want[c]);
        /* the missing one named */
        assert_int_equal(d.table_id, (c == 0) ? (uint32_t)TFM_TABLE_FY_DRIVE_CURVE : (uint32_t)TFM_TABLE_ROLLING_RADIUS_SPEED);
        free(copy);
    }
    lg_table_set_free(&set);
}

/* Force error of the table model against the complete Magic Formula (left
 * tire, wheel 0) over combined slips: braking and driving slip ratios 0.5 ..
 * 3 x the peak slip with slip angles 0.1 .. 1 x the lateral peak, loads
 * 2.5 .. 5.5 kN, road friction 1 and 0.3; RMS of Fx and Fy in % of mu Fz. */
static void mf_combined_rms(tfm_est_t *est, const lg_tir_t *p, double *rms_fx, double *rms_fy)
{
    static const double k_kf[4] = {0.5, 1.0, 1.5, 3.0};
    static const double k_af[4] = {0.1, 0.25, 0.5, 1.0};
    tfm_est_output_t out;
    double ex = 0.0, ey = 0.0;
    int n = 0;
    for (int il = 0; il < 3; il++) {
        const double fz = 2500.0 + 1500.0 * il;
        for (int im = 0; im < 2; im++) {
            const double mu = (im == 0) ? 1.0 : 0.3;
            step_pair(est, &out, 20.0, 0.3, 0.0, 0.0, fz, mu);
            const double re = out.wheel[0].rolling_radius_q16 / 65536.0;
            const double sb = -out.wheel[0].slip_ratio_peak_brake_q16 / 65536.0;
            const double sd = out.wheel[0].slip_ratio_peak_drive_q16 / 65536.0;
            const double ap = out.wheel[0].slip_angle_peak_q16 / 65536.0;
            for (int k = 0; k < 8; k++) {
                for (int a = 0; a < 4; a++) {
                    const double kappa = (k < 4) ? -k_kf[k] * sb : k_kf[k - 4] * sd;
                    const double alpha = k_af[a] * ap;
                    step_pair(est, &out, 20.0, re, kappa, alpha, fz, mu);
                    lg_mf_input_t in = lg_mf_input(p, fz, kappa, alpha, 0.0);
                    lg_mf_output_t m;
                    in.pressure_pa = 200e3;
                    in.vx_mps = 20.0;
                    in.road_mu = mu;
                    assert_int_equal(lg_mf_eval(p, &in, &m), 0);
                    const double dx = (out.wheel[0].fx_q12 / 4096.0 - m.fx_n) / (mu * fz);
                    const double dy = (out.wheel[0].fy_q12 / 4096.0 - m.fy_n) / (mu * fz);
                    ex += dx * dx;
                    ey += dy * dy;
                    n++;
                }
            }
        }
    }
    *rms_fx = 100.0 * sqrt(ex / n);
    *rms_fy = 100.0 * sqrt(ey / n);
}

/* SLIDE_TURN (tfm_tables.h): lut_gen's fit to the Magic Formula's combined-
 * slip direction, below the 2-D brush's 0.38; the table model reads it (the
 * same set with the table renamed away runs on the default) and comes
 * closer to the file's combined-slip forces with it, in Fx and in Fy. */
static void mf_slide_turn(void **st)
{
    (void)st;
    static lg_tir_t p;
    static lg_table_set_t set;
    tfm_blob_t b;
    tfm_blob_t bc;
    static tfm_est_t est;
    tfm_est_config_t cfg;
    tfm_est_detail_t d;
    mf_coarse_set(&p, &set, &b);
    tfm_blob_table_t t;
    assert_int_equal(tfm_blob_find_table(&b, TFM_TABLE_SLIDE_TURN, &t), 0);
    const double turn = ldexp((double)t.data[0], -(int)t.frac_bits);
    for (uint32_t i = 1u; i < t.length[0] * t.length[1] * t.length[2]; i++) {
        assert_int_equal(t.data[i], t.data[0]); /* one value for the set */
    }
    assert_true(turn > 0.02 && turn < 0.38);
    /* the same set without it: its id renamed to one tfm_tables.h does not know */
    uint8_t *copy = malloc(set.blob_len);
    assert_non_null(copy);
    memcpy(copy, set.blob, set.blob_len);
    const uint32_t dir = (uint32_t)copy[20] | ((uint32_t)copy[21] << 8) | ((uint32_t)copy[22] << 16) |
                         ((uint32_t)copy[23] << 24);
    int found = 0;
    for (uint32_t i = 0; i < b.table_count; i++) {
        uint8_t *e = copy + dir + 20u * i;
        if (((uint32_t)e[0] | ((uint32_t)e[1] << 8)) == (uint32_t)TFM_TABLE_SLIDE_TURN) {
            e[0] = 39u;
            found = 1;
        }
    }
    assert_true(found);
    reseal(copy, set.blob_len);
    assert_int_equal(tfm_blob_validate(copy, (uint32_t)set.blob_len, &bc), TFM_BLOB_OK);
    tfm_est_default_config(&cfg);
    cfg.model = (uint32_t)TFM_EST_MODEL_TABLE;
    double fx_fit = 0.0, fy_fit = 0.0, fx_def = 0.0, fy_def = 0.0;
    assert_int_equal(tfm_est_init(&est, &b, &cfg, &d), TFM_EST_OK);
    mf_combined_rms(&est, &p, &fx_fit, &fy_fit);
    assert_int_equal(tfm_est_init(&est, &bc, &cfg, &d), TFM_EST_OK);
    mf_combined_rms(&est, &p, &fx_def, &fy_def);
    printf("  Magic Formula combined slip, table model: SLIDE_TURN %.4f: Fx %.2f %%, Fy %.2f %% of mu Fz RMS; "
           "the default 0.38: Fx %.2f %%, Fy %.2f %%\n", turn, fx_fit, fy_fit, fx_def, fy_def);
    assert_true(fy_fit < fy_def);
    assert_true(fx_fit < fx_def);
    /* the default model does not read it: the same forces with and without */
    tfm_est_output_t o1, o2;
    tfm_est_default_config(&cfg);
    assert_int_equal(tfm_est_init(&est, &b, &cfg, &d), TFM_EST_OK);
    step_pair(&est, &o1, 20.0, 0.3, -0.1, 0.05, 4000.0, 1.0);
    assert_int_equal(tfm_est_init(&est, &bc, &cfg, &d), TFM_EST_OK);
    step_pair(&est, &o2, 20.0, 0.3, -0.1, 0.05, 4000.0, 1.0);
    assert_int_equal(o1.wheel[0].fx_q12, o2.wheel[0].fx_q12);
    assert_int_equal(o1.wheel[0].fy_q12, o2.wheel[0].fy_q12);
    free(copy);
    lg_table_set_free(&set);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_model_accepts_lut_gen_set),
        cmocka_unit_test(table_mode_matches_brush_at_grid_points),
        cmocka_unit_test(combined_slip_against_2d_brush),
        cmocka_unit_test(speed_against_brush),
        cmocka_unit_test(sliding_direction_on_every_shipped_tire),
        cmocka_unit_test(mf_offsets_and_radius_speed),
        cmocka_unit_test(mf_slide_turn),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
