/**
 * @file tfm_tables.h
 * @brief The table set: which tables a calibration blob for the estimator
 *        holds, over which axes, in which units. The contract between
 *        lut_gen (writer) and core/tfm_estimator (reader).
 *
 * Axes (one axis directory entry each, quantity from tfm_blob.h):
 *   TFM_QTY_VERTICAL_LOAD  Fz in N            (e.g. 8..12 points, 0 .. 1.6 x rated load)
 *   TFM_QTY_ROAD_FRICTION  mu_road            (e.g. 0.1 .. 1.2)
 *   TFM_QTY_PRESSURE       inflation, kPa     (e.g. 3 points around nominal)
 *   TFM_QTY_SLIP_RATIO     |kappa|, 0 .. 1    (curve axis, dense near the peak)
 *   TFM_QTY_SLIP_ANGLE     |alpha| in rad, 0 .. ~0.35 (curve axis)
 * The Q format of every axis and table is chosen by lut_gen from its range and
 * recorded in the blob; the core reads it from the descriptor.
 *
 * Scalar tables: 3-D over (load, road friction, pressure), first axis slowest.
 * Curve tables:  3-D over (load, road friction, slip axis), at the tire's
 *                nominal pressure.
 * Sign convention: ISO 8855 / SAE J670 (x forward, y left, z up;
 * kappa = (Omega re - Vx)/|Vx| > 0 driving, alpha = atan(Vsy/|Vx|)). Tables
 * hold magnitudes; the core applies the signs (the FY_*_KAPPA curves are
 * signed: a force, not a magnitude).
 *
 * Optional tables (TFM_TABLE_SET_OPTIONAL_*): written by lut_gen only for a
 * tire that has them (a Magic Formula .tir: its ply-steer / conicity and
 * combined-slip lateral force at zero slip angle, its speed-dependent free
 * radius, its combined-slip force direction); the physical models are
 * symmetric in slip angle and their radius does not depend on speed, so
 * their sets omit them, and a set without them runs as if they were zero,
 * SLIDE_TURN excepted: without it the table model takes its built-in turning
 * share 0.38 (tfm_estimator_curve.c).  The blob format is unchanged: a core
 * that does not know them ignores them.
 */
#ifndef TFM_TABLES_H
#define TFM_TABLES_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    /* ---- scalar tables, axes (load, road friction, pressure) ---- */
    TFM_TABLE_MU_PEAK_BRAKE     = 1,  /**< peak |Fx|/Fz in braking, unit NONE */
    TFM_TABLE_MU_PEAK_DRIVE     = 2,  /**< peak Fx/Fz in driving, unit NONE */
    TFM_TABLE_MU_PEAK_LATERAL   = 3,  /**< peak |Fy|/Fz, unit NONE */
    TFM_TABLE_SLIP_PEAK_BRAKE   = 4,  /**< |kappa| at the braking peak (ABS target), unit NONE */
    TFM_TABLE_SLIP_PEAK_DRIVE   = 5,  /**< kappa at the driving peak (TCS target), unit NONE */
    TFM_TABLE_ALPHA_PEAK        = 6,  /**< |alpha| at the lateral peak, unit RAD */
    TFM_TABLE_CX_NORM           = 7,  /**< longitudinal slip stiffness / Fz at kappa = 0, unit NONE (1/unit slip) */
    TFM_TABLE_CY_NORM           = 8,  /**< cornering stiffness / Fz at alpha = 0, unit PER_RAD */
    TFM_TABLE_CGAMMA_NORM       = 9,  /**< camber stiffness / Fz at gamma = 0, unit PER_RAD */
    TFM_TABLE_TRAIL             = 10, /**< pneumatic trail at alpha -> 0, unit METRE */
    TFM_TABLE_HALF_LENGTH       = 11, /**< contact half-length a, unit METRE */
    TFM_TABLE_RELAX_X           = 12, /**< longitudinal relaxation length, unit METRE */
    TFM_TABLE_RELAX_Y           = 13, /**< lateral relaxation length, unit METRE */
    TFM_TABLE_ROLLING_RADIUS    = 14, /**< effective rolling radius re, unit METRE */
    TFM_TABLE_MU_STATIC         = 15, /**< friction at zero sliding speed / mu_road used by Dugoff and Gim, unit NONE:
                                             Dugoff's effective mu0, fitted by lut_gen (lg_dugoff_fit.c) to the
                                             brush curves over 0.5..1.5 x the peak slips (about 1.02..1.12 x the
                                             friction law's mu0) */
    TFM_TABLE_FRICTION_DECAY    = 16, /**< Dugoff As in mu = mu0 (1 - As Vs), unit S_PER_M */
    /* ---- optional scalar table, axes (load, road friction, pressure) ---- */
    TFM_TABLE_ROLLING_RADIUS_SPEED = 17, /**< growth of the effective rolling radius from standstill to
                                              100 m/s, unit METRE: re(V) = ROLLING_RADIUS + this (V / 100 m/s)^2
                                              (MF-Tyre 6.1 free radius R_Omega = R0 (qre0 + qV1 (Omega R0 / V0)^2):
                                              R0 qV1 (100 m/s / V0)^2; ROLLING_RADIUS is then at V = 0) */
    TFM_TABLE_SLIDE_TURN        = 18, /**< table model's combined slip: the share of the brush's sliding
                                              part that keeps the adhesion direction at psi = 1 (0 .. 0.5,
                                              unit NONE; tfm_estimator_curve.c), fitted by lut_gen to the
                                              combined-slip force direction of a Magic Formula tire; a set
                                              without it uses 0.38, the fit to lut_gen's 2-D brush */
    /* ---- curve tables, axes (load, road friction, slip) ---- */
    TFM_TABLE_MUX_BRAKE_CURVE   = 32, /**< |Fx|/Fz vs |kappa| braking, unit NONE */
    TFM_TABLE_MUX_DRIVE_CURVE   = 33, /**< Fx/Fz vs kappa driving, unit NONE */
    TFM_TABLE_MUY_CURVE         = 34, /**< |Fy|/Fz vs |alpha|, unit NONE */
    TFM_TABLE_TRAIL_CURVE       = 35, /**< pneumatic trail vs |alpha|, unit METRE */
    /* ---- optional curve tables, axes (load, road friction, |kappa|) ---- */
    TFM_TABLE_FY_BRAKE_CURVE    = 36, /**< Fy/Fz at zero slip angle vs |kappa| braking, of the tire mounted
                                           on the left (ISO 8855, signed; a right wheel's is the opposite:
                                           the mirrored tire), unit NONE */
    TFM_TABLE_FY_DRIVE_CURVE    = 37  /**< the same, driving */
} tfm_table_id_t;

#define TFM_TABLE_SET_SCALAR_FIRST 1
#define TFM_TABLE_SET_SCALAR_LAST  16
#define TFM_TABLE_SET_CURVE_FIRST  32
#define TFM_TABLE_SET_CURVE_LAST   35
#define TFM_TABLE_SET_OPTIONAL_SCALAR 17 /* TFM_TABLE_ROLLING_RADIUS_SPEED */
#define TFM_TABLE_SET_OPTIONAL_SCALAR_LAST 18 /* TFM_TABLE_SLIDE_TURN */
#define TFM_TABLE_SET_OPTIONAL_CURVE_FIRST 36
#define TFM_TABLE_SET_OPTIONAL_CURVE_LAST  37

#ifdef __cplusplus
}
#endif

#endif /* TFM_TABLES_H */
