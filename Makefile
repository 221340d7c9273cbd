# haf_grasp developer entry points. See README.md.
#   make demo   install missing packages, build, detect grasps on a cloud, write out/demo.png
#   make test   install missing packages, build, run every test
#   make bench  detection and planning benchmarks on the shared Kinect clouds (numbers in README.md)
#   make model  retrain data/model from scratch (<= 60 min; command and seed in data/model/MANIFEST.md)
#   make model-quick  the same pipeline at small scale (<= 3 min) into out/model_quick
#   make test-sanitize  every gtest and rostest built with ASan + UBSan in $(ROOT)_ws_asan (doc/reliability.md)
#   make test-tsan      the detector's thread-pool / cancellation tests with ThreadSanitizer in $(ROOT)_ws_tsan
#   make soak           10 000 calc_grasps + 1 000 plan_grasp + 1 000 trajectory goals (SOAK_GOALS=... shorter)
#   make fuzz   build the libFuzzer harnesses and run each for FUZZ_TIME s (doc/fuzzing.md)
SHELL := /bin/bash
ROOT := $(abspath $(dir $(lastword $(MAKEFILE_LIST))))
# The catkin workspace lives beside the clone, not inside it: a workspace inside the package
# links the package into its own src/, and rosrun/roslaunch/rospack crawl that loop.
WS ?= $(ROOT)_ws
SHARED ?= $(abspath $(ROOT)/../shared)
BUILD_TYPE ?= Release
JOBS ?= 2
# Debian's ROS tools need Debian's python3 (a pyenv python3 on PATH lacks catkin_pkg).
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)
BIN := $(WS)/devel/lib/haf_grasp
CATKIN := cd $(WS) && catkin_make -j$(JOBS) -DPYTHON_EXECUTABLE=/usr/bin/python3 \
  -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) -DHAF_SHARED_DIR=$(SHARED) -DCATKIN_ENABLE_TESTING=ON \
  $(EXTRA_CMAKE_ARGS)

# Fuzzing (doc/fuzzing.md): a clang build beside the clone, outside the catkin workspace.
FUZZ_BUILD ?= $(ROOT)_fuzz
FUZZ_TIME ?= 60
FUZZ_JOBS ?= 2
FUZZ_SEED ?= 0
FUZZ_HARNESSES ?=

.PHONY: deps build demo test bench model model-quick fuzz clean test-sanitize test-tsan soak

deps:
	@bash $(ROOT)/scripts/install_deps.sh

# The devel python folder exists before the first configure: catkin snapshots the environment
# for run_tests (build/catkin_generated/setup_cached.sh) at configure time, and a folder that
# does not exist yet is left out of PYTHONPATH, so python rostests of a fresh clone could not
# import haf_grasp.msg / haf_grasp.cfg.
build: deps
	@mkdir -p $(WS)/src $(WS)/devel/lib/python3/dist-packages && ln -sfn $(ROOT) $(WS)/src/haf_grasp
	@$(CATKIN) > $(WS)/build.log 2>&1 || { tail -n 60 $(WS)/build.log; echo "build failed (full log: $(WS)/build.log)"; exit 1; }
	@echo "built: $(BIN)"

demo: build
	@mkdir -p $(ROOT)/out
	@if [ -f $(SHARED)/data/real_clouds/table1_kinect.pcd ]; then \
	  cloud=$(SHARED)/data/real_clouds/table1_kinect.pcd; else cloud=$(ROOT)/data/demo/synthetic_scene.pcd; fi; \
	echo "haf_detect $$cloud --top 5 --png out/demo.png"; \
	$(BIN)/haf_detect $$cloud --top 5 --png $(ROOT)/out/demo.png > $(ROOT)/out/demo.json; rc=$$?; \
	cat $(ROOT)/out/demo.json; echo "wrote out/demo.json and out/demo.png"; exit $$rc

test: build
	@rm -rf $(WS)/build/test_results
	@$(CATKIN) run_tests > $(WS)/test.log 2>&1 || { tail -n 80 $(WS)/test.log; exit 1; }
	@grep -E "^\[ *(RUN|OK|FAILED|PASSED|SKIPPED) *\]|Failure|Expected|Which is" $(WS)/test.log | grep -v "^\[ *RUN" || true
	@catkin_test_results $(WS)/build/test_results || { echo "some tests failed (log: $(WS)/test.log)"; /usr/bin/python3 $(ROOT)/scripts/test_summary.py $(WS)/build/test_results; exit 1; }
	@/usr/bin/python3 $(ROOT)/scripts/test_summary.py $(WS)/build/test_results

bench: build
	@$(CATKIN) detect_bench planning_bench > $(WS)/bench_build.log 2>&1 || { tail -n 40 $(WS)/bench_build.log; exit 1; }
	$(BIN)/detect_bench --benchmark_repetitions=7 --benchmark_report_aggregates_only=true
	$(BIN)/planning_bench --benchmark_repetitions=7 --benchmark_report_aggregates_only=true

model: build
	cd $(ROOT) && $(BIN)/haf_train model --out data/model --objects $(SHARED)/data/objects/ycb --seed 1 \
	  --work /tmp/haf_full_work

model-quick: build
	cd $(ROOT) && $(BIN)/haf_train model --quick --out out/model_quick --work /tmp/haf_quick_work

# --- reliability (doc/reliability.md) -------------------------------------------------------
# Sanitizer workspaces beside the normal one, so a sanitizer build never touches $(WS). Every
# report goes to a file in $(SAN_LOGS) (ROS nodes under rostest report at exit, after the test
# verdict, into their log files nobody reads): the target fails when any report file exists.
WS_ASAN ?= $(ROOT)_ws_asan
WS_TSAN ?= $(ROOT)_ws_tsan
SAN_LOGS = $(WS_ASAN)/sanitizer_reports
SAN_BUILD_TYPE ?= RelWithDebInfo
NICE ?= nice -n 10
ASAN_ENV = ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:print_stacktrace=1:log_path=$(SAN_LOGS)/asan \
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:log_path=$(SAN_LOGS)/ubsan
# The pybind11 module under an uninstrumented python3: libasan must be loaded first
# (LD_PRELOAD); leak checking is off there because CPython keeps its own allocations to exit.
# libstdc++ is preloaded too: python does not link it, and ASan's __cxa_throw interceptor,
# resolved at start-up, otherwise finds no real __cxa_throw (CHECK failed on the first throw).
PY_ASAN_ENV = LD_PRELOAD="$(shell gcc -print-file-name=libasan.so) $(shell gcc -print-file-name=libstdc++.so)" \
  ASAN_OPTIONS=detect_leaks=0:halt_on_error=1:print_stacktrace=1:log_path=$(SAN_LOGS)/asan-python \
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:log_path=$(SAN_LOGS)/ubsan-python
TSAN_TESTS ?= grasp_detector_test
TSAN_ENV = TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1:suppressions=$(ROOT)/cmake/tsan_suppressions.txt:log_path=$(WS_TSAN)/sanitizer_reports/tsan

test-sanitize: deps
	@$(NICE) $(MAKE) --no-print-directory build WS=$(WS_ASAN) BUILD_TYPE=$(SAN_BUILD_TYPE) \
	  EXTRA_CMAKE_ARGS="-DHAF_SANITIZE=address $(EXTRA_CMAKE_ARGS)"
	@rm -rf $(WS_ASAN)/build/test_results $(SAN_LOGS) && mkdir -p $(SAN_LOGS)
	@echo "ASan + UBSan: gtests and rostests (log: $(WS_ASAN)/test.log)"
	@cd $(WS_ASAN) && $(NICE) env $(ASAN_ENV) catkin_make -j$(JOBS) tests run_tests_haf_grasp_gtest \
	  run_tests_haf_grasp_rostest run_tests_haf_grasp_pytest_test_dependencies > $(WS_ASAN)/test.log 2>&1 \
	  || { tail -n 80 $(WS_ASAN)/test.log; exit 1; }
	@echo "ASan + UBSan: python API test (pybind11 module, libasan preloaded)"
	@cd $(ROOT) && $(NICE) env $(PY_ASAN_ENV) PYTHONPATH=$(WS_ASAN)/devel/lib/python3/dist-packages \
	  HAF_SHARED_DIR=$(SHARED) HAF_DETECT_BIN=$(WS_ASAN)/devel/lib/haf_grasp/haf_detect \
	  HAF_PLAN_BIN=$(WS_ASAN)/devel/lib/haf_grasp/haf_plan /usr/bin/python3 -m pytest -q -p no:cacheprovider \
	  --junit-xml=$(WS_ASAN)/build/test_results/haf_grasp/pytest-test_python_api.xml \
	  test/python/test_python_api.py >> $(WS_ASAN)/test.log 2>&1; echo $$? > $(WS_ASAN)/pytest.rc
	@/usr/bin/python3 $(ROOT)/scripts/test_summary.py $(WS_ASAN)/build/test_results || true
	@catkin_test_results $(WS_ASAN)/build/test_results > /dev/null; rc=$$?; \
	  if [ "$$(cat $(WS_ASAN)/pytest.rc)" != 0 ]; then echo "test_python_api.py failed under ASan (log: $(WS_ASAN)/test.log)"; rc=1; fi; \
	  n=$$(ls $(SAN_LOGS) | wc -l); \
	  if [ $$n -gt 0 ]; then echo "$$n sanitizer report(s) in $(SAN_LOGS):"; head -n 40 $(SAN_LOGS)/*; fi; \
	  if [ $$rc -ne 0 ]; then catkin_test_results --verbose $(WS_ASAN)/build/test_results | grep -v "^Skipping" | tail -n 40; fi; \
	  if [ $$rc -ne 0 ] || [ $$n -gt 0 ]; then echo "test-sanitize: FAILED"; exit 1; fi; \
	  echo "test-sanitize: clean (no failing test, no sanitizer report)"

test-tsan: deps
	@mkdir -p $(WS_TSAN)/src $(WS_TSAN)/devel/lib/python3/dist-packages && ln -sfn $(ROOT) $(WS_TSAN)/src/haf_grasp
	@cd $(WS_TSAN) && $(NICE) catkin_make -j$(JOBS) -DPYTHON_EXECUTABLE=/usr/bin/python3 \
	  -DCMAKE_BUILD_TYPE=$(SAN_BUILD_TYPE) -DHAF_SHARED_DIR=$(SHARED) -DCATKIN_ENABLE_TESTING=ON \
	  -DHAF_SANITIZE=thread $(EXTRA_CMAKE_ARGS) $(TSAN_TESTS) > $(WS_TSAN)/build.log 2>&1 \
	  || { tail -n 60 $(WS_TSAN)/build.log; echo "build failed (full log: $(WS_TSAN)/build.log)"; exit 1; }
	@rm -rf $(WS_TSAN)/sanitizer_reports && mkdir -p $(WS_TSAN)/sanitizer_reports
	@rc=0; for t in $(TSAN_TESTS); do echo "ThreadSanitizer: $$t"; \
	  $(NICE) env $(TSAN_ENV) $(WS_TSAN)/devel/lib/haf_grasp/$$t > $(WS_TSAN)/$$t.log 2>&1 || rc=1; \
	  grep -E "^\[  (PASSED|FAILED) " $(WS_TSAN)/$$t.log; done; \
	  n=$$(ls $(WS_TSAN)/sanitizer_reports | wc -l); \
	  if [ $$n -gt 0 ]; then echo "$$n ThreadSanitizer report(s):"; head -n 60 $(WS_TSAN)/sanitizer_reports/*; fi; \
	  if [ $$rc -ne 0 ] || [ $$n -gt 0 ]; then echo "test-tsan: FAILED (logs: $(WS_TSAN)/*.log)"; exit 1; fi; \
	  echo "test-tsan: clean"

# One roscore + grasp_server + approach_planner + robot_driver (launch/soak.launch); the goals come
# from scripts/soak.py. SOAK_GOALS scales the calc_grasps count (plan/driver get a tenth each).
SOAK_GOALS ?= 10000
SOAK_SEED ?= 1
SOAK_OUT ?= $(ROOT)/out/soak.json
soak: build
	@mkdir -p $(dir $(SOAK_OUT))
	@source $(WS)/devel/setup.bash && $(NICE) /usr/bin/python3 $(ROOT)/scripts/soak.py \
	  --goals $(SOAK_GOALS) --seed $(SOAK_SEED) --shared $(SHARED) --sim-bin $(BIN)/haf_sim --out $(SOAK_OUT)
# The harnesses need the generated haf_grasp message headers of the catkin build.
fuzz: build
	@FUZZ_TIME=$(FUZZ_TIME) FUZZ_JOBS=$(FUZZ_JOBS) FUZZ_SEED=$(FUZZ_SEED) FUZZ_BUILD_JOBS=$(JOBS) bash $(ROOT)/fuzz/run.sh \
	  $(FUZZ_BUILD) $(SHARED) $(WS)/devel/include $(FUZZ_HARNESSES)

clean:
	rm -rf $(WS) $(ROOT)/out $(FUZZ_BUILD)
