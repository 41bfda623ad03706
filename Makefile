# The two commands of the quick start, and the others. Each bootstraps .venv first.
export VTK_DEFAULT_OPENGL_WINDOW := vtkOSOpenGLRenderWindow
VENV := .venv/bin

.PHONY: setup run test test-slow bench clean
setup:
	@bash scripts/bootstrap.sh

run: setup          ## the main job on its default scene, with a result table
	$(VENV)/spamcv run data/scenes/book-5.9-periodic-shear-flow.toml --out runs/book-5.9

test: setup         ## the test suite (what CI runs)
	$(VENV)/python -m pytest -m "not slow" -q

test-slow: setup    ## long sweeps and full book-parameter runs
	$(VENV)/python -m pytest -m slow -q

bench: setup        ## throughput benchmarks (README numbers)
	$(VENV)/spamcv bench

clean:
	rm -rf runs out benchmarks/build .pytest_cache
