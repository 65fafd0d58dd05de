/**
 * @file lg_tables.h
 * @brief Table-set generator: one tire file -> every table of
 *        core/tfm_tables.h over the axes of that contract, quantized, with
 *        an error report, serialized as a calibration blob (lg_blob_writer.h).
 *
 * Axes (tfm_tables.h): vertical load Fz [N], road friction potential
 * road_mu [-], inflation pressure [kPa] for the scalar tables; Fz, road_mu
 * and |kappa| or |alpha| [rad] for the curve tables (at nominal pressure).
 * The starting grid comes from the tire's [tables] section (lg_tire.h);
 * every breakpoint is snapped to its axis Q format first (so the model is
 * evaluated exactly at the breakpoints the ECU sees).
 *
 * Speed: every table holds the brush at zero sliding speed
 * (LG_TABLES_SLIDING_SPEED); the ECU applies the sliding-speed friction of
 * FRICTION_DECAY at the wheel's own speed (core/tfm_estimator.c
 * est_wheel_speed, tfm_estimator_curve.c).  The tire's [tables]
 * speed_m_per_s sets the range of that fit (sliding speeds 0 .. 0.3 x it).
 *
 * Every value is computed from the models, nothing is fitted to constants
 * (lg_tire_model.h: ring footprint where the tire has [ring], brush forces;
 * MU_STATIC is fitted to the brush model's own curves):
 *   MU_PEAK_* / SLIP_PEAK_* / ALPHA_PEAK  peak of the brush force-slip curve
 *       (dense sampling, golden-section refinement) and the smallest slip
 *       reaching (1 - 1e-3) of that peak (well defined on a Coulomb plateau
 *       and on the flat tops where the exact argmax is ill-conditioned; an
 *       ABS / TCS target 0.1 % below the peak force); searched over |kappa|
 *       0..slip_ratio_max and |alpha| 0..1 rad;
 *   CX_NORM, CY_NORM  brush slip stiffnesses at zero slip
 *       (lg_brush_stiffness, Pacejka 2012 eq. 3.11 generalised) / Fz;
 *   CGAMMA_NORM  dFy/dgamma at gamma = 1e-4 rad (brush camber spin) / Fz;
 *   TRAIL  -Mz/Fy at alpha = 1e-4 rad (a/3 for a parabolic brush);
 *   HALF_LENGTH  a (ring Lc/2 or the file's contact length);
 *   RELAX_X, RELAX_Y  C_kappa / K_cx and C_alpha / K_cy (stretched string:
 *       relaxation length = slip stiffness / carcass stiffness, Pacejka 2012
 *       sec. 7.2 / 5.x);
 *   ROLLING_RADIUS  ring free rolling radius R*e (eq. 24) or the file's Re
 *       at standstill (MF 6.1: Re at Vx = 0, its speed growth in
 *       ROLLING_RADIUS_SPEED);
 *   ROLLING_RADIUS_SPEED  (Magic Formula only) Re(100 m/s) - Re(0), the
 *       qV1 term of the free radius (MF-Tyre 6.1; lg_mf.c rolling_radius);
 *   FY_BRAKE_CURVE, FY_DRIVE_CURVE  (Magic Formula only) Fy / Fz of the
 *       complete Magic Formula (offsets and combined slip, left tire) at
 *       alpha = 0, gamma = 0 vs |kappa| braking / driving: ply-steer,
 *       conicity and SVyk, which the odd tables above do not hold;
 *   SLIDE_TURN  (Magic Formula only) the table model's share of the sliding
 *       force kept along the adhesion direction at psi = 1, fitted to the
 *       file's combined-slip force direction (lg_tables_turn.h); one value
 *       for the whole set;
 *   MU_STATIC  Dugoff's effective mu0 / road_mu: least squares of the ECU's
 *       Dugoff + friction-ellipse force against the brush curves (Coulomb
 *       friction at the law's zero-speed value at the mean pressure, on the
 *       reference road) over 0.5 .. 1.5 x the peak slips (lg_dugoff_fit.h;
 *       about 1.10 x the law's mu0 for a parabolic brush); one value per
 *       (load, pressure), the same for every road_mu;
 *   FRICTION_DECAY  least-squares Dugoff As of the law over sliding speeds
 *       0 .. 0.3 x speed (exact for Dugoff, 0 for Coulomb);
 *   curves  |Fx|/Fz braking, Fx/Fz driving, |Fy|/Fz, and -Mz/Fy vs |alpha|.
 *
 * Quantization and errors: each table's Q format is the largest that holds
 * its max |value| (lg_blob_choose_frac_bits); values are rounded to nearest.
 * Grid error = max |stored - model| at grid points, in LSB (<= 0.5 unless
 * saturated; must be <= 1).  Interpolation error = max over every cell of
 * |multilinear interpolation of the stored corners - model| at the cell
 * centre, relative to the table's range (max - min over the grid; at least
 * 1 LSB absolute).  Axes are refined (the worst cell of a failing table is
 * bisected along the axis whose edge midpoint shows the largest 1-D error)
 * until every table is within tolerance (default 0.5 %) or an axis reaches
 * TFM_AXIS_MAX_LENGTH points.
 *
 * Determinism: the same tire file and options give byte-identical output.
 * Off-ECU code: malloc, double, stdio.
 */
#ifndef LG_TABLES_H
#define LG_TABLES_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "lg_tables_peak.h" /* lg_tables_peak, lg_tables_critical_slip: the peak search */
#include "lg_tire.h"
#include "lg_tables_phys.h"
#include "lg_tire_model.h"
#include "tfm_interp.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Axis slots of a table set. */
enum {
    LG_AX_LOAD = 0,
    LG_AX_MU = 1,
    LG_AX_PRESSURE = 2,
    LG_AX_SLIP = 3,
    LG_AX_ALPHA = 4,
    LG_AX_COUNT = 5
};

/** Tables of every set (TFM_TABLE_SET_SCALAR / _CURVE) ... */
#define LG_TABLES_REQUIRED 20
/** ... and of a Magic Formula tire's, with the optional ROLLING_RADIUS_SPEED,
 *  FY_BRAKE_CURVE, FY_DRIVE_CURVE and SLIDE_TURN (tfm_tables.h) */
#define LG_TABLES_COUNT 24
/** Sliding-speed scale of the brush evaluations of every table [m/s]: 0 (the
 *  speed term is the ECU's, from FRICTION_DECAY). */
#define LG_TABLES_SLIDING_SPEED 0.0
#define LG_TABLES_GENERATOR "lut_gen 1.0"

typedef struct {
    int quantity;      /**< TFM_QTY_* */
    int unit;          /**< TFM_UNIT_* */
    int frac_bits;     /**< Q format of the breakpoints (int32) */
    int n;
    double v[TFM_AXIS_MAX_LENGTH]; /**< breakpoints, exactly representable at frac_bits */
    const char *name;
} lg_axis_t;

typedef struct {
    int id;            /**< TFM_TABLE_* */
    const char *name;  /**< lower-case name ("mu_peak_brake") */
    int unit;          /**< TFM_UNIT_* */
    int axes[3];       /**< LG_AX_* slots, first slowest */
    int frac_bits;     /**< Q format of the values (int16) */
    size_t count;
    double *value;     /**< model values at the grid (count) */
    int16_t *raw;      /**< stored values (count) */
    double min, max, range;
    double grid_err_lsb;       /**< max |raw/2^n - value| / LSB */
    double interp_err;         /**< max error at cell centres (table unit) */
    double interp_err_frac;    /**< interp_err / range */
    double tolerance;          /**< absolute goal (tol x range, >= 1 LSB) */
    int worst[3];              /**< worst cell (lower corner indices) */
    int saturated;             /**< values clipped to int16 */
    int ok;                    /**< grid <= 1 LSB and interpolation within tolerance */
} lg_table_t;

typedef struct {
    int coarse;          /**< 1: small starting grid (tests); refinement still applies */
    int max_passes;      /**< refinement passes, 0 = default 400 */
    double tolerance;    /**< > 0 overrides the tire's refine_tolerance */
    FILE *log;           /**< progress lines (NULL = quiet) */
} lg_tables_options_t;

typedef struct {
    char tire_id[LG_TIRE_ID_MAX + 1];
    double nominal_pressure_kpa;
    double speed_m_per_s;
    double tolerance;
    lg_axis_t axis[LG_AX_COUNT];
    lg_table_t table[LG_TABLES_COUNT];
    int n_tables;
    int passes;
    int converged;       /**< every table ok */
    long model_points;   /**< distinct model evaluations (scalar points + curve points) */
    long ring_solves;
    uint8_t *blob;       /**< serialized blob (malloc) */
    size_t blob_len;
    int has_physics;     /**< 1: physics holds the summary (lg_tables_generate) */
    lg_tables_physics_t physics;
} lg_table_set_t;

/**
 * Generate the table set of tire t. opt may be NULL (defaults). Returns 0 on
 * success (the set may still have tables that are not ok: see converged),
 * -1 on a hard error (model failure, blob writer refusal) with err set.
 * Free with lg_table_set_free.
 */
int lg_tables_generate(const lg_tire_t *t, const lg_tables_options_t *opt, lg_table_set_t *set,
                       char *err, size_t err_size);

void lg_table_set_free(lg_table_set_t *set);

/** Value of table `ti` at indices (i0, i1, i2) (unused trailing indices 0). */
size_t lg_table_index(const lg_table_set_t *set, const lg_table_t *tb, int i0, int i1, int i2);

#ifdef __cplusplus
}
#endif

#endif /* LG_TABLES_H */
