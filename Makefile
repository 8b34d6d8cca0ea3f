# Entry points for developers and CI: `make run` and `make test` are all you need.
PYTHON ?= python3.11
VENV := .venv
STAMP := $(VENV)/.stamp
DEPS_STAMP := $(VENV)/.requirements.stamp
KERNELS_STAMP := $(VENV)/.kernels.stamp

.PHONY: venv run test test-fast lint bench clean

venv: $(KERNELS_STAMP)

# Re-run pip only when the pins change.
$(DEPS_STAMP): requirements.txt
	test -x $(VENV)/bin/python || $(PYTHON) -m venv $(VENV)
	$(VENV)/bin/python -m pip install -r requirements.txt
	touch $@

# Editable: code changes need no reinstall, only package metadata changes do.
$(STAMP): $(DEPS_STAMP) setup.py setup.cfg
	$(VENV)/bin/python -m pip install --no-build-isolation -e .
	touch $@

# The physics core is compiled here, not in the first run: into numba's cache (a
# minute or two) and into the native module that spares a run numba (about two
# minutes more; ramming_sim/core/native.py). Again whenever a core source changes.
$(KERNELS_STAMP): $(STAMP) $(wildcard ramming_sim/core/*.py)
	$(VENV)/bin/python -m ramming_sim.core.precompile
	touch $@

run: venv
	$(VENV)/bin/ramming-sim demo

# As root, isolate DDS in a private network namespace; otherwise rely on the
# localhost-only discovery and per-run domain id that run_tests.sh sets.
test: venv
	if [ "$$(id -u)" = 0 ] && unshare -n ip link set lo up 2>/dev/null; then \
		unshare -n sh -c 'ip link set lo up && scripts/run_tests.sh'; \
	else \
		scripts/run_tests.sh; \
	fi

# The pure tiers: core, params, logs and CLI tests that start no ROS process and run
# no long campaign (markers `ros` and `slow`, pyproject.toml).
test-fast: venv
	$(VENV)/bin/ruff check ramming_sim test bench scripts
	$(VENV)/bin/python -m pytest -q -n 2 --dist loadfile -m 'not ros and not slow' test

lint: venv
	$(VENV)/bin/ruff check ramming_sim test bench scripts

bench: venv
	$(VENV)/bin/python bench/bench_ram.py

clean:
	rm -rf build install log .pytest_cache .ruff_cache *.egg-info bench/out $(KERNELS_STAMP)
	find . -name __pycache__ -not -path './$(VENV)/*' -prune -exec rm -rf {} +
