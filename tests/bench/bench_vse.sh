#!/usr/bin/env bash
# Vehicle-state estimator benchmark (make bench-vse): one tfm_vse_step over the
# 3,000 scripted steps of tests/target/vec_vse_script.h (tests/bench/bench_vse.c)
#   - Cortex-M4 soft / hard float: exact instructions per step under qemu
#     (tfm_icount plugin, tools/m4_icount), min and max, and min / max per slot
#     of the TFM_VSE_SLOTS-step schedule (core/tfm_vse.h, core/tfm_vse.c): each
#     slot's count must be constant over the test vectors (it may differ
#     between slots)
#   - per part of the step (its out-of-line functions, VSE_PHASE in core/tfm_vse.c,
#     and tfm_vse_mu_update): min / max instructions per step, hard float
#   - stack: static worst case of tfm_vse_step (scripts/stack_bound.py,
#     -fstack-usage + the call graph of the bench ELF), goal <= 256 B
#   - state RAM: sizeof(tfm_vse_t) on the M4; host ns per step (best of 9)
# Writes BUILD/bench/vse.json and prints a table. Fails if a program fails, if
# digests differ between targets, if a slot's min != max, or if the stack exceeds 256 B.
# Usage: tests/bench/bench_vse.sh BUILD_DIR
set -u
build=${1:-build}
out=$build/bench
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
prog=tests/bench/bench_vse
fail=0
# the schedule's length, from the header
nslots=$(sed -n 's/^#define TFM_VSE_SLOTS \([0-9]*\)u.*/\1/p' core/tfm_vse.h)
[ -n "$nslots" ] || { echo "bench-vse: TFM_VSE_SLOTS not found in core/tfm_vse.h"; exit 1; }
if ! "$build/host/$prog" >"$tmp/host.out" 2>"$tmp/host.err"; then
    echo "bench-vse: host program failed:"; cat "$tmp/host.err"; exit 1
fi
host_dig=$(awk '{ print $3 }' "$tmp/host.out")
host_ns=$(awk '$1 == "host" { print $4 }' "$tmp/host.err")
declare -A mn mx st slots parts
for v in m4-soft m4-hard; do
    elf=$build/$v/$prog.elf
    rep=$tmp/$v.report
    if ! tools/m4_icount --top 0 --report "$rep" --windows "$tmp/$v.win" --plugin "$build/tools/tfm_icount.so" \
            --begin tfm_icount_begin_vse --end tfm_icount_end_vse "$elf" >"$tmp/$v.out" 2>"$tmp/$v.err"; then
        echo "bench-vse: $elf failed:"; cat "$tmp/$v.out" "$tmp/$v.err"; exit 1
    fi
    mn[$v]=$(awk '$1 == "window_total" { print $2 }' "$rep")
    mx[$v]=$(awk '$1 == "window_total" { print $3 }' "$rep")
    # the parts: window_func NAME INSN_MIN INSN_MAX ... in the order of the step
    parts[$v]=$(awk '$1 == "window_func" { printf "%s%s %s %s", (n++ ? " " : ""), $2, $3, $4 }' "$rep")
    # per slot of the schedule (step k is slot k mod nslots, the bench starts at a reset): min max
    slots[$v]=$(awk -v ns="$nslots" '{ s = (NR - 1) % ns; if (!(s in lo) || $1 < lo[s]) lo[s] = $1; if ($1 > hi[s]) hi[s] = $1 }
                     END { for (s = 0; s < ns; s++) printf "%s%d %d", (s ? " " : ""), lo[s], hi[s] }' "$tmp/$v.win")
    read -r -a sl <<<"${slots[$v]}"
    for ((s = 0; s < nslots; s++)); do
        if [ "${sl[$((2 * s))]}" != "${sl[$((2 * s + 1))]}" ]; then
            echo "bench-vse: $v: slot $s instruction count not constant (${sl[$((2 * s))]} .. ${sl[$((2 * s + 1))]})"; fail=1
        fi
    done
    dig=$(awk '$1 == "vse" && $2 == "digest" { print $3 }' "$tmp/$v.out")
    if [ "$dig" != "$host_dig" ]; then
        echo "bench-vse: digest of $v ($dig) differs from the host's ($host_dig)"; fail=1
    fi
    st[$v]=$(scripts/stack_bound.py --elf "$elf" --su-dir "$build/$v/core" --root tfm_vse_step --bound 256 \
                 | awk '/worst case/ && !f { print $5; f = 1 }')
    [ -n "${st[$v]}" ] || { echo "bench-vse: static stack of $v failed (over 256 B?)"; fail=1; st[$v]=0; }
done
state=$(sed -n 's/.*state_bytes \([0-9]*\).*/\1/p' "$tmp/m4-hard.out")
cat >"$out/vse.json" <<JSON
{
  "benchmark": "vse",
  "call": "tfm_vse_step (reference speed, loads, torque-balance Fx, one wheel's friction update, vy, plausibility; 1 ms step)",
  "inputs": "tests/target/vec_vse_script.h, 3000 steps incl. faults, driving, random / clamped / invalid",
  "m4_soft_insns_per_step_min": ${mn[m4-soft]},
  "m4_soft_insns_per_step_max": ${mx[m4-soft]},
  "m4_hard_insns_per_step_min": ${mn[m4-hard]},
  "m4_hard_insns_per_step_max": ${mx[m4-hard]},
  "m4_soft_insns_per_slot_min_max": [$(echo "${slots[m4-soft]}" | tr ' ' ',')],
  "m4_hard_insns_per_slot_min_max": [$(echo "${slots[m4-hard]}" | tr ' ' ',')],
  "slots": $nslots,
  "m4_hard_insns_per_part_min_max": {$(echo "${parts[m4-hard]}" | awk '{ for (i = 1; i <= NF; i += 3) printf "%s\"%s\": [%s, %s]", (i > 1 ? ", " : ""), $i, $(i + 1), $(i + 2) }')},
  "stack_bytes_static_soft": ${st[m4-soft]},
  "stack_bytes_static_hard": ${st[m4-hard]},
  "state_bytes": ${state:-0},
  "host_ns_per_step": ${host_ns:-0},
  "goals": {"m4_insns_per_step": 1500, "stack_bytes": 256},
  "results_match_across_targets": $([ $fail -eq 0 ] && echo true || echo false)
}
JSON
{
printf '%s\n' "vse benchmark: tfm_vse_step over 3000 scripted steps"
printf '%-10s %12s %12s %14s\n' target "insns min" "insns max" "stack static"
for v in m4-soft m4-hard; do
    printf '%-10s %12s %12s %14s\n' "$v" "${mn[$v]}" "${mx[$v]}" "${st[$v]} B"
done
printf '%s\n' "per slot of the $nslots-step schedule (min max): "
for v in m4-soft m4-hard; do
    read -r -a sl <<<"${slots[$v]}"
    printf '%-10s' "$v"
    for ((s = 0; s < nslots; s++)); do printf ' slot%d %s %s' "$s" "${sl[$((2 * s))]}" "${sl[$((2 * s + 1))]}"; done
    printf '\n'
done
printf 'per part (m4-hard, min max): %s\n' "$(echo "${parts[m4-hard]}" | awk '{ for (i = 1; i <= NF; i += 3) printf "%s%s %s %s", (i > 1 ? ", " : ""), $i, $(i + 1), $(i + 2) }')"
printf 'state %s B; host %s ns/step; goals <= 1500 insns/step, stack <= 256 B -> %s\n' "${state:-?}" "${host_ns:-?}" "$out/vse.json"
} | tee "$out/vse.txt"
exit $fail
