/* Tests of lut_gen/lg_tables.c (+ lg_output.c): the generated table set of a
 * small brush-only tire validates with the ECU's own blob validator, holds
 * every table id of core/tfm_tables.h over the right axes, meets the grid
 * (<= 1 LSB) and interpolation (<= tolerance of range) goals - the latter
 * re-checked independently with the ECU interpolation (tfm_interp3_s16)
 * against the double model - and is byte-identical when generated twice.
 * The tire uses a narrow grid so the test stays quick (also under ASan). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "lg_output.h"
#include "lg_tables.h"
#include "lg_tables_turn.h"
#include "lg_tire.h"
#include "lg_tire_model.h"
#include "tfm_blob.h"
#include "tfm_interp.h"
#include "tfm_tables.h"

static const char k_tire[] =
    "[tire]\n"
    "id = test-205\n"
    "rated_load_n = 4800\n"
    "nominal_pressure_kpa = 240\n"
    "[brush]\n"
    "load_points_n = 4841\n"
    "contact_shape = rectangle\n"
    "contact_length_m = 0.140\n"
    "contact_width_m = 0.160\n"
    "tread_stiffness_x_n_per_m3 = 6.4e7\n"
    "tread_stiffness_y_n_per_m3 = 4.8e7\n"
    "vertical_stiffness_n_per_m = 220000\n"
    "rolling_radius_m = 0.3075\n"
    "unloaded_radius_m = 0.316\n"
    "carcass_stiffness_x_n_per_m = 450000\n"
    "carcass_stiffness_y_n_per_m = 180000\n"
    "pressure_shape = parabolic\n"
    "friction_law = dugoff\n"
    "mu_static = 1.0\n"
    "dugoff_as_s_per_m = 0.01\n"
    "[tables]\n"
    "load_n = 3500, 4800, 6000\n"
    "road_mu = 0.7, 1.0\n"
    "pressure_kpa = 220, 260\n"
    "slip_ratio_max = 0.4\n"
    "slip_angle_max_rad = 0.2\n";

static lg_tire_t g_tire;
static lg_table_set_t g_set;

static int setup(void **state)
{
    (void)state;
    char err[LG_TIRE_ERR_MAX];
    if (lg_tire_parse(k_tire, "test-205", &g_tire, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    lg_tables_options_t o = {1, 0, 0.0, NULL};
    if (lg_tables_generate(&g_tire, &o, &g_set, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    lg_table_set_free(&g_set);
    return 0;
}

/* Copy into a 4-aligned buffer (the validator wants flash-like alignment). */
static uint8_t *aligned_copy(const uint8_t *b, size_t n)
{
    uint8_t *p = aligned_alloc(4, (n + 3u) & ~(size_t)3u);
    assert_non_null(p);
    memcpy(p, b, n);
    return p;
}

static void test_converged(void **state)
{
    (void)state;
    assert_int_equal(g_set.converged, 1);
    assert_int_equal(g_set.n_tables, 20);
    for (int i = 0; i < g_set.n_tables; i++) {
        const lg_table_t *t = &g_set.table[i];
        if (!t->ok) {
            fail_msg("table %s not ok: grid %.3f LSB, interp %.3g (tol %.3g)", t->name, t->grid_err_lsb,
                     t->interp_err, t->tolerance);
        }
        assert_true(t->grid_err_lsb <= 1.0);
        assert_true(t->interp_err <= t->tolerance);
        assert_true(t->interp_err_frac <= 0.005 || t->interp_err <= ldexp(1.0, -t->frac_bits));
    }
}

static void test_blob_validates_and_has_every_table(void **state)
{
    (void)state;
    uint8_t *buf = aligned_copy(g_set.blob, g_set.blob_len);
    tfm_blob_t blob;
    tfm_blob_status_t st = tfm_blob_validate(buf, (uint32_t)g_set.blob_len, &blob);
    if (st != TFM_BLOB_OK) {
        fail_msg("blob refused: %s", tfm_blob_status_name(st));
    }
    assert_string_equal(blob.tire_id, "test-205");
    assert_int_equal(blob.axis_count, 5);
    assert_int_equal(blob.table_count, 20);
    int ids[20], n = 0;
    for (int id = TFM_TABLE_SET_SCALAR_FIRST; id <= TFM_TABLE_SET_SCALAR_LAST; id++) {
        ids[n++] = id;
    }
    for (int id = TFM_TABLE_SET_CURVE_FIRST; id <= TFM_TABLE_SET_CURVE_LAST; id++) {
        ids[n++] = id;
    }
    for (int k = 0; k < n; k++) {
        tfm_blob_table_t tb;
        if (tfm_blob_find_table(&blob, (uint32_t)ids[k], &tb) != 0) {
            fail_msg("table id %d missing", ids[k]);
        }
        assert_int_equal(tb.dims, 3);
        tfm_blob_axis_t a0, a1, a2;
        assert_int_equal(tfm_blob_axis(&blob, tb.axis_index[0], &a0), 0);
        assert_int_equal(tfm_blob_axis(&blob, tb.axis_index[1], &a1), 0);
        assert_int_equal(tfm_blob_axis(&blob, tb.axis_index[2], &a2), 0);
        assert_int_equal(a0.quantity, TFM_QTY_VERTICAL_LOAD);
        assert_int_equal(a0.unit, TFM_UNIT_NEWTON);
        assert_int_equal(a1.quantity, TFM_QTY_ROAD_FRICTION);
        uint32_t q2 = (ids[k] <= TFM_TABLE_SET_SCALAR_LAST) ? TFM_QTY_PRESSURE
                      : (ids[k] <= TFM_TABLE_MUX_DRIVE_CURVE) ? TFM_QTY_SLIP_RATIO
                                                               : TFM_QTY_SLIP_ANGLE;
        assert_int_equal(a2.quantity, q2);
        /* stored values = the report's raw values; <= 1 LSB from the model */
        const lg_table_t *mine = NULL;
        for (int i = 0; i < g_set.n_tables; i++) {
            if (g_set.table[i].id == ids[k]) {
                mine = &g_set.table[i];
            }
        }
        assert_non_null(mine);
        assert_int_equal(tb.frac_bits, (uint32_t)mine->frac_bits);
        assert_int_equal(tb.length[0] * tb.length[1] * tb.length[2], mine->count);
        for (size_t e = 0; e < mine->count; e++) {
            double stored = ldexp((double)tb.data[e], -(int)tb.frac_bits);
            assert_true(fabs(stored - mine->value[e]) <= ldexp(1.0, -(int)tb.frac_bits));
        }
    }
    free(buf);
}

static int32_t q(double x, uint32_t fb)
{
    return (int32_t)llround(ldexp(x, (int)fb));
}

/* ECU interpolation at every cell centre of the braking and driving curves
 * vs the double brush model: within tolerance + 1 LSB (ECU rounding). */
static void test_interpolation_independent(void **state)
{
    (void)state;
    uint8_t *buf = aligned_copy(g_set.blob, g_set.blob_len);
    tfm_blob_t blob;
    assert_int_equal(tfm_blob_validate(buf, (uint32_t)g_set.blob_len, &blob), TFM_BLOB_OK);
    static const int ids[3] = {TFM_TABLE_MUX_BRAKE_CURVE, TFM_TABLE_MUX_DRIVE_CURVE, TFM_TABLE_MUY_CURVE};
    for (int k = 0; k < 3; k++) {
        tfm_blob_table_t tb;
        tfm_blob_axis_t ax[3];
        assert_int_equal(tfm_blob_find_table(&blob, (uint32_t)ids[k], &tb), 0);
        for (int d = 0; d < 3; d++) {
            assert_int_equal(tfm_blob_axis(&blob, tb.axis_index[d], &ax[d]), 0);
        }
        const lg_table_t *mine = NULL;
        for (int i = 0; i < g_set.n_tables; i++) {
            if (g_set.table[i].id == ids[k]) {
                mine = &g_set.table[i];
            }
        }
        double lsb = ldexp(1.0, -(int)tb.frac_bits);
        double worst = 0.0;
        for (uint32_t i0 = 0; i0 + 1 < tb.length[0]; i0++) {
            double fz = 0.5 * ldexp((double)ax[0].axis.breakpoints[i0] + (double)ax[0].axis.breakpoints[i0 + 1],
                                    -(int)ax[0].frac_bits);
            static lg_tire_state_t st;
            char err[256];
            assert_int_equal(lg_tire_state(&g_tire, fz, g_tire.nominal_pressure_kpa, NULL, &st, err, sizeof err), 0);
            for (uint32_t i1 = 0; i1 + 1 < tb.length[1]; i1++) {
                double mu = 0.5 * ldexp((double)ax[1].axis.breakpoints[i1] + (double)ax[1].axis.breakpoints[i1 + 1],
                                        -(int)ax[1].frac_bits);
                for (uint32_t i2 = 0; i2 + 1 < tb.length[2]; i2++) {
                    double x = 0.5 * ldexp((double)ax[2].axis.breakpoints[i2] + (double)ax[2].axis.breakpoints[i2 + 1],
                                           -(int)ax[2].frac_bits);
                    /* the ECU sees the point rounded to each axis' Q format */
                    int32_t r0 = q(fz, ax[0].frac_bits), r1 = q(mu, ax[1].frac_bits), r2 = q(x, ax[2].frac_bits);
                    tfm_prelookup_t p0 = tfm_prelookup(&ax[0].axis, r0);
                    tfm_prelookup_t p1 = tfm_prelookup(&ax[1].axis, r1);
                    tfm_prelookup_t p2 = tfm_prelookup(&ax[2].axis, r2);
                    double ecu = ldexp((double)tfm_interp3_s16(tb.data, tb.length[1], tb.length[2], &p0, &p1, &p2),
                                       -(int)tb.frac_bits);
                    lg_brush_output_t o;
                    double kappa = (k == 0) ? -x : (k == 1) ? x : 0.0, alpha = (k == 2) ? x : 0.0;
                    assert_true(lg_tire_forces(&st, kappa, alpha, 0.0, mu, LG_TABLES_SLIDING_SPEED, &o) >= 0);
                    double model = (k == 2) ? fabs(o.fy_n) / fz : ((k == 0) ? -o.fx_n : o.fx_n) / fz;
                    double e = fabs(ecu - model);
                    worst = (e > worst) ? e : worst;
                }
            }
        }
        if (worst > mine->tolerance + 2.0 * lsb) {
            fail_msg("%s: ECU interpolation error %.4g > tolerance %.4g + 2 LSB", mine->name, worst, mine->tolerance);
        }
    }
    free(buf);
}

static int files_equal(const char *a, const char *b)
{
    FILE *fa = fopen(a, "rb"), *fb = fopen(b, "rb");
    int eq = (fa != NULL && fb != NULL);
    while (eq) {
        int ca = fgetc(fa), cb = fgetc(fb);
        if (ca != cb) {
            eq = 0;
        }
        if (ca == EOF || cb == EOF) {
            break;
        }
    }
    if (fa) {
        fclose(fa);
    }
    if (fb) {
        fclose(fb);
    }
    return eq;
}

static void test_deterministic(void **state)
{
    (void)state;
    char err[512];
    static lg_table_set_t again;
    lg_tables_options_t o = {1, 0, 0.0, NULL};
    assert_int_equal(lg_tables_generate(&g_tire, &o, &again, err, sizeof err), 0);
    assert_int_equal(again.blob_len, g_set.blob_len);
    assert_memory_equal(again.blob, g_set.blob, g_set.blob_len);
    char d1[] = "/tmp/test_lg_tables_a_XXXXXX", d2[] = "/tmp/test_lg_tables_b_XXXXXX";
    assert_non_null(mkdtemp(d1));
    assert_non_null(mkdtemp(d2));
    assert_int_equal(lg_output_all(&g_set, d1, 0, err, sizeof err), 0);
    assert_int_equal(lg_output_all(&again, d2, 0, err, sizeof err), 0);
    assert_int_equal(lg_output_plots(&g_set, d1, 0, NULL, err, sizeof err), 0); /* scripts only */
    assert_int_equal(lg_output_plots(&again, d2, 0, NULL, err, sizeof err), 0);
    static const char *const files[] = {"test-205.blob", "tfm_default_calibration.c", "tfm_default_calibration.h",
                                        "report.json", "csv/axes.csv", "csv/mux_brake_curve.csv", "csv/cx_norm.csv",
                                        "plots/mux_loads.gp", "plots/mux_loads.dat", "plots/muy_loads.dat"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        char a[256], b[256];
        (void)snprintf(a, sizeof a, "%s/%s", d1, files[i]);
        (void)snprintf(b, sizeof b, "%s/%s", d2, files[i]);
        if (!files_equal(a, b)) {
            fail_msg("%s differs between two runs", files[i]);
        }
    }
    /* the C source carries the blob bytes, aligned */
    char c_path[256];
    (void)snprintf(c_path, sizeof c_path, "%s/tfm_default_calibration.c", d1);
    FILE *f = fopen(c_path, "rb");
    assert_non_null(f);
    static char text[1 << 20];
    size_t n = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[n] = '\0';
    assert_non_null(strstr(text, "_Alignas(4) const uint8_t tfm_default_calibration[TFM_DEFAULT_CALIBRATION_SIZE]"));
    assert_non_null(strstr(text, "0x54, 0x46, 0x4D, 0x42")); /* magic "TFMB" */
    lg_table_set_free(&again);
    char cmd[600];
    (void)snprintf(cmd, sizeof cmd, "rm -rf '%s' '%s'", d1, d2);
    assert_int_equal(system(cmd), 0);
}

/* Peak search on a Coulomb parabolic brush vs the closed form
 * (Pacejka 2012 sec. 3.2): peak = mu, full sliding at sigma = 3 mu Fz / C,
 * 99.9 % of the peak at 0.9 of that. */
static void test_peak_coulomb_closed_form(void **state)
{
    (void)state;
    static lg_tire_t t;
    static lg_tire_state_t st;
    char err[256];
    t = g_tire;
    lg_friction_coulomb_defaults(&t.brush.friction, 1.0);
    assert_int_equal(lg_tire_state(&t, 4800.0, 240.0, NULL, &st, err, sizeof err), 0);
    lg_brush_params_t bp = st.brush;
    double ck, ca;
    assert_int_equal(lg_brush_stiffness(&bp, 4800.0, &ck, &ca), 0);
    double mu = 0.8, pk, ps;
    lg_tables_peak(&st, 1, 1.0, mu, 20.0, &pk, &ps);
    assert_true(fabs(pk - mu) < 1e-3);
    /* closed form: F = mu Fz (1 - (1 - psi)^3), psi = sigma / sigma_sl, so the
     * level (1 - 1e-3) of the plateau is reached at psi = 0.9 */
    double sigma_sl = 3.0 * mu * 4800.0 / ck;
    double kappa_sl = sigma_sl / (1.0 - sigma_sl); /* driving: sigma = kappa / (1 + kappa) */
    double kappa_pk = 0.9 * sigma_sl / (1.0 - 0.9 * sigma_sl);
    if (fabs(ps - kappa_pk) > 0.03 * kappa_pk) {
        fail_msg("driving peak slip %.5f vs closed form %.5f", ps, kappa_pk);
    }
    double crit = lg_tables_critical_slip(&st, 1, 1.0, mu, 20.0);
    if (fabs(crit - kappa_sl) > 0.05 * kappa_sl) {
        fail_msg("driving critical slip %.5f vs closed form %.5f", crit, kappa_sl);
    }
    lg_tables_peak(&st, 2, 0.35, mu, 20.0, &pk, &ps);
    assert_true(fabs(pk - mu) < 1e-3);
    double alpha_pk = atan(0.9 * 3.0 * mu * 4800.0 / ca);
    if (fabs(ps - alpha_pk) > 0.03 * alpha_pk) {
        fail_msg("lateral peak slip %.5f vs closed form %.5f", ps, alpha_pk);
    }
}

/* Ring tire wiring (lg_tire_model.c): footprint from the ring model, its
 * sigma(x) as the brush pressure table, a = Lc / 2 (Klingbeil & Witt 1990
 * Table 2 at 80 % load: Lc = 7.363 in, Re = 13.54 in), and the brush slip
 * stiffness the jr78-15 file was calibrated to (C/Fz = 46.4). */
static void test_ring_tire_state(void **state)
{
    (void)state;
    static lg_tire_t t;
    static lg_tire_state_t st;
    char err[LG_TIRE_ERR_MAX];
    if (lg_tire_load("lut_gen/tires/jr78-15.tire", &t, err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
    if (lg_tire_state(&t, 5622.55, t.nominal_pressure_kpa, NULL, &st, err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
    assert_int_equal(st.from_ring, 1);
    assert_true(st.tab_n > 10);
    assert_int_equal(st.brush.pressure.shape, LG_PRESSURE_TABULATED);
    assert_true(fabs(2.0 * st.half_length_m - 7.363 * 0.0254) < 0.02 * 7.363 * 0.0254);
    assert_true(fabs(st.rolling_radius_m - 13.54 * 0.0254) < 0.01 * 13.54 * 0.0254);
    for (int i = 1; i < st.tab_n; i++) {
        assert_true(st.tab_x_m[i] > st.tab_x_m[i - 1]);
        assert_true(st.tab_p[i] >= 0.0);
    }
    lg_brush_params_t bp = st.brush;
    bp.pressure.tab_x_m = st.tab_x_m;
    bp.pressure.tab_p = st.tab_p;
    double ck, ca;
    assert_int_equal(lg_brush_stiffness(&bp, 5622.55, &ck, &ca), 0);
    /* the ring footprint's brush stiffness (the file's MF load term divided out) */
    lg_tire_sensitivity_t sv = lg_tire_sensitivity(&t, 5622.55, t.nominal_pressure_kpa);
    assert_true(fabs(ck / (5622.55 * sv.kx_factor) - 46.4) < 0.5);
    /* no [ring]: the footprint shape `ring` is refused */
    lg_tire_model_options_t o = {LG_TIRE_PSHAPE_RING, -1};
    assert_int_equal(lg_tire_state(&g_tire, 4800.0, 240.0, &o, &st, err, sizeof err), -1);
    assert_non_null(strstr(err, "[ring]"));
}

/* Issue 15, load and pressure sensitivity (lg_tire_model.h: MF 6.1 terms,
 * Pacejka 2012 sec. 4.3.2) on every shipped tire: over 0.5 / 1.0 / 1.5 x
 * rated load Cy/Fz and both peak frictions fall, Cx/Fz stays within 25 % of
 * its rated value (roughly proportional to Fz), Cy itself still grows; at
 * rated load, raising the pressure 0.8 -> 1.0 -> 1.2 x nominal lowers C_kappa,
 * C_alpha, both peak frictions and the contact length; without [ring] the
 * stiffness ratios are exactly the MF pressure terms (the brush's own
 * footprint change divided out); the braking peak falls with speed (5 .. 60
 * m/s) where the friction law has a speed term.  Each figure is printed. */
static void test_shipped_tires_load_pressure_speed(void **state)
{
    (void)state;
    static const char *const files[] = {"lut_gen/tires/p205-55r16.tire", "lut_gen/tires/jr78-15.tire",
                                        "lut_gen/tires/mrf-4.00-8.tire", "lut_gen/tires/racing-slick.tire"};
    for (size_t f = 0; f < sizeof files / sizeof files[0]; f++) {
        static lg_tire_t t;
        lg_tables_physics_t ph;
        char err[LG_TIRE_ERR_MAX];
        if (lg_tire_load(files[f], &t, err, sizeof err) != 0 || lg_tables_physics(&t, &ph, err, sizeof err) != 0) {
            fail_msg("%s", err);
        }
        printf("%s\n", files[f]);
        lg_tables_physics_text(&ph, stdout);
        const lg_phys_point_t *l = ph.load, *p = ph.pressure, *v = ph.speed;
        for (int i = 1; i < LG_PHYS_LOADS; i++) {
            assert_true(l[i].cy_norm < l[i - 1].cy_norm);
            assert_true(l[i].cy_norm * l[i].x > l[i - 1].cy_norm * l[i - 1].x);
            assert_true(l[i].mu_brake < l[i - 1].mu_brake);
            assert_true(l[i].mu_lateral < l[i - 1].mu_lateral);
            assert_true(p[i].cx_norm < p[i - 1].cx_norm);
            assert_true(p[i].cy_norm < p[i - 1].cy_norm);
            assert_true(p[i].mu_brake < p[i - 1].mu_brake);
            assert_true(p[i].mu_lateral < p[i - 1].mu_lateral);
            assert_true(p[i].half_length_m < p[i - 1].half_length_m);
        }
        assert_true(fabs(l[0].cx_norm / l[1].cx_norm - 1.0) < 0.25);
        assert_true(fabs(l[2].cx_norm / l[1].cx_norm - 1.0) < 0.25);
        if (!t.has_ring) {
            for (int i = 0; i < LG_PHYS_PRESSURES; i += 2) {
                double dp = p[i].x / t.nominal_pressure_kpa - 1.0;
                const double *px = t.brush.pressure_ppx, *py = t.brush.pressure_ppy;
                double kx = 1.0 + px[0] * dp + px[1] * dp * dp;
                double ky = (1.0 + py[0] * dp) *
                            sin(2.0 * atan(1.0 / (t.brush.cornering_load_pky2 * (1.0 + py[1] * dp)))) /
                            sin(2.0 * atan(1.0 / t.brush.cornering_load_pky2));
                assert_true(fabs(p[i].cx_norm / p[1].cx_norm - kx) < 1e-9);
                assert_true(fabs(p[i].cy_norm / p[1].cy_norm - ky) < 1e-9);
            }
        }
        if (t.brush.friction.law != LG_FRICTION_COULOMB) {
            for (int i = 1; i < LG_PHYS_SPEEDS; i++) {
                assert_true(v[i].mu_brake < v[i - 1].mu_brake);
            }
        }
    }
}

/* lg_tables_slide_turn refuses what it cannot fit (no points, no state, a
 * road friction or peak that is not positive) with the core's default 0.38 */
static void test_slide_turn_refuses(void **state)
{
    (void)state;
    double turn = -1.0;
    assert_int_equal(lg_tables_slide_turn(NULL, 1, &turn), -1);
    assert_true(turn == 0.38);
    lg_turn_point_t q;
    memset(&q, 0, sizeof q);
    turn = -1.0;
    assert_int_equal(lg_tables_slide_turn(&q, 0, &turn), -1);
    assert_true(turn == 0.38);
    /* no state */
    q.road_mu = 1.0;
    q.cx_norm = 20.0;
    q.cy_norm = 12.0;
    for (int d = 0; d < 3; d++) {
        q.mu_peak[d] = 1.0;
        q.slip_peak[d] = 0.1;
    }
    turn = -1.0;
    assert_int_equal(lg_tables_slide_turn(&q, 1, &turn), -1);
    assert_true(turn == 0.38);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_converged),
        cmocka_unit_test(test_blob_validates_and_has_every_table),
        cmocka_unit_test(test_interpolation_independent),
        cmocka_unit_test(test_deterministic),
        cmocka_unit_test(test_peak_coulomb_closed_form),
        cmocka_unit_test(test_ring_tire_state),
        cmocka_unit_test(test_shipped_tires_load_pressure_speed),
        cmocka_unit_test(test_slide_turn_refuses),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
