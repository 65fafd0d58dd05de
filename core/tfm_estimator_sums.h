/**
 * @file tfm_estimator_sums.h
 * @brief Trilinear sums of one int16 table at a grid cell, shared by the
 *        scalar tables (tfm_estimator_tables.c: third axis pressure) and the
 *        curve tables (tfm_estimator_curve.c: third axis |slip|).
 *
 * Implements no published equation (multilinear interpolation on the grid:
 * the weights of the 8 corners are products of the per-axis fractions).
 *
 * The (load, road friction) weights of the cell (est_lm_cell_t, Q0.15,
 * summing to exactly 2^15) are split by the third axis' fraction f
 * (UQ0.16): h = round(w f / 2^16) for the upper neighbour, c = w - h for the
 * lower one, so every pair sums to its 2-D weight and the 8 weights to
 * exactly 2^15.  The sum of value x weight is then the interpolated value in
 * units of 2^-15 LSB, an exact int32 (|value x weight| <= 2^15 x 2^15, any
 * order of the terms gives the same bits): in plain C (est_cell_sum_c) on
 * every target but the Cortex-M4, there by SMLAD on the adjacent pairs
 * along the third axis (est_cell_sum_dsp), with the same result.
 *
 * The one target-specific form left (issue 18: such a form stays only if it
 * pays 15 % of the whole step), and it does not pay that: measured (make
 * bench-core, m4-hard, 4-wheel step), the default step takes 8,539
 * instructions with SMLAD and 9,339 with the portable sums (-8.6 %; the
 * table model 14,443 / 15,379, -6.1 %).  It is kept for the stack, an
 * exception to the rule: with the portable sums gcc spills the eight weights
 * (SMLAD needs four packed ones), the frames of tfm_est_scalars and of the
 * curve lookups grow by 16 bytes and the step's worst stack to 264 B
 * (default) and 280 B (any configuration), over its 256-byte bound (make
 * test-stack); the portable weights packed two to a word (SMLABB / SMLATT
 * pairs) did not shrink the frames.
 * Tested bit-equal: host (portable) = m4-soft = m4-hard (DSP) digests
 * (tests/target, make bench-core) and tests/core/test_tfm_estimator_sums.c
 * (the portable form against a 64-bit reference sum).
 *
 * Layout: value (i, j, k) of a table over (load, mu, third axis) is at
 * data[(i n_mu + j) n3 + k]: corner (i, j, k) at base = row n3 + k, the
 * corners j+1 at + n3, i+1 at + n_mu n3 (byte offsets oq, ot, ou = ot + oq).
 */
#ifndef TFM_ESTIMATOR_SUMS_H
#define TFM_ESTIMATOR_SUMS_H

#include <stdint.h>
#include <string.h>

#include "tfm_estimator_priv.h"

#if defined(__ARM_FEATURE_DSP) && (__ARM_FEATURE_DSP == 1)
#define EST_SUMS_DSP 1
#endif

/** The 8 corner weights of one cell, Q0.15, summing to 2^15: for each
 *  (load, mu) corner the weight of the lower (c) and upper (h) neighbour
 *  along the third axis. */
typedef struct {
    int32_t c00; /**< corner (i, j), third-axis index k */
    int32_t h00; /**< corner (i, j), k + 1 */
    int32_t c01; /**< (i, j+1) */
    int32_t h01;
    int32_t c10; /**< (i+1, j) */
    int32_t h10;
    int32_t c11; /**< (i+1, j+1) */
    int32_t h11;
} est_cell_weights_t;

/** h = round(w f / 2^16), ties up, in 32 bits: w in -1..32768 and f in
 *  0..65536, so w f + 2^16 + 2^15 lies in [2^15, 2^31 + 3 2^15] and the
 *  unsigned (modular) sum is exact (checked over every (w, f) by
 *  tests/core/test_tfm_estimator_equiv.c). */
static inline int32_t est_split_hi(int32_t w, uint32_t f)
{
    return (int32_t)((((uint32_t)w * f) + 98304u) >> 16) - 1;
}

/** The (load, mu) weights of lm split by the third axis' fraction f (UQ0.16). */
static inline void est_cell_weights(const est_lm_cell_t *lm, uint32_t f, est_cell_weights_t *cw)
{
    const int32_t w00 = est_lm_w00(lm);
    const int32_t w01 = (int32_t)lm->w01;
    const int32_t w10 = (int32_t)lm->w10;
    const int32_t w11 = (int32_t)lm->w11;
    cw->h00 = est_split_hi(w00, f);
    cw->h01 = est_split_hi(w01, f);
    cw->h10 = est_split_hi(w10, f);
    cw->h11 = est_split_hi(w11, f);
    cw->c00 = w00 - cw->h00;
    cw->c01 = w01 - cw->h01;
    cw->c10 = w10 - cw->h10;
    cw->c11 = w11 - cw->h11;
}

#if defined(EST_SUMS_DSP)
/** Two int16 weights (-32768 .. 32767) in one word: lo in bits 0..15, hi in 16..31. */
static inline uint32_t est_pack16(int32_t lo, int32_t hi)
{
    return ((uint32_t)lo & 0xFFFFu) | ((uint32_t)hi << 16);
}
#endif

#if defined(EST_SUMS_DSP)
/** The weights for est_cell_sum_dsp: each (c, h) pair negated and packed.
 *  A weight can be 32768 (on a grid point), which does not fit int16, so
 *  the negated weights (-32768 .. 1) are packed and the sum is negated at
 *  the end: the same exact integer as the plain sum. */
typedef struct {
    uint32_t wp; /**< -(c00, h00) */
    uint32_t wq; /**< -(c01, h01) */
    uint32_t wt; /**< -(c10, h10) */
    uint32_t wu; /**< -(c11, h11) */
} est_cell_pairs_t;

static inline void est_cell_pairs(const est_cell_weights_t *cw, est_cell_pairs_t *pw)
{
    pw->wp = est_pack16(-cw->c00, -cw->h00);
    pw->wq = est_pack16(-cw->c01, -cw->h01);
    pw->wt = est_pack16(-cw->c10, -cw->h10);
    pw->wu = est_pack16(-cw->c11, -cw->h11);
}

/** Trilinear sum of one table at the cell: four unaligned 32-bit reads of
 *  the third-axis pairs and four dual MACs (SMUAD, SMLAD) with the negated
 *  packed weights; returns the sum (the negation undone). */
static inline int32_t est_cell_sum_dsp(const int16_t *d, uint32_t base, uint32_t oq, uint32_t ot,
                                       uint32_t ou, const est_cell_pairs_t *pw)
{
    const uint8_t *b = (const uint8_t *)&d[base];
    uint32_t vp;
    uint32_t vq;
    uint32_t vt;
    uint32_t vu;
    const uint8_t *bt = &b[ot];
    (void)ou;
    (void)memcpy(&vp, b, 4u);
    (void)memcpy(&vq, &b[oq], 4u);
    (void)memcpy(&vt, bt, 4u);
    (void)memcpy(&vu, &bt[oq], 4u);
    int32_t acc = __builtin_arm_smuad((int)vp, (int)pw->wp);
    acc = __builtin_arm_smlad((int)vq, (int)pw->wq, acc);
    acc = __builtin_arm_smlad((int)vt, (int)pw->wt, acc);
    acc = __builtin_arm_smlad((int)vu, (int)pw->wu, acc);
    return -acc;
}
#endif

/** Trilinear sum of one table at the cell, plain C: p = &data[base],
 *  n3 the third axis' length, plane = n_mu n3 (the offsets in elements). */
static inline int32_t est_cell_sum_c(const int16_t *p, uint32_t n3, uint32_t plane,
                                     const est_cell_weights_t *cw)
{
    const int16_t *q = &p[n3];
    const int16_t *t = &p[plane];
    const int16_t *u = &t[n3];
    int32_t s = (int32_t)p[0] * cw->c00;
    s += (int32_t)p[1] * cw->h00;
    s += (int32_t)q[0] * cw->c01;
    s += (int32_t)q[1] * cw->h01;
    s += (int32_t)t[0] * cw->c10;
    s += (int32_t)t[1] * cw->h10;
    s += (int32_t)u[0] * cw->c11;
    s += (int32_t)u[1] * cw->h11;
    return s;
}

/** The cell's weights in the form of the build's sums: packed negated
 *  pairs for SMLAD on the Cortex-M4, the 8 weights elsewhere. */
#if defined(EST_SUMS_DSP)
typedef est_cell_pairs_t est_cell_form_t;
#else
typedef est_cell_weights_t est_cell_form_t;
#endif

/** The weights of lm split by the third axis' fraction f (UQ0.16), in the
 *  build's form. */
static inline void est_cell_form(const est_lm_cell_t *lm, uint32_t f, est_cell_form_t *cf)
{
#if defined(EST_SUMS_DSP)
    est_cell_weights_t cw;
    est_cell_weights(lm, f, &cw);
    est_cell_pairs(&cw, cf);
#else
    est_cell_weights(lm, f, cf);
#endif
}

/** Trilinear sum of table d at the cell: corner (i, j, k) at element base,
 *  n3 the third axis' length, plane = n_mu n3 (offsets in elements). */
static inline int32_t est_cell_sum(const int16_t *d, uint32_t base, uint32_t n3, uint32_t plane,
                                   const est_cell_form_t *cf)
{
#if defined(EST_SUMS_DSP)
    const uint32_t oq = n3 * 2u;
    const uint32_t ot = plane * 2u;
    return est_cell_sum_dsp(d, base, oq, ot, ot + oq, cf);
#else
    return est_cell_sum_c(&d[base], n3, plane, cf);
#endif
}

#endif /* TFM_ESTIMATOR_SUMS_H */
