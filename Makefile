# hevlab top-level build: host programs, portable-core AVR check, firmware, tests, benchmarks, demo.
# Out-of-tree: everything lands in $(BUILD)/. `make help` lists the targets. `make V=1` shows commands.

BUILD   ?= build
# One spelling of the build directory (relative when inside this folder): the .d files name their
# targets as BUILD was spelled, so build, ./build/ and $(CURDIR)/build must be the same targets.
override BUILD := $(patsubst $(CURDIR)/%,%,$(abspath $(BUILD)))
HOSTB   := $(BUILD)/host
AVRB    := $(BUILD)/avr
V       ?= 0
Q       := $(if $(filter 1,$(V)),,@)
MSG      = $(if $(filter 1,$(V)),@true,@printf '  %-6s %s\n')

CC      ?= gcc
AVR_CC  ?= avr-gcc
HAVE_AVR := $(shell command -v $(AVR_CC) >/dev/null 2>&1 && echo 1)

WARN      := -Wall -Wextra -Werror -Wshadow -Wstrict-prototypes -Wmissing-prototypes
# -flto: the core is many small translation units (one concept per file); link-time inlining
# makes the backward loop ~3x faster (docs/performance.md).
HOST_LTO  := -flto=auto
HOST_CFLAGS := -std=c99 -O2 -g $(HOST_LTO) $(WARN) -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -I.
COMMON_EXTRA := -Wdouble-promotion
SIMAVR_CFLAGS := $(shell pkg-config --cflags simavr 2>/dev/null)
HOST_LIBS := -lsundials_cvode -lsundials_nvecserial -lsundials_sunmatrixdense -lsundials_sunlinsoldense \
             -linih -lmsgpackc -lmicrohttpd -lxlsxwriter -lm -pthread
CMOCKA_LIBS := -lcmocka

AVR_MCU    := atmega328p
AVR_CFLAGS := -std=c99 -mmcu=$(AVR_MCU) -DF_CPU=16000000UL -Os -Wall -Wextra -Werror -Wdouble-promotion \
              -ffunction-sections -fdata-sections -I.

# ---- sources (found by folder; adding a file needs no Makefile edit) ----------------------------
# Includes are root-relative ("common/base/units.h"): -I. is the only include path.
srcs_under = $(shell find $(1) -name '*.c' 2>/dev/null | LC_ALL=C sort)
COMMON_SRC := $(call srcs_under,common)
HOSTLIB_SRC := $(filter-out host/cli/main.c,$(call srcs_under,host))
SIMAVR_SRC := $(call srcs_under,sim/avr)
SIM_SRC    := $(filter-out $(SIMAVR_SRC),$(call srcs_under,sim))
TEST_SRC   := $(wildcard tests/unit/test_*.c)
BENCH_SRC  := $(wildcard tests/bench/bench_*.c)

COMMON_OBJ  := $(COMMON_SRC:%.c=$(HOSTB)/%.o)
HOSTLIB_OBJ := $(HOSTLIB_SRC:%.c=$(HOSTB)/%.o)
SIM_OBJ     := $(SIM_SRC:%.c=$(HOSTB)/%.o)
SIMAVR_OBJ  := $(SIMAVR_SRC:%.c=$(HOSTB)/%.o)
LIB         := $(HOSTB)/libhevlab.a
HEVLAB      := $(HOSTB)/hevlab
TEST_BIN    := $(TEST_SRC:tests/unit/%.c=$(HOSTB)/tests/%)
BENCH_BIN   := $(BENCH_SRC:tests/bench/%.c=$(HOSTB)/bench/%)
AVR_COMMON_OBJ := $(COMMON_SRC:%.c=$(AVRB)/%.o)

ifneq ($(SIMAVR_SRC),)
HOST_LIBS += $(shell pkg-config --libs simavr 2>/dev/null) -lelf
endif

.PHONY: all help host avr-check include-check format format-check test test-long bench demo deps clean firmware flash
all: host $(if $(HAVE_AVR),avr-check)

help:
	@echo "hevlab make targets"
	@echo "  make            build host programs into $(BUILD)/host (and avr-check when avr-gcc exists)"
	@echo "  make demo       install missing packages, build, run the demonstration into results/"
	@echo "  make test       install missing packages, build, run every test suite (ends 'N passed, N failed')"
	@echo "  make test-long  the long runs (full cycles in firmware-in-the-loop, ...)"
	@echo "  make test-asan  the same suites under ASan + UBSan + LeakSanitizer, in build-asan/ (CI runs it)"
	@echo "  make fuzz       libFuzzer on every parser (FUZZ_SECONDS=60, FUZZ_TARGETS=...; clang)"
	@echo "  make lint       cppcheck and clang-tidy on common/ host/ sim/ (docs/reliability.md)"
	@echo "  make bench      benchmarks; figures go to docs/performance.md by hand"
	@echo "  make avr-check  compile every common/ source with avr-gcc for the ATmega328P"
	@echo "  make include-check  check the include rule (which folder may include what)"
	@echo "  make format     format every C source with .clang-format; make format-check checks it"
	@echo "  make firmware   build the AVR firmware images (.elf/.hex, avr-size)"
	@echo "  make flash BOARD=vcu|speed PORT=/dev/ttyACM0   flash a board with avrdude"
	@echo "  make deps       install the system packages listed in docs/packages.txt"
	@echo "  make clean      remove $(BUILD)/ and results/"
	@echo "  V=1             show full commands; BUILD=dir to build elsewhere"

host: $(HEVLAB) $(TEST_BIN)

# ---- host objects ------------------------------------------------------------------------------
$(HOSTB)/common/%.o: common/%.c
	$(MSG) CC $<
	@mkdir -p $(@D)
	$(Q)$(CC) $(HOST_CFLAGS) $(COMMON_EXTRA) -MMD -MP -c $< -o $@

$(HOSTB)/sim/avr/%.o: sim/avr/%.c
	$(MSG) CC $<
	@mkdir -p $(@D)
	$(Q)$(CC) $(HOST_CFLAGS) $(SIMAVR_CFLAGS) -MMD -MP -c $< -o $@

$(HOSTB)/%.o: %.c
	$(MSG) CC $<
	@mkdir -p $(@D)
	$(Q)$(CC) $(HOST_CFLAGS) -MMD -MP -c $< -o $@

# Flags live here: a Makefile change rebuilds the host objects.
$(COMMON_OBJ) $(HOSTLIB_OBJ) $(SIM_OBJ) $(SIMAVR_OBJ) $(HOSTB)/host/cli/main.o: Makefile

$(LIB): $(COMMON_OBJ) $(HOSTLIB_OBJ) $(SIM_OBJ) $(SIMAVR_OBJ)
	$(MSG) AR $@
	$(Q)rm -f $@ && gcc-ar rcs $@ $^

$(HEVLAB): $(HOSTB)/host/cli/main.o $(LIB)
	$(MSG) LD $@
	$(Q)$(CC) $(HOST_LTO) -O2 -o $@ $< $(LIB) $(HOST_LIBS)

$(HOSTB)/tests/%: tests/unit/%.c $(LIB)
	$(MSG) TEST $@
	@mkdir -p $(@D)
	$(Q)$(CC) $(HOST_CFLAGS) $(SIMAVR_CFLAGS) -MMD -MP -o $@ $< $(LIB) $(HOST_LIBS) $(CMOCKA_LIBS)

$(HOSTB)/bench/%: tests/bench/%.c $(LIB)
	$(MSG) BENCH $@
	@mkdir -p $(@D)
	$(Q)$(CC) $(HOST_CFLAGS) -O3 -MMD -MP -o $@ $< $(LIB) $(HOST_LIBS)

# ---- portable-core proof: every common/ source through avr-gcc ------------------------------
$(AVRB)/common/%.o: common/%.c
	$(MSG) AVRCC $<
	@mkdir -p $(@D)
	$(Q)$(AVR_CC) $(AVR_CFLAGS) -MMD -MP -c $< -o $@

avr-check: $(AVR_COMMON_OBJ)
	@echo "  avr-check: $(words $(AVR_COMMON_OBJ)) common/ sources compile for $(AVR_MCU)"

# ---- formatting: .clang-format over every tracked C source --------------------------------------
format:
	$(Q)git ls-files '*.c' '*.h' | xargs clang-format -i
format-check:
	$(Q)git ls-files '*.c' '*.h' | xargs clang-format --dry-run --Werror

# ---- the include rule of docs/architecture.md, checked -------------------------------------------
include-check:
	$(Q)python3 tests/tools/include_rules.py .

# ---- firmware rules live beside the firmware ---------------------------------------------------
-include firmware/firmware.mk
# ---- test families bring their own rules (tests/<family>/<family>.mk: fuzz, socketcan, ...) ----
-include $(wildcard tests/*/*.mk)

# ---- set-up, tests, demo -----------------------------------------------------------------------
deps:
	$(Q)sh host/scripts/ensure_packages.sh docs/packages.txt

test: deps
	$(Q)$(MAKE) --no-print-directory all
	$(Q)$(MAKE) --no-print-directory $(if $(wildcard firmware/firmware.mk),firmware avr-tests)
	$(Q)sh tests/run_suites.sh $(BUILD) quick

test-long: deps
	$(Q)$(MAKE) --no-print-directory all
	$(Q)$(MAKE) --no-print-directory $(if $(wildcard firmware/firmware.mk),firmware avr-tests)
	$(Q)sh tests/run_suites.sh $(BUILD) long

bench: deps
	$(Q)$(MAKE) --no-print-directory host $(BENCH_BIN)
	$(Q)for b in $(BENCH_BIN); do echo "== $$b"; $$b || exit 1; done

demo: deps
	$(Q)$(MAKE) --no-print-directory all
	$(Q)$(MAKE) --no-print-directory $(if $(wildcard firmware/firmware.mk),firmware)
	$(Q)sh host/scripts/demo.sh $(BUILD) results

clean:
	rm -rf $(BUILD) results

-include $(shell find $(BUILD) -name '*.d' -type f 2>/dev/null)
