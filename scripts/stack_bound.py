#!/usr/bin/env python3
"""Worst-case stack depth of the 1 kHz step path on Cortex-M4.

Frame sizes come from GCC's -fstack-usage (*.su files of the M4 objects, the
Makefile compiles build/m4-soft/ with it); the call graph comes from the
disassembly of the linked firmware ELF (arm-none-eabi-objdump -d): direct
calls (bl), tail calls (b/b.w/bCC to the start of another function, counted
as if they were calls: an upper bound) and indirect calls (blx rN, bx rN
other than bx lr, ldr pc / pop into pc from a table are not used by GCC for
calls). A function without a .su entry (newlib's memset/memcpy, libgcc
helpers) gets its frame from its prologue (push/stmdb/vpush/sub sp).

Fails (exit 1) when, reachable from a root:
  - the worst-case depth exceeds the bound,
  - the call graph has a cycle (recursion),
  - an indirect call is found that is not listed in --allow-indirect
    (FUNC=TARGET[,TARGET...] resolves it to the given callees),
  - a .su entry is 'dynamic' (alloca / VLA),
  - a function's frame cannot be determined.

--not-called FUNC (repeatable) drops FUNC from the call graph: the figure of
one configuration of code whose calls the configuration selects (e.g. the
estimator's default model never calls tfm_est_curve_fx); an upper bound for that
configuration only, reported as such.

Self-test: scripts/stack_bound.py --self-test (tests/stack/stack_selftest.c:
recursion, an indirect call, a frame over the bound must each be caught).
Usage: scripts/stack_bound.py --elf ELF --su-dir DIR... [--bound 512] [--waive ROOT=BYTES]
                              [--root NAME]... [--json OUT] [--allow-indirect F=T,...]
                              [--not-called FUNC]...
Prints, per root, the worst-case bytes and the deepest call chain with the
frame of each function.
"""
import argparse
import json
import os
import re
import subprocess
import sys


def read_su(su_dir):
    frames = {}   # name -> (bytes, qualifier, where)
    for root, _, files in os.walk(su_dir):
        for fn in files:
            if not fn.endswith(".su"):
                continue
            with open(os.path.join(root, fn), encoding="utf-8") as fh:
                for line in fh:
                    parts = line.rstrip("\n").split("\t")
                    if len(parts) != 3:
                        continue
                    where, size, qual = parts
                    name = where.rsplit(":", 1)[-1]
                    size = int(size)
                    old = frames.get(name)
                    # same static name in two files: keep the larger (upper bound)
                    if old is None or size > old[0] or "dynamic" in qual:
                        frames[name] = (size, qual, where)
    return frames


FUNC_RE = re.compile(r"^([0-9a-f]+) <([^>]+)>:$")
INSN_RE = re.compile(r"^\s*([0-9a-f]+):\s+(\S+)\s*(.*)$")
TARGET_RE = re.compile(r"^[0-9a-f]+ <([^>+]+)(\+0x[0-9a-f]+)?>")
REGLIST_RE = re.compile(r"\{([^}]*)\}")


def reg_count(lst):
    n = 0
    for item in lst.split(","):
        item = item.strip()
        m = re.match(r"([rds])(\d+)-[rds](\d+)", item)
        if m:
            n += int(m.group(3)) - int(m.group(2)) + 1
        elif item:
            n += 1
    return n


def parse_objdump(elf, objdump):
    text = subprocess.run([objdump, "-d", "--no-show-raw-insn", elf], check=True,
                          capture_output=True, text=True).stdout
    funcs = {}   # name -> dict(calls=set, indirect=[...], prologue=int|None)
    cur = None
    ninsn = 0
    for line in text.splitlines():
        m = FUNC_RE.match(line)
        if m:
            cur = m.group(2)
            funcs[cur] = {"calls": set(), "indirect": [], "prologue": 0, "insns": 0}
            ninsn = 0
            continue
        if cur is None:
            continue
        m = INSN_RE.match(line)
        if not m:
            continue
        addr, op, args = m.groups()
        f = funcs[cur]
        ninsn += 1
        f["insns"] = ninsn
        base = op.split(".")[0]
        # prologue: the first instructions that move sp down
        if ninsn <= 8:
            if base == "push" or (base == "stmdb" and args.startswith("sp!")):
                rl = REGLIST_RE.search(args)
                f["prologue"] += 4 * reg_count(rl.group(1)) if rl else 0
            elif base == "vpush":
                rl = REGLIST_RE.search(args)
                f["prologue"] += 8 * reg_count(rl.group(1)) if rl else 0
            elif base in ("sub", "subw") and args.startswith("sp,"):
                im = re.search(r"#(\d+)", args)
                if im:
                    f["prologue"] += int(im.group(1))
            elif base == "str" and re.match(r"\S+, \[sp, #-(\d+)\]!", args):
                f["prologue"] += int(re.match(r"\S+, \[sp, #-(\d+)\]!", args).group(1))
        if base == "bl":
            t = TARGET_RE.match(args)
            if t:
                f["calls"].add(t.group(1))
        elif base in ("blx",) or (base == "bx" and not args.startswith("lr")):
            if re.match(r"(r\d+|ip|sl|fp)\b", args):
                f["indirect"].append(f"{addr}: {op} {args}")
            elif base == "blx":
                t = TARGET_RE.match(args)
                if t:
                    f["calls"].add(t.group(1))
        elif re.fullmatch(r"b(eq|ne|cs|cc|mi|pl|vs|vc|hi|ls|ge|lt|gt|le|al)?", base):
            t = TARGET_RE.match(args)
            if t and t.group(2) is None and t.group(1) != cur:
                f["calls"].add(t.group(1))   # tail call
    return funcs


def self_test(cc, objdump):
    """Prove the analysis catches what it must: tests/stack/stack_selftest.c."""
    import tempfile
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    src = os.path.join(here, "tests", "stack", "stack_selftest.c")
    tmp = tempfile.mkdtemp(prefix="tfm_stack_")
    obj = os.path.join(tmp, "stack_selftest.o")
    elf = os.path.join(tmp, "stack_selftest.elf")
    subprocess.run([cc, "-mcpu=cortex-m4", "-mthumb", "-O1", "-fstack-usage", "-std=c11",
                    "-c", src, "-o", obj], check=True, cwd=tmp)
    subprocess.run([cc, "-mcpu=cortex-m4", "-mthumb", "-nostdlib", "-Wl,-e,selftest_start",
                    "-o", elf, obj], check=True, cwd=tmp)
    me = os.path.abspath(__file__)
    cases = [  # (args, must pass, text that must appear)
        (["--root", "root_ok"], True, "root_ok: worst case"),
        (["--root", "root_recursive"], False, "recursion: root_recursive -> rec_b -> root_recursive"),
        (["--root", "root_indirect"], False, "unresolved indirect call in root_indirect"),
        (["--root", "root_indirect", "--allow-indirect", "root_indirect=leaf"], True, "leaf"),
        (["--root", "root_big"], False, "root_big: worst case"),
        (["--root", "root_big", "--waive", "root_big=4096"], True, "waived up to 4096"),
        (["--root", "root_recursive", "--not-called", "rec_b"], True, "root_recursive: worst case"),
    ]
    rc = 0
    for args, must_pass, text in cases:
        r = subprocess.run([sys.executable, me, "--elf", elf, "--su-dir", tmp, "--objdump", objdump]
                           + args, capture_output=True, text=True)
        ok = ((r.returncode == 0) == must_pass) and (text in r.stdout)
        if not ok:
            rc = 1
            print(f"stack self-test: FAIL: {' '.join(args)}: exit {r.returncode}, expected "
                  f"{'pass' if must_pass else 'fail'} with '{text}'\n{r.stdout}")
    # the ok root: depth = root_ok frame + leaf frame, both from the .su file
    su = read_su(tmp)
    r = subprocess.run([sys.executable, me, "--elf", elf, "--su-dir", tmp, "--objdump", objdump,
                        "--root", "root_ok"], capture_output=True, text=True)
    want = su["root_ok"][0] + su["leaf"][0]
    if f"root_ok: worst case {want} bytes" not in r.stdout:
        rc = 1
        print(f"stack self-test: FAIL: root_ok depth, expected {want}:\n{r.stdout}")
    # --not-called: the root's own frame only
    r = subprocess.run([sys.executable, me, "--elf", elf, "--su-dir", tmp, "--objdump", objdump,
                        "--root", "root_ok", "--not-called", "leaf"], capture_output=True, text=True)
    want = su["root_ok"][0]
    if f"root_ok: worst case {want} bytes" not in r.stdout:
        rc = 1
        print(f"stack self-test: FAIL: root_ok --not-called leaf, expected {want}:\n{r.stdout}")
    import shutil
    shutil.rmtree(tmp, ignore_errors=True)
    print(f"stack self-test: {len(cases) + 2} checks "
          f"{'ok' if rc == 0 else 'FAILED'} (recursion, unresolved indirect call, bound, waiver, "
          "depth, not-called)")
    return rc


def main():
    if "--self-test" in sys.argv[1:]:
        return self_test(os.environ.get("M4_CC", "arm-none-eabi-gcc"),
                         os.environ.get("M4_OBJDUMP", "arm-none-eabi-objdump"))
    ap = argparse.ArgumentParser()
    ap.add_argument("--elf", required=True)
    ap.add_argument("--su-dir", action="append", required=True,
                    help="directory tree of .su files (repeatable)")
    ap.add_argument("--waive", action="append", default=[],
                    help="ROOT=BYTES: a root measured over the bound, written down as an "
                         "open item; it passes up to BYTES (never more) and is reported")
    ap.add_argument("--bound", type=int, default=512)
    ap.add_argument("--root", action="append", default=[])
    ap.add_argument("--json")
    ap.add_argument("--allow-indirect", action="append", default=[])
    ap.add_argument("--objdump", default="arm-none-eabi-objdump")
    ap.add_argument("--not-called", action="append", default=[],
                    help="FUNC: never called in the configuration analysed (dropped)")
    a = ap.parse_args()
    roots = a.root or ["tfm_est_step", "tfm_app_cycle"]
    su = {}
    for d in a.su_dir:
        for k, v in read_su(d).items():
            if k not in su or v[0] > su[k][0] or "dynamic" in v[1]:
                su[k] = v
    waive = {}
    for spec in a.waive:
        r, _, b = spec.partition("=")
        waive[r] = int(b)
    funcs = parse_objdump(a.elf, a.objdump)
    resolved = {}
    for spec in a.allow_indirect:
        fn, _, targets = spec.partition("=")
        resolved[fn] = [t for t in targets.split(",") if t]

    errors = []
    memo = {}
    frame_src = {}

    def frame(name):
        if name in su:
            size, qual, where = su[name]
            if "dynamic" in qual:
                errors.append(f"{name}: dynamic stack usage ({where}: {qual})")
            frame_src[name] = f"su {where}"
            return size
        if name in funcs:
            frame_src[name] = "prologue"
            return funcs[name]["prologue"]
        errors.append(f"{name}: no frame size (no .su entry, not in the ELF)")
        frame_src[name] = "unknown"
        return 0

    def depth(name, stack):
        if name in stack:
            errors.append("recursion: " + " -> ".join(stack[stack.index(name):] + [name]))
            return 0, [name]
        if name in memo:
            return memo[name]
        own = frame(name)
        f = funcs.get(name, {"calls": set(), "indirect": []})
        callees = set(f["calls"]) - set(a.not_called)
        if f["indirect"]:
            if name in resolved:
                callees |= set(resolved[name])
            else:
                for ins in f["indirect"]:
                    errors.append(f"unresolved indirect call in {name}: {ins}")
        best, chain = 0, []
        for c in sorted(callees):
            d, ch = depth(c, stack + [name])
            if d > best:
                best, chain = d, ch
        memo[name] = (own + best, [name] + chain)
        return memo[name]

    report = {"elf": a.elf, "bound": a.bound, "not_called": sorted(a.not_called), "roots": {}}
    rc = 0
    for r in roots:
        if r not in funcs:
            errors.append(f"root {r} not found in {a.elf}")
            continue
        total, chain = depth(r, [])
        report["roots"][r] = {"bytes": total,
                              "chain": [{"function": c, "frame": frame(c), "source": frame_src[c]}
                                        for c in chain]}
        if total <= a.bound:
            verdict = "ok"
        elif r in waive and total <= waive[r]:
            verdict = (f"OVER BOUND by {total - a.bound} bytes: waived up to {waive[r]} "
                       "(open item, must shrink)")
        else:
            verdict = "OVER BOUND"
            rc = 1
        report["roots"][r]["verdict"] = verdict
        print(f"stack: {r}: worst case {total} bytes (bound {a.bound}): {verdict}")
        for c in chain:
            print(f"    {frame(c):5d}  {c}  [{frame_src[c]}]")
    for e in sorted(set(errors)):
        print(f"stack: ERROR: {e}")
        rc = 1
    report["errors"] = sorted(set(errors))
    if a.json:
        os.makedirs(os.path.dirname(a.json) or ".", exist_ok=True)
        with open(a.json, "w", encoding="utf-8") as fh:
            json.dump(report, fh, indent=2)
    return rc


if __name__ == "__main__":
    sys.exit(main())
