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
 */
#include "tfm_estimator_priv.h"

void tfm_est_curve(const tfm_est_tables_t *set, const est_wheel_work_t *wk, const est_slip_t *s,
                   est_force_t *f, uint32_t *status)
{
    /* the load and road friction cells again (the step's are gone: stack) */
    tfm_prelookup_t pl = tfm_prelookup(&set->axis[TFM_EST_AXIS_LOAD],
                                       est_shift_axis(set, TFM_EST_AXIS_LOAD, wk->fz));
    tfm_prelookup_t pm = tfm_prelookup(&set->axis[TFM_EST_AXIS_MU],
                                       est_shift_axis(set, TFM_EST_AXIS_MU, wk->mu_road));
    const int32_t mu_scale_q24 = est_mu_scale(set, wk->mu_road);
    const int32_t camber_py_q20 = s->camber_py;
    const uint32_t sb = EST_SLOT(TFM_TABLE_MUX_BRAKE_CURVE);
    const uint32_t sd = EST_SLOT(TFM_TABLE_MUX_DRIVE_CURVE);
    const uint32_t sy = EST_SLOT(TFM_TABLE_MUY_CURVE);
    const uint32_t st = EST_SLOT(TFM_TABLE_TRAIL_CURVE);
    uint32_t edge;
    {   /* longitudinal: the braking or driving curve at |kappa| (each cell in
         * its own scope: their stack is shared) */
        int32_t ak = est_rsh32(est_abs(s->kappa), 8u);               /* Q16.16 */
        tfm_prelookup_t pk = tfm_prelookup(&set->axis[TFM_EST_AXIS_SLIP_RATIO],
                                           est_shift_cal(ak, set->axis_shift[TFM_EST_AXIS_SLIP_RATIO]));
        int32_t mxb = est_shift_cal(tfm_interp3_s16(set->data[sb], set->n_mu, set->n_sr, &pl, &pm, &pk),
                                    set->shift[sb]);
        int32_t mxd = est_shift_cal(tfm_interp3_s16(set->data[sd], set->n_mu, set->n_sr, &pl, &pm, &pk),
                                    set->shift[sd]);
        uint32_t neg_k = (uint32_t)(s->kappa < 0);
        int32_t mux = est_sel(neg_k, mxb, mxd);
        f->fx = est_signed(est_mulu_q16(est_max(mux, 0), mu_scale_q24), neg_k);   /* Q8.24 */
        edge = pk.clamped;
    }
    {   /* lateral and the trail at |alpha| */
        int32_t aa = tfm_est_atan_q16(est_rsh32(est_abs(s->tan_alpha), 8u));
        tfm_prelookup_t pa = tfm_prelookup(&set->axis[TFM_EST_AXIS_SLIP_ANGLE],
                                           est_shift_cal(aa, set->axis_shift[TFM_EST_AXIS_SLIP_ANGLE]));
        int32_t muy = est_shift_cal(tfm_interp3_s16(set->data[sy], set->n_mu, set->n_sa, &pl, &pm, &pa),
                                    set->shift[sy]);
        int32_t trail = est_shift_cal(tfm_interp3_s16(set->data[st], set->n_mu, set->n_sa, &pl, &pm, &pa),
                                      set->shift[st]);
        f->fy = est_signed(est_mulu_q16(est_max(muy, 0), mu_scale_q24), (uint32_t)(s->tan_alpha < 0));
        f->fy = f->fy - (camber_py_q20 * 16);
        f->mz = est_mul_q16(est_max(trail, 0), f->fy); /* Q8.24 */
        edge |= pa.clamped;
    }
    *status |= (uint32_t)TFM_ST_TABLE_EDGE & (0u - (uint32_t)(edge != 0u));
}
