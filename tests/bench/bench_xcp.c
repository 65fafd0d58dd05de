/**
 * @file bench_xcp.c
 * @brief Cost of the XCP slave (firmware/tfm_xcp.h) on Cortex-M4 and the host:
 *        instructions of tfm_xcp_cycle answering one command of each kind
 *        (windows cmd_*), of the DAQ sampling with 1 and 48 ODTs of one 4-byte
 *        entry (daq1, daq48: the cost per ODT entry is their difference / 47),
 *        of one cycle of the page switch (switch: one CRC slice; its last cycle
 *        also validates and hands the page to the estimator), and the worst whole
 *        1 ms cycle with DAQ running (worst: tfm_app_receive + tfm_app_cycle with
 *        the 10 ms output frames + tfm_xcp_cycle with 48 ODTs of 7 bytes on the
 *        1 ms event, a page switch in progress and a full command queue).
 *        After 200 warm-up cycles of tests/target/vec_firmware_stim.h. Prints a
 *        digest of every frame the slave sent (must match across targets).
 *        Run by tests/bench/bench_xcp.sh (make bench-xcp).
 */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "tfm_crc32.h"
#include "tfm_icount_marker.h"
#include "tfm_xcp_harness.h"

#define CAL_BASE 0x80000000u
#define APP_BASE 0x40000000u
#define ID_BASE 0x7F000000u
#define REPEAT 20u

TFM_ICOUNT_MARKERS(cmd_connect)
TFM_ICOUNT_MARKERS(cmd_get_status)
TFM_ICOUNT_MARKERS(cmd_get_seed)
TFM_ICOUNT_MARKERS(cmd_unlock)
TFM_ICOUNT_MARKERS(cmd_set_mta)
TFM_ICOUNT_MARKERS(cmd_short_upload)
TFM_ICOUNT_MARKERS(cmd_upload)
TFM_ICOUNT_MARKERS(cmd_download)
TFM_ICOUNT_MARKERS(cmd_set_cal_page)
TFM_ICOUNT_MARKERS(cmd_get_cal_page)
TFM_ICOUNT_MARKERS(cmd_write_daq)
TFM_ICOUNT_MARKERS(cmd_unknown)
TFM_ICOUNT_MARKERS(cmd_access_denied)
TFM_ICOUNT_MARKERS(daq1)
TFM_ICOUNT_MARKERS(daq48)
TFM_ICOUNT_MARKERS(switch)
TFM_ICOUNT_MARKERS(background)
TFM_ICOUNT_MARKERS(worst)

typedef void (*marker_t)(void);

static uint8_t g_working[TFM_DEFAULT_CALIBRATION_SIZE] __attribute__((aligned(4)));
static xh_t g_h;
static uint32_t g_digest = TFM_CRC32_INIT;
static uint32_t g_frames;

static void digest(uint32_t n)
{
    for (uint32_t i = 0u; i < n; i++) {
        g_digest = tfm_crc32_update(g_digest, g_h.out[i].data, g_h.out[i].len);
        g_frames++;
    }
}

/* one cycle: inputs and step outside the window, the slave's cycle inside */
static uint32_t xcp_window(const uint8_t *cmd, uint32_t len, marker_t begin, marker_t end)
{
    const uint32_t i = g_h.cycle % 10u;
    if (i < STIM_MESSAGES) {
        stim_values_t v;
        stim_manoeuvre(g_h.cycle, &v);
        const tfm_can_frame_t f = stim_frame(&g_h.stim, i, &v);
        (void)tfm_app_receive(&g_h.app, &f);
    }
    (void)tfm_app_cycle(&g_h.app, g_h.app_tx);
    if (len > 0u) {
        tfm_can_frame_t c;
        (void)memset(&c, 0, sizeof c);
        c.id = TFM_CAN_XCP_CMD_ID;
        c.len = (uint8_t)len;
        (void)memcpy(c.data, cmd, len);
        tfm_xcp_receive(&g_h.xcp, &c);
    }
    if (begin != NULL) {
        begin();
    }
    const uint32_t n = tfm_xcp_cycle(&g_h.xcp, g_h.cycle, g_h.out);
    if (end != NULL) {
        end();
    }
    if (begin == tfm_icount_begin_switch) {
        tfm_icount_begin_background();
    }
    tfm_xcp_background(&g_h.xcp);
    if (begin == tfm_icount_begin_switch) {
        tfm_icount_end_background();
    }
    g_h.n_out = n;
    g_h.cycle++;
    digest(n);
    return n;
}

static uint32_t seed_of_last(void)
{
    const uint8_t *d = g_h.out[0].data;
    return (uint32_t)d[2] | ((uint32_t)d[3] << 8) | ((uint32_t)d[4] << 16) | ((uint32_t)d[5] << 24);
}

static void unlock(uint32_t res, marker_t b1, marker_t e1, marker_t b2, marker_t e2)
{
    const uint8_t seed[3] = {0xF8, 0, (uint8_t)res};
    (void)xcp_window(seed, 3u, b1, e1);
    uint8_t key[6] = {0xF7, 4};
    xh_put32(&key[2], tfm_xcp_dev_key(seed_of_last(), TFM_XCP_DEV_SECRET, res));
    (void)xcp_window(key, 6u, b2, e2);
}

#define W(name) tfm_icount_begin_##name, tfm_icount_end_##name
#define RUN(name, ...) (void)xcp_window((const uint8_t[]){__VA_ARGS__}, \
    sizeof((const uint8_t[]){__VA_ARGS__}), W(name))
#define SEND(...) (void)xcp_window((const uint8_t[]){__VA_ARGS__}, sizeof((const uint8_t[]){__VA_ARGS__}), NULL, NULL)

static void a32(uint8_t *c, uint32_t v) { xh_put32(c, v); }

/* DAQ: list 0 on the 1 ms event with `odts` ODTs of one entry of `size` bytes */
static void daq_config(uint32_t odts, uint32_t size)
{
    SEND(0xDD, 0);
    SEND(0xD6);
    SEND(0xD5, 0, 1, 0);
    SEND(0xD4, 0, 0, 0, (uint8_t)odts);
    for (uint32_t o = 0u; o < odts; o++) {
        SEND(0xD3, 0, 0, 0, (uint8_t)o, 1);
    }
    for (uint32_t o = 0u; o < odts; o++) {
        SEND(0xE2, 0, 0, 0, (uint8_t)o, 0);
        uint8_t w[8] = {0xE1, 0xFF, (uint8_t)size, 0};
        a32(&w[4], APP_BASE + (uint32_t)offsetof(tfm_app_t, out) + 4u * (o % 80u));
        (void)xcp_window(w, 8u, NULL, NULL);
    }
    SEND(0xE0, 0x00, 0, 0, 0, 0, 1, 0);
    SEND(0xDE, 1, 0, 0);
}

int main(void)
{
    if (xh_init(&g_h, g_working, CAL_BASE, APP_BASE, ID_BASE) != 0) {
        printf("bench_xcp: init failed\n");
        return 1;
    }
    for (uint32_t k = 0u; k < 200u; k++) {
        (void)xcp_window(NULL, 0u, NULL, NULL);
    }
    const uint32_t fx = APP_BASE + (uint32_t)offsetof(tfm_app_t, out);
    tfm_blob_table_t t;
    (void)tfm_blob_find_table(&g_h.blob, TFM_TABLE_CX_NORM, &t);
    const uint32_t tab = CAL_BASE + (uint32_t)((const uint8_t *)t.data - g_h.blob.base);
    for (uint32_t r = 0u; r < REPEAT; r++) {
        RUN(cmd_connect, 0xFF, 0x00);
        RUN(cmd_get_status, 0xFD);
        unlock(TFM_XCP_RES_CAL_PAG, W(cmd_get_seed), W(cmd_unlock));
        unlock(TFM_XCP_RES_DAQ, NULL, NULL, NULL, NULL);
        uint8_t c[8] = {0xF6, 0, 0, 0};
        a32(&c[4], fx);
        (void)xcp_window(c, 8u, W(cmd_set_mta));
        RUN(cmd_upload, 0xF5, 7);
        uint8_t s[8] = {0xF4, 4, 0, 0};
        a32(&s[4], fx);
        (void)xcp_window(s, 8u, W(cmd_short_upload));
        RUN(cmd_set_cal_page, 0xEB, 0x02, 0, 1);
        RUN(cmd_get_cal_page, 0xEA, 0x02, 0);
        a32(&c[4], tab);
        (void)xcp_window(c, 8u, NULL, NULL);
        const uint8_t *v = (const uint8_t *)t.data;
        uint8_t d[8] = {0xF0, 6, v[0], v[1], v[2], v[3], v[4], v[5]};
        (void)xcp_window(d, 8u, W(cmd_download));
        RUN(cmd_unknown, 0x42);
        uint8_t o[8] = {0xF4, 4, 0, 0};
        a32(&o[4], 0x1000u);
        (void)xcp_window(o, 8u, W(cmd_access_denied));
        daq_config(1u, 4u);
        SEND(0xE2, 0, 0, 0, 0, 0);
        uint8_t w[8] = {0xE1, 0xFF, 4, 0};
        a32(&w[4], fx);
        (void)xcp_window(w, 8u, W(cmd_write_daq));
        SEND(0xFE);
    }
    /* DAQ sampling: 1 and 48 ODTs of one 4-byte entry */
    RUN(cmd_connect, 0xFF, 0x00);
    unlock(TFM_XCP_RES_DAQ, NULL, NULL, NULL, NULL);
    unlock(TFM_XCP_RES_CAL_PAG, NULL, NULL, NULL, NULL);
    daq_config(1u, 4u);
    for (uint32_t k = 0u; k < 50u; k++) {
        (void)xcp_window(NULL, 0u, W(daq1));
    }
    daq_config(TFM_XCP_ODTS, 4u);
    for (uint32_t k = 0u; k < 50u; k++) {
        (void)xcp_window(NULL, 0u, W(daq48));
    }
    SEND(0xDD, 0);
    /* page switch without DAQ: every cycle until the answer */
    SEND(0xEB, 0x02, 0, 1);
    SEND(0xEB, 0x01, 0, 1);
    uint32_t cycles = 0u;
    while (((g_h.xcp.switching != 0u) || (g_h.xcp.deferred_len != 0u)) && (cycles < 1000u)) {
        (void)xcp_window(NULL, 0u, W(switch));
        cycles++;
    }
    SEND(0xEB, 0x01, 0, 0);
    (void)xcp_window(NULL, 0u, NULL, NULL); /* its answer */
    /* the worst cycle: DAQ of 48 ODTs x 7 bytes every 1 ms, a page switch in
     * progress and four commands queued (busy), the 10 ms output frames */
    daq_config(TFM_XCP_ODTS, 7u);
    SEND(0xEB, 0x01, 0, 1);
    uint32_t worst_cycles = 0u;
    /* ... up to and including the slices of the vehicle-state estimators'
     * part of the switch (tfm_app_background: the friction model, then the
     * gentle-braking cue's grids) */
    while (((g_h.xcp.switching != 0u) || (g_h.app.vse_pending != NULL) ||
            ((g_h.app.vse_ok != 0u) && (g_h.app.vse.mu.cue_ready == 0u))) && (worst_cycles < 1000u)) {
        const uint32_t i = g_h.cycle % 10u;
        tfm_can_frame_t cmd;
        (void)memset(&cmd, 0, sizeof cmd);
        cmd.id = TFM_CAN_XCP_CMD_ID;
        cmd.len = 1u;
        cmd.data[0] = 0xFD;
        tfm_icount_begin_worst();
        if (i < STIM_MESSAGES) {
            stim_values_t v;
            stim_manoeuvre(g_h.cycle, &v);
            const tfm_can_frame_t f = stim_frame(&g_h.stim, i, &v);
            (void)tfm_app_receive(&g_h.app, &f);
        }
        for (uint32_t q = 0u; q < TFM_XCP_RX_QUEUE; q++) {
            tfm_xcp_receive(&g_h.xcp, &cmd);
        }
        (void)tfm_app_cycle(&g_h.app, g_h.app_tx);
        const uint32_t n = tfm_xcp_cycle(&g_h.xcp, g_h.cycle, g_h.out);
        tfm_xcp_background(&g_h.xcp);
        tfm_icount_end_worst();
        g_h.cycle++;
        digest(n);
        worst_cycles++;
    }
    printf("bench_xcp: switch %u cycles, %u frames, page %u, digest %08x\n", (unsigned)cycles, (unsigned)g_frames,
           (unsigned)g_h.xcp.ecu_page, (unsigned)tfm_crc32_final(g_digest));
    return 0;
}
