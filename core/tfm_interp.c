/**
 * @file tfm_interp.c
 * @brief Constant-time prelookup and 1-D / 2-D / 3-D linear interpolation of
 *        int16_t tables; contract in tfm_interp.h.
 *
 * Implements no published equation: plain (multi)linear interpolation on a
 * rectilinear grid, y = sum over the cell corners of prod_k w_k * y_corner,
 * w_k = f_k or 1 - f_k (the "Prelookup" / "Interpolation Using Prelookup"
 * split of MathWorks Simulink).
 *
 * Constant time (Cortex-M4): no loop or branch depends on x or on table
 * values.  The only branch is on axis->uniform, a property of the calibration
 * (the instruction count for a given axis never depends on x).  Selects are
 * simple ternaries, which arm-none-eabi-gcc -O2 turns into IT blocks (no
 * branch: verified with objdump).  Division: 32-bit unsigned '/' only (UDIV,
 * whose 2..12 cycles depend on the operands; the instruction count does not).
 *
 * Exactness.  The fraction f is round((x - bp[i]) * 2^16 / interval) in
 * UQ0.16 (0..65536).  The interpolated value is computed exactly (no
 * intermediate rounding: 1-D in units of 2^-16, 2-D in 2^-32, 3-D in 2^-48
 * LSB) from the stored values at that fraction and rounded half up once at
 * the end.  Error against the real-valued interpolation at the exact x:
 *   <= 0.5 LSB (final rounding) + sum_k D_k * 2^-17,
 * where D_k is the largest difference between neighbours along axis k in
 * raw table units.  So <= 1 LSB always in 1-D (D <= 65535), and in 2-D
 * (3-D) for tables whose neighbour differences are <= 32768 (21845) raw
 * units, i.e. any table that resolves its curve on its grid.
 *
 * Overflow: table values are biased by +32768 to unsigned 0..65535 (done by
 * xor-ing 2^31 into the scaled value: (y + 32768) * 2^16 = y * 2^16 + 2^31
 * mod 2^32); every partial sum is a convex combination of biased values, so
 * it lies in [0, 65535 * 2^k] and modular unsigned arithmetic gives it
 * exactly.  No signed overflow, no shift of a negative value.
 */
#include "tfm_interp.h"
#include "tfm_interp_prelookup.h"

tfm_prelookup_t tfm_prelookup(const tfm_axis_t *axis, int32_t x)
{
    tfm_prelookup_t r;
    tfm_prelookup_into(axis, x, &r);
    return r;
}

/**
 * One linear step between two stored int16 values, exact, in biased units
 * of 2^-16 LSB: (y0 + 32768) * 2^16 + (y1 - y0) * f, 0..65535 * 2^16.
 */
static inline uint32_t lerp_s16_q16(int32_t y0, int32_t y1, uint32_t f)
{
    uint32_t base = ((uint32_t)y0 << 16) ^ 0x80000000u;
    return base + (((uint32_t)y1 - (uint32_t)y0) * f);
}

/** Combine two biased 2^-16 values with fraction f -> biased 2^-32 value (< 2^48). */
static inline uint64_t lerp_q16_q32(uint32_t r0, uint32_t r1, uint32_t f)
{
    const uint32_t g = TFM_FRACTION_ONE - f;
    return ((uint64_t)r0 * g) + ((uint64_t)r1 * f);
}

/* The interpolators trust their prelookups (index <= length - 2 and
 * fraction <= 65536, which tfm_prelookup guarantees for any axis of length
 * 2..64): no re-clamping here, it would cost the 2-D call ~6 instructions. */
static inline uint32_t frac_of(const tfm_prelookup_t *p)
{
    return p->fraction;
}

int32_t tfm_interp1_s16(const int16_t *table, const tfm_prelookup_t *p0)
{
    const int16_t *t = &table[p0->index];
    uint32_t r = lerp_s16_q16(t[0], t[1], frac_of(p0));
    /* round half up: + 2^15, drop 16 bits, remove the bias */
    return (int32_t)((r + 0x8000u) >> 16) - 32768;
}

int32_t tfm_interp2_s16(const int16_t *table, uint32_t n1,
                        const tfm_prelookup_t *p0, const tfm_prelookup_t *p1)
{
    const int16_t *t = &table[(p0->index * n1) + p1->index];
    uint32_t f1 = frac_of(p1);
    uint32_t r0 = lerp_s16_q16(t[0], t[1], f1);
    uint32_t r1 = lerp_s16_q16(t[n1], t[n1 + 1u], f1);
    uint64_t s = lerp_q16_q32(r0, r1, frac_of(p0));
    /* round half up at 2^-32: + 2^31, keep the high word, remove the bias */
    return (int32_t)(uint32_t)((s + 0x80000000u) >> 32) - 32768;
}

int32_t tfm_interp3_s16(const int16_t *table, uint32_t n1, uint32_t n2,
                        const tfm_prelookup_t *p0, const tfm_prelookup_t *p1,
                        const tfm_prelookup_t *p2)
{
    uint32_t plane = n1 * n2;
    const int16_t *t = &table[(((p0->index * n1) + p1->index) * n2) + p2->index];
    uint32_t f2 = frac_of(p2);
    uint32_t f1 = frac_of(p1);
    uint32_t f0 = frac_of(p0);
    /* plane i0 */
    uint32_t a0 = lerp_s16_q16(t[0], t[1], f2);
    uint32_t a1 = lerp_s16_q16(t[n2], t[n2 + 1u], f2);
    /* plane i0 + 1 */
    const int16_t *u = &t[plane];
    uint32_t b0 = lerp_s16_q16(u[0], u[1], f2);
    uint32_t b1 = lerp_s16_q16(u[n2], u[n2 + 1u], f2);
    uint64_t sa = lerp_q16_q32(a0, a1, f1); /* < 65535 * 2^32 */
    uint64_t sb = lerp_q16_q32(b0, b1, f1);
    /* < 65535 * 2^48 + 2^47 < 2^64: exact in uint64 */
    const uint32_t g0 = TFM_FRACTION_ONE - f0;
    uint64_t s = (sa * g0) + (sb * f0) + 0x800000000000u;
    return (int32_t)(uint32_t)(s >> 48) - 32768;
}
