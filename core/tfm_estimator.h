/**
 * @file tfm_estimator.h
 * @brief Deterministic 4-wheel tire-force estimator (ECU core, fixed point):
 *        slip kinematics, Dugoff (1970) / Gim (1990) / table-curve tire
 *        models, friction-ellipse combined slip, aligning moment.
 *
 * One call of tfm_est_step() per 1 ms period computes, for each of the four
 * wheels, the tire forces and the quantities an ABS / TCS / ESC controller
 * needs (available force, target slip, stiffness).  Everything the estimator
 * keeps lives in the caller-owned tfm_est_t; no allocation, no floating
 * point, no I/O.  Run time does not depend on input values (no
 * data-dependent loop or branch: only the configuration chooses code paths).
 *
 * Conventions
 *   Axes ISO 8855 / SAE J670: x forward, y left, z up.  Per wheel the
 *   wheel-centre velocity (vx, vy) is in the wheel frame (x along the wheel
 *   heading).  Slip ratio kappa = (Omega re - Vx)/|Vx| (> 0 driving, < 0
 *   braking, -1 locked), slip angle alpha = atan(Vsy/|Vx|) with Vsy = vy (the
 *   lateral slip velocity of the contact point).  Forces oppose slip:
 *   Fx has the sign of kappa, Fy the sign of -alpha; the aligning moment
 *   Mz = -t Fy (t >= 0 pneumatic trail) turns the wheel toward its velocity.
 *   Camber gamma > 0 tilts the wheel top toward +y; its camber thrust is +y.
 *   Low speed: |Vx| in the slip denominators is replaced by the smooth
 *   D(Vx) = |Vx| for |Vx| >= v_low, (Vx^2 + v_low^2)/(2 v_low) below
 *   (C1-continuous, >= v_low/2, in the spirit of MF-Tyre's VXLOW), so slips
 *   stay finite and continuous through standstill and reversing.
 *
 * Accuracy (tests/core/test_tfm_estimator_accuracy.c, 10^6 random points per
 * model against a double reference of the same forms with unquantized
 * tables, mu_road 0.01 .. 2): |dFx|, |dFy| <= 0.5 % of mu Fz, |dMz| within
 * its 1 % bound (the tests' bounds); table mode against lut_gen's brush at the grid
 * points (tests/core/test_tfm_estimator_lutgen.c).
 * Cost: constant per step, O(1) per wheel: the same instructions for every
 * input (min == max over the test vectors, checked by make bench-core),
 * with no data-dependent branch in the step of the default configuration
 * (only configuration / calibration branches; the relaxation option keeps
 * one in a saturation).  Per wheel: 3 axis prelookups (on a non-uniform
 * axis a fixed TFM_AXIS_SEARCH_STEPS binary-search steps), 15 trilinear
 * sums at one shared cell, the model, the friction ellipse and the
 * divisions 1 / D, 1 / (1 + kappa), 1 / (3 mu) specialized to their
 * operand ranges.  Stack: <= 256 B in every
 * configuration (checked by make test; tfm_estimator.c: the wheel runs in
 * phases); state: sizeof(tfm_est_t), under a kilobyte (goal 1,024 B on
 * the M4).  The figures (instructions per model, stack, state, flash):
 * make bench-core -> docs/PERFORMANCE.md.
 * Table peak friction values are taken clamped to [0, 32) (no tire is near
 * 32; it bounds the friction limits so their products cannot overflow).
 * Arithmetic: divisions and square roots are the estimator's own
 * (tfm_estimator_priv.h: one UDIV after CLZ normalization, two-step Newton
 * sqrt) because they keep a relative precision of ~2^-15 at any magnitude,
 * which the small friction-limited ratios need, and cost a few tens of
 * instructions; tfm_fixp.h is not on the step path.
 *
 * Fixed-point formats (raw int32 = real * 2^n):
 *   _q16  Q16.16 (slips, speeds, angles, normalized forces, mu)
 *   _q12  Q20.12 (forces in N, moments in N m, vertical load in N)
 *   _q28  Q4.28  (configured rolling radius in m)
 *   _n    plain integer (stiffness in N per unit slip / N per rad)
 */
#ifndef TFM_ESTIMATOR_H
#define TFM_ESTIMATOR_H

#include <stdint.h>
#include "tfm_blob.h"
#include "tfm_interp.h"
#include "tfm_tables.h"

#ifdef __cplusplus
extern "C" {
#endif

#define TFM_EST_WHEELS 4u       /**< FL, FR, RL, RR (index 0..3) */
#define TFM_EST_PERIOD_US 1000u /**< step period the relaxation is discretized for */

/* ---- documented input ranges: values outside are clamped and flagged ----- */
#define TFM_EST_OMEGA_MAX_Q16    (600 * 65536)   /**< |wheel speed| <= 600 rad/s */
#define TFM_EST_SPEED_MAX_Q16    (100 * 65536)   /**< |vx|, |vy|, |vehicle v| <= 100 m/s */
#define TFM_EST_YAW_MAX_Q16      (10 * 65536)    /**< |yaw rate| <= 10 rad/s */
#define TFM_EST_AXLE_DVX_MAX_Q16 (2 * 65536)     /**< |axle_dvx| <= 2 m/s */
#define TFM_EST_STEER_MAX_Q16    52429           /**< |steer| <= 0.8 rad */
#define TFM_EST_FZ_MAX_Q12       (30000 * 4096)  /**< 0 <= Fz <= 30000 N */
#define TFM_EST_CAMBER_MAX_Q16   22938           /**< |camber| <= 0.35 rad */
#define TFM_EST_PRESSURE_MIN_Q16 (50 * 65536)    /**< 50 kPa */
#define TFM_EST_PRESSURE_MAX_Q16 (600 * 65536)   /**< 600 kPa */
#define TFM_EST_MU_ROAD_MAX_Q16  (2 * 65536)     /**< 0 <= mu_road <= 2 */
/** Internal slip limits (derived quantities, not flagged): kappa in
 *  [-1, TFM_EST_KAPPA_MAX], |tan alpha| <= TFM_EST_TAN_ALPHA_MAX (82 deg). */
#define TFM_EST_KAPPA_MAX_Q16     (4 * 65536)
#define TFM_EST_TAN_ALPHA_MAX_Q16 (7 * 65536)

/** Input identifiers: bit positions in `valid`, `clamped_inputs`, `invalid_inputs`. */
enum {
    TFM_IN_OMEGA    = 1u << 0,  /**< wheel angular speed */
    TFM_IN_VX       = 1u << 1,  /**< wheel-centre longitudinal velocity (wheel mode) */
    TFM_IN_VY       = 1u << 2,  /**< wheel-centre lateral velocity (wheel mode) */
    TFM_IN_STEER    = 1u << 3,  /**< road-wheel steer angle (vehicle mode) */
    TFM_IN_FZ       = 1u << 4,  /**< vertical load */
    TFM_IN_CAMBER   = 1u << 5,
    TFM_IN_PRESSURE = 1u << 6,
    TFM_IN_MU_ROAD  = 1u << 7,  /**< road friction potential */
    TFM_IN_VEH_VX   = 0x100u,   /**< bit 8: vehicle speed (vehicle mode, shared) */
    TFM_IN_VEH_VY   = 0x200u,   /**< bit 9: vehicle lateral speed (vehicle mode, shared) */
    TFM_IN_YAW_RATE = 0x400u    /**< bit 10: yaw rate (vehicle mode, shared) */
};

/** Per-wheel status flags. */
enum {
    TFM_ST_INPUT_CLAMPED = 1u << 0, /**< an input was outside its range (see clamped_inputs) */
    TFM_ST_INPUT_INVALID = 1u << 1, /**< an input was flagged invalid: all outputs 0 (see invalid_inputs) */
    TFM_ST_LOW_SPEED     = 1u << 2, /**< |Vx| < v_low: slips use the low-speed blend */
    TFM_ST_TABLE_EDGE    = 1u << 3  /**< an operating point was beyond a table axis (value held at the edge) */
};

/** Per-wheel inputs. Each field has a validity bit TFM_IN_* in `valid`. */
typedef struct {
    int32_t omega_q16;    /**< wheel angular speed, rad/s, Q16.16, +-600 */
    int32_t vx_q16;       /**< wheel-centre velocity along the wheel heading, m/s, Q16.16, +-100 (wheel mode) */
    int32_t vy_q16;       /**< wheel-centre velocity across the wheel (+y left), m/s, Q16.16, +-100 (wheel mode) */
    int32_t steer_q16;    /**< road-wheel steer angle, rad, Q16.16, +-0.8, + turns left (vehicle mode) */
    int32_t fz_q12;       /**< vertical load, N, Q20.12, 0..30000 */
    int32_t camber_q16;   /**< camber, rad, Q16.16, +-0.35 */
    int32_t pressure_q16; /**< inflation pressure, kPa, Q16.16, 50..600 */
    int32_t mu_road_q16;  /**< road friction potential, Q16.16, 0..2 (1 = table reference road) */
    uint32_t valid;       /**< TFM_IN_* bits of the fields above that are valid */
} tfm_est_wheel_input_t;

/** Inputs of one step. The vehicle fields are used in TFM_EST_VEL_VEHICLE mode only. */
typedef struct {
    tfm_est_wheel_input_t wheel[TFM_EST_WHEELS];
    int32_t vehicle_vx_q16;   /**< vehicle speed at the reference point, m/s, Q16.16, +-100 */
    int32_t vehicle_vy_q16;   /**< vehicle lateral speed, m/s, Q16.16, +-100 */
    int32_t yaw_rate_q16;     /**< rad/s, Q16.16, +-10, + counter-clockwise seen from above */
    uint32_t vehicle_valid;   /**< TFM_IN_VEH_VX | TFM_IN_VEH_VY | TFM_IN_YAW_RATE bits */
    /* Vehicle mode: axle_dvx_q16[a] is added to vehicle_vx_q16 for the wheels
     * of the front (a = 0) and rear (1) axle, so that each wheel's slip
     * compares its speed with the vehicle speed of the same instant when the
     * axle's wheel speeds were measured at another time than vehicle_vx_q16
     * (0: the same time); clamped to +-TFM_EST_AXLE_DVX_MAX_Q16 and flagged as
     * TFM_IN_VEH_VX; valid with vehicle_vx_q16. */
    int32_t axle_dvx_q16[2];  /**< vehicle speed at the axle's wheel-speed time - vehicle_vx_q16, m/s, Q16.16, +-2 */
} tfm_est_input_t;

/** Per-wheel outputs. All zero (except the status words) when an input is invalid. */
typedef struct {
    int32_t fx_q12;                 /**< longitudinal force, N, Q20.12 */
    int32_t fy_q12;                 /**< lateral force, N, Q20.12 */
    int32_t mz_q12;                 /**< aligning moment, N m, Q20.12 */
    int32_t utilization_q16;        /**< friction utilization (radius on the friction ellipse), Q16.16, 0..1 */
    int32_t fx_max_brake_q12;       /**< available |Fx| braking at this load / road / pressure, N, >= 0 */
    int32_t fx_max_drive_q12;       /**< available Fx driving, N, >= 0 */
    int32_t fy_max_q12;             /**< available |Fy|, N, >= 0 */
    int32_t slip_ratio_peak_brake_q16; /**< kappa of the braking peak (ABS target), Q16.16, <= 0 */
    int32_t slip_ratio_peak_drive_q16; /**< kappa of the driving peak (TCS target), Q16.16, >= 0 */
    int32_t slip_angle_peak_q16;    /**< |alpha| of the lateral peak, rad, Q16.16 (same for braking and driving) */
    int32_t mu_peak_brake_q16;      /**< peak |Fx|/Fz braking, Q16.16 */
    int32_t mu_peak_drive_q16;      /**< peak Fx/Fz driving, Q16.16 */
    int32_t mu_peak_lateral_q16;    /**< peak |Fy|/Fz, Q16.16 */
    int32_t mu_q16;                 /**< model friction used (mu_static mu_road (1 - As Vs)), Q16.16 (table mode: 0) */
    int32_t cx_n;                   /**< local longitudinal slip stiffness dFx/dkappa at kappa = 0, N per unit slip */
    int32_t cy_n_per_rad;           /**< local cornering stiffness dFy/dalpha at alpha = 0 (magnitude), N/rad */
    int32_t slip_ratio_q16;         /**< kappa used (after relaxation), Q16.16, -1..4 */
    int32_t slip_angle_q16;         /**< alpha used (after relaxation), rad, Q16.16 */
    int32_t rolling_radius_q16;     /**< re used, m, Q16.16 */
    uint32_t status;                /**< TFM_ST_* */
    uint32_t clamped_inputs;        /**< TFM_IN_* that were clamped */
    uint32_t invalid_inputs;        /**< TFM_IN_* that were invalid (needed inputs only) */
} tfm_est_wheel_output_t;

typedef struct {
    tfm_est_wheel_output_t wheel[TFM_EST_WHEELS];
} tfm_est_output_t;

/** Tire model. */
typedef enum {
    TFM_EST_MODEL_DUGOFF = 0, /**< Dugoff, Fancher & Segel 1970 (default) */
    TFM_EST_MODEL_GIM    = 1, /**< Gim & Nikravesh 1990-91 analytical brush */
    TFM_EST_MODEL_TABLE  = 2  /**< mu-slip curve tables scaled by load and road */
} tfm_est_model_t;

/** Combined slip (every form ends with the friction-ellipse bound, a radial
 *  scaling that keeps the force direction). */
typedef enum {
    TFM_EST_COMBINE_BRUSH   = 0, /**< brush theory (default): adhesion force along the stiffness-weighted
                                      theoretical slip (Cx sx, Cy sy), sliding force along the sliding velocity
                                      (Pacejka 2012 sec. 3.2.3); the table model: the curves at the
                                      equivalent pure slips of |K sigma| (normalized slip), same directions */
    TFM_EST_COMBINE_NATIVE  = 1, /**< the model's own published combined form (Dugoff 1970 / Gim 1990: the
                                      whole force along (Cx sx, Cy sy)); the table model: as BRUSH */
    TFM_EST_COMBINE_ELLIPSE = 2  /**< pure-slip forces scaled radially onto the friction ellipse (keeps the
                                      pure-slip direction): the form of the releases before issue 15, kept to
                                      replay and compare logs recorded with it */
} tfm_est_combine_t;

/** Where the wheel-centre velocities come from. */
typedef enum {
    TFM_EST_VEL_WHEEL   = 0, /**< per-wheel vx, vy inputs */
    TFM_EST_VEL_VEHICLE = 1  /**< vehicle vx, vy, yaw rate + steer + configured geometry */
} tfm_est_velocity_source_t;

/** Configuration (copied by init; validated). */
typedef struct {
    uint32_t model;            /**< tfm_est_model_t */
    uint32_t combine;          /**< tfm_est_combine_t (the table model: BRUSH or ELLIPSE; NATIVE = BRUSH) */
    uint32_t velocity_source;  /**< tfm_est_velocity_source_t */
    int32_t wheel_x_q16[TFM_EST_WHEELS]; /**< wheel position from the reference point, m, Q16.16, +-10 (vehicle mode) */
    int32_t wheel_y_q16[TFM_EST_WHEELS]; /**< m, Q16.16, +-10 (+ left) */
    int32_t rolling_radius_q28[TFM_EST_WHEELS]; /**< re per wheel, m, Q4.28, 0.1..2; 0 = from TFM_TABLE_ROLLING_RADIUS */
    int32_t v_low_q16;         /**< low-speed blend threshold v_low, m/s, Q16.16, 0.25..5 */
    uint32_t relaxation;       /**< 0 off, 1 first-order relaxation-length dynamics of slip */
    int32_t relax_min_q16;     /**< lower bound on the relaxation lengths, m, Q16.16, 0.01..1 */
} tfm_est_config_t;

/** Result of init / calibrate. */
typedef enum {
    TFM_EST_OK = 0,
    TFM_EST_ERR_NULL,            /**< null pointer argument */
    TFM_EST_ERR_CONFIG,          /**< a configuration field out of range (detail.field) */
    TFM_EST_ERR_MISSING_TABLE,   /**< the blob lacks a table the configuration needs (detail.table_id) */
    TFM_EST_ERR_TABLE_DIMS,      /**< a table has the wrong number of axes (detail.table_id) */
    TFM_EST_ERR_TABLE_AXIS,      /**< a table axis measures the wrong quantity or has the wrong unit (detail.table_id, detail.axis) */
    TFM_EST_ERR_TABLE_UNIT,      /**< a table has the wrong unit (detail.table_id) */
    TFM_EST_ERR_AXIS_MISMATCH,   /**< tables disagree on the breakpoints of a shared axis (detail.table_id, detail.axis) */
    TFM_EST_ERR_BUSY,            /**< calibrate: a previous switch has not taken effect yet */
    TFM_EST_ERR_TABLE_QFORMAT,   /**< a scalar table has frac_bits 0 (values >= 16384 are not physical here) (detail.table_id) */
    TFM_EST_STATUS_COUNT
} tfm_est_status_t;

/** What an init / calibrate error is about. */
typedef struct {
    uint32_t table_id; /**< TFM_TABLE_* concerned, 0 if none */
    uint32_t axis;     /**< axis slot 0..2 of that table (TFM_EST_ERR_TABLE_AXIS / AXIS_MISMATCH) */
    uint32_t field;    /**< TFM_EST_ERR_CONFIG: 1 model, 2 combine, 3 velocity_source, 4 wheel_x/y, 5 rolling radius, 6 v_low, 7 relaxation, 8 relax_min */
} tfm_est_detail_t;

/** Axis slots of a table set view. */
enum {
    TFM_EST_AXIS_LOAD = 0,       /**< from Fz Q20.12 */
    TFM_EST_AXIS_MU = 1,         /**< from mu_road Q16.16 */
    TFM_EST_AXIS_PRESSURE = 2,   /**< from kPa Q16.16 */
    TFM_EST_AXIS_SLIP_RATIO = 3, /**< from |kappa| Q16.16 (table model) */
    TFM_EST_AXIS_SLIP_ANGLE = 4, /**< from |alpha| Q16.16 (table model) */
    TFM_EST_AXIS_COUNT = 5
};
#define TFM_EST_TABLE_SLOTS 20u  /**< 16 scalar (id - 1) + 4 curve (id - 32 + 16) */
#define TFM_EST_OPT_TABLES 4u    /**< optional tables: ROLLING_RADIUS_SPEED, FY_BRAKE_CURVE, FY_DRIVE_CURVE, SLIDE_TURN */

/** The parsed table set: views into the caller's blob, which must outlive it. */
typedef struct {
    const int16_t *data[TFM_EST_TABLE_SLOTS]; /**< NULL if the configuration does not need the table */
    tfm_axis_t axis[TFM_EST_AXIS_COUNT];      /**< breakpoints point into the blob */
    int8_t shift[TFM_EST_TABLE_SLOTS];        /**< 16 - frac_bits: raw << shift is Q16.16 */
    int8_t axis_shift[TFM_EST_AXIS_COUNT];    /**< axis frac_bits - input frac bits */
    int8_t opt_shift[TFM_EST_OPT_TABLES];     /**< shift of each optional table, as shift[] */
    const int16_t *opt_data[TFM_EST_OPT_TABLES]; /**< the optional tables of tfm_tables.h (ROLLING_RADIUS_SPEED,
                                                      FY_BRAKE_CURVE, FY_DRIVE_CURVE, SLIDE_TURN: the table
                                                      model also sums it in the MU_STATIC slot, EST_SLT),
                                                      NULL if the blob has none */
    int32_t inv_mu_lo_q16;    /**< 1 / (lowest mu breakpoint), Q16.16: scales peaks and curves toward mu_road = 0 */
    uint32_t n_mu;            /**< strides of the scalar tables */
    uint32_t n_pressure;
    uint32_t n_sr;            /**< slip axis lengths of the curve tables (0 if absent) */
    uint32_t n_sa;
    uint32_t crc;             /**< CRC-32 of the blob (identifies the calibration) */
    /* the scalar tables' sums to Q16.16 (est_sum_q16), est_rsh32(sum, r) with
     * r = 15 - shift and the constants of est_shift_consts
     * (core/tfm_estimator_priv.h): (sum + sum_round) >> sum_rsh, minus sum_bias; r = 0
     * (the identity) for ROLLING_RADIUS, whose sum is kept */
    uint32_t sum_round[16];   /**< 2^31 + 2^(r-1) (2^31 for r = 0) */
    uint32_t sum_bias[16];    /**< 2^31 >> r */
    uint8_t sum_rsh[16];      /**< r */
    /* the inputs' shift onto the load, mu and pressure axes,
     * est_shift_cal(x, axis_shift) (est_shift_axis): for a shift l >= 0 the
     * clamp to [-in_a - 1, in_a], the left shift by in_sh and the fill in_b
     * of a clamped high x; for a shift -r < 0 the rounding right shift as
     * for the sums (in_a = 2^31 + 2^(r-1), in_sh = r, in_b = 2^31 >> r) */
    uint32_t in_a[3];         /**< l: 2^(31-l) - 1; r: 2^31 + 2^(r-1) */
    uint32_t in_b[3];         /**< l: 2^l - 1; r: 2^31 >> r */
    uint8_t in_sh[3];         /**< l or r */
    uint8_t in_left[3];       /**< 1: shift >= 0 */
    uint8_t in_reserved[2];
} tfm_est_tables_t;

/** Relaxation state of one wheel. */
typedef struct {
    int32_t kappa_q28;        /**< relaxed slip ratio, Q4.28 */
    int32_t tan_alpha_q28;    /**< relaxed tan(alpha), Q4.28 */
} tfm_est_wheel_state_t;

/** The estimator (caller-owned). Fields are private; use the functions. */
typedef struct {
    tfm_est_config_t cfg;
    tfm_est_tables_t set[2];          /**< active and standby table sets */
    volatile uint32_t active;         /**< 0 or 1: set in use */
    volatile uint32_t pending;        /**< 1: switch to the other set at the next step boundary */
    tfm_est_wheel_state_t state[TFM_EST_WHEELS];
    int32_t inv_2vlow_q16;            /**< 1 / (2 v_low), s/m, Q16.16 */
    uint32_t initialized;             /**< magic when init succeeded */
} tfm_est_t;

/** A configuration with the defaults: Dugoff + ellipse, wheel velocities,
 *  table radii, v_low 1 m/s, relaxation off, relax_min 0.05 m; geometry of a
 *  2.7 m wheelbase, 1.6 m track car (x 1.2 / -1.5 m, y +-0.8 m). */
void tfm_est_default_config(tfm_est_config_t *cfg);

/**
 * Initialize from a validated blob (tfm_blob_validate) and a configuration.
 * Checks that the blob holds every table the configuration needs, with the
 * expected axes (quantities and units, shared breakpoints) and units;
 * on error fills *detail (may be NULL) and leaves est unusable.
 * The blob's buffer is borrowed and must stay valid while in use.
 */
tfm_est_status_t tfm_est_init(tfm_est_t *est, const tfm_blob_t *blob,
                              const tfm_est_config_t *cfg, tfm_est_detail_t *detail);

/** Clear the dynamic state (relaxation); keep configuration and tables. */
void tfm_est_reset(tfm_est_t *est);

/**
 * Load a second validated blob into the standby set; it becomes active at
 * the start of the next tfm_est_step (never mid-step).  Same checks as init;
 * on error nothing changes.  TFM_EST_ERR_BUSY if a previous switch is still
 * pending.  May be called from a context the step preempts (single writer):
 * the standby set is completely written before the pending flag is set.
 */
tfm_est_status_t tfm_est_calibrate(tfm_est_t *est, const tfm_blob_t *blob,
                                   tfm_est_detail_t *detail);

/** One 1 ms step for all four wheels. Constant instruction count for a given
 *  configuration. Does nothing (outputs zeroed, INPUT_INVALID) if est is not initialized. */
void tfm_est_step(tfm_est_t *est, const tfm_est_input_t *in, tfm_est_output_t *out);

/** Short constant name of a status, never NULL. */
const char *tfm_est_status_name(tfm_est_status_t status);
/** Constant name of a table id ("MU_PEAK_BRAKE", ...), "unknown" otherwise. */
const char *tfm_est_table_name(uint32_t table_id);

#ifdef __cplusplus
}
#endif

#endif /* TFM_ESTIMATOR_H */
