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

.PHONY: all setup build demo test test-release test-asan test-aarch64 test-fuzz test-hil test-hil-lint lint format bench clean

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

test: setup test-release test-asan test-aarch64 test-fuzz test-hil-lint
	@echo "make test: release, asan, aarch64, fuzz, hil + net (generic + PREEMPT_RT kernels) and lint all passed"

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

# make test's last step: the HIL VM (qemu runs one vCPU) and clang-tidy (two at a time) at once.
# Under TCG the guest's clock counts instructions (run_in_vm.sh --icount), so the
# load lint puts on the host slows the VM down without making it late. lint's output is shown
# when both are done.
test-hil-lint: build-release
	@mkdir -p build/release; \
	bash scripts/lint.sh >build/release/lint.log 2>&1 & lint_pid=$$!; \
	hil=0; bash scripts/test_hil.sh || hil=$$?; \
	lint=0; wait $$lint_pid || lint=$$?; \
	echo "--- lint (ran beside the HIL VM) ---"; cat build/release/lint.log; \
	[ $$hil = 0 ] || { echo "make test-hil-lint: the HIL tests failed" >&2; exit 1; }; \
	[ $$lint = 0 ] || { echo "make test-hil-lint: lint failed" >&2; exit 1; }

# Formatting and static analysis of the project's own sources.
lint: build-release
	bash scripts/lint.sh

format:
	git ls-files '*.cpp' '*.hpp' | xargs clang-format -i

bench: setup build-release
	./build/release/bin/legato-bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

clean:
	rm -rf build out
