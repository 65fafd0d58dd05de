#!/bin/sh
# Install the Debian packages a make target needs, only those that are missing.
# Usage: scripts/deps.sh GROUP...   (groups: build test target vm lut fuzz check)
# Runs `apt-get update` at most once per machine boot (stamp in /tmp) and
# `apt-get install -y` only for absent packages. Needs root when anything is missing.
set -eu

pkgs_for() {
    case "$1" in
        build)  echo "gcc make libc6-dev libssl-dev openssl" ;;
        test)   echo "gcc make libc6-dev libcmocka-dev pkg-config libssl-dev openssl libsodium-dev" ;;
        # target: M4 cross toolchain + newlib (rdimon semihosting), qemu (mps2-an386),
        # host gcc/libc for the TCG plugin build/tools/tfm_icount.so (needs no glib
        # headers: tools/qemu_plugin/ declares the API itself; libglib2.0-dev kept for
        # plugins that include the real qemu-plugin.h), coreutils timeout, awk.
        target) echo "gcc-arm-none-eabi libnewlib-arm-none-eabi binutils-arm-none-eabi qemu-system-arm gcc libc6-dev libglib2.0-dev coreutils mawk" ;;
        vm)     echo "qemu-system-x86 busybox-static can-utils cpio kmod" ;;
        lut)    echo "gnuplot-nox" ;;
        py)     echo "python3 python3-can python3-canmatrix python3-crccheck can-utils" ;;
        fuzz)   echo "clang libclang-rt-14-dev" ;;
        # fast: clang thin-LTO build of the replay programs (Makefile, host-fast)
        fast)   echo "clang lld llvm" ;;
        check)  echo "cppcheck clang-tidy" ;;
        # xcp: the A2L generator (ELF / DWARF) and the XCP master of the VM test
        xcp)    echo "python3 python3-pyelftools python3-scapy" ;;
        cov)    echo "gcovr" ;;
        *) echo "deps.sh: unknown group '$1'" >&2; exit 2 ;;
    esac
}

want=""
for g in "$@"; do want="$want $(pkgs_for "$g")"; done

missing=""
for p in $want; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
        case " $missing " in *" $p "*) ;; *) missing="$missing $p" ;; esac
    fi
done
[ -z "$missing" ] && exit 0

if [ "$(id -u)" != 0 ]; then
    echo "deps.sh: missing Debian packages:$missing" >&2
    echo "deps.sh: run as root (or: sudo apt-get install -y$missing)" >&2
    exit 1
fi

stamp=/tmp/.tirefm-apt-updated
if [ ! -f "$stamp" ]; then
    echo "deps.sh: apt-get update" >&2
    apt-get update -q >&2
    touch "$stamp"
fi
echo "deps.sh: installing$missing" >&2
DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends $missing >&2
