# Two commands from nothing: `make demo` and `make test`. Both build .venv first.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
export MUJOCO_GL ?= egl

.PHONY: demo test test-fast bench clean venv format

venv: $(STAMP)

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

demo: $(STAMP)
	@$(BIN)/roughdog demo --out out/demo; rc=$$?; \
	if [ $$rc -eq 1 ]; then echo "demo: the robot did not make it this time (see out/demo/report.md)"; \
	elif [ $$rc -ne 0 ]; then exit $$rc; fi

test: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/python -m pytest -n 2 --dist loadfile

bench: $(STAMP)
	$(BIN)/python benchmarks/bench_physics.py
	$(BIN)/python benchmarks/bench_controller.py
	$(BIN)/python benchmarks/bench_motion.py
	$(BIN)/python benchmarks/bench_footsteps.py
	$(BIN)/python benchmarks/bench_walk.py
	$(BIN)/python benchmarks/bench_gaits.py
	$(BIN)/python benchmarks/bench_route.py

format: $(STAMP)
	$(BIN)/ruff check --fix .
	$(BIN)/ruff format .

clean:
	rm -rf $(VENV) out .pytest_cache
