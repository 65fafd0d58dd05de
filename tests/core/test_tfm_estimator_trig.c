/* The estimator's trigonometry (core/tfm_estimator_slip.c) against libm:
 * tfm_est_atan_q16 -- its table recomputed entry by entry, every input of the
 * contract range |t| <= 8 (Q16.16: 1,048,577 values) within the stated error,
 * exactly odd and monotonic; beyond the range it stays within pi/2. */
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(atan_table_entries_are_rounded_atan),
        cmocka_unit_test(atan_error_odd_monotonic_over_the_range),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
