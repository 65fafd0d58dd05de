/**
 * @file tfm_estimator.c
 * @brief The estimator's API and the per-wheel step pipeline: input
 *        clamping and validity, slip kinematics (ISO 8855 / SAE J670 slip
 *        ratio and slip angle with a low-speed blend of the denominator),
 *        first-order relaxation-length dynamics of slip, table parameters at
 *        the current load / road / pressure, the tire model, the friction
 *        ellipse, and the outputs.
 *
 * Published forms: slip definitions ISO 8855 / SAE J670 (docs/PHYSICS.md
 * sec. 2); the low-speed denominator D(Vx) = |Vx| above v_low and
 * (Vx^2 + v_low^2) / (2 v_low) below is a C1 smoothing in the spirit of
 * MF-Tyre's VXLOW (Besselink, Schmeitz & Pacejka 2010); relaxation:
 * sigma dk'/dt + |Vx| k' = |Vx| k (Pacejka 2012, sec. 7.2, first-order
 * relaxation length model), discretized exactly for one 1 ms step as
 * k' += min(D dt / sigma, 1) (k - k').  Model forms in the model files.
 *
 * Constant time: every wheel runs the same instructions whatever the
 * inputs; only the configuration (model, combination, velocity source,
 * radius source, relaxation) selects code.
 */
#include <stddef.h>
#include <string.h>

#include "tfm_estimator.h"
#include "tfm_estimator_priv.h"
#include "tfm_interp_prelookup.h"

#define NEED_ALWAYS ((uint32_t)TFM_IN_OMEGA | (uint32_t)TFM_IN_FZ | (uint32_t)TFM_IN_CAMBER | \
                     (uint32_t)TFM_IN_PRESSURE | (uint32_t)TFM_IN_MU_ROAD)
#define NEED_WHEEL  ((uint32_t)TFM_IN_VX | (uint32_t)TFM_IN_VY)
#define NEED_VEH    ((uint32_t)TFM_IN_VEH_VX | (uint32_t)TFM_IN_VEH_VY | (uint32_t)TFM_IN_YAW_RATE)

const char *tfm_est_status_name(tfm_est_status_t status)
{
    /* block scope (MISRA 8.9), still one const object in .rodata */
    static const char *const k_status_name[TFM_EST_STATUS_COUNT] = {
        "ok", "null argument", "bad configuration", "missing table",
        "table has wrong dimensions", "table axis has wrong quantity or unit",
        "table has wrong unit", "tables disagree on a shared axis",
        "calibration switch pending", "scalar table has frac_bits 0"
    };
    const char *n = "unknown status";
    if ((uint32_t)status < (uint32_t)TFM_EST_STATUS_COUNT) {
        n = k_status_name[status];
    }
    return n;
}

void tfm_est_default_config(tfm_est_config_t *cfg)
{
    if (cfg != NULL) {
        (void)memset(cfg, 0, sizeof *cfg);
        cfg->model = (uint32_t)TFM_EST_MODEL_DUGOFF;
        cfg->combine = (uint32_t)TFM_EST_COMBINE_BRUSH;
        cfg->velocity_source = (uint32_t)TFM_EST_VEL_WHEEL;
        cfg->wheel_x_q16[0] = 78643;   /* 1.2 m */
        cfg->wheel_x_q16[1] = 78643;
        cfg->wheel_x_q16[2] = -98304;  /* -1.5 m */
        cfg->wheel_x_q16[3] = -98304;
        cfg->wheel_y_q16[0] = 52429;   /* 0.8 m (left) */
        cfg->wheel_y_q16[1] = -52429;
        cfg->wheel_y_q16[2] = 52429;
        cfg->wheel_y_q16[3] = -52429;
        cfg->v_low_q16 = 65536;        /* 1 m/s */
        cfg->relaxation = 0u;
        cfg->relax_min_q16 = 3277;     /* 0.05 m */
    }
}

static tfm_est_status_t check_config(const tfm_est_config_t *c, tfm_est_detail_t *detail)
{
    uint32_t field = 0u;
    for (uint32_t w = 0u; w < TFM_EST_WHEELS; w++) {
        if ((c->wheel_x_q16[w] < -655360) || (c->wheel_x_q16[w] > 655360) ||
            (c->wheel_y_q16[w] < -655360) || (c->wheel_y_q16[w] > 655360)) {
            field = 4u;
        }
        if ((c->rolling_radius_q28[w] != 0) &&
            ((c->rolling_radius_q28[w] < 26843546) || (c->rolling_radius_q28[w] > 536870912))) {
            field = 5u;
        }
    }
    if (c->model > (uint32_t)TFM_EST_MODEL_TABLE) {
        field = 1u;
    } else if (c->combine > (uint32_t)TFM_EST_COMBINE_ELLIPSE) {
        field = 2u;
    } else if (c->velocity_source > (uint32_t)TFM_EST_VEL_VEHICLE) {
        field = 3u;
    } else if ((c->v_low_q16 < 16384) || (c->v_low_q16 > (5 * 65536))) {
        field = 6u;
    } else if (c->relaxation > 1u) {
        field = 7u;
    } else if ((c->relax_min_q16 < 655) || (c->relax_min_q16 > 65536)) {
        field = 8u;
    } else {
        /* fields 4 / 5 from the loop, or 0 */
    }
    if ((field != 0u) && (detail != NULL)) {
        detail->table_id = 0u;
        detail->axis = 0u;
        detail->field = field;
    }
    return (field != 0u) ? TFM_EST_ERR_CONFIG : TFM_EST_OK;
}

tfm_est_status_t tfm_est_init(tfm_est_t *est, const tfm_blob_t *blob,
                              const tfm_est_config_t *cfg, tfm_est_detail_t *detail)
{
    tfm_est_status_t st = TFM_EST_ERR_NULL;
    if (detail != NULL) {
        (void)memset(detail, 0, sizeof *detail);
    }
    if ((est != NULL) && (blob != NULL) && (cfg != NULL)) {
        (void)memset(est, 0, sizeof *est);
        st = check_config(cfg, detail);
        if (st == TFM_EST_OK) {
            st = tfm_est_parse_tables(&est->set[0], blob, cfg, detail);
        }
        if (st == TFM_EST_OK) {
            est->cfg = *cfg;
            est->inv_2vlow_q16 = est_div_u(65536u, 2u * (uint32_t)cfg->v_low_q16, 16);
            est->initialized = EST_INITIALIZED;
        }
    }
    return st;
}

void tfm_est_reset(tfm_est_t *est)
{
    if (est != NULL) {
        (void)memset(est->state, 0, sizeof est->state);
    }
}

tfm_est_status_t tfm_est_calibrate(tfm_est_t *est, const tfm_blob_t *blob,
                                   tfm_est_detail_t *detail)
{
    tfm_est_status_t st = TFM_EST_ERR_NULL;
    if (detail != NULL) {
        (void)memset(detail, 0, sizeof *detail);
    }
    if ((est != NULL) && (blob != NULL) && (est->initialized == EST_INITIALIZED)) {
        if (est->pending != 0u) {
            st = TFM_EST_ERR_BUSY;
        } else {
            /* parsed in place into the standby set, which no step reads while
             * nothing is pending (a refused blob leaves it unused); complete
             * before the flag. No table set on the stack (the background's bound). */
            st = tfm_est_parse_tables(&est->set[(est->active ^ 1u) & 1u], blob, &est->cfg, detail);
            if (st == TFM_EST_OK) {
                est->pending = 1u;
            }
        }
    }
    return st;
}

static int32_t clamp_in(int32_t x, int32_t lo, int32_t hi, uint32_t bit, uint32_t *clamped)
{
    int32_t y = est_clamp(x, lo, hi);
    *clamped |= bit & (0u - (uint32_t)(y != x));
    return y;
}

/** Largest peak friction taken from the tables, Q16.16 (just under 32). */
#define EST_MU_PEAK_MAX_Q16 ((32 * EST_ONE_Q16) - 1)

static int32_t scalar(const tfm_est_tables_t *t, uint32_t id, const int32_t *raw)
{
    return tfm_est_scalar(t, EST_SLOT(id), raw);
}

/*
 * One wheel's step runs in phases, each its own function on Cortex-M4,
 * called in this order by tfm_est_step with the wheel's est_wheel_work_t:
 *   est_wheel_inputs   load, road friction, pressure; validity
 *   est_wheel_cells    grid cells: the (load, road friction) } cells: block 1
 *                      cell of every table (wk.lm) and the   }
 *                      pressure cell of the scalar tables    }
 *   tfm_est_scalars    their trilinear sums (wk.raw)         }
 *   est_wheel_limits   rolling radius, friction limits at the wheel's
 *                      speed, the outputs of the tables and the speed alone
 *   est_wheel_slip     wheel-centre velocity, wheel speed,   } slip s and
 *                      camber; slip ratio and angle, low-    } forces f:
 *                      speed denominator                     } block 2
 *   [tfm_est_relax]    relaxation (configured), then the slip angle (atan)
 *   est_wheel_brush + tfm_est_dugoff / tfm_est_gim (with the }
 *     brush Mz), or tfm_est_curve_fx + _fy (table            }
 *     model, on the cell wk.lm: no second lookup of it)      }
 *   tfm_est_ellipse, est_wheel_outputs                       }
 * A phase's temporaries live in its own frame and are gone when the next
 * one runs; what passes between phases is named in est_wheel_work_t, the
 * slip and forces (blocks 1 and 2 share their stack), and the flags in the
 * wheel's output.  So the deepest stack is tfm_est_step's frame (192 bytes)
 * plus one phase (<= 64): 248 bytes for the default model, <= 256 in every
 * configuration (make test checks it; the table model 256), where the
 * whole wheel in one function spilled ~150 bytes of temporaries (400).  The
 * price is the calls: ~+250 M4 instructions per 4-wheel step (make
 * bench-core).  Every build, the host's included, compiles the same phases
 * (EST_PHASE below).  Each phase is constant time; which phases run depends on the
 * configuration only.
 */
/* EST_PHASE keeps a phase its own function (noinline; noclone keeps gcc
 * from passing a struct's fields as extra stack arguments to a clone): the
 * small-stack form, on every target built by gcc or clang (host and ECU run
 * the same step code); other compilers inline at will (the stack bound then
 * is theirs to check). */
#if defined(__GNUC__) && defined(__has_attribute)
#if __has_attribute(noclone)
#define EST_PHASE __attribute__((noinline, noclone))
#else
#define EST_PHASE __attribute__((noinline))
#endif
#else
#define EST_PHASE
#endif

/** The three grid cells of the scalar tables (load, road friction, pressure):
 *  est_wheel_cells' result, read by est_lm_cell and tfm_est_scalars. */
typedef struct {
    tfm_prelookup_t load;
    tfm_prelookup_t mu;
    tfm_prelookup_t pressure;
} est_cells_t;

/* Inputs of the table lookup (load, road friction, pressure) clamped and
 * flagged, and validity of every needed input; returns the pressure
 * (kPa, Q16.16, clamped). */
EST_PHASE static int32_t est_wheel_inputs(const tfm_est_t *est, const tfm_est_input_t *in, uint32_t w,
                                          est_wheel_work_t *wk, tfm_est_wheel_output_t *o)
{
    const tfm_est_wheel_input_t *iw = &in->wheel[w];
    uint32_t clamped = 0u;
    uint32_t need = NEED_ALWAYS;
    uint32_t veh_invalid = 0u;
    int32_t fz = clamp_in(iw->fz_q12, 0, TFM_EST_FZ_MAX_Q12, TFM_IN_FZ, &clamped);
    int32_t press = clamp_in(iw->pressure_q16, TFM_EST_PRESSURE_MIN_Q16, TFM_EST_PRESSURE_MAX_Q16,
                             TFM_IN_PRESSURE, &clamped);
    int32_t mu_road = clamp_in(iw->mu_road_q16, 0, TFM_EST_MU_ROAD_MAX_Q16, TFM_IN_MU_ROAD,
                               &clamped);
    int32_t vx;
    if (est->cfg.velocity_source == (uint32_t)TFM_EST_VEL_VEHICLE) {
        /* the vehicle inputs' flags (their clamped values: est_wheel_velocity) */
        vx = clamp_in(in->vehicle_vx_q16, -TFM_EST_SPEED_MAX_Q16, TFM_EST_SPEED_MAX_Q16,
                      TFM_IN_VEH_VX, &clamped) +
             clamp_in(in->axle_dvx_q16[w >> 1u], -TFM_EST_AXLE_DVX_MAX_Q16, TFM_EST_AXLE_DVX_MAX_Q16,
                      TFM_IN_VEH_VX, &clamped);
        (void)clamp_in(in->vehicle_vy_q16, -TFM_EST_SPEED_MAX_Q16, TFM_EST_SPEED_MAX_Q16,
                       TFM_IN_VEH_VY, &clamped);
        (void)clamp_in(in->yaw_rate_q16, -TFM_EST_YAW_MAX_Q16, TFM_EST_YAW_MAX_Q16,
                       TFM_IN_YAW_RATE, &clamped);
        veh_invalid = NEED_VEH & ~in->vehicle_valid;
        need |= (uint32_t)TFM_IN_STEER;
    } else {
        need |= NEED_WHEEL;
        vx = est_clamp(iw->vx_q16, -TFM_EST_SPEED_MAX_Q16, TFM_EST_SPEED_MAX_Q16);
    }
    /* the speed of est_wheel_limits' friction decay until est_wheel_slip
     * sets the slip denominator: |Vx| of the wheel, or of the vehicle
     * (the wheel's differs by the yaw rate times its offset and the steer
     * angle's cosine, which moves the decay by As dV s0 < 1e-3) */
    wk->D = est_abs(vx);
    wk->fz = fz;
    wk->mu_road = mu_road;
    o->invalid_inputs = (need & ~iw->valid) | veh_invalid;
    o->clamped_inputs = clamped;
    return press;
}

/* The grid cells at the wheel's load, road friction and pressure (kPa,
 * Q16.16): the (load, road friction) cell of every table into wk->lm (the
 * curve tables read it too), the pressure cell of the scalar tables into
 * cells; returns TFM_ST_TABLE_EDGE if an input is beyond its axis, else 0. */
EST_PHASE static uint32_t est_wheel_cells(const tfm_est_tables_t *set, est_wheel_work_t *wk,
                                          int32_t press, est_cells_t *cells)
{
    tfm_prelookup_into(&set->axis[TFM_EST_AXIS_LOAD],
                       est_shift_axis(set, TFM_EST_AXIS_LOAD, wk->fz), &cells->load);
    tfm_prelookup_into(&set->axis[TFM_EST_AXIS_MU],
                       est_shift_axis(set, TFM_EST_AXIS_MU, wk->mu_road), &cells->mu);
    tfm_prelookup_into(&set->axis[TFM_EST_AXIS_PRESSURE],
                       est_shift_axis(set, TFM_EST_AXIS_PRESSURE, press), &cells->pressure);
    est_lm_cell(&cells->load, &cells->mu, set->n_mu, &wk->lm);
    return (uint32_t)TFM_ST_TABLE_EDGE &
           (0u - (uint32_t)((cells->load.clamped | cells->mu.clamped | cells->pressure.clamped) != 0u));
}

/* Friction limits and the outputs that depend on the tables and the speed
 * only (written now, so none of them is carried to the end).
 * Speed (issue 15): the peak tables hold the brush at zero sliding speed;
 * at the wheel's speed V the friction of a peak at slip s0 is
 * g = max(1 - As V s0, EST_DECAY_FLOOR) times that (Dugoff, Fancher & Segel
 * 1970; As the FRICTION_DECAY table; the lateral peak's sliding speed
 * V tan(alpha0) taken as V alpha0), so the peak friction is g mu0 and the
 * peak slip g^2 s0: one g from the brush's similarity (its peak is where
 * the patch slides, |sigma| = 3 mu Fz / C: proportional to mu, Pacejka 2012
 * sec. 3.2), one from the friction falling along the curve, which moves
 * the peak ahead of full sliding by about as much (validated against
 * lut_gen's brush at 5 .. 60 m/s, tests/core/test_tfm_estimator_lutgen.c).
 * wk->lim_* are the friction ellipse of every model. */
/* One peak of est_wheel_limits (braking, driving or lateral): the table
 * values peak (mu, Q16.16) and slip s0 (Q16.16, clamped to [0, 2]), the
 * friction decay g = max(1 - asd s0, floor) (asd = As V, Q16.16, [0, 8]:
 * (asd / 8)(s0 / 4) < 2^31 in 32 bits, the dropped bits move g by
 * < 2^-12), the peak slip s0 g^2 into *slip_out ((g / 2)^2 < 2^30,
 * s0 (g^2 / 4) < 2^31), the available force lim fz into *fmax_out and the
 * peak friction into *mu_out; returns the limit peak g mu_scale (Q8.24:
 * peak clamped to [0, 32), g <= 1, mu_scale <= 2^24: products < 2^45, the
 * limit < 2^29). */
static inline int32_t est_peak(int32_t peak, int32_t slip, int32_t asd, int32_t mu_scale, int32_t fz,
                               uint32_t keep, int32_t *slip_out, int32_t *fmax_out, int32_t *mu_out)
{
    int32_t s0 = est_clamp(slip, 0, 2 * EST_ONE_Q16);
    uint32_t e = (((uint32_t)asd >> 3) * ((uint32_t)s0 >> 2)) >> 11;   /* < 2^20 */
    int32_t g = est_max(EST_ONE_Q16 - (int32_t)e, EST_DECAY_FLOOR_Q16);
    uint32_t g2 = (((uint32_t)g >> 1) * ((uint32_t)g >> 1)) >> 14;   /* g^2, Q16.16 */
    int32_t lim = est_mulu_b(est_mulu_b(est_clamp(peak, 0, EST_MU_PEAK_MAX_Q16), g, 16u), mu_scale, 16u);
    *slip_out = est_keep((int32_t)(((uint32_t)s0 * (g2 >> 2)) >> 14), keep);
    *fmax_out = est_keep(est_mulu(lim, fz, 24u), keep);
    *mu_out = est_keep(est_rsh32(lim, 8u), keep);
    return lim;
}

EST_PHASE static void est_wheel_limits(const tfm_est_t *est, uint32_t w, est_wheel_work_t *wk,
                                       tfm_est_wheel_output_t *o)
{
    const tfm_est_tables_t *set = &est->set[est->active];
    const int32_t *raw = wk->raw;
    const int32_t fz = wk->fz;
    const uint32_t keep = est_valid_mask(o->invalid_inputs);
    /* As V per unit slip, Q16.16: As <= 1 s/m, V = wk->D (est_wheel_inputs:
     * |Vx| <= 100 m/s, 2^22.6), clamped to 8 (only As > 0.08 s/m reaches it) */
    int32_t asd = est_min(est_mulu_b(est_clamp(scalar(set, TFM_TABLE_FRICTION_DECAY, raw), 0, EST_ONE_Q16),
                                     wk->D, 16u), 8 * EST_ONE_Q16);
    wk->raw[EST_ASD] = asd;
    int32_t mu_scale = est_mu_scale(set, wk->mu_road); /* Q8.24 */
    wk->lim_b = est_peak(scalar(set, TFM_TABLE_MU_PEAK_BRAKE, raw), scalar(set, TFM_TABLE_SLIP_PEAK_BRAKE, raw),
                         asd, mu_scale, fz, keep, &o->slip_ratio_peak_brake_q16, &o->fx_max_brake_q12,
                         &o->mu_peak_brake_q16);
    o->slip_ratio_peak_brake_q16 = -o->slip_ratio_peak_brake_q16;   /* braking: kappa < 0 */
    wk->lim_d = est_peak(scalar(set, TFM_TABLE_MU_PEAK_DRIVE, raw), scalar(set, TFM_TABLE_SLIP_PEAK_DRIVE, raw),
                         asd, mu_scale, fz, keep, &o->slip_ratio_peak_drive_q16, &o->fx_max_drive_q12,
                         &o->mu_peak_drive_q16);
    wk->lim_l = est_peak(scalar(set, TFM_TABLE_MU_PEAK_LATERAL, raw), scalar(set, TFM_TABLE_ALPHA_PEAK, raw),
                         asd, mu_scale, fz, keep, &o->slip_angle_peak_q16, &o->fy_max_q12,
                         &o->mu_peak_lateral_q16);
    /* |cx|, |cy| <= 2^30 + 2^17 (a trilinear sum shifted right), fz < 2^27:
     * the products are below 2^57.1, the results below 2^29.1 */
    o->cx_n = est_keep(est_mulu_b(est_max(scalar(set, TFM_TABLE_CX_NORM, raw), 0), fz, 28u), keep);
    o->cy_n_per_rad = est_keep(est_mulu_b(est_max(scalar(set, TFM_TABLE_CY_NORM, raw), 0), fz, 28u),
                               keep);
    /* rolling radius of wheel w: the configured one or the table's (0.1 .. 2 m) */
    int32_t re_q28 = est->cfg.rolling_radius_q28[w];
    if (re_q28 == 0) {
        /* the table's radius at standstill plus its growth with speed,
         * ROLLING_RADIUS_SPEED (V / 100 m/s)^2 (MF-Tyre 6.1 free radius
         * R_Omega = R0 (qre0 + qV1 (Omega R0 / V0)^2), Omega R0 taken as |Vx|;
         * 0 without the optional table): V = wk->D <= 200 m/s (Q16.16), so
         * V / 100 <= 2 (V 2^32 / 100 < 2^56) and its square <= 4 (Q16.16);
         * the growth (Q4.28, |.| <= 0.05 m by the range check) times it
         * fits; the branch depends on the blob only */
        int32_t dre = 0;
        if (set->opt_data[0] != NULL) {
            int32_t vr = est_mulu_b(wk->D, 42949673, 32u);                 /* V / 100 m/s, Q16.16 */
            int32_t grow = est_shift_cal(raw[EST_RRS], 28 - 31 + (int32_t)set->opt_shift[0]); /* m, Q4.28 */
            dre = est_mul(grow, est_mulu_b(vr, vr, 16u), 16u);
        }
        re_q28 = est_clamp(tfm_est_scalar_q(set, EST_SLOT(TFM_TABLE_ROLLING_RADIUS), raw, 28) + dre,
                           26843546, 536870912);
    }
    wk->re_q28 = re_q28;
    o->rolling_radius_q16 = est_keep(est_rsh32(re_q28, 12u), keep);    /* re_q28 in (0, 2^30] */
}

/* The wheel-centre velocity in the wheel frame, m/s, Q16.16 (vx along the
 * wheel heading, vy across it, + left), its inputs clamped and flagged: the
 * wheel inputs clamped to +-TFM_EST_SPEED_MAX, or from the vehicle motion
 * (flags: est_wheel_inputs), the wheel position and the steer angle, clamped
 * to twice that.  Part of the slip phase (inline: the velocity stays in
 * registers). */
static inline void est_wheel_velocity(const tfm_est_config_t *cfg, const tfm_est_input_t *in,
                                      uint32_t w, int32_t *vx_q16, int32_t *vy_q16,
                                      uint32_t *clamped)
{
    const tfm_est_wheel_input_t *iw = &in->wheel[w];
    if (cfg->velocity_source == (uint32_t)TFM_EST_VEL_VEHICLE) {
        int32_t sn;
        int32_t cs;
        int32_t steer = clamp_in(iw->steer_q16, -TFM_EST_STEER_MAX_Q16, TFM_EST_STEER_MAX_Q16,
                                 TFM_IN_STEER, clamped);
        /* the vehicle speed at the time of this axle's wheel speeds (|.| <= 102 m/s) */
        int32_t vvx = est_clamp(in->vehicle_vx_q16, -TFM_EST_SPEED_MAX_Q16, TFM_EST_SPEED_MAX_Q16) +
                      est_clamp(in->axle_dvx_q16[w >> 1u], -TFM_EST_AXLE_DVX_MAX_Q16, TFM_EST_AXLE_DVX_MAX_Q16);
        int32_t vvy = est_clamp(in->vehicle_vy_q16, -TFM_EST_SPEED_MAX_Q16, TFM_EST_SPEED_MAX_Q16);
        int32_t yaw = est_clamp(in->yaw_rate_q16, -TFM_EST_YAW_MAX_Q16, TFM_EST_YAW_MAX_Q16);
        /* wheel-centre velocity in the vehicle frame: v + omega_z x r */
        int32_t vxv = vvx - est_mul_q16(yaw, cfg->wheel_y_q16[w]);
        int32_t vyv = vvy + est_mul_q16(yaw, cfg->wheel_x_q16[w]);
        tfm_est_sincos_q30(steer, &sn, &cs);
        /* rotate into the wheel frame (steer about +z) */
        int32_t vx = est_sat64(est_rsh64(((int64_t)vxv * cs) + ((int64_t)vyv * sn), 30u));
        int32_t vy = est_sat64(est_rsh64(((int64_t)vyv * cs) - ((int64_t)vxv * sn), 30u));
        *vx_q16 = est_clamp(vx, -2 * TFM_EST_SPEED_MAX_Q16, 2 * TFM_EST_SPEED_MAX_Q16);
        *vy_q16 = est_clamp(vy, -2 * TFM_EST_SPEED_MAX_Q16, 2 * TFM_EST_SPEED_MAX_Q16);
    } else {
        *vx_q16 = clamp_in(iw->vx_q16, -TFM_EST_SPEED_MAX_Q16, TFM_EST_SPEED_MAX_Q16, TFM_IN_VX,
                           clamped);
        *vy_q16 = clamp_in(iw->vy_q16, -TFM_EST_SPEED_MAX_Q16, TFM_EST_SPEED_MAX_Q16, TFM_IN_VY,
                           clamped);
    }
}

/* The wheel-centre velocity (est_wheel_velocity), wheel speed and camber
 * clamped and flagged, slip ratio and slip angle (ISO 8855 / SAE J670) with
 * the low-speed denominator (flagged TFM_ST_LOW_SPEED), and the camber term
 * of the lateral stiffness force. */
EST_PHASE static void est_wheel_slip(const tfm_est_t *est, const tfm_est_input_t *in,
                                     uint32_t w, est_wheel_work_t *wk, est_slip_t *s,
                                     tfm_est_wheel_output_t *o)
{
    const tfm_est_config_t *cfg = &est->cfg;
    const tfm_est_tables_t *set = &est->set[est->active];
    const tfm_est_wheel_input_t *iw = &in->wheel[w];
    const int32_t *raw = wk->raw;
    uint32_t clamped = o->clamped_inputs;
    int32_t vx;
    int32_t vy;
    est_wheel_velocity(cfg, in, w, &vx, &vy, &clamped);
    int32_t omega = clamp_in(iw->omega_q16, -TFM_EST_OMEGA_MAX_Q16, TFM_EST_OMEGA_MAX_Q16,
                             TFM_IN_OMEGA, &clamped);
    int32_t camber = clamp_in(iw->camber_q16, -TFM_EST_CAMBER_MAX_Q16, TFM_EST_CAMBER_MAX_Q16,
                              TFM_IN_CAMBER, &clamped);
    o->clamped_inputs = clamped;
    int32_t re_q28 = wk->re_q28;
    int32_t ax = est_abs(vx);
    uint32_t low = (uint32_t)(ax < cfg->v_low_q16);
    /* d_low is selected only below v_low (<= 5 m/s): from ax clamped there
     * the products cannot saturate (ax^2 < 2^21, 1 / (2 v_low) <= 2, Q16.16),
     * so they are the plain rounded products of est_mulu_q16 */
    int32_t axl = est_min(ax, cfg->v_low_q16);
    int32_t d_low = est_mulu_b(est_mulu_b(axl, axl, 16u), est->inv_2vlow_q16, 16u) + (cfg->v_low_q16 / 2);
    int32_t D = est_sel(low, d_low, ax);                       /* Q16.16, >= v_low / 2 */
    wk->D = D;
    /* Vsx = Omega re - Vx in Q12.20: |Omega re| <= 600 rad/s x 2 m (2^30.2
     * in Q12.20) and |Vx| <= 200 m/s (2^27.6), so the difference fits int32
     * without saturation */
    int64_t vsx64 = est_rsh64((int64_t)omega * re_q28, 24u) - ((int64_t)vx * 16);
    int32_t vsx = (int32_t)vsx64;
    int32_t inv_d = est_recip_d_q28(D);                        /* 1 / D, Q4.28 */
    /* slips in Q8.24 (the linear range at low friction is |kappa| < mu / cx) */
    s->kappa = est_clamp(est_mul(vsx, inv_d, 24u), -EST_ONE_Q24, TFM_EST_KAPPA_MAX_Q16 * 256);
    s->tan_alpha = est_clamp(est_mul(vy, inv_d, 20u), -TFM_EST_TAN_ALPHA_MAX_Q16 * 256,
                             TFM_EST_TAN_ALPHA_MAX_Q16 * 256);
    /* |camber_py| held below 64 per unit load (physical: < 1), so that its
     * Q8.24 form camber_py * 16 stays within int32 on a forged blob */
    s->camber_py = est_clamp(est_mul(scalar(set, TFM_TABLE_CGAMMA_NORM, raw), camber, 12u), -67108864,
                             67108864); /* Q12.20, 2^26 */
    /* the radius is not read after this phase: from here wk->re_q28 holds the
     * lateral peak slip angle (Q16.16, >= 0), negative on a right wheel, for
     * tfm_est_curve_fy0 (one field: the step's frame) */
    wk->re_q28 = est_signed(o->slip_angle_peak_q16, (uint32_t)(cfg->wheel_y_q16[w] < 0));
    o->status |= (uint32_t)TFM_ST_LOW_SPEED & (0u - low);
}

/* The brush models' inputs after the (relaxed) slip: the normalized
 * stiffness forces px = cx kappa, py = cy tan(alpha) - cgamma gamma, the
 * slip magnitude |(kappa, tan alpha)|, 1 / (1 + kappa), and the model friction
 * mu = mu0 max(1 - As Vs, EST_DECAY_FLOOR) with the sliding speed
 * Vs = |Vx| sqrt(kappa^2 + tan^2 alpha) (Dugoff, Fancher & Segel 1970;
 * As |Vx| = wk->raw[EST_ASD] from est_wheel_limits), mu0 = MU_STATIC mu_road. */
EST_PHASE static void est_wheel_brush(const tfm_est_tables_t *set, const est_wheel_work_t *wk,
                                      est_slip_t *s)
{
    const int32_t *raw = wk->raw;
    int32_t kappa = s->kappa;
    s->px = est_mul(scalar(set, TFM_TABLE_CX_NORM, raw), kappa, 20u);            /* Q12.20 */
    /* saturated: a forged blob's stiffnesses can put both terms at the rails */
    s->py = est_sat64((int64_t)est_mul(scalar(set, TFM_TABLE_CY_NORM, raw), s->tan_alpha, 20u) -
                      (int64_t)s->camber_py); /* Q12.20 */
    s->opk = EST_ONE_Q16 + est_rsh32(kappa, 8u);              /* Q16.16, >= 0 */
    s->r = est_recip_opk_q24(s->opk);                         /* Q8.24 */
    int32_t mus = est_clamp(scalar(set, TFM_TABLE_MU_STATIC, raw), 0, 4 * EST_ONE_Q16);
    /* unsaturated products, bounds: asd = As |Vx| <= 8 (2^19, Q16.16,
     * est_wheel_limits), hypot < 2^27.1 (|kappa| <= 4, |tan alpha| <= 7,
     * Q8.24) -> As Vs < 2^22.1; mus <= 4, mu_road <= 2 -> < 2^27; dec <= 1 */
    int32_t hk = tfm_est_hypot_q16(kappa, s->tan_alpha);                      /* Q8.24 */
    s->camber_py = hk;   /* from here |(kappa, tan alpha)| (est_slip_t, est_brush_combine) */
    int32_t dec = est_max(EST_ONE_Q16 - est_mulu_b(wk->raw[EST_ASD], hk, 24u), EST_DECAY_FLOOR_Q16);
    s->mu = est_mulu_b(est_mulu_b(mus, wk->mu_road, 8u), dec, 16u);     /* Q8.24 */
    s->inv3mu = est_div_u(65536u, 3u * (uint32_t)s->mu, 24);           /* Q16.16 */
}

/* The forces and the wheel's remaining outputs (zero when an input is
 * invalid), status and input flags. */
EST_PHASE static void est_wheel_outputs(const est_wheel_work_t *wk, const est_slip_t *s,
                                        const est_force_t *f, int32_t util,
                                        tfm_est_wheel_output_t *o)
{
    const uint32_t keep = est_valid_mask(o->invalid_inputs);
    const int32_t fz = wk->fz;
    uint32_t status = o->status;
    o->fx_q12 = est_keep(est_mul(f->fx, fz, 24u), keep);
    o->fy_q12 = est_keep(est_neg(est_mul(f->fy, fz, 24u)), keep);
    o->mz_q12 = est_keep(est_mul(f->mz, fz, 24u), keep);
    /* no load, no friction to use: utilization 0 (the forces are 0 too) */
    o->utilization_q16 = est_keep(util, keep & (0u - (uint32_t)(fz > 0)));
    o->mu_q16 = est_keep(est_rsh32(s->mu, 8u), keep);
    o->slip_ratio_q16 = est_keep(est_rsh32(s->kappa, 8u), keep);
    o->slip_angle_q16 = est_keep(s->alpha, keep);
    status |= (uint32_t)TFM_ST_INPUT_CLAMPED & (0u - (uint32_t)(o->clamped_inputs != 0u));
    status |= (uint32_t)TFM_ST_INPUT_INVALID & ~keep;
    o->status = status;
}

/* f->mz = t mz (Q8.24: the trail t, m, Q16.16, times the moment per unit
 * trail or times fy): a phase of its own, so that the saturating 64-bit
 * product's registers are not tfm_est_step's (its frame stays 192 bytes) */
EST_PHASE static void est_wheel_mz(est_force_t *f, int32_t t)
{
    f->mz = est_mul_q16(t, f->mz);
}

void tfm_est_step(tfm_est_t *est, const tfm_est_input_t *in, tfm_est_output_t *out)
{
    if ((est == NULL) || (out == NULL)) {
        return;
    }
    if ((in == NULL) || (est->initialized != EST_INITIALIZED)) {
        (void)memset(out, 0, sizeof *out);
        for (uint32_t w = 0u; w < TFM_EST_WHEELS; w++) {
            out->wheel[w].status = (uint32_t)TFM_ST_INPUT_INVALID;
        }
        return;
    }
    /* calibration switch at the step boundary (never mid-step) */
    uint32_t p = est->pending & 1u;
    est->active = (est->active ^ p) & 1u;
    est->pending = 0u;
    const tfm_est_tables_t *set = &est->set[est->active];

    for (uint32_t w = 0u; w < TFM_EST_WHEELS; w++) {
        tfm_est_wheel_output_t *o = &out->wheel[w];
        est_wheel_work_t wk;
        {   /* the cells are needed by the sums only (scope: their stack is
             * reused for the slip and forces below) */
            est_cells_t cells;
            int32_t press = est_wheel_inputs(est, in, w, &wk, o);
            o->status = est_wheel_cells(set, &wk, press, &cells);
            tfm_est_scalars(set, &cells.pressure, &wk);
        }
        est_wheel_limits(est, w, &wk, o);
        {
            est_slip_t s;
            est_force_t f;
            est_wheel_slip(est, in, w, &wk, &s, o);
            if (est->cfg.relaxation != 0u) {
                tfm_est_relax(set, &est->cfg, &wk, est_valid_mask(o->invalid_inputs),
                              &est->state[w], &s);
            }
            s.alpha = tfm_est_atan_q16(est_rsh32(s.tan_alpha, 8u));
            if (est->cfg.model == (uint32_t)TFM_EST_MODEL_TABLE) {
                s.mu = 0;
                s.inv3mu = 0;
                if (est->cfg.combine != (uint32_t)TFM_EST_COMBINE_ELLIPSE) {
                    tfm_est_curve_speed(&wk, &s);
                    tfm_est_curve_equiv(set, &wk, &s);
                    tfm_est_curve_equiv_alpha(&s);
                    o->status |= tfm_est_curve_fx(set, &wk, s.mu, s.opk, &f);
                    o->status |= tfm_est_curve_fy(set, &wk, s.r, s.camber_py, s.opk, &f);
                    tfm_est_curve_shares(set, &wk, &s);
                    tfm_est_curve_combine(&s, &f);
                } else {
                    /* the curves at the slips / g, times g (the sliding-speed friction) */
                    tfm_est_curve_slips(&wk, &s);
                    o->status |= tfm_est_curve_fx(set, &wk, s.mu, s.opk, &f);
                    o->status |= tfm_est_curve_fy(set, &wk, s.r, s.camber_py, s.opk, &f);
                    est_wheel_mz(&f, f.fy);   /* trail fy, Q8.24 */
                }
                if (set->opt_data[1] != NULL) {
                    tfm_est_curve_fy0(set, &wk, &s, &f);   /* the zero-slip-angle force, as for Dugoff / Gim */
                }
            } else {
                est_wheel_brush(set, &wk, &s);
                if (est->cfg.model == (uint32_t)TFM_EST_MODEL_GIM) {
                    if (est->cfg.combine == (uint32_t)TFM_EST_COMBINE_BRUSH) {
                        tfm_est_gim_brush(&s, &f);
                    } else {
                        tfm_est_gim(&s, est->cfg.combine, &f);
                    }
                } else {
                    tfm_est_dugoff(&s, est->cfg.combine, &f);
                }
                if (set->opt_data[1] != NULL) {
                    /* the lateral force at zero slip angle (ply-steer, conicity, slip
                     * ratio); called in each branch: one call after the branches
                     * gives the same outputs but a 264-byte step frame (bound 256) */
                    tfm_est_curve_fy0(set, &wk, &s, &f);
                }
                /* the brush moment per unit trail times the zero-slip trail */
                est_wheel_mz(&f, scalar(set, TFM_TABLE_TRAIL, wk.raw));   /* Q8.24 */
            }
            int32_t util = tfm_est_ellipse(&f, wk.lim_b, wk.lim_d, wk.lim_l);
            est_wheel_outputs(&wk, &s, &f, util, o);
        }
    }
}
