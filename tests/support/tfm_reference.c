/**
 * @file tfm_reference.c
 * @brief Double-precision reference of core/tfm_estimator (see the header).
 *        Same equations as the core, written as directly as possible:
 *   kappa = (Omega re - Vx) / D(Vx), tan(alpha) = Vy / D(Vx)   (ISO 8855)
 *   D = |Vx| (|Vx| >= v_low), (Vx^2 + v_low^2) / (2 v_low) below
 *   Dugoff 1970: lambda = mu (1 + kappa) / (2 sqrt(px^2 + py^2)), f = (2 - l) l | 1
 *   Gim 1990 brush: |F| = mu Fz (1 - l_n^3) along (Cx sx, Cy sy)
 *   Mz = t0 py l_n^3 / (1 + kappa) Fz (brush, Pacejka 2012 sec. 3.2)
 *   friction ellipse: radial scaling by 1 / e when e > 1.
 *   TFM_EST_COMBINE_BRUSH (default): adhesion part along K sigma, sliding part
 *   along the slip vector d = (kappa, tan alpha) (Pacejka 2012 sec. 3.2.3):
 *     Dugoff  f = K sigma lambda^2 + mu (1 - lambda) d / |d|
 *     Gim     f = K sigma l_n^2 + mu (1 - 3 l_n^2 + 2 l_n^3) d / |d|
 *     table   curves at the equivalent pure slips of |K sigma|, along
 *             u = wa u_a + ws u_s normalized (u_a along K sigma, u_s along
 *             (kappa, tan a)), |F| = the radius of the ellipse (Fx0, Fy0)
 *             in the direction u, Fx0 Fy0 / |(Fy0 ux, Fx0 uy)|,
 *             wa = 3 psi l^2 + t ws0, ws = (1 - t) ws0, ws0 = 1 - 3 l^2 + 2 l^3,
 *             l = 1 - psi, t = min(0.38 / psi, 0.5) / max(psi, 1), psi = |K sigma| / (3 lim)
 *             (0.38: the core's default, a set without SLIDE_TURN; the synthetic
 *             sets have none)
 *   friction decay floored at 0.6 (EST_DECAY_FLOOR_Q16).
 *   speed: peak frictions g mu0 with g = max(1 - As D s0, 0.6) at each peak
 *   slip s0 (the peak tables are at zero sliding speed); table model: the
 *   curves at the slips / g, times g, g at Vs = D |(kappa, tan alpha)|.
 */
#include <math.h>
#include <string.h>

#include "tfm_reference.h"
#include "tfm_estimator_priv.h" /* EST_SLOT only */

static double clampd(double x, double lo, double hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

/* index + fraction on an axis, clamped */
static void locate(const double *bp, int n, double x, int *i, double *f, int *edge)
{
    if (x < bp[0]) {
        *edge = 1;
        x = bp[0];
    }
    if (x > bp[n - 1]) {
        *edge = 1;
        x = bp[n - 1];
    }
    int k = 0;
    while (k < n - 2 && x > bp[k + 1]) {
        k++;
    }
    *i = k;
    *f = (x - bp[k]) / (bp[k + 1] - bp[k]);
}

static double tri(const double *v, int n1, int n2, int i0, double f0, int i1, double f1,
                  int i2, double f2)
{
    double s = 0.0;
    for (int a = 0; a < 2; a++) {
        for (int b = 0; b < 2; b++) {
            for (int c = 0; c < 2; c++) {
                double w = (a ? f0 : 1.0 - f0) * (b ? f1 : 1.0 - f1) * (c ? f2 : 1.0 - f2);
                if (w != 0.0) {
                    s += w * v[((i0 + a) * n1 + (i1 + b)) * n2 + (i2 + c)];
                }
            }
        }
    }
    return s;
}

void tfm_ref_params(const tfm_ref_tables_t *t, double fz, double mu_road, double pressure,
                    tfm_ref_params_t *out)
{
    int i0, i1, i2, edge = 0;
    double f0, f1, f2;
    memset(out, 0, sizeof *out);
    locate(t->axis[0], t->n[0], fz, &i0, &f0, &edge);
    locate(t->axis[1], t->n[1], mu_road, &i1, &f1, &edge);
    locate(t->axis[2], t->n[2], pressure, &i2, &f2, &edge);
    for (int s = 0; s < 16; s++) {
        if (t->table[s] != NULL) {
            out->v[s] = tri(t->table[s], t->n[1], t->n[2], i0, f0, i1, f1, i2, f2);
        }
    }
    out->mu_scale = t->axis[1][0] > 0.0 ? fmin(mu_road / t->axis[1][0], 1.0) : 1.0;
    out->edge = edge;
}

static double curve(const tfm_ref_tables_t *t, int slot, int slip_axis, double fz, double mu,
                    double slip, int *edge)
{
    int i0, i1, i2;
    double f0, f1, f2;
    locate(t->axis[0], t->n[0], fz, &i0, &f0, edge);
    locate(t->axis[1], t->n[1], mu, &i1, &f1, edge);
    locate(t->axis[slip_axis], t->n[slip_axis], slip, &i2, &f2, edge);
    return tri(t->table[slot], t->n[1], t->n[slip_axis], i0, f0, i1, f1, i2, f2);
}

void tfm_ref_from_fixed(const tfm_est_wheel_input_t *in, tfm_ref_wheel_in_t *out)
{
    out->omega = in->omega_q16 / 65536.0;
    out->vx = in->vx_q16 / 65536.0;
    out->vy = in->vy_q16 / 65536.0;
    out->steer = in->steer_q16 / 65536.0;
    out->fz = in->fz_q12 / 4096.0;
    out->camber = in->camber_q16 / 65536.0;
    out->pressure = in->pressure_q16 / 65536.0;
    out->mu_road = in->mu_road_q16 / 65536.0;
}

#define P(id) (pr.v[EST_SLOT(id)])

void tfm_ref_wheel(const tfm_ref_tables_t *t, const tfm_est_config_t *cfg, int wheel,
                   const tfm_ref_wheel_in_t *in, const tfm_ref_vehicle_t *veh,
                   tfm_ref_state_t *state, tfm_ref_wheel_out_t *out)
{
    tfm_ref_params_t pr;
    memset(out, 0, sizeof *out);
    double omega = clampd(in->omega, -TFM_EST_OMEGA_MAX_Q16 / 65536.0, TFM_EST_OMEGA_MAX_Q16 / 65536.0);
    double fz = clampd(in->fz, 0.0, TFM_EST_FZ_MAX_Q12 / 4096.0);
    double camber = clampd(in->camber, -TFM_EST_CAMBER_MAX_Q16 / 65536.0, TFM_EST_CAMBER_MAX_Q16 / 65536.0);
    double press = clampd(in->pressure, TFM_EST_PRESSURE_MIN_Q16 / 65536.0, TFM_EST_PRESSURE_MAX_Q16 / 65536.0);
    double mu_road = clampd(in->mu_road, 0.0, TFM_EST_MU_ROAD_MAX_Q16 / 65536.0);
    double vmax = TFM_EST_SPEED_MAX_Q16 / 65536.0;
    double vx, vy;
    if (cfg->velocity_source == TFM_EST_VEL_VEHICLE) {
        double st = clampd(in->steer, -TFM_EST_STEER_MAX_Q16 / 65536.0, TFM_EST_STEER_MAX_Q16 / 65536.0);
        double yaw = clampd(veh->yaw, -10.0, 10.0);
        double vxv = clampd(veh->vx, -vmax, vmax) - yaw * cfg->wheel_y_q16[wheel] / 65536.0;
        double vyv = clampd(veh->vy, -vmax, vmax) + yaw * cfg->wheel_x_q16[wheel] / 65536.0;
        vx = clampd(vxv * cos(st) + vyv * sin(st), -2 * vmax, 2 * vmax);
        vy = clampd(vyv * cos(st) - vxv * sin(st), -2 * vmax, 2 * vmax);
    } else {
        vx = clampd(in->vx, -vmax, vmax);
        vy = clampd(in->vy, -vmax, vmax);
    }
    tfm_ref_params(t, fz, mu_road, press, &pr);
    out->edge = pr.edge;
    double re = cfg->rolling_radius_q28[wheel] != 0 ? cfg->rolling_radius_q28[wheel] / 268435456.0
                                                    : clampd(P(TFM_TABLE_ROLLING_RADIUS), 0.1, 2.0);
    double vlow = cfg->v_low_q16 / 65536.0;
    double ax = fabs(vx);
    double D = ax < vlow ? (ax * ax + vlow * vlow) / (2.0 * vlow) : ax;
    out->low_speed = ax < vlow;
    double kappa = clampd((omega * re - vx) / D, -1.0, 4.0);
    double tana = clampd(vy / D, -7.0, 7.0);
    if (cfg->relaxation) {
        double rmin = cfg->relax_min_q16 / 65536.0;
        double sx = clampd(P(TFM_TABLE_RELAX_X), rmin, 10.0);
        double sy = clampd(P(TFM_TABLE_RELAX_Y), rmin, 10.0);
        double gx = fmin(D * 0.001 / sx, 1.0);
        double gy = fmin(D * 0.001 / sy, 1.0);
        state->kappa = clampd(state->kappa + gx * (kappa - state->kappa), -1.0, 4.0);
        state->tan_alpha = clampd(state->tan_alpha + gy * (tana - state->tan_alpha), -7.0, 7.0);
        kappa = state->kappa;
        tana = state->tan_alpha;
    }
    double cx = P(TFM_TABLE_CX_NORM), cy = P(TFM_TABLE_CY_NORM), cg = P(TFM_TABLE_CGAMMA_NORM);
    double px = cx * kappa;
    double camber_py = cg * camber;
    double py = cy * tana - camber_py;
    double opk = 1.0 + kappa;
    double ms = pr.mu_scale;
    /* peaks at zero sliding speed, times g = max(1 - As D s0, 0.6) at the peak's slip s0 */
    double asr = clampd(P(TFM_TABLE_FRICTION_DECAY), 0.0, 1.0);
    /* the decay's speed: |Vx| of the wheel, or of the vehicle (est_wheel_inputs) */
    double vdec = cfg->velocity_source == TFM_EST_VEL_VEHICLE ? fabs(clampd(veh->vx, -vmax, vmax)) : ax;
    double asv = fmin(asr * vdec, 8.0);
    double gb = fmax(1.0 - asv * clampd(P(TFM_TABLE_SLIP_PEAK_BRAKE), 0.0, 2.0), 39322.0 / 65536.0);
    double gd = fmax(1.0 - asv * clampd(P(TFM_TABLE_SLIP_PEAK_DRIVE), 0.0, 2.0), 39322.0 / 65536.0);
    double gl = fmax(1.0 - asv * clampd(P(TFM_TABLE_ALPHA_PEAK), 0.0, 2.0), 39322.0 / 65536.0);
    double lb = fmax(P(TFM_TABLE_MU_PEAK_BRAKE), 0) * ms * gb;
    double ld = fmax(P(TFM_TABLE_MU_PEAK_DRIVE), 0) * ms * gd;
    double ll = fmax(P(TFM_TABLE_MU_PEAK_LATERAL), 0) * ms * gl;
    /* the table model's sliding-speed friction (curves at zero sliding speed) */
    double gt = fmax(1.0 - asv * hypot(kappa, tana), 39322.0 / 65536.0);
    double trail0 = P(TFM_TABLE_TRAIL); /* table mode: tolerance scale only */
    double fx, fy, mz, mu = 0.0;
    int native = cfg->combine == TFM_EST_COMBINE_NATIVE;
    int brush = cfg->combine == TFM_EST_COMBINE_BRUSH;
    double dx = kappa, dy = tana;              /* sliding direction (dx, dy) */
    if (cfg->model == TFM_EST_MODEL_TABLE && cfg->combine != TFM_EST_COMBINE_ELLIPSE) {
        int e = 0;
        double cxp = fmax(cx, 1.0 / 65536.0), cyp = fmax(cy, 1.0 / 65536.0);
        double qx = cxp * kappa, qy = cyp * tana;
        double ks = hypot(qx, qy) / opk;
        if (!(opk > 0.0)) {
            ks = INFINITY;
        }
        double ksg = ks / gt;
        double sx = fmin(ksg / cxp, 4.0), sy = fmin(ksg / cyp, 7.0), sxb = fmin(ksg / cxp, 16384.0);
        double ke = kappa < 0 ? sxb / (1.0 + sxb) : fmin(sx / fmax(1.0 - sx, 1.0 / 65536.0), 4.0);
        double ae = atan(sy);
        double mux = curve(t, kappa < 0 ? EST_SLOT(TFM_TABLE_MUX_BRAKE_CURVE) : EST_SLOT(TFM_TABLE_MUX_DRIVE_CURVE),
                           3, fz, mu_road, ke, &e);
        double muy = curve(t, EST_SLOT(TFM_TABLE_MUY_CURVE), 4, fz, mu_road, ae, &e);
        double tr = curve(t, EST_SLOT(TFM_TABLE_TRAIL_CURVE), 4, fz, mu_road, ae, &e);
        double fx0 = fmax(mux, 0) * ms * gt, fy0 = fmax(muy, 0) * ms * gt;
        double h = hypot(qx, qy);
        double limx = kappa < 0 ? lb : ld;
        double lim = fabs(qx) >= fabs(qy) ? limx : ll;
        double psi = lim > 0 ? fmin(ksg / (3.0 * lim), 16.0) : 16.0;
        double l = fmax(1.0 - psi, 0.0);
        double wa = 3.0 * fmin(psi, 1.0) * l * l, ws = 1.0 - 3.0 * l * l + 2.0 * l * l * l;
        /* EST_SLIDE_TURN_Q16, EST_SLIDE_TURN_MAX_Q16 */
        double tw = fmin(24904.0 / 65536.0 / fmax(psi, 1.0 / 65536.0), 0.5) / fmax(psi, 1.0);
        wa += tw * ws;
        ws -= tw * ws;
        double hs = hypot(kappa, tana); /* sliding direction (kappa, tan alpha) */
        double ux = (h > 0 ? wa * qx / h : 0.0) + (hs > 0 ? ws * kappa / hs : 0.0);
        double uy = (h > 0 ? wa * qy / h : 0.0) + (hs > 0 ? ws * tana / hs : 0.0);
        double nv = hypot(ux, uy);
        ux = nv > 0 ? ux / nv : 0.0;
        uy = nv > 0 ? uy / nv : 0.0;
        /* |F| = the radius of the ellipse (fx0, fy0) in the direction u */
        double he = hypot(fy0 * ux, fx0 * uy);
        double fm = he > 0 ? fx0 * fy0 / he : 0.0;
        fx = fm * ux;
        fy = fm * uy - camber_py;
        mz = fmax(tr, 0) * fy;
        out->edge |= e;
    } else if (cfg->model == TFM_EST_MODEL_TABLE) {
        int e = 0;
        double ak = fabs(kappa) / gt, aa = atan(fabs(tana) / gt);
        double mux = curve(t, kappa < 0 ? EST_SLOT(TFM_TABLE_MUX_BRAKE_CURVE) : EST_SLOT(TFM_TABLE_MUX_DRIVE_CURVE),
                           3, fz, mu_road, ak, &e);
        double muy = curve(t, EST_SLOT(TFM_TABLE_MUY_CURVE), 4, fz, mu_road, aa, &e);
        double tr = curve(t, EST_SLOT(TFM_TABLE_TRAIL_CURVE), 4, fz, mu_road, aa, &e);
        fx = (kappa < 0 ? -1.0 : 1.0) * fmax(mux, 0) * ms * gt;
        fy = (tana < 0 ? -1.0 : 1.0) * fmax(muy, 0) * ms * gt - camber_py;
        mz = fmax(tr, 0) * fy;
        out->edge |= e;
    } else {
        double mus = clampd(P(TFM_TABLE_MU_STATIC), 0.0, 4.0);
        /* As Vs with Vs = |Vx| |(kappa, tan alpha)| (As |Vx| clamped to 8: est_wheel_limits) */
        mu = mus * mu_road * fmax(1.0 - asv * hypot(kappa, tana), 39322.0 / 65536.0);
        double nd = hypot(dx, dy);             /* |d| */
        if (cfg->model == TFM_EST_MODEL_GIM) {
            /* ratio F / (K S) */
            double kx = fabs(px), ky = fabs(py), ks = hypot(px, py);
            double zx, zy, z;
            if (brush) {
                z = (mu == 0.0) ? INFINITY : ks / (3.0 * mu * opk);
                double ln = z < 1.0 ? 1.0 - z : 0.0;
                double wa = opk > 0 ? ln * ln / opk : 0.0;
                double msl = mu * (1.0 - 3.0 * ln * ln + 2.0 * ln * ln * ln);
                fx = px * wa + (nd > 0 ? msl * dx / nd : 0.0);
                fy = py * wa + (nd > 0 ? msl * dy / nd : 0.0);
            } else if (native) {
                z = ks / (3.0 * mu * opk);
                double ratio = (mu == 0.0) ? 0.0 : (z < 1.0 ? (1.0 - z + z * z / 3.0) / opk : mu / ks);
                fx = px * ratio;
                fy = py * ratio;
            } else {
                zx = kx / (3.0 * mu * opk);
                zy = ky / (3.0 * mu);
                double rx = (mu == 0.0) ? 0.0 : (zx < 1.0 ? (1.0 - zx + zx * zx / 3.0) / opk : mu / kx);
                double ry = (mu == 0.0) ? 0.0 : (zy < 1.0 ? (1.0 - zy + zy * zy / 3.0) : mu / ky);
                fx = px * rx;
                fy = py * ry;
            }
        } else {
            if (brush) {
                double S = hypot(px, py);
                double lam = (S == 0.0) ? 1.0 : fmin(mu * opk / (2.0 * S), 1.0);
                double wa = opk > 0 ? lam * lam / opk : 0.0;
                double msl = mu * (1.0 - lam);
                fx = px * wa + (nd > 0 ? msl * dx / nd : 0.0);
                fy = py * wa + (nd > 0 ? msl * dy / nd : 0.0);
            } else if (native) {
                double S = hypot(px, py);
                double lam = mu * opk / (2.0 * S);
                double f = lam < 1.0 ? (2.0 - lam) * lam : 1.0;
                /* f / (1 + kappa) without the 0/0 at the locked wheel */
                double h = lam < 1.0 ? (2.0 - lam) * mu / (2.0 * S) : 1.0 / opk;
                (void)f;
                fx = S == 0.0 ? 0.0 : px * h;
                fy = S == 0.0 ? 0.0 : py * h;
            } else {
                double Sx = fabs(px), Sy = fabs(py);
                double lx = mu * opk / (2.0 * Sx), ly = mu / (2.0 * Sy);
                double hx = lx < 1.0 ? (2.0 - lx) * mu / (2.0 * Sx) : 1.0 / opk;
                double hy = ly < 1.0 ? (2.0 - ly) * mu / (2.0 * Sy) : 1.0;
                fx = Sx == 0.0 ? 0.0 : px * hx;
                fy = Sy == 0.0 ? 0.0 : py * hy;
            }
        }
        /* brush aligning moment */
        double z, r = 1.0;
        if (native || brush) {
            z = hypot(px, py) / (3.0 * mu * opk);
            r = 1.0 / opk;
        } else {
            z = fabs(py) / (3.0 * mu);
        }
        double ln = (mu == 0.0 || !(z < 1.0)) ? 0.0 : 1.0 - z;
        mz = ln > 0.0 ? trail0 * py * r * ln * ln * ln : 0.0;
    }
    /* friction ellipse */
    double limx = fx < 0 ? lb : ld;
    double ex = fx == 0.0 ? 0.0 : (limx > 0 ? fabs(fx) / limx : 1e30);
    double ey = fy == 0.0 ? 0.0 : (ll > 0 ? fabs(fy) / ll : 1e30);
    double e = sqrt(ex * ex + ey * ey);
    double sc = e > 1.0 ? 1.0 / e : 1.0;
    fx *= sc;
    fy *= sc;
    mz *= sc;
    out->util = fz > 0.0 ? fmin(e, 1.0) : 0.0;
    out->fx = fx * fz;
    out->fy = -fy * fz;
    out->mz = mz * fz;
    out->fx_max_brake = lb * fz;
    out->fx_max_drive = ld * fz;
    out->fy_max = ll * fz;
    out->kappa = kappa;
    out->alpha = atan(tana);
    out->mu = mu;
    out->mu_force = fmax(fmax(mu, lb), fmax(ld, ll));
    out->trail0 = trail0;
    out->cx = fmax(cx, 0) * fz;
    out->cy = fmax(cy, 0) * fz;
}
