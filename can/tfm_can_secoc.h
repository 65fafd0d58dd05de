/**
 * @file tfm_can_secoc.h
 * @brief Authenticated inputs in the manner of AUTOSAR SecOC (Specification
 *        of Secure Onboard Communication, R4.x): AES-128-CMAC (RFC 4493,
 *        core/tfm_cmac.h) over data id, payload and freshness value, the MAC
 *        and the freshness value truncated in the frame. ECU code: integer
 *        only, no heap, caller-owned state, bounded work per frame.
 *
 * Frame layout: the bus is classic CAN with 8-byte frames, every byte of the
 * inputs already used, and the receiving socket classic (no CAN FD). So the
 * MAC travels in a separate authenticator frame (SecOC's "secured PDU
 * collection": authentic PDU + cryptographic PDU with a message link) right
 * after each authentic frame, id = authentic id + 0x100 (below the outputs'
 * priority, after its authentic frame in arbitration); can/tirefm.dbc is the
 * single source (TfmSecOcAuthOf, TfmSecOcDataId, TfmSecOcSync,
 * TfmSecOcTolerance -> the generated tfm_can_secoc_table):
 *
 *   authenticator (8 bytes, Intel)   Link 0|4 (the authentic frame's AliveCounter),
 *                                    TripLsb 4|2, bits 6..7 reserved 0 (refused
 *                                    otherwise), FreshnessCount 8|24, Mac 32|32
 *   TFM_SecOcSync (0x19F, 100 ms)    Trip 0|16, SyncCount 16|24, SyncMac 40|24
 *
 *   MAC  = the first 4 bytes of CMAC(K, DataId (16 bits) || authentic frame
 *          (8 bytes) || Trip (32) || FreshnessCount (32)), all big-endian;
 *   SyncMac = the first 3 bytes of CMAC(K, sync DataId || Trip || SyncCount).
 *
 * Freshness (counter and time): the freshness value is the sender's trip
 * counter (+1 at every sender start, non-volatile there) and its count of
 * 10 ms periods since that start; every message of one period carries the
 * same count. A receiver accepts an authenticated frame when its MAC verifies
 * and
 *   - its trip is the current one (or the next: TripLsb = current + 1, a
 *     sender that restarted; the new trip is then taken), and
 *   - its count is above the last count accepted for that message (no replay)
 *     and at most TfmSecOcTolerance periods behind the count the receiver's
 *     clock expects (the last accepted count + the periods elapsed since; for
 *     the first frame after a sync, the sync's count + the periods since
 *     it): a frame held back (delayed, or recorded and sent later) is
 *     refused. A count ahead of the receiver's clock is accepted: it cannot be
 *     forged (the MAC covers it), and a receiver that lost cycles (overruns)
 *     runs behind real time.
 * Resynchronization: after a reset of the sender, the in-band trip step
 * (TripLsb); after a reset of the receiver, the first authenticated sync
 * frame whose trip is at least the receiver's floor (trip_floor: the highest
 * trip the platform has persisted; tfm_can_secoc_trip gives the value to
 * persist). Until then every authenticated input is refused.
 *
 * Receive path (mode on): tfm_can_secoc_receive takes every frame; an input
 * frame is held (one per message) until its authenticator arrives, then
 * released to the receive supervision (E2E, range, ...: can/tfm_can_rx.h); a
 * held frame without a valid authenticator within TFM_SECOC_PAIR_US is
 * dropped (tfm_can_secoc_tick). Counters: mac (MAC wrong: forged, wrong key),
 * freshness (replayed, delayed, older trip), unauthenticated (an input frame
 * never authenticated). Mode off: the classic bus, nothing held.
 *
 * The key (16 bytes) is per ECU, provisioned: a key file on Linux
 * (tirefm_ecu --secoc-key), the key slot on the Cortex-M4
 * (firmware/tfm_keyslot.h). It is never printed; tfm_can_secoc_wipe clears it.
 * Cost per verified frame: two AES-128 blocks (make bench: bench-secoc).
 */
#ifndef TFM_CAN_SECOC_H
#define TFM_CAN_SECOC_H

#include <stdint.h>

#include "tfm_can_frame.h"
#include "tfm_can_msgs.h"
#include "tfm_cmac.h"

#ifdef __cplusplus
extern "C" {
#endif

#define TFM_SECOC_MAC_BYTES 4u          /**< MAC bytes in an authenticator */
#define TFM_SECOC_SYNC_MAC_BYTES 3u     /**< MAC bytes in the sync frame */
#define TFM_SECOC_COUNT_MAX 0xFFFFFFu   /**< FreshnessCount is 24 bits */
#define TFM_SECOC_PAIR_US 2000u         /**< an input frame waits this long for its authenticator */
#define TFM_SECOC_MAX_SLOTS 16u
#define TFM_SECOC_PERIOD_US 10000u      /**< the sender's period count step */
#define TFM_SECOC_AUTH_MSG_BYTES 18u    /**< DataId || authentic frame || Trip || FreshnessCount */
#define TFM_SECOC_SYNC_MSG_BYTES 10u    /**< sync DataId || Trip || SyncCount */

/** One authenticator frame of the DBC (generated: can/tfm_can_secoc_table.c). */
typedef struct {
    uint32_t auth_id;       /**< the authenticator's CAN id */
    uint32_t authentic_id;  /**< the authentic (input) message's id */
    uint16_t data_id;       /**< SecOC data id (TfmSecOcDataId) */
    uint8_t rx_slot;        /**< the authentic message's receive slot */
    uint8_t cycle_ms;       /**< its cycle */
} tfm_can_secoc_entry_t;

extern const tfm_can_secoc_entry_t tfm_can_secoc_table[TFM_CAN_SECOC_COUNT];

typedef enum {
    TFM_SECOC_OFF = 0,
    TFM_SECOC_ON = 1
} tfm_can_secoc_mode_t;

/** What tfm_can_secoc_receive did with a frame. */
typedef enum {
    TFM_SECOC_PASS = 0,        /**< not a SecOC concern (mode off, output ids, XCP): supervise *out = the frame */
    TFM_SECOC_HELD,            /**< an input frame held for its authenticator */
    TFM_SECOC_RELEASED,        /**< authenticated: *out = the held input frame, supervise it */
    TFM_SECOC_SYNCED,          /**< a valid freshness sync */
    TFM_SECOC_REJECT_MAC,      /**< authenticator / sync MAC wrong */
    TFM_SECOC_REJECT_FRESHNESS,/**< replayed, out of the time window, older trip */
    TFM_SECOC_REJECT_UNPAIRED, /**< authenticator with no held frame, or the link differs */
    TFM_SECOC_REJECT_NOSYNC,   /**< no trip known yet (before the first sync) */
    TFM_SECOC_REJECT_DLC       /**< an authenticator / sync frame not 8 bytes, or reserved bits set */
} tfm_can_secoc_result_t;

/** Refusal counters (saturating at 2^32 - 1). */
typedef struct {
    uint32_t mac;
    uint32_t freshness;
    uint32_t unauthenticated;
    uint32_t nosync;
    uint32_t accepted;
    uint32_t syncs;
} tfm_can_secoc_counters_t;

typedef struct {
    uint8_t data[8];
    uint8_t len;
    uint8_t held;
    uint8_t have_count;     /**< a count was accepted for this message in this trip */
    uint8_t reserved;
    uint32_t held_us;
    uint32_t last_count;
    uint32_t last_us;
} tfm_can_secoc_slot_t;

/** Receiver state (caller-owned). Fields are private except the counters. */
typedef struct {
    tfm_cmac_t cmac;
    uint32_t mode;
    uint32_t trip;
    uint32_t trip_floor;
    uint32_t trip_known;
    uint32_t sync_count;
    uint32_t sync_us;
    uint32_t count;                 /**< entries of table */
    const tfm_can_secoc_entry_t *table;
    tfm_can_secoc_slot_t slot[TFM_SECOC_MAX_SLOTS];
    tfm_can_secoc_counters_t c;
    /* scratch of one verification (the data to authenticator and its CMAC):
     * here, not on the receive path's stack; no key material */
    uint8_t msg[TFM_SECOC_AUTH_MSG_BYTES];
    uint8_t mac[TFM_CMAC_SIZE];
} tfm_can_secoc_t;

/** Set up: key (16 bytes; NULL with mode off), the generated table and its
 *  count, the persisted trip floor. Returns 0, or -1 (NULL, count > max, on without key). */
int32_t tfm_can_secoc_init(tfm_can_secoc_t *s, uint32_t mode, const uint8_t *key,
                           const tfm_can_secoc_entry_t *table, uint32_t count, uint32_t trip_floor);

/** Take one received frame at now_us (the cycle's time); *out is the frame to
 *  supervise for PASS and RELEASED. */
tfm_can_secoc_result_t tfm_can_secoc_receive(tfm_can_secoc_t *s, const tfm_can_frame_t *frame, uint32_t now_us,
                                             tfm_can_frame_t *out);

/** Per cycle: drop held frames older than TFM_SECOC_PAIR_US (counted unauthenticated). */
void tfm_can_secoc_tick(tfm_can_secoc_t *s, uint32_t now_us);

/** 1 if id is an authenticator, the sync frame or an authenticated input. */
uint32_t tfm_can_secoc_is_secoc_id(const tfm_can_secoc_t *s, uint32_t id);

/** The current trip (0 before the first sync): what the platform persists as the next floor. */
uint32_t tfm_can_secoc_trip(const tfm_can_secoc_t *s);

/** Sender side (tests, simulators, tools): the authenticator of an authentic
 *  frame (8 bytes) of table entry `entry` for (trip, count). */
void tfm_can_secoc_protect(const tfm_cmac_t *cmac, const tfm_can_secoc_entry_t *entry, const tfm_can_frame_t *authentic,
                           uint32_t trip, uint32_t count, tfm_can_frame_t *auth);

/** Sender side: the sync frame for (trip, count) with id sync_id and data id sync_data_id. */
void tfm_can_secoc_sync_frame(const tfm_cmac_t *cmac, uint32_t sync_id, uint16_t sync_data_id, uint32_t trip,
                              uint32_t count, tfm_can_frame_t *sync);

/** Clear the key. */
void tfm_can_secoc_wipe(tfm_can_secoc_t *s);

#ifdef __cplusplus
}
#endif

#endif /* TFM_CAN_SECOC_H */
