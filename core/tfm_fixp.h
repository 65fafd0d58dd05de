/**
 * @file tfm_fixp.h
 * @brief Saturating fixed-point arithmetic for the tirefm ECU core.
 *
 * Conventions (used by every file in core/, can/ and firmware/):
 *
 * Types
 *   Only the fixed-width types of <stdint.h>. 16-bit values are int16_t,
 *   32-bit values int32_t, intermediate products int64_t. No float, no double.
 *
 * Naming a Q format
 *   "Qm.n" is a signed two's-complement value with m integer bits (sign bit
 *   included) and n fraction bits: real = raw / 2^n.  Q1.15 is int16_t in
 *   [-1, 1 - 2^-15]; Q16.16 is int32_t in [-32768, 32768 - 2^-16].
 *   "UQm.n" is the unsigned counterpart.  Functions that take the number of
 *   fraction bits as a parameter call it `frac_bits` (0..30); every value in
 *   core/ carries its format in its name suffix or its comment
 *   (e.g. `slip_ratio_q16` is Q16.16, `fz_n` is an integer count of newtons).
 *
 * Rounding rule (the one rule of core/: this header and the estimator's
 * inline helpers of tfm_estimator_priv.h)
 *   Every right shift and product that discards bits rounds to nearest,
 *   ties toward +infinity ("round half up"): result = floor(exact + 1/2),
 *   signed and unsigned alike; so do the estimator's divisions (of
 *   non-negative magnitudes).  The one exception is the signed division
 *   tfm_div_q here, which rounds ties away from zero, because the CAN
 *   encoders (can/tfm_can_codec.h, tfm_can_div_round_s32 and the generated
 *   per-signal encoders) are specified as exactly tfm_div_q (a wire
 *   contract).  Functions named `_trunc` are the only other exceptions and
 *   say so.
 *
 * Saturation rule
 *   Every result that does not fit its type is clamped to the type's range
 *   (INT32_MIN..INT32_MAX, INT16_MIN..INT16_MAX).  Nothing wraps, nothing is
 *   undefined: no signed overflow, no shift of a negative value, no shift by
 *   more than the width.  Functions never branch on data in a way that changes
 *   their instruction count on Cortex-M4 (constant time).
 *
 * Special cases
 *   Division by zero returns the saturated value with the sign of the
 *   numerator (INT32_MAX for x > 0, INT32_MIN for x < 0) and 0 for 0/0.
 *   Negation and abs of INT32_MIN (INT16_MIN) return INT32_MAX (INT16_MAX).
 *
 * Constant time
 *   Every function is straight-line code on Cortex-M4 (no conditional
 *   branches, no loops; selections are IT blocks, SSAT or masks; division
 *   uses 32-bit UDIV only, never __aeabi_ldivmod), so each costs the same
 *   few tens of instructions (division and roots: about a hundred) whatever
 *   the operands.
 *
 * Implements no published equation; it is the arithmetic the models rest on
 * (algorithms cited in tfm_fixp.c: Knuth TAOCP 4.3.1 / Warren 2013 for the
 * division, Zimmermann 1999 "Karatsuba Square Root" for the roots).
 */
#ifndef TFM_FIXP_H
#define TFM_FIXP_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- 16-bit (Q1.15 and other int16_t formats) --------------------------- */

/** a + b, saturated to int16_t. In: full int16 range. Out: full int16 range. */
int16_t tfm_sat_add_s16(int16_t a, int16_t b);
/** a - b, saturated to int16_t. */
int16_t tfm_sat_sub_s16(int16_t a, int16_t b);
/** -a, saturated: -INT16_MIN -> INT16_MAX. */
int16_t tfm_sat_neg_s16(int16_t a);
/** |a|, saturated: |INT16_MIN| -> INT16_MAX. */
int16_t tfm_sat_abs_s16(int16_t a);
/**
 * Q1.15 x Q1.15 -> Q1.15: floor((a*b + 2^14) / 2^15) (rounded half up),
 * saturated ((-1)*(-1) -> INT16_MAX). In: full int16 range. Out: full range.
 */
int16_t tfm_mul_q15(int16_t a, int16_t b);
/** Clamp an int32_t to int16_t range. In: any int32_t. Out: INT16_MIN..INT16_MAX. */
int16_t tfm_sat_s16(int32_t x);

/* ---- 32-bit ------------------------------------------------------------- */

/** a + b, saturated to int32_t. In: full int32 range. Out: full int32 range. */
int32_t tfm_sat_add_s32(int32_t a, int32_t b);
/** a - b, saturated to int32_t. */
int32_t tfm_sat_sub_s32(int32_t a, int32_t b);
/** -a, saturated: -INT32_MIN -> INT32_MAX. */
int32_t tfm_sat_neg_s32(int32_t a);
/** |a|, saturated: |INT32_MIN| -> INT32_MAX. */
int32_t tfm_sat_abs_s32(int32_t a);
/** Clamp an int64_t to int32_t range. In: any int64_t. Out: INT32_MIN..INT32_MAX. */
int32_t tfm_sat_s32(int64_t x);
/** Clamp x to [lo, hi]. Requires lo <= hi (if lo > hi the result is lo). */
int32_t tfm_clamp_s32(int32_t x, int32_t lo, int32_t hi);
/** Minimum / maximum of two int32_t. */
int32_t tfm_min_s32(int32_t a, int32_t b);
int32_t tfm_max_s32(int32_t a, int32_t b);

/**
 * Rounding arithmetic right shift of an int64_t: round(x / 2^n), ties to
 * +infinity, for n in 0..62 (n > 62 is treated as 62). Defined for all x.
 */
int64_t tfm_rshift_round_s64(int64_t x, uint32_t n);
/**
 * Saturating shift of an int32_t: n > 0 shifts left (saturated),
 * n < 0 shifts right with rounding half up. n is clamped to -31..31.
 * In: any x, any n. Out: full int32 range.
 */
int32_t tfm_sat_shift_s32(int32_t x, int32_t n);

/**
 * Generic fixed-point multiply: (a * b) / 2^frac_bits, rounded half up,
 * saturated to int32_t. a in Qa, b in Qb, result in Q(a+b-frac_bits).
 * frac_bits 0..62 (larger values are treated as 62).
 * Example: two Q16.16 values with frac_bits = 16 give Q16.16.
 */
int32_t tfm_mul_q(int32_t a, int32_t b, uint32_t frac_bits);
/** tfm_mul_q(a, b, 16): Q16.16 x Q16.16 -> Q16.16 (ties up, saturated). */
int32_t tfm_mul_q16(int32_t a, int32_t b);
/** tfm_mul_q(a, b, 31): Q1.31 x Q1.31 -> Q1.31 ((-1)*(-1) -> INT32_MAX). */
int32_t tfm_mul_q31(int32_t a, int32_t b);

/**
 * Generic fixed-point division: (num * 2^frac_bits) / den, rounded to nearest
 * (ties away from zero: the rounding rule's one exception, above), saturated
 * to int32_t. num in Qn, den in Qd, result in
 * Q(n - d + frac_bits). frac_bits 0..31 (larger values are treated as 31).
 * In: any num, any den. Out: full int32 range (INT32_MIN / -1 -> INT32_MAX).
 * den == 0: INT32_MAX if num > 0, INT32_MIN if num < 0, 0 if num == 0.
 * Constant instruction count (no variable-time library division).
 */
int32_t tfm_div_q(int32_t num, int32_t den, uint32_t frac_bits);
/** tfm_div_q(num, den, 16). */
int32_t tfm_div_q16(int32_t num, int32_t den);
/**
 * Reciprocal of a Q16.16 value in Q16.16: 2^32 / x rounded to nearest,
 * saturated: x == 0 -> INT32_MAX, and |x| <= 1 LSB saturates with the sign of x
 * (so does x = 2: 2^31 -> INT32_MAX; x = -2 gives exactly INT32_MIN).
 * Equal to tfm_div_q(65536, x, 16).
 */
int32_t tfm_recip_q16(int32_t x);

/**
 * Integer square root, correctly rounded: round(sqrt(x)) for every uint32_t x
 * (ties cannot occur). Out: 0..65536. Constant instruction count.
 */
uint32_t tfm_isqrt_u32(uint32_t x);
/**
 * round(sqrt(x)) for every uint64_t x. Out: 0..UINT32_MAX (the exact value
 * 2^32, for x >= 2^64 - 2^32 + 1, is clamped to UINT32_MAX).
 */
uint32_t tfm_isqrt_u64(uint64_t x);
/**
 * Square root of a non-negative Q16.16 value in Q16.16 (x < 0 -> 0), correctly
 * rounded: round(sqrt(x * 2^16)). Out: 0..11863283 (sqrt(32768) = 181.02).
 */
int32_t tfm_sqrt_q16(int32_t x);

/* ---- bit helpers -------------------------------------------------------- */

/** Number of leading zero bits of x: 0..32 (32 for x == 0). One CLZ on M4. */
uint32_t tfm_clz_u32(uint32_t x);
/** Number of leading zero bits of x: 0..64 (64 for x == 0). */
uint32_t tfm_clz_u64(uint64_t x);

/* ---- conversion helpers ------------------------------------------------- */

/**
 * Re-scale from Q(from_frac) to Q(to_frac) (both 0..31; larger values are
 * treated as 31), rounding half up, saturated: tfm_sat_shift_s32(x, to - from).
 */
int32_t tfm_convert_q(int32_t x, uint32_t from_frac, uint32_t to_frac);
/** Q1.15 (int16_t) -> Q16.16. Exact. Out: -65536..65534. */
int32_t tfm_q15_to_q16(int16_t x);
/** Q16.16 -> Q1.15, rounded half up, saturated to [-1, 1 - 2^-15]. */
int16_t tfm_q16_to_q15(int32_t x);
/** Integer -> Q16.16, saturated (|x| >= 32768 saturates). */
int32_t tfm_int_to_q16(int32_t x);
/** Q16.16 -> nearest integer (ties up). Out: -32768..32768. */
int32_t tfm_q16_to_int(int32_t x);

#ifdef __cplusplus
}
#endif

#endif /* TFM_FIXP_H */
