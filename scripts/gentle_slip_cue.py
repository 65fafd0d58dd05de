#!/usr/bin/env python3
"""What the slip cue of gentle braking can tell, from two tirefm_sim traces.

    scripts/gentle_slip_cue.py DRY.csv WET.csv

DRY.csv / WET.csv: the traces (tirefm_sim --out DIR, mode estimated) of the
same gentle braking on two roads, e.g. host_sim/scenarios/gentle_braking_dry.scn
and gentle_braking_wet.scn against the Magic Formula truth:

    build/host/bin/tirefm_sim --no-plots --out build/gentle --plant-tire lut_gen/tires/tno-205-60r15-mf61.tir \\
        --tables build/lut/tno-205-60r15-mf61/tno-205-60r15-mf61.blob host_sim/scenarios/gentle_braking_*.scn
    scripts/gentle_slip_cue.py build/gentle/gentle_braking_dry.csv build/gentle/gentle_braking_wet.csv

The slip-slope method (Gustafsson 1997, Automatica 33(6); Mueller, Uchanski
and Hedrick 2003, ASME JDSMC 125(4)) classifies the road by the slip a wheel
needs for its force.  This script gives that method its best case: an oracle
tire model per wheel fitted to the truth of both runs (kappa = mu k1(f / mu),
the friction similarity of the Magic Formula with the slip stiffness fixed,
Pacejka 2012, sec. 4.3.2; k1(x) = x / K (1 + a x^2) through the two plateaus),
inverted per sample for mu, classified at mu 0.8 as hs_sim's mu_class_error.
It prints that share of the braking samples (brake pressure >= 1 bar,
speed > 3 m/s) with the slip and the force each taken from the truth or as
the ECU measures them (slip: the truth wheel speed against the ECU's
reference speed on the bus, so the reference's error alone, no tone-wheel or
radius error; force: the ECU's torque balance, with the sensors' brake-gain
error), so the share each measurement error takes is visible.  The truth columns read: slip_*,
fx_true_*_n, fz_*_n, mu_*; the measured: wheel_speed_*_mps, v_ref_mps,
fx_torque_*_n, fz_est_*_n.

Exit status: 0 printed, 2 usage or an unreadable trace (file:line: what is wrong).
"""

import csv
import sys

WHEELS = ("fl", "fr", "rl", "rr")
MU_CLASS = 0.8          # hs_sim's class threshold
V_MIN = 3.0             # m/s, hs_sim's HS_STATS_MIN_SPEED_MPS
BRAKE_ON_BAR = 1.0


class TraceError(Exception):
    pass


def read_trace(path):
    """The trace's braking samples as dicts of floats."""
    cols = ["time_s", "vx_mps", "v_ref_mps"]
    for w in WHEELS:
        cols += ["slip_" + w, "brake_%s_bar" % w, "fz_%s_n" % w, "fx_true_%s_n" % w, "fx_torque_%s_n" % w,
                 "fz_est_%s_n" % w, "wheel_speed_%s_mps" % w, "mu_" + w]
    try:
        with open(path, newline="") as fh:
            rd = csv.DictReader(fh)
            missing = [c for c in cols if c not in (rd.fieldnames or [])]
            if missing:
                raise TraceError("%s:1: column %s missing (a tirefm_sim trace?)" % (path, missing[0]))
            rows = []
            for line, r in enumerate(rd, start=2):
                try:
                    s = {c: float(r[c]) for c in cols}
                except (TypeError, ValueError):
                    raise TraceError("%s:%d: a value that is not a number" % (path, line))
                braking = all(s["brake_%s_bar" % w] >= BRAKE_ON_BAR for w in WHEELS)
                if braking and s["vx_mps"] > V_MIN and s["v_ref_mps"] > V_MIN and all(
                        s["fz_%s_n" % w] > 0.0 and s["fz_est_%s_n" % w] > 0.0 for w in WHEELS):
                    rows.append(s)
    except OSError as e:
        raise TraceError("%s: %s" % (path, e.strerror))
    if len(rows) < 100:
        raise TraceError("%s: %d braking samples (brake >= %.0f bar on every wheel above %.0f m/s): too few"
                         % (path, len(rows), BRAKE_ON_BAR, V_MIN))
    return rows


def truth_plateau(rows, w):
    """Mean truth slip, force / load and road mu of wheel w over the middle half of the braking."""
    mid = rows[len(rows) // 4: (3 * len(rows)) // 4]
    k = sum(-r["slip_" + w] for r in mid) / len(mid)
    f = sum(-r["fx_true_%s_n" % w] / r["fz_%s_n" % w] for r in mid) / len(mid)
    mu = sum(r["mu_" + w] for r in mid) / len(mid)
    return k, f, mu


def fit(dry, wet, w):
    """(1/K, a/K) of k1(x) = x/K + (a/K) x^3 through both plateaus referred to mu 1 (similarity)."""
    kd, fd, mud = truth_plateau(dry, w)
    kw, fw, muw = truth_plateau(wet, w)
    if mud <= 0.0 or muw <= 0.0:
        raise TraceError("wheel %s: a road friction of 0 in a trace's braking" % w)
    x1, y1, x2, y2 = fd / mud, kd / mud, fw / muw, kw / muw
    det = x1 * x2 ** 3 - x2 * x1 ** 3
    if abs(det) < 1e-12:
        raise TraceError("wheel %s: the two runs have the same utilisation (the same road?)" % w)
    c = ((y1 * x2 ** 3 - y2 * x1 ** 3) / det, (x1 * y2 - x2 * y1) / det)
    if c[0] <= 0.0:
        raise TraceError("wheel %s: the fitted slip stiffness is not positive (1/K = %g)" % (w, c[0]))
    return c


def mu_of(c, f, k):
    """The mu at which the oracle needs slip k for force f (bisection; kappa falls with mu)."""
    lo, hi = 0.05, 2.0
    for _ in range(48):
        m = 0.5 * (lo + hi)
        x = f / m
        if m * (x * c[0] + c[1] * x ** 3) > k:
            lo = m
        else:
            hi = m
    return 0.5 * (lo + hi)


def class_error(rows, coef, slip_measured, force_measured):
    bad = 0
    n = 0
    for r in rows:
        for w in WHEELS:
            k = -r["slip_" + w]
            if slip_measured:
                k = -(r["wheel_speed_%s_mps" % w] - r["v_ref_mps"]) / r["v_ref_mps"]
            f = -r["fx_true_%s_n" % w] / r["fz_%s_n" % w]
            if force_measured:
                f = -r["fx_torque_%s_n" % w] / r["fz_est_%s_n" % w]
            mu = mu_of(coef[w], f, k)
            bad += int((mu >= MU_CLASS) != (r["mu_" + w] >= MU_CLASS))
            n += 1
    return bad / n


def main(argv):
    if len(argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    try:
        dry = read_trace(argv[1])
        wet = read_trace(argv[2])
        coef = {w: fit(dry, wet, w) for w in WHEELS}
    except TraceError as e:
        sys.stderr.write("gentle_slip_cue: %s\n" % e)
        return 2
    print("wheel  plateau slip (truth) run 1 / run 2, force / load; oracle K, a")
    for w in WHEELS:
        kd, fd, _ = truth_plateau(dry, w)
        kw, fw, _ = truth_plateau(wet, w)
        print("%-5s  %.4f / %.4f at %.3f / %.3f; K %.2f, a %.3f" % (w, kd, kw, fd, fw, 1.0 / coef[w][0],
                                                                    coef[w][1] / coef[w][0]))
    print("\nshare of braking samples misclassified at mu %.1f by the oracle slip-slope classifier" % MU_CLASS)
    print("| slip | force | %s | %s |" % (argv[1].rsplit("/", 1)[-1], argv[2].rsplit("/", 1)[-1]))
    print("|:---|:---|---:|---:|")
    for sm in (False, True):
        for fm in (False, True):
            print("| %s | %s | %.3f | %.3f |" % ("measured" if sm else "truth", "measured" if fm else "truth",
                                                class_error(dry, coef, sm, fm), class_error(wet, coef, sm, fm)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
