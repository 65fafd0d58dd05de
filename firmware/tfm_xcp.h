/**
 * @file tfm_xcp.h
 * @brief XCP-on-CAN slave of the tirefm ECU (ASAM MCD-1 XCP 1.x, protocol
 *        layer Part 2, CAN transport Part 3): measurement by polling and by
 *        synchronous DAQ lists, online calibration on a working page with an
 *        atomic page switch, seed-and-key protection.
 *
 * ECU code: integer only, no allocation, no I/O of its own (frames in, frames
 * out), caller-owned state, every loop bounded by a compile-time constant.
 * The same code runs in the Linux ECU (firmware/tirefm_ecu_main.c) and on the
 * Cortex-M4; the cycle runner (firmware/tfm_runner.h) drives it:
 *
 *   receive phase  tfm_xcp_receive(frame) for every frame with the command id
 *                  (cmd_id): queued, at most TFM_XCP_RX_QUEUE per cycle (the
 *                  rest are dropped and counted; a master in standard mode has
 *                  one command outstanding);
 *   after the step tfm_xcp_cycle(cycle, tx): 1. the answer of a finished page
 *                  switch, 2. the queued commands, in order, each answered by
 *                  one response or error packet, 3. the DAQ lists of the
 *                  events due in this cycle;
 *   after the cycle tfm_xcp_background: one slice of a pending page switch
 *                  (below), called by the program after tfm_runner_cycle. Commands and DAQ run after
 *                  tfm_app_cycle, so an UPLOAD, a DAQ sample and the output
 *                  frames of a cycle show the same step.
 *
 * Transport (XCP on CAN): commands on cmd_id, responses, errors and DAQ
 * packets on res_id (both 11-bit, from can/tirefm.dbc: XCP_Cmd, XCP_Res), one
 * packet per frame, DLC = packet length (no padding), MAX_CTO = MAX_DTO = 8,
 * Intel byte order, address granularity BYTE, no block mode, no interleaved
 * mode. A command frame shorter than its command is ERR_CMD_SYNTAX; bytes
 * after the command are ignored (padding).
 *
 * Sessions: before CONNECT (and after DISCONNECT or a wrong key) every frame
 * except CONNECT is ignored without an answer (XCP Part 2, state
 * DISCONNECTED). CONNECT locks the protected resources (CAL_PAG, DAQ) and
 * stops DAQ. GET_SEED / UNLOCK unlock one resource at a time:
 *   seed  4 bytes, from a 32-bit generator advanced by every GET_SEED and by
 *         the cycle count;
 *   key   4 bytes, little-endian: the development key algorithm
 *         key = rotl32(seed XOR secret, 7) + resource   (mod 2^32)
 *         with secret = cfg.secret (TFM_XCP_DEV_SECRET in the development
 *         builds) and resource the bit of GET_SEED (CAL_PAG 0x01, DAQ 0x04).
 *   A wrong key answers ERR_ACCESS_LOCKED and disconnects (the resource stays
 *   locked); UNLOCK without a seed is ERR_SEQUENCE.
 *
 * Memory (XCP addresses, extension 0): the declared segments only.
 *   calibration   [cal_address, + blob size): the calibration blob, two pages:
 *                 page 0 reference (the blob the ECU started with, read only),
 *                 page 1 working (RAM, initialized as a copy of page 0).
 *                 Reads go to the XCP page (SET_CAL_PAGE mode XCP), writes
 *                 (DOWNLOAD) only to the working page and only inside a table's
 *                 value array or an axis's breakpoint array (the calibration
 *                 memory); the header, the directories, the padding and the CRC
 *                 are write protected. While the ECU runs on the working page
 *                 it is not written (ERR_RESOURCE_TEMPORARY_NOT_ACCESSIBLE):
 *                 the running tables change only through a page switch.
 *   measurement   cfg.meas[]: read only (UPLOAD, SHORT_UPLOAD, DAQ).
 *   identification  the GET_ID text (type 0: cfg.id_text, type 1: the A2L name
 *                 cfg.a2l_name), read by UPLOAD after GET_ID set the MTA.
 * A transfer must lie entirely inside one segment (and a write inside one
 * array); nothing outside is read or written: ERR_ACCESS_DENIED (outside every
 * segment), ERR_WRITE_PROTECTED (a read-only segment or byte), ERR_OUT_OF_RANGE
 * (a size or parameter outside the command's range).
 *
 * Page switch (SET_CAL_PAGE mode ECU, segment 0), carried out by
 * tfm_xcp_background and answered by the next tfm_xcp_cycle: to page 0 in one
 * call of tfm_app_calibrate (the estimator takes it at its next step); to page 1 the
 * working page goes through verify_page (tfm_xcp.c, run by
 * tfm_xcp_background) first: its CRC-32 is computed TFM_XCP_CRC_SLICE bytes
 * per cycle and stored in the page, then
 * tfm_blob_validate_crc checks the structure (the axes the master may have
 * changed), then tfm_app_calibrate hands it to the estimator's atomic switch
 * at the next step boundary (tfm_est_calibrate). The response comes when the
 * switch is accepted (about blob size / TFM_XCP_CRC_SLICE cycles); meanwhile
 * commands answer ERR_CMD_BUSY. The two slices after an accepted switch go
 * to the vehicle-state estimators' part of it (tfm_app_background: their
 * friction model from the new tables, one cycle after the force estimator's
 * switch, then the gentle-braking cue's grids, tfm_vse_background). A page the validator or the estimator refuses
 * answers ERR_VERIFY and the ECU stays on the reference page.
 *
 * Signed calibration (cfg.policy set): the calibration segment is the blob
 * followed by its 96-byte signature trailer (core/tfm_blob_sig.h), which is
 * writable calibration memory on the working page (page 0 shows
 * cfg.reference_trailer); the master downloads the changed values and the
 * trailer of the page it wants (lut_gen sign over that page with the CRC the
 * ECU computes). After the CRC slices, verify_page runs the check of
 * tfm_blob_sig.h over [page, + blob size + 96) one step per cycle (the
 * Ed25519 signature over blob and CRC, the key, the version against the
 * anti-rollback floor, the structure, the physical ranges) before the hand
 * over; a refusal answers ERR_VERIFY, keeps the running page and goes to the
 * health frames (tfm_app_report_calibration).
 *
 * DAQ (dynamic configuration): FREE_DAQ, ALLOC_DAQ, ALLOC_ODT,
 * ALLOC_ODT_ENTRY (in that order: ERR_SEQUENCE otherwise; beyond the limits
 * below ERR_MEMORY_OVERFLOW), SET_DAQ_PTR, WRITE_DAQ (bit offset 0xFF, size
 * 1..7, an address inside a measurement segment or the calibration segment,
 * read on the ECU's page), SET_DAQ_LIST_MODE (TIMESTAMP; events
 * TFM_XCP_EVENT_1MS every cycle, TFM_XCP_EVENT_10MS every cycle k with
 * k % 10 == 0, the cycles of the 10 ms output frames; prescaler >= 1),
 * START_STOP_DAQ_LIST, START_STOP_SYNCH. Identification: absolute ODT number
 * (PID = the ODT's index over all lists). Timestamp: 4 bytes, unit 1 ms, the
 * cycle count modulo 2^32, in the first ODT of a list with TIMESTAMP set
 * (its entries then hold at most 3 bytes; START refuses more: ERR_DAQ_CONFIG).
 * Sampling copies each entry's bytes as they are after the cycle's step.
 *
 * Cost per cycle: O(TFM_XCP_RX_QUEUE commands + TFM_XCP_ENTRIES entries +
 * TFM_XCP_CRC_SLICE bytes), no data-dependent loop beyond these bounds;
 * instruction counts: make bench (bench-xcp) -> docs/PERFORMANCE.md.
 */
#ifndef TFM_XCP_H
#define TFM_XCP_H

#include <stdint.h>

#include "tfm_app.h"
#include "tfm_blob.h"
#include "tfm_blob_sig.h"
#include "tfm_can_frame.h"

#ifdef __cplusplus
extern "C" {
#endif

#define TFM_XCP_MAX_CTO 8u
#define TFM_XCP_MAX_DTO 8u
#define TFM_XCP_RX_QUEUE 4u        /**< commands taken per cycle */
#define TFM_XCP_DAQ_LISTS 8u       /**< DAQ lists (dynamic) */
#define TFM_XCP_ODTS 48u           /**< ODTs over all lists = DAQ packets per cycle at most */
#define TFM_XCP_ENTRIES 192u       /**< ODT entries over all lists */
#define TFM_XCP_ENTRY_MAX 7u       /**< bytes of one ODT entry (and of one ODT) */
#define TFM_XCP_MEAS_SEGMENTS 4u   /**< read-only measurement segments */
#define TFM_XCP_CAL_RANGES (TFM_BLOB_MAX_AXES + TFM_BLOB_MAX_TABLES + 1u) /* + the signature trailer */
#define TFM_XCP_CRC_SLICE 1024u    /**< working-page bytes checked per cycle during a switch */
/** Frames one tfm_xcp_cycle can write: the page switch's answer, one answer
 *  per queued command, one packet per ODT. */
#define TFM_XCP_TX_MAX (1u + TFM_XCP_RX_QUEUE + TFM_XCP_ODTS)

/** Development seed-and-key secret ("TFMX"); see the file comment and docs/XCP.md. */
#define TFM_XCP_DEV_SECRET 0x54464D58u

/** Event channels. */
#define TFM_XCP_EVENT_1MS 0u
#define TFM_XCP_EVENT_10MS 1u
#define TFM_XCP_EVENTS 2u

/** Resources (CONNECT, GET_STATUS, GET_SEED). */
#define TFM_XCP_RES_CAL_PAG 0x01u
#define TFM_XCP_RES_DAQ 0x04u
#define TFM_XCP_RES_PROTECTED (TFM_XCP_RES_CAL_PAG | TFM_XCP_RES_DAQ)

/** Packet identifiers of the slave and the command codes it knows. */
#define TFM_XCP_PID_RES 0xFFu
#define TFM_XCP_PID_ERR 0xFEu
enum {
    TFM_XCP_CMD_CONNECT = 0xFF,
    TFM_XCP_CMD_DISCONNECT = 0xFE,
    TFM_XCP_CMD_GET_STATUS = 0xFD,
    TFM_XCP_CMD_SYNCH = 0xFC,
    TFM_XCP_CMD_GET_COMM_MODE_INFO = 0xFB,
    TFM_XCP_CMD_GET_ID = 0xFA,
    TFM_XCP_CMD_GET_SEED = 0xF8,
    TFM_XCP_CMD_UNLOCK = 0xF7,
    TFM_XCP_CMD_SET_MTA = 0xF6,
    TFM_XCP_CMD_UPLOAD = 0xF5,
    TFM_XCP_CMD_SHORT_UPLOAD = 0xF4,
    TFM_XCP_CMD_DOWNLOAD = 0xF0,
    TFM_XCP_CMD_SET_CAL_PAGE = 0xEB,
    TFM_XCP_CMD_GET_CAL_PAGE = 0xEA,
    TFM_XCP_CMD_GET_PAG_PROCESSOR_INFO = 0xE9,
    TFM_XCP_CMD_SET_DAQ_PTR = 0xE2,
    TFM_XCP_CMD_WRITE_DAQ = 0xE1,
    TFM_XCP_CMD_SET_DAQ_LIST_MODE = 0xE0,
    TFM_XCP_CMD_GET_DAQ_LIST_MODE = 0xDF,
    TFM_XCP_CMD_START_STOP_DAQ_LIST = 0xDE,
    TFM_XCP_CMD_START_STOP_SYNCH = 0xDD,
    TFM_XCP_CMD_GET_DAQ_CLOCK = 0xDC,
    TFM_XCP_CMD_GET_DAQ_PROCESSOR_INFO = 0xDA,
    TFM_XCP_CMD_GET_DAQ_RESOLUTION_INFO = 0xD9,
    TFM_XCP_CMD_GET_DAQ_EVENT_INFO = 0xD7,
    TFM_XCP_CMD_FREE_DAQ = 0xD6,
    TFM_XCP_CMD_ALLOC_DAQ = 0xD5,
    TFM_XCP_CMD_ALLOC_ODT = 0xD4,
    TFM_XCP_CMD_ALLOC_ODT_ENTRY = 0xD3
};

/** Error codes (XCP Part 2, table of error codes). */
enum {
    TFM_XCP_ERR_CMD_SYNCH = 0x00,
    TFM_XCP_ERR_CMD_BUSY = 0x10,
    TFM_XCP_ERR_DAQ_ACTIVE = 0x11,
    TFM_XCP_ERR_CMD_UNKNOWN = 0x20,
    TFM_XCP_ERR_CMD_SYNTAX = 0x21,
    TFM_XCP_ERR_OUT_OF_RANGE = 0x22,
    TFM_XCP_ERR_WRITE_PROTECTED = 0x23,
    TFM_XCP_ERR_ACCESS_DENIED = 0x24,
    TFM_XCP_ERR_ACCESS_LOCKED = 0x25,
    TFM_XCP_ERR_PAGE_NOT_VALID = 0x26,
    TFM_XCP_ERR_MODE_NOT_VALID = 0x27,
    TFM_XCP_ERR_SEGMENT_NOT_VALID = 0x28,
    TFM_XCP_ERR_SEQUENCE = 0x29,
    TFM_XCP_ERR_DAQ_CONFIG = 0x2A,
    TFM_XCP_ERR_MEMORY_OVERFLOW = 0x30,
    TFM_XCP_ERR_GENERIC = 0x31,
    TFM_XCP_ERR_VERIFY = 0x32,
    TFM_XCP_ERR_RESOURCE_TEMPORARY_NOT_ACCESSIBLE = 0x33
};

/** A read-only measurement segment: XCP addresses [address, address + size) -> data. */
typedef struct {
    uint32_t address;
    uint32_t size;
    const uint8_t *data;
} tfm_xcp_segment_t;

typedef struct {
    uint32_t cmd_id;              /**< CAN id of the commands (TFM_CAN_XCP_CMD_ID) */
    uint32_t res_id;              /**< CAN id of responses, errors, DAQ (TFM_CAN_XCP_RES_ID) */
    uint32_t cal_address;         /**< XCP address of the calibration segment */
    uint32_t id_address;          /**< XCP address of the GET_ID text */
    uint8_t *working;             /**< working page RAM, 4-byte aligned, >= the blob size */
    uint32_t working_size;
    tfm_xcp_segment_t meas[TFM_XCP_MEAS_SEGMENTS];
    uint32_t meas_count;
    uint32_t secret;              /**< seed-and-key secret (TFM_XCP_DEV_SECRET) */
    const char *id_text;          /**< GET_ID type 0 (ASCII, NUL-terminated, <= 64 chars) */
    const char *a2l_name;         /**< GET_ID type 1: the A2L file name without path and extension */
    tfm_cal_policy_t *policy;     /**< signed calibration (docs/SECURITY.md): NULL = no signature check
                                       (development); else the page switch to the working page runs the
                                       whole check of core/tfm_blob_sig.h, and an accepted signed page
                                       raises policy->min_version (anti-rollback) */
    const uint8_t *reference_trailer; /**< with policy: page 0's signature trailer (96 bytes), NULL = none */
} tfm_xcp_config_t;

/** One ODT entry: `size` bytes at `offset` of segment `seg` (checked when written). */
typedef struct {
    uint32_t offset;
    uint8_t seg;                  /**< index into the segment table (see tfm_xcp.c) */
    uint8_t size;                 /**< 0: not written yet */
} tfm_xcp_entry_t;

typedef struct {
    uint16_t first_entry;
    uint8_t entry_count;
    uint8_t bytes;                /**< sum of the entry sizes */
} tfm_xcp_odt_t;

typedef struct {
    uint8_t first_odt;
    uint8_t odt_count;
    uint8_t mode;                 /**< SET_DAQ_LIST_MODE bits (TIMESTAMP 0x10) */
    uint8_t event;
    uint8_t prescaler;            /**< >= 1 */
    uint8_t countdown;            /**< events left until the next sample */
    uint8_t running;
    uint8_t selected;
} tfm_xcp_daq_t;

/** The slave (caller-owned). Fields are private except the counters. */
typedef struct {
    tfm_xcp_config_t cfg;
    tfm_app_t *app;
    tfm_blob_t reference;         /**< page 0 */
    tfm_blob_t working_blob;      /**< page 1 once verified */
    uint32_t cal_size;
    uint32_t cal_range_count;
    uint32_t cal_range[TFM_XCP_CAL_RANGES][2]; /**< writable [offset, end) of the working page */
    uint32_t id_len[2];
    /* session */
    uint8_t connected;
    uint8_t locked;               /**< TFM_XCP_RES_* bits still locked */
    uint8_t seed_resource;        /**< resource of the last GET_SEED, 0: none */
    uint8_t ecu_page;
    uint8_t xcp_page;
    uint8_t daq_alloc_state;      /**< 0 free, 1 DAQ allocated, 2 ODTs, 3 entries */
    uint8_t switching;            /**< a page switch in progress (tfm_xcp.c SWITCH_*) */
    uint8_t id_type;              /**< GET_ID text the identification segment holds: 0 id_text, 1 a2l_name */
    uint32_t seed;
    uint32_t seed_state;
    uint32_t mta;
    uint32_t switch_pos;          /**< bytes of the working page checked so far */
    uint32_t switch_crc;          /**< running CRC register */
    tfm_cal_check_t check;        /**< with cfg.policy: the signature check of the working page */
    uint8_t deferred[TFM_XCP_MAX_CTO]; /**< the page switch's answer, sent by the next tfm_xcp_cycle */
    uint8_t deferred_len;
    /* received commands of this cycle */
    uint8_t rxq[TFM_XCP_RX_QUEUE][TFM_XCP_MAX_CTO];
    uint8_t rxq_len[TFM_XCP_RX_QUEUE];
    uint32_t rxq_count;
    /* DAQ */
    tfm_xcp_daq_t daq[TFM_XCP_DAQ_LISTS];
    tfm_xcp_odt_t odt[TFM_XCP_ODTS];
    tfm_xcp_entry_t entry[TFM_XCP_ENTRIES];
    uint32_t daq_count;
    uint32_t odt_count;
    uint32_t entry_count;
    uint32_t ptr_daq;
    uint32_t ptr_odt;
    uint32_t ptr_entry;
    uint32_t ptr_valid;
    uint32_t daq_running;         /**< 1: some list runs */
    /* counters */
    uint32_t commands;            /**< commands answered */
    uint32_t errors;              /**< error packets sent */
    uint32_t dropped;             /**< commands dropped (queue full) */
    uint32_t dto_sent;            /**< DAQ packets sent */
} tfm_xcp_t;

/** Set up the slave for an initialized application whose calibration is
 *  `reference` (validated; the buffer stays valid). Copies the reference into
 *  the working page (with cfg.policy also its trailer behind it). Returns 0,
 *  or -1 if an argument is unusable (NULL, the working page smaller than the
 *  blob (+ 96 with a policy) or misaligned, too many segments). */
int32_t tfm_xcp_init(tfm_xcp_t *x, const tfm_xcp_config_t *cfg, tfm_app_t *app, const tfm_blob_t *reference);

/** 1 if the frame is an XCP command for this slave (standard id cmd_id, data frame). */
uint32_t tfm_xcp_is_command(const tfm_xcp_t *x, const tfm_can_frame_t *frame);

/** Queue a command frame (receive phase). */
void tfm_xcp_receive(tfm_xcp_t *x, const tfm_can_frame_t *frame);

/** After the application's step of cycle `cycle`: page-switch slice, queued
 *  commands, DAQ of the events due. Writes the frames to send into
 *  tx[0..TFM_XCP_TX_MAX-1] and returns how many. */
uint32_t tfm_xcp_cycle(tfm_xcp_t *x, uint32_t cycle, tfm_can_frame_t tx[TFM_XCP_TX_MAX]);

/** The page switch's work (tfm_xcp.c verify_page): one CRC slice of the
 *  working page per call, after the last the validation and the hand-over to
 *  the estimator (tfm_app_calibrate); its answer goes out with the next
 *  tfm_xcp_cycle. Call once per cycle after the cycle (tfm_runner_cycle), in
 *  sequence with tfm_xcp_cycle, never concurrently: the background work of
 *  the 1 ms task, outside its stack bound (tfm_est_calibrate builds the new
 *  table set on the stack). Nothing to do (a few instructions) without a switch. */
void tfm_xcp_background(tfm_xcp_t *x);

/** The development key for a seed (the algorithm of the file comment). */
uint32_t tfm_xcp_dev_key(uint32_t seed, uint32_t secret, uint32_t resource);

#ifdef __cplusplus
}
#endif

#endif /* TFM_XCP_H */
