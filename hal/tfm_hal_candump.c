/**
 * @file tfm_hal_candump.c
 * @brief candump log reader / writer (format of can-utils lib.c
 *        sprint_canframe / parse_canframe and candump.c log output).
 */
#include "tfm_hal_candump.h"

#include <errno.h>
#include <stdarg.h>
#include <string.h>

#define CAN_ERR_FLAG_BIT 0x20000000u

static int why_fail(char *why, size_t n, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    if (why != NULL && n > 0u) {
        (void)vsnprintf(why, n, fmt, ap);
    }
    va_end(ap);
    return -1;
}

int tfm_hal_candump_hex_digit(char c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'a' && c <= 'f') {
        return c - 'a' + 10;
    }
    if (c >= 'A' && c <= 'F') {
        return c - 'A' + 10;
    }
    return -1;
}

static int is_blank(char c)
{
    return c == ' ' || c == '\t';
}

static int is_end(char c)
{
    return c == '\0' || c == '\n' || c == '\r';
}

static const char *skip_blanks(const char *p)
{
    while (is_blank(*p)) {
        p++;
    }
    return p;
}

static int fd_len_ok(unsigned n)
{
    return n <= 8u || n == 12u || n == 16u || n == 20u || n == 24u || n == 32u || n == 48u || n == 64u;
}

/* hex byte pairs with optional '.' separators until a blank or the end */
static int parse_data(const char **pp, uint8_t *dst, unsigned max, unsigned *len, char *why, size_t n)
{
    const char *p = *pp;
    unsigned k = 0;
    while (!is_end(*p) && !is_blank(*p) && *p != '_') {
        if (*p == '.') {
            p++;
            continue;
        }
        int hi = tfm_hal_candump_hex_digit(p[0]);
        if (hi < 0) {
            return why_fail(why, n, "bad character '%c' in the data", p[0]);
        }
        int lo = tfm_hal_candump_hex_digit(p[1]);
        if (lo < 0) {
            if (is_end(p[1]) || is_blank(p[1]) || p[1] == '.' || p[1] == '_') {
                return why_fail(why, n, "odd number of hex digits in the data");
            }
            return why_fail(why, n, "bad character '%c' in the data", p[1]);
        }
        if (k >= max) {
            return why_fail(why, n, "more than %u data bytes", max);
        }
        dst[k++] = (uint8_t)((hi << 4) | lo);
        p += 2;
    }
    *len = k;
    *pp = p;
    return 0;
}

/* Hex digit values by character, -1 for anything else (the fast path). */
static const signed char HEXV[256] = {
    ['0'] = 1, ['1'] = 2, ['2'] = 3, ['3'] = 4, ['4'] = 5, ['5'] = 6, ['6'] = 7, ['7'] = 8, ['8'] = 9, ['9'] = 10,
    ['A'] = 11, ['B'] = 12, ['C'] = 13, ['D'] = 14, ['E'] = 15, ['F'] = 16,
    ['a'] = 11, ['b'] = 12, ['c'] = 13, ['d'] = 14, ['e'] = 15, ['f'] = 16,
};
/* value of hex digit c, or -1 (the table holds value + 1 so that 0 = not hex) */
#define HEX_OF(c) ((int)HEXV[(unsigned char)(c)] - 1)

/*
 * Fast path for the exact shape that `candump -l` and tfm_hal_candump_write
 * produce: "(S.F) IFACE III#DD...", S 1..19 digits, F 6 or 9 digits, single
 * spaces, IFACE 1..15 characters, a 3-digit standard id <= 7FF, 0..8 data bytes
 * as hex pairs without separators, then the end of the line ("\n" or nothing).
 * 1 with *rec filled exactly as the general parser fills it; 0 when the line
 * has any other shape (or is malformed): the general parser then decides,
 * with its error messages. The caller has checked line and rec.
 */
/* The timestamp "(S.F) " of the fast path: the position after it, or NULL
 * (any other shape); *sec, *frac (as written) and *fd (6 or 9) set. */
static const char *fast_timestamp(const char *line, uint64_t *sec_out, uint32_t *frac_out, size_t *fd_out)
{
    const char *p = line;
    if (*p != '(') {
        return NULL;
    }
    p++;
    uint64_t sec = 0u;
    const char *const s0 = p;
    while (*p >= '0' && *p <= '9') {
        sec = sec * 10u + (uint64_t)(*p - '0');
        p++;
    }
    const size_t sd = (size_t)(p - s0);
    if (sd == 0u || sd > 19u || *p != '.') {
        return NULL; /* 19 digits cannot overflow 64 bits */
    }
    p++;
    uint32_t frac = 0u;
    const char *const f0 = p;
    while (*p >= '0' && *p <= '9' && p - f0 < 10) {
        frac = frac * 10u + (uint32_t)(*p - '0');
        p++;
    }
    const size_t fd = (size_t)(p - f0);
    if ((fd != 6u && fd != 9u) || p[0] != ')' || p[1] != ' ') {
        return NULL;
    }
    *sec_out = sec;
    *frac_out = frac;
    *fd_out = fd;
    return p + 2;
}

/* The rest of a fast-path line after its timestamp: "IFACE III#DD..". */
static int fast_rest(const char *p, uint64_t sec, uint32_t frac, size_t fd, tfm_hal_candump_rec_t *rec)
{
    const char *const i0 = p;
    while (*p != ' ' && *p != '\t' && !is_end(*p) && p - i0 <= (ptrdiff_t)TFM_HAL_CANDUMP_IFACE_MAX) {
        p++;
    }
    const size_t il = (size_t)(p - i0);
    if (il == 0u || il > TFM_HAL_CANDUMP_IFACE_MAX || *p != ' ') {
        return 0;
    }
    p++;
    /* one character at a time: nothing is read past the terminating NUL */
    const int h0 = HEX_OF(p[0]);
    if (h0 < 0 || h0 > 7) {
        return 0;
    }
    const int h1 = HEX_OF(p[1]);
    if (h1 < 0) {
        return 0;
    }
    const int h2 = HEX_OF(p[2]);
    if (h2 < 0 || p[3] != '#') {
        return 0;
    }
    p += 4;
    uint8_t data[8];
    unsigned len = 0u;
    for (;;) {
        const int hi = HEX_OF(p[0]);
        if (hi < 0) {
            break;
        }
        const int lo = HEX_OF(p[1]);
        if (lo < 0 || len >= 8u) {
            return 0;
        }
        data[len++] = (uint8_t)((hi << 4) | lo);
        p += 2;
    }
    if (!(p[0] == '\0' || (p[0] == '\n' && p[1] == '\0'))) {
        return 0;
    }
    memset(rec, 0, sizeof *rec);
    rec->sec = sec;
    rec->nsec = (fd == 6u) ? frac * 1000u : frac;
    rec->frac_digits = (uint8_t)fd;
    memcpy(rec->iface, i0, il);
    rec->frame.id = ((uint32_t)h0 << 8) | ((uint32_t)h1 << 4) | (uint32_t)h2;
    rec->frame.len = (uint8_t)len;
    memcpy(rec->frame.data, data, len);
    return 1;
}


/* The 8 bytes at p as a little-endian word (byte 0 lowest): one load, with
 * a byte swap on a big-endian host. */
static uint64_t load_le64(const char *p)
{
    uint64_t w;
    memcpy(&w, p, sizeof w);
#if defined(__BYTE_ORDER__) && (__BYTE_ORDER__ == __ORDER_BIG_ENDIAN__)
    w = __builtin_bswap64(w);
#endif
    return w;
}

/* 1 if every byte of w is an ASCII digit: high nibble 3, and adding 6 to
 * each byte does not carry into it (low nibble <= 9; no carry leaves a byte) */
static int all_digits8(uint64_t w)
{
    return ((w & 0xF0F0F0F0F0F0F0F0ull) == 0x3030303030303030ull) &&
           (((w + 0x0606060606060606ull) & 0xF0F0F0F0F0F0F0F0ull) == 0x3030303030303030ull);
}

/* The number written by the 8 ASCII digits of w (byte 0 the most
 * significant): pairs, then quadruples, then the eight, by multiplies. */
static uint32_t digits8_value(uint64_t w)
{
    w &= 0x0F0F0F0F0F0F0F0Full;
    w = ((w * 10u) + (w >> 8)) & 0x00FF00FF00FF00FFull;
    w = ((w * 100u) + (w >> 16)) & 0x0000FFFF0000FFFFull;
    w = ((w * 10000u) + (w >> 32)) & 0xFFFFFFFFull;
    return (uint32_t)w;
}

/*
 * Fast path for the exact shape that `candump -l` and tfm_hal_candump_write
 * produce: "(S.F) IFACE III#DD...", S 1..19 digits, F 6 or 9 digits, single
 * spaces, IFACE 1..15 characters, a 3-digit standard id <= 7FF, 0..8 data bytes
 * as hex pairs without separators, then the end of the line ("\n" or nothing).
 * 1 with *rec filled exactly as the general parser fills it; 0 when the line
 * has any other shape (or is malformed): the general parser then decides,
 * with its error messages. The caller has checked line and rec; n is the
 * number of bytes readable at line (its length, NUL excluded, or more).
 * candump -l writes 10-digit seconds and 6-digit fractions: that timestamp is
 * read eight digits at a time (same values as the digit loop).
 */
static int parse_line_fast(const char *line, size_t n, tfm_hal_candump_rec_t *rec)
{
    uint64_t sec;
    uint32_t frac;
    size_t fd;
    if (n >= 20u && line[0] == '(' && line[11] == '.' && line[18] == ')' && line[19] == ' ') {
        const uint64_t ws = load_le64(&line[1]);
        /* bytes 12..17 as the low six digits of an eight-digit word "00FFFFFF" */
        const uint64_t wf = (load_le64(&line[12]) << 16) | 0x3030u;
        const unsigned c9 = (unsigned char)line[9] - (unsigned)'0';
        const unsigned c10 = (unsigned char)line[10] - (unsigned)'0';
        if (all_digits8(ws) && c9 <= 9u && c10 <= 9u && all_digits8(wf)) {
            sec = ((uint64_t)digits8_value(ws) * 100u) + (uint64_t)(c9 * 10u + c10);
            frac = digits8_value(wf);
            return fast_rest(&line[20], sec, frac, 6u, rec);
        }
    }
    const char *p = fast_timestamp(line, &sec, &frac, &fd);
    if (p == NULL) {
        return 0;
    }
    return fast_rest(p, sec, frac, fd, rec);
}

int tfm_hal_candump_parse_line(const char *line, tfm_hal_candump_rec_t *rec, char *why, size_t whylen)
{
    if (line == NULL || rec == NULL) {
        return why_fail(why, whylen, "no line");
    }
    if (parse_line_fast(line, strnlen(line, 20u), rec) == 1) {
        return 1;
    }
    memset(rec, 0, sizeof *rec);
    const char *p = skip_blanks(line);
    if (is_end(*p) || *p == '#') {
        return 0;
    }
    /* ---- (seconds.fraction) ---- */
    if (*p != '(') {
        return why_fail(why, whylen, "expected '(' starting the timestamp");
    }
    p++;
    unsigned digits = 0;
    uint64_t sec = 0;
    while (*p >= '0' && *p <= '9') {
        if (digits >= 20u || sec > (UINT64_MAX - 9u) / 10u) {
            return why_fail(why, whylen, "timestamp seconds too large");
        }
        sec = sec * 10u + (uint64_t)(*p - '0');
        digits++;
        p++;
    }
    if (digits == 0u) {
        return why_fail(why, whylen, "timestamp has no seconds");
    }
    if (*p != '.') {
        return why_fail(why, whylen, "expected '.' in the timestamp");
    }
    p++;
    unsigned fd = 0;
    uint32_t frac = 0;
    while (*p >= '0' && *p <= '9') {
        if (fd < 9u) {
            frac = frac * 10u + (uint32_t)(*p - '0');
        }
        fd++;
        p++;
    }
    if (fd != 6u && fd != 9u) {
        return why_fail(why, whylen, "timestamp fraction must have 6 or 9 digits, has %u", fd);
    }
    if (*p != ')') {
        return why_fail(why, whylen, "expected ')' closing the timestamp");
    }
    p++;
    rec->sec = sec;
    rec->nsec = (fd == 6u) ? frac * 1000u : frac;
    rec->frac_digits = (uint8_t)fd;
    /* ---- interface ---- */
    if (!is_blank(*p)) {
        return why_fail(why, whylen, "expected a blank after the timestamp");
    }
    p = skip_blanks(p);
    unsigned k = 0;
    while (!is_end(*p) && !is_blank(*p)) {
        if (k >= TFM_HAL_CANDUMP_IFACE_MAX) {
            return why_fail(why, whylen, "interface name longer than %u characters", TFM_HAL_CANDUMP_IFACE_MAX);
        }
        rec->iface[k++] = *p++;
    }
    if (k == 0u) {
        return why_fail(why, whylen, "missing interface name");
    }
    p = skip_blanks(p);
    if (is_end(*p)) {
        return why_fail(why, whylen, "missing frame after the interface name");
    }
    /* ---- id ---- */
    unsigned idd = 0;
    uint32_t id = 0;
    while (tfm_hal_candump_hex_digit(*p) >= 0) {
        if (idd >= 8u) {
            return why_fail(why, whylen, "identifier longer than 8 hex digits");
        }
        id = (id << 4) | (uint32_t)tfm_hal_candump_hex_digit(*p);
        idd++;
        p++;
    }
    if (idd == 0u) {
        return why_fail(why, whylen, "frame must start with a hex identifier");
    }
    if (*p != '#') {
        return why_fail(why, whylen, "expected '#' after the identifier");
    }
    p++;
    tfm_can_frame_t *f = &rec->frame;
    if (idd <= 3u) {
        if (id > TFM_CAN_SFF_MASK) {
            return why_fail(why, whylen, "standard identifier %03X above 7FF", (unsigned)id);
        }
        f->id = id;
    } else {
        if ((id & CAN_ERR_FLAG_BIT) != 0u) {
            f->flags |= TFM_CAN_FLAG_ERR;
        } else if (id > TFM_CAN_EFF_MASK) {
            return why_fail(why, whylen, "extended identifier %08X above 1FFFFFFF", (unsigned)id);
        } else {
            f->flags |= TFM_CAN_FLAG_EXT;
        }
        f->id = id & TFM_CAN_EFF_MASK & ~CAN_ERR_FLAG_BIT;
    }
    unsigned len = 0;
    if (*p == '#') {
        /* CAN FD */
        p++;
        int fl = tfm_hal_candump_hex_digit(*p);
        if (fl < 0) {
            return why_fail(why, whylen, "CAN FD frame needs a flags hex digit after '##'");
        }
        /* every value 0..F is read: bit 0 BRS, bit 1 ESI, bit 2 FDF (Linux 6
         * candump sets it on every FD frame: implied by "##"), bit 3
         * reserved (ignored) */
        if ((f->flags & TFM_CAN_FLAG_ERR) != 0u) {
            return why_fail(why, whylen, "error frames cannot be CAN FD");
        }
        p++;
        f->flags |= TFM_CAN_FLAG_FD;
        f->flags |= (uint8_t)(((fl & 1) ? TFM_CAN_FLAG_BRS : 0u) | ((fl & 2) ? TFM_CAN_FLAG_ESI : 0u));
        if (parse_data(&p, f->data, TFM_CAN_MAX_DLEN, &len, why, whylen) != 0) {
            return -1;
        }
        if (!fd_len_ok(len)) {
            return why_fail(why, whylen, "%u data bytes is not a CAN FD length", len);
        }
    } else if (*p == 'R' || *p == 'r') {
        p++;
        if (*p >= '0' && *p <= '8') {
            len = (unsigned)(*p - '0');
            p++;
        } else if (*p == '9') {
            return why_fail(why, whylen, "remote frame length above 8");
        }
        if ((f->flags & TFM_CAN_FLAG_ERR) != 0u) {
            return why_fail(why, whylen, "error frames cannot be remote frames");
        }
        f->flags |= TFM_CAN_FLAG_RTR;
    } else {
        if (parse_data(&p, f->data, 8u, &len, why, whylen) != 0) {
            return -1;
        }
        if (*p == '_') { /* classic len8_dlc suffix: _9.._F, ignored */
            if (tfm_hal_candump_hex_digit(p[1]) < 9 || len != 8u) {
                return why_fail(why, whylen, "bad '_<dlc>' suffix (needs 8 data bytes and a DLC 9..F)");
            }
            p += 2;
        }
    }
    f->len = (uint8_t)len;
    /* ---- trailing: blanks, optional direction marker ---- */
    p = skip_blanks(p);
    if ((*p == 'R' || *p == 'T') && (is_end(p[1]) || is_blank(p[1]))) {
        p = skip_blanks(p + 1);
    }
    if (!is_end(*p)) {
        return why_fail(why, whylen, "unexpected text after the frame: '%.20s'", p);
    }
    if (*p == '\r' && !is_end(p[1])) {
        return why_fail(why, whylen, "carriage return inside the line");
    }
    return 1;
}

static const char HEX[] = "0123456789ABCDEF";

/* "00".."FF": the two hex digits of byte b at HEX_PAIRS[2 * b] */
static const char HEX_PAIRS[513] =
    "000102030405060708090A0B0C0D0E0F101112131415161718191A1B1C1D1E1F"
    "202122232425262728292A2B2C2D2E2F303132333435363738393A3B3C3D3E3F"
    "404142434445464748494A4B4C4D4E4F505152535455565758595A5B5C5D5E5F"
    "606162636465666768696A6B6C6D6E6F707172737475767778797A7B7C7D7E7F"
    "808182838485868788898A8B8C8D8E8F909192939495969798999A9B9C9D9E9F"
    "A0A1A2A3A4A5A6A7A8A9AAABACADAEAFB0B1B2B3B4B5B6B7B8B9BABBBCBDBEBF"
    "C0C1C2C3C4C5C6C7C8C9CACBCCCDCECFD0D1D2D3D4D5D6D7D8D9DADBDCDDDEDF"
    "E0E1E2E3E4E5E6E7E8E9EAEBECEDEEEFF0F1F2F3F4F5F6F7F8F9FAFBFCFDFEFF";

/* "00".."99": the two decimal digits of d < 100 at DEC_PAIRS[2 * d] */
static const char DEC_PAIRS[201] =
    "0001020304050607080910111213141516171819"
    "2021222324252627282930313233343536373839"
    "4041424344454647484950515253545556575859"
    "6061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

/* n decimal digits of v, zero padded, at p (two at a time) */
static void put_dec(char *p, uint64_t v, size_t n)
{
    size_t i = n;
    for (; i >= 2u; i -= 2u) {
        memcpy(&p[i - 2u], &DEC_PAIRS[2u * (size_t)(v % 100u)], 2u);
        v /= 100u;
    }
    if (i == 1u) {
        p[0] = (char)('0' + (int)(v % 10u));
    }
}

/* decimal digits of v (1..20) */
static size_t dec_digits(uint64_t v)
{
    size_t n = 1u;
    while (v >= 10u) {
        v /= 10u;
        n++;
    }
    return n;
}

int tfm_hal_candump_format_stamp(const tfm_hal_candump_rec_t *rec, char *buf, size_t buflen)
{
    if (rec == NULL || buf == NULL) {
        return -1;
    }
    const size_t il = strnlen(rec->iface, sizeof rec->iface);
    if (il == 0u || il > TFM_HAL_CANDUMP_IFACE_MAX || rec->nsec > 999999999u) {
        return -1;
    }
    for (size_t i = 0; i < il; i++) {
        if (is_blank(rec->iface[i]) || is_end(rec->iface[i])) {
            return -1;
        }
    }
    const size_t sd = (rec->sec <= 9999999999ull) ? 10u : dec_digits(rec->sec); /* "%010llu" */
    const size_t fd = (rec->frac_digits == 9u) ? 9u : 6u;
    const size_t n = 1u + sd + 1u + fd + 2u + il + 1u;
    if (n > buflen) {
        return -1;
    }
    char *p = buf;
    *p++ = '(';
    put_dec(p, rec->sec, sd);
    p += sd;
    *p++ = '.';
    put_dec(p, (fd == 9u) ? rec->nsec : rec->nsec / 1000u, fd);
    p += fd;
    *p++ = ')';
    *p++ = ' ';
    memcpy(p, rec->iface, il);
    p += il;
    *p++ = ' ';
    return (int)n;
}

/* id as n upper-case hex digits at p */
static void put_hex(char *p, uint32_t v, size_t n)
{
    for (size_t i = n; i > 0u; i--) {
        p[i - 1u] = HEX[v & 0x0Fu];
        v >>= 4;
    }
}

int tfm_hal_candump_format_frame(const tfm_can_frame_t *f, char *buf, size_t buflen)
{
    if (f == NULL || buf == NULL) {
        return -1;
    }
    if (f->flags == 0u && f->id <= TFM_CAN_SFF_MASK && f->len <= 8u && buflen >= 20u) {
        /* the common case, a classic 11-bit data frame: "III#DD..", from
         * locals (the stores through char * cannot then alias the frame) */
        const uint32_t id = f->id;
        const unsigned len = f->len;
        uint8_t d[8];
        memcpy(d, f->data, sizeof d);
        buf[0] = HEX[(id >> 8) & 0x0Fu];
        buf[1] = HEX[(id >> 4) & 0x0Fu];
        buf[2] = HEX[id & 0x0Fu];
        buf[3] = '#';
        for (unsigned i = 0; i < len; i++) {
            memcpy(&buf[4u + 2u * i], &HEX_PAIRS[2u * d[i]], 2u);
        }
        return (int)(4u + 2u * len);
    }
    const int fd = (f->flags & TFM_CAN_FLAG_FD) != 0u;
    const int rtr = !fd && (f->flags & TFM_CAN_FLAG_RTR) != 0u;
    if ((fd && !fd_len_ok(f->len)) || (!fd && f->len > 8u)) {
        return -1;
    }
    const int err = (f->flags & TFM_CAN_FLAG_ERR) != 0u;
    if (err && (fd || (f->flags & TFM_CAN_FLAG_RTR) != 0u)) {
        return -1;
    }
    if (!err && (f->flags & TFM_CAN_FLAG_EXT) == 0u && f->id > TFM_CAN_SFF_MASK) {
        return -1;
    }
    const size_t idn = (err || (f->flags & TFM_CAN_FLAG_EXT) != 0u) ? 8u : 3u;
    const size_t n = idn + 1u + (rtr ? ((f->len > 0u) ? 2u : 1u) : ((fd ? 2u : 0u) + 2u * (size_t)f->len));
    if (n > buflen) {
        return -1;
    }
    char *p = buf;
    const uint32_t id = err ? ((f->id & TFM_CAN_EFF_MASK) | CAN_ERR_FLAG_BIT) : (f->id & TFM_CAN_EFF_MASK);
    put_hex(p, id, idn);
    p += idn;
    *p++ = '#';
    if (rtr) {
        *p++ = 'R';
        if (f->len > 0u) {
            *p++ = HEX[f->len];
        }
        return (int)n;
    }
    if (fd) {
        const unsigned fl = ((f->flags & TFM_CAN_FLAG_BRS) ? 1u : 0u) | ((f->flags & TFM_CAN_FLAG_ESI) ? 2u : 0u);
        *p++ = '#';
        *p++ = HEX[fl];
    }
    for (unsigned i = 0; i < f->len; i++) {
        *p++ = HEX[f->data[i] >> 4];
        *p++ = HEX[f->data[i] & 0x0Fu];
    }
    return (int)n;
}

int tfm_hal_candump_format(const tfm_hal_candump_rec_t *rec, char *buf, size_t buflen)
{
    if (rec == NULL || buf == NULL) {
        return -1;
    }
    char out[TFM_HAL_CANDUMP_LINE_MAX];
    const int a = tfm_hal_candump_format_stamp(rec, out, sizeof out);
    if (a < 0) {
        return -1;
    }
    const int b = tfm_hal_candump_format_frame(&rec->frame, &out[a], sizeof out - (size_t)a);
    if (b < 0) {
        return -1;
    }
    const size_t k = (size_t)a + (size_t)b;
    if (k + 1u > buflen) {
        return -1;
    }
    memcpy(buf, out, k);
    buf[k] = '\0';
    return (int)k;
}

int tfm_hal_candump_write(FILE *fp, const tfm_hal_candump_rec_t *rec)
{
    char line[TFM_HAL_CANDUMP_LINE_MAX + 1u];
    const int n = tfm_hal_candump_format(rec, line, sizeof line);
    if (fp == NULL || n < 0) {
        return -1;
    }
    line[n] = '\n';
    return (fwrite(line, 1u, (size_t)n + 1u, fp) != (size_t)n + 1u) ? -1 : 0;
}

int tfm_hal_candump_open(tfm_hal_candump_reader_t *r, const char *path)
{
    if (r == NULL || path == NULL) {
        return -1;
    }
    memset(r, 0, sizeof *r);
    (void)snprintf(r->path, sizeof r->path, "%s", (strcmp(path, "-") == 0) ? "<stdin>" : path);
    if (strcmp(path, "-") == 0) {
        r->fp = stdin;
        return 0;
    }
    r->fp = fopen(path, "r");
    if (r->fp == NULL) {
        (void)snprintf(r->err, sizeof r->err, "%s:0: cannot open: %s", r->path, strerror(errno));
        return -1;
    }
    r->owns_fp = 1;
    /* the reader reads blocks of its own (r->buf): unbuffered, fread reads
     * them from the file directly instead of copying each out of a stdio
     * buffer (the copy was ~1 % of the host replay's time) */
    (void)setvbuf(r->fp, NULL, _IONBF, 0u);
    return 0;
}

/* The next line of the stream into line[] (TFM_HAL_CANDUMP_READ_MAX + 2
 * bytes: the characters, its '\n' if any, a NUL).  Returns its length
 * with the '\n', 0 at the end of the stream, -1 on a read error, -2 for a
 * line longer than TFM_HAL_CANDUMP_READ_MAX (consumed up to and including
 * its newline).  Blocks of r->buf are filled by fread; lines found by memchr
 * (fgets + strlen per line cost the host replay about 2 % of its time). */
static long read_line(tfm_hal_candump_reader_t *r, char line[TFM_HAL_CANDUMP_READ_MAX + 2u])
{
    size_t n = 0u;
    int too_long = 0;
    for (;;) {
        if (r->pos >= r->end) {
            if (r->eof) {
                break;
            }
            const size_t got = fread(r->buf, 1u, sizeof r->buf, r->fp);
            r->pos = 0u;
            r->end = got;
            if (got == 0u) {
                if (ferror(r->fp)) {
                    return -1;
                }
                r->eof = 1;
                break;
            }
        }
        const char *s = &r->buf[r->pos];
        const size_t avail = r->end - r->pos;
        const char *nl = memchr(s, '\n', avail);
        const size_t take = (nl != NULL) ? (size_t)(nl - s) + 1u : avail;
        const size_t chars = (nl != NULL) ? take - 1u : take; /* without the newline */
        if (too_long || n + chars > TFM_HAL_CANDUMP_READ_MAX) {
            too_long = 1;
        } else {
            memcpy(&line[n], s, take);
            n += take;
        }
        r->pos += take;
        if (nl != NULL) {
            break;
        }
    }
    if (too_long) {
        return -2;
    }
    line[n] = '\0';
    return (long)n;
}

int tfm_hal_candump_next(tfm_hal_candump_reader_t *r, tfm_hal_candump_rec_t *rec)
{
    if (r == NULL || r->fp == NULL) {
        return -1;
    }
    char line[TFM_HAL_CANDUMP_READ_MAX + 2u];
    for (;;) {
        const long n = read_line(r, line);
        if (n == 0) {
            return 0;
        }
        if (n == -1) {
            (void)snprintf(r->err, sizeof r->err, "%s:%lu: read error", r->path, r->line + 1u);
            return -1;
        }
        r->line++;
        if (n == -2) {
            (void)snprintf(r->err, sizeof r->err, "%s:%lu: line longer than %u characters",
                           r->path, r->line, TFM_HAL_CANDUMP_READ_MAX);
            return -1;
        }
        char why[200];
        if (r->format == 0) {
            const char *q = line;
            while (*q == ' ' || *q == '\t' || *q == '\r' || *q == '\n') {
                q++;
            }
            if (*q != '\0') {
                r->format = tfm_hal_asc_is_header(q) ? 2 : 1;
            }
        }
        int rc = (r->format == 2) ? tfm_hal_asc_parse_line(&r->asc, line, rec, why, sizeof why)
                                  : tfm_hal_candump_parse_line(line, rec, why, sizeof why);
        if (rc < 0) {
            (void)snprintf(r->err, sizeof r->err, "%s:%lu: %s", r->path, r->line, why);
            return -1;
        }
        if (rc == 1) {
            return 1;
        }
    }
}

void tfm_hal_candump_close(tfm_hal_candump_reader_t *r)
{
    if (r != NULL && r->fp != NULL && r->owns_fp) {
        (void)fclose(r->fp);
    }
    if (r != NULL) {
        r->fp = NULL;
    }
}
