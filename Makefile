# The two commands of the README:
#   make demo   installs what is missing, builds (Release) and runs the demo
#   make test   installs what is missing, builds (Release) and runs the whole suite
# BUILD_DIR, JOBS and CMAKE_ARGS can be overridden: make test CMAKE_ARGS=-DTFRAME_WERROR=ON
BUILD_DIR ?= build
JOBS ?= 2
CMAKE_ARGS ?=

# Debian 12 packages the build needs (docs/building.md says which part needs which).
PACKAGES := cmake g++ make libeigen3-dev libxsimd-dev libtbb-dev libgtest-dev libgmock-dev \
            libbenchmark-dev libcereal-dev rapidjson-dev qemu-user clang-14 libfuzzer-14-dev \
            pybind11-dev python3-dev python3-numpy python3-pytest python3-dask python3-distributed \
            liburdfdom-dev liborocos-kdl-dev python3-scipy

.PHONY: demo test deps configure build clean

demo: build
	$(BUILD_DIR)/examples/robot_conveyor
	@echo
	$(BUILD_DIR)/examples/ur5_trajectory
	@echo
	$(BUILD_DIR)/src/tframe info examples/data/bunny.ply
	$(BUILD_DIR)/src/tframe transform examples/data/bunny.ply $(BUILD_DIR)/bunny_in_world.ply \
	    --chain examples/data/scanner_chain.json --from scanner --to world
	$(BUILD_DIR)/src/tframe info $(BUILD_DIR)/bunny_in_world.ply
	@echo
	$(BUILD_DIR)/examples/deskew_scan

test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

configure: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release $(CMAKE_ARGS)

# Installs missing packages with apt-get when run as root; otherwise prints the command.
deps:
	@missing=$$(for p in $(PACKAGES); do \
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

clean:
	rm -rf $(BUILD_DIR)
