/**
 * @file lg_tables_turn.h
 * @brief The SLIDE_TURN table (tfm_tables.h) of a tire: the share of the
 *        brush's sliding part that the ECU's table model keeps along the
 *        adhesion direction at psi = 1 (core/tfm_estimator_curve.c,
 *        tfm_est_curve_shares), fitted to the tire's own combined-slip force
 *        direction.
 *
 * The table model points the combined force along
 *   u = unit(wa u_a + ws u_s),  u_a along K sigma = (cx kappa, cy tan alpha),
 *   u_s along the slip (kappa, tan alpha) (against the sliding velocity),
 *   wa = 3 psi l^2 + t ws0, ws = (1 - t) ws0, ws0 = 1 - 3 l^2 + 2 l^3,
 *   l = max(1 - psi, 0), t = min(T / psi, 0.5) / max(psi, 1),
 *   psi = |K sigma| / (3 (1 + kappa) mu_peak)
 * (the parabolic brush's adhesion and sliding shares, Gim & Nikravesh 1990;
 * the sliding elements' force turning from the adhesion direction to the
 * sliding velocity, Pacejka 2012 sec. 3.2.3).  T is a property of the tire:
 * 0.38 for lut_gen's 2-D brush (the core's default); a Magic Formula's
 * combined-slip weighting functions (Pacejka 2012 eq. 4.E50-4.E58) turn the
 * force further toward the sliding direction.  The fit: the T in
 * [0, 0.5] (steps of 1/1024) that minimizes the force error from the
 * direction alone, sum over the slip points of (|F| sin(theta_u - theta_F)
 * / (mu Fz))^2, theta the angle from the x axis of |Fx|, |Fy|; the points:
 * braking and driving slip ratios 0.5, 1, 1.5, 2 and 3 times the peak slip
 * with slip angles 0.1, 0.2, 0.4, 0.7 and 1 times the lateral peak slip
 * angle (the region ABS, TCS and ESC work in), at each state and road
 * friction the caller gives.  Deterministic; off-ECU code (double, libm).
 */
#ifndef LG_TABLES_TURN_H
#define LG_TABLES_TURN_H

#include "lg_tire_model.h"

#ifdef __cplusplus
extern "C" {
#endif

/** One operating point of the fit: a tire state (its load and pressure), a
 *  road friction and the ECU's tables there. */
typedef struct {
    const lg_tire_state_t *st;
    double road_mu;
    double cx_norm;      /**< CX_NORM, 1 / unit slip */
    double cy_norm;      /**< CY_NORM, 1 / rad */
    double mu_peak[3];   /**< MU_PEAK_BRAKE, _DRIVE, _LATERAL at road_mu */
    double slip_peak[3]; /**< SLIP_PEAK_BRAKE, _DRIVE, ALPHA_PEAK (rad) */
} lg_turn_point_t;

/** Upper end of the fitted share (the core's EST_SLIDE_TURN_MAX). */
#define LG_TURN_MAX 0.5

/**
 * Fits T over the n operating points pts (n >= 1) into *turn (0 .. LG_TURN_MAX).
 * Returns 0, or -1 if a force evaluation failed or an input is not finite
 * or not positive (*turn then 0.38).
 */
int lg_tables_slide_turn(const lg_turn_point_t *pts, int n, double *turn);

#ifdef __cplusplus
}
#endif

#endif /* LG_TABLES_TURN_H */
