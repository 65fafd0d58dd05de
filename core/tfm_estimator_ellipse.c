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
    int32_t sc = est_min(est_max(est_div_u(65536u - 16u, (uint32_t)ei, 16) - 2, 0), EST_ONE_Q16);
    f->fx = est_mul_frac16(f->fx, sc);   /* = est_mul_q16 for 0 <= sc <= 1 */
    f->fy = est_mul_frac16(f->fy, sc);
    f->mz = est_mul_frac16(f->mz, sc);
    return (int32_t)est_umin(e, (uint32_t)EST_ONE_Q16);
}
