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
 * Speed: the curves hold the brush at zero sliding speed (lut_gen); the
 * sliding-speed friction g = max(1 - As Vs, 0.6) at the wheel's sliding
 * speed Vs = D |(kappa, tan alpha)| (Dugoff, Fancher & Segel 1970; As the
 * FRICTION_DECAY table) enters by the brush's similarity: force / (mu Fz) is
 * a function of K sigma / (mu Fz) alone (Pacejka 2012 sec. 3.2), so the
 * force at friction g mu is g times the zero-speed curve at the slip / g
 * (exact for a linear law while every element slides at the same speed).
 * Combined slip: TFM_EST_COMBINE_BRUSH (default) reads the curves at the
 * equivalent pure slips of the combined normalized slip |K sigma| and puts
 * the force along the brush's direction (tfm_est_curve_equiv / _combine,
 * tfm_estimator_priv.h; Pacejka 2012 sec. 3.2.3 and 4.3.3); ELLIPSE reads
 * them at |kappa|, |alpha| and combines by the friction ellipse
 * (tfm_estimator_ellipse.c).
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

/** Share of the brush's sliding part that keeps the adhesion direction at
 *  psi = 1, Q16.16 (0.38; min(0.38 / psi, EST_SLIDE_TURN_MAX) below
 *  psi = 1, 0.38 / psi^2 beyond: the turning zone shrinks as 1 / psi and
 *  so does the turn left in it).  Fitted against lut_gen's 2-D brush with
 *  unequal tread stiffnesses, its sliding elements against their sliding
 *  velocity, p205-55r16 (tests/core/test_tfm_estimator_lutgen.c); the
 *  default of a set without the SLIDE_TURN table (tfm_tables.h), which
 *  lut_gen fits to a Magic Formula tire's combined-slip direction. */
#define EST_SLIDE_TURN_Q16 24904
/** Largest share of the sliding part along the adhesion direction, Q16.16
 *  (0.5: the brush's elements turn half of the way to the sliding velocity
 *  even where few slide, psi -> 0; the same fit). */
#define EST_SLIDE_TURN_MAX_Q16 32768

/** Largest theoretical slip of the braking equivalent slip, Q16.16 (2^14). */
#define EST_SIGMA_BRAKE_MAX_Q16 (16384 * 65536)

/* One cell of the curve tables: the wheel's (load, road friction) cell
 * (wk->lm, from the step's lookup of the scalar tables) with the slip
 * prelookup as third axis (tfm_estimator_sums.h). */
typedef struct {
    uint32_t base;  /* element index of corner (i, j, k) */
    uint32_t n3;    /* slip axis length: offset of corner j+1 */
    uint32_t plane; /* n_mu n3: offset of corner i+1 */
    est_cell_form_t cf;
} est_curve_cell_t;

static inline void curve_cell(const est_lm_cell_t *lm, uint32_t n_mu, uint32_t n3,
                              const tfm_prelookup_t *p_slip, est_curve_cell_t *cc)
{
    cc->base = ((uint32_t)lm->row * n3) + p_slip->index;
    cc->n3 = n3;
    cc->plane = n_mu * n3;
    est_cell_form(lm, p_slip->fraction, &cc->cf);
}

/* Value of curve table slot at the cell, Q16.16, saturated (the sum is the
 * value in 2^-15 LSB; set->shift = 16 - frac_bits turns LSB into Q16.16). */
static inline int32_t curve_value(const tfm_est_tables_t *set, uint32_t slot,
                                  const est_curve_cell_t *cc)
{
    int32_t sum = est_cell_sum(set->data[slot], cc->base, cc->n3, cc->plane, &cc->cf);
    return est_shift_cal(sum, (int32_t)set->shift[slot] - 15);
}

uint32_t tfm_est_curve_fx(const tfm_est_tables_t *set, const est_wheel_work_t *wk,
                          int32_t kappa_q24, int32_t g_q16, est_force_t *f)
{
    /* the braking or driving curve at |kappa| (both read: the same
     * instructions for either sign) */
    tfm_prelookup_t pk;
    est_curve_cell_t ck;
    int32_t ak = est_rsh32(est_abs(kappa_q24), 8u);              /* Q16.16 */
    tfm_prelookup_into(&set->axis[TFM_EST_AXIS_SLIP_RATIO],
                       est_shift_cal(ak, set->axis_shift[TFM_EST_AXIS_SLIP_RATIO]), &pk);
    curve_cell(&wk->lm, set->n_mu, set->n_sr, &pk, &ck);
    int32_t mxb = curve_value(set, EST_SLOT(TFM_TABLE_MUX_BRAKE_CURVE), &ck);
    int32_t mxd = curve_value(set, EST_SLOT(TFM_TABLE_MUX_DRIVE_CURVE), &ck);
    uint32_t neg_k = (uint32_t)(kappa_q24 < 0);
    int32_t mux = est_sel(neg_k, mxb, mxd);
    int32_t sc = est_mulu_b(est_mu_scale(set, wk->mu_road), g_q16, 16u); /* <= 2^24, Q8.24 */
    f->fx = est_signed(est_mulu_q16(est_max(mux, 0), sc), neg_k); /* Q8.24 */
    return (uint32_t)TFM_ST_TABLE_EDGE & (0u - (uint32_t)(pk.clamped != 0u));
}

uint32_t tfm_est_curve_fy(const tfm_est_tables_t *set, const est_wheel_work_t *wk,
                          int32_t alpha_q16, int32_t camber_py, int32_t g_q16, est_force_t *f)
{
    uint32_t neg = (uint32_t)(alpha_q16 < 0);
    /* the lateral curve and the trail at |alpha|; f->mz = the trail (m,
     * Q16.16, >= 0): the caller forms mz = trail fy once fy is final */
    tfm_prelookup_t pa;
    est_curve_cell_t ca;
    int32_t aa = est_abs(alpha_q16);          /* Q16.16, 0..pi/2 (atan is odd) */
    tfm_prelookup_into(&set->axis[TFM_EST_AXIS_SLIP_ANGLE],
                       est_shift_cal(aa, set->axis_shift[TFM_EST_AXIS_SLIP_ANGLE]), &pa);
    curve_cell(&wk->lm, set->n_mu, set->n_sa, &pa, &ca);
    int32_t muy = curve_value(set, EST_SLOT(TFM_TABLE_MUY_CURVE), &ca);
    int32_t trail = curve_value(set, EST_SLOT(TFM_TABLE_TRAIL_CURVE), &ca);
    int32_t sc = est_mulu_b(est_mu_scale(set, wk->mu_road), g_q16, 16u); /* <= 2^24, Q8.24 */
    int32_t fy = est_signed(est_mulu_q16(est_max(muy, 0), sc), neg);
    f->fy = est_sat64((int64_t)fy - ((int64_t)camber_py * 16));
    f->mz = est_max(trail, 0);
    return (uint32_t)TFM_ST_TABLE_EDGE & (0u - (uint32_t)(pa.clamped != 0u));
}

void tfm_est_curve_fy0(const tfm_est_tables_t *set, const est_wheel_work_t *wk, const est_slip_t *s,
                       est_force_t *f)
{

    tfm_prelookup_t pk;
    est_curve_cell_t ck;
    int32_t ak = est_rsh32(est_abs(s->kappa), 8u);               /* Q16.16 */
    tfm_prelookup_into(&set->axis[TFM_EST_AXIS_SLIP_RATIO],
                       est_shift_cal(ak, set->axis_shift[TFM_EST_AXIS_SLIP_RATIO]), &pk);
    curve_cell(&wk->lm, set->n_mu, set->n_sr, &pk, &ck);
    /* both read (the same instructions for either sign), as curve_value with
     * the optional tables' Q formats */
    int32_t sb = est_cell_sum(set->opt_data[1], ck.base, ck.n3, ck.plane, &ck.cf);
    int32_t sd = est_cell_sum(set->opt_data[2], ck.base, ck.n3, ck.plane, &ck.cf);
    int32_t fyb = est_shift_cal(sb, (int32_t)set->opt_shift[1] - 15);   /* Fy/Fz, Q16.16, |.| <= 1/2 */
    int32_t fyd = est_shift_cal(sd, (int32_t)set->opt_shift[2] - 15);
    /* ISO Fy of the left tire; the right one's (wk->re_q28 < 0, est_wheel_slip)
     * is the opposite */
    int32_t fy0 = est_sel((uint32_t)(s->kappa < 0), fyb, fyd);
    fy0 = est_sel((uint32_t)(wk->re_q28 < 0), est_neg(fy0), fy0);
    /* fade with |alpha| / alpha_pk (alpha_pk = |wk->re_q28|; 0: no peak, no offset) */
    int32_t q = est_div_u(est_uabs(s->alpha), est_uabs(wk->re_q28), 16);
    int32_t l = EST_ONE_Q16 - est_min(q, EST_ONE_Q16);               /* Q16.16, 0..1 */
    int32_t wgt = est_mulu_b(est_mulu_b(l, l, 16u), est_mu_scale(set, wk->mu_road), 16u);  /* Q8.24, 0..1 */
    /* a Q8.24 product of a Q16.16 value <= 1 (clamped; <= 1/2 by the range
     * check) and a weight <= 1, held within the lateral limit; internal
     * fy = -Fy / Fz */
    int32_t v = est_clamp(est_mul(est_clamp(fy0, -EST_ONE_Q16, EST_ONE_Q16), wgt, 16u), -wk->lim_l, wk->lim_l);
    f->fy = est_sat64((int64_t)f->fy - (int64_t)v);
}

/* The table model's sliding-speed friction g = max(1 - As Vs, EST_DECAY_FLOOR)
 * (Q16.16, 0.6..1) at Vs = |Vx| |(kappa, tan alpha)| (wk->raw[EST_ASD]): the
 * curves (at zero sliding speed) are read at the slips / g and scaled by g.
 * Inline: a call of its own would stack on its callers' frames. */
static inline int32_t curve_decay(const est_wheel_work_t *wk, const est_slip_t *s)
{
    /* bounds as est_wheel_brush: As |Vx| <= 8 (Q16.16), |(kappa, tan alpha)| < 2^27.1 (Q8.24) */
    int32_t e = est_mulu_b(wk->raw[EST_ASD], tfm_est_hypot_q16(s->kappa, s->tan_alpha), 24u); /* As Vs, Q16.16 */
    return est_max(EST_ONE_Q16 - e, EST_DECAY_FLOOR_Q16);
}

void tfm_est_curve_slips(const est_wheel_work_t *wk, est_slip_t *s)
{
    int32_t g = curve_decay(wk, s);
    /* |kappa| / g <= 4 / 0.6, |tan alpha| / g <= 7 / 0.6 (Q8.24) */
    s->mu = est_signed(est_div_u(est_uabs(s->kappa), (uint32_t)g, 16), (uint32_t)(s->kappa < 0));
    s->r = est_signed(tfm_est_atan_q16(est_rsh32(est_div_u(est_uabs(s->tan_alpha), (uint32_t)g, 16), 8u)),
                      (uint32_t)(s->tan_alpha < 0));
    s->opk = g;
}

void tfm_est_curve_speed(const est_wheel_work_t *wk, est_slip_t *s)
{
    s->opk = curve_decay(wk, s);
}

void tfm_est_curve_equiv(const tfm_est_tables_t *set, const est_wheel_work_t *wk, est_slip_t *s)
{
    const int32_t *raw = wk->raw;
    int32_t cx = est_max(tfm_est_scalar(set, EST_SLOT(TFM_TABLE_CX_NORM), raw), 1);  /* Q16.16, > 0 */
    int32_t cy = est_max(tfm_est_scalar(set, EST_SLOT(TFM_TABLE_CY_NORM), raw), 1);
    int32_t kappa = s->kappa;
    uint32_t neg_k = (uint32_t)(kappa < 0);
    s->px = est_mul(cx, kappa, 20u);                                 /* Q12.20 */
    s->py = est_mul(cy, s->tan_alpha, 20u);
    int32_t r = est_recip_opk_q24(EST_ONE_Q16 + est_rsh32(kappa, 8u)); /* 1 / (1 + kappa), Q8.24 */
    int32_t ks = est_mulu(tfm_est_hypot_q16(s->px, s->py), r, 24u);  /* |K sigma|, Q12.20 */
    /* sliding-speed friction g (s->opk, tfm_est_curve_speed; the curves are
     * at zero sliding speed): the brush at friction g mu is the zero-speed
     * brush at the slip / g, times g (force / (mu Fz) a function of
     * K sigma / (mu Fz)) */
    int32_t ksg = est_div_u((uint32_t)ks, (uint32_t)s->opk, 16);     /* |K sigma| / g, Q12.20 */
    /* equivalent theoretical slips (Q16.16, saturated) and pure slips */
    int32_t sx = est_div_u((uint32_t)ksg, (uint32_t)cx, 12);
    int32_t sxc = est_min(sx, TFM_EST_KAPPA_MAX_Q16);
    /* braking: sigma up to 2^14 (kappa_e = sigma / (1 + sigma) -> 1 as the
     * wheel locks; a cap of 4 would read the curve at 0.8) */
    int32_t sxb = est_min(sx, EST_SIGMA_BRAKE_MAX_Q16);
    int32_t opsx = EST_ONE_Q16 + sxb;                                /* 1 + sigma, Q16.16, <= 2^14 + 1 */
    int32_t kb = est_div_u((uint32_t)sxb, (uint32_t)opsx, 16);      /* braking, < 1 */
    int32_t kd = est_min(est_div_u((uint32_t)sxc, (uint32_t)est_max(EST_ONE_Q16 - sxc, 1), 16),
                         TFM_EST_KAPPA_MAX_Q16);                                        /* driving, <= 4 */
    s->mu = est_signed(est_sel(neg_k, kb, kd), neg_k) * 256;        /* kappa_e, Q8.24 */
    /* tan(alpha_e) = |K sigma| / (g cy), Q16.16 (its atan: tfm_est_curve_equiv_alpha) */
    s->r = est_min(est_div_u((uint32_t)ksg, (uint32_t)cy, 12), TFM_EST_TAN_ALPHA_MAX_Q16);
    s->inv3mu = ksg;
}

void tfm_est_curve_equiv_alpha(est_slip_t *s)
{
    s->r = est_signed(tfm_est_atan_q16(s->r), (uint32_t)(s->tan_alpha < 0)); /* alpha_e, Q16.16 */
}

void tfm_est_curve_shares(const tfm_est_tables_t *set, const est_wheel_work_t *wk, est_slip_t *s)
{
    /* the turning share at psi = 1: the set's SLIDE_TURN (EST_SLT, Q16.16,
     * held within [0, EST_SLIDE_TURN_MAX]) or the default; the branch
     * depends on the blob only */
    int32_t turn = EST_SLIDE_TURN_Q16;
    if (set->opt_data[3] != NULL) {
        turn = est_clamp(wk->raw[EST_SLT], 0, EST_SLIDE_TURN_MAX_Q16);
    }
    /* psi = |K sigma| / (3 mu_peak) of the dominant direction (Q16.16, <= 2^20) */
    int32_t limx = est_sel((uint32_t)(s->kappa < 0), wk->lim_b, wk->lim_d);
    int32_t lim = est_sel((uint32_t)(est_abs(s->px) >= est_abs(s->py)), limx, wk->lim_l);
    int32_t psi = est_min(est_div_u((uint32_t)s->inv3mu, 3u * (uint32_t)lim, 20), 16 * EST_ONE_Q16);
    /* adhesion and sliding shares of the parabolic brush (Gim & Nikravesh
     * 1990, l = 1 - psi): wa = 3 psi l^2, ws = 1 - 3 l^2 + 2 l^3 (Q16.16) */
    int32_t l = est_max(EST_ONE_Q16 - psi, 0);
    int32_t l2 = est_mulu_q16(l, l);
    int32_t wa = est_mulu_q16(3 * est_min(psi, EST_ONE_Q16), l2);
    int32_t ws = EST_ONE_Q16 - (3 * l2) + (2 * est_mulu_q16(l2, l));
    /* the sliding zone's force turns from the adhesion direction to the
     * sliding direction over a part of the patch ~ 1 / psi (its tread
     * elements enter sliding deflected along K sigma): a share
     * min(turn / psi, EST_SLIDE_TURN_MAX) of the sliding part
     * (/ psi again beyond psi = 1) stays along K sigma */
    int32_t tw = est_min(est_div_u((uint32_t)turn, (uint32_t)est_max(psi, 1), 16),
                         EST_SLIDE_TURN_MAX_Q16);
    tw = est_div_u((uint32_t)tw, (uint32_t)est_max(psi, EST_ONE_Q16), 16);   /* beyond psi = 1: / psi^2 */
    int32_t wt = est_mulu_q16(tw, ws);
    wa += wt;
    ws -= wt;
    /* the direction v = wa u_a + ws u_s: u_a along K sigma ~ (px, py), u_s
     * along the sliding direction (kappa, tan alpha), against the sliding
     * velocity (Vsx, Vsy) ~ (-kappa, tan alpha) on the internal axes
     * (Coulomb friction, Pacejka 2012 sec. 3.2.3; as lut_gen's brush
     * elements, lg_friction_ellipse_slide).  Unit vectors Q16.16, |v| <= 2;
     * |(kappa, tan alpha)| < 2^27.1 (Q8.24) */
    int32_t h = tfm_est_hypot_q16(s->px, s->py);                     /* Q12.20 */
    int32_t hs = tfm_est_hypot_q16(s->kappa, s->tan_alpha);          /* Q8.24 */
    int32_t vx = est_mul_q16(wa, est_signed(est_div_u(est_uabs(s->px), (uint32_t)h, 16), (uint32_t)(s->px < 0))) +
                 est_mul_q16(ws, est_signed(est_div_u(est_uabs(s->kappa), (uint32_t)hs, 16), (uint32_t)(s->kappa < 0)));
    int32_t vy = est_mul_q16(wa, est_signed(est_div_u(est_uabs(s->py), (uint32_t)h, 16), (uint32_t)(s->py < 0))) +
                 est_mul_q16(ws, est_signed(est_div_u(est_uabs(s->tan_alpha), (uint32_t)hs, 16),
                                            (uint32_t)(s->tan_alpha < 0)));
    /* its unit vector u (Q16.16) into s->mu, s->r */
    uint32_t nv = (uint32_t)tfm_est_hypot_q16(vx, vy);
    s->mu = est_signed(est_div_u(est_uabs(vx), nv, 16), (uint32_t)(vx < 0));
    s->r = est_signed(est_div_u(est_uabs(vy), nv, 16), (uint32_t)(vy < 0));
}

void tfm_est_curve_combine(est_slip_t *s, est_force_t *f)
{
    /* |F|: the radius in the direction u (s->mu, s->r) of the ellipse with
     * semi-axes Fx0, Fy0 (the curves, Q8.24), Fx0 Fy0 / |(Fy0 ux, Fx0 uy)|
     * (= 1 / sqrt(ux^2 / Fx0^2 + uy^2 / Fy0^2); Bai, Guo & Lu 2013,
     * Fig. 9): at full sliding the anisotropic friction mu(theta) Fz of the
     * sliding direction theta (Fx0, Fy0 the friction limits there), in
     * adhesion |K sigma| (Fx0 = Fy0).  q = Fy0 / |(Fy0 ux, Fx0 uy)| (Q8.24)
     * saturates at 128 only where Fy0 > 128 Fx0; a saturated |F| stays
     * saturated */
    int32_t fx0 = est_abs(f->fx);
    int32_t fy0 = est_abs(est_sat64((int64_t)f->fy + ((int64_t)s->camber_py * 16)));
    int32_t he = tfm_est_hypot_q16(est_mulu_q16(fy0, est_abs(s->mu)), est_mulu_q16(fx0, est_abs(s->r)));
    int32_t fm = est_mulu(fx0, est_div_u((uint32_t)fy0, (uint32_t)he, 24), 24u);  /* |F|, Q8.24 */
    f->fx = est_mul(s->mu, fm, 16u);
    f->fy = est_sat64((int64_t)est_mul(s->r, fm, 16u) - ((int64_t)s->camber_py * 16));
    f->mz = est_mul_q16(f->mz, f->fy);                               /* trail fy, Q8.24 */
    s->mu = 0;
    s->r = 0;
    s->inv3mu = 0;
}
