/**
 * @file tfm_ed25519.c
 * @brief Ed25519 verification; contract and sources in tfm_ed25519.h.
 *
 * Field: p = 2^255 - 19, element sum_i v[i] 2^e(i), e(i) = ceil(25.5 i)
 * (limbs of 26 bits at even i, 25 bits at odd i). After a carry every limb
 * satisfies |v[i]| <= 2^25 + 2^15, so the products of fe_mul (one factor
 * doubled or times 19) stay below 2^58 and ten of them below 2^62 (int64).
 * Right shifts of negative int64 values are arithmetic (GCC, Clang and the
 * ARM compilers define them so; C11 6.5.7 leaves them implementation-
 * defined); left shifts of signed values are written as products (no UB).
 */
#include "tfm_ed25519.h"

enum { STAGE_HASH = 0, STAGE_DECODE = 1, STAGE_LADDER = 2, STAGE_ENCODE = 3, STAGE_DONE = 4 };

/* little-endian encodings (RFC 8032 sec. 5.1): d = -121665/121666, 2d,
 * sqrt(-1) = 2^((p-1)/4), the base point B (x even, y = 4/5), the order L */
static const uint8_t k_d[32] = {
    0xA3, 0x78, 0x59, 0x13, 0xCA, 0x4D, 0xEB, 0x75, 0xAB, 0xD8, 0x41, 0x41, 0x4D, 0x0A, 0x70, 0x00,
    0x98, 0xE8, 0x79, 0x77, 0x79, 0x40, 0xC7, 0x8C, 0x73, 0xFE, 0x6F, 0x2B, 0xEE, 0x6C, 0x03, 0x52};
static const uint8_t k_d2[32] = {
    0x59, 0xF1, 0xB2, 0x26, 0x94, 0x9B, 0xD6, 0xEB, 0x56, 0xB1, 0x83, 0x82, 0x9A, 0x14, 0xE0, 0x00,
    0x30, 0xD1, 0xF3, 0xEE, 0xF2, 0x80, 0x8E, 0x19, 0xE7, 0xFC, 0xDF, 0x56, 0xDC, 0xD9, 0x06, 0x24};
static const uint8_t k_sqrtm1[32] = {
    0xB0, 0xA0, 0x0E, 0x4A, 0x27, 0x1B, 0xEE, 0xC4, 0x78, 0xE4, 0x2F, 0xAD, 0x06, 0x18, 0x43, 0x2F,
    0xA7, 0xD7, 0xFB, 0x3D, 0x99, 0x00, 0x4D, 0x2B, 0x0B, 0xDF, 0xC1, 0x4F, 0x80, 0x24, 0x83, 0x2B};
static const uint8_t k_bx[32] = {
    0x1A, 0xD5, 0x25, 0x8F, 0x60, 0x2D, 0x56, 0xC9, 0xB2, 0xA7, 0x25, 0x95, 0x60, 0xC7, 0x2C, 0x69,
    0x5C, 0xDC, 0xD6, 0xFD, 0x31, 0xE2, 0xA4, 0xC0, 0xFE, 0x53, 0x6E, 0xCD, 0xD3, 0x36, 0x69, 0x21};
static const uint8_t k_by[32] = {
    0x58, 0x66, 0x66, 0x66, 0x66, 0x66, 0x66, 0x66, 0x66, 0x66, 0x66, 0x66, 0x66, 0x66, 0x66, 0x66,
    0x66, 0x66, 0x66, 0x66, 0x66, 0x66, 0x66, 0x66, 0x66, 0x66, 0x66, 0x66, 0x66, 0x66, 0x66, 0x66};
static const uint8_t k_l[32] = {
    0xED, 0xD3, 0xF5, 0x5C, 0x1A, 0x63, 0x12, 0x58, 0xD6, 0x9C, 0xF7, 0xA2, 0xDE, 0xF9, 0xDE, 0x14,
    0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x10};

/* ---- field GF(2^255 - 19) ------------------------------------------------------------ */

static uint32_t limb_bits(uint32_t i)
{
    return ((i & 1u) == 0u) ? 26u : 25u;
}

static uint32_t limb_pos(uint32_t i)
{
    return (25u * i) + ((i + 1u) / 2u);
}

/* t (int64 limbs) -> h, carried: |h[i]| <= 2^(w-1) + 2^15 */
static void fe_carry(tfm_fe25519_t *h, int64_t t[10])
{
    for (uint32_t i = 0u; i < 10u; i++) {
        const uint32_t w = limb_bits(i);
        const int64_t c = (t[i] + ((int64_t)1 << (w - 1u))) >> w;
        t[i] -= c * ((int64_t)1 << w);
        if (i < 9u) {
            t[i + 1u] += c;
        } else {
            t[0] += 19 * c;
        }
    }
    const int64_t c0 = (t[0] + ((int64_t)1 << 25)) >> 26;
    t[0] -= c0 * ((int64_t)1 << 26);
    t[1] += c0;
    for (uint32_t i = 0u; i < 10u; i++) {
        h->v[i] = (int32_t)t[i];
    }
}

static void fe_set_small(tfm_fe25519_t *h, int32_t x)
{
    for (uint32_t i = 0u; i < 10u; i++) {
        h->v[i] = 0;
    }
    h->v[0] = x;
}

static void fe_add(tfm_fe25519_t *h, const tfm_fe25519_t *f, const tfm_fe25519_t *g)
{
    int64_t t[10];
    for (uint32_t i = 0u; i < 10u; i++) {
        t[i] = (int64_t)f->v[i] + (int64_t)g->v[i];
    }
    fe_carry(h, t);
}

static void fe_sub(tfm_fe25519_t *h, const tfm_fe25519_t *f, const tfm_fe25519_t *g)
{
    int64_t t[10];
    for (uint32_t i = 0u; i < 10u; i++) {
        t[i] = (int64_t)f->v[i] - (int64_t)g->v[i];
    }
    fe_carry(h, t);
}

static void fe_neg(tfm_fe25519_t *h, const tfm_fe25519_t *f)
{
    for (uint32_t i = 0u; i < 10u; i++) {
        h->v[i] = -f->v[i];
    }
}

/* h = f g (ref10 fe_mul, written out): t[k] = sum of f_i g_j with i + j = k
 * mod 10; a product of two odd limbs carries a factor 2 (radix 2^25.5), one
 * with i + j >= 10 the factor 19 (2^255 = 19 mod p). Products of int32 in
 * int64 (one SMULL / SMLAL each on the Cortex-M4). */
static void fe_mul(tfm_fe25519_t *h, const tfm_fe25519_t *f, const tfm_fe25519_t *g)
{
    const int32_t f0 = f->v[0];
    const int32_t f1 = f->v[1];
    const int32_t f2 = f->v[2];
    const int32_t f3 = f->v[3];
    const int32_t f4 = f->v[4];
    const int32_t f5 = f->v[5];
    const int32_t f6 = f->v[6];
    const int32_t f7 = f->v[7];
    const int32_t f8 = f->v[8];
    const int32_t f9 = f->v[9];
    const int32_t f1_2 = 2 * f1;
    const int32_t f3_2 = 2 * f3;
    const int32_t f5_2 = 2 * f5;
    const int32_t f7_2 = 2 * f7;
    const int32_t f9_2 = 2 * f9;
    const int32_t g0 = g->v[0];
    const int32_t g1 = g->v[1];
    const int32_t g2 = g->v[2];
    const int32_t g3 = g->v[3];
    const int32_t g4 = g->v[4];
    const int32_t g5 = g->v[5];
    const int32_t g6 = g->v[6];
    const int32_t g7 = g->v[7];
    const int32_t g8 = g->v[8];
    const int32_t g9 = g->v[9];
    const int32_t g1_19 = 19 * g1;
    const int32_t g2_19 = 19 * g2;
    const int32_t g3_19 = 19 * g3;
    const int32_t g4_19 = 19 * g4;
    const int32_t g5_19 = 19 * g5;
    const int32_t g6_19 = 19 * g6;
    const int32_t g7_19 = 19 * g7;
    const int32_t g8_19 = 19 * g8;
    const int32_t g9_19 = 19 * g9;
    int64_t t[10];
    t[0] = ((int64_t)f0 * g0)
           + ((int64_t)f1_2 * g9_19)
           + ((int64_t)f2 * g8_19)
           + ((int64_t)f3_2 * g7_19)
           + ((int64_t)f4 * g6_19)
           + ((int64_t)f5_2 * g5_19)
           + ((int64_t)f6 * g4_19)
           + ((int64_t)f7_2 * g3_19)
           + ((int64_t)f8 * g2_19)
           + ((int64_t)f9_2 * g1_19);
    t[1] = ((int64_t)f0 * g1)
           + ((int64_t)f1 * g0)
           + ((int64_t)f2 * g9_19)
           + ((int64_t)f3 * g8_19)
           + ((int64_t)f4 * g7_19)
           + ((int64_t)f5 * g6_19)
           + ((int64_t)f6 * g5_19)
           + ((int64_t)f7 * g4_19)
           + ((int64_t)f8 * g3_19)
           + ((int64_t)f9 * g2_19);
    t[2] = ((int64_t)f0 * g2)
           + ((int64_t)f1_2 * g1)
           + ((int64_t)f2 * g0)
           + ((int64_t)f3_2 * g9_19)
           + ((int64_t)f4 * g8_19)
           + ((int64_t)f5_2 * g7_19)
           + ((int64_t)f6 * g6_19)
           + ((int64_t)f7_2 * g5_19)
           + ((int64_t)f8 * g4_19)
           + ((int64_t)f9_2 * g3_19);
    t[3] = ((int64_t)f0 * g3)
           + ((int64_t)f1 * g2)
           + ((int64_t)f2 * g1)
           + ((int64_t)f3 * g0)
           + ((int64_t)f4 * g9_19)
           + ((int64_t)f5 * g8_19)
           + ((int64_t)f6 * g7_19)
           + ((int64_t)f7 * g6_19)
           + ((int64_t)f8 * g5_19)
           + ((int64_t)f9 * g4_19);
    t[4] = ((int64_t)f0 * g4)
           + ((int64_t)f1_2 * g3)
           + ((int64_t)f2 * g2)
           + ((int64_t)f3_2 * g1)
           + ((int64_t)f4 * g0)
           + ((int64_t)f5_2 * g9_19)
           + ((int64_t)f6 * g8_19)
           + ((int64_t)f7_2 * g7_19)
           + ((int64_t)f8 * g6_19)
           + ((int64_t)f9_2 * g5_19);
    t[5] = ((int64_t)f0 * g5)
           + ((int64_t)f1 * g4)
           + ((int64_t)f2 * g3)
           + ((int64_t)f3 * g2)
           + ((int64_t)f4 * g1)
           + ((int64_t)f5 * g0)
           + ((int64_t)f6 * g9_19)
           + ((int64_t)f7 * g8_19)
           + ((int64_t)f8 * g7_19)
           + ((int64_t)f9 * g6_19);
    t[6] = ((int64_t)f0 * g6)
           + ((int64_t)f1_2 * g5)
           + ((int64_t)f2 * g4)
           + ((int64_t)f3_2 * g3)
           + ((int64_t)f4 * g2)
           + ((int64_t)f5_2 * g1)
           + ((int64_t)f6 * g0)
           + ((int64_t)f7_2 * g9_19)
           + ((int64_t)f8 * g8_19)
           + ((int64_t)f9_2 * g7_19);
    t[7] = ((int64_t)f0 * g7)
           + ((int64_t)f1 * g6)
           + ((int64_t)f2 * g5)
           + ((int64_t)f3 * g4)
           + ((int64_t)f4 * g3)
           + ((int64_t)f5 * g2)
           + ((int64_t)f6 * g1)
           + ((int64_t)f7 * g0)
           + ((int64_t)f8 * g9_19)
           + ((int64_t)f9 * g8_19);
    t[8] = ((int64_t)f0 * g8)
           + ((int64_t)f1_2 * g7)
           + ((int64_t)f2 * g6)
           + ((int64_t)f3_2 * g5)
           + ((int64_t)f4 * g4)
           + ((int64_t)f5_2 * g3)
           + ((int64_t)f6 * g2)
           + ((int64_t)f7_2 * g1)
           + ((int64_t)f8 * g0)
           + ((int64_t)f9_2 * g9_19);
    t[9] = ((int64_t)f0 * g9)
           + ((int64_t)f1 * g8)
           + ((int64_t)f2 * g7)
           + ((int64_t)f3 * g6)
           + ((int64_t)f4 * g5)
           + ((int64_t)f5 * g4)
           + ((int64_t)f6 * g3)
           + ((int64_t)f7 * g2)
           + ((int64_t)f8 * g1)
           + ((int64_t)f9 * g0);
    fe_carry(h, t);
}

static void fe_sq(tfm_fe25519_t *h, const tfm_fe25519_t *f)
{
    fe_mul(h, f, f);
}

/* Left-to-right square-and-multiply by a public exponent (little-endian
 * bytes), TFM_ED25519_POW_BITS bits per call from bit `*bit` down: the
 * decoding's (p - 5) / 8 and the encoding's inversion, spread over steps. */
static const uint8_t k_exp_p58[32] = { /* (p - 5) / 8 = 2^252 - 3 */
    0xFD, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF,
    0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x0F};
static const uint8_t k_exp_inv[32] = { /* p - 2 = 2^255 - 21 */
    0xEB, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF,
    0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x7F};

/* returns 1 when the exponent is done */
static uint32_t fe_pow_slice(tfm_fe25519_t *acc, const tfm_fe25519_t *base, const uint8_t e[32], uint32_t *bit)
{
    for (uint32_t n = 0u; (n < TFM_ED25519_POW_BITS) && (*bit > 0u); n++) {
        const uint32_t i = *bit - 1u;
        fe_sq(acc, acc);
        if ((((uint32_t)e[i / 8u] >> (i % 8u)) & 1u) != 0u) { /* public exponent bit */
            fe_mul(acc, acc, base);
        }
        *bit = i;
    }
    return (uint32_t)(*bit == 0u);
}

/* bits [pos, pos + n) of a 256-bit little-endian number held in 8 words, n <= 26 */
static uint32_t get_bits(const uint32_t w[8], uint32_t pos, uint32_t n)
{
    const uint32_t word = pos / 32u;
    const uint32_t off = pos % 32u;
    uint32_t v = w[word] >> off;
    if (((off + n) > 32u) && (word < 7u)) {
        v |= w[word + 1u] << (32u - off);
    }
    return v & ((1u << n) - 1u);
}

static void fe_frombytes(tfm_fe25519_t *h, const uint8_t s[32])
{
    uint32_t w[8];
    for (uint32_t i = 0u; i < 8u; i++) {
        w[i] = (uint32_t)s[4u * i] | ((uint32_t)s[(4u * i) + 1u] << 8) | ((uint32_t)s[(4u * i) + 2u] << 16) |
               ((uint32_t)s[(4u * i) + 3u] << 24);
    }
    for (uint32_t i = 0u; i < 10u; i++) { /* bit 255 is not read (limb 9 ends at bit 254) */
        h->v[i] = (int32_t)get_bits(w, limb_pos(i), limb_bits(i));
    }
}

/* canonical encoding (ref10 fe_tobytes: q = floor(h / p) from the top limb,
 * h - q p fully carried into [0, p)) */
static void fe_tobytes(uint8_t s[32], const tfm_fe25519_t *f)
{
    int32_t h[10];
    uint32_t w[8] = {0u, 0u, 0u, 0u, 0u, 0u, 0u, 0u};
    for (uint32_t i = 0u; i < 10u; i++) {
        h[i] = f->v[i];
    }
    int32_t q = ((19 * h[9]) + (1 << 24)) >> 25;
    for (uint32_t i = 0u; i < 10u; i++) {
        q = (h[i] + q) >> limb_bits(i);
    }
    h[0] += 19 * q;
    for (uint32_t i = 0u; i < 10u; i++) {
        const uint32_t wb = limb_bits(i);
        const int32_t c = h[i] >> wb;
        h[i] -= c * (1 << wb);
        if (i < 9u) {
            h[i + 1u] += c;
        }
    }
    for (uint32_t i = 0u; i < 10u; i++) { /* now 0 <= h[i] < 2^w */
        const uint32_t pos = limb_pos(i);
        const uint32_t word = pos / 32u;
        const uint32_t off = pos % 32u;
        const uint32_t val = (uint32_t)h[i];
        w[word] |= val << off;
        if (((off + limb_bits(i)) > 32u) && (word < 7u)) {
            w[word + 1u] |= val >> (32u - off);
        }
    }
    for (uint32_t i = 0u; i < 32u; i++) {
        s[i] = (uint8_t)(w[i / 4u] >> (8u * (i % 4u)));
    }
}

static uint32_t bytes_equal(const uint8_t *a, const uint8_t *b, uint32_t n)
{
    uint32_t d = 0u;
    for (uint32_t i = 0u; i < n; i++) {
        d |= (uint32_t)a[i] ^ (uint32_t)b[i];
    }
    return (uint32_t)(d == 0u);
}

/* the comparisons encode into the verifier's scratch v->enc (not the stack) */
static uint32_t fe_equal(tfm_ed25519_verify_t *v, const tfm_fe25519_t *f, const tfm_fe25519_t *g)
{
    fe_tobytes(v->enc[0], f);
    fe_tobytes(v->enc[1], g);
    return bytes_equal(v->enc[0], v->enc[1], 32u);
}

static uint32_t fe_isnegative(tfm_ed25519_verify_t *v, const tfm_fe25519_t *f)
{
    fe_tobytes(v->enc[1], f);
    return (uint32_t)v->enc[1][0] & 1u;
}

static uint32_t fe_iszero(tfm_ed25519_verify_t *v, const tfm_fe25519_t *f)
{
    uint32_t d = 0u;
    fe_tobytes(v->enc[1], f);
    for (uint32_t i = 0u; i < 32u; i++) {
        d |= (uint32_t)v->enc[1][i];
    }
    return (uint32_t)(d == 0u);
}

/* ---- group (twisted Edwards, a = -1, extended coordinates) ----------------------- */

static void ge_identity(tfm_ge25519_t *p)
{
    fe_set_small(&p->x, 0);
    fe_set_small(&p->y, 1);
    fe_set_small(&p->z, 1);
    fe_set_small(&p->t, 0);
}

/* RFC 8032 sec. 5.1.4, addition (complete: also for p = q and the identity);
 * the temporaries A..H, t, 2d in the verifier's scratch *w (r may be p) */
static void ge_add(tfm_ed25519_fe_tmp_t *w, tfm_ge25519_t *r, const tfm_ge25519_t *p, const tfm_ge25519_t *q)
{
    fe_sub(&w->a, &p->y, &p->x);
    fe_sub(&w->t, &q->y, &q->x);
    fe_mul(&w->a, &w->a, &w->t);
    fe_add(&w->b, &p->y, &p->x);
    fe_add(&w->t, &q->y, &q->x);
    fe_mul(&w->b, &w->b, &w->t);
    fe_frombytes(&w->d2, k_d2);
    fe_mul(&w->c, &p->t, &w->d2);
    fe_mul(&w->c, &w->c, &q->t);
    fe_mul(&w->d, &p->z, &q->z);
    fe_add(&w->d, &w->d, &w->d);
    fe_sub(&w->e, &w->b, &w->a);
    fe_sub(&w->f, &w->d, &w->c);
    fe_add(&w->g, &w->d, &w->c);
    fe_add(&w->h, &w->b, &w->a);
    fe_mul(&r->x, &w->e, &w->f);
    fe_mul(&r->y, &w->g, &w->h);
    fe_mul(&r->t, &w->e, &w->h);
    fe_mul(&r->z, &w->f, &w->g);
}

/* RFC 8032 sec. 5.1.4, doubling; temporaries in *w (r may be p) */
static void ge_dbl(tfm_ed25519_fe_tmp_t *w, tfm_ge25519_t *r, const tfm_ge25519_t *p)
{
    fe_sq(&w->a, &p->x);
    fe_sq(&w->b, &p->y);
    fe_sq(&w->c, &p->z);
    fe_add(&w->c, &w->c, &w->c);
    fe_add(&w->h, &w->a, &w->b);
    fe_add(&w->t, &p->x, &p->y);
    fe_sq(&w->t, &w->t);
    fe_sub(&w->e, &w->h, &w->t);
    fe_sub(&w->g, &w->a, &w->b);
    fe_add(&w->f, &w->c, &w->g);
    fe_mul(&r->x, &w->e, &w->f);
    fe_mul(&r->y, &w->g, &w->h);
    fe_mul(&r->t, &w->e, &w->h);
    fe_mul(&r->z, &w->f, &w->g);
}

static void ge_neg(tfm_ge25519_t *r, const tfm_ge25519_t *p)
{
    fe_neg(&r->x, &p->x);
    r->y = p->y;
    r->z = p->z;
    fe_neg(&r->t, &p->t);
}

/* RFC 8032 sec. 5.1.3, point decoding in three parts around the sliced
 * exponentiation x = u v^3 (u v^7)^((p - 5) / 8):
 * start: y from the bytes (1 if canonical, y < p), u = y^2 - 1,
 * v = d y^2 + 1; acc = 1, base = u v^7. */
static uint32_t decode_start(tfm_ed25519_verify_t *v)
{
    tfm_fe25519_t *d = &v->w.a;
    tfm_fe25519_t *one = &v->w.b;
    tfm_fe25519_t *t = &v->w.c;
    uint8_t *ycheck = v->enc[0];
    uint8_t *ymasked = v->enc[1];
    for (uint32_t i = 0u; i < 32u; i++) {
        ymasked[i] = v->pub[i];
    }
    ymasked[31] = (uint8_t)(ymasked[31] & 0x7Fu);
    fe_frombytes(&v->ay, v->pub);
    fe_tobytes(ycheck, &v->ay);
    fe_set_small(one, 1);
    fe_frombytes(d, k_d);
    fe_sq(&v->u, &v->ay);
    fe_mul(&v->vv, &v->u, d);
    fe_sub(&v->u, &v->u, one);     /* u = y^2 - 1 */
    fe_add(&v->vv, &v->vv, one);   /* v = d y^2 + 1 */
    fe_sq(&v->v3, &v->vv);
    fe_mul(&v->v3, &v->v3, &v->vv); /* v^3 */
    fe_sq(t, &v->v3);
    fe_mul(t, t, &v->vv);
    fe_mul(&v->base, t, &v->u);     /* u v^7 */
    fe_set_small(&v->acc, 1);
    v->pow_bit = 252u;
    return bytes_equal(ycheck, ymasked, 32u);
}

/* finish: x, the square check, the sign; the point into *p. 1 if it is one. */
static uint32_t decode_finish(tfm_ed25519_verify_t *v, tfm_ge25519_t *p)
{
    tfm_fe25519_t *x = &v->w.a;
    tfm_fe25519_t *vx2 = &v->w.b;
    tfm_fe25519_t *negu = &v->w.c;
    uint32_t ok = 1u;
    const uint32_t sign = (uint32_t)v->pub[31] >> 7;
    fe_mul(x, &v->acc, &v->v3);
    fe_mul(x, x, &v->u);            /* x = u v^3 (u v^7)^((p-5)/8) */
    fe_sq(vx2, x);
    fe_mul(vx2, vx2, &v->vv);
    fe_neg(negu, &v->u);
    if (fe_equal(v, vx2, &v->u) == 0u) {
        if (fe_equal(v, vx2, negu) != 0u) {
            tfm_fe25519_t *i = &v->w.d;
            fe_frombytes(i, k_sqrtm1);
            fe_mul(x, x, i);
        } else {
            ok = 0u; /* not a square: no point */
        }
    }
    if ((fe_iszero(v, x) != 0u) && (sign != 0u)) {
        ok = 0u;
    }
    if (fe_isnegative(v, x) != sign) {
        fe_neg(x, x);
    }
    p->x = *x;
    p->y = v->ay;
    fe_set_small(&p->z, 1);
    fe_mul(&p->t, &p->x, &p->y);
    return ok;
}

/* the encoding of P = (X : Y : Z) once acc = 1 / Z */
static void encode_finish(tfm_ed25519_verify_t *v, uint8_t s[32])
{
    tfm_fe25519_t *x = &v->w.a;
    tfm_fe25519_t *y = &v->w.b;
    fe_mul(x, &v->p.x, &v->acc);
    fe_mul(y, &v->p.y, &v->acc);
    fe_tobytes(s, y);
    s[31] = (uint8_t)((uint32_t)s[31] | (fe_isnegative(v, x) << 7));
}

/* ---- scalars modulo L ---------------------------------------------------------------- */

/* r = x mod L for a 512-bit little-endian x held one byte per element
 * (TweetNaCl's modL: fold bytes 63..32 down with 2^256 = -16 (L - 2^252)) */
static void mod_l(uint8_t r[32], int64_t x[64])
{
    int64_t carry;
    for (uint32_t ii = 0u; ii < 32u; ii++) {
        const uint32_t i = 63u - ii;
        uint32_t j;
        carry = 0;
        for (j = i - 32u; j < (i - 12u); j++) {
            x[j] += carry - (16 * x[i] * (int64_t)k_l[j - (i - 32u)]);
            carry = (x[j] + 128) >> 8;
            x[j] -= carry * 256;
        }
        x[j] += carry; /* x[i] is not read again (only lower bytes are), so it is not cleared */
    }
    carry = 0;
    for (uint32_t j = 0u; j < 32u; j++) {
        x[j] += carry - ((x[31] >> 4) * (int64_t)k_l[j]);
        carry = x[j] >> 8;
        x[j] &= 255;
    }
    for (uint32_t j = 0u; j < 32u; j++) {
        x[j] -= carry * (int64_t)k_l[j];
    }
    for (uint32_t i = 0u; i < 32u; i++) {
        x[i + 1u] += x[i] >> 8;
        r[i] = (uint8_t)((uint64_t)x[i] & 255u);
    }
}

/* 1 if s < L (both little-endian) */
static uint32_t scalar_below_l(const uint8_t s[32])
{
    uint32_t lt = 0u;
    uint32_t eq = 1u;
    for (uint32_t ii = 0u; ii < 32u; ii++) {
        const uint32_t i = 31u - ii;
        const uint32_t a = s[i];
        const uint32_t b = k_l[i];
        lt |= eq & (uint32_t)(a < b);
        eq &= (uint32_t)(a == b);
    }
    return lt;
}

/* The y coordinates of the eight points of small order (the torsion subgroup of
 * edwards25519, orders 1, 2, 4 and 8), little-endian, without the sign bit of x:
 * y = 1 (the identity), y = -1 (order 2), y = 0 (the two points of order 4, x =
 * +-sqrt(-1)), and y = +-sqrt((sqrt(1 + d) - 1) / d) (the four of order 8, which
 * double to those of order 4: y(2P) = 0 gives d y^4 + 2 y^2 - 1 = 0 on -x^2 + y^2 =
 * 1 + d x^2 y^2). Computed from the curve equation (RFC 8032 sec. 5.1). */
static const uint8_t k_small_order_y[5][32] = {
    {0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
     0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00},
    {0xEC, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF,
     0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x7F},
    {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
     0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00},
    {0x26, 0xE8, 0x95, 0x8F, 0xC2, 0xB2, 0x27, 0xB0, 0x45, 0xC3, 0xF4, 0x89, 0xF2, 0xEF, 0x98, 0xF0,
     0xD5, 0xDF, 0xAC, 0x05, 0xD3, 0xC6, 0x33, 0x39, 0xB1, 0x38, 0x02, 0x88, 0x6D, 0x53, 0xFC, 0x05},
    {0xC7, 0x17, 0x6A, 0x70, 0x3D, 0x4D, 0xD8, 0x4F, 0xBA, 0x3C, 0x0B, 0x76, 0x0D, 0x10, 0x67, 0x0F,
     0x2A, 0x20, 0x53, 0xFA, 0x2C, 0x39, 0xCC, 0xC6, 0x4E, 0xC7, 0xFD, 0x77, 0x92, 0xAC, 0x03, 0x7A},
};

/* 1 if the encoding e names a point of small order (either sign of x). Such a
 * public key verifies forged signatures (A = identity, R = identity, S = 0 passes
 * the cofactorless equation for every message), such an R lets a signature hold
 * for more than one key: both are refused, as libsodium does. Fixed work. */
static uint32_t small_order(const uint8_t e[32])
{
    uint32_t any = 0u;
    for (uint32_t j = 0u; j < 5u; j++) {
        uint32_t diff = (uint32_t)(e[31] & 0x7Fu) ^ (uint32_t)k_small_order_y[j][31];
        for (uint32_t i = 0u; i < 31u; i++) {
            diff |= (uint32_t)e[i] ^ (uint32_t)k_small_order_y[j][i];
        }
        any |= (uint32_t)(diff == 0u);
    }
    return any;
}

/* ---- verification ---------------------------------------------------------------------- */

void tfm_ed25519_verify_start(tfm_ed25519_verify_t *v, const uint8_t pub[TFM_ED25519_PUBLIC_KEY_SIZE],
                              const uint8_t sig[TFM_ED25519_SIGNATURE_SIZE])
{
    for (uint32_t i = 0u; i < 32u; i++) {
        v->pub[i] = pub[i];
        v->r[i] = sig[i];
        v->s[i] = sig[32u + i];
        v->k[i] = 0u;
    }
    v->s_ok = scalar_below_l(v->s) & (small_order(v->r) ^ 1u) & (small_order(v->pub) ^ 1u);
    v->stage = STAGE_HASH;
    v->a_ok = 0u;
    v->bit = 256u;
    tfm_sha512_init(&v->sha);
    tfm_sha512_update(&v->sha, v->r, 32u);
    tfm_sha512_update(&v->sha, v->pub, 32u);
}

void tfm_ed25519_verify_update(tfm_ed25519_verify_t *v, const uint8_t *msg, uint32_t len)
{
    if (v->stage == (uint32_t)STAGE_HASH) {
        tfm_sha512_update(&v->sha, msg, len);
    }
}

static uint32_t scalar_bit(const uint8_t s[32], uint32_t i)
{
    return ((uint32_t)s[i / 8u] >> (i % 8u)) & 1u;
}

/* the hash (k = SHA-512(R || A || M) mod L) and the start of A's decoding */
static void step_hash(tfm_ed25519_verify_t *v)
{
    tfm_sha512_final(&v->sha, v->hash);
    for (uint32_t i = 0u; i < 64u; i++) {
        v->wide[i] = (int64_t)v->hash[i];
    }
    mod_l(v->k, v->wide);
    v->a_ok = decode_start(v);
    v->stage = STAGE_DECODE;
}

/* A decoded: the table identity, B, -A, B - A; P = identity */
static tfm_ed25519_result_t step_decoded(tfm_ed25519_verify_t *v)
{
    tfm_ed25519_result_t res = TFM_ED25519_BUSY;
    v->a_ok &= decode_finish(v, &v->table[2]); /* A, negated in place below */
    ge_identity(&v->table[0]);
    fe_frombytes(&v->table[1].x, k_bx);
    fe_frombytes(&v->table[1].y, k_by);
    fe_set_small(&v->table[1].z, 1);
    fe_mul(&v->table[1].t, &v->table[1].x, &v->table[1].y);
    ge_neg(&v->table[2], &v->table[2]);
    ge_add(&v->w, &v->table[3], &v->table[1], &v->table[2]);
    ge_identity(&v->p);
    v->bit = 256u;
    if ((v->a_ok & v->s_ok) == 0u) {
        v->stage = STAGE_DONE;
        res = TFM_ED25519_INVALID;
    } else {
        v->stage = STAGE_LADDER;
    }
    return res;
}

tfm_ed25519_result_t tfm_ed25519_verify_step(tfm_ed25519_verify_t *v)
{
    tfm_ed25519_result_t res = TFM_ED25519_BUSY;
    if (v->stage == (uint32_t)STAGE_HASH) {
        step_hash(v);
    } else if (v->stage == (uint32_t)STAGE_DECODE) {
        if (fe_pow_slice(&v->acc, &v->base, k_exp_p58, &v->pow_bit) != 0u) {
            res = step_decoded(v);
        }
    } else if (v->stage == (uint32_t)STAGE_LADDER) {
        /* Straus: P = 2 P + table[s_i + 2 k_i], bits from the top */
        for (uint32_t n = 0u; n < TFM_ED25519_LADDER_BITS; n++) {
            const uint32_t i = v->bit - 1u - n;
            const uint32_t idx = scalar_bit(v->s, i) + (2u * scalar_bit(v->k, i));
            ge_dbl(&v->w, &v->p, &v->p);
            ge_add(&v->w, &v->p, &v->p, &v->table[idx]);
        }
        v->bit -= TFM_ED25519_LADDER_BITS;
        if (v->bit == 0u) {
            v->base = v->p.z;  /* the encoding: 1 / Z = Z^(p - 2) */
            fe_set_small(&v->acc, 1);
            v->pow_bit = 255u;
            v->stage = STAGE_ENCODE;
        }
    } else if (v->stage == (uint32_t)STAGE_ENCODE) {
        if (fe_pow_slice(&v->acc, &v->base, k_exp_inv, &v->pow_bit) != 0u) {
            encode_finish(v, v->enc[0]); /* [S]B - [k]A */
            v->stage = STAGE_DONE;
            res = (bytes_equal(v->enc[0], v->r, 32u) != 0u) ? TFM_ED25519_VALID : TFM_ED25519_INVALID;
        }
    } else {
        res = TFM_ED25519_INVALID; /* stepped past the end */
    }
    return res;
}

tfm_ed25519_result_t tfm_ed25519_verify(const uint8_t pub[TFM_ED25519_PUBLIC_KEY_SIZE],
                                        const uint8_t sig[TFM_ED25519_SIGNATURE_SIZE],
                                        const uint8_t *msg, uint32_t len)
{
    static tfm_ed25519_verify_t v; /* not reentrant: boot, host tools and tests (2.6 KiB off the stack) */
    tfm_ed25519_result_t r = TFM_ED25519_BUSY;
    tfm_ed25519_verify_start(&v, pub, sig);
    tfm_ed25519_verify_update(&v, msg, len);
    for (uint32_t i = 0u; (i < TFM_ED25519_STEPS) && (r == TFM_ED25519_BUSY); i++) {
        r = tfm_ed25519_verify_step(&v);
    }
    return (r == TFM_ED25519_VALID) ? TFM_ED25519_VALID : TFM_ED25519_INVALID;
}
