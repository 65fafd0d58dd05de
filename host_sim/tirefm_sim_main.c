/**
 * @file tirefm_sim_main.c
 * @brief tirefm_sim: closed-loop ABS/TCS simulation with the tirefm ECU in the
 *        loop over CAN (in-process virtual bus, virtual time).
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "hs_ecu.h"
#include "tfm_app_options.h"
#include "hs_sim.h"
#include "hs_truth.h"
#include "tfm_blob.h"
#include "tfm_blob_sig.h"
#include "tfm_default_calibration.h"

static const char USAGE[] =
    "usage: tirefm_sim [options] SCENARIO.scn...\n"
    "\n"
    "Runs each scenario closed loop: vehicle + truth tires (lut_gen's brush model of\n"
    "the tire file, or the Magic Formula of a .tir: --plant-tire) -> sensor CAN frames\n"
    "(can/tirefm.dbc) -> the tirefm ECU logic\n"
    "(firmware/tfm_app) -> estimate frames -> reference ABS/TCS -> brakes/engine.\n"
    "Braking scenarios also run a locked-wheel reference (no ABS, 250 bar).\n"
    "Prints one summary row per scenario; writes OUT/NAME.csv, OUT/NAME.png\n"
    "(gnuplot) and OUT/summary.json.\n"
    "\n"
    "options:\n"
    "  --out DIR       output folder (default build/run)\n"
    "                  e.g. tirefm_sim --out /tmp/abs host_sim/scenarios/dry_braking.scn\n"
    "  --tables BLOB   calibration blob for the ECU (default: the built-in one)\n"
    "                  e.g. --tables build/lut/p205-55r16/p205-55r16.blob\n"
    "  --tire FILE     truth tire file (default lut_gen/tires/p205-55r16.tire; a .tir\n"
    "                  is taken as --plant-tire)\n"
    "  --plant-tire FILE.tir  truth forces from the Magic Formula of this property file\n"
    "                  (lut_gen/lg_mf.h: PAC2002 / MF 5.2, MF 6.1 / 6.2), independent of\n"
    "                  the tables the ECU runs; default pressure the file's INFLPRES\n"
    "                  e.g. --plant-tire lut_gen/tires/tno-205-60r15-mf61.tir\n"
    "  --model M       estimator model: dugoff (default), gim or table\n"
    "                  e.g. --model gim\n"
    "  --combine C     combined slip of the estimator: brush (default: adhesion\n"
    "                  force along the stiffness-weighted slip, sliding force along\n"
    "                  the sliding velocity), native (the model's own published\n"
    "                  form) or ellipse (pure-slip forces scaled onto the friction\n"
    "                  ellipse, the form before issue 15); all end on the ellipse\n"
    "                  e.g. --combine native host_sim/scenarios/split_mu_braking.scn\n"
    "  --plant-symmetric  with --plant-tire: only the part of the Magic Formula symmetric\n"
    "                  in slip angle (its ply-steer / conicity offsets removed), to separate\n"
    "                  the estimator's error from the offsets its symmetric tables cannot hold\n"
    "  --pressure KPA  tire pressure of the truth tire and the sensors (default 240;\n"
    "                  with a .tir truth its INFLPRES)\n"
    "  --mode M        estimated (default): real sensors (hs_sensors.h: 48-tooth tone\n"
    "                  wheels, accelerometer noise, +-10 %% brake-gain error, ...), none of\n"
    "                  the truth on the bus (a scenario's truth_on_bus excepted), the ECU\n"
    "                  estimates speed, loads and friction, the ABS / TCS run on its\n"
    "                  outputs; truth-fed: exact sensors and the truth's speed, lateral\n"
    "                  speed, loads and friction on the bus (the bus before the estimators);\n"
    "                  mu-free: real sensors and a threshold ABS that uses no friction.\n"
    "                  Every other mode also runs truth-fed for the *_truth_fed figures\n"
    "                  e.g. --mode mu-free host_sim/scenarios/ice_braking.scn\n"
    "  --brake-gain-error F,R  the brake-pressure sensors' gain error, front and rear\n"
    "                  axle, relative, each -0.5..0.5 (default 0.10,-0.10), to measure\n"
    "                  the estimators' sensitivity to it (summary.json sensors)\n"
    "                  e.g. --brake-gain-error 0,0 host_sim/scenarios/split_mu_braking.scn\n"
    "  --exact LIST    diagnosis of the estimated / mu-free mode: take the signals of\n"
    "                  LIST (comma-separated) exact from the plant, as truth-fed does, to\n"
    "                  measure what each real sensor or estimate costs. On the bus:\n"
    "                  tone (wheel speeds), accel (ax, ay, yaw rate), brake (wheel\n"
    "                  pressures), drive (master cylinder, drive torque); the reference\n"
    "                  ABS's inputs (it then uses the truth): abs-wheel (its wheel speeds\n"
    "                  Omega x rolling radius, differentiated per period), abs-vx (its speed\n"
    "                  reference the vehicle speed), abs-fz (its loads the truth)\n"
    "                  (summary.json sensors.exact; the scenario's truth_on_bus adds hints)\n"
    "                  e.g. --exact abs-wheel host_sim/scenarios/wet_braking.scn\n"
    "  --tone-teeth N  teeth of the simulated tone wheels, 20..200 (default 48; the\n"
    "                  ECU's sensor-delay compensation keeps assuming 48)\n"
    "                  e.g. --tone-teeth 96 host_sim/scenarios/dry_braking.scn\n"
    "  --no-plots      skip gnuplot\n"
    "  --no-reference  skip the locked-wheel reference run\n"
    "  --vehicle-mu    do not send the per-wheel road friction (TFM_RoadMuWheels):\n"
    "                  only the vehicle-wide lowest MuRoad, the ECU's fallback\n"
    "                  (e.g. to compare split-mu braking with and without it)\n"
    "  --substeps N    vehicle integration sub-steps per 1 ms (default 5; 2 is\n"
    "                  enough above 5 m/s and makes slow hosts keep real time)\n"
    "  --compare-models  afterwards, rerun the first scenario with each estimator\n"
    "                  model and print its estimation error\n"
    "  --log           also write OUT/NAME.log, a candump log of every CAN frame (size\n"
    "                  bounded by the scenario: duration_s <= 120 s, about 2,000 frames\n"
    "                  and 90 KB per second)\n"
    "  --if IFACE      run on a real CAN interface in real time, with the ECU as\n"
    "                  another process (tirefm_ecu --if IFACE); --tables/--model/--combine\n"
    "                  then belong to that process\n"
    "                  e.g. tirefm_ecu --if vcan0 & tirefm_sim --if vcan0 dry_braking.scn\n"
    "  --help          this text\n"
    "\n"
    "exit status: 0 ok, 1 a scenario or the ECU failed, 2 usage or file error\n";

typedef struct {
    const char *out_dir;
    const char *tables;
    const char *tire;
    const char *plant_tire;      /**< .tir truth (NULL: tire) */
    int have_pressure;
    int plant_symmetric;
    int model;
    int combine;                 /**< tfm_est_combine_t */
    double pressure_kpa;
    int plots;
    int log;
    const char *iface;
    int compare_models;
    int reference;
    int substeps;
    int vehicle_mu_only;
    int mode;                    /**< hs_mode_t */
    double brake_gain_error[2];  /**< the sensors' brake-gain error per axle (hs_sensors.h) */
    unsigned exact;              /**< HS_EXACT_* of --exact */
    int tone_teeth;              /**< --tone-teeth (default: the sensors' default, hs_sensor_config_default) */
} options_t;

/* The words of --exact and their HS_EXACT_* bits (summary.json sensors.exact). */
static const struct {
    const char *word;
    unsigned bit;
} EXACT_WORDS[] = {{"tone", HS_EXACT_TONE},   {"accel", HS_EXACT_ACCEL},         {"brake", HS_EXACT_BRAKE},
                   {"drive", HS_EXACT_DRIVE}, {"abs-wheel", HS_EXACT_ABS_WHEEL}, {"abs-vx", HS_EXACT_ABS_VX},
                   {"abs-fz", HS_EXACT_ABS_FZ}};
#define N_EXACT_WORDS (sizeof EXACT_WORDS / sizeof EXACT_WORDS[0])

/* "tone,abs-wheel" -> HS_EXACT_* bits; -1 at an unknown or empty word. */
static int parse_exact(const char *list, unsigned *bits)
{
    *bits = 0u;
    const char *p = list;
    for (;;) {
        const size_t n = strcspn(p, ",");
        size_t i;
        for (i = 0; i < N_EXACT_WORDS; i++) {
            if (n == strlen(EXACT_WORDS[i].word) && strncmp(p, EXACT_WORDS[i].word, n) == 0) {
                break;
            }
        }
        if (i == N_EXACT_WORDS) {
            return -1;
        }
        *bits |= EXACT_WORDS[i].bit;
        if (p[n] == '\0') {
            return 0;
        }
        p += n + 1;
    }
}

static const char *const MODE_NAMES[3] = {"estimated", "truth-fed", "mu-free"};

static uint8_t *read_file(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        return NULL;
    }
    if (fseek(f, 0, SEEK_END) != 0) {
        fclose(f);
        return NULL;
    }
    long n = ftell(f);
    rewind(f);
    if (n <= 0) {
        fclose(f);
        return NULL;
    }
    uint8_t *buf = aligned_alloc(8, ((size_t)n + 7u) / 8u * 8u);
    if (buf != NULL && fread(buf, 1, (size_t)n, f) != (size_t)n) {
        free(buf);
        buf = NULL;
    }
    fclose(f);
    *size = (size_t)n;
    return buf;
}

static int mkdir_p(const char *dir)
{
    char tmp[1024];
    snprintf(tmp, sizeof tmp, "%s", dir);
    for (char *p = tmp + 1; *p; p++) {
        if (*p == '/') {
            *p = '\0';
            if (mkdir(tmp, 0777) != 0 && errno != EEXIST) {
                return -1;
            }
            *p = '/';
        }
    }
    return (mkdir(tmp, 0777) != 0 && errno != EEXIST) ? -1 : 0;
}

static void plot(const options_t *o, const hs_scenario_t *sc)
{
    char script[8192];
    const int tcs = sc->controller == HS_CTRL_TCS;
    snprintf(script, sizeof script,
        "set terminal pngcairo size 1400,1000 font ',10' noenhanced\n"
        "set output '%s/%s.png'\n"
        "set datafile separator ','\n"
        "set key autotitle columnhead\n"
        "set multiplot layout 2,2 title '%s: %s'\n"
        "set grid\n"
        "set xlabel 'time (s)'\n"
        "set ylabel 'speed (m/s)'\n"
        "set title 'vehicle and wheel speeds'\n"
        "plot f u 1:3 w l lw 2 t 'vehicle', f u 1:6 w l t 'FL', f u 1:7 w l t 'FR', f u 1:8 w l t 'RL', f u 1:9 w l t 'RR'\n"
        "set ylabel 'slip ratio'\n"
        "set title 'slip (truth) and the module''s peak-slip target'\n"
        "plot f u 1:10 w l t 'FL', f u 1:11 w l t 'FR', f u 1:12 w l t 'RL', f u 1:13 w l t 'RR', f u 1:43 w l dt 2 lw 2 t 'target FL', f u 1:45 w l dt 2 lw 2 t 'target RL'\n"
        "set ylabel 'force (N)'\n"
        "set title 'Fx: truth vs estimate (%s)'\n"
        "plot f u 1:23 w l lw 2 t 'truth FL', f u 1:27 w l t 'estimate FL', f u 1:25 w l lw 2 t 'truth RL', f u 1:29 w l t 'estimate RL'%s\n"
        "set ylabel 'utilization'\n"
        "set title 'friction utilization (estimate)'\n"
        "set yrange [0:1.3]\n"
        "plot f u 1:39 w l t 'FL', f u 1:40 w l t 'FR', f u 1:41 w l t 'RL', f u 1:42 w l t 'RR'\n"
        "unset multiplot\n",
        o->out_dir, sc->name, sc->name, sc->description,
        tfm_app_opt_model_name((uint32_t)o->model),
        tcs ? "" : ", f u 1:31 w l lw 2 t 'Fy truth FL', f u 1:35 w l t 'Fy estimate FL'");
    char path[1100];
    snprintf(path, sizeof path, "%s/%s.gp", o->out_dir, sc->name);
    FILE *g = fopen(path, "w");
    if (g == NULL) {
        return;
    }
    fprintf(g, "f = '%s/%s.csv'\n%s", o->out_dir, sc->name, script);
    fclose(g);
    char cmd[1300];
    snprintf(cmd, sizeof cmd, "gnuplot '%s' 2>/dev/null", path);
    if (system(cmd) != 0) {
        fprintf(stderr, "tirefm_sim: gnuplot failed for %s (plots skipped)\n", sc->name);
    }
}

static void json_wheels(FILE *f, const char *key, const double v[HS_WHEELS]);

/* Simulation options of one run with the ECU in the loop. */
static hs_sim_options_t run_options(const options_t *o, hs_truth_t *truth, hs_ecu_t *ecu)
{
    hs_sim_options_t opt;
    hs_sim_options_default(&opt);
    opt.tire = hs_truth_tire;
    opt.tire_ctx = truth;
    opt.ecu.ctx = ecu;
    opt.ecu.exchange = hs_ecu_exchange;
    opt.pressure_kpa = o->pressure_kpa;
    opt.substeps = o->substeps;
    opt.vehicle_mu_only = o->vehicle_mu_only;
    opt.mode = o->mode;
    opt.sensors.brake_gain_error[0] = o->brake_gain_error[0];
    opt.sensors.brake_gain_error[1] = o->brake_gain_error[1];
    opt.sensors.tone_teeth = o->tone_teeth;
    opt.exact = o->exact;
    return opt;
}

/* ", \"KEY\": [a, b, c, d]" with 3 decimals */
static void json_wheels3(FILE *f, const char *key, const double v[HS_WHEELS])
{
    fprintf(f, ", \"%s\": [%.3f, %.3f, %.3f, %.3f]", key, v[0], v[1], v[2], v[3]);
}

/* The signals the mode and the scenario take from the truth (summary.json inputs_from_truth). */
static void json_truth_inputs(FILE *f, int mode, unsigned hints)
{
    static const char *const SIG[4][4] = {
        {"TFM_VehicleMotion.VehicleSpeed", NULL, NULL, NULL},
        {"TFM_Accel.LatSpeed", NULL, NULL, NULL},
        {"TFM_WheelLoads.FzFL", "TFM_WheelLoads.FzFR", "TFM_WheelLoads.FzRL", "TFM_WheelLoads.FzRR"},
        {"TFM_RoadTire.MuRoad", "TFM_RoadMuWheels.MuFL", "TFM_RoadMuWheels.MuFR", "TFM_RoadMuWheels.MuRL"}};
    static const char *const EXACT[] = {
        "TFM_RoadMuWheels.MuRR", "TFM_WheelSpeedFront.OmegaFL", "TFM_WheelSpeedFront.OmegaFR",
        "TFM_WheelSpeedRear.OmegaRL", "TFM_WheelSpeedRear.OmegaRR", "TFM_Accel.LongAccel", "TFM_Accel.LatAccel",
        "TFM_VehicleMotion.YawRate", "TFM_BrakePressure.BrakePressFL", "TFM_BrakePressure.BrakePressFR",
        "TFM_BrakePressure.BrakePressRL", "TFM_BrakePressure.BrakePressRR", "TFM_BrakeMaster.MasterCylPressure",
        "TFM_DriveTorque.DriveTorqueFront", "TFM_DriveTorque.DriveTorqueRear"};
    const unsigned bits = mode == HS_MODE_TRUTH_FED ? (unsigned)HS_HINT_ALL : hints;
    int n = 0;
    fprintf(f, ", \"inputs_from_truth\": [");
    for (int h = 0; h < 4; h++) {
        for (int j = 0; j < 4 && (bits & (1u << h)) != 0u && SIG[h][j] != NULL; j++) {
            fprintf(f, "%s\"%s\"", n++ ? ", " : "", SIG[h][j]);
        }
    }
    if ((bits & (unsigned)HS_HINT_MU) != 0u) {
        fprintf(f, "%s\"%s\"", n++ ? ", " : "", EXACT[0]);
    }
    for (size_t j = 1; mode == HS_MODE_TRUTH_FED && j < sizeof EXACT / sizeof EXACT[0]; j++) {
        fprintf(f, "%s\"%s\"", n++ ? ", " : "", EXACT[j]);
    }
    fputc(']', f);
}

/* The vehicle-state figures of one run, with the key suffix (\"\" or \"_truth_fed\"). */
static void json_vse_figures(FILE *f, const hs_sim_result_t *r, double eps, const char *sfx)
{
    char key[96];
    fprintf(f, ", \"stop_distance_m%s\": %.3f, \"adhesion_utilisation%s\": %.4f", sfx, r->stop_distance_m, sfx, eps);
    snprintf(key, sizeof key, "mu_hat_rms_error%s", sfx);
    json_wheels3(f, key, r->mu_hat_rms_error);
    snprintf(key, sizeof key, "mu_step_detect_ms%s", sfx);
    json_wheels(f, key, r->mu_step_detect_ms);
    snprintf(key, sizeof key, "mu_brake_detect_ms%s", sfx);
    json_wheels(f, key, r->mu_brake_detect_ms);
    fprintf(f, ", \"v_ref_max_error_mps%s\": %.3f, \"v_ref_goal_ratio%s\": %.3f, \"fz_max_error_pct%s\": %.2f, "
               "\"mu_min_ratio_confident%s\": %.3f, \"mu_class_error%s\": %.4f, \"max_lock_time_s%s\": %.3f, "
               "\"yaw_rate_dev_max_rps%s\": %.4f, \"t_45_15_s%s\": %.3f",
            sfx, r->v_ref_max_error_mps, sfx, r->v_ref_goal_ratio, sfx, r->fz_max_error_pct, sfx,
            r->mu_min_ratio_confident, sfx, r->mu_class_error, sfx, r->max_lock_time_s, sfx, r->yaw_rate_dev_max_rps,
            sfx, r->t_45_15_s);
}

/* The worst wheel's value of a per-wheel figure (largest; -1 when none has one). */
static double worst_wheel(const double v[HS_WHEELS])
{
    double m = -1.0;
    for (int w = 0; w < HS_WHEELS; w++) {
        m = fmax(m, v[w]);
    }
    return m;
}

/* ", \"KEY\": [a, b, c, d]" */
static void json_wheels(FILE *f, const char *key, const double v[HS_WHEELS])
{
    fprintf(f, ", \"%s\": [%.2f, %.2f, %.2f, %.2f]", key, v[0], v[1], v[2], v[3]);
}

int main(int argc, char **argv)
{
    options_t o = {"build/run", NULL, "lut_gen/tires/p205-55r16.tire", NULL, 0, 0, 0, 0, 240.0, 1, 0, NULL, 0, 1, 5, 0,
                   HS_MODE_ESTIMATED, {0.0, 0.0}, 0u, 0};
    {
        hs_sensor_config_t sd;
        hs_sensor_config_default(&sd);
        o.brake_gain_error[0] = sd.brake_gain_error[0];
        o.brake_gain_error[1] = sd.brake_gain_error[1];
        o.tone_teeth = sd.tone_teeth;
    }
    int first = argc;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0) {
            fputs(USAGE, stdout);
            return 0;
        } else if (strcmp(a, "--out") == 0 && i + 1 < argc) {
            o.out_dir = argv[++i];
        } else if (strcmp(a, "--tables") == 0 && i + 1 < argc) {
            o.tables = argv[++i];
        } else if (strcmp(a, "--tire") == 0 && i + 1 < argc) {
            o.tire = argv[++i];
        } else if (strcmp(a, "--plant-tire") == 0 && i + 1 < argc) {
            o.plant_tire = argv[++i];
        } else if (strcmp(a, "--pressure") == 0 && i + 1 < argc) {
            char *end;
            o.pressure_kpa = strtod(argv[++i], &end);
            if (*end != '\0' || !(o.pressure_kpa > 50.0 && o.pressure_kpa < 600.0)) {
                fprintf(stderr, "tirefm_sim: --pressure: `%s` is not a pressure in 50..600 kPa\n", argv[i]);
                return 2;
            }
            o.have_pressure = 1;
        } else if ((strcmp(a, "--model") == 0 || strcmp(a, "--combine") == 0) && i + 1 < argc) {
            char msg[160];
            if (tfm_app_opt_parse(a, argv[++i], &o.model, &o.combine, msg, sizeof msg) != 0) {
                fprintf(stderr, "tirefm_sim: %s\n", msg);
                return 2;
            }
        } else if (strcmp(a, "--mode") == 0 && i + 1 < argc) {
            const char *m = argv[++i];
            o.mode = -1;
            for (int k = 0; k < 3; k++) {
                o.mode = strcmp(m, MODE_NAMES[k]) == 0 ? k : o.mode;
            }
            if (o.mode < 0) {
                fprintf(stderr, "tirefm_sim: --mode: `%s` is not estimated, truth-fed or mu-free\n", m);
                return 2;
            }
        } else if (strcmp(a, "--brake-gain-error") == 0 && i + 1 < argc) {
            char *end;
            const char *v = argv[++i];
            const double ef = strtod(v, &end);
            const int comma = end != v && *end == ',';  /* a number, then the comma */
            const char *rear = end + 1;
            const double er = comma ? strtod(rear, &end) : 0.0;
            if (!comma || end == rear || *end != '\0' || !(ef >= -0.5 && ef <= 0.5) || !(er >= -0.5 && er <= 0.5)) {
                fprintf(stderr, "tirefm_sim: --brake-gain-error: `%s` is not F,R with each in -0.5..0.5\n", v);
                return 2;
            }
            o.brake_gain_error[0] = ef;
            o.brake_gain_error[1] = er;
        } else if (strcmp(a, "--exact") == 0 && i + 1 < argc) {
            if (parse_exact(argv[++i], &o.exact) != 0) {
                fprintf(stderr, "tirefm_sim: --exact: `%s` is not a comma-separated list of tone, accel, brake, drive, "
                                "abs-wheel, abs-vx, abs-fz\n", argv[i]);
                return 2;
            }
        } else if (strcmp(a, "--tone-teeth") == 0 && i + 1 < argc) {
            char *end;
            const long n = strtol(argv[++i], &end, 10);
            if (*end != '\0' || end == argv[i] || n < 20 || n > HS_TONE_TEETH_MAX) {
                fprintf(stderr, "tirefm_sim: --tone-teeth: `%s` is not 20..%d\n", argv[i], HS_TONE_TEETH_MAX);
                return 2;
            }
            o.tone_teeth = (int)n;
        } else if (strcmp(a, "--if") == 0 && i + 1 < argc) {
            o.iface = argv[++i];
        } else if (strcmp(a, "--substeps") == 0 && i + 1 < argc) {
            char *end;
            const long n = strtol(argv[++i], &end, 10);
            if (*end != '\0' || n < 1 || n > 100) {
                fprintf(stderr, "tirefm_sim: --substeps: `%s` is not 1..100\n", argv[i]);
                return 2;
            }
            o.substeps = (int)n;
        } else if (strcmp(a, "--plant-symmetric") == 0) {
            o.plant_symmetric = 1;
        } else if (strcmp(a, "--no-reference") == 0) {
            o.reference = 0;
        } else if (strcmp(a, "--vehicle-mu") == 0) {
            o.vehicle_mu_only = 1;
        } else if (strcmp(a, "--compare-models") == 0) {
            o.compare_models = 1;
        } else if (strcmp(a, "--no-plots") == 0) {
            o.plots = 0;
        } else if (strcmp(a, "--log") == 0) {
            o.log = 1;
        } else if (a[0] == '-') {
            fprintf(stderr, "tirefm_sim: unknown option `%s` (see --help)\n", a);
            return 2;
        } else {
            first = i;
            break;
        }
    }
    if (first >= argc) {
        fputs(USAGE, stderr);
        return 2;
    }
    if (mkdir_p(o.out_dir) != 0) {
        fprintf(stderr, "tirefm_sim: cannot create %s: %s\n", o.out_dir, strerror(errno));
        return 2;
    }

    const uint8_t *blob = tfm_default_calibration;
    size_t blob_size = tfm_default_calibration_size;
    uint8_t *loaded = NULL;
    if (o.tables != NULL) {
        loaded = read_file(o.tables, &blob_size);
        if (loaded == NULL) {
            fprintf(stderr, "tirefm_sim: cannot read %s: %s\n", o.tables, strerror(errno));
            return 2;
        }
        blob = loaded;
    }
    char err[512];
    hs_truth_t truth;
    if (o.plant_tire == NULL && hs_truth_is_tir(o.tire)) {
        o.plant_tire = o.tire;
    }
    if (o.plant_tire != NULL) {
        if (!hs_truth_is_tir(o.plant_tire)) {
            fprintf(stderr, "tirefm_sim: --plant-tire: %s is not a Magic Formula .tir property file "
                            "(no [MDI_HEADER] section)\n", o.plant_tire);
            return 2;
        }
        if (hs_truth_init_mf(&truth, o.plant_tire, o.have_pressure ? o.pressure_kpa : 0.0, err, sizeof err) != 0) {
            fprintf(stderr, "tirefm_sim: %s\n", err);
            return 2;
        }
        if (!o.have_pressure) {
            o.pressure_kpa = hs_truth_file_pressure_kpa(&truth);
        }
        truth.mf_symmetric = o.plant_symmetric;
        o.tire = o.plant_tire;
    } else if (hs_truth_init_tire(&truth, o.tire, o.pressure_kpa, err, sizeof err) != 0) {
        fprintf(stderr, "tirefm_sim: %s\n", err);
        return 2;
    }
    if (o.plant_symmetric && truth.mf == NULL) {
        fprintf(stderr, "tirefm_sim: --plant-symmetric needs a Magic Formula truth (--plant-tire FILE.tir)\n");
        return 2;
    }
    const char *truth_kind = (truth.mf != NULL) ? (o.plant_symmetric ? "magic_formula_symmetric" : "magic_formula") : "brush";
    tfm_blob_t bv;
    const char *tables_id = (tfm_blob_validate(blob, tfm_blob_sig_blob_size(blob, (uint32_t)blob_size), &bv) == TFM_BLOB_OK) ? bv.tire_id : "?";
    hs_vehicle_params_t veh;
    hs_vehicle_params_default(&veh);

    char path[1200];
    snprintf(path, sizeof path, "%s/summary.json", o.out_dir);
    FILE *json = fopen(path, "w");
    if (json == NULL) {
        fprintf(stderr, "tirefm_sim: cannot write %s: %s\n", path, strerror(errno));
        return 2;
    }
    fprintf(json, "{\"model\": \"%s\", \"combine\": \"%s\", \"tire\": \"%s\", "
                  "\"truth\": {\"kind\": \"%s\", \"file\": \"%s\", \"pressure_kpa\": %.1f}, "
                  "\"tables\": {\"source\": \"%s\", \"tire_id\": \"%s\"}, "
                  "\"sensors\": {\"brake_gain_error\": [%.3f, %.3f], \"tone_teeth\": %d, \"exact\": [",
            tfm_app_opt_model_name((uint32_t)o.model), tfm_app_opt_combine_name((uint32_t)o.combine), o.tire, truth_kind, o.tire,
            o.pressure_kpa, o.tables != NULL ? o.tables : "built-in", tables_id, o.brake_gain_error[0],
            o.brake_gain_error[1], o.tone_teeth);
    for (size_t j = 0, n = 0; j < N_EXACT_WORDS; j++) {
        if ((o.exact & EXACT_WORDS[j].bit) != 0u) {
            fprintf(json, "%s\"%s\"", n++ ? ", " : "", EXACT_WORDS[j].word);
        }
    }
    fputs("]}, \"scenarios\": [", json);

    if (o.iface != NULL) {
        printf("tirefm_sim: truth tire %s at %.0f kPa, ECU in the loop on %s (real time)\n\n", o.tire, o.pressure_kpa, o.iface);
    } else {
        printf("tirefm_sim: truth tire %s (%s) at %.0f kPa, ECU tables %s (%s), estimator model %s (%s combined slip), "
               "ECU in the loop over CAN (virtual bus, virtual time)\n\n",
               o.tire, truth.mf != NULL ? "Magic Formula" : "brush model", o.pressure_kpa, tables_id,
               o.tables != NULL ? o.tables : "built-in", tfm_app_opt_model_name((uint32_t)o.model),
               tfm_app_opt_combine_name((uint32_t)o.combine));
    }
    printf("mode %s (the columns after | : stop of the truth-fed run, adhesion utilisation of this mode and "
           "truth-fed, worst wheel's mu_hat RMS error, max v_ref error m/s, max load error %% of the static load)\n",
           MODE_NAMES[o.mode]);
    printf("%-20s %8s %7s %8s %8s %6s %6s %6s %6s %7s %7s %7s %6s %5s | %7s %6s %6s %6s %6s %6s\n", "scenario", "stop_m",
           "stop_s", "locked_m", "mu_g_m", "vs_mug", "slip", "peak", "lock_s", "Fx_rms%", "Fx_al%", "Fy_rms%", "yaw", "ok",
           "stop_tf", "eps", "eps_tf", "mu_rms", "vref_e", "fz_e%");
    int failures = 0;
    static hs_ecu_t ecu;
    for (int i = first; i < argc; i++) {
        hs_scenario_t sc;
        if (hs_scenario_load(argv[i], &sc, err, sizeof err) != 0) {
            fprintf(stderr, "tirefm_sim: %s\n", err);
            failures++;
            continue;
        }
        hs_ecu_close(&ecu);
        const int link_rc = o.iface != NULL ? hs_ecu_init_remote(&ecu, o.iface, err, sizeof err)
                                            : hs_ecu_init(&ecu, blob, blob_size, o.model, o.combine, &veh, err, sizeof err);
        if (link_rc != 0) {
            fprintf(stderr, "tirefm_sim: %s\n", err);
            return 1;
        }
        snprintf(path, sizeof path, "%s/%s.csv", o.out_dir, sc.name);
        FILE *csv = fopen(path, "w");
        if (csv == NULL) {
            fprintf(stderr, "tirefm_sim: cannot write %s: %s\n", path, strerror(errno));
            return 2;
        }
        fprintf(csv, "%s\n", hs_sim_csv_header());
        if (o.log) {
            snprintf(path, sizeof path, "%s/%s.log", o.out_dir, sc.name);
            ecu.log = fopen(path, "w");
        }
        hs_sim_options_t opt = run_options(&o, &truth, &ecu);
        opt.csv = csv;
        opt.csv_decimation = 5;
        opt.truth_hints = sc.truth_hints;
        hs_sim_result_t r;
        const int rc = hs_sim_run(&sc, &veh, &opt, &r);
        fclose(csv);
        if (ecu.log != NULL) {
            fclose(ecu.log);
            ecu.log = NULL;
        }
        if (rc != 0) {
            fprintf(stderr, "tirefm_sim: %s: the ECU link failed\n", sc.name);
            failures++;
            continue;
        }
        /* the same scenario truth-fed (the *_truth_fed figures) */
        hs_sim_result_t rt = r;
        if (o.mode != HS_MODE_TRUTH_FED && o.iface == NULL) {
            hs_ecu_close(&ecu);
            if (hs_ecu_init(&ecu, blob, blob_size, o.model, o.combine, &veh, err, sizeof err) != 0) {
                fprintf(stderr, "tirefm_sim: %s\n", err);
                return 1;
            }
            hs_sim_options_t ot = run_options(&o, &truth, &ecu);
            ot.mode = HS_MODE_TRUTH_FED;
            if (hs_sim_run(&sc, &veh, &ot, &rt) != 0) {
                fprintf(stderr, "tirefm_sim: %s: the ECU link failed (truth-fed)\n", sc.name);
                failures++;
                continue;
            }
        }
        hs_sim_result_t locked;
        memset(&locked, 0, sizeof locked);
        locked.stop_distance_m = -1.0;
        const int braking = sc.brake_bar > 0.0;
        if (braking && o.reference) {
            hs_sim_options_t lo = opt;
            lo.ecu.exchange = NULL;
            lo.csv = NULL;
            lo.force_controller = HS_CTRL_NONE;
            lo.brake_bar_override = 250.0;
            (void)hs_sim_run(&sc, &veh, &lo, &locked);
        }
        /* the checks the main job reports: shorter than locked, steerable,
         * within 15 % of the mu g bound on dry and wet (mu >= 0.5, uniform) */
        int ok = 1;
        const int uniform_straight = sc.n_steps == 0 && sc.mu_left == sc.mu_right && sc.steer_rad == 0.0;
        const int full_braking = sc.brake_bar >= 100.0; /* the driver's full braking: the ABS regulates */
        if (braking) {
            ok &= r.stop_distance_m > 0.0;
            ok &= r.max_lock_time_s <= 0.150;
            if (uniform_straight && full_braking) {
                ok &= locked.stop_distance_m < 0.0 || r.stop_distance_m < locked.stop_distance_m;
                if (sc.mu_left >= 0.5) {
                    ok &= r.stop_distance_m <= 1.15 * r.mu_g_bound_m;
                }
            }
        }
        const double vs = (braking && r.mu_g_bound_m > 0.0) ? r.stop_distance_m / r.mu_g_bound_m : NAN;
        /* adhesion utilisation on uniform straight ABS stops (R13-H Annex 6) */
        double eps = -1.0, eps_tf = -1.0, k_m = -1.0;
        if (braking && uniform_straight && full_braking && sc.controller == HS_CTRL_ABS && o.iface == NULL) {
            /* (not in real time: the constant-pressure search is 22 more stops) */
            static hs_adhesion_ref_t adh;
            static double adh_mu = -1.0;
            if (adh_mu != sc.mu_left) {
                adh_mu = hs_adhesion_reference(&veh, &opt, sc.mu_left, &adh) == 0 ? sc.mu_left : -1.0;
            }
            if (adh_mu == sc.mu_left) {
                eps = hs_adhesion_utilisation(&veh, &adh, r.t_45_15_s, &k_m);
                eps_tf = hs_adhesion_utilisation(&veh, &adh, rt.t_45_15_s, NULL);
            }
        }
        printf("%-20s %8.1f %7.2f %8.1f %8.1f %6.2f %6.3f %6.3f %6.3f %7.1f %7.1f %7.1f %6.3f %5s | %7.1f %6.3f %6.3f "
               "%6.3f %6.3f %6.1f\n", sc.name,
               r.stop_distance_m, r.stop_time_s, locked.stop_distance_m, braking ? r.mu_g_bound_m : NAN, vs,
               r.mean_slip, r.peak_slip, r.max_lock_time_s, r.fx_rms_pct_mufz, r.fx_rms_aligned_pct_mufz,
               r.fy_rms_pct_mufz, r.yaw_rate_dev_max_rps, ok ? "yes" : "NO", rt.stop_distance_m,
               eps >= 0.0 ? eps : NAN, eps_tf >= 0.0 ? eps_tf : NAN, worst_wheel(r.mu_hat_rms_error),
               r.v_ref_max_error_mps, r.fz_max_error_pct);
        if (!braking) {
            printf("%-20s   distance %.1f m in %.1f s, final speed %.2f m/s (launch)\n", "", r.distance_m,
                   sc.duration_s, r.final_speed_mps);
        }
        fprintf(json, "%s\n  {\"name\": \"%s\", \"stop_distance_m\": %.3f, \"stop_time_s\": %.3f, "
                      "\"locked_stop_distance_m\": %.3f, \"mu_g_bound_m\": %.3f, \"mean_slip\": %.4f, "
                      "\"peak_slip\": %.4f, \"max_lock_time_s\": %.3f, \"fx_rms_pct_mu_fz\": %.2f, "
                      "\"fx_rms_aligned_pct_mu_fz\": %.2f, \"fy_rms_pct_mu_fz\": %.2f, "
                      "\"yaw_rate_dev_max_rps\": %.4f, \"yaw_rate_dev_moving_max_rps\": %.4f, "
                      "\"distance_m\": %.3f, \"final_speed_mps\": %.3f, "
                      "\"checks_ok\": %s",
                i == first ? "" : ",", sc.name, r.stop_distance_m, r.stop_time_s, locked.stop_distance_m,
                r.mu_g_bound_m, r.mean_slip, r.peak_slip, r.max_lock_time_s, r.fx_rms_pct_mufz,
                r.fx_rms_aligned_pct_mufz, r.fy_rms_pct_mufz, r.yaw_rate_dev_max_rps, r.yaw_rate_dev_moving_max_rps, r.distance_m,
                r.final_speed_mps, ok ? "true" : "false");
        /* per wheel FL, FR, RL, RR: in % of the wheel's own mean mu Fz */
        json_wheels(json, "fx_rms_pct_mu_fz_wheels", r.fx_rms_pct_wheel);
        json_wheels(json, "fx_max_pct_mu_fz_wheels", r.fx_max_pct_wheel);
        json_wheels(json, "fy_rms_pct_mu_fz_wheels", r.fy_rms_pct_wheel);
        json_wheels(json, "fy_max_pct_mu_fz_wheels", r.fy_max_pct_wheel);
        json_wheels(json, "mu_fz_mean_n_wheels", r.mufz_mean_n);
        fprintf(json, ", \"mode\": \"%s\"", MODE_NAMES[o.mode]);
        json_truth_inputs(json, o.mode, sc.truth_hints);
        json_vse_figures(json, &r, eps, "");
        json_vse_figures(json, &rt, eps_tf, "_truth_fed");
        fprintf(json, ", \"adhesion_k_m\": %.4f, \"abs_cycles_per_s\": %.2f", k_m, r.abs_cycles_per_s);
        fputc('}', json);
        if (o.plots) {
            plot(&o, &sc);
        }
    }
    fprintf(json, "\n]}\n");
    fclose(json);
    if (o.compare_models && o.iface == NULL) {
        hs_scenario_t sc;
        if (hs_scenario_load(argv[first], &sc, err, sizeof err) == 0) {
            printf("\nestimator models on %s (RMS error vs truth, %% of mu Fz, worst wheel):\n", sc.name);
            printf("%-8s %8s %8s %8s %8s\n", "model", "Fx_rms%", "Fx_al%", "Fy_rms%", "Fy_al%");
            for (int m = 0; m < 3; m++) {
                hs_ecu_close(&ecu);
                if (hs_ecu_init(&ecu, blob, blob_size, m, o.combine, &veh, err, sizeof err) != 0) {
                    fprintf(stderr, "tirefm_sim: %s\n", err);
                    return 1;
                }
                const hs_sim_options_t opt = run_options(&o, &truth, &ecu);
                hs_sim_result_t r;
                if (hs_sim_run(&sc, &veh, &opt, &r) == 0) {
                    printf("%-8s %8.1f %8.1f %8.1f %8.1f\n", tfm_app_opt_model_name((uint32_t)m), r.fx_rms_pct_mufz,
                           r.fx_rms_aligned_pct_mufz, r.fy_rms_pct_mufz, r.fy_rms_aligned_pct_mufz);
                }
            }
        }
    }
    hs_ecu_close(&ecu);
    hs_truth_free(&truth);
    free(loaded);
    printf("\ncolumns: stop distance / time from brake onset; locked-wheel reference; mu g bound v0^2/(2 mu g)\n"
           "(aero drag and rolling resistance are modelled, so a low-mu stop can beat the bound); slip = mean |kappa|\n"
           "of the braked (or driven) wheels above 2 m/s; lock_s = longest wheel lock; Fx/Fy_rms%% = estimator RMS\n"
           "error vs truth in %% of mu Fz (worst wheel; _al = aligned to the estimate's sample time; the 30 ms after\n"
           "a change of a wheel's road friction left out); yaw = peak\n"
           "yaw-rate deviation (rad/s); ok = stopped, no lock > 150 ms and, on uniform straight roads, shorter than\n"
           "locked and (mu >= 0.5) within 1.15 x the bound (full braking); stop_tf = the truth-fed run's stop; eps / eps_tf =\n"
           "adhesion utilisation z_AL / k_M (UN R13-H Annex 6 App. 2) of this mode / truth-fed; mu_rms = worst\n"
           "wheel's mu_hat RMS error; vref_e = max |v_ref - vx| (m/s); fz_e%% = max load error, %% of static load.\n"
           "outputs: %s/<scenario>.csv, .png, summary.json\n", o.out_dir);
    return failures > 0 ? 1 : 0;
}
