/**
 * @file lg_tables_turn.c
 * @brief The SLIDE_TURN fit (lg_tables_turn.h).
 */
#include "lg_tables_turn.h"

#include <math.h>
#include <stdlib.h>

#define TURN_DEFAULT 0.38 /* the core's EST_SLIDE_TURN_Q16 */
#define TURN_STEPS 512    /* T = LG_TURN_MAX k / TURN_STEPS */
#define N_KAPPA 5
#define N_ALPHA 5

static const double k_kappa_f[N_KAPPA] = {0.5, 1.0, 1.5, 2.0, 3.0};
static const double k_alpha_f[N_ALPHA] = {0.1, 0.2, 0.4, 0.7, 1.0};

/* One slip point: the truth's direction and its weight, and the model
 * direction's inputs */
typedef struct {
    double theta_f; /* atan2(|Fy|, |Fx|) of the tire */
    double w;       /* (|F| / (mu Fz))^2 */
    double ua[2];   /* unit K sigma (|px|, |py|) */
    double us[2];   /* unit slip (|kappa|, |tan alpha|) */
    double psi;
} slip_pt_t;

/* The model direction's angle at share T (the core's tfm_est_curve_shares in double). */
static double model_angle(const slip_pt_t *p, double turn)
{
    const double psi = p->psi;
    const double l = fmax(1.0 - psi, 0.0);
    double wa = 3.0 * fmin(psi, 1.0) * l * l;
    double ws = 1.0 - 3.0 * l * l + 2.0 * l * l * l;
    const double tw = fmin(turn / fmax(psi, 1.0 / 65536.0), LG_TURN_MAX) / fmax(psi, 1.0);
    wa += tw * ws;
    ws -= tw * ws;
    return atan2(wa * p->ua[1] + ws * p->us[1], wa * p->ua[0] + ws * p->us[0]);
}

static int point_ok(const lg_turn_point_t *q)
{
    int ok = (q->st != NULL) && isfinite(q->road_mu) && (q->road_mu > 0.0) && isfinite(q->cx_norm) &&
             (q->cx_norm > 0.0) && isfinite(q->cy_norm) && (q->cy_norm > 0.0);
    for (int d = 0; d < 3; d++) {
        ok = ok && isfinite(q->mu_peak[d]) && (q->mu_peak[d] > 0.0) && isfinite(q->slip_peak[d]) &&
             (q->slip_peak[d] > 0.0);
    }
    return ok;
}

int lg_tables_slide_turn(const lg_turn_point_t *pts, int n, double *turn)
{
    *turn = TURN_DEFAULT;
    if (pts == NULL || n < 1) {
        return -1;
    }
    const int per = 2 * N_KAPPA * N_ALPHA;
    slip_pt_t *sp = malloc((size_t)n * (size_t)per * sizeof *sp);
    if (sp == NULL) {
        return -1;
    }
    int m = 0;
    int rc = 0;
    for (int i = 0; i < n && rc == 0; i++) {
        const lg_turn_point_t *q = &pts[i];
        if (!point_ok(q)) {
            rc = -1;
            break;
        }
        const double mufz = q->road_mu * q->st->fz_n;
        for (int dir = 0; dir < 2 && rc == 0; dir++) {
            for (int a = 0; a < N_KAPPA * N_ALPHA && rc == 0; a++) {
                const double kappa = (dir == 0 ? -1.0 : 1.0) * k_kappa_f[a / N_ALPHA] * q->slip_peak[dir];
                const double alpha = k_alpha_f[a % N_ALPHA] * q->slip_peak[2];
                lg_brush_output_t o;
                if (lg_tire_forces(q->st, kappa, alpha, 0.0, q->road_mu, 0.0, &o) < 0 || !isfinite(o.fx_n) ||
                    !isfinite(o.fy_n)) {
                    rc = -1;
                    break;
                }
                slip_pt_t *p = &sp[m++];
                const double ta = tan(alpha);
                const double px = q->cx_norm * fabs(kappa), py = q->cy_norm * ta;
                const double h = hypot(px, py), hs = hypot(kappa, ta);
                /* the dominant direction's peak, as the core (tfm_est_curve_shares) */
                const double lim = (px >= py) ? q->mu_peak[dir] : q->mu_peak[2];
                p->theta_f = atan2(fabs(o.fy_n), fabs(o.fx_n));
                p->w = (o.fx_n * o.fx_n + o.fy_n * o.fy_n) / (mufz * mufz);
                p->ua[0] = px / h;
                p->ua[1] = py / h;
                p->us[0] = fabs(kappa) / hs;
                p->us[1] = ta / hs;
                p->psi = fmin(h / (1.0 + kappa) / (3.0 * lim), 16.0);
            }
        }
    }
    if (rc == 0) {
        double best = HUGE_VAL;
        for (int k = 0; k <= TURN_STEPS; k++) {
            const double t = LG_TURN_MAX * (double)k / (double)TURN_STEPS;
            double e = 0.0;
            for (int j = 0; j < m; j++) {
                const double s = sin(model_angle(&sp[j], t) - sp[j].theta_f);
                e += sp[j].w * s * s;
            }
            if (e < best) {
                best = e;
                *turn = t;
            }
        }
    }
    free(sp);
    return rc;
}
