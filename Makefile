# The user's interface to pistonopt. Every target installs missing Debian
# packages first (.ci/install-deps.sh; apt-get runs only when something is missing).
#
#   make run    build (Release) and optimise the base design (configs/optimise.toml) into
#               out/optimise, with plots
#   make test   build and run every test, each once: in the Release build the verification
#               studies, the slow tests and the scripts (Python, MPI, browser; install_example
#               installs into a temporary prefix and builds and runs examples/cpp against it),
#               then the unit tests under AddressSanitizer + UndefinedBehaviorSanitizer (clang,
#               $(SAN_BUILD_DIR)) and each libFuzzer target for $(FUZZ_TIME) s
#               (docs/robustness.md); make check is the same
#   make check-sanitize   only the sanitizer build and its unit tests
#   make fuzz   only the fuzzing (FUZZ_TIME=600 make fuzz for a longer session)
#   make install   build and install into PREFIX (make install PREFIX=DIR; default /usr/local):
#               bin/pistonopt, the libraries and headers, the CMake package (find_package(pistonopt)),
#               the plot scripts and the MPI plug-in
#   make bench  build and run every benchmark
#   make baselines   run every benchmark and keep its raw results as
#               bench/baselines/<benchmark>.json (Google Benchmark's JSON), and
#               bench/warm_start.py's runs as bench/baselines/warm_start.json
#   make deps   install the missing Debian packages only

MAKEFLAGS += --no-print-directory
SHELL := /bin/bash

BUILD_DIR ?= build
BUILD_TYPE ?= Release
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
PREFIX ?= /usr/local
# The unit-label tests are built and run in the sanitizer build only (each test
# runs once in make test); UNIT_TESTS=ON builds them in $(BUILD_DIR) too.
UNIT_TESTS ?= OFF

# The sanitizer and fuzzing build: clang, ASan + UBSan (every UB report fatal),
# libFuzzer coverage of the input-reading libraries, -O1 without debug info (quick to build, ~2x slower to run),
# no benchmarks or examples.
SAN_BUILD_DIR ?= build-asan
SAN_CMAKE_FLAGS = -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" \
                  -DCMAKE_CXX_COMPILER=clang++ -DPISTONOPT_SANITIZE=ON -DPISTONOPT_FUZZ=ON \
                  -DPISTONOPT_BUILD_BENCHMARKS=OFF -DPISTONOPT_BUILD_EXAMPLES=OFF \
                  -DPISTONOPT_BUILD_PYTHON=OFF -DPISTONOPT_MPI=OFF
SAN_ENV = ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1
# Seconds of fuzzing per target in make test, and libFuzzer's seed (fixed: CI is
# repeatable; the corpus grows in $(SAN_BUILD_DIR)/fuzz-corpus between local runs).
FUZZ_TIME ?= 10
FUZZ_SEED ?= 1
FUZZ_TARGETS = config pressure_table

.PHONY: all deps configure build install run test check check-sanitize san-build fuzz fuzz-run bench baselines clean

all: build

deps:
	@bash .ci/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) -DPISTONOPT_UNIT_TESTS=$(UNIT_TESTS)

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

install: build
	cmake --install $(BUILD_DIR) --prefix $(PREFIX)

run: build
	$(BUILD_DIR)/pistonopt optimise configs/optimise.toml --out out/optimise --plot

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)
	@$(MAKE) check-sanitize
	@$(MAKE) fuzz-run

check: test

san-build: deps
	cmake -S . -B $(SAN_BUILD_DIR) $(SAN_CMAKE_FLAGS)
	cmake --build $(SAN_BUILD_DIR) -j $(JOBS)

# The unit-label tests under ASan + UBSan; not the "slow" label's: whole
# optimisations and Pareto fronts of the piston (30-300 simulations each) and the
# bitwise-determinism runs. The simulations run ~10x slower here and exercise no
# code the other tests leave out; the release build runs them all.
check-sanitize: san-build
	cd $(SAN_BUILD_DIR) && $(SAN_ENV) ctest -L unit --output-on-failure -j $(JOBS)

# Each fuzz target for FUZZ_TIME seconds from the seeds (configs/ and
# tests/fuzz/seeds/), the targets side by side; a crash stops make with the input saved as
# $(SAN_BUILD_DIR)/fuzz-<target>-crash-<hash>: add it to tests/fuzz/regressions/<target>/.
fuzz: san-build
	@$(MAKE) fuzz-run

# The fuzzing of an existing sanitizer build (make test's last part).
fuzz-run:
	@for target in $(FUZZ_TARGETS); do \
	  corpus=$(SAN_BUILD_DIR)/fuzz-corpus/$$target; log=$(SAN_BUILD_DIR)/fuzz-$$target.log; \
	  mkdir -p $$corpus || exit 1; \
	  echo "== fuzzing $$target for $(FUZZ_TIME) s (log: $$log)"; \
	  $(SAN_ENV) $(SAN_BUILD_DIR)/$${target}_fuzzer -max_total_time=$(FUZZ_TIME) \
	      -seed=$(FUZZ_SEED) -max_len=4096 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
	      -artifact_prefix=$(SAN_BUILD_DIR)/fuzz-$$target- \
	      $$corpus tests/fuzz/seeds/$$target configs tests/fuzz/regressions/$$target \
	      > $$log 2>&1 & \
	  pids="$$pids $$!"; \
	done; \
	failed=0; set -- $$pids; \
	for target in $(FUZZ_TARGETS); do \
	  log=$(SAN_BUILD_DIR)/fuzz-$$target.log; \
	  if wait $$1; then \
	    echo "== $$target:"; \
	    grep -E '^(stat::number_of_executed_units|stat::new_units_added|#[0-9]+ +DONE)' $$log; \
	  else \
	    tail -n 60 $$log; echo "make fuzz: $$target failed: the input is $(SAN_BUILD_DIR)/fuzz-$$target-*"; \
	    failed=1; \
	  fi; \
	  shift; \
	done; \
	exit $$failed

bench: build
	@benches=$$(find $(BUILD_DIR) -maxdepth 1 -type f -name '*_benchmark' -perm -u+x | sort); \
	if [ -z "$$benches" ]; then \
	  echo "make bench: no benchmarks built yet (bench/*_benchmark.cc)"; \
	else \
	  for b in $$benches; do echo "== $$b"; $$b || exit 1; done; \
	fi

BENCH_REPETITIONS ?= 5
# Each repetition runs the shipped optimisation and the three Pareto files twice (minutes).
WARM_START_REPETITIONS ?= 1
baselines: build
	@mkdir -p bench/baselines
	@for b in $$(find $(BUILD_DIR) -maxdepth 1 -type f -name '*_benchmark' -perm -u+x | sort); do \
	  name=$$(basename $$b); echo "== $$name -> bench/baselines/$$name.json"; \
	  $$b --benchmark_repetitions=$(BENCH_REPETITIONS) --benchmark_report_aggregates_only=true \
	      --benchmark_out=bench/baselines/$$name.json --benchmark_out_format=json || exit 1; \
	done
	@echo "== warm starts -> bench/baselines/warm_start.json"
	@python3 bench/warm_start.py --build $(BUILD_DIR) --repeat $(WARM_START_REPETITIONS) \
	    --out bench/baselines/warm_start.json

clean:
	rm -rf $(BUILD_DIR) $(SAN_BUILD_DIR)
