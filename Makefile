# DMM - dynamic muscle model.  `make` builds the CLI with gcc and make alone;
# `make demo` runs the shipped example; `make check` installs what the tests
# need (Debian packages, as root) and runs every suite.
#
# Layout of the build: $(BUILD)/obj/<dir>/<file>.o, $(BUILD)/lib*.a,
# $(BUILD)/dmm, $(BUILD)/tests/<suite>.  Another configuration (the
# sanitizers) builds into its own $(BUILD) with `make BUILD=... SAN=1`.

BUILD ?= build
# `make V=1` shows the commands.
V ?=
Q := $(if $(V),,@)
# gcc unless the caller names a compiler (make's own default, cc, counts as
# not naming one); `make CC=clang` works.
ifeq ($(origin CC),default)
CC := gcc
endif

# The warning set of the core (SPEC: -Wall -Wextra -Wdouble-promotion
# -Wconversion -Wshadow -ffp-contract=off, and -Werror in CI).
WARN := -std=c99 -Wall -Wextra -Wdouble-promotion -Wconversion -Wshadow \
        -Wundef -Wstrict-prototypes -Wmissing-prototypes -Wcast-qual \
        -ffp-contract=off
WERROR ?= -Werror
OPT ?= -O2 -g
SAN ?=
SANITIZE := -fsanitize=address,undefined,float-divide-by-zero,float-cast-overflow \
            -fno-sanitize-recover=all -fno-omit-frame-pointer
SANFLAGS := $(if $(SAN),$(SANITIZE))

CFLAGS := $(OPT) $(WARN) $(WERROR) $(SANFLAGS)
# Host tools and tests may use POSIX (directories, rename, isatty), with
# 64-bit file offsets and inode numbers on 32-bit hosts too (without them
# readdir fails with EOVERFLOW on a file system with 64-bit inodes).
# snprintf truncates long paths safely; the host code does not need the warning.
HOST_CFLAGS := $(CFLAGS) -D_POSIX_C_SOURCE=200809L -D_FILE_OFFSET_BITS=64 \
               -Wno-format-truncation
LDLIBS := -lm

# The layers, each a library with its own include path, so that the
# compiler refuses a file that includes a header of a layer above it
# (docs/layout.md):
#   core/          the runtime (libdmm.a): include/ and core/ only
#   core/builder/  a model from a description (libdmmbuild.a)
#   port/baremetal/dmm_tick.c, port/common/  the tick API and the result
#                  rows (libdmmtick.a): public headers only
#   port/host/     the CLI's reader and commands (libdmmhost.a)
#   port/baremetal/models/  generated tables (libdmmmodels.a, for tests)
CORE_INC := -Iinclude -Icore
BUILDER_INC := -Iinclude -Icore -Icore/builder
TICK_INC := -Iinclude
MODELS_INC := -Iinclude -Iport/baremetal/models
HOST_INC := -Iinclude -Iport/host
TOOL_INC := -Iinclude -Iport/host -Iport/baremetal/models
TEST_INC := -Iinclude -Icore -Icore/builder -Iport/host -Iport/baremetal/models \
            -Iport/baremetal/cm4 -Itests/unit -Itools/bench
# Everything, for the programs that look inside (tests, benchmarks, fuzzer).
CPPFLAGS := $(TEST_INC)

CORE_SRC := $(wildcard core/*.c)
BUILDER_SRC := $(wildcard core/builder/*.c)
TICK_SRC := port/baremetal/dmm_tick.c $(wildcard port/common/*.c)
MODELS_SRC := $(wildcard port/baremetal/models/*.c)
HOST_SRC := $(filter-out port/host/dmm_main.c,$(wildcard port/host/*.c))
obj = $(patsubst %.c,$(BUILD)/obj/%.o,$(1))
LIBCORE := $(BUILD)/libdmm.a
LIBBUILDER := $(BUILD)/libdmmbuild.a
LIBTICK := $(BUILD)/libdmmtick.a
LIBMODELS := $(BUILD)/libdmmmodels.a
LIBHOST := $(BUILD)/libdmmhost.a
# What a host program links, most dependent first.
HOST_LIBS := $(LIBHOST) $(LIBBUILDER) $(LIBTICK) $(LIBCORE)

.SECONDARY:
.PHONY: all cli demo check test-suites test-bins deps clean tools gen fuzz
all: $(BUILD)/dmm tools $(BUILD)/ankle

ALL_HEADERS := $(wildcard include/*.h core/*.h core/builder/*.h port/*/*.h \
                 port/baremetal/models/*.h tests/unit/*.h tools/bench/*.h)

# compile_rule DIR, INCLUDES, FLAGS: objects of DIR/*.c.  Make takes the
# rule with the longest matching stem first, so core/builder/ and
# port/baremetal/models/ keep their own include paths.
define compile_rule
$$(BUILD)/obj/$(1)/%.o: $(1)/%.c $$(ALL_HEADERS)
	@mkdir -p $$(dir $$@)
	@$$(if $$(V),,echo "  CC      $$<")
	$$(Q)$$(CC) $(2) $$($(3)) -c $$< -o $$@
endef
$(eval $(call compile_rule,core/builder,$(BUILDER_INC),CFLAGS))
$(eval $(call compile_rule,core,$(CORE_INC),CFLAGS))
$(eval $(call compile_rule,port/baremetal/models,$(MODELS_INC),CFLAGS))
$(eval $(call compile_rule,port/baremetal,$(TICK_INC),CFLAGS))
$(eval $(call compile_rule,port/common,$(TICK_INC),HOST_CFLAGS))
$(eval $(call compile_rule,port/host,$(HOST_INC),HOST_CFLAGS))
$(eval $(call compile_rule,tools,$(TOOL_INC),HOST_CFLAGS))

# Everything else (tests, fuzzers, benchmarks) sees every layer.
$(BUILD)/obj/%.o: %.c $(ALL_HEADERS)
	@mkdir -p $(dir $@)
	@$(if $(V),,echo "  CC      $<")
	$(Q)$(CC) $(CPPFLAGS) $(HOST_CFLAGS) -c $< -o $@

$(LIBCORE): $(call obj,$(CORE_SRC))
$(LIBBUILDER): $(call obj,$(BUILDER_SRC))
$(LIBTICK): $(call obj,$(TICK_SRC))
$(LIBMODELS): $(call obj,$(MODELS_SRC))
$(LIBHOST): $(call obj,$(HOST_SRC))
$(LIBCORE) $(LIBBUILDER) $(LIBTICK) $(LIBMODELS) $(LIBHOST):
	@mkdir -p $(dir $@)
	$(Q)rm -f $@ && ar rcs $@ $^

$(BUILD)/dmm: $(BUILD)/obj/port/host/dmm_main.o $(HOST_LIBS)
	@$(if $(V),,echo "  LD      $@")
	$(Q)$(CC) $(CFLAGS) $^ $(LDLIBS) -o $@

cli: $(BUILD)/dmm

# The ankle example (examples/ankle/README.md): three generated muscles, a
# reflex controller and a gait cycle; the same loop as dmm-ankle.elf.
ANKLE_SRC := examples/ankle/ankle_main.c examples/ankle/ankle.c
$(BUILD)/ankle: $(call obj,$(ANKLE_SRC)) $(LIBMODELS) $(LIBTICK) $(LIBCORE)
	@$(if $(V),,echo "  LD      $@")
	$(Q)$(CC) $(CFLAGS) $^ $(LDLIBS) -o $@
$(call obj,$(ANKLE_SRC)): examples/ankle/ankle.h

# Host tools: tools/<name>.c -> $(BUILD)/<name>
TOOL_SRC := $(wildcard tools/*.c)
# dmm-osim, the OpenSim importer, reads XML with libexpat (Debian's
# libexpat1-dev, which `make deps` installs): it is built only when the
# compiler finds expat.h, so that `make` and `make demo` need gcc and make
# alone.  Its test says so when it is missing.
HAVE_EXPAT := $(shell printf '\043include <expat.h>\n' | $(CC) -E -x c - >/dev/null 2>&1 && echo 1)
ifneq ($(HAVE_EXPAT),1)
TOOL_SRC := $(filter-out tools/dmm-osim.c,$(TOOL_SRC))
endif
TOOL_BIN := $(patsubst tools/%.c,$(BUILD)/%,$(TOOL_SRC))
tools: $(TOOL_BIN)
$(BUILD)/dmm-osim: LDLIBS += -lexpat
$(BUILD)/%: $(BUILD)/obj/tools/%.o $(HOST_LIBS)
	@$(if $(V),,echo "  LD      $@")
	$(Q)$(CC) $(CFLAGS) $^ $(LDLIBS) -o $@

# ---------------------------------------------------------------- gen
# Generated model tables (committed; tests check they are up to date):
# MODEL_DIR:name[:key=value...], the key=value pairs given to dmmgen as
# --set.  appendix_b is the demonstration firmware's; trap2_drive, a driven
# insertion with bdf2, is the second firmware image's and the host test's
# of the tick API's inputs (6 iterations: converged to float rounding);
# ankle_sol, ankle_gas and ankle_ta are the ankle example's three muscles
# (examples/ankle, build/ankle and dmm-ankle.elf).
GEN_MODELS := examples/appendix-b:appendix_b \
              tests/models/trap2-drive-bdf2-toe:trap2_drive:iterations=6 \
              examples/ankle/soleus:ankle_sol examples/ankle/gastrocnemius:ankle_gas \
              examples/ankle/tibialis-anterior:ankle_ta
GEN_DIR := port/baremetal/models
gen: $(BUILD)/dmmgen
	@mkdir -p $(GEN_DIR)
	@for spec in $(GEN_MODELS); do \
	    dir=$${spec%%:*}; rest=$${spec#*:}; name=$${rest%%:*}; sets=""; \
	    case $$rest in *:*) for kv in $$(echo "$${rest#*:}" | tr ':' ' '); do \
	        sets="$$sets --set $$kv"; done;; esac; \
	    ./$(BUILD)/dmmgen $$dir --name $$name -o $(GEN_DIR) $$sets || exit 1; \
	    echo "gen: $(GEN_DIR)/$${name}_model.[ch] from $$dir$$sets"; \
	done

# ---------------------------------------------------------------- demo
DEMO_MODEL := examples/appendix-b
DEMO_CSV := $(BUILD)/demo/appendix-b.csv
demo: $(BUILD)/dmm
	@mkdir -p $(BUILD)/demo
	@echo "DMM demo: the single panel of thesis appendix B ($(DEMO_MODEL)),"
	@echo "Wilson-theta with inertia and velocity dependence, activation 0 -> 1 in 40 steps."
	@./$(BUILD)/dmm run $(DEMO_MODEL) -o $(DEMO_CSV)
	@./$(BUILD)/dmm table $(DEMO_CSV) --node 3 --panel 1
	@echo "Full results ($$(($$(wc -l < $(DEMO_CSV)) - 1)) rows, $$(head -1 $(DEMO_CSV) | tr ',' '\n' | wc -l) columns): $(DEMO_CSV)"

# ---------------------------------------------------------------- tests
UNIT_SRC := $(wildcard tests/unit/test_*.c)
UNIT_BIN := $(patsubst tests/unit/%.c,$(BUILD)/tests/%,$(UNIT_SRC))
XFAIL_SRC := $(wildcard tests/unit/xfail_*.c)
XFAIL_BIN := $(patsubst tests/unit/%.c,$(BUILD)/tests/%,$(XFAIL_SRC))
TEST_UTIL := $(BUILD)/obj/tests/unit/dmm_test.o

$(BUILD)/tests/%: $(BUILD)/obj/tests/unit/%.o $(TEST_UTIL) $(LIBHOST) $(LIBBUILDER) \
                  $(LIBMODELS) $(LIBTICK) $(LIBCORE)
	@mkdir -p $(dir $@)
	@$(if $(V),,echo "  LD      $@")
	$(Q)$(CC) $(CFLAGS) $^ -lcmocka $(LDLIBS) -o $@

# The hostile length classes, shared with tools/bench/hostile.c.
$(BUILD)/tests/test_tick_hostile: $(BUILD)/obj/tools/bench/hostile_classes.o

test-bins: $(UNIT_BIN) $(XFAIL_BIN) $(BUILD)/dmm tools $(BUILD)/ankle

# Suites that run once, in the normal configuration only: static analysis,
# valgrind, the fuzzers (they have ASan and UBSan of their own) and the soak.
CHECK_SUITES := $(wildcard tests/checks/test_*.sh)
ONCE_SUITES := $(if $(SAN),,$(CHECK_SUITES))

$(BUILD)/checks/soak: tests/checks/soak.c $(LIBHOST) $(LIBBUILDER) $(LIBMODELS) \
                      $(LIBTICK) $(LIBCORE)
	@mkdir -p $(dir $@)
	@$(if $(V),,echo "  LD      $@")
	$(Q)$(CC) $(CPPFLAGS) $(CFLAGS) $^ $(LDLIBS) -o $@

# libFuzzer harnesses (tests/fuzz/fuzz_*.c), clang with ASan and UBSan:
# the model reader, PARAMS.DAT, the activation file, the result CSVs of
# dmm table and dmm plot, the input files in time (excitation, motion,
# load; plain and .sto/.mot).  Their objects are built once for all of them.
FUZZ_TARGETS := reader params activation result signal
FUZZ_BIN := $(patsubst %,$(BUILD)/fuzz/fuzz_%,$(FUZZ_TARGETS))
FUZZ_SRC := $(CORE_SRC) $(BUILDER_SRC) $(filter-out port/host/dmm_main.c,$(wildcard port/host/*.c)) \
            $(wildcard port/common/*.c) tests/fuzz/fuzz_util.c
FUZZ_OBJ := $(patsubst %.c,$(BUILD)/fuzz/obj/%.o,$(FUZZ_SRC))
FUZZ_SAN := -fsanitize=address,undefined,float-divide-by-zero,float-cast-overflow \
            -fno-sanitize-recover=all
$(BUILD)/fuzz/obj/%.o: %.c $(ALL_HEADERS) $(wildcard tests/fuzz/*.h)
	@mkdir -p $(dir $@)
	@$(if $(V),,echo "  CLANG   $<")
	$(Q)clang -g -O1 -fsanitize=fuzzer-no-link $(FUZZ_SAN) $(CPPFLAGS) -Itests/fuzz \
	    -D_POSIX_C_SOURCE=200809L -D_FILE_OFFSET_BITS=64 -c $< -o $@
$(BUILD)/fuzz/fuzz_%: $(BUILD)/fuzz/obj/tests/fuzz/fuzz_%.o $(FUZZ_OBJ)
	@$(if $(V),,echo "  LD      $@")
	$(Q)clang -fsanitize=fuzzer $(FUZZ_SAN) $^ -lm -o $@
ONCE_BINS := $(if $(SAN),,$(BUILD)/checks/soak $(FUZZ_BIN))

# A long run of every harness: FUZZ_TIME seconds each (default 600).
fuzz: $(FUZZ_BIN)
	@for t in $(FUZZ_TARGETS); do \
	    c=tests/fuzz/corpus-$$t; [ $$t = reader ] && c=tests/fuzz/corpus; \
	    $(BUILD)/fuzz/fuzz_$$t $$c -max_len=8192 -close_fd_mask=3 \
	        -max_total_time=$${FUZZ_TIME:-600} || exit 1; \
	done

# Runs every suite of this configuration; prints per-suite counts.
RESULTS ?= $(BUILD)/results
test-suites: test-bins $(ONCE_BINS)
	@tests/run-suites.sh $(BUILD) $(RESULTS) $(UNIT_BIN) $(XFAIL_BIN) $(wildcard tests/cli/test_*.sh) \
	    $(CROSS_SUITES) $(ONCE_SUITES)

deps:
	@tools/install-deps.sh

# `make check`: install what is missing, run the suites of every
# configuration, end with one line "N passed, N failed".
check: deps
	@rm -f $(BUILD)/results/*.counts
	@$(MAKE) --no-print-directory test-suites BUILD=$(BUILD) RESULTS=$(BUILD)/results
	@$(MAKE) --no-print-directory test-suites BUILD=$(BUILD)/asan SAN=1 OPT="-O1 -g" RESULTS=$(BUILD)/results
	@tests/summary.sh $(BUILD)/results

clean:
	rm -rf $(BUILD)

# Firmware (Cortex-M4F under QEMU) and the thesis figures have their own
# rule files.
-include port/baremetal/firmware.mk
-include examples/figures.mk
-include tools/bench/bench.mk
-include port/lib.mk
