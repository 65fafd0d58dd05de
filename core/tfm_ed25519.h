/**
 * @file tfm_ed25519.h
 * @brief Ed25519 signature verification (RFC 8032 sec. 5.1.7, S. Josefsson,
 *        I. Liusvaara 2017) for the ECU: integer only, no heap, no recursion,
 *        in bounded slices so that a 1 ms task can spread it over cycles.
 *
 * Design: the field arithmetic of ref10 (D. J. Bernstein et al., SUPERCOP)
 * as used by Monocypher (L. Vaillant): GF(2^255 - 19) in ten signed limbs of
 * 26 / 25 bits (radix 2^25.5), products in int64; the group law in extended
 * twisted Edwards coordinates (Hisil, Wong, Carter, Dawson 2008; RFC 8032
 * sec. 5.1.4); the reduction modulo L of TweetNaCl (Bernstein et al. 2014,
 * modL); Straus' joint double-scalar multiplication [S]B + [k](-A) with a
 * 4-entry table, one doubling and one addition per bit. Written here from
 * those designs. Verification handles public data only, so no constant-time
 * requirement applies; the work per slice is nevertheless fixed.
 *
 * Checks: S < L (no malleable signature), A a valid, canonically encoded
 * point, neither A nor R one of the eight points of small order (as
 * libsodium: a small-order key accepts forgeries), R compared byte for byte
 * with the encoding of [S]B - [k]A (cofactorless, as ref10 / TweetNaCl /
 * OpenSSL).
 *
 * Use: tfm_ed25519_verify_start(pub, sig); tfm_ed25519_verify_update(msg
 * slices) any number of times; then tfm_ed25519_verify_step() until it stops
 * returning TFM_ED25519_BUSY (TFM_ED25519_STEPS calls: the hash finalization,
 * the decoding of A (an exponentiation of TFM_ED25519_POW_BITS bits per step),
 * the ladder (TFM_ED25519_LADDER_BITS bits per step), the encoding (the
 * inversion, likewise)). tfm_ed25519_verify does all of it in one call.
 * Cortex-M4 instructions per slice: make bench (bench-secoc).
 */
#ifndef TFM_ED25519_H
#define TFM_ED25519_H

#include <stdint.h>

#include "tfm_sha512.h"

#ifdef __cplusplus
extern "C" {
#endif

#define TFM_ED25519_PUBLIC_KEY_SIZE 32u
#define TFM_ED25519_SIGNATURE_SIZE 64u
#define TFM_ED25519_LADDER_BITS 2u   /**< scalar bits per ladder step */
#define TFM_ED25519_POW_BITS 16u     /**< exponent bits per decoding / inversion step */
#define TFM_ED25519_LADDER_STEPS (256u / TFM_ED25519_LADDER_BITS)
#define TFM_ED25519_DECODE_STEPS ((252u + TFM_ED25519_POW_BITS - 1u) / TFM_ED25519_POW_BITS)
#define TFM_ED25519_ENCODE_STEPS ((255u + TFM_ED25519_POW_BITS - 1u) / TFM_ED25519_POW_BITS)
/** Steps of one verification: the hash, the decoding of A, the ladder, the encoding. */
#define TFM_ED25519_STEPS (1u + TFM_ED25519_DECODE_STEPS + TFM_ED25519_LADDER_STEPS + TFM_ED25519_ENCODE_STEPS)

typedef enum {
    TFM_ED25519_BUSY = 0,    /**< more steps to do */
    TFM_ED25519_VALID = 1,   /**< the signature is valid */
    TFM_ED25519_INVALID = 2  /**< invalid signature, S >= L, A not a point, A or R of small order */
} tfm_ed25519_result_t;

/** Field element: ten signed limbs, radix 2^25.5. */
typedef struct {
    int32_t v[10];
} tfm_fe25519_t;

/** Point in extended coordinates (X : Y : Z : T), x = X/Z, y = Y/Z, xy = T/Z. */
typedef struct {
    tfm_fe25519_t x;
    tfm_fe25519_t y;
    tfm_fe25519_t z;
    tfm_fe25519_t t;
} tfm_ge25519_t;

/** Field temporaries of one step (named as in RFC 8032 sec. 5.1.4's point
 *  addition; the decoding and the encoding reuse them). */
typedef struct {
    tfm_fe25519_t a;
    tfm_fe25519_t b;
    tfm_fe25519_t c;
    tfm_fe25519_t d;
    tfm_fe25519_t e;
    tfm_fe25519_t f;
    tfm_fe25519_t g;
    tfm_fe25519_t h;
    tfm_fe25519_t t;
    tfm_fe25519_t d2;
} tfm_ed25519_fe_tmp_t;

/** Verifier state (caller-owned, about 2.6 KiB with its scratch). Fields are
 *  private. The scratch (w, wide, hash, enc) holds the temporaries of one
 *  step, so that a step's stack stays within the background task's bound
 *  (make test-stack); it carries nothing from one step to the next. */
typedef struct {
    tfm_sha512_t sha;
    tfm_ge25519_t p;
    tfm_ge25519_t table[4];     /**< identity, B, -A, B - A */
    tfm_fe25519_t acc; /* the sliced exponentiation */
    tfm_fe25519_t base;
    tfm_fe25519_t u; /* the decoding of A: u, v, v^3, y */
    tfm_fe25519_t vv;
    tfm_fe25519_t v3;
    tfm_fe25519_t ay;
    uint8_t pub[TFM_ED25519_PUBLIC_KEY_SIZE];
    uint8_t r[32];
    uint8_t s[32];
    uint8_t k[32];
    uint32_t stage;
    uint32_t s_ok;   /* between stage and bit: no two constant stores side by side (the */
    uint32_t bit;    /* compiler would merge them into an FPU store in the m4-hard build) */
    uint32_t pow_bit;
    uint32_t a_ok;
    tfm_ed25519_fe_tmp_t w;                  /* scratch: the group law's and the decoding's temporaries */
    int64_t wide[64];                        /* scratch: the 512-bit hash, one byte per element, reduced mod L */
    uint8_t hash[TFM_SHA512_SIZE];           /* scratch: SHA-512(R || A || M) */
    uint8_t enc[2][32];                      /* scratch: encodings compared */
} tfm_ed25519_verify_t;

void tfm_ed25519_verify_start(tfm_ed25519_verify_t *v, const uint8_t pub[TFM_ED25519_PUBLIC_KEY_SIZE],
                              const uint8_t sig[TFM_ED25519_SIGNATURE_SIZE]);
/** Feed the next `len` message bytes (before the first step). */
void tfm_ed25519_verify_update(tfm_ed25519_verify_t *v, const uint8_t *msg, uint32_t len);
/** One bounded slice of the remaining work. */
tfm_ed25519_result_t tfm_ed25519_verify_step(tfm_ed25519_verify_t *v);

/** One call: start, update(msg, len), all steps, on a static state (not
 *  reentrant: boot, host tools and tests). */
tfm_ed25519_result_t tfm_ed25519_verify(const uint8_t pub[TFM_ED25519_PUBLIC_KEY_SIZE],
                                        const uint8_t sig[TFM_ED25519_SIGNATURE_SIZE],
                                        const uint8_t *msg, uint32_t len);

#ifdef __cplusplus
}
#endif

#endif /* TFM_ED25519_H */
