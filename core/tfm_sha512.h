/**
 * @file tfm_sha512.h
 * @brief SHA-512 (FIPS 180-4, sec. 6.4), streaming, integer only, no heap:
 *        the hash of Ed25519 (RFC 8032) on the ECU.
 *
 * init / update (any number of calls, any lengths) / final. Cost: one
 * 80-round compression per 128 input bytes; update is O(len), so a caller
 * that must bound its time per cycle feeds a fixed slice per call (the
 * calibration check feeds TFM_CALIB_HASH_SLICE bytes per 1 ms cycle).
 * Message length up to 2^32 - 1 bytes (the blob sizes are far below).
 */
#ifndef TFM_SHA512_H
#define TFM_SHA512_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define TFM_SHA512_SIZE 64u
#define TFM_SHA512_BLOCK 128u

/** Hash state (caller-owned, 392 bytes): the chaining value, the block
 *  buffer, and the compression's scratch (message schedule ring, working
 *  variables: in the state so that a compression needs little stack). */
typedef struct {
    uint64_t h[8];
    uint8_t buf[TFM_SHA512_BLOCK];
    uint32_t fill;   /**< bytes in buf */
    uint32_t total;  /**< message bytes so far */
    uint64_t w[16];  /**< scratch: W_t, a ring of 16 (FIPS 180-4 sec. 6.4.2) */
    uint64_t v[8];   /**< scratch: the working variables a..h */
} tfm_sha512_t;

void tfm_sha512_init(tfm_sha512_t *s);
void tfm_sha512_update(tfm_sha512_t *s, const uint8_t *data, uint32_t len);
void tfm_sha512_final(tfm_sha512_t *s, uint8_t out[TFM_SHA512_SIZE]);

#ifdef __cplusplus
}
#endif

#endif /* TFM_SHA512_H */
