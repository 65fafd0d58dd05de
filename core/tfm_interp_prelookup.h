/**
 * @file tfm_interp_prelookup.h
 * @brief The body of tfm_prelookup (tfm_interp.h) as a static inline
 *        function that writes its result through a pointer, for the
 *        estimator's step (core/tfm_estimator.c, three axes per wheel; the
 *        compiler may keep it a local function); tfm_interp.c defines
 *        tfm_prelookup with it, so both give the same result for every
 *        input.  Contract, cost and exactness: tfm_interp.h / tfm_interp.c.
 *
 * Implements no published equation (breakpoint search, as Simulink's
 * "Prelookup" block).
 */
#ifndef TFM_INTERP_PRELOOKUP_H
#define TFM_INTERP_PRELOOKUP_H

#include <stdint.h>
#include "tfm_interp.h"

/* ---- branch-free helpers (ternaries that compile to IT blocks on Thumb-2;
 *      checked in the disassembly of the m4 build) -------------------------- */

static inline uint32_t tfm_ip_min_u32(uint32_t a, uint32_t b)
{
    return (a < b) ? a : b;
}

static inline uint32_t tfm_ip_max_u32(uint32_t a, uint32_t b)
{
    return (a > b) ? a : b;
}

static inline int32_t tfm_ip_min_s32(int32_t a, int32_t b)
{
    return (a < b) ? a : b;
}

static inline int32_t tfm_ip_max_s32(int32_t a, int32_t b)
{
    return (a > b) ? a : b;
}

/**
 * Fraction round(rem * 2^16 / d) in UQ0.16, 0..65536.
 * For a valid axis rem is 0..d and d 1..TFM_AXIS_MAX_INTERVAL, so
 * rem * 2^16 + d/2 < 2^32.  For an invalid axis the guards keep the result
 * defined (the callers force d >= 1; fraction <= 65536), though meaningless.
 */
static inline uint32_t tfm_ip_cell_fraction(uint32_t rem, uint32_t d)
{
    /* d >= 1 here: both paths of tfm_prelookup guard it */
    uint32_t f = ((rem << 16) + (d >> 1)) / d;
    return tfm_ip_min_u32(f, TFM_FRACTION_ONE);
}

/**
 * tfm_prelookup's body, inline (the estimator's step calls it for three
 * axes per wheel; contract in tfm_interp.h).  The result is written through
 * out rather than returned: a returned 12-byte struct is assembled in memory
 * by gcc on x86-64 and read back in one 8-byte load, a store-forwarding
 * stall on every call.
 */
/* Always inlined when optimizing (gcc, clang): a call would hold the result
 * in the caller's frame, and the estimator's curve phases have 64 bytes of
 * stack in all (tfm_estimator_curve.c).  -O0 builds (coverage) keep the
 * compiler's choice. */
#if defined(__GNUC__) && defined(__OPTIMIZE__)
#define TFM_IP_INLINE __attribute__((always_inline))
#else
#define TFM_IP_INLINE
#endif
static inline TFM_IP_INLINE void tfm_prelookup_into(const tfm_axis_t *axis, int32_t x,
                                                    tfm_prelookup_t *out)
{
    const int32_t *bp = axis->breakpoints;
    /* length < 2 is treated as 2 so that n - 2 cannot wrap; every read below
     * is inside bp[0 .. n-1] */
    uint32_t n = tfm_ip_max_u32(axis->length, 2u);
    uint32_t last_cell = n - 2u;
    int32_t lo = bp[0];
    int32_t hi = bp[n - 1u];

    /* clamp and flag (written as independent selects: merging them into
     * one if/else lets gcc emit a branch) */
    uint32_t is_low = (uint32_t)(x < lo);
    uint32_t is_high = (uint32_t)(x > hi);
    int32_t xc = tfm_ip_min_s32(tfm_ip_max_s32(x, lo), hi);
    uint32_t clamped = is_low | (is_high << 1);
    uint32_t index;
    uint32_t d;   /* cell width, raw axis units */
    uint32_t rem; /* xc - bp[index], raw axis units */

    if (axis->uniform != 0u) {
        /* constant-time index: (xc - bp0) / interval (one 32-bit UDIV);
         * the remainder by MLS reuses the same interval */
        d = tfm_ip_max_u32((uint32_t)bp[1] - (uint32_t)lo, 1u);
        uint32_t off = (uint32_t)xc - (uint32_t)lo;
        index = tfm_ip_min_u32(off / d, last_cell);
        rem = off - (index * d);
    } else {
        /* Branch-free binary search ("lower bound" with a shrinking window),
         * exactly TFM_AXIS_SEARCH_STEPS steps.  Invariant: bp[base] <= xc and
         * the answer (largest cell i in 0..n-2 with bp[i] <= xc) is in
         * [base, base+len-1].  The window starts as the n-1 cells, so
         * xc == bp[n-1] lands in cell n-2 with no final clamp.
         * 63 -> 32 -> 16 -> 8 -> 4 -> 2 -> 1 takes 6 halvings; for a shorter
         * axis the window reaches 1 earlier and the remaining steps have
         * half = 0 (no-ops).  Reads stay at base + half <= base + len - 1
         * <= n - 2. */
        uint32_t base = 0u;
        uint32_t len = n - 1u;
        uint32_t half;
#define TFM_SEARCH_STEP()                                   \
        half = len >> 1;                                    \
        base += (bp[base + half] <= xc) ? half : 0u;        \
        len -= half
        TFM_SEARCH_STEP(); /* 1 */
        TFM_SEARCH_STEP(); /* 2 */
        TFM_SEARCH_STEP(); /* 3 */
        TFM_SEARCH_STEP(); /* 4 */
        TFM_SEARCH_STEP(); /* 5 */
        /* 6 = TFM_AXIS_SEARCH_STEPS (the window size is not needed after it) */
        half = len >> 1;
        base += (bp[base + half] <= xc) ? half : 0u;
#undef TFM_SEARCH_STEP
        index = base;
        uint32_t b0 = (uint32_t)bp[index];
        d = tfm_ip_max_u32((uint32_t)bp[index + 1u] - b0, 1u); /* >= 1 for a valid axis */
        rem = (uint32_t)xc - b0;
    }

    out->index = index;
    out->fraction = tfm_ip_cell_fraction(rem, d);
    out->clamped = clamped;
}

#endif /* TFM_INTERP_PRELOOKUP_H */
