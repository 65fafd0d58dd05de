#!/usr/bin/env bash
# Integration check of tirefm_sim's --brake-gain-error option:
#   tests/host_sim/sim_cli_check.sh TIREFM_SIM
# malformed or out-of-range values exit 2 with the option named on stderr;
# summary.json records the gain error used (sensors.brake_gain_error); the
# default is the sensors' (+0.10 front, -0.10 rear: the same summary as
# --brake-gain-error 0.1,-0.1); another value reaches the sensors (the
# split-mu stop's figures change).  The diagnosis options --exact LIST and
# --tone-teeth N: bad words / values exit 2 naming the option; summary.json
# records them (sensors.exact, sensors.tone_teeth: [] and 48 by default,
# --tone-teeth 48 the same summary as the default); --exact abs-wheel and
# --tone-teeth 96 reach the estimated run and leave the truth-fed one alone.
set -u
sim=${1:?usage: sim_cli_check.sh TIREFM_SIM}
fail=0
tmp=$(mktemp -d /tmp/tirefm_sim_cli.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
ok()  { echo "  ok   $1"; }
bad() { echo "  FAIL $1"; fail=1; }
expect() { # RC DESCRIPTION CMD...
    local want=$1 what=$2; shift 2
    "$@" > "$tmp/out" 2> "$tmp/err"
    local rc=$?
    if [ "$rc" -eq "$want" ]; then ok "$what (exit $rc)"; else bad "$what: exit $rc, expected $want"; sed 's/^/       /' "$tmp/err" | head -3; fi
}
scn=host_sim/scenarios/split_mu_braking.scn
echo "tirefm_sim --brake-gain-error ($sim)"
for v in 0.6,0 0,-0.51 0.1 0.1,-0.1x ,0.1 0.1, nan,0 abc; do
    expect 2 "--brake-gain-error $v refused" "$sim" --no-plots --out "$tmp/r" --brake-gain-error "$v" "$scn"
    grep -q -- "--brake-gain-error: \`$v\` is not F,R with each in -0.5..0.5" "$tmp/err" && ok "  names the option and the range" || bad "  message for $v"
done
run() { # DIR ARGS...
    local d=$1; shift
    "$sim" --no-plots --no-reference --out "$tmp/$d" "$@" "$scn" > /dev/null 2>&1 || { bad "run $d: exit $?"; return; }
}
run def
run same --brake-gain-error 0.1,-0.1
run zero --brake-gain-error 0,0
cmp -s "$tmp/def/summary.json" "$tmp/same/summary.json" && ok "default = 0.1,-0.1 (summary.json identical)" || bad "default differs from 0.1,-0.1"
python3 - "$tmp/def/summary.json" "$tmp/zero/summary.json" <<'PY' && ok "summary.json records it; 0,0 reaches the sensors" || bad "summary.json sensors / effect"
import json, sys
a = json.load(open(sys.argv[1]))
b = json.load(open(sys.argv[2]))
assert a["sensors"]["brake_gain_error"] == [0.1, -0.1], a.get("sensors")
assert b["sensors"]["brake_gain_error"] == [0.0, 0.0], b.get("sensors")
sa, sb = a["scenarios"][0], b["scenarios"][0]
assert sa["mode"] == sb["mode"] == "estimated"
assert sa["mu_hat_rms_error"] != sb["mu_hat_rms_error"], (sa["mu_hat_rms_error"], sb["mu_hat_rms_error"])
# the truth-fed run has exact sensors: the option does not touch it
assert sa["stop_distance_m_truth_fed"] == sb["stop_distance_m_truth_fed"]
PY
echo "tirefm_sim --exact, --tone-teeth ($sim)"
for v in foo Tone tone, ,tone tone,,accel "abs wheel" ""; do
    expect 2 "--exact '$v' refused" "$sim" --no-plots --out "$tmp/r" --exact "$v" "$scn"
    grep -q -- "--exact: \`$v\` is not a comma-separated list of tone, accel, brake, drive, abs-wheel, abs-vx, abs-fz" "$tmp/err" \
        && ok "  names the option and the words" || bad "  message for '$v'"
done
for v in 19 201 48x "" abc -48; do
    expect 2 "--tone-teeth '$v' refused" "$sim" --no-plots --out "$tmp/r" --tone-teeth "$v" "$scn"
    grep -q -- "--tone-teeth: \`$v\` is not 20..200" "$tmp/err" && ok "  names the option and the range" || bad "  message for '$v'"
done
run t48 --tone-teeth 48
run t96 --tone-teeth 96
run exw --exact abs-wheel
run exall --exact tone,accel,brake,drive,abs-wheel,abs-vx,abs-fz
cmp -s "$tmp/def/summary.json" "$tmp/t48/summary.json" && ok "default = --tone-teeth 48 (summary.json identical)" || bad "default differs from --tone-teeth 48"
python3 - "$tmp/def/summary.json" "$tmp/t96/summary.json" "$tmp/exw/summary.json" "$tmp/exall/summary.json" <<'PY' \
    && ok "summary.json records --exact / --tone-teeth; both reach the estimated run only" || bad "summary.json sensors.exact / tone_teeth / effect"
import json, sys
d, t, w, a = (json.load(open(p)) for p in sys.argv[1:5])
assert d["sensors"]["exact"] == [] and d["sensors"]["tone_teeth"] == 48, d["sensors"]
assert t["sensors"]["tone_teeth"] == 96 and w["sensors"]["exact"] == ["abs-wheel"], (t["sensors"], w["sensors"])
assert a["sensors"]["exact"] == ["tone", "accel", "brake", "drive", "abs-wheel", "abs-vx", "abs-fz"], a["sensors"]
sd = d["scenarios"][0]
for r in (t, w, a):
    s = r["scenarios"][0]
    assert s["stop_distance_m"] != sd["stop_distance_m"], (s["stop_distance_m"], sd["stop_distance_m"])
    assert s["stop_distance_m_truth_fed"] == sd["stop_distance_m_truth_fed"]
PY
exit $fail
