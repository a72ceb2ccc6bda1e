# The two commands of the README. Both install the Debian packages they need (idempotently) and
# build the package out of the tracked tree, in a catkin workspace under $(WS), in Release.
SHELL := /bin/bash
# ROS's Python is Debian's /usr/bin/python3; another python3 may come first on PATH here.
export PATH := /usr/bin:$(PATH)

WS ?= /tmp/polyhedral_exploration_ws
OUT ?= $(CURDIR)/out
JOBS ?= 2
REPO := $(CURDIR)
TUM := $(abspath $(REPO)/../shared/data/tum/rgbd_dataset_freiburg1_xyz)
DEVEL := $(WS)/devel
BIN := $(DEVEL)/lib/polyhedral_exploration

.PHONY: deps build test demo bench bench-explore bench-maps format lint clean

deps:
	@bash tools/install_deps.sh

build: deps
	@mkdir -p $(WS)/src
	@ln -sfn $(REPO) $(WS)/src/polyhedral_exploration
	@cd $(WS) && catkin_make -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=/usr/bin/python3 \
	    -DPYTHON_EXECUTABLE=/usr/bin/python3 -j$(JOBS) > $(WS)/build.log 2>&1 \
	  || { tail -n 60 $(WS)/build.log; echo "build failed: full log in $(WS)/build.log"; exit 1; }
	@echo "built in $(WS) (log: $(WS)/build.log)"

test: build
	@cd $(WS) && catkin_make run_tests -j$(JOBS) > $(WS)/test.log 2>&1; \
	  status=$$?; grep -E '^\[ *(RUN|OK|FAILED|PASSED) *\]|^\[==========\]|Failure|error:' $(WS)/test.log | grep -v '^\[ RUN' | tail -n 80; \
	  catkin_test_results $(WS)/build/test_results || status=1; \
	  [ $$status -eq 0 ] || { echo "tests failed: full log in $(WS)/test.log"; exit 1; }

demo: build
	@mkdir -p $(OUT)
	@frame=$$(awk '!/^#/ {print $$2; exit}' $(TUM)/depth.txt); \
	  echo "== scan_to_polyhedron on $$frame (a real Kinect frame of TUM freiburg1_xyz)"; \
	  $(BIN)/scan_to_polyhedron --depth $(TUM)/$$frame --target-faces 1294 \
	    --output $(OUT)/scan_polyhedron.ply --stats $(OUT)/scan_stats.json && \
	  echo "wrote $(OUT)/scan_polyhedron.ply and $(OUT)/scan_stats.json"
	@echo "== build_map over the shipped frames of freiburg1_xyz (ground-truth poses)"
	@$(BIN)/build_map $(TUM) --output $(OUT)/map.ply --stats $(OUT)/map_stats.jsonl
	@echo "== plan_path from the last camera position to the nearest reachable frontier"
	@$(BIN)/plan_path --map $(OUT)/map.ply --from-last-keyframe --output $(OUT)/path.json \
	  --polyline $(OUT)/path.ply && echo "wrote $(OUT)/path.json and $(OUT)/path.ply"
	@bash tools/ros_demo.sh $(DEVEL) $(TUM) $(OUT)/ros
	@bash tools/explore_demo.sh $(DEVEL) $(OUT)/explore

bench: build
	@bash bench/run_reduction_bench.sh $(BIN) $(TUM) $(OUT)/bench
	@bash bench/run_map_bench.sh $(BIN) $(TUM) $(OUT)/map_bench
	@echo "== planner: times against map size (synthetic rooms, and the map of the shipped frames)"
	@$(BIN)/planner_bench --map $(OUT)/map_bench/map.ply > $(OUT)/planner_bench.json
	@echo "wrote $(OUT)/planner_bench.json"

# The exploration benchmark: simulated exploration of the built-in scenes (long: a real
# building takes tens of minutes), then its maps measured by an independent evaluator too; tables
# in bench/results/exploration_bench.* and independent_evaluation.*.
bench-explore: build
	@source $(DEVEL)/setup.bash && /usr/bin/python3 bench/exploration_bench.py --out $(OUT)/explore_bench
	@source $(DEVEL)/setup.bash && bash bench/run_independent_evaluation.sh $(OUT)/explore_bench

# The polyhedral map beside OctoMap at 5 and 2 cm (the shipped frames held out, and a built-in
# scene's frames against its ground truth); tables in bench/results/map_comparison.*.
bench-maps: build
	@source $(DEVEL)/setup.bash && /usr/bin/python3 bench/map_comparison_bench.py --out $(OUT)/map_comparison

format:
	@clang-format -i $$(git ls-files '*.cpp' '*.h')

lint:
	@catkin_lint --strict -W2 $(WS)/src/polyhedral_exploration

clean:
	rm -rf $(WS) $(OUT)
