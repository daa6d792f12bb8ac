# Thin wrapper over the CMake presets. The two commands a new user types:
#   make demo   set up, build, run the main job (the simulated robot through the estimator)
#   make test   set up, build, run every test (release, ASan+UBSan, aarch64 under qemu-user)
JOBS ?= 2
DEMO_SCENARIO ?= exp1
DEMO_SECONDS ?= 300
OUT ?= out/demo
# Experiment 2 (Table III's logs) after it, with the FOG; the camera smaller and slower than
# exp1's (rendering 44 minutes of logs at 512 x 512, 10 Hz would take most of an hour).
# DEMO_LOGS= skips them.
DEMO_LOGS ?= log1 log2 log3 log4 log5
LOG_CAMERA ?= --camera-size 256x256 --camera-rate 5
# Debian's interpreter, where setup.sh installs matplotlib (a pyenv python3 on PATH may lack it).
PYTHON ?= /usr/bin/python3

.PHONY: all setup build demo test test-release test-asan test-aarch64 test-fuzz test-hil lint format bench clean

all: build

setup:
	bash scripts/setup.sh

build-%:
	cmake --preset $* >/dev/null
	cmake --build --preset $* -j $(JOBS)

build: setup build-release

# Experiment 1 (paper §VII-A) for 5 minutes with both IMUs, the four configurations beside
# Table II: the table on the terminal, and out/demo/report.md with results.json, trajectories and
# plots. Then Experiment 2: log1..log5 with IMU-LO, IMU-LO-AICP and IMU-LO-VO-AICP, each in
# out/demo/logN, and their eq. 11 errors beside Fig. 10 in out/demo/fig10.md and fig10.png.
demo: setup build-release
	mkdir -p $(OUT)
	./build/release/bin/legato-sim run --scenario $(DEMO_SCENARIO) --duration $(DEMO_SECONDS) \
	  --imu both --out $(OUT)
	$(PYTHON) hil_tests/eval/plot_run.py $(OUT)
	for log in $(DEMO_LOGS); do \
	  ./build/release/bin/legato-sim run --scenario $$log --imu fog \
	    --configs imu-lo,imu-lo-aicp,imu-lo-vo-aicp $(LOG_CAMERA) --out $(OUT)/$$log \
	  && $(PYTHON) hil_tests/eval/plot_run.py $(OUT)/$$log || exit 1; \
	done
	if [ -n "$(DEMO_LOGS)" ]; then $(PYTHON) hil_tests/eval/fig10_table.py $(OUT); fi
	@echo "make demo: report in $(OUT)/report.md; Experiment 2 in $(OUT)/fig10.md"

# The HIL VM (qemu runs one vCPU; scripts/test_hil.sh) starts as soon as the release build is
# done and runs beside all the rest: the release tests, lint, the asan and aarch64 builds and
# tests, the fuzzer. Under TCG the guest's clock counts instructions while it runs (run_in_vm.sh
# --icount), so the load on the host slows the VM down; it can make only the guest's wake-ups
# from idle late (hil_tests/vm/README.md, "Guest time"). Its output is shown at the end, then
# the wall time of each step and of the HIL's two VMs; when a step beside it fails, the VM is
# stopped.
test: setup build-release
	@hil_log=build/release/hil.log; \
	setsid bash scripts/test_hil.sh >$$hil_log 2>&1 & hil_pid=$$!; \
	trap 'kill -TERM -'$$hil_pid' 2>/dev/null' INT TERM; \
	rest=0; times=""; \
	for step in test-release lint test-asan test-aarch64 test-fuzz; do \
	  t0=$$(date +%s); $(MAKE) --no-print-directory $$step || { rest=$$?; break; }; \
	  times="$$times $$step $$(( $$(date +%s) - t0 )) s,"; \
	done; \
	if [ $$rest != 0 ]; then kill -TERM -$$hil_pid 2>/dev/null || true; fi; \
	hil=0; wait $$hil_pid || hil=$$?; \
	echo "--- HIL, generic and PREEMPT_RT kernels (ran beside the other steps) ---"; cat $$hil_log; \
	echo "make test: wall time of each step after the release build:$${times%,};" \
	  "the HIL beside them: $$(grep -o '[a-z]* kernel: [0-9]* s wall' $$hil_log | paste -sd, - | sed 's/,/, /g')"; \
	[ $$rest = 0 ] || { echo "make test: a step failed (above); the HIL VM was stopped" >&2; exit 1; }; \
	[ $$hil = 0 ] || { echo "make test: the HIL tests failed" >&2; exit 1; }
	@echo "make test: release, lint, asan, aarch64, fuzz, hil + net (generic + PREEMPT_RT kernels) all passed"

test-release: build-release
	ctest --preset release

test-asan: build-asan
	ctest --preset asan

test-aarch64: build-aarch64
	ctest --preset aarch64

# The perception link's decoder under libFuzzer (clang, ASan + UBSan), a fixed number of runs.
test-fuzz: setup
	bash scripts/fuzz_wire.sh

# Hardware-in-the-loop: the tests labelled hil and net inside a qemu VM with vcan, on the generic
# and the PREEMPT_RT kernel (scripts/test_hil.sh says which run where).
export HIL_KERNELS HIL_RT_EXCLUDE
test-hil: build-release
	bash scripts/test_hil.sh

# Formatting and static analysis of the project's own sources.
lint: build-release
	bash scripts/lint.sh

format:
	git ls-files '*.cpp' '*.hpp' | xargs clang-format -i

bench: setup build-release
	./build/release/bin/legato-bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

clean:
	rm -rf build out
