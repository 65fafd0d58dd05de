#!/usr/bin/env bash
# Signature-check peer: what a well-kept portable verifier costs on the
# Cortex-M4, beside the ECU's own stepped Ed25519 check (bench-secoc, same
# run). Mbed TLS 2.28.3 from Debian's archive (the orig tarball of the
# bookworm source package, SHA-256 pinned below, built unmodified with
# tests/bench/bench_sig_peer_mbedtls.h), ECDSA P-256 / SHA-256 over the
# built-in calibration, signed here by OpenSSL with a throw-away key.
# Counted under qemu (tools/m4_icount, hard-float ABI): the SHA-256 of the
# blob, the whole verification (max_ops 0) and, with restartable ECC at its
# smallest budget (max_ops 1), the largest piece the library cannot
# interrupt, against the 1 ms budget at 168 MHz (168,000 instructions).
# Writes BUILD/bench/sig_peer.json and prints a table.
# Usage: tests/bench/bench_sig_peer.sh BUILD_DIR
set -eu
build=${1:-build}
out=$build/bench
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

ver=2.28.3
tarball=mbedtls_$ver.orig.tar.gz
sha=3b4953aa55a681e084d31892d9904cc5328d6b4958ea57b90ae4b4f94ae69a8d
url=http://deb.debian.org/debian/pool/main/m/mbedtls/$tarball
third=$build/third_party
src=$third/mbedtls-$ver
if [ ! -f "$src/library/ecdsa.c" ]; then
    mkdir -p "$third"
    if [ ! -f "$third/$tarball" ]; then
        python3 - "$url" "$third/$tarball.part" <<'EOF'
import sys, urllib.request
with urllib.request.urlopen(sys.argv[1], timeout=60) as r, open(sys.argv[2], "wb") as f:
    f.write(r.read())
EOF
        mv "$third/$tarball.part" "$third/$tarball"
    fi
    echo "$sha  $third/$tarball" | sha256sum -c --quiet - \
        || { echo "bench-sig-peer: $third/$tarball: SHA-256 is not Debian's ($sha)"; rm -f "$third/$tarball"; exit 1; }
    rm -rf "$src" "$src.tmp" && mkdir -p "$src.tmp"
    tar -xzf "$third/$tarball" -C "$src.tmp" --strip-components=1 # top directory: Mbed-TLS-mbedtls-<commit>
    mv "$src.tmp" "$src"
fi

# Inputs: the built-in calibration's bytes (as the ECU holds them), a P-256 key,
# OpenSSL's DER signature and SHA-256 of them -> a header for the M4 program.
python3 - firmware/tfm_default_calibration.c "$tmp/blob.bin" <<'EOF'
import re, sys
text = open(sys.argv[1], encoding="ascii").read()
body = text[text.index("tfm_default_calibration[TFM_DEFAULT_CALIBRATION_SIZE] = {"):]
body = body[body.index("{") + 1:body.index("};")]
open(sys.argv[2], "wb").write(bytes(int(x, 16) for x in re.findall(r"0x([0-9A-Fa-f]{2})", body)))
EOF
openssl ecparam -name prime256v1 -genkey -noout -out "$tmp/key.pem"
openssl ec -in "$tmp/key.pem" -pubout -outform DER -out "$tmp/pub.der" 2> /dev/null
openssl dgst -sha256 -sign "$tmp/key.pem" -out "$tmp/sig.der" "$tmp/blob.bin"
openssl dgst -sha256 -binary -out "$tmp/hash.bin" "$tmp/blob.bin"
python3 - "$tmp" <<'EOF'
import sys
d = sys.argv[1]
def arr(name, b):
    return "static const unsigned char %s[%d] = {%s};\n" % (name, len(b), ", ".join(str(x) for x in b))
pub = open(d + "/pub.der", "rb").read()[-65:]  # SubjectPublicKeyInfo ends with the uncompressed point
open(d + "/data.h", "w").write(arr("k_pub", pub) + arr("k_sig", open(d + "/sig.der", "rb").read())
                              + arr("k_hash", open(d + "/hash.bin", "rb").read()))
EOF

cc=arm-none-eabi-gcc
arch="-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16"
libsrc="bignum.c ecp.c ecp_curves.c ecdsa.c asn1parse.c asn1write.c sha256.c platform.c platform_util.c memory_buffer_alloc.c constant_time.c"
inc="-I$src/include -I$src/library -Itests/bench -Ifirmware -DMBEDTLS_CONFIG_FILE=\"bench_sig_peer_mbedtls.h\""
mkdir -p "$tmp/lib"
for s in $libsrc; do
    $cc $arch -O2 -ffunction-sections -fdata-sections $inc -c "$src/library/$s" -o "$tmp/lib/${s%.c}.o"
done
declare -A res
for ops in 0 1; do
    elf=$tmp/peer$ops.elf
    $cc $arch -std=c11 -Wall -Wextra -Werror -O2 -ffunction-sections -fdata-sections $inc \
        -DBENCH_MAX_OPS="${ops}u" -DBENCH_SIG_PEER_DATA="\"$tmp/data.h\"" \
        -T tests/target/m4/mps2_an386.ld --specs=rdimon.specs -Wl,--gc-sections \
        -o "$elf" tests/bench/bench_sig_peer.c firmware/tfm_default_calibration.c tests/target/m4/*.c "$tmp"/lib/*.o
    for w in hash setup verify; do
        if ! tools/m4_icount --top 0 --windows "$tmp/w$ops.$w" --plugin "$build/tools/tfm_icount.so" \
                --begin "tfm_icount_begin_$w" --end "tfm_icount_end_$w" "$elf" > "$tmp/o$ops.$w" 2>&1; then
            echo "bench-sig-peer: max_ops $ops $w failed:"; cat "$tmp/o$ops.$w"; exit 1
        fi
    done
    line=$(grep -o 'sig_peer: .*' "$tmp/o$ops.verify")
    echo "$line" | grep -q 'good 0 tampered -19968' \
        || { echo "bench-sig-peer: max_ops $ops: a good signature must verify and a tampered hash fail: $line"; exit 1; }
    res[$ops.heap]=$(echo "$line" | sed 's/.* heap \([0-9]*\).*/\1/')
    res[$ops.steps]=$(echo "$line" | sed 's/.* steps \([0-9]*\) .*/\1/')
    n=$(wc -l < "$tmp/w$ops.verify")
    half=$((n / 2)) # the first half of the windows is the good signature, the second the tampered one
    res[$ops.total]=$(head -n "$half" "$tmp/w$ops.verify" | awk '{s += $1} END {print s}')
    res[$ops.max]=$(awk '$1 > m {m = $1} END {print m}' "$tmp/w$ops.verify")
    res[$ops.hash]=$(head -n 1 "$tmp/w$ops.hash" | awk '{print $1}')
    res[$ops.setup]=$(head -n 1 "$tmp/w$ops.setup" | awk '{print $1}')
done
text=$(arm-none-eabi-size -A "$tmp"/lib/*.o | awk '$1 ~ /^\.text/ {s += $2} END {print s}')
budget=168000
own=$out/secoc.json
own_json=null
if [ -f "$own" ]; then
    own_json=$(python3 - "$own" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
ed = d["m4_hard_insns_ed"]
print(json.dumps({"ed25519_steps": d["calibration_steps"]["ed25519"], "ed25519_step_max": ed["max"],
                  "ed25519_total": round(ed["mean"] * d["calibration_steps"]["ed25519"]),
                  "hash_step_max": d["m4_hard_insns_hash"]["max"], "check_total": d["m4_hard_insns_calibration_check_total"]}))
EOF
)
fi
pct() { awk -v a="$1" -v b=$budget 'BEGIN {printf "%.1f", 100 * a / b}'; }
cat > "$out/sig_peer.json" <<EOF
{
  "benchmark": "sig_peer",
  "peer": "Mbed TLS $ver (Debian source package, unmodified): ECDSA P-256 / SHA-256, restartable ECC, MBEDTLS_ECP_NIST_OPTIM, MBEDTLS_HAVE_ASM",
  "target": "m4-hard",
  "blob_bytes": $(stat -c %s "$tmp/blob.bin"),
  "budget_insns_per_cycle": $budget,
  "m4_insns_sha256_blob": ${res[0.hash]},
  "m4_insns_key_setup": ${res[0.setup]},
  "m4_insns_verify_whole": ${res[0.total]},
  "m4_insns_verify_restartable_total": ${res[1.total]},
  "m4_insns_verify_restartable_steps": ${res[1.steps]},
  "m4_insns_largest_uninterruptible_step": ${res[1.max]},
  "largest_step_percent_of_budget": $(pct "${res[1.max]}"),
  "arena_peak_bytes": ${res[1.heap]},
  "code_bytes": $text,
  "own_ed25519_m4_hard": $own_json
}
EOF
printf 'Signature-check peer (Mbed TLS %s ECDSA P-256, Cortex-M4 hard float, instructions)\n' "$ver"
printf '  SHA-256 of the %s-byte calibration  %12s\n' "$(stat -c %s "$tmp/blob.bin")" "${res[0.hash]}"
printf '  verification, one call (max_ops 0)  %12s\n' "${res[0.total]}"
printf '  restartable (max_ops 1): %s calls, total %s, largest %s = %s %% of 1 ms at 168 MHz\n' \
    "${res[1.steps]}" "${res[1.total]}" "${res[1.max]}" "$(pct "${res[1.max]}")"
printf '  arena peak %s B, code %s B\n' "${res[1.heap]}" "$text"
[ "$own_json" = null ] || printf '  own stepped Ed25519 (bench-secoc): %s\n' "$own_json"
echo "-> $out/sig_peer.json"
