/**
 * @file tfm_vse.c
 * @brief Vehicle-state estimators (tfm_vse.h): reference speed, radius
 *        adaptation, accelerometer bias, wheel loads, torque-balance Fx,
 *        lateral speed, plausibility; the schedule of the step.
 *
 * Schedule of one step (tfm_vse_step; the instruction count depends only
 * on the slot s = step count mod TFM_VSE_SLOTS, never on input values):
 *  every step, each wheel: plausibility counters (dropout, unchanged
 *      value), the torque's sensor-delay line, the two filter stages on
 *      Omega and the net torque, the load, the CG speed and the slip
 *      against the reference;
 *  every step: the reference speed and its reciprocal (one hardware
 *      division), free rolling, the lateral speed;
 *  slot s (wheel s, every 4 ms): the sensor delay (one division),
 *      1/r (one Newton step), dOmega/dt and the torque-balance Fx, the slip
 *      at the force's instant, the stuck-signal and brake-pressure checks,
 *      the friction update (tfm_vse_mu.c) and the radius adaptation; slot 0
 *      also the accelerometer-bias update.
 * Parts (out-of-line functions, VSE_PHASE, in this order; make bench-vse
 * counts each): inputs (with the four loads), wheels_fast, vehicle (the
 * mean wheel speed) with its reference, wheels_out (the slips and the
 * wheels' held outputs) and free_rolling, wheel_slot, tfm_vse_mu_update,
 * wheel_slot_end, lateral.
 *
 * Equations (tfm_vse.h names the methods and their sources):
 *  wheel speed at the CG:  v_i = Omega_i r_i (1 + delta^2/2 front) + r_yaw y_i
 *      (the wheel-centre speed along the heading of a steered wheel is
 *      vx_i cos(delta) to first order in the side slip, vx_i = vx - r y_i;
 *      ISO 8855 kinematics of the planar two-track model);
 *  reference (per 1 ms): v_pred = v + ax dt;
 *      braking: v = clamp(max_i v_i, v_pred - m_slow dt, v_pred + m_fast dt),
 *      driving: v = clamp(min, v_pred - m_fast dt, v_pred + m_slow dt) with
 *      min = fastest non-driven wheel (2WD) or slowest wheel (4WD);
 *      the slow side is v_pred itself while every wheel slips (the selected
 *      wheel more than 0.15 m/s + 1 % beyond v_pred), for at most 2 s, then
 *      m_slow again; at standstill (every wheel < 0.3 m/s for 300 ms) v is
 *      held within 0.3 m/s of the fastest wheel (no extrapolation runs
 *      away).  m_fast 3 m/s^2, m_slow 0.2 m/s^2; without ax both are
 *      9.81 m/s^2 around v (the classic fixed-slope reference);
 *  ax bias (free rolling: for 200 ms no brake torque, master cylinder
 *      < 5 bar and |T_drive| < 50 N m; four plausible
 *      wheels within 0.5 m/s, v > 5 m/s): b += (ax_f - mean(dOmega_i r_i) - b) / 64
 *      every 4 ms (ax_f through the same two filter stages as Omega);
 *  radius factors (free rolling, |yaw| < 0.05 rad/s): r_i += r_i (mean v - v_i) / v / 256
 *      every 4 ms, held within +-10 % of nominal; 1/r_i by one Newton step
 *      x <- x (2 - r x) every 4 ms (r moves by < 0.1 % in that time);
 *  loads: Fz = Fz_static -/+ m h ax / (2L) -/+ m h phi ay / t (tfm_vse.h);
 *  torque balance: Fx = (T2 - J dOmega/dt) / r with T2 = (T_drive - k p)
 *      through the two stages; the filter states x1 += (u - x1) 2^-n,
 *      x2 += (x1 - x2) 2^-n, dOmega/dt = (x1 - x2) / tau (= dx2/dt);
 *      its error bound for the friction update e = (|T2| + |J dOmega/dt|) / 8 / r
 *      (a brake-gain error up to 12.5 %, the same share of the inertia term);
 *  lateral: vy += dt (ay - r v + w (vy_ss - vy) / 0.25 s), w = 1 - |ay| / 4 m/s^2.
 * Ranges: the inputs are clamped to the header's ranges and the
 * intermediate values held in the ranges named at each operation, so no
 * product or sum overflows (vse_mulr / vse_asr, tfm_vse_priv.h).
 */
#include <stddef.h>
#include <string.h>

#include "tfm_fixp.h"
#include "tfm_vse_priv.h"

#define G_Q16           642689      /* 9.80665 m/s^2 */
#define DT_Q24_PER_Q16  4294967     /* 0.001 s * 2^32: x_q16 * this >> 24 = x dt in Q8.24 */
#define M_FAST_DT_Q24   50332       /* 3 m/s^2 * 1 ms toward free rolling, m/s Q8.24 */
#define M_SLOW_DT_Q24   3355        /* 0.2 m/s^2 * 1 ms toward slip */
#define G_DT_Q24        164528      /* 9.80665 m/s^2 * 1 ms (no ax) */
#define BAND_Q16        9830        /* all-slip band 0.15 m/s ... */
#define BAND_REL_Q16    655         /* ... + 1 % */
#define ALL_SLIP_MAX    2000u       /* steps of extrapolation before the slow side opens */
#define STILL_Q16       19661       /* standstill: every wheel below 0.3 m/s ... */
#define STILL_STEPS     300u        /* ... for 300 steps */
#define FREE_STEPS      200u        /* free rolling: no brake, no drive torque for 200 steps */
#define OMEGA_DROP_MIN_Q16 (20 * 65536) /* dropout test above 20 rad/s */
#define STUCK_STEPS     50u
#define BRAKE_COUNT     25u         /* slots (4 ms) of the stuck-at-zero pattern, net */
#define COUNT_SAT       60000u
#define V_MIN_Q16       65536       /* 1 m/s: reciprocal floor, force validity */
#define V_MU_Q16        (3 * 65536) /* plausibility above 3 m/s */
#define V_FRICTION_Q16  (6 * 65536) /* friction updates above 6 m/s (below: a confident false low in the
                                       closed loop at 3..5 m/s, the tooth period near the filter's tau) */
#define KERR_Q16        328         /* slip error bound of the friction update: 0.5 % ... */
#define V_ERR_Q16       9830        /* ... + 0.15 m/s of reference-speed error over v */
#define V_FREE_Q16      (5 * 65536)
#define MC_BRAKING_Q16  (1000 * 65536) /* 10 bar */
#define P_ZERO_Q16      (100 * 65536)  /* 1 bar */
#define MC_OFF_Q16      (500 * 65536)  /* 5 bar: below, the driver is not braking */
#define T_BRAKE_ON_Q12  (300 * 4096) /* sum of the four: below ~3 bar each (sensor noise) */
#define T_DRIVE_ON_Q12  (50 * 4096)
#define T_MAX_Q12       (32768 * 4096) /* |net torque| held below 32768 N m */
#define DW_MAX_Q16      (64 * 65536)   /* |x1 - x2| held below 64 rad/s */
#define DOMEGA_MAX_Q16  (8192 * 65536) /* |dOmega/dt| held below 8192 rad/s^2 */
#define BIAS_FLAG_Q16   32768       /* 0.5 m/s^2 */
#define BIAS_MAX_Q16    (2 * 65536) /* learnt bias held within +-2 m/s^2 */
#define VSE_SPEED_MAX_Q16 (100 * 65536) /* |v_ref|, |vy| <= 100 m/s */
#define KAPPA_MIN_Q16   328         /* 0.5 % slip: below, no friction sample */
#define FZ_MIN_Q12      (500 * 4096)
/* bit positions of TFM_VSE_IN_* (of wheel 0: + w for wheel w) and TFM_VSE_W_* */
#define IN_AX_BIT       20u
#define IN_AY_BIT       21u
#define IN_YAW_BIT      22u
#define IN_STEER_BIT    23u
#define IN_MC_BIT       24u
#define W_SPEED_FAULT_BIT 0u
#define W_BRAKE_FAULT_BIT 1u
#define WK_AX_VALID     4u   /* vse_work_t.plausible: ax valid */
#define V_FREE_ROLL_BIT 6u   /* TFM_VSE_V_FREE_ROLL */

void tfm_vse_default_config(tfm_vse_config_t *cfg)
{
    if (cfg != NULL) {
        (void)memset(cfg, 0, sizeof *cfg);
        cfg->mass_kg = 1450;
        cfg->cg_to_front_q16 = 72090;     /* 1.10 m */
        cfg->wheelbase_q16 = 173670;      /* 2.65 m */
        cfg->cg_height_q16 = 36045;       /* 0.55 m */
        cfg->track_q16 = 101581;          /* 1.55 m */
        cfg->roll_share_front_q16 = 38334; /* b / L = 0.585 */
        cfg->wheel_inertia_q16 = 72090;   /* 1.1 kg m^2 */
        cfg->brake_gain_q16[0] = 17039;   /* 0.26 N m / kPa = 26 N m / bar */
        cfg->brake_gain_q16[1] = 9175;    /* 0.14 */
        cfg->driven_axle = 0u;
        cfg->tire_kpa_nom_q16 = 240 * 65536;
        cfg->cy_rear_n_per_rad = 120000;
        cfg->mu_init_q16 = 65536;
        cfg->filter_shift = 2u;
        cfg->tone_teeth = 48u;
    }
}

static uint32_t vse_check_config(const tfm_vse_config_t *c)
{
    uint32_t field = 0u;
    for (uint32_t w = 0u; w < TFM_VSE_WHEELS; w++) {
        if ((c->radius_q28[w] != 0) && ((c->radius_q28[w] < 26843546) || (c->radius_q28[w] > 268435456))) {
            field = 7u;
        }
    }
    for (uint32_t a = 0u; a < 2u; a++) {
        if ((c->brake_gain_q16[a] < 655) || (c->brake_gain_q16[a] > (10 * VSE_ONE_Q16))) {
            field = 8u;
        }
    }
    if ((c->mass_kg < 300) || (c->mass_kg > 10000)) {
        field = 1u;
    } else if ((c->wheelbase_q16 < VSE_ONE_Q16) || (c->wheelbase_q16 > (6 * VSE_ONE_Q16)) ||
               (c->cg_to_front_q16 < 13107) || (c->cg_to_front_q16 > (c->wheelbase_q16 - 13107))) {
        field = 2u;
    } else if ((c->cg_height_q16 < 6554) || (c->cg_height_q16 > (2 * VSE_ONE_Q16))) {
        field = 3u;
    } else if ((c->track_q16 < 52429) || (c->track_q16 > (3 * VSE_ONE_Q16))) {
        field = 4u;
    } else if ((c->roll_share_front_q16 < 0) || (c->roll_share_front_q16 > VSE_ONE_Q16)) {
        field = 5u;
    } else if ((c->wheel_inertia_q16 < 6554) || (c->wheel_inertia_q16 > (20 * VSE_ONE_Q16))) {
        field = 6u;
    } else if (c->driven_axle > 2u) {
        field = 9u;
    } else if ((c->tire_kpa_nom_q16 < TFM_VSE_TIRE_P_MIN_Q16) || (c->tire_kpa_nom_q16 > TFM_VSE_TIRE_P_MAX_Q16)) {
        field = 10u;
    } else if ((c->cy_rear_n_per_rad < 10000) || (c->cy_rear_n_per_rad > 1000000)) {
        field = 11u;
    } else if ((c->mu_init_q16 < 3277) || (c->mu_init_q16 > (2 * VSE_ONE_Q16))) {
        field = 12u;
    } else if ((c->filter_shift < 1u) || (c->filter_shift > 5u)) {
        field = 13u;
    } else if ((c->tone_teeth != 0u) && ((c->tone_teeth < 20u) || (c->tone_teeth > 200u))) {
        field = 14u;
    } else {
        /* fields 7 / 8 from the loops, or 0 */
    }
    return field;
}

void tfm_vse_reset(tfm_vse_t *est)
{
    if ((est != NULL) && (est->initialized == VSE_INITIALIZED)) {
        for (uint32_t w = 0u; w < TFM_VSE_WHEELS; w++) {
            tfm_vse_wheel_state_t *s = &est->w[w];
            int32_t r = est->cfg.radius_q28[w];
            (void)memset(s, 0, sizeof *s);
            s->radius_q28 = r;
            s->inv_radius_q16 = tfm_div_q(VSE_ONE_Q16, r, 28u);
            s->r_q28 = r;
            s->r_cos_q28 = r;
            s->fz_q12 = est->fz_static_q12[w >> 1];
            s->mu_hat_q16 = est->cfg.mu_init_q16;
        }
        est->v_ref_q24 = 0;
        est->inv_v_q16 = VSE_ONE_Q16;
        est->a1_q16 = 0;
        est->a2_q16 = 0;
        est->ax_bias_q16 = 0;
        est->vy_q24 = 0;
        est->rr = 0u;
        est->tick = 0u;
        est->started = 0u;
        est->all_slip_count = 0u;
        est->still_count = 0u;
        est->free_count = 0u;
        est->vmax_q16 = -1;
        est->vspread_q16 = 0;
        est->vmean_q16 = 0;
        (void)memset(&est->gentle, 0, sizeof est->gentle);
    }
}

/* The nominal rolling radius of each wheel whose configured radius is 0
 * (taken from the tables): the ROLLING_RADIUS table of its axle at the static
 * load, r_tab, held to 0.1..1 m (Q4.28). */
static void radii_from_tables(tfm_vse_t *est, const tfm_vse_config_t *cfg, const int32_t r_tab[2])
{
    for (uint32_t w = 0u; w < TFM_VSE_WHEELS; w++) {
        if (cfg->radius_q28[w] == 0) {
            est->cfg.radius_q28[w] = tfm_clamp_s32(r_tab[w >> 1], 26843546, 268435456);
        }
    }
}

tfm_vse_status_t tfm_vse_init(tfm_vse_t *est, const tfm_blob_t *blob,
                              const tfm_vse_config_t *cfg, uint32_t *detail)
{
    tfm_vse_status_t st = TFM_VSE_ERR_NULL;
    if (detail != NULL) {
        *detail = 0u;
    }
    if ((est != NULL) && (blob != NULL) && (cfg != NULL)) {
        (void)memset(est, 0, sizeof *est);
        uint32_t field = vse_check_config(cfg);
        st = (field != 0u) ? TFM_VSE_ERR_CONFIG : TFM_VSE_OK;
        if ((field != 0u) && (detail != NULL)) {
            *detail = field;
        }
        if (st == TFM_VSE_OK) {
            const tfm_vse_config_t *c = cfg;
            const int32_t b = c->wheelbase_q16 - c->cg_to_front_q16;
            /* m g l_other / (2 L), N Q20.12 */
            const int32_t mg_half_q12 = tfm_mul_q(c->mass_kg * 2048, G_Q16, 16u); /* m g / 2 */
            est->fz_static_q12[0] = tfm_mul_q(mg_half_q12, tfm_div_q(b, c->wheelbase_q16, 16u), 16u);
            est->fz_static_q12[1] = tfm_mul_q(mg_half_q12, tfm_div_q(c->cg_to_front_q16, c->wheelbase_q16, 16u), 16u);
            /* m h / (2 L) and m h phi / t, kg, Q16.16 */
            const int32_t mh_q16 = tfm_mul_q(c->mass_kg, c->cg_height_q16, 0u);
            est->long_k_q16 = tfm_div_q(mh_q16, 2 * c->wheelbase_q16, 16u);
            est->lat_k_q16[0] = tfm_div_q(tfm_mul_q16(mh_q16, c->roll_share_front_q16), c->track_q16, 16u);
            est->lat_k_q16[1] = tfm_div_q(tfm_mul_q16(mh_q16, VSE_ONE_Q16 - c->roll_share_front_q16),
                                          c->track_q16, 16u);
            /* m (a / L) / C_r, Q8.24 */
            est->vy_k_q24 = tfm_div_q(tfm_mul_q(c->mass_kg, tfm_div_q(c->cg_to_front_q16, c->wheelbase_q16, 16u), 0u),
                                      c->cy_rear_n_per_rad, 8u);
            est->cg_to_rear_q16 = b;
            est->half_track_q16 = c->track_q16 / 2;
            if (c->driven_axle == 0u) {
                est->driven_mask = 0x3u;
            } else if (c->driven_axle == 1u) {
                est->driven_mask = 0xCu;
            } else {
                est->driven_mask = 0xFu;
            }
            /* tooth period 2 pi / (teeth Omega) in ms Q8 = tone_k / (Omega 2^8) */
            est->tone_k = (c->tone_teeth != 0u) ? (411774825u / c->tone_teeth) : 0u; /* 2 pi 1000 2^16 */
            int32_t r_tab[2] = {0, 0};
            st = tfm_vse_mu_parse(&est->mu, blob, est->fz_static_q12, c->tire_kpa_nom_q16, r_tab, est->dr_dfz_q28);
            if (st == TFM_VSE_OK) {
                est->cfg = *c;
                radii_from_tables(est, c, r_tab);
                est->initialized = VSE_INITIALIZED;
                tfm_vse_reset(est);
            }
        }
    }
    return st;
}

tfm_vse_status_t tfm_vse_recalibrate(tfm_vse_t *est, const tfm_blob_t *blob, const tfm_vse_config_t *cfg)
{
    tfm_vse_status_t st = TFM_VSE_ERR_NULL;
    if ((est != NULL) && (blob != NULL) && (cfg != NULL) && (est->initialized == VSE_INITIALIZED)) {
        int32_t r_tab[2] = {0, 0};
        st = tfm_vse_mu_parse(&est->mu, blob, est->fz_static_q12, est->cfg.tire_kpa_nom_q16, r_tab,
                              est->dr_dfz_q28);
        if (st == TFM_VSE_OK) {
            /* the adapted radii of the wheels stay */
            radii_from_tables(est, cfg, r_tab);
        } else {
            est->initialized = 0u; /* no friction model: the step does nothing until a new init */
        }
    }
    return st;
}

uint32_t tfm_vse_background(tfm_vse_t *est)
{
    uint32_t did = 0u;
    if ((est != NULL) && (est->initialized == VSE_INITIALIZED) && (est->mu.cue_ready == 0u)) {
        tfm_vse_mu_cue_build(&est->mu);
        /* the cue's sums belong to the grids they were taken on: restart
         * them (its offsets, learnt in free rolling, stay) */
        est->gentle.sum_f = 0;
        est->gentle.sum_lo = 0;
        est->gentle.sum_hi = 0;
        est->gentle.n = 0u;
        did = 1u;
    }
    return did;
}

/* ---- the step ------------------------------------------------------------ */

/* VSE_PHASE keeps a part of the step its own function (noinline; noclone
 * keeps gcc from cloning it with a struct's fields as stack arguments), on
 * every target: the step's deepest stack is then the frame of
 * tfm_vse_step (its vse_work_t and vse_mu_in_t) plus the largest of its
 * parts (the friction update), where the whole step in one function
 * spilled its temporaries to 432 bytes.  Other compilers inline at will. */
#if defined(__GNUC__) && defined(__has_attribute)
#if __has_attribute(noclone)
#define VSE_PHASE __attribute__((noinline, noclone))
#else
#define VSE_PHASE __attribute__((noinline))
#endif
#else
#define VSE_PHASE
#endif
/* VSE_WHEEL: a wheel's part inlined at each of its four calls in a phase
 * (the wheel index then a constant: fixed offsets and input bits, about
 * 100 instructions less per step than the loop; the code is four copies). */
#if defined(__GNUC__)
#define VSE_WHEEL __attribute__((always_inline))
#else
#define VSE_WHEEL
#endif

/* Per-step values passed between the parts. */
typedef struct {
    int32_t v_q16[TFM_VSE_WHEELS];  /* wheel speeds referred to the CG, m/s, 0..100 */
    int32_t cg_q16[2];              /* r_yaw y of the left / right wheels, m/s */
    uint32_t plausible;             /* bit w: wheel speed usable; bit WK_AX_VALID: ax valid */
    int32_t ax_raw_q16;             /* ax as measured (clamped) */
    int32_t yaw_q16;                /* yaw rate (clamped; 0 if invalid) */
    int32_t mc_q16;                 /* master-cylinder pressure (clamped; 0 if invalid) */
    int32_t t_brake_sum_q12;
    int32_t t_drive_sum_q12;
} vse_work_t;

/* Bit k of word (0 or 1): one shift and mask (the TFM_VSE_IN_* and TFM_VSE_W_* bits by position). */
static uint32_t bit(uint32_t word, uint32_t k) { return (word >> k) & 1u; }
static uint32_t cnt_inc(uint32_t c) { return vse_umin(c + 1u, COUNT_SAT); }

/* ax used: the measured (clamped) less the learnt bias, 0 if invalid. */
static int32_t input_ax(const tfm_vse_t *est, const vse_work_t *wk, uint32_t ax_valid)
{
    return vse_sel(ax_valid, wk->ax_raw_q16 - est->ax_bias_q16, 0);   /* |bias| <= 2 m/s^2 */
}

/* ay (clamped; 0 if invalid). */
static int32_t input_ay(const tfm_vse_input_t *in)
{
    return vse_sel(bit(in->valid, IN_AY_BIT), vse_clamp(in->ay_q16, -TFM_VSE_ACCEL_MAX_Q16, TFM_VSE_ACCEL_MAX_Q16), 0);
}

/* 1 + delta^2 / 2 of the front wheels (the steer angle clamped; 0 if invalid). */
static int32_t input_cos(const tfm_vse_input_t *in)
{
    const int32_t steer = vse_sel(bit(in->valid, IN_STEER_BIT),
                                  vse_clamp(in->steer_q16, -TFM_VSE_STEER_MAX_Q16, TFM_VSE_STEER_MAX_Q16), 0);
    return VSE_ONE_Q16 + vse_mulr(steer, steer, 17u);                      /* |steer| <= 0.8 */
}

/* The load of a wheel (every step): the model's fz_m, or the load hint when
 * it is valid and within [0.5, 1.5] of that. */
static inline void wheel_load(tfm_vse_wheel_state_t *s, const tfm_vse_input_t *in, uint32_t w, int32_t fz_m_raw)
{
    const int32_t fz_m = vse_clamp(fz_m_raw, 0, TFM_VSE_FZ_MAX_Q12);
    const uint32_t hint = bit(in->valid, 12u + w);
    const int32_t fz_in = vse_clamp(in->fz_q12[w], 0, TFM_VSE_FZ_MAX_Q12);
    /* ranges of the vse_*r comparisons: loads 0..2^27, twice < 2^28 */
    const uint32_t near = vse_ger(fz_in * 2, fz_m) & vse_ler(fz_in, fz_m + (int32_t)((uint32_t)fz_m >> 1));
    const uint32_t use_hint = hint & near;
    s->fz_q12 = vse_sel(use_hint, fz_in, fz_m);
    s->fz_status = (use_hint * (uint32_t)TFM_VSE_W_FZ_INPUT) | ((hint & (near ^ 1u)) * (uint32_t)TFM_VSE_W_FZ_REJECTED);
}

/* The vehicle-level inputs, clamped (invalid: 0), and the four loads:
 * Fz = Fz_static -/+ m h ax / (2L) -/+ m h phi ay / t (front +, left -). */
VSE_PHASE static void inputs(tfm_vse_t *est, const tfm_vse_input_t *in, vse_work_t *wk)
{
    const uint32_t v = in->valid;
    const uint32_t ax_valid = bit(v, IN_AX_BIT);
    wk->ax_raw_q16 = vse_clamp(in->ax_q16, -TFM_VSE_ACCEL_MAX_Q16, TFM_VSE_ACCEL_MAX_Q16);
    const int32_t ax = input_ax(est, wk, ax_valid);
    const int32_t ay = input_ay(in);
    wk->yaw_q16 = vse_sel(bit(v, IN_YAW_BIT), vse_clamp(in->yaw_q16, -TFM_VSE_YAW_MAX_Q16, TFM_VSE_YAW_MAX_Q16), 0);
    wk->mc_q16 = vse_sel(bit(v, IN_MC_BIT), vse_clamp(in->mc_kpa_q16, 0, TFM_VSE_BRAKE_MAX_Q16), 0);
    wk->cg_q16[0] = vse_mulr(wk->yaw_q16, est->half_track_q16, 16u);
    wk->cg_q16[1] = -wk->cg_q16[0];
    wk->t_brake_sum_q12 = 0;
    wk->t_drive_sum_q12 = 0;
    wk->plausible = ax_valid << WK_AX_VALID;
    /* the loads, |.| < 2^29 before the clamp */
    const int32_t d_long = vse_clamp(vse_mulr(est->long_k_q16, ax, 20u), -TFM_VSE_FZ_MAX_Q12, TFM_VSE_FZ_MAX_Q12);
    const int32_t d_lat_f = vse_clamp(vse_mulr(est->lat_k_q16[0], ay, 20u), -TFM_VSE_FZ_MAX_Q12, TFM_VSE_FZ_MAX_Q12);
    const int32_t d_lat_r = vse_clamp(vse_mulr(est->lat_k_q16[1], ay, 20u), -TFM_VSE_FZ_MAX_Q12, TFM_VSE_FZ_MAX_Q12);
    const int32_t fz_f = est->fz_static_q12[0] - d_long;
    const int32_t fz_r = est->fz_static_q12[1] + d_long;
    wheel_load(&est->w[0], in, 0u, fz_f - d_lat_f);
    wheel_load(&est->w[1], in, 1u, fz_f + d_lat_f);
    wheel_load(&est->w[2], in, 2u, fz_r - d_lat_r);
    wheel_load(&est->w[3], in, 3u, fz_r + d_lat_r);
}

/* Every step, each wheel: plausibility counters, the torque's delay line,
 * the two filter stages on Omega and the net torque, and the CG speed. */
VSE_WHEEL static inline void wheel_fast(tfm_vse_t *est, const tfm_vse_input_t *in, uint32_t w, vse_work_t *wk)
{
    tfm_vse_wheel_state_t *s = &est->w[w];
    const uint32_t n = est->cfg.filter_shift;
    const uint32_t om_valid = bit(in->valid, w);
    const int32_t om = vse_sel(om_valid, vse_clamp(in->omega_q16[w], 0, TFM_VSE_OMEGA_MAX_Q16), 0);

    /* dropout: no wheel loses 7/8 of > 20 rad/s in 1 ms (> 17,000 rad/s^2) */
    /* speeds 0..600 rad/s < 2^26, om * 8 < 2^29 */
    const uint32_t drop = vse_gtr(s->omega_prev_q16, OMEGA_DROP_MIN_Q16) & vse_ltr(om * 8, s->omega_prev_q16);
    s->same_count = vse_usel(vse_eq(om, s->omega_prev_q16), cnt_inc(s->same_count), 0u);
    s->omega_prev_q16 = om;
    s->faults |= drop * (uint32_t)TFM_VSE_W_SPEED_FAULT;

    /* brake torque from the wheel pressure, or the master cylinder when that
     * signal is invalid or faulted (an upper bound) */
    const uint32_t p_ok = bit(in->valid, 4u + w) & (bit(s->faults, W_BRAKE_FAULT_BIT) ^ 1u);
    const int32_t p = vse_sel(p_ok, vse_clamp(in->brake_kpa_q16[w], 0, TFM_VSE_BRAKE_MAX_Q16), wk->mc_q16);
    const int32_t t_brake = vse_min(vse_mulr(p, est->cfg.brake_gain_q16[w >> 1], 20u), T_MAX_Q12); /* < 2^31 */
    const int32_t t_drive = vse_sel(bit(in->valid, 8u + w),
                                    vse_clamp(in->drive_nm_q12[w], -TFM_VSE_TORQUE_MAX_Q12, TFM_VSE_TORQUE_MAX_Q12), 0);
    wk->t_brake_sum_q12 += (int32_t)((uint32_t)t_brake >> 2); /* sums of quarters (t_brake >= 0): |sum| < 2^31 */
    wk->t_drive_sum_q12 += t_drive / 4;
    /* the torque delayed by about one tooth period (the speed's age) */
    s->t_hist_q12[est->tick & 7u] = vse_max(t_drive - t_brake, -T_MAX_Q12);
    const int32_t t_net = s->t_hist_q12[(est->tick - (uint32_t)s->delay) & 7u];

    /* two first-order stages of tau = 2^n ms on Omega and on the net torque
     * (until the reference starts they sit at the input: no start transient) */
    const uint32_t keep = 0u - est->started;           /* all ones once started, else 0 */
    const uint32_t om_u = (uint32_t)om;
    const uint32_t w1 = om_u + (((uint32_t)s->w1_q16 - om_u) & keep);
    const uint32_t w2 = om_u + (((uint32_t)s->w2_q16 - om_u) & keep);
    s->w1_q16 = (int32_t)w1;
    s->w2_q16 = (int32_t)w2;
    s->w1_q16 += vse_asr(om - s->w1_q16, n);          /* 0 .. 600 rad/s */
    s->w2_q16 += vse_asr(s->w1_q16 - s->w2_q16, n);
    s->t1_q12 += vse_asr(t_net - s->t1_q12, n);       /* |.| <= T_MAX */
    s->t2_q12 += vse_asr(s->t1_q12 - s->t2_q12, n);

    /* wheel speed referred to the CG: Omega r (1 + delta^2/2 front) + r_yaw y */
    const int32_t v = vse_mulr(om, s->r_cos_q28, 28u) + wk->cg_q16[w & 1u];   /* |.| < 800 m/s */
    wk->v_q16[w] = vse_clamp(v, 0, VSE_SPEED_MAX_Q16);
    const uint32_t ok = om_valid & (bit(s->faults, W_SPEED_FAULT_BIT) ^ 1u);
    wk->plausible |= ok << w;
}

/* Every step: wheel_fast of the four wheels. */
VSE_PHASE static void wheels_fast(tfm_vse_t *est, const tfm_vse_input_t *in, vse_work_t *wk)
{
    /* unrolled: the wheel's offsets and input bits are constants */
    wheel_fast(est, in, 0u, wk);
    wheel_fast(est, in, 1u, wk);
    wheel_fast(est, in, 2u, wk);
    wheel_fast(est, in, 3u, wk);
}

/* The reference's selection over the wheels (implausible wheels left out:
 * neutral values): fastest, second fastest, slowest, fastest non-driven. */
typedef struct {
    int32_t vmax;
    int32_t vmax2;
    int32_t vmin;
    int32_t vnd;
} vse_sel_t;

VSE_WHEEL static inline void select_wheel(const tfm_vse_t *est, const vse_work_t *wk, uint32_t w, vse_sel_t *sl)
{
    const uint32_t ok = (wk->plausible >> w) & 1u;
    const int32_t vh = vse_sel(ok, wk->v_q16[w], -1);
    sl->vmax2 = vse_max(sl->vmax2, vse_min(sl->vmax, vh));
    sl->vmax = vse_max(sl->vmax, vh);
    sl->vmin = vse_min(sl->vmin, vse_sel(ok, wk->v_q16[w], VSE_SPEED_MAX_Q16));
    sl->vnd = vse_max(sl->vnd, vse_sel((est->driven_mask >> w) & 1u, -1, vh));
}

/* Reference speed and its reciprocal (every step). */
VSE_PHASE static void reference(tfm_vse_t *est, vse_work_t *wk, tfm_vse_output_t *out)
{
    const uint32_t ax_valid = bit(wk->plausible, WK_AX_VALID);
    const int32_t ax = input_ax(est, wk, ax_valid);
    /* |drive sum| < 2^26, brake sum < 2^27 */
    const uint32_t drive = vse_gtr(wk->t_drive_sum_q12, wk->t_brake_sum_q12 + (T_DRIVE_ON_Q12 / 4));

    /* the selected wheel: braking the fastest (the second fastest when the
     * fastest leads it by > 0.5 m/s + 3 %: one wheel alone faster than the
     * car is a sensor error); driving the fastest non-driven wheel (2WD) or
     * the slowest (4WD); implausible wheels left out (neutral values) */
    vse_sel_t sl = {-1, -1, VSE_SPEED_MAX_Q16, -1};
    select_wheel(est, wk, 0u, &sl);
    select_wheel(est, wk, 1u, &sl);
    select_wheel(est, wk, 2u, &sl);
    select_wheel(est, wk, 3u, &sl);
    const int32_t vmax = sl.vmax;
    const int32_t vmax2 = sl.vmax2;
    const int32_t vmin = sl.vmin;
    const int32_t vnd = sl.vnd;
    const uint32_t any = vse_nz(wk->plausible & 0xFu);
    /* CG speeds -1..100 m/s (< 2^23) */
    const uint32_t lone = vse_ger(vmax2, 0) & vse_gtr(vmax - vmax2, 32768 + vse_mulr(vmax2, 1966, 16u));
    const int32_t v_brake = vse_sel(lone, vmax2, vmax);
    const int32_t v_drive = vse_sel(vse_ger(vnd, 0), vnd, vmin);
    const int32_t v_prev = est->v_ref_q24;
    const uint32_t started_before = est->started;
    const int32_t v_pred = v_prev + vse_mulr(ax, DT_Q24_PER_Q16, 24u);     /* ax dt <= 0.032 m/s */
    const int32_t cand = vse_sel(any, vse_max(vse_sel(drive, v_drive, v_brake), 0) * 256, v_pred);

    /* slopes: m_fast toward free rolling, m_slow toward slip, 0 while all
     * slip (for at most ALL_SLIP_MAX steps, then m_slow) */
    const int32_t fast = vse_sel(ax_valid, M_FAST_DT_Q24, G_DT_Q24);
    const int32_t slow = vse_sel(ax_valid, M_SLOW_DT_Q24, G_DT_Q24);
    const int32_t band = (BAND_Q16 + vse_mulr(vse_asr(v_pred, 8u), BAND_REL_Q16, 16u)) * 256;
    const int32_t lead = vse_sel(drive, cand - v_pred, v_pred - cand);
    const uint32_t all_slip = any & ax_valid & vse_gt(lead, band);
    est->all_slip_count = vse_usel(all_slip, cnt_inc(est->all_slip_count), 0u);
    const uint32_t hold = all_slip & vse_ult(est->all_slip_count, ALL_SLIP_MAX + 1u);
    /* standstill: every plausible wheel below 0.3 m/s for 300 steps bounds
     * the reference to the fastest wheel + 0.3 m/s (no extrapolation runs away) */
    /* vmax -1..100 m/s */
    est->still_count = vse_usel(any & vse_ltr(vmax, STILL_Q16), cnt_inc(est->still_count), 0u);
    const int32_t slow_side = vse_sel(hold, 0, slow);
    const int32_t lo = v_pred - vse_sel(drive, fast, slow_side);
    const int32_t hi = v_pred + vse_sel(drive, slow_side, fast);
    int32_t v = vse_clamp(cand, lo, hi);
    v = vse_sel(started_before, v, cand);
    v = vse_sel(vse_ult(STILL_STEPS - 1u, est->still_count), vse_min(v, (vmax + STILL_Q16) * 256), v);
    v = vse_clamp(v, 0, VSE_SPEED_MAX_Q16 * 256);
    est->v_ref_q24 = v;
    est->started |= any & vse_gtr(vmax, 0); /* the first wheel speed sets it */
    const int32_t v_q16 = vse_asr(v, 8u);
    const uint32_t inv_v = 0xFFFFFFFFu / (uint32_t)vse_max(v_q16, V_MIN_Q16);     /* one hardware division */
    est->inv_v_q16 = (int32_t)inv_v;
    out->v_ref_q16 = v_q16;
    out->ax_q16 = ax;
    est->vmax_q16 = vmax;
    est->vspread_q16 = vmax - vmin;
    out->status = (all_slip * (uint32_t)TFM_VSE_V_ALL_SLIP) | (drive * (uint32_t)TFM_VSE_V_DRIVE) |
                  ((ax_valid ^ 1u) * (uint32_t)TFM_VSE_V_NO_AX) | ((any ^ 1u) * (uint32_t)TFM_VSE_V_NO_WHEELS);
}

/* Every step, each wheel: the slip against the reference and the held
 * outputs of the slot work. */
VSE_WHEEL static inline void wheel_out(const tfm_vse_t *est, uint32_t w, const vse_work_t *wk, tfm_vse_output_t *out)
{
    const tfm_vse_wheel_state_t *s = &est->w[w];
    tfm_vse_wheel_out_t *o = &out->wheel[w];
    const uint32_t ok = (wk->plausible >> w) & 1u;
    const int32_t slip = vse_clamp(vse_mulr(wk->v_q16[w] - out->v_ref_q16, est->inv_v_q16, 16u),
                                   -VSE_ONE_Q16, 4 * VSE_ONE_Q16);
    o->slip_q16 = vse_sel(ok, slip, 0);
    /* speeds 0..100 m/s */
    const uint32_t moving = vse_gtr(wk->v_q16[w], V_MIN_Q16) & vse_gtr(out->v_ref_q16, V_MIN_Q16);
    o->status = s->fz_status | (s->faults & ((uint32_t)TFM_VSE_W_SPEED_FAULT | (uint32_t)TFM_VSE_W_BRAKE_FAULT)) |
                (((ok & moving) ^ 1u) * (uint32_t)TFM_VSE_W_FX_INVALID) |
                (s->mu_flags & ((uint32_t)TFM_VSE_W_MU_ABOVE | (uint32_t)TFM_VSE_W_MU_BELOW));
    o->fz_q12 = s->fz_q12;
    o->fx_q12 = vse_sel(ok, s->fx_q12, 0);
    o->domega_q16 = s->domega_q16;
    o->radius_q28 = s->r_q28;
    o->mu_hat_q16 = s->mu_hat_q16;
    o->mu_conf_q16 = s->mu_conf_q16;
}

/* Every step: wheel_out of the four wheels. */
VSE_PHASE static void wheels_out(const tfm_vse_t *est, const vse_work_t *wk, tfm_vse_output_t *out)
{
    wheel_out(est, 0u, wk, out);
    wheel_out(est, 1u, wk, out);
    wheel_out(est, 2u, wk, out);
    wheel_out(est, 3u, wk, out);
}

/* Median of four (mean of the middle two), for the stuck-signal test. */
static int32_t median4(const int32_t v[TFM_VSE_WHEELS])
{
    const int32_t lo1 = vse_min(v[0], v[1]);
    const int32_t hi1 = vse_max(v[0], v[1]);
    const int32_t lo2 = vse_min(v[2], v[3]);
    const int32_t hi2 = vse_max(v[2], v[3]);
    return (vse_max(lo1, lo2) + vse_min(hi1, hi2)) / 2;
}

/* The slot work of wheel w (every TFM_VSE_SLOTS steps), up to the friction
 * update: sensor delay, 1/r, the slip at the force's instant, the
 * stuck-signal and brake-pressure checks and the friction update's inputs
 * (mi; the step calls tfm_vse_mu_update, then wheel_slot_end). */
VSE_PHASE static void wheel_slot(tfm_vse_t *est, const tfm_vse_input_t *in, const vse_work_t *wk,
                                 const tfm_vse_output_t *out, vse_mu_in_t *mi_out)
{
    const uint32_t w = est->tick & (TFM_VSE_SLOTS - 1u);
    tfm_vse_wheel_state_t *s = &est->w[w];
    const uint32_t axle = w >> 1;
    const int32_t v_ref = out->v_ref_q16;
    const int32_t om = s->omega_prev_q16;
    const uint32_t n = est->cfg.filter_shift;

    const int32_t fz = s->fz_q12;

    /* radius at this load, 1 / r by one Newton step x <- x (2 - r x) (r moves
     * < 0.1 % per slot), the CG-speed factor (1 + delta^2 / 2 front) */
    const int32_t r = s->radius_q28 + vse_mulr(est->dr_dfz_q28[axle], fz - est->fz_static_q12[axle], 12u);
    s->r_q28 = r;
    s->r_cos_q28 = vse_mulr(r, vse_sel(axle, VSE_ONE_Q16, input_cos(in)), 16u);
    const int32_t prod = vse_mulr(r, s->inv_radius_q16, 28u);                  /* ~1, Q16 */
    s->inv_radius_q16 = vse_mulr(s->inv_radius_q16, vse_clamp((2 * VSE_ONE_Q16) - prod, 0, 2 * VSE_ONE_Q16), 16u);

    /* the torque balance Fx = (T2 - J dOmega/dt) / r, dOmega/dt = (x1 - x2) / tau */
    const int32_t dw = vse_clamp(s->w1_q16 - s->w2_q16, -DW_MAX_Q16, DW_MAX_Q16);
    const uint32_t inv_tau = 65536000u >> n;                                     /* 1 / tau, 1/s, Q16.16 */
    const int32_t domega = vse_clamp(vse_mulr(dw, (int32_t)inv_tau, 16u), -DOMEGA_MAX_Q16, DOMEGA_MAX_Q16);
    const int32_t jw = vse_mulr(est->cfg.wheel_inertia_q16, domega, 20u);        /* <= 20 * 8192 N m */
    s->domega_q16 = domega;
    s->a_quarter_q16 = vse_mulr(domega, r, 30u);                                /* dOmega/dt r / 4, |.| < 2^27 */
    s->fx_q12 = vse_mulr(vse_clamp(s->t2_q12 - jw, -T_MAX_Q12, T_MAX_Q12), s->inv_radius_q16, 16u);

    /* the speed's age: about one tooth period, d = floor(T - 0.5 ms), 0..7 */
    const uint32_t t_q8 = est->tone_k / (((uint32_t)om >> 8) | 1u);          /* tooth period, ms Q8 */
    s->delay = (int32_t)vse_umin((vse_umin(t_q8, 4096u) + 128u) >> 8, 8u) - 1;
    s->delay = vse_max(s->delay, 0);
    /* slip at t - 2 tau (the filtered Omega, the force's instant) */
    const int32_t v_f = vse_clamp(vse_mulr(s->w2_q16, s->r_cos_q28, 28u) + wk->cg_q16[w & 1u], 0, VSE_SPEED_MAX_Q16);
    const int32_t kappa_f = vse_clamp(vse_mulr(v_f - v_ref, est->inv_v_q16, 16u), -VSE_ONE_Q16, 4 * VSE_ONE_Q16);
    const int32_t kappa_prev = s->kappa_f_q16;
    s->kappa_f_q16 = kappa_f;

    /* stuck wheel-speed signal: the same nonzero raw value for 50 steps
     * while the median of the four moved away by > 0.1 m/s + 2 % */
    const uint32_t ok = (wk->plausible >> w) & 1u;
    const int32_t med = median4(wk->v_q16);
    const int32_t dev_max = 6554 + vse_mulr(med, 1311, 16u);
    /* speeds 0..100 m/s, om 0..2^26 */
    const uint32_t stuck = ok & vse_ult(STUCK_STEPS - 1u, s->same_count) & vse_gtr(om, 0) & vse_gtr(med, V_MU_Q16) &
                           vse_gtr(vse_abs(wk->v_q16[w] - med), dev_max);
    s->faults |= stuck * (uint32_t)TFM_VSE_W_SPEED_FAULT;
    const uint32_t ok2 = ok & (stuck ^ 1u);

    /* brake pressure stuck at zero: the driver brakes, the wheel slips in
     * braking (> 1.5 %), its pressure reads ~0 and the torque balance with
     * it finds no braking force (< 5 % of Fz); counted up in each slot with
     * the pattern, down without, flagged at BRAKE_COUNT */
    const uint32_t p_zero = bit(in->valid, 4u + w) & bit(in->valid, IN_MC_BIT) &
                            vse_gt(wk->mc_q16, MC_BRAKING_Q16) & vse_lt(in->brake_kpa_q16[w], P_ZERO_Q16);
    const uint32_t pattern = ok2 & p_zero & vse_lt(kappa_f, -983) & vse_gt(v_ref, V_MU_Q16) &
                             vse_gt(s->fx_q12, -(fz / 20));
    const uint32_t bc = vse_umin(s->brake_count + 1u, BRAKE_COUNT);
    s->brake_count = vse_usel(pattern, bc, s->brake_count - vse_umin(s->brake_count, 1u));
    s->faults |= vse_ult(BRAKE_COUNT - 1u, s->brake_count) * (uint32_t)TFM_VSE_W_BRAKE_FAULT;

    /* the friction update, above V_FRICTION and while the tone wheel's
     * tooth period is at most the filter's tau (the speed refreshes within
     * the time constant of dOmega/dt: below, the inertia term of the
     * balance is the tooth period's staircase, not the wheel's
     * acceleration; 48 teeth, r 0.31 m, tau 8 ms: 5.1 m/s) */
    const uint32_t tooth_ok = vse_ult(t_q8, (256u << n) + 1u);              /* tone_teeth 0: t_q8 = 0 */
    const uint32_t moving = vse_gt(v_f, V_MIN_Q16) & vse_gt(v_ref, V_FRICTION_Q16) & tooth_ok;
    const int32_t e_t = vse_min((vse_abs(s->t2_q12) / 8) + (vse_abs(jw) / 8), T_MAX_Q12);
    vse_mu_in_t mi;   /* (the caller's, *mi_out) */
    mi.fx_q12 = s->fx_q12;
    mi.fz_q12 = fz;
    mi.kappa_q16 = kappa_f;
    mi.kappa_prev_q16 = kappa_prev;
    mi.t2_q12 = s->t2_q12;
    mi.jw_q12 = jw;
    mi.err_q12 = vse_mulr(e_t, s->inv_radius_q16, 16u);
    mi.kerr_q16 = KERR_Q16 + vse_mulr(V_ERR_Q16, est->inv_v_q16, 16u);   /* inv_v <= 1 */
    mi.tire_kpa_q16 = vse_sel(bit(in->valid, 16u + w),
                              vse_clamp(in->tire_kpa_q16[w], TFM_VSE_TIRE_P_MIN_Q16, TFM_VSE_TIRE_P_MAX_Q16),
                              est->cfg.tire_kpa_nom_q16);
    mi.axle = axle;
    mi.gate = ok2 & moving & (vse_nz(s->brake_count) ^ 1u) & (bit(s->faults, W_BRAKE_FAULT_BIT) ^ 1u) &
              vse_gt(fz, FZ_MIN_Q12) & vse_gt(vse_abs(kappa_f), KAPPA_MIN_Q16);
    /* a wheel pressure reading ~0 while the driver brakes (p_zero) may be
     * the stuck-at-zero fault the check above is still confirming: its
     * force must not lower mu_hat (it would, to the floor, and the ABS
     * would then keep that wheel from slipping, hiding the fault) */
    mi.ub_gate = p_zero ^ 1u;
    s->gate = mi.gate;
    *mi_out = mi;
}

/* The slot work of wheel w after the friction update (fl its flags): the
 * radius adaptation (in free rolling) and the wheel's outputs of the slot. */
VSE_PHASE static void wheel_slot_end(tfm_vse_t *est, const vse_work_t *wk, tfm_vse_output_t *out, uint32_t fl)
{
    const uint32_t w = est->tick & (TFM_VSE_SLOTS - 1u);
    tfm_vse_wheel_state_t *s = &est->w[w];
    const uint32_t free_roll = bit(out->status, V_FREE_ROLL_BIT);   /* this step's, free_rolling */
    tfm_vse_wheel_out_t *o = &out->wheel[w];
    const uint32_t ok2 = bit(wk->plausible, w) & (bit(s->faults, W_SPEED_FAULT_BIT) ^ 1u);
    s->mu_flags = vse_usel(s->gate, fl, s->mu_flags);

    /* radius factor (free rolling): r += r (mean v - v) / v / 256 per slot */
    const int32_t e = vse_mulr(est->vmean_q16 - wk->v_q16[w], est->inv_v_q16, 16u);   /* relative, Q16 */
    const int32_t dr = vse_asr(vse_mulr(s->radius_q28, vse_clamp(e, -VSE_ONE_Q16 / 8, VSE_ONE_Q16 / 8), 16u), 8u);
    const int32_t r_nom = est->cfg.radius_q28[w];
    const int32_t r_tol = r_nom / 10;
    s->radius_q28 = vse_clamp(s->radius_q28 + vse_sel(free_roll, dr, 0), r_nom - r_tol, r_nom + r_tol);
    o->status |= s->fz_status | (s->faults & ((uint32_t)TFM_VSE_W_SPEED_FAULT | (uint32_t)TFM_VSE_W_BRAKE_FAULT)) |
                 (fl & (uint32_t)TFM_VSE_W_MU_UPDATED);
    o->fz_q12 = s->fz_q12;
    o->fx_q12 = vse_sel(ok2, s->fx_q12, 0);
    o->domega_q16 = s->domega_q16;
    o->radius_q28 = s->r_q28;
    o->mu_hat_q16 = s->mu_hat_q16;
    o->mu_conf_q16 = s->mu_conf_q16;
}

/* Free rolling and the accelerometer bias (ax through the same two stages
 * as Omega against the mean wheel acceleration; every step, the bias
 * update in slot 0). */
VSE_PHASE static uint32_t free_rolling(tfm_vse_t *est, const tfm_vse_input_t *in, const vse_work_t *wk,
                             tfm_vse_output_t *out, uint32_t slot, uint32_t started_before)
{
    const uint32_t n = est->cfg.filter_shift;
    est->a1_q16 = vse_sel(started_before, est->a1_q16, wk->ax_raw_q16);
    est->a2_q16 = vse_sel(started_before, est->a2_q16, wk->ax_raw_q16);
    est->a1_q16 += vse_asr(wk->ax_raw_q16 - est->a1_q16, n);
    est->a2_q16 += vse_asr(est->a1_q16 - est->a2_q16, n);
    const int32_t yaw = vse_sel(bit(in->valid, IN_YAW_BIT), vse_abs(wk->yaw_q16), INT32_MAX);
    /* pressure 0..30000 kPa (< 2^31) against 500 kPa; torque sums < 2^27; speeds, |yaw| <= 10 rad/s or INT32_MAX against 3277 */
    const uint32_t mc_on = vse_gtr(wk->mc_q16, MC_OFF_Q16);
    const uint32_t unloaded = vse_ltr(wk->t_brake_sum_q12, T_BRAKE_ON_Q12 / 4) & (mc_on ^ 1u) &
                              vse_ltr(vse_abs(wk->t_drive_sum_q12), T_DRIVE_ON_Q12 / 4);
    est->free_count = vse_usel(unloaded, cnt_inc(est->free_count), 0u);
    const uint32_t free_roll = vse_eq((int32_t)wk->plausible, 0x1F) /* four wheels and ax */ & vse_ult(FREE_STEPS - 1u, est->free_count) &
                               vse_gtr(out->v_ref_q16, V_FREE_Q16) & vse_ltr(est->vspread_q16, 32768) & vse_ltr(yaw, 3277);
    int32_t a_wheels = 0;
    for (uint32_t w = 0u; w < TFM_VSE_WHEELS; w++) {
        a_wheels += est->w[w].a_quarter_q16;   /* held from the wheels' slots; mean of four */
    }
    const int32_t db = vse_asr(est->a2_q16 - a_wheels - est->ax_bias_q16, 6u);
    const uint32_t learn = free_roll & (vse_nz(slot) ^ 1u);
    est->ax_bias_q16 = vse_clamp(est->ax_bias_q16 + vse_sel(learn, db, 0), -BIAS_MAX_Q16, BIAS_MAX_Q16);
    out->ax_bias_q16 = est->ax_bias_q16;
    /* |bias| <= 2 m/s^2 */
    out->status |= (vse_gtr(vse_abs(est->ax_bias_q16), BIAS_FLAG_Q16) * (uint32_t)TFM_VSE_V_AX_BIAS) |
                   (free_roll * (uint32_t)TFM_VSE_V_FREE_ROLL);
    return free_roll;
}

/* Lateral speed observer (every step). */
VSE_PHASE static void lateral(tfm_vse_t *est, const tfm_vse_input_t *in, const vse_work_t *wk, tfm_vse_output_t *out)
{
    const uint32_t ok = bit(in->valid, IN_AY_BIT) & bit(in->valid, IN_YAW_BIT);
    const int32_t ay = vse_sel(ok, input_ay(in), 0);
    const int32_t yaw = vse_sel(ok, wk->yaw_q16, 0);
    const int32_t v = out->v_ref_q16;
    const int32_t vy = vse_asr(est->vy_q24, 8u);
    /* vy_ss = b r - v m (a/L) ay / C_r */
    const int32_t vy_ss = vse_mulr(est->cg_to_rear_q16, yaw, 16u) -
                          vse_mulr(vse_mulr(v, ay, 16u), est->vy_k_q24, 24u);
    int32_t wgt = vse_clamp(VSE_ONE_Q16 - (vse_abs(ay) / 4), 0, VSE_ONE_Q16); /* 1 - |ay| / 4 */
    wgt = vse_sel(ok, wgt, VSE_ONE_Q16);  /* no ay / yaw: decay toward vy_ss = 0 */
    const int32_t corr = vse_mulr(wgt, vse_clamp(vy_ss - vy, -VSE_SPEED_MAX_Q16 * 2, VSE_SPEED_MAX_Q16 * 2), 14u);
    const int32_t dvy = (ay - vse_mulr(yaw, v, 16u)) + corr;                  /* / 0.25 s */
    int32_t vy_new = est->vy_q24 + vse_mulr(dvy, DT_Q24_PER_Q16, 24u);
    /* v 0..100 m/s */
    vy_new = vse_sel(vse_gtr(v, V_MIN_Q16), vy_new, 0);
    est->vy_q24 = vse_clamp(vy_new, -VSE_SPEED_MAX_Q16 * 256, VSE_SPEED_MAX_Q16 * 256);
    out->vy_q16 = vse_asr(est->vy_q24, 8u);
    out->vy_quality_q16 = vse_sel(ok, wgt, 0);
    out->status |= ((ok ^ 1u) | vse_eq(wgt, 0)) * (uint32_t)TFM_VSE_V_VY_OPEN;
}

/* Every step: the reference speed, each wheel's slip and held outputs, free
 * rolling and the accelerometer bias (TFM_VSE_V_FREE_ROLL in out->status). */
VSE_PHASE static void vehicle(tfm_vse_t *est, const tfm_vse_input_t *in, vse_work_t *wk, tfm_vse_output_t *out)
{
    const uint32_t slot = est->tick & (TFM_VSE_SLOTS - 1u);
    const uint32_t started_before = est->started;
    reference(est, wk, out);
    wheels_out(est, wk, out);
    int32_t vsum = 0;
    for (uint32_t w = 0u; w < TFM_VSE_WHEELS; w++) {
        vsum += (int32_t)((uint32_t)wk->v_q16[w] >> 2);   /* v >= 0: its quarter by a shift */
    }
    est->vmean_q16 = vsum;
    (void)free_rolling(est, in, wk, out, slot, started_before);
}

void tfm_vse_step(tfm_vse_t *est, const tfm_vse_input_t *in, tfm_vse_output_t *out)
{
    if (out != NULL) {
        if ((est != NULL) && (in != NULL) && (est->initialized == VSE_INITIALIZED)) {
            vse_work_t wk;
            vse_mu_in_t mi;
            tfm_vse_wheel_state_t *s = &est->w[est->tick & (TFM_VSE_SLOTS - 1u)];
            inputs(est, in, &wk);
            wheels_fast(est, in, &wk);
            vehicle(est, in, &wk, out);
            wheel_slot(est, in, &wk, out, &mi);
            const uint32_t fl = tfm_vse_mu_update(&est->mu, &est->cfg, &mi, &s->mu_hat_q16, &s->mu_conf_q16);
            const uint32_t fl_gentle = tfm_vse_mu_gentle(est, out);
            wheel_slot_end(est, &wk, out, fl | fl_gentle);
            lateral(est, in, &wk, out);
            est->tick++;
        } else {
            (void)memset(out, 0, sizeof *out);
        }
    }
}
