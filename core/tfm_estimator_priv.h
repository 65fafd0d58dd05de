/**
 * @file tfm_estimator_priv.h
 * @brief Private to core/tfm_estimator*.c: branch-free arithmetic helpers
 *        (inlined for speed on Cortex-M4) and the internal interfaces of the
 *        estimator's modules (slip kinematics, table lookup, tire models,
 *        friction ellipse).
 *
 * Every helper is constant time: selects are ternaries on simple values
 * (IT blocks / conditional moves), divisions are one 32-bit UDIV after a CLZ
 * normalization, products are 32x32->64 (SMULL / UMULL).  No shift of a
 * negative value (rounding right shifts of signed values go through an
 * unsigned bias), no signed overflow (saturation everywhere).
 * Implements no published equation.
 */
#ifndef TFM_ESTIMATOR_PRIV_H
#define TFM_ESTIMATOR_PRIV_H

#include <stdint.h>
#include "tfm_estimator.h"
#include "tfm_interp.h"

#define EST_ONE_Q16 65536
#define EST_ONE_Q24 16777216 /* 1.0 in Q8.24 */
#define EST_INITIALIZED 0x54464D45u /* "TFME" */

/* ---- selects, clamps ------------------------------------------------------ */

static inline int32_t est_min(int32_t a, int32_t b) { return (a < b) ? a : b; }
static inline int32_t est_max(int32_t a, int32_t b) { return (a > b) ? a : b; }
static inline uint32_t est_umin(uint32_t a, uint32_t b) { return (a < b) ? a : b; }
static inline int32_t est_clamp(int32_t x, int32_t lo, int32_t hi)
{
    return est_min(est_max(x, lo), hi);
}
/** c (0 or 1) ? a : b, by masks. */
static inline int32_t est_sel(uint32_t c, int32_t a, int32_t b)
{
    uint32_t m = 0u - c;
    uint32_t v = ((uint32_t)a & m) | ((uint32_t)b & ~m);
    return (int32_t)v;
}
/** v if keep is all ones, 0 if keep is 0 (outputs of an invalid input). */
static inline int32_t est_keep(int32_t v, uint32_t keep)
{
    uint32_t u = (uint32_t)v & keep;
    return (int32_t)u;
}
/** |x| as an unsigned magnitude (|INT32_MIN| = 2^31, exact). */
static inline uint32_t est_uabs(int32_t x)
{
    uint32_t m = 0u - (uint32_t)(x < 0);
    return ((uint32_t)x ^ m) - m;
}
/** |x| saturated to INT32_MAX. */
static inline int32_t est_abs(int32_t x)
{
    return (int32_t)est_umin(est_uabs(x), (uint32_t)INT32_MAX);
}
/** neg (0 or 1) ? -mag : mag, for 0 <= mag <= INT32_MAX. */
static inline int32_t est_signed(int32_t mag, uint32_t neg)
{
    uint32_t m = 0u - neg;
    uint32_t v = ((uint32_t)mag ^ m) + neg;
    return (int32_t)v;
}
/** -x saturated (-INT32_MIN -> INT32_MAX), branch-free: the negation in
 *  modular uint32_t arithmetic maps INT32_MIN to 2^31, the one value that is
 *  then decremented to INT32_MAX. */
static inline int32_t est_neg(int32_t x)
{
    uint32_t u = 0u - (uint32_t)x;
    u -= (uint32_t)(u == 0x80000000u);
    return (int32_t)u;
}
static inline int32_t est_sat64(int64_t x)
{
    int64_t y = (x > (int64_t)INT32_MAX) ? (int64_t)INT32_MAX : x;
    y = (y < (int64_t)INT32_MIN) ? (int64_t)INT32_MIN : y;
    return (int32_t)y;
}

/* ---- shifts and products -------------------------------------------------- */

/** round(x / 2^k), ties up, k in 0..62, any int64 x with |x| < 2^62. */
static inline int64_t est_rsh64(int64_t x, uint32_t k)
{
    const uint64_t bias = (uint64_t)1 << 62;
    uint64_t u = (uint64_t)x + bias + (((uint64_t)1 << k) >> 1);
    uint64_t q = u >> k;
    uint64_t b = bias >> k;
    return (int64_t)q - (int64_t)b;
}
/** (a * b) / 2^k rounded half up (tfm_fixp.h's rule), saturated; k in 1..62
 *  (|a b| <= 2^62: est_rsh64's range). */
static inline int32_t est_mul(int32_t a, int32_t b, uint32_t k)
{
    return est_sat64(est_rsh64((int64_t)a * (int64_t)b, k));
}
/** (a * b) / 2^k rounded half up, NOT saturated: only for operands whose
 *  product is known to fit (polynomials on bounded arguments); k in 1..32. */
static inline int32_t est_mul_b(int32_t a, int32_t b, uint32_t k)
{
    /* = (int32_t)est_rsh64(a b, k) for k <= 32: the low 32 bits of
     * floor((a b + 2^(k-1)) / 2^k) do not depend on the bias (a multiple
     * of 2^32 after the shift), so one SMLAL-friendly unsigned form; the
     * low word of u >> k is one SHR on x86-64 and LSR + ORR on Cortex-M4
     * (every caller's k is a constant; a 32-bit-halves form of the same
     * shift cost x86-64 five more instructions per product) */
    int64_t p = (int64_t)a * (int64_t)b;
    uint64_t u = (uint64_t)p + (((uint64_t)1 << k) >> 1);
    uint32_t r = (uint32_t)(u >> k);
    return (int32_t)r;
}
/** Q16.16 x Q16.16 -> Q16.16. */
static inline int32_t est_mul_q16(int32_t a, int32_t b) { return est_mul(a, b, 16u); }
/** est_mul_q16(a, sc) for a scale 0 <= sc <= 2^16 (same result): |a sc / 2^16|
 *  <= |a|, and a = INT32_MIN with sc = 2^16 gives INT32_MIN exactly, so the
 *  rounded product always fits int32: est_mul_b, no saturation. */
static inline int32_t est_mul_frac16(int32_t a, int32_t sc)
{
    return est_mul_b(a, sc, 16u);
}
/** Non-negative a, b: (a * b) / 2^k rounded, saturated to INT32_MAX. */
static inline int32_t est_mulu(int32_t a, int32_t b, uint32_t k)
{
    uint64_t p = (uint64_t)(uint32_t)a * (uint64_t)(uint32_t)b;
    p = (p + (((uint64_t)1 << k) >> 1)) >> k;
    p = (p > (uint64_t)INT32_MAX) ? (uint64_t)INT32_MAX : p;
    return (int32_t)p;
}
static inline int32_t est_mulu_q16(int32_t a, int32_t b) { return est_mulu(a, b, 16u); }
/** Non-negative a, b: (a * b) / 2^k rounded half up, NOT saturated: the
 *  same value as est_mulu for products proven below 2^(31 + k) - 2^(k - 1)
 *  (the caller states the bound); k in 1..32. */
static inline int32_t est_mulu_b(int32_t a, int32_t b, uint32_t k)
{
    uint64_t p = ((uint64_t)(uint32_t)a * (uint64_t)(uint32_t)b) + (((uint64_t)1 << k) >> 1);
    uint32_t r = (uint32_t)(p >> k);
    return (int32_t)r;
}
/* The one form of the 32-bit shifts by a count that is a constant or a
 * calibration constant (a Q format): est_shift_k applies the constants of
 * est_shift_consts, computed where the count is (folded by the compiler for
 * a constant count, once by init for the tables' and axes' Q formats:
 * tfm_est_tables_t sum_* / in_*), so every such shift is the same
 * arithmetic whether its constants come from the count or from init. */
/** Constants of est_shift_k for a shift sh in -31..31 (sh >= 0: x 2^sh,
 *  saturated; sh < 0: round(x / 2^-sh), ties up; |sh| > 31 as 31):
 *  left 1 for sh >= 0; n the count; for a left shift a = 2^(31-n) - 1 (the
 *  largest x whose x 2^n fits) and b = 2^n - 1 (the low bits filled for a
 *  high x: INT32_MAX); for a right shift a = 2^31 + 2^(n-1) (the unsigned
 *  bias plus the rounding half) and b = 2^31 >> n (the bias removed). */
typedef struct {
    uint32_t a;
    uint32_t b;
    uint32_t n;
    uint32_t left;
} est_shift_k_t;

/** The right-shift constants for a count r in 0..31 (est_rsh_k). */
static inline est_shift_k_t est_rsh_consts(uint32_t r)
{
    est_shift_k_t c;
    c.n = r & 31u;
    c.left = 0u;
    c.a = 0x80000000u + (((uint32_t)1u << c.n) >> 1);
    c.b = 0x80000000u >> c.n;
    return c;
}
static inline est_shift_k_t est_shift_consts(int32_t sh)
{
    est_shift_k_t c;
    if (sh >= 0) {
        c.n = (uint32_t)((sh < 31) ? sh : 31);
        c.left = 1u;
        c.a = 0x7FFFFFFFu >> c.n;
        c.b = ((uint32_t)1u << c.n) - 1u;
    } else {
        c = est_rsh_consts((uint32_t)((sh > -31) ? -sh : 31));
    }
    return c;
}
/** round(x / 2^n), ties up, with est_shift_consts' right-shift constants
 *  a, b: the unsigned bias keeps it free of shifts of negative values, and
 *  is removed in unsigned arithmetic (for n = 0, (int32_t)u - INT32_MIN
 *  overflowed int: found by tests/fuzz/fuzz_blob, frac_bits 1 tables);
 *  |x| <= 2^30. */
static inline int32_t est_rsh_k(int32_t x, uint32_t n, uint32_t a, uint32_t b)
{
    uint32_t v = (((uint32_t)x + a) >> n) - b;
    return (int32_t)v;
}
/** x 2^n saturated in 32 bits with est_shift_consts' left-shift constants
 *  (hi = a, fill = b): clamp to [-hi - 1, hi], shift, and for x > hi fill
 *  the low n bits (INT32_MAX; the mask form keeps gcc from branching on x):
 *  the same values as est_sat64(x 2^n), no 64-bit product. */
static inline int32_t est_lsh_k(int32_t x, uint32_t n, uint32_t a, uint32_t b)
{
    const int32_t hi = (int32_t)a;
    uint32_t u = ((uint32_t)est_clamp(x, -hi - 1, hi) << n) | ((0u - (uint32_t)(x > hi)) & b);
    return (int32_t)u;
}
/** The shift of constants c (est_shift_consts): the branch depends on the
 *  count only (a constant or a calibration constant), never on x. */
static inline int32_t est_shift_k(int32_t x, uint32_t left, uint32_t n, uint32_t a, uint32_t b)
{
    return (left != 0u) ? est_lsh_k(x, n, a, b) : est_rsh_k(x, n, a, b);
}
/** round(x / 2^r), ties up, 32-bit, r in 0..31, for |x| <= 2^30. */
static inline int32_t est_rsh32(int32_t x, uint32_t r)
{
    const est_shift_k_t c = est_rsh_consts(r);
    return est_rsh_k(x, c.n, c.a, c.b);
}
/** x * 2^sh (sh > 0, saturated) or round(x / 2^-sh) (sh < 0); sh in -31..31,
 *  |x| <= 2^30, for a shift that is a calibration constant (an axis or table
 *  Q format): the branch depends on the blob, never on x, so the instruction
 *  count is constant for a given calibration. */
static inline int32_t est_shift_cal(int32_t x, int32_t sh)
{
    const est_shift_k_t c = est_shift_consts(sh);
    return est_shift_k(x, c.left, c.n, c.a, c.b);
}

/** est_shift_cal(x, set->axis_shift[a]) for the input of scalar axis a
 *  (load, mu, pressure) with the axis's constants from init
 *  (est_shift_consts): no shift count, bound or mask computed per step. */
static inline int32_t est_shift_axis(const tfm_est_tables_t *set, uint32_t a, int32_t x)
{
    return est_shift_k(x, set->in_left[a], set->in_sh[a], set->in_a[a], set->in_b[a]);
}

/* ---- division (one UDIV, relative error <= ~3e-5) -------------------------- */

static inline uint32_t est_clz(uint32_t x)
{
    return (uint32_t)__builtin_clz(x | 1u); /* CLZ; x = 0 -> 31 */
}
/**
 * n * 2^k / d for n, d >= 0 (unsigned magnitudes), k in 0..31, saturated to
 * INT32_MAX.  d == 0: INT32_MAX if n > 0, 0 if n == 0.  Both operands are
 * normalized (CLZ) to 32 / 16 significant bits, the divisor rounded, one
 * UDIV, the quotient rounded, then scaled by a shift: relative error
 * <= 2^-15 in total, plus the final rounding.
 */
static inline int32_t est_div_u(uint32_t n, uint32_t d, int32_t k)
{
    uint32_t ln = est_clz(n);
    uint32_t ld = est_clz(d);
    uint32_t n1 = n << ln;                       /* [2^31, 2^32) or 0 */
    uint32_t dn = d << ld;                       /* [2^31, 2^32) or 0 */
    uint32_t d1 = (dn >> 16) + ((dn >> 15) & 1u);/* rounded, [2^15, 2^16] or 0 */
    uint32_t dz = (uint32_t)(d == 0u);           /* <=> d1 == 0 */
    uint32_t dd = d1 | dz;
    uint32_t q = n1 / dd;
    uint32_t rem = n1 - (q * dd);                 /* < dd <= 2^16 */
    q += (uint32_t)((rem << 1) >= dd);           /* round to nearest, ties up */
    int32_t e = k + (int32_t)ld - 16 - (int32_t)ln;
    uint32_t l = (uint32_t)est_clamp(e, 0, 15);
    uint32_t r = (uint32_t)est_clamp(-e, 0, 31);
    /* q <= 2^17 unless dz (then the result is INT32_MAX or, n == 0, q = 0):
     * the signed clamp (USAT) is min(q, 2^17 - 1) wherever it matters */
    uint32_t qs = (uint32_t)est_clamp((int32_t)q, 0, 0x1FFFF);
    uint32_t v = ((qs << l) + ((1u << r) >> 1)) >> r;
    /* n == 0 gives e <= 15 (ln = 31) and v = 0: only dz needs the n test */
    uint32_t over = (uint32_t)(e > 15) | (dz & (uint32_t)(n != 0u));
    v |= 0u - over;
    return (int32_t)est_umin(v, (uint32_t)INT32_MAX);
}
/**
 * 1 / D in Q4.28 for the slip denominator D (m/s, Q16.16) in [2^13, 2^24)
 * (D >= v_low / 2 >= 1/4 m/s by the configuration check, D <= 200 m/s by
 * the input clamps): est_div_u(2^16, D, 28)'s steps without the clamps it
 * needs for other operands.  clz(D) is 8..18, so the rounded divisor d1 is
 * in [2^15, 2^16] (never 0), the quotient of 2^31 by it <= 2^16 (no
 * quotient clamp) and the exponent clz - 3 in 5..15 (a left shift only, no
 * overflow flag); the final clamp stays (D = 2^13 gives 2^31).  The same
 * value as est_div_u for every D of the range (tests/core/
 * test_tfm_estimator_equiv.c, exhaustive).
 */
static inline int32_t est_recip_d_q28(int32_t D)
{
    uint32_t ld = est_clz((uint32_t)D);
    uint32_t dn = (uint32_t)D << ld;
    uint32_t d1 = (dn >> 16) + ((dn >> 15) & 1u);          /* [2^15, 2^16] */
    uint32_t q = 0x80000000u / d1;
    uint32_t rem = 0x80000000u - (q * d1);
    q += (uint32_t)((rem << 1) >= d1);
    uint32_t sh = (uint32_t)est_clamp((int32_t)ld - 3, 0, 15);
    return (int32_t)est_umin(q << sh, (uint32_t)INT32_MAX);
}
/**
 * 1 / (1 + kappa) in Q8.24 for opk = 1 + kappa (Q16.16) in [0, 5 2^16]
 * (kappa in [-1, 4]): est_div_u(2^16, opk, 24)'s steps without its
 * right-shift path and quotient clamp: clz(opk) >= 13, so the exponent
 * clz - 7 is >= 6 (a left shift only) and a non-zero divisor gives a
 * quotient <= 2^16; opk < 2^9 or 0 saturates to INT32_MAX.  The same value
 * as est_div_u for every opk of the range (test_tfm_estimator_equiv.c,
 * exhaustive).
 */
static inline int32_t est_recip_opk_q24(int32_t opk)
{
    uint32_t u = (uint32_t)opk;
    uint32_t ld = est_clz(u);
    uint32_t dn = u << ld;
    uint32_t d1 = (dn >> 16) + ((dn >> 15) & 1u);          /* [2^15, 2^16] or 0 */
    uint32_t dz = (uint32_t)(u == 0u);
    uint32_t dd = d1 | dz;
    uint32_t q = 0x80000000u / dd;
    uint32_t rem = 0x80000000u - (q * dd);
    q += (uint32_t)((rem << 1) >= dd);
    int32_t e = (int32_t)ld - 7;
    uint32_t v = q << (uint32_t)est_clamp(e, 0, 15);
    v |= 0u - ((uint32_t)(e > 15) | dz);
    return (int32_t)est_umin(v, (uint32_t)INT32_MAX);
}
/* ---- square root (two Newton steps, relative error <= 2^-15) -------------- */

/**
 * sqrt(x) for any uint64_t x (<= 2^32 - 1 result), to about 16 significant
 * bits: x is normalized by an even shift so its top 32 bits m lie in
 * [2^30, 2^32); y0 = (m / 2^15 + 2^16) / 3 (the chord of sqrt on [1, 4],
 * error <= 6 %) and two Newton steps y = (y + m / y) / 2 (error <= 2e-6,
 * plus the truncations) give sqrt(m) in [2^15, 2^16]; then one shift.
 * Constant time: two UDIV, no loop.
 */
static inline uint32_t est_sqrt_u64(uint64_t x)
{
    uint32_t hi = (uint32_t)(x >> 32);
    uint32_t lo = (uint32_t)x;
    uint32_t hz = (uint32_t)(hi == 0u);
    /* top word t and the next one u of x (x = t 2^32 + u, or t = lo if hi = 0) */
    uint32_t t = (uint32_t)est_sel(hz, (int32_t)lo, (int32_t)hi);
    uint32_t u = (uint32_t)est_sel(hz, 0, (int32_t)lo);
    uint32_t s1 = est_clz(t) & ~1u;                          /* even, 0..30 */
    uint32_t sh = s1 + (hz << 5);                            /* even, 0..62 */
    /* m = the top 32 bits of x << sh, in 32-bit shifts (s1 = 0 included) */
    uint32_t m = (t << s1) | ((u >> 1) >> (31u - s1));       /* [2^30, 2^32) or 0 */
    uint32_t y = ((m >> 15) + 65536u) / 3u;                  /* >= 21845 */
    y = (y + (m / y)) >> 1;
    y = (y + (m / y)) >> 1;
    y = est_umin(y, 65535u);
    /* sqrt(x) = sqrt(m) 2^(16 - sh/2); y <= 65535, so y 2^16 fits 32 bits
     * and the shift (0..31) needs no 64-bit arithmetic */
    return (y << 16) >> (sh >> 1);
}

/* ---- internal interfaces -------------------------------------------------- */

/**
 * Floor of Dugoff's friction decay 1 - As Vs, Q16.16 (0.6): the linear
 * decay (Dugoff, Fancher & Segel 1970) is fitted over the sliding speeds of
 * the table set's speed (lut_gen: 0 .. 0.3 x speed) and reaches 0 at
 * Vs = 1 / As (100 m/s for As = 0.01 s/m), where a sliding tire still
 * brakes: measured locked-wheel friction stays near 0.6 of the peak at
 * highway speeds (Burckhardt 1993 surfaces, mu(s = 1) / mu_peak: dry asphalt
 * 0.65, wet 0.64, snow 0.68).  The same floor bounds lut_gen's Dugoff law
 * (lg_friction.h, LG_FRICTION_DECAY_FLOOR).
 */
#define EST_DECAY_FLOOR_Q16 39322

/** Table slot of a table id (scalar id - 1, curve id - 32 + 16). */
#define EST_SLOT(id) ((((uint32_t)(id)) >= 32u) ? (((uint32_t)(id)) - 16u) : (((uint32_t)(id)) - 1u))

/** wk->raw[EST_ASD] after est_wheel_limits: As |Vx|, the friction decay per
 *  unit slip at the wheel's speed (FRICTION_DECAY times |Vx|), Q16.16, 0..8;
 *  the table's sum is read once (est_wheel_limits) and its slot reused, so
 *  the wheel's work area (tfm_est_step's frame) does not grow. */
#define EST_ASD EST_SLOT(TFM_TABLE_FRICTION_DECAY)

/** wk->raw[EST_RRS] after tfm_est_scalars: the trilinear sum of the optional
 *  ROLLING_RADIUS_SPEED table (0 when the set has none; its Q format
 *  set->opt_shift[0]), in the slot of HALF_LENGTH, which the step never reads
 *  (so the wheel's work area does not grow). */
#define EST_RRS EST_SLOT(TFM_TABLE_HALF_LENGTH)

/** wk->raw[EST_SLT] of the table model after tfm_est_scalars: the optional
 *  SLIDE_TURN table (Q16.16; 0 when the set has none, then
 *  tfm_est_curve_shares uses its default), in the slot of MU_STATIC, which
 *  the table model does not read (tfm_est_parse_tables points the slot at
 *  it; the wheel's work area does not grow). */
#define EST_SLT EST_SLOT(TFM_TABLE_MU_STATIC)

/** Number of scalar table slots (ids 1..16). */
#define EST_SCALAR_SLOTS 16u

/**
 * The (load, road friction) cell shared by every 3-D table of the set: the
 * scalar tables (third axis: pressure) and the curve tables (third axis:
 * |slip|) have the same load and road friction axes, so one cell and one set
 * of weights serve all of them.  Weights of the four (load, mu) corners in
 * UQ0.15, products of the two fractions rounded half up; the fourth,
 * w00 = 2^15 - w01 - w10 - w11 (est_lm_w00), may be -1 after rounding, and
 * the four sum to exactly 2^15 (a constant table interpolates exactly).
 */
typedef struct {
    uint16_t w01; /**< corner (load i, mu j+1), UQ0.15, 0..32768 */
    uint16_t w10; /**< corner (load i+1, mu j), UQ0.15, 0..32768 */
    uint16_t w11; /**< corner (load i+1, mu j+1), UQ0.15, 0..32768 */
    uint16_t row; /**< load index i * n_mu + mu index j, 0..4094: the row of
                       corner (i, j) in every table (its third axis innermost) */
} est_lm_cell_t;

/** The cell of the load and road friction prelookups (n_mu: length of the
 *  road friction axis, 2..64; the prelookups' index <= length - 2 and
 *  fraction <= 65536, as tfm_prelookup gives them). */
static inline void est_lm_cell(const tfm_prelookup_t *p_load, const tfm_prelookup_t *p_mu,
                               uint32_t n_mu, est_lm_cell_t *lm)
{
    const uint32_t f0 = p_load->fraction; /* UQ0.16, 0..65536 */
    const uint32_t g0 = 65536u - f0;
    const uint32_t f1 = p_mu->fraction;
    const uint32_t g1 = 65536u - f1;
    /* each product <= 2^32: rounded to UQ0.15, <= 32768 */
    lm->w11 = (uint16_t)((((uint64_t)f0 * f1) + 65536u) >> 17);
    lm->w10 = (uint16_t)((((uint64_t)f0 * g1) + 65536u) >> 17);
    lm->w01 = (uint16_t)((((uint64_t)g0 * f1) + 65536u) >> 17);
    lm->row = (uint16_t)((p_load->index * n_mu) + p_mu->index);
}

/** Weight of corner (load i, mu j), Q0.15, -1..32768. */
static inline int32_t est_lm_w00(const est_lm_cell_t *lm)
{
    return 32768 - (int32_t)lm->w11 - (int32_t)lm->w10 - (int32_t)lm->w01;
}

/** tfm_estimator_tables.c: parse and check a blob against a configuration. */
tfm_est_status_t tfm_est_parse_tables(tfm_est_tables_t *set, const tfm_blob_t *blob,
                                      const tfm_est_config_t *cfg, tfm_est_detail_t *detail);
/** The rolling radius' value from its trilinear sum (wk->raw keeps the sum
 *  for this slot, est_sum_q16) in Q(32-out_frac).out_frac, out_frac in
 *  16..28, saturated. */
static inline int32_t tfm_est_scalar_q(const tfm_est_tables_t *set, uint32_t slot,
                                       const int32_t *raw, int32_t out_frac)
{
    /* raw is the value in Q(fb + 15) (fb = 16 - shift); to Q(out_frac); the
     * shift is a calibration constant (est_shift_cal: select-only paths) */
    return est_shift_cal(raw[slot], out_frac - 31 + (int32_t)set->shift[slot]);
}
/**
 * A scalar table's trilinear sum (value in Q(frac_bits + 15), |sum| <= 2^30)
 * in Q16.16, as tfm_est_scalars stores it in wk->raw: est_rsh32(sum,
 * 15 - shift) (the scalar tables' frac_bits are >= 1, checked by init, so
 * one rounding right shift by frac_bits - 1) with the slot's constants from
 * init (sum_round, sum_rsh, sum_bias: no shift count or mask computed per
 * step; tests/core/test_tfm_estimator_sums.c, every slot); the identity for
 * the ROLLING_RADIUS slot, whose sum tfm_est_scalar_q takes to Q4.28.
 */
static inline int32_t est_sum_q16(const tfm_est_tables_t *set, uint32_t slot, int32_t sum)
{
    return est_rsh_k(sum, set->sum_rsh[slot], set->sum_round[slot], set->sum_bias[slot]);
}
/** Value of a scalar table (any slot but ROLLING_RADIUS), Q16.16: converted
 *  once per step by tfm_est_scalars (est_sum_q16). */
static inline int32_t tfm_est_scalar(const tfm_est_tables_t *set, uint32_t slot,
                                     const int32_t *raw)
{
    (void)set;
    return raw[slot];
}

/** tfm_estimator_slip.c */
/** atan(i / 256), i = 0..256, rad Q2.30 (the table of tfm_est_atan_q16). */
#define TFM_EST_ATAN_TABLE_SIZE 257u
extern const int32_t tfm_est_atan_table[TFM_EST_ATAN_TABLE_SIZE];
/** sin(i / 256), cos(i / 256), i = 0..256, Q2.30 (tables of tfm_est_sincos_q30). */
#define TFM_EST_TRIG_TABLE_SIZE 257u
extern const int32_t tfm_est_sin_table[TFM_EST_TRIG_TABLE_SIZE];
extern const int32_t tfm_est_cos_table[TFM_EST_TRIG_TABLE_SIZE];
/** atan(t), t Q16.16 (|t| <= 8), rad Q16.16; table of atan on [0, 1] + linear
 *  interpolation, 1/|t| for |t| > 1: |err| <= 2.0e-5 rad (tests/core/test_tfm_estimator_trig.c, every input). */
int32_t tfm_est_atan_q16(int32_t t_q16);
/** sin and cos of x (rad Q16.16, clamped to |x| <= 1) in Q2.30: tables + linear interpolation (|err| <= 1.9e-6).
 *  Inline: the slip phase's only call on the vehicle-velocity path (its frame). */
static inline void tfm_est_sincos_q30(int32_t x_q16, int32_t *sin_q30, int32_t *cos_q30)
{
    int32_t x = est_clamp(x_q16, -65536, 65536);
    uint32_t ax = est_uabs(x);                          /* 0..65536, Q16.16 */
    uint32_t i = est_umin(ax >> 8, 255u);               /* table cell */
    uint32_t f = ax - (i << 8);                         /* 0..256, Q0.8 */
    /* on [0, 1] rad sin rises and cos falls: both steps are positive and
     * below 2^22, so the products with f <= 256 fit 31 bits */
    uint32_t ds = (uint32_t)tfm_est_sin_table[i + 1u] - (uint32_t)tfm_est_sin_table[i];
    uint32_t dc = (uint32_t)tfm_est_cos_table[i] - (uint32_t)tfm_est_cos_table[i + 1u];
    int32_t s = tfm_est_sin_table[i] + (int32_t)(((ds * f) + 128u) >> 8);
    int32_t c = tfm_est_cos_table[i] - (int32_t)(((dc * f) + 128u) >> 8);
    *sin_q30 = est_signed(s, (uint32_t)(x < 0));        /* sin is odd, cos even */
    *cos_q30 = c;
}
/** sqrt(a^2 + b^2) in the Q format of a and b (saturated). */
int32_t tfm_est_hypot_q16(int32_t a, int32_t b);

/** Slip quantities of one wheel (normalized by Fz where noted). */
typedef struct {
    int32_t kappa;     /**< slip ratio, Q8.24, -1..4 */
    int32_t tan_alpha; /**< tan(alpha), Q8.24, +-7 */
    int32_t px;        /**< cx kappa, Q12.20 (normalized longitudinal stiffness force) */
    int32_t py;        /**< cy tan(alpha) - cgamma gamma, Q12.20 (internal lateral axis: +tan alpha) */
    int32_t r;         /**< 1 / (1 + kappa), Q8.24, saturated at 128 */
    int32_t mu;        /**< model friction, Q8.24 */
    int32_t opk;       /**< 1 + kappa, Q16.16, >= 0 */
    int32_t inv3mu;    /**< 1 / (3 mu), Q16.16, saturated */
    int32_t camber_py; /**< cgamma gamma, Q12.20 (the camber part of py); Dugoff / Gim, after
                            est_wheel_brush has formed py: |(kappa, tan alpha)| (Q8.24), the
                            magnitude of the sliding direction (est_brush_combine; one field:
                            the step's frame) */
    int32_t alpha;     /**< slip angle atan(tan_alpha), rad, Q16.16, +-pi/2 (after relaxation) */
} est_slip_t;

/** Normalized forces (per unit Fz) on the internal axes: fx along +kappa,
 *  fy along +tan(alpha) (Fy = -fy Fz), mz = trail * fy in m (Mz = mz Fz). */
typedef struct {
    int32_t fx;  /**< Q8.24 */
    int32_t fy;  /**< Q8.24 */
    int32_t mz;  /**< Q8.24, m */
} est_force_t;

/** One wheel's values passed between the phases of its step (tfm_estimator.c),
 *  in tfm_est_step's frame (its flags so far are in the wheel's output). */
typedef struct {
    int32_t raw[EST_SCALAR_SLOTS]; /**< the scalar tables' values, Q16.16 (tfm_est_scalars, est_sum_q16;
                                        ROLLING_RADIUS: its trilinear sum); from est_wheel_limits on,
                                        the FRICTION_DECAY slot holds As |Vx| instead (EST_ASD) */
    int32_t fz;        /**< vertical load, N, Q20.12, 0..TFM_EST_FZ_MAX_Q12 */
    int32_t mu_road;   /**< road friction potential, Q16.16, 0..2 */
    int32_t lim_b;     /**< friction limit per unit Fz, braking, Q8.24, >= 0 */
    int32_t lim_d;     /**< driving, Q8.24, >= 0 */
    int32_t lim_l;     /**< lateral, Q8.24, >= 0 */
    int32_t D;         /**< slip denominator, m/s, Q16.16, >= v_low / 2 (from est_wheel_slip on;
                            before it |Vx| of the wheel or vehicle, 0..100: est_wheel_limits) */
    int32_t re_q28;    /**< rolling radius, m, Q4.28, 0.1..2 (after est_wheel_slip: the signed lateral
                            peak slip angle of tfm_est_curve_fy0, Q16.16) */
    est_lm_cell_t lm;  /**< (load, road friction) cell of every table (est_wheel_cells) */
} est_wheel_work_t;

/**
 * Trilinear sums of every scalar table present in the set (data != NULL) at
 * the grid cell given by the wheel's (load, road friction) cell wk->lm
 * (est_lm_cell) and the pressure prelookup, into wk->raw: the sum over the 8
 * corners of value x weight, the weights in Q0.15 summing to exactly 2^15,
 * i.e. the value in Q(frac_bits + 15) (|sum| <= 2^30), converted once to
 * Q16.16 (est_sum_q16; ROLLING_RADIUS: the sum); 0 for an absent slot.
 * The corner offsets and weights are computed once and kept in registers
 * for all tables (the loop's branch depends on the configuration only).
 */
void tfm_est_scalars(const tfm_est_tables_t *set, const tfm_prelookup_t *p_pressure,
                     est_wheel_work_t *wk);

/** All ones if no needed input is invalid (invalid = TFM_IN_* bits), else 0:
 *  the mask that keeps or zeroes the outputs (est_keep). */
static inline uint32_t est_valid_mask(uint32_t invalid)
{
    return 0u - (uint32_t)(invalid == 0u);
}

/** Road scale of the peak friction, Q8.24, 0..1: mu_road / (lowest mu
 *  breakpoint) up to 1 (the peaks and curves go to 0 with mu_road). */
static inline int32_t est_mu_scale(const tfm_est_tables_t *set, int32_t mu_road_q16)
{
    return est_min(est_mulu(mu_road_q16, set->inv_mu_lo_q16, 8u), EST_ONE_Q24);
}

/**
 * First-order relaxation-length dynamics of slip for one 1 ms step
 * (Pacejka 2012, sec. 7.2: sigma dk'/dt + |Vx| k' = |Vx| k, discretized
 * exactly as k' += min(D dt / sigma, 1) (k - k')): s->kappa and s->tan_alpha
 * (Q8.24) in, replaced by the relaxed values; the state (Q4.28) is advanced,
 * or restarted from 0 when keep is 0 (an invalid input, est_valid_mask).
 * wk->D is the slip denominator (m/s, Q16.16), sigma the RELAX_X / RELAX_Y
 * tables (wk->raw) clamped to relax_min .. 10 m.  (tfm_estimator_slip.c)
 */
void tfm_est_relax(const tfm_est_tables_t *set, const tfm_est_config_t *cfg,
                   const est_wheel_work_t *wk, uint32_t keep, tfm_est_wheel_state_t *state,
                   est_slip_t *s);

/**
 * Brush-theory combined slip (Pacejka 2012 sec. 3.2.3; Gim & Nikravesh 1990
 * combined form): the adhesion part of the force along the stiffness-weighted
 * theoretical slip K sigma = (px, py) / (1 + kappa), the sliding part, of
 * magnitude ms, opposing the sliding velocity of the contact, whose
 * direction is that of the slips (kappa, tan alpha) (camber deflects the
 * tread; it does not make the contact slide):
 *   f = (px, py) wa + ms (kappa, tan alpha) / |(kappa, tan alpha)|
 * wa (Q8.24) is the adhesion weight of the model divided by 1 + kappa, ms
 * (Q8.24) the sliding force per unit Fz; s->camber_py holds
 * |(kappa, tan alpha)| (Q8.24, est_wheel_brush).  At zero slip the quotient
 * is 0 or saturates against zero slips: the sliding part is then 0.
 */
static inline void est_brush_combine(const est_slip_t *s, int32_t wa, int32_t ms, est_force_t *f)
{
    /* ms / |slip| in Q16.16: large when camber makes ms with little slip */
    int32_t rs = est_div_u((uint32_t)est_max(ms, 0), (uint32_t)s->camber_py, 16);
    /* no saturation (est_mul_b, a plain sum; the values of est_mul and
     * est_sat64): the adhesion part |(px, py) wa| <= |K sigma| r lambda^2
     * <= mu / 2 (Dugoff: lambda = min(mu / (2 |K sigma| r), 1); Gim: 3 mu z
     * (1 - z)^2 <= 4 mu / 9; r saturated below 1 / (1 + kappa) only lowers
     * it), the sliding part |kappa rs| <= ms (1 + 2^-14) (|kappa| <= the
     * hypot |slip| to its rounding; a saturated rs = 2^31 - 1 means
     * |slip| < ms 2^-15), and mu <= 8 (MU_STATIC <= 4, mu_road <= 2): each
     * term below 2^27.1, the sum below 2^28 in Q8.24 */
    f->fx = est_mul_b(s->px, wa, 20u) + est_mul_b(s->kappa, rs, 16u);
    f->fy = est_mul_b(s->py, wa, 20u) + est_mul_b(s->tan_alpha, rs, 16u);
}

/** l_n^3 = (1 - min(z, 1))^3 for the normalized slip z (Q16.16, >= 0), Q16.16. */
static inline int32_t est_ln_cubed(int32_t z)
{
    int32_t ln = EST_ONE_Q16 - est_min(z, EST_ONE_Q16);
    /* ln in [0, 1] (Q16.16): the products are <= 2^32, their Q16.16 results
     * <= 2^16, no saturation (est_mulu_b = est_mulu_q16 here) */
    return est_mulu_b(est_mulu_b(ln, ln, 16u), ln, 16u);
}
/**
 * Brush aligning moment (Pacejka 2012 sec. 3.2: Mz = -mu Fz a theta sigma
 * (1 - |theta sigma|)^3, the trail a / 3 at zero slip) per unit Fz and per
 * unit zero-slip trail t0, Q8.24: py r l_n^3 for l_n^3 = ln3 (Q16.16,
 * est_ln_cubed of the normalized slip z = |K sigma| / (3 mu)), py Q12.20,
 * r = 1 / (1 + kappa) (Q8.24; 1 for the pure lateral slip of
 * TFM_EST_COMBINE_ELLIPSE).  The models form it (they have z, and Gim
 * l_n^3, at hand) into f->mz; the step multiplies by t0 (the TRAIL table):
 * mz = t0 py r l_n^3 (m, Q8.24).
 */
static inline int32_t est_brush_mz_unit(int32_t py, int32_t ln3, int32_t r)
{
    int32_t w = est_mulu_q16(ln3, r);                               /* Q8.24 */
    /* py w cannot saturate: w = 0 unless z < 1, i.e. |py| r <= ks r
     * < 3 mu (mu < 8: mus <= 4, mu_road <= 2), so |py w| < 24 2^44 and
     * the Q8.24 result < 2^28.6 (est_mul_b: no saturating select,
     * which gcc compiles to a data-dependent branch here) */
    return est_mul_b(py, w, 20u);                                  /* Q8.24 */
}

/** tfm_estimator_dugoff.c: forces and, in f->mz, the brush aligning moment
 *  per unit trail (est_brush_mz_unit). */
void tfm_est_dugoff(const est_slip_t *s, uint32_t combine, est_force_t *f);
/** tfm_estimator_gim.c: Gim brush, forces and, in f->mz, the brush aligning
 *  moment per unit trail (est_brush_mz_unit): TFM_EST_COMBINE_BRUSH
 *  (tfm_est_gim_brush), NATIVE or ELLIPSE (tfm_est_gim; its frame with
 *  gim_ratio's, and the brush form's alone, each within the step's stack
 *  goal: tfm_est_step's 192 bytes + 64). */
void tfm_est_gim_brush(const est_slip_t *s, est_force_t *f);
void tfm_est_gim(const est_slip_t *s, uint32_t combine, est_force_t *f);
/** tfm_estimator_ellipse.c: scale onto the friction ellipse (forces and
 *  limits in Q8.24); returns utilization Q16.16. */
int32_t tfm_est_ellipse(est_force_t *f, int32_t fx_lim_brake, int32_t fx_lim_drive,
                        int32_t fy_lim);
/** tfm_estimator_curve.c: table-curve model at the wheel's (load, road
 *  friction) cell wk->lm and road friction wk->mu_road, slip s: fx from the
 *  braking / driving curve at |kappa| (tfm_est_curve_fx), fy (with the
 *  camber term s->camber_py) and mz from the lateral and trail curves at
 *  |alpha| (tfm_est_curve_fy); each returns TFM_ST_TABLE_EDGE if its slip is
 *  beyond the curve's axis, else 0.  Two functions: each one's frame on top
 *  of the step's stays within the step's stack goal. */
uint32_t tfm_est_curve_fx(const tfm_est_tables_t *set, const est_wheel_work_t *wk,
                          int32_t kappa_q24, int32_t g_q16, est_force_t *f);
uint32_t tfm_est_curve_fy(const tfm_est_tables_t *set, const est_wheel_work_t *wk,
                          int32_t alpha_q16, int32_t camber_py, int32_t g_q16, est_force_t *f);
/* curve_fx / _fy: g_q16 scales the curves (the sliding-speed friction,
 * tfm_estimator_curve.c); curve_fy's sign of Fy is that of alpha_q16. */

/**
 * The lateral force at zero slip angle of the optional FY_BRAKE_CURVE /
 * FY_DRIVE_CURVE tables (tfm_tables.h; call only when the set has them):
 * the tire's ply-steer and conicity force and the lateral force its slip
 * ratio makes (MF-Tyre 6.1 / Pacejka 2012 sec. 4.3.2: SVy and Kya SHy of
 * 4.E19-4.E29 at alpha = 0, weighted by G_yk, plus SVyk of 4.E58-4.E67),
 * which the odd tables of the model cannot hold, read at the slip ratio
 * s->kappa (|kappa| clamped to the axis without a flag: the force holds its
 * edge value, as the Magic Formula clamps kappa to KPUMAX), scaled like the
 * curves below the lowest road friction breakpoint, and faded out with the
 * slip angle: times (1 - min(|alpha| / alpha_pk, 1))^2 (alpha_pk the lateral
 * peak slip angle, Q16.16, in wk->re_q28 (est_wheel_slip, after the radius
 * is used), negative for a wheel on the right (wheel_y < 0), whose tire is
 * the mirrored one (the opposite force); the offsets shift the curve
 * near alpha = 0, and beyond the peak the shifted curve's even part is
 * small), then held within the lateral friction limit wk->lim_l and added
 * to f->fy (Q8.24, internal axis: Fy = -fy Fz).
 */
void tfm_est_curve_fy0(const tfm_est_tables_t *set, const est_wheel_work_t *wk, const est_slip_t *s,
                       est_force_t *f);
/** Table model, TFM_EST_COMBINE_ELLIPSE: the slips of the curves, kappa / g
 *  into s->mu (Q8.24, signed) and atan(|tan alpha| / g) into s->r (Q16.16,
 *  with the sign of tan alpha), g into s->opk (the sliding-speed friction, tfm_estimator_curve.c). */
void tfm_est_curve_slips(const est_wheel_work_t *wk, est_slip_t *s);
/**
 * Table model, TFM_EST_COMBINE_BRUSH (normalized slip, Pacejka 2012 sec.
 * 3.2.3 / 4.3.3): tfm_est_curve_equiv before the curves, tfm_est_curve_combine
 * after them.  equiv: the combined normalized slip |K sigma| =
 * |(cx kappa, cy tan(alpha))| / (1 + kappa) (per unit Fz, Q12.20, into
 * s->inv3mu), the theoretical slips of the pure-slip curves with the same
 * |K sigma| (|sigma_x| = |K sigma| / cx -> kappa_e = sigma / (1 + sigma)
 * braking, sigma / (1 - sigma) driving (<= 4), tan(alpha_e) = |K sigma| / cy)
 * into s->mu (kappa_e, Q8.24, with the sign of kappa) and s->r (alpha_e,
 * rad Q16.16, with the sign of tan(alpha)), s->px = cx kappa, s->py =
 * cy tan(alpha) (Q12.20, no camber); the equivalent slips are those of
 * |K sigma| / g (the sliding-speed friction, tfm_estimator_curve.c), g into s->opk (Q16.16: the curves'
 * scale, tfm_est_curve_fx / _fy).  combine (after tfm_est_curve_shares,
 * whose direction u it takes from s->mu, s->r): |F| = the radius of the
 * ellipse with semi-axes Fx0(kappa_e), Fy0(alpha_e) (the curves) in the
 * direction u, Fx0 Fy0 / |(Fy0 ux, Fx0 uy)|, applied along u (K sigma in
 * adhesion, against the sliding velocity at full sliding, |F| there the
 * anisotropic friction mu(theta) Fz of that direction), then the camber
 * term, mz = trail fy, and s->mu = s->r = s->inv3mu = 0 again.
 */
/** Before tfm_est_curve_equiv: the sliding-speed friction g (Q16.16,
 *  0.6..1) into s->opk (tfm_estimator_curve.c; its own frame). */
void tfm_est_curve_speed(const est_wheel_work_t *wk, est_slip_t *s);
void tfm_est_curve_equiv(const tfm_est_tables_t *set, const est_wheel_work_t *wk, est_slip_t *s);
/** After tfm_est_curve_equiv (which leaves tan(alpha_e), Q16.16, in s->r):
 *  alpha_e = atan of it with the sign of tan(alpha) into s->r (its own
 *  frame: the atan's call does not stack on equiv's). */
void tfm_est_curve_equiv_alpha(est_slip_t *s);
void tfm_est_curve_combine(est_slip_t *s, est_force_t *f);
/** Between the curves and tfm_est_curve_combine: the adhesion and sliding
 *  shares wa, ws of the brush at psi = |K sigma| / (3 mu_peak) and the
 *  force's direction u = unit(wa u_a + ws u_s) (u_a along K sigma, u_s along
 *  (kappa, tan alpha), against the sliding velocity) into s->mu, s->r
 *  (Q16.16; tfm_estimator_curve.c; two frames, each within the step's stack
 *  goal); the turning share from the set's SLIDE_TURN table where it has one. */
void tfm_est_curve_shares(const tfm_est_tables_t *set, const est_wheel_work_t *wk, est_slip_t *s);

#endif /* TFM_ESTIMATOR_PRIV_H */
