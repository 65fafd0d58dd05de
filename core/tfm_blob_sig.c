/**
 * @file tfm_blob_sig.c
 * @brief Signature trailer and the sliced calibration check; layout and
 *        contract in tfm_blob_sig.h.
 *
 * Implements no published equation (a file format and a check sequence); the
 * signature is Ed25519 (RFC 8032, tfm_ed25519.h), the checksum CRC-32
 * (tfm_crc32.h).
 */
#include "tfm_blob_sig.h"

#include <stddef.h>

#include "tfm_crc32.h"
#include "tfm_sha512.h"

enum {
    STAGE_PARSE = 0,
    STAGE_HASH = 1,
    STAGE_SIGNATURE = 2,
    STAGE_VALIDATE = 3,
    STAGE_RANGE = 4,
    STAGE_DONE = 5
};

/* trailer field offsets */
#define S_MAGIC       0u
#define S_VERSION     4u
#define S_SIZE        6u
#define S_BLOB_SIZE   8u
#define S_BLOB_CRC    12u
#define S_CAL_VERSION 16u
#define S_KEY_ID      20u
#define S_RESERVED    24u

static uint32_t rd16(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8);
}

static uint32_t rd32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

/* the key id in the given hash state and digest buffer */
static uint32_t key_id_in(tfm_sha512_t *s, uint8_t h[TFM_SHA512_SIZE],
                          const uint8_t public_key[TFM_ED25519_PUBLIC_KEY_SIZE])
{
    tfm_sha512_init(s);
    tfm_sha512_update(s, public_key, TFM_ED25519_PUBLIC_KEY_SIZE);
    tfm_sha512_final(s, h);
    return rd32(h);
}

uint32_t tfm_blob_sig_key_id(const uint8_t public_key[TFM_ED25519_PUBLIC_KEY_SIZE])
{
    tfm_sha512_t s;
    uint8_t h[TFM_SHA512_SIZE];
    return key_id_in(&s, h, public_key);
}

uint32_t tfm_blob_sig_blob_size(const uint8_t *buf, uint32_t size)
{
    uint32_t n = size;
    if ((buf != NULL) && (size >= (TFM_BLOB_HEADER_SIZE + TFM_BLOB_CRC_SIZE + TFM_BLOB_SIG_SIZE))) {
        const uint32_t total = rd32(&buf[8]);
        if ((total <= (size - TFM_BLOB_SIG_SIZE)) && ((size - TFM_BLOB_SIG_SIZE) == total) &&
            (rd32(&buf[total + S_MAGIC]) == TFM_BLOB_SIG_MAGIC)) {
            n = total;
        }
    }
    return n;
}

/* a well-formed trailer at t that matches the blob of `total` bytes at buf */
static uint32_t trailer_ok(const uint8_t *buf, uint32_t total, const uint8_t *t)
{
    uint32_t ok = (uint32_t)(rd32(&t[S_MAGIC]) == TFM_BLOB_SIG_MAGIC);
    ok &= (uint32_t)(rd16(&t[S_VERSION]) == TFM_BLOB_SIG_VERSION);
    ok &= (uint32_t)(rd16(&t[S_SIZE]) == TFM_BLOB_SIG_SIZE);
    ok &= (uint32_t)(rd32(&t[S_BLOB_SIZE]) == total);
    ok &= (uint32_t)(rd32(&t[S_BLOB_CRC]) == rd32(&buf[total - TFM_BLOB_CRC_SIZE]));
    ok &= (uint32_t)(rd32(&t[S_CAL_VERSION]) != 0u);
    for (uint32_t i = 0u; i < 8u; i++) {
        ok &= (uint32_t)(t[S_RESERVED + i] == 0u);
    }
    return ok;
}

static void finish(tfm_cal_check_t *c, tfm_cal_status_t st)
{
    c->result.status = st;
    c->stage = STAGE_DONE;
}

static void parse(tfm_cal_check_t *c)
{
    const uint32_t min = TFM_BLOB_HEADER_SIZE + TFM_BLOB_CRC_SIZE;
    const uint32_t total = (c->size >= min) ? rd32(&c->buf[8]) : c->size;
    c->result.blob_size = c->size;
    if ((c->trailer == NULL) && ((c->size < min) || (total > c->size))) {
        /* too short for a header, or a blob cut short (no trailer left): the
         * validator says which */
        c->stage = STAGE_VALIDATE;
    } else if ((c->trailer != NULL) && ((c->size < min) || (total != c->size))) {
        c->stage = STAGE_VALIDATE; /* a detached trailer: the blob itself is wrong */
    } else if ((c->trailer == NULL) && (total == c->size)) {
        /* a plain blob: development mode only */
        if (c->policy.allow_unsigned == 0u) {
            finish(c, TFM_CAL_UNSIGNED);
        } else {
            c->stage = STAGE_HASH;
        }
    } else if ((c->trailer == NULL) &&
               (((c->size - total) != TFM_BLOB_SIG_SIZE) || (total < min) ||
                (trailer_ok(c->buf, total, &c->buf[total]) == 0u))) {
        c->result.is_signed = 1u;
        finish(c, TFM_CAL_BAD_TRAILER); /* truncated, extended or malformed signature */
    } else if ((c->trailer != NULL) && (trailer_ok(c->buf, total, c->trailer) == 0u)) {
        c->result.is_signed = 1u;
        finish(c, TFM_CAL_BAD_TRAILER);
    } else {
        const uint8_t *t = (c->trailer != NULL) ? c->trailer : &c->buf[total];
        c->trailer = t;
        c->result.is_signed = 1u;
        c->result.blob_size = total;
        c->result.cal_version = rd32(&t[S_CAL_VERSION]);
        /* the key id hashed in the verifier's hash state and digest scratch
         * (idle until tfm_ed25519_verify_start, which sets both up afresh):
         * no 464-byte hash state on the background task's stack */
        if (rd32(&t[S_KEY_ID]) != key_id_in(&c->ed.sha, c->ed.hash, c->policy.public_key)) {
            finish(c, TFM_CAL_WRONG_KEY);
        } else {
            tfm_ed25519_verify_start(&c->ed, c->policy.public_key, &t[TFM_BLOB_SIG_OFFSET]);
            c->stage = STAGE_HASH;
        }
    }
}

static void hash_slice(tfm_cal_check_t *c)
{
    const uint32_t n_blob = c->result.blob_size;
    const uint32_t crc_end = n_blob - TFM_BLOB_CRC_SIZE; /* n_blob >= 68 here */
    const uint32_t left = n_blob - c->pos;
    const uint32_t n = (left > TFM_CAL_SLICE) ? TFM_CAL_SLICE : left;
    if (c->pos < crc_end) {
        const uint32_t m = ((c->pos + n) > crc_end) ? (crc_end - c->pos) : n;
        c->crc = tfm_crc32_update(c->crc, &c->buf[c->pos], m);
    }
    if (c->result.is_signed != 0u) {
        tfm_ed25519_verify_update(&c->ed, &c->buf[c->pos], n);
    }
    c->pos += n;
    if (c->pos >= n_blob) {
        if (c->result.is_signed != 0u) {
            tfm_ed25519_verify_update(&c->ed, c->trailer, TFM_BLOB_SIG_SIGNED);
            c->stage = STAGE_SIGNATURE;
        } else {
            c->stage = STAGE_VALIDATE;
        }
    }
}

void tfm_cal_check_start(tfm_cal_check_t *c, const uint8_t *buf, uint32_t size, const tfm_cal_policy_t *policy)
{
    tfm_cal_check_start_detached(c, buf, size, NULL, policy);
}

void tfm_cal_check_start_detached(tfm_cal_check_t *c, const uint8_t *buf, uint32_t size, const uint8_t *trailer,
                                  const tfm_cal_policy_t *policy)
{
    if (c != NULL) {
        c->buf = buf;
        c->trailer = trailer;
        c->size = size;
        c->pos = 0u;
        c->crc = TFM_CRC32_INIT;
        c->steps = 0u;
        c->table = 0u;
        c->elem = 0u;
        c->stage = STAGE_PARSE;
        c->result.status = TFM_CAL_OK;
        c->result.blob_status = TFM_BLOB_OK;
        c->result.is_signed = 0u;
        c->result.cal_version = 0u;
        c->result.blob_size = 0u;
        c->result.range.table_id = 0u;
        c->blob.base = NULL;
        if ((buf == NULL) || (policy == NULL) || (policy->public_key == NULL)) {
            c->policy.public_key = NULL;
            finish(c, TFM_CAL_NULL);
        } else {
            c->policy = *policy;
        }
    }
}

uint32_t tfm_cal_check_step(tfm_cal_check_t *c)
{
    if (c == NULL) {
        return 1u;
    }
    c->steps++;
    if (c->stage == (uint32_t)STAGE_PARSE) {
        parse(c);
    } else if (c->stage == (uint32_t)STAGE_HASH) {
        hash_slice(c);
    } else if (c->stage == (uint32_t)STAGE_SIGNATURE) {
        const tfm_ed25519_result_t r = tfm_ed25519_verify_step(&c->ed);
        if (r == TFM_ED25519_INVALID) {
            finish(c, TFM_CAL_BAD_SIGNATURE);
        } else if (r == TFM_ED25519_VALID) {
            if (c->result.cal_version < c->policy.min_version) {
                finish(c, TFM_CAL_ROLLBACK);
            } else {
                c->stage = STAGE_VALIDATE;
            }
        } else {
            /* more Ed25519 steps */
        }
    } else if (c->stage == (uint32_t)STAGE_VALIDATE) {
        c->result.blob_status = tfm_blob_validate_crc(c->buf, c->result.blob_size, tfm_crc32_final(c->crc), &c->blob);
        if (c->result.blob_status != TFM_BLOB_OK) {
            finish(c, TFM_CAL_BLOB);
        } else {
            c->stage = STAGE_RANGE;
        }
    } else if (c->stage == (uint32_t)STAGE_RANGE) {
        const tfm_blob_table_t *t = &c->table_info; /* in the state, not on the stack */
        if (tfm_blob_table_at(&c->blob, c->table, &c->table_info) != 0) {
            finish(c, TFM_CAL_OK); /* every table checked */
        } else if (tfm_blob_check_table_range_part(&c->blob, c->table, c->elem, TFM_CAL_RANGE_SLICE, &c->policy.limits,
                                                   &c->result.range) != 0) {
            finish(c, TFM_CAL_RANGE);
        } else if ((t->length[0] * t->length[1] * t->length[2]) <= (c->elem + TFM_CAL_RANGE_SLICE)) {
            c->table++; /* this table done */
            c->elem = 0u;
        } else {
            c->elem += TFM_CAL_RANGE_SLICE;
        }
    } else {
        /* done */
    }
    return (uint32_t)(c->stage == (uint32_t)STAGE_DONE);
}

uint32_t tfm_cal_check_max_steps(uint32_t size)
{
    /* every step makes progress: parse, the hash slices, Ed25519, validate, at
     * most one range slice per 1 KiB... of table values (2 bytes each) plus one
     * per table, the end */
    return 1u + ((size / TFM_CAL_SLICE) + 1u) + TFM_ED25519_STEPS + 1u +
           ((size / (2u * TFM_CAL_RANGE_SLICE)) + TFM_BLOB_MAX_TABLES) + 1u;
}

const tfm_cal_result_t *tfm_cal_check_result(const tfm_cal_check_t *c, tfm_blob_t *blob)
{
    if (blob != NULL) {
        if ((c->stage == (uint32_t)STAGE_DONE) && (c->result.status == TFM_CAL_OK)) {
            *blob = c->blob;
        } else {
            blob->base = NULL;
            blob->size = 0u;
            blob->crc = 0u;
            blob->axis_count = 0u;
            blob->table_count = 0u;
            blob->tire_id = NULL;
            blob->generator = NULL;
        }
    }
    return &c->result;
}

tfm_cal_status_t tfm_cal_check(const uint8_t *buf, uint32_t size, const tfm_cal_policy_t *policy,
                               tfm_blob_t *blob, tfm_cal_result_t *result)
{
    return tfm_cal_check_detached(buf, size, NULL, policy, blob, result);
}

tfm_cal_status_t tfm_cal_check_detached(const uint8_t *buf, uint32_t size, const uint8_t *trailer,
                                        const tfm_cal_policy_t *policy, tfm_blob_t *blob, tfm_cal_result_t *result)
{
    static tfm_cal_check_t c; /* not reentrant: boot, host tools and tests (2.8 KiB off the stack) */
    const uint32_t max_steps = tfm_cal_check_max_steps(size);
    uint32_t done = 0u;
    tfm_cal_check_start_detached(&c, buf, size, trailer, policy);
    for (uint32_t i = 0u; (i < max_steps) && (done == 0u); i++) {
        done = tfm_cal_check_step(&c);
    }
    const tfm_cal_result_t *r = tfm_cal_check_result(&c, blob);
    if (result != NULL) {
        *result = *r;
    }
    return r->status;
}

const char *tfm_cal_status_name(tfm_cal_status_t status)
{
    static const char *const names[TFM_CAL_STATUS_COUNT] = {
        "ok",
        "blob refused by the validator",
        "unsigned (a signature is required)",
        "bad or truncated signature trailer",
        "signed with another key",
        "bad signature",
        "older calibration version (anti-rollback)",
        "table value outside its physical range",
        "null pointer",
    };
    const char *name = "unknown status";
    if (((uint32_t)status) < (uint32_t)TFM_CAL_STATUS_COUNT) {
        name = names[(uint32_t)status];
    }
    return name;
}
