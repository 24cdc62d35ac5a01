# covey — top-level entry points. `make demo` and `make test` work on a fresh Debian machine:
# they install missing packages (as root), configure, build and run.

BUILD      ?= build
SAN_BUILD  ?= build-sanitize
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 30
JOBS       ?= $(shell nproc)
CMAKE_ARGS ?=

# Debian packages the build needs. libtorch-dev is for the learning code (COVEY_WITH_TORCH);
# libopenblas-dev must back it (Debian's reference BLAS makes LibTorch about 5x slower).
# libjs-chart.js is the charting library covey report inlines into its pages; chromium opens
# them headless in the browser test (python3 drives it).
# pybind11-dev, python3-dev and python3-numpy build the Python package; python3-pytest tests it,
# python3-venv and python3-wheel test installing it with pip into a virtual environment.
# zlib1g-dev gives the exported policy file its CRC-32; libssl-dev (OpenSSL's libcrypto) the
# SHA-256 of a checkpoint's files.
PACKAGES := g++ cmake make pkg-config libtomlplusplus-dev libcli11-dev nlohmann-json3-dev zlib1g-dev libssl-dev \
            libgtest-dev libbenchmark-dev libopenblas-dev libtorch-dev libjs-chart.js python3 chromium \
            pybind11-dev python3-dev python3-numpy python3-pytest python3-venv python3-wheel

.PHONY: all deps configure build demo test sanitize fuzz soak bench check-learning check-results clean

all: build

deps:
	@missing=""; for p in $(PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "installing:$$missing"; \
	    apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q $$missing; \
	  else \
	    echo "covey needs these Debian packages:$$missing"; \
	    echo "install them with:  sudo apt-get install -y$$missing"; \
	    exit 1; \
	  fi; \
	fi

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_ARGS)

configure: deps $(BUILD)/CMakeCache.txt

build: configure
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	@./scripts/demo.sh $(BUILD)

test: configure
	cmake --build $(BUILD) -j $(JOBS)
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# ASan + UBSan, one build: the simulation tests, then the covey program with the learning code
# through short training runs (scripts/sanitized_training.sh). LibTorch itself is not built with
# the sanitizers, so the learning tests stay out: their time goes to LibTorch's kernels. One build
# compiles the simulation library once (two builds compiled it twice: a third of CI's time), and
# -g1 keeps the line tables a sanitizer's stack trace needs without the rest of the debug info.
sanitize: deps
	cmake -S . -B $(SAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG" \
	  -DCOVEY_SANITIZE=ON -DCOVEY_BUILD_BENCH=OFF -DCOVEY_BUILD_PYTHON=OFF $(CMAKE_ARGS)
	cmake --build $(SAN_BUILD) -j $(JOBS) --target covey covey_tests
	cd $(SAN_BUILD) && ctest --output-on-failure -j $(JOBS) -L simulation
	./scripts/sanitized_training.sh $(SAN_BUILD)

# The fuzz harnesses (fuzz/): clang's libFuzzer with ASan and UBSan over the simulation and config
# layers (no LibTorch), each run FUZZ_SECONDS, JOBS of them at a time (scripts/fuzz.sh; docs/fuzzing.md).
fuzz: deps
	@command -v clang++ > /dev/null && [ -n "$$(ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a 2>/dev/null)" ] || { \
	  if [ "$$(id -u)" = 0 ]; then apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q clang libclang-rt-dev; \
	  else echo "make fuzz needs clang and libFuzzer: sudo apt-get install -y clang libclang-rt-dev"; exit 1; fi; }
	cmake -S . -B $(FUZZ_BUILD) -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1" -DCOVEY_BUILD_FUZZ=ON -DCOVEY_WITH_TORCH=OFF -DCOVEY_BUILD_TESTS=OFF \
	  -DCOVEY_BUILD_BENCH=OFF -DCOVEY_BUILD_PYTHON=OFF $(CMAKE_ARGS)
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target covey_fuzzers
	FUZZ_JOBS=$(JOBS) ./scripts/fuzz.sh $(FUZZ_BUILD) $(FUZZ_SECONDS)

# An hour of MAPPO on simple_spread and of NetIA2C on a CACC platoon side by side, resident memory
# and open files sampled every minute; fails when either grows after warm-up (scripts/soak.sh).
soak: build
	./scripts/soak.sh $(BUILD)

bench: build
	$(BUILD)/covey bench env --env mpe/simple_spread --threads 2
	$(BUILD)/covey bench env --env mpe/simple_tag --threads 2
	$(BUILD)/covey bench train --config configs/mappo_simple_spread.toml
	$(BUILD)/covey_learn_bench --benchmark_min_time=0.3 --benchmark_filter=threads:1

# Learning thresholds (minutes, not part of `make test`); resumes where an earlier call stopped.
check-learning: build
	@status=0; ./scripts/check_learning.sh $(BUILD) || status=1; \
	  ./scripts/check_learning_cacc.sh $(BUILD) || status=1; exit $$status

# One cheap row of each committed study, re-made by its own command and compared with the table
# (minutes; outputs kept in runs/check-results/, so a second call only re-compares).
check-results: build
	./scripts/check_results.sh $(BUILD)

clean:
	rm -rf $(BUILD) $(SAN_BUILD)
