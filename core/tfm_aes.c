/**
 * @file tfm_aes.c
 * @brief AES-128 forward cipher in bitsliced, constant-time form; contract in
 *        tfm_aes.h.
 *
 * References: FIPS 197 (2001), sec. 5.1 (cipher), 5.2 (key expansion);
 * J. Boyar, R. Peralta 2012, "A depth-16 circuit for the AES S-box" (the
 * S-box circuit, in the gate order of BearSSL's aes_ct_bitslice_Sbox,
 * T. Pornin 2016). Written for this project (fixed-width types, no table
 * indexed by data, every loop bound a constant).
 *
 * Bit planes: q[i] bit p = bit i of state byte p, p = 4 c + r (column c,
 * row r, FIPS 197 sec. 3.4 input order).
 */
#include "tfm_aes.h"

#define PLANE_MASK 0xFFFFu

/* SubBytes on all 16 bytes at once: the Boyar-Peralta circuit (top linear
 * layer, 32-gate non-linear core, bottom linear layer). x0 is the most
 * significant bit plane. */
static void sub_bytes(uint32_t q[8])
{
    const uint32_t x0 = q[7];
    const uint32_t x1 = q[6];
    const uint32_t x2 = q[5];
    const uint32_t x3 = q[4];
    const uint32_t x4 = q[3];
    const uint32_t x5 = q[2];
    const uint32_t x6 = q[1];
    const uint32_t x7 = q[0];

    /* top linear transformation */
    const uint32_t y14 = x3 ^ x5;
    const uint32_t y13 = x0 ^ x6;
    const uint32_t y9 = x0 ^ x3;
    const uint32_t y8 = x0 ^ x5;
    const uint32_t t0 = x1 ^ x2;
    const uint32_t y1 = t0 ^ x7;
    const uint32_t y4 = y1 ^ x3;
    const uint32_t y12 = y13 ^ y14;
    const uint32_t y2 = y1 ^ x0;
    const uint32_t y5 = y1 ^ x6;
    const uint32_t y3 = y5 ^ y8;
    const uint32_t t1 = x4 ^ y12;
    const uint32_t y15 = t1 ^ x5;
    const uint32_t y20 = t1 ^ x1;
    const uint32_t y6 = y15 ^ x7;
    const uint32_t y10 = y15 ^ t0;
    const uint32_t y11 = y20 ^ y9;
    const uint32_t y7 = x7 ^ y11;
    const uint32_t y17 = y10 ^ y11;
    const uint32_t y19 = y10 ^ y8;
    const uint32_t y16 = t0 ^ y11;
    const uint32_t y21 = y13 ^ y16;
    const uint32_t y18 = x0 ^ y16;

    /* non-linear section */
    const uint32_t t2 = y12 & y15;
    const uint32_t t3 = y3 & y6;
    const uint32_t t4 = t3 ^ t2;
    const uint32_t t5 = y4 & x7;
    const uint32_t t6 = t5 ^ t2;
    const uint32_t t7 = y13 & y16;
    const uint32_t t8 = y5 & y1;
    const uint32_t t9 = t8 ^ t7;
    const uint32_t t10 = y2 & y7;
    const uint32_t t11 = t10 ^ t7;
    const uint32_t t12 = y9 & y11;
    const uint32_t t13 = y14 & y17;
    const uint32_t t14 = t13 ^ t12;
    const uint32_t t15 = y8 & y10;
    const uint32_t t16 = t15 ^ t12;
    const uint32_t t17 = t4 ^ t14;
    const uint32_t t18 = t6 ^ t16;
    const uint32_t t19 = t9 ^ t14;
    const uint32_t t20 = t11 ^ t16;
    const uint32_t t21 = t17 ^ y20;
    const uint32_t t22 = t18 ^ y19;
    const uint32_t t23 = t19 ^ y21;
    const uint32_t t24 = t20 ^ y18;

    const uint32_t t25 = t21 ^ t22;
    const uint32_t t26 = t21 & t23;
    const uint32_t t27 = t24 ^ t26;
    const uint32_t t28 = t25 & t27;
    const uint32_t t29 = t28 ^ t22;
    const uint32_t t30 = t23 ^ t24;
    const uint32_t t31 = t22 ^ t26;
    const uint32_t t32 = t31 & t30;
    const uint32_t t33 = t32 ^ t24;
    const uint32_t t34 = t23 ^ t33;
    const uint32_t t35 = t27 ^ t33;
    const uint32_t t36 = t24 & t35;
    const uint32_t t37 = t36 ^ t34;
    const uint32_t t38 = t27 ^ t36;
    const uint32_t t39 = t29 & t38;
    const uint32_t t40 = t25 ^ t39;

    const uint32_t t41 = t40 ^ t37;
    const uint32_t t42 = t29 ^ t33;
    const uint32_t t43 = t29 ^ t40;
    const uint32_t t44 = t33 ^ t37;
    const uint32_t t45 = t42 ^ t41;
    const uint32_t z0 = t44 & y15;
    const uint32_t z1 = t37 & y6;
    const uint32_t z2 = t33 & x7;
    const uint32_t z3 = t43 & y16;
    const uint32_t z4 = t40 & y1;
    const uint32_t z5 = t29 & y7;
    const uint32_t z6 = t42 & y11;
    const uint32_t z7 = t45 & y17;
    const uint32_t z8 = t41 & y10;
    const uint32_t z9 = t44 & y12;
    const uint32_t z10 = t37 & y3;
    const uint32_t z11 = t33 & y4;
    const uint32_t z12 = t43 & y13;
    const uint32_t z13 = t40 & y5;
    const uint32_t z14 = t29 & y2;
    const uint32_t z15 = t42 & y9;
    const uint32_t z16 = t45 & y14;
    const uint32_t z17 = t41 & y8;

    /* bottom linear transformation (with the affine constant 0x63: the ~) */
    const uint32_t t46 = z15 ^ z16;
    const uint32_t t47 = z10 ^ z11;
    const uint32_t t48 = z5 ^ z13;
    const uint32_t t49 = z9 ^ z10;
    const uint32_t t50 = z2 ^ z12;
    const uint32_t t51 = z2 ^ z5;
    const uint32_t t52 = z7 ^ z8;
    const uint32_t t53 = z0 ^ z3;
    const uint32_t t54 = z6 ^ z7;
    const uint32_t t55 = z16 ^ z17;
    const uint32_t t56 = z12 ^ t48;
    const uint32_t t57 = t50 ^ t53;
    const uint32_t t58 = z4 ^ t46;
    const uint32_t t59 = z3 ^ t54;
    const uint32_t t60 = t46 ^ t57;
    const uint32_t t61 = z14 ^ t57;
    const uint32_t t62 = t52 ^ t58;
    const uint32_t t63 = t49 ^ t58;
    const uint32_t t64 = z4 ^ t59;
    const uint32_t t65 = t61 ^ t62;
    const uint32_t t66 = z1 ^ t63;
    const uint32_t s0 = t59 ^ t63;
    const uint32_t s6 = t56 ^ ~t62;
    const uint32_t s7 = t48 ^ ~t60;
    const uint32_t t67 = t64 ^ t65;
    const uint32_t s3 = t53 ^ t66;
    const uint32_t s4 = t51 ^ t66;
    const uint32_t s5 = t47 ^ t65;
    const uint32_t s1 = t64 ^ ~s3;
    const uint32_t s2 = t55 ^ ~t67;

    q[7] = s0 & PLANE_MASK;
    q[6] = s1 & PLANE_MASK;
    q[5] = s2 & PLANE_MASK;
    q[4] = s3 & PLANE_MASK;
    q[3] = s4 & PLANE_MASK;
    q[2] = s5 & PLANE_MASK;
    q[1] = s6 & PLANE_MASK;
    q[0] = s7 & PLANE_MASK;
}

/* 16-bit rotation right by n (n = 4, 8, 12) of a plane */
static uint32_t rotr16(uint32_t x, uint32_t n)
{
    return ((x >> n) | (x << (16u - n))) & PLANE_MASK;
}

/* ShiftRows: new byte (r, c) = old byte (r, c + r mod 4), i.e. row r's bits
 * (positions 4 c + r) rotate right by 4 r inside the plane */
static void shift_rows(uint32_t q[8])
{
    for (uint32_t i = 0u; i < 8u; i++) {
        const uint32_t x = q[i];
        q[i] = (x & 0x1111u) | (rotr16(x, 4u) & 0x2222u) | (rotr16(x, 8u) & 0x4444u) |
               (rotr16(x, 12u) & 0x8888u);
    }
}

/* inside every column (nibble): row r takes row r + k mod 4 */
static uint32_t col_rot1(uint32_t x)
{
    return ((x >> 1) & 0x7777u) | ((x << 3) & 0x8888u);
}

static uint32_t col_rot2(uint32_t x)
{
    return ((x >> 2) & 0x3333u) | ((x << 2) & 0xCCCCu);
}

static uint32_t col_rot3(uint32_t x)
{
    return ((x >> 3) & 0x1111u) | ((x << 1) & 0xEEEEu);
}

/* MixColumns (FIPS 197 eq. 5.6): b_r = 2 (a_r ^ a_r+1) ^ a_r+1 ^ a_r+2 ^ a_r+3;
 * the doubling in GF(2^8) mod x^8 + x^4 + x^3 + x + 1 moves plane i to i + 1
 * and feeds plane 7 back into planes 0, 1, 3, 4. In place, from plane 7 down:
 * new plane i needs old planes i and i - 1 only (and old plane 7's doubled
 * term, kept in t7), so no plane array on the stack. */
static uint32_t mix_rest(uint32_t x)
{
    return col_rot1(x) ^ col_rot2(x) ^ col_rot3(x);
}

static uint32_t mix_t(uint32_t x)
{
    return x ^ col_rot1(x);
}

static void mix_columns(uint32_t q[8])
{
    const uint32_t t7 = mix_t(q[7]);
    q[7] = mix_t(q[6]) ^ mix_rest(q[7]);
    q[6] = mix_t(q[5]) ^ mix_rest(q[6]);
    q[5] = mix_t(q[4]) ^ mix_rest(q[5]);
    q[4] = mix_t(q[3]) ^ t7 ^ mix_rest(q[4]);
    q[3] = mix_t(q[2]) ^ t7 ^ mix_rest(q[3]);
    q[2] = mix_t(q[1]) ^ mix_rest(q[2]);
    q[1] = mix_t(q[0]) ^ t7 ^ mix_rest(q[1]);
    q[0] = t7 ^ mix_rest(q[0]);
}

/* bit i of each of the 8 bytes of x (byte p at bits 8p) gathered into bits
 * 0..7: the multiply sums bit 8p into bit 56 + p (p + q = 7 for the term
 * 2^(8q + 7 - q) of the constant), nothing else reaches bits 56..63 */
static uint32_t gather8(uint64_t x, uint32_t i)
{
    const uint64_t y = (x >> i) & 0x0101010101010101ULL;
    return (uint32_t)((y * 0x0102040810204080ULL) >> 56);
}

/* q ^= the bit planes of b (the transposition is linear) */
static void xor_planes(const uint8_t b[TFM_AES_BLOCK_SIZE], uint32_t q[8])
{
    uint64_t lo = 0u;
    uint64_t hi = 0u;
    for (uint32_t k = 0u; k < 8u; k++) {
        const uint32_t sh = 8u * k;
        lo |= (uint64_t)b[k] << sh;
        hi |= (uint64_t)b[8u + k] << sh;
    }
    for (uint32_t i = 0u; i < 8u; i++) {
        q[i] ^= gather8(lo, i) | (gather8(hi, i) << 8);
    }
}

static void to_planes(const uint8_t b[TFM_AES_BLOCK_SIZE], uint32_t q[8])
{
    for (uint32_t i = 0u; i < 8u; i++) {
        q[i] = 0u;
    }
    xor_planes(b, q);
}

static void from_planes(const uint32_t q[8], uint8_t b[TFM_AES_BLOCK_SIZE])
{
    for (uint32_t p = 0u; p < TFM_AES_BLOCK_SIZE; p++) {
        uint32_t v = 0u;
        for (uint32_t i = 0u; i < 8u; i++) {
            v |= ((q[i] >> p) & 1u) << i;
        }
        b[p] = (uint8_t)v;
    }
}

uint8_t tfm_aes_sbox(uint8_t x)
{
    uint32_t q[8];
    for (uint32_t i = 0u; i < 8u; i++) {
        q[i] = ((uint32_t)x >> i) & 1u;
    }
    sub_bytes(q);
    uint32_t v = 0u;
    for (uint32_t i = 0u; i < 8u; i++) {
        v |= (q[i] & 1u) << i;
    }
    return (uint8_t)v;
}

/* SubWord of a key-schedule word (4 bytes, byte 0 in bits 0..7): the four
 * bytes in plane bits 0..3 of one circuit evaluation */
static uint32_t sub_word(uint32_t w)
{
    uint32_t q[8];
    for (uint32_t i = 0u; i < 8u; i++) {
        uint32_t plane = 0u;
        for (uint32_t k = 0u; k < 4u; k++) {
            plane |= ((w >> ((8u * k) + i)) & 1u) << k;
        }
        q[i] = plane;
    }
    sub_bytes(q);
    uint32_t r = 0u;
    for (uint32_t k = 0u; k < 4u; k++) {
        for (uint32_t i = 0u; i < 8u; i++) {
            r |= ((q[i] >> k) & 1u) << ((8u * k) + i);
        }
    }
    return r;
}

void tfm_aes128_init(tfm_aes128_t *ctx, const uint8_t key[TFM_AES128_KEY_SIZE])
{
    /* FIPS 197 sec. 5.2 with words little-endian (byte 0 of w in bits 0..7):
     * RotWord is then a right rotation by 8 */
    uint32_t w[4u * (TFM_AES128_ROUNDS + 1u)];
    uint32_t rcon = 1u;
    for (uint32_t i = 0u; i < 4u; i++) {
        w[i] = (uint32_t)key[4u * i] | ((uint32_t)key[(4u * i) + 1u] << 8) |
               ((uint32_t)key[(4u * i) + 2u] << 16) | ((uint32_t)key[(4u * i) + 3u] << 24);
    }
    for (uint32_t i = 4u; i < (4u * (TFM_AES128_ROUNDS + 1u)); i++) {
        uint32_t t = w[i - 1u];
        if ((i % 4u) == 0u) { /* public index, not data */
            t = sub_word((t >> 8) | (t << 24)) ^ rcon;
            rcon = ((rcon << 1) ^ (((rcon >> 7) & 1u) * 0x11Bu)) & 0xFFu;
        }
        w[i] = w[i - 4u] ^ t;
    }
    for (uint32_t r = 0u; r <= TFM_AES128_ROUNDS; r++) {
        uint8_t b[TFM_AES_BLOCK_SIZE];
        for (uint32_t k = 0u; k < TFM_AES_BLOCK_SIZE; k++) {
            b[k] = (uint8_t)(w[(4u * r) + (k / 4u)] >> (8u * (k % 4u)));
        }
        to_planes(b, ctx->rk[r]);
        volatile uint8_t *vb = b; /* key material: wiped by volatile stores (kept by the compiler) */
        for (uint32_t k = 0u; k < TFM_AES_BLOCK_SIZE; k++) {
            vb[k] = 0u;
        }
    }
    volatile uint32_t *vw = w;
    for (uint32_t i = 0u; i < (4u * (TFM_AES128_ROUNDS + 1u)); i++) {
        vw[i] = 0u;
    }
}

static void add_round_key(uint32_t q[8], const uint32_t rk[8])
{
    for (uint32_t i = 0u; i < 8u; i++) {
        q[i] ^= rk[i];
    }
}

/* the cipher on the bit planes (state in, state out) */
static void encrypt_planes(const tfm_aes128_t *ctx, uint32_t q[8])
{
    add_round_key(q, ctx->rk[0]);
    for (uint32_t r = 1u; r < TFM_AES128_ROUNDS; r++) {
        sub_bytes(q);
        shift_rows(q);
        mix_columns(q);
        add_round_key(q, ctx->rk[r]);
    }
    sub_bytes(q);
    shift_rows(q);
    add_round_key(q, ctx->rk[TFM_AES128_ROUNDS]);
}

void tfm_aes128_encrypt(const tfm_aes128_t *ctx, const uint8_t in[TFM_AES_BLOCK_SIZE],
                        uint8_t out[TFM_AES_BLOCK_SIZE])
{
    uint32_t q[8];
    to_planes(in, q);
    encrypt_planes(ctx, q);
    from_planes(q, out);
}

void tfm_aes128_cbc_mac(const tfm_aes128_t *ctx, const uint8_t *blocks, uint32_t n, const uint8_t last[TFM_AES_BLOCK_SIZE],
                        uint8_t out[TFM_AES_BLOCK_SIZE])
{
    /* the chaining value stays in bit planes: a block is XORed in its planes
     * (the transposition is linear), one conversion back at the end; `last`
     * is read before `out` is written (they may be the same buffer) */
    uint32_t q[8] = {0u, 0u, 0u, 0u, 0u, 0u, 0u, 0u};
    for (uint32_t b = 0u; b <= n; b++) {
        xor_planes((b < n) ? &blocks[b * TFM_AES_BLOCK_SIZE] : last, q);
        encrypt_planes(ctx, q);
    }
    from_planes(q, out);
}

void tfm_aes128_wipe(tfm_aes128_t *ctx)
{
    volatile uint32_t *p = &ctx->rk[0][0];
    for (uint32_t i = 0u; i < ((TFM_AES128_ROUNDS + 1u) * 8u); i++) {
        p[i] = 0u;
    }
}
