/**
 * @file tfm_estimator_ellipse.c
 * @brief Friction-ellipse combined slip with anisotropic limits.
 *
 * The classic friction ellipse (as in Wiegand's notes, seed 001: Fx limited
 * by Fxmax sqrt(1 - (Fy / Fymax)^2)), applied as a radial scaling that keeps
 * the force direction: with e = sqrt((Fx / Fxmax)^2 + (Fy / Fymax)^2),
 * Fx, Fy (and Mz with them) are multiplied by 1 / e when e > 1 (here
 * (1 - 2^-12) / e when e > 1 - 2^-12: a margin for the fixed-point error).  Fxmax is
 * the braking or the driving limit by the sign of Fx; Fymax the lateral one.
 * The utilization returned is min(e, 1).  A zero limit with a non-zero force
 * gives zero force (e saturates).
 */
#include "tfm_estimator_priv.h"

int32_t tfm_est_ellipse(est_force_t *f, int32_t fx_lim_brake, int32_t fx_lim_drive,
                        int32_t fy_lim)
{
    int32_t limx = est_sel((uint32_t)(f->fx < 0), fx_lim_brake, fx_lim_drive);
    uint64_t ex = (uint64_t)(uint32_t)est_div_u(est_uabs(f->fx), (uint32_t)limx, 16);
    uint64_t ey = (uint64_t)(uint32_t)est_div_u(est_uabs(f->fy), (uint32_t)fy_lim, 16);
    uint32_t e = est_sqrt_u64((ex * ex) + (ey * ey));                   /* Q16.16 */
    /* +2 LSB: est_sqrt_u64 truncates (error <= 2 LSB here), so e is never
     * under-estimated and a force on the boundary is always pulled inside */
    int32_t ei = (int32_t)est_umin(e, (uint32_t)INT32_MAX - 2u) + 2;
    /* scale = min(1, (1 - b) / e) with b = 2^-12: forces beyond (1 - b) of the
     * ellipse are put on the ellipse shrunk by b, continuously (no step at
     * e = 1), which keeps them inside after the division's error (<= 3e-5) */
    /* (- 2 LSB, floored at 0: a zero limit with a force gives exactly 0) */
    /* est_div_u(2^16 - 16, ei, 16) for ei in [2, 2^31 - 1], without the
     * clamps it needs for other operands: n = 65520 normalizes to
     * 0xFFF00000 (clz 16), d1 in [2^15, 2^16] so q <= 131041 < 2^17 (no
     * quotient clamp), the exponent ld - 16 is in -15..14 (no overflow flag,
     * the result is below 2^31: no final clamp) -- the same value */
    uint32_t ld = est_clz((uint32_t)ei);                /* 1..30 */
    uint32_t dn = (uint32_t)ei << ld;
    uint32_t d1 = (dn >> 16) + ((dn >> 15) & 1u);       /* [2^15, 2^16] */
    uint32_t q = 0xFFF00000u / d1;
    uint32_t rem = 0xFFF00000u - (q * d1);
    q += (uint32_t)((rem << 1) >= d1);
    int32_t ex2 = (int32_t)ld - 16;
    uint32_t l = (uint32_t)est_max(ex2, 0);
    uint32_t r = (uint32_t)est_max(-ex2, 0);
    uint32_t inv = ((q << l) + ((1u << r) >> 1)) >> r;  /* < 2^31 */
    /* unsigned from here (0 <= sc <= 1): the products are UMULL only */
    uint32_t sc = est_umin((uint32_t)est_max((int32_t)inv - 2, 0), (uint32_t)EST_ONE_Q16);
    f->fx = est_mul_frac16(f->fx, (int32_t)sc);   /* = est_mul_q16 for 0 <= sc <= 1 */
    f->fy = est_mul_frac16(f->fy, (int32_t)sc);
    f->mz = est_mul_frac16(f->mz, (int32_t)sc);
    return (int32_t)est_umin(e, (uint32_t)EST_ONE_Q16);
}
