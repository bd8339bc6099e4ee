# port/lib.mk - the library for another toolchain, its installation, and
# the CMake package (docs/porting.md, "Building the library").  Included at
# the end of the top Makefile.
#
#   make lib [TARGET=host|cortex-m0|cortex-m3|cortex-m4f|cortex-m7|cortex-m33]
#            [CC=...] [AR=...] [LIB_CFLAGS=...]
#       build/lib/<TARGET>/libdmm.a: the runtime core and the tick API
#       (no stdio, no allocation); build/lib/<TARGET>/libdmmbuild.a: the
#       model builder, for a target that builds its model at start-up.
#   make install PREFIX=DIR [TARGET=...]
#       DIR/include/dmm/*.h, DIR/lib/libdmm.a, DIR/lib/libdmmbuild.a,
#       DIR/lib/pkgconfig/dmm.pc, DIR/lib/cmake/dmm/dmmConfig.cmake
#
# A named TARGET picks the compiler and the CPU flags; CC, AR and
# LIB_CFLAGS given on the command line win.  Whatever the toolchain, the
# library is compiled with -ffp-contract=off (results bit for bit those of
# the host) and the core's warning set.

TARGET ?= host
LIB_VERSION := 0.3.0

LIB_ARCH_host :=
LIB_ARCH_cortex-m0 := -mcpu=cortex-m0 -mthumb -mfloat-abi=soft
LIB_ARCH_cortex-m3 := -mcpu=cortex-m3 -mthumb -mfloat-abi=soft
LIB_ARCH_cortex-m4f := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
LIB_ARCH_cortex-m7 := -mcpu=cortex-m7 -mthumb -mfloat-abi=hard -mfpu=fpv5-sp-d16
LIB_ARCH_cortex-m33 := -mcpu=cortex-m33 -mthumb -mfloat-abi=hard -mfpu=fpv5-sp-d16
LIB_TARGETS := host cortex-m0 cortex-m3 cortex-m4f cortex-m7 cortex-m33

ifeq ($(filter $(TARGET),$(LIB_TARGETS)),)
LIB_BAD_TARGET := $(TARGET)
endif
ifeq ($(TARGET),host)
LIB_CC := $(CC)
LIB_AR := $(if $(filter default,$(origin AR)),ar,$(AR))
else
LIB_CC := $(if $(filter command line environment,$(origin CC)),$(CC),arm-none-eabi-gcc)
LIB_AR := $(if $(filter command line environment,$(origin AR)),$(AR),arm-none-eabi-ar)
endif
LIB_OPT ?= -O2
LIB_CFLAGS ?= $(LIB_ARCH_$(TARGET)) $(LIB_OPT) -ffunction-sections -fdata-sections
LIB_DIR := $(BUILD)/lib/$(TARGET)
LIB_RUNTIME_SRC := $(CORE_SRC) port/baremetal/dmm_tick.c
LIB_BUILDER_SRC := $(BUILDER_SRC)
LIB_HEADERS := include/dmm.h include/dmm_run.h include/dmm_tick.h include/dmm_build.h \
               include/dmm_capacity.h include/dmm_csv.h
# Compiler and flags in the objects' path stamp: a change rebuilds them.
LIB_STAMP := $(LIB_DIR)/flags.txt
LIB_FLAGS_NOW := $(LIB_CC) $(LIB_CFLAGS) $(WARN)

.PHONY: lib install lib-flags-check
lib: $(LIB_DIR)/libdmm.a $(LIB_DIR)/libdmmbuild.a
	@echo "lib: $(LIB_DIR)/libdmm.a and libdmmbuild.a ($(TARGET): $(LIB_CC) $(LIB_CFLAGS))"

lib-flags-check:
	$(if $(LIB_BAD_TARGET),$(error TARGET=$(LIB_BAD_TARGET) is not one of: $(LIB_TARGETS)))
	@mkdir -p $(LIB_DIR)
	@echo '$(LIB_FLAGS_NOW)' | cmp -s - $(LIB_STAMP) || echo '$(LIB_FLAGS_NOW)' >$(LIB_STAMP)
$(LIB_STAMP): lib-flags-check
	@:

$(LIB_DIR)/obj/core/builder/%.o: core/builder/%.c $(ALL_HEADERS) $(LIB_STAMP)
	@mkdir -p $(dir $@)
	$(Q)$(LIB_CC) $(BUILDER_INC) $(LIB_CFLAGS) $(WARN) -c $< -o $@
$(LIB_DIR)/obj/core/%.o: core/%.c $(ALL_HEADERS) $(LIB_STAMP)
	@mkdir -p $(dir $@)
	$(Q)$(LIB_CC) $(CORE_INC) $(LIB_CFLAGS) $(WARN) -c $< -o $@
$(LIB_DIR)/obj/port/baremetal/%.o: port/baremetal/%.c $(ALL_HEADERS) $(LIB_STAMP)
	@mkdir -p $(dir $@)
	$(Q)$(LIB_CC) $(TICK_INC) $(LIB_CFLAGS) $(WARN) -c $< -o $@

$(LIB_DIR)/libdmm.a: $(patsubst %.c,$(LIB_DIR)/obj/%.o,$(LIB_RUNTIME_SRC))
	$(Q)rm -f $@ && $(LIB_AR) rcs $@ $^
$(LIB_DIR)/libdmmbuild.a: $(patsubst %.c,$(LIB_DIR)/obj/%.o,$(LIB_BUILDER_SRC))
	$(Q)rm -f $@ && $(LIB_AR) rcs $@ $^

install: lib
	$(if $(PREFIX),,$(error make install needs PREFIX=DIR))
	@mkdir -p $(PREFIX)/include/dmm $(PREFIX)/lib/pkgconfig $(PREFIX)/lib/cmake/dmm
	$(Q)cp $(LIB_HEADERS) $(PREFIX)/include/dmm/
	$(Q)cp $(LIB_DIR)/libdmm.a $(LIB_DIR)/libdmmbuild.a $(PREFIX)/lib/
	$(Q)sed -e 's|@PREFIX@|$(abspath $(PREFIX))|g' -e 's|@VERSION@|$(LIB_VERSION)|g' \
	    -e 's|@TARGET@|$(TARGET)|g' port/cmake/dmm.pc.in >$(PREFIX)/lib/pkgconfig/dmm.pc
	$(Q)sed -e 's|@VERSION@|$(LIB_VERSION)|g' port/cmake/dmmConfig.cmake.in \
	    >$(PREFIX)/lib/cmake/dmm/dmmConfig.cmake
	@echo "install: $(TARGET) library, headers, dmm.pc and the CMake package in $(PREFIX)"
