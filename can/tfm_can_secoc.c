/**
 * @file tfm_can_secoc.c
 * @brief SecOC-style authentication of the inputs; layout, freshness and
 *        contract in tfm_can_secoc.h.
 *
 * AUTOSAR SecOC (Specification of Secure Onboard Communication): the
 * authenticator is MAC(DataId || AuthenticPdu || FreshnessValue), truncated
 * (SWS SecOC, "SecOCAuthInfoTxLength", "SecOCFreshnessValueTxLength"); the
 * MAC is AES-128-CMAC (RFC 4493, NIST SP 800-38B).
 */
#include "tfm_can_secoc.h"

#include <string.h>

#include "tfm_can_msgs.h"

/* a new trip (sender restart) is taken in band only from its first periods */
#define NEW_TRIP_MAX_COUNT 200u

static void put_be16(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v >> 8);
    p[1] = (uint8_t)v;
}

static void put_be32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v >> 24);
    p[1] = (uint8_t)(v >> 16);
    p[2] = (uint8_t)(v >> 8);
    p[3] = (uint8_t)v;
}

static uint32_t sat_inc(uint32_t v)
{
    return (v == UINT32_MAX) ? v : (v + 1u);
}

/* the full CMAC of an authentic frame's data to authenticator, assembled in
 * m (the receiver's state, or the sender's buffer: no message on the stack) */
static void auth_mac(const tfm_cmac_t *cmac, uint32_t data_id, const uint8_t payload[8], uint32_t trip,
                     uint32_t count, uint8_t m[TFM_SECOC_AUTH_MSG_BYTES], uint8_t mac[TFM_CMAC_SIZE])
{
    put_be16(&m[0], data_id);
    (void)memcpy(&m[2], payload, 8u);
    put_be32(&m[10], trip);
    put_be32(&m[14], count);
    tfm_cmac(cmac, m, TFM_SECOC_AUTH_MSG_BYTES, mac);
}

static void sync_mac(const tfm_cmac_t *cmac, uint32_t data_id, uint32_t trip, uint32_t count,
                     uint8_t m[TFM_SECOC_AUTH_MSG_BYTES], uint8_t mac[TFM_CMAC_SIZE])
{
    put_be16(&m[0], data_id);
    put_be32(&m[2], trip);
    put_be32(&m[6], count);
    tfm_cmac(cmac, m, TFM_SECOC_SYNC_MSG_BYTES, mac);
}

/* constant-time compare of n bytes */
static uint32_t same(const uint8_t *a, const uint8_t *b, uint32_t n)
{
    uint32_t d = 0u;
    for (uint32_t i = 0u; i < n; i++) {
        d |= (uint32_t)a[i] ^ (uint32_t)b[i];
    }
    return (uint32_t)(d == 0u);
}

int32_t tfm_can_secoc_init(tfm_can_secoc_t *s, uint32_t mode, const uint8_t *key,
                           const tfm_can_secoc_entry_t *table, uint32_t count, uint32_t trip_floor)
{
    int32_t rc = 0;
    if ((s == NULL) || (count > TFM_SECOC_MAX_SLOTS) || ((count != 0u) && (table == NULL)) ||
        ((mode == (uint32_t)TFM_SECOC_ON) && (key == NULL)) || (mode > (uint32_t)TFM_SECOC_ON)) {
        rc = -1;
    } else {
        (void)memset(s, 0, sizeof *s);
        s->mode = mode;
        s->table = table;
        s->count = count;
        s->trip_floor = trip_floor;
        if (key != NULL) {
            tfm_cmac_init(&s->cmac, key);
        }
    }
    return rc;
}

/* the table entry whose authenticator (auth != 0) or authentic input (auth 0) has id, -1 if none */
static int32_t find_entry(const tfm_can_secoc_t *s, uint32_t id, uint32_t auth)
{
    int32_t k = -1;
    for (uint32_t i = 0u; i < s->count; i++) {
        const uint32_t e = (auth != 0u) ? s->table[i].auth_id : s->table[i].authentic_id;
        if (e == id) {
            k = (int32_t)i;
        }
    }
    return k;
}

static int32_t find_auth(const tfm_can_secoc_t *s, uint32_t id)
{
    return find_entry(s, id, 1u);
}

static int32_t find_authentic(const tfm_can_secoc_t *s, uint32_t id)
{
    return find_entry(s, id, 0u);
}

uint32_t tfm_can_secoc_is_secoc_id(const tfm_can_secoc_t *s, uint32_t id)
{
    return (uint32_t)((id == TFM_CAN_SECOC_SYNC_ID) || (find_auth(s, id) >= 0) || (find_authentic(s, id) >= 0));
}

uint32_t tfm_can_secoc_trip(const tfm_can_secoc_t *s)
{
    return (s->trip_known != 0u) ? s->trip : 0u;
}

/* not held back: count >= expected - tolerance, expected = base + the periods
 * elapsed on the receiver's clock since base_us. No upper bound: a count
 * ahead of the receiver's clock cannot be forged (it is under the MAC), and a
 * receiver whose cycles fall behind real time (overruns) sees every genuine
 * frame "early". */
static uint32_t in_window(uint32_t count, uint32_t base, uint32_t base_us, uint32_t now_us)
{
    const uint32_t elapsed = (now_us - base_us) / TFM_SECOC_PERIOD_US; /* wraps modulo 2^32 like now_us */
    const uint64_t expected = (uint64_t)base + (uint64_t)elapsed;
    return (uint32_t)(((uint64_t)count + (uint64_t)TFM_CAN_SECOC_TOLERANCE_PERIODS) >= expected);
}

static void new_trip(tfm_can_secoc_t *s, uint32_t trip, uint32_t count, uint32_t now_us)
{
    s->trip = trip;
    s->trip_known = 1u;
    s->sync_count = count;
    s->sync_us = now_us;
    for (uint32_t i = 0u; i < s->count; i++) {
        s->slot[i].have_count = 0u;
    }
}

static tfm_can_secoc_result_t on_sync(tfm_can_secoc_t *s, const tfm_can_frame_t *f, uint32_t now_us)
{
    tfm_can_secoc_result_t r;
    const uint32_t trip = (uint32_t)f->data[0] | ((uint32_t)f->data[1] << 8);
    const uint32_t count = (uint32_t)f->data[2] | ((uint32_t)f->data[3] << 8) | ((uint32_t)f->data[4] << 16);
    if (f->len != 8u) {
        r = TFM_SECOC_REJECT_DLC;
        s->c.mac = sat_inc(s->c.mac);
    } else {
        sync_mac(&s->cmac, TFM_CAN_SECOC_SYNC_DATA_ID, trip, count, s->msg, s->mac);
        if (same(s->mac, &f->data[5], TFM_SECOC_SYNC_MAC_BYTES) == 0u) {
            r = TFM_SECOC_REJECT_MAC;
            s->c.mac = sat_inc(s->c.mac);
        } else if ((trip < s->trip_floor) || ((s->trip_known != 0u) && (trip < s->trip))) {
            r = TFM_SECOC_REJECT_FRESHNESS; /* an older trip: a recorded sync */
            s->c.freshness = sat_inc(s->c.freshness);
        } else if ((s->trip_known != 0u) && (trip == s->trip) &&
                   ((count <= s->sync_count) || (in_window(count, s->sync_count, s->sync_us, now_us) == 0u))) {
            r = TFM_SECOC_REJECT_FRESHNESS; /* replayed or delayed sync of this trip */
            s->c.freshness = sat_inc(s->c.freshness);
        } else {
            if ((s->trip_known == 0u) || (trip != s->trip)) {
                new_trip(s, trip, count, now_us);
            } else {
                s->sync_count = count;
                s->sync_us = now_us;
            }
            r = TFM_SECOC_SYNCED;
            s->c.syncs = sat_inc(s->c.syncs);
        }
    }
    return r;
}

static tfm_can_secoc_result_t on_auth(tfm_can_secoc_t *s, uint32_t k, const tfm_can_frame_t *f, uint32_t now_us,
                                      tfm_can_frame_t *out)
{
    tfm_can_secoc_result_t r;
    tfm_can_secoc_slot_t *sl = &s->slot[k];
    const tfm_can_secoc_entry_t *e = &s->table[k];
    const uint32_t link = (uint32_t)f->data[0] & 0x0Fu;
    const uint32_t trip_lsb = ((uint32_t)f->data[0] >> 4) & 3u;
    const uint32_t count = (uint32_t)f->data[1] | ((uint32_t)f->data[2] << 8) | ((uint32_t)f->data[3] << 16);
    if ((f->len != 8u) || (((uint32_t)f->data[0] & 0xC0u) != 0u)) {
        r = TFM_SECOC_REJECT_DLC; /* wrong length, or the reserved bits (not under the MAC) set */
        s->c.mac = sat_inc(s->c.mac);
    } else if (s->trip_known == 0u) {
        r = TFM_SECOC_REJECT_NOSYNC; /* the held frame expires (unauthenticated) */
        s->c.nosync = sat_inc(s->c.nosync);
    } else if ((sl->held == 0u) || (link != ((uint32_t)sl->data[1] & 0x0Fu))) {
        r = TFM_SECOC_REJECT_UNPAIRED;
        s->c.mac = sat_inc(s->c.mac);
    } else {
        const uint32_t next = s->trip + 1u;
        const uint32_t is_next = (uint32_t)(trip_lsb == (next & 3u));
        const uint32_t trip = (is_next != 0u) ? next : s->trip;
        auth_mac(&s->cmac, e->data_id, sl->data, trip, count, s->msg, s->mac);
        sl->held = 0u; /* authenticated or refused: the held frame is used up */
        if (same(s->mac, &f->data[4], TFM_SECOC_MAC_BYTES) == 0u) {
            r = TFM_SECOC_REJECT_MAC;
            s->c.mac = sat_inc(s->c.mac);
        } else if ((is_next == 0u) && (trip_lsb != (s->trip & 3u))) {
            r = TFM_SECOC_REJECT_FRESHNESS; /* unreachable with a valid MAC unless trips were skipped */
            s->c.freshness = sat_inc(s->c.freshness);
        } else {
            uint32_t fresh;
            if (is_next != 0u) {
                fresh = (uint32_t)(count <= NEW_TRIP_MAX_COUNT);
            } else if (sl->have_count != 0u) {
                fresh = (uint32_t)(count > sl->last_count) & in_window(count, sl->last_count, sl->last_us, now_us);
            } else {
                fresh = in_window(count, s->sync_count, s->sync_us, now_us);
            }
            if (fresh == 0u) {
                r = TFM_SECOC_REJECT_FRESHNESS;
                s->c.freshness = sat_inc(s->c.freshness);
            } else {
                if (is_next != 0u) {
                    new_trip(s, trip, count, now_us);
                }
                sl->have_count = 1u;
                sl->last_count = count;
                sl->last_us = now_us;
                (void)memset(out, 0, sizeof *out);
                out->id = e->authentic_id;
                out->len = sl->len;
                (void)memcpy(out->data, sl->data, 8u);
                r = TFM_SECOC_RELEASED;
                s->c.accepted = sat_inc(s->c.accepted);
            }
        }
    }
    return r;
}

tfm_can_secoc_result_t tfm_can_secoc_receive(tfm_can_secoc_t *s, const tfm_can_frame_t *frame, uint32_t now_us,
                                             tfm_can_frame_t *out)
{
    tfm_can_secoc_result_t r = TFM_SECOC_PASS;
    const uint32_t plain = (uint32_t)((frame->flags & (TFM_CAN_FLAG_EXT | TFM_CAN_FLAG_RTR | TFM_CAN_FLAG_ERR |
                                                       TFM_CAN_FLAG_FD)) == 0u);
    const int32_t ka = (plain != 0u) ? find_auth(s, frame->id) : -1;
    const int32_t kd = (plain != 0u) ? find_authentic(s, frame->id) : -1;
    if ((s->mode == (uint32_t)TFM_SECOC_OFF) || ((plain == 0u) && (find_authentic(s, frame->id) < 0))) {
        *out = *frame; /* the classic bus; or an odd frame the supervision refuses */
    } else if ((plain != 0u) && (frame->id == TFM_CAN_SECOC_SYNC_ID)) {
        r = on_sync(s, frame, now_us);
    } else if (ka >= 0) {
        r = on_auth(s, (uint32_t)ka, frame, now_us, out);
    } else if ((kd >= 0) && (frame->len == 8u)) {
        tfm_can_secoc_slot_t *sl = &s->slot[kd];
        if (sl->held != 0u) {
            s->c.unauthenticated = sat_inc(s->c.unauthenticated); /* the previous one never authenticated */
        }
        (void)memcpy(sl->data, frame->data, 8u);
        sl->len = frame->len;
        sl->held = 1u;
        sl->held_us = now_us;
        r = TFM_SECOC_HELD;
    } else if (kd >= 0) {
        s->c.unauthenticated = sat_inc(s->c.unauthenticated); /* wrong length: cannot be authenticated */
        r = TFM_SECOC_HELD;
    } else {
        *out = *frame;
    }
    return r;
}

void tfm_can_secoc_tick(tfm_can_secoc_t *s, uint32_t now_us)
{
    for (uint32_t i = 0u; i < s->count; i++) {
        tfm_can_secoc_slot_t *sl = &s->slot[i];
        if ((sl->held != 0u) && ((now_us - sl->held_us) >= TFM_SECOC_PAIR_US)) {
            sl->held = 0u;
            s->c.unauthenticated = sat_inc(s->c.unauthenticated);
        }
    }
}

void tfm_can_secoc_protect(const tfm_cmac_t *cmac, const tfm_can_secoc_entry_t *entry, const tfm_can_frame_t *authentic,
                           uint32_t trip, uint32_t count, tfm_can_frame_t *auth)
{
    uint8_t m[TFM_SECOC_AUTH_MSG_BYTES];
    uint8_t mac[TFM_CMAC_SIZE];
    auth_mac(cmac, entry->data_id, authentic->data, trip, count & TFM_SECOC_COUNT_MAX, m, mac);
    (void)memset(auth, 0, sizeof *auth);
    auth->id = entry->auth_id;
    auth->len = 8u;
    auth->data[0] = (uint8_t)(((uint32_t)authentic->data[1] & 0x0Fu) | ((trip & 3u) << 4));
    auth->data[1] = (uint8_t)count;
    auth->data[2] = (uint8_t)(count >> 8);
    auth->data[3] = (uint8_t)(count >> 16);
    (void)memcpy(&auth->data[4], mac, TFM_SECOC_MAC_BYTES);
}

void tfm_can_secoc_sync_frame(const tfm_cmac_t *cmac, uint32_t sync_id, uint16_t sync_data_id, uint32_t trip,
                              uint32_t count, tfm_can_frame_t *sync)
{
    uint8_t m[TFM_SECOC_AUTH_MSG_BYTES];
    uint8_t mac[TFM_CMAC_SIZE];
    const uint32_t t = trip & 0xFFFFu;
    const uint32_t c = count & TFM_SECOC_COUNT_MAX;
    sync_mac(cmac, sync_data_id, t, c, m, mac);
    (void)memset(sync, 0, sizeof *sync);
    sync->id = sync_id;
    sync->len = 8u;
    sync->data[0] = (uint8_t)t;
    sync->data[1] = (uint8_t)(t >> 8);
    sync->data[2] = (uint8_t)c;
    sync->data[3] = (uint8_t)(c >> 8);
    sync->data[4] = (uint8_t)(c >> 16);
    (void)memcpy(&sync->data[5], mac, TFM_SECOC_SYNC_MAC_BYTES);
}

void tfm_can_secoc_wipe(tfm_can_secoc_t *s)
{
    tfm_cmac_wipe(&s->cmac);
}
