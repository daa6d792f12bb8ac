# Thin wrapper over the CMake presets. The two commands a new user types:
#   make demo   set up, build, run the main job (the simulated robot through the estimator)
#   make test   set up, build, run every test (release, ASan+UBSan, aarch64 under qemu-user)
JOBS ?= 2
DEMO_SCENARIO ?= exp1
DEMO_SECONDS ?= 300
OUT ?= out/demo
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

# Experiment 1 (paper §VII-A) for 5 minutes with both IMUs: the table on the terminal, and
# out/demo/report.md with results.json, trajectories and plots.
demo: setup build-release
	mkdir -p $(OUT)
	./build/release/bin/legato-sim run --scenario $(DEMO_SCENARIO) --duration $(DEMO_SECONDS) \
	  --imu both --out $(OUT)
	$(PYTHON) hil_tests/eval/plot_run.py $(OUT)
	@echo "make demo: report in $(OUT)/report.md"

test: setup test-release test-asan test-aarch64 test-fuzz test-hil lint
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

# Hardware-in-the-loop: the tests labelled hil (CAN) and net (the perception link over netem)
# inside a qemu VM that boots Debian's kernel with
# vcan (this host's kernel has no CAN), once with the generic and once with the PREEMPT_RT kernel.
# The whole checkout is shared (not only the build): the guest mounts tmpfs on /tmp and /root,
# which would hide the test scripts of a checkout that lives there.
# The PREEMPT_RT run leaves out the two protocol tests whose outcome the kernel cannot change
# (CANopen decoding, can-utils interop) and the VO one (legato-perception over the link: its
# outcome rests on the estimator and the link, tested on both kernels by hil_rig_estimate and
# the net tests); they run on the generic kernel. For CI's time budget.
HIL_KERNELS ?= generic rt
HIL_RT_EXCLUDE ?= hil_rig_canopen|hil_rig_can_utils|hil_rig_vo
test-hil: build-release
	for k in $(HIL_KERNELS); do \
	  if [ $$k = rt ]; then ex='$(HIL_RT_EXCLUDE)'; else ex='^$$'; fi; \
	  hil_tests/vm/run_in_vm.sh --kernel $$k --share $(CURDIR) \
	    --run-dir $(CURDIR)/build/release/hil_vm --timeout 1500 -- \
	    ctest --test-dir build/release -L 'hil|net' -E "$$ex" --output-on-failure \
	    --no-tests=error || exit 1; \
	done

# Formatting and static analysis of the project's own sources.
lint: build-release
	bash scripts/lint.sh

format:
	git ls-files '*.cpp' '*.hpp' | xargs clang-format -i

bench: setup build-release
	./build/release/bin/legato-bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

clean:
	rm -rf build out
