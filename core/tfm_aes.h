/**
 * @file tfm_aes.h
 * @brief AES-128 block encryption (FIPS 197), constant time, integer only.
 *
 * Only the forward cipher: CMAC (tfm_cmac.h, RFC 4493) needs no decryption.
 *
 * Design: the bitsliced form of BearSSL's aes_ct (T. Pornin), written here
 * for one 128-bit block: the state is kept as 8 bit planes of 16 bits (plane i
 * holds bit i of each of the 16 state bytes, byte 4 c + r at bit 4 c + r), so
 * that SubBytes is one Boolean circuit over the planes (the 113-gate S-box
 * circuit of Boyar and Peralta 2012, "A depth-16 circuit for the AES S-box"),
 * ShiftRows a fixed rotation per row and MixColumns fixed rotations inside
 * each column. No table is indexed by secret data and no branch depends on
 * it: the run time and the memory addresses touched are the same for every
 * key and block (on the Cortex-M4 and on cached CPUs alike).
 *
 * Key schedule: FIPS 197 sec. 5.2, done once per key (tfm_aes128_init), kept
 * in bitsliced form in the caller-owned context (176 bytes); the context holds
 * key material: the caller wipes it (tfm_aes128_wipe) when the key is dropped.
 *
 * Cost: O(1), one block per call; Cortex-M4 instruction counts are measured
 * by make bench (bench-secoc, docs/PERFORMANCE.md).
 */
#ifndef TFM_AES_H
#define TFM_AES_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define TFM_AES_BLOCK_SIZE 16u
#define TFM_AES128_KEY_SIZE 16u
#define TFM_AES128_ROUNDS 10u

/** Expanded AES-128 key: 11 round keys, 8 bit planes each (low 16 bits used). */
typedef struct {
    uint32_t rk[TFM_AES128_ROUNDS + 1u][8];
} tfm_aes128_t;

/** Expand a 16-byte key (FIPS 197 sec. 5.2). */
void tfm_aes128_init(tfm_aes128_t *ctx, const uint8_t key[TFM_AES128_KEY_SIZE]);

/** out = AES-128_K(in); in and out may be the same buffer. */
void tfm_aes128_encrypt(const tfm_aes128_t *ctx, const uint8_t in[TFM_AES_BLOCK_SIZE],
                        uint8_t out[TFM_AES_BLOCK_SIZE]);

/** CBC-MAC (the core of CMAC, RFC 4493 sec. 2.4): X = 0; X = AES(X ^ M_i) for
 *  the n full blocks at `blocks` and then for `last`; out = X (out may be `last`).
 *  Stack: the chaining value only (32 bytes of bit planes). */
void tfm_aes128_cbc_mac(const tfm_aes128_t *ctx, const uint8_t *blocks, uint32_t n, const uint8_t last[TFM_AES_BLOCK_SIZE],
                        uint8_t out[TFM_AES_BLOCK_SIZE]);

/** Overwrite the key schedule with zeros (volatile stores, not optimized away). */
void tfm_aes128_wipe(tfm_aes128_t *ctx);

/** The AES S-box of one byte by the same circuit (tests, key schedule). */
uint8_t tfm_aes_sbox(uint8_t x);

#ifdef __cplusplus
}
#endif

#endif /* TFM_AES_H */
