/**
 * @file tfm_vse_priv.h
 * @brief Private to core/tfm_vse*.c: the inline arithmetic of the step
 *        path (rounding right shift ties toward +infinity as tfm_fixp.h,
 *        branch-free selects), the uniform-grid lookup of the friction
 *        model, and the interface between tfm_vse.c and tfm_vse_mu.c.
 *
 * Inline because the step calls them a few hundred times and an
 * out-of-line call costs as much as the operation on Cortex-M4.
 * vse_mulr / vse_asr do not saturate: every use has operands whose ranges
 * the caller bounds (clamped inputs, state held in range) so that the
 * result fits int32; the comment at each use names the bound.  vse_mul
 * saturates (tfm_mul_q) and is for init and unbounded products.
 * No shift of a negative value: signed right shifts go through an unsigned
 * bias (2^63 or 2^31).  Implements no published equation.
 */
#ifndef TFM_VSE_PRIV_H
#define TFM_VSE_PRIV_H

#include <stdint.h>
#include "tfm_vse.h"

#define VSE_ONE_Q16 65536
#define VSE_INITIALIZED 0x45535654u /* "TVSE" */

static inline int32_t vse_min(int32_t a, int32_t b) { return (a < b) ? a : b; }
static inline int32_t vse_max(int32_t a, int32_t b) { return (a > b) ? a : b; }
static inline uint32_t vse_umin(uint32_t a, uint32_t b) { return (a < b) ? a : b; }
/** tfm_clamp_s32 for lo <= hi. */
static inline int32_t vse_clamp(int32_t x, int32_t lo, int32_t hi) { return vse_min(vse_max(x, lo), hi); }
/** c (0 or 1) ? a : b, by a mask (no branch: the step's instruction count
 *  must not depend on c). */
static inline int32_t vse_sel(uint32_t c, int32_t a, int32_t b)
{
    const uint32_t m = 0u - (c & 1u);
    const uint32_t ua = (uint32_t)a;
    const uint32_t ub = (uint32_t)b;
    const uint32_t r = ub ^ ((ua ^ ub) & m);
    return (int32_t)r;
}
/** c (0 or 1) ? a : b on unsigned words. */
static inline uint32_t vse_usel(uint32_t c, uint32_t a, uint32_t b) { return b ^ ((a ^ b) & (0u - (c & 1u))); }
/** 1 if a < b, else 0: the sign of the 64-bit difference (no branch). */
static inline uint32_t vse_lt(int32_t a, int32_t b)
{
    const int64_t a64 = a;
    const int64_t b64 = b;
    const int64_t diff = a64 - b64;
    const uint64_t d = (uint64_t)diff;
    return (uint32_t)(d >> 63);
}
/** 1 if a > b / a >= b / a <= b, else 0. */
static inline uint32_t vse_gt(int32_t a, int32_t b) { return vse_lt(b, a); }
static inline uint32_t vse_ge(int32_t a, int32_t b) { return vse_lt(a, b) ^ 1u; }
static inline uint32_t vse_le(int32_t a, int32_t b) { return vse_lt(b, a) ^ 1u; }
/** vse_lt .. vse_le where the caller bounds |a - b| < 2^31 (the comment at
 *  each use names the ranges): the sign of the 32-bit difference, two
 *  instructions instead of a 64-bit one. */
static inline uint32_t vse_ltr(int32_t a, int32_t b) { return ((uint32_t)a - (uint32_t)b) >> 31; }
static inline uint32_t vse_gtr(int32_t a, int32_t b) { return vse_ltr(b, a); }
static inline uint32_t vse_ger(int32_t a, int32_t b) { return vse_ltr(a, b) ^ 1u; }
static inline uint32_t vse_ler(int32_t a, int32_t b) { return vse_ltr(b, a) ^ 1u; }
/** 1 if a < b on unsigned words. */
static inline uint32_t vse_ult(uint32_t a, uint32_t b)
{
    const uint64_t d = (uint64_t)a - (uint64_t)b;
    return (uint32_t)(d >> 63);
}
/** 1 if x != 0u, else 0 (no branch). */
static inline uint32_t vse_nz(uint32_t x)
{
    const uint64_t s = (uint64_t)x + 0xFFFFFFFFu;
    return (uint32_t)(s >> 32);
}
/** 1 if x == y, else 0. */
static inline uint32_t vse_eq(int32_t x, int32_t y) { return vse_nz((uint32_t)x ^ (uint32_t)y) ^ 1u; }
/** |x| for x > INT32_MIN. */
static inline int32_t vse_abs(int32_t x) { return (x < 0) ? -x : x; }

/** round(x / 2^n), ties up, 1 <= n <= 31, x > INT32_MIN + 2^30 (tfm_sat_shift_s32(x, -n)
 *  where no saturation is possible). */
static inline int32_t vse_asr(int32_t x, uint32_t n)
{
    const uint32_t bias = 0x80000000u;
    const uint32_t u = ((uint32_t)x + bias) + (1u << (n - 1u));
    const uint32_t q = u >> n;
    const uint32_t b = bias >> n;
    return (int32_t)q - (int32_t)b;
}

/** (a b + 2^(n-1) + 2^63) / 2^n, the biased rounded product of vse_mulr and
 *  vse_mul (1 <= n <= 62): its value minus 2^(63-n) is round(a b / 2^n). */
static inline uint64_t vse_prod_biased(int32_t a, int32_t b, uint32_t n)
{
    const uint64_t bias = (uint64_t)1u << 63;
    const int64_t a64 = a;
    const int64_t b64 = b;
    const int64_t p = a64 * b64;
    const uint64_t up = (uint64_t)p;
    const uint32_t sh = n - 1u;
    const uint64_t half = (uint64_t)1u << sh;
    const uint64_t u = (up + bias) + half;
    return u >> n;
}

/** round(a b / 2^n), ties up, 1 <= n <= 62, |a b| < 2^62 and the result
 *  within int32 (tfm_mul_q where it does not saturate). */
static inline int32_t vse_mulr(int32_t a, int32_t b, uint32_t n)
{
    const uint64_t bq = ((uint64_t)1u << 63) >> n;
    const uint64_t d = vse_prod_biased(a, b, n) - bq; /* two's complement of the result */
    const uint32_t lo = (uint32_t)d;
    return (int32_t)lo;                               /* the result is within int32 (caller's bound) */
}

/** tfm_mul_q(a, b, n), 1 <= n <= 62: saturated (init and unbounded products). */
static inline int32_t vse_mul(int32_t a, int32_t b, uint32_t n)
{
    const uint64_t bq = ((uint64_t)1u << 63) >> n;
    const uint64_t q = vse_prod_biased(a, b, n);      /* biased result, 0 .. 2^(64-n) */
    const uint64_t hi = bq + 0x7FFFFFFFu;
    const uint64_t lo = bq - 0x80000000u;
    const uint64_t c = (q > hi) ? hi : ((q < lo) ? lo : q);
    const uint32_t r = (uint32_t)c - (uint32_t)bq;
    return (int32_t)r;
}

/** Linear interpolation on a uniform grid of n points at x (Q16.16 on a
 *  grid step of 2^s raw units, 1 <= s <= 14): x clamped to the grid, the
 *  table values raw (any Q format), the result in that format.  Constant
 *  time: one index, two loads, one multiply. */
static inline int32_t vse_grid(const uint16_t *tab, uint32_t n, int32_t x, uint32_t s)
{
    const uint32_t top_u = (n - 1u) << s;
    const int32_t top = (int32_t)top_u - 1;
    const uint32_t xc = (uint32_t)vse_clamp(x, 0, top);
    const uint32_t i = xc >> s;
    const uint32_t one = 1u;
    const uint32_t f_u = xc & ((one << s) - 1u);
    const uint32_t y0 = tab[i];
    const uint32_t y1 = tab[i + 1u];
    /* y0 + round((y1 - y0) f / 2^s) as (y0 (2^s - f) + y1 f + 2^(s-1)) / 2^s:
     * the sum is >= 0 and < 2^(s+17) (s <= 14: no wrap); the difference
     * product wraps modulo 2^32 to the same sum */
    const uint32_t sum = (y0 << s) + ((y1 - y0) * f_u) + (one << (s - 1u));
    const uint32_t q = sum >> s;
    return (int32_t)q;
}

/** Parse the friction model's tables (tfm_vse_mu.c). fz_static_q12 per
 *  axle; radius_q28 gets the table's rolling radius per axle at the static
 *  load and dr_dfz_q28 its slope over load (m per N, Q4.28). */
tfm_vse_status_t tfm_vse_mu_parse(tfm_vse_mu_model_t *m, const tfm_blob_t *blob,
                                  const int32_t fz_static_q12[2], int32_t tire_kpa_nom_q16,
                                  int32_t radius_q28[2], int32_t dr_dfz_q28[2]);

/** What the friction update of one wheel reads (tfm_vse.c fills it). */
typedef struct {
    int32_t fx_q12;        /* torque-balance force, N */
    int32_t fz_q12;        /* load, N, >= 0 */
    int32_t kappa_q16;     /* slip at the force's instant */
    int32_t kappa_prev_q16;/* slip of the wheel's previous update (4 ms before) */
    int32_t t2_q12;        /* net wheel torque through the filter, N m (< 0 braking) */
    int32_t jw_q12;        /* J dOmega/dt, N m */
    int32_t err_q12;       /* bound of the force's error (brake-gain and inertia terms), N, >= 0 */
    int32_t kerr_q16;      /* bound of the slip's error (reference speed, radius), Q16.16, 0..0.25 */
    int32_t tire_kpa_q16;  /* inflation pressure (clamped) */
    uint32_t axle;         /* 0 front, 1 rear */
    uint32_t gate;         /* 1: the values may update mu_hat */
    uint32_t ub_gate;      /* 1: the force may also lower it by the upper bound (the pressure signal plausible) */
} vse_mu_in_t;

/** The friction update of one wheel (tfm_vse_mu.c, item 4 of tfm_vse.h):
 *  updates *mu_q16, *conf_q16 and returns TFM_VSE_W_MU_* flags of this
 *  update (UPDATED, ABOVE, BELOW).  Constant instruction count. */
uint32_t tfm_vse_mu_update(const tfm_vse_mu_model_t *m, const tfm_vse_config_t *cfg,
                           const vse_mu_in_t *in, int32_t *mu_q16, int32_t *conf_q16);

/** The gentle-braking cue's grids (tfm_vse_mu_model_t.cue_*) from the
 *  braking curve table m holds (after tfm_vse_mu_parse): sets m->cue_ready.
 *  Off the step path (tfm_vse_background's slice). */
void tfm_vse_mu_cue_build(tfm_vse_mu_model_t *m);

/** The gentle-braking cue (tfm_vse_mu.c, item 4 (e) of tfm_vse.h) of the
 *  step's slot wheel (est->tick mod TFM_VSE_SLOTS), after its friction
 *  update and before est->tick advances; out: this step's vehicle outputs
 *  (TFM_VSE_V_FREE_ROLL).  Updates est->gentle and the wheel's mu_hat and
 *  confidence; returns TFM_VSE_W_MU_UPDATED when it moved them.  Constant
 *  instruction count. */
uint32_t tfm_vse_mu_gentle(tfm_vse_t *est, const tfm_vse_output_t *out);

#endif /* TFM_VSE_PRIV_H */
