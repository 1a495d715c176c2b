# Two commands do everything on a fresh clone:
#   make run    set up (first time: about 2 minutes), then run the default scenario
#   make test   set up, then lint and run the test suite
#   make bench  set up, then run the performance benchmarks (about 2 minutes; docs/performance.md)
.PHONY: setup run test lint bench clean

setup:
	@bash scripts/setup.sh

run: setup
	@rm -rf out/default && bin/rail-adhesion run --out out/default $(ARGS) && bin/rail-adhesion report out/default

test: setup
	@bash scripts/test.sh $(ARGS)

lint: setup
	@. scripts/env.sh && ruff check .

bench: setup
	@. scripts/env.sh && python -m benchmarks.run $(ARGS)

clean:
	rm -rf build install log .stamps .colcon
