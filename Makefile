# The user's interface to pistonopt. Every target installs missing Debian
# packages first (.ci/install-deps.sh; apt-get runs only when something is missing).
#
#   make run    build (Release) and optimise the base design (configs/optimise.toml) into
#               out/optimise, with plots
#   make test   build and run every test (ctest)
#   make bench  build and run every benchmark
#   make deps   install the missing Debian packages only

MAKEFLAGS += --no-print-directory

BUILD_DIR ?= build
BUILD_TYPE ?= Release
JOBS ?= $(shell nproc 2>/dev/null || echo 2)

.PHONY: all deps configure build run test bench clean

all: build

deps:
	@bash .ci/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE)

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

run: build
	$(BUILD_DIR)/pistonopt optimise configs/optimise.toml --out out/optimise --plot

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

bench: build
	@benches=$$(find $(BUILD_DIR) -maxdepth 1 -type f -name '*_benchmark' -perm -u+x | sort); \
	if [ -z "$$benches" ]; then \
	  echo "make bench: no benchmarks built yet (bench/*_benchmark.cc)"; \
	else \
	  for b in $$benches; do echo "== $$b"; $$b || exit 1; done; \
	fi

clean:
	rm -rf $(BUILD_DIR)
