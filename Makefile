# The two commands of the quick start, and the others. Each bootstraps .venv first.
export VTK_DEFAULT_OPENGL_WINDOW := vtkOSOpenGLRenderWindow
VENV := .venv/bin

.PHONY: setup run test test-slow bench clean
setup:
	@bash scripts/bootstrap.sh

run: setup          ## the main job: SPAM against the grid on Rayleigh-Benard (book 5.10), the quick sweep
	$(VENV)/spamcv compare rayleigh-benard --quick --overwrite --out runs/compare-rayleigh-benard-quick

test: setup         ## the test suite (what CI runs)
	$(VENV)/python -m pytest -m "not slow" -q

test-slow: setup    ## long sweeps and full book-parameter runs
	$(VENV)/python -m pytest -m slow -q

bench: setup        ## throughput benchmarks (README numbers)
	$(VENV)/spamcv bench

clean:
	rm -rf runs out benchmarks/build .pytest_cache
