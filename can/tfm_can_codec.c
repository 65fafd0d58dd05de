/**
 * @file tfm_can_codec.c
 * @brief Descriptor-driven signal packing (DBC bit layout, Vector "DBC File
 *        Format Documentation" v1.0.5 conventions for Intel/Motorola order).
 *        Implements no physics equation.  Signal access is word-wise (one
 *        64-bit word per frame, shifts and masks fixed by the descriptor),
 *        bit-identical to the bit-by-bit definition in tfm_can_codec.h.
 */
#include "tfm_can_codec.h"

#include "tfm_can_msgs.h"
#include "tfm_fixp.h"

/*
 * Word-wise signal access (constant time, no data-dependent loop or branch).
 *
 * The 8 payload bytes are read once as a 64-bit word (held as two 32-bit
 * halves, lo = bits 0..31 and hi = bits 32..63, so that Cortex-M4 needs no
 * 64-bit shifts for the DBC signals):
 *   Intel:    little-endian word L, DBC bit b is bit b of L, so an Intel
 *             signal occupies bits [start, start + len) of L.
 *   Motorola: big-endian word B, DBC bit b is bit q(b) = 56 - 8 (b / 8) + b % 8
 *             of B.  The DBC sawtooth successor of b (b - 1 within a byte,
 *             bit 7 of the next byte after bit 0) is q - 1, so a Motorola
 *             signal occupies bits [q(start) - len + 1, q(start)] of B.
 * In both cases the signal is the bit field of the word whose LSB is at the
 * signed position `lsb` (field_lsb below); bits that fall outside the word
 * (positions < 0 or > 63, i.e. outside the 8-byte frame) read as 0 and are not
 * written, exactly like the bit-by-bit definition (kept as the reference in
 * tests/can/test_tfm_can_codec_ref.c).  Every quantity depends on the descriptor
 * only; the data goes through the same shifts and masks whatever its value.
 */

/* The little-endian / big-endian 32-bit word of d[0..3]. */
static uint32_t load32_le(const uint8_t *d)
{
    return (uint32_t)d[0] | ((uint32_t)d[1] << 8) | ((uint32_t)d[2] << 16) | ((uint32_t)d[3] << 24);
}

static uint32_t load32_be(const uint8_t *d)
{
    return ((uint32_t)d[0] << 24) | ((uint32_t)d[1] << 16) | ((uint32_t)d[2] << 8) | (uint32_t)d[3];
}

/* d[0..3] = the little-endian bytes of v. */
static void store32_le(uint8_t *d, uint32_t v)
{
    d[0] = (uint8_t)v;
    d[1] = (uint8_t)(v >> 8);
    d[2] = (uint8_t)(v >> 16);
    d[3] = (uint8_t)(v >> 24);
}

/* d[0..3] = the big-endian bytes of v. */
static void store32_be(uint8_t *d, uint32_t v)
{
    d[0] = (uint8_t)(v >> 24);
    d[1] = (uint8_t)(v >> 16);
    d[2] = (uint8_t)(v >> 8);
    d[3] = (uint8_t)v;
}

/* Signed position of the signal's LSB in its word (see above):
 * Intel 0..255, Motorola -255..63 (start_bit 0..255, len 1..64). */
static int32_t field_lsb(const tfm_can_signal_t *sig, uint32_t len)
{
    const uint32_t start = sig->start_bit;
    const uint32_t in_byte = 56u + (start & 7u);  /* 56..63 */
    const uint32_t byte_bits = 8u * (start >> 3);   /* 0..248 */
    const int32_t q_msb = (int32_t)in_byte - (int32_t)byte_bits;
    const int32_t width = (int32_t)len;
    const int32_t intel = (int32_t)start;
    return (sig->byte_order == (uint8_t)TFM_CAN_MOTOROLA) ? ((q_msb - width) + 1) : intel;
}

/* Mask and value halves of a put for any width 1..64 and any lsb (the
 * 64-bit form: widths 33..64 and Motorola fields running past byte 7, both
 * outside the DBC; the DBC signals take the 32-bit path in the caller). */
static void put_mask_general(int32_t lsb, uint32_t len, int64_t raw, uint32_t *m_lo, uint32_t *m_hi,
                             uint32_t *v_lo, uint32_t *v_hi)
{
    /* Nothing of the field lands in the frame when lsb > 63 or lsb + len <= 0. */
    const uint64_t in = ((lsb < 64) && ((lsb + (int32_t)len) > 0)) ? UINT64_MAX : 0u;
    const uint32_t rs = 64u - len;
    const uint64_t field = UINT64_MAX >> rs;
    /* Two's-complement bit pattern of raw (well defined for every int64). */
    const uint64_t bits = (uint64_t)raw;
    uint64_t mask;
    uint64_t value;
    /* The side is fixed by the descriptor: lsb < 0 only for a Motorola field
     * that runs past byte 7 (its low bits are dropped). */
    if (lsb >= 0) {
        const uint32_t sl = (uint32_t)lsb & 63u;
        mask = (field << sl) & in;
        value = (bits << sl) & mask;
    } else {
        const uint32_t sr = (uint32_t)(-lsb) & 63u;
        mask = (field >> sr) & in;
        value = (bits >> sr) & mask;
    }
    *m_lo = (uint32_t)mask;
    *m_hi = (uint32_t)(mask >> 32);
    *v_lo = (uint32_t)value;
    *v_hi = (uint32_t)(value >> 32);
}

void tfm_can_signal_put(uint8_t *data, const tfm_can_signal_t *sig, int64_t raw)
{
    /* bit_len 0 writes nothing; widths above 64 (outside the descriptor
     * contract 1..32) write nothing either. */
    if ((data == NULL) || (sig == NULL) || (sig->bit_len == 0u) || (sig->bit_len > 64u)) {
        return;
    }
    const uint32_t len = sig->bit_len;
    const uint8_t moto = (uint8_t)TFM_CAN_MOTOROLA;
    const int32_t lsb = field_lsb(sig, len);
    uint32_t m_lo;
    uint32_t m_hi;
    uint32_t v_lo;
    uint32_t v_hi;
    /* The case is fixed by the descriptor (constant per signal), never by
     * the data. */
    if ((len <= 32u) && (lsb >= 0) && (lsb < 64)) {
        /* Every DBC signal: a field of <= 32 bits at word bits lsb.. */
        const uint32_t field = UINT32_MAX >> (32u - len);
        const uint32_t v = (uint32_t)(uint64_t)raw & field;
        if (lsb < 32) {
            /* (x >> 1) >> (31 - lsb) = x >> (32 - lsb), and 0 for lsb = 0 */
            const uint32_t sl = (uint32_t)lsb;
            m_lo = field << sl;
            m_hi = (field >> 1) >> (31u - sl);
            v_lo = v << sl;
            v_hi = (v >> 1) >> (31u - sl);
        } else {
            const uint32_t sl = (uint32_t)lsb - 32u;
            m_lo = 0u;
            m_hi = field << sl;
            v_lo = 0u;
            v_hi = v << sl;
        }
    } else {
        put_mask_general(lsb, len, raw, &m_lo, &m_hi, &v_lo, &v_hi);
    }
    /* Read-modify-write of the 32-bit half / halves the field touches (which
     * ones is fixed by the descriptor: bits below 32 need lsb < 32, bits from
     * 32 up need lsb + len > 32; an untouched half has mask 0 anyway). */
    uint8_t *const lo_half = (sig->byte_order == moto) ? &data[4] : data;
    uint8_t *const hi_half = (sig->byte_order == moto) ? data : &data[4];
    if (lsb < 32) {
        if (sig->byte_order == moto) {
            store32_be(lo_half, (load32_be(lo_half) & ~m_lo) | v_lo);
        } else {
            store32_le(lo_half, (load32_le(lo_half) & ~m_lo) | v_lo);
        }
    }
    if ((lsb + (int32_t)len) > 32) {
        if (sig->byte_order == moto) {
            store32_be(hi_half, (load32_be(hi_half) & ~m_hi) | v_hi);
        } else {
            store32_le(hi_half, (load32_le(hi_half) & ~m_hi) | v_hi);
        }
    }
}


/* tfm_can_signal_get without the call (also used by tfm_can_message_range_errors). */
static inline int64_t signal_get(const uint8_t *data, const tfm_can_signal_t *sig)
{
    if ((data == NULL) || (sig == NULL) || (sig->bit_len == 0u) || (sig->bit_len > 32u)) {
        return 0;
    }
    const uint32_t len = sig->bit_len;
    const int32_t lsb = field_lsb(sig, len);
    /* The word as two 32-bit halves: lo = bits 0..31, hi = bits 32..63. */
    const uint8_t moto = (uint8_t)TFM_CAN_MOTOROLA;
    const uint32_t lo = (sig->byte_order == moto) ? load32_be(&data[4]) : load32_le(data);
    const uint32_t hi = (sig->byte_order == moto) ? load32_be(data) : load32_le(&data[4]);
    /* win = word bits lsb .. lsb+31 (0 outside the frame).  The case is fixed
     * by the descriptor (constant per signal), never by the data. */
    uint32_t win;
    if ((lsb >= 0) && (lsb < 32)) {
        /* (hi << 1) << (31 - lsb) = hi << (32 - lsb), and 0 for lsb = 0 */
        win = (lo >> (uint32_t)lsb) | ((hi << 1) << (31u - (uint32_t)lsb));
    } else if ((lsb >= 32) && (lsb < 64)) {
        win = hi >> ((uint32_t)lsb - 32u);
    } else if ((lsb < 0) && ((lsb + (int32_t)len) > 0)) {
        /* Motorola field running past byte 7: len <= 32 gives -lsb <= 31 */
        win = lo << ((uint32_t)(-lsb) & 31u);
    } else {
        win = 0u; /* no bit of the field inside the frame */
    }
    const uint32_t field = UINT32_MAX >> (32u - len);
    const uint32_t bits = win & field;
    /* Sign extension by mask: m = 2^(len-1) for a signed signal (bit 0 of
     * is_signed), 0 otherwise; (bits ^ m) - m subtracts 2^len exactly when
     * the sign bit is set. */
    const uint32_t m = ((uint32_t)sig->is_signed & 1u) << (len - 1u);
    const uint32_t flipped = bits ^ m;
    return (int64_t)flipped - (int64_t)m;
}

int64_t tfm_can_signal_get(const uint8_t *data, const tfm_can_signal_t *sig)
{
    return signal_get(data, sig);
}

int64_t tfm_can_signal_encode(const tfm_can_signal_t *sig, int64_t phys)
{
    if (sig == NULL) {
        return 0;
    }
    int64_t p = (phys < sig->min_phys) ? sig->min_phys : phys;
    p = (p > sig->max_phys) ? sig->max_phys : p;
    const int64_t d = p - (int64_t)sig->offset_num;
    int64_t raw;
    /* The case is fixed by the descriptor, never by the data. */
    if (sig->factor_num == 1) {
        raw = d;
    } else if (sig->factor_num > 1) {
        /* Generator guarantee: d fits int32 whenever factor_num != 1. */
        raw = (int64_t)tfm_can_div_round_s32((int32_t)d, sig->factor_num);
    } else {
        raw = (int64_t)tfm_div_q((int32_t)d, sig->factor_num, 0u); /* outside the contract (factor_num > 0) */
    }
    raw = (raw < sig->raw_min) ? sig->raw_min : raw;
    /* Last clamp as a mask select: as a ternary in the return, gcc emits a
     * data-dependent branch (1 vs 3 instructions on Cortex-M4). */
    const uint64_t over = (raw > sig->raw_max) ? UINT64_MAX : 0u;
    const uint64_t sel = ((uint64_t)raw & ~over) | ((uint64_t)sig->raw_max & over);
    return (int64_t)sel;
}

int64_t tfm_can_signal_decode(const tfm_can_signal_t *sig, int64_t raw)
{
    if (sig == NULL) {
        return 0;
    }
    /* |raw| < 2^32 and |factor_num| < 2^31: the product fits int64. */
    return raw * (int64_t)sig->factor_num + (int64_t)sig->offset_num;
}

int tfm_can_signal_in_range(const tfm_can_signal_t *sig, int64_t raw)
{
    if (sig == NULL) {
        return 0;
    }
    /* both comparisons always evaluated (no short circuit on the data) */
    const uint32_t one = 1u;
    const uint32_t zero = 0u;
    const uint32_t below = (raw < sig->raw_min) ? one : zero;
    const uint32_t above = (raw > sig->raw_max) ? one : zero;
    const uint32_t out = below | above;
    return (out == 0u) ? 1 : 0;
}

const tfm_can_message_t *tfm_can_message_by_id(uint32_t frame_id)
{
    const tfm_can_message_t *found = NULL;
    for (uint32_t i = 0u; i < TFM_CAN_MESSAGE_COUNT; i++) {
        found = (tfm_can_messages[i].frame_id == frame_id) ? &tfm_can_messages[i] : found;
    }
    return found;
}

const char *tfm_can_signal_choice(const tfm_can_signal_t *sig, int64_t raw)
{
    if ((sig == NULL) || (sig->choices == NULL)) {
        return NULL;
    }
    const char *label = NULL;
    for (uint32_t i = 0u; i < sig->choice_count; i++) {
        label = ((int64_t)sig->choices[i].value == raw) ? sig->choices[i].label : label;
    }
    return label;
}

uint32_t tfm_can_message_range_errors(const tfm_can_message_t *msg, const uint8_t *data)
{
    if ((msg == NULL) || (data == NULL)) {
        return 1u;
    }
    const uint32_t one = 1u;
    const uint32_t zero = 0u;
    uint32_t errors = 0u;
    for (uint32_t i = 0u; i < msg->signal_count; i++) {
        const tfm_can_signal_t *sig = &msg->signals[i];
        const int64_t raw = signal_get(data, sig);
        /* both comparisons always evaluated (no short circuit on the data) */
        const uint32_t below = (raw < sig->raw_min) ? one : zero;
        const uint32_t above = (raw > sig->raw_max) ? one : zero;
        errors += below | above;
    }
    return errors;
}
