# tirefm: one plain GNU Makefile for everything (no generator).
#
#   make            build all host programs and the Cortex-M4 core libraries
#   make run        the main job (see README)
#   make test       unit tests (plain -O2 and ASan+UBSan), target tests under qemu,
#                   integration tests
#   make bench      benchmarks -> build/bench/*.json, a table on stdout and
#                   docs/PERFORMANCE.md (generated from the JSON)
#   make lut        regenerate the table sets of all shipped tires into build/lut/
#   make check      static analysis (cppcheck, clang-tidy) of core/
#   make fuzz       libFuzzer + ASan/UBSan on every parser of outside input (tests/fuzz/)
#   make soak       1 h virtual-time fault-injection soak of the ECU logic (tests/soak/)
#   make clean
#
# Conventions that keep this file small (a new module adds files, not rules):
#   DIR/*.c            -> library libtfm_DIR.a for each build variant
#   DIR/NAME_main.c    -> program build/host/bin/NAME (linked with all libraries)
#   tests/DIR/test_*.c -> cmocka test build/<variant>/tests/DIR/test_* (host, host-san)
#   tests/target/vec_*.c -> test-vector program built for host and Cortex-M4; its
#                         printed digest must be identical on every target
# Build outputs live under build/<variant>/ (build/host, build/host-san,
# build/m4-soft, build/m4-hard; build/host-fast: clang thin-LTO objects of
# tirefm_replay and tirefm_bench), mirroring source paths.

SHELL := /bin/bash
.DEFAULT_GOAL := all
BUILD := build

HOST_CC ?= gcc
M4_CC   ?= arm-none-eabi-gcc
M4_SIZE ?= arm-none-eabi-size
M4_NM   ?= arm-none-eabi-nm

WARN := -std=c11 -Wall -Wextra -Wconversion -Wsign-conversion -Wshadow \
        -Wstrict-prototypes -Werror
INCLUDES := -Icore -Ican -Ihal -Ifirmware -Ilut_gen -Ihost_sim -Itests/support
DEPFLAGS := -MMD -MP

# Every build compiles the same estimator code (core/tfm_estimator.c: its
# per-wheel phases are separate functions on the host as on the ECU)
HOST_CFLAGS := $(WARN) -O2 -g $(DEPFLAGS) $(INCLUDES) -D_POSIX_C_SOURCE=200809L
SAN_CFLAGS  := $(WARN) -O1 -g -fno-omit-frame-pointer \
               -fsanitize=address,undefined -fno-sanitize-recover=all \
               $(DEPFLAGS) $(INCLUDES) -D_POSIX_C_SOURCE=200809L -DTFM_TEST_SANITIZED=1
HOST_LDLIBS := -lcrypto -lm
TEST_LDLIBS := -lcmocka -lcrypto -lsodium -lm

M4_ARCH     := -mcpu=cortex-m4 -mthumb
M4_SOFT_ABI := -mfloat-abi=soft
M4_HARD_ABI := -mfloat-abi=hard -mfpu=fpv4-sp-d16
M4_CFLAGS   := $(WARN) -O2 -g -ffunction-sections -fdata-sections -fstack-usage \
               $(DEPFLAGS) -Icore -Ican -Ifirmware -Itests/support -DTFM_TARGET_M4=1

# ---- sources ---------------------------------------------------------------
# Libraries built for the host (every module) and for Cortex-M4 (ECU code only).
HOST_LIB_DIRS := core can hal firmware lut_gen host_sim tests/support
M4_LIB_DIRS   := core can firmware

lib_srcs = $(filter-out %_main.c,$(wildcard $(1)/*.c))
main_srcs = $(wildcard $(addsuffix /*_main.c,$(HOST_LIB_DIRS) tools))
lib_name = $(subst /,_,$(1))

HOST_PROGRAMS := $(foreach m,$(main_srcs),$(BUILD)/host/bin/$(patsubst %_main.c,%,$(notdir $(m))))
UNIT_TEST_SRCS := $(wildcard tests/*/test_*.c)
VEC_SRCS := $(wildcard tests/target/vec_*.c)

# ---- object rules per variant ----------------------------------------------
$(BUILD)/host/%.o: %.c
	@mkdir -p $(@D)
	$(HOST_CC) $(HOST_CFLAGS) -c $< -o $@

$(BUILD)/host-san/%.o: %.c
	@mkdir -p $(@D)
	$(HOST_CC) $(SAN_CFLAGS) -c $< -o $@

$(BUILD)/m4-soft/%.o: %.c | deps-target
	@mkdir -p $(@D)
	$(M4_CC) $(M4_ARCH) $(M4_SOFT_ABI) $(M4_CFLAGS) -c $< -o $@

$(BUILD)/m4-hard/%.o: %.c | deps-target
	@mkdir -p $(@D)
	$(M4_CC) $(M4_ARCH) $(M4_HARD_ABI) $(M4_CFLAGS) -c $< -o $@

# libtfm_<dir>.a for a variant: $(call lib,variant,dir)
lib = $(BUILD)/$(1)/lib/libtfm_$(call lib_name,$(2)).a
define LIB_RULE
$(call lib,$(1),$(2)): $(patsubst %.c,$(BUILD)/$(1)/%.o,$(call lib_srcs,$(2)))
	@mkdir -p $$(@D)
	rm -f $$@
	$(if $(filter m4-%,$(1)),arm-none-eabi-ar,$(if $(filter host-fast,$(1)),$(FAST_AR),ar)) rcs $$@ $$^
endef
$(foreach d,$(HOST_LIB_DIRS),$(eval $(call LIB_RULE,host,$(d))))
$(foreach d,$(HOST_LIB_DIRS),$(eval $(call LIB_RULE,host-san,$(d))))
$(foreach d,$(M4_LIB_DIRS),$(eval $(call LIB_RULE,m4-soft,$(d))))
$(foreach d,$(M4_LIB_DIRS),$(eval $(call LIB_RULE,m4-hard,$(d))))

# Link order: most dependent first.
HOST_LIB_ORDER := host_sim firmware lut_gen hal can tests/support core
host_libs = $(foreach d,$(HOST_LIB_ORDER),$(call lib,$(1),$(d)))

# ---- host programs -----------------------------------------------------------
define PROGRAM_RULE
$(BUILD)/host/bin/$(patsubst %_main.c,%,$(notdir $(1))): $(BUILD)/host/$(1:.c=.o) $(call host_libs,host)
	@mkdir -p $$(@D)
	$(HOST_CC) -o $$@ $$< $(call host_libs,host) $(HOST_LDLIBS)
endef
# (tirefm_replay and tirefm_bench: the clang thin-LTO rule below)
FAST_PROGRAM_SRCS := host_sim/tirefm_replay_main.c host_sim/tirefm_bench_main.c
$(foreach m,$(filter-out $(FAST_PROGRAM_SRCS),$(main_srcs)),$(eval $(call PROGRAM_RULE,$(m))))

# ---- unit tests (cmocka), host and host-san ------------------------------------
define TEST_RULE
$(BUILD)/$(1)/$(2:.c=): $(BUILD)/$(1)/$(2:.c=.o) $(call host_libs,$(1))
	@mkdir -p $$(@D)
	$(HOST_CC) $(if $(filter host-san,$(1)),-fsanitize=address$(,)undefined) -o $$@ $$< $(call host_libs,$(1)) $(TEST_LDLIBS)
endef
, := ,
$(foreach t,$(UNIT_TEST_SRCS),$(eval $(call TEST_RULE,host,$(t))))
$(foreach t,$(UNIT_TEST_SRCS),$(eval $(call TEST_RULE,host-san,$(t))))

HOST_TESTS := $(patsubst %.c,$(BUILD)/host/%,$(UNIT_TEST_SRCS))
SAN_TESTS  := $(patsubst %.c,$(BUILD)/host-san/%,$(UNIT_TEST_SRCS))

# ---- Cortex-M4 target programs (qemu mps2-an386, semihosting) ------------------
M4_LDSCRIPT := tests/target/m4/mps2_an386.ld
M4_START_SRC := $(wildcard tests/target/m4/*.c)
M4_LDFLAGS = -T $(M4_LDSCRIPT) --specs=rdimon.specs -Wl,--gc-sections -Wl,-Map=$$@.map
define M4_PROGRAM_RULE
$(BUILD)/$(1)/$(2:.c=.elf): $(BUILD)/$(1)/$(2:.c=.o) $(patsubst %.c,$(BUILD)/$(1)/%.o,$(M4_START_SRC)) $(foreach d,$(M4_LIB_DIRS),$(call lib,$(1),$(d))) $(M4_LDSCRIPT)
	@mkdir -p $$(@D)
	$(M4_CC) $(M4_ARCH) $(if $(filter m4-hard,$(1)),$(M4_HARD_ABI),$(M4_SOFT_ABI)) $(M4_LDFLAGS) -o $$@ $$< $(patsubst %.c,$(BUILD)/$(1)/%.o,$(M4_START_SRC)) $(foreach d,firmware can core,$(call lib,$(1),$(d))) -lm
endef
$(foreach v,m4-soft m4-hard,$(foreach s,$(VEC_SRCS),$(eval $(call M4_PROGRAM_RULE,$(v),$(s)))))

define VEC_HOST_RULE
$(BUILD)/host/$(1:.c=): $(BUILD)/host/$(1:.c=.o) $(call host_libs,host)
	@mkdir -p $$(@D)
	$(HOST_CC) -o $$@ $$< $(call host_libs,host) $(HOST_LDLIBS)
endef
$(foreach s,$(VEC_SRCS),$(eval $(call VEC_HOST_RULE,$(s))))

VEC_HOST := $(patsubst %.c,$(BUILD)/host/%,$(VEC_SRCS))
VEC_M4   := $(foreach v,m4-soft m4-hard,$(patsubst %.c,$(BUILD)/$(v)/%.elf,$(VEC_SRCS)))
M4_LIBS  := $(foreach v,m4-soft m4-hard,$(foreach d,$(M4_LIB_DIRS),$(call lib,$(v),$(d))))

# ---- top-level targets ---------------------------------------------------------
.PHONY: all run test test-unit test-san test-target test-integration bench lut check clean \
        deps-build deps-test deps-target deps-vm deps-lut deps-check deps-py
all: deps-build deps-fast $(HOST_PROGRAMS) m4

.PHONY: m4
m4: deps-target $(M4_LIBS) $(VEC_M4)

deps-build: ; @scripts/deps.sh build
deps-test: ; @scripts/deps.sh test
deps-target: ; @scripts/deps.sh target
deps-vm: ; @scripts/deps.sh vm
deps-lut: ; @scripts/deps.sh lut
deps-check: ; @scripts/deps.sh check
deps-py: ; @scripts/deps.sh py

# Build every test binary first (parallel, both cores), then run the phases one
# after another with -k: every phase reports even when an earlier one failed,
# and `make test` fails if any did.
test: deps-test deps-target deps-fast
	@$(MAKE) --no-print-directory -j2 $(HOST_TESTS) $(SAN_TESTS) $(VEC_HOST) $(VEC_M4) $(HOST_PROGRAMS)
	@$(MAKE) --no-print-directory -k test-generated test-unit test-san test-target test-integration

# The files can/dbc2c.py generates from can/tirefm.dbc (codec, receive
# supervision table, Q scales of the firmware, can/SIGNALS.md) are current:
# regenerated into a temporary directory and compared; a stale one fails with
# the difference and the command to run (python3 can/dbc2c.py).
.PHONY: test-generated
test-generated: deps-py
	@python3 can/dbc2c.py --check

test-unit: $(HOST_TESTS)
	@scripts/run_tests.sh host $(HOST_TESTS)

test-san: $(SAN_TESTS)
	@scripts/run_tests.sh host-san $(SAN_TESTS)

# Target tests: vector programs on host + M4 soft/hard under qemu (identical
# stdout), then the symbol-table check of the M4 ECU libraries (no heap, stdio,
# soft-float or 64-bit division helpers), after proving the checker rejects
# known-bad objects (tests/target/symcheck/).
test-target: deps-target $(VEC_HOST) $(VEC_M4) $(M4_LIBS)
	@scripts/run_target_tests.sh $(BUILD) $(VEC_SRCS)
	@scripts/check_target_symbols.sh --self-test $(BUILD)
	@scripts/check_target_symbols.sh $(BUILD)

# Integration tests (sections below add prerequisites and commands).
test-integration:

# ---- integration: dependencies point one way (scripts/check_layers.py) ----
# Every #include of core/ can/ hal/ firmware/ lut_gen/ host_sim/ resolves to its
# own layer or one below (host_sim -> firmware -> can, core; hal beside; lut_gen ->
# core; hal/ only in the host programs of can/ and firmware/), after the
# self-test proves that each kind of planted upward include fails.
.PHONY: test-layers
test-integration: test-layers
test-layers:
	@scripts/check_layers.py --self-test
	@scripts/check_layers.py .

# ---- integration: can/ decode tool (tirefm_decode) on a sample candump log ----
# tests/can/decode_check.sh: golden output, JSON validity, error exit codes and
# cross-checks against Debian's python3-canmatrix (DBC) and python3-can (log).
.PHONY: test-can-decode
test-integration: test-can-decode
test-can-decode: deps-py $(BUILD)/host/bin/tirefm_decode
	@tests/can/decode_check.sh $(BUILD)/host/bin/tirefm_decode

# ---- integration: Vector ASC read directly (tests/hal/asc_check.sh, can-utils log2asc / asc2log) ----
.PHONY: test-asc
test-integration: test-asc
test-asc: deps-py $(BUILD)/host/bin/tirefm_decode
	@tests/hal/asc_check.sh $(BUILD)/host/bin/tirefm_decode

# ---- integration: bounded time / output, numeric options (tests/integration/bounds_check.sh) ----
.PHONY: test-bounds
test-integration: test-bounds
test-bounds: $(BUILD)/host/bin/tirefm_replay $(BUILD)/host/bin/tirefm_ecu $(BUILD)/host/bin/tirefm_decode $(BUILD)/host/tests/soak/soak
	@tests/integration/bounds_check.sh $(BUILD)/host/bin $(BUILD)/host/tests/soak/soak

# ---- integration: log replay (host_sim/tirefm_replay) on the golden logs ----
# tests/integration/replay/replay_check.sh: golden input -> golden outputs bit for
# bit (--expect), anomaly reports, malformed lines, same frames as tirefm_ecu
# --virtual, --model / --combine of both programs (explicit defaults = the golden,
# other choices differ deterministically and agree between the two, usage and
# calibration errors), python-can ASC / BLF round trip. Regenerating the golden:
# tests/integration/replay/README.md.
.PHONY: test-replay
test-integration: test-replay
test-replay: deps-py $(BUILD)/host/bin/tirefm_replay $(BUILD)/host/bin/tirefm_ecu
	@BUILD_DIR=$(BUILD) tests/integration/replay/replay_check.sh $(BUILD)/host/bin

# ---- integration: firmware/ (tirefm_ecu on real SocketCAN vcan, built-in calibration) ----
# test-default-calibration: firmware/tfm_default_calibration.[ch] (committed: lut_gen
#   takes ~15 s CPU) byte-identical to `lut_gen tables` for lut_gen/tires/p205-55r16.tire.
# test-ecu-vm: one VM boot (tests/vm/vm.sh) runs the scenarios of
#   tests/vm/integration_guest.sh (replay, refused frames, flood, link down/up);
#   tests/integration/check_vm.py checks them against an in-process replay.
.PHONY: test-default-calibration test-ecu-vm
test-integration: test-default-calibration test-ecu-vm
test-default-calibration: $(BUILD)/host/bin/lut_gen
	@tests/firmware/default_calibration_check.sh $(BUILD)/host/bin/lut_gen $(BUILD)
test-ecu-vm: deps-vm deps-py $(BUILD)/host/bin/tirefm_ecu $(BUILD)/host/bin/tirefm_decode $(BUILD)/host/bin/tirefm_sim
	@tests/vm/integration.sh $(BUILD)

# ---- XCP: the A2L files, generated from the linked programs (tools/a2l/a2l_gen.py) ----
# build/a2l/tirefm_ecu.a2l: tirefm_ecu on Linux (its XCP address bases, DWARF layout);
# build/a2l/tirefm_m4.a2l: the Cortex-M4 image tests/target/vec_xcp.elf (its own
# addresses). test-a2l: the independent checker tools/a2l/a2l_check.py (self-test first).
A2L_SRCS := tools/a2l/a2l_gen.py can/tirefm.dbc core/tfm_estimator.h core/tfm_tables.h firmware/tfm_app.h \
            firmware/tfm_xcp.h can/tfm_can_rx.h
A2L := $(BUILD)/a2l/tirefm_ecu.a2l $(BUILD)/a2l/tirefm_m4.a2l
$(BUILD)/a2l/tirefm_ecu.a2l: $(BUILD)/host/bin/tirefm_ecu $(A2L_SRCS) | deps-xcp
	@/usr/bin/python3 tools/a2l/a2l_gen.py --target linux --elf $< --out $@
$(BUILD)/a2l/tirefm_m4.a2l: $(BUILD)/m4-soft/tests/target/vec_xcp.elf $(A2L_SRCS) | deps-xcp
	@/usr/bin/python3 tools/a2l/a2l_gen.py --target m4 --elf $< --out $@
.PHONY: a2l test-a2l deps-xcp
deps-xcp: ; @scripts/deps.sh xcp
a2l: $(A2L)
all: a2l
test-integration: test-a2l
test-a2l: $(A2L)
	@/usr/bin/python3 tools/a2l/a2l_check.py --self-test
	@/usr/bin/python3 tools/a2l/a2l_check.py $(A2L)

# test-xcp-vm: a real XCP master (Debian's python3-scapy) against tirefm_ecu --if vcan0
#   in one VM boot (tests/vm/xcp.sh: the guest's python runtime, steady inputs, the
#   session tests/vm/xcp_master.py; host checks tests/integration/check_xcp.py).
.PHONY: test-xcp-vm
test-integration: test-xcp-vm
test-xcp-vm: deps-vm deps-xcp $(A2L) $(BUILD)/host/bin/tirefm_ecu $(BUILD)/host/bin/tirefm_decode $(BUILD)/host/bin/tirefm_eval
	@tests/vm/xcp.sh $(BUILD)

# test-security-vm: authenticated inputs and the recalibration of the running ECU on
#   real vcan in one VM boot (tests/vm/security.sh: tirefm_secoc, lut_gen sign, the
#   guest tests/vm/security_guest.sh; host checks tests/integration/check_security.py).
.PHONY: test-security-vm
test-integration: test-security-vm
test-security-vm: deps-vm deps-py $(BUILD)/host/bin/tirefm_ecu $(BUILD)/host/bin/tirefm_decode $(BUILD)/host/bin/tirefm_secoc $(BUILD)/host/bin/lut_gen
	@tests/vm/security.sh $(BUILD)

# ---- integration: estimator host tool (tirefm_eval) on the synthetic table set ----
# tests/core/tirefm_eval_check.sh: --help, good CSV for every model, line-numbered
# errors (exit 1), file / usage errors (exit 2).
.PHONY: test-tirefm-eval
test-integration: test-tirefm-eval
test-tirefm-eval: deps-py $(BUILD)/host/bin/tirefm_eval
	@tests/core/tirefm_eval_check.sh $(BUILD)

# ---- structure: lut_gen's file dependencies point one way ----
# scripts/include_graph.py: X.c -> Y.c when X.c includes Y.h or calls what Y.o
# defines (nm); lists the graph and fails on a cycle (and on a header include
# cycle), after its self-test has found the cycles it plants in a temp folder.
INCLUDE_GRAPH_OBJS := $(patsubst %.c,$(BUILD)/host/%.o,$(wildcard lut_gen/*.c))
.PHONY: test-include-graph
test-integration: test-include-graph
test-include-graph: $(INCLUDE_GRAPH_OBJS)
	@scripts/include_graph.py --self-test
	@scripts/include_graph.py lut_gen $(BUILD)/host/lut_gen

# ---- the repository stands on its own: no file names a path outside it ----
# (the physics reference comments cite is docs/PHYSICS.md; the [k]/[d] keep the
# pattern from matching this line)
.PHONY: test-repo-paths
test-integration: test-repo-paths
test-repo-paths:
	@if grep -rnIE '/wor[k]/|\.\./share[d]/|share[d]/(PHYSICS|STYLE|seeds)' --exclude-dir=build \
	    --exclude-dir=.git --exclude=.git .; then \
	    echo "repo paths: the lines above name a path outside the repository"; exit 1; \
	else echo "repo paths: no file names a path outside the repository"; fi

# ---- benchmarks: foundation (instruction counts under qemu + host ns/call) ----
# tests/bench/bench_*.c -> host program build/host/tests/bench/bench_* and M4 ELFs
# build/m4-{soft,hard}/tests/bench/bench_*.elf (same rules as the vector programs).
# Instructions are counted by the TCG plugin build/tools/tfm_icount.so
# (tools/qemu_plugin/, driven by tools/m4_icount).
BENCH_SRCS := $(wildcard tests/bench/bench_*.c)
$(foreach v,m4-soft m4-hard,$(foreach s,$(BENCH_SRCS),$(eval $(call M4_PROGRAM_RULE,$(v),$(s)))))
$(foreach s,$(BENCH_SRCS),$(eval $(call VEC_HOST_RULE,$(s))))
ICOUNT_PLUGIN := $(BUILD)/tools/tfm_icount.so
$(ICOUNT_PLUGIN): tools/qemu_plugin/tfm_icount.c tools/qemu_plugin/tfm_qemu_plugin_v1.h
	@mkdir -p $(@D)
	$(HOST_CC) -std=gnu11 -O2 -g -Wall -Wextra -Wshadow -Werror -fPIC -shared \
	    -fvisibility=hidden -Itools/qemu_plugin -o $@ $<
BENCH_FOUNDATION := $(BUILD)/host/tests/bench/bench_interp \
    $(BUILD)/m4-soft/tests/bench/bench_interp.elf $(BUILD)/m4-hard/tests/bench/bench_interp.elf
.PHONY: bench-foundation
bench-foundation: deps-target $(ICOUNT_PLUGIN) $(BENCH_FOUNDATION)
	@tools/qemu_plugin/selftest.sh $(BUILD)
	@scripts/bench_foundation.sh $(BUILD)

bench: all bench-foundation

# ---- benchmarks: core estimator (tests/bench/bench_core.c + bench_core.sh) ----
# make bench-core: instructions per 4-wheel tfm_est_step on Cortex-M4 (soft and
# hard float, min/max over the test-vector inputs, per model), the double
# reference on the same inputs, stack / state / flash bytes, host ns per step
# -> build/bench/core.json and a table on stdout.
BENCH_CORE := $(BUILD)/host/tests/bench/bench_core \
    $(BUILD)/m4-soft/tests/bench/bench_core.elf $(BUILD)/m4-hard/tests/bench/bench_core.elf
.PHONY: bench-core
bench-core: deps-target $(ICOUNT_PLUGIN) $(BENCH_CORE)
	@tests/bench/bench_core.sh $(BUILD)
bench: bench-core

# ---- benchmarks: vehicle-state estimators (tests/bench/bench_vse.c + bench_vse.sh) ----
# make bench-vse: instructions per tfm_vse_step on Cortex-M4 (soft and hard
# float, min / max over the scripted inputs and per slot of the schedule, each
# slot's min = max), per part of the step, static stack (goal 256 B), state
# bytes, host ns -> build/bench/vse.json and a table.
BENCH_VSE := $(BUILD)/host/tests/bench/bench_vse \
    $(BUILD)/m4-soft/tests/bench/bench_vse.elf $(BUILD)/m4-hard/tests/bench/bench_vse.elf
.PHONY: bench-vse
bench-vse: deps-target $(ICOUNT_PLUGIN) $(BENCH_VSE)
	@tests/bench/bench_vse.sh $(BUILD)
bench: bench-vse

lut: deps-lut

# ---- lut_gen: table sets of the shipped tires (make lut) and its benchmark ----
# make lut: lut_gen/tires/NAME.tire and NAME.tir (Magic Formula) -> build/lut/NAME/
# (NAME.blob, tfm_default_calibration.c/.h, csv/, plots/ with gnuplot PNGs,
# report.json); fails if a tire cannot be generated or a table misses its
# interpolation tolerance.
# make bench-lut: build/bench/lut_gen.json (full table set, goal <= 60 s CPU;
# one ring footprint solve; 100-point ring curves braking and driving; the
# table set of the Magic Formula file LUT_BENCH_TIR, goal <= 10 s CPU).
LUT_TIRES := $(wildcard lut_gen/tires/*.tire lut_gen/tires/*.tir)
LUT_BENCH_TIRE ?= lut_gen/tires/jr78-15.tire
LUT_BENCH_TIR ?= lut_gen/tires/tno-205-60r15-mf61.tir
.PHONY: bench-lut
lut: $(BUILD)/host/bin/lut_gen
	@set -e; for t in $(LUT_TIRES); do n=$$(basename $$(basename $$t .tire) .tir); \
	    echo "lut: $$t -> $(BUILD)/lut/$$n"; \
	    $(BUILD)/host/bin/lut_gen tables --tire $$t --out $(BUILD)/lut/$$n --quiet; done
bench-lut: $(BUILD)/host/bin/lut_gen
	@mkdir -p $(BUILD)/bench
	@$(BUILD)/host/bin/lut_gen bench --tire $(LUT_BENCH_TIRE) \
	    --ring-tire lut_gen/tires/jr78-15.tire --mf-tire $(LUT_BENCH_TIR) --out $(BUILD)/bench/lut_gen.json
bench: bench-lut
# test-lut-cli (integration): tests/lut_gen/cli_check.sh - --help of every
# subcommand, JSON fields, exit codes, file:line:key errors.
.PHONY: test-lut-cli
test-integration: test-lut-cli
test-lut-cli: deps-py $(BUILD)/host/bin/lut_gen
	@tests/lut_gen/cli_check.sh $(BUILD)/host/bin/lut_gen
# test-sim-cli (integration): tests/host_sim/sim_cli_check.sh - tirefm_sim's
# --brake-gain-error, --exact, --tone-teeth (range, summary.json sensors, the
# default unchanged, the truth-fed run untouched).
.PHONY: test-sim-cli
test-integration: test-sim-cli
test-sim-cli: deps-py $(BUILD)/host/bin/tirefm_sim
	@tests/host_sim/sim_cli_check.sh $(BUILD)/host/bin/tirefm_sim

# ---- benchmarks: host timing and log replay (host_sim/tirefm_bench_main.c) ----
# make bench-host: per-step time of the ECU logic (tfm_app_receive + tfm_app_cycle,
# 10^6 steps: min/p50/p99/max ns), 1 kHz loop wake-up latency for 10 s each
# (SCHED_FIFO when permitted + clock_nanosleep TIMER_ABSTIME, SCHED_OTHER, plain
# relative nanosleep; overruns), replay throughput on a one-hour 1 kHz log
# generated into build/bench/ (deleted afterwards), and the Cortex-M4 figures of
# build/bench/core.json when bench-core has run -> build/bench/bench.json + table.
# First tests/bench/bench_app.sh: instructions per ECU cycle (tfm_app_receive +
# tfm_app_cycle) on Cortex-M4 soft / hard float -> build/bench/app.json (included).
# Replay speed (issue 6, host only; the Cortex-M4 build is unchanged): the two
# programs that replay logs, tirefm_replay and tirefm_bench, are built by clang
# with thin LTO from their own objects (build/host-fast/, the same sources and
# warnings as build/host/), which inlines the estimator's calls across files and
# schedules its fixed-point code better than GCC's LTO: 933 -> 1,030x median
# on this machine, the same outputs bit for bit (the replay golden of
# tests/integration/replay/ is checked with this binary).  Every other host
# program and test stays GCC; make fuzz uses the same clang.
FAST_CC ?= clang
FAST_AR ?= llvm-ar
FAST_CFLAGS := $(WARN) -O2 -g -flto=thin $(DEPFLAGS) $(INCLUDES) -D_POSIX_C_SOURCE=200809L
FAST_LDFLAGS := -O2 -flto=thin -fuse-ld=lld
$(BUILD)/host-fast/%.o: %.c | deps-fast
	@mkdir -p $(@D)
	$(FAST_CC) $(FAST_CFLAGS) -c $< -o $@
$(foreach d,$(HOST_LIB_DIRS),$(eval $(call LIB_RULE,host-fast,$(d))))
define FAST_PROGRAM_RULE
$(BUILD)/host/bin/$(patsubst %_main.c,%,$(notdir $(1))): $(BUILD)/host-fast/$(1:.c=.o) $(call host_libs,host-fast)
	@mkdir -p $$(@D)
	$(FAST_CC) $(FAST_LDFLAGS) -o $$@ $$< $(call host_libs,host-fast) $(HOST_LDLIBS)
endef
$(foreach m,$(FAST_PROGRAM_SRCS),$(eval $(call FAST_PROGRAM_RULE,$(m))))
deps-fast: ; @scripts/deps.sh fast
.PHONY: deps-fast
BENCH_APP := $(BUILD)/host/tests/bench/bench_app \
    $(BUILD)/m4-soft/tests/bench/bench_app.elf $(BUILD)/m4-hard/tests/bench/bench_app.elf
.PHONY: bench-host
bench-host: deps-target $(ICOUNT_PLUGIN) $(BENCH_APP) $(BUILD)/host/bin/tirefm_bench
	@tests/bench/bench_app.sh $(BUILD)
	@$(BUILD)/host/bin/tirefm_bench --json $(BUILD)/bench/bench.json \
	    --replay-log $(BUILD)/bench/replay_1h.log --core-json $(BUILD)/bench/core.json \
	    --app-json $(BUILD)/bench/app.json
bench: bench-host

# ---- benchmarks: CAN codec (tests/bench/bench_can.c + bench_can.sh) ----------
# make bench-can: Cortex-M4 instructions per tfm_can_signal_get / _put (every DBC
# signal) and per generated tfm_can_<msg>_unpack / _pack (every message), soft and
# hard float, the count checked constant per signal -> build/bench/can.json + table.
BENCH_CAN := $(BUILD)/host/tests/bench/bench_can \
    $(BUILD)/m4-soft/tests/bench/bench_can.elf $(BUILD)/m4-hard/tests/bench/bench_can.elf
.PHONY: bench-can
bench-can: deps-target $(ICOUNT_PLUGIN) $(BENCH_CAN)
	@tests/bench/bench_can.sh $(BUILD)
bench: bench-can

# ---- benchmarks: XCP slave (tests/bench/bench_xcp.c + bench_xcp.sh) ----------
# make bench-xcp: Cortex-M4 instructions per XCP command, per DAQ ODT entry, per
# page-switch cycle and the worst 1 ms cycle with DAQ running -> build/bench/xcp.json.
BENCH_XCP := $(BUILD)/host/tests/bench/bench_xcp \
    $(BUILD)/m4-soft/tests/bench/bench_xcp.elf $(BUILD)/m4-hard/tests/bench/bench_xcp.elf
.PHONY: bench-xcp
bench-xcp: deps-target $(ICOUNT_PLUGIN) $(BENCH_XCP)
	@tests/bench/bench_xcp.sh $(BUILD)
bench: bench-xcp

# ---- benchmarks: security (tests/bench/bench_secoc.c + bench_secoc.sh) ----------
# make bench-secoc: Cortex-M4 instructions per verified SecOC frame, per CMAC, per
# AES block and per step of the signed-calibration check; the worst SecOC cycle
# against the 1 ms budget -> build/bench/secoc.json.
BENCH_SECOC := $(BUILD)/host/tests/bench/bench_secoc \
    $(BUILD)/m4-soft/tests/bench/bench_secoc.elf $(BUILD)/m4-hard/tests/bench/bench_secoc.elf
.PHONY: bench-secoc
bench-secoc: deps-target $(ICOUNT_PLUGIN) $(BENCH_SECOC)
	@tests/bench/bench_secoc.sh $(BUILD)
bench: bench-secoc

# ---- benchmarks: the signature check's peer (tests/bench/bench_sig_peer.sh) ----
# make bench-sig-peer: a well-kept portable verifier on the Cortex-M4 beside the
# ECU's own stepped Ed25519 (bench-secoc in the same run): Mbed TLS 2.28.3 from
# Debian's source archive (orig tarball, SHA-256 pinned), ECDSA P-256 with
# restartable ECC -> build/bench/sig_peer.json (its largest uninterruptible step
# against the 1 ms budget: why the ECU keeps its own verifier, docs/SECURITY.md).
.PHONY: bench-sig-peer
bench-sig-peer: deps-target deps-build $(ICOUNT_PLUGIN) bench-secoc
	@tests/bench/bench_sig_peer.sh $(BUILD)
bench: bench-sig-peer

# ---- benchmarks: closed loop (host_sim/tirefm_sim on every scenario) ----
# make bench-sim: tirefm_sim on host_sim/scenarios/*.scn with the default
# estimator (dugoff + ellipse) and with --combine native, --model gim, --model
# table -> build/bench/sim_<config>.json (tirefm_sim's summary.json: stop
# distances, slips, estimator RMS error per wheel against the truth tire).
BENCH_SIM_CONFIGS := "dugoff:" "dugoff_native:--combine native --no-reference" \
                     "gim:--model gim --no-reference" "table:--model table --no-reference"
.PHONY: bench-sim
bench-sim: $(BUILD)/host/bin/tirefm_sim
	@set -e; for c in $(BENCH_SIM_CONFIGS); do n=$${c%%:*}; o=$${c#*:}; \
	    echo "bench-sim: $$n ($${o:-defaults})"; \
	    $(BUILD)/host/bin/tirefm_sim --no-plots --out $(BUILD)/bench/sim/$$n $$o host_sim/scenarios/*.scn; \
	    cp $(BUILD)/bench/sim/$$n/summary.json $(BUILD)/bench/sim_$$n.json; done
bench: bench-sim

# ---- docs/PERFORMANCE.md: generated from the benchmark JSON (scripts/perf_doc.py) ----
# The last step of make bench: build/bench/*.json -> docs/bench/ (the committed
# source of the document) -> docs/PERFORMANCE.md.  make perf-doc regenerates it
# from docs/bench/; make test (test-perf-doc) checks the committed document is
# what the generator makes of the committed JSON (no benchmark runs in make test).
.PHONY: perf-doc test-perf-doc
bench:
	@mkdir -p docs/bench
	@cp $(BUILD)/bench/*.json docs/bench/
	@scripts/perf_doc.py docs/bench docs/PERFORMANCE.md
perf-doc:
	@scripts/perf_doc.py docs/bench docs/PERFORMANCE.md
test-integration: test-perf-doc
test-perf-doc:
	@scripts/perf_doc.py --check docs/bench docs/PERFORMANCE.md

# Static analysis of core/: cppcheck with 32-bit type sizes (the ECU), then
# clang-tidy (.clang-tidy at the top: checks and the reasons for disabled ones)
# twice: as host C and as Cortex-M4 C (32-bit size_t, newlib headers).
# Findings are errors; suppress a false positive inline with a reason
# (cppcheck-suppress ID / NOLINT(check)).
M4_TIDY_FLAGS := --target=arm-none-eabi -mcpu=cortex-m4 -mthumb -mfloat-abi=soft \
                 -DTFM_TARGET_M4=1 -isystem /usr/lib/arm-none-eabi/include
check: deps-check deps-target
	@rc=0; \
	scripts/check_core_rules.sh core || rc=1; \
	echo "check: cppcheck core/"; \
	cppcheck -q --std=c11 --platform=unix32 --enable=warning,style,performance,portability \
	    --error-exitcode=1 --inline-suppr --suppress=missingIncludeSystem -Icore core || rc=1; \
	echo "check: clang-tidy core/ (host)"; \
	clang-tidy --quiet $(wildcard core/*.c) -- -std=c11 -Icore 2>&1 | grep -v 'warnings generated' ; \
	[ "$${PIPESTATUS[0]}" -eq 0 ] || rc=1; \
	echo "check: clang-tidy core/ (cortex-m4)"; \
	clang-tidy --quiet $(wildcard core/*.c) -- -std=c11 -Icore $(M4_TIDY_FLAGS) 2>&1 | grep -v 'warnings generated' ; \
	[ "$${PIPESTATUS[0]}" -eq 0 ] || rc=1; \
	echo "check: MISRA C:2012 (cppcheck misra addon; gate core/ can/, misra/deviations.txt)"; \
	scripts/misra.sh --self-test || rc=1; \
	scripts/misra.sh core can hal firmware || rc=1; \
	if [ $$rc -eq 0 ]; then echo "check: clean ($(words $(wildcard core/*.c core/*.h)) files of core/)"; \
	else echo "check: FINDINGS above"; fi; exit $$rc

# ---- reliability: MISRA (in make check), stack bound and coverage (make test), mutation ----
# scripts/misra.sh: cppcheck's misra addon on core/ can/ hal/ firmware/; findings in
# core/ and can/ not listed in misra/deviations.txt fail (hal/, firmware/ report);
# --self-test first proves the checker reports the known violations of tests/misra/.
# test-stack: worst-case stack of the 1 kHz path (roots tfm_est_step, tfm_app_cycle)
# from -fstack-usage (.su of build/m4-soft) + the objdump call graph of the linked
# M4 firmware vector ELF, bound 512 bytes; recursion or an unresolved indirect call
# fails (--self-test first proves it on tests/stack/stack_selftest.c). STACK_WAIVE
# lists roots measured over the bound (open items, README): they pass up to the
# written figure, never above it. Then the estimator's goal (issue 4):
# tfm_est_step <= 256 bytes over every path, i.e. in every configuration (each
# model, velocity source, relaxation on or off). Then the whole M4 cycle, the
# cycle runner (firmware/tfm_runner.h) with the vector program's bus (the
# loopback driver) and clock (SysTick) resolving its indirect calls (the XCP
# slave's cycle included), and the XCP slave's background work (bound 768 B).
# make coverage / test-coverage: build/host-cov/ (-O0 --coverage; TFM_TEST_SANITIZED
# shrinks the long random loops as in host-san), tests/core + tests/can, gcovr on
# core/ and can/ -> build/coverage/; the gate (100 % lines, 95 % branches) covers
# COV_GATE_FILES (the files that reach it; the others are reported).
# make mutation: scripts/mutate_supervision.py (operator/boundary mutants of the
# receive supervision of can/tfm_can_rx.c and of the E2E Profile 11 check of
# can/tfm_can_e2e.c in a temp copy, tests/can/test_tfm_can_rx*.c, test_tfm_can_e2e.c).
.PHONY: deps-cov test-reliability test-stack test-coverage coverage mutation
deps-cov: ; @scripts/deps.sh cov
test-integration: test-reliability
test-reliability: test-stack test-coverage

STACK_ELF   := $(BUILD)/m4-soft/tests/target/vec_firmware.elf
STACK_BOUND := 512
STACK_BOUND_EST := 256
# STACK_WAIVE: roots measured over their bound (open items, README Known limits),
# as ROOT=BYTES; none today. The SecOC receive path (tfm_app_receive ->
# tfm_can_secoc_receive -> tfm_cmac -> the bitsliced AES) and the signed-calibration
# check (tfm_cal_check_step -> tfm_ed25519_verify_step / SHA-512) keep their scratch
# in caller-owned state (tfm_can_secoc_t, tfm_ed25519_verify_t, tfm_sha512_t,
# tfm_cal_check_t); tfm_est_calibrate parses into the standby table set; the
# estimators' slice of a page switch (tfm_app_background -> tfm_vse_init ->
# tfm_vse_mu_parse) builds its grids out of line (grid_peaks, grid_curves).
STACK_WAIVE :=
# the XCP page switch's background work (tfm_xcp_background: the page check, the
# tables' parse, the estimators' grids), after the cycle, outside its bound
STACK_XCP_ELF := $(BUILD)/m4-soft/tests/target/vec_xcp.elf
STACK_BOUND_XCP_BG := 768
# the same root without the estimators' slice: the page check (signature, hash,
# ranges) and tfm_est_calibrate alone, its own figure in stack_xcp_signature.json
STACK_XCP_SIG := --not-called tfm_app_background
test-stack: deps-target $(STACK_ELF) $(STACK_XCP_ELF) $(M4_LIBS)
	@scripts/stack_bound.py --self-test
	@scripts/stack_bound.py --elf $(STACK_ELF) --bound $(STACK_BOUND) \
	    $(foreach d,$(M4_LIB_DIRS),--su-dir $(BUILD)/m4-soft/$(d)) \
	    $(addprefix --waive ,$(STACK_WAIVE)) --json $(BUILD)/stack/stack.json
	@scripts/stack_bound.py --elf $(STACK_ELF) --bound $(STACK_BOUND_EST) \
	    $(foreach d,$(M4_LIB_DIRS),--su-dir $(BUILD)/m4-soft/$(d)) --root tfm_est_step \
	    --json $(BUILD)/stack/stack_est.json
	@scripts/stack_bound.py --elf $(STACK_ELF) --bound $(STACK_BOUND) \
	    $(foreach d,$(M4_LIB_DIRS) tests/target,--su-dir $(BUILD)/m4-soft/$(d)) --root tfm_runner_cycle \
	    --allow-indirect tfm_runner_cycle=port_peek,port_take,port_emit,systick_wait \
	    $(addprefix --waive ,$(STACK_WAIVE)) --json $(BUILD)/stack/stack_runner.json
	@scripts/stack_bound.py --elf $(STACK_XCP_ELF) --bound $(STACK_BOUND_XCP_BG) \
	    $(foreach d,$(M4_LIB_DIRS),--su-dir $(BUILD)/m4-soft/$(d)) --root tfm_xcp_background \
	    $(addprefix --waive ,$(STACK_WAIVE)) --json $(BUILD)/stack/stack_xcp_background.json
	@scripts/stack_bound.py --elf $(STACK_XCP_ELF) --bound $(STACK_BOUND_XCP_BG) \
	    $(foreach d,$(M4_LIB_DIRS),--su-dir $(BUILD)/m4-soft/$(d)) --root tfm_xcp_background \
	    $(STACK_XCP_SIG) --json $(BUILD)/stack/stack_xcp_signature.json

COV_CFLAGS := $(WARN) -O0 -g --coverage $(DEPFLAGS) $(INCLUDES) \
              -D_POSIX_C_SOURCE=200809L -DTFM_TEST_SANITIZED=1
$(BUILD)/host-cov/%.o: %.c
	@mkdir -p $(@D)
	$(HOST_CC) $(COV_CFLAGS) -c $< -o $@
$(foreach d,core can,$(eval $(call LIB_RULE,host-cov,$(d))))
cov_libs := $(foreach d,$(HOST_LIB_ORDER),$(if $(filter core can,$(d)),$(call lib,host-cov,$(d)),$(call lib,host,$(d))))
COV_TEST_SRCS := $(wildcard tests/core/test_*.c tests/can/test_*.c)
COV_TESTS := $(patsubst %.c,$(BUILD)/host-cov/%,$(COV_TEST_SRCS))
define COV_TEST_RULE
$(BUILD)/host-cov/$(1:.c=): $(BUILD)/host-cov/$(1:.c=.o) $(cov_libs)
	@mkdir -p $$(@D)
	$(HOST_CC) --coverage -o $$@ $$< $(cov_libs) $(TEST_LDLIBS)
endef
$(foreach t,$(COV_TEST_SRCS),$(eval $(call COV_TEST_RULE,$(t))))
COV_GATE_FILES := core/tfm_crc32.c core/tfm_fixp.c core/tfm_interp.c core/tfm_blob.c can/tfm_can_e2e.c \
    can/tfm_can_codec.c can/tfm_can_msgs.c can/tfm_can_rx.c \
    core/tfm_estimator_curve.c \
    core/tfm_estimator_dugoff.c core/tfm_estimator_ellipse.c core/tfm_estimator_gim.c \
    core/tfm_estimator_slip.c core/tfm_estimator.c core/tfm_estimator_tables.c \
    core/tfm_estimator_priv.h core/tfm_estimator_sums.h core/tfm_interp_prelookup.h
coverage: deps-test deps-cov $(COV_TESTS)
	@scripts/coverage.sh $(BUILD) $(COV_TESTS)
test-coverage: deps-test deps-cov $(COV_TESTS)
	@COV_GATE_FILES="$(COV_GATE_FILES)" scripts/coverage.sh --gate $(BUILD) $(COV_TESTS)

mutation: deps-test $(call host_libs,host-san)
	@scripts/mutate_supervision.py --build $(BUILD)

# ---- reliability: fuzzing (tests/fuzz/) and the fault-injection soak (tests/soak/) ----
# make fuzz: scripts/fuzz.sh builds every target tests/fuzz/fuzz_*.c with clang
#   -fsanitize=fuzzer,address,undefined (build/fuzz/) and runs each for FUZZ_RUNS
#   executions; prints executions and crashes per target (fails on any).
# test-fuzz-replay (make test): the committed corpora tests/fuzz/corpus/<target>/
#   replayed once each by build/host-san/tests/fuzz/<target> (gcc + ASan/UBSan/LSan,
#   driver tests/fuzz/replay_main.c); regression only.
# make soak: build/host/tests/soak/soak --twice (3.6 M steps = 1 h at 1 kHz with
#   random faults, run twice: same digest). In make test the soak runs as the cmocka
#   test tests/soak/test_soak.c (host: full length twice; host-san: 360 k steps).
.PHONY: fuzz test-fuzz-replay soak
FUZZ_RUNS ?= 1000000
FUZZ_SRCS := $(wildcard tests/fuzz/fuzz_*.c)
FUZZ_REPLAY := $(patsubst %.c,$(BUILD)/host-san/%,$(FUZZ_SRCS))
$(FUZZ_REPLAY): $(BUILD)/host-san/%: $(BUILD)/host-san/%.o $(BUILD)/host-san/tests/fuzz/replay_main.o $(call host_libs,host-san)
	@mkdir -p $(@D)
	$(HOST_CC) -fsanitize=address,undefined -o $@ $< $(BUILD)/host-san/tests/fuzz/replay_main.o $(call host_libs,host-san) $(HOST_LDLIBS)
test-integration: test-fuzz-replay
test-fuzz-replay: $(FUZZ_REPLAY)
	@p=0; f=0; for t in $(FUZZ_REPLAY); do \
	    if $$t tests/fuzz/corpus/$$(basename $$t); then p=$$((p + 1)); else f=$$((f + 1)); fi; done; \
	echo "fuzz corpus replay: $$p passed, $$f failed"; [ $$f -eq 0 ]
fuzz:
	@scripts/fuzz.sh $(FUZZ_RUNS)
$(eval $(call VEC_HOST_RULE,tests/soak/soak.c))
soak: $(BUILD)/host/tests/soak/soak
	@$(BUILD)/host/tests/soak/soak --twice

# ---- the main job: closed-loop ABS braking on dry, wet and ice (host_sim) ----
# The truth tire is the Magic Formula of a published .tir (RUN_TIR: the TNO
# 205/60R15 MF 6.1 example set), a model family the ECU's tables are not
# sampled from by default. Two runs:
#   (a) ECU tables generated from that .tir (lut_gen tables, build/lut/<id>/):
#       build/run/
#   (b) ECU tables from lut_gen's physical model of a 205-section tire
#       (lut_gen/tires/p205-55r16.tire = the built-in calibration):
#       build/run/physical-tables/
# summary.json of each says which truth and which tables ("truth", "tables").
RUN_SCENARIOS := host_sim/scenarios/dry_braking.scn host_sim/scenarios/wet_braking.scn \
                 host_sim/scenarios/ice_braking.scn
RUN_TIR := lut_gen/tires/tno-205-60r15-mf61.tir
RUN_TIR_ID := $(basename $(notdir $(RUN_TIR)))
RUN_TIR_BLOB := $(BUILD)/lut/$(RUN_TIR_ID)/$(RUN_TIR_ID).blob
$(RUN_TIR_BLOB): $(RUN_TIR) $(BUILD)/host/bin/lut_gen
	@echo "run: ECU tables from $(RUN_TIR) -> $(@D)"
	@$(BUILD)/host/bin/lut_gen tables --tire $(RUN_TIR) --out $(@D) --quiet --no-plots > /dev/null
run: all deps-lut $(RUN_TIR_BLOB)
	@echo "== (a) truth: Magic Formula $(RUN_TIR); ECU tables from the same .tir"
	@$(BUILD)/host/bin/tirefm_sim --out $(BUILD)/run --plant-tire $(RUN_TIR) --tables $(RUN_TIR_BLOB) \
	    --compare-models $(RUN_SCENARIOS)
	@echo
	@echo "== (b) truth: the same Magic Formula; ECU tables from lut_gen's physical model of a 205 tire (built-in p205-55r16)"
	@$(BUILD)/host/bin/tirefm_sim --out $(BUILD)/run/physical-tables --plant-tire $(RUN_TIR) $(RUN_SCENARIOS) | sed -n '1,7p'
	@echo "plots: $(BUILD)/run/*.png   traces: $(BUILD)/run/*.csv   summary: $(BUILD)/run/summary.json"
	@echo "       (b): $(BUILD)/run/physical-tables/"
	@echo "more scenarios: $(BUILD)/host/bin/tirefm_sim --out $(BUILD)/run --plant-tire $(RUN_TIR) --tables $(RUN_TIR_BLOB) host_sim/scenarios/*.scn"
	@echo "the brush-model truth of before: $(BUILD)/host/bin/tirefm_sim --out $(BUILD)/run/brush $(RUN_SCENARIOS)"

# make bench-sim-mf: every scenario against the Magic Formula truth of RUN_TIR,
# ECU tables (a) from the same .tir, (b) the built-in calibration, and (a) with
# the truth on the bus (--mode truth-fed: the force estimate alone), the last
# also with the table-curve model (--model table: the .tir's own curves instead
# of Dugoff's shape) -> build/bench/mfsim_tir.json, mfsim_physical.json,
# mfsim_tir_truth_fed.json, mfsim_tir_truth_fed_table.json (tirefm_sim's
# summary.json).
.PHONY: bench-sim-mf
bench-sim-mf: $(BUILD)/host/bin/tirefm_sim $(RUN_TIR_BLOB)
	@mkdir -p $(BUILD)/bench
	@echo "bench-sim-mf: truth $(RUN_TIR), tables (a) $(RUN_TIR_BLOB), (b) built-in"
	@$(BUILD)/host/bin/tirefm_sim --no-plots --out $(BUILD)/bench/sim/mf_tir --plant-tire $(RUN_TIR) \
	    --tables $(RUN_TIR_BLOB) host_sim/scenarios/*.scn > /dev/null
	@cp $(BUILD)/bench/sim/mf_tir/summary.json $(BUILD)/bench/mfsim_tir.json
	@$(BUILD)/host/bin/tirefm_sim --no-plots --out $(BUILD)/bench/sim/mf_physical --plant-tire $(RUN_TIR) \
	    host_sim/scenarios/*.scn > /dev/null
	@cp $(BUILD)/bench/sim/mf_physical/summary.json $(BUILD)/bench/mfsim_physical.json
	@$(BUILD)/host/bin/tirefm_sim --no-plots --mode truth-fed --out $(BUILD)/bench/sim/mf_tir_truth_fed \
	    --plant-tire $(RUN_TIR) --tables $(RUN_TIR_BLOB) host_sim/scenarios/*.scn > /dev/null
	@cp $(BUILD)/bench/sim/mf_tir_truth_fed/summary.json $(BUILD)/bench/mfsim_tir_truth_fed.json
	@$(BUILD)/host/bin/tirefm_sim --no-plots --mode truth-fed --model table --out $(BUILD)/bench/sim/mf_tir_truth_fed_table \
	    --plant-tire $(RUN_TIR) --tables $(RUN_TIR_BLOB) host_sim/scenarios/*.scn > /dev/null
	@cp $(BUILD)/bench/sim/mf_tir_truth_fed_table/summary.json $(BUILD)/bench/mfsim_tir_truth_fed_table.json
bench: bench-sim-mf

clean:
	rm -rf $(BUILD)

-include $(shell find $(BUILD) -path $(BUILD)/third_party -prune -o -type f -name '*.d' -print 2>/dev/null)
