/**
 * @file tfm_cmac.c
 * @brief AES-128-CMAC; contract in tfm_cmac.h.
 *
 * RFC 4493 (Song, Poovendran, Lee, Iwata 2006): sec. 2.3 Generate_Subkey
 * (L = AES(K, 0^128), K1 = L << 1 ^ (msb(L) ? 0x87 : 0), K2 likewise from
 * K1; the conditional XOR done with a mask), sec. 2.4 AES-CMAC (CBC-MAC of
 * the message with the last block XOR K1 when complete, else padded 10* and
 * XOR K2).
 */
#include "tfm_cmac.h"

/* out = in << 1 (128-bit, big-endian) ^ (msb(in) ? Rb : 0), Rb = 0x87 */
static void dbl(const uint8_t in[TFM_AES_BLOCK_SIZE], uint8_t out[TFM_AES_BLOCK_SIZE])
{
    const uint32_t mask = 0u - (((uint32_t)in[0] >> 7) & 1u);
    for (uint32_t i = 0u; i < (TFM_AES_BLOCK_SIZE - 1u); i++) {
        out[i] = (uint8_t)(((uint32_t)in[i] << 1) | ((uint32_t)in[i + 1u] >> 7));
    }
    out[TFM_AES_BLOCK_SIZE - 1u] = (uint8_t)(((uint32_t)in[TFM_AES_BLOCK_SIZE - 1u] << 1) ^ (mask & 0x87u));
}

void tfm_cmac_init(tfm_cmac_t *ctx, const uint8_t key[TFM_AES128_KEY_SIZE])
{
    uint8_t l[TFM_AES_BLOCK_SIZE];
    for (uint32_t i = 0u; i < TFM_AES_BLOCK_SIZE; i++) {
        l[i] = 0u;
    }
    tfm_aes128_init(&ctx->aes, key);
    tfm_aes128_encrypt(&ctx->aes, l, l);
    dbl(l, ctx->k1);
    dbl(ctx->k1, ctx->k2);
    volatile uint8_t *vl = l; /* key material: wiped by volatile stores */
    for (uint32_t i = 0u; i < TFM_AES_BLOCK_SIZE; i++) {
        vl[i] = 0u;
    }
}

void tfm_cmac(const tfm_cmac_t *ctx, const uint8_t *msg, uint32_t len, uint8_t mac[TFM_CMAC_SIZE])
{
    /* n blocks, the last one (complete or not) finished with K1 / K2 */
    const uint32_t n = (len == 0u) ? 1u : ((len + TFM_AES_BLOCK_SIZE - 1u) / TFM_AES_BLOCK_SIZE);
    const uint32_t last_len = len - ((n - 1u) * TFM_AES_BLOCK_SIZE);
    const uint8_t *k = (last_len == TFM_AES_BLOCK_SIZE) ? ctx->k1 : ctx->k2;
    /* the last block is built in mac[] (the caller's buffer, no block on the
     * stack); tfm_aes128_cbc_mac reads it before writing the MAC over it */
    for (uint32_t i = 0u; i < TFM_AES_BLOCK_SIZE; i++) {
        uint32_t m;
        if (i < last_len) {
            m = msg[((n - 1u) * TFM_AES_BLOCK_SIZE) + i];
        } else {
            m = (i == last_len) ? (uint32_t)0x80u : (uint32_t)0u; /* padding 10*, when incomplete */
        }
        mac[i] = (uint8_t)(m ^ (uint32_t)k[i]);
    }
    tfm_aes128_cbc_mac(&ctx->aes, msg, n - 1u, mac, mac);
}

uint32_t tfm_cmac_verify(const tfm_cmac_t *ctx, const uint8_t *msg, uint32_t len,
                         const uint8_t *mac, uint32_t mac_len)
{
    uint8_t full[TFM_CMAC_SIZE];
    uint32_t diff = 0u;
    tfm_cmac(ctx, msg, len, full);
    for (uint32_t i = 0u; i < TFM_CMAC_SIZE; i++) {
        const uint32_t use = 0u - (uint32_t)(i < mac_len); /* mask: public length */
        diff |= use & ((uint32_t)full[i] ^ (uint32_t)mac[(i < mac_len) ? i : 0u]);
    }
    return (uint32_t)((diff == 0u) && (mac_len >= 1u) && (mac_len <= TFM_CMAC_SIZE));
}

void tfm_cmac_wipe(tfm_cmac_t *ctx)
{
    volatile uint8_t *k1 = ctx->k1;
    volatile uint8_t *k2 = ctx->k2;
    tfm_aes128_wipe(&ctx->aes);
    for (uint32_t i = 0u; i < TFM_AES_BLOCK_SIZE; i++) {
        k1[i] = 0u;
        k2[i] = 0u;
    }
}
