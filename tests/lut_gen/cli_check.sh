#!/usr/bin/env bash
# Integration check of the lut_gen command-line tool:
#   tests/lut_gen/cli_check.sh LUT_GEN
# --help of every subcommand (exit 0, usage on stdout), JSON on stdout is one
# valid JSON object with the documented fields and nothing else, errors go to
# stderr with exit 1 (input / model) or 2 (usage).
set -u
lg=${1:?usage: cli_check.sh LUT_GEN}
fail=0
tmp=$(mktemp -d /tmp/lut_gen_cli.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
ok()  { echo "  ok   $1"; }
bad() { echo "  FAIL $1"; fail=1; }

# expect RC DESCRIPTION CMD...: exit status RC, stdout in $tmp/out, stderr in $tmp/err
expect() {
    local want=$1 what=$2; shift 2
    "$@" > "$tmp/out" 2> "$tmp/err"
    local rc=$?
    if [ "$rc" -eq "$want" ]; then ok "$what (exit $rc)"; else bad "$what: exit $rc, expected $want"; sed 's/^/       /' "$tmp/err" | head -3; fi
}
json_has() { # FILE KEY...: valid JSON object holding every KEY
    local f=$1; shift
    python3 - "$f" "$@" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
missing = [k for k in sys.argv[2:] if k not in d]
sys.exit(1 if missing or not isinstance(d, dict) else 0)
PY
}

echo "lut_gen CLI ($lg)"
for c in footprint curve tables bench; do
    expect 0 "$c --help" "$lg" $c --help
    grep -q "^usage: lut_gen $c" "$tmp/out" && ok "$c --help prints usage" || bad "$c --help prints usage"
done
expect 2 "no command" "$lg"
expect 2 "unknown command" "$lg" frobnicate
expect 2 "unknown option" "$lg" curve --tire x --colour red

T=lut_gen/tires
expect 0 "footprint --json" "$lg" footprint --tire $T/jr78-15.tire --fz 5622.55 --json
if json_has "$tmp/out" contact_length_m contact_half_angle_deg deflection_m rolling_radius_m windup_deg x_m sigma_n_per_m tau_n_per_m; then
    ok "footprint JSON fields"; else bad "footprint JSON fields"; fi
[ -s "$tmp/err" ] && bad "footprint --json wrote to stderr" || ok "footprint --json: stderr empty"
expect 1 "footprint of a tire without [ring]" "$lg" footprint --tire $T/p205-55r16.tire --fz 4000 --json
grep -q "no \[ring\] section" "$tmp/err" && ok "footprint error names the missing [ring]" || bad "footprint error text"
[ -s "$tmp/out" ] && bad "error wrote to stdout" || ok "error: stdout empty"
expect 2 "footprint --fz not a number" "$lg" footprint --tire $T/jr78-15.tire --fz heavy

for d in braking driving; do
    expect 0 "ring curve $d" "$lg" curve --tire $T/jr78-15.tire --fz 5622.55 --mu 0.5 --model ring --direction $d --points 20 --json
    json_has "$tmp/out" points critical_slip peak_slip && ok "ring curve $d JSON" || bad "ring curve $d JSON"
done
for d in braking driving lateral; do
    expect 0 "brush curve $d" "$lg" curve --tire $T/mrf-4.00-8.tire --fz 2000 --mu 0.8 --model brush --direction $d \
        --pressure-shape trapezoid --friction koutny --points 21 --json
    python3 -c "
import json,sys
d=json.load(open('$tmp/out'))
p=d['points']; assert len(p)==21 and all(set(q)=={'slip','fx_n','fy_n','mz_nm','slide_ratio'} for q in p)
assert 'critical_slip' in d and 'peak_slip' in d
" && ok "brush curve $d points" || bad "brush curve $d points"
done
expect 1 "ring curve on a brush-only tire" "$lg" curve --tire $T/p205-55r16.tire --fz 4000 --mu 1 --model ring --direction braking
expect 1 "ring curve lateral" "$lg" curve --tire $T/jr78-15.tire --fz 4000 --mu 1 --model ring --direction lateral
expect 2 "curve bad --friction" "$lg" curve --tire $T/jr78-15.tire --fz 4000 --mu 1 --model brush --direction braking --friction glue
printf '[tire]\nid = x\nrated_load_m = 3\n' > "$tmp/bad.tire"
expect 1 "tables with a bad tire file" "$lg" tables --tire "$tmp/bad.tire" --out "$tmp/o"
grep -q "bad.tire:3: \[tire\] key \`rated_load_m\`: wrong unit" "$tmp/err" && ok "error names file:line:key" || bad "error names file:line:key: $(cat "$tmp/err")"
expect 2 "tables without --out" "$lg" tables --tire $T/p205-55r16.tire

# Magic Formula .tir files: curve --model mf (same JSON as the other models, ISO signs,
# combined slip), tables from a .tir, errors with file:line: [SECTION] KEY
TIR=$T/tno-205-60r15-mf61.tir
for d in braking driving lateral; do
    expect 0 "mf curve $d" "$lg" curve --tire $TIR --model mf --fz 4000 --direction $d --points 21 --json
    python3 -c "
import json
d=json.load(open('$tmp/out'))
p=d['points']; assert len(p)==21 and all(set(q)=={'slip','fx_n','fy_n','mz_nm','slide_ratio','mx_nm','my_nm'} for q in p)
assert d['model']=='mf' and d['mf_version']=='6.1' and d['road_mu']==1
for k in ('critical_slip','peak_slip','peak_mu','half_length_m','rolling_radius_m'): assert k in d
if '$d'=='braking': assert d['peak_slip']<0 and min(q['fx_n'] for q in p)<-3900 and abs(d['peak_mu']-1.0422)<2e-3
if '$d'=='driving': assert d['peak_slip']>0 and max(q['fx_n'] for q in p)>3900
if '$d'=='lateral': assert p[10]['fy_n']<0 and p[3]['mz_nm']>0
" && ok "mf curve $d JSON (ISO signs, peak pDx1 at nominal load)" || bad "mf curve $d JSON"
    [ -s "$tmp/err" ] && bad "mf curve --json wrote to stderr" || ok "mf curve --json: stderr empty"
done
expect 0 "mf curve combined slip" "$lg" curve --tire $TIR --model mf --fz 4000 --mu 0.8 --direction braking \
    --slip-angle 0.05 --camber 0.02 --pressure 220 --points 11 --json
python3 -c "
import json
d=json.load(open('$tmp/out')); p=d['points']
assert d['fixed_slip_angle_rad']==0.05 and d['camber_rad']==0.02 and d['pressure_kpa']==220
assert all(q['fy_n']<0 for q in p[1:])
" && ok "mf combined slip: Fy < 0 at alpha 0.05 (ISO)" || bad "mf combined slip"
expect 1 "mf curve on a .tire" "$lg" curve --tire $T/p205-55r16.tire --model mf --fz 4000 --direction braking
grep -q "needs a Magic Formula .tir" "$tmp/err" && ok "mf on .tire: error says why" || bad "mf on .tire error text"
expect 1 "brush curve on a .tir" "$lg" curve --tire $TIR --model brush --fz 4000 --mu 1 --direction braking
grep -q "use --model mf" "$tmp/err" && ok "brush on .tir: error says use mf" || bad "brush on .tir error text"
expect 1 "slip-ratio on a braking curve" "$lg" curve --tire $TIR --model mf --fz 4000 --direction braking --slip-ratio 0.1
expect 2 "camber not a number" "$lg" curve --tire $TIR --model mf --fz 4000 --direction braking --camber lots
sed 's/^PKY2 .*//' $TIR > "$tmp/bad.tir"
expect 1 "tables with a .tir missing PKY2" "$lg" tables --tire "$tmp/bad.tir" --out "$tmp/o"
grep -q "bad.tir:[0-9]*: \[LATERAL_COEFFICIENTS\] PKY2: missing" "$tmp/err" && ok "tir error names file:line: [SECTION] KEY" \
    || bad "tir error names file:line: [SECTION] KEY: $(cat "$tmp/err")"
sed 's/^FITTYP .*/FITTYP = 21/; s/^PCX1 /PCX9 /' $TIR > "$tmp/ft.tir"
expect 1 "unknown FITTYP" "$lg" tables --tire "$tmp/ft.tir" --out "$tmp/o"
grep -q "ft.tir:[0-9]*: \[MODEL\] FITTYP: 21 is not a supported" "$tmp/err" && ok "unknown FITTYP refused" || bad "FITTYP error"
sed 's/^FITTYP .*/FITTYP = 61\nCOLOUR = 2/' $TIR > "$tmp/w.tir"
expect 0 "mf curve with an unknown key" "$lg" curve --tire "$tmp/w.tir" --model mf --fz 4000 --direction braking --points 3 --json
[ "$(grep -c 'COLOUR: unknown key, ignored' "$tmp/err")" = 1 ] && ok "unknown key warned once on stderr" || bad "unknown key warning"
python3 -c "import json; json.load(open('$tmp/out'))" && ok "warning kept out of the JSON" || bad "warning in the JSON"
expect 0 "tables from a .tir" "$lg" tables --tire $TIR --out "$tmp/tir" --no-plots --quiet --json
python3 -c "
import json
d=json.load(open('$tmp/out'))
t=d['tables']; assert len(t)==24 and all(x['ok'] for x in t), [x['name'] for x in t if not x['ok']]
# the optional tables of a Magic Formula set (core/tfm_tables.h)
names={x['name'] for x in t}
assert names >= {'rolling_radius_speed', 'fy_brake_curve', 'fy_drive_curve', 'slide_turn'}, sorted(names)
# SLIDE_TURN: one value for the set, below the 2-D brush's 0.38
st=[x for x in t if x['name']=='slide_turn'][0]
assert 0.0 < st['min'] == st['max'] < 0.38, st
" && ok "tables from a .tir: 24 tables (the optional four), all within tolerance" || bad "tables from a .tir report"
[ -s "$tmp/tir/tno-205-60r15-mf61.blob" ] && ok "tables from a .tir: blob written" || bad "tables from a .tir: no blob"

[ $fail -eq 0 ] && echo "PASS lut_gen CLI" || echo "FAIL lut_gen CLI"
exit $fail
