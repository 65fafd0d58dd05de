#!/usr/bin/env python3
"""docs/PERFORMANCE.md from the benchmark JSON files of `make bench`.

    scripts/perf_doc.py JSON_DIR OUT.md            write OUT.md
    scripts/perf_doc.py --check JSON_DIR OUT.md    exit 1 if OUT.md differs from
                                                   what JSON_DIR gives (make test)

JSON_DIR holds what the benchmarks write (build/bench/ after `make bench`;
docs/bench/ is the committed copy the committed document was made from):
foundation.json, core.json, vse.json, app.json, can.json, xcp.json, secoc.json, sig_peer.json
(tests/bench/*.sh),
lut_gen.json (lut_gen bench), bench.json (tirefm_bench), sim_*.json
(tirefm_sim summaries, make bench-sim) and mfsim_tir.json / mfsim_physical.json
(the same against the Magic Formula truth, make bench-sim-mf).  A missing file gives a section that
says which target writes it.  The output depends on the JSON only (no date,
no host name beyond what the JSON records), so the same files give the same
document byte for byte.

Exit status: 0 written / up to date, 1 out of date (--check), 2 usage or
unreadable JSON.
"""

import difflib
import json
import os
import sys

# ---- formatting helpers ------------------------------------------------------------


def num(x, digits=0):
    """Number with thousands separators; '-' for None."""
    if x is None:
        return "-"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if digits == 0:
        return "{:,}".format(int(round(x)))
    return "{:,.{d}f}".format(x, d=digits)


def table(header, rows, align=None):
    """Markdown table; align: string of 'l' / 'r' per column."""
    align = align or ("l" + "r" * (len(header) - 1))
    out = ["| " + " | ".join(header) + " |",
           "|" + "|".join(":---" if a == "l" else "---:" for a in align) + "|"]
    for r in rows:
        out.append("| " + " | ".join(str(c) for c in r) + " |")
    return "\n".join(out)


def load(json_dir, name):
    path = os.path.join(json_dir, name)
    if not os.path.exists(path):
        return None
    with open(path, encoding="utf-8") as f:
        try:
            return json.load(f)
        except ValueError as e:
            raise ValueError("%s: %s" % (path, e)) from e


def missing(name, target):
    return "Not measured: `%s` is missing (`%s` writes it).\n" % (name, target)


def minmax(a, b):
    return num(a) if a == b else "%s .. %s" % (num(a), num(b))


# ---- sections ----------------------------------------------------------------------


def section_goals(d):
    core, host, lut, app = d.get("core.json"), d.get("bench.json"), d.get("lut_gen.json"), d.get("app.json")
    vse = d.get("vse.json")
    rows = []
    if core:
        g = core.get("goals", {})
        rows.append(["Cortex-M4 instructions per 4-wheel estimator step (%s, hard float)" % core["default_model"],
                     minmax(core["m4_insns_per_step_min"], core["m4_insns_per_step_max"]),
                     "<= %s" % num(g.get("m4_insns_per_step")), "core.json"])
        if core.get("m4_float32_fpu_insns_per_step"):
            f = core["m4_float32_fpu_insns_per_step"]
            rows.append(["The same step in float32 on the Cortex-M4F FPU (the peer, same run)",
                         minmax(f["min"], f["max"]), "above the core's step", "core.json"])
        rows.append(["Stack of `tfm_est_step`, bytes (default model; largest over the models)",
                     "%s (%s)" % (num(core["stack_bytes"]), num(core["stack_bytes_max_over_models"])),
                     "<= %s" % num(g.get("stack_bytes")), "core.json"])
        rows.append(["Estimator state `tfm_est_t`, bytes", num(core["state_bytes"]),
                     "<= %s" % num(g.get("state_bytes")), "core.json"])
    if vse:
        g = vse.get("goals", {})
        rows.append(["Cortex-M4 instructions per vehicle-state estimator step `tfm_vse_step` (hard float, worst slot)",
                     minmax(vse["m4_hard_insns_per_step_min"], vse["m4_hard_insns_per_step_max"]),
                     "<= %s" % num(g.get("m4_insns_per_step")), "vse.json"])
        rows.append(["Stack of `tfm_vse_step`, bytes (static bound, soft / hard float)",
                     "%s / %s" % (num(vse["stack_bytes_static_soft"]), num(vse["stack_bytes_static_hard"])),
                     "<= %s" % num(g.get("stack_bytes")), "vse.json"])
    if app:
        rows.append(["Cortex-M4 instructions per ECU cycle (hard float, worst; with the 10 ms frames)",
                     "%s; %s" % (num(app["m4_hard_insns_per_cycle"]["max"]),
                                 num(app["m4_hard_insns_per_output_cycle"]["max"])), "-", "app.json"])
    if host and host.get("m4_app_cycle"):
        rows.append(["Worst ECU cycle at 168 MHz and 1 instruction per clock, us",
                     num(host["m4_app_cycle"]["est_worst_cycle_us_168mhz_ipc1"], 1), "<= 1,000 (the 1 ms period)",
                     "bench.json"])
    if host and host.get("replay"):
        r = host["replay"]
        rows.append(["Log replay, real-time factor on one host core (one-hour 1 kHz log)",
                     num(r["realtime_factor"], 1), ">= %s" % num(r["goal_realtime_factor"]), "bench.json"])
    if lut:
        t = lut["table_set"]
        rows.append(["Full table set of %s, CPU seconds" % t["tire"], num(t["cpu_s"], 1),
                     "<= %s" % num(t["goal_s"]), "lut_gen.json"])
        m = lut.get("table_set_mf")
        if m:
            rows.append(["Full table set of the Magic Formula file %s, CPU seconds" % m["tire"], num(m["cpu_s"], 1),
                         "<= %s" % num(m["goal_s"]), "lut_gen.json"])
    if not rows:
        return "No benchmark JSON found.\n"
    return table(["figure", "measured", "goal", "from"], rows, "lrrl") + "\n"


def section_core(c):
    if c is None:
        return missing("core.json", "make bench-core")
    out = ["`%s` on the inputs of %s. Instructions are counted exactly under qemu "
           "(the `tfm_icount` TCG plugin) from entry to return of the step; min = max over every "
           "input is the constant-time property. Host: ns per step on %s (GCC -O2, "
           "estimator phases inlined)." % (c["call"], c["inputs"], c.get("host_cpu", "the host")), ""]
    rows = []
    for name, m in c["models"].items():
        rows.append([name, minmax(m["m4_soft_insns_min"], m["m4_soft_insns_max"]),
                     minmax(m["m4_hard_insns_min"], m["m4_hard_insns_max"]),
                     num(m["m4_stack_bytes"]), num(m["m4_stack_bytes_static"]), num(m["host_ns_per_step"], 1)])
    lo, hi = c["m4_ref_double_insns_per_step_min_max_hard"]
    rows.append(["double-precision reference", "-", minmax(lo, hi), "-", "-", num(c["host_ref_double_ns_per_step"], 1)])
    f_fpu, f_soft = c.get("m4_float32_fpu_insns_per_step"), c.get("m4_float32_soft_insns_per_step")
    if f_fpu and f_soft:
        rows.append(["float32 peer (default step)", minmax(f_soft["min"], f_soft["max"]),
                     minmax(f_fpu["min"], f_fpu["max"]) + " (FPU)", "-", "-", "-"])
    out.append(table(["model", "M4 soft-float insns", "M4 hard-float insns", "stack B", "static stack B",
                      "host ns"], rows))
    out.append("")
    out.append("Models: `dugoff` and `gim` with the default brush-theory combined slip (the default is `dugoff`), "
               "`_native` with the model's own published combined-slip form, `table` the table curves. "
               "The double reference runs the same formulas in double on the same target: "
               "%s x (soft ABI) / %s x (hard ABI) the instructions of the default model. "
               "Stack: measured by painting the stack on the M4; static: the bound from the "
               "`-fstack-usage` call graph (any configuration: %s B). Flash: core code %s B, "
               "the built-in table set %s B."
               % (num(c["ref_over_fixed_ratio_soft"], 1), num(c["ref_over_fixed_ratio_hard"], 1),
                  num(c["stack_bytes_static_any_configuration"]), num(c["flash_core_code_bytes"]),
                  num(c["flash_table_set_bytes"])))
    if f_fpu and f_soft:
        out.append("")
        out.append("The float32 peer (`tests/bench/bench_core_f32.h`) is the default step written in float32 for the "
                   "Cortex-M4F (the same 13 table reads on the same table set, 3 prelookups, Dugoff with the brush "
                   "combined slip, Mz, the friction ellipse, the same 19 outputs and 3 flag words per wheel; "
                   "-O2, VFMA, VSQRT), counted by the same plugin in the same run: hard-float column on the FPU, "
                   "soft-float column without it. Its best FPU step over the integer core's worst step: %s x "
                   "(> 1: the integer core is ahead). Its agreement with the core over the inputs: %s of the "
                   "largest friction limit."
                   % (num(c["ratio_float32_fpu_over_core"], 2), c.get("float32_peer_agreement", "-")))
    return "\n".join(out) + "\n"


def section_vse_cost(v):
    if v is None:
        return missing("vse.json", "make bench-vse")
    rows = []
    for abi in ("soft", "hard"):
        sl = v["m4_%s_insns_per_slot_min_max" % abi]
        rows.append(["m4-%s" % abi, minmax(v["m4_%s_insns_per_step_min" % abi], v["m4_%s_insns_per_step_max" % abi])]
                    + [minmax(sl[2 * k], sl[2 * k + 1]) for k in range(len(sl) // 2)]
                    + [num(v["stack_bytes_static_%s" % abi])])
    nslots = len(v["m4_hard_insns_per_slot_min_max"]) // 2
    out = ["`%s` on %s. Instructions per step counted exactly under qemu, min .. max over the inputs, "
           "overall and per slot of the round-robin schedule (a slot's count may differ from another's, "
           "never with the inputs); static stack bound from the `-fstack-usage` call graph." % (v["call"], v["inputs"]),
           "", table(["target", "insns per step"] + ["slot %d" % k for k in range(nslots)] + ["stack B"], rows), ""]
    parts = v.get("m4_hard_insns_per_part_min_max")
    if parts:
        prow = [[name, minmax(mm[0], mm[1])] for name, mm in sorted(parts.items(), key=lambda kv: -kv[1][1])]
        out += ["Per part of the step (its out-of-line functions, hard float, instructions per step):", "",
                table(["part", "insns"], prow, "lr"), ""]
    out.append("State `tfm_vse_t`: %s B. Host: %s ns per step. Same outputs on host and both M4 builds: %s."
               % (num(v["state_bytes"]), num(v["host_ns_per_step"], 1), num(v["results_match_across_targets"])))
    return "\n".join(out) + "\n"


def section_app(a):
    if a is None:
        return missing("app.json", "make bench-host (tests/bench/bench_app.sh)")
    rows = []
    for abi in ("soft", "hard"):
        cyc, outc = a["m4_%s_insns_per_cycle" % abi], a["m4_%s_insns_per_output_cycle" % abi]
        rows.append(["m4-%s" % abi, num(cyc["min"]), num(cyc["mean"]), num(cyc["max"]), num(outc["max"])])
    out = ["%s; inputs: %s. Instructions per cycle on the Cortex-M4 (qemu, exact)." % (a["call"], a["inputs"]), "",
           table(["target", "min", "mean", "max", "cycle with the 10 ms frames"], rows), "",
           "Heaviest functions (hard float, mean instructions per cycle, self): %s. "
           "Host: %s ns per cycle (thread CPU, best of 5). Same outputs on host and both M4 builds: %s."
           % (a["m4_hard_top_functions_mean"], num(a["host_ns_per_cycle"], 1),
              num(a["results_match_across_targets"]))]
    return "\n".join(out) + "\n"


def section_xcp(x):
    if x is None:
        return missing("xcp.json", "make bench-xcp (tests/bench/bench_xcp.sh)")
    names = [("cmd_connect", "CONNECT"), ("cmd_get_status", "GET_STATUS"), ("cmd_get_seed", "GET_SEED"),
             ("cmd_unlock", "UNLOCK"), ("cmd_set_mta", "SET_MTA"), ("cmd_upload", "UPLOAD (7 bytes)"),
             ("cmd_short_upload", "SHORT_UPLOAD (4 bytes)"), ("cmd_download", "DOWNLOAD (6 bytes)"),
             ("cmd_set_cal_page", "SET_CAL_PAGE (XCP page)"), ("cmd_get_cal_page", "GET_CAL_PAGE"),
             ("cmd_write_daq", "WRITE_DAQ"), ("cmd_unknown", "unknown command (ERR_CMD_UNKNOWN)"),
             ("cmd_access_denied", "SHORT_UPLOAD outside the segments (ERR_ACCESS_DENIED)"),
             ("daq1", "DAQ sampling, 1 ODT"), ("daq48", "DAQ sampling, 48 ODTs"),
             ("switch", "tfm_xcp_cycle during a page switch"),
             ("background", "tfm_xcp_background during a page switch (CRC slice; the last also validates, calibrates)"),
             ("worst", "worst 1 ms cycle: application + slave with DAQ, switch and queue full")]
    rows = [[label, num(x["m4_soft_insns"][k]["max"]), num(x["m4_hard_insns"][k]["max"])] for k, label in names]
    out = ["%s. Cortex-M4 instructions (qemu, exact; max over the windows)." % x["call"], "",
           table(["window", "m4-soft", "m4-hard"], rows), "",
           "Per DAQ ODT entry (4 bytes): %s (soft) / %s (hard) instructions. The worst cycle with DAQ "
           "running is %s %% (soft) / %s %% (hard) of the 1 ms period at 168 MHz and 1 instruction per clock; "
           "page-switch CRC slice %s bytes per cycle. Same frames on host and both M4 builds: %s."
           % (num(x["m4_soft_insns_per_daq_entry"], 1), num(x["m4_hard_insns_per_daq_entry"], 1),
              num(x["m4_soft_worst_cycle_pct_of_1ms_at_168mhz"], 1),
              num(x["m4_hard_worst_cycle_pct_of_1ms_at_168mhz"], 1), num(x["crc_slice_bytes"]),
              num(x["results_match_across_targets"]))]
    return "\n".join(out) + "\n"


def section_secoc(x):
    if x is None:
        return missing("secoc.json", "make bench-secoc (tests/bench/bench_secoc.sh)")
    names = [("verify", "verified SecOC frame (input held + authenticator verified, released)"),
             ("cmac", "AES-128-CMAC of the 18-byte data to authenticator"), ("aes", "AES-128 block"),
             ("parse", "calibration check: trailer and key id"),
             ("hash", "calibration check: one hash slice (%s bytes: SHA-512 + CRC-32)"
              % num(x["calibration_steps"]["hash_slice_bytes"])),
             ("ed", "calibration check: one Ed25519 step"), ("validate", "calibration check: validation"),
             ("tables", "calibration check: one range slice (%s values)"
              % num(x["calibration_steps"]["range_slice_values"]))]
    rows = [[label, num(x["m4_soft_insns_%s" % k]["max"]), num(x["m4_hard_insns_%s" % k]["max"])]
            for k, label in names]
    st = x["calibration_steps"]
    out = ["%s. Cortex-M4 instructions (qemu, exact; max over the windows)." % x["call"], "",
           table(["window", "m4-soft", "m4-hard"], rows), "",
           "The whole check of the signed built-in calibration: %s (soft) / %s (hard) instructions in %s hash, "
           "%s Ed25519 and %s range steps, one per 1 ms cycle in the background; its largest step is %s %% "
           "(soft) / %s %% (hard) of the 1 ms period at 168 MHz and 1 instruction per clock. The worst SecOC "
           "cycle, all %s authenticated inputs of a 10 ms period and the sync in one cycle, is %s %% (soft) / "
           "%s %% (hard) of it; inputs spread over the period (as the ESC sends them, 1 ms apart) cost one "
           "verified frame per cycle. Host: %s. Same results on host and both M4 builds: %s."
           % (num(x["m4_soft_insns_calibration_check_total"]), num(x["m4_hard_insns_calibration_check_total"]),
              num(st["hash"]), num(st["ed25519"]), num(st["ranges"]),
              num(x["m4_soft_largest_calibration_step_percent_of_budget"], 1),
              num(x["m4_hard_largest_calibration_step_percent_of_budget"], 1), num(x["authenticated_inputs"]),
              num(x["m4_soft_worst_secoc_cycle_percent_of_budget"], 1),
              num(x["m4_hard_worst_secoc_cycle_percent_of_budget"], 1), x["host"],
              num(x["results_match_across_targets"]))]
    return "\n".join(out) + "\n"


def section_sig_peer(x):
    if x is None:
        return missing("sig_peer.json", "make bench-sig-peer (tests/bench/bench_sig_peer.sh)")
    own = x["own_ed25519_m4_hard"] or {}
    rows = [["SHA-256 of the %s-byte built-in calibration" % num(x["blob_bytes"]), num(x["m4_insns_sha256_blob"]), "1"],
            ["ECDSA P-256 verification, one call", num(x["m4_insns_verify_whole"]), "1"],
            ["the same, restartable at the smallest budget (max_ops 1)",
             num(x["m4_insns_verify_restartable_total"]), num(x["m4_insns_verify_restartable_steps"])],
            ["own Ed25519 verification (bench-secoc, same run)", num(own.get("ed25519_total")),
             num(own.get("ed25519_steps"))]]
    out = ["Peer: %s, on %s. Instructions per signature check of the built-in calibration "
           "(qemu, exact)." % (x["peer"], x["target"]), "",
           table(["work", "instructions", "calls"], rows), "",
           "The largest step Mbed TLS cannot interrupt is %s instructions, %s %% of the 1 ms period at 168 MHz "
           "(the ECU's own verifier: at most %s per step); it needs a %s-byte arena for its bignums and %s bytes "
           "of code. A cooperative 1 ms task cannot run it beside the cycle, hence the ECU's own stepped "
           "verifier (docs/SECURITY.md)."
           % (num(x["m4_insns_largest_uninterruptible_step"]), num(x["largest_step_percent_of_budget"], 1),
              num(own.get("ed25519_step_max")), num(x["arena_peak_bytes"]), num(x["code_bytes"]))]
    return "\n".join(out) + "\n"


def section_foundation(f):
    if f is None:
        return missing("foundation.json", "make bench-foundation")
    rows = []
    for target, configs in f["m4"].items():
        for cfg, r in configs.items():
            fn = ", ".join("%s %s (%s call%s)" % (k, num(v["insns_min"]), v["calls_per_window_max"],
                                                  "" if v["calls_per_window_max"] == 1 else "s")
                           for k, v in r["functions"].items())
            rows.append([target, f["configs"].get(cfg, cfg), minmax(r["insns_per_call_min"], r["insns_per_call_max"]), fn])
    out = ["One 2-D table lookup: %s (`%s`). M4: %s." % (f["call"], f["program"], f["m4_method"]), "",
           table(["target", "axes", "insns per lookup", "per function"], rows, "llrl"), ""]
    hrows = [[f["configs"].get(cfg, cfg), num(r["ns_per_call"], 2), num(r["wall_ns_per_call"], 2)]
             for cfg, r in f["host"].items()]
    out.append("Host (%s; %s):" % (f.get("host_cpu", "host"), f["host_method"]))
    out.append("")
    out.append(table(["axes", "ns per lookup (thread CPU)", "ns per lookup (wall)"], hrows))
    return "\n".join(out) + "\n"


def section_can(c):
    if c is None:
        return missing("can.json", "make bench-can")
    rows = []
    names = {"get": "`tfm_can_signal_get` (per signal)", "put": "`tfm_can_signal_put` (per signal)",
             "unpack": "`tfm_can_<msg>_unpack` (per message)", "pack": "`tfm_can_<msg>_pack` (per message)"}
    for abi in ("soft", "hard"):
        for op in ("get", "put", "unpack", "pack"):
            r = c["m4_%s_insns_%s" % (abi, op)]
            rows.append(["m4-%s" % abi, names[op], num(r["min"]), num(r["max"]), num(r["mean"], 1),
                         num(r["constant_per_item"])])
    out = ["%s; inputs: %s. The count of each signal or message is the same for every payload "
           "(`constant`); min / max / mean are over the signals or messages of the DBC." % (c["call"], c["inputs"]), "",
           table(["target", "call", "min", "max", "mean", "constant"], rows, "llrrrr"), "",
           "Host: %s." % c["host"]]
    return "\n".join(out) + "\n"


def section_host(h):
    if h is None:
        return missing("bench.json", "make bench-host")
    s = h["step"]
    out = ["Host CPU %s, load average %s / %s during the run (1 / 5 min; the machine is shared, "
           "so the tails are the scheduler's more than the code's)."
           % (h["host_cpu"], num(h["load_average"][0], 2), num(h["load_average"][1], 2)), "",
           "**Step** (%s, %s steps, CLOCK_MONOTONIC around each, ns):" % (s["what"], num(s["steps"])), "",
           table(["min", "p50", "p90", "p99", "p99.9", "max", "mean (wall)", "mean (thread CPU)",
                  "p50 with the 10 ms frames"],
                 [[num(s["min_ns"]), num(s["p50_ns"]), num(s["p90_ns"]), num(s["p99_ns"]), num(s["p999_ns"]),
                   num(s["max_ns"]), num(s["mean_wall_ns"], 1), num(s["mean_thread_cpu_ns"], 1),
                   num(s["output_cycle_p50_ns"])]], "r" * 9), "",
           "**1 kHz loop** (one step of work per cycle; wake-up latency = wake time - intended time, us; "
           "overruns = cycles that ended after the next deadline):", ""]
    rows = [[l["name"], l["scheduling"], l["sleep"], num(l["seconds"], 0), num(l["latency_p50_us"], 1),
             num(l["latency_p99_us"], 1), num(l["latency_p999_us"], 1), num(l["latency_max_us"], 1), num(l["overruns"])]
            for l in h["loop_1khz"]]
    out.append(table(["loop", "scheduling", "sleep", "s", "p50", "p99", "p99.9", "max", "overruns"], rows,
                     "lllrrrrrr"))
    out.append("")
    r = h.get("replay")
    if r:
        out.append("**Log replay** (`hs_replay_run` on a generated %s s log at %s Hz, output formatted to /dev/null): "
                   "%s frames in, %s out, %s cycles in %s s wall (%s s CPU): %s frames/s, real-time factor "
                   "%s x (CPU %s x; goal >= %s x); parsing alone %s s."
                   % (num(r["log_seconds"]), num(r["log_rate_hz"]), num(r["frames_in"]), num(r["frames_out"]),
                      num(r["cycles"]), num(r["wall_s"], 2), num(r["cpu_s"], 2), num(r["frames_per_s"]),
                      num(r["realtime_factor"], 1), num(r["realtime_factor_cpu"], 1),
                      num(r["goal_realtime_factor"]), num(r["parse_only_wall_s"], 2)))
    m = h.get("m4_app_cycle")
    if m:
        out.append("")
        out.append("On the Cortex-M4 at 168 MHz and 1 instruction per clock (optimistic), the worst ECU cycle "
                   "takes %s us of the 1,000 us period and a replay would run at %s x real time."
                   % (num(m["est_worst_cycle_us_168mhz_ipc1"], 1), num(m["est_replay_realtime_factor_168mhz_ipc1"], 1)))
    return "\n".join(out) + "\n"


def section_lut(l):
    if l is None:
        return missing("lut_gen.json", "make bench-lut")
    t, f, c = l["table_set"], l["ring_footprint"], l["ring_curve_100"]
    rows = [["full table set (`lut_gen tables`)", t["tire"], num(t["cpu_s"], 1) + " s", num(t["wall_s"], 1) + " s",
             "%s bytes, %s refinement passes, %s model points, %s ring solves, converged: %s"
             % (num(t["blob_bytes"]), num(t["refine_passes"]), num(t["model_points"]), num(t["ring_solves"]),
                num(t["converged"]))],
            ["one ring footprint (free rolling, Fz %s N)" % num(f["fz_n"], 0), f["tire"],
             num(f["median_cpu_ms"], 1) + " ms", num(f["median_wall_ms"], 1) + " ms", "median"],
            ["100-point ring curve, braking (mu_f %s)" % num(c["mu_f"], 1), c["tire"],
             num(c["braking_cpu_ms"], 0) + " ms", num(c["braking_wall_ms"], 0) + " ms",
             "critical slip %s" % num(c["critical_slip_braking"], 4)],
            ["100-point ring curve, driving (mu_f %s)" % num(c["mu_f"], 1), c["tire"],
             num(c["driving_cpu_ms"], 0) + " ms", num(c["driving_wall_ms"], 0) + " ms",
             "critical slip %s" % num(c["critical_slip_driving"], 4)]]
    m = l.get("table_set_mf")
    if m:
        rows.append(["full table set of a Magic Formula `.tir`", m["tire"], num(m["cpu_s"], 1) + " s",
                     num(m["wall_s"], 1) + " s", "%s bytes, %s refinement passes, %s model points, converged: %s"
                     % (num(m["blob_bytes"]), num(m["refine_passes"]), num(m["model_points"]), num(m["converged"]))])
    return table(["job", "tire", "CPU", "wall", "result"], rows, "llrrl") + "\n"


def sim_label(s):
    return "%s, %s" % (s["model"], s["combine"])


def section_sim(sims):
    if not sims:
        return missing("sim_*.json", "make bench-sim")
    base = sims[0]
    out = ["Closed loop of `tirefm_sim` (vehicle, truth tire = lut_gen's brush model of `%s`, the ECU logic on the "
           "virtual CAN bus, reference ABS / TCS) on every scenario of `host_sim/scenarios/`. "
           "Estimator configuration of the first table: %s (the default)." % (base["tire"], sim_label(base)), ""]
    rows = []
    for s in base["scenarios"]:
        launch = s["stop_distance_m"] < 0
        rows.append([s["name"],
                     "%s m in 6 s, %s m/s" % (num(s["distance_m"], 1), num(s["final_speed_mps"], 2)) if launch
                     else "%s m, %s s" % (num(s["stop_distance_m"], 1), num(s["stop_time_s"], 2)),
                     "-" if launch else num(s["locked_stop_distance_m"], 1),
                     "-" if launch else num(s["mu_g_bound_m"], 1),
                     num(s["mean_slip"], 3), num(s["peak_slip"], 3), num(s["max_lock_time_s"], 3),
                     num(s["yaw_rate_dev_max_rps"], 3), num(s["checks_ok"])])
    out.append(table(["scenario", "stop (launch: distance, speed)", "locked wheels m", "mu g bound m",
                      "mean slip", "peak slip", "longest lock s", "yaw dev rad/s", "checks"], rows, "llrrrrrrr"))
    out.append("")
    out.append("Stop from brake onset to standstill; locked wheels: the same car without ABS; mu g bound: "
               "v0^2 / (2 mu g) (drag and rolling resistance are modelled, so a low-mu stop can beat it); "
               "slip: mean and peak |kappa| of the braked (driven) wheels above 2 m/s; yaw dev: peak yaw-rate "
               "deviation; checks: stopped, no lock over 0.15 s and, on uniform straight roads, shorter than "
               "locked and (mu >= 0.5) within 1.15 x the bound.")
    out.append("")
    out.append("**Estimator error** against the truth, RMS in % of mu Fz of the worst wheel (each wheel "
               "against its own road mu; `Fx al` with the 10 ms frame latency removed), per configuration:")
    out.append("")
    header = ["scenario"]
    for s in sims:
        header += ["Fx (%s)" % sim_label(s), "Fy"]
    header.insert(2, "Fx al")
    rows = []
    for i, sc in enumerate(base["scenarios"]):
        r = [sc["name"]]
        for k, s in enumerate(sims):
            e = s["scenarios"][i]
            if e["name"] != sc["name"]:
                raise ValueError("sim JSON files list different scenarios")
            r.append(num(e["fx_rms_pct_mu_fz"], 1))
            if k == 0:
                r.append(num(e["fx_rms_aligned_pct_mu_fz"], 1))
            r.append(num(e["fy_rms_pct_mu_fz"], 1))
        rows.append(r)
    out.append(table(header, rows))
    out.append("")
    out.append("Per wheel (FL / FR / RL / RR, %s): Fx and Fy RMS error and the largest |Fx| error, in %% of "
               "the wheel's mean mu Fz:" % sim_label(base))
    out.append("")
    rows = [[s["name"], " / ".join(num(v, 1) for v in s["fx_rms_pct_mu_fz_wheels"]),
             " / ".join(num(v, 1) for v in s["fy_rms_pct_mu_fz_wheels"]),
             " / ".join(num(v, 0) for v in s["fx_max_pct_mu_fz_wheels"])] for s in base["scenarios"]]
    out.append(table(["scenario", "Fx RMS", "Fy RMS", "Fx largest"], rows, "lrrr"))
    return "\n".join(out) + "\n"


def section_vse(tir):
    """The vehicle-state estimators against the issue's goals (make bench-sim-mf, tables from the .tir,
    mode estimated; the truth-fed run of the same scenario beside it)."""
    if tir is None:
        return missing("mfsim_tir.json", "make bench-sim-mf")

    def wheels(v, digits=0):
        if v is None:
            return "-"
        if all(x == -1.0 for x in v):
            return "-"
        return " / ".join("never" if x == -2.0 else ("-" if x == -1.0 else num(x, digits)) for x in v)

    def opt(x, digits):
        return "-" if x is None or x < 0 else num(x, digits)

    rows = []
    for s in tir["scenarios"]:
        rows.append([s["name"], opt(s.get("adhesion_utilisation"), 3), opt(s.get("adhesion_utilisation_truth_fed"), 3),
                     wheels(s.get("mu_step_detect_ms")), wheels(s.get("mu_brake_detect_ms")),
                     opt(s.get("mu_min_ratio_confident"), 3), opt(s.get("mu_class_error"), 3),
                     opt(s.get("v_ref_goal_ratio"), 3), opt(s.get("fz_max_error_pct"), 1),
                     num(1000.0 * s["max_lock_time_s"], 0), num(s["yaw_rate_dev_max_rps"], 3)])
    out = ["What the ECU estimates without the truth on the bus (mode estimated, the same runs as above, tables (a)). "
           "eps: adhesion utilisation z_AL / k_M (UN R13-H Annex 6; goal >= 0.90 dry and wet, >= 0.85 ice, within "
           "0.02 of the truth-fed run, tf); step ms: from a wheel reaching a new surface until |mu_hat - mu| <= 0.1 "
           "for good (goal 150 ms dry -> ice, 400 ms ice -> dry), brake ms: the same from the brake onset (split-mu "
           "goal 300 ms), FL / FR / RL / RR, never = not settled by the end; low: min mu_hat / mu while the "
           "confidence >= 0.5 (goal >= 0.8); class: share of braking samples misclassified above / below mu 0.8 "
           "(gentle braking goal < 0.2); v_ref: max error / its goal (<= 1); Fz: max load error, % of static "
           "(goal 5); lock: longest wheel lock (goal 150 ms); yaw: max yaw-rate deviation (split-mu goal 0.22).", "",
           table(["scenario", "eps", "eps tf", "step ms", "brake ms", "low", "class", "v_ref", "Fz %", "lock ms",
                  "yaw rad/s"], rows, "l" + "r" * 10)]
    return "\n".join(out) + "\n"


def section_mf_sim(tir, phys, tir_tf=None, tir_tf_table=None):
    """Closed loop against the Magic Formula truth (make bench-sim-mf): tables from the .tir, and the built-in;
    tir_tf: the same as tir with the truth on the bus (--mode truth-fed), when present; tir_tf_table: tir_tf
    with the table-curve model (--model table), when present."""
    if tir is None:
        return missing("mfsim_tir.json", "make bench-sim-mf")
    tr = tir.get("truth", {})
    out = ["Closed loop of `tirefm_sim --plant-tire %s` (truth tire: the file's complete Magic Formula, %s kPa, "
           "offsets and combined slip included) on every scenario of `host_sim/scenarios/`, estimator %s; ECU "
           "tables (a) generated from the same `.tir` (`%s`), (b) the built-in calibration (`%s`, lut_gen's "
           "physical model of a 205 tire). RMS error in %% of mu Fz of the worst wheel (the 30 ms after a change "
           "of road friction left out); per wheel FL / FR / RL / RR for (a); mode estimated (the bus of a real car: "
           "the ECU estimates speed, loads and friction)%s%s:" % (
               tr.get("file", "?"), num(tr.get("pressure_kpa"), 0), sim_label(tir),
               tir.get("tables", {}).get("tire_id", "?"),
               phys.get("tables", {}).get("tire_id", "?") if phys else "-",
               "; tf: (a) with the truth's speed, lateral speed, loads and friction on the bus (`--mode truth-fed`, "
               "the force estimate alone)" if tir_tf else "",
               "; tf table: the same with the table-curve model (`--model table`: the forces from the `.tir`'s own "
               "curves instead of Dugoff's shape)" if tir_tf_table else ""), ""]
    rows = []
    for i, s in enumerate(tir["scenarios"]):
        p = phys["scenarios"][i] if phys else None
        t = tir_tf["scenarios"][i] if tir_tf else None
        tt = tir_tf_table["scenarios"][i] if tir_tf_table else None
        if any(x is not None and x["name"] != s["name"] for x in (p, t, tt)):
            raise ValueError("mfsim JSON files list different scenarios")
        launch = s["stop_distance_m"] < 0
        row = [s["name"], "-" if launch else num(s["stop_distance_m"], 1), num(s["fx_rms_pct_mu_fz"], 1),
               num(s["fx_rms_aligned_pct_mu_fz"], 1), num(s["fy_rms_pct_mu_fz"], 1),
               " / ".join(num(v, 1) for v in s["fx_rms_pct_mu_fz_wheels"]),
               " / ".join(num(v, 1) for v in s["fy_rms_pct_mu_fz_wheels"]),
               "-" if p is None else num(p["fx_rms_pct_mu_fz"], 1),
               "-" if p is None else num(p["fy_rms_pct_mu_fz"], 1)]
        if tir_tf:
            row += [num(t["fx_rms_pct_mu_fz"], 1), num(t["fy_rms_pct_mu_fz"], 1),
                    " / ".join(num(v, 1) for v in t["fx_rms_pct_mu_fz_wheels"]),
                    " / ".join(num(v, 1) for v in t["fy_rms_pct_mu_fz_wheels"])]
        if tir_tf_table:
            row += [num(tt["fx_rms_pct_mu_fz"], 1), num(tt["fy_rms_pct_mu_fz"], 1)]
        rows.append(row)
    head = ["scenario", "(a) stop m", "(a) Fx", "(a) Fx al", "(a) Fy", "(a) Fx per wheel", "(a) Fy per wheel",
            "(b) Fx", "(b) Fy"]
    if tir_tf:
        head += ["(a) tf Fx", "(a) tf Fy", "(a) tf Fx per wheel", "(a) tf Fy per wheel"]
    if tir_tf_table:
        head += ["(a) tf table Fx", "(a) tf table Fy"]
    out.append(table(head, rows, "l" + "r" * (len(head) - 1)))
    return "\n".join(out) + "\n"


SIM_ORDER = ["sim_dugoff.json", "sim_dugoff_native.json", "sim_gim.json", "sim_table.json"]


def render(json_dir):
    names = ["foundation.json", "core.json", "vse.json", "app.json", "can.json", "lut_gen.json", "bench.json",
             "mfsim_tir.json", "mfsim_physical.json", "mfsim_tir_truth_fed.json", "mfsim_tir_truth_fed_table.json",
             "xcp.json", "secoc.json",
             "sig_peer.json"]
    d = {n: load(json_dir, n) for n in names}
    sim_files = sorted(n for n in os.listdir(json_dir) if n.startswith("sim_") and n.endswith(".json"))
    sim_files.sort(key=lambda n: (SIM_ORDER.index(n) if n in SIM_ORDER else len(SIM_ORDER), n))
    sims = [load(json_dir, n) for n in sim_files]
    parts = [
        "# Performance",
        "",
        "<!-- Generated by scripts/perf_doc.py from the JSON files of `make bench`; do not edit. -->",
        "",
        "Generated by `scripts/perf_doc.py` from the JSON files the benchmarks write (`make bench`: "
        "`build/bench/*.json`, copied to `docs/bench/` with this file; `make perf-doc` rebuilds it from "
        "`docs/bench/`, and `make test` checks that the two agree). Do not edit by hand: "
        "rerun `make bench` and commit `docs/PERFORMANCE.md` with `docs/bench/`. "
        "Cortex-M4 figures are exact instruction counts under qemu (repeatable); host figures are times "
        "on a shared machine and vary from run to run.",
        "",
    ]
    sections = [
        ("Against the goals", lambda: section_goals(d)),
        ("Estimator step (`core.json`, make bench-core)", lambda: section_core(d["core.json"])),
        ("Vehicle-state estimators, cost (`vse.json`, make bench-vse)", lambda: section_vse_cost(d["vse.json"])),
        ("ECU cycle (`app.json`, make bench-host)", lambda: section_app(d["app.json"])),
        ("XCP slave (`xcp.json`, make bench-xcp)", lambda: section_xcp(d["xcp.json"])),
        ("Security (`secoc.json`, make bench-secoc)", lambda: section_secoc(d["secoc.json"])),
        ("Signature check against a well-kept verifier (`sig_peer.json`, make bench-sig-peer)",
         lambda: section_sig_peer(d["sig_peer.json"])),
        ("Table lookup (`foundation.json`, make bench-foundation)",
         lambda: section_foundation(d["foundation.json"])),
        ("CAN codec (`can.json`, make bench-can)", lambda: section_can(d["can.json"])),
        ("Host timing and log replay (`bench.json`, make bench-host)", lambda: section_host(d["bench.json"])),
        ("Table generation (`lut_gen.json`, make bench-lut)", lambda: section_lut(d["lut_gen.json"])),
        ("Closed loop and estimator accuracy (`sim_*.json`, make bench-sim)", lambda: section_sim(sims)),
        ("Against a Magic Formula truth (`mfsim_*.json`, make bench-sim-mf)",
         lambda: section_mf_sim(d["mfsim_tir.json"], d["mfsim_physical.json"], d["mfsim_tir_truth_fed.json"],
                                d["mfsim_tir_truth_fed_table.json"])),
        ("Estimation of speed, loads and friction (`mfsim_tir.json`, make bench-sim-mf)",
         lambda: section_vse(d["mfsim_tir.json"])),
    ]
    for title, body in sections:
        parts += ["## " + title, "", body()]
    return "\n".join(parts)


def main(argv):
    check = len(argv) == 4 and argv[1] == "--check"
    args = argv[2:] if check else argv[1:]
    if len(args) != 2 or args[0].startswith("-"):
        sys.stderr.write(__doc__)
        return 2
    json_dir, out_path = args
    if not os.path.isdir(json_dir):
        sys.stderr.write("perf_doc.py: %s: not a directory\n" % json_dir)
        return 2
    try:
        text = render(json_dir)
    except (OSError, ValueError, KeyError, TypeError, IndexError) as e:
        sys.stderr.write("perf_doc.py: %s: %s: %s\n" % (json_dir, type(e).__name__, e))
        return 2
    if check:
        try:
            with open(out_path, encoding="utf-8") as f:
                have = f.read()
        except OSError as e:
            sys.stderr.write("perf_doc.py: %s\n" % e)
            return 1
        if have != text:
            sys.stdout.writelines(difflib.unified_diff(have.splitlines(True), text.splitlines(True),
                                                       out_path, "from " + json_dir, n=1))
            print("perf doc: %s is not what scripts/perf_doc.py makes of %s (run make perf-doc)"
                  % (out_path, json_dir))
            return 1
        print("perf doc: %s is what scripts/perf_doc.py makes of %s (%d sections)"
              % (out_path, json_dir, text.count("\n## ")))
        return 0
    with open(out_path, "w", encoding="utf-8") as f:
        f.write(text)
    print("written: %s (from %s)" % (out_path, json_dir))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
