/* The estimator's trigonometry (core/tfm_estimator_slip.c) against libm:
 * tfm_est_atan_q16 -- its table recomputed entry by entry, every input of the
 * contract range |t| <= 8 (Q16.16: 1,048,577 values) within the stated error,
 * exactly odd and monotonic; beyond the range it stays within pi/2.
 * tfm_est_sincos_q30 -- its tables recomputed, every input of |x| <= 1 rad
 * within the stated error, sin odd and cos even exactly, sin^2 + cos^2 = 1
 * within the same error, inputs beyond 1 rad clamped. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <math.h>
#include <cmocka.h>

#include "../../core/tfm_estimator_slip.c"

static void atan_table_entries_are_rounded_atan(void **state)
{
    (void)state;
    for (int i = 0; i <= 256; i++) {
        const double want = round(atan(i / 256.0) * 1073741824.0);
        if ((double)tfm_est_atan_table[i] != want) {
            fail_msg("tfm_est_atan_table[%d] = %d, round(atan(%d/256) 2^30) = %.0f", i, tfm_est_atan_table[i], i, want);
        }
    }
    assert_int_equal(HALF_PI_Q30, (int32_t)round(acos(-1.0) / 2.0 * 1073741824.0));
}

static void atan_error_odd_monotonic_over_the_range(void **state)
{
    (void)state;
    double worst = 0.0;
    int32_t worst_t = 0;
    int32_t prev = tfm_est_atan_q16(-8 * 65536);
    for (int32_t t = -8 * 65536; t <= 8 * 65536; t++) {
        const int32_t y = tfm_est_atan_q16(t);
        const double err = fabs(y / 65536.0 - atan(t / 65536.0));
        if (err > worst) {
            worst = err;
            worst_t = t;
        }
        assert_int_equal(tfm_est_atan_q16(-t), -y);
        assert_true(y >= prev);
        prev = y;
    }
    print_message("atan: worst error %.3g rad at t = %.6f (output LSB 2^-16 = 1.5e-5)\n", worst,
                  worst_t / 65536.0);
    /* table 1.2e-6 + reciprocal 2^-16 relative + output rounding 2^-17:
     * measured 1.96e-5 at |t| = 1.03 (the A&S 4.4.49 polynomial it replaced:
     * 3.08e-5 at |t| = 2.52) */
    assert_true(worst <= 2.0e-5);
    /* any int32 input: a finite angle within pi/2 */
    const int32_t edge[6] = {INT32_MIN, INT32_MIN + 1, INT32_MAX, -65537, 65537, 0};
    for (int i = 0; i < 6; i++) {
        const int32_t y = tfm_est_atan_q16(edge[i]);
        assert_true(y >= -102944 && y <= 102944); /* pi/2 in Q16.16 = 102943.7 */
    }
}

static void sincos_tables_are_rounded_sin_cos(void **state)
{
    (void)state;
    for (int i = 0; i <= 256; i++) {
        const double ws = round(sin(i / 256.0) * 1073741824.0);
        const double wc = round(cos(i / 256.0) * 1073741824.0);
        if ((double)tfm_est_sin_table[i] != ws || (double)tfm_est_cos_table[i] != wc) {
            fail_msg("trig tables at %d: sin %d (want %.0f), cos %d (want %.0f)", i, tfm_est_sin_table[i],
                     ws, tfm_est_cos_table[i], wc);
        }
    }
}

static void sincos_error_and_symmetry_over_the_range(void **state)
{
    (void)state;
    double worst_s = 0.0;
    double worst_c = 0.0;
    double worst_n = 0.0;
    for (int32_t x = -65536; x <= 65536; x++) {
        int32_t s;
        int32_t c;
        int32_t sm;
        int32_t cm;
        tfm_est_sincos_q30(x, &s, &c);
        tfm_est_sincos_q30(-x, &sm, &cm);
        assert_int_equal(sm, -s);
        assert_int_equal(cm, c);
        const double xr = x / 65536.0;
        const double ds = fabs(s / 1073741824.0 - sin(xr));
        const double dc = fabs(c / 1073741824.0 - cos(xr));
        const double dn = fabs(((double)s * s + (double)c * c) / 1152921504606846976.0 - 1.0);
        worst_s = (ds > worst_s) ? ds : worst_s;
        worst_c = (dc > worst_c) ? dc : worst_c;
        worst_n = (dn > worst_n) ? dn : worst_n;
    }
    print_message("sincos: worst error sin %.3g, cos %.3g, |sin^2 + cos^2 - 1| %.3g\n", worst_s, worst_c,
                  worst_n);
    /* linear interpolation at h = 1/256: h^2/8 max|f''| = 1.9e-6 */
    assert_true(worst_s <= 1.95e-6);
    assert_true(worst_c <= 1.95e-6);
    assert_true(worst_n <= 3.9e-6);
    /* beyond 1 rad: the values at +-1 rad */
    int32_t s1;
    int32_t c1;
    int32_t s2;
    int32_t c2;
    tfm_est_sincos_q30(65536, &s1, &c1);
    tfm_est_sincos_q30(INT32_MAX, &s2, &c2);
    assert_int_equal(s2, s1);
    assert_int_equal(c2, c1);
    tfm_est_sincos_q30(INT32_MIN, &s2, &c2);
    assert_int_equal(s2, -s1);
    assert_int_equal(c2, c1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(atan_table_entries_are_rounded_atan),
        cmocka_unit_test(atan_error_odd_monotonic_over_the_range),
        cmocka_unit_test(sincos_tables_are_rounded_sin_cos),
        cmocka_unit_test(sincos_error_and_symmetry_over_the_range),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
