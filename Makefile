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
CC ?= gcc
ifeq ($(CC),cc)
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

CPPFLAGS := -Iinclude -Icore -Iport/common -Iport/baremetal \
            -Iport/baremetal/models -Iport/host
CFLAGS := $(OPT) $(WARN) $(WERROR) $(SANFLAGS)
# Host tools and tests may use POSIX (directories, rename, isatty), with
# 64-bit file offsets and inode numbers on 32-bit hosts too (without them
# readdir fails with EOVERFLOW on a file system with 64-bit inodes).
# snprintf truncates long paths safely; the host code does not need the warning.
HOST_CFLAGS := $(CFLAGS) -D_POSIX_C_SOURCE=200809L -D_FILE_OFFSET_BITS=64 \
               -Wno-format-truncation
LDLIBS := -lm

CORE_SRC := $(wildcard core/*.c)
HOST_SRC := $(filter-out port/host/dmm_main.c,$(wildcard port/host/*.c)) \
            $(wildcard port/common/*.c) $(wildcard port/baremetal/*.c) \
            $(wildcard port/baremetal/models/*.c)
CORE_OBJ := $(patsubst %.c,$(BUILD)/obj/%.o,$(CORE_SRC))
HOST_OBJ := $(patsubst %.c,$(BUILD)/obj/%.o,$(HOST_SRC))
LIBCORE := $(BUILD)/libdmm.a
LIBHOST := $(BUILD)/libdmmhost.a

.SECONDARY:
.PHONY: all cli demo check test-suites test-bins deps clean tools gen fuzz
all: $(BUILD)/dmm tools

$(BUILD)/obj/core/%.o: core/%.c $(wildcard include/*.h core/*.h)
	@mkdir -p $(dir $@)
	@$(if $(V),,echo "  CC      $<")
	$(Q)$(CC) $(CPPFLAGS) $(CFLAGS) -c $< -o $@

$(BUILD)/obj/%.o: %.c $(wildcard include/*.h core/*.h port/*/*.h)
	@mkdir -p $(dir $@)
	@$(if $(V),,echo "  CC      $<")
	$(Q)$(CC) $(CPPFLAGS) $(HOST_CFLAGS) -c $< -o $@

$(LIBCORE): $(CORE_OBJ)
	@mkdir -p $(dir $@)
	$(Q)rm -f $@ && ar rcs $@ $^

$(LIBHOST): $(HOST_OBJ)
	@mkdir -p $(dir $@)
	$(Q)rm -f $@ && ar rcs $@ $^

$(BUILD)/dmm: $(BUILD)/obj/port/host/dmm_main.o $(LIBHOST) $(LIBCORE)
	@$(if $(V),,echo "  LD      $@")
	$(Q)$(CC) $(CFLAGS) $^ $(LDLIBS) -o $@

cli: $(BUILD)/dmm

# Host tools: tools/<name>.c -> $(BUILD)/<name>
TOOL_SRC := $(wildcard tools/*.c)
TOOL_BIN := $(patsubst tools/%.c,$(BUILD)/%,$(TOOL_SRC))
tools: $(TOOL_BIN)
$(BUILD)/%: $(BUILD)/obj/tools/%.o $(LIBHOST) $(LIBCORE)
	@$(if $(V),,echo "  LD      $@")
	$(Q)$(CC) $(CFLAGS) $^ $(LDLIBS) -o $@

# ---------------------------------------------------------------- gen
# Generated model tables of the shipped examples (committed; a test checks
# they are up to date): MODEL_DIR:name pairs.
GEN_MODELS := examples/appendix-b:appendix_b
GEN_DIR := port/baremetal/models
gen: $(BUILD)/dmmgen
	@mkdir -p $(GEN_DIR)
	@for pair in $(GEN_MODELS); do \
	    ./$(BUILD)/dmmgen $${pair%%:*} --name $${pair##*:} -o $(GEN_DIR) || exit 1; \
	    echo "gen: $(GEN_DIR)/$${pair##*:}_model.[ch] from $${pair%%:*}"; \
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

$(BUILD)/tests/%: $(BUILD)/obj/tests/unit/%.o $(TEST_UTIL) $(LIBHOST) $(LIBCORE)
	@mkdir -p $(dir $@)
	@$(if $(V),,echo "  LD      $@")
	$(Q)$(CC) $(CFLAGS) $^ -lcmocka $(LDLIBS) -o $@

test-bins: $(UNIT_BIN) $(XFAIL_BIN) $(BUILD)/dmm tools

# Suites that run once, in the normal configuration only: static analysis,
# valgrind, the fuzzers (they have ASan and UBSan of their own) and the soak.
CHECK_SUITES := $(wildcard tests/checks/test_*.sh)
ONCE_SUITES := $(if $(SAN),,$(CHECK_SUITES))

$(BUILD)/checks/soak: tests/checks/soak.c $(LIBHOST) $(LIBCORE)
	@mkdir -p $(dir $@)
	@$(if $(V),,echo "  LD      $@")
	$(Q)$(CC) $(CPPFLAGS) $(CFLAGS) $^ $(LDLIBS) -o $@

# libFuzzer harnesses (tests/fuzz/fuzz_*.c), clang with ASan and UBSan:
# the model reader, PARAMS.DAT, the activation file, the result CSVs of
# dmm table and dmm plot.  Their objects are built once for all of them.
FUZZ_TARGETS := reader params activation result
FUZZ_BIN := $(patsubst %,$(BUILD)/fuzz/fuzz_%,$(FUZZ_TARGETS))
FUZZ_SRC := $(CORE_SRC) $(filter-out port/host/dmm_main.c,$(wildcard port/host/*.c)) \
            $(wildcard port/common/*.c) tests/fuzz/fuzz_util.c
FUZZ_OBJ := $(patsubst %.c,$(BUILD)/fuzz/obj/%.o,$(FUZZ_SRC))
FUZZ_SAN := -fsanitize=address,undefined,float-divide-by-zero,float-cast-overflow \
            -fno-sanitize-recover=all
$(BUILD)/fuzz/obj/%.o: %.c $(wildcard include/*.h core/*.h port/*/*.h tests/fuzz/*.h)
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
