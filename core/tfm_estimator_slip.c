/**
 * @file tfm_estimator_slip.c
 * @brief Constant-time trigonometry and magnitude helpers of the slip
 *        kinematics (wheel-frame velocity from vehicle motion and steer,
 *        slip angle from tan(alpha)).
 *
 * atan: a 257-entry table of atan on [0, 1] (step 1/256, Q2.30) with linear
 * interpolation (|error| <= h^2/8 max|atan''| = 1.2e-6 rad), extended by
 * atan(t) = pi/2 - atan(1/t) for |t| > 1 (1/|t| to 2^-16 relative): over
 * |t| <= 8, |error| <= 1.96e-5 rad with the Q16.16 output rounding
 * (tests/core/test_tfm_estimator_trig.c, every input).  It replaced the
 * degree-9 polynomial of Abramowitz & Stegun (1964) 4.4.49 (3.08e-5 rad
 * measured the same way) at about half the instructions.
 * sin / cos: Taylor series (to x^9 and x^10; |error| < 3e-9 for |x| <= 0.8).
 * All arguments are bounded (|x| <= 1 in Q2.30), so the products cannot
 * overflow and are not saturated (est_mul_b).
 */
#include "tfm_estimator_priv.h"

/* atan(i / 256) for i = 0..256, rad Q2.30: round(atan(i / 256) 2^30)
 * (tests/core/test_tfm_estimator_trig.c recomputes every entry) */
const int32_t tfm_est_atan_table[TFM_EST_ATAN_TABLE_SIZE] = {
    0, 4194283, 8388437, 12582336, 16775851, 20968854,
    25161218, 29352814, 33543516, 37733196, 41921726, 46108981,
    50294833, 54479155, 58661822, 62842708, 67021687, 71198634,
    75373424, 79545932, 83716036, 87883610, 92048532, 96210679,
    100369930, 104526161, 108679253, 112829084, 116975536, 121118487,
    125257820, 129393416, 133525159, 137652930, 141776614, 145896097,
    150011262, 154121996, 158228185, 162329719, 166426484, 170518371,
    174605269, 178687069, 182763663, 186834944, 190900805, 194961140,
    199015846, 203064818, 207107953, 211145151, 215176309, 219201328,
    223220110, 227232556, 231238569, 235238055, 239230917, 243217063,
    247196400, 251168835, 255134279, 259092643, 263043837, 266987774,
    270924369, 274853536, 278775192, 282689253, 286595638, 290494267,
    294385059, 298267937, 302142824, 306009643, 309868320, 313718782,
    317560955, 321394768, 325220151, 329037035, 332845353, 336645037,
    340436023, 344218245, 347991640, 351756148, 355511705, 359258254,
    362995735, 366724092, 370443267, 374153206, 377853855, 381545162,
    385227074, 388899541, 392562515, 396215946, 399859787, 403493994,
    407118521, 410733324, 414338361, 417933591, 421518973, 425094468,
    428660037, 432215645, 435761254, 439296830, 442822340, 446337750,
    449843028, 453338145, 456823070, 460297774, 463762232, 467216414,
    470660297, 474093856, 477517067, 480929907, 484332355, 487724391,
    491105994, 494477146, 497837829, 501188027, 504527723, 507856902,
    511175551, 514483656, 517781204, 521068185, 524344587, 527610402,
    530865619, 534110231, 537344232, 540567613, 543780370, 546982499,
    550173994, 553354853, 556525073, 559684652, 562833591, 565971887,
    569099543, 572216558, 575322936, 578418678, 581503788, 584578271,
    587642129, 590695370, 593737999, 596770023, 599791448, 602802283,
    605802536, 608792216, 611771334, 614739898, 617697921, 620645413,
    623582386, 626508854, 629424828, 632330323, 635225352, 638109930,
    640984073, 643847795, 646701114, 649544044, 652376604, 655198810,
    658010682, 660812236, 663603492, 666384468, 669155185, 671915663,
    674665921, 677405981, 680135863, 682855589, 685565182, 688264663,
    690954054, 693633380, 696302662, 698961924, 701611191, 704250487,
    706879836, 709499262, 712108791, 714708448, 717298260, 719878250,
    722448447, 725008876, 727559563, 730100536, 732631822, 735153448,
    737665442, 740167831, 742660643, 745143906, 747617650, 750081902,
    752536690, 754982045, 757417995, 759844569, 762261796, 764669707,
    767068330, 769457696, 771837835, 774208776, 776570551, 778923188,
    781266719, 783601175, 785926586, 788242982, 790550395, 792848855,
    795138394, 797419043, 799690833, 801953796, 804207961, 806453363,
    808690030, 810917996, 813137292, 815347949, 817549999, 819743474,
    821928406, 824104826, 826272767, 828432260, 830583337, 832726030,
    834860371, 836986393, 839104126, 841213603, 843314857
};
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
    uint32_t x = (uint32_t)est_sel(big, (int32_t)inv, a);  /* Q16.16, 0..65536 */
    /* table cell i = floor(256 x) (x = 1 uses the last cell at f = 256) */
    uint32_t i = est_umin(x >> 8, 255u);
    uint32_t f = x - (i << 8);                          /* 0..256, Q0.8 */
    int32_t y0 = tfm_est_atan_table[i];
    /* 0 < dy < 2^22 (atan rises), f <= 256: the product fits 31 bits */
    uint32_t dy = (uint32_t)(tfm_est_atan_table[i + 1u] - y0);
    int32_t y = y0 + (int32_t)(((dy * f) + 128u) >> 8);   /* atan(x), Q2.30 */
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
