/**
 * @file tfm_blob.c
 * @brief Validator and accessors of the calibration blob; layout and contract
 *        in tfm_blob.h.
 *
 * Implements no published equation (a file format).
 *
 * Safety rules of this file
 *   - Every header / descriptor field is read with the little-endian byte
 *     getters below (no pointer casts, no alignment needed, no read past the
 *     bounds checked just before).
 *   - Every "offset + size <= limit" test is done in uint64_t, where neither
 *     side can wrap (offsets < 2^32, sizes < 2^20), so offsets near
 *     UINT32_MAX are refused instead of wrapping to small numbers.
 *   - A field is used as an index or size only after the check that bounds
 *     it.  Nothing outside [buf, buf + size) is read.
 *
 * Order of the checks (each failure has its own code; the first failing
 * check decides):
 *   1. NULL, host endianness, size >= header + CRC (TOO_SHORT), magic,
 *      format_version, header_size == 64 and total_size == size (BAD_HEADER)
 *   2. CRC-32 over [0, size - 4) (BAD_CRC)
 *   3. header strings: tire_id and generator printable ASCII, 1..N-1 chars,
 *      NUL-terminated and NUL-padded (BAD_HEADER)
 *   4. axis_count 1..16 (AXIS_COUNT), table_count 1..64 (TABLE_COUNT)
 *   5. directories inside [64, size - 4) (OUT_OF_BOUNDS)
 *   6. every axis / table array inside [64, size - 4), sizes taken from the
 *      raw length / element_count fields (OUT_OF_BOUNDS)
 *   7. buffer 4-byte aligned, axis arrays 4-byte, table arrays 2-byte
 *      aligned (ALIGNMENT)
 *   8. per axis: flags other than bit 0 or reserved fields not 0
 *      (BAD_HEADER), length 2..64 (AXIS_LENGTH), strictly ascending
 *      (AXIS_NOT_MONOTONIC), each interval <= 65535 and, if uniform, all
 *      equal (AXIS_INTERVAL)
 *   9. Q formats and units: axis frac_bits 0..30, table frac_bits 0..15,
 *      value_type S16 (BAD_QFORMAT); quantity and unit codes (BAD_UNIT);
 *      table reserved fields 0 (BAD_HEADER)
 *  10. per table: dims 1..3, axis indices < axis_count, unused slots 0xFF
 *      (TABLE_AXES); element_count == product of axis lengths
 *      (ELEMENT_COUNT); table_id unique (TABLE_COUNT)
 *
 * The validator runs once at initialisation (not in the control loop); its
 * loops are bounded by the format limits (16 axes x 64 breakpoints, 64
 * tables) and by the buffer size (CRC).
 */
#include <stddef.h>
#include <stdint.h>

#include "tfm_blob.h"
#include "tfm_crc32.h"
#include "tfm_tables.h"

/* ---- header and descriptor field offsets (tfm_blob.h) --------------------- */
#define H_MAGIC        0u
#define H_VERSION      4u
#define H_HEADER_SIZE  6u
#define H_TOTAL_SIZE   8u
#define H_AXIS_COUNT   12u
#define H_TABLE_COUNT  14u
#define H_AXIS_DIR     16u
#define H_TABLE_DIR    20u
#define H_TIRE_ID      24u
#define H_GENERATOR    48u

#define A_QUANTITY     0u
#define A_LENGTH       2u
#define A_FRAC_BITS    4u
#define A_UNIT         5u
#define A_FLAGS        6u
#define A_RESERVED8    7u
#define A_DATA_OFFSET  8u
#define A_RESERVED32   12u

#define T_ID           0u
#define T_DIMS         2u
#define T_FRAC_BITS    3u
#define T_UNIT         4u
#define T_VALUE_TYPE   5u
#define T_AXIS         6u
#define T_RESERVED8    9u
#define T_RESERVED16   10u
#define T_DATA_OFFSET  12u
#define T_ELEMENTS     16u

#define AXIS_MAX_FRAC_BITS  30u
#define TABLE_MAX_FRAC_BITS 15u

/* ---- little-endian getters (callers have bounds-checked p[0..n-1]) -------- */
static uint32_t get_u8(const uint8_t *p)
{
    return (uint32_t)p[0];
}

static uint32_t get_u16(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8);
}

static uint32_t get_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) |
           ((uint32_t)p[3] << 24);
}

/* int32 from 4 little-endian bytes, without an implementation-defined
 * unsigned -> signed conversion of values >= 2^31 */
static int32_t get_s32(const uint8_t *p)
{
    uint32_t u = get_u32(p);
    int32_t r;
    if (u >= 0x80000000u) {
        r = (int32_t)(u - 0x80000000u) - 0x7FFFFFFF - 1;
    } else {
        r = (int32_t)u;
    }
    return r;
}

static int host_is_little_endian(void)
{
    const uint32_t probe = 0x01020304u;
    const uint8_t *b = (const uint8_t *)&probe; /* reading an object's bytes is allowed */
    return (b[0] == 0x04u) ? 1 : 0;
}

/* [offset, offset + len) inside [TFM_BLOB_HEADER_SIZE, size - CRC)? (64-bit, no wrap) */
static int range_ok(uint32_t size, uint32_t offset, uint64_t len)
{
    uint64_t end = (uint64_t)offset + len;
    uint64_t limit = (uint64_t)size - (uint64_t)TFM_BLOB_CRC_SIZE; /* size >= 68 here */
    return ((offset >= TFM_BLOB_HEADER_SIZE) && (end <= limit)) ? 1 : 0;
}

/* tire_id / generator: 1..n-1 printable ASCII chars, then NUL up to n bytes */
static int string_field_ok(const uint8_t *p, uint32_t n)
{
    uint32_t i = 0u;
    int ok = 1;
    while ((i < n) && (p[i] != 0u)) {
        if ((p[i] < 0x20u) || (p[i] > 0x7Eu)) {
            ok = 0;
        }
        i++;
    }
    if ((i == 0u) || (i == n)) { /* empty or not terminated */
        ok = 0;
    }
    while (i < n) {
        if (p[i] != 0u) { /* not NUL-padded */
            ok = 0;
        }
        i++;
    }
    return ok;
}

typedef struct {
    uint32_t axis_count;
    uint32_t table_count;
    uint32_t axis_dir;
    uint32_t table_dir;
} dirs_t;

static const uint8_t *axis_desc(const uint8_t *buf, const dirs_t *d, uint32_t i)
{
    return &buf[d->axis_dir + (i * TFM_BLOB_AXIS_DESC_SIZE)];
}

static const uint8_t *table_desc(const uint8_t *buf, const dirs_t *d, uint32_t i)
{
    return &buf[d->table_dir + (i * TFM_BLOB_TABLE_DESC_SIZE)];
}

/* steps 1-4; crc_given: the CRC-32 of [0, size - 4) computed by the caller,
 * NULL: computed here */
static tfm_blob_status_t check_header(const uint8_t *buf, uint32_t size, const uint32_t *crc_given, dirs_t *d)
{
    tfm_blob_status_t st = TFM_BLOB_OK;
    if (size < (TFM_BLOB_HEADER_SIZE + TFM_BLOB_CRC_SIZE)) {
        st = TFM_BLOB_ERR_TOO_SHORT;
    } else if (get_u32(&buf[H_MAGIC]) != TFM_BLOB_MAGIC) {
        st = TFM_BLOB_ERR_BAD_MAGIC;
    } else if (get_u16(&buf[H_VERSION]) != TFM_BLOB_FORMAT_VERSION) {
        st = TFM_BLOB_ERR_UNSUPPORTED_VERSION;
    } else if ((get_u16(&buf[H_HEADER_SIZE]) != TFM_BLOB_HEADER_SIZE) ||
               (get_u32(&buf[H_TOTAL_SIZE]) != size)) {
        st = TFM_BLOB_ERR_BAD_HEADER;
    } else if (((crc_given != NULL) ? *crc_given : tfm_crc32(buf, (size_t)size - TFM_BLOB_CRC_SIZE)) !=
               get_u32(&buf[size - TFM_BLOB_CRC_SIZE])) {
        st = TFM_BLOB_ERR_BAD_CRC;
    } else if ((string_field_ok(&buf[H_TIRE_ID], TFM_BLOB_TIRE_ID_SIZE) == 0) ||
               (string_field_ok(&buf[H_GENERATOR], TFM_BLOB_GENERATOR_SIZE) == 0)) {
        st = TFM_BLOB_ERR_BAD_HEADER;
    } else {
        d->axis_count = get_u16(&buf[H_AXIS_COUNT]);
        d->table_count = get_u16(&buf[H_TABLE_COUNT]);
        d->axis_dir = get_u32(&buf[H_AXIS_DIR]);
        d->table_dir = get_u32(&buf[H_TABLE_DIR]);
        if ((d->axis_count == 0u) || (d->axis_count > TFM_BLOB_MAX_AXES)) {
            st = TFM_BLOB_ERR_AXIS_COUNT;
        } else if ((d->table_count == 0u) || (d->table_count > TFM_BLOB_MAX_TABLES)) {
            st = TFM_BLOB_ERR_TABLE_COUNT;
        } else {
            st = TFM_BLOB_OK;
        }
    }
    return st;
}

/* steps 5-7 */
static tfm_blob_status_t check_bounds_alignment(const uint8_t *buf, uint32_t size, const dirs_t *d)
{
    tfm_blob_status_t st = TFM_BLOB_OK;
    uint32_t i;
    if ((range_ok(size, d->axis_dir, (uint64_t)d->axis_count * TFM_BLOB_AXIS_DESC_SIZE) == 0) ||
        (range_ok(size, d->table_dir, (uint64_t)d->table_count * TFM_BLOB_TABLE_DESC_SIZE) == 0)) {
        st = TFM_BLOB_ERR_OUT_OF_BOUNDS;
    }
    for (i = 0u; (st == TFM_BLOB_OK) && (i < d->axis_count); i++) {
        const uint8_t *a = axis_desc(buf, d, i);
        uint64_t bytes = (uint64_t)get_u16(&a[A_LENGTH]) * 4u;
        if (range_ok(size, get_u32(&a[A_DATA_OFFSET]), bytes) == 0) {
            st = TFM_BLOB_ERR_OUT_OF_BOUNDS;
        }
    }
    for (i = 0u; (st == TFM_BLOB_OK) && (i < d->table_count); i++) {
        const uint8_t *t = table_desc(buf, d, i);
        uint64_t bytes = (uint64_t)get_u32(&t[T_ELEMENTS]) * 2u;
        if (range_ok(size, get_u32(&t[T_DATA_OFFSET]), bytes) == 0) {
            st = TFM_BLOB_ERR_OUT_OF_BOUNDS;
        }
    }
    if ((st == TFM_BLOB_OK) && ((((uintptr_t)buf) & 3u) != 0u)) {
        st = TFM_BLOB_ERR_ALIGNMENT;
    }
    for (i = 0u; (st == TFM_BLOB_OK) && (i < d->axis_count); i++) {
        if ((get_u32(&axis_desc(buf, d, i)[A_DATA_OFFSET]) & 3u) != 0u) {
            st = TFM_BLOB_ERR_ALIGNMENT;
        }
    }
    for (i = 0u; (st == TFM_BLOB_OK) && (i < d->table_count); i++) {
        if ((get_u32(&table_desc(buf, d, i)[T_DATA_OFFSET]) & 1u) != 0u) {
            st = TFM_BLOB_ERR_ALIGNMENT;
        }
    }
    return st;
}

/* step 8, one axis (its array is in bounds: step 6) */
static tfm_blob_status_t check_axis(const uint8_t *buf, const uint8_t *a)
{
    tfm_blob_status_t st = TFM_BLOB_OK;
    uint32_t len = get_u16(&a[A_LENGTH]);
    uint32_t flags = get_u8(&a[A_FLAGS]);
    if (((flags & ~TFM_BLOB_FLAG_UNIFORM) != 0u) || (get_u8(&a[A_RESERVED8]) != 0u) ||
        (get_u32(&a[A_RESERVED32]) != 0u)) {
        st = TFM_BLOB_ERR_BAD_HEADER;
    } else if ((len < 2u) || (len > TFM_AXIS_MAX_LENGTH)) {
        st = TFM_BLOB_ERR_AXIS_LENGTH;
    } else {
        const uint8_t *bp = &buf[get_u32(&a[A_DATA_OFFSET])];
        int64_t first = (int64_t)get_s32(&bp[4]) - (int64_t)get_s32(&bp[0]);
        uint32_t k;
        for (k = 0u; (st == TFM_BLOB_OK) && ((k + 1u) < len); k++) {
            int64_t step = (int64_t)get_s32(&bp[(k + 1u) * 4u]) - (int64_t)get_s32(&bp[k * 4u]);
            if (step <= 0) {
                st = TFM_BLOB_ERR_AXIS_NOT_MONOTONIC;
            } else if (step > (int64_t)TFM_AXIS_MAX_INTERVAL) {
                st = TFM_BLOB_ERR_AXIS_INTERVAL;
            } else if (((flags & TFM_BLOB_FLAG_UNIFORM) != 0u) && (step != first)) {
                st = TFM_BLOB_ERR_AXIS_INTERVAL;
            } else {
                /* interval fine */
            }
        }
    }
    return st;
}

static int unit_ok(uint32_t unit)
{
    return ((unit >= (uint32_t)TFM_UNIT_NONE) && (unit <= (uint32_t)TFM_UNIT_LAST)) ? 1 : 0;
}

/* step 9 */
static tfm_blob_status_t check_formats(const uint8_t *buf, const dirs_t *d)
{
    tfm_blob_status_t st = TFM_BLOB_OK;
    uint32_t i;
    for (i = 0u; (st == TFM_BLOB_OK) && (i < d->axis_count); i++) {
        const uint8_t *a = axis_desc(buf, d, i);
        uint32_t q = get_u16(&a[A_QUANTITY]);
        if (get_u8(&a[A_FRAC_BITS]) > AXIS_MAX_FRAC_BITS) {
            st = TFM_BLOB_ERR_BAD_QFORMAT;
        } else if ((q < (uint32_t)TFM_QTY_VERTICAL_LOAD) || (q > (uint32_t)TFM_QTY_LAST) ||
                   (unit_ok(get_u8(&a[A_UNIT])) == 0)) {
            st = TFM_BLOB_ERR_BAD_UNIT;
        } else {
            /* axis formats fine */
        }
    }
    for (i = 0u; (st == TFM_BLOB_OK) && (i < d->table_count); i++) {
        const uint8_t *t = table_desc(buf, d, i);
        if ((get_u8(&t[T_FRAC_BITS]) > TABLE_MAX_FRAC_BITS) ||
            (get_u8(&t[T_VALUE_TYPE]) != TFM_VALUE_S16)) {
            st = TFM_BLOB_ERR_BAD_QFORMAT;
        } else if (unit_ok(get_u8(&t[T_UNIT])) == 0) {
            st = TFM_BLOB_ERR_BAD_UNIT;
        } else if ((get_u8(&t[T_RESERVED8]) != 0u) || (get_u16(&t[T_RESERVED16]) != 0u)) {
            st = TFM_BLOB_ERR_BAD_HEADER;
        } else {
            /* table formats fine */
        }
    }
    return st;
}

/* step 10, one table */
static tfm_blob_status_t check_table(const uint8_t *buf, const dirs_t *d, uint32_t i)
{
    tfm_blob_status_t st = TFM_BLOB_OK;
    const uint8_t *t = table_desc(buf, d, i);
    uint32_t dims = get_u8(&t[T_DIMS]);
    uint32_t product = 1u;
    uint32_t k;
    if ((dims < 1u) || (dims > 3u)) {
        st = TFM_BLOB_ERR_TABLE_AXES;
    }
    for (k = 0u; (st == TFM_BLOB_OK) && (k < 3u); k++) {
        uint32_t ax = get_u8(&t[T_AXIS + k]);
        if (k < dims) {
            if (ax >= d->axis_count) {
                st = TFM_BLOB_ERR_TABLE_AXES;
            } else {
                /* lengths are 2..64 (step 8): product <= 2^18, no overflow */
                product *= get_u16(&axis_desc(buf, d, ax)[A_LENGTH]);
            }
        } else if (ax != TFM_BLOB_AXIS_UNUSED) {
            st = TFM_BLOB_ERR_TABLE_AXES;
        } else {
            /* unused slot fine */
        }
    }
    if ((st == TFM_BLOB_OK) && (get_u32(&t[T_ELEMENTS]) != product)) {
        st = TFM_BLOB_ERR_ELEMENT_COUNT;
    }
    for (k = 0u; (st == TFM_BLOB_OK) && (k < i); k++) {
        if (get_u16(&table_desc(buf, d, k)[T_ID]) == get_u16(&t[T_ID])) {
            st = TFM_BLOB_ERR_TABLE_COUNT; /* duplicate table_id */
        }
    }
    return st;
}

static tfm_blob_status_t validate(const uint8_t *buf, uint32_t size, const uint32_t *crc_given, tfm_blob_t *out)
{
    tfm_blob_status_t st;
    dirs_t d = {0u, 0u, 0u, 0u};
    uint32_t i;

    if (out != NULL) {
        out->base = NULL;
        out->size = 0u;
        out->crc = 0u;
        out->axis_count = 0u;
        out->table_count = 0u;
        out->tire_id = NULL;
        out->generator = NULL;
    }
    if ((buf == NULL) || (out == NULL)) {
        st = TFM_BLOB_ERR_NULL;
    } else if (host_is_little_endian() == 0) { /* GCOVR_EXCL_BR_LINE: always little-endian on the test host */
        st = TFM_BLOB_ERR_HOST_ENDIAN;           /* GCOVR_EXCL_LINE: reachable on a big-endian CPU only */
    } else {
        st = check_header(buf, size, crc_given, &d);
    }
    if (st == TFM_BLOB_OK) {
        st = check_bounds_alignment(buf, size, &d);
    }
    for (i = 0u; (st == TFM_BLOB_OK) && (i < d.axis_count); i++) {
        st = check_axis(buf, axis_desc(buf, &d, i));
    }
    if (st == TFM_BLOB_OK) {
        st = check_formats(buf, &d);
    }
    for (i = 0u; (st == TFM_BLOB_OK) && (i < d.table_count); i++) {
        st = check_table(buf, &d, i);
    }
    if (st == TFM_BLOB_OK) {
        out->base = buf;
        out->size = size;
        out->crc = get_u32(&buf[size - TFM_BLOB_CRC_SIZE]);
        out->axis_count = d.axis_count;
        out->table_count = d.table_count;
        out->tire_id = (const char *)&buf[H_TIRE_ID];
        out->generator = (const char *)&buf[H_GENERATOR];
    }
    return st;
}

tfm_blob_status_t tfm_blob_validate(const uint8_t *buf, uint32_t size, tfm_blob_t *out)
{
    return validate(buf, size, NULL, out);
}

tfm_blob_status_t tfm_blob_validate_crc(const uint8_t *buf, uint32_t size, uint32_t crc, tfm_blob_t *out)
{
    return validate(buf, size, &crc, out);
}

const char *tfm_blob_status_name(tfm_blob_status_t status)
{
    static const char *const names[TFM_BLOB_STATUS_COUNT] = {
        "ok",
        "null pointer",
        "host not little-endian",
        "misaligned buffer or array",
        "blob too short",
        "bad magic",
        "unsupported format version",
        "bad header",
        "bad CRC",
        "offset or size out of bounds",
        "bad axis count",
        "bad axis length",
        "axis not strictly ascending",
        "bad axis interval",
        "bad Q format or value type",
        "unknown unit or quantity",
        "bad table count or duplicate table id",
        "bad table axes",
        "element count mismatch",
    };
    const char *name = "unknown status";
    if (((uint32_t)status) < (uint32_t)TFM_BLOB_STATUS_COUNT) {
        name = names[(uint32_t)status];
    }
    return name;
}

/* directory offsets of a validated blob (re-read: tfm_blob_t does not keep them) */
static void blob_dirs(const tfm_blob_t *blob, dirs_t *d)
{
    d->axis_count = blob->axis_count;
    d->table_count = blob->table_count;
    d->axis_dir = get_u32(&blob->base[H_AXIS_DIR]);
    d->table_dir = get_u32(&blob->base[H_TABLE_DIR]);
}

int32_t tfm_blob_axis(const tfm_blob_t *blob, uint32_t index, tfm_blob_axis_t *out)
{
    int32_t rc = -1;
    if ((blob != NULL) && (out != NULL) && (blob->base != NULL) && (index < blob->axis_count)) {
        dirs_t d;
        blob_dirs(blob, &d);
        const uint8_t *a = axis_desc(blob->base, &d, index);
        /* in place: the array is 4-byte aligned inside a 4-byte aligned blob
         * (validated), and the CPU is little-endian (validated) */
        const void *data = &blob->base[get_u32(&a[A_DATA_OFFSET])];
        out->axis.breakpoints = (const int32_t *)data;
        out->axis.length = get_u16(&a[A_LENGTH]);
        out->axis.uniform = get_u8(&a[A_FLAGS]) & TFM_BLOB_FLAG_UNIFORM;
        out->quantity = get_u16(&a[A_QUANTITY]);
        out->unit = get_u8(&a[A_UNIT]);
        out->frac_bits = get_u8(&a[A_FRAC_BITS]);
        rc = 0;
    }
    return rc;
}

int32_t tfm_blob_table_at(const tfm_blob_t *blob, uint32_t index, tfm_blob_table_t *out)
{
    int32_t rc = -1;
    if ((blob != NULL) && (out != NULL) && (blob->base != NULL) && (index < blob->table_count)) {
        dirs_t d;
        blob_dirs(blob, &d);
        const uint8_t *t = table_desc(blob->base, &d, index);
        /* in place: 2-byte aligned (validated) */
        const void *data = &blob->base[get_u32(&t[T_DATA_OFFSET])];
        uint32_t dims = get_u8(&t[T_DIMS]);
        out->data = (const int16_t *)data;
        out->table_id = get_u16(&t[T_ID]);
        out->dims = dims;
        for (uint32_t k = 0u; k < 3u; k++) {
            uint32_t ax = get_u8(&t[T_AXIS + k]);
            out->axis_index[k] = ax;
            out->length[k] = (k < dims) ? get_u16(&axis_desc(blob->base, &d, ax)[A_LENGTH]) : 1u;
        }
        out->frac_bits = get_u8(&t[T_FRAC_BITS]);
        out->unit = get_u8(&t[T_UNIT]);
        rc = 0;
    }
    return rc;
}

int32_t tfm_blob_find_table(const tfm_blob_t *blob, uint32_t table_id, tfm_blob_table_t *out)
{
    int32_t rc = -1;
    if ((blob != NULL) && (out != NULL) && (blob->base != NULL)) {
        dirs_t d;
        blob_dirs(blob, &d);
        for (uint32_t i = 0u; (rc != 0) && (i < blob->table_count); i++) {
            if (get_u16(&table_desc(blob->base, &d, i)[T_ID]) == table_id) {
                rc = tfm_blob_table_at(blob, i, out);
            }
        }
    }
    return rc;
}

/* ---- physical ranges ------------------------------------------------------------------------ */

/* Range of a table's values in Q16.16: lo < v (lo <= v when lo_closed), and
 * v <= hi (v < hi when hi_open). The bounds are physical, not the shipped
 * tires' values: peak friction coefficients and curves of rubber on a road
 * stay below mu_max (default 2; Pacejka 2012, sec. 1.2), peak slip ratios
 * below slip_max (default 0.5, the ABS / TCS target range), peak slip angles
 * below 1 rad, stiffnesses, lengths and the rolling radius positive, the
 * rolling radius below the unloaded radius since the loaded tire is
 * compressed (the configurable bounds: tfm_blob_limits_t). */
typedef struct range_s {
    uint16_t table_id;
    uint8_t lo_closed;
    uint8_t hi_open;
    int32_t lo_q16;
    int32_t hi_q16;   /* used when hi_from is HI_FIXED */
    uint8_t hi_from;  /* HI_FIXED, or the tfm_blob_limits_t field that gives the bound */
} range_t;

enum { HI_FIXED = 0u, HI_MU = 1u, HI_SLIP = 2u, HI_RADIUS = 3u };

#define Q16(x) ((int32_t)((x) * 65536))

static const range_t k_ranges[] = {
    {(uint16_t)TFM_TABLE_MU_PEAK_BRAKE, 0u, 0u, 0, 0, HI_MU},
    {(uint16_t)TFM_TABLE_MU_PEAK_DRIVE, 0u, 0u, 0, 0, HI_MU},
    {(uint16_t)TFM_TABLE_MU_PEAK_LATERAL, 0u, 0u, 0, 0, HI_MU},
    {(uint16_t)TFM_TABLE_SLIP_PEAK_BRAKE, 0u, 0u, 0, 0, HI_SLIP},
    {(uint16_t)TFM_TABLE_SLIP_PEAK_DRIVE, 0u, 0u, 0, 0, HI_SLIP},
    {(uint16_t)TFM_TABLE_ALPHA_PEAK, 0u, 0u, 0, Q16(1), HI_FIXED},
    {(uint16_t)TFM_TABLE_CX_NORM, 0u, 0u, 0, Q16(200), HI_FIXED},
    {(uint16_t)TFM_TABLE_CY_NORM, 0u, 0u, 0, Q16(200), HI_FIXED},
    {(uint16_t)TFM_TABLE_CGAMMA_NORM, 1u, 0u, 0, Q16(50), HI_FIXED},
    {(uint16_t)TFM_TABLE_TRAIL, 1u, 0u, 0, (Q16(3) / 10), HI_FIXED},
    {(uint16_t)TFM_TABLE_HALF_LENGTH, 0u, 0u, 0, Q16(1) / 2, HI_FIXED},
    {(uint16_t)TFM_TABLE_RELAX_X, 0u, 0u, 0, Q16(5), HI_FIXED},
    {(uint16_t)TFM_TABLE_RELAX_Y, 0u, 0u, 0, Q16(5), HI_FIXED},
    {(uint16_t)TFM_TABLE_ROLLING_RADIUS, 0u, 1u, Q16(1) / 20, 0, HI_RADIUS},
    {(uint16_t)TFM_TABLE_MU_STATIC, 0u, 0u, 0, 0, HI_MU},
    {(uint16_t)TFM_TABLE_FRICTION_DECAY, 1u, 0u, 0, Q16(1), HI_FIXED},
    {(uint16_t)TFM_TABLE_MUX_BRAKE_CURVE, 1u, 0u, 0, 0, HI_MU},
    {(uint16_t)TFM_TABLE_MUX_DRIVE_CURVE, 1u, 0u, 0, 0, HI_MU},
    {(uint16_t)TFM_TABLE_MUY_CURVE, 1u, 0u, 0, 0, HI_MU},
    {(uint16_t)TFM_TABLE_TRAIL_CURVE, 1u, 0u, -(Q16(3) / 10), (Q16(3) / 10), HI_FIXED},
    /* optional: the free radius grows with speed by a few mm (MF-Tyre 6.1 qV1; 5 cm at 100 m/s
     * would be a tire coming apart), the lateral force at zero slip angle (ply-steer, conicity,
     * the combined-slip offset) stays a small part of Fz */
    {(uint16_t)TFM_TABLE_ROLLING_RADIUS_SPEED, 1u, 0u, -(Q16(1) / 20), (Q16(1) / 20), HI_FIXED},
    {(uint16_t)TFM_TABLE_FY_BRAKE_CURVE, 1u, 0u, -(Q16(1) / 2), (Q16(1) / 2), HI_FIXED},
    {(uint16_t)TFM_TABLE_FY_DRIVE_CURVE, 1u, 0u, -(Q16(1) / 2), (Q16(1) / 2), HI_FIXED},
    /* a share of the sliding part, at most EST_SLIDE_TURN_MAX (tfm_estimator_curve.c) */
    {(uint16_t)TFM_TABLE_SLIDE_TURN, 1u, 0u, 0, (Q16(1) / 2), HI_FIXED},
};

#define RANGE_COUNT ((uint32_t)(sizeof(k_ranges) / sizeof(k_ranges[0])))

const char *tfm_blob_table_name(uint32_t table_id)
{
    static const char *const scalar[16] = {
        "MU_PEAK_BRAKE", "MU_PEAK_DRIVE", "MU_PEAK_LATERAL", "SLIP_PEAK_BRAKE", "SLIP_PEAK_DRIVE",
        "ALPHA_PEAK", "CX_NORM", "CY_NORM", "CGAMMA_NORM", "TRAIL", "HALF_LENGTH", "RELAX_X",
        "RELAX_Y", "ROLLING_RADIUS", "MU_STATIC", "FRICTION_DECAY",
    };
    static const char *const curve[4] = {"MUX_BRAKE_CURVE", "MUX_DRIVE_CURVE", "MUY_CURVE", "TRAIL_CURVE"};
    static const char *const optional_curve[2] = {"FY_BRAKE_CURVE", "FY_DRIVE_CURVE"};
    const char *name = "?";
    if ((table_id >= (uint32_t)TFM_TABLE_SET_SCALAR_FIRST) && (table_id <= (uint32_t)TFM_TABLE_SET_SCALAR_LAST)) {
        name = scalar[table_id - (uint32_t)TFM_TABLE_SET_SCALAR_FIRST];
    } else if ((table_id >= (uint32_t)TFM_TABLE_SET_CURVE_FIRST) && (table_id <= (uint32_t)TFM_TABLE_SET_CURVE_LAST)) {
        name = curve[table_id - (uint32_t)TFM_TABLE_SET_CURVE_FIRST];
    } else if (table_id == (uint32_t)TFM_TABLE_ROLLING_RADIUS_SPEED) {
        name = "ROLLING_RADIUS_SPEED";
    } else if (table_id == (uint32_t)TFM_TABLE_SLIDE_TURN) {
        name = "SLIDE_TURN";
    } else if ((table_id >= (uint32_t)TFM_TABLE_SET_OPTIONAL_CURVE_FIRST) &&
               (table_id <= (uint32_t)TFM_TABLE_SET_OPTIONAL_CURVE_LAST)) {
        name = optional_curve[table_id - (uint32_t)TFM_TABLE_SET_OPTIONAL_CURVE_FIRST];
    } else {
        /* unknown id */
    }
    return name;
}

static void range_detail_clear(tfm_blob_range_detail_t *d)
{
    d->table_id = 0u;
    d->index[0] = 0u;
    d->index[1] = 0u;
    d->index[2] = 0u;
    d->dims = 0u;
    d->value_q16 = 0;
    d->limit_q16 = 0;
    d->above = 0u;
}

int32_t tfm_blob_check_table_range(const tfm_blob_t *blob, uint32_t index, const tfm_blob_limits_t *lim,
                                   tfm_blob_range_detail_t *detail)
{
    return tfm_blob_check_table_range_part(blob, index, 0u, UINT32_MAX, lim, detail);
}

int32_t tfm_blob_check_table_range_part(const tfm_blob_t *blob, uint32_t index, uint32_t first, uint32_t count,
                                        const tfm_blob_limits_t *lim, tfm_blob_range_detail_t *detail)
{
    tfm_blob_table_t t;
    int32_t rc = 0;
    if (detail != NULL) {
        range_detail_clear(detail);
    }
    if ((detail == NULL) || (lim == NULL) || (tfm_blob_table_at(blob, index, &t) != 0)) {
        rc = -1;
    } else {
        const range_t *r = NULL;
        for (uint32_t k = 0u; k < RANGE_COUNT; k++) {
            if ((uint32_t)k_ranges[k].table_id == t.table_id) {
                r = &k_ranges[k];
            }
        }
        const uint32_t all = t.length[0] * t.length[1] * t.length[2];
        uint32_t left = 0u;
        if (first < all) {
            left = all - first;
        }
        uint32_t n = all;
        if (count < left) {
            n = first + count; /* no wrap: count < all - first */
        }
        const uint32_t shift = 16u - t.frac_bits; /* frac_bits 0..15 (validated): 1..16 */
        const int64_t lo = (r != NULL) ? (int64_t)r->lo_q16 : 0;
        int64_t hi = 0;
        if (r != NULL) {
            if (r->hi_from == (uint8_t)HI_MU) {
                hi = (int64_t)lim->mu_max_q16;
            } else if (r->hi_from == (uint8_t)HI_SLIP) {
                hi = (int64_t)lim->slip_max_q16;
            } else if (r->hi_from == (uint8_t)HI_RADIUS) {
                hi = (int64_t)lim->unloaded_radius_q16;
            } else {
                hi = (int64_t)r->hi_q16;
            }
        }
        for (uint32_t e = first; (r != NULL) && (rc == 0) && (e < n); e++) {
            const uint32_t scale_u = (uint32_t)1u << shift; /* shift 1..16 */
            const int64_t scale = (int64_t)scale_u;
            const int64_t v = (int64_t)t.data[e] * scale;
            const uint32_t below = (r->lo_closed != 0u) ? (uint32_t)(v < lo) : (uint32_t)(v <= lo);
            const uint32_t above = (r->hi_open != 0u) ? (uint32_t)(v >= hi) : (uint32_t)(v > hi);
            if ((below | above) != 0u) {
                rc = -1;
                detail->table_id = t.table_id;
                detail->dims = t.dims;
                detail->index[2] = e % t.length[2];
                detail->index[1] = (e / t.length[2]) % t.length[1];
                detail->index[0] = e / (t.length[2] * t.length[1]);
                detail->value_q16 = (v > (int64_t)INT32_MAX) ? INT32_MAX : ((v < (int64_t)INT32_MIN) ? INT32_MIN : (int32_t)v);
                detail->limit_q16 = (int32_t)((above != 0u) ? hi : lo);
                detail->above = above;
            }
        }
    }
    return rc;
}

int32_t tfm_blob_check_ranges(const tfm_blob_t *blob, const tfm_blob_limits_t *lim, tfm_blob_range_detail_t *detail)
{
    int32_t rc = 0;
    if ((blob == NULL) || (detail == NULL)) {
        rc = -1;
    }
    if (detail != NULL) {
        range_detail_clear(detail);
    }
    for (uint32_t i = 0u; (rc == 0) && (blob != NULL) && (i < blob->table_count); i++) {
        rc = tfm_blob_check_table_range(blob, i, lim, detail);
    }
    return rc;
}

void tfm_blob_default_limits(tfm_blob_limits_t *lim)
{
    lim->unloaded_radius_q16 = TFM_BLOB_UNLOADED_RADIUS_DEFAULT_Q16;
    lim->mu_max_q16 = TFM_BLOB_MU_MAX_DEFAULT_Q16;
    lim->slip_max_q16 = TFM_BLOB_SLIP_MAX_DEFAULT_Q16;
}
