# The two commands of the README:
#   make demo   installs what is missing, builds (Release) and runs the demo
#   make test   installs what is missing, builds (Release) and runs the whole suite
# and the third, a performance study of this machine (docs/performance.md):
#   make bench  installs the peers, builds and runs the benchmark suite, writes
#               bench/results/<date>-<cpu>.json and the figures in docs/figures/
#   make bench-compare BASE=a.json NEW=b.json   compares two runs (Google Benchmark's compare.py)
# BUILD_DIR, JOBS and CMAKE_ARGS can be overridden: make test CMAKE_ARGS=-DTFRAME_WERROR=ON
BUILD_DIR ?= build
JOBS ?= 2
CMAKE_ARGS ?=

# Debian 12 packages the build needs (docs/building.md says which part needs which).
PACKAGES := cmake g++ make libeigen3-dev libxsimd-dev libtbb-dev libgtest-dev libgmock-dev \
            libbenchmark-dev libcereal-dev rapidjson-dev qemu-user clang-14 libfuzzer-14-dev \
            pybind11-dev python3-dev python3-numpy python3-pytest python3-dask python3-distributed \
            liburdfdom-dev liborocos-kdl-dev libdart-dev libdart-utils-urdf-dev python3-scipy \
            python3-matplotlib liblzf-dev
# What `make bench` adds: the peers measured beside tframe and Google Benchmark's tools.
BENCH_PACKAGES := libpcl-dev libopen3d-dev python3-matplotlib libbenchmark-tools libtf2-dev
# A run of the whole suite, about 5 minutes here: each row at least 0.05 s (the paired
# rows fix their own rounds). Override: make bench BENCH_ARGS=--benchmark_filter=^pair/
BENCH_ARGS ?= --benchmark_min_time=0.05
# <date>-<cpu>: "2026-12-15-intel-xeon" from /proc/cpuinfo's model name.
BENCH_CPU = $(shell sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -n 1 | \
              sed -e 's/(R)//g' -e 's/(TM)//g' -e 's/@.*//' -e 's/ [Pp]rocessor//' -e 's/ CPU//' | tr 'A-Z' 'a-z' | \
              sed -e 's/[^a-z0-9][^a-z0-9]*/-/g' -e 's/^-//' -e 's/-$$//')
# (evaluated once, so a run across midnight writes and plots one file; override BENCH_JSON=…)
ifndef BENCH_JSON
BENCH_JSON := bench/results/$(shell date -u +%F)-$(or $(BENCH_CPU),cpu).json
endif

.PHONY: demo test deps configure build clean bench bench-deps bench-compare test-aarch64 deps-aarch64

demo: build
	$(BUILD_DIR)/examples/robot_conveyor
	@echo
	$(BUILD_DIR)/examples/ur5_trajectory
	@echo
	$(BUILD_DIR)/src/tframe info examples/data/bunny.ply
	$(BUILD_DIR)/src/tframe transform examples/data/bunny.ply $(BUILD_DIR)/bunny_in_world.ply \
	    --chain examples/data/scanner_chain.json --frame scanner --base world
	$(BUILD_DIR)/src/tframe info $(BUILD_DIR)/bunny_in_world.ply
	@echo
	$(BUILD_DIR)/examples/deskew_scan
	@echo
	@echo "A mobile manipulator's wrist LiDAR in the world, with its velocity (docs/frame_graph.md):"
	$(BUILD_DIR)/src/tframe lookup examples/data/manipulator.json --frame lidar --base world \
	    --at examples/data/lidar_times.csv --quiet | cut -d, -f1-4,9-11

# A test that hangs (a FIFO read, say) is stopped after 15 minutes (the longest takes
# about 2, under qemu); tests/CMakeLists.txt gives the fuzzers and corpora their own.
test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure --timeout 900 -j $(JOBS)

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

configure: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release $(CMAKE_ARGS)

# Installs the missing packages of a list with apt-get when run as root; otherwise prints
# the command.
define install_missing
@missing=$$(for p in $(1); do \
    dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q '^install ok installed' || echo $$p; \
  done); \
if [ -n "$$missing" ]; then \
  if [ "$$(id -u)" = 0 ]; then \
    echo "tframe: installing $$missing"; \
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing; \
  else \
    echo "tframe: missing Debian packages:$$(printf ' %s' $$missing)"; \
    echo "Install them as root, then run make again:"; \
    echo "  sudo apt-get install -y --no-install-recommends$$(printf ' %s' $$missing)"; \
    exit 1; \
  fi; \
fi
endef

deps:
	$(call install_missing,$(PACKAGES))

# aarch64, cross-built and tested under qemu-aarch64 (docs/building.md, "Cross-building for
# aarch64"): the cross compiler, and the arm64 builds of the libraries tframe links (the
# architecture-free headers, Eigen, cereal, RapidJSON, come with `deps`).
AARCH64_BUILD_DIR ?= build-aarch64
AARCH64_PACKAGES := g++-aarch64-linux-gnu qemu-user libtbb-dev:arm64 libxsimd-dev:arm64 liburdfdom-dev:arm64 liblzf-dev:arm64 \
                    libgtest-dev:arm64 liborocos-kdl-dev:arm64
# What runs under qemu (ctest arguments): everything but the tests listed out in
# docs/building.md (limits on the tool's address space and time, which under qemu bound
# qemu's own; the consumer's x86 flags), sizes beyond a million skipped.
AARCH64_CTEST_ARGS ?= -LE robustness -E '^consumer\.find_package$$|^FkCommand\.ARobotOfThousandsOfJointsStreamsInBoundedMemory$$'

# (The architecture first, then one apt-get for both lists: one `apt-get update`, not two.)
deps-aarch64:
	@if ! dpkg --print-foreign-architectures | grep -qx arm64; then \
	  if [ "$$(id -u)" = 0 ]; then echo "tframe: dpkg --add-architecture arm64"; dpkg --add-architecture arm64; \
	  else echo "tframe: run as root: dpkg --add-architecture arm64, then make test-aarch64 again"; exit 1; fi; \
	fi
	$(call install_missing,$(PACKAGES) $(AARCH64_PACKAGES))

# The whole C++ suite on the NEON and scalar paths, the test programs and the tool run by
# qemu-aarch64 (cmake/aarch64-linux-gnu.cmake's CMAKE_CROSSCOMPILING_EMULATOR).
test-aarch64: deps-aarch64
	cmake -S . -B $(AARCH64_BUILD_DIR) -DCMAKE_TOOLCHAIN_FILE=cmake/aarch64-linux-gnu.cmake -DCMAKE_BUILD_TYPE=Release $(CMAKE_ARGS)
	cmake --build $(AARCH64_BUILD_DIR) -j $(JOBS)
	TFRAME_TEST_LARGE=0 ctest --test-dir $(AARCH64_BUILD_DIR) --output-on-failure --timeout 600 -j $(JOBS) $(AARCH64_CTEST_ARGS)

bench-deps:
	$(call install_missing,$(sort $(PACKAGES) $(BENCH_PACKAGES)))

# Configures again (CMake then finds the peers just installed), builds the benchmark only.
bench: bench-deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release $(CMAKE_ARGS)
	cmake --build $(BUILD_DIR) --target tframe_bench -j $(JOBS)
	@mkdir -p bench/results
	$(BUILD_DIR)/bench/tframe_bench $(BENCH_ARGS) --benchmark_out_format=json --benchmark_out=$(BENCH_JSON)
	/usr/bin/python3 bench/plot.py $(BENCH_JSON)
	@echo "tframe: results in $(BENCH_JSON), figures in docs/figures/"

bench-compare:
	@if [ -z "$(BASE)" ] || [ -z "$(NEW)" ]; then echo "usage: make bench-compare BASE=a.json NEW=b.json"; exit 1; fi
	$(call install_missing,libbenchmark-tools)
	/usr/bin/python3 /usr/share/benchmark/compare.py benchmarks $(BASE) $(NEW)

clean:
	rm -rf $(BUILD_DIR)
