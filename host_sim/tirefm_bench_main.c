/**
 * @file tirefm_bench_main.c
 * @brief tirefm_bench: timing of the ECU application on the host (make
 *        bench-host). Prints a table and writes JSON (--json FILE).
 *
 *   step    per-step time of the firmware logic: the tfm_app_receive calls
 *           of the cycle's input frames (supervision, E2E) + tfm_app_cycle
 *           (timeouts, decoding of the inputs, 4-wheel estimator step, output
 *           encoding), CLOCK_MONOTONIC around each step, >= 10^6 steps of the
 *           scripted manoeuvre of host_sim/hs_replay_gen.h (one 20 s period
 *           pre-encoded, repeated: its alive counters wrap seamlessly);
 *           min / p50 / p90 / p99 / p99.9 / max ns, and the mean from the
 *           thread CPU time (what preemption on a shared host does not inflate)
 *   loop    a 1 kHz loop doing one step per cycle for --loop-s seconds:
 *             fifo_abs   SCHED_FIFO (when permitted) + clock_nanosleep(
 *                        CLOCK_MONOTONIC, TIMER_ABSTIME) on an exact 1 ms grid
 *             other_abs  the same with SCHED_OTHER (if fifo_abs ran as FIFO)
 *             plain_rel  SCHED_OTHER, nanosleep(1 ms) relative after the work
 *           wake-up latency = wake time - intended wake time (p50 / p99 /
 *           p99.9 / max us); overruns = cycles whose work ended after the
 *           next deadline (abs: deadlines skipped; rel: the loop's drift
 *           behind the 1 ms grid, in whole cycles)
 *   replay  hs_replay_run on a one-hour 1 kHz log generated into
 *           build/bench/ (never committed; --replay-log): frames/s, cycles/s
 *           and the real-time factor (log duration / wall time; goal >= 1000),
 *           and the same log only parsed (the harness's own share)
 *   m4      Cortex-M4 instructions per 4-wheel estimator step from
 *           build/bench/core.json (make bench-core), if present
 */
#include <errno.h>
#include <inttypes.h>
#include <sched.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <time.h>

#include "hs_replay.h"
#include "hs_replay_gen.h"
#include "tfm_app.h"
#include "tfm_default_calibration.h"
#include "tfm_hal_candump.h"

#define PATTERN_CYCLES 20000u
#define PERIOD_NS 1000000u

typedef struct {
    uint32_t first;  /* index of the first frame of the cycle */
    uint32_t count;
} cycle_frames_t;

static tfm_can_frame_t *g_frames;
static cycle_frames_t g_cycles[PATTERN_CYCLES];

static uint64_t now_ns(clockid_t c)
{
    struct timespec ts;
    clock_gettime(c, &ts);
    return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

static int cmp_u32(const void *a, const void *b)
{
    const uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return (x > y) - (x < y);
}

/* percentile (permille) of a sorted array */
static uint32_t pct(const uint32_t *v, size_t n, unsigned permille)
{
    if (n == 0u) {
        return 0u;
    }
    size_t i = (n * permille + 999u) / 1000u;
    i = (i == 0u) ? 0u : i - 1u;
    return v[(i < n) ? i : n - 1u];
}

/* one 20 s period of the manoeuvre as frames per cycle */
static int build_pattern(void)
{
    char *buf = NULL;
    size_t len = 0u;
    FILE *fp = open_memstream(&buf, &len);
    if (fp == NULL) {
        return -1;
    }
    hs_replay_gen_config_t g = {PATTERN_CYCLES, 0, 0, "vcan0"};
    const int64_t n = hs_replay_generate(fp, &g);
    fclose(fp);
    if (n <= 0) {
        free(buf);
        return -1;
    }
    g_frames = calloc((size_t)n, sizeof *g_frames);
    if (g_frames == NULL) {
        free(buf);
        return -1;
    }
    uint32_t k = 0u;
    for (char *p = buf; *p != '\0';) {
        char *e = strchr(p, '\n');
        if (e != NULL) {
            *e = '\0';
        }
        tfm_hal_candump_rec_t rec;
        char why[200];
        if (tfm_hal_candump_parse_line(p, &rec, why, sizeof why) == 1 && k < (uint32_t)n) {
            const uint64_t c = (rec.sec * 1000000000u + rec.nsec) / PERIOD_NS;
            if (c < PATTERN_CYCLES) {
                if (g_cycles[c].count == 0u) {
                    g_cycles[c].first = k;
                }
                g_cycles[c].count++;
                g_frames[k++] = rec.frame;
            }
        }
        if (e == NULL) {
            break;
        }
        p = e + 1;
    }
    free(buf);
    return 0;
}

static int app_init(tfm_app_t *app)
{
    tfm_blob_t blob;
    if (tfm_blob_validate(tfm_default_calibration, tfm_default_calibration_size, &blob) != TFM_BLOB_OK) {
        return -1;
    }
    tfm_app_config_t cfg;
    tfm_app_default_config(&cfg);
    tfm_est_detail_t d;
    return (tfm_app_init(app, &blob, &cfg, &d) == TFM_EST_OK) ? 0 : -1;
}

static uint32_t g_sink;

static inline void app_step(tfm_app_t *app, uint64_t cycle)
{
    const cycle_frames_t *c = &g_cycles[cycle % PATTERN_CYCLES];
    for (uint32_t i = 0u; i < c->count; i++) {
        g_sink += (uint32_t)tfm_app_receive(app, &g_frames[c->first + i]);
    }
    tfm_can_frame_t tx[TFM_APP_TX_MAX];
    g_sink += tfm_app_cycle(app, tx);
}

/* ---- step ---- */

typedef struct {
    uint64_t steps;
    uint32_t min, p50, p90, p99, p999, max;
    double mean_wall_ns, mean_cpu_ns, clock_overhead_ns;
    double out_cycle_p50;  /* p50 of the cycles with the 10 ms output frames */
} step_result_t;

static int bench_step(uint64_t steps, step_result_t *r)
{
    static tfm_app_t app;
    if (app_init(&app) != 0) {
        return -1;
    }
    uint32_t *t = malloc(steps * sizeof *t);
    uint32_t *to = malloc((steps / 10u + 1u) * sizeof *to);
    if (t == NULL || to == NULL) {
        return -1;
    }
    for (uint64_t k = 0u; k < 2000u; k++) { /* warm up, past Init */
        app_step(&app, k);
    }
    /* clock overhead */
    uint64_t best = UINT64_MAX;
    for (int i = 0; i < 100000; i++) {
        const uint64_t a = now_ns(CLOCK_MONOTONIC), b = now_ns(CLOCK_MONOTONIC);
        best = (b - a < best) ? b - a : best;
    }
    uint64_t sum = 0u;
    size_t no = 0u;
    const uint64_t c0 = now_ns(CLOCK_THREAD_CPUTIME_ID);
    for (uint64_t k = 0u; k < steps; k++) {
        const uint64_t cyc = 2000u + k;
        const uint64_t a = now_ns(CLOCK_MONOTONIC);
        app_step(&app, cyc);
        const uint64_t b = now_ns(CLOCK_MONOTONIC);
        const uint64_t d = b - a;
        t[k] = (d > UINT32_MAX) ? UINT32_MAX : (uint32_t)d;
        sum += d;
        if (cyc % 10u == 0u) {
            to[no++] = t[k];
        }
    }
    const uint64_t c1 = now_ns(CLOCK_THREAD_CPUTIME_ID);
    qsort(t, (size_t)steps, sizeof *t, cmp_u32);
    qsort(to, no, sizeof *to, cmp_u32);
    r->steps = steps;
    r->min = t[0];
    r->p50 = pct(t, (size_t)steps, 500u);
    r->p90 = pct(t, (size_t)steps, 900u);
    r->p99 = pct(t, (size_t)steps, 990u);
    r->p999 = pct(t, (size_t)steps, 999u);
    r->max = t[steps - 1u];
    r->mean_wall_ns = (double)sum / (double)steps;
    r->mean_cpu_ns = (double)(c1 - c0) / (double)steps - (double)best; /* minus one clock read pair */
    r->clock_overhead_ns = (double)best;
    r->out_cycle_p50 = (double)pct(to, no, 500u);
    free(t);
    free(to);
    return 0;
}

/* ---- 1 kHz loop ---- */

typedef struct {
    const char *name;
    char sched[96];
    const char *sleep;
    uint64_t cycles;
    double p50_us, p99_us, p999_us, max_us;
    uint64_t overruns;
} loop_result_t;

static int set_fifo(int prio, char *desc, size_t n)
{
    struct sched_param sp;
    memset(&sp, 0, sizeof sp);
    sp.sched_priority = prio;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
        snprintf(desc, n, "SCHED_OTHER (SCHED_FIFO %d not permitted: %s)", prio, strerror(errno));
        return -1;
    }
    const int locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
    snprintf(desc, n, "SCHED_FIFO %d%s", prio, locked ? ", mlockall" : "");
    return 0;
}

static void set_other(void)
{
    struct sched_param sp;
    memset(&sp, 0, sizeof sp);
    (void)sched_setscheduler(0, SCHED_OTHER, &sp);
    (void)munlockall();
}

static void finish_loop(loop_result_t *r, uint32_t *lat, uint64_t n)
{
    qsort(lat, (size_t)n, sizeof *lat, cmp_u32);
    r->cycles = n;
    r->p50_us = pct(lat, (size_t)n, 500u) / 1000.0;
    r->p99_us = pct(lat, (size_t)n, 990u) / 1000.0;
    r->p999_us = pct(lat, (size_t)n, 999u) / 1000.0;
    r->max_us = (n > 0u) ? lat[n - 1u] / 1000.0 : 0.0;
}

/* Both loops: the app initialized, n = seconds x 1 kHz wake-ups and the
 * latency array for them (NULL if the app or the allocation fails). */
static uint32_t *loop_setup(tfm_app_t *app, double seconds, uint64_t *n)
{
    if (app_init(app) != 0) {
        return NULL;
    }
    *n = (uint64_t)(seconds * 1000.0);
    return malloc(*n * sizeof(uint32_t));
}

/* absolute deadlines on a 1 ms grid; late wake-ups skip passed deadlines */
static int loop_abs(double seconds, loop_result_t *r)
{
    static tfm_app_t app;
    uint64_t n = 0u;
    uint32_t *lat = loop_setup(&app, seconds, &n);
    if (lat == NULL) {
        return -1;
    }
    uint64_t deadline = now_ns(CLOCK_MONOTONIC) + 10u * PERIOD_NS;
    uint64_t k = 0u;
    r->overruns = 0u;
    for (; k < n; k++) {
        struct timespec ts = {(time_t)(deadline / 1000000000u), (long)(deadline % 1000000000u)};
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR) {
        }
        const uint64_t wake = now_ns(CLOCK_MONOTONIC);
        const uint64_t l = wake - deadline;
        lat[k] = (l > UINT32_MAX) ? UINT32_MAX : (uint32_t)l;
        app_step(&app, k);
        deadline += PERIOD_NS;
        const uint64_t done = now_ns(CLOCK_MONOTONIC);
        if (done > deadline) { /* missed one or more deadlines: skip them */
            const uint64_t missed = (done - deadline) / PERIOD_NS + 1u;
            r->overruns += missed;
            deadline += missed * PERIOD_NS;
        }
    }
    finish_loop(r, lat, k);
    free(lat);
    return 0;
}

/* the naive loop: work, then nanosleep(1 ms) relative */
static int loop_rel(double seconds, loop_result_t *r)
{
    static tfm_app_t app;
    uint64_t n = 0u;
    uint32_t *lat = loop_setup(&app, seconds, &n);
    if (lat == NULL) {
        return -1;
    }
    const uint64_t t0 = now_ns(CLOCK_MONOTONIC);
    uint64_t k = 0u;
    for (; k < n; k++) {
        app_step(&app, k);
        const uint64_t before = now_ns(CLOCK_MONOTONIC);
        struct timespec ts = {0, (long)PERIOD_NS};
        while (nanosleep(&ts, &ts) == -1 && errno == EINTR) {
        }
        const uint64_t wake = now_ns(CLOCK_MONOTONIC);
        const uint64_t l = (wake > before + PERIOD_NS) ? wake - before - PERIOD_NS : 0u;
        lat[k] = (l > UINT32_MAX) ? UINT32_MAX : (uint32_t)l;
    }
    const uint64_t elapsed = now_ns(CLOCK_MONOTONIC) - t0;
    const uint64_t grid = elapsed / PERIOD_NS;
    r->overruns = (grid > k) ? grid - k : 0u; /* cycles lost to drift */
    finish_loop(r, lat, k);
    free(lat);
    return 0;
}

/* ---- replay ---- */

typedef struct {
    char log[256];
    double log_s;
    double gen_s;
    uint64_t frames_in, frames_out, cycles, log_bytes;
    double wall_s, cpu_s, parse_wall_s;
    double frames_per_s, cycles_per_s, factor, factor_cpu;
} replay_result_t;

static int bench_replay(const char *path, double log_s, replay_result_t *r)
{
    snprintf(r->log, sizeof r->log, "%s", path);
    r->log_s = log_s;
    const uint64_t cycles = (uint64_t)(log_s * 1000.0);
    const uint64_t g0 = now_ns(CLOCK_MONOTONIC);
    FILE *fp = fopen(path, "w");
    if (fp == NULL) {
        fprintf(stderr, "tirefm_bench: cannot create %s: %s\n", path, strerror(errno));
        return -1;
    }
    static char wbuf[1u << 20];
    setvbuf(fp, wbuf, _IOFBF, sizeof wbuf);
    hs_replay_gen_config_t g = {cycles, 0, 1, "can0"};
    if (hs_replay_generate(fp, &g) < 0 || fclose(fp) != 0) {
        fprintf(stderr, "tirefm_bench: writing %s failed\n", path);
        return -1;
    }
    r->gen_s = (double)(now_ns(CLOCK_MONOTONIC) - g0) / 1e9;
    struct stat sb;
    r->log_bytes = (stat(path, &sb) == 0) ? (uint64_t)sb.st_size : 0u;

    /* parse only: the harness's reading share */
    tfm_hal_candump_reader_t rd;
    if (tfm_hal_candump_open(&rd, path) != 0) {
        fprintf(stderr, "tirefm_bench: %s\n", rd.err);
        return -1;
    }
    tfm_hal_candump_rec_t rec;
    uint64_t p0 = now_ns(CLOCK_MONOTONIC), np = 0u;
    while (tfm_hal_candump_next(&rd, &rec) == 1) {
        np++;
    }
    r->parse_wall_s = (double)(now_ns(CLOCK_MONOTONIC) - p0) / 1e9;
    tfm_hal_candump_close(&rd);

    hs_replay_config_t cfg;
    hs_replay_default_config(&cfg);
    cfg.diag = NULL;
    FILE *out = fopen("/dev/null", "w");
    if (out == NULL) {
        return -1;
    }
    static char obuf[1u << 20];
    setvbuf(out, obuf, _IOFBF, sizeof obuf);
    hs_replay_stats_t st;
    char err[700];
    const uint64_t c0 = now_ns(CLOCK_PROCESS_CPUTIME_ID), w0 = now_ns(CLOCK_MONOTONIC);
    const int rc = hs_replay_run(&cfg, path, out, NULL, &st, err, sizeof err);
    const uint64_t c1 = now_ns(CLOCK_PROCESS_CPUTIME_ID), w1 = now_ns(CLOCK_MONOTONIC);
    fclose(out);
    if (rc != 0) {
        fprintf(stderr, "tirefm_bench: replay failed: %s\n", err);
        return -1;
    }
    r->frames_in = st.frames_read;
    r->frames_out = st.frames_out;
    r->cycles = st.cycles;
    r->wall_s = (double)(w1 - w0) / 1e9;
    r->cpu_s = (double)(c1 - c0) / 1e9;
    r->frames_per_s = (double)st.frames_read / r->wall_s;
    r->cycles_per_s = (double)st.cycles / r->wall_s;
    r->factor = (double)st.cycles / 1000.0 / r->wall_s;
    r->factor_cpu = (double)st.cycles / 1000.0 / r->cpu_s;
    (void)np;
    return 0;
}

/* ---- core.json (make bench-core) ---- */

typedef struct {
    int present;
    double hard_min, hard_max, soft_min, soft_max, host_ns, stack;
    char model[64];
} core_result_t;

static double json_num(const char *s, const char *key)
{
    char k[96];
    snprintf(k, sizeof k, "\"%s\":", key);
    const char *p = strstr(s, k);
    return (p != NULL) ? strtod(p + strlen(k), NULL) : -1.0;
}

static void read_core(const char *path, core_result_t *c)
{
    memset(c, 0, sizeof *c);
    FILE *fp = fopen(path, "r");
    if (fp == NULL) {
        return;
    }
    static char buf[65536];
    const size_t n = fread(buf, 1u, sizeof buf - 1u, fp);
    fclose(fp);
    buf[n] = '\0';
    /* drop blanks after ':' so "key": 1 and "key":1 both match */
    char *w = buf;
    for (const char *r = buf; *r; r++) {
        if (!(*r == ' ' && w > buf && w[-1] == ':')) {
            *w++ = *r;
        }
    }
    *w = '\0';
    c->present = 1;
    c->hard_min = json_num(buf, "m4_insns_per_step_min");
    c->hard_max = json_num(buf, "m4_insns_per_step_max");
    c->soft_min = json_num(buf, "m4_soft_insns_per_step_min");
    c->soft_max = json_num(buf, "m4_soft_insns_per_step_max");
    c->host_ns = json_num(buf, "host_ns_per_step");
    c->stack = json_num(buf, "stack_bytes");
    const char *m = strstr(buf, "\"default_model\":\"");
    if (m != NULL) {
        m += strlen("\"default_model\":\"");
        size_t i = 0u;
        while (m[i] != '"' && m[i] != '\0' && i + 1u < sizeof c->model) {
            c->model[i] = m[i];
            i++;
        }
        c->model[i] = '\0';
    }
}

/* app.json (tests/bench/bench_app.sh): M4 instructions per ECU cycle */
typedef struct {
    int present;
    double hard_min, hard_max, hard_mean, hard_out, soft_mean, soft_out, host_ns;
    char top[256];
} app_result_t;

static double json_nested(const char *s, const char *outer, const char *inner)
{
    char k[96];
    snprintf(k, sizeof k, "\"%s\":", outer);
    const char *p = strstr(s, k);
    if (p == NULL) {
        return -1.0;
    }
    const char *e = strchr(p, '}');
    snprintf(k, sizeof k, "\"%s\":", inner);
    const char *q = strstr(p, k);
    return (q != NULL && (e == NULL || q < e)) ? strtod(q + strlen(k), NULL) : -1.0;
}

static int slurp(const char *path, char *buf, size_t n)
{
    FILE *fp = fopen(path, "r");
    if (fp == NULL) {
        return -1;
    }
    const size_t got = fread(buf, 1u, n - 1u, fp);
    fclose(fp);
    buf[got] = '\0';
    char *w = buf; /* drop blanks after ':' */
    for (const char *r = buf; *r; r++) {
        if (!(*r == ' ' && w > buf && w[-1] == ':')) {
            *w++ = *r;
        }
    }
    *w = '\0';
    return 0;
}

static void read_app(const char *path, app_result_t *a)
{
    memset(a, 0, sizeof *a);
    static char buf[16384];
    if (slurp(path, buf, sizeof buf) != 0) {
        return;
    }
    a->present = 1;
    a->hard_min = json_nested(buf, "m4_hard_insns_per_cycle", "min");
    a->hard_max = json_nested(buf, "m4_hard_insns_per_cycle", "max");
    a->hard_mean = json_nested(buf, "m4_hard_insns_per_cycle", "mean");
    a->hard_out = json_nested(buf, "m4_hard_insns_per_output_cycle", "max");
    a->soft_mean = json_nested(buf, "m4_soft_insns_per_cycle", "mean");
    a->soft_out = json_nested(buf, "m4_soft_insns_per_output_cycle", "max");
    a->host_ns = json_num(buf, "host_ns_per_cycle");
    const char *t = strstr(buf, "\"m4_hard_top_functions_mean\":\"");
    if (t != NULL) {
        t += strlen("\"m4_hard_top_functions_mean\":\"");
        size_t i = 0u;
        while (t[i] != '"' && t[i] != '\0' && i + 1u < sizeof a->top) {
            a->top[i] = t[i];
            i++;
        }
        a->top[i] = '\0';
    }
}

static void host_cpu(char *buf, size_t n)
{
    snprintf(buf, n, "unknown");
    FILE *fp = fopen("/proc/cpuinfo", "r");
    if (fp == NULL) {
        return;
    }
    char line[256];
    while (fgets(line, sizeof line, fp) != NULL) {
        if (strncmp(line, "model name", 10) == 0) {
            const char *c = strchr(line, ':');
            if (c != NULL) {
                snprintf(buf, n, "%s", c + 2);
                buf[strcspn(buf, "\n")] = '\0';
            }
            break;
        }
    }
    fclose(fp);
}

static double load_avg(void)
{
    double l = -1.0;
    FILE *fp = fopen("/proc/loadavg", "r");
    if (fp != NULL) {
        if (fscanf(fp, "%lf", &l) != 1) {
            l = -1.0;
        }
        fclose(fp);
    }
    return l;
}

static void usage(FILE *fp)
{
    fprintf(fp,
"usage: tirefm_bench [options]   (make bench-host)\n"
"  --json FILE        write the figures as JSON (default build/bench/bench.json)\n"
"  --steps N          host step samples (default 1000000)\n"
"  --loop-s S         seconds per 1 kHz loop variant (default 10; 0: skip)\n"
"  --prio N           SCHED_FIFO priority of the loop (default 80)\n"
"  --replay-log FILE  where the one-hour log is generated (default build/bench/replay_1h.log)\n"
"  --replay-s S       its length in seconds (default 3600; 0: skip)\n"
"  --keep-log         keep the generated log (default: deleted after the run)\n"
"  --core-json FILE   core benchmark figures to include (default build/bench/core.json)\n"
"  --app-json FILE    ECU cycle figures to include (default build/bench/app.json,\n"
"                     tests/bench/bench_app.sh)\n");
}

int main(int argc, char **argv)
{
    const char *json = "build/bench/bench.json";
    const char *replay_log = "build/bench/replay_1h.log";
    const char *core_json = "build/bench/core.json";
    const char *app_json = "build/bench/app.json";
    uint64_t steps = 1000000u;
    double loop_s = 10.0, replay_s = 3600.0;
    int prio = 80, keep = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = (i + 1 < argc) ? argv[i + 1] : NULL;
        if (strcmp(a, "--help") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(a, "--keep-log") == 0) {
            keep = 1;
            continue;
        }
        if (v == NULL) {
            fprintf(stderr, "tirefm_bench: unknown option or missing value: %s (see --help)\n", a);
            return 2;
        }
        char *end = NULL;
        const double d = strtod(v, &end);
        const int num_ok = (end != v && *end == '\0' && d >= 0.0);
        if (strcmp(a, "--json") == 0) {
            json = v;
        } else if (strcmp(a, "--replay-log") == 0) {
            replay_log = v;
        } else if (strcmp(a, "--core-json") == 0) {
            core_json = v;
        } else if (strcmp(a, "--app-json") == 0) {
            app_json = v;
        } else if (strcmp(a, "--steps") == 0 && num_ok && d >= 1000.0 && d <= 1e8) {
            steps = (uint64_t)d;
        } else if (strcmp(a, "--loop-s") == 0 && num_ok && d <= 3600.0) {
            loop_s = d;
        } else if (strcmp(a, "--replay-s") == 0 && num_ok && d <= 36000.0) {
            replay_s = d;
        } else if (strcmp(a, "--prio") == 0 && num_ok && d >= 1.0 && d <= 99.0) {
            prio = (int)d;
        } else {
            fprintf(stderr, "tirefm_bench: bad option %s %s (see --help)\n", a, v);
            return 2;
        }
        i++;
    }
    if (build_pattern() != 0) {
        fprintf(stderr, "tirefm_bench: cannot build the input pattern\n");
        return 1;
    }
    char cpu[128];
    host_cpu(cpu, sizeof cpu);
    const double load0 = load_avg();

    step_result_t sr;
    if (bench_step(steps, &sr) != 0) {
        fprintf(stderr, "tirefm_bench: step benchmark failed\n");
        return 1;
    }

    loop_result_t lr[3];
    int nl = 0;
    if (loop_s > 0.0) {
        lr[0].name = "fifo_abs";
        lr[0].sleep = "clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME)";
        const int fifo = set_fifo(prio, lr[0].sched, sizeof lr[0].sched) == 0;
        if (loop_abs(loop_s, &lr[0]) != 0) {
            return 1;
        }
        set_other();
        nl = 1;
        if (fifo) {
            lr[nl].name = "other_abs";
            lr[nl].sleep = lr[0].sleep;
            snprintf(lr[nl].sched, sizeof lr[nl].sched, "SCHED_OTHER");
            if (loop_abs(loop_s, &lr[nl]) != 0) {
                return 1;
            }
            nl++;
        } else {
            lr[0].name = "other_abs";
        }
        lr[nl].name = "plain_rel";
        lr[nl].sleep = "nanosleep(1 ms) relative";
        snprintf(lr[nl].sched, sizeof lr[nl].sched, "SCHED_OTHER");
        if (loop_rel(loop_s, &lr[nl]) != 0) {
            return 1;
        }
        nl++;
    }

    replay_result_t rr;
    memset(&rr, 0, sizeof rr);
    int have_replay = 0;
    if (replay_s > 0.0) {
        if (bench_replay(replay_log, replay_s, &rr) != 0) {
            return 1;
        }
        have_replay = 1;
        if (!keep) {
            (void)remove(replay_log);
        }
    }
    core_result_t cr;
    read_core(core_json, &cr);
    app_result_t ar;
    read_app(app_json, &ar);
    /* M4 ECU cycle: 9 of 10 cycles without, 1 with the output frames; at
     * 168 MHz and 1 instruction per clock (an optimistic estimate) */
    const double m4_mean_all = 0.9 * ar.hard_mean + 0.1 * ar.hard_out;
    const double m4_hz = 168e6;
    const double load1 = load_avg();

    /* ---- table ---- */
    printf("host benchmark (tirefm_bench): %s, load average %.2f -> %.2f\n", cpu, load0, load1);
    printf("step = tfm_app_receive of the cycle's frames + tfm_app_cycle (decode, 4-wheel estimator, encode), %" PRIu64
           " steps\n", sr.steps);
    printf("  ns/step   min %u  p50 %u  p90 %u  p99 %u  p99.9 %u  max %u  (wall; mean %.0f; thread CPU mean %.0f; "
           "clock pair %.0f ns; 10 ms output cycles p50 %.0f)\n",
           sr.min, sr.p50, sr.p90, sr.p99, sr.p999, sr.max, sr.mean_wall_ns, sr.mean_cpu_ns, sr.clock_overhead_ns,
           sr.out_cycle_p50);
    if (nl > 0) {
        printf("1 kHz loop, %.0f s each: wake-up latency us (one step of work per cycle)\n", loop_s);
        printf("  %-10s %-44s %-48s %8s %8s %8s %9s %9s\n", "loop", "scheduling", "sleep", "p50", "p99", "p99.9",
               "max", "overruns");
        for (int i = 0; i < nl; i++) {
            printf("  %-10s %-44s %-48s %8.1f %8.1f %8.1f %9.1f %9" PRIu64 "\n", lr[i].name, lr[i].sched, lr[i].sleep,
                   lr[i].p50_us, lr[i].p99_us, lr[i].p999_us, lr[i].max_us, lr[i].overruns);
        }
    }
    if (have_replay) {
        printf("replay (hs_replay_run, output formatted to /dev/null): %.0f s log at 1 kHz, %" PRIu64 " frames in, %"
               PRIu64 " out, %" PRIu64 " cycles\n", rr.log_s, rr.frames_in, rr.frames_out, rr.cycles);
        printf("  wall %.2f s (CPU %.2f s): %.0f frames/s, %.0f cycles/s, real-time factor %.0f x (CPU: %.0f x; goal "
               ">= 1000 x); parsing alone %.2f s; log %.0f MB generated in %.1f s\n",
               rr.wall_s, rr.cpu_s, rr.frames_per_s, rr.cycles_per_s, rr.factor, rr.factor_cpu, rr.parse_wall_s,
               (double)rr.log_bytes / 1e6, rr.gen_s);
    }
    if (cr.present) {
        printf("Cortex-M4 (from %s): %s, instructions per 4-wheel step: hard float %.0f..%.0f, soft float %.0f..%.0f; "
               "stack %.0f B\n", core_json, cr.model, cr.hard_min, cr.hard_max, cr.soft_min, cr.soft_max, cr.stack);
    } else {
        printf("Cortex-M4: %s not found (make bench-core writes it)\n", core_json);
    }
    if (ar.present) {
        printf("Cortex-M4 ECU cycle (from %s, hard float): %.0f..%.0f instructions (mean %.0f) per cycle, %.0f with "
               "the 10 ms output frames (soft float: mean %.0f, %.0f); heaviest: %s\n",
               app_json, ar.hard_min, ar.hard_max, ar.hard_mean, ar.hard_out, ar.soft_mean, ar.soft_out, ar.top);
        printf("  at 168 MHz, 1 instruction per clock (optimistic): worst cycle %.0f us of the 1000 us budget; replay "
               "on the M4 %.1f x real time\n", ar.hard_out / m4_hz * 1e6, m4_hz / m4_mean_all / 1000.0);
    } else {
        printf("Cortex-M4 ECU cycle: %s not found (tests/bench/bench_app.sh writes it)\n", app_json);
    }

    /* ---- JSON ---- */
    FILE *jf = fopen(json, "w");
    if (jf == NULL) {
        fprintf(stderr, "tirefm_bench: cannot create %s: %s\n", json, strerror(errno));
        return 1;
    }
    fprintf(jf, "{\n  \"benchmark\": \"host\",\n  \"host_cpu\": \"%s\",\n  \"load_average\": [%.2f, %.2f],\n", cpu,
            load0, load1);
    fprintf(jf, "  \"step\": {\"what\": \"tfm_app_receive of the cycle's input frames + tfm_app_cycle\", "
                "\"steps\": %" PRIu64 ", \"min_ns\": %u, \"p50_ns\": %u, \"p90_ns\": %u, \"p99_ns\": %u, "
                "\"p999_ns\": %u, \"max_ns\": %u, \"mean_wall_ns\": %.1f, \"mean_thread_cpu_ns\": %.1f, "
                "\"clock_pair_ns\": %.1f, \"output_cycle_p50_ns\": %.0f},\n",
            sr.steps, sr.min, sr.p50, sr.p90, sr.p99, sr.p999, sr.max, sr.mean_wall_ns, sr.mean_cpu_ns,
            sr.clock_overhead_ns, sr.out_cycle_p50);
    fprintf(jf, "  \"loop_1khz\": [");
    for (int i = 0; i < nl; i++) {
        fprintf(jf, "%s\n    {\"name\": \"%s\", \"scheduling\": \"%s\", \"sleep\": \"%s\", \"seconds\": %.1f, "
                    "\"cycles\": %" PRIu64 ", \"latency_p50_us\": %.2f, \"latency_p99_us\": %.2f, "
                    "\"latency_p999_us\": %.2f, \"latency_max_us\": %.2f, \"overruns\": %" PRIu64 "}",
                (i > 0) ? "," : "", lr[i].name, lr[i].sched, lr[i].sleep, loop_s, lr[i].cycles, lr[i].p50_us,
                lr[i].p99_us, lr[i].p999_us, lr[i].max_us, lr[i].overruns);
    }
    fprintf(jf, "%s],\n", (nl > 0) ? "\n  " : "");
    if (have_replay) {
        fprintf(jf, "  \"replay\": {\"log_seconds\": %.0f, \"log_rate_hz\": 1000, \"frames_in\": %" PRIu64
                    ", \"frames_out\": %" PRIu64 ", \"cycles\": %" PRIu64 ", \"wall_s\": %.3f, \"cpu_s\": %.3f, "
                    "\"frames_per_s\": %.0f, \"cycles_per_s\": %.0f, \"realtime_factor\": %.1f, "
                    "\"realtime_factor_cpu\": %.1f, \"parse_only_wall_s\": %.3f, \"goal_realtime_factor\": 1000},\n",
                rr.log_s, rr.frames_in, rr.frames_out, rr.cycles, rr.wall_s, rr.cpu_s, rr.frames_per_s,
                rr.cycles_per_s, rr.factor, rr.factor_cpu, rr.parse_wall_s);
    } else {
        fprintf(jf, "  \"replay\": null,\n");
    }
    if (cr.present) {
        fprintf(jf, "  \"m4\": {\"source\": \"%s\", \"model\": \"%s\", \"insns_per_step_hard_min\": %.0f, "
                    "\"insns_per_step_hard_max\": %.0f, \"insns_per_step_soft_min\": %.0f, "
                    "\"insns_per_step_soft_max\": %.0f, \"stack_bytes\": %.0f, \"host_core_ns_per_step\": %.1f},\n",
                core_json, cr.model, cr.hard_min, cr.hard_max, cr.soft_min, cr.soft_max, cr.stack, cr.host_ns);
    } else {
        fprintf(jf, "  \"m4\": null,\n");
    }
    if (ar.present) {
        fprintf(jf, "  \"m4_app_cycle\": {\"source\": \"%s\", \"insns_hard_min\": %.0f, \"insns_hard_max\": %.0f, "
                    "\"insns_hard_mean\": %.0f, \"insns_hard_output_cycle\": %.0f, \"insns_soft_mean\": %.0f, "
                    "\"insns_soft_output_cycle\": %.0f, \"heaviest\": \"%s\", "
                    "\"est_worst_cycle_us_168mhz_ipc1\": %.1f, \"est_replay_realtime_factor_168mhz_ipc1\": %.2f}\n",
                app_json, ar.hard_min, ar.hard_max, ar.hard_mean, ar.hard_out, ar.soft_mean, ar.soft_out, ar.top,
                ar.hard_out / m4_hz * 1e6, m4_hz / m4_mean_all / 1000.0);
    } else {
        fprintf(jf, "  \"m4_app_cycle\": null\n");
    }
    fprintf(jf, "}\n");
    if (fclose(jf) != 0) {
        return 1;
    }
    printf("written: %s\n", json);
    return (int)(g_sink & 0u);
}
