# tools/bench/bench.mk - `make bench` (docs/benchmarks.md).  Included by the
# top Makefile after port/baremetal/firmware.mk, whose compiler and flags
# it uses for the Cortex-M4F programs.
#
#   make bench   models, host runs, QEMU instruction counts; writes
#                $(BUILD)/bench/results.csv and docs/benchmarks.md

BENCH_DIR := $(BUILD)/bench
BENCH_HOST := $(BENCH_DIR)/bench_host

BENCH_SHARED := tools/bench/bench_classes.c tools/bench/bench_proof.c
BENCH_SHARED_H := tools/bench/bench_classes.h tools/bench/bench_proof.h

$(BENCH_HOST): tools/bench/bench_host.c tools/bench/dmm_baseline.c \
               tools/bench/dmm_baseline.h $(BENCH_SHARED) $(BENCH_SHARED_H) $(HOST_LIBS)
	@mkdir -p $(dir $@)
	@$(if $(V),,echo "  LD      $@")
	$(Q)$(CC) $(CPPFLAGS) -Itools/bench $(HOST_CFLAGS) tools/bench/bench_host.c \
	    tools/bench/dmm_baseline.c $(BENCH_SHARED) $(HOST_LIBS) $(LDLIBS) -o $@

# A measurement of hostile muscle-tendon lengths (tools/bench/hostile.sh,
# docs/robustness.md); built by make bench and test-bins, run by hand.
BENCH_HOSTILE := $(BENCH_DIR)/hostile
$(BENCH_HOSTILE): tools/bench/hostile.c tools/bench/hostile_classes.c \
                  tools/bench/hostile_classes.h $(HOST_LIBS)
	@mkdir -p $(dir $@)
	@$(if $(V),,echo "  LD      $@")
	$(Q)$(CC) $(CPPFLAGS) $(HOST_CFLAGS) tools/bench/hostile.c tools/bench/hostile_classes.c \
	    $(HOST_LIBS) $(LDLIBS) -o $@

.PHONY: bench
bench: deps $(BENCH_HOST) $(BENCH_HOSTILE) $(BUILD)/dmm-mkmuscle $(BUILD)/dmmgen \
       $(FW_LIBCORE) $(FW_DIR)/obj/port/baremetal/dmm_tick.o \
       $(FW_DIR)/obj/port/baremetal/cm4/startup.o $(FW_DIR)/obj/port/common/dmm_csv.o \
       $(BUILD)/ankle
	@FW_CC="$(FW_CC)" FW_CFLAGS="$(FW_CFLAGS)" FW_OPT="$(FW_OPT)" FW_CPPFLAGS="$(FW_CPPFLAGS)" \
	    FW_ARCH="$(FW_ARCH)" FW_LD_SCRIPT="$(FW_LD_SCRIPT)" \
	    tools/bench/bench.sh $(BUILD)

# tests/cli/test_bench.sh runs bench_host on small models in make check.
test-bins: $(BENCH_HOST) $(BENCH_HOSTILE)

# dmmgen proves the schedule it chooses with the benchmark's classes on
# the host (tools/dmmgen.c, tools/bench/bench_proof.h).
$(BUILD)/dmmgen: $(BUILD)/obj/tools/dmmgen.o $(BUILD)/obj/tools/bench/bench_classes.o \
                 $(BUILD)/obj/tools/bench/bench_proof.o $(HOST_LIBS)
	@$(if $(V),,echo "  LD      $@")
	$(Q)$(CC) $(CFLAGS) $^ $(LDLIBS) -o $@
