# ftncfm front door. `make demo` and `make test` each do all set-up on a fresh Debian 12 machine.
# Build settings can be overridden: make test JOBS=1 BUILD_DIR=build_x DEVEL_DIR=devel_x PACKAGES="a;b"
SHELL := /bin/bash
JOBS ?= 2
BUILD_DIR ?= build
DEVEL_DIR ?= devel
BUILD_TYPE ?= Release
# Empty builds every package; a ;-list builds only those (and what they need must be in it).
PACKAGES ?=
export PYENV_VERSION := system
export ROS_BUILD_DIR := $(CURDIR)/$(BUILD_DIR)
export ROS_DEVEL_DIR := $(CURDIR)/$(DEVEL_DIR)
export OMP_WAIT_POLICY ?= PASSIVE

CATKIN_ARGS = --build $(BUILD_DIR) -DCATKIN_DEVEL_PREFIX=$(CURDIR)/$(DEVEL_DIR) \
  -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) -DPYTHON_EXECUTABLE=/usr/bin/python3 \
  -DPython3_EXECUTABLE=/usr/bin/python3 -DCATKIN_WHITELIST_PACKAGES='$(PACKAGES)' -j$(JOBS)

.PHONY: setup build demo test check-install bench baseline tables pipeline-time scaling fuzz lint format clean
setup:
	@bash scripts/setup.sh

# The devel space's Python folder exists before the first configure: catkin writes the test
# environment (build/catkin_generated/setup_cached.sh) with only the folders that exist then, and
# a clean clone's Python rostests would not find the generated messages.
build: setup
	@mkdir -p $(DEVEL_DIR)/lib/python3/dist-packages
	@bash scripts/with-ros.sh catkin_make $(CATKIN_ARGS)

demo: build
	@bash scripts/with-ros.sh bash scripts/demo.sh

test: build
	@bash scripts/with-ros.sh bash scripts/run-tests.sh $(BUILD_DIR) $(CATKIN_ARGS)

# catkin_make install into install/, then a package outside the workspace built against it alone.
check-install: build
	@bash scripts/with-ros.sh bash scripts/check-install.sh $(BUILD_DIR) $(CATKIN_ARGS)

bench: build
	@bash scripts/with-ros.sh bash scripts/bench.sh

# The full-data baseline study (resumable; hours on 2 cores): docs/results/full_data.json.
baseline: build
	@bash scripts/with-ros.sh bash scripts/full_data_baseline.sh

# The paper's tables on the benchmark (resumable; hours on 2 cores; PHASE=1|2|all, default 1):
# docs/results/tables.json, the tables in docs/results.md, plots in docs/images (docs/tables.md).
tables: build
	@bash scripts/with-ros.sh bash scripts/tables.sh

# Issue 16's end-to-end budget: distill.launch on the benchmark set, the 5 % coreset then the
# full-data policy (about 1 h on 2 cores, alone): docs/results/pipeline_time.{json,md}.
pipeline-time: build
	@bash scripts/with-ros.sh bash scripts/pipeline_time.sh

# How each stage's cost grows: the same pipeline (no full-data training) at 1x, 2x and 4x the
# benchmark's episodes (hours on 2 cores, resumable): docs/results/scaling.{json,md}.
scaling: build
	@bash scripts/with-ros.sh bash scripts/scaling.sh

# libFuzzer (Debian's clang) over ingest's message decoding for FUZZ_SECONDS (default 300);
# `make test` runs the bounded seeded version (docs/reliability.md).
fuzz: build
	@bash scripts/with-ros.sh bash scripts/fuzz-ingest.sh $(BUILD_DIR) $(DEVEL_DIR)

lint: setup
	@bash scripts/with-ros.sh catkin_lint -W1 src

format:
	@find src -name '*.cpp' -o -name '*.h' | xargs clang-format -i

clean:
	rm -rf $(BUILD_DIR) $(DEVEL_DIR) install
