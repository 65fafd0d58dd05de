/**
 * @file tfm_estimator_slip.c
 * @brief Constant-time trigonometry and magnitude helpers of the slip
 *        kinematics (wheel-frame velocity from vehicle motion and steer,
 *        slip angle from tan(alpha)).
 *
 * atan: Abramowitz & Stegun (1964) 4.4.49, the odd polynomial of degree 9
 * on [0, 1] (|error| <= 1e-5 rad), extended by atan(t) = pi/2 - atan(1/t).
 * sin / cos: Taylor series (to x^9 and x^10; |error| < 3e-9 for |x| <= 0.8).
 * All arguments are bounded (|x| <= 1 in Q2.30), so the products cannot
 * overflow and are not saturated (est_mul_b).
 */
#include "tfm_estimator_priv.h"

/* A&S 4.4.49 coefficients in Q2.30 */
#define ATAN_C1 1073597943
#define ATAN_C3 (-354656388)
#define ATAN_C5 193424926
#define ATAN_C7 (-91410863)
#define ATAN_C9 22371518
#define HALF_PI_Q30 1686629713

int32_t tfm_est_atan_q16(int32_t t_q16)
{
    int32_t a = est_abs(t_q16);                         /* Q16.16 */
    uint32_t big = (uint32_t)(a > EST_ONE_Q16);
    /* 1/|t| in Q16.16, used only when |t| > 1: est_div_u(2^16, a, 16)'s
     * steps for a in (2^16, 2^31), where it needs neither its clamps nor its
     * overflow flag (ld = clz(a) <= 15, d1 in [2^15, 2^16], q <= 2^16, the
     * exponent 15 - ld >= 0 is a right shift): the same value.  a is raised
     * to 2^16 + 1 first so the divisor is never 0 (the value for |t| <= 1 is
     * not used). */
    uint32_t ab = ((uint32_t)a > 65537u) ? (uint32_t)a : 65537u;
    uint32_t ld = est_clz(ab);
    uint32_t dn = ab << ld;
    uint32_t d1 = (dn >> 16) + ((dn >> 15) & 1u);      /* [2^15, 2^16] */
    uint32_t q = 0x80000000u / d1;
    uint32_t rem = 0x80000000u - (q * d1);
    q += (uint32_t)((rem << 1) >= d1);                  /* <= 2^16 */
    uint32_t rs = 15u - ld;
    uint32_t inv = (q + ((1u << rs) >> 1)) >> rs;        /* <= 2^16 */
    /* x in [0, 1] on both sides (inv <= 2^16), so no clamp */
    int32_t x = est_sel(big, (int32_t)inv, a);          /* Q16.16 */
    int32_t x30 = x * 16384;                            /* Q2.30 */
    int32_t x2 = est_mul_b(x30, x30, 30u);                /* Q2.30 */
    int32_t p = ATAN_C9;
    p = ATAN_C7 + est_mul_b(p, x2, 30u);
    p = ATAN_C5 + est_mul_b(p, x2, 30u);
    p = ATAN_C3 + est_mul_b(p, x2, 30u);
    p = ATAN_C1 + est_mul_b(p, x2, 30u);
    int32_t y = est_mul_b(p, x30, 30u);                   /* atan(x), Q2.30 */
    y = est_sel(big, HALF_PI_Q30 - y, y);
    int32_t r = est_rsh32(y, 14u);    /* Q16.16 (0 <= y <= pi/2 2^30 < 2^31 - 2^13: exact) */
    return est_signed(r, (uint32_t)(t_q16 < 0));
}

void tfm_est_sincos_q30(int32_t x_q16, int32_t *sin_q30, int32_t *cos_q30)
{
    int32_t x = est_clamp(x_q16, -65536, 65536) * 16384; /* Q2.30 */
    int32_t x2 = est_mul_b(x, x, 30u);
    int32_t s = 2959;                                    /* 1/9!, Q2.30 */
    s = -213044 + est_mul_b(s, x2, 30u);                   /* -1/7! */
    s = 8947849 + est_mul_b(s, x2, 30u);                   /* 1/5! */
    s = -178956971 + est_mul_b(s, x2, 30u);                /* -1/3! */
    s = 1073741824 + est_mul_b(s, x2, 30u);
    *sin_q30 = est_mul_b(s, x, 30u);
    int32_t c = -296;                                    /* -1/10! */
    c = 26631 + est_mul_b(c, x2, 30u);                     /* 1/8! */
    c = -1491308 + est_mul_b(c, x2, 30u);                  /* -1/6! */
    c = 44739243 + est_mul_b(c, x2, 30u);                  /* 1/4! */
    c = -536870912 + est_mul_b(c, x2, 30u);                /* -1/2 */
    *cos_q30 = 1073741824 + est_mul_b(c, x2, 30u);
}

int32_t tfm_est_hypot_q16(int32_t a, int32_t b)
{
    uint64_t ua = est_uabs(a);
    uint64_t ub = est_uabs(b);
    uint32_t h = est_sqrt_u64((ua * ua) + (ub * ub));       /* Q(2n) -> Q(n) */
    return (int32_t)est_umin(h, (uint32_t)INT32_MAX);
}

void tfm_est_relax(const tfm_est_tables_t *set, const tfm_est_config_t *cfg, const int32_t *raw,
                   int32_t D, uint32_t keep, int32_t kappa, int32_t tana,
                   tfm_est_wheel_state_t *state, est_slip_t *s)
{
    int32_t sgx = est_clamp(tfm_est_scalar(set, EST_SLOT(TFM_TABLE_RELAX_X), raw),
                            cfg->relax_min_q16, 10 * EST_ONE_Q16);
    int32_t sgy = est_clamp(tfm_est_scalar(set, EST_SLOT(TFM_TABLE_RELAX_Y), raw),
                            cfg->relax_min_q16, 10 * EST_ONE_Q16);
    /* gain D dt / sigma with dt = 1 ms, capped at 1 (exact step) */
    int32_t gx = est_min(est_div_u((uint32_t)D, (uint32_t)sgx * 1000u, 16), EST_ONE_Q16);
    int32_t gy = est_min(est_div_u((uint32_t)D, (uint32_t)sgy * 1000u, 16), EST_ONE_Q16);
    /* state in Q4.28 so small gains still converge to the last LSB
     * (est_mul_frac16 = est_mul_q16 for the gain in [0, 1]) */
    int32_t kr = est_sat64((int64_t)state->kappa_q28 +
                 est_mul_frac16(est_sat64(((int64_t)kappa * 16) - state->kappa_q28), gx));
    int32_t tr = est_sat64((int64_t)state->tan_alpha_q28 +
                 est_mul_frac16(est_sat64(((int64_t)tana * 16) - state->tan_alpha_q28), gy));
    kr = est_clamp(kr, -EST_ONE_Q16 * 4096, (TFM_EST_KAPPA_MAX_Q16 * 4096) - 1);
    tr = est_clamp(tr, -TFM_EST_TAN_ALPHA_MAX_Q16 * 4096, TFM_EST_TAN_ALPHA_MAX_Q16 * 4096);
    state->kappa_q28 = est_keep(kr, keep);   /* invalid: restart from 0 */
    state->tan_alpha_q28 = est_keep(tr, keep);
    s->kappa = est_rsh32(kr, 4u);            /* Q8.24 */
    s->tan_alpha = est_rsh32(tr, 4u);
}
