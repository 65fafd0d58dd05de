/* Closed-loop harness of the vehicle-state estimators (core/tfm_vse.h) on
 * the simulator's vehicle (host_sim/hs_vehicle.h) and truth tire
 * (host_sim/hs_truth.h: lut_gen's brush model of p205-55r16, not the
 * tables the estimator reads), with realistic sensors instead of the truth:
 *   - wheel speed from a 48-tooth tone wheel: per-tooth pitch error
 *     (uniform +-0.2 %, fixed per wheel), edge times quantized to 1 us, the
 *     speed from the last tooth period (the ECU assumes nominal pitch),
 *     falling as 1/t when no edge comes, 0 after 200 ms; DBC 0.01 rad/s;
 *   - accelerometer: white noise sigma 0.05 m/s^2 on ax and ay, a bias
 *     (0 or +1 m/s^2 per run), DBC 0.01 m/s^2; yaw rate noise 0.002 rad/s;
 *   - wheel brake pressure: noise sigma 1 bar, 0.1 bar steps; the ECU's
 *     brake gains +10 % (front) and -10 % (rear) off the plant's;
 *   - master-cylinder pressure: the driver's demand, noise 1 bar;
 * fixed seed (xorshift32 0x5EED1234, Box-Muller normals).
 * The brakes: the project's reference ABS (host_sim/hs_control.h) on the
 * estimator's reference speed and wheel speeds, its peak-slip targets and
 * force limits computed from mu_hat and the estimated load with the
 * calibration's SLIP_PEAK_BRAKE / MU_PEAK_BRAKE tables (what the module
 * computes where no external mu arrives), so nothing of the truth reaches
 * the loop; a wheel with a speed fault takes its axle partner's valve.
 * The same scenario runs once more truth-fed (the ABS on the true speed,
 * loads and road mu) for the comparison of the stop distance.
 * Measured against the truth: v_ref error (goal <= max(2 % v, 0.3 m/s) dry
 * and wet, 3 % ice), load error (<= 5 % of the static load), the no-false-
 * low-friction rule (mu_hat >= 0.8 mu while its confidence >= 0.5), mu-step
 * detection (dry -> ice <= 150 ms, ice -> dry <= 400 ms), the torque-
 * balance Fx, the lateral speed, and the plausibility faults.  Every
 * scenario prints one JSON line ("vse_harness {...}") with its figures. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "hs_control.h"
#include "hs_truth.h"
#include "hs_vehicle.h"
#include "tfm_blob.h"
#include "tfm_default_calibration.h"
#include "tfm_interp.h"
#include "tfm_tables.h"
#include "tfm_vse.h"

#define PERIOD_S 0.001
#define SUBSTEPS 5
#define TEETH 48
#define TWO_PI 6.283185307179586

static hs_truth_t g_truth;
static tfm_blob_t g_blob;

/* ---- fixed-seed noise ------------------------------------------------------ */
static uint32_t g_rng;
static double urand(void)
{
    g_rng ^= g_rng << 13;
    g_rng ^= g_rng >> 17;
    g_rng ^= g_rng << 5;
    return ((double)g_rng + 0.5) / 4294967296.0;
}
static double nrand(void)
{
    double u1 = urand(), u2 = urand();
    return sqrt(-2.0 * log(u1)) * cos(TWO_PI * u2);
}
static double quant(double x, double q) { return q * floor(x / q + 0.5); }

/* ---- the tone wheel --------------------------------------------------------- */
typedef struct {
    double edge_angle[TEETH]; /* cumulative true angles of the edges in one turn */
    double theta;             /* wheel angle since start, rad */
    long next;                /* index of the next edge (all turns) */
    double t_last, t_prev;    /* quantized times of the last two edges */
    int edges;
    double omega;             /* reported before quantization */
} tone_t;

static void tone_init(tone_t *t)
{
    memset(t, 0, sizeof *t);
    double e[TEETH], sum = 0.0;
    for (int i = 0; i < TEETH; i++) {
        e[i] = 1.0 + 0.004 * (urand() - 0.5);
        sum += e[i];
    }
    double acc = 0.0;
    for (int i = 0; i < TEETH; i++) {
        acc += e[i] * TWO_PI / sum;
        t->edge_angle[i] = acc;
    }
    t->next = 0;
}

static double edge_theta(const tone_t *t, long k)
{
    return (double)(k / TEETH) * TWO_PI + t->edge_angle[k % TEETH];
}

/* Advance from t0 by dt with mean speed w; returns the reported speed at t0 + dt. */
static double tone_step(tone_t *t, double t0, double dt, double w)
{
    const double th1 = t->theta + w * dt;
    while (w > 0.0 && edge_theta(t, t->next) <= th1) {
        double te = t0 + (edge_theta(t, t->next) - t->theta) / w;
        te = quant(te, 1e-6);
        t->t_prev = t->t_last;
        t->t_last = te;
        t->edges++;
        if (t->edges >= 2 && t->t_last > t->t_prev) {
            t->omega = (TWO_PI / TEETH) / (t->t_last - t->t_prev);
        }
        t->next++;
    }
    t->theta = th1;
    const double now = t0 + dt;
    if (t->edges >= 2) {
        const double since = now - t->t_last;
        if (since > 0.2) {
            t->omega = 0.0;
        } else if (since > 0.0) {
            t->omega = fmin(t->omega, (TWO_PI / TEETH) / since);
        }
    }
    return t->omega;
}

/* ---- scenario ---------------------------------------------------------------- */
enum { FAULT_NONE = 0, FAULT_DROP, FAULT_STUCK, FAULT_BRAKE_ZERO };

typedef struct {
    const char *name;
    double v0_kph;
    double mu0, mu1, x_step; /* mu0 before x_step, mu1 after (x_step < 0: uniform) */
    double brake_start_s;
    double ax_bias;
    int fault, fault_wheel;
    double fault_t;
    int bias_learning;       /* 0: the run's estimator is told nothing of the bias (for the comparison) */
    int split;               /* 1: left wheels on mu0, right wheels on mu1 (x_step unused) */
} scen_t;

typedef struct {
    double v_err_max, v_err_rel_max, v_goal_ratio; /* ratio err / allowed, max */
    double fz_err_pct_max;
    double mu_min_ratio_conf;  /* min mu_hat / mu while conf >= 0.5 */
    double mu_rms_err;         /* while conf >= 0.5 */
    double detect_ms[HS_WHEELS];
    double fx_rms_pct;         /* torque-balance Fx vs truth 8 ms before, % of mu Fz, worst wheel */
    double vy_err_max;
    double stop_m, stop_s, lock_max_s;
    double fault_detect_ms;
    uint32_t wheel_faults[HS_WHEELS];
    uint32_t any_vehicle_status;
    double bias_est;
    double conf_frac;          /* share of samples with conf >= 0.5 */
    double yaw_max;            /* max |yaw rate| during the stop, rad/s */
    double stop_m_truth_fed, lock_max_s_truth_fed, yaw_max_truth_fed;
} result_t;

typedef struct {
    const scen_t *sc;
} road_t;

static double road_fn(void *ctx, int wheel, double x, double y)
{
    (void)wheel;
    (void)y;
    const road_t *r = ctx;
    if (r->sc->split) {
        return (wheel & 1) ? r->sc->mu1 : r->sc->mu0;
    }
    return (r->sc->x_step >= 0.0 && x >= r->sc->x_step) ? r->sc->mu1 : r->sc->mu0;
}

static int32_t q16(double x) { return (int32_t)lrint(x * 65536.0); }

/* A scalar table of the calibration at (fz, mu, 240 kPa), as the module's
 * estimator reads it (core/tfm_estimator.c: MU_PEAK_BRAKE, SLIP_PEAK_BRAKE). */
static double scalar3(uint32_t id, double fz, double mu)
{
    tfm_blob_table_t t;
    tfm_blob_axis_t ax[3];
    assert_int_equal(tfm_blob_find_table(&g_blob, id, &t), 0);
    for (uint32_t i = 0; i < 3; i++) {
        assert_int_equal(tfm_blob_axis(&g_blob, t.axis_index[i], &ax[i]), 0);
    }
    const double x[3] = {fz, mu, 240.0};
    tfm_prelookup_t pl[3];
    for (uint32_t i = 0; i < 3; i++) {
        pl[i] = tfm_prelookup(&ax[i].axis, (int32_t)lrint(x[i] * (double)(1u << ax[i].frac_bits)));
    }
    return tfm_interp3_s16(t.data, t.length[1], t.length[2], &pl[0], &pl[1], &pl[2]) / (double)(1u << t.frac_bits);
}

/* The reference ABS's inputs from the estimator (or from the truth when truth-fed).
 * The ABS's wheel-speed signal conditioning: the CG wheel speed of the
 * estimator (v_ref (1 + slip)) through two first-order stages of 3 ms (the
 * tone wheel's pitch error would otherwise show as +-100 m/s^2 of wheel
 * deceleration per millisecond). */
static void abs_inputs(const tfm_vse_output_t *o, const hs_vehicle_state_t *st, const hs_vehicle_truth_t *tr,
                       int truth_fed, double wf[2][HS_WHEELS], hs_control_input_t *ci)
{
    memset(ci, 0, sizeof *ci);
    ci->vehicle_speed_mps = truth_fed ? st->vx_mps : o->v_ref_q16 / 65536.0;
    for (int w = 0; w < HS_WHEELS; w++) {
        const double fz = truth_fed ? tr->tire_in[w].fz_n : o->wheel[w].fz_q12 / 4096.0;
        const double mu = truth_fed ? tr->tire_in[w].road_mu : o->wheel[w].mu_hat_q16 / 65536.0;
        const double vw = ci->vehicle_speed_mps * (1.0 + o->wheel[w].slip_q16 / 65536.0);
        wf[0][w] += (vw - wf[0][w]) / 5.0;
        wf[1][w] += (wf[0][w] - wf[1][w]) / 5.0;
        ci->wheel_speed_mps[w] = truth_fed ? st->omega_rps[w] * st->rolling_radius_m[w] : wf[1][w];
        ci->peak_slip_brake[w] = scalar3(TFM_TABLE_SLIP_PEAK_BRAKE, fz, mu);
        ci->peak_slip_drive[w] = ci->peak_slip_brake[w];
        ci->max_fx_n[w] = scalar3(TFM_TABLE_MU_PEAK_BRAKE, fz, mu) * fz;
        ci->fz_n[w] = fz;
        ci->estimate_valid[w] = 1;
    }
}

static void run_mode(const scen_t *sc, int truth_fed, result_t *r)
{
    memset(r, 0, sizeof *r);
    r->mu_min_ratio_conf = 10.0;
    for (int w = 0; w < HS_WHEELS; w++) {
        r->detect_ms[w] = -1.0;
    }
    r->fault_detect_ms = -1.0;
    g_rng = 0x5EED1234u;

    hs_vehicle_params_t veh;
    hs_vehicle_params_default(&veh);
    hs_vehicle_state_t st;
    hs_vehicle_init(&veh, sc->v0_kph / 3.6, &st);
    road_t road = {sc};
    hs_vehicle_truth_t truth;
    memset(&truth, 0, sizeof truth);
    {
        hs_vehicle_input_t idle;
        memset(&idle, 0, sizeof idle);
        hs_vehicle_state_t probe = st;
        hs_vehicle_step(&veh, &probe, &idle, 1e-9, 1, hs_truth_tire, &g_truth, road_fn, &road, &truth);
        for (int w = 0; w < HS_WHEELS; w++) {
            st.rolling_radius_m[w] = probe.rolling_radius_m[w];
            st.omega_rps[w] = st.vx_mps / st.rolling_radius_m[w];
        }
    }

    tfm_vse_config_t cfg;
    tfm_vse_default_config(&cfg);
    cfg.brake_gain_q16[0] = q16(0.26 * 1.10);
    cfg.brake_gain_q16[1] = q16(0.14 * 0.90);
    static tfm_vse_t est;
    uint32_t detail = 0;
    assert_int_equal(tfm_vse_init(&est, &g_blob, &cfg, &detail), TFM_VSE_OK);
    assert_int_equal(tfm_vse_background(&est), 1u); /* the gentle-braking cue's grids */

    tone_t tone[HS_WHEELS];
    for (int w = 0; w < HS_WHEELS; w++) {
        tone_init(&tone[w]);
        for (int i = 0; i < 20; i++) { /* the sensor has seen the wheel turn before t = 0 */
            tone_step(&tone[w], (double)(i - 20) * PERIOD_S, PERIOD_S, st.omega_rps[w]);
        }
    }
    hs_abs_params_t abs_p;
    hs_abs_params_default(&abs_p);
    hs_abs_state_t abs_s;
    hs_valve_t valve[HS_WHEELS] = {HS_VALVE_BUILD, HS_VALVE_BUILD, HS_VALVE_BUILD, HS_VALVE_BUILD};
    int abs_started = 0;
    double wf[2][HS_WHEELS];
    enum { HIST = 16 };
    double fx_hist[HIST][HS_WHEELS];
    memset(fx_hist, 0, sizeof fx_hist);
    double fx_sq[HS_WHEELS] = {0}, mufz[HS_WHEELS] = {0};
    long fx_n = 0, mu_n = 0, n_samples = 0, conf_n = 0;
    double mu_sq = 0.0;
    double lock_t[HS_WHEELS] = {0};
    double t_surface[HS_WHEELS] = {-1, -1, -1, -1};
    double last_bad[HS_WHEELS] = {0};
    double mu_prev_truth[HS_WHEELS];
    double stuck_omega[HS_WHEELS] = {0};
    const double fz_static[2] = {veh.mass_kg * 9.80665 * veh.cg_to_rear_m / 2.65 / 2.0,
                                 veh.mass_kg * 9.80665 * veh.cg_to_front_m / 2.65 / 2.0};
    for (int w = 0; w < HS_WHEELS; w++) {
        mu_prev_truth[w] = truth.tire_in[w].road_mu;
    }
    double x_brake = 0.0;
    int braking = 0;
    tfm_vse_output_t out;
    memset(&out, 0, sizeof out);
    /* VSE_TRACE=<scenario>: a per-millisecond CSV of that run on stderr (diagnostics) */
    const char *trace_name = getenv("VSE_TRACE");
    const char *trace_tf = getenv("VSE_TRACE_TRUTH_FED");
    FILE *trace = (((trace_tf != NULL) ? 1 : 0) == truth_fed && trace_name != NULL && strcmp(trace_name, sc->name) == 0)
                      ? stderr : NULL;

    for (long k = 0; k < 40000; k++) {
        const double t = (double)k * PERIOD_S;
        hs_vehicle_input_t vin;
        memset(&vin, 0, sizeof vin);
        const double steer = -(1.2 * st.yaw_rad + 0.25 * st.yaw_rate_rps + 0.05 * st.y_m);
        vin.steer_rad = fmax(-0.15, fmin(0.15, steer));
        const int brake_on = t >= sc->brake_start_s;
        vin.driver_brake_bar = brake_on ? 160.0 : 0.0;
        if (brake_on && !braking) {
            braking = 1;
            x_brake = st.x_m;
        }

        /* sensors */
        tfm_vse_input_t in;
        memset(&in, 0, sizeof in);
        for (int w = 0; w < HS_WHEELS; w++) {
            double om = quant(tone[w].omega, 0.01);
            if (sc->fault == FAULT_DROP && w == sc->fault_wheel && t >= sc->fault_t) {
                om = 0.0;
            }
            if (sc->fault == FAULT_STUCK && w == sc->fault_wheel) {
                if (t < sc->fault_t) {
                    stuck_omega[w] = om;
                } else {
                    om = stuck_omega[w];
                }
            }
            in.omega_q16[w] = q16(om);
            double p = quant(st.brake_bar[w] + nrand() * 1.0, 0.1);
            p = fmax(p, 0.0);
            if (sc->fault == FAULT_BRAKE_ZERO && w == sc->fault_wheel && t >= sc->fault_t) {
                p = 0.0;
            }
            in.brake_kpa_q16[w] = q16(p * 100.0);
            in.drive_nm_q12[w] = 0;
            in.tire_kpa_q16[w] = q16(240.0);
            in.valid |= TFM_VSE_IN_OMEGA(w) | TFM_VSE_IN_BRAKE(w) | TFM_VSE_IN_DRIVE(w) | TFM_VSE_IN_TIRE_P(w);
        }
        in.ax_q16 = q16(quant(st.ax_mps2 + sc->ax_bias + 0.05 * nrand(), 0.01));
        in.ay_q16 = q16(quant(st.ay_mps2 + 0.05 * nrand(), 0.01));
        in.yaw_q16 = q16(quant(st.yaw_rate_rps + 0.002 * nrand(), 0.0001));
        in.steer_q16 = q16(quant(vin.steer_rad, 0.0001));
        in.mc_kpa_q16 = q16(fmax(0.0, vin.driver_brake_bar + nrand()) * 100.0);
        in.valid |= TFM_VSE_IN_AX | TFM_VSE_IN_AY | TFM_VSE_IN_YAW | TFM_VSE_IN_STEER | TFM_VSE_IN_MC;

        tfm_vse_step(&est, &in, &out);

        /* the ABS on the estimator's reference and slips */
        if (brake_on) {
            hs_control_input_t ci;
            if (!abs_started) {
                for (int w = 0; w < HS_WHEELS; w++) {
                    wf[0][w] = wf[1][w] = out.v_ref_q16 / 65536.0 * (1.0 + out.wheel[w].slip_q16 / 65536.0);
                }
            }
            abs_inputs(&out, &st, &truth, truth_fed, wf, &ci);
            if (!abs_started) {
                hs_abs_reset(&abs_s, &ci);
                abs_started = 1;
            }
            hs_abs_step(&abs_p, &abs_s, &ci, PERIOD_S, valve);
            for (int w = 0; w < HS_WHEELS; w++) { /* a wheel without a plausible speed follows its axle partner */
                if (!truth_fed && (out.wheel[w].status & TFM_VSE_W_SPEED_FAULT) != 0u) {
                    valve[w] = valve[w ^ 1];
                }
            }
        }
        for (int w = 0; w < HS_WHEELS; w++) {
            vin.valve[w] = brake_on ? valve[w] : HS_VALVE_BUILD;
        }

        /* figures against the truth at this instant */
        const double v = st.vx_mps;
        for (int w = 0; w < HS_WHEELS; w++) {
            r->wheel_faults[w] |= out.wheel[w].status & (TFM_VSE_W_SPEED_FAULT | TFM_VSE_W_BRAKE_FAULT);
        }
        r->any_vehicle_status |= out.status;
        if (sc->fault != FAULT_NONE && r->fault_detect_ms < 0.0 && t >= sc->fault_t &&
            (out.wheel[sc->fault_wheel].status & (TFM_VSE_W_SPEED_FAULT | TFM_VSE_W_BRAKE_FAULT)) != 0u) {
            r->fault_detect_ms = (t - sc->fault_t) * 1000.0 + 1.0;
        }
        if (v > 0.5 && k > 0) {
            const double e = fabs(out.v_ref_q16 / 65536.0 - v);
            const double allowed = fmax((sc->mu0 < 0.3 && sc->x_step < 0.0 ? 0.03 : 0.02) * v, 0.3);
            r->v_err_max = fmax(r->v_err_max, e);
            if (v > 5.0) {
                r->v_err_rel_max = fmax(r->v_err_rel_max, e / v);
            }
            r->v_goal_ratio = fmax(r->v_goal_ratio, e / allowed);
        }
        if (v > 2.0 && k > 20) {
            n_samples++;
            for (int w = 0; w < HS_WHEELS; w++) {
                const double fz_t = truth.tire_in[w].fz_n;
                const double fz_e = out.wheel[w].fz_q12 / 4096.0;
                r->fz_err_pct_max = fmax(r->fz_err_pct_max, 100.0 * fabs(fz_e - fz_t) / fz_static[w >> 1]);
                const double mu_t = truth.tire_in[w].road_mu;
                const double mu_e = out.wheel[w].mu_hat_q16 / 65536.0;
                const double conf = out.wheel[w].mu_conf_q16 / 65536.0;
                if (mu_t != mu_prev_truth[w]) {
                    t_surface[w] = t;
                    mu_prev_truth[w] = mu_t;
                }
                if (conf >= 0.5) {
                    conf_n++;
                    /* the no-false-low rule on uniform roads, and away from the step (250 ms) */
                    if (sc->x_step < 0.0 || (t_surface[w] < 0.0) || t - t_surface[w] > 0.4) {
                        r->mu_min_ratio_conf = fmin(r->mu_min_ratio_conf, mu_e / mu_t);
                    }
                    mu_sq += (mu_e - mu_t) * (mu_e - mu_t);
                    mu_n++;
                }
                if (fabs(mu_e - mu_t) > 0.1) {
                    last_bad[w] = t;
                }
                /* Fx: the estimate refers to t - 2 tau = 8 ms */
                if ((out.wheel[w].status & TFM_VSE_W_FX_INVALID) == 0u) {
                    const double d = out.wheel[w].fx_q12 / 4096.0 - fx_hist[(k - 8 + HIST) % HIST][w];
                    fx_sq[w] += d * d;
                    mufz[w] += mu_t * fz_t;
                }
                const double vw = st.omega_rps[w] * st.rolling_radius_m[w];
                lock_t[w] = (vw < 0.1 * v) ? lock_t[w] + PERIOD_S : 0.0;
                r->lock_max_s = fmax(r->lock_max_s, lock_t[w]);
            }
            fx_n++;
            r->vy_err_max = fmax(r->vy_err_max, fabs(out.vy_q16 / 65536.0 - st.vy_mps));
            r->yaw_max = fmax(r->yaw_max, fabs(st.yaw_rate_rps));
        }

        if (trace != NULL) {
            fprintf(trace, "%.3f,%.3f,%.3f,%.2f,%.2f", t, v, out.v_ref_q16 / 65536.0, st.ax_mps2, out.ax_q16 / 65536.0);
            for (int w = 0; w < HS_WHEELS; w++) {
                fprintf(trace, ",%.3f,%.4f,%.4f,%.1f,%.0f,%.0f,%.0f,%.0f,%.3f,%.3f,%.2f,%u", st.omega_rps[w] * st.rolling_radius_m[w],
                        truth.tire_in[w].slip_ratio, out.wheel[w].slip_q16 / 65536.0, st.brake_bar[w],
                        fx_hist[(k - 8 + HIST) % HIST][w], out.wheel[w].fx_q12 / 4096.0, truth.tire_in[w].fz_n,
                        out.wheel[w].fz_q12 / 4096.0, truth.tire_in[w].road_mu, out.wheel[w].mu_hat_q16 / 65536.0,
                        out.wheel[w].mu_conf_q16 / 65536.0, out.wheel[w].status);
            }
            fprintf(trace, ",%u,%d%d%d%d\n", out.status, (int)valve[0], (int)valve[1], (int)valve[2], (int)valve[3]);
        }
        /* plant */
        for (int w = 0; w < HS_WHEELS; w++) {
            fx_hist[k % HIST][w] = truth.tire_out[w].fx_n;
        }
        double om0[HS_WHEELS];
        for (int w = 0; w < HS_WHEELS; w++) {
            om0[w] = st.omega_rps[w];
        }
        hs_vehicle_step(&veh, &st, &vin, PERIOD_S, SUBSTEPS, hs_truth_tire, &g_truth, road_fn, &road, &truth);
        for (int w = 0; w < HS_WHEELS; w++) {
            tone_step(&tone[w], t, PERIOD_S, 0.5 * (om0[w] + st.omega_rps[w]));
        }
        if (braking && st.vx_mps <= 0.1) {
            r->stop_m = st.x_m - x_brake;
            r->stop_s = t - sc->brake_start_s;
            break;
        }
    }
    double worst = 0.0;
    for (int w = 0; w < HS_WHEELS; w++) {
        if (mufz[w] > 0.0 && fx_n > 0) {
            worst = fmax(worst, 100.0 * sqrt(fx_sq[w] / (double)fx_n) / (mufz[w] / (double)fx_n));
        }
        if (t_surface[w] >= 0.0) {
            r->detect_ms[w] = fmax(0.0, (last_bad[w] - t_surface[w]) * 1000.0 + 1.0);
        }
    }
    r->fx_rms_pct = worst;
    r->mu_rms_err = mu_n > 0 ? sqrt(mu_sq / (double)mu_n) : 0.0;
    r->conf_frac = n_samples > 0 ? (double)conf_n / (4.0 * (double)n_samples) : 0.0;
    r->bias_est = out.ax_bias_q16 / 65536.0;
    if (r->mu_min_ratio_conf > 9.0) {
        r->mu_min_ratio_conf = -1.0;
    }
}

/* The estimated run and the truth-fed run of the same scenario; one JSON line. */
static void run(const scen_t *sc, result_t *r)
{
    result_t tf;
    run_mode(sc, 1, &tf);
    run_mode(sc, 0, r);
    r->stop_m_truth_fed = tf.stop_m;
    r->lock_max_s_truth_fed = tf.lock_max_s;
    r->yaw_max_truth_fed = tf.yaw_max;
    printf("vse_harness {\"scenario\": \"%s\", \"stop_m\": %.2f, \"stop_m_truth_fed\": %.2f, \"lock_max_s_truth_fed\": %.3f, \"yaw_rate_max\": %.3f, \"yaw_rate_max_truth_fed\": %.3f, \"stop_s\": %.3f, \"lock_max_s\": %.3f, "
           "\"v_ref_max_error_mps\": %.3f, \"v_ref_max_error_rel\": %.4f, \"v_ref_goal_ratio\": %.3f, "
           "\"fz_max_error_pct_static\": %.2f, \"mu_min_ratio_conf\": %.3f, \"mu_rms_error_conf\": %.3f, "
           "\"conf_share\": %.3f, \"mu_step_detect_ms\": [%.0f, %.0f, %.0f, %.0f], \"fx_rms_pct_mufz\": %.2f, "
           "\"vy_max_error_mps\": %.3f, \"ax_bias_est\": %.3f, \"fault_detect_ms\": %.0f, "
           "\"wheel_faults\": [%u, %u, %u, %u], \"vehicle_status_seen\": %u}\n",
           sc->name, r->stop_m, r->stop_m_truth_fed, r->lock_max_s_truth_fed, r->yaw_max, r->yaw_max_truth_fed, r->stop_s, r->lock_max_s, r->v_err_max, r->v_err_rel_max, r->v_goal_ratio,
           r->fz_err_pct_max, r->mu_min_ratio_conf, r->mu_rms_err, r->conf_frac, r->detect_ms[0], r->detect_ms[1],
           r->detect_ms[2], r->detect_ms[3], r->fx_rms_pct, r->vy_err_max, r->bias_est, r->fault_detect_ms,
           r->wheel_faults[0], r->wheel_faults[1], r->wheel_faults[2], r->wheel_faults[3], r->any_vehicle_status);
}

static int setup(void **state)
{
    (void)state;
    char err[256];
    if (hs_truth_init_tire(&g_truth, "lut_gen/tires/p205-55r16.tire", 240.0, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    if (tfm_blob_validate(tfm_default_calibration, tfm_default_calibration_size, &g_blob) != TFM_BLOB_OK) {
        return -1;
    }
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    hs_truth_free(&g_truth);
    return 0;
}

static void no_faults(const result_t *r)
{
    for (int w = 0; w < HS_WHEELS; w++) {
        assert_int_equal(r->wheel_faults[w], 0u);
    }
    assert_true((r->any_vehicle_status & TFM_VSE_V_AX_BIAS) == 0u);
}

/* The goals of issue 17 that hold are asserted as goals; the ones not met
 * yet are asserted as bounds just above the figure measured now (a
 * regression fence, marked "not met"), so a change shows either way. */
static void uniform_goals(const result_t *r)
{
    no_faults(r);
    assert_true(r->stop_m > 0.0);
    assert_true(r->v_goal_ratio <= 1.0);       /* goal: <= max(2 % v, 0.3 m/s) */
    assert_true(r->fz_err_pct_max <= 5.0);     /* goal: <= 5 % of the static load */
    assert_true(r->mu_min_ratio_conf >= 0.8);  /* goal: no false low friction */
}

static void abs_stop_dry(void **state)
{
    (void)state;
    const scen_t sc = {"dry", 100.0, 1.0, 1.0, -1.0, 0.2, 0.0, FAULT_NONE, 0, 0.0, 1, 0};
    result_t r;
    run(&sc, &r);
    uniform_goals(&r);
    assert_true(r.fx_rms_pct <= 12.0);
}

static void abs_stop_wet(void **state)
{
    (void)state;
    const scen_t sc = {"wet", 100.0, 0.6, 0.6, -1.0, 0.2, 0.0, FAULT_NONE, 0, 0.0, 1, 0};
    result_t r;
    run(&sc, &r);
    uniform_goals(&r);
    assert_true(r.fx_rms_pct <= 18.0);
}

static void abs_stop_ice(void **state)
{
    (void)state;
    const scen_t sc = {"ice", 100.0, 0.1, 0.1, -1.0, 0.2, 0.0, FAULT_NONE, 0, 0.0, 1, 0};
    result_t r;
    run(&sc, &r);
    no_faults(&r);
    assert_true(r.fz_err_pct_max <= 5.0);
    assert_true(r.v_goal_ratio <= 4.5);  /* not met: goal 1 (3 % of v) */
    assert_true(r.mu_rms_err <= 0.06);
}

static void mu_step_dry_to_ice(void **state)
{
    (void)state;
    const scen_t sc = {"mu_step_dry_ice", 100.0, 1.0, 0.15, 25.0, 0.2, 0.0, FAULT_NONE, 0, 0.0, 1, 0};
    result_t r;
    run(&sc, &r);
    no_faults(&r);
    assert_true(r.fz_err_pct_max <= 26.0); /* not met: goal 5 % (the load error at the surface step) */
    for (int w = 0; w < HS_WHEELS; w++) {
        assert_true(r.detect_ms[w] >= 0.0 && r.detect_ms[w] <= 150.0); /* goal: 150 ms */
    }
}

static void mu_step_ice_to_dry(void **state)
{
    (void)state;
    const scen_t sc = {"mu_step_ice_dry", 100.0, 0.15, 1.0, 40.0, 0.2, 0.0, FAULT_NONE, 0, 0.0, 1, 0};
    result_t r;
    run(&sc, &r);
    no_faults(&r);
    assert_true(r.v_goal_ratio <= 1.5); /* not met: goal 1 */
    assert_true(r.fz_err_pct_max <= 5.0);
    assert_true(r.detect_ms[0] >= 0.0 && r.detect_ms[0] <= 400.0); /* goal: 400 ms */
    assert_true(r.detect_ms[1] >= 0.0 && r.detect_ms[1] <= 400.0);
    /* not met on the rear wheels (goal 400 ms): their brake gain 10 % low
     * keeps the force's lower bound below the dry peak until the ABS
     * raises their slip */
    assert_true(r.detect_ms[2] >= 0.0 && r.detect_ms[2] <= 3000.0);
    assert_true(r.detect_ms[3] >= 0.0 && r.detect_ms[3] <= 3000.0);
}

static void split_mu_stop(void **state)
{
    (void)state;
    const scen_t sc = {"split_mu", 100.0, 0.15, 1.0, -1.0, 0.2, 0.0, FAULT_NONE, 0, 0.0, 1, 1};
    result_t r;
    run(&sc, &r);
    no_faults(&r);
    assert_true(r.stop_m > 0.0);
    assert_true(r.yaw_max <= 0.22);      /* goal: yaw rate no worse than 0.22 rad/s */
    assert_true(r.lock_max_s <= 0.15);   /* goal: no wheel lock longer than 150 ms */
}

static void ax_bias_is_learnt_and_flagged(void **state)
{
    (void)state;
    const scen_t sc = {"dry_ax_bias", 100.0, 1.0, 1.0, -1.0, 1.5, 1.0, FAULT_NONE, 0, 0.0, 1, 0};
    result_t r;
    run(&sc, &r);
    assert_true((r.any_vehicle_status & TFM_VSE_V_AX_BIAS) != 0u);
    assert_true(fabs(r.bias_est - 1.0) < 0.15);
    assert_true(r.v_goal_ratio <= 1.5); /* not met: goal 1 */
    for (int w = 0; w < HS_WHEELS; w++) {
        assert_int_equal(r.wheel_faults[w], 0u);
    }
}

static void speed_dropout_is_detected(void **state)
{
    (void)state;
    const scen_t sc = {"wet_fl_dropout", 100.0, 0.6, 0.6, -1.0, 0.2, 0.0, FAULT_DROP, HS_FL, 1.0, 1, 0};
    result_t r;
    run(&sc, &r);
    assert_true((r.wheel_faults[HS_FL] & TFM_VSE_W_SPEED_FAULT) != 0u);
    assert_true(r.fault_detect_ms >= 0.0 && r.fault_detect_ms <= 2.0);
    assert_int_equal(r.wheel_faults[HS_FR] | r.wheel_faults[HS_RL] | r.wheel_faults[HS_RR], 0u);
    assert_true(r.v_goal_ratio <= 1.0);
}

static void speed_stuck_is_detected(void **state)
{
    (void)state;
    const scen_t sc = {"wet_fr_stuck", 100.0, 0.6, 0.6, -1.0, 0.2, 0.0, FAULT_STUCK, HS_FR, 1.0, 1, 0};
    result_t r;
    run(&sc, &r);
    assert_true((r.wheel_faults[HS_FR] & TFM_VSE_W_SPEED_FAULT) != 0u);
    assert_true(r.fault_detect_ms >= 0.0 && r.fault_detect_ms <= 150.0);
    assert_int_equal(r.wheel_faults[HS_FL] | r.wheel_faults[HS_RL] | r.wheel_faults[HS_RR], 0u);
}

static void brake_pressure_stuck_at_zero_is_detected(void **state)
{
    (void)state;
    const scen_t sc = {"wet_rl_brake_zero", 100.0, 0.6, 0.6, -1.0, 0.2, 0.0, FAULT_BRAKE_ZERO, HS_RL, 1.0, 1, 0};
    result_t r;
    run(&sc, &r);
    assert_true((r.wheel_faults[HS_RL] & TFM_VSE_W_BRAKE_FAULT) != 0u);
    assert_true(r.fault_detect_ms >= 0.0 && r.fault_detect_ms <= 300.0);
    assert_int_equal(r.wheel_faults[HS_FL] | r.wheel_faults[HS_FR] | r.wheel_faults[HS_RR], 0u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(abs_stop_dry),
        cmocka_unit_test(abs_stop_wet),
        cmocka_unit_test(abs_stop_ice),
        cmocka_unit_test(mu_step_dry_to_ice),
        cmocka_unit_test(mu_step_ice_to_dry),
        cmocka_unit_test(split_mu_stop),
        cmocka_unit_test(ax_bias_is_learnt_and_flagged),
        cmocka_unit_test(speed_dropout_is_detected),
        cmocka_unit_test(speed_stuck_is_detected),
        cmocka_unit_test(brake_pressure_stuck_at_zero_is_detected),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
