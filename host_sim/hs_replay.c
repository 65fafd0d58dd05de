/**
 * @file hs_replay.c
 * @brief candump log replay through the ECU application; see hs_replay.h.
 */
#include "hs_replay.h"

#include <errno.h>
#include <inttypes.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "tfm_app_options.h"
#include "tfm_can_msgs.h"
#include "tfm_default_calibration.h"
#include "tfm_hal_can.h"
#include "tfm_hal_time.h"
#include "tfm_runner.h"

#define NS_PER_S 1000000000u
/* Largest seconds value whose nanoseconds fit in a uint64_t with room to add. */
#define SEC_MAX 18000000000u

void hs_replay_default_config(hs_replay_config_t *cfg)
{
    memset(cfg, 0, sizeof *cfg);
    tfm_app_default_config(&cfg->app);
    cfg->origin = HS_REPLAY_ORIGIN_FIRST;
    cfg->gap_ns = HS_REPLAY_GAP_NS_DEFAULT;
    cfg->max_gap_ns = HS_REPLAY_MAX_GAP_NS_DEFAULT;
    cfg->max_frames_out = HS_REPLAY_MAX_FRAMES_OUT_DEFAULT;
    cfg->max_reports = HS_REPLAY_MAX_REPORTS_DEFAULT;
    snprintf(cfg->out_iface, sizeof cfg->out_iface, "%s", "tirefm");
    cfg->diag = stderr;
}

/* Kind of one frame; by_id (NULL: look every id up in the message table) is
 * the per-run index of the 11-bit ids (same result, one load per frame). */
static hs_replay_frame_kind_t classify_with(const tfm_can_frame_t *f,
                                            const tfm_can_message_t *const *by_id)
{
    if ((f->flags & TFM_CAN_FLAG_ERR) != 0u) {
        return HS_REPLAY_FRAME_ERROR;
    }
    if ((f->flags & TFM_CAN_FLAG_EXT) != 0u) {
        return HS_REPLAY_FRAME_UNKNOWN_ID;
    }
    const tfm_can_message_t *m = (by_id != NULL && f->id <= TFM_CAN_SFF_MASK)
                                     ? by_id[f->id] : tfm_can_message_by_id(f->id);
    if (m == NULL) {
        return HS_REPLAY_FRAME_UNKNOWN_ID;
    }
    if (!m->is_input) {
        return HS_REPLAY_FRAME_NOT_INPUT;
    }
    if ((f->flags & (TFM_CAN_FLAG_RTR | TFM_CAN_FLAG_FD)) != 0u) {
        return HS_REPLAY_FRAME_FILTERED;
    }
    if (f->len != m->length) {
        return HS_REPLAY_FRAME_WRONG_LENGTH;
    }
    return HS_REPLAY_FRAME_INPUT;
}

hs_replay_frame_kind_t hs_replay_classify(const tfm_can_frame_t *f)
{
    return classify_with(f, NULL);
}

static void set_err(char *err, size_t n, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    if (err != NULL && n > 0u) {
        (void)vsnprintf(err, n, fmt, ap);
    }
    va_end(ap);
}

/* ---- reading with anomaly accounting -------------------------------------------- */

typedef struct {
    const hs_replay_config_t *cfg;
    hs_replay_stats_t *st;
    tfm_hal_candump_reader_t r;
    int any;                    /* a frame has been read */
    uint64_t high_ns;           /* latest stamp so far */
    unsigned long high_line;
    /* the pending record: *rec, one of recs (the other holds the frame taken last) */
    tfm_hal_candump_rec_t *rec;
    tfm_hal_candump_rec_t recs[2];
    uint64_t t_ns;
    unsigned long line;
    unsigned reports[8];
    int realtime;               /* frames are sent as logged, not filtered */
    const tfm_can_message_t *by_id[TFM_CAN_SFF_MASK + 1u]; /* tfm_can_message_by_id of every 11-bit id */
} log_in_t;

/* in->by_id[id] = tfm_can_message_by_id(id) for every 11-bit id (once per run:
 * the classification of each frame is then one load instead of a scan of the
 * message table). */
static void index_ids(log_in_t *in)
{
    for (uint32_t id = 0u; id <= TFM_CAN_SFF_MASK; id++) {
        in->by_id[id] = tfm_can_message_by_id(id);
    }
}

/* hs_replay_classify with the id index (same result for every frame). */
static hs_replay_frame_kind_t classify_indexed(const log_in_t *in, const tfm_can_frame_t *f)
{
    return classify_with(f, in->by_id);
}

enum { REP_BAD, REP_BACK, REP_GAP, REP_UNKNOWN, REP_LENGTH, REP_ERRFRAME };

static int may_report(log_in_t *in, int kind)
{
    if (in->cfg->diag == NULL || in->reports[kind] >= in->cfg->max_reports) {
        return 0;
    }
    in->reports[kind]++;
    return 1;
}

/* 1 = record pending in in->rec, 0 = end, -1 = error (err set). */
static int fetch(log_in_t *in, char *err, size_t errlen)
{
    for (;;) {
        const int rc = tfm_hal_candump_next(&in->r, in->rec);
        if (rc == 0) {
            return 0;
        }
        int bad = (rc < 0);
        if (rc < 0 && in->r.fp != NULL && ferror(in->r.fp)) {
            set_err(err, errlen, "%s", in->r.err);
            return -1;
        }
        if (rc == 1 && in->rec->sec > SEC_MAX) {
            bad = 1;
            (void)snprintf(in->r.err, sizeof in->r.err, "%s:%lu: time stamp %" PRIu64 " s out of range (> %" PRIu64 " s)",
                           in->r.path, in->r.line, (uint64_t)in->rec->sec, (uint64_t)SEC_MAX);
        }
        if (bad) {
            if (!in->cfg->skip_bad) {
                set_err(err, errlen, "%s (--skip-bad to skip malformed lines)", in->r.err);
                return -1;
            }
            in->st->bad_lines++;
            if (may_report(in, REP_BAD)) {
                fprintf(in->cfg->diag, "replay: %s (skipped)\n", in->r.err);
            }
            continue;
        }
        in->st->frames_read++;
        in->line = in->r.line;
        in->t_ns = in->rec->sec * (uint64_t)NS_PER_S + in->rec->nsec;
        if (!in->any) {
            in->any = 1;
            in->st->first_ns = in->t_ns;
            in->st->origin_ns = (in->cfg->origin == HS_REPLAY_ORIGIN_FIRST)
                                    ? in->t_ns - in->t_ns % HS_REPLAY_CYCLE_NS
                                    : 0u;
            in->high_ns = in->t_ns;
            in->high_line = in->line;
            /* ECU time (origin 0): the first frame must not be a clock jump either */
            if ((in->t_ns - in->st->origin_ns) > in->cfg->max_gap_ns) {
                set_err(err, errlen, "%s:%lu: first frame %.3f s after the origin: more than the gap limit of "
                        "%.0f s (wall-clock stamps? replay without --absolute)", in->r.path, in->line,
                        (double)(in->t_ns - in->st->origin_ns) / 1e9, (double)in->cfg->max_gap_ns / 1e9);
                return -1;
            }
        } else if (in->t_ns < in->high_ns) {
            in->st->backwards++;
            if (may_report(in, REP_BACK)) {
                fprintf(in->cfg->diag,
                        "replay: %s:%lu: time stamp goes backwards by %.6f s (line %lu is later): delivered at once\n",
                        in->r.path, in->line, (double)(in->high_ns - in->t_ns) / 1e9, in->high_line);
            }
        } else {
            const uint64_t gap = in->t_ns - in->high_ns;
            if (gap > in->st->max_gap_ns) {
                in->st->max_gap_ns = gap;
            }
            if (gap > in->cfg->max_gap_ns) {
                set_err(err, errlen, "%s:%lu: gap of %.3f s after line %lu is longer than the limit of %.0f s "
                        "(a clock jump? --max-gap-s raises the limit up to 60 s)", in->r.path, in->line,
                        (double)gap / 1e9, in->high_line, (double)in->cfg->max_gap_ns / 1e9);
                return -1;
            }
            if (gap > in->cfg->gap_ns) {
                in->st->gaps++;
                if (may_report(in, REP_GAP)) {
                    fprintf(in->cfg->diag, "replay: %s:%lu: gap of %.3f ms after line %lu (no input meanwhile)\n",
                            in->r.path, in->line, (double)gap / 1e6, in->high_line);
                }
            }
            in->high_ns = in->t_ns;
            in->high_line = in->line;
        }
        in->st->last_ns = in->t_ns;
        return 1;
    }
}

static uint64_t pending_cycle(const log_in_t *in)
{
    const uint64_t o = in->st->origin_ns;
    return (in->t_ns >= o) ? (in->t_ns - o) / HS_REPLAY_CYCLE_NS : 0u;
}

static int classify_and_count(log_in_t *in)
{
    const tfm_can_frame_t *f = &in->rec->frame;
    const hs_replay_frame_kind_t k = classify_indexed(in, f);
    switch (k) {
    case HS_REPLAY_FRAME_ERROR:
        in->st->error_frames++;
        if (may_report(in, REP_ERRFRAME)) {
            fprintf(in->cfg->diag, "replay: %s:%lu: error frame (class 0x%08X): %s\n", in->r.path,
                    in->line, (unsigned)f->id, in->realtime ? "cannot be sent, skipped" : "not delivered");
        }
        return 0;
    case HS_REPLAY_FRAME_UNKNOWN_ID:
        in->st->unknown_ids++;
        if (may_report(in, REP_UNKNOWN)) {
            fprintf(in->cfg->diag, "replay: %s:%lu: id 0x%0*X is not in can/tirefm.dbc: %s\n", in->r.path,
                    in->line, ((f->flags & TFM_CAN_FLAG_EXT) != 0u) ? 8 : 3, (unsigned)f->id,
                    in->realtime ? "sent as logged" : "not delivered");
        }
        return 0;
    case HS_REPLAY_FRAME_NOT_INPUT:
        in->st->not_input++;
        return 0;
    case HS_REPLAY_FRAME_FILTERED:
        in->st->filtered++;
        if (may_report(in, REP_LENGTH)) {
            fprintf(in->cfg->diag, "replay: %s:%lu: id 0x%03X %s frame: %s\n", in->r.path, in->line,
                    (unsigned)f->id, ((f->flags & TFM_CAN_FLAG_FD) != 0u) ? "CAN FD" : "remote",
                    in->realtime ? "sent as logged (the ECU's receive filter drops it)"
                                 : "dropped as by the ECU's receive filter");
        }
        return in->realtime ? 1 : 0;
    case HS_REPLAY_FRAME_WRONG_LENGTH:
        in->st->wrong_length++;
        if (may_report(in, REP_LENGTH)) {
            const tfm_can_message_t *m = tfm_can_message_by_id(f->id);
            fprintf(in->cfg->diag, "replay: %s:%lu: id 0x%03X %slength %u%s (DBC %s: %u): the ECU refuses it\n",
                    in->r.path, in->line, (unsigned)f->id, ((f->flags & TFM_CAN_FLAG_FD) != 0u) ? "CAN FD " : "",
                    (unsigned)f->len, ((f->flags & TFM_CAN_FLAG_RTR) != 0u) ? " remote" : "",
                    (m != NULL) ? m->name : "?", (m != NULL) ? (unsigned)m->length : 0u);
        }
        return 1;
    default:
        return 1;
    }
}

static int load_blob(const hs_replay_config_t *cfg, tfm_blob_t *blob, const tfm_blob_t **use, char *err,
                     size_t errlen)
{
    if (cfg->blob != NULL) {
        *use = cfg->blob;
        return 0;
    }
    const tfm_blob_status_t bs = tfm_blob_validate(tfm_default_calibration, tfm_default_calibration_size, blob);
    if (bs != TFM_BLOB_OK) {
        set_err(err, errlen, "built-in calibration invalid: %s", tfm_blob_status_name(bs));
        return -1;
    }
    *use = blob;
    return 0;
}

static void out_rec(const hs_replay_config_t *cfg, uint64_t t_ns, const tfm_can_frame_t *f,
                    tfm_hal_candump_rec_t *rec)
{
    rec->sec = t_ns / NS_PER_S;
    rec->nsec = (uint32_t)(t_ns % NS_PER_S);
    rec->frac_digits = 6u;
    memcpy(rec->iface, cfg->out_iface, sizeof rec->iface);
    rec->iface[sizeof rec->iface - 1u] = '\0';
    rec->frame = *f;
}

/* ---- virtual time: the log as the bus of the ECU's cycle runner (firmware/tfm_runner.h) ---- */

typedef struct {
    log_in_t *in;
    const hs_replay_config_t *cfg;
    hs_replay_stats_t *st;
    FILE *out;
    hs_replay_expect_t *expect;
    char *err;
    size_t errlen;
    int have;                    /* fetch's result for the pending record: 1, 0 (end), -1 (error) */
    tfm_hal_candump_rec_t rec;   /* output record: interface, 6 fraction digits, the cycle's stamp */
    char obuf[TFM_APP_TX_MAX * (TFM_HAL_CANDUMP_LINE_MAX + 1u) + 1u]; /* one cycle's lines */
} replay_io_t;

/* The pending record and the cycle it belongs to (time stamps before the
 * origin: cycle 0). */
static int32_t replay_peek(void *ctx, uint64_t cycle, uint64_t *due)
{
    const replay_io_t *io = ctx;
    (void)cycle;
    if (io->have < 0) {
        return TFM_RUNNER_RX_STOP;
    }
    if (io->have == 0) {
        return TFM_RUNNER_RX_NONE;
    }
    *due = pending_cycle(io->in);
    return TFM_RUNNER_RX_FRAME;
}

/* Take the pending record (counted by kind; only the ECU's inputs are
 * delivered) and read the next one. */
static int32_t replay_take(void *ctx, const tfm_can_frame_t **frame)
{
    replay_io_t *io = ctx;
    log_in_t *in = io->in;
    const int deliver = classify_and_count(in);
    *frame = &in->rec->frame; /* stays valid: the next record is read into the other buffer */
    in->rec = (in->rec == &in->recs[0]) ? &in->recs[1] : &in->recs[0];
    io->have = fetch(in, io->err, io->errlen);
    return deliver ? TFM_RUNNER_RX_FRAME : TFM_RUNNER_RX_SKIP;
}

/* A cycle's output frames, stamped origin + cycle ms, in one write: every frame
 * shares the stamp, so "(sec.usec) iface " is formatted once per cycle. */
static int32_t replay_emit(void *ctx, uint64_t cycle, const tfm_can_frame_t *tx, uint32_t n)
{
    replay_io_t *io = ctx;
    hs_replay_stats_t *st = io->st;
    const uint64_t t_out = st->origin_ns + cycle * HS_REPLAY_CYCLE_NS;
    io->rec.sec = t_out / NS_PER_S;
    io->rec.nsec = (uint32_t)(t_out % NS_PER_S);
    char *const obuf = io->obuf;
    const size_t cap = sizeof io->obuf;
    int plen = 0;
    if (io->out != NULL) {
        plen = tfm_hal_candump_format_stamp(&io->rec, obuf, cap);
    }
    int32_t rc = 0;
    size_t olen = 0u;
    if ((st->frames_out + n) > io->cfg->max_frames_out) {
        set_err(io->err, io->errlen, "output size limit: more than %" PRIu64 " frames (--max-frames-out)",
                io->cfg->max_frames_out);
        return -1;
    }
    for (uint32_t k = 0u; k < n; k++) {
        st->frames_out++;
        if (io->out != NULL) {
            const int len = (plen < 0) ? -1
                                       : tfm_hal_candump_format_frame(&tx[k], &obuf[olen + (size_t)plen],
                                                                      cap - 1u - olen - (size_t)plen);
            if (len < 0) {
                set_err(io->err, io->errlen, "output write failed: %s", "frame not writable");
                rc = -1;
                break;
            }
            if (olen > 0u) {
                memcpy(&obuf[olen], obuf, (size_t)plen);
            }
            olen += (size_t)plen + (size_t)len;
            obuf[olen++] = '\n';
        }
        if (io->expect != NULL) {
            io->rec.frame = tx[k];
            if (hs_replay_expect_frame(io->expect, &io->rec, st->frames_out) < 0) {
                set_err(io->err, io->errlen, "%s", io->expect->err);
                rc = -1;
                break;
            }
        }
    }
    if (olen > 0u && fwrite(obuf, 1u, olen, io->out) != olen) {
        set_err(io->err, io->errlen, "output write failed: %s", strerror(errno));
        rc = -1;
    }
    return rc;
}

int hs_replay_run(const hs_replay_config_t *cfg, const char *path, FILE *out, hs_replay_expect_t *expect,
                  hs_replay_stats_t *st, char *err, size_t errlen)
{
    memset(st, 0, sizeof *st);
    tfm_blob_t blob_local;
    const tfm_blob_t *blob = NULL;
    if (load_blob(cfg, &blob_local, &blob, err, errlen) != 0) {
        return -1;
    }
    tfm_app_t *app = malloc(sizeof *app);
    if (app == NULL) {
        set_err(err, errlen, "out of memory");
        return -1;
    }
    tfm_est_detail_t detail;
    memset(&detail, 0, sizeof detail);
    const tfm_est_status_t es = tfm_app_init(app, blob, &cfg->app, &detail);
    if (es != TFM_EST_OK) {
        set_err(err, errlen, "the estimator refuses the calibration: %s (table %s)%s", tfm_est_status_name(es),
                tfm_est_table_name(detail.table_id), tfm_app_opt_refusal_hint(cfg->app.estimator.model, es, detail.table_id));
        free(app);
        return -1;
    }
    log_in_t *in = calloc(1u, sizeof *in);
    if (in == NULL) {
        free(app);
        set_err(err, errlen, "out of memory");
        return -1;
    }
    in->cfg = cfg;
    in->rec = &in->recs[0];
    in->st = st;
    index_ids(in);
    if (tfm_hal_candump_open(&in->r, path) != 0) {
        set_err(err, errlen, "%s", in->r.err);
        free(in);
        free(app);
        return -1;
    }
    replay_io_t *io = calloc(1u, sizeof *io);
    if (io == NULL) {
        tfm_hal_candump_close(&in->r);
        free(in);
        free(app);
        set_err(err, errlen, "out of memory");
        return -1;
    }
    io->in = in;
    io->cfg = cfg;
    io->st = st;
    io->out = out;
    io->expect = expect;
    io->err = err;
    io->errlen = errlen;
    io->rec.frac_digits = 6u;
    memcpy(io->rec.iface, cfg->out_iface, sizeof io->rec.iface);
    io->rec.iface[sizeof io->rec.iface - 1u] = '\0';

    io->have = fetch(in, err, errlen);
    const tfm_runner_bus_t bus = {io, replay_peek, replay_take, replay_emit};
    tfm_runner_t *runner = malloc(sizeof *runner);
    int status = (runner == NULL) ? -1 : 0;
    if (runner == NULL) {
        set_err(err, errlen, "out of memory");
    } else {
        tfm_runner_init(runner, app, &bus, NULL, TFM_RUNNER_RX_UNLIMITED);
        /* The run ends after the cycle of the last frame plus tail_cycles (a
         * log without frames runs no cycle), or at max_cycles. */
        while (status == 0) {
            const uint64_t k = runner->cycle;
            if ((cfg->max_cycles != 0u && k >= cfg->max_cycles) ||
                (io->have == 0 && (!in->any || k > runner->st.last_rx_cycle + cfg->tail_cycles))) {
                break;
            }
            if (tfm_runner_cycle(runner) != TFM_RUNNER_OK) {
                status = -1;
            }
        }
        st->cycles = runner->cycle;
        st->delivered = runner->st.rx_frames;
        memcpy(st->rx_result, runner->st.rx_result, sizeof st->rx_result);
    }
    free(runner);
    free(io);
    tfm_hal_candump_close(&in->r);
    free(in);
    free(app);
    return status;
}

/* ---- golden comparison ------------------------------------------------------------- */

int hs_replay_expect_open(hs_replay_expect_t *e, const char *path)
{
    memset(e, 0, sizeof *e);
    if (tfm_hal_candump_open(&e->golden, path) != 0) {
        (void)snprintf(e->err, sizeof e->err, "--expect %s", e->golden.err);
        return -1;
    }
    e->open = 1;
    return 0;
}

static void fmt_rec(const tfm_hal_candump_rec_t *rec, char *buf, size_t n)
{
    tfm_hal_candump_rec_t r = *rec;
    r.frac_digits = 9u;
    snprintf(r.iface, sizeof r.iface, "%s", "-");
    if (tfm_hal_candump_format(&r, buf, n) < 0) {
        (void)snprintf(buf, n, "(unprintable frame id 0x%X len %u)", (unsigned)rec->frame.id, (unsigned)rec->frame.len);
    }
}

int hs_replay_expect_frame(hs_replay_expect_t *e, const tfm_hal_candump_rec_t *rec, uint64_t out_line)
{
    e->compared++;
    if (e->ended) {
        e->differences++;
        return 1;
    }
    tfm_hal_candump_rec_t g;
    const int rc = tfm_hal_candump_next(&e->golden, &g);
    if (rc < 0) {
        (void)snprintf(e->err, sizeof e->err, "--expect %s", e->golden.err);
        return -1;
    }
    if (rc == 0) {
        e->ended = 1;
        e->differences++;
        if (e->first_golden_line == 0u) {
            e->first_golden_line = e->golden.line + 1u;
            e->first_out_line = out_line;
            (void)snprintf(e->first_what, sizeof e->first_what,
                           "the golden log ends after %" PRIu64 " frames, the output goes on", e->compared - 1u);
        }
        return 1;
    }
    const tfm_can_frame_t *a = &rec->frame;
    const tfm_can_frame_t *b = &g.frame;
    const char *what = NULL;
    if (rec->sec != g.sec || rec->nsec != g.nsec) {
        what = "time stamp";
    } else if (a->id != b->id || a->flags != b->flags) {
        what = "id / flags";
    } else if (a->len != b->len) {
        what = "length";
    } else if (memcmp(a->data, b->data, a->len) != 0) {
        what = "data";
    }
    if (what == NULL) {
        return 0;
    }
    e->differences++;
    if (e->first_golden_line == 0u) {
        char sa[TFM_HAL_CANDUMP_LINE_MAX], sb[TFM_HAL_CANDUMP_LINE_MAX];
        fmt_rec(rec, sa, sizeof sa);
        fmt_rec(&g, sb, sizeof sb);
        e->first_golden_line = e->golden.line;
        e->first_out_line = out_line;
        (void)snprintf(e->first_what, sizeof e->first_what, "%s differs: output %s, golden %s", what, sa, sb);
    }
    return 1;
}

int hs_replay_expect_finish(hs_replay_expect_t *e, uint64_t frames_out)
{
    if (!e->ended) {
        tfm_hal_candump_rec_t g;
        const int rc = tfm_hal_candump_next(&e->golden, &g);
        if (rc < 0) {
            (void)snprintf(e->err, sizeof e->err, "--expect %s", e->golden.err);
            return -1;
        }
        if (rc == 1) {
            e->differences++;
            if (e->first_golden_line == 0u) {
                e->first_golden_line = e->golden.line;
                e->first_out_line = frames_out + 1u;
                (void)snprintf(e->first_what, sizeof e->first_what,
                               "the output ends after %" PRIu64 " frames, the golden log goes on", frames_out);
            }
        }
    }
    return (e->differences == 0u) ? 0 : 1;
}

void hs_replay_expect_close(hs_replay_expect_t *e)
{
    if (e->open) {
        tfm_hal_candump_close(&e->golden);
        e->open = 0;
    }
}

/* ---- real time ------------------------------------------------------------------------ */

#define LATE_BINS 10000u /* us */

static int rt_record(const hs_replay_config_t *cfg, tfm_hal_can_t *can, FILE *out, uint64_t start_ns,
                     uint64_t until_ns, hs_replay_stats_t *st, char *err, size_t errlen)
{
    for (;;) {
        const uint64_t now = tfm_hal_time_now_ns();
        if (now >= until_ns) {
            return 0;
        }
        tfm_can_frame_t f;
        const int rc = tfm_hal_can_recv_timeout(can, &f, until_ns - now);
        if (rc < 0) {
            set_err(err, errlen, "receive failed on %s (code %d)", tfm_hal_can_name(can), rc);
            return -1;
        }
        if (rc == 0) {
            continue;
        }
        st->frames_received++;
        if (out != NULL) {
            tfm_hal_candump_rec_t rec;
            out_rec(cfg, st->origin_ns + (tfm_hal_time_now_ns() - start_ns), &f, &rec);
            if (tfm_hal_candump_write(out, &rec) != 0) {
                set_err(err, errlen, "output write failed: %s", strerror(errno));
                return -1;
            }
            st->frames_out++;
        }
    }
}

int hs_replay_play_realtime(const hs_replay_config_t *cfg, const char *path, const char *can_name,
                            uint32_t linger_ms, FILE *out, hs_replay_stats_t *st, char *err, size_t errlen)
{
    memset(st, 0, sizeof *st);
    tfm_hal_can_config_t ccfg;
    memset(&ccfg, 0, sizeof ccfg);
    ccfg.queue_len = 4096u;
    tfm_hal_can_t *can = NULL;
    char cerr[300];
    if (tfm_hal_can_open(&can, can_name, &ccfg, cerr, sizeof cerr) != TFM_HAL_CAN_OK) {
        set_err(err, errlen, "cannot open CAN interface %s: %s", can_name, cerr);
        return -1;
    }
    log_in_t *in = calloc(1u, sizeof *in);
    uint32_t *late = calloc(LATE_BINS + 1u, sizeof *late);
    if (in == NULL || late == NULL) {
        free(in);
        free(late);
        tfm_hal_can_close(can);
        set_err(err, errlen, "out of memory");
        return -1;
    }
    in->cfg = cfg;
    in->rec = &in->recs[0];
    in->st = st;
    index_ids(in);
    in->realtime = 1;
    st->realtime = 1;
    if (tfm_hal_candump_open(&in->r, path) != 0) {
        set_err(err, errlen, "%s", in->r.err);
        free(in);
        free(late);
        tfm_hal_can_close(can);
        return -1;
    }
    int status = 0;
    const uint64_t start = tfm_hal_time_now_ns() + 20000000u; /* 20 ms lead */
    uint64_t deadline = start;
    uint64_t sent = 0u;
    int have;
    while ((have = fetch(in, err, errlen)) == 1) {
        const tfm_can_frame_t *f = &in->rec->frame;
        const hs_replay_frame_kind_t kind = classify_indexed(in, f);
        (void)classify_and_count(in);
        if (kind == HS_REPLAY_FRAME_ERROR) {
            continue; /* cannot be sent */
        }
        const uint64_t rel = (in->t_ns >= st->origin_ns) ? in->t_ns - st->origin_ns : 0u;
        const uint64_t d = start + rel;
        deadline = (d > deadline) ? d : deadline; /* backwards stamps: at once */
        /* record what arrives until shortly before the deadline, then sleep exactly */
        if (deadline > 300000u && rt_record(cfg, can, out, start, deadline - 300000u, st, err, errlen) != 0) {
            status = -1;
            break;
        }
        if (tfm_hal_time_sleep_until_ns(deadline) != 0) {
            set_err(err, errlen, "clock_nanosleep failed: %s", strerror(errno));
            status = -1;
            break;
        }
        int rc = tfm_hal_can_send(can, f);
        for (int retry = 0; rc == TFM_HAL_CAN_ERR_AGAIN && retry < 10; retry++) {
            (void)tfm_hal_time_sleep_until_ns(tfm_hal_time_now_ns() + 100000u);
            rc = tfm_hal_can_send(can, f);
        }
        const uint64_t now = tfm_hal_time_now_ns();
        const uint64_t late_us = (now - deadline) / 1000u;
        late[(late_us < LATE_BINS) ? late_us : LATE_BINS]++;
        if (now - deadline > st->late_max_ns) {
            st->late_max_ns = now - deadline;
        }
        if (rc != TFM_HAL_CAN_OK) {
            st->send_failures++;
        } else {
            sent++;
            st->delivered++;
        }
    }
    if (have < 0) {
        status = -1;
    }
    if (status == 0 && rt_record(cfg, can, out, start, deadline + (uint64_t)linger_ms * 1000000u, st, err, errlen) != 0) {
        status = -1;
    }
    /* p99 of the lateness */
    uint64_t n = 0u;
    for (uint32_t i = 0u; i <= LATE_BINS; i++) {
        n += late[i];
    }
    uint64_t acc = 0u;
    const uint64_t want = (n * 99u + 99u) / 100u;
    for (uint32_t i = 0u; i <= LATE_BINS && n > 0u; i++) {
        acc += late[i];
        if (acc >= want) {
            st->late_p99_ns = (uint64_t)i * 1000u;
            break;
        }
    }
    st->cycles = (deadline - start) / HS_REPLAY_CYCLE_NS;
    tfm_hal_candump_close(&in->r);
    free(in);
    free(late);
    tfm_hal_can_close(can);
    return status;
}

void hs_replay_print_summary(FILE *fp, const hs_replay_stats_t *st)
{
    const uint64_t refused = st->rx_result[TFM_CAN_RX_REJECT_DLC] + st->rx_result[TFM_CAN_RX_REJECT_CRC] +
                             st->rx_result[TFM_CAN_RX_REJECT_REPEATED] + st->rx_result[TFM_CAN_RX_REJECT_JUMP] +
                             st->rx_result[TFM_CAN_RX_REJECT_RANGE] + st->rx_result[TFM_CAN_RX_REJECT_RATE] +
                             st->rx_result[TFM_CAN_RX_REJECT_STALE];
    fprintf(fp,
            "replay: frames read %" PRIu64 ", bad lines %" PRIu64 ", backwards timestamps %" PRIu64
            ", gaps > 100 ms %" PRIu64 " (longest %.3f ms), unknown ids %" PRIu64 ", wrong lengths %" PRIu64
            ", filtered (RTR / CAN FD) %" PRIu64 ", not inputs %" PRIu64 ", error frames %" PRIu64 "; ",
            st->frames_read, st->bad_lines, st->backwards, st->gaps, (double)st->max_gap_ns / 1e6, st->unknown_ids,
            st->wrong_length, st->filtered, st->not_input, st->error_frames);
    if (st->realtime) {
        fprintf(fp, "sent %" PRIu64 " (failed %" PRIu64 "), lateness p99 %.3f ms max %.3f ms; frames received %" PRIu64
                    ", frames out %" PRIu64 "\n",
                st->delivered, st->send_failures, (double)st->late_p99_ns / 1e6, (double)st->late_max_ns / 1e6,
                st->frames_received, st->frames_out);
        return;
    }
    fprintf(fp,
            "delivered %" PRIu64 " (accepted %" PRIu64 ", sync %" PRIu64 ", refused %" PRIu64 ": dlc %" PRIu64
            " crc %" PRIu64 " repeated %" PRIu64 " jump %" PRIu64 " range %" PRIu64 " rate %" PRIu64
            " stale %" PRIu64 ", probation %" PRIu64 "); cycles %" PRIu64 ", frames out %" PRIu64 "\n",
            st->delivered, st->rx_result[TFM_CAN_RX_ACCEPTED], st->rx_result[TFM_CAN_RX_SYNC], refused,
            st->rx_result[TFM_CAN_RX_REJECT_DLC], st->rx_result[TFM_CAN_RX_REJECT_CRC],
            st->rx_result[TFM_CAN_RX_REJECT_REPEATED], st->rx_result[TFM_CAN_RX_REJECT_JUMP],
            st->rx_result[TFM_CAN_RX_REJECT_RANGE], st->rx_result[TFM_CAN_RX_REJECT_RATE],
            st->rx_result[TFM_CAN_RX_REJECT_STALE], st->rx_result[TFM_CAN_RX_PROBATION], st->cycles, st->frames_out);
}
