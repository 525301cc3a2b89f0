# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
# The two set-up commands: `make demo` and `make test`. Both install what is missing (Debian
# packages, data), configure and build with two jobs, then run.
BUILD ?= build
JOBS ?= 2
RANKS ?= 2
MPIEXEC = mpiexec --oversubscribe $(if $(filter 0,$(shell id -u)),--allow-run-as-root,)

.PHONY: all deps configure build demo test bench-core bench-mpi bench-threshold \
  bench-scale bench-accuracy bench-effects bench-insitu bench-peers bench-slopes study \
  test-sanitize clean

all: build

deps:
	@scripts/install-deps.sh

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

configure: $(BUILD)/CMakeCache.txt

build: deps configure
	cmake --build $(BUILD) -j$(JOBS)

demo: build
	$(MPIEXEC) -n $(RANKS) $(BUILD)/bin/hvr-render --mode hybrid --output hvr-demo.png \
	  --timings hvr-demo-timings.json
	@echo "wrote hvr-demo.png and hvr-demo-timings.json"

test: build
	cd $(BUILD) && ctest --output-on-failure -j1

# The worklet, filter and MPI tests, the robustness suite and pvbatch under ASan+UBSan, in a build
# of their own. pvbatch is not instrumented: it preloads the sanitizer runtimes for the plugin.
# The instrumented code runs several times slower, so every test's time limit is raised.
SANITIZE_BUILD ?= build-sanitize
SANITIZE_TIMEOUT_SCALE ?= 5
SANITIZE_FLAGS = -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
SANITIZE_ENV = ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1
test-sanitize: deps
	cmake -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCMAKE_C_FLAGS="$(SANITIZE_FLAGS)" -DCMAKE_CXX_FLAGS="$(SANITIZE_FLAGS)" \
	  -DCMAKE_EXE_LINKER_FLAGS="$(SANITIZE_FLAGS)" -DCMAKE_SHARED_LINKER_FLAGS="$(SANITIZE_FLAGS)" \
	  -DHVR_TEST_TIMEOUT_SCALE=$(SANITIZE_TIMEOUT_SCALE)
	cmake --build $(SANITIZE_BUILD) -j$(JOBS)
	cd $(SANITIZE_BUILD) && $(SANITIZE_ENV) ctest --output-on-failure -j1 --timeout 3000 \
	  -R '^(UnitTestWorklets|UnitTestFilter|UnitTestRobustness|TestDistributed|Robustness)\.'
	cd $(SANITIZE_BUILD) && $(SANITIZE_ENV) \
	  LD_PRELOAD=$$(gcc -print-file-name=libasan.so):$$(gcc -print-file-name=libubsan.so) \
	  ctest --output-on-failure -j1 --timeout 3000 -R '^TestPvbatch\.'

bench-core: build
	$(BUILD)/bin/hvr-bench-core --output bench-core.json

bench-mpi: build
	scripts/bench-mpi.sh $(BUILD) bench-mpi.json

bench-threshold: build
	$(MPIEXEC) -n $(RANKS) $(BUILD)/bin/hvr-bench-threshold --output bench-threshold.json

bench-scale: build
	/usr/bin/python3 scripts/bench-scale.py --build $(BUILD) --output bench-scale.json

bench-effects: build
	/usr/bin/python3 scripts/bench-effects.py --build $(BUILD) --output bench-effects.json

bench-accuracy: build
	/usr/bin/python3 scripts/bench-accuracy.py --build $(BUILD) --output bench-accuracy.json

# The strongly graded mesh of make bench-peers, generated with gmsh (about 30 s).
DATA ?= .cache/data
$(DATA)/graded-cylinder.vtu: scripts/graded-mesh.py | deps
	/usr/bin/python3 scripts/graded-mesh.py --quiet --output $@

# HVR beside ParaView's own volume mappers (about 15 minutes here; pvbatch under Xvfb).
bench-peers: build $(DATA)/graded-cylinder.vtu
	/usr/bin/python3 scripts/bench-peers.py --build $(BUILD) --graded $(DATA)/graded-cylinder.vtu \
	  --output bench-peers.json --markdown bench-peers.md --images docs/images

# How the time grows with tetrahedra, pixels and samples per ray (a 62 M-tetrahedron render
# needs about 7 GB).
bench-slopes: build
	/usr/bin/python3 scripts/bench-slopes.py --build $(BUILD) --output bench-slopes.json

bench-insitu: build
	/usr/bin/python3 scripts/bench-insitu.py --build $(BUILD) --output bench-insitu.json

study: build
	/usr/bin/python3 scripts/study.py --build $(BUILD) --json study.json --doc docs/study.md \
	  --images docs/images

clean:
	rm -rf $(BUILD)
