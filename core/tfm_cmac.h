/**
 * @file tfm_cmac.h
 * @brief AES-128-CMAC (NIST SP 800-38B; RFC 4493, J. H. Song et al. 2006),
 *        constant time, integer only, no heap.
 *
 * tfm_cmac_init derives the subkeys K1, K2 (RFC 4493 sec. 2.3) once per key;
 * tfm_cmac computes the 16-byte MAC of a message (sec. 2.4); tfm_cmac_verify
 * compares the first `mac_len` bytes (the truncated MAC of AUTOSAR SecOC,
 * the most significant bytes first) in constant time.
 *
 * The context holds the key schedule and the subkeys: key material that the
 * caller wipes (tfm_cmac_wipe) when the key is dropped; it is never printed.
 *
 * Cost: O(len / 16) block encryptions; every loop bounded by `len` (public).
 */
#ifndef TFM_CMAC_H
#define TFM_CMAC_H

#include <stdint.h>

#include "tfm_aes.h"

#ifdef __cplusplus
extern "C" {
#endif

#define TFM_CMAC_SIZE 16u

typedef struct {
    tfm_aes128_t aes;
    uint8_t k1[TFM_AES_BLOCK_SIZE];
    uint8_t k2[TFM_AES_BLOCK_SIZE];
} tfm_cmac_t;

/** Key schedule and subkeys of a 16-byte key. */
void tfm_cmac_init(tfm_cmac_t *ctx, const uint8_t key[TFM_AES128_KEY_SIZE]);

/** mac = AES-CMAC(K, msg[0..len)); len may be 0; mac must not overlap msg (the
 *  last block is built in mac: no block buffer on the stack). */
void tfm_cmac(const tfm_cmac_t *ctx, const uint8_t *msg, uint32_t len, uint8_t mac[TFM_CMAC_SIZE]);

/** 1 if the first mac_len (1..16) bytes of AES-CMAC(K, msg) equal mac[0..mac_len),
 *  else 0 (also for mac_len outside 1..16); constant time in the MAC bytes. */
uint32_t tfm_cmac_verify(const tfm_cmac_t *ctx, const uint8_t *msg, uint32_t len,
                         const uint8_t *mac, uint32_t mac_len);

/** Overwrite the key material with zeros. */
void tfm_cmac_wipe(tfm_cmac_t *ctx);

#ifdef __cplusplus
}
#endif

#endif /* TFM_CMAC_H */
