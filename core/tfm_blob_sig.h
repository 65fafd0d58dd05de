/**
 * @file tfm_blob_sig.h
 * @brief Signed calibration: the signature trailer of a blob, and the check
 *        the ECU runs before it uses a calibration (signature, anti-rollback
 *        version, CRC and structure, physical ranges), in bounded slices.
 *
 * A signed calibration file is the version-1 blob (tfm_blob.h, unchanged:
 * header, directories, arrays, CRC-32) followed by a 96-byte trailer:
 *
 *   Trailer, 96 bytes, at offset total_size of the blob, little-endian
 *     0  u32  magic        TFM_BLOB_SIG_MAGIC (bytes 'T','F','M','S')
 *     4  u16  version      TFM_BLOB_SIG_VERSION (1)
 *     6  u16  size         96
 *     8  u32  blob_size    the blob's total_size (what the signature covers)
 *    12  u32  blob_crc     the blob's stored CRC-32 (cross-check)
 *    16  u32  cal_version  calibration version, the anti-rollback counter, >= 1
 *    20  u32  key_id       first 4 bytes (little-endian) of SHA-512 of the
 *                          signer's Ed25519 public key
 *    24  u8[8] reserved    0
 *    32  u8[64] signature  Ed25519 (RFC 8032, pure) over
 *                          blob[0, blob_size) || trailer[0, 32)
 *
 * So the signature covers every byte of the blob, its CRC, the version and
 * the key id; the validator of unsigned blobs is untouched (an unsigned file
 * is a plain blob). `lut_gen tables --sign-key KEY --cal-version N` writes the
 * trailer (OpenSSL on the host).
 *
 * The check (tfm_cal_check_start / _step), in this order:
 *   1. split: size == total_size -> unsigned; size == total_size + 96 and a
 *      well-formed trailer -> signed; anything else (a truncated or extended
 *      trailer, a trailer that does not match the blob) BAD_TRAILER;
 *   2. unsigned and the policy does not allow it (production) -> UNSIGNED;
 *      key_id not the ECU's key -> WRONG_KEY;
 *   3. slices of TFM_CAL_SLICE bytes: CRC-32 and SHA-512 together;
 *   4. signed: the Ed25519 steps -> BAD_SIGNATURE; cal_version below the
 *      policy's min_version -> ROLLBACK;
 *   5. tfm_blob_validate_crc (the structure) -> BLOB (blob_status says which);
 *   6. TFM_CAL_RANGE_SLICE values of a table per step:
 *      tfm_blob_check_table_range_part -> RANGE (range says where).
 * Only OK yields the validated blob; nothing is written, the buffer is only
 * read (nothing outside [buf, buf + size)).
 *
 * Cost: at most TFM_CAL_SLICE bytes of CRC + SHA-512, or one Ed25519 step,
 * or TFM_CAL_RANGE_SLICE values per step (each a bounded amount of work,
 * sized for the background of a 1 ms cycle); at most
 * tfm_cal_check_max_steps(size) steps. Cortex-M4 instructions per step:
 * make bench (bench-secoc).
 */
#ifndef TFM_BLOB_SIG_H
#define TFM_BLOB_SIG_H

#include <stdint.h>

#include "tfm_blob.h"
#include "tfm_ed25519.h"

#ifdef __cplusplus
extern "C" {
#endif

#define TFM_BLOB_SIG_MAGIC    0x534D4654u /* "TFMS" read little-endian */
#define TFM_BLOB_SIG_VERSION  1u
#define TFM_BLOB_SIG_SIZE     96u
#define TFM_BLOB_SIG_SIGNED   32u         /* trailer bytes under the signature */
#define TFM_BLOB_SIG_OFFSET   32u         /* the signature inside the trailer */
#define TFM_CAL_SLICE         256u        /* blob bytes hashed (SHA-512 and CRC-32) per step */
#define TFM_CAL_RANGE_SLICE   1024u       /* table values range-checked per step */

typedef enum {
    TFM_CAL_OK = 0,
    TFM_CAL_BLOB,           /**< the blob refused by its validator (blob_status) */
    TFM_CAL_UNSIGNED,       /**< no signature, and the policy requires one */
    TFM_CAL_BAD_TRAILER,    /**< trailer truncated, extended, malformed or not matching the blob */
    TFM_CAL_WRONG_KEY,      /**< signed with another key (key_id) */
    TFM_CAL_BAD_SIGNATURE,  /**< the signature does not verify: forged or changed content */
    TFM_CAL_ROLLBACK,       /**< cal_version below the policy's min_version (an older calibration) */
    TFM_CAL_RANGE,          /**< a table value outside its physical range (range) */
    TFM_CAL_NULL,           /**< a NULL argument */
    TFM_CAL_STATUS_COUNT
} tfm_cal_status_t;

/** What the ECU accepts. */
typedef struct {
    const uint8_t *public_key;   /**< 32 bytes: the ECU's calibration key (its key slot) */
    uint32_t min_version;        /**< anti-rollback: lowest cal_version accepted */
    uint32_t allow_unsigned;     /**< development mode: 1 accepts an unsigned blob (CRC, validator and ranges still apply) */
    tfm_blob_limits_t limits;    /**< physical ranges */
} tfm_cal_policy_t;

/** Outcome of a check. */
typedef struct {
    tfm_cal_status_t status;
    tfm_blob_status_t blob_status;   /**< TFM_CAL_BLOB: the validator's status */
    tfm_blob_range_detail_t range;   /**< TFM_CAL_RANGE: where */
    uint32_t is_signed;              /**< 1: a trailer was present */
    uint32_t cal_version;            /**< the trailer's version (0 unsigned) */
    uint32_t blob_size;              /**< bytes of the blob proper */
} tfm_cal_result_t;

/** Check state (caller-owned, about 2.8 KiB with the verifier's scratch). Fields are private. */
typedef struct {
    tfm_ed25519_verify_t ed;
    tfm_cal_policy_t policy;
    tfm_cal_result_t result;
    tfm_blob_t blob;
    const uint8_t *buf;
    const uint8_t *trailer;
    uint32_t size;
    uint32_t pos;
    uint32_t crc;
    uint32_t stage;
    uint32_t steps;
    uint32_t table;
    uint32_t elem;
    tfm_blob_table_t table_info; /* scratch: the table being range-checked */
} tfm_cal_check_t;

/** Begin checking size bytes at buf (kept until the check is done) under policy. */
void tfm_cal_check_start(tfm_cal_check_t *c, const uint8_t *buf, uint32_t size, const tfm_cal_policy_t *policy);

/** The same for a blob of size bytes whose trailer is a separate 96-byte
 *  array (the built-in calibration: tfm_default_calibration_trailer; an
 *  all-zero trailer there is no signature: BAD_TRAILER). trailer NULL = start. */
void tfm_cal_check_start_detached(tfm_cal_check_t *c, const uint8_t *buf, uint32_t size, const uint8_t *trailer,
                                  const tfm_cal_policy_t *policy);

/** One bounded step; returns 1 once the check is done (then _result), else 0. */
uint32_t tfm_cal_check_step(tfm_cal_check_t *c);

/** The bound on the steps of a check of size bytes. */
uint32_t tfm_cal_check_max_steps(uint32_t size);

/** The outcome (status BUSY-free once step returned 1); *blob is the
 *  validated blob on TFM_CAL_OK (zeroed otherwise). */
const tfm_cal_result_t *tfm_cal_check_result(const tfm_cal_check_t *c, tfm_blob_t *blob);

/** The whole check in one call (boot, host tools, tests). */
tfm_cal_status_t tfm_cal_check(const uint8_t *buf, uint32_t size, const tfm_cal_policy_t *policy,
                               tfm_blob_t *blob, tfm_cal_result_t *result);

/** tfm_cal_check with a detached trailer. */
tfm_cal_status_t tfm_cal_check_detached(const uint8_t *buf, uint32_t size, const uint8_t *trailer,
                                        const tfm_cal_policy_t *policy, tfm_blob_t *blob, tfm_cal_result_t *result);

/** key_id of a public key (trailer field 20). */
uint32_t tfm_blob_sig_key_id(const uint8_t public_key[TFM_ED25519_PUBLIC_KEY_SIZE]);

/** Bytes of the blob proper in a file of `size` bytes: the header's
 *  total_size when a trailer of the right size follows, else size (host
 *  tools that use the tables without the check). */
uint32_t tfm_blob_sig_blob_size(const uint8_t *buf, uint32_t size);

/** Short constant name of a status ("bad signature", ...), never NULL. */
const char *tfm_cal_status_name(tfm_cal_status_t status);

#ifdef __cplusplus
}
#endif

#endif /* TFM_BLOB_SIG_H */
