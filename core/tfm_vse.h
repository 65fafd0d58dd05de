/**
 * @file tfm_vse.h
 * @brief Vehicle-state estimators of the ECU (fixed point): what a car's bus
 *        does not carry.  Vehicle reference speed, wheel loads, the
 *        torque-balance longitudinal force of each wheel, each wheel's road
 *        friction potential mu_hat with a confidence, the lateral speed, and
 *        the plausibility cross-checks of the sensors they rest on.
 *
 * One call of tfm_vse_step() per 1 ms period.  Everything lives in the
 * caller-owned tfm_vse_t; no allocation, no floating point, no I/O, no
 * recursion, no data-dependent loop (the only loops run over the four
 * wheels).  Schedule (tfm_vse.c): every step the filters, the CG wheel
 * speeds, the loads, the reference speed, the slips, free rolling and the
 * lateral speed; in slot s = (step count mod TFM_VSE_SLOTS) the torque
 * balance, radius, plausibility checks and friction update of wheel s, so
 * fx_q12, domega_q16, radius_q28, mu_hat_q16 and mu_conf_q16 of a wheel are
 * refreshed every 4 ms and held in between.  Selects are branch-free masks:
 * the instruction count of a step depends only on its slot, never on the
 * inputs (make bench-vse prints it per slot).
 *
 * Methods (the equations are in the .c files):
 *  1 Reference speed (tfm_vse.c): the classic ABS reference-speed logic,
 *    slope-limited selection of the wheel speeds with extrapolation while
 *    every wheel slips (Bosch, Automotive Handbook, "Antilock braking
 *    system"; Burckhardt 1993, Fahrwerktechnik: Radschlupf-Regelsysteme,
 *    ch. 5), in the ESP form that takes the slopes from the longitudinal
 *    accelerometer (van Zanten, Erhardt & Pfaff 1995, SAE 950759, "VDC,
 *    the vehicle dynamics control system of Bosch"): braking selects the
 *    fastest wheel, driving the slowest (the fastest non-driven one); the
 *    reference extrapolates v += ax dt and moves toward the selected wheel
 *    no faster than +m_fast (toward free rolling) / -m_slow (toward slip)
 *    around that, and not at all toward slip while every wheel slips.
 *    Per-wheel rolling-radius factors adapt in free rolling toward the mean
 *    of the four wheels (tolerance / tire-wear compensation).
 *  2 Wheel loads (tfm_vse.c): static axle loads and the quasi-static load
 *    transfer of ax and ay, lateral transfer split by the roll-stiffness
 *    share (Gillespie 1992, Fundamentals of Vehicle Dynamics, eq. 2-26 and
 *    ch. 8): Fz = m g l_other/(2L) -/+ m ax h/(2L) -/+ m ay h phi/t.
 *  3 Longitudinal force (tfm_vse.c): the wheel's torque balance
 *    J dOmega/dt = T_drive - T_brake - r Fx, so
 *    Fx = (T_drive - T_brake - J dOmega/dt) / r, T_brake = k_axle p.
 *    dOmega/dt is the derivative of a critically damped second-order
 *    low-pass (two first-order stages of time constant tau = 2^n ms):
 *    G(s) = s / (tau s + 1)^2, whose group delay at low frequency is 2 tau
 *    (8 ms with the default n = 2).  The torque is filtered by the same two
 *    stages, so Fx refers to one instant (t - 2 tau).
 *  4 Friction potential (tfm_vse_mu.c): per axle, uniform grids built at
 *    init (those of (e) by tfm_vse_background) from the calibration (MU_PEAK_BRAKE, SLIP_PEAK_BRAKE, the
 *    MUX_BRAKE_CURVE decline past the peak) give mu(peak |Fx|/Fz), the peak
 *    slip of a candidate mu and the curve's decline; the measured
 *    f = |Fx| / Fz (referred to the grids' pressure and load to first order)
 *    is (a) always a lower bound: the force cannot exceed the friction, so
 *    mu_hat >= mu(peak = (|Fx| - e) / Fz), e the torque balance's error
 *    bound; (b) an estimate of the potential only where the tire saturates:
 *    |kappa| beyond 1.25 x the peak slip of mu_hat, or the wheel running
 *    into the unstable side (slip rising while the inertia term takes > 1/3
 *    of the torque: the classic ABS estimate, the force when the wheel's
 *    deceleration shows the peak passed; Burckhardt 1993, ch. 5); a large
 *    force deficit there is the fast low-friction cue; (c) near the peak
 *    a sample above mu_hat raises it; (d) on the stable side, from a
 *    quarter of the peak slip on, an upper bound: the curve of mu_hat at
 *    the lowest slip the wheel may have (|kappa| less the slip's error bound
 *    0.5 % + 0.15 m/s / v) against the highest force it may carry
 *    ((|Fx| + e) / Fz): the road friction is at most mu_hat times their
 *    ratio (the curve grows with mu with an exponent <= 1; the curves of
 *    the road frictions are taken similar, one shape over |kappa| / kappa_peak:
 *    Pacejka 2012, sec. 3.2), so a wheel braked near the peak of a
 *    low-friction road lowers mu_hat before it saturates (wet at the ABS's
 *    slip, dry -> ice) and never below the truth while the errors are within
 *    their bounds (the utilization cue: where the curve already depends on
 *    mu); (e) in gentle braking (|Fx|/Fz 0.15..0.45, 100..600 ms after
 *    >= 200 ms of free rolling in a row) the slip-slope cue of Gustafsson 1997,
 *    Automatica 33(6), as the vehicle-level classification of Mueller,
 *    Uchanski & Hedrick 2003, ASME JDSMC 125(4): the slip each wheel needs
 *    (below its offset learnt in free rolling, the filter's lag removed)
 *    against the curve table of mu ~0.6 and ~1.0 at its load, for the
 *    force sum |Fx| / sum Fz from the accelerometer (less its bias and
 *    its free-rolling coast-down, scaled with v^2), interpolated to a mu that mu_hat moves
 *    toward with a confidence of at most 0.375 (a weak cue; skipped while
 *    the two wheels of an axle slip differently: split friction).  Not while the wheel's
 *    pressure reads ~0 with the driver braking (item 6's stuck-at-zero
 *    pattern: the force is unknown).  The confidence rises with each
 *    saturated sample or narrow bound (within a quarter of mu_hat of the
 *    lower bound (a)), toward 0.5 on a wider bound or a lower bound alone,
 *    and decays exponentially (TFM_VSE_CONF_DECAY_MS) when unexcited while
 *    mu_hat holds.  No update below 6 m/s or while the tone wheel's tooth
 *    period exceeds the filter's tau (the balance's inertia term is then the
 *    speed signal's staircase).  One wheel per step (round robin): each
 *    wheel every 4 ms.
 *  5 Lateral speed (tfm_vse.c): kinematic observer
 *    dvy/dt = ay - r vx + (vy_ss - vy) / tau_vy, vy_ss = b r - vx m (a/L) ay / C_r
 *    (integration of the kinematic relation, e.g. Fukada 1999, Vehicle
 *    System Dynamics 32, "Slip-angle estimation for vehicle stability
 *    control", with the rear axle's linear slip angle as the pseudo
 *    measurement that bounds its drift), the correction weighted down as
 *    |ay| approaches TFM_VSE_AY_LINEAR (the linear range of the rear axle).
 *  6 Plausibility (tfm_vse.c): wheel-speed dropout (a fall to < 1/8 of a
 *    speed > 20 rad/s in one step: no wheel decelerates that fast), a stuck
 *    wheel-speed signal (the same raw value for 50 steps while it deviates
 *    from the median of the four by > 0.1 m/s + 2 %), a wheel brake pressure stuck at
 *    zero (the driver brakes, the wheel slips in braking, and the torque
 *    balance with that pressure finds no braking force, net 25 of its
 *    slots = 100 ms), an
 *    accelerometer bias (|ax - dv/dt of the wheels| > 0.5 m/s^2 as learnt in
 *    free rolling).  Fallbacks: a faulted wheel speed leaves the reference,
 *    the radius adaptation and the friction estimate (its slip and force
 *    are reported 0 and invalid); a faulted brake pressure is replaced by
 *    the master-cylinder pressure (an upper bound) and that wheel's
 *    friction update stops; the learnt ax bias is subtracted (flagged when
 *    large).  Faults latch until tfm_vse_reset().
 *
 * Fixed-point formats (raw int32 = real * 2^n): _q16 Q16.16, _q12 Q20.12
 * (forces N, torques N m, loads N), _q24 Q8.24, _q28 Q4.28 (radius m);
 * _kg / _n plain integers.  Stack: one step <= 256 bytes (make test).
 */
#ifndef TFM_VSE_H
#define TFM_VSE_H

#include <stdint.h>
#include "tfm_blob.h"
#include "tfm_interp.h"

#ifdef __cplusplus
extern "C" {
#endif

#define TFM_VSE_WHEELS 4u            /**< FL, FR, RL, RR */
#define TFM_VSE_CONF_DECAY_MS 2048u  /**< confidence decay time constant when unexcited, ms */
#define TFM_VSE_AY_LINEAR_Q16 (4 * 65536) /**< |ay| at which the vy correction weight reaches 0, m/s^2 */
#define TFM_VSE_MU_GRID 33u          /**< friction-model grid over road mu / |Fx|/Fz: 0..2 in steps of 1/16 */
#define TFM_VSE_SLIP_GRID 17u        /**< friction-model grid over |kappa|: 0..1 in steps of 1/16 */
#define TFM_VSE_SLOTS 4u             /**< steps of the round-robin schedule (one wheel's slot work per step) */
#define TFM_VSE_CUE_GRID 12u         /**< gentle-braking cue grid over |kappa|: 0..4.3 % in steps of 1/256 */

/* ---- input validity bits (tfm_vse_input_t.valid) ----------------------- */
#define TFM_VSE_IN_OMEGA(w)    ((uint32_t)1u << (uint32_t)(w))         /**< wheel speed of wheel w */
#define TFM_VSE_IN_BRAKE(w)    ((uint32_t)1u << (4u + (uint32_t)(w)))  /**< brake pressure of wheel w */
#define TFM_VSE_IN_DRIVE(w)    ((uint32_t)1u << (8u + (uint32_t)(w)))  /**< drive torque of wheel w */
#define TFM_VSE_IN_FZ(w)       ((uint32_t)1u << (12u + (uint32_t)(w))) /**< optional load hint of wheel w */
#define TFM_VSE_IN_TIRE_P(w)   ((uint32_t)1u << (16u + (uint32_t)(w))) /**< inflation pressure of wheel w */
#define TFM_VSE_IN_AX          ((uint32_t)1u << 20u)
#define TFM_VSE_IN_AY          ((uint32_t)1u << 21u)
#define TFM_VSE_IN_YAW         ((uint32_t)1u << 22u)
#define TFM_VSE_IN_STEER       ((uint32_t)1u << 23u)
#define TFM_VSE_IN_MC          ((uint32_t)1u << 24u)          /**< master-cylinder pressure */

/* ---- documented input ranges (clamped) ---------------------------------- */
#define TFM_VSE_OMEGA_MAX_Q16  (600 * 65536)    /**< 0..600 rad/s */
#define TFM_VSE_BRAKE_MAX_Q16  (30000 * 65536)  /**< 0..30000 kPa (300 bar) */
#define TFM_VSE_TORQUE_MAX_Q12 (10000 * 4096)   /**< |T_drive| <= 10000 N m */
#define TFM_VSE_ACCEL_MAX_Q16  (30 * 65536)     /**< |ax|, |ay| <= 30 m/s^2 */
#define TFM_VSE_YAW_MAX_Q16    (10 * 65536)     /**< |yaw rate| <= 10 rad/s */
#define TFM_VSE_STEER_MAX_Q16  52429            /**< |steer| <= 0.8 rad */
#define TFM_VSE_FZ_MAX_Q12     (30000 * 4096)   /**< 0..30000 N */
#define TFM_VSE_TIRE_P_MIN_Q16 (50 * 65536)     /**< 50..600 kPa */
#define TFM_VSE_TIRE_P_MAX_Q16 (600 * 65536)

/** Per-wheel status (tfm_vse_wheel_out_t.status). */
enum tfm_vse_wheel_status_bits {
    TFM_VSE_W_SPEED_FAULT = 1u << 0,  /**< wheel-speed signal implausible (latched): excluded */
    TFM_VSE_W_BRAKE_FAULT = 1u << 1,  /**< brake pressure stuck at zero (latched): master cylinder used */
    TFM_VSE_W_FZ_INPUT    = 1u << 2,  /**< the load hint was valid and plausible and is used */
    TFM_VSE_W_FZ_REJECTED = 1u << 3,  /**< a valid load hint was implausible (> +-50 % of the model): model used */
    TFM_VSE_W_FX_INVALID  = 1u << 4,  /**< no torque-balance force: speed fault, locked or below 1 m/s */
    TFM_VSE_W_MU_UPDATED  = 1u << 5,  /**< this step updated mu_hat of this wheel */
    TFM_VSE_W_MU_ABOVE    = 1u << 6,  /**< last sample above the table's highest road friction (clamped) */
    TFM_VSE_W_MU_BELOW    = 1u << 7   /**< last sample below the lowest: extrapolated toward 0 */
};

/** Vehicle status (tfm_vse_output_t.status). */
enum tfm_vse_vehicle_status_bits {
    TFM_VSE_V_ALL_SLIP   = 1u << 0,  /**< every wheel slips: the reference extrapolates ax */
    TFM_VSE_V_DRIVE      = 1u << 1,  /**< driving mode (select-low), else braking / coasting */
    TFM_VSE_V_AX_BIAS    = 1u << 2,  /**< learnt accelerometer bias > 0.5 m/s^2 (subtracted) */
    TFM_VSE_V_NO_AX      = 1u << 3,  /**< ax invalid: fixed 1 g slope limits (classic ABS) */
    TFM_VSE_V_NO_WHEELS  = 1u << 4,  /**< no plausible wheel speed: pure extrapolation */
    TFM_VSE_V_VY_OPEN    = 1u << 5,  /**< vy without correction (|ay| high, yaw or ay invalid) */
    TFM_VSE_V_FREE_ROLL  = 1u << 6   /**< free rolling: bias and radii adapting */
};

/** Inputs of one step (what the bus carries). Invalid fields are ignored. */
typedef struct {
    int32_t omega_q16[TFM_VSE_WHEELS];     /**< wheel speed, rad/s, Q16.16, 0..600 (tone wheel: magnitude) */
    int32_t brake_kpa_q16[TFM_VSE_WHEELS]; /**< wheel-circuit brake pressure, kPa, Q16.16, 0..30000 */
    int32_t drive_nm_q12[TFM_VSE_WHEELS];  /**< drive torque at the wheel, N m, Q20.12, +-10000 */
    int32_t fz_q12[TFM_VSE_WHEELS];        /**< optional load hint, N, Q20.12, 0..30000 */
    int32_t tire_kpa_q16[TFM_VSE_WHEELS];  /**< inflation pressure, kPa, Q16.16, 50..600 (invalid: nominal) */
    int32_t ax_q16;                        /**< longitudinal acceleration (accelerometer), m/s^2, Q16.16 */
    int32_t ay_q16;                        /**< lateral acceleration, m/s^2, Q16.16 (+ left) */
    int32_t yaw_q16;                       /**< yaw rate, rad/s, Q16.16 (+ counter-clockwise) */
    int32_t steer_q16;                     /**< front road-wheel steer angle, rad, Q16.16 */
    int32_t mc_kpa_q16;                    /**< master-cylinder pressure, kPa, Q16.16, 0..30000 */
    uint32_t valid;                        /**< TFM_VSE_IN_* */
} tfm_vse_input_t;

/** Per-wheel outputs. */
typedef struct {
    int32_t fz_q12;        /**< wheel load used, N, Q20.12 */
    int32_t fx_q12;        /**< torque-balance longitudinal force, N, Q20.12 (at t - 2 tau) */
    int32_t domega_q16;    /**< dOmega/dt, rad/s^2, Q16.16 (at t - 2 tau) */
    int32_t slip_q16;      /**< slip ratio against the reference, Q16.16, -1..4 */
    int32_t radius_q28;    /**< rolling radius used: adapted, at the current load, m, Q4.28 */
    int32_t mu_hat_q16;    /**< road friction potential, Q16.16, 0..2 */
    int32_t mu_conf_q16;   /**< its confidence, Q16.16, 0..1 */
    uint32_t status;       /**< TFM_VSE_W_* */
} tfm_vse_wheel_out_t;

typedef struct {
    tfm_vse_wheel_out_t wheel[TFM_VSE_WHEELS];
    int32_t v_ref_q16;     /**< vehicle reference speed (longitudinal, CG), m/s, Q16.16, >= 0 */
    int32_t ax_q16;        /**< ax used (bias removed; 0 when invalid), m/s^2, Q16.16 */
    int32_t ax_bias_q16;   /**< learnt accelerometer bias, m/s^2, Q16.16 */
    int32_t vy_q16;        /**< lateral speed at the CG, m/s, Q16.16 */
    int32_t vy_quality_q16;/**< weight of the vy correction, Q16.16, 0..1 (0: open integration) */
    uint32_t status;       /**< TFM_VSE_V_* */
} tfm_vse_output_t;

/** Configuration (copied by init; validated). */
typedef struct {
    int32_t mass_kg;             /**< vehicle mass, kg, 300..10000 */
    int32_t cg_to_front_q16;     /**< a: CG to front axle, m, Q16.16, 0.2..(L - 0.2) */
    int32_t wheelbase_q16;       /**< L, m, Q16.16, 1..6 */
    int32_t cg_height_q16;       /**< h, m, Q16.16, 0.1..2 */
    int32_t track_q16;           /**< t (front = rear), m, Q16.16, 0.8..3 */
    int32_t roll_share_front_q16;/**< front share of the roll stiffness, Q16.16, 0..1 */
    int32_t wheel_inertia_q16;   /**< J per wheel incl. driveline share, kg m^2, Q16.16, 0.1..20 */
    int32_t radius_q28[TFM_VSE_WHEELS]; /**< nominal rolling radius, m, Q4.28, 0.1..1;
                                             0 = TFM_TABLE_ROLLING_RADIUS at the static load */
    int32_t brake_gain_q16[2];   /**< brake torque per pressure, front / rear axle, N m per kPa, Q16.16, 0.01..10 */
    uint32_t driven_axle;        /**< 0 front, 1 rear, 2 both */
    int32_t tire_kpa_nom_q16;    /**< inflation pressure of the curve tables (the tire's nominal), kPa, Q16.16, 50..600 */
    int32_t cy_rear_n_per_rad;   /**< rear-axle cornering stiffness (both tires), N/rad, 10000..1000000 */
    int32_t mu_init_q16;         /**< mu_hat before any estimate (confidence 0), Q16.16, 0.05..2 */
    uint32_t filter_shift;       /**< n: dOmega/dt filter tau = 2^n ms, 1..5 */
    uint32_t tone_teeth;         /**< teeth of the wheel-speed tone wheel, 20..200; 0: no sensor-delay
                                      compensation.  The speed of a tooth-period sensor is about one tooth
                                      period old, so the torque is delayed by that (0..7 ms) before the
                                      balance */
} tfm_vse_config_t;

/** Result of init. */
typedef enum {
    TFM_VSE_OK = 0,
    TFM_VSE_ERR_NULL,          /**< a null argument */
    TFM_VSE_ERR_CONFIG,        /**< a configuration field out of range (field: *detail) */
    TFM_VSE_ERR_TABLE          /**< the blob lacks a needed table or its axes are not (load, mu, slip) / (load, mu, pressure) */
} tfm_vse_status_t;

/** The friction model's view of the calibration (borrowed pointers into the blob). */
typedef struct {
    const int16_t *curve[2];   /**< MUX_BRAKE_CURVE, MUX_DRIVE_CURVE */
    tfm_axis_t load;           /**< breakpoints of the load axis */
    tfm_axis_t slip;           /**< of the slip-ratio axis */
    const int32_t *mu_bp;      /**< road friction breakpoints (raw, Q mu_frac) */
    uint32_t n_mu;             /**< 2..64 */
    uint32_t n_slip;
    int32_t load_shift;        /**< Q20.12 load -> the axis's Q format: left shift by this (right if < 0) */
    int32_t slip_shift;        /**< Q16.16 |kappa| -> the axis's Q format: left shift by this (right if < 0) */
    uint32_t mu_frac;          /**< frac bits of the mu breakpoints */
    uint32_t curve_shift;      /**< 16 - frac bits of the curve values */
    int32_t p_sens_q24[2];     /**< per axle d ln(mu_peak) / dp at the static load, 1/kPa, Q8.24 */
    /* the step's friction model: per axle at its static load and the nominal
     * pressure, on uniform grids of TFM_VSE_MU_GRID points (step 1/16) */
    uint16_t mu_of_peak_q14[2][TFM_VSE_MU_GRID]; /**< road mu whose braking peak |Fx|/Fz is i/16, Q2.14 */
    uint16_t slip_peak_q16[2][TFM_VSE_MU_GRID];  /**< |kappa| of the braking peak at road mu i/16, UQ0.16 */
    uint16_t decline_q14[2][TFM_VSE_SLIP_GRID];  /**< peak / curve at |kappa| = i/16 past the peak (>= 1), Q2.14 */
    uint16_t peak_q14[2][TFM_VSE_MU_GRID];       /**< braking peak |Fx|/Fz at road mu i/16, Q2.14 */
    uint16_t shape_q14[2][TFM_VSE_SLIP_GRID];    /**< curve / peak at |kappa| = (i/8) kappa_peak (0..2 peak slips), Q2.14 */
    int32_t l_sens_q28[2];     /**< per axle d ln(mu_peak) / dFz at the static load, 1/N, Q4.28 */
    int32_t fz_ref_q12[2];     /**< the static loads the grids refer to, N, Q20.12 */
    int32_t mu_lo_q16;         /**< lowest / highest road friction of the tables, Q16.16 */
    int32_t mu_hi_q16;
    /* the gentle-braking cue's curves (item 4 (e)): per axle at road mu
     * cue_mu_q16[0] (~0.6) and [1] (~1.0), |kappa| = i/256 (0 .. 4.3 %) */
    uint16_t cue_c0_q14[2][2][TFM_VSE_CUE_GRID]; /**< braking |Fx|/Fz x Fz_static / Fz_mean (the mean static load), Q2.14 */
    uint16_t cue_c1_q14[2][2][TFM_VSE_CUE_GRID]; /**< d(|Fx| / Fz_mean) / dFz at the static load, per 1024 N, Q2.14 */
    int32_t cue_mu_q16[2];     /**< the mu breakpoints nearest 0.6 and 1.0, Q16.16 */
    uint32_t cue_ready;        /**< 1: the cue's grids belong to these tables (tfm_vse_background built them) */
} tfm_vse_mu_model_t;

/** The gentle-braking slip-slope cue (item 4 (e), tfm_vse_mu.c): what it
 *  learns in free rolling and its sums over the window after it. */
typedef struct {
    int32_t ax0_q16;           /**< ax through the two stages in free rolling (coast-down and bias), m/s^2, Q16.16 */
    int32_t inv_v0_q16;        /**< 1 / the reference speed in free rolling, s/m, Q16.16 */
    uint32_t since;            /**< steps since free rolling (saturates) */
    uint32_t learnt;           /**< free-rolling steps so far (saturates): the offsets are learnt from CUE_LEARN on */
    int32_t kap0_q16[TFM_VSE_WHEELS]; /**< slip offset per wheel learnt in free rolling, Q16.16 */
    int32_t dk_q16[TFM_VSE_WHEELS];   /**< each wheel's last slip below its offset, Q16.16 */
    int32_t sum_f;             /**< window sums, Q16.16 each: vehicle |Fx|/Fz from ax, ... */
    int32_t sum_lo;            /**< ... the curve at the wheel's slip and load at mu cue_mu_q16[0], ... */
    int32_t sum_hi;            /**< ... and at mu cue_mu_q16[1] */
    uint32_t n;                /**< samples in the sums */
} tfm_vse_gentle_t;

/** Per-wheel state. */
typedef struct {
    int32_t w1_q16;            /**< Omega through the first filter stage, rad/s, Q16.16 */
    int32_t w2_q16;            /**< Omega through the second filter stage, rad/s, Q16.16 */
    int32_t t1_q12;            /**< net torque T_drive - T_brake through the first stage, N m, Q20.12 */
    int32_t t2_q12;            /**< net torque through the second stage, N m, Q20.12 */
    int32_t radius_q28;        /**< adapted rolling radius at the static load, m, Q4.28 */
    int32_t inv_radius_q16;    /**< 1 / (radius at the current load), 1/m, Q16.16 (Newton-updated) */
    int32_t omega_prev_q16;    /**< last raw wheel speed */
    uint32_t same_count;       /**< steps with an unchanged raw wheel speed (saturates) */
    uint32_t brake_count;      /**< steps of the stuck-at-zero pattern (saturates) */
    int32_t mu_hat_q16;
    int32_t mu_conf_q16;
    uint32_t faults;           /**< latched TFM_VSE_W_SPEED_FAULT | TFM_VSE_W_BRAKE_FAULT */
    uint32_t mu_flags;         /**< TFM_VSE_W_MU_ABOVE / _BELOW of the last sample */
    int32_t kappa_f_q16;       /**< slip at t - 2 tau of the last slot, Q16.16 (friction sample) */
    int32_t delay;             /**< sensor delay of the torque, steps, 0..7 (refreshed in the slot) */
    int32_t t_hist_q12[8];     /**< net torque of the last 8 steps (sensor-delay line), N m, Q20.12 */
    uint32_t gate;             /**< 1: the last slot's values could update mu_hat */
    /* the slot's outputs, held between the wheel's slots */
    int32_t fz_q12;            /**< load, N, Q20.12 */
    int32_t fx_q12;            /**< torque-balance force, N, Q20.12 */
    int32_t domega_q16;        /**< dOmega/dt, rad/s^2, Q16.16 */
    int32_t a_quarter_q16;     /**< dOmega/dt r / 4 (the wheel's share of the mean acceleration), m/s^2, Q16.16 */
    int32_t r_q28;             /**< radius at the load, m, Q4.28 */
    int32_t r_cos_q28;         /**< r (1 + delta^2 / 2) (front) / r (rear): Omega -> CG speed, m, Q4.28 */
    uint32_t fz_status;        /**< TFM_VSE_W_FZ_INPUT / _REJECTED of the slot */
} tfm_vse_wheel_state_t;

/** The estimators (caller-owned). Fields are private; use the functions. */
typedef struct {
    tfm_vse_config_t cfg;
    tfm_vse_mu_model_t mu;
    tfm_vse_wheel_state_t w[TFM_VSE_WHEELS];
    int32_t fz_static_q12[2];  /**< static wheel load, front / rear, N, Q20.12 */
    int32_t dr_dfz_q28[2];     /**< rolling radius slope over load per axle (table), m per N, Q4.28 */
    int32_t long_k_q16;        /**< m h / (2 L), kg, Q16.16: load per wheel per m/s^2 of ax */
    int32_t lat_k_q16[2];      /**< m h phi / t per axle, kg, Q16.16 */
    int32_t vy_k_q24;          /**< m (a / L) / C_r, rad per (m/s^2), Q8.24 */
    int32_t cg_to_rear_q16;    /**< b = L - a */
    int32_t v_ref_q24;         /**< reference speed, m/s, Q8.24 */
    int32_t inv_v_q16;         /**< 1 / max(v_ref, 1 m/s), s/m, Q16.16 */
    int32_t a1_q16;            /**< ax through the first filter stage (bias learning) */
    int32_t a2_q16;            /**< ax through the second filter stage */
    int32_t ax_bias_q16;
    int32_t vy_q24;            /**< lateral speed, m/s, Q8.24 */
    uint32_t rr;               /**< wheel of the next friction update, 0..3 */
    uint32_t tick;             /**< step counter (delay line index) */
    uint32_t tone_k;           /**< 2 pi 1000 / teeth * 2^16: tooth period = tone_k / (Omega * 2^8), ms Q8 */
    int32_t half_track_q16;    /**< t / 2, m */
    uint32_t driven_mask;      /**< bit w: wheel w is driven */
    int32_t vmax_q16;          /**< this step's fastest plausible CG wheel speed, m/s (-1: none) */
    int32_t vspread_q16;       /**< this step's fastest minus slowest plausible wheel, m/s */
    int32_t vmean_q16;         /**< this step's mean of the four CG wheel speeds, m/s */
    uint32_t started;          /**< 0 until the first step set the reference */
    uint32_t all_slip_count;   /**< consecutive steps with every wheel slipping (saturates) */
    uint32_t still_count;      /**< consecutive steps with every wheel below 0.3 m/s */
    uint32_t free_count;       /**< consecutive steps without brake or drive torque */
    tfm_vse_gentle_t gentle;   /**< the gentle-braking cue of the friction estimate */
    uint32_t initialized;
} tfm_vse_t;

/** Defaults: the simulator's C-segment car (1450 kg, a 1.10 m, L 2.65 m,
 *  h 0.55 m, t 1.55 m, roll share b/L, J 1.1 kg m^2, radius from the table,
 *  brake gains 0.26 / 0.14 N m per kPa, front-wheel drive, 240 kPa nominal,
 *  C_r 120 kN/rad, mu_init 1.0, tau 4 ms, 48 teeth). */
void tfm_vse_default_config(tfm_vse_config_t *cfg);

/**
 * Initialize from a validated blob (tfm_blob_validate: it must hold
 * MUX_BRAKE_CURVE, MUX_DRIVE_CURVE over (load, mu, slip ratio) and
 * MU_PEAK_BRAKE and ROLLING_RADIUS over (load, mu, pressure)) and a
 * configuration.  On TFM_VSE_ERR_CONFIG *detail (may be NULL) names the
 * field: 1 mass, 2 a / L, 3 h, 4 t, 5 roll share, 6 J, 7 radius, 8 brake
 * gain, 9 driven axle, 10 nominal pressure, 11 C_r, 12 mu_init, 13 filter.
 * The blob's buffer is borrowed and must outlive est.  The grids of the
 * gentle-braking cue (item 4 (e)) are left to the next tfm_vse_background
 * call: until then that cue does not act.
 */
tfm_vse_status_t tfm_vse_init(tfm_vse_t *est, const tfm_blob_t *blob,
                              const tfm_vse_config_t *cfg, uint32_t *detail);

/**
 * A calibration switch while driving: read the friction model of the new
 * blob (the same tables as tfm_vse_init) into an initialized estimator and
 * keep its dynamic state (reference speed, filters, adapted radii, mu_hat,
 * latched faults).  cfg is the configuration est was initialized with (its
 * zero radii take the new tables' rolling radius).  On TFM_VSE_ERR_TABLE est
 * is no longer initialized (the step does nothing until tfm_vse_init).
 * Off the step path; its cost is that of the init's table part.  As after
 * tfm_vse_init, the gentle-braking cue waits for tfm_vse_background.
 */
tfm_vse_status_t tfm_vse_recalibrate(tfm_vse_t *est, const tfm_blob_t *blob, const tfm_vse_config_t *cfg);

/**
 * The table work tfm_vse_init / tfm_vse_recalibrate leave for a background
 * slice of its own (each part then stays within one slice's budget: the XCP
 * page switch, make bench-xcp): the gentle-braking cue's grids of the
 * current tables.  Returns 1 when it did that work, 0 when nothing was
 * pending (est NULL or not initialized included).  Off the step path; call
 * it between steps, never concurrently with tfm_vse_step.
 */
uint32_t tfm_vse_background(tfm_vse_t *est);

/** Clear the dynamic state (filters, reference, radii, mu_hat, latched faults). */
void tfm_vse_reset(tfm_vse_t *est);

/** One 1 ms step. Constant instruction count. Does nothing (output zeroed) if
 *  est is not initialized or an argument is NULL. */
void tfm_vse_step(tfm_vse_t *est, const tfm_vse_input_t *in, tfm_vse_output_t *out);

/**
 * The friction sample of one wheel (the inversion of item 4, exposed for
 * tests and tools): the road friction at which the curve table at load fz,
 * slip kappa and inflation pressure p gives |fx|, Q16.16 (0..the highest
 * breakpoint), its weight S (Q16.16, 0..1) and TFM_VSE_W_MU_ABOVE / _BELOW
 * in *flags.  axle 0 front, 1 rear (pressure sensitivity).  Constant time.
 */
int32_t tfm_vse_mu_sample(const tfm_vse_mu_model_t *m, int32_t fx_q12, int32_t fz_q12,
                          int32_t kappa_q16, int32_t tire_kpa_q16, int32_t tire_kpa_nom_q16,
                          uint32_t axle, int32_t *weight_q16, uint32_t *flags);

#ifdef __cplusplus
}
#endif

#endif /* TFM_VSE_H */
