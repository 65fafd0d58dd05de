/* Unit tests of the vehicle-state estimators (core/tfm_vse.h) on the
 * built-in calibration: configuration checks, argument handling, the load
 * transfer against its closed form, the friction sample at table grid
 * points (and above / below the table), the reference speed of free
 * rolling wheels, the dropout and stuck-at-zero checks, the missing-ax
 * fallback, no confident false low friction in cruise with drive torque,
 * no friction update at low speed, the stable-side upper bound of the
 * friction, gentle braking's slip cue telling wet from dry.  The closed-loop figures are in tests/host_sim/test_vse_harness.c. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <math.h>
#include <string.h>
#include <cmocka.h>

#include "tfm_blob.h"
#include "tfm_default_calibration.h"
#include "tfm_vse.h"

static tfm_blob_t g_blob;
static tfm_vse_t g_est;

static int setup(void **state)
{
    (void)state;
    return tfm_blob_validate(tfm_default_calibration, tfm_default_calibration_size, &g_blob) == TFM_BLOB_OK ? 0 : -1;
}

static void init_default(void)
{
    tfm_vse_config_t c;
    tfm_vse_default_config(&c);
    assert_int_equal(tfm_vse_init(&g_est, &g_blob, &c, NULL), TFM_VSE_OK);
    assert_int_equal(tfm_vse_background(&g_est), 1u); /* the gentle-braking cue's grids */
}

static void config_fields_are_checked(void **state)
{
    (void)state;
    tfm_vse_config_t c;
    uint32_t detail = 99u;
    tfm_vse_default_config(&c);
    assert_int_equal(tfm_vse_init(&g_est, &g_blob, &c, &detail), TFM_VSE_OK);
    assert_int_equal(detail, 0u);
    struct { int field; } cases[] = {{1}, {2}, {3}, {4}, {5}, {6}, {7}, {8}, {9}, {10}, {11}, {12}, {13}, {14}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        tfm_vse_default_config(&c);
        switch (cases[i].field) {
        case 1: c.mass_kg = 100; break;
        case 2: c.cg_to_front_q16 = c.wheelbase_q16; break;
        case 3: c.cg_height_q16 = 0; break;
        case 4: c.track_q16 = 0; break;
        case 5: c.roll_share_front_q16 = 70000; break;
        case 6: c.wheel_inertia_q16 = 0; break;
        case 7: c.radius_q28[2] = 1000; break;
        case 8: c.brake_gain_q16[1] = 0; break;
        case 9: c.driven_axle = 3u; break;
        case 10: c.tire_kpa_nom_q16 = 0; break;
        case 11: c.cy_rear_n_per_rad = 5; break;
        case 12: c.mu_init_q16 = 0; break;
        case 13: c.filter_shift = 0u; break;
        default: c.tone_teeth = 5u; break;
        }
        assert_int_equal(tfm_vse_init(&g_est, &g_blob, &c, &detail), TFM_VSE_ERR_CONFIG);
        assert_int_equal(detail, (uint32_t)cases[i].field);
    }
    tfm_vse_default_config(&c);
    assert_int_equal(tfm_vse_init(NULL, &g_blob, &c, &detail), TFM_VSE_ERR_NULL);
    assert_int_equal(tfm_vse_init(&g_est, NULL, &c, &detail), TFM_VSE_ERR_NULL);
    assert_int_equal(tfm_vse_init(&g_est, &g_blob, NULL, NULL), TFM_VSE_ERR_NULL);
    tfm_blob_t empty;
    memset(&empty, 0, sizeof empty);
    assert_int_equal(tfm_vse_init(&g_est, &empty, &c, &detail), TFM_VSE_ERR_TABLE);
    tfm_vse_default_config(NULL); /* no crash */
}

static void step_without_init_zeroes_the_output(void **state)
{
    (void)state;
    tfm_vse_t est;
    memset(&est, 0, sizeof est);
    tfm_vse_input_t in;
    memset(&in, 0, sizeof in);
    tfm_vse_output_t out;
    memset(&out, 0x5A, sizeof out);
    tfm_vse_step(&est, &in, &out);
    assert_int_equal(out.v_ref_q16, 0);
    assert_int_equal(out.wheel[3].status, 0u);
    tfm_vse_step(NULL, &in, &out);
    tfm_vse_step(&est, NULL, &out);
    tfm_vse_step(&est, &in, NULL);
    tfm_vse_reset(NULL);
    tfm_vse_reset(&est);
}

static void rolling_input(tfm_vse_input_t *in, double v, double ax)
{
    memset(in, 0, sizeof *in);
    for (uint32_t w = 0u; w < TFM_VSE_WHEELS; w++) {
        in->omega_q16[w] = (int32_t)lrint(v / 0.3103 * 65536.0);
        in->tire_kpa_q16[w] = 240 * 65536;
        in->valid |= TFM_VSE_IN_OMEGA(w) | TFM_VSE_IN_BRAKE(w) | TFM_VSE_IN_DRIVE(w) | TFM_VSE_IN_TIRE_P(w);
    }
    in->ax_q16 = (int32_t)lrint(ax * 65536.0);
    in->valid |= TFM_VSE_IN_AX | TFM_VSE_IN_AY | TFM_VSE_IN_YAW | TFM_VSE_IN_STEER | TFM_VSE_IN_MC;
}

static void loads_follow_the_closed_form(void **state)
{
    (void)state;
    init_default();
    tfm_vse_input_t in;
    tfm_vse_output_t out;
    rolling_input(&in, 20.0, -5.0);
    in.ay_q16 = 2 * 65536;
    tfm_vse_step(&g_est, &in, &out);
    const double m = 1450.0, g = 9.80665, a = 1.10, L = 2.65, b = L - a, h = 0.55, t = 1.55, phi = 38334.0 / 65536.0;
    const double dl = m * -5.0 * h / (2.0 * L);
    const double fz[4] = {m * g * b / (2 * L) - dl - m * 2.0 * h * phi / t, m * g * b / (2 * L) - dl + m * 2.0 * h * phi / t,
                          m * g * a / (2 * L) + dl - m * 2.0 * h * (1 - phi) / t, m * g * a / (2 * L) + dl + m * 2.0 * h * (1 - phi) / t};
    for (int w = 0; w < 4; w++) {
        assert_true(fabs(out.wheel[w].fz_q12 / 4096.0 - fz[w]) < 2.0);
    }
    /* a plausible hint is used, an implausible one refused */
    in.valid |= TFM_VSE_IN_FZ(0) | TFM_VSE_IN_FZ(1);
    in.fz_q12[0] = (int32_t)lrint(fz[0] * 1.2 * 4096.0);
    in.fz_q12[1] = 100 * 4096;
    tfm_vse_step(&g_est, &in, &out);
    assert_int_equal(out.wheel[0].fz_q12, in.fz_q12[0]);
    assert_true((out.wheel[0].status & TFM_VSE_W_FZ_INPUT) != 0u);
    assert_true((out.wheel[1].status & TFM_VSE_W_FZ_REJECTED) != 0u);
    assert_true(fabs(out.wheel[1].fz_q12 / 4096.0 - fz[1]) < 2.0);
}

static void mu_sample_inverts_the_curve_table(void **state)
{
    (void)state;
    init_default();
    const tfm_vse_mu_model_t *m = &g_est.mu;
    tfm_blob_table_t tb;
    assert_int_equal(tfm_blob_find_table(&g_blob, 32u, &tb), 0);
    const double lsb = 1.0 / (double)(1u << tb.frac_bits);
    /* at grid points: load breakpoint i, slip breakpoint k, mu breakpoint j */
    const uint32_t i = 6u, k = 17u;
    const double fz = m->load.breakpoints[i] / (double)(1 << (12 + m->load_shift));
    const double kappa = m->slip.breakpoints[k] / (double)(1 << (16 + m->slip_shift));
    for (uint32_t j = 0u; j < m->n_mu; j += 3u) {
        const double c = tb.data[(i * m->n_mu + j) * m->n_slip + k] * lsb;
        int32_t weight = -1;
        uint32_t fl = 99u;
        const int32_t mu = tfm_vse_mu_sample(m, (int32_t)lrint(-c * fz * 4096.0), (int32_t)lrint(fz * 4096.0),
                                             (int32_t)lrint(-kappa * 65536.0), 240 * 65536, 240 * 65536, 0u, &weight, &fl);
        const double mu_j = m->mu_bp[j] / (double)(1u << m->mu_frac);
        assert_true(fabs(mu / 65536.0 - mu_j) < 0.01);
        assert_true(weight >= 0 && weight <= 65536);
        assert_true((j == 0u) || ((fl & TFM_VSE_W_MU_BELOW) == 0u)); /* at mu_0 itself a 1-LSB tie */
    }
    int32_t weight = 0;
    uint32_t fl = 0u;
    int32_t mu = tfm_vse_mu_sample(m, -20000 * 4096, 4000 * 4096, -13107, 240 * 65536, 240 * 65536, 1u, &weight, &fl);
    assert_true((fl & TFM_VSE_W_MU_ABOVE) != 0u);
    assert_int_equal(mu, m->mu_bp[m->n_mu - 1u] >> (m->mu_frac - 16u));
    mu = tfm_vse_mu_sample(m, -40 * 4096, 4000 * 4096, -13107, 240 * 65536, 240 * 65536, 0u, &weight, &fl);
    assert_true((fl & TFM_VSE_W_MU_BELOW) != 0u);
    assert_true(mu > 0 && mu < m->mu_bp[0] >> (m->mu_frac - 16u));
    /* a driving slip reads the driving curve and gives a sample too */
    mu = tfm_vse_mu_sample(m, 2000 * 4096, 4000 * 4096, 6554, 260 * 65536, 240 * 65536, 0u, &weight, &fl);
    assert_true(mu > 0 && mu <= 2 * 65536);
}

static void free_rolling_reference_and_dropout(void **state)
{
    (void)state;
    init_default();
    tfm_vse_input_t in;
    tfm_vse_output_t out;
    for (int k = 0; k < 400; k++) {
        rolling_input(&in, 20.0, 0.0);
        tfm_vse_step(&g_est, &in, &out);
    }
    assert_true(fabs(out.v_ref_q16 / 65536.0 - 20.0) < 0.1);
    assert_true((out.status & TFM_VSE_V_FREE_ROLL) != 0u);
    for (int w = 0; w < 4; w++) {
        assert_int_equal(out.wheel[w].status & (TFM_VSE_W_SPEED_FAULT | TFM_VSE_W_BRAKE_FAULT), 0u);
    }
    rolling_input(&in, 20.0, 0.0);
    in.omega_q16[2] = 0;
    tfm_vse_step(&g_est, &in, &out);
    assert_true((out.wheel[2].status & TFM_VSE_W_SPEED_FAULT) != 0u);
    assert_int_equal(out.wheel[2].slip_q16, 0);
    assert_int_equal(out.wheel[2].fx_q12, 0);
    assert_true(fabs(out.v_ref_q16 / 65536.0 - 20.0) < 0.1);
    /* latched until reset */
    rolling_input(&in, 20.0, 0.0);
    tfm_vse_step(&g_est, &in, &out);
    assert_true((out.wheel[2].status & TFM_VSE_W_SPEED_FAULT) != 0u);
    tfm_vse_reset(&g_est);
    tfm_vse_step(&g_est, &in, &out);
    assert_int_equal(out.wheel[2].status & TFM_VSE_W_SPEED_FAULT, 0u);
}

/* A calibration switch while driving (tfm_vse_recalibrate): the friction
 * model equals a fresh init's on the new blob, the dynamic state carries on
 * (the steps after a switch to the same tables equal those of an estimator
 * that was not switched); a blob without the tables leaves est
 * uninitialized. */
static void recalibrate_keeps_the_vehicle_state(void **state)
{
    (void)state;
    tfm_vse_config_t c;
    tfm_vse_default_config(&c);
    static tfm_vse_t ref;
    assert_int_equal(tfm_vse_init(&g_est, &g_blob, &c, NULL), TFM_VSE_OK);
    assert_int_equal(tfm_vse_init(&ref, &g_blob, &c, NULL), TFM_VSE_OK);
    /* the init leaves the cue's grids to one background call */
    assert_int_equal(g_est.mu.cue_ready, 0u);
    assert_int_equal(tfm_vse_background(&g_est), 1u);
    assert_int_equal(tfm_vse_background(&g_est), 0u);
    assert_int_equal(tfm_vse_background(&ref), 1u);
    assert_int_equal(g_est.mu.cue_ready, 1u);
    tfm_vse_input_t in;
    tfm_vse_output_t out;
    tfm_vse_output_t out_ref;
    for (int k = 0; k < 300; k++) {
        rolling_input(&in, 25.0 - 0.005 * k, -5.0);
        tfm_vse_step(&g_est, &in, &out);
        tfm_vse_step(&ref, &in, &out_ref);
    }
    const int32_t v_before = out.v_ref_q16;
    assert_true(v_before > 20 * 65536);
    /* the same blob again: nothing changes, bit for bit */
    assert_int_equal(tfm_vse_recalibrate(&g_est, &g_blob, &c), TFM_VSE_OK);
    assert_int_equal(g_est.mu.cue_ready, 0u); /* the cue waits for its slice */
    assert_int_equal(tfm_vse_background(&g_est), 1u);
    assert_memory_equal(&g_est, &ref, sizeof g_est);
    for (int k = 0; k < 50; k++) {
        rolling_input(&in, 23.5 - 0.005 * k, -5.0);
        tfm_vse_step(&g_est, &in, &out);
        tfm_vse_step(&ref, &in, &out_ref);
        assert_memory_equal(&out, &out_ref, sizeof out);
    }
    assert_true(out.v_ref_q16 > 20 * 65536); /* no restart from zero */
    /* a blob without the curve tables: refused, est no longer runs */
    tfm_blob_t b2 = g_blob;
    b2.table_count = 0u;
    assert_int_equal(tfm_vse_recalibrate(&g_est, &b2, &c), TFM_VSE_ERR_TABLE);
    tfm_vse_step(&g_est, &in, &out);
    assert_int_equal(out.v_ref_q16, 0);
    assert_int_equal(tfm_vse_background(&g_est), 0u); /* not initialized: nothing pending */
    assert_int_equal(tfm_vse_background(NULL), 0u);
    /* NULL arguments */
    assert_int_equal(tfm_vse_recalibrate(NULL, &g_blob, &c), TFM_VSE_ERR_NULL);
    assert_int_equal(tfm_vse_recalibrate(&ref, NULL, &c), TFM_VSE_ERR_NULL);
    assert_int_equal(tfm_vse_recalibrate(&ref, &g_blob, NULL), TFM_VSE_ERR_NULL);
}

static void brake_pressure_stuck_at_zero_and_missing_ax(void **state)
{
    (void)state;
    init_default();
    tfm_vse_input_t in;
    tfm_vse_output_t out;
    for (int k = 0; k < 100; k++) {
        rolling_input(&in, 20.0, 0.0);
        tfm_vse_step(&g_est, &in, &out);
    }
    /* the driver brakes, wheel 0 runs at 6 % braking slip with its pressure
     * at 0 and constant speed (no torque-balance force): flagged after 25
     * of its slots (every 4 steps: 100 ms) */
    for (int k = 0; k < 104; k++) {
        rolling_input(&in, 20.0, 0.0);
        in.omega_q16[0] = (int32_t)lrint(20.0 * 0.94 / 0.3103 * 65536.0) + (k & 1) * 655; /* a live signal (not stuck) */
        in.mc_kpa_q16 = 5000 * 65536;
        for (int w = 1; w < 4; w++) {
            in.brake_kpa_q16[w] = 2000 * 65536;
        }
        tfm_vse_step(&g_est, &in, &out);
        if (k < 90) {
            assert_int_equal(out.wheel[0].status & TFM_VSE_W_BRAKE_FAULT, 0u);
        }
    }
    assert_true((out.wheel[0].status & TFM_VSE_W_BRAKE_FAULT) != 0u);
    for (int w = 1; w < 4; w++) {
        assert_int_equal(out.wheel[w].status & TFM_VSE_W_BRAKE_FAULT, 0u);
    }
    /* ax invalid: flagged, fixed-slope reference */
    rolling_input(&in, 20.0, 0.0);
    in.valid &= ~TFM_VSE_IN_AX;
    tfm_vse_step(&g_est, &in, &out);
    assert_true((out.status & TFM_VSE_V_NO_AX) != 0u);
    assert_int_equal(out.ax_q16, 0);
    /* no wheel speed at all: pure extrapolation, flagged */
    rolling_input(&in, 20.0, 0.0);
    in.valid &= ~0xFu;
    tfm_vse_step(&g_est, &in, &out);
    assert_true((out.status & TFM_VSE_V_NO_WHEELS) != 0u);
}


/* The friction model's own curve (the grids of tfm_vse_mu_model_t): the
 * braking |Fx|/Fz of axle a at road mu and slip |kappa| on the similar-curve
 * shape, P(mu) g(|kappa| / kappa_peak(mu)) (the test's road). */
static double grid1(const uint16_t *t, unsigned n, double x)
{
    const double xc = fmin(fmax(x, 0.0), (double)(n - 1u) - 1e-9);
    const unsigned i = (unsigned)xc;
    return t[i] + (t[i + 1u] - t[i]) * (xc - i);
}
static double model_curve(const tfm_vse_mu_model_t *m, unsigned a, double mu, double kappa)
{
    const double pk = grid1(m->peak_q14[a], TFM_VSE_MU_GRID, mu * 16.0) / 16384.0;
    const double kp = grid1(m->slip_peak_q16[a], TFM_VSE_MU_GRID, mu * 16.0) / 65536.0;
    return pk * grid1(m->shape_q14[a], TFM_VSE_SLIP_GRID, fabs(kappa) / kp * 8.0) / 16384.0;
}

/* Wheel speeds of a car at speed v on the estimator's own rolling radii
 * (out of a previous step), wheel w at slip kappa[w]. */
static void wheels_at(tfm_vse_input_t *in, const tfm_vse_output_t *out, double v, const double kappa[4])
{
    for (int w = 0; w < 4; w++) {
        const double r = out->wheel[w].radius_q28 / 268435456.0;
        in->omega_q16[w] = (int32_t)lrint(v * (1.0 + kappa[w]) / r * 65536.0);
    }
}

/* A fresh estimator after 300 steps of free rolling at v: *fz0 and *r0 the
 * load and rolling radius of wheel 0 it then uses. */
static void settle(double v, tfm_vse_input_t *in, tfm_vse_output_t *out, double *fz0, double *r0)
{
    init_default();
    for (int k = 0; k < 300; k++) {
        rolling_input(in, v, 0.0);
        tfm_vse_step(&g_est, in, out);
    }
    *fz0 = out->wheel[0].fz_q12 / 4096.0;
    *r0 = out->wheel[0].radius_q28 / 268435456.0;
}

/* Cruise and moderate acceleration with drive torque on the front axle (the
 * wheels' slip and force on the road mu 1 curve, up to 4 % slip, plus a
 * 0.5 % slip error of the driven wheels): mu_hat never falls below 0.8 of
 * the truth while its confidence is >= 0.5 (issue 17: no false low
 * friction), and in fact never below 0.95. */
static void cruise_with_drive_torque_never_a_confident_low_mu(void **state)
{
    (void)state;
    tfm_vse_input_t in;
    tfm_vse_output_t out;
    const double v = 25.0;
    double fz0 = 0.0, r0 = 0.0;
    settle(v, &in, &out, &fz0, &r0);
    double mu_min = 9.0;
    uint32_t drive_seen = 0u;
    for (int k = 0; k < 8000; k++) {
        /* slip ramps 0 .. 4 % and back over 4 s, twice */
        const double ph = (double)(k % 4000) / 2000.0;
        const double kappa = 0.04 * (ph < 1.0 ? ph : 2.0 - ph);
        const double f = model_curve(&g_est.mu, 0u, 1.0, kappa);
        const double ks[4] = {kappa + 0.005, kappa + 0.005, 0.0, 0.0};
        rolling_input(&in, v, 0.0);
        wheels_at(&in, &out, v, ks);
        for (int w = 0; w < 2; w++) {
            in.drive_nm_q12[w] = (int32_t)lrint(f * fz0 * r0 * 4096.0);
        }
        tfm_vse_step(&g_est, &in, &out);
        drive_seen |= out.status & TFM_VSE_V_DRIVE;
        for (int w = 0; w < 4; w++) {
            const double mu = out.wheel[w].mu_hat_q16 / 65536.0;
            if (out.wheel[w].mu_conf_q16 >= 32768) {
                assert_true(mu >= 0.8);
            }
            mu_min = fmin(mu_min, mu);
        }
    }
    assert_true(drive_seen != 0u);
    assert_true(mu_min >= 0.95);
}

/* Braking of wheel 0 at speed v: its slip ramps 0 .. kappa over 1 s and
 * holds, it carries the force of road mu_road on the model curve, and its
 * brake pressure is off by gain_err (the torque balance sees (1 + gain_err)
 * times the true torque); n steps after 300 of free rolling.  Returns the
 * lowest mu_hat of wheel 0; *updated: a friction update of wheel 0. */
static double braked_wheel(double v, double kappa, double mu_road, double gain_err, int n, uint32_t *updated)
{
    tfm_vse_input_t in;
    tfm_vse_output_t out;
    double fz0 = 0.0, r0 = 0.0;
    settle(v, &in, &out, &fz0, &r0);
    double mu_min = 9.0;
    *updated = 0u;
    for (int k = 0; k < n; k++) {
        const double kk = kappa * fmin(1.0, (double)k / 1000.0);
        const double f = model_curve(&g_est.mu, 0u, mu_road, kk);
        const double ks[4] = {-kk, 0.0, 0.0, 0.0};
        rolling_input(&in, v, 0.0);
        wheels_at(&in, &out, v, ks);
        in.omega_q16[0] += k & 1; /* a live signal */
        in.mc_kpa_q16 = 3000 * 65536;
        in.brake_kpa_q16[0] = (int32_t)lrint(f * fz0 * r0 / 0.26 * (1.0 + gain_err) * 65536.0);
        tfm_vse_step(&g_est, &in, &out);
        mu_min = fmin(mu_min, out.wheel[0].mu_hat_q16 / 65536.0);
        *updated |= out.wheel[0].status & TFM_VSE_W_MU_UPDATED;
    }
    return mu_min;
}

/* Below 6 m/s (and while a tooth period of the 48-tooth wheel exceeds the
 * filter's tau) the friction estimate holds: a wheel at 10 % slip carrying
 * the force of an icy road does not move it at 5 m/s; at 15 m/s the same
 * wheel lowers it to the ice's friction. */
static void no_friction_update_at_low_speed(void **state)
{
    (void)state;
    uint32_t upd = 0u;
    double mu = braked_wheel(5.0, 0.10, 0.15, 0.0, 1400, &upd);
    assert_true(mu == 1.0);
    assert_int_equal(upd, 0u);
    mu = braked_wheel(15.0, 0.10, 0.15, 0.0, 1400, &upd);
    print_message("15 m/s, ice: mu_hat %.3f\n", mu);
    assert_true(upd != 0u);
    assert_true(mu < 0.3 && mu >= 0.15 - 0.02);
}

/* A wheel braked up to 6 % slip on a wet road (mu 0.6, its peak slip about
 * there), on the stable side of the mu 1 curve: with the brake gain off by
 * +-10 % (inside the balance's 12.5 % error bound) mu_hat never falls below
 * the truth; the bound lowers it with an exact or low gain (to 0.85 / 0.70:
 * the bound is the force's and the slip's error bounds above the truth),
 * with the gain 10 % high it cannot tell 0.6 from 1.0 at this slip. */
static void stable_side_bound_lowers_mu_never_below_the_truth(void **state)
{
    (void)state;
    static const double errs[] = {-0.10, 0.0, 0.10};
    for (size_t i = 0; i < sizeof errs / sizeof errs[0]; i++) {
        uint32_t upd = 0u;
        const double mu = braked_wheel(20.0, 0.06, 0.6, errs[i], 1400, &upd);
        print_message("gain error %+.2f: mu_hat %.3f\n", errs[i], mu);
        assert_true(mu >= 0.6 - 0.02); /* the grids' interpolation */
        if (errs[i] <= 0.0) {
            assert_true(upd != 0u);
            assert_true(mu < 0.9);
        }
    }
}

/* The slip of wheel w's load fz at which the curve table of road mu needs
 * |Fx| / Fz = f (bisection on tfm_vse_mu_sample: at a fixed force the
 * inverted mu falls as the slip grows). */
static double slip_for(double f, double fz, double mu)
{
    double lo = 0.0005, hi = 0.10;
    for (int i = 0; i < 40; i++) {
        const double k = 0.5 * (lo + hi);
        int32_t weight = 0;
        uint32_t fl = 0u;
        const int32_t m = tfm_vse_mu_sample(&g_est.mu, (int32_t)lrint(-f * fz * 4096.0), (int32_t)lrint(fz * 4096.0),
                                            (int32_t)lrint(-k * 65536.0), 240 * 65536, 240 * 65536, 0u, &weight, &fl);
        if (m / 65536.0 > mu) {
            lo = k;
        } else {
            hi = k;
        }
    }
    return 0.5 * (lo + hi);
}

/* Gentle braking at 3.5 m/s^2 from 25 m/s (Mueller, Uchanski and Hedrick
 * 2003: <= 3.9 m/s^2) after `free_steps` of free rolling: each wheel at the
 * slip the curve table of road mu needs for f = 3.5 / g at its load, the
 * pressures those forces' (brake gain exact).  Returns the highest and
 * lowest mu_hat and the highest confidence of the four wheels after 1.5 s. */
static void gentle_braking(double mu_road, double mu_init, int free_steps, int cue_pending, double *mu_max,
                           double *mu_min, double *conf_max)
{
    init_default();
    if (mu_init != 1.0) {
        tfm_vse_config_t c;
        tfm_vse_default_config(&c);
        c.mu_init_q16 = (int32_t)lrint(mu_init * 65536.0);
        assert_int_equal(tfm_vse_init(&g_est, &g_blob, &c, NULL), TFM_VSE_OK);
        assert_int_equal(tfm_vse_background(&g_est), 1u);
    }
    if (cue_pending) {
        /* a calibration switch whose background slice has not run yet */
        tfm_vse_config_t c;
        tfm_vse_default_config(&c);
        assert_int_equal(tfm_vse_recalibrate(&g_est, &g_blob, &c), TFM_VSE_OK);
    }
    tfm_vse_input_t in;
    tfm_vse_output_t out;
    double v = 25.0;
    static const double zero[4] = {0.0, 0.0, 0.0, 0.0};
    rolling_input(&in, v, 0.0);
    tfm_vse_step(&g_est, &in, &out);
    for (int k = 1; k < free_steps; k++) {
        rolling_input(&in, v, 0.0);
        wheels_at(&in, &out, v, zero); /* on the estimator's radii, as in braking */
        tfm_vse_step(&g_est, &in, &out);
    }
    const double a = 3.5, f = a / 9.80665;
    for (int k = 0; k < 1500; k++) {
        const double ramp = fmin(1.0, (double)k / 40.0);   /* the pressure builds in 40 ms */
        double ks[4];
        rolling_input(&in, v, -a * ramp);
        for (int w = 0; w < 4; w++) {
            const double fz = out.wheel[w].fz_q12 / 4096.0;
            ks[w] = -slip_for(f * ramp, fz, mu_road);
            const double r = out.wheel[w].radius_q28 / 268435456.0;
            const double gain = (w < 2) ? 0.26 : 0.14;
            in.brake_kpa_q16[w] = (int32_t)lrint(f * ramp * fz * r / gain * 65536.0);
        }
        in.mc_kpa_q16 = 2000 * 65536;
        wheels_at(&in, &out, v, ks);
        for (int w = 0; w < 4; w++) {
            in.omega_q16[w] += k & 1; /* a live signal */
        }
        tfm_vse_step(&g_est, &in, &out);
        v -= a * ramp * 0.001;
    }
    *mu_max = 0.0;
    *mu_min = 9.0;
    *conf_max = 0.0;
    for (int w = 0; w < 4; w++) {
        *mu_max = fmax(*mu_max, out.wheel[w].mu_hat_q16 / 65536.0);
        *mu_min = fmin(*mu_min, out.wheel[w].mu_hat_q16 / 65536.0);
        *conf_max = fmax(*conf_max, out.wheel[w].mu_conf_q16 / 65536.0);
    }
}

/* Gentle braking tells a wet road (mu 0.6) from a dry one (mu 1.0) by the
 * slip the wheels need (the slip-slope cue, item 4 (e) of tfm_vse.h): after
 * 500 ms of free rolling every wheel's mu_hat falls below 0.8 on the wet
 * road and rises to >= 0.8 on the dry one from an initial 0.5, with a
 * confidence below 0.5 (a weak cue); without the free rolling that learns the slip offsets and the
 * coast-down the cue stays off (mu_hat holds its initial 1.0), and so it
 * does while its grids wait for tfm_vse_background after a switch. */
static void gentle_braking_tells_wet_from_dry(void **state)
{
    (void)state;
    double hi = 0.0, lo = 0.0, conf = 0.0;
    gentle_braking(0.6, 1.0, 500, 0, &hi, &lo, &conf);
    print_message("wet: mu_hat %.3f .. %.3f, confidence <= %.3f\n", lo, hi, conf);
    assert_true(hi < 0.8);
    assert_true(lo > 0.45);
    assert_true(conf > 0.0 && conf < 0.5);
    /* dry, from a low initial mu_hat: the cue raises it (it must act) */
    gentle_braking(1.0, 0.5, 500, 0, &hi, &lo, &conf);
    print_message("dry from mu_init 0.5: mu_hat %.3f .. %.3f, confidence <= %.3f\n", lo, hi, conf);
    assert_true(lo >= 0.8);
    assert_true(conf > 0.0 && conf < 0.5);
    gentle_braking(0.6, 1.0, 100, 0, &hi, &lo, &conf);
    assert_true(lo == 1.0 && hi == 1.0);
    gentle_braking(0.6, 1.0, 500, 1, &hi, &lo, &conf);
    assert_true(lo == 1.0 && hi == 1.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(config_fields_are_checked),
        cmocka_unit_test(step_without_init_zeroes_the_output),
        cmocka_unit_test(loads_follow_the_closed_form),
        cmocka_unit_test(mu_sample_inverts_the_curve_table),
        cmocka_unit_test(free_rolling_reference_and_dropout),
        cmocka_unit_test(brake_pressure_stuck_at_zero_and_missing_ax),
        cmocka_unit_test(recalibrate_keeps_the_vehicle_state),
        cmocka_unit_test(cruise_with_drive_torque_never_a_confident_low_mu),
        cmocka_unit_test(no_friction_update_at_low_speed),
        cmocka_unit_test(stable_side_bound_lowers_mu_never_below_the_truth),
        cmocka_unit_test(gentle_braking_tells_wet_from_dry),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
