/**
 * @file tirefm_ecu_main.c
 * @brief tirefm_ecu: the tirefm ECU program on Linux. Runs the application
 *        logic (firmware/tfm_app.h) in a 1 kHz loop on a CAN interface:
 *        SocketCAN (--if vcan0) in real time, or the in-process virtual bus
 *        (--virtual) in virtual time, fed from a candump log.
 *
 * Each cycle k (1 ms) is one cycle of the ECU's cycle runner
 * (firmware/tfm_runner.h) on the bus and clock of this file:
 *   1. wait for deadline k on the CLOCK_MONOTONIC grid (clock_nanosleep
 *      TIMER_ABSTIME, hal/tfm_hal_time.h); deadlines that had already passed
 *      are skipped and counted as overruns (virtual mode: no waiting);
 *   2. drain the received frames (at most RX_PER_CYCLE; kernel filters pass
 *      only the six input ids) into tfm_app_receive (supervision);
 *   3. tfm_app_cycle: timeouts, inputs, estimator step, outputs due;
 *   4. send the outputs; the health frames carry the overrun count and the
 *      longest step time (real-time and --realtime only: plain virtual mode reports 0 so its
 *      output is a pure function of the input sequence).
 * The application's time is the cycle count k; --rx-log records every
 * received frame stamped with the cycle it was processed in, so
 * `tirefm_ecu --virtual --input RXLOG` reproduces a real-time run exactly
 * (tests/integration/).
 *
 * Security (docs/SECURITY.md): the calibration (--tables or the built-in
 * one) must be signed by the key of the key slot (or --cal-pubkey) unless
 * --cal-dev; SIGHUP or a change of --reload-file (checked every 100 cycles,
 * taken once it held for a check)
 * loads a new calibration into a standby buffer, firmware/tfm_recal.h checks
 * it one step per cycle after the cycle and hands it to the estimator's
 * atomic switch; --secoc on authenticates the inputs (can/tfm_can_secoc.h)
 * with the key of --secoc-key. Keys are read from files and never printed.
 *
 * Exit codes: see usage().
 */
#include <errno.h>
#include <inttypes.h>
#include <sched.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/mman.h>
#include <sys/stat.h>

#include "tfm_app.h"
#include "tfm_app_options.h"
#include "tfm_blob.h"
#include "tfm_blob_sig.h"
#include "tfm_can_secoc.h"
#include "tfm_can_msgs.h"
#include "tfm_can_rx.h"
#include "tfm_default_calibration.h"
#include "tfm_hal_can.h"
#include "tfm_hal_candump.h"
#include "tfm_hal_time.h"
#include "tfm_keyslot.h"
#include "tfm_recal.h"
#include "tfm_runner.h"
#include "tfm_xcp.h"

#define EXIT_OK 0
#define EXIT_RUNTIME 1
#define EXIT_USAGE 2
#define EXIT_CAN 3
#define EXIT_CALIBRATION 4
#define EXIT_FILE 5

#define PERIOD_NS 1000000u
#define RX_PER_CYCLE 64u
#define HIST_US 10000u /* histogram bins 0..9999 us, last bin = more */
#define VBUS_NAME "vbus:tirefm"

/* XCP address map of this program (docs/XCP.md): the ECU's objects live at
 * addresses the OS chooses, so the XCP slave maps them at fixed bases; the A2L
 * generator (tools/a2l/a2l_gen.py) reads these constants and the layout of
 * tfm_app_t from this program's ELF (DWARF). */
const uint32_t tfm_xcp_ecu_cal_base = 0x80000000u; /* calibration segment (both pages) */
const uint32_t tfm_xcp_ecu_app_base = 0x40000000u; /* tfm_app_t (measurement, read only) */
const uint32_t tfm_xcp_ecu_id_base = 0x7F000000u;  /* GET_ID text */
#define XCP_A2L_NAME "tirefm_ecu"

static volatile sig_atomic_t g_stop = 0;
static volatile sig_atomic_t g_reload = 0;

static void on_signal(int sig)
{
    g_stop = sig;
}

static void on_hup(int sig)
{
    (void)sig;
    g_reload = 1;
}

static void usage(FILE *fp)
{
    fprintf(fp,
"usage: tirefm_ecu (--if IFACE | --virtual) [options]\n"
"  Runs the tirefm application (estimated tire forces, limits, health on CAN,\n"
"  can/tirefm.dbc) in a 1 kHz loop. Diagnostics and a timing summary on stderr.\n"
"\n"
"  --if IFACE       SocketCAN interface, real time (CLOCK_MONOTONIC 1 ms grid,\n"
"                   SCHED_FIFO when permitted)\n"
"                     tirefm_ecu --if vcan0\n"
"  --virtual        in-process virtual bus, virtual time (no waiting); inputs from --input\n"
"                     tirefm_ecu --virtual --input drive.log --cycles 5000 --log out.log\n"
"  --tables BLOB    calibration blob (lut_gen tables ... DIR/<tire>.blob); default:\n"
"                   the built-in calibration (205/55R16, firmware/tfm_default_calibration.c)\n"
"                     tirefm_ecu --if vcan0 --tables build/lut/racing-slick/racing-slick.blob\n"
"  --model M        estimator model: dugoff (default), gim or table (the table model\n"
"                   needs the blob's mu-slip curve tables; the built-in one has them)\n"
"                     tirefm_ecu --if vcan0 --model gim\n"
"  --combine C      combined slip of the estimator: brush (default: adhesion force\n"
"                   along the stiffness-weighted slip, sliding force along the\n"
"                   sliding velocity), native (the model's own published form; the\n"
"                   table model: brush) or ellipse (pure-slip forces scaled onto the\n"
"                   friction ellipse, the form before issue 15)\n"
"                     tirefm_ecu --virtual --input split_mu.log --combine native --log out.log\n"
"  --cycles N       stop after N cycles (default: until SIGINT/SIGTERM; --virtual:\n"
"                   until the cycle after the last input frame)\n"
"                     tirefm_ecu --if vcan0 --cycles 10000\n"
"  --log FILE       write every frame sent as a candump log, stamped with the ECU\n"
"                   time (cycle x 1 ms since start)\n"
"                     tirefm_ecu --if vcan0 --log sent.log\n"
"  --time-base T    add T seconds to the stamps of --log / --rx-log: an epoch\n"
"                   second 0..4102444800, or 'now' (the wall clock at start, whole\n"
"                   seconds: can-utils log2asc / asc2log and Vector tools then\n"
"                   round-trip the logs exactly; default 0 = ECU time)\n"
"                     tirefm_ecu --if vcan0 --log sent.log --time-base now\n"
"  --rx-log FILE    write every frame received, stamped with the cycle it was\n"
"                   processed in (replay it exactly with --virtual --input FILE)\n"
"                     tirefm_ecu --if vcan0 --rx-log received.log\n"
"  --input LOG      (--virtual) candump log to feed: a frame stamped t is received\n"
"                   in cycle floor(t / 1 ms)\n"
"                     tirefm_ecu --virtual --input received.log --log replay.log\n"
"  --max-gap-s S    (--input) a gap of more than S seconds between frames, or a\n"
"                   first stamp later than S (without --rebase), is refused\n"
"                   (exit 5), never run cycle by cycle: 1..60 (default 10)\n"
"                     tirefm_ecu --virtual --input drive.log --max-gap-s 30\n"
"  --resync-gaps    (--input) instead of refusing a longer gap, resynchronise: the\n"
"                   frames after it are moved earlier so that the gap lasts S\n"
"                     tirefm_ecu --virtual --input drive.log --resync-gaps\n"
"  --log-limit-mb N stop the run (exit 1) when --log or --rx-log would grow past\n"
"                   N MiB: 1..65536 (default 1024)\n"
"                     tirefm_ecu --if vcan0 --log sent.log --log-limit-mb 64\n"
"  --rebase         (--input) shift the log so that its first frame is at cycle 0\n"
"                   (for logs recorded with wall-clock time stamps)\n"
"                     tirefm_ecu --virtual --input capture.log --rebase\n"
"  --realtime       (--virtual) pace the virtual run by the 1 ms real-time grid\n"
"                   (measures the loop's timing on a host without CAN)\n"
"                     tirefm_ecu --virtual --realtime --cycles 5000 --stats timing.json\n"
"  --stats FILE     write the run's figures as JSON (cycles, overruns, wake-up\n"
"                   latency and step time percentiles, frame counts)\n"
"                     tirefm_ecu --if vcan0 --cycles 5000 --stats timing.json\n"
"  --prio N         SCHED_FIFO priority 1..99 (default 50; 0: do not ask)\n"
"                     tirefm_ecu --if vcan0 --prio 80\n"
"  --quiet          only errors and the summary on stderr\n"
"  Security (docs/SECURITY.md; keys are read from files, never printed):\n"
"  --cal-dev        development mode: accept unsigned calibrations (CRC, structure and\n"
"                   physical ranges still checked); default: only calibrations signed by\n"
"                   the key slot's key (production)\n"
"                     tirefm_ecu --if vcan0 --cal-dev --tables build/lut/p205-55r16/p205-55r16.blob\n"
"  --cal-pubkey F   the calibration signer's Ed25519 public key, 64 hex digits\n"
"                   (default: the key slot's, keys/dev-calibration-ed25519.pub)\n"
"                     tirefm_ecu --if vcan0 --cal-pubkey /etc/tirefm/cal.pub\n"
"  --cal-min-version N  anti-rollback floor: older signed calibrations are refused\n"
"                   (1..4294967295, default the key slot's; raised by every accepted one)\n"
"                     tirefm_ecu --if vcan0 --cal-min-version 7\n"
"  --reload-file F  recalibrate the running ECU from F on SIGHUP and whenever F changes\n"
"                   (checked every 100 cycles, taken once it held for one check): checked\n"
"                   in the background, switched at a step boundary; a refused file\n"
"                   leaves the running calibration\n"
"                     tirefm_ecu --if vcan0 --reload-file /var/lib/tirefm/cal.blob\n"
"  --unloaded-radius M, --mu-max X, --slip-max X  physical bounds of the tables\n"
"                   (defaults 0.6 m, 2, 0.5; 0.1..2 m, 0.5..4, 0.1..1)\n"
"                     tirefm_ecu --if vcan0 --tables racing-slick.blob --mu-max 2.5\n"
"  --secoc on|off   authenticated inputs (AES-128-CMAC, can/tfm_can_secoc.h; default off)\n"
"  --secoc-key F    the ECU's SecOC key, 32 hex digits (needed with --secoc on)\n"
"                     tirefm_ecu --if vcan0 --secoc on --secoc-key /etc/tirefm/secoc.key\n"
"  --secoc-trip-file F  the persisted freshness trip floor: read at start, rewritten\n"
"                   when the sender's trip advances (refuses a replayed older sync)\n"
"  XCP on CAN: a measurement and calibration slave answers on 0x%03X / 0x%03X\n"
"                   (A2L: build/a2l/" XCP_A2L_NAME ".a2l; docs/XCP.md)\n"
"  --help           this text\n"
"\n"
"exit status: 0 normal end (--cycles reached, end of input, SIGINT/SIGTERM);\n"
"  1 runtime failure (clock, log write or close); 2 usage error; 3 CAN interface cannot be\n"
"  opened (no such interface, no SocketCAN in the kernel, permission);\n"
"  4 calibration refused (unreadable file, invalid blob, unsigned or badly signed,\n"
"  older version, values outside their physical range, table set the estimator\n"
"  cannot use), or a key file unreadable / malformed; 5 file error: input log unreadable or malformed\n"
"  (file:line), --log / --rx-log cannot be created.\n", (unsigned)TFM_CAN_XCP_CMD_ID, (unsigned)TFM_CAN_XCP_RES_ID);
}

typedef struct {
    const char *iface;
    int virtual_bus;
    const char *tables;
    int model;            /* tfm_est_model_t */
    int combine;          /* tfm_est_combine_t */
    uint64_t cycles;      /* 0 = unlimited */
    int cycles_given;
    const char *log;
    const char *rx_log;
    const char *input;
    int rebase;
    uint64_t max_gap_ns;  /* --max-gap-s */
    int resync_gaps;
    uint64_t log_limit;   /* bytes */
    uint64_t time_base;   /* --time-base, s */
    int realtime;         /* --virtual paced by the 1 ms real-time grid */
    const char *stats;
    int prio;
    int quiet;
    int cal_dev;
    const char *cal_pubkey;
    uint32_t cal_min_version; /* 0: the key slot's */
    const char *reload_file;
    int32_t unloaded_radius_q16, mu_max_q16, slip_max_q16;
    int secoc;
    const char *secoc_key;
    const char *secoc_trip_file;
} options_t;

typedef struct {
    uint64_t cycle;
    tfm_can_frame_t frame;
} input_t;

typedef struct {
    uint32_t hist[HIST_US + 1u];
    uint64_t n;
    uint64_t max;
    uint64_t sum;
} hist_t;

static void hist_add(hist_t *h, uint64_t us)
{
    h->hist[(us < HIST_US) ? us : HIST_US]++;
    h->n++;
    h->sum += us;
    h->max = (us > h->max) ? us : h->max;
}

static uint64_t hist_pct(const hist_t *h, uint32_t permille)
{
    if (h->n == 0u) {
        return 0u;
    }
    const uint64_t want = (h->n * permille + 999u) / 1000u;
    uint64_t acc = 0u;
    for (uint32_t i = 0u; i <= HIST_US; i++) {
        acc += h->hist[i];
        if (acc >= want) {
            return (i < HIST_US) ? i : h->max;
        }
    }
    return h->max;
}

static int parse_u64(const char *s, uint64_t *out)
{
    char *end = NULL;
    errno = 0;
    if (s == NULL || *s == '\0' || *s == '-') {
        return -1;
    }
    unsigned long long v = strtoull(s, &end, 10);
    if (errno != 0 || *end != '\0') {
        return -1;
    }
    *out = (uint64_t)v;
    return 0;
}

static int parse_args(int argc, char **argv, options_t *o)
{
    memset(o, 0, sizeof *o);
    o->prio = 50;
    o->max_gap_ns = 10000000000ull;
    o->log_limit = 1024ull << 20;
    o->model = (int)TFM_EST_MODEL_DUGOFF;
    o->combine = (int)TFM_EST_COMBINE_BRUSH;
    o->unloaded_radius_q16 = TFM_BLOB_UNLOADED_RADIUS_DEFAULT_Q16;
    o->mu_max_q16 = TFM_BLOB_MU_MAX_DEFAULT_Q16;
    o->slip_max_q16 = TFM_BLOB_SLIP_MAX_DEFAULT_Q16;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = (i + 1 < argc) ? argv[i + 1] : NULL;
#define NEED_VALUE()                                                         \
    do {                                                                     \
        if (v == NULL) {                                                     \
            fprintf(stderr, "tirefm_ecu: %s needs a value (see --help)\n", a); \
            return -1;                                                       \
        }                                                                    \
        i++;                                                                 \
    } while (0)
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            exit(EXIT_OK);
        } else if (strcmp(a, "--if") == 0) {
            NEED_VALUE();
            o->iface = v;
        } else if (strcmp(a, "--virtual") == 0) {
            o->virtual_bus = 1;
        } else if (strcmp(a, "--tables") == 0) {
            NEED_VALUE();
            o->tables = v;
        } else if (strcmp(a, "--model") == 0 || strcmp(a, "--combine") == 0) {
            NEED_VALUE();
            char msg[160];
            if (tfm_app_opt_parse(a, v, &o->model, &o->combine, msg, sizeof msg) != 0) {
                fprintf(stderr, "tirefm_ecu: %s\n", msg);
                return -1;
            }
        } else if (strcmp(a, "--cycles") == 0) {
            NEED_VALUE();
            if (parse_u64(v, &o->cycles) != 0 || o->cycles == 0u) {
                fprintf(stderr, "tirefm_ecu: --cycles wants a positive integer, got '%s'\n", v);
                return -1;
            }
            o->cycles_given = 1;
        } else if (strcmp(a, "--log") == 0) {
            NEED_VALUE();
            o->log = v;
        } else if (strcmp(a, "--rx-log") == 0) {
            NEED_VALUE();
            o->rx_log = v;
        } else if (strcmp(a, "--input") == 0) {
            NEED_VALUE();
            o->input = v;
        } else if (strcmp(a, "--rebase") == 0) {
            o->rebase = 1;
        } else if (strcmp(a, "--time-base") == 0) {
            NEED_VALUE();
            if (strcmp(v, "now") == 0) {
                o->time_base = (uint64_t)time(NULL);
            } else if (parse_u64(v, &o->time_base) != 0 || o->time_base > 4102444800u) {
                fprintf(stderr, "tirefm_ecu: --time-base wants 0..4102444800 or now, got '%s'\n", v);
                return -1;
            }
        } else if (strcmp(a, "--resync-gaps") == 0) {
            o->resync_gaps = 1;
        } else if (strcmp(a, "--max-gap-s") == 0 || strcmp(a, "--log-limit-mb") == 0) {
            NEED_VALUE();
            const int gap = strcmp(a, "--max-gap-s") == 0;
            uint64_t n = 0u;
            if (parse_u64(v, &n) != 0 || n < 1u || n > (gap ? 60u : 65536u)) {
                fprintf(stderr, "tirefm_ecu: %s wants 1..%u, got '%s'\n", a, gap ? 60u : 65536u, v);
                return -1;
            }
            if (gap) {
                o->max_gap_ns = n * 1000000000ull;
            } else {
                o->log_limit = n << 20;
            }
        } else if (strcmp(a, "--realtime") == 0) {
            o->realtime = 1;
        } else if (strcmp(a, "--stats") == 0) {
            NEED_VALUE();
            o->stats = v;
        } else if (strcmp(a, "--prio") == 0) {
            NEED_VALUE();
            uint64_t p = 0u;
            if (parse_u64(v, &p) != 0 || p > 99u) {
                fprintf(stderr, "tirefm_ecu: --prio wants 0..99, got '%s'\n", v);
                return -1;
            }
            o->prio = (int)p;
        } else if (strcmp(a, "--quiet") == 0) {
            o->quiet = 1;
        } else if (strcmp(a, "--cal-dev") == 0) {
            o->cal_dev = 1;
        } else if (strcmp(a, "--cal-pubkey") == 0) {
            NEED_VALUE();
            o->cal_pubkey = v;
        } else if (strcmp(a, "--cal-min-version") == 0) {
            NEED_VALUE();
            uint64_t n = 0u;
            if (parse_u64(v, &n) != 0 || n < 1u || n > UINT32_MAX) {
                fprintf(stderr, "tirefm_ecu: --cal-min-version wants 1..4294967295, got '%s'\n", v);
                return -1;
            }
            o->cal_min_version = (uint32_t)n;
        } else if (strcmp(a, "--reload-file") == 0) {
            NEED_VALUE();
            o->reload_file = v;
        } else if (strcmp(a, "--unloaded-radius") == 0 || strcmp(a, "--mu-max") == 0 || strcmp(a, "--slip-max") == 0) {
            NEED_VALUE();
            const int which = (a[2] == 'u') ? 0 : ((a[2] == 'm') ? 1 : 2);
            static const double lo[3] = {0.1, 0.5, 0.1}, hi[3] = {2.0, 4.0, 1.0};
            char *end = NULL;
            errno = 0;
            const double d = strtod(v, &end);
            if (end == v || *end != '\0' || errno != 0 || !(d >= lo[which] && d <= hi[which])) {
                fprintf(stderr, "tirefm_ecu: %s wants %g..%g, got '%s'\n", a, lo[which], hi[which], v);
                return -1;
            }
            const int32_t q = (int32_t)(d * 65536.0 + 0.5);
            if (which == 0) {
                o->unloaded_radius_q16 = q;
            } else if (which == 1) {
                o->mu_max_q16 = q;
            } else {
                o->slip_max_q16 = q;
            }
        } else if (strcmp(a, "--secoc") == 0) {
            NEED_VALUE();
            if (strcmp(v, "on") != 0 && strcmp(v, "off") != 0) {
                fprintf(stderr, "tirefm_ecu: --secoc wants on or off, got '%s'\n", v);
                return -1;
            }
            o->secoc = (strcmp(v, "on") == 0);
        } else if (strcmp(a, "--secoc-key") == 0) {
            NEED_VALUE();
            o->secoc_key = v;
        } else if (strcmp(a, "--secoc-trip-file") == 0) {
            NEED_VALUE();
            o->secoc_trip_file = v;
        } else {
            fprintf(stderr, "tirefm_ecu: unknown option '%s' (see --help)\n", a);
            return -1;
        }
#undef NEED_VALUE
    }
    if ((o->iface != NULL) == (o->virtual_bus != 0)) {
        fprintf(stderr, "tirefm_ecu: give exactly one of --if IFACE or --virtual (see --help)\n");
        return -1;
    }
    if (o->input != NULL && !o->virtual_bus) {
        fprintf(stderr, "tirefm_ecu: --input needs --virtual (on a real interface, play the log with canplayer)\n");
        return -1;
    }
    if (o->realtime && !o->virtual_bus) {
        fprintf(stderr, "tirefm_ecu: --realtime is for --virtual (--if always runs in real time)\n");
        return -1;
    }
    if (o->rebase && o->input == NULL) {
        fprintf(stderr, "tirefm_ecu: --rebase needs --input\n");
        return -1;
    }
    if (o->secoc && o->secoc_key == NULL && !tfm_keyslot_has_secoc_key(&tfm_keyslot)) {
        fprintf(stderr, "tirefm_ecu: --secoc on needs --secoc-key FILE (the key slot holds no SecOC key)\n");
        return -1;
    }
    if (o->virtual_bus && o->input == NULL && !o->cycles_given) {
        fprintf(stderr, "tirefm_ecu: --virtual needs --input LOG or --cycles N (nothing would end the run)\n");
        return -1;
    }
    return 0;
}

/* ---- keys and calibration (docs/SECURITY.md) ----------------------------------------- */

/* n bytes from a file of 2n hex digits (then optional white space). The key
 * is never printed: errors name the file and what is wrong only. */
static int read_hex_key(const char *path, uint8_t *out, size_t n, const char *what)
{
    FILE *fp = fopen(path, "rb");
    if (fp == NULL) {
        fprintf(stderr, "tirefm_ecu: %s %s: cannot open: %s\n", what, path, strerror(errno));
        return -1;
    }
    char text[160];
    const size_t len = fread(text, 1u, sizeof text - 1u, fp);
    fclose(fp);
    text[len] = '\0';
    size_t k = 0u;
    int bad = 0;
    for (size_t i = 0u; i < len && !bad; i++) {
        const char c = text[i];
        int v = -1;
        if (c >= '0' && c <= '9') {
            v = c - '0';
        } else if (c >= 'a' && c <= 'f') {
            v = c - 'a' + 10;
        } else if (c >= 'A' && c <= 'F') {
            v = c - 'A' + 10;
        } else if (c == '\n' || c == '\r' || c == ' ' || c == '\t') {
            bad = (k != 2u * n); /* white space only after the digits */
            break;
        } else {
            bad = 1;
        }
        if (v >= 0 && k < 2u * n) {
            out[k / 2u] = (uint8_t)((k % 2u == 0u) ? (v << 4) : (out[k / 2u] | v));
            k++;
        } else if (v >= 0) {
            bad = 1; /* too many digits */
        }
    }
    if (bad || k != 2u * n) {
        memset(out, 0, n);
        fprintf(stderr, "tirefm_ecu: %s %s:1: not %u hex digits\n", what, path, (unsigned)(2u * n));
        return -1;
    }
    return 0;
}

/* the whole file into a malloc'ed buffer (aligned for uint32_t) */
static uint8_t *read_blob_file(const char *path, uint32_t *size, const char *what)
{
    FILE *fp = fopen(path, "rb");
    if (fp == NULL) {
        fprintf(stderr, "tirefm_ecu: %s %s: cannot open: %s\n", what, path, strerror(errno));
        return NULL;
    }
    if (fseek(fp, 0, SEEK_END) != 0) {
        fprintf(stderr, "tirefm_ecu: %s %s: cannot seek: %s\n", what, path, strerror(errno));
        fclose(fp);
        return NULL;
    }
    long len = ftell(fp);
    if (len < 0 || len > 64L * 1024L * 1024L) {
        fprintf(stderr, "tirefm_ecu: %s %s: bad size %ld (a blob is < 64 MiB)\n", what, path, len);
        fclose(fp);
        return NULL;
    }
    rewind(fp);
    uint8_t *buf = malloc((size_t)len + 4u); /* malloc: aligned for uint32_t */
    if (buf == NULL) {
        fprintf(stderr, "tirefm_ecu: %s %s: out of memory\n", what, path);
        fclose(fp);
        return NULL;
    }
    if (fread(buf, 1u, (size_t)len, fp) != (size_t)len) {
        fprintf(stderr, "tirefm_ecu: %s %s: read error\n", what, path);
        fclose(fp);
        free(buf);
        return NULL;
    }
    fclose(fp);
    *size = (uint32_t)len;
    return buf;
}

/* why a check refused, in words: the validator's status, or the table and grid point */
static void print_refusal(const char *what, const tfm_cal_result_t *r)
{
    if (r->status == TFM_CAL_BLOB) {
        fprintf(stderr, "tirefm_ecu: %s: not a valid calibration blob: %s (%u bytes)\n", what,
                tfm_blob_status_name(r->blob_status), (unsigned)r->blob_size);
    } else if (r->status == TFM_CAL_RANGE) {
        const tfm_blob_range_detail_t *d = &r->range;
        fprintf(stderr,
                "tirefm_ecu: %s: calibration refused: table %s (%u) at grid point [%u, %u, %u]: %.5f is %s its "
                "physical bound %.5f\n",
                what, tfm_blob_table_name(d->table_id), (unsigned)d->table_id, (unsigned)d->index[0],
                (unsigned)d->index[1], (unsigned)d->index[2], d->value_q16 / 65536.0,
                d->above ? "above" : "at or below", d->limit_q16 / 65536.0);
    } else {
        fprintf(stderr, "tirefm_ecu: %s: calibration refused: %s%s\n", what, tfm_cal_status_name(r->status),
                (r->status == TFM_CAL_ROLLBACK) ? " (its version is below the anti-rollback floor)" :
                (r->status == TFM_CAL_UNSIGNED) ? " (sign it: lut_gen sign; or run with --cal-dev)" : "");
    }
}

static uint8_t g_cal_pubkey[32];

static void make_policy(const options_t *o, tfm_cal_policy_t *p)
{
    memset(p, 0, sizeof *p);
    p->public_key = g_cal_pubkey;
    p->min_version = (o->cal_min_version != 0u) ? o->cal_min_version : tfm_keyslot.cal_min_version;
    p->allow_unsigned = o->cal_dev ? 1u : 0u;
    p->limits.unloaded_radius_q16 = o->unloaded_radius_q16;
    p->limits.mu_max_q16 = o->mu_max_q16;
    p->limits.slip_max_q16 = o->slip_max_q16;
}

static uint8_t *g_blob_buf;

static int load_calibration(const options_t *o, const tfm_cal_policy_t *policy, tfm_blob_t *blob,
                            tfm_cal_result_t *res)
{
    const uint8_t *buf = tfm_default_calibration;
    uint32_t size = tfm_default_calibration_size;
    const uint8_t *trailer = (TFM_DEFAULT_CALIBRATION_SIGNED != 0) ? tfm_default_calibration_trailer : NULL;
    const char *what = "built-in calibration";
    if (o->tables != NULL) {
        what = o->tables;
        g_blob_buf = read_blob_file(o->tables, &size, "--tables");
        if (g_blob_buf == NULL) {
            return -1;
        }
        buf = g_blob_buf;
        trailer = NULL;
    }
    if (tfm_cal_check_detached(buf, size, trailer, policy, blob, res) != TFM_CAL_OK) {
        print_refusal(what, res);
        return -1;
    }
    if (!o->quiet) {
        fprintf(stderr, "tirefm_ecu: calibration %s: tire %s, %u tables, %u bytes, CRC-32 0x%08X, %s\n", what,
                blob->tire_id, (unsigned)blob->table_count, (unsigned)blob->size, (unsigned)blob->crc,
                res->is_signed ? "signed" : "unsigned (development mode)");
        if (res->is_signed) {
            fprintf(stderr, "tirefm_ecu: calibration version %u (anti-rollback floor %u)\n",
                    (unsigned)res->cal_version, (unsigned)policy->min_version);
        }
    }
    return 0;
}

/* ---- recalibration of the running ECU (--reload-file, SIGHUP) ------------------------- */

typedef struct {
    uint8_t *buf[2];       /* the running calibration's buffer and the standby one (NULL: not loaded) */
    int running;           /* index of the running one in buf, -1: the boot calibration */
    int pending;           /* index being checked, -1: none */
    struct stat last;      /* --reload-file's version last taken (read for a check, or at start) */
    int have_last;
    struct stat seen;      /* ... and at the last poll (a change is taken once it held for a poll) */
    int have_seen;
    int deferred;          /* a trigger while a reload was being checked: reload when it is done */
} reload_t;

static void reload_start(const options_t *o, reload_t *rl, tfm_recal_t *recal)
{
    if (rl->pending >= 0 || recal->busy != 0u) {
        rl->deferred = 1; /* after the one being checked */
        return;
    }
    struct stat st;
    if (stat(o->reload_file, &st) == 0) { /* this change is taken: the poll does not fire again for it */
        rl->last = st;
        rl->have_last = 1;
    }
    const int standby = (rl->running == 0) ? 1 : 0;
    uint32_t size = 0u;
    uint8_t *b = read_blob_file(o->reload_file, &size, "reload");
    if (b == NULL) {
        return; /* the running calibration stays */
    }
    free(rl->buf[standby]);
    rl->buf[standby] = b;
    rl->pending = standby;
    (void)tfm_recal_request(recal, b, size);
    if (!o->quiet) {
        fprintf(stderr, "tirefm_ecu: reload %s: %u bytes, checking\n", o->reload_file, (unsigned)size);
    }
}

/* 1 if two looks at the file are the same version (mtime, size, inode) */
static int same_file(const struct stat *a, const struct stat *b)
{
    return a->st_mtim.tv_sec == b->st_mtim.tv_sec && a->st_mtim.tv_nsec == b->st_mtim.tv_nsec &&
           a->st_size == b->st_size && a->st_ino == b->st_ino;
}

/* 1 if st differs from the file version rl last took (or none was taken) */
static int file_changed(const reload_t *rl, const struct stat *st)
{
    return !rl->have_last || !same_file(&rl->last, st);
}

/* after each cycle: the trigger (SIGHUP, or the file changed and then held
 * for a poll: every 100 cycles), then one step of the check or the
 * hand-over.  A trigger that
 * came while a check was running is taken after it only if the file has
 * changed since that check read it: the poll and a SIGHUP for one change
 * (a `cp` then `kill -HUP`) are one request, checked and counted once. */
static void reload_poll(const options_t *o, reload_t *rl, tfm_recal_t *recal, tfm_app_t *app, uint64_t cycle)
{
    if (o->reload_file != NULL) {
        int go = (g_reload != 0);
        g_reload = 0;
        if (rl->deferred && rl->pending < 0 && recal->busy == 0u) {
            struct stat st;
            rl->deferred = 0;
            go |= (stat(o->reload_file, &st) != 0) || file_changed(rl, &st);
        }
        if ((cycle % 100u) == 0u) {
            struct stat st;
            if (stat(o->reload_file, &st) == 0) {
                /* a change is taken once it held for a whole poll period: a
                 * file still being written (a cp in progress) is not read */
                const int stable = rl->have_seen && same_file(&rl->seen, &st);
                rl->seen = st;
                rl->have_seen = 1;
                if (!rl->have_last) {
                    rl->last = st; /* the version at start */
                    rl->have_last = 1;
                } else if (stable && file_changed(rl, &st)) {
                    go = 1;
                } else {
                    /* unchanged, or changing */
                }
            }
        }
        if (go) {
            reload_start(o, rl, recal);
        }
    }
    if (tfm_recal_background(recal, app) != 0u) {
        const int idx = rl->pending;
        rl->pending = -1;
        if (recal->last.status == TFM_CAL_OK && recal->est_status == TFM_EST_OK) {
            rl->running = idx;
            if (!o->quiet) {
                fprintf(stderr, "tirefm_ecu: cycle %" PRIu64 ": reload %s accepted: tire %s, CRC-32 0x%08X, %s %u; "
                        "the estimator switches at its next step\n", cycle, o->reload_file, recal->blob.tire_id,
                        (unsigned)recal->blob.crc, recal->last.is_signed ? "signed, version" : "unsigned, version",
                        (unsigned)recal->last.cal_version);
            }
        } else {
            char what[600];
            snprintf(what, sizeof what, "cycle %" PRIu64 ": reload %s", cycle, o->reload_file);
            if (recal->last.status != TFM_CAL_OK) {
                print_refusal(what, &recal->last);
            } else {
                fprintf(stderr, "tirefm_ecu: %s: the estimator refuses the calibration: %s\n", what,
                        tfm_est_status_name(recal->est_status));
            }
            fprintf(stderr, "tirefm_ecu: %s: the running calibration stays\n", what);
            if (idx >= 0) {
                free(rl->buf[idx]);
                rl->buf[idx] = NULL;
            }
        }
    }
}

/* ---- SecOC freshness trip floor (--secoc-trip-file) ------------------------------------- */

static uint32_t read_trip_floor(const char *path)
{
    unsigned long v = 0u;
    FILE *fp = (path != NULL) ? fopen(path, "r") : NULL;
    if (fp != NULL) {
        if (fscanf(fp, "%lu", &v) != 1 || v > 0xFFFFu) {
            v = 0u;
        }
        fclose(fp);
    }
    return (uint32_t)v;
}

static void write_trip_floor(const char *path, uint32_t trip)
{
    char tmp[1100];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *fp = fopen(tmp, "w");
    if (fp == NULL || fprintf(fp, "%u\n", (unsigned)trip) < 0 || fclose(fp) != 0 || rename(tmp, path) != 0) {
        fprintf(stderr, "tirefm_ecu: --secoc-trip-file %s: cannot write\n", path);
    }
}

/* ---- input log (virtual mode) ----------------------------------------------------- */

static input_t *g_inputs;
static size_t g_n_inputs;

static int load_input(const options_t *o)
{
    tfm_hal_candump_reader_t r;
    if (tfm_hal_candump_open(&r, o->input) != 0) {
        fprintf(stderr, "tirefm_ecu: --input: %s\n", r.err);
        return -1;
    }
    size_t cap = 0u;
    uint64_t base_ns = 0u;
    uint64_t prev_ns = 0u;
    uint64_t shift_ns = 0u; /* --resync-gaps: time removed so far */
    tfm_hal_candump_rec_t rec;
    int rc;
    while ((rc = tfm_hal_candump_next(&r, &rec)) == 1) {
        const uint64_t t_ns = rec.sec * 1000000000u + rec.nsec;
        if (g_n_inputs == 0u && o->rebase) {
            base_ns = t_ns;
        }
        if (g_n_inputs > 0u && (t_ns - shift_ns) < prev_ns) {
            fprintf(stderr, "tirefm_ecu: %s:%lu: time stamp goes backwards\n", o->input, r.line);
            tfm_hal_candump_close(&r);
            return -1;
        }
        if (t_ns < base_ns) {
            fprintf(stderr, "tirefm_ecu: %s:%lu: time stamp before the first frame\n", o->input, r.line);
            tfm_hal_candump_close(&r);
            return -1;
        }
        /* a clock jump is refused (or resynchronised), never run cycle by cycle */
        const uint64_t ref_ns = (g_n_inputs > 0u) ? prev_ns : base_ns;
        if ((t_ns - shift_ns) - ref_ns > o->max_gap_ns) {
            if (!o->resync_gaps || g_n_inputs == 0u) {
                fprintf(stderr, "tirefm_ecu: %s:%lu: %s of %.3f s is longer than the limit of %.0f s (%s)\n",
                        o->input, r.line, (g_n_inputs > 0u) ? "gap" : "first time stamp",
                        (double)((t_ns - shift_ns) - ref_ns) / 1e9, (double)o->max_gap_ns / 1e9,
                        (g_n_inputs > 0u) ? "a clock jump? --max-gap-s, --resync-gaps"
                                          : "wall-clock stamps? --rebase");
                tfm_hal_candump_close(&r);
                return -1;
            }
            shift_ns += ((t_ns - shift_ns) - ref_ns) - o->max_gap_ns;
            fprintf(stderr, "tirefm_ecu: %s:%lu: gap resynchronised to %.0f s\n", o->input, r.line,
                    (double)o->max_gap_ns / 1e9);
        }
        prev_ns = t_ns - shift_ns;
        if (g_n_inputs == cap) {
            cap = (cap == 0u) ? 4096u : 2u * cap;
            input_t *n = realloc(g_inputs, cap * sizeof *n);
            if (n == NULL) {
                fprintf(stderr, "tirefm_ecu: --input %s: out of memory\n", o->input);
                tfm_hal_candump_close(&r);
                return -1;
            }
            g_inputs = n;
        }
        g_inputs[g_n_inputs].cycle = ((t_ns - shift_ns) - base_ns) / PERIOD_NS;
        g_inputs[g_n_inputs].frame = rec.frame;
        g_n_inputs++;
    }
    if (rc < 0) {
        fprintf(stderr, "tirefm_ecu: --input: %s\n", r.err);
        tfm_hal_candump_close(&r);
        return -1;
    }
    tfm_hal_candump_close(&r);
    if (!o->quiet) {
        fprintf(stderr, "tirefm_ecu: input %s: %zu frames, cycles 0..%" PRIu64 "\n", o->input, g_n_inputs,
                (g_n_inputs > 0u) ? g_inputs[g_n_inputs - 1u].cycle : 0u);
    }
    return 0;
}

/* ---- logs ------------------------------------------------------------------------ */

static uint64_t g_log_limit = 1024ull << 20; /* --log-limit-mb */
static uint64_t g_time_base;                  /* --time-base, s */

static int log_frame(FILE *fp, const char *path, const char *iface, uint64_t cycle, const tfm_can_frame_t *f)
{
    const long pos = ftell(fp);
    if (pos >= 0 && (uint64_t)pos + TFM_HAL_CANDUMP_LINE_MAX > g_log_limit) {
        fprintf(stderr, "tirefm_ecu: %s: log size limit of %" PRIu64 " MiB reached (--log-limit-mb)\n", path,
                g_log_limit >> 20);
        return -1;
    }
    tfm_hal_candump_rec_t rec;
    memset(&rec, 0, sizeof rec);
    rec.sec = g_time_base + cycle / 1000u;
    rec.nsec = (uint32_t)(cycle % 1000u) * PERIOD_NS;
    rec.frac_digits = 6u;
    snprintf(rec.iface, sizeof rec.iface, "%s", iface);
    rec.frame = *f;
    if (tfm_hal_candump_write(fp, &rec) != 0) {
        fprintf(stderr, "tirefm_ecu: %s: write failed: %s\n", path, strerror(errno));
        return -1;
    }
    return 0;
}

static FILE *open_log(const char *path)
{
    FILE *fp = fopen(path, "w");
    if (fp == NULL) {
        fprintf(stderr, "tirefm_ecu: cannot create %s: %s\n", path, strerror(errno));
    }
    return fp;
}

/* ---- scheduling ----------------------------------------------------------------------- */

static void set_realtime(const options_t *o, char *desc, size_t desclen)
{
    if (o->prio == 0) {
        snprintf(desc, desclen, "SCHED_OTHER (--prio 0)");
        return;
    }
    struct sched_param sp;
    memset(&sp, 0, sizeof sp);
    sp.sched_priority = o->prio;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
        snprintf(desc, desclen, "SCHED_OTHER: SCHED_FIFO priority %d not permitted (%s); timing is best effort",
                 o->prio, strerror(errno));
        return;
    }
    const char *lock = (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) ? "memory locked" : "mlockall failed";
    snprintf(desc, desclen, "SCHED_FIFO priority %d, %s", o->prio, lock);
}

/* ---- main loop ------------------------------------------------------------------------- */

typedef struct {
    uint64_t cycles;
    uint64_t overruns;
    uint64_t rx_frames;
    uint64_t rx_result[TFM_CAN_RX_RESULT_COUNT];
    uint64_t rx_errors;     /* receive calls that failed */
    uint64_t error_frames;  /* CAN error frames reported by the controller */
    uint64_t rx_limited;    /* cycles that hit RX_PER_CYCLE */
    uint64_t tx_frames;
    uint64_t tx_failed;
    uint64_t link_downs;
    uint64_t elapsed_ns;
    hist_t latency;         /* wake-up - deadline, us */
    hist_t step;            /* drain + step + send, us */
} run_stats_t;

static run_stats_t g_st;

/* ---- the cycle runner's bus and clock (firmware/tfm_runner.h) ------------------------ */

typedef struct {
    const options_t *o;
    tfm_hal_can_t *can;          /* the ECU's endpoint */
    tfm_hal_can_t *player;       /* --virtual: the endpoint the input log is played from */
    const char *bus_name;
    const char *log_iface;
    FILE *tx_log;
    FILE *rx_log;
    int status;                  /* EXIT_RUNTIME after a log write failure */
    uint64_t cycle;              /* the cycle being received */
    size_t next_input;           /* --virtual: next frame of the input log */
    uint64_t fed;                /* --virtual: the inputs of cycles < fed are on the bus */
    tfm_can_frame_t rx;          /* received, not yet taken when rx_pending */
    int rx_pending;
    int link_down;
    uint64_t down_failures;
    tfm_hal_periodic_t timer;
    uint64_t wake;               /* the cycle's wake-up time */
} ecu_io_t;

/* --virtual: the player endpoint puts the input frames of cycles <= cycle on the bus */
static void play_inputs(ecu_io_t *io, uint64_t cycle)
{
    while (io->next_input < g_n_inputs && g_inputs[io->next_input].cycle <= cycle) {
        if (tfm_hal_can_send(io->player, &g_inputs[io->next_input].frame) != TFM_HAL_CAN_OK) {
            g_st.rx_errors++;
        }
        io->next_input++;
    }
    io->fed = cycle + 1u;
}

static int32_t ecu_peek(void *ctx, uint64_t cycle, uint64_t *due)
{
    ecu_io_t *io = ctx;
    io->cycle = cycle;
    *due = cycle; /* a live bus: what is there belongs to this cycle */
    if (io->player != NULL && cycle >= io->fed) {
        play_inputs(io, cycle);
    }
    if (io->rx_pending) {
        return TFM_RUNNER_RX_FRAME;
    }
    const int r = tfm_hal_can_recv(io->can, &io->rx);
    if (r == 0) {
        return TFM_RUNNER_RX_NONE;
    }
    if (r < 0) {
        const int e = errno;
        g_st.rx_errors++;
        if (!io->link_down) {
            fprintf(stderr, "tirefm_ecu: cycle %" PRIu64 ": %s: receive error: %s\n", cycle, io->bus_name,
                    (e != 0) ? strerror(e) : "I/O error");
        }
        return TFM_RUNNER_RX_ERROR;
    }
    io->rx_pending = 1;
    return TFM_RUNNER_RX_FRAME;
}

static int32_t ecu_take(void *ctx, const tfm_can_frame_t **frame)
{
    ecu_io_t *io = ctx;
    io->rx_pending = 0;
    const tfm_can_frame_t *f = &io->rx;
    if ((f->flags & TFM_CAN_FLAG_ERR) != 0u) {
        g_st.error_frames++;
        if (g_st.error_frames <= 10u || (g_st.error_frames % 1000u) == 0u) { /* bounded log */
            fprintf(stderr, "tirefm_ecu: cycle %" PRIu64 ": %s: error frame %" PRIu64 ", class 0x%03X\n",
                    io->cycle, io->bus_name, g_st.error_frames, (unsigned)f->id);
        }
        return TFM_RUNNER_RX_SKIP;
    }
    g_st.rx_frames++;
    if (io->rx_log != NULL && log_frame(io->rx_log, io->o->rx_log, io->log_iface, io->cycle, f) != 0) {
        io->status = EXIT_RUNTIME;
        g_stop = 1;
    }
    *frame = f;
    return TFM_RUNNER_RX_FRAME;
}

static int32_t ecu_emit(void *ctx, uint64_t cycle, const tfm_can_frame_t *tx, uint32_t n)
{
    ecu_io_t *io = ctx;
    for (uint32_t k = 0u; k < n; k++) {
        errno = 0;
        const int r = tfm_hal_can_send(io->can, &tx[k]);
        if (r == TFM_HAL_CAN_OK) {
            g_st.tx_frames++;
            if (io->link_down) {
                fprintf(stderr, "tirefm_ecu: cycle %" PRIu64 ": %s: sending again (link back up after %" PRIu64
                        " failed sends)\n", cycle, io->bus_name, io->down_failures);
                io->link_down = 0;
            }
            if (io->tx_log != NULL && log_frame(io->tx_log, io->o->log, io->log_iface, cycle, &tx[k]) != 0) {
                io->status = EXIT_RUNTIME;
                g_stop = 1;
            }
        } else {
            const int e = errno;
            g_st.tx_failed++;
            if (!io->link_down) {
                fprintf(stderr, "tirefm_ecu: cycle %" PRIu64 ": %s: send of 0x%03X failed: %s%s\n", cycle,
                        io->bus_name, (unsigned)tx[k].id, (e != 0) ? strerror(e) : "transmit queue full",
                        (e == ENETDOWN) ? " (interface down; outputs are dropped until it is up)" : "");
                io->link_down = 1;
                io->down_failures = 0u;
                g_st.link_downs++;
            }
            io->down_failures++;
        }
    }
    return 0;
}

/* real time (--if, --virtual --realtime): the deadline of the cycle on the 1 ms grid */
static int32_t ecu_wait(void *ctx, uint64_t cycle)
{
    ecu_io_t *io = ctx;
    (void)cycle;
    uint64_t deadline = 0u;
    const int64_t skipped = tfm_hal_periodic_wait(&io->timer, &deadline);
    if (skipped < 0) {
        fprintf(stderr, "tirefm_ecu: clock_nanosleep failed: %s\n", strerror(errno));
        return -1;
    }
    io->wake = tfm_hal_time_now_ns();
    hist_add(&g_st.latency, (io->wake - deadline) / 1000u);
    return (skipped > INT32_MAX) ? INT32_MAX : (int32_t)skipped;
}

/* the cycle's time: receive + step + send */
static uint32_t ecu_step_us(void *ctx, uint64_t cycle)
{
    ecu_io_t *io = ctx;
    (void)cycle;
    const uint64_t step_us = (tfm_hal_time_now_ns() - io->wake) / 1000u;
    hist_add(&g_st.step, step_us);
    return (step_us > UINT32_MAX) ? UINT32_MAX : (uint32_t)step_us;
}

static void write_stats(const options_t *o, const char *sched, const tfm_app_t *app)
{
    FILE *fp = fopen(o->stats, "w");
    if (fp == NULL) {
        fprintf(stderr, "tirefm_ecu: cannot create %s: %s\n", o->stats, strerror(errno));
        return;
    }
    fprintf(fp, "{\"mode\":\"%s\",\"interface\":\"%s\",\"scheduling\":\"%s\",\"cycles\":%" PRIu64
            ",\"overruns\":%" PRIu64 ",\"elapsed_ms\":%.3f,",
            o->virtual_bus ? (o->realtime ? "virtual-realtime" : "virtual") : "realtime", o->virtual_bus ? VBUS_NAME : o->iface, sched, g_st.cycles,
            g_st.overruns, (double)g_st.elapsed_ns / 1e6);
    fprintf(fp, "\"latency_us\":{\"p50\":%" PRIu64 ",\"p99\":%" PRIu64 ",\"p999\":%" PRIu64 ",\"max\":%" PRIu64
            ",\"mean\":%.2f},",
            hist_pct(&g_st.latency, 500u), hist_pct(&g_st.latency, 990u), hist_pct(&g_st.latency, 999u),
            g_st.latency.max, g_st.latency.n ? (double)g_st.latency.sum / (double)g_st.latency.n : 0.0);
    fprintf(fp, "\"step_us\":{\"p50\":%" PRIu64 ",\"p99\":%" PRIu64 ",\"p999\":%" PRIu64 ",\"max\":%" PRIu64
            ",\"mean\":%.2f},",
            hist_pct(&g_st.step, 500u), hist_pct(&g_st.step, 990u), hist_pct(&g_st.step, 999u), g_st.step.max,
            g_st.step.n ? (double)g_st.step.sum / (double)g_st.step.n : 0.0);
    fprintf(fp, "\"rx_frames\":%" PRIu64 ",\"rx_accepted\":%" PRIu64 ",\"rx_sync\":%" PRIu64
            ",\"rx_ignored\":%" PRIu64 ",\"rx_refused\":{\"dlc\":%" PRIu64 ",\"crc\":%" PRIu64
            ",\"repeated\":%" PRIu64 ",\"jump\":%" PRIu64 ",\"range\":%" PRIu64 ",\"rate\":%" PRIu64
            ",\"stale\":%" PRIu64 "},\"rx_probation\":%" PRIu64 ",",
            g_st.rx_frames, g_st.rx_result[TFM_CAN_RX_ACCEPTED], g_st.rx_result[TFM_CAN_RX_SYNC],
            g_st.rx_result[TFM_CAN_RX_IGNORED], g_st.rx_result[TFM_CAN_RX_REJECT_DLC],
            g_st.rx_result[TFM_CAN_RX_REJECT_CRC], g_st.rx_result[TFM_CAN_RX_REJECT_REPEATED],
            g_st.rx_result[TFM_CAN_RX_REJECT_JUMP], g_st.rx_result[TFM_CAN_RX_REJECT_RANGE],
            g_st.rx_result[TFM_CAN_RX_REJECT_RATE], g_st.rx_result[TFM_CAN_RX_REJECT_STALE],
            g_st.rx_result[TFM_CAN_RX_PROBATION]);
    fprintf(fp, "\"rx_errors\":%" PRIu64 ",\"rx_limited_cycles\":%" PRIu64 ",\"tx_frames\":%" PRIu64
            ",\"tx_failed\":%" PRIu64 ",\"link_downs\":%" PRIu64 ",\"error_frames\":%" PRIu64
            ",\"timeouts\":%u,\"final_state\":%u}\n",
            g_st.rx_errors, g_st.rx_limited, g_st.tx_frames, g_st.tx_failed, g_st.link_downs, g_st.error_frames,
            (unsigned)app->rx.total.timeouts, (unsigned)app->state);
    fclose(fp);
}

int main(int argc, char **argv)
{
    options_t o;
    if (parse_args(argc, argv, &o) != 0) {
        return EXIT_USAGE;
    }
    g_log_limit = o.log_limit;
    g_time_base = o.time_base;
    static tfm_app_t app;
    tfm_blob_t blob;
    if (o.cal_pubkey != NULL) {
        if (read_hex_key(o.cal_pubkey, g_cal_pubkey, sizeof g_cal_pubkey, "--cal-pubkey") != 0) {
            return EXIT_CALIBRATION;
        }
    } else {
        memcpy(g_cal_pubkey, tfm_keyslot.cal_public_key, sizeof g_cal_pubkey);
    }
    tfm_cal_policy_t policy;
    make_policy(&o, &policy);
    tfm_cal_result_t boot_res;
    if (load_calibration(&o, &policy, &blob, &boot_res) != 0) {
        return EXIT_CALIBRATION;
    }
    static tfm_can_secoc_t secoc;
    if (o.secoc) {
        uint8_t key[16];
        if (o.secoc_key != NULL) {
            if (read_hex_key(o.secoc_key, key, sizeof key, "--secoc-key") != 0) {
                return EXIT_CALIBRATION;
            }
        } else {
            memcpy(key, tfm_keyslot.secoc_key, sizeof key);
        }
        const int32_t src = tfm_can_secoc_init(&secoc, TFM_SECOC_ON, key, tfm_can_secoc_table, TFM_CAN_SECOC_COUNT,
                                               read_trip_floor(o.secoc_trip_file));
        memset(key, 0, sizeof key);
        if (src != 0) {
            fprintf(stderr, "tirefm_ecu: cannot set up SecOC\n");
            return EXIT_RUNTIME;
        }
    }
    tfm_app_config_t cfg;
    tfm_app_default_config(&cfg);
    cfg.estimator.model = (uint32_t)o.model;
    cfg.estimator.combine = (uint32_t)o.combine;
    tfm_est_detail_t detail;
    memset(&detail, 0, sizeof detail);
    tfm_est_status_t es = tfm_app_init(&app, &blob, &cfg, &detail);
    if (es != TFM_EST_OK) {
        fprintf(stderr, "tirefm_ecu: the estimator refuses the calibration: %s (table %s, axis %u, field %u)%s\n",
                tfm_est_status_name(es), tfm_est_table_name(detail.table_id), (unsigned)detail.axis,
                (unsigned)detail.field, tfm_app_opt_refusal_hint(cfg.estimator.model, es, detail.table_id));
        return EXIT_CALIBRATION;
    }
    tfm_app_report_calibration(&app, TFM_CAN_HEALTH_CALIB_TABLE_STATUS_VALID_CHOICE, boot_res.is_signed,
                               boot_res.cal_version);
    static tfm_recal_t recal;
    if (boot_res.is_signed && boot_res.cal_version > policy.min_version) {
        policy.min_version = boot_res.cal_version; /* anti-rollback: nothing older than what runs */
    }
    tfm_recal_init(&recal, &policy);
    if (o.secoc) {
        tfm_app_attach_secoc(&app, &secoc);
    }
    if (o.input != NULL && load_input(&o) != 0) {
        return EXIT_FILE;
    }
    if (o.virtual_bus && !o.cycles_given) {
        o.cycles = (g_n_inputs > 0u) ? g_inputs[g_n_inputs - 1u].cycle + 1u : 1u;
    }

    /* CAN: kernel (or virtual bus) filters pass the six input messages only */
    tfm_hal_can_filter_t filters[TFM_CAN_RX_INPUT_COUNT + 1u + TFM_CAN_SECOC_COUNT + 1u];
    for (uint32_t i = 0u; i < TFM_CAN_RX_INPUT_COUNT; i++) {
        filters[i].id = tfm_can_rx_inputs[i].frame_id;
        filters[i].mask = TFM_CAN_SFF_MASK;
        filters[i].flags = 0u;
    }
    filters[TFM_CAN_RX_INPUT_COUNT].id = TFM_CAN_XCP_CMD_ID; /* and the XCP master's commands */
    filters[TFM_CAN_RX_INPUT_COUNT].mask = TFM_CAN_SFF_MASK;
    filters[TFM_CAN_RX_INPUT_COUNT].flags = 0u;
    tfm_hal_can_config_t ccfg;
    memset(&ccfg, 0, sizeof ccfg);
    uint32_t nfilt = TFM_CAN_RX_INPUT_COUNT + 1u;
    if (o.secoc) { /* and the authenticators and the freshness sync */
        for (uint32_t i = 0u; i <= TFM_CAN_SECOC_COUNT; i++) {
            filters[nfilt].id = (i < TFM_CAN_SECOC_COUNT) ? tfm_can_secoc_table[i].auth_id : TFM_CAN_SECOC_SYNC_ID;
            filters[nfilt].mask = TFM_CAN_SFF_MASK;
            filters[nfilt].flags = 0u;
            nfilt++;
        }
    }
    ccfg.filters = filters;
    ccfg.filter_count = nfilt;
    ccfg.report_errors = 1;
    ccfg.queue_len = 1024u;
    char err[512];
    tfm_hal_can_t *can = NULL;
    tfm_hal_can_t *player = NULL;
    const char *bus_name = o.virtual_bus ? VBUS_NAME : o.iface;
    int rc = tfm_hal_can_open(&can, bus_name, &ccfg, err, sizeof err);
    if (rc != TFM_HAL_CAN_OK) {
        fprintf(stderr, "tirefm_ecu: cannot open CAN interface %s: %s\n", bus_name, err);
        return EXIT_CAN;
    }
    if (o.virtual_bus) {
        rc = tfm_hal_can_open(&player, VBUS_NAME, NULL, err, sizeof err);
        if (rc != TFM_HAL_CAN_OK) {
            fprintf(stderr, "tirefm_ecu: cannot open the virtual bus: %s\n", err);
            return EXIT_CAN;
        }
    }
    const char *log_iface = o.virtual_bus ? "vbus" : o.iface;

    FILE *tx_log = NULL;
    FILE *rx_log = NULL;
    if (o.log != NULL && (tx_log = open_log(o.log)) == NULL) {
        return EXIT_FILE;
    }
    if (o.rx_log != NULL && (rx_log = open_log(o.rx_log)) == NULL) {
        return EXIT_FILE;
    }

    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    struct sigaction sh;
    memset(&sh, 0, sizeof sh);
    sh.sa_handler = on_hup;
    sigemptyset(&sh.sa_mask);
    sigaction(SIGHUP, &sh, NULL); /* reload --reload-file */

    char sched[160] = "virtual time (no waiting)";
    const int paced = !o.virtual_bus || o.realtime;
    if (paced) {
        set_realtime(&o, sched, sizeof sched);
    }
    if (!o.quiet) {
        fprintf(stderr, "tirefm_ecu: %s on %s, 1 ms cycle, %s, estimator model %s (%s combined slip)\n",
                paced ? "real time" : "virtual time", bus_name, sched, tfm_app_opt_model_name(cfg.estimator.model),
                tfm_app_opt_combine_in_use(cfg.estimator.model, cfg.estimator.combine));
    }

    static ecu_io_t io;
    io.o = &o;
    io.can = can;
    io.player = player;
    io.bus_name = bus_name;
    io.log_iface = log_iface;
    io.tx_log = tx_log;
    io.rx_log = rx_log;
    io.status = EXIT_OK;
    const uint64_t t_start = tfm_hal_time_now_ns();
    if (tfm_hal_periodic_init(&io.timer, PERIOD_NS, t_start) != 0) {
        fprintf(stderr, "tirefm_ecu: cannot start the 1 ms timer\n");
        return EXIT_RUNTIME;
    }
    const tfm_runner_bus_t bus = {&io, ecu_peek, ecu_take, ecu_emit};
    const tfm_runner_clock_t clock = {&io, ecu_wait, ecu_step_us};
    static tfm_runner_t runner;
    tfm_runner_init(&runner, &app, &bus, paced ? &clock : NULL, RX_PER_CYCLE);
    /* XCP slave on TFM_CAN_XCP_CMD_ID / _RES_ID; the working page is a RAM copy of the blob */
    static tfm_xcp_t xcp;
    tfm_xcp_config_t xcfg;
    memset(&xcfg, 0, sizeof xcfg);
    xcfg.cmd_id = TFM_CAN_XCP_CMD_ID;
    xcfg.res_id = TFM_CAN_XCP_RES_ID;
    xcfg.cal_address = tfm_xcp_ecu_cal_base;
    xcfg.id_address = tfm_xcp_ecu_id_base;
    /* production: the page switch checks the working page's signature (its
     * trailer right behind the blob, XCP address cal_base + blob size);
     * development (--cal-dev): as without security */
    const uint32_t trailer_room = o.cal_dev ? 0u : TFM_BLOB_SIG_SIZE;
    xcfg.working = malloc(blob.size + trailer_room); /* malloc: aligned for uint32_t */
    xcfg.working_size = blob.size + trailer_room;
    if (!o.cal_dev) {
        xcfg.policy = &recal.policy; /* shares the anti-rollback floor with the reloads */
        xcfg.reference_trailer = (boot_res.is_signed != 0u)
                                     ? ((o.tables != NULL) ? &g_blob_buf[blob.size] : tfm_default_calibration_trailer)
                                     : NULL;
    }
    xcfg.meas[0].address = tfm_xcp_ecu_app_base;
    xcfg.meas[0].size = (uint32_t)sizeof app;
    xcfg.meas[0].data = (const uint8_t *)&app;
    xcfg.meas_count = 1u;
    xcfg.secret = TFM_XCP_DEV_SECRET;
    xcfg.id_text = "tirefm ECU XCP slave (Linux; A2L " XCP_A2L_NAME ".a2l)";
    xcfg.a2l_name = XCP_A2L_NAME;
    if (xcfg.working == NULL || tfm_xcp_init(&xcp, &xcfg, &app, &blob) != 0) {
        fprintf(stderr, "tirefm_ecu: cannot set up the XCP slave\n");
        return EXIT_RUNTIME;
    }
    tfm_runner_attach_xcp(&runner, &xcp);
    static reload_t rl;
    rl.running = -1;
    rl.pending = -1;
    uint32_t trip_saved = tfm_can_secoc_trip(&secoc);
    int status = EXIT_OK;
    while (g_stop == 0 && (o.cycles == 0u || runner.cycle < o.cycles)) {
        if (tfm_runner_cycle(&runner) == TFM_RUNNER_STOP_CLOCK) {
            status = EXIT_RUNTIME;
            break;
        }
        tfm_xcp_background(&xcp); /* the XCP page switch's slice, after the cycle */
        reload_poll(&o, &rl, &recal, &app, runner.cycle); /* a reload's step, after the cycle */
        if (o.secoc && o.secoc_trip_file != NULL && tfm_can_secoc_trip(&secoc) > trip_saved) {
            trip_saved = tfm_can_secoc_trip(&secoc);
            write_trip_floor(o.secoc_trip_file, trip_saved);
        }
    }
    if (o.secoc) {
        const tfm_can_secoc_counters_t *sc = &secoc.c;
        fprintf(stderr, "tirefm_ecu: secoc: %u authenticated, %u syncs, refused: %u MAC, %u freshness, "
                "%u unauthenticated, %u before sync\n", (unsigned)sc->accepted, (unsigned)sc->syncs,
                (unsigned)sc->mac, (unsigned)sc->freshness, (unsigned)sc->unauthenticated, (unsigned)sc->nosync);
        tfm_can_secoc_wipe(&secoc);
    }
    if (o.reload_file != NULL || recal.requests != 0u) {
        fprintf(stderr, "tirefm_ecu: reloads: %u requested, %u accepted, %u refused; anti-rollback floor %u\n",
                (unsigned)recal.requests, (unsigned)recal.accepted, (unsigned)recal.refused,
                (unsigned)tfm_recal_min_version(&recal));
    }
    if (io.status != EXIT_OK) {
        status = io.status;
    }
    g_st.cycles = runner.cycle;
    g_st.overruns = runner.st.overruns;
    g_st.rx_limited = runner.st.rx_limited;
    memcpy(g_st.rx_result, runner.st.rx_result, sizeof g_st.rx_result);
    g_st.elapsed_ns = tfm_hal_time_now_ns() - t_start;
    if (tx_log != NULL && fclose(tx_log) != 0) {
        fprintf(stderr, "tirefm_ecu: %s: close failed: %s\n", o.log, strerror(errno));
        status = EXIT_RUNTIME;
    }
    if (rx_log != NULL && fclose(rx_log) != 0) {
        fprintf(stderr, "tirefm_ecu: %s: close failed: %s\n", o.rx_log, strerror(errno));
        status = EXIT_RUNTIME;
    }
    fprintf(stderr,
            "tirefm_ecu: %s after %" PRIu64 " cycles (%.3f s): overruns %" PRIu64 ", wake-up latency us p50 %" PRIu64
            " p99 %" PRIu64 " max %" PRIu64 ", step us p50 %" PRIu64 " p99 %" PRIu64 " max %" PRIu64
            "; rx %" PRIu64 " (accepted %" PRIu64 ", refused %" PRIu64 "), tx %" PRIu64 " (failed %" PRIu64
            "), state %u\n",
            (g_stop == SIGINT) ? "SIGINT" : (g_stop == SIGTERM) ? "SIGTERM" : "done", g_st.cycles,
            (double)g_st.elapsed_ns / 1e9, g_st.overruns, hist_pct(&g_st.latency, 500u),
            hist_pct(&g_st.latency, 990u), g_st.latency.max, hist_pct(&g_st.step, 500u), hist_pct(&g_st.step, 990u),
            g_st.step.max, g_st.rx_frames, g_st.rx_result[TFM_CAN_RX_ACCEPTED],
            g_st.rx_result[TFM_CAN_RX_REJECT_DLC] + g_st.rx_result[TFM_CAN_RX_REJECT_CRC] +
                g_st.rx_result[TFM_CAN_RX_REJECT_REPEATED] + g_st.rx_result[TFM_CAN_RX_REJECT_JUMP] +
                g_st.rx_result[TFM_CAN_RX_REJECT_RANGE] + g_st.rx_result[TFM_CAN_RX_REJECT_RATE] +
                g_st.rx_result[TFM_CAN_RX_REJECT_STALE],
            g_st.tx_frames, g_st.tx_failed, (unsigned)app.state);
    if (o.stats != NULL) {
        write_stats(&o, sched, &app);
    }
    tfm_hal_can_close(player);
    tfm_hal_can_close(can);
    free(g_inputs);
    free(xcfg.working);
    free(g_blob_buf);
    free(rl.buf[0]);
    free(rl.buf[1]);
    return status;
}
