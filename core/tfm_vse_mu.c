/**
 * @file tfm_vse_mu.c
 * @brief Road friction sample of one wheel from the calibration's mu-slip
 *        curve tables (tfm_vse.h, item 4), and the parse of those tables.
 *
 * The curve tables hold |Fx|/Fz = c(Fz, mu_road, |kappa|) at the tire's
 * nominal pressure (core/tfm_tables.h).  At a fixed load and slip, c grows
 * monotonically with mu_road (a brush contact with more friction keeps more
 * of its length in adhesion: Pacejka 2012, sec. 3.2), so the measured
 * force fixes mu_road: the sample is the mu at which c(Fz, mu, |kappa|) Fz
 * equals |Fx|, found by a bisection of exactly six steps over the mu
 * breakpoints (any axis of <= 64 points) and linear interpolation inside
 * the bracket; below the lowest breakpoint c is taken proportional to mu
 * (as the estimator's table model does), above the highest the sample is
 * clamped.  The weight S = dc/dmu of the bracket says how much the force
 * tells about mu at this slip: ~1 where the tire saturates, ~0 in the
 * linear range (the slip-slope regime of Gustafsson 1997, where c hardly
 * depends on mu).  The inflation pressure enters as the first-order factor
 * 1 + s (p - p_nom) on the curve, s = d ln(mu_peak)/dp per axle from
 * TFM_TABLE_MU_PEAK_BRAKE at the static load and mu 1 (central difference
 * over +-12 kPa), computed once at init.
 *
 * Cost: two prelookups, eight bilinear reads of one mu slice, two divisions.
 *
 * The step's parts: tfm_vse_mu_update (items (a) to (d) of tfm_vse.h item 4)
 * on the grids below, and tfm_vse_mu_gentle (item (e), the slip-slope cue of
 * gentle braking, Gustafsson 1997 / Mueller, Uchanski and Hedrick 2003) on
 * grids of the curve table at two road frictions, built by
 * tfm_vse_mu_cue_build in a background slice of their own.
 */
#include <stddef.h>
#include <string.h>

#include "tfm_fixp.h"
#include "tfm_tables.h"
#include "tfm_vse_priv.h"

#define MU_SEARCH_STEPS 6u /* 2^6 = TFM_AXIS_MAX_LENGTH */
#define SENS_MAX 65536     /* |sensitivities| held below 2^16 raw: 0.0039 / kPa, 2.4e-4 / N (bounds the step's products) */

/* The parts of one 3-D table over (load, mu, q2) the parse reads: a compact
 * view (52 B on the M4 against 108 B for the blob's table record and three
 * axis records), so the init path that the XCP page switch runs in the
 * background stays within its stack bound (Makefile, test-stack). */
typedef struct {
    const int16_t *data;   /* values, load slowest */
    uint32_t n_mu;         /* length of axis 1 */
    uint32_t n_q2;         /* length of axis 2 */
    uint32_t frac_bits;    /* Q format of the values */
    tfm_axis_t ax[3];      /* load, mu, q2; breakpoints point into the blob */
    uint32_t ax_frac[3];   /* Q format of each axis's breakpoints */
    int32_t mu_lo_q16;     /* the first and last mu breakpoints, Q16.16 */
    int32_t mu_hi_q16;
} vse_tab_t;

/* Axis `index` of the blob into ax / frac if it measures quantity q: 1 on
 * success, 0 otherwise (its own frame: the axis record and the table record
 * of table3 are never on the stack together). */
static uint32_t axis_into(const tfm_blob_t *blob, uint32_t index, uint32_t q, tfm_axis_t *ax, uint32_t *frac)
{
    uint32_t ok = 0u;
    tfm_blob_axis_t ba;
    if ((tfm_blob_axis(blob, index, &ba) == 0) && (ba.quantity == q)) {
        *ax = ba.axis;
        *frac = ba.frac_bits;
        ok = 1u;
    }
    return ok;
}

/* Table `id` over (load, mu, q2) with values of unit `unit`, in t; 0 on success. */
static int32_t table3(const tfm_blob_t *blob, uint32_t id, uint32_t q2, uint32_t unit, vse_tab_t *t)
{
    int32_t rc = -1;
    tfm_blob_table_t bt;
    if ((tfm_blob_find_table(blob, id, &bt) == 0) && (bt.dims == 3u) && (bt.unit == unit) &&
        (bt.frac_bits <= 15u)) {
        const uint32_t index[3] = {bt.axis_index[0], bt.axis_index[1], bt.axis_index[2]};
        t->data = bt.data;
        t->n_mu = bt.length[1];
        t->n_q2 = bt.length[2];
        t->frac_bits = bt.frac_bits;
        const uint32_t ok = axis_into(blob, index[0], (uint32_t)TFM_QTY_VERTICAL_LOAD, &t->ax[0], &t->ax_frac[0]) +
                            axis_into(blob, index[1], (uint32_t)TFM_QTY_ROAD_FRICTION, &t->ax[1], &t->ax_frac[1]) +
                            axis_into(blob, index[2], q2, &t->ax[2], &t->ax_frac[2]);
        if (ok == 3u) {
            t->mu_lo_q16 = tfm_convert_q(t->ax[1].breakpoints[0], t->ax_frac[1], 16u);
            t->mu_hi_q16 = tfm_convert_q(t->ax[1].breakpoints[t->ax[1].length - 1u], t->ax_frac[1], 16u);
            rc = 0;
        }
    }
    return rc;
}

/* A scalar table at (fz, mu 1, p) in its raw Q format. */
static int32_t scalar_at(const vse_tab_t *t, int32_t fz_q12, int32_t p_q16)
{
    tfm_prelookup_t pl = tfm_prelookup(&t->ax[0], tfm_convert_q(fz_q12, 12u, t->ax_frac[0]));
    tfm_prelookup_t pm = tfm_prelookup(&t->ax[1], tfm_convert_q(VSE_ONE_Q16, 16u, t->ax_frac[1]));
    tfm_prelookup_t pp = tfm_prelookup(&t->ax[2], tfm_convert_q(p_q16, 16u, t->ax_frac[2]));
    return tfm_interp3_s16(t->data, t->n_mu, t->n_q2, &pl, &pm, &pp);
}

/* A scalar table at (fz, mu, p) in Q16.16 with the load and pressure
 * prelookups pl, pp done by the caller (the grids hold fz and p fixed over
 * their mu loops), mu beyond the table's range extrapolated proportionally
 * to mu (peak friction and peak slip both grow about linearly with the road
 * friction: Pacejka 2012, sec. 3.2, brush model). */
static int32_t scalar_mu_pre(const vse_tab_t *t, const tfm_prelookup_t *pl, const tfm_prelookup_t *pp,
                             int32_t mu_q16)
{
    const uint32_t fr = t->ax_frac[1];
    const int32_t muc = tfm_clamp_s32(mu_q16, t->mu_lo_q16, t->mu_hi_q16);
    tfm_prelookup_t pm = tfm_prelookup(&t->ax[1], tfm_convert_q(muc, 16u, fr));
    const int32_t v = tfm_convert_q(tfm_interp3_s16(t->data, t->n_mu, t->n_q2, pl, &pm, pp),
                                    t->frac_bits, 16u);
    return tfm_div_q(tfm_mul_q(v, mu_q16, 16u), tfm_max_s32(muc, 1), 16u);
}

/* The load and pressure prelookups of table t at (fz, p). */
static void pre_load_p(const vse_tab_t *t, int32_t fz_q12, int32_t p_q16, tfm_prelookup_t *pl,
                       tfm_prelookup_t *pp)
{
    *pl = tfm_prelookup(&t->ax[0], tfm_convert_q(fz_q12, 12u, t->ax_frac[0]));
    *pp = tfm_prelookup(&t->ax[2], tfm_convert_q(p_q16, 16u, t->ax_frac[2]));
}

/* scalar_mu_pre at (fz, mu, p). */
static int32_t scalar_mu_q16(const vse_tab_t *t, int32_t fz_q12, int32_t mu_q16, int32_t p_q16)
{
    tfm_prelookup_t pl;
    tfm_prelookup_t pp;
    pre_load_p(t, fz_q12, p_q16, &pl, &pp);
    return scalar_mu_pre(t, &pl, &pp, mu_q16);
}

/* The curve table at |kappa| in Q16.16, the load and mu prelookups pl, pm
 * done by the caller (fixed over the grid's slip loop). */
static int32_t curve_pre(const vse_tab_t *t, const tfm_prelookup_t *pl, const tfm_prelookup_t *pm,
                         int32_t kappa_q16)
{
    tfm_prelookup_t ps = tfm_prelookup(&t->ax[2], tfm_convert_q(kappa_q16, 16u, t->ax_frac[2]));
    return tfm_convert_q(tfm_interp3_s16(t->data, t->n_mu, t->n_q2, pl, pm, &ps), t->frac_bits, 16u);
}

#define GRID_STEP_Q16 4096 /* 1/16 */
#define MU_REF_Q16 32768   /* the decline of the curve past its peak is taken at mu 0.5 */

/* The step's uniform grids (tfm_vse_mu_model_t), per axle at the static
 * load and the nominal pressure: the peak |Fx|/Fz P(mu) and its slip on the
 * mu grid, the inverse mu(P) on the |Fx|/Fz grid (piecewise linear between
 * the mu grid points: P is increasing), the curve's decline past the peak
 * on the |kappa| grid, and the load sensitivity of P. */
/* Out of line (GCC, clang): the grids' scratch (peak[], the prelookups) and
 * tfm_vse_mu_parse's three table views never on the stack all together, so
 * the calibration switch's background slice stays within its stack bound
 * (Makefile, test-stack). */
#if defined(__GNUC__)
#define VSE_MU_OUT_OF_LINE __attribute__((noinline))
#else
#define VSE_MU_OUT_OF_LINE
#endif

/* The prelookups of one load and pressure on the peak-mu (p) and the
 * peak-slip (s) tables. */
typedef struct {
    tfm_prelookup_t pl_p;
    tfm_prelookup_t pp_p;
    tfm_prelookup_t pl_s;
    tfm_prelookup_t pp_s;
} vse_grid_pre_t;

static void grid_pre(const vse_tab_t *tp, const vse_tab_t *ts, int32_t fz, int32_t p_nom_q16, vse_grid_pre_t *g)
{
    pre_load_p(tp, fz, p_nom_q16, &g->pl_p, &g->pp_p);
    pre_load_p(ts, fz, p_nom_q16, &g->pl_s, &g->pp_s);
}

/* Axle a's peak grids: peak mu and its slip over the road-friction grid, and
 * their inverse mu(P). */
VSE_MU_OUT_OF_LINE static void grid_peaks(tfm_vse_mu_model_t *m, const vse_tab_t *tp, const vse_tab_t *ts,
                                          uint32_t a, int32_t fz, int32_t p_nom_q16)
{
    int32_t peak[TFM_VSE_MU_GRID];
    m->fz_ref_q12[a] = fz;
    /* fz and p are fixed over the mu grid: their prelookups once (the
     * init's cost is that of a background slice of a calibration switch) */
    vse_grid_pre_t g;
    grid_pre(tp, ts, fz, p_nom_q16, &g);
    for (uint32_t i = 0u; i < TFM_VSE_MU_GRID; i++) {
        const int32_t mu = (int32_t)i * GRID_STEP_Q16;
        peak[i] = scalar_mu_pre(tp, &g.pl_p, &g.pp_p, mu);
        m->peak_q14[a][i] = (uint16_t)tfm_clamp_s32(peak[i] / 4, 0, 65535);
        const int32_t sp = scalar_mu_pre(ts, &g.pl_s, &g.pp_s, tfm_max_s32(mu, m->mu_lo_q16 / 4));
        m->slip_peak_q16[a][i] = (uint16_t)tfm_clamp_s32(sp, 0, 65535);
    }
    /* mu(P): P is increasing over the grid; for f beyond the last point
     * extrapolate on the last interval */
    for (uint32_t i = 0u; i < TFM_VSE_MU_GRID; i++) {
        const int32_t f = (int32_t)i * GRID_STEP_Q16;
        uint32_t j = 0u; /* the interval of f: the count of grid points below it (P increasing) */
        for (uint32_t jj = 1u; jj < (TFM_VSE_MU_GRID - 1u); jj++) {
            j += (peak[jj] < f) ? 1u : 0u;
        }
        const int32_t dp = tfm_max_s32(peak[j + 1u] - peak[j], 1);
        const int32_t mu = ((int32_t)j * GRID_STEP_Q16) +
                           tfm_div_q(tfm_mul_q(f - peak[j], GRID_STEP_Q16, 0u), dp, 0u);
        m->mu_of_peak_q14[a][i] = (uint16_t)tfm_clamp_s32(mu / 4, 0, 65535);
    }
}

/* Axle a's curve grids: the decline past the peak, the shape below it and the
 * peak's load sensitivity (the prelookups of fz and p again: the same values). */
VSE_MU_OUT_OF_LINE static void grid_curves(tfm_vse_mu_model_t *m, const vse_tab_t *tc, const vse_tab_t *tp,
                                           const vse_tab_t *ts, uint32_t a, int32_t fz, int32_t p_nom_q16)
{
    vse_grid_pre_t g;
    grid_pre(tp, ts, fz, p_nom_q16, &g);
    /* decline: P / c(max(|kappa|, kappa_peak)) at mu 0.5 */
    const int32_t p_ref = scalar_mu_pre(tp, &g.pl_p, &g.pp_p, MU_REF_Q16);
    const int32_t k_ref = scalar_mu_pre(ts, &g.pl_s, &g.pp_s, MU_REF_Q16);
    const tfm_prelookup_t pl_c = tfm_prelookup(&tc->ax[0], tfm_convert_q(fz, 12u, tc->ax_frac[0]));
    const tfm_prelookup_t pm_c = tfm_prelookup(&tc->ax[1], tfm_convert_q(MU_REF_Q16, 16u, tc->ax_frac[1]));
    for (uint32_t i = 0u; i < TFM_VSE_SLIP_GRID; i++) {
        const int32_t k = tfm_max_s32((int32_t)i * GRID_STEP_Q16, k_ref);
        const int32_t c = tfm_max_s32(curve_pre(tc, &pl_c, &pm_c, k), 1);
        const int32_t d = tfm_div_q(tfm_max_s32(p_ref, c), c, 14u);
        m->decline_q14[a][i] = (uint16_t)tfm_clamp_s32(d, 16384, 65535);
    }
    /* shape: c(|kappa| = u kappa_peak) / P at mu 0.5, u = i/8 (the
     * curves of other road frictions are taken similar to it: the same
     * shape over |kappa| / kappa_peak(mu), Pacejka 2012, sec. 3.2,
     * brush model, where both the peak and its slip scale with mu) */
    for (uint32_t i = 0u; i < TFM_VSE_SLIP_GRID; i++) {
        const int32_t k = tfm_mul_q(k_ref, (int32_t)i * 8192, 16u);
        const int32_t c = tfm_max_s32(curve_pre(tc, &pl_c, &pm_c, k), 0);
        m->shape_q14[a][i] = (uint16_t)tfm_clamp_s32(tfm_div_q(c, tfm_max_s32(p_ref, 1), 14u), 0, 65535);
    }
    /* d ln P / dFz at mu 1 (central difference over +-500 N) */
    const int32_t dfz = 500 * 4096;
    const int32_t p_hi = scalar_mu_q16(tp, tfm_sat_add_s32(fz, dfz), VSE_ONE_Q16, p_nom_q16);
    const int32_t p_lo = scalar_mu_q16(tp, tfm_sat_sub_s32(fz, dfz), VSE_ONE_Q16, p_nom_q16);
    const int32_t p_1 = tfm_max_s32(scalar_mu_pre(tp, &g.pl_p, &g.pp_p, VSE_ONE_Q16), 1);
    m->l_sens_q28[a] = tfm_clamp_s32(tfm_div_q(p_hi - p_lo, 1000 * p_1, 28u), -SENS_MAX, SENS_MAX);
}

static void build_grids(tfm_vse_mu_model_t *m, const vse_tab_t *tc, const vse_tab_t *tp,
                        const vse_tab_t *ts, const int32_t fz_static_q12[2], int32_t p_nom_q16)
{
    m->mu_lo_q16 = tfm_convert_q(m->mu_bp[0], m->mu_frac, 16u);
    m->mu_hi_q16 = tfm_convert_q(m->mu_bp[m->n_mu - 1u], m->mu_frac, 16u);
    for (uint32_t a = 0u; a < 2u; a++) {
        grid_peaks(m, tp, ts, a, fz_static_q12[a], p_nom_q16);
        grid_curves(m, tc, tp, ts, a, fz_static_q12[a], p_nom_q16);
    }
}

tfm_vse_status_t tfm_vse_mu_parse(tfm_vse_mu_model_t *m, const tfm_blob_t *blob,
                                  const int32_t fz_static_q12[2], int32_t tire_kpa_nom_q16,
                                  int32_t radius_q28[2], int32_t dr_dfz_q28[2])
{
    tfm_vse_status_t st = TFM_VSE_ERR_TABLE;
    vse_tab_t tb = {0}; /* braking curve */
    vse_tab_t tp = {0}; /* braking peak mu */
    vse_tab_t tx = {0}; /* in turn: the driving curve, the rolling radius, the braking peak slip */
    (void)memset(m, 0, sizeof *m);
    uint32_t ok = 0u;
    if ((table3(blob, (uint32_t)TFM_TABLE_MUX_BRAKE_CURVE, (uint32_t)TFM_QTY_SLIP_RATIO,
                (uint32_t)TFM_UNIT_NONE, &tb) == 0) &&
        (table3(blob, (uint32_t)TFM_TABLE_MUX_DRIVE_CURVE, (uint32_t)TFM_QTY_SLIP_RATIO,
                (uint32_t)TFM_UNIT_NONE, &tx) == 0) &&
        (table3(blob, (uint32_t)TFM_TABLE_MU_PEAK_BRAKE, (uint32_t)TFM_QTY_PRESSURE,
                (uint32_t)TFM_UNIT_NONE, &tp) == 0)) {
        ok = 1u;
    }
    /* the two curves on the same grid (the same axes of the blob) */
    for (uint32_t k = 0u; k < 3u; k++) {
        if ((tb.ax[k].breakpoints != tx.ax[k].breakpoints) || (tb.ax[k].length != tx.ax[k].length)) {
            ok = 0u;
        }
    }
    if ((ok != 0u) && (tb.frac_bits == tx.frac_bits) && (tb.ax_frac[0] <= 24u) && (tb.ax_frac[1] <= 23u) &&
        (tb.ax_frac[2] <= 30u) && (tb.ax[1].length >= 2u) && (tb.ax[2].length >= 2u)) {
        m->curve[0] = tb.data;
        m->curve[1] = tx.data;
        m->load = tb.ax[0];
        m->slip = tb.ax[2];
        m->mu_bp = tb.ax[1].breakpoints;
        m->n_mu = tb.ax[1].length;
        m->n_slip = tb.ax[2].length;
        m->load_shift = (int32_t)tb.ax_frac[0] - 12;
        m->slip_shift = (int32_t)tb.ax_frac[2] - 16;
        m->mu_frac = tb.ax_frac[1];
        m->curve_shift = 16u - tb.frac_bits;
        if (table3(blob, (uint32_t)TFM_TABLE_ROLLING_RADIUS, (uint32_t)TFM_QTY_PRESSURE,
                   (uint32_t)TFM_UNIT_METRE, &tx) == 0) {
            /* pressure sensitivity and rolling radius per axle at the static load */
            for (uint32_t a = 0u; a < 2u; a++) {
                const int32_t dp = 12 * VSE_ONE_Q16;
                int32_t hi = scalar_at(&tp, fz_static_q12[a], tfm_sat_add_s32(tire_kpa_nom_q16, dp));
                int32_t lo = scalar_at(&tp, fz_static_q12[a], tfm_sat_sub_s32(tire_kpa_nom_q16, dp));
                int32_t nom = scalar_at(&tp, fz_static_q12[a], tire_kpa_nom_q16);
                m->p_sens_q24[a] = tfm_clamp_s32(tfm_div_q(hi - lo, 24 * tfm_max_s32(nom, 1), 24u), -SENS_MAX, SENS_MAX);
                const int32_t sh = 28 - (int32_t)tx.frac_bits;
                const int32_t dfz = 500 * 4096;
                radius_q28[a] = tfm_sat_shift_s32(scalar_at(&tx, fz_static_q12[a], tire_kpa_nom_q16), sh);
                int32_t r_hi = tfm_sat_shift_s32(scalar_at(&tx, tfm_sat_add_s32(fz_static_q12[a], dfz), tire_kpa_nom_q16), sh);
                int32_t r_lo = tfm_sat_shift_s32(scalar_at(&tx, tfm_sat_sub_s32(fz_static_q12[a], dfz), tire_kpa_nom_q16), sh);
                dr_dfz_q28[a] = tfm_div_q(tfm_sat_sub_s32(r_hi, r_lo), 1000, 0u); /* m per N, Q4.28 */
            }
            if (table3(blob, (uint32_t)TFM_TABLE_SLIP_PEAK_BRAKE, (uint32_t)TFM_QTY_PRESSURE,
                       (uint32_t)TFM_UNIT_NONE, &tx) == 0) {
                build_grids(m, &tb, &tp, &tx, fz_static_q12, tire_kpa_nom_q16);
                st = TFM_VSE_OK;
            }
        }
    }
    if (st != TFM_VSE_OK) {
        (void)memset(m, 0, sizeof *m);
    }
    return st;
}

/* The curve table's bilinear read at mu breakpoint j: corners of the load
 * and slip cells (fractions fl, fs, UQ0.16), the value in Q16.16 (exact
 * bilinear interpolation rounded once, ties up). */
typedef struct {
    const int16_t *data;  /* corner (load, mu 0, slip) of the cell */
    uint32_t n_s;         /* slip stride */
    uint32_t n_ls;        /* load stride: n_mu n_s */
    int64_t fl;           /* load fraction, 0..65536 */
    int64_t fs;           /* slip fraction, 0..65536 */
    uint32_t rsh;         /* 32 - curve_shift: value 2^32 raw -> Q16.16 */
} mu_cell_t;

static int32_t curve_at(const mu_cell_t *c, uint32_t j)
{
    const int16_t *p = &c->data[j * c->n_s];
    const int16_t *q = &p[c->n_ls];
    const int64_t one = VSE_ONE_Q16;
    const int64_t p0 = p[0];
    const int64_t p1 = p[1];
    const int64_t q0 = q[0];
    const int64_t q1 = q[1];
    const int64_t a = (p0 * (one - c->fs)) + (p1 * c->fs);
    const int64_t b = (q0 * (one - c->fs)) + (q1 * c->fs);
    const int64_t v = (a * (one - c->fl)) + (b * c->fl);
    return tfm_sat_s32(tfm_rshift_round_s64(v, c->rsh));
}

/* The friction sample of the tools (tfm_vse.h): the inversion of the full
 * curve table at (load, slip), off the step path. */
int32_t tfm_vse_mu_sample(const tfm_vse_mu_model_t *m, int32_t fx_q12, int32_t fz_q12,
                          int32_t kappa_q16, int32_t tire_kpa_q16, int32_t tire_kpa_nom_q16,
                          uint32_t axle, int32_t *weight_q16, uint32_t *flags)
{
    const uint32_t n = m->n_mu;
    const uint32_t drive = vse_gt(kappa_q16, 0);
    const int32_t fz = tfm_max_s32(fz_q12, 0);
    /* |Fx| referred to the nominal pressure: / (1 + s (p - p_nom)) to first order */
    int32_t corr = VSE_ONE_Q16 - tfm_mul_q(m->p_sens_q24[axle & 1u], tfm_sat_sub_s32(tire_kpa_q16, tire_kpa_nom_q16), 24u);
    corr = tfm_clamp_s32(corr, VSE_ONE_Q16 / 2, (3 * VSE_ONE_Q16) / 2);
    const int32_t afx = tfm_mul_q(tfm_sat_abs_s32(fx_q12), corr, 16u);

    tfm_prelookup_t pl = tfm_prelookup(&m->load, tfm_sat_shift_s32(fz, m->load_shift));
    tfm_prelookup_t ps = tfm_prelookup(&m->slip, tfm_sat_shift_s32(tfm_sat_abs_s32(kappa_q16), m->slip_shift));
    mu_cell_t c;
    c.n_s = m->n_slip;
    c.n_ls = n * m->n_slip;
    c.data = &m->curve[drive][(pl.index * c.n_ls) + ps.index];
    c.fl = (int64_t)pl.fraction;
    c.fs = (int64_t)ps.fraction;
    c.rsh = 32u - m->curve_shift;

    /* largest j with c_j Fz < |Fx| (0 if none): six fixed bisection steps */
    uint32_t pos = 0u;
    for (uint32_t k = 0u; k < MU_SEARCH_STEPS; k++) {
        const uint32_t cand = pos + (32u >> k);
        const uint32_t idx = (cand < n) ? cand : (n - 1u);
        const int32_t d = tfm_sat_sub_s32(tfm_mul_q(curve_at(&c, idx), fz, 16u), afx);
        pos = ((cand < n) && (d < 0)) ? cand : pos;
    }
    const uint32_t hi = vse_umin(pos + 1u, n - 1u);
    const uint32_t lo = hi - 1u;
    const int32_t c_lo = curve_at(&c, lo);
    const int32_t c_hi = curve_at(&c, hi);
    const uint32_t below = (vse_nz(pos) ^ 1u) & vse_gt(tfm_mul_q(c_lo, fz, 16u), afx);
    const uint32_t above = vse_nz(pos ^ (n - 1u)) ^ 1u;
    const int32_t ca = vse_sel(below, 0, c_lo);
    const int32_t cb = vse_sel(below, c_lo, c_hi);
    const int32_t mua = vse_sel(below, 0, m->mu_bp[lo]);
    const int32_t mub = vse_sel(below, m->mu_bp[lo], m->mu_bp[hi]);
    /* 1 / the mu interval [mua, mub] (0..mu_0 below the table), UQ8.8, saturated */
    const int32_t inv = tfm_clamp_s32(tfm_div_q(1, mub - mua, m->mu_frac + 8u), 0, 65535);

    const int32_t num = tfm_sat_sub_s32(afx, tfm_mul_q(ca, fz, 16u));
    const int32_t den = tfm_mul_q(tfm_sat_sub_s32(cb, ca), fz, 16u);
    const int32_t f = tfm_clamp_s32(tfm_div_q(num, tfm_max_s32(den, 1), 16u), 0, VSE_ONE_Q16);
    const int32_t mu_raw = tfm_sat_add_s32(mua, tfm_mul_q(tfm_sat_sub_s32(mub, mua), f, 16u));
    const int32_t sw = tfm_mul_q(tfm_sat_sub_s32(cb, ca), inv, 8u);   /* dc/dmu, Q16.16 */
    *weight_q16 = tfm_clamp_s32(sw, 0, VSE_ONE_Q16);
    *flags = (above * (uint32_t)TFM_VSE_W_MU_ABOVE) | (below * (uint32_t)TFM_VSE_W_MU_BELOW);
    return tfm_sat_shift_s32(mu_raw, 16 - (int32_t)m->mu_frac);
}

/* ---- the friction update of the step (item 4 of tfm_vse.h) --------------- */

#define MU_MIN_Q16     3277        /* mu_hat held within 0.05 .. 2 */
#define MU_MAX_Q16     (2 * VSE_ONE_Q16)
#define PAST_ABS_Q16   655         /* past the peak: |kappa| > 1.25 kappa_peak + 1 % */
#define FZ_FLOOR_N     500u
#define CONF_LB_Q16    32768       /* a lower bound alone raises the confidence to 0.5 at most */
#define RISE_Q16       131         /* slip rise of the unstable cue: 0.2 % per update */
#define KPK_MIN_Q16    655         /* peak slip held >= 1 % in the shape's argument */
#define U_MAX_Q16      131071u     /* the shape grid's end: two peak slips (2^17 - 1) */
#define U_INFO_Q16     16384       /* the bound is used from a quarter of the peak slip on */

/*
 * One wheel's update, every TFM_VSE_SLOTS steps (tfm_vse.h item 4):
 *   f     = |Fx| / Fz / (1 + s_p (p - p_nom) + s_l (Fz - Fz_static))   (referred to the grids)
 *   f_lb  = (|Fx| - e) / Fz ...  e the error bound of the torque balance
 *   mu_lb = mu(P = f_lb): the force cannot exceed the friction, so the road
 *           friction is at least the one whose peak is f_lb (always applied:
 *           mu_hat = max(mu_hat, mu_lb));
 *   kappa_peak = the peak slip of the curve for the candidate mu_hat;
 *   a saturated sample (|kappa| > 1.25 kappa_peak + 1 %, the force reliable:
 *           2 e <= |Fx|) is the classic ABS friction estimate, the force level
 *           past the peak (Burckhardt 1993, ch. 5: the force the wheel
 *           carries when its deceleration shows the peak passed); its road
 *           friction mu_s = mu(P = f D(|kappa|)) with D the curve's decline
 *           past the peak (peak / curve); mu_hat moves half way to it, at
 *           once if mu_s < mu_hat / 2 (a large force deficit past the peak:
 *           the fast cue of a low-friction surface);
 *   near the peak (|kappa| >= 7/8 kappa_peak) a reliable sample above mu_hat
 *           raises it the same way; in the linear range (below) the curve
 *           does not depend on mu and the sample never lowers mu_hat.
 *   confidence: + (1 - c) / 4 on a sample, toward 0.5 when only the lower
 *   bound raised mu_hat (by > 1/32), else - c / 512 (time constant 512
 *   updates = TFM_VSE_CONF_DECAY_MS).
 * Two multiplies per grid lookup, one hardware division (1 / Fz); no loop.
 */
uint32_t tfm_vse_mu_update(const tfm_vse_mu_model_t *m, const tfm_vse_config_t *cfg,
                           const vse_mu_in_t *in, int32_t *mu_q16, int32_t *conf_q16)
{
    const uint32_t a = in->axle & 1u;
    const int32_t mu = *mu_q16;
    const int32_t conf = *conf_q16;
    const int32_t fz = vse_clamp(in->fz_q12, (int32_t)(FZ_FLOOR_N << 12), TFM_VSE_FZ_MAX_Q12);
    /* referral to the grids' pressure and load, first order (|corr - 1| <= 1/2) */
    const int32_t dp = in->tire_kpa_q16 - cfg->tire_kpa_nom_q16;            /* |dp| < 2^26, |s_p| <= 2^16: < 2^19 */
    const int32_t dl = fz - m->fz_ref_q12[a];                               /* |dl| < 2^27, |s_l| <= 2^16: < 2^20 */
    int32_t corr = VSE_ONE_Q16 - vse_mulr(m->p_sens_q24[a], dp, 24u) - vse_mulr(m->l_sens_q28[a], dl, 24u);
    corr = vse_clamp(corr, VSE_ONE_Q16 / 2, (3 * VSE_ONE_Q16) / 2);
    /* |Fx| (<= 2 Fz) and its lower bound, then / Fz by one reciprocal */
    const int32_t afx = vse_min(vse_abs(vse_max(in->fx_q12, -INT32_MAX)), 2 * fz);
    const int32_t err = vse_clamp(in->err_q12, 0, 2 * fz);
    const int32_t afx_lb = vse_max(afx - err, 0);
    const uint32_t inv_fz = 0xFFFFFFFFu / ((uint32_t)fz >> 12);             /* 2^32 / Fz[N], < 2^24 */
    const int32_t inv_c = vse_mulr((int32_t)(inv_fz >> 4), corr, 16u);      /* 2^28 / Fz corrected, < 2^21 */
    const int32_t f = vse_mulr(afx, inv_c, 24u);                            /* Q16.16, <= 3 */
    const int32_t f_lb = vse_mulr(afx_lb, inv_c, 24u);
    const int32_t ak = vse_min(vse_abs(vse_max(in->kappa_q16, -INT32_MAX)), VSE_ONE_Q16);
    const int32_t kpk = vse_grid(m->slip_peak_q16[a], TFM_VSE_MU_GRID, mu, 12u);
    const int32_t dinv = vse_grid(m->decline_q14[a], TFM_VSE_SLIP_GRID, ak, 12u);
    const int32_t f_s = vse_mulr(f, dinv, 14u);                             /* <= 12 */
    const int32_t mu_s = vse_grid(m->mu_of_peak_q14[a], TFM_VSE_MU_GRID, f_s, 12u) * 4;
    const int32_t mu_lb = vse_grid(m->mu_of_peak_q14[a], TFM_VSE_MU_GRID, f_lb, 12u) * 4;

    const uint32_t gate = in->gate & 1u;
    /* ranges of the vse_*r comparisons: forces 0..2^29 (2 Fz), slips 0..2^17, mu 0..2^18, |t2|, |jw| <= 2^29 (3 |jw| < 2^31) */
    const uint32_t rel = gate & vse_ler(vse_min(err, INT32_MAX / 2) * 2, afx);
    const uint32_t past = vse_gtr(ak, kpk + (kpk / 4) + PAST_ABS_Q16);
    const uint32_t near = vse_ger(ak, kpk - (kpk / 8));
    /* the wheel runs into the unstable side of the curve: its slip grows
     * (by > 0.2 % in 4 ms, beyond half the peak slip) while the inertia term
     * takes more than a third of the net torque, of the same sign (a braked
     * wheel decelerating, a driven one spinning up): the force has passed
     * its peak (the ABS's -a threshold in the build phase) */
    const int32_t akp = vse_min(vse_abs(vse_max(in->kappa_prev_q16, -INT32_MAX)), VSE_ONE_Q16);
    const int32_t t2 = vse_clamp(in->t2_q12, -(INT32_MAX / 4), INT32_MAX / 4);
    const int32_t jw = vse_clamp(in->jw_q12, -(INT32_MAX / 4), INT32_MAX / 4);
    const uint32_t same_sign = (vse_ltr(t2, 0) & vse_ltr(jw, 0)) | (vse_gtr(t2, 0) & vse_gtr(jw, 0));
    const uint32_t unstable = same_sign & vse_gtr(ak, kpk / 2) & vse_gtr(ak, akp + RISE_Q16) &
                              vse_gtr(3 * vse_abs(jw), vse_abs(t2));
    const uint32_t sat = rel & (past | unstable);
    const uint32_t up = rel & near & vse_gtr(mu_s, mu);
    const uint32_t use = sat | up;
    const uint32_t fast = sat & vse_ltr(2 * mu_s, mu);
    int32_t mu1 = vse_sel(use, mu + ((mu_s - mu) / 2), mu);
    mu1 = vse_sel(fast, mu_s, mu1);

    /* the upper bound on the stable side: the curve of mu_hat at the lowest
     * slip the wheel may have, c(mu_hat, |kappa| - e_k) = P(mu_hat) g(u_lo),
     * against the highest force it may carry, f_ub = (|Fx| + e) / Fz; the
     * road friction is at most mu_hat f_ub / c (the curve grows with mu with
     * an exponent <= 1: a brush contact's force is mu Fz times a function of
     * kappa / mu, Pacejka 2012, sec. 3.2), so mu_hat may fall to that bound
     * and never below the truth while the errors are within their bounds.
     * g is taken at the lower end of the slip interval and, past the peak,
     * at the upper end too (min of the two: g rises to the peak, then
     * declines).  Informative from a quarter of the peak slip on (below,
     * the curve does not depend on mu: the bound is >= mu_hat) */
    const int32_t kerr = vse_clamp(in->kerr_q16, 0, VSE_ONE_Q16 / 4);
    const int32_t kpk_c = vse_max(kpk, KPK_MIN_Q16);
    const uint32_t k_lo = (uint32_t)vse_max(ak - kerr, 0);                  /* <= 1, Q16 */
    const int32_t k_hi_s = ak + kerr;                                       /* <= 1.25 */
    const uint32_t k_hi = (uint32_t)k_hi_s;
    const int32_t u_lo = (int32_t)vse_umin(((k_lo << 15) / (uint32_t)kpk_c) * 2u, U_MAX_Q16);
    const int32_t u_hi = (int32_t)vse_umin(((k_hi << 15) / (uint32_t)kpk_c) * 2u, U_MAX_Q16);
    const int32_t g = vse_min(vse_grid(m->shape_q14[a], TFM_VSE_SLIP_GRID, u_lo, 13u),
                              vse_grid(m->shape_q14[a], TFM_VSE_SLIP_GRID, u_hi, 13u));  /* Q14 */
    const int32_t pk = vse_grid(m->peak_q14[a], TFM_VSE_MU_GRID, mu, 12u);            /* Q14, <= 4 */
    const int32_t c_hat = vse_max(vse_mulr(pk, g, 12u), 1);                            /* Q16, < 2^19 */
    const int32_t f_ub = vse_min(vse_mulr(vse_min(afx + err, 4 * fz), inv_c, 24u), c_hat); /* Q16 */
    const uint32_t ratio = ((uint32_t)f_ub << 12) / (uint32_t)c_hat;                   /* Q12, <= 1 */
    const int32_t mu_ub = vse_mulr(mu, (int32_t)ratio, 12u);
    const uint32_t ub = rel & in->ub_gate & vse_ger(u_lo, U_INFO_Q16) & vse_ltr(mu_ub, mu - (VSE_ONE_Q16 / 64));
    const int32_t mu_ub1 = vse_sel(vse_ltr(2 * mu_ub, mu), mu_ub, mu + ((mu_ub - mu) / 2));
    mu1 = vse_sel(ub, vse_min(mu1, mu_ub1), mu1);

    const int32_t lb = vse_sel(gate, mu_lb, 0);
    const uint32_t lb_up = vse_gtr(lb, mu1 + (VSE_ONE_Q16 / 32));
    const int32_t mu2 = vse_clamp(vse_max(mu1, lb), MU_MIN_Q16, MU_MAX_Q16);
    const int32_t c_use = conf + ((VSE_ONE_Q16 - conf) / 4);
    const int32_t c_lb = vse_max(conf, conf + ((CONF_LB_Q16 - conf) / 4));
    const int32_t c_dec = conf - ((conf + 511) / 512);
    /* a bound whose interval [mu_lb, mu_ub] is narrow (within a quarter of
     * mu_ub) counts as a sample, a wider one as a bound (toward 0.5) */
    const uint32_t narrow = vse_ler(4 * (mu_ub - vse_min(mu_lb, mu_ub)), mu_ub);
    const uint32_t ub_use = ub & narrow;
    const int32_t c1 = vse_sel(use | ub_use, c_use, vse_sel(lb_up | ub, c_lb, c_dec));
    *mu_q16 = mu2;
    *conf_q16 = vse_clamp(c1, 0, VSE_ONE_Q16);
    const uint32_t upd = use | ub | (gate & lb_up);
    return (upd * (uint32_t)TFM_VSE_W_MU_UPDATED) |
           ((upd & vse_gtr(mu_s, m->mu_hi_q16)) * (uint32_t)TFM_VSE_W_MU_ABOVE) |
           ((upd & vse_ltr(mu_s, m->mu_lo_q16)) * (uint32_t)TFM_VSE_W_MU_BELOW);
}

/* ---- the gentle-braking cue's grids (tfm_vse_mu_cue_build) -------------- */

/* The mu node nearest target (Q16.16): its index into m->mu_bp. */
static uint32_t nearest_mu_node(const tfm_vse_mu_model_t *m, int32_t target_q16)
{
    uint32_t best = 0u;
    int32_t d_best = INT32_MAX;
    for (uint32_t j = 0u; j < m->n_mu; j++) {
        const int32_t d = tfm_sat_abs_s32(tfm_sat_sub_s32(tfm_convert_q(m->mu_bp[j], m->mu_frac, 16u), target_q16));
        if (d < d_best) {
            d_best = d;
            best = j;
        }
    }
    return best;
}

/* Axle a's curves of the gentle-braking cue (tfm_vse_mu_model_t.cue_c0_q14,
 * cue_c1_q14) from the braking curve table the model holds, at the mu nodes
 * jm[2], the static load fz (N, Q20.12), referred to the mean static load
 * fz_mean_n (N).  At a mu node (no interpolation over mu) the table is
 * bilinear in load and slip, so the curve at the static load and its load
 * slope come from the two load nodes L, L + 1 of the interval holding fz,
 * each read at the slip:
 *   c(fz)          = v_L + (v_L+1 - v_L) f        (f the load fraction),
 *   d(c Fz) / dFz  = c(fz) + fz (v_L+1 - v_L) / (Fz_L+1 - Fz_L)
 * (exact for the bilinear table inside the interval).  Two 1-D reads per
 * grid value, a slip prelookup per grid point, three tfm_div_q per axle. */
VSE_MU_OUT_OF_LINE static void grid_cue(tfm_vse_mu_model_t *m, uint32_t a, const uint32_t jm[2], int32_t fz_mean_n)
{
    const int32_t fz = m->fz_ref_q12[a];
    const uint32_t fz_u = (uint32_t)fz;                                      /* the static load, >= 0 */
    const uint32_t fz_n_u = fz_u >> 12;
    const int32_t fz_n = (int32_t)fz_n_u;
    const tfm_axis_t *al = &m->load;
    const int32_t load_frac_s = m->load_shift + 12;                          /* the axis's frac bits, 0 .. 24 */
    const int32_t slip_frac_s = m->slip_shift + 16;                          /* 0 .. 30 */
    const uint32_t load_frac = (uint32_t)load_frac_s;
    const uint32_t slip_frac = (uint32_t)slip_frac_s;
    const uint32_t curve_frac = 16u - m->curve_shift;                        /* the curve values' frac bits */
    const int32_t fz_raw = tfm_clamp_s32(tfm_convert_q(fz, 12u, load_frac), al->breakpoints[0],
                                         al->breakpoints[al->length - 1u]);
    const tfm_prelookup_t pl = tfm_prelookup(al, fz_raw);
    const int32_t fl = (int32_t)pl.fraction;                                 /* UQ0.16, 0 .. 65536 */
    const int32_t span = tfm_max_s32(al->breakpoints[pl.index + 1u] - al->breakpoints[pl.index], 1);
    /* Q16.16 factors: Fz / Fz_mean (c0), 1024 N / Fz_mean and fz / span of it (c1) */
    const int32_t k0 = tfm_div_q(fz_n, fz_mean_n, 16u);
    const int32_t ka = tfm_div_q(1024, fz_mean_n, 16u);
    const int32_t kb = tfm_mul_q(tfm_div_q(fz_raw, span, 16u), ka, 16u);
    const uint32_t plane = m->n_mu * m->n_slip;                              /* one load node's values */
    for (uint32_t i = 0u; i < TFM_VSE_CUE_GRID; i++) {
        const tfm_prelookup_t ps = tfm_prelookup(&m->slip, tfm_convert_q((int32_t)i * 256, 16u, slip_frac));
        for (uint32_t k = 0u; k < 2u; k++) {
            const int16_t *row = &m->curve[0][((pl.index * m->n_mu) + jm[k]) * m->n_slip];
            const int32_t v0 = tfm_interp1_s16(row, &ps);                    /* the curve's Q format */
            const int32_t dv = tfm_interp1_s16(&row[plane], &ps) - v0;
            const int32_t c = v0 + tfm_mul_q(dv, fl, 16u);
            const int32_t c0 = tfm_mul_q(c, k0, 16u);
            const int32_t c1 = tfm_mul_q(c, ka, 16u) + tfm_mul_q(dv, kb, 16u);
            m->cue_c0_q14[a][k][i] = (uint16_t)tfm_clamp_s32(tfm_convert_q(c0, curve_frac, 14u), 0, 65535);
            m->cue_c1_q14[a][k][i] = (uint16_t)tfm_clamp_s32(tfm_convert_q(c1, curve_frac, 14u), 0, 65535);
        }
    }
}

void tfm_vse_mu_cue_build(tfm_vse_mu_model_t *m)
{
    /* the road frictions of the cue: the mu nodes nearest 0.6 and 1.0 (the
     * wet and dry roads of Mueller, Uchanski and Hedrick 2003) */
    const uint32_t jm[2] = {nearest_mu_node(m, 39322), nearest_mu_node(m, VSE_ONE_Q16)};
    const uint32_t fz_sum = (uint32_t)m->fz_ref_q12[0] + (uint32_t)m->fz_ref_q12[1];   /* static loads, >= 0 */
    const uint32_t fz_mean_u = fz_sum >> 13;
    const int32_t fz_mean_n = tfm_max_s32((int32_t)fz_mean_u, 1);
    for (uint32_t k = 0u; k < 2u; k++) {
        m->cue_mu_q16[k] = tfm_convert_q(m->mu_bp[jm[k]], m->mu_frac, 16u);
    }
    for (uint32_t a = 0u; a < 2u; a++) {
        grid_cue(m, a, jm, fz_mean_n);
    }
    m->cue_ready = 1u;
}

/* ---- the gentle-braking cue (item 4 (e) of tfm_vse.h) -------------------- */

#define CUE_FROM_STEPS  100u     /* the window after free rolling: from 100 ms (force and slip settled) ... */
#define CUE_TO_STEPS    600u     /* ... to 600 ms (the reference extrapolates ax meanwhile: its drift stays small,
                                    and the speed, so the coast-down, changes little) */
#define CUE_F_MIN_Q16   9830     /* vehicle |Fx|/Fz 0.15 .. */
#define CUE_F_MAX_Q16   29491    /* .. 0.45: gentle braking (<= 3.9 m/s^2 = 0.40 g, Mueller et al. 2003, with
                                    room for the force's noise) */
#define CUE_DK_MIN_Q16  131      /* the wheel's slip below its offset 0.2 % .. */
#define CUE_DK_MAX_Q16  2621     /* .. 4 % (the stable side of every road but ice) */
#define CUE_N_MIN       64u      /* samples (one per step, of the step's slot wheel: 64 ms) before the cue acts */
#define CUE_LEARN       200u     /* consecutive free-rolling steps before the offsets count as learnt
                                    (ax0: 12 time constants) */
#define CUE_SIDE_Q16    328      /* |dk - dk of the other wheel of the axle| <= 0.5 %: one road under the axle */
#define CUE_CONF_Q16    24576    /* 0.375: the confidence of this weak cue (below the 0.5 of a bound) */
#define CUE_SUM_SHIFT   9u       /* the sums (< 2^28: <= 501 samples of < 2^19) to < 2^19 before the ratio */
#define CUE_C_MAX_Q16   524287   /* 2^19 - 1: a sample of the curves held below 8 |Fx| / Fz_mean */
#define INV_G_Q16       6683     /* 1 / 9.80665 m/s^2, s^2/m, Q16.16 */
#define SINCE_SAT       60000u
#define CUE_DFZ_MAX_Q12 (8191 * 4096) /* the load's departure from the static one held within +-8191 N */
#define CUE_DEC_MAX_Q16 (16 * 65536)  /* decelerations held within +-16 m/s^2 */

/* 1 if x <= span as unsigned words (x = value - lo: lo <= value <= lo + span). */
static inline uint32_t in_range(uint32_t x, uint32_t span) { return (x <= span) ? 1u : 0u; }

/*
 * The slip-slope cue of low utilisation (Gustafsson 1997, Automatica 33(6):
 * the road is told by the slip a wheel needs for its force, kappa = f / k +
 * delta, the offset delta learnt where f ~ 0; the vehicle-level
 * classification of gentle braking of Mueller, Uchanski and Hedrick 2003,
 * ASME JDSMC 125(4)).  Below the peak the curves of two roads differ only a
 * little (at 3.5 m/s^2 the slip of mu 0.6 is ~8 % above that of mu 1 when
 * the slip stiffness does not depend on the road, as in the Magic Formula:
 * Pacejka 2012, sec. 4.3.2), so each measurement enters referred to free
 * rolling, where its error is learnt:
 *   f     = (b + (a0 - b) (v / v0)^2 - a) / g, a the accelerometer through
 *           the two filter stages, a0 its value learnt in free rolling at
 *           the reference speed v0 and b the estimator's learnt bias (the
 *           bias and the coast-down, taken as aerodynamic, cancel; no brake
 *           gain enters): sum |Fx| / sum Fz;
 *   dk_i  = delta_i - (kappa_i - d 2 tau / v), the slip of wheel i below its
 *           offset delta_i learnt in free rolling (radius and reference
 *           errors cancel), kappa_i taken at t - 2 tau against the reference
 *           at t (d = the deceleration ax_bias - a: the wheel was faster by
 *           d 2 tau then);
 *   c_L, c_H = the curve table at the wheel's load and dk_i for the road
 *           frictions mu_L ~ 0.6 and mu_H ~ 1.0 times the wheel's load over
 *           the mean static load (the sums then compare with sum |Fx| /
 *           sum Fz), from the grids tfm_vse_background built
 *           (model_t.cue_c0_q14: 0.39 % of
 *           slip apart; to first order in the load about the static one,
 *           cue_c1_q14).
 * From 100 to 600 ms after at least 200 ms of free rolling in a row, while 0.15 <=
 * f <= 0.45, 0.2 % <= dk_i <= 4 %, dk_i within 0.5 % of the other wheel of
 * its axle (one road under the car: not split friction) and the wheel's gate
 * open, the sums S_f, S_L, S_H of those values over the wheels' slots give
 * the cue
 *   mu_c = mu_H - (mu_H - mu_L) (S_H - S_f) / (S_H - S_L)
 * (linear in the curve between the two roads, held within mu_H - 2 (mu_H -
 * mu_L) .. mu_H + (mu_H - mu_L)); after 64 samples (64 ms) each slot moves its
 * wheel's mu_hat a quarter of the way to mu_c and its confidence an eighth
 * of the way to 0.375, while that confidence is at most 0.375 (a stronger
 * cue's estimate stays).  After the window mu_hat holds (the confidence
 * decays as item 4 says).  Four grid lookups, one hardware division; no
 * loop.  Its error: at 3.5 m/s^2 the two roads'
 * slips differ by ~0.15 %, so the cue rests on the slip offsets, the
 * filter-lag correction and the coast-down term; hence its low confidence
 * and that stronger cues (items (a) to (d)) override it.
 */
uint32_t tfm_vse_mu_gentle(tfm_vse_t *est, const tfm_vse_output_t *out)
{
    tfm_vse_gentle_t *g = &est->gentle;
    const tfm_vse_mu_model_t *m = &est->mu;
    const uint32_t w = est->tick & (TFM_VSE_SLOTS - 1u);
    const uint32_t a = w >> 1;
    tfm_vse_wheel_state_t *s = &est->w[w];
    const uint32_t free_roll = vse_nz(out->status & (uint32_t)TFM_VSE_V_FREE_ROLL);
    const int32_t a2 = est->a2_q16;                                          /* |.| <= 30 m/s^2 (< 2^21) */
    g->ax0_q16 += vse_sel(free_roll, vse_asr(a2 - g->ax0_q16, 4u), 0);
    g->inv_v0_q16 = vse_sel(free_roll, est->inv_v_q16, g->inv_v0_q16);
    /* consecutive free-rolling steps: counted on from the last step's if
     * that one rolled freely too (since 0), else from 1 */
    const uint32_t run = vse_usel(vse_nz(g->since), 1u, vse_umin(g->learnt + 1u, SINCE_SAT));
    g->learnt = vse_usel(free_roll, run, g->learnt);
    g->since = vse_usel(free_roll, 0u, vse_umin(g->since + 1u, SINCE_SAT));
    /* the free-rolling ax at this speed: the bias b plus the coast-down
     * learnt at v0 scaled by (v / v0)^2 (aerodynamic drag):
     * b + (a0 - b) (v / v0)^2 */
    const uint32_t r = (uint32_t)vse_clamp(vse_mulr(out->v_ref_q16, g->inv_v0_q16, 16u), 0, VSE_ONE_Q16 - 1);
    const int32_t r2 = (int32_t)(((r * r) + 32768u) >> 16);                 /* Q16, <= 1 (r^2 + 2^15 < 2^32) */
    const int32_t b = vse_clamp(est->ax_bias_q16, -CUE_DEC_MAX_Q16, CUE_DEC_MAX_Q16);
    const int32_t a0 = b + vse_mulr(g->ax0_q16 - b, r2, 16u);             /* |ax0|, |b| < 2^21 */
    const int32_t dec = vse_clamp(a0 - a2, -CUE_DEC_MAX_Q16, CUE_DEC_MAX_Q16); /* < 2^20 */
    const int32_t f = vse_asr(vse_asr(dec, 4u) * INV_G_Q16, 12u);           /* (a0 - a) / g, Q16: |product| < 2^29 */
    /* the slip at the reference's instant: d 2 tau / v, 2 tau = 2^(n+1) ms,
     * d = ax_bias - a the deceleration (>= 0) */
    const int32_t d = vse_clamp(est->ax_bias_q16 - a2, 0, CUE_DEC_MAX_Q16);
    const uint32_t two_tau_u = (1049u << est->cfg.filter_shift) >> 3u;   /* 2^(n+1) ms in s, Q16.16, <= 4196 */
    const int32_t two_tau = (int32_t)two_tau_u;
    const int32_t lag = vse_mulr(vse_asr(d, 5u) * two_tau, est->inv_v_q16, 27u);  /* d/32 2 tau < 2^28; inv_v <= 2^16 */
    const int32_t kc = s->kappa_f_q16 - lag;                                 /* kappa_f -1 .. 4 */
    g->kap0_q16[w] += vse_sel(free_roll, vse_asr(kc - g->kap0_q16[w], 3u), 0);
    const int32_t dk = g->kap0_q16[w] - kc;                                  /* braking > 0, |.| < 2^19 */
    const int32_t dk_other = g->dk_q16[w ^ 1u];
    g->dk_q16[w] = dk;
    const int32_t dkc = vse_clamp(dk, 0, CUE_DK_MAX_Q16);
    /* the wheel's |Fx| / Fz_mean on the two roads' curves at its slip and
     * load (first order in the load about the static one): the sums then
     * compare with f = sum |Fx| / sum Fz */
    const int32_t dfz = vse_asr(vse_clamp(s->fz_q12 - m->fz_ref_q12[a], -CUE_DFZ_MAX_Q12, CUE_DFZ_MAX_Q12), 12u); /* N */
    /* c0 4 < 2^18, c1 dfz / 2^8 < 2^16 2^13 / 2^8; each held below 2^19 */
    const int32_t c_lo = vse_clamp((vse_grid(m->cue_c0_q14[a][0], TFM_VSE_CUE_GRID, dkc, 8u) * 4) +
                                   vse_asr(vse_grid(m->cue_c1_q14[a][0], TFM_VSE_CUE_GRID, dkc, 8u) * dfz, 8u),
                                   0, CUE_C_MAX_Q16);
    const int32_t c_hi = vse_clamp((vse_grid(m->cue_c0_q14[a][1], TFM_VSE_CUE_GRID, dkc, 8u) * 4) +
                                   vse_asr(vse_grid(m->cue_c1_q14[a][1], TFM_VSE_CUE_GRID, dkc, 8u) * dfz, 8u),
                                   0, CUE_C_MAX_Q16);
    /* the ranges as one unsigned comparison each (x - lo <= hi - lo); steps
     * < 2^16, f < 2^19, slips < 2^19 */
    const uint32_t in_win = in_range(g->since - CUE_FROM_STEPS, CUE_TO_STEPS - CUE_FROM_STEPS) &
                            (in_range(g->learnt, CUE_LEARN - 1u) ^ 1u);
    const uint32_t take = in_win & (s->gate & m->cue_ready & 1u) &
                          in_range((uint32_t)f - (uint32_t)CUE_F_MIN_Q16, (uint32_t)CUE_F_MAX_Q16 - (uint32_t)CUE_F_MIN_Q16) &
                          in_range((uint32_t)dk - (uint32_t)CUE_DK_MIN_Q16, (uint32_t)CUE_DK_MAX_Q16 - (uint32_t)CUE_DK_MIN_Q16) &
                          in_range(((uint32_t)dk - (uint32_t)dk_other) + (uint32_t)CUE_SIDE_Q16, 2u * (uint32_t)CUE_SIDE_Q16);
    /* the sums: + the sample if taken, cleared in free rolling (masks) */
    const uint32_t m_take = 0u - take;
    const uint32_t m_keep = free_roll - 1u;
    const uint32_t sf = ((uint32_t)g->sum_f + ((uint32_t)f & m_take)) & m_keep;
    const uint32_t sl = ((uint32_t)g->sum_lo + ((uint32_t)c_lo & m_take)) & m_keep;
    const uint32_t sh = ((uint32_t)g->sum_hi + ((uint32_t)c_hi & m_take)) & m_keep;
    g->sum_f = (int32_t)sf;
    g->sum_lo = (int32_t)sl;
    g->sum_hi = (int32_t)sh;
    g->n = (g->n + take) & m_keep;
    /* mu_c = mu_H - (mu_H - mu_L) r, r = (S_H - S_f) / (S_H - S_L) within -1 .. 2 (Q10) */
    const int32_t den = vse_max(vse_asr(g->sum_hi - g->sum_lo, CUE_SUM_SHIFT), 1);   /* < 2^19 */
    const int32_t num = vse_clamp(vse_asr(g->sum_hi - g->sum_f, CUE_SUM_SHIFT), -den, 2 * den);
    const uint32_t den_u = (uint32_t)den;
    const uint32_t q = ((((uint32_t)num + den_u) << 10) + (den_u >> 1)) / den_u; /* (r + 1) Q10, 0 .. 3 * 1024, rounded */
    const int32_t mu_l = m->cue_mu_q16[0];
    const int32_t mu_h = m->cue_mu_q16[1];
    const int32_t mu_c = vse_clamp(mu_h - vse_asr((mu_h - mu_l) * ((int32_t)q - 1024), 10u), MU_MIN_Q16, MU_MAX_Q16); /* < 2^18 2^11 */
    const int32_t conf = s->mu_conf_q16;
    const uint32_t act = take & vse_ger((int32_t)g->n, (int32_t)CUE_N_MIN) & vse_gtr(den, 1) & vse_ler(conf, CUE_CONF_Q16);
    const int32_t mu = s->mu_hat_q16;
    s->mu_hat_q16 = vse_sel(act, mu + vse_asr(mu_c - mu, 2u), mu);
    s->mu_conf_q16 = vse_sel(act, conf + vse_asr(CUE_CONF_Q16 - conf, 3u), conf);
    return vse_usel(act, (uint32_t)TFM_VSE_W_MU_UPDATED, 0u);
}
