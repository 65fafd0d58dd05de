/**
 * @file tfm_sha512.c
 * @brief SHA-512; contract in tfm_sha512.h.
 *
 * FIPS 180-4 (NIST 2015): sec. 4.1.3 functions, 4.2.3 constants (first 64
 * bits of the fractional parts of the cube roots of the first 80 primes),
 * 5.3.5 initial hash value (square roots of the first 8 primes), 6.4.2 the
 * compression with the 80-word message schedule (kept as a 16-word ring).
 */
#include "tfm_sha512.h"

static const uint64_t k_sha512[80] = {
    0x428A2F98D728AE22ULL, 0x7137449123EF65CDULL, 0xB5C0FBCFEC4D3B2FULL, 0xE9B5DBA58189DBBCULL,
    0x3956C25BF348B538ULL, 0x59F111F1B605D019ULL, 0x923F82A4AF194F9BULL, 0xAB1C5ED5DA6D8118ULL,
    0xD807AA98A3030242ULL, 0x12835B0145706FBEULL, 0x243185BE4EE4B28CULL, 0x550C7DC3D5FFB4E2ULL,
    0x72BE5D74F27B896FULL, 0x80DEB1FE3B1696B1ULL, 0x9BDC06A725C71235ULL, 0xC19BF174CF692694ULL,
    0xE49B69C19EF14AD2ULL, 0xEFBE4786384F25E3ULL, 0x0FC19DC68B8CD5B5ULL, 0x240CA1CC77AC9C65ULL,
    0x2DE92C6F592B0275ULL, 0x4A7484AA6EA6E483ULL, 0x5CB0A9DCBD41FBD4ULL, 0x76F988DA831153B5ULL,
    0x983E5152EE66DFABULL, 0xA831C66D2DB43210ULL, 0xB00327C898FB213FULL, 0xBF597FC7BEEF0EE4ULL,
    0xC6E00BF33DA88FC2ULL, 0xD5A79147930AA725ULL, 0x06CA6351E003826FULL, 0x142929670A0E6E70ULL,
    0x27B70A8546D22FFCULL, 0x2E1B21385C26C926ULL, 0x4D2C6DFC5AC42AEDULL, 0x53380D139D95B3DFULL,
    0x650A73548BAF63DEULL, 0x766A0ABB3C77B2A8ULL, 0x81C2C92E47EDAEE6ULL, 0x92722C851482353BULL,
    0xA2BFE8A14CF10364ULL, 0xA81A664BBC423001ULL, 0xC24B8B70D0F89791ULL, 0xC76C51A30654BE30ULL,
    0xD192E819D6EF5218ULL, 0xD69906245565A910ULL, 0xF40E35855771202AULL, 0x106AA07032BBD1B8ULL,
    0x19A4C116B8D2D0C8ULL, 0x1E376C085141AB53ULL, 0x2748774CDF8EEB99ULL, 0x34B0BCB5E19B48A8ULL,
    0x391C0CB3C5C95A63ULL, 0x4ED8AA4AE3418ACBULL, 0x5B9CCA4F7763E373ULL, 0x682E6FF3D6B2B8A3ULL,
    0x748F82EE5DEFB2FCULL, 0x78A5636F43172F60ULL, 0x84C87814A1F0AB72ULL, 0x8CC702081A6439ECULL,
    0x90BEFFFA23631E28ULL, 0xA4506CEBDE82BDE9ULL, 0xBEF9A3F7B2C67915ULL, 0xC67178F2E372532BULL,
    0xCA273ECEEA26619CULL, 0xD186B8C721C0C207ULL, 0xEADA7DD6CDE0EB1EULL, 0xF57D4F7FEE6ED178ULL,
    0x06F067AA72176FBAULL, 0x0A637DC5A2C898A6ULL, 0x113F9804BEF90DAEULL, 0x1B710B35131C471BULL,
    0x28DB77F523047D84ULL, 0x32CAAB7B40C72493ULL, 0x3C9EBE0A15C9BEBCULL, 0x431D67C49C100D4CULL,
    0x4CC5D4BECB3E42B6ULL, 0x597F299CFC657E2AULL, 0x5FCB6FAB3AD6FAECULL, 0x6C44198C4A475817ULL,
};

static uint64_t rotr64(uint64_t x, uint32_t n)
{
    const uint32_t m = 64u - n;
    return (x >> n) | (x << m);
}

static uint64_t load_be64(const uint8_t *p)
{
    uint64_t v = 0u;
    for (uint32_t i = 0u; i < 8u; i++) {
        v = (v << 8) | (uint64_t)p[i];
    }
    return v;
}

/* one block of s->buf into s->h; the message schedule and the working
 * variables are the state's scratch (s->w, s->v), not the stack */
static void compress(tfm_sha512_t *s)
{
    uint64_t *w = s->w;
    uint64_t *v = s->v;
    uint64_t *h = s->h;
    for (uint32_t i = 0u; i < 16u; i++) {
        w[i] = load_be64(&s->buf[8u * i]);
    }
    for (uint32_t i = 0u; i < 8u; i++) {
        v[i] = h[i];
    }
    for (uint32_t t = 0u; t < 80u; t++) {
        if (t >= 16u) { /* W_t = s1(W_t-2) + W_t-7 + s0(W_t-15) + W_t-16 (ring of 16) */
            const uint64_t w2 = w[(t - 2u) & 15u];
            const uint64_t w15 = w[(t - 15u) & 15u];
            const uint64_t s1 = rotr64(w2, 19u) ^ rotr64(w2, 61u) ^ (w2 >> 6);
            const uint64_t s0 = rotr64(w15, 1u) ^ rotr64(w15, 8u) ^ (w15 >> 7);
            w[t & 15u] = s1 + w[(t - 7u) & 15u] + s0 + w[t & 15u];
        }
        const uint64_t e = v[4];
        const uint64_t a = v[0];
        const uint64_t t1 = v[7] + (rotr64(e, 14u) ^ rotr64(e, 18u) ^ rotr64(e, 41u)) +
                            ((e & v[5]) ^ (~e & v[6])) + k_sha512[t] + w[t & 15u];
        const uint64_t t2 = (rotr64(a, 28u) ^ rotr64(a, 34u) ^ rotr64(a, 39u)) +
                            ((a & v[1]) ^ (a & v[2]) ^ (v[1] & v[2]));
        v[7] = v[6];
        v[6] = v[5];
        v[5] = v[4];
        v[4] = v[3] + t1;
        v[3] = v[2];
        v[2] = v[1];
        v[1] = v[0];
        v[0] = t1 + t2;
    }
    for (uint32_t i = 0u; i < 8u; i++) {
        h[i] += v[i];
    }
}

void tfm_sha512_init(tfm_sha512_t *s)
{
    static const uint64_t iv[8] = {
        0x6A09E667F3BCC908ULL, 0xBB67AE8584CAA73BULL, 0x3C6EF372FE94F82BULL, 0xA54FF53A5F1D36F1ULL,
        0x510E527FADE682D1ULL, 0x9B05688C2B3E6C1FULL, 0x1F83D9ABFB41BD6BULL, 0x5BE0CD19137E2179ULL,
    };
    for (uint32_t i = 0u; i < 8u; i++) {
        s->h[i] = iv[i];
    }
    s->fill = 0u;
    s->total = 0u;
}

void tfm_sha512_update(tfm_sha512_t *s, const uint8_t *data, uint32_t len)
{
    for (uint32_t i = 0u; i < len; i++) {
        s->buf[s->fill] = data[i];
        s->fill++;
        if (s->fill == TFM_SHA512_BLOCK) {
            compress(s);
            s->fill = 0u;
        }
    }
    s->total += len;
}

void tfm_sha512_final(tfm_sha512_t *s, uint8_t out[TFM_SHA512_SIZE])
{
    /* padding: 0x80, zeros, the 128-bit big-endian bit length */
    const uint64_t bits = (uint64_t)s->total * 8u;
    s->buf[s->fill] = 0x80u;
    s->fill++;
    if (s->fill > (TFM_SHA512_BLOCK - 16u)) {
        while (s->fill < TFM_SHA512_BLOCK) {
            s->buf[s->fill] = 0u;
            s->fill++;
        }
        compress(s);
        s->fill = 0u;
    }
    while (s->fill < (TFM_SHA512_BLOCK - 8u)) {
        s->buf[s->fill] = 0u;
        s->fill++;
    }
    for (uint32_t i = 0u; i < 8u; i++) {
        const uint32_t sh = 56u - (8u * i);
        s->buf[(TFM_SHA512_BLOCK - 8u) + i] = (uint8_t)(bits >> sh);
    }
    compress(s);
    for (uint32_t i = 0u; i < TFM_SHA512_SIZE; i++) {
        out[i] = (uint8_t)(s->h[i / 8u] >> (56u - (8u * (i % 8u))));
    }
}
