# nao-coop: the commands a user types. See README.md.
SHELL := /bin/bash
.DEFAULT_GOAL := help
PYTEST_ARGS ?=

.PHONY: lint help setup build test fuzz demo bench soak docs-images freeze clean

help:
	@echo "make setup   install everything (.venv, ROS 2 wheels, colcon build)"
	@echo "make lint    ruff: the lint rules and the formatting (pyproject.toml)"
	@echo "make test    run the whole test suite (and lint)"
	@echo "make fuzz    the CLI generator (NAO_COOP_FUZZ_EXAMPLES, default 20000) and the node fuzzers at full size"
	@echo "make demo    the main job"
	@echo "make bench   run the benchmarks (print and write JSON to bench/results/)"
	@echo "make soak    the 10-minute soak of the whole suite, in both layouts (bench/bench_soak.py)"
	@echo "make docs-images  regenerate the pictures in docs/ (tools/docs_images.py; tests never write them)"
	@echo "make clean   remove the colcon build (keeps .venv)"

setup:
	@tools/setup.sh

# Rebuild the workspace after a source change (setup does this too). MAKEFLAGS: one compile job
# per core, without colcon's default load limit (-l), which serializes the build on a busy machine.
build:
	@source setup.bash && cd ros2_ws && MAKEFLAGS="$${NAO_COOP_MAKEFLAGS:--j$$(nproc)}" \
	    colcon --log-base log build --event-handlers console_direct- summary+ \
	    --cmake-args -DPython3_EXECUTABLE="$$VIRTUAL_ENV/bin/python" -DBUILD_TESTING=OFF

# ruff (pyproject.toml): the lint rules and the formatting
lint:
	@.venv/bin/ruff check . && .venv/bin/ruff format --check .

test: build lint
	@source setup.bash && python -m pytest tests --durations=25 $(PYTEST_ARGS)

# The generator over the command line (tests/reliability/test_cli_generator.py), with more cases
# than the 400 of make test (it prints how many it ran), and the node fuzzers of
# tests/reliability/test_bad_inputs_nodes.py at full size (make test runs a sixth of each).
fuzz: build
	@source setup.bash && NAO_COOP_FUZZ_EXAMPLES=$${NAO_COOP_FUZZ_EXAMPLES:-20000} \
	    python -m pytest -s -q -p no:cacheprovider tests/reliability/test_cli_generator.py \
	    tests/reliability/test_bad_inputs_nodes.py -k "generated or random" $(PYTEST_ARGS)

demo:
	@source setup.bash && tools/demo.sh --compare-engines

bench:
	@source setup.bash && for b in bench/bench_*.py; do [ "$$b" = bench/bench_soak.py ] || python "$$b" || exit 1; done

soak:
	@source setup.bash && python bench/bench_soak.py && python bench/bench_soak.py --composed

# The pictures the docs show, from the committed sample bag and study runs (tools/docs_images.py);
# the report page's screenshot needs chromium, as its test does.
docs-images: build
	@source setup.bash && python tools/docs_images.py

# Regenerate requirements.txt from the current .venv.
freeze:
	@.venv/bin/python tools/freeze_requirements.py

clean:
	rm -rf ros2_ws/build ros2_ws/install ros2_ws/log
