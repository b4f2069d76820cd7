# bipedga: the targets README and CI use. `make demo` and `make test` set everything up themselves.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: install demo test lint bench clean

$(STAMP): pyproject.toml setup.py bipedga/_loop.c
	$(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[dev]'
	touch $(STAMP)

install: $(STAMP)  ## create .venv and install bipedga with its test extras

demo: $(STAMP)  ## evolve the quick demo experiment, plot it, then replay and film the shipped walker
	$(BIN)/bipedga evolve experiments/quick.yaml --out runs/quick --overwrite
	$(BIN)/bipedga plot runs/quick --out runs/quick/figures
	@echo
	@echo "A run this small (population 40, 25 generations) does not evolve a walker. Next: a walker that"
	@echo "evolution did find at the paper's population (screen 1, results/README.md), made stable for 5000"
	@echo "steps by the existence search, replayed under today's defaults and filmed:"
	$(BIN)/bipedga replay results/existence/walker.h5 --steps 2000 --video runs/quick/walker.mp4
	@echo "Figures: runs/quick/figures/   Walker video: runs/quick/walker.mp4"

test: $(STAMP)  ## run the whole test suite
	$(BIN)/python -m pytest -q

lint: $(STAMP)
	$(BIN)/ruff check bipedga tests benchmarks results

bench: $(STAMP)  ## throughput benchmark: ratios against the bare physics
	$(BIN)/python benchmarks/throughput.py

clean:
	rm -rf $(VENV) runs .pytest_cache
