# Reliability rules (included by the top Makefile): fuzz targets, corpus replay, sanitizer run, static analysis.
#   make fuzz [FUZZ_SECONDS=60] [FUZZ_TARGETS="cycle_file frame_decode"]   libFuzzer (clang), every target
#   make test         also builds $(BUILD)/host/fuzz/replay_<target> (gcc): tests/cli/fuzz_corpus.sh
#                     replays tests/fuzz/corpus/<target>/ through each as a regression check
#   make test-asan    the whole quick suite under ASan + UBSan (float-cast-overflow) + LeakSanitizer
#   make fuzz-merge   adds the inputs that reached new coverage to tests/fuzz/corpus/
#   make lint         cppcheck and clang-tidy on common/ host/ sim/ (checks: docs/reliability.md)
# A target is tests/fuzz/fuzz_<name>.c (one LLVMFuzzerTestOneInput) with its seeds in
# tests/fuzz/corpus/<name>/: adding both needs no edit here. docs/reliability.md has the figures.

.PHONY: fuzz fuzz-build fuzz-merge fuzz-seeds test-asan lint lint-cppcheck lint-clang-tidy

FUZZ_SRC   := $(sort $(wildcard tests/fuzz/fuzz_*.c))
FUZZ_NAMES := $(FUZZ_SRC:tests/fuzz/fuzz_%.c=%)

# ---- corpus replay with the host compiler: part of `make test` (host is what `all` builds) ----
FUZZ_REPLAY_BIN := $(FUZZ_NAMES:%=$(HOSTB)/fuzz/replay_%)
host: $(FUZZ_REPLAY_BIN)
.SECONDARY: $(HOSTB)/tests/fuzz/replay_main.o

$(HOSTB)/fuzz/replay_%: tests/fuzz/fuzz_%.c $(HOSTB)/tests/fuzz/replay_main.o $(LIB)
	$(MSG) FUZZRP $@
	@mkdir -p $(@D)
	$(Q)$(CC) $(HOST_CFLAGS) -MMD -MP -o $@ $< $(FUZZ_TOOL_$*) $(HOSTB)/tests/fuzz/replay_main.o $(LIB) $(HOST_LIBS)

# Parsers of the firmware's build tools are not in the host library: their targets link the
# tool's source (FUZZ_TOOL_<name>).
FUZZ_TOOL_cycle_pack := firmware/tools/cycle_pack_read.c
$(HOSTB)/fuzz/replay_cycle_pack $(FUZZB)/fuzz_cycle_pack: $(FUZZ_TOOL_cycle_pack)

# ---- libFuzzer builds: clang, ASan + UBSan, into their own directory ----
FUZZB        ?= build-fuzz
FUZZ_CC      ?= clang
FUZZ_SECONDS ?= 60
FUZZ_TARGETS ?= $(FUZZ_NAMES)
FUZZ_SAN     := -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all
FUZZ_CFLAGS  := -std=c99 -O1 -g -fno-omit-frame-pointer $(WARN) -D_POSIX_C_SOURCE=200809L \
                -D_DEFAULT_SOURCE -I. $(SIMAVR_CFLAGS) $(FUZZ_SAN)
# Everything the host library has (a target links only what it uses).
FUZZ_LIB_SRC := $(COMMON_SRC) $(HOSTLIB_SRC) $(SIM_SRC) $(SIMAVR_SRC)
FUZZ_LIB_OBJ := $(FUZZ_LIB_SRC:%.c=$(FUZZB)/obj/%.o)
FUZZ_LIB     := $(FUZZB)/libhevlab-fuzz.a
FUZZ_BIN     := $(FUZZ_NAMES:%=$(FUZZB)/fuzz_%)
# Text inputs are lines of a few hundred bytes: 8 KiB is room for many; wire inputs are short.
FUZZ_MAXLEN_TEXT := 8192
FUZZ_MAXLEN_WIRE := 1024
FUZZ_WIRE_GLOB   := frame_*|msg_*|serial_*|i2c_*|can_*

$(FUZZB)/obj/%.o: %.c
	$(MSG) FUZZCC $<
	@mkdir -p $(@D)
	$(Q)$(FUZZ_CC) $(FUZZ_CFLAGS) -fsanitize=fuzzer-no-link -MMD -MP -c $< -o $@

$(FUZZ_LIB): $(FUZZ_LIB_OBJ)
	$(MSG) AR $@
	$(Q)rm -f $@ && ar rcs $@ $^

$(FUZZB)/fuzz_%: tests/fuzz/fuzz_%.c $(FUZZ_LIB)
	$(MSG) FUZZLD $@
	$(Q)$(FUZZ_CC) $(FUZZ_CFLAGS) -fsanitize=fuzzer -MMD -MP -o $@ $< $(FUZZ_TOOL_$*) $(FUZZ_LIB) $(HOST_LIBS)

fuzz-build: $(FUZZ_BIN)

# Each target runs FUZZ_SECONDS over a working corpus in $(FUZZB)/corpus/<name>/ (new inputs
# land there, not in the tree) seeded from tests/fuzz/corpus/<name>/; a crash leaves its input
# in $(FUZZB)/crashes/ and fails the run. One line per target goes to $(FUZZB)/fuzz-stats.txt.
fuzz: deps
	$(Q)command -v $(FUZZ_CC) >/dev/null || { echo "make fuzz: $(FUZZ_CC) not found (docs/packages.txt: clang, libfuzzer-14-dev)"; exit 2; }
	$(Q)$(MAKE) --no-print-directory fuzz-build
	$(Q)mkdir -p $(FUZZB)/crashes $(FUZZB)/logs && : >$(FUZZB)/fuzz-stats.txt
	$(Q)for t in $(FUZZ_TARGETS); do \
	  mkdir -p $(FUZZB)/corpus/$$t; \
	  case $$t in $(FUZZ_WIRE_GLOB)) maxlen=$(FUZZ_MAXLEN_WIRE);; *) maxlen=$(FUZZ_MAXLEN_TEXT);; esac; \
	  echo "== fuzz_$$t: $(FUZZ_SECONDS) s"; \
	  $(FUZZB)/fuzz_$$t -max_total_time=$(FUZZ_SECONDS) -max_len=$$maxlen -timeout=10 \
	    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=$(FUZZB)/crashes/$$t- \
	    $(FUZZB)/corpus/$$t tests/fuzz/corpus/$$t >$(FUZZB)/logs/$$t.log 2>&1; rc=$$?; \
	  execs=$$(sed -n 's/^stat::number_of_executed_units: *//p' $(FUZZB)/logs/$$t.log); \
	  rate=$$(sed -n 's/^stat::average_exec_per_sec: *//p' $(FUZZB)/logs/$$t.log); \
	  units=$$(ls $(FUZZB)/corpus/$$t | wc -l); seeds=$$(ls tests/fuzz/corpus/$$t | wc -l); \
	  echo "$$t seconds=$(FUZZ_SECONDS) execs=$$execs exec_per_s=$$rate seeds=$$seeds corpus=$$((units + seeds)) rc=$$rc" \
	    | tee -a $(FUZZB)/fuzz-stats.txt; \
	  if [ $$rc -ne 0 ]; then tail -n 40 $(FUZZB)/logs/$$t.log; echo "make fuzz: fuzz_$$t failed (log $(FUZZB)/logs/$$t.log)"; exit 1; fi; \
	done

# Adds to tests/fuzz/corpus/<name>/ the inputs of the working corpus that reach new coverage
# (libFuzzer's -merge=1): the corpus replay of `make test` then covers what the fuzzing reached.
fuzz-merge: fuzz-build
	$(Q)for t in $(FUZZ_TARGETS); do [ -d $(FUZZB)/corpus/$$t ] || continue; \
	  $(FUZZB)/fuzz_$$t -merge=1 tests/fuzz/corpus/$$t $(FUZZB)/corpus/$$t >$(FUZZB)/logs/$$t-merge.log 2>&1 || \
	    { tail -n 20 $(FUZZB)/logs/$$t-merge.log; exit 1; }; \
	  echo "$$t: $$(ls tests/fuzz/corpus/$$t | wc -l) inputs in tests/fuzz/corpus/$$t"; done

# The binary seeds (frames, messages, bus events) are made by the encoders: tests/fuzz/seed_gen.c.
fuzz-seeds: $(HOSTB)/fuzz/seed_gen
	$(Q)$< tests/fuzz/corpus

$(HOSTB)/fuzz/seed_gen: tests/fuzz/seed_gen.c $(LIB)
	$(MSG) CC $@
	@mkdir -p $(@D)
	$(Q)$(CC) $(HOST_CFLAGS) -MMD -MP -o $@ $< $(LIB) $(HOST_LIBS)

# ---- the whole host suite under sanitizers: gcc's ASan + UBSan + LeakSanitizer ----
# Its own build directory; LTO off (faster builds, exact reports). The firmware images are built
# too (the FIL suites run them; avr-gcc, not instrumented). Every report goes to a log file in
# $(ASANB)/sanitizer-logs/ and also fails the process (exit 23): the run fails when any log
# exists, even for a test that only looks at an exit status. No LeakSanitizer suppression (the
# FIL harness's leak, issue 15 defect 12, is fixed: tests/unit/test_fil_core.c).
ASANB      ?= build-asan
# -Wno-format-truncation: under ASan gcc's range analysis loses the bounds it has in the normal
# build and warns of snprintf truncations there are not (the normal build keeps the warning).
ASAN_FLAGS := -fsanitize=address,undefined -fsanitize=float-cast-overflow -fno-sanitize-recover=all \
              -fno-omit-frame-pointer -Wno-format-truncation
ASAN_ENV    = ASAN_OPTIONS=detect_leaks=1:exitcode=23:log_path=$(CURDIR)/$(ASANB)/sanitizer-logs/asan \
              UBSAN_OPTIONS=halt_on_error=1:exitcode=23:print_stacktrace=1:log_path=$(CURDIR)/$(ASANB)/sanitizer-logs/ubsan

test-asan: deps
	$(Q)$(MAKE) --no-print-directory BUILD=$(ASANB) CC="$(CC) $(ASAN_FLAGS)" HOST_LTO= all
	$(Q)$(MAKE) --no-print-directory BUILD=$(ASANB) CC="$(CC) $(ASAN_FLAGS)" HOST_LTO= \
	  $(if $(wildcard firmware/firmware.mk),firmware avr-tests)
	$(Q)rm -rf $(ASANB)/sanitizer-logs && mkdir -p $(ASANB)/sanitizer-logs
	$(Q)$(ASAN_ENV) sh tests/run_suites.sh $(ASANB) quick; rc=$$?; \
	  logs=$$(ls $(ASANB)/sanitizer-logs); \
	  if [ -n "$$logs" ]; then echo "test-asan: sanitizer reports in $(ASANB)/sanitizer-logs/:"; \
	    for l in $(ASANB)/sanitizer-logs/*; do echo "--- $$l"; head -n 30 "$$l"; done; exit 1; fi; \
	  [ $$rc -eq 0 ] && echo "test-asan: no sanitizer report"

# ---- static analysis: cppcheck and clang-tidy, the checks of docs/reliability.md ----
LINT_DIRS     := common host sim
LINT_SRC      := $(call srcs_under,$(LINT_DIRS))
LINT_DEFS     := -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE
CPPCHECK_OPTS := --std=c99 --enable=warning,performance,portability --inline-suppr --error-exitcode=1 \
                 --quiet --suppress=missingIncludeSystem -I. $(LINT_DEFS) -j 2
# clang-analyzer-* (path-sensitive: null dereference, leaks, uninitialised reads, dead stores) but
# its insecureAPI group (flags every memcpy/snprintf of C99) and optin.performance.Padding
# (struct layout, not correctness); bugprone-* but style-only checks
# (parameter order, widening of constant products, strcmp used as a truth value, float
# narrowing, reserved names); from cert-*: err34-c (unchecked string-to-number), flp30-c
# (float loop counters), msc30-c (rand), str34-c (char sign extension); misc-redundant-expression.
TIDY_CHECKS   := -*,clang-analyzer-*,-clang-analyzer-security.insecureAPI.*,$\
                 -clang-analyzer-optin.performance.Padding,bugprone-*,$\
                 -bugprone-easily-swappable-parameters,-bugprone-implicit-widening-of-multiplication-result,$\
                 -bugprone-suspicious-string-compare,-bugprone-narrowing-conversions,$\
                 -bugprone-reserved-identifier,cert-err34-c,cert-flp30-c,cert-msc30-c,cert-str34-c,$\
                 misc-redundant-expression
TIDY_OPTS     := --quiet --warnings-as-errors='*' --checks='$(TIDY_CHECKS)'
LINT_JOBS     ?= 2

lint: lint-cppcheck lint-clang-tidy

lint-cppcheck:
	$(Q)cppcheck $(CPPCHECK_OPTS) $(LINT_DIRS) && echo "  cppcheck: clean on $(LINT_DIRS)"

lint-clang-tidy:
	$(Q)printf '%s\n' $(LINT_SRC) | xargs -P $(LINT_JOBS) -I{} \
	  clang-tidy $(TIDY_OPTS) {} -- -std=c99 -I. $(LINT_DEFS) $(SIMAVR_CFLAGS) 2>/dev/null && \
	  echo "  clang-tidy: clean on $(words $(LINT_SRC)) files of $(LINT_DIRS)"

-include $(shell find $(FUZZB) -name '*.d' 2>/dev/null)
