/**
 * @file tfm_estimator_curve.c
 * @brief Table-curve tire model: reads the mu-slip curve tables of the table
 *        set (TFM_TABLE_MUX_BRAKE_CURVE, _DRIVE_CURVE, MUY_CURVE,
 *        TRAIL_CURVE; 3-D over load, road friction, |slip|) at the operating
 *        point and scales them by Fz (the caller) and, below the lowest road
 *        friction breakpoint, linearly by mu_road (so mu_road = 0 gives 0).
 *   fx = sign(kappa) mux(Fz, mu, |kappa|) s_mu
 *   fy = sign(alpha) muy(Fz, mu, |alpha|) s_mu - cgamma gamma
 *   mz = trail(Fz, mu, |alpha|) fy          (Mz = -t Fy)
 * No published equation beyond table interpolation; combined slip is the
 * friction ellipse (tfm_estimator_ellipse.c).
 *
 * The curve tables share the load and road friction axes of the scalar
 * tables, so they are read at the step's (load, mu) cell (wk->lm: row and
 * weights, est_wheel_cells) with only the slip axis looked up here, and
 * summed like the scalar tables (tfm_estimator_sums.h: exact, SMLAD on the
 * M4), the value rounded once to Q16.16.  fx and fy are two functions so
 * each one's frame on top of the step's stays within the 256-byte stack
 * goal (tfm_est_step: 192 + 64).  Each recomputes the road scale
 * est_mu_scale (one multiply and a clamp; est_wheel_limits has it too):
 * carrying it in est_wheel_work_t would grow the step's 192-byte frame.
 */
#include "tfm_estimator_priv.h"
#include "tfm_estimator_sums.h"
#include "tfm_interp_prelookup.h"

/* One cell of the curve tables: the wheel's (load, road friction) cell
 * (wk->lm, from the step's lookup of the scalar tables) with the slip
 * prelookup as third axis (tfm_estimator_sums.h). */
typedef struct {
    uint32_t base;  /* element index of corner (i, j, k) */
    uint32_t n3;    /* slip axis length: offset of corner j+1 */
    uint32_t plane; /* n_mu n3: offset of corner i+1 */
#if defined(EST_SUMS_DSP)
    est_cell_pairs_t pw;
#else
    est_cell_weights_t cw;
#endif
} est_curve_cell_t;

static inline void curve_cell(const est_lm_cell_t *lm, uint32_t n_mu, uint32_t n3,
                              const tfm_prelookup_t *p_slip, est_curve_cell_t *cc)
{
    cc->base = ((uint32_t)lm->row * n3) + p_slip->index;
    cc->n3 = n3;
    cc->plane = n_mu * n3;
#if defined(EST_SUMS_DSP)
    est_cell_weights_t cw;
    est_cell_weights(lm, p_slip->fraction, &cw);
    est_cell_pairs(&cw, &cc->pw);
#else
    est_cell_weights(lm, p_slip->fraction, &cc->cw);
#endif
}

/* Value of curve table slot at the cell, Q16.16, saturated (the sum is the
 * value in 2^-15 LSB; set->shift = 16 - frac_bits turns LSB into Q16.16). */
static inline int32_t curve_value(const tfm_est_tables_t *set, uint32_t slot,
                                  const est_curve_cell_t *cc)
{
#if defined(EST_SUMS_DSP)
    const uint32_t oq = cc->n3 * 2u;
    const uint32_t ot = cc->plane * 2u;
    int32_t sum = est_cell_sum_dsp(set->data[slot], cc->base, oq, ot, ot + oq, &cc->pw);
#else
    int32_t sum = est_cell_sum_c(&set->data[slot][cc->base], cc->n3, cc->plane, &cc->cw);
#endif
    return est_shift_cal(sum, (int32_t)set->shift[slot] - 15);
}

uint32_t tfm_est_curve_fx(const tfm_est_tables_t *set, const est_wheel_work_t *wk,
                          const est_slip_t *s, est_force_t *f)
{
    /* the braking or driving curve at |kappa| (both read: the same
     * instructions for either sign) */
    tfm_prelookup_t pk;
    est_curve_cell_t ck;
    int32_t ak = est_rsh32(est_abs(s->kappa), 8u);               /* Q16.16 */
    tfm_prelookup_into(&set->axis[TFM_EST_AXIS_SLIP_RATIO],
                       est_shift_cal(ak, set->axis_shift[TFM_EST_AXIS_SLIP_RATIO]), &pk);
    curve_cell(&wk->lm, set->n_mu, set->n_sr, &pk, &ck);
    int32_t mxb = curve_value(set, EST_SLOT(TFM_TABLE_MUX_BRAKE_CURVE), &ck);
    int32_t mxd = curve_value(set, EST_SLOT(TFM_TABLE_MUX_DRIVE_CURVE), &ck);
    uint32_t neg_k = (uint32_t)(s->kappa < 0);
    int32_t mux = est_sel(neg_k, mxb, mxd);
    f->fx = est_signed(est_mulu_q16(est_max(mux, 0), est_mu_scale(set, wk->mu_road)), neg_k); /* Q8.24 */
    return (uint32_t)TFM_ST_TABLE_EDGE & (0u - (uint32_t)(pk.clamped != 0u));
}

uint32_t tfm_est_curve_fy(const tfm_est_tables_t *set, const est_wheel_work_t *wk,
                          const est_slip_t *s, est_force_t *f)
{
    /* the lateral curve and the trail at |alpha| */
    tfm_prelookup_t pa;
    est_curve_cell_t ca;
    int32_t aa = est_abs(s->alpha);           /* Q16.16, 0..pi/2 (atan is odd) */
    tfm_prelookup_into(&set->axis[TFM_EST_AXIS_SLIP_ANGLE],
                       est_shift_cal(aa, set->axis_shift[TFM_EST_AXIS_SLIP_ANGLE]), &pa);
    curve_cell(&wk->lm, set->n_mu, set->n_sa, &pa, &ca);
    int32_t muy = curve_value(set, EST_SLOT(TFM_TABLE_MUY_CURVE), &ca);
    int32_t trail = curve_value(set, EST_SLOT(TFM_TABLE_TRAIL_CURVE), &ca);
    int32_t fy = est_signed(est_mulu_q16(est_max(muy, 0), est_mu_scale(set, wk->mu_road)),
                            (uint32_t)(s->tan_alpha < 0));
    f->fy = fy - (s->camber_py * 16);
    f->mz = est_mul_q16(est_max(trail, 0), f->fy); /* Q8.24 */
    return (uint32_t)TFM_ST_TABLE_EDGE & (0u - (uint32_t)(pa.clamped != 0u));
}
