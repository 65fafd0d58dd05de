/**
 * @file lg_tables.c
 * @brief Table-set generator (what each table is and how errors are
 *        measured: lg_tables.h).
 */
#include "lg_tables.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lg_blob_writer.h"
#include "lg_dugoff_fit.h"
#include "lg_mf.h"
#include "lg_tables_peak.h"
#include "lg_tables_turn.h"
#include "tfm_blob.h"
#include "tfm_tables.h"

/* ---- table definitions -------------------------------------------------------- */

enum { KIND_SCALAR = 0, KIND_SLIP = 1, KIND_ALPHA = 2 };
#define N_VALUES 18

typedef struct {
    int id;
    const char *name;
    int unit;
    int kind;
    int vi; /* index into the evaluated value vector */
} def_t;

static const def_t k_defs[LG_TABLES_COUNT] = {
    {TFM_TABLE_MU_PEAK_BRAKE, "mu_peak_brake", TFM_UNIT_NONE, KIND_SCALAR, 0},
    {TFM_TABLE_MU_PEAK_DRIVE, "mu_peak_drive", TFM_UNIT_NONE, KIND_SCALAR, 1},
    {TFM_TABLE_MU_PEAK_LATERAL, "mu_peak_lateral", TFM_UNIT_NONE, KIND_SCALAR, 2},
    {TFM_TABLE_SLIP_PEAK_BRAKE, "slip_peak_brake", TFM_UNIT_NONE, KIND_SCALAR, 3},
    {TFM_TABLE_SLIP_PEAK_DRIVE, "slip_peak_drive", TFM_UNIT_NONE, KIND_SCALAR, 4},
    {TFM_TABLE_ALPHA_PEAK, "alpha_peak", TFM_UNIT_RAD, KIND_SCALAR, 5},
    {TFM_TABLE_CX_NORM, "cx_norm", TFM_UNIT_NONE, KIND_SCALAR, 6},
    {TFM_TABLE_CY_NORM, "cy_norm", TFM_UNIT_PER_RAD, KIND_SCALAR, 7},
    {TFM_TABLE_CGAMMA_NORM, "cgamma_norm", TFM_UNIT_PER_RAD, KIND_SCALAR, 8},
    {TFM_TABLE_TRAIL, "trail", TFM_UNIT_METRE, KIND_SCALAR, 9},
    {TFM_TABLE_HALF_LENGTH, "half_length", TFM_UNIT_METRE, KIND_SCALAR, 10},
    {TFM_TABLE_RELAX_X, "relax_x", TFM_UNIT_METRE, KIND_SCALAR, 11},
    {TFM_TABLE_RELAX_Y, "relax_y", TFM_UNIT_METRE, KIND_SCALAR, 12},
    {TFM_TABLE_ROLLING_RADIUS, "rolling_radius", TFM_UNIT_METRE, KIND_SCALAR, 13},
    {TFM_TABLE_MU_STATIC, "mu_static", TFM_UNIT_NONE, KIND_SCALAR, 14},
    {TFM_TABLE_FRICTION_DECAY, "friction_decay", TFM_UNIT_S_PER_M, KIND_SCALAR, 15},
    {TFM_TABLE_MUX_BRAKE_CURVE, "mux_brake_curve", TFM_UNIT_NONE, KIND_SLIP, 0},
    {TFM_TABLE_MUX_DRIVE_CURVE, "mux_drive_curve", TFM_UNIT_NONE, KIND_SLIP, 1},
    {TFM_TABLE_MUY_CURVE, "muy_curve", TFM_UNIT_NONE, KIND_ALPHA, 0},
    {TFM_TABLE_TRAIL_CURVE, "trail_curve", TFM_UNIT_METRE, KIND_ALPHA, 1},
    /* the optional tables of a Magic Formula tire (set->n_tables = LG_TABLES_COUNT) */
    {TFM_TABLE_ROLLING_RADIUS_SPEED, "rolling_radius_speed", TFM_UNIT_METRE, KIND_SCALAR, 16},
    {TFM_TABLE_FY_BRAKE_CURVE, "fy_brake_curve", TFM_UNIT_NONE, KIND_SLIP, 2},
    {TFM_TABLE_FY_DRIVE_CURVE, "fy_drive_curve", TFM_UNIT_NONE, KIND_SLIP, 3},
    {TFM_TABLE_SLIDE_TURN, "slide_turn", TFM_UNIT_NONE, KIND_SCALAR, 17},
};

/* Speed of the ROLLING_RADIUS_SPEED growth (tfm_tables.h), m/s */
#define RADIUS_SPEED_REF 100.0

/* The complete Magic Formula of an MF state (offsets kept, the tire on the
 * file's side, no low-speed reduction) at (kappa, alpha = 0, gamma = 0),
 * road mu, speed vx: its Fy / Fz and Re. */
static int mf_full(const lg_tire_state_t *st, double kappa, double mu, double vx, double *fy_norm, double *re)
{
    lg_mf_input_t in = lg_mf_input(st->mf, st->fz_n, kappa, 0.0, 0.0);
    lg_mf_output_t o;
    in.vx_mps = vx;
    in.pressure_pa = 1000.0 * st->pressure_kpa;
    in.road_mu = mu;
    if (lg_mf_eval(st->mf, &in, &o) != 0) {
        return -1;
    }
    *fy_norm = o.fy_n / st->fz_n;
    *re = o.re_m;
    return 0;
}

static const int k_kind_axes[3][3] = {
    {LG_AX_LOAD, LG_AX_MU, LG_AX_PRESSURE},
    {LG_AX_LOAD, LG_AX_MU, LG_AX_SLIP},
    {LG_AX_LOAD, LG_AX_MU, LG_AX_ALPHA},
};

#define SMALL_SLIP 1e-4 /* slip angle / camber for the zero-slip limits, rad */
#define PEAK_ALPHA_MAX 1.0 /* rad, end of the lateral peak search */

/* ---- hash caches ---------------------------------------------------------------- */

typedef struct {
    uint64_t key[4];
    double v[N_VALUES];
} pt_entry_t;

typedef struct {
    uint64_t key[2];
    lg_tire_state_t *st;
    int dugoff_done;          /* 1: dugoff_mu_static / _decay computed */
    double dugoff_mu_static;  /* lg_dugoff_fit of this state */
    double dugoff_decay;
} st_entry_t;

typedef struct {
    size_t cap;      /* power of two */
    size_t n;
    size_t *slot;    /* index + 1, 0 = empty */
} hash_t;

static uint64_t dbits(double x)
{
    uint64_t u;
    if (x == 0.0) {
        x = 0.0; /* -0 == +0 */
    }
    memcpy(&u, &x, sizeof u);
    return u;
}

static uint64_t mix(const uint64_t *k, int n)
{
    uint64_t h = 0x9E3779B97F4A7C15u;
    for (int i = 0; i < n; i++) {
        h ^= k[i] + 0x9E3779B97F4A7C15u + (h << 6) + (h >> 2);
        h *= 0xBF58476D1CE4E5B9u;
        h ^= h >> 31;
    }
    return h;
}

typedef struct {
    const lg_tire_t *tire;
    lg_table_set_t *set;
    double speed;
    double slip_max, alpha_max;
    /* point cache */
    pt_entry_t *pts;
    size_t n_pts, cap_pts;
    hash_t pt_hash;
    /* state cache */
    st_entry_t *sts;
    size_t n_sts, cap_sts;
    hash_t st_hash;
    int failed;
    char *err;
    size_t err_size;
    double slide_turn; /* SLIDE_TURN of a Magic Formula tire (lg_tables_turn.h), one value per set */
} ctx_t;

static int hash_grow(hash_t *h, const void *entries, size_t esize, int nkeys)
{
    size_t ncap = (h->cap == 0) ? 1024 : h->cap * 2;
    size_t *ns = calloc(ncap, sizeof *ns);
    if (ns == NULL) {
        return -1;
    }
    for (size_t i = 0; i < h->n; i++) {
        const uint64_t *k = (const uint64_t *)(const void *)((const char *)entries + i * esize);
        size_t j = (size_t)mix(k, nkeys) & (ncap - 1);
        while (ns[j] != 0) {
            j = (j + 1) & (ncap - 1);
        }
        ns[j] = i + 1;
    }
    free(h->slot);
    h->slot = ns;
    h->cap = ncap;
    return 0;
}

/* Find key; returns entry index or -1 and the free slot in *slot_out. */
static long hash_find(const hash_t *h, const void *entries, size_t esize, const uint64_t *key, int nkeys,
                      size_t *slot_out)
{
    if (h->cap == 0) {
        *slot_out = 0;
        return -1;
    }
    size_t j = (size_t)mix(key, nkeys) & (h->cap - 1);
    while (h->slot[j] != 0) {
        size_t idx = h->slot[j] - 1;
        const uint64_t *k = (const uint64_t *)(const void *)((const char *)entries + idx * esize);
        if (memcmp(k, key, (size_t)nkeys * sizeof(uint64_t)) == 0) {
            return (long)idx;
        }
        j = (j + 1) & (h->cap - 1);
    }
    *slot_out = j;
    return -1;
}

static void ctx_fail(ctx_t *c, const char *msg)
{
    if (!c->failed && c->err != NULL && c->err_size > 0) {
        (void)snprintf(c->err, c->err_size, "%s", msg);
    }
    c->failed = 1;
}

/* ---- model states ----------------------------------------------------------------- */

static const lg_tire_state_t *get_state(ctx_t *c, double fz, double p)
{
    uint64_t key[2] = {dbits(fz), dbits(p)};
    size_t slot = 0;
    long i = hash_find(&c->st_hash, c->sts, sizeof *c->sts, key, 2, &slot);
    if (i >= 0) {
        return c->sts[i].st;
    }
    if (c->failed) {
        return NULL;
    }
    if (c->n_sts + 1 > c->cap_sts) {
        size_t ncap = (c->cap_sts == 0) ? 256 : c->cap_sts * 2;
        st_entry_t *ne = realloc(c->sts, ncap * sizeof *ne);
        if (ne == NULL) {
            ctx_fail(c, "out of memory");
            return NULL;
        }
        c->sts = ne;
        c->cap_sts = ncap;
    }
    if ((c->n_sts + 1) * 2 > c->st_hash.cap) {
        if (hash_grow(&c->st_hash, c->sts, sizeof *c->sts, 2) != 0) {
            ctx_fail(c, "out of memory");
            return NULL;
        }
        (void)hash_find(&c->st_hash, c->sts, sizeof *c->sts, key, 2, &slot);
    }
    lg_tire_state_t *st = malloc(sizeof *st);
    char e[256];
    if (st == NULL) {
        ctx_fail(c, "out of memory");
        return NULL;
    }
    if (lg_tire_state(c->tire, fz, p, NULL, st, e, sizeof e) != 0) {
        free(st);
        ctx_fail(c, e);
        return NULL;
    }
    if (st->from_ring) {
        c->set->ring_solves++;
    }
    c->sts[c->n_sts].key[0] = key[0];
    c->sts[c->n_sts].key[1] = key[1];
    c->sts[c->n_sts].st = st;
    c->sts[c->n_sts].dugoff_done = 0;
    c->st_hash.slot[slot] = c->n_sts + 1;
    c->n_sts++;
    c->st_hash.n = c->n_sts;
    return st;
}

/* Effective Dugoff MU_STATIC and FRICTION_DECAY of the state at (fz, p)
 * (lg_dugoff_fit), computed once per state: the fit runs on the reference
 * road (road_mu = 1) because both the brush with Coulomb friction and
 * Dugoff's form scale with road_mu (force / (mu Fz) a function of
 * C sigma / (mu Fz) alone), so the effective mu0 / road_mu does not depend
 * on road_mu; keeping it exactly constant along that axis also spares the
 * axis refinement a near-constant table would otherwise trigger. */
static int dugoff_params(ctx_t *c, double fz, double p, const lg_tire_state_t *st, double cx_norm,
                         double cy_norm, double *mu_static, double *decay)
{
    uint64_t key[2] = {dbits(fz), dbits(p)};
    size_t slot = 0;
    long i = hash_find(&c->st_hash, c->sts, sizeof *c->sts, key, 2, &slot);
    if (i < 0) {
        ctx_fail(c, "internal: Dugoff fit of a state that is not cached");
        return -1;
    }
    st_entry_t *e = &c->sts[i];
    if (!e->dugoff_done) {
        lg_dugoff_fit_input_t fi;
        lg_dugoff_fit_t fo;
        memset(&fi, 0, sizeof fi);
        fi.st = st;
        fi.cx_norm = cx_norm;
        fi.cy_norm = cy_norm;
        fi.slip_max = c->slip_max;
        fi.mu0 = lg_tire_mu_static(st);
        fi.as0 = lg_tire_friction_decay(st, 0.3 * c->speed);
        if (lg_dugoff_fit(&fi, &fo) != 0) {
            char m[128];
            (void)snprintf(m, sizeof m, "Dugoff friction fit failed at Fz = %.1f N, p = %.1f kPa", fz, p);
            ctx_fail(c, m);
            return -1;
        }
        e->dugoff_mu_static = fo.mu_static;
        e->dugoff_decay = fo.friction_decay;
        e->dugoff_done = 1;
    }
    *mu_static = e->dugoff_mu_static;
    *decay = e->dugoff_decay;
    return 0;
}

static int forces(ctx_t *c, const lg_tire_state_t *st, double kappa, double alpha, double gamma, double mu,
                  lg_brush_output_t *o)
{
    int rc = lg_tire_forces(st, kappa, alpha, gamma, mu, LG_TABLES_SLIDING_SPEED, o);
    if (rc < 0) {
        char m[128];
        (void)snprintf(m, sizeof m, "brush model failed (%s) at Fz = %.1f N", lg_brush_error_name(rc), st->fz_n);
        ctx_fail(c, m);
        return -1;
    }
    return 0;
}

/* ---- model values at one point --------------------------------------------------------- */

static int eval_scalar(ctx_t *c, double fz, double mu, double p, double *v)
{
    const lg_tire_state_t *st = get_state(c, fz, p);
    lg_brush_output_t o;
    if (st == NULL) {
        return -1;
    }
    double ck = 0.0, ca = 0.0;
    int rc = lg_tire_stiffness(st, &ck, &ca);
    if (rc != 0) {
        ctx_fail(c, "lg_brush_stiffness failed");
        return -1;
    }
    lg_tables_peak(st, 0, c->slip_max, mu, LG_TABLES_SLIDING_SPEED, &v[0], &v[3]);
    lg_tables_peak(st, 1, c->slip_max, mu, LG_TABLES_SLIDING_SPEED, &v[1], &v[4]);
    /* lateral peak searched up to PEAK_ALPHA_MAX, beyond the table's slip-angle
     * axis, so a peak past the axis end does not put a kink into ALPHA_PEAK */
    lg_tables_peak(st, 2, PEAK_ALPHA_MAX, mu, LG_TABLES_SLIDING_SPEED, &v[2], &v[5]);
    v[6] = ck / fz;
    v[7] = ca / fz;
    if (forces(c, st, 0.0, 0.0, SMALL_SLIP, mu, &o) != 0) {
        return -1;
    }
    v[8] = fabs(o.fy_n) / (SMALL_SLIP * fz);
    if (forces(c, st, 0.0, SMALL_SLIP, 0.0, mu, &o) != 0) {
        return -1;
    }
    v[9] = o.pneumatic_trail_m;
    v[10] = st->half_length_m;
    v[11] = ck / st->carcass_x_n_per_m;
    v[12] = ca / st->carcass_y_n_per_m;
    v[13] = st->rolling_radius_m;
    v[16] = 0.0;
    if (st->mf != NULL) {
        /* the file's Re at standstill and its growth to RADIUS_SPEED_REF */
        double fy = 0.0, re0 = 0.0, re1 = 0.0;
        if (mf_full(st, 0.0, mu, 0.0, &fy, &re0) != 0 || mf_full(st, 0.0, mu, RADIUS_SPEED_REF, &fy, &re1) != 0) {
            ctx_fail(c, "Magic Formula evaluation failed (rolling radius)");
            return -1;
        }
        v[13] = re0;
        v[16] = re1 - re0;
    }
    v[17] = c->slide_turn;
    /* MU_STATIC, FRICTION_DECAY: Dugoff's effective mu0 of this (load,
     * pressure) fitted to the brush curves (lg_dugoff_fit.h; the same for
     * every road_mu), the law's own As */
    if (dugoff_params(c, fz, p, st, v[6], v[7], &v[14], &v[15]) != 0) {
        return -1;
    }
    return 0;
}

static int eval_curve(ctx_t *c, int kind, double fz, double mu, double x, double *v)
{
    const lg_tire_state_t *st = get_state(c, fz, c->tire->nominal_pressure_kpa);
    lg_brush_output_t o;
    if (st == NULL) {
        return -1;
    }
    if (kind == KIND_SLIP) {
        if (forces(c, st, -x, 0.0, 0.0, mu, &o) != 0) {
            return -1;
        }
        v[0] = -o.fx_n / fz;
        if (forces(c, st, x, 0.0, 0.0, mu, &o) != 0) {
            return -1;
        }
        v[1] = o.fx_n / fz;
        v[2] = 0.0;
        v[3] = 0.0;
        if (st->mf != NULL) {
            double re = 0.0;
            if (mf_full(st, -x, mu, c->speed, &v[2], &re) != 0 || mf_full(st, x, mu, c->speed, &v[3], &re) != 0) {
                ctx_fail(c, "Magic Formula evaluation failed (lateral force at zero slip angle)");
                return -1;
            }
        }
    } else {
        double a = (x > SMALL_SLIP) ? x : SMALL_SLIP;
        if (forces(c, st, 0.0, a, 0.0, mu, &o) != 0) {
            return -1;
        }
        v[0] = (x > SMALL_SLIP) ? fabs(o.fy_n) / fz : fabs(o.fy_n) / fz * (x / a);
        v[1] = o.pneumatic_trail_m;
    }
    return 0;
}

/* Cached model value vector at (kind, x0, x1, x2). */
static const double *point(ctx_t *c, int kind, double x0, double x1, double x2)
{
    uint64_t key[4] = {(uint64_t)kind, dbits(x0), dbits(x1), dbits(x2)};
    size_t slot = 0;
    long i = hash_find(&c->pt_hash, c->pts, sizeof *c->pts, key, 4, &slot);
    if (i >= 0) {
        return c->pts[i].v;
    }
    if (c->failed) {
        return NULL;
    }
    if (c->n_pts + 1 > c->cap_pts) {
        size_t ncap = (c->cap_pts == 0) ? 4096 : c->cap_pts * 2;
        pt_entry_t *ne = realloc(c->pts, ncap * sizeof *ne);
        if (ne == NULL) {
            ctx_fail(c, "out of memory");
            return NULL;
        }
        c->pts = ne;
        c->cap_pts = ncap;
    }
    if ((c->n_pts + 1) * 2 > c->pt_hash.cap) {
        if (hash_grow(&c->pt_hash, c->pts, sizeof *c->pts, 4) != 0) {
            ctx_fail(c, "out of memory");
            return NULL;
        }
        (void)hash_find(&c->pt_hash, c->pts, sizeof *c->pts, key, 4, &slot);
    }
    pt_entry_t *e = &c->pts[c->n_pts];
    memset(e, 0, sizeof *e);
    memcpy(e->key, key, sizeof key);
    int rc = (kind == KIND_SCALAR) ? eval_scalar(c, x0, x1, x2, e->v) : eval_curve(c, kind, x0, x1, x2, e->v);
    if (rc != 0) {
        return NULL;
    }
    c->pt_hash.slot[slot] = c->n_pts + 1;
    c->n_pts++;
    c->pt_hash.n = c->n_pts;
    c->set->model_points++;
    return e->v;
}

static double model_value(ctx_t *c, const def_t *d, double x0, double x1, double x2)
{
    const double *v = point(c, d->kind, x0, x1, x2);
    return (v != NULL) ? v[d->vi] : 0.0;
}

/* ---- axes ------------------------------------------------------------------------------- */

static double snap(double x, int fb)
{
    double s = ldexp(1.0, fb);
    return (double)llround(x * s) / s;
}

static int axis_init(lg_axis_t *ax, const char *name, int qty, int unit, const double *v, int n)
{
    ax->name = name;
    ax->quantity = qty;
    ax->unit = unit;
    ax->n = n;
    int fb = lg_blob_choose_axis_frac_bits(v, n);
    if (fb < 0) {
        return -1;
    }
    ax->frac_bits = fb;
    for (int i = 0; i < n; i++) {
        ax->v[i] = snap(v[i], fb);
        if (i > 0 && !(ax->v[i] > ax->v[i - 1])) {
            return -1;
        }
    }
    return 0;
}

static int axis_insert_value(lg_axis_t *ax, double m)
{
    if (ax->n >= (int)TFM_AXIS_MAX_LENGTH) {
        return -1;
    }
    int i = 0;
    while (i < ax->n && ax->v[i] < m) {
        i++;
    }
    if (i < ax->n && ax->v[i] == m) {
        return 0; /* already there (cell too narrow for its Q format) */
    }
    memmove(&ax->v[i + 1], &ax->v[i], (size_t)(ax->n - i) * sizeof ax->v[0]);
    ax->v[i] = m;
    ax->n++;
    return 1;
}

/* ---- grid fill, quantization, errors ------------------------------------------------------- */

size_t lg_table_index(const lg_table_set_t *set, const lg_table_t *tb, int i0, int i1, int i2)
{
    int n1 = set->axis[tb->axes[1]].n, n2 = set->axis[tb->axes[2]].n;
    return ((size_t)i0 * (size_t)n1 + (size_t)i1) * (size_t)n2 + (size_t)i2;
}

static double deq(const lg_table_t *tb, size_t k)
{
    return ldexp((double)tb->raw[k], -tb->frac_bits);
}

static int fill_table(ctx_t *c, lg_table_t *tb, const def_t *d)
{
    lg_table_set_t *s = c->set;
    const lg_axis_t *a0 = &s->axis[tb->axes[0]], *a1 = &s->axis[tb->axes[1]], *a2 = &s->axis[tb->axes[2]];
    size_t count = (size_t)a0->n * (size_t)a1->n * (size_t)a2->n;
    if (count != tb->count) {
        free(tb->value);
        free(tb->raw);
        tb->value = malloc(count * sizeof *tb->value);
        tb->raw = malloc(count * sizeof *tb->raw);
        tb->count = count;
        if (tb->value == NULL || tb->raw == NULL) {
            ctx_fail(c, "out of memory");
            return -1;
        }
    }
    double mn = INFINITY, mx = -INFINITY, amax = 0.0;
    for (int i0 = 0; i0 < a0->n; i0++) {
        for (int i1 = 0; i1 < a1->n; i1++) {
            for (int i2 = 0; i2 < a2->n; i2++) {
                double v = model_value(c, d, a0->v[i0], a1->v[i1], a2->v[i2]);
                if (c->failed) {
                    return -1;
                }
                size_t k = lg_table_index(s, tb, i0, i1, i2);
                tb->value[k] = v;
                mn = (v < mn) ? v : mn;
                mx = (v > mx) ? v : mx;
                amax = (fabs(v) > amax) ? fabs(v) : amax;
            }
        }
    }
    tb->min = mn;
    tb->max = mx;
    tb->range = mx - mn;
    tb->frac_bits = lg_blob_choose_frac_bits(amax);
    double lsb = ldexp(1.0, -tb->frac_bits);
    tb->grid_err_lsb = 0.0;
    tb->saturated = 0;
    for (size_t k = 0; k < count; k++) {
        double r = round(ldexp(tb->value[k], tb->frac_bits));
        if (r > 32767.0) {
            r = 32767.0;
            tb->saturated = 1;
        } else if (r < -32768.0) {
            r = -32768.0;
            tb->saturated = 1;
        }
        tb->raw[k] = (int16_t)r;
        double e = fabs(deq(tb, k) - tb->value[k]) / lsb;
        tb->grid_err_lsb = (e > tb->grid_err_lsb) ? e : tb->grid_err_lsb;
    }
    double tol = c->set->tolerance * tb->range;
    tb->tolerance = (tol > lsb) ? tol : lsb;
    return 0;
}

/* Interpolation error at every cell centre; records the worst cell. */
static int table_errors(ctx_t *c, lg_table_t *tb, const def_t *d)
{
    lg_table_set_t *s = c->set;
    const lg_axis_t *a0 = &s->axis[tb->axes[0]], *a1 = &s->axis[tb->axes[1]], *a2 = &s->axis[tb->axes[2]];
    tb->interp_err = 0.0;
    tb->worst[0] = tb->worst[1] = tb->worst[2] = 0;
    for (int i0 = 0; i0 + 1 < a0->n; i0++) {
        double x0 = 0.5 * (a0->v[i0] + a0->v[i0 + 1]);
        for (int i1 = 0; i1 + 1 < a1->n; i1++) {
            double x1 = 0.5 * (a1->v[i1] + a1->v[i1 + 1]);
            for (int i2 = 0; i2 + 1 < a2->n; i2++) {
                double x2 = 0.5 * (a2->v[i2] + a2->v[i2 + 1]);
                double sum = 0.0;
                for (int corner = 0; corner < 8; corner++) {
                    sum += deq(tb, lg_table_index(s, tb, i0 + (corner & 1), i1 + ((corner >> 1) & 1),
                                                  i2 + ((corner >> 2) & 1)));
                }
                double e = fabs(sum / 8.0 - model_value(c, d, x0, x1, x2));
                if (c->failed) {
                    return -1;
                }
                if (e > tb->interp_err) {
                    tb->interp_err = e;
                    tb->worst[0] = i0;
                    tb->worst[1] = i1;
                    tb->worst[2] = i2;
                }
            }
        }
    }
    {
        double lsb = ldexp(1.0, -tb->frac_bits);
        tb->interp_err_frac = tb->interp_err / ((tb->range > lsb) ? tb->range : lsb);
    }
    tb->ok = (tb->grid_err_lsb <= 1.0) && !tb->saturated && (tb->interp_err <= tb->tolerance);
    return 0;
}

/* Axis of the worst cell whose edge midpoint has the largest 1-D error (not full). */
static int split_axis(ctx_t *c, const lg_table_t *tb, const def_t *d)
{
    lg_table_set_t *s = c->set;
    int idx[3] = {tb->worst[0], tb->worst[1], tb->worst[2]};
    double best = -1.0;
    int best_d = -1;
    for (int dd = 0; dd < 3; dd++) {
        const lg_axis_t *ax = &s->axis[tb->axes[dd]];
        if (ax->n >= (int)TFM_AXIS_MAX_LENGTH) {
            continue;
        }
        double x[3];
        for (int k = 0; k < 3; k++) {
            x[k] = s->axis[tb->axes[k]].v[idx[k]];
        }
        x[dd] = 0.5 * (ax->v[idx[dd]] + ax->v[idx[dd] + 1]);
        int j[3] = {idx[0], idx[1], idx[2]};
        double lo = deq(tb, lg_table_index(s, tb, j[0], j[1], j[2]));
        j[dd]++;
        double hi = deq(tb, lg_table_index(s, tb, j[0], j[1], j[2]));
        double e = fabs(0.5 * (lo + hi) - model_value(c, d, x[0], x[1], x[2]));
        if (e > best) {
            best = e;
            best_d = dd;
        }
    }
    return best_d;
}

/* ---- generator --------------------------------------------------------------------------------- */

static void default_curve_axes(const lg_tire_t *t, int coarse, double *slip, int *ns, double *alpha, int *na)
{
    static const double s_full[] = {0, 0.005, 0.01, 0.02, 0.03, 0.05, 0.07, 0.1, 0.15, 0.2, 0.3, 0.45, 0.6, 0.8, 1.0};
    static const double s_coarse[] = {0, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0};
    static const double a_full[] = {0, 0.005, 0.01, 0.02, 0.035, 0.05, 0.075, 0.1, 0.15, 0.2, 0.275, 0.35};
    static const double a_coarse[] = {0, 0.02, 0.05, 0.1, 0.2, 0.35};
    const double *sv = coarse ? s_coarse : s_full;
    int sn = coarse ? 7 : 15;
    const double *av = coarse ? a_coarse : a_full;
    int an = coarse ? 6 : 12;
    for (int i = 0; i < sn; i++) {
        slip[i] = sv[i] * t->tables.slip_ratio_max;
    }
    for (int i = 0; i < an; i++) {
        alpha[i] = av[i] * t->tables.slip_angle_max_rad / 0.35;
    }
    *ns = sn;
    *na = an;
}

static void ctx_free(ctx_t *c)
{
    for (size_t i = 0; i < c->n_sts; i++) {
        free(c->sts[i].st);
    }
    free(c->sts);
    free(c->st_hash.slot);
    free(c->pts);
    free(c->pt_hash.slot);
}

void lg_table_set_free(lg_table_set_t *set)
{
    if (set == NULL) {
        return;
    }
    for (int i = 0; i < LG_TABLES_COUNT; i++) {
        free(set->table[i].value);
        free(set->table[i].raw);
        set->table[i].value = NULL;
        set->table[i].raw = NULL;
    }
    free(set->blob);
    set->blob = NULL;
}

static int build_blob(lg_table_set_t *s, char *err, size_t err_size)
{
    lg_blob_builder_t *b = lg_blob_new(s->tire_id, LG_TABLES_GENERATOR);
    int ax_index[LG_AX_COUNT];
    if (b == NULL) {
        (void)snprintf(err, err_size, "lg_blob_new refused tire id `%s`", s->tire_id);
        return -1;
    }
    for (int i = 0; i < LG_AX_COUNT; i++) {
        const lg_axis_t *ax = &s->axis[i];
        ax_index[i] = lg_blob_add_axis(b, ax->quantity, ax->unit, ax->frac_bits, ax->v, ax->n);
        if (ax_index[i] < 0) {
            (void)snprintf(err, err_size, "blob writer refused axis %s: %s", ax->name, lg_blob_error_name(ax_index[i]));
            lg_blob_free(b);
            return -1;
        }
    }
    for (int i = 0; i < s->n_tables; i++) {
        const lg_table_t *tb = &s->table[i];
        int axes[3] = {ax_index[tb->axes[0]], ax_index[tb->axes[1]], ax_index[tb->axes[2]]};
        int rc = lg_blob_add_table_s16(b, tb->id, tb->unit, tb->frac_bits, 3, axes, tb->raw);
        if (rc < 0) {
            (void)snprintf(err, err_size, "blob writer refused table %s: %s", tb->name, lg_blob_error_name(rc));
            lg_blob_free(b);
            return -1;
        }
    }
    int rc = lg_blob_finish(b, &s->blob, &s->blob_len);
    lg_blob_free(b);
    if (rc < 0) {
        (void)snprintf(err, err_size, "lg_blob_finish: %s", lg_blob_error_name(rc));
        return -1;
    }
    return 0;
}

/* SLIDE_TURN of a Magic Formula tire (lg_tables_turn.h): one value for the
 * set, fitted at 0.5, 1 and 1.5 x the rated load (within the load axis) and
 * road friction 0.2, 0.5 and 1 at the nominal pressure, with the peaks and
 * stiffnesses of the tables there; into c->slide_turn. */
static int fit_slide_turn(ctx_t *c)
{
    static const double k_load_f[3] = {0.5, 1.0, 1.5};
    static const double k_mu[3] = {0.2, 0.5, 1.0};
    const lg_axis_t *al = &c->set->axis[LG_AX_LOAD];
    lg_turn_point_t pts[9];
    int n = 0;
    for (int i = 0; i < 3; i++) {
        const double fz = fmin(fmax(k_load_f[i] * c->tire->rated_load_n, al->v[0]), al->v[al->n - 1]);
        const lg_tire_state_t *st = get_state(c, fz, c->tire->nominal_pressure_kpa);
        double ck = 0.0, ca = 0.0;
        if (st == NULL) {
            return -1;
        }
        if (lg_tire_stiffness(st, &ck, &ca) != 0) {
            ctx_fail(c, "lg_brush_stiffness failed (SLIDE_TURN)");
            return -1;
        }
        for (int j = 0; j < 3; j++) {
            lg_turn_point_t *q = &pts[n++];
            q->st = st;
            q->road_mu = k_mu[j];
            q->cx_norm = ck / fz;
            q->cy_norm = ca / fz;
            lg_tables_peak(st, 0, c->slip_max, k_mu[j], LG_TABLES_SLIDING_SPEED, &q->mu_peak[0], &q->slip_peak[0]);
            lg_tables_peak(st, 1, c->slip_max, k_mu[j], LG_TABLES_SLIDING_SPEED, &q->mu_peak[1], &q->slip_peak[1]);
            lg_tables_peak(st, 2, PEAK_ALPHA_MAX, k_mu[j], LG_TABLES_SLIDING_SPEED, &q->mu_peak[2],
                           &q->slip_peak[2]);
        }
    }
    if (lg_tables_slide_turn(pts, n, &c->slide_turn) != 0) {
        ctx_fail(c, "Magic Formula evaluation failed (SLIDE_TURN fit)");
        return -1;
    }
    return 0;
}

int lg_tables_generate(const lg_tire_t *t, const lg_tables_options_t *opt, lg_table_set_t *set,
                       char *err, size_t err_size)
{
    static const lg_tables_options_t k_default = {0, 0, 0.0, NULL};
    const lg_tables_options_t *o = (opt != NULL) ? opt : &k_default;
    ctx_t c;
    char dummy[8];
    if (err == NULL || err_size == 0) {
        err = dummy;
        err_size = sizeof dummy;
    }
    err[0] = '\0';
    memset(set, 0, sizeof *set);
    memset(&c, 0, sizeof c);
    c.tire = t;
    c.set = set;
    c.speed = t->tables.speed_m_per_s;
    c.slip_max = t->tables.slip_ratio_max;
    c.alpha_max = t->tables.slip_angle_max_rad;
    c.err = err;
    c.err_size = err_size;
    (void)snprintf(set->tire_id, sizeof set->tire_id, "%s", t->id);
    set->nominal_pressure_kpa = t->nominal_pressure_kpa;
    set->speed_m_per_s = c.speed;
    set->tolerance = (o->tolerance > 0.0) ? o->tolerance : t->tables.refine_tolerance;

    /* starting grid */
    double lv[LG_TIRE_MAX_AXIS], mv[LG_TIRE_MAX_AXIS], sv[32], av[32];
    int nl = t->tables.n_load, nm = t->tables.n_mu, ns = 0, na = 0;
    memcpy(lv, t->tables.load_n, (size_t)nl * sizeof lv[0]);
    memcpy(mv, t->tables.road_mu, (size_t)nm * sizeof mv[0]);
    if (o->coarse) {
        /* 4 loads and 4 friction levels spread over the file's range */
        double l0 = lv[0], l1 = lv[nl - 1], m0 = mv[0], m1 = mv[nm - 1];
        nl = 4;
        nm = 4;
        for (int i = 0; i < 4; i++) {
            lv[i] = floor(l0 + (l1 - l0) * (double)i / 3.0 + 0.5);
            mv[i] = m0 + (m1 - m0) * (double)i / 3.0;
        }
    }
    /* The per-load lists of the file are piecewise linear in load with kinks
     * at its load points: put those points on the load axis (inside its
     * range, not closer than 5 % of the neighbouring interval). */
    for (int k = 0; k < t->brush.n_load_points && nl < LG_TIRE_MAX_AXIS && t->brush.n_load_points > 1; k++) {
        double x = t->brush.load_points_n[k];
        int j = 0;
        while (j < nl && lv[j] < x) {
            j++;
        }
        if (j == 0 || j == nl) {
            continue;
        }
        double gap = lv[j] - lv[j - 1];
        if (x - lv[j - 1] < 0.05 * gap || lv[j] - x < 0.05 * gap) {
            continue;
        }
        memmove(&lv[j + 1], &lv[j], (size_t)(nl - j) * sizeof lv[0]);
        lv[j] = x;
        nl++;
    }
    default_curve_axes(t, o->coarse, sv, &ns, av, &na);
    if (axis_init(&set->axis[LG_AX_LOAD], "load_n", TFM_QTY_VERTICAL_LOAD, TFM_UNIT_NEWTON, lv, nl) != 0 ||
        axis_init(&set->axis[LG_AX_MU], "road_mu", TFM_QTY_ROAD_FRICTION, TFM_UNIT_NONE, mv, nm) != 0 ||
        axis_init(&set->axis[LG_AX_PRESSURE], "pressure_kpa", TFM_QTY_PRESSURE, TFM_UNIT_KPA,
                  t->tables.pressure_kpa, t->tables.n_pressure) != 0 ||
        axis_init(&set->axis[LG_AX_SLIP], "slip_ratio", TFM_QTY_SLIP_RATIO, TFM_UNIT_NONE, sv, ns) != 0 ||
        axis_init(&set->axis[LG_AX_ALPHA], "slip_angle_rad", TFM_QTY_SLIP_ANGLE, TFM_UNIT_RAD, av, na) != 0) {
        (void)snprintf(err, err_size, "an axis cannot be represented (lg_blob_choose_axis_frac_bits)");
        return -1;
    }
    set->n_tables = (t->mf != NULL) ? LG_TABLES_COUNT : LG_TABLES_REQUIRED;
    if (t->mf != NULL && fit_slide_turn(&c) != 0) {
        ctx_free(&c);
        return -1;
    }
    for (int i = 0; i < set->n_tables; i++) {
        lg_table_t *tb = &set->table[i];
        tb->id = k_defs[i].id;
        tb->name = k_defs[i].name;
        tb->unit = k_defs[i].unit;
        memcpy(tb->axes, k_kind_axes[k_defs[i].kind], sizeof tb->axes);
    }

    int max_passes = (o->max_passes > 0) ? o->max_passes : 400;
    for (int pass = 0;; pass++) {
        int failing = 0;
        int split[LG_AX_COUNT][TFM_AXIS_MAX_LENGTH];
        memset(split, 0, sizeof split);
        for (int i = 0; i < set->n_tables; i++) {
            lg_table_t *tb = &set->table[i];
            if (fill_table(&c, tb, &k_defs[i]) != 0 || table_errors(&c, tb, &k_defs[i]) != 0) {
                ctx_free(&c);
                return -1;
            }
        }
        int any_split = 0;
        for (int i = 0; i < set->n_tables; i++) {
            lg_table_t *tb = &set->table[i];
            if (tb->ok) {
                continue;
            }
            failing++;
            int dd = split_axis(&c, tb, &k_defs[i]);
            if (c.failed) {
                ctx_free(&c);
                return -1;
            }
            if (dd >= 0) {
                split[tb->axes[dd]][tb->worst[dd]] = 1;
                any_split = 1;
            }
        }
        set->passes = pass + 1;
        if (o->log != NULL) {
            fprintf(o->log, "lut_gen: pass %d: %d table(s) outside tolerance; axes %d x %d x %d, slip %d, alpha %d; %ld model points;",
                    pass + 1, failing, set->axis[0].n, set->axis[1].n, set->axis[2].n, set->axis[3].n,
                    set->axis[4].n, set->model_points);
            for (int i = 0; i < set->n_tables; i++) {
                if (!set->table[i].ok) {
                    fprintf(o->log, " %s %.2f%%", set->table[i].name, 100.0 * set->table[i].interp_err_frac);
                }
            }
            fprintf(o->log, "\n");
        }
        if (failing == 0 || !any_split || pass + 1 >= max_passes) {
            set->converged = (failing == 0);
            break;
        }
        /* apply splits: collect midpoints first (indices refer to the old axis) */
        int inserted = 0;
        for (int a = 0; a < LG_AX_COUNT; a++) {
            lg_axis_t *ax = &set->axis[a];
            double mids[TFM_AXIS_MAX_LENGTH];
            int nmid = 0;
            for (int k = 0; k + 1 < ax->n; k++) {
                if (split[a][k]) {
                    mids[nmid++] = snap(0.5 * (ax->v[k] + ax->v[k + 1]), ax->frac_bits);
                }
            }
            for (int k = 0; k < nmid; k++) {
                inserted += (axis_insert_value(ax, mids[k]) > 0);
            }
        }
        if (inserted == 0) {
            set->converged = 0;
            break;
        }
    }
    ctx_free(&c);
    if (lg_tables_physics(t, &set->physics, err, err_size) != 0) {
        return -1;
    }
    set->has_physics = 1;
    return build_blob(set, err, err_size);
}
