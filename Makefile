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

demo: $(STAMP)  ## evolve the quick demo experiment (a walker in 80 generations), plot it, replay and film its champion, make its page
	$(BIN)/bipedga evolve experiments/quick.yaml --out runs/quick --overwrite
	$(BIN)/bipedga plot runs/quick --out runs/quick/figures
	@echo
	@echo "The champion of 80 generations at the paper's population (results/README.md, section 34),"
	@echo "re-run for 5000 steps (2.5 times its evaluation) and filmed at twice real time:"
	$(BIN)/bipedga replay runs/quick/best.h5 --steps 5000 --video runs/quick/walker.mp4 --speed 2 --size 480x360
	@echo "Figures: runs/quick/figures/   Video: runs/quick/walker.mp4"
	@echo
	@echo "All of it on one page that opens from disk (report, figures, fitness curves, the champion's gait, provenance):"
	$(BIN)/bipedga page runs/quick --out runs/quick/page.html
	@echo "Page: $(CURDIR)/runs/quick/page.html"

# Two pytest processes, one test file each at a time (pytest-xdist): many tests wait on worker
# processes, files or a Dask cluster, so one process leaves a core idle much of the time; a file's
# module fixtures (a reference run, say) are then built once.
test: $(STAMP)  ## run the whole test suite
	$(BIN)/python -m pytest -q -n 2 --dist loadfile

lint: $(STAMP)
	$(BIN)/ruff check bipedga tests benchmarks studies

bench: $(STAMP)  ## throughput benchmark: ratios against the bare physics
	$(BIN)/python -m benchmarks.throughput

clean:
	rm -rf $(VENV) runs .pytest_cache
