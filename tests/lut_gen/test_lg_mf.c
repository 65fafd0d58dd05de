/* Tests of lut_gen/lg_mf.c, the Magic Formula evaluator, on the shipped
 * TNO 205/60R15 MF 6.1 file (lut_gen/tires/tno-205-60r15-mf61.tir):
 *   - analytic values at nominal load and pressure (Pacejka 2012 sec. 4.3.2):
 *     peak |Fx0| = pDx1 lambda_mux Fz0 -/+ SVx, Kxk = pKx1 Fz0, Kya =
 *     pKy1 Fz0 sin(pKy4 atan(1 / pKy2)) (PAC2002: pKy4 = 2), peak |Fy0|;
 *   - the MF 6.1 pressure terms, road friction scaling, the file's clamps;
 *   - symmetry: the file with its offsets removed is odd in alpha; the
 *     `symmetric` form and the mounted side (mirroring) obey their identities;
 *   - the combined-slip weighting functions lie in (0, 1] (1 at pure slip);
 *   - road friction: the similarity F(s; r) = r F(s / r; 1) in pure and combined
 *     slip, |F| within the friction limit on every road;
 *   - low-speed reduction, rolling resistance My, MF 5.2 forms;
 *   - a complete table set from the .tir agrees with the evaluator at the
 *     grid points (lut_gen tables --tire FILE.tir). */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "lg_mf.h"
#include "lg_tables.h"
#include "lg_tir.h"
#include "tfm_tables.h"

#define SHIPPED "lut_gen/tires/tno-205-60r15-mf61.tir"
#define V(p, k) ((p)->v[LG_TIR_K_##k])

static lg_tir_t g_p;     /* the shipped file */
static lg_tir_t g_sym;   /* the same with every offset / asymmetry coefficient 0 */

static int setup(void **state)
{
    (void)state;
    char err[LG_TIR_ERR_MAX];
    if (lg_tir_load(SHIPPED, &g_p, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    g_sym = g_p;
    static const lg_tir_key_t off[] = {
        LG_TIR_K_PHX1, LG_TIR_K_PHX2, LG_TIR_K_PVX1, LG_TIR_K_PVX2, LG_TIR_K_PHY1, LG_TIR_K_PHY2, LG_TIR_K_PHY3,
        LG_TIR_K_PVY1, LG_TIR_K_PVY2, LG_TIR_K_PEY3, LG_TIR_K_QHZ1, LG_TIR_K_QHZ2, LG_TIR_K_QEZ4, LG_TIR_K_RHX1,
        LG_TIR_K_RHY1, LG_TIR_K_RHY2, LG_TIR_K_RVY1, LG_TIR_K_RVY2, LG_TIR_K_RBY3, LG_TIR_K_QDZ6, LG_TIR_K_QDZ7,
        LG_TIR_K_SSZ1, LG_TIR_K_QSX1};
    for (size_t i = 0; i < sizeof off / sizeof off[0]; i++) {
        g_sym.v[off[i]] = 0.0;
    }
    return 0;
}

static lg_mf_output_t eval(const lg_tir_t *p, double fz, double kappa, double alpha, double gamma)
{
    lg_mf_input_t in = lg_mf_input(p, fz, kappa, alpha, gamma);
    lg_mf_output_t o;
    assert_int_equal(lg_mf_eval(p, &in, &o), 0);
    return o;
}

static void assert_rel(double got, double want, double rel)
{
    if (!(fabs(got - want) <= rel * fabs(want))) {
        fail_msg("%.12g, expected %.12g (rel %.3g)", got, want, rel);
    }
}

/* Peak of |F| over a fine grid of slips (kappa: sign s; alpha: lateral). */
static double peak_abs(const lg_tir_t *p, double fz, int lateral, double sign)
{
    double best = 0.0;
    for (int i = 0; i <= 20000; i++) {
        double x = sign * 0.5 * (double)i / 20000.0;
        lg_mf_output_t o = lateral ? eval(p, fz, 0.0, x, 0.0) : eval(p, fz, x, 0.0, 0.0);
        double f = fabs(lateral ? o.fy0_n : o.fx0_n);
        best = (f > best) ? f : best;
    }
    return best;
}

static void test_nominal_analytic(void **state)
{
    (void)state;
    const double fz0 = V(&g_p, FNOMIN);
    lg_mf_output_t o = eval(&g_p, fz0, 0.0, 0.0, 0.0);
    /* Kxk = pKx1 Fz0 (4.E15 at dfz = 0, dpi = 0) */
    assert_rel(o.kxk_n, V(&g_p, PKX1) * fz0, 1e-12);
    /* Kya = pKy1 Fz0 sin(pKy4 atan(1 / pKy2)) (4.E25 at nominal) */
    assert_rel(o.kya_n_per_rad, fabs(V(&g_p, PKY1)) * fz0 * sin(V(&g_p, PKY4) * atan(1.0 / V(&g_p, PKY2))), 1e-12);
    assert_rel(o.mux, V(&g_p, PDX1), 1e-12);
    assert_rel(o.muy, V(&g_p, PDY1), 1e-12);
    /* peak |Fx0| = pDx1 lambda_mux Fz0 + SVx driving, - SVx braking (SVx = Fz0 pVx1 lambda'_mux) */
    const double svx = fz0 * V(&g_p, PVX1);
    assert_rel(peak_abs(&g_p, fz0, 0, 1.0), V(&g_p, PDX1) * fz0 + svx, 1e-6);
    assert_rel(peak_abs(&g_p, fz0, 0, -1.0), V(&g_p, PDX1) * fz0 - svx, 1e-6);
    /* peak |Fy0| = pDy1 Fz0 -/+ SVy (positive alpha: negative Fy in ISO, SVy = Fz0 pVy1 < 0) */
    const double svy = fz0 * V(&g_p, PVY1);
    assert_rel(peak_abs(&g_p, fz0, 1, 1.0), V(&g_p, PDY1) * fz0 - svy, 1e-6);
    /* the slope of Fx0 at its zero-crossing shift is Kxk (B C D = K, 4.E16); Fx0 there is SVx */
    const double shx = V(&g_p, PHX1), h = 1e-7;
    lg_mf_output_t a = eval(&g_p, fz0, -shx + h, 0.0, 0.0), b = eval(&g_p, fz0, -shx - h, 0.0, 0.0);
    assert_rel((a.fx0_n - b.fx0_n) / (2.0 * h), o.kxk_n, 1e-5);
    assert_rel(eval(&g_p, fz0, -shx, 0.0, 0.0).fx0_n, svx, 1e-9);
    /* ISO signs: braking -> Fx < 0; positive slip angle -> Fy < 0, Mz > 0 (pneumatic trail) */
    assert_true(eval(&g_p, fz0, -0.1, 0.0, 0.0).fx_n < 0.0);
    lg_mf_output_t l = eval(&g_p, fz0, 0.0, 0.05, 0.0);
    assert_true(l.fy_n < 0.0 && l.mz_nm > 0.0 && l.trail_m > 0.0);
}

/* The PAC2002 / MF 5.2 cornering stiffness form: pKy1 Fz0 sin(2 atan(1 / pKy2)). */
static void test_mf52_forms(void **state)
{
    (void)state;
    lg_tir_t p = g_p;
    p.fittyp = LG_TIR_MF52;
    const double fz0 = V(&p, FNOMIN);
    lg_mf_output_t o = eval(&p, fz0, 0.0, 0.0, 0.0);
    assert_rel(o.kya_n_per_rad, fabs(V(&p, PKY1)) * fz0 * sin(2.0 * atan(1.0 / V(&p, PKY2))), 1e-12);
    assert_rel(o.kxk_n, V(&p, PKX1) * fz0, 1e-12);
    /* no pressure terms in MF 5.2 */
    lg_mf_input_t in = lg_mf_input(&p, fz0, 0.0, 0.0, 0.0);
    in.pressure_pa = 1.1 * V(&p, NOMPRES);
    lg_mf_output_t q;
    assert_int_equal(lg_mf_eval(&p, &in, &q), 0);
    assert_true(q.kxk_n == o.kxk_n && q.mux == o.mux);
    /* MF 5.2 overturning moment R0 Fz (qSx1 - qSx2 gamma + qSx3 Fy / Fz0) lambda_Mx (4.E69) */
    lg_mf_output_t g = eval(&p, fz0, 0.0, 0.0, 0.05);
    assert_rel(g.mx_nm, V(&p, UNLOADED_RADIUS) * fz0 *
                            (V(&p, QSX1) - V(&p, QSX2) * 0.05 + V(&p, QSX3) * g.fy_n / fz0), 1e-12);
}

static void test_pressure_and_road(void **state)
{
    (void)state;
    const double fz0 = V(&g_p, FNOMIN), p0 = V(&g_p, NOMPRES), dpi = 0.1;
    lg_mf_input_t in = lg_mf_input(&g_p, fz0, 0.0, 0.0, 0.0);
    in.pressure_pa = p0 * (1.0 + dpi);
    lg_mf_output_t o;
    assert_int_equal(lg_mf_eval(&g_p, &in, &o), 0);
    assert_rel(o.kxk_n, V(&g_p, PKX1) * fz0 * (1.0 + V(&g_p, PPX1) * dpi + V(&g_p, PPX2) * dpi * dpi), 1e-12);
    assert_rel(o.mux, V(&g_p, PDX1) * (1.0 + V(&g_p, PPX3) * dpi + V(&g_p, PPX4) * dpi * dpi), 1e-12);
    assert_rel(o.kya_n_per_rad, fabs(V(&g_p, PKY1)) * fz0 * (1.0 + V(&g_p, PPY1) * dpi) *
                                    sin(V(&g_p, PKY4) * atan(1.0 / (V(&g_p, PKY2) * (1.0 + V(&g_p, PPY2) * dpi)))),
               1e-12);
    assert_rel(o.muy, V(&g_p, PDY1) * (1.0 + V(&g_p, PPY3) * dpi + V(&g_p, PPY4) * dpi * dpi), 1e-12);
    /* pressure clamped to [PRESMIN, PRESMAX] (230 kPa) */
    lg_mf_output_t hi, top;
    in.pressure_pa = 400e3;
    assert_int_equal(lg_mf_eval(&g_p, &in, &hi), 0);
    in.pressure_pa = V(&g_p, PRESMAX);
    assert_int_equal(lg_mf_eval(&g_p, &in, &top), 0);
    assert_true(hi.kxk_n == top.kxk_n && hi.pressure_pa == V(&g_p, PRESMAX));
    /* road friction scales the peak, not the slip stiffness */
    in = lg_mf_input(&g_p, fz0, -0.05, 0.0, 0.0);
    in.road_mu = 0.5;
    assert_int_equal(lg_mf_eval(&g_p, &in, &o), 0);
    assert_rel(o.mux, 0.5 * V(&g_p, PDX1), 1e-12);
    assert_rel(o.kxk_n, V(&g_p, PKX1) * fz0, 1e-12);
    /* slip ratio clamped to [KPUMIN, KPUMAX] = [-1, 1] */
    assert_true(eval(&g_p, fz0, -3.0, 0.0, 0.0).fx_n == eval(&g_p, fz0, -1.0, 0.0, 0.0).fx_n);
    /* no load, no force; non-finite input refused */
    lg_mf_output_t z = eval(&g_p, 0.0, -0.1, 0.1, 0.0);
    assert_true(z.fx_n == 0.0 && z.fy_n == 0.0 && z.mz_nm == 0.0);
    in.kappa = NAN;
    assert_int_equal(lg_mf_eval(&g_p, &in, &o), -1);
    assert_int_equal(lg_mf_eval(NULL, &in, &o), -1);
}

static void test_symmetry(void **state)
{
    (void)state;
    static const double fzs[] = {1500.0, 4000.0, 7000.0};
    static const double kappas[] = {-0.5, -0.1, -0.02, 0.0, 0.03, 0.2};
    static const double alphas[] = {0.001, 0.02, 0.08, 0.3};
    for (size_t i = 0; i < 3; i++) {
        for (size_t j = 0; j < 6; j++) {
            for (size_t k = 0; k < 4; k++) {
                const double fz = fzs[i], ka = kappas[j], al = alphas[k];
                /* the file without offsets: Fy, Mz odd in alpha, Fx even */
                lg_mf_output_t a = eval(&g_sym, fz, ka, al, 0.0), b = eval(&g_sym, fz, ka, -al, 0.0);
                assert_true(fabs(a.fy_n + b.fy_n) <= 1e-9 * fz);
                assert_true(fabs(a.mz_nm + b.mz_nm) <= 1e-9 * fz);
                assert_true(fabs(a.fx_n - b.fx_n) <= 1e-9 * fz);
                /* the symmetric form of the full file: odd in (alpha, gamma) by construction */
                lg_mf_input_t in = lg_mf_input(&g_p, fz, ka, al, 0.02);
                lg_mf_output_t s1, s2, l, r;
                in.symmetric = 1;
                assert_int_equal(lg_mf_eval(&g_p, &in, &s1), 0);
                in.alpha_rad = -al;
                in.gamma_rad = -0.02;
                assert_int_equal(lg_mf_eval(&g_p, &in, &s2), 0);
                assert_true(fabs(s1.fy_n + s2.fy_n) <= 1e-9 * fz && fabs(s1.fx_n - s2.fx_n) <= 1e-9 * fz);
                /* a left tire on the right: Fy_R(k, a, g) = -Fy_L(k, -a, -g), Mz likewise, Fx equal */
                in = lg_mf_input(&g_p, fz, ka, al, 0.02);
                in.mounted_right = 1;
                assert_int_equal(lg_mf_eval(&g_p, &in, &r), 0);
                l = eval(&g_p, fz, ka, -al, -0.02);
                assert_true(r.fy_n == -l.fy_n && r.mz_nm == -l.mz_nm && r.fx_n == l.fx_n);
            }
        }
    }
}

/* G_xalpha and G_ykappa within (0, 1]: 1 in pure slip, below 1 in combined slip.
 * The shifts rHx1, rHy1 make G exceed 1 by up to ~1e-6 where the shifted slip
 * crosses zero (G = 1 / G0 there, 4.E51 / 4.E59): allowed to 1 + 1e-5. */
static void test_weighting_functions(void **state)
{
    (void)state;
    static const double fzs[] = {800.0, 4000.0, 8000.0};
    double gx_min = 2.0, gy_min = 2.0, g_max = 0.0;
    for (size_t i = 0; i < 3; i++) {
        for (int a = -20; a <= 20; a++) {
            for (int k = -20; k <= 20; k++) {
                lg_mf_output_t o = eval(&g_p, fzs[i], 0.05 * k, 0.025 * a, 0.0);
                assert_true(o.gxa > 0.0 && o.gya > 0.0);
                g_max = fmax(g_max, fmax(o.gxa, o.gya));
                gx_min = fmin(gx_min, o.gxa);
                gy_min = fmin(gy_min, o.gya);
            }
        }
        assert_true(eval(&g_p, fzs[i], -0.3, 0.0, 0.0).gxa == 1.0);
        assert_true(eval(&g_p, fzs[i], 0.0, 0.3, 0.0).gya == 1.0);
    }
    assert_true(g_max <= 1.0 + 1e-5);
    assert_true(gx_min < 0.5 && gy_min < 0.5); /* combined slip does reduce */
    /* combined: |Fx| at kappa -0.1 falls as the slip angle grows */
    double prev = 1e9;
    for (int a = 0; a <= 10; a++) {
        double f = fabs(eval(&g_p, 4000.0, -0.1, 0.02 * a, 0.0).fx_n);
        assert_true(f < prev);
        prev = f;
    }
}

/* Road friction (PHYSICS.md sec. 11): on a road of friction ratio r the file's tire obeys the
 * friction similarity F(kappa, tan alpha; r) = r F(kappa / r, tan alpha / r; 1) in pure and
 * combined slip (the weighting functions at the slips / r), exactly for the file without its
 * offsets; so |F| stays within the friction limit on every road, as on the test surface (it
 * reached 1.29 mu Fz at r = 0.1 with the weighting functions at the raw slips). */
static void test_road_friction_similarity(void **state)
{
    (void)state;
    static const double rs[] = {0.1, 0.2, 0.5, 1.2};
    static const double fzs[] = {2000.0, 4000.0, 7000.0};
    static const double k1[] = {-0.5, -0.1, -0.02, 0.0, 0.03, 0.2};
    static const double t1[] = {0.0, 0.01, 0.05, 0.2};
    for (size_t i = 0; i < 4; i++) {
        for (size_t j = 0; j < 3; j++) {
            for (size_t k = 0; k < 6; k++) {
                for (size_t l = 0; l < 4; l++) {
                    const double r = rs[i], fz = fzs[j];
                    lg_mf_input_t in = lg_mf_input(&g_sym, fz, r * k1[k], atan(r * t1[l]), 0.0);
                    lg_mf_output_t o, ref;
                    in.road_mu = r;
                    assert_int_equal(lg_mf_eval(&g_sym, &in, &o), 0);
                    ref = eval(&g_sym, fz, k1[k], atan(t1[l]), 0.0);
                    if (!(fabs(o.fx_n - r * ref.fx_n) <= 1e-9 * fz && fabs(o.fy_n - r * ref.fy_n) <= 1e-9 * fz)) {
                        fail_msg("r %.2f Fz %.0f kappa %.3f tan(alpha) %.3f: Fx %.9g Fy %.9g, r F(s / r; 1) %.9g %.9g",
                                 r, fz, r * k1[k], r * t1[l], o.fx_n, o.fy_n, r * ref.fx_n, r * ref.fy_n);
                    }
                    assert_true(fabs(o.gxa - ref.gxa) <= 1e-12 && fabs(o.gya - ref.gya) <= 1e-12);
                }
            }
        }
    }
    /* the shipped file (its symmetric part, as the tables hold it): within the friction limit */
    static const double roads[] = {0.1, 0.2, 0.3, 0.6, 1.0};
    for (size_t i = 0; i < 5; i++) {
        double worst = 0.0;
        for (int a = 0; a <= 70; a++) {
            for (int k = -100; k <= 100; k++) {
                lg_mf_input_t in = lg_mf_input(&g_p, 4000.0, 0.01 * k, 0.005 * a, 0.0);
                lg_mf_output_t o;
                in.road_mu = roads[i];
                in.symmetric = 1;
                assert_int_equal(lg_mf_eval(&g_p, &in, &o), 0);
                worst = fmax(worst, hypot(o.fx_n, o.fy_n) / (fmax(o.mux, o.muy) * 4000.0));
            }
        }
        if (!(worst <= 1.0 + 1e-3)) {
            fail_msg("road mu %.1f: |F| reaches %.4f x the peak friction", roads[i], worst);
        }
    }
    /* outside the file's slip range the weighting functions keep their value at its edge */
    lg_mf_input_t in = lg_mf_input(&g_p, 4000.0, -1.0, 0.05, 0.0);
    lg_mf_output_t lock, edge;
    in.road_mu = 0.1;
    assert_int_equal(lg_mf_eval(&g_p, &in, &lock), 0);
    edge = eval(&g_p, 4000.0, V(&g_p, KPUMIN), atan(tan(0.05) / 0.1), 0.0);
    assert_true(lock.gya == edge.gya && lock.gya > 0.0 && lock.gxa == edge.gxa);
}

static void test_low_speed_and_moments(void **state)
{
    (void)state;
    const double fz0 = V(&g_p, FNOMIN), vxlow = V(&g_p, VXLOW);
    lg_mf_input_t in = lg_mf_input(&g_sym, fz0, -0.2, 0.1, 0.0);
    lg_mf_output_t o;
    in.low_speed = 1;
    in.vx_mps = 0.0;
    assert_int_equal(lg_mf_eval(&g_sym, &in, &o), 0);
    assert_true(o.kappa_used == 0.0 && o.alpha_used == 0.0);
    assert_true(fabs(o.fx_n) < 1e-9 && fabs(o.fy_n) < 1e-9);
    in.vx_mps = 0.5 * vxlow;
    assert_int_equal(lg_mf_eval(&g_sym, &in, &o), 0);
    assert_rel(o.kappa_used, -0.2 * 0.5, 1e-12);
    assert_rel(tan(o.alpha_used), tan(0.1) * 0.5, 1e-12);
    in.vx_mps = 2.0 * vxlow;
    assert_int_equal(lg_mf_eval(&g_sym, &in, &o), 0);
    assert_true(o.kappa_used == -0.2);
    /* rolling resistance (MF 6.1): My = -Fz0 R0 (qSy1 + qSy2 Fx/Fz0 + qSy3 |V/V0| + qSy4 (V/V0)^4)
     * (Fz/Fz0)^qSy7 (p/p0)^qSy8 at Fz0, p0, V = V0: negative (opposes the spin) */
    lg_mf_output_t m = eval(&g_p, fz0, 0.0, 0.0, 0.0);
    const double want = -fz0 * V(&g_p, UNLOADED_RADIUS) *
                        (V(&g_p, QSY1) + V(&g_p, QSY2) * m.fx_n / fz0 + V(&g_p, QSY3) + V(&g_p, QSY4));
    assert_rel(m.my_nm, want, 1e-12);
    assert_true(m.my_nm < 0.0);
    /* geometry: deflection, effective rolling radius below R0, relaxation lengths of 4.E? / PTX */
    assert_true(m.rho_m > 0.01 && m.rho_m < 0.03);
    assert_true(m.re_m < V(&g_p, UNLOADED_RADIUS) && m.re_m > V(&g_p, UNLOADED_RADIUS) - m.rho_m);
    assert_rel(m.sigma_kappa_m, V(&g_p, PTX1) * V(&g_p, UNLOADED_RADIUS), 1e-12);
    assert_rel(m.sigma_alpha_m, V(&g_p, PTY1) * sin(2.0 * atan(1.0 / V(&g_p, PTY2))) * V(&g_p, UNLOADED_RADIUS),
               1e-12);
}

/* lut_gen tables --tire FILE.tir: every table, converged, equal to the evaluator at the grid. */
static void test_table_set(void **state)
{
    (void)state;
    lg_tire_t t;
    lg_mf_tire(&g_p, SHIPPED, &t);
    assert_string_equal(t.id, "tno-205-60r15-mf61");
    assert_true(t.nominal_pressure_kpa == 200.0);
    static lg_table_set_t set;
    lg_tables_options_t o = {1, 0, 0.0, NULL};
    char err[512];
    assert_int_equal(lg_tables_generate(&t, &o, &set, err, sizeof err), 0);
    assert_int_equal(set.n_tables, LG_TABLES_COUNT);
    assert_true(set.converged);
    assert_non_null(set.blob);
    const lg_axis_t *ld = &set.axis[LG_AX_LOAD], *mu = &set.axis[LG_AX_MU], *pr = &set.axis[LG_AX_PRESSURE];
    int imu = mu->n - 1, ip = -1; /* the tables compared do not depend on road mu */
    for (int i = 0; i < pr->n; i++) {
        ip = (pr->v[i] == 200.0) ? i : ip;
    }
    assert_true(imu >= 0 && ip >= 0);
    for (int ti = 0; ti < set.n_tables; ti++) {
        const lg_table_t *tb = &set.table[ti];
        assert_true(tb->ok);
        if (tb->id == TFM_TABLE_FY_BRAKE_CURVE || tb->id == TFM_TABLE_FY_DRIVE_CURVE) {
            /* the complete Magic Formula (offsets kept, left tire) at alpha = 0, at the set's speed */
            const lg_axis_t *sl = &set.axis[LG_AX_SLIP];
            const double sg = (tb->id == TFM_TABLE_FY_BRAKE_CURVE) ? -1.0 : 1.0;
            double peak = 0.0;
            for (int i = 0; i < ld->n; i++) {
                for (int k = 0; k < sl->n; k++) {
                    lg_mf_input_t in = lg_mf_input(&g_p, ld->v[i], sg * sl->v[k], 0.0, 0.0);
                    lg_mf_output_t m;
                    in.pressure_pa = 200e3;
                    in.road_mu = mu->v[imu];
                    assert_int_equal(lg_mf_eval(&g_p, &in, &m), 0);
                    const double want = m.fy_n / ld->v[i];
                    const double stored = ldexp((double)tb->raw[lg_table_index(&set, tb, i, imu, k)], -tb->frac_bits);
                    if (!(fabs(stored - want) <= ldexp(1.0, -tb->frac_bits))) {
                        fail_msg("%s at %.0f N, kappa %.4f: %.9g, evaluator %.9g", tb->name, ld->v[i],
                                 sg * sl->v[k], stored, want);
                    }
                    peak = fmax(peak, fabs(want));
                }
            }
            assert_true(peak > 0.01); /* this file has offsets: a table of zeros would pass the loop */
            continue;
        }
        if (tb->axes[2] != LG_AX_PRESSURE) {
            continue;
        }
        for (int i = 0; i < ld->n; i++) {
            const double fz = ld->v[i];
            lg_mf_input_t in = lg_mf_input(&g_p, fz, 0.0, 0.0, 0.0);
            lg_mf_output_t m;
            in.pressure_pa = 200e3;
            in.symmetric = 1;
            assert_int_equal(lg_mf_eval(&g_p, &in, &m), 0);
            const double lsb = ldexp(1.0, -tb->frac_bits);
            const double stored = ldexp((double)tb->raw[lg_table_index(&set, tb, i, imu, ip)], -tb->frac_bits);
            double want = NAN;
            if (tb->id == TFM_TABLE_CX_NORM) {
                want = m.kxk_n / fz;
            } else if (tb->id == TFM_TABLE_CY_NORM) {
                want = m.kya_n_per_rad / fz;
            } else if (tb->id == TFM_TABLE_ROLLING_RADIUS || tb->id == TFM_TABLE_ROLLING_RADIUS_SPEED) {
                /* Re at standstill, and its growth to 100 m/s (qV1 of the free radius) */
                lg_mf_output_t m0, m1;
                in.vx_mps = 0.0;
                assert_int_equal(lg_mf_eval(&g_p, &in, &m0), 0);
                in.vx_mps = 100.0;
                assert_int_equal(lg_mf_eval(&g_p, &in, &m1), 0);
                want = (tb->id == TFM_TABLE_ROLLING_RADIUS) ? m0.re_m : m1.re_m - m0.re_m;
                assert_true(m1.re_m - m0.re_m > 1e-3); /* R0 qV1 (100 / LONGVL)^2 = 8.7 mm */
            } else if (tb->id == TFM_TABLE_RELAX_X) {
                want = m.sigma_kappa_m;
            } else if (tb->id == TFM_TABLE_RELAX_Y) {
                want = m.sigma_alpha_m;
            } else if (tb->id == TFM_TABLE_HALF_LENGTH) {
                want = m.half_length_m;
            }
            if (!isnan(want)) {
                if (!(fabs(stored - want) <= lsb)) {
                    fail_msg("%s at %.0f N: %.9g, evaluator %.9g", tb->name, fz, stored, want);
                }
            }
        }
    }
    lg_table_set_free(&set);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nominal_analytic),     cmocka_unit_test(test_mf52_forms),
        cmocka_unit_test(test_pressure_and_road),    cmocka_unit_test(test_symmetry),
        cmocka_unit_test(test_weighting_functions),  cmocka_unit_test(test_road_friction_similarity),
        cmocka_unit_test(test_low_speed_and_moments),
        cmocka_unit_test(test_table_set),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
