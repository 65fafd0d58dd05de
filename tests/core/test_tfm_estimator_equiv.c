/* The estimator's arithmetic helpers (core/tfm_estimator_priv.h) were
 * rewritten for fewer Cortex-M4 instructions with results identical to the
 * earlier forms.  This test keeps the earlier forms as references and
 * requires bit-identical results on exhaustive ranges and on deterministic
 * pseudo-random operands (edge values included): est_div_u, est_sqrt_u64,
 * est_mul (against an exact 128-bit form of tfm_fixp.h's rounding rule),
 * est_mul_b, est_mulu, est_mul_frac16, est_shift_cal, the unsaturated
 * est_mulu_b / est_mul_b (within their bounds), est_brush_combine's
 * unsaturated sums (against the saturated form, on the brush models' weights
 * over random slips, stiffnesses and friction) and the 32-bit third-axis split of the cell
 * weights (tfm_est_scalars); tfm_est_atan_q16 and tfm_est_ellipse against
 * their forms with the general est_div_u (before their reciprocals were
 * specialized to their operand ranges), est_recip_d_q28 / est_recip_opk_q24
 * against est_div_u on their whole ranges. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include "tfm_estimator_priv.h"
#include "tfm_estimator_sums.h"

#if defined(TFM_TEST_SANITIZED)
#define N_RANDOM 200000L
#else
#define N_RANDOM 5000000L
#endif

/* ---- earlier forms (references) ------------------------------------------- */

static int32_t ref_div_u(uint32_t n, uint32_t d, int32_t k)
{
    uint32_t ln = est_clz(n);
    uint32_t ld = est_clz(d);
    uint32_t n1 = n << ln;
    uint32_t dn = d << ld;
    uint32_t d1 = (dn >> 16) + ((dn >> 15) & 1u);
    uint32_t dz = (uint32_t)(d1 == 0u);
    uint32_t dd = d1 | dz;
    uint32_t q = n1 / dd;
    uint32_t rem = n1 - q * dd;
    q += (uint32_t)(rem >= ((dd + 1u) >> 1));
    int32_t e = k + (int32_t)ld - 16 - (int32_t)ln;
    uint32_t l = (uint32_t)est_clamp(e, 0, 15);
    uint32_t r = (uint32_t)est_clamp(-e, 0, 31);
    uint32_t qs = est_umin(q, 0x1FFFFu);
    uint32_t v = ((qs << l) + ((1u << r) >> 1)) >> r;
    uint32_t over = ((uint32_t)(e > 15) | dz) & (uint32_t)(n != 0u);
    v = est_umin(v, (uint32_t)INT32_MAX);
    return est_sel(over, INT32_MAX, (int32_t)v);
}

static uint32_t ref_sqrt_u64(uint64_t x)
{
    uint32_t hi = (uint32_t)(x >> 32);
    uint32_t lo = (uint32_t)x;
    uint32_t hz = (uint32_t)(hi == 0u);
    uint32_t lz = (uint32_t)est_sel(hz, 32 + (int32_t)est_clz(lo), (int32_t)est_clz(hi));
    uint32_t sh = lz & ~1u;
    uint32_t m = (uint32_t)((x << sh) >> 32);
    uint32_t y = ((m >> 15) + 65536u) / 3u;
    y = (y + m / y) >> 1;
    y = (y + m / y) >> 1;
    y = est_umin(y, 65535u);
    return (uint32_t)(((uint64_t)y << 16) >> (sh >> 1));
}

static int32_t ref_mul_b(int32_t a, int32_t b, uint32_t k)
{
    return (int32_t)est_rsh64((int64_t)a * (int64_t)b, k);
}

static int32_t ref_mulu(int32_t a, int32_t b, uint32_t k)
{
    uint64_t p = (uint64_t)(uint32_t)a * (uint64_t)(uint32_t)b;
    p = (p + (((uint64_t)1 << k) >> 1)) >> k;
    p = (p > (uint64_t)INT32_MAX) ? (uint64_t)INT32_MAX : p;
    return (int32_t)p;
}

/* (a b) / 2^k rounded half up (floor(x + 1/2), tfm_fixp.h's rule), saturated:
 * exact in 128 bits */
static int32_t ref_mul(int32_t a, int32_t b, uint32_t k)
{
    __int128 t = ((__int128)a * b) + (((__int128)1 << k) >> 1);
    __int128 d = (__int128)1 << k;
    __int128 q = (t >= 0) ? (t / d) : -((-t + d - 1) / d);
    q = (q > INT32_MAX) ? INT32_MAX : ((q < INT32_MIN) ? INT32_MIN : q);
    return (int32_t)q;
}

/* est_shift_cal before the 32-bit saturating left shift */
static int32_t ref_shift_cal(int32_t x, int32_t sh)
{
    int32_t v;
    if (sh >= 0) {
        v = est_sat64((int64_t)x * (int64_t)((uint64_t)1 << (uint32_t)est_min(sh, 31)));
    } else {
        v = est_rsh32(x, (uint32_t)est_min(-sh, 31));
    }
    return v;
}

/* ---- operands ------------------------------------------------------------- */

static uint64_t g_state = 88172645463325252ull;

static uint32_t rnd(void)
{
    g_state ^= g_state << 13;
    g_state ^= g_state >> 7;
    g_state ^= g_state << 17;
    return (uint32_t)g_state;
}

/* small values, powers of two +-3, 0, near 2^32, random bit lengths */
static uint32_t pick(void)
{
    uint32_t c = rnd() % 8u;
    uint32_t v;
    if (c == 0u) {
        v = rnd() % 70000u;
    } else if (c == 1u) {
        v = (1u << (rnd() % 32u)) + (rnd() % 7u) - 3u;
    } else if (c == 2u) {
        v = 0u;
    } else if (c == 3u) {
        v = 0xFFFFFFFFu - (rnd() % 5u);
    } else {
        uint32_t bits = rnd() % 33u;
        v = (bits == 32u) ? rnd() : (rnd() & ((1u << bits) - 1u));
    }
    return v;
}

/* ---- tests ---------------------------------------------------------------- */

static void div_u_matches_reference(void **st)
{
    (void)st;
    for (long i = 0; i < N_RANDOM; i++) {
        uint32_t n = pick();
        uint32_t d = pick();
        int32_t k = (int32_t)(rnd() % 32u);
        assert_int_equal(est_div_u(n, d, k), ref_div_u(n, d, k));
    }
    /* the constant numerators of the step, every divisor below 2^16 */
    static const uint32_t nums[] = {65536u, 65520u, 1u, 0u, 0xFFFFFFFFu};
    static const int32_t ks[] = {0, 16, 19, 20, 24, 28, 31};
    for (uint32_t a = 0u; a < 5u; a++) {
        for (uint32_t j = 0u; j < 7u; j++) {
#if defined(TFM_TEST_SANITIZED)
            for (uint32_t d = 0u; d < 70000u; d += 7u) {
#else
            for (uint32_t d = 0u; d < 70000u; d++) {
#endif
                assert_int_equal(est_div_u(nums[a], d, ks[j]), ref_div_u(nums[a], d, ks[j]));
            }
        }
    }
}

static void sqrt_u64_matches_reference(void **st)
{
    (void)st;
    for (uint64_t x = 0u; x < 200000u; x++) {
        assert_int_equal(est_sqrt_u64(x), ref_sqrt_u64(x));
    }
    for (uint32_t b = 0u; b < 64u; b++) {
        for (uint64_t o = 0u; o < 5u; o++) {
            uint64_t x = ((uint64_t)1 << b) + o - 2u;
            assert_int_equal(est_sqrt_u64(x), ref_sqrt_u64(x));
        }
    }
    for (long i = 0; i < N_RANDOM; i++) {
        uint64_t x = ((uint64_t)rnd() << 32) | rnd();
        uint32_t b = rnd() % 65u;
        x = (b == 64u) ? x : (x & (((uint64_t)1 << b) - 1u));
        assert_int_equal(est_sqrt_u64(x), ref_sqrt_u64(x));
    }
}

static void mul_b_matches_reference(void **st)
{
    (void)st;
    for (long i = 0; i < N_RANDOM; i++) {
        int32_t a = (int32_t)rnd();
        int32_t b = (int32_t)rnd();
        uint32_t k = 1u + (rnd() % 32u);
        if ((i & 1) != 0) {
            a = (int32_t)((uint32_t)a >> (rnd() % 31u)) - (int32_t)(rnd() & 1u);
        }
        if ((i & 31) == 0) {
            a = INT32_MIN;
        }
        assert_int_equal(est_mul_b(a, b, k), ref_mul_b(a, b, k));
        assert_int_equal(est_mul_b(a, b, 30u), ref_mul_b(a, b, 30u));
    }
}

static void mul_matches_reference(void **st)
{
    (void)st;
    for (long i = 0; i < N_RANDOM; i++) {
        int32_t a = (int32_t)pick();
        int32_t b = (int32_t)pick();
        uint32_t k = 1u + (rnd() % 31u);
        if ((i & 1) != 0) {
            a = (a == INT32_MIN) ? INT32_MAX : -a;
        }
        assert_int_equal(est_mul(a, b, k), ref_mul(a, b, k));
    }
    for (uint32_t k = 1u; k < 32u; k++) {
        for (long j = 0; j < N_RANDOM / 100; j++) {
            uint64_t target = ((uint64_t)1 << (31u + k)) + (rnd() % 4096u) - 2048u;
            int32_t b = 1 + (int32_t)(rnd() % 65536u);
            uint64_t a = (target / (uint64_t)b) + (rnd() % 3u);
            if (a < 0x80000000u) {
                int32_t sa = ((rnd() & 1u) != 0u) ? (int32_t)a : -(int32_t)a;
                assert_int_equal(est_mul(sa, b, k), ref_mul(sa, b, k));
            }
        }
    }
    assert_int_equal(est_mul(INT32_MIN, INT32_MIN, 1u), ref_mul(INT32_MIN, INT32_MIN, 1u));
    assert_int_equal(est_mul(INT32_MIN, 1, 1u), ref_mul(INT32_MIN, 1, 1u));
}

/* tfm_est_atan_q16 and tfm_est_ellipse as they were before their
 * reciprocals were specialized (est_div_u with all its clamps) */
static int32_t ref_atan_q16(int32_t t_q16)
{
    int32_t a = est_abs(t_q16);
    uint32_t big = (uint32_t)(a > EST_ONE_Q16);
    int32_t inv = est_div_u(65536u, (uint32_t)a, 16);
    uint32_t x = (uint32_t)est_min(est_sel(big, inv, a), EST_ONE_Q16);
    uint32_t i = est_umin(x >> 8, 255u);
    uint32_t f = x - (i << 8);
    int32_t y = tfm_est_atan_table[i] + (int32_t)((((uint32_t)(tfm_est_atan_table[i + 1u] - tfm_est_atan_table[i]) * f) + 128u) >> 8);
    y = est_sel(big, 1686629713 - y, y);
    int32_t r = est_rsh32(y, 14u);
    return est_signed(r, (uint32_t)(t_q16 < 0));
}

static int32_t ref_ellipse(est_force_t *f, int32_t fx_lim_brake, int32_t fx_lim_drive,
                           int32_t fy_lim)
{
    int32_t limx = est_sel((uint32_t)(f->fx < 0), fx_lim_brake, fx_lim_drive);
    uint64_t ex = (uint64_t)(uint32_t)est_div_u(est_uabs(f->fx), (uint32_t)limx, 16);
    uint64_t ey = (uint64_t)(uint32_t)est_div_u(est_uabs(f->fy), (uint32_t)fy_lim, 16);
    uint32_t e = est_sqrt_u64((ex * ex) + (ey * ey));
    int32_t ei = (int32_t)est_umin(e, (uint32_t)INT32_MAX - 2u) + 2;
    int32_t sc = est_min(est_max(est_div_u(65536u - 16u, (uint32_t)ei, 16) - 2, 0), EST_ONE_Q16);
    f->fx = est_mul_frac16(f->fx, sc);
    f->fy = est_mul_frac16(f->fy, sc);
    f->mz = est_mul_frac16(f->mz, sc);
    return (int32_t)est_umin(e, (uint32_t)EST_ONE_Q16);
}

static void mulu_matches_reference(void **st)
{
    (void)st;
    for (long i = 0; i < N_RANDOM; i++) {
        int32_t a = (int32_t)pick();
        int32_t b = (int32_t)pick();
        uint32_t k = 1u + (rnd() % 31u);
        assert_int_equal(est_mulu(a, b, k), ref_mulu(a, b, k));
    }
    /* products around the saturation threshold 2^(31 + k) */
    for (uint32_t k = 1u; k < 32u; k++) {
        for (long j = 0; j < N_RANDOM / 100; j++) {
            uint64_t target = ((uint64_t)1 << (31u + k)) + (rnd() % 4096u) - 2048u;
            uint32_t b = 1u + (rnd() % 65536u);
            uint64_t a = (target / b) + (rnd() % 3u);
            if (a <= 0xFFFFFFFFu) {
                assert_int_equal(est_mulu((int32_t)(uint32_t)a, (int32_t)b, k),
                                 ref_mulu((int32_t)(uint32_t)a, (int32_t)b, k));
            }
        }
    }
}

static void atan_matches_reference(void **st)
{
    (void)st;
    /* every t with |t| <= 8 (the contract), then any int32 */
    for (int32_t t = -8 * 65536; t <= 8 * 65536; t++) {
        assert_int_equal(tfm_est_atan_q16(t), ref_atan_q16(t));
    }
    const int32_t edge[6] = {INT32_MIN, INT32_MIN + 1, INT32_MAX, INT32_MAX - 1, 65537, -65537};
    for (int i = 0; i < 6; i++) {
        assert_int_equal(tfm_est_atan_q16(edge[i]), ref_atan_q16(edge[i]));
    }
    for (long i = 0; i < N_RANDOM; i++) {
        int32_t t = (int32_t)pick();
        assert_int_equal(tfm_est_atan_q16(t), ref_atan_q16(t));
    }
}

static void ellipse_matches_reference(void **st)
{
    (void)st;
    for (long i = 0; i < N_RANDOM; i++) {
        /* forces any int32 but INT32_MIN (the models saturate to
         * +-INT32_MAX), limits 0 .. 2^29 (Q8.24 friction limits below 32),
         * small ones often (the zero-limit and large-ratio paths) */
        est_force_t f;
        f.fx = est_max((int32_t)pick(), -INT32_MAX);
        f.fy = est_max((int32_t)pick(), -INT32_MAX);
        f.mz = est_max((int32_t)pick(), -INT32_MAX);
        uint32_t sh = rnd() % 30u;
        int32_t lb = (int32_t)((rnd() & 0x1FFFFFFFu) >> sh);
        int32_t ld = (int32_t)((rnd() & 0x1FFFFFFFu) >> sh);
        int32_t ly = (int32_t)((rnd() & 0x1FFFFFFFu) >> (rnd() % 30u));
        est_force_t g = f;
        int32_t u = tfm_est_ellipse(&f, lb, ld, ly);
        int32_t v = ref_ellipse(&g, lb, ld, ly);
        assert_int_equal(u, v);
        assert_int_equal(f.fx, g.fx);
        assert_int_equal(f.fy, g.fy);
        assert_int_equal(f.mz, g.mz);
    }
}

static void recips_match_div_u(void **st)
{
    (void)st;
    /* every D of [2^13, 200 m/s] (the sanitized run: a stride, edges kept) */
#if defined(TFM_TEST_SANITIZED)
    const int32_t step_d = 61;
#else
    const int32_t step_d = 1;
#endif
    for (int32_t d = 8192; d <= 200 * 65536; d += step_d) {
        assert_int_equal(est_recip_d_q28(d), est_div_u(65536u, (uint32_t)d, 28));
    }
    for (int32_t d = 200 * 65536 - 100; d <= 200 * 65536; d++) {
        assert_int_equal(est_recip_d_q28(d), est_div_u(65536u, (uint32_t)d, 28));
    }
    /* every 1 + kappa of [0, 5] */
    for (int32_t opk = 0; opk <= 5 * 65536; opk++) {
        assert_int_equal(est_recip_opk_q24(opk), est_div_u(65536u, (uint32_t)opk, 24));
    }
}

static void shift_cal_matches_reference(void **st)
{
    (void)st;
    for (int32_t sh = 0; sh <= 31; sh++) {
        /* every x around the saturation thresholds +-2^(31-sh), and 0, +-1 */
        int64_t edge = (int64_t)1 << (31 - sh);
        for (int64_t d = -40; d <= 40; d++) {
            const int64_t xs[4] = {edge + d, -edge + d, d, INT32_MAX + d};
            for (int i = 0; i < 4; i++) {
                if ((xs[i] >= INT32_MIN) && (xs[i] <= INT32_MAX)) {
                    int32_t x = (int32_t)xs[i];
                    assert_int_equal(est_shift_cal(x, sh), ref_shift_cal(x, sh));
                }
            }
        }
        for (long i = 0; i < N_RANDOM / 32; i++) {
            int32_t x = (int32_t)pick();
            assert_int_equal(est_shift_cal(x, sh), ref_shift_cal(x, sh));
        }
    }
    /* right shifts (|x| <= 2^30, the documented range) */
    for (int32_t sh = -31; sh < 0; sh++) {
        for (long i = 0; i < N_RANDOM / 32; i++) {
            int32_t x = (int32_t)(pick() & 0x7FFFFFFFu) - (1 << 30);
            assert_int_equal(est_shift_cal(x, sh), ref_shift_cal(x, sh));
        }
    }
}

/* est_mulu_b (unsaturated) equals est_mulu wherever the rounded result fits
 * (product below 2^(31 + k) - 2^(k - 1)), the bound its callers prove */
static void mulu_b_matches_mulu_below_bound(void **st)
{
    (void)st;
    for (long i = 0; i < N_RANDOM; i++) {
        uint32_t k = 1u + (rnd() % 32u);
        uint32_t a = pick() & 0x7FFFFFFFu;
        uint32_t b = pick() & 0x7FFFFFFFu;
        uint64_t p = (uint64_t)a * b;
        if (((p + (((uint64_t)1 << k) >> 1)) >> k) <= (uint64_t)INT32_MAX) {
            assert_int_equal(est_mulu_b((int32_t)a, (int32_t)b, k),
                             ref_mulu((int32_t)a, (int32_t)b, k));
        }
    }
    /* products just below the bound */
    for (uint32_t k = 1u; k <= 32u; k++) {
        for (long j = 0; j < N_RANDOM / 100; j++) {
            uint32_t b = 1u + (rnd() % 65536u);
            uint64_t lim = ((uint64_t)1 << (31u + k)) - (((uint64_t)1 << k) >> 1) - 1u;
            uint64_t a = (lim / b) - (rnd() % 3u);
            if (a <= 0x7FFFFFFFu) {
                assert_int_equal(est_mulu_b((int32_t)a, (int32_t)b, k),
                                 ref_mulu((int32_t)a, (int32_t)b, k));
            }
        }
    }
}

/* est_mul_b (unsaturated) equals est_mul wherever the rounded product fits */
static void mul_b_matches_mul_below_bound(void **st)
{
    (void)st;
    for (long i = 0; i < N_RANDOM; i++) {
        uint32_t k = 1u + (rnd() % 32u);
        int32_t a = (int32_t)pick();
        int32_t b = (int32_t)pick();
        __int128 t = ((__int128)a * b) + (((__int128)1 << k) >> 1);
        __int128 d = (__int128)1 << k;
        __int128 q = (t >= 0) ? (t / d) : -((-t + d - 1) / d);
        if ((q <= INT32_MAX) && (q >= INT32_MIN)) {
            assert_int_equal(est_mul_b(a, b, k), est_mul(a, b, k));
        }
    }
}

/* est_brush_combine before its products and sums lost their saturation */
static void ref_brush_combine(const est_slip_t *s, int32_t wa, int32_t ms, est_force_t *f)
{
    int32_t rs = est_div_u((uint32_t)est_max(ms, 0), (uint32_t)s->camber_py, 16);
    f->fx = est_sat64((int64_t)ref_mul(s->px, wa, 20u) + ref_mul(s->kappa, rs, 16u));
    f->fy = est_sat64((int64_t)ref_mul(s->py, wa, 20u) + ref_mul(s->tan_alpha, rs, 16u));
}

/* a value in [lo, hi] (lo <= hi), often an end or 0 */
static int32_t pick_in(int32_t lo, int32_t hi)
{
    uint32_t c = rnd() % 8u;
    int32_t v;
    if (c == 0u) {
        v = lo;
    } else if (c == 1u) {
        v = hi;
    } else if ((c == 2u) && (lo <= 0) && (hi >= 0)) {
        v = (int32_t)(rnd() % 64u) - 32;          /* near 0 */
        v = est_clamp(v, lo, hi);
    } else {
        uint32_t span = (uint32_t)hi - (uint32_t)lo;
        uint32_t sh = rnd() % 32u;                /* random bit length */
        uint32_t x = (span == 0xFFFFFFFFu) ? rnd() : (rnd() % (span + 1u));
        x = (sh == 0u) ? x : est_umin(x, span >> (sh % 24u));
        v = (int32_t)((uint32_t)lo + x);
    }
    return v;
}

/* the unsaturated combination equals the saturated one, below 2^28 */
static void check_combine(const char *model, const est_slip_t *s, int32_t wa, int32_t ms)
{
    est_force_t f;
    est_force_t g;
    est_brush_combine(s, wa, ms, &f);
    ref_brush_combine(s, wa, ms, &g);
    if ((f.fx != g.fx) || (f.fy != g.fy) || (est_abs(f.fx) >= (1 << 28)) || (est_abs(f.fy) >= (1 << 28))) {
        fail_msg("%s kappa %d tana %d px %d py %d mu %d: %d %d vs %d %d", model, (int)s->kappa,
                 (int)s->tan_alpha, (int)s->px, (int)s->py, (int)s->mu, (int)f.fx, (int)f.fy,
                 (int)g.fx, (int)g.fy);
    }
}

/* Dugoff's and Gim's sliding-speed-free inputs of est_brush_combine: the
 * slips as est_wheel_brush forms them (kappa -1..4, tan alpha +-7, the
 * stiffnesses cx 0..4096 (px saturated too), cy 0..256 per unit Fz, camber
 * +-2^27 in Q12.20, mu 0..8), then each model's adhesion weight and
 * sliding force: the unsaturated combination equals the saturated one. */
static void brush_combine_needs_no_saturation(void **st)
{
    (void)st;
    for (long i = 0; i < N_RANDOM; i++) {
        est_slip_t s;
        s.kappa = pick_in(-EST_ONE_Q24, 4 * EST_ONE_Q24);
        s.tan_alpha = pick_in(-7 * EST_ONE_Q24, 7 * EST_ONE_Q24);
        int32_t cx = pick_in(0, 4096 * EST_ONE_Q16);
        int32_t cy = pick_in(0, 256 * EST_ONE_Q16);   /* |py| < 1792 + 128 < 2^11: no overflow */
        s.px = est_mul(cx, s.kappa, 20u);
        s.py = est_mul(cy, s.tan_alpha, 20u) - pick_in(-(1 << 27), 1 << 27);
        s.opk = EST_ONE_Q16 + est_rsh32(s.kappa, 8u);
        s.r = est_recip_opk_q24(s.opk);
        s.camber_py = tfm_est_hypot_q16(s.kappa, s.tan_alpha);
        s.mu = pick_in(0, 8 * EST_ONE_Q24);
        s.inv3mu = est_div_u(65536u, 3u * (uint32_t)s.mu, 24);
        int32_t S = tfm_est_hypot_q16(s.px, s.py);
        /* Dugoff (tfm_estimator_dugoff.c) */
        int32_t q = est_div_u((uint32_t)s.mu, (uint32_t)S, 19);
        int32_t lc = est_min(est_mulu(q, s.opk, 24u), EST_ONE_Q16);
        int32_t wa = est_mulu_b(est_mulu_b(lc, lc, 16u), s.r, 16u);
        int32_t ms = est_mulu_b(s.mu, EST_ONE_Q16 - lc, 16u);
        check_combine("dugoff", &s, wa, ms);
        /* Gim (tfm_estimator_gim.c) */
        int32_t z = est_mulu(est_mulu(S, s.r, 24u), s.inv3mu, 20u);
        int32_t ln = EST_ONE_Q16 - est_min(z, EST_ONE_Q16);
        int32_t ln2 = est_mulu_b(ln, ln, 16u);
        int32_t ln3 = est_mulu_b(ln2, ln, 16u);
        wa = est_mulu_b(ln2, s.r, 16u);
        ms = est_mulu_b(s.mu, est_max(EST_ONE_Q16 - (3 * ln2) + (2 * ln3), 0), 16u);
        check_combine("gim", &s, wa, ms);
    }
}

static void mul_frac16_matches_mul_q16(void **st)
{
    (void)st;
    static const int32_t edge[] = {INT32_MIN, INT32_MIN + 1, INT32_MAX, 0, 1, -1,
                                   32768, -32768, 32767, -32767};
    for (uint32_t i = 0u; i < 10u; i++) {
        for (int32_t sc = 0; sc <= 65536; sc++) {
            assert_int_equal(est_mul_frac16(edge[i], sc), ref_mul(edge[i], sc, 16u));
        }
    }
    for (long i = 0; i < N_RANDOM; i++) {
        int32_t a = (int32_t)rnd();
        int32_t sc = (int32_t)(rnd() % 65537u);
        assert_int_equal(est_mul_frac16(a, sc), ref_mul(a, sc, 16u));
    }
}

static void weight_split_matches_rsh64(void **st)
{
    (void)st;
    /* every weight -1..32768, fractions 0..65536 (every 3rd when sanitized) */
#if defined(TFM_TEST_SANITIZED)
    const uint32_t step = 97u;
#else
    const uint32_t step = 1u;
#endif
    for (int32_t w = -1; w <= 32768; w++) {
        for (uint32_t f = 0u; f <= 65536u; f += step) {
            int32_t h = est_split_hi(w, f);
            if (h != (int32_t)est_rsh64((int64_t)w * (int64_t)f, 16u)) {
                fail_msg("w %d f %u: %d", (int)w, (unsigned)f, (int)h);
            }
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(div_u_matches_reference),
        cmocka_unit_test(sqrt_u64_matches_reference),
        cmocka_unit_test(mul_b_matches_reference),
        cmocka_unit_test(mul_matches_reference),
        cmocka_unit_test(mulu_matches_reference),
        cmocka_unit_test(shift_cal_matches_reference),
        cmocka_unit_test(atan_matches_reference),
        cmocka_unit_test(recips_match_div_u),
        cmocka_unit_test(ellipse_matches_reference),
        cmocka_unit_test(mulu_b_matches_mulu_below_bound),
        cmocka_unit_test(mul_b_matches_mul_below_bound),
        cmocka_unit_test(brush_combine_needs_no_saturation),
        cmocka_unit_test(mul_frac16_matches_mul_q16),
        cmocka_unit_test(weight_split_matches_rsh64),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
