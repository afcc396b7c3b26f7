# prps: the two README commands are `make run` and `make test`; everything else is a step of theirs.
SHELL := /bin/bash
BUILD_DIR ?= build
SCENARIO ?= scenarios/vacuum_check.toml
RESULTS ?= results
JOBS ?= $(shell nproc)
PYTHON := /usr/bin/python3

# Debian 12 packages the project builds, tests and plots with (see docs/dependencies.md).
DEB_PACKAGES := build-essential cmake ninja-build ccache pkg-config \
  libeigen3-dev libtomlplusplus-dev libcli11-dev libfmt-dev nlohmann-json3-dev \
  libgtest-dev libgmock-dev libbenchmark-dev \
  libboost-dev python3 python3-numpy python3-matplotlib

.PHONY: deps configure build run test bench format clean

# Install only the packages that are missing; non-interactive so CI and fresh machines never block.
deps:
	@missing=""; for p in $(DEB_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "Installing:$$missing"; \
	  export DEBIAN_FRONTEND=noninteractive; \
	  apt-get update -q && apt-get install -y -q --no-install-recommends $$missing; \
	fi

configure: deps
	@if [ ! -f $(BUILD_DIR)/build.ninja ]; then \
	  cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release; \
	fi

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

# Build, then simulate the default scenario and write the time history, summary and plots.
run: build
	$(BUILD_DIR)/prps run $(SCENARIO) -o $(RESULTS)
	$(PYTHON) tools/plot.py $(RESULTS)

# Build, then run the whole test suite (unit, property, regression and the benchmark smoke test).
test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

bench: build
	$(BUILD_DIR)/bench/prps_bench

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD_DIR)
