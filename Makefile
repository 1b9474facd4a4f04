# MARSIS flexible-spacecraft simulator. `make run` and `make test` bootstrap what they need.
SHELL := /bin/bash
ROOT := $(abspath .)
ENV := source $(ROOT)/tools/env.sh
SCENARIO ?= ros_ws/scenarios/paper_closed_loop_flex_2pct.yaml

.PHONY: bootstrap run test bench docs mutate clean

bootstrap:
	@bash tools/bootstrap.sh

run: bootstrap
	@$(ENV) && marsis launch $(SCENARIO)

# pytest exits 5 when it collects no test: that is a failure here, never a silent pass.
test: bootstrap
	@$(ENV) && python -m pytest -q --junitxml=.test-results.xml tests; rc=$$?; \
	  if [ $$rc -eq 5 ]; then echo "pytest collected no tests" >&2; exit 1; fi; exit $$rc

bench: bootstrap
	@$(ENV) && python -m benchmarks.run_all

# the documentation site into site/: the generated pages first (from the code, a run made now and
# the last measurements), then mkdocs with --strict (a broken link or reference fails the build), then
# the built site opened from disk in a headless Chromium, offline (tools/check_site.py)
docs: bootstrap
	@$(ENV) && python tools/gen_docs.py && NO_MKDOCS_2_WARNING=1 python -m mkdocs build --strict --quiet && python tools/check_site.py && echo "docs: site/index.html"

# curated domain mutations (each must be killed) and mutmut's generic score; minutes, not CI
# (ARGS=--curated-only, --check: only that each curated mutation still applies, as the suite does)
mutate: bootstrap
	@$(ENV) && python tools/mutation/run.py $(ARGS)

clean:
	rm -rf ros_ws/build ros_ws/install ros_ws/log ros_ws/colcon_build.log site docs/generated
