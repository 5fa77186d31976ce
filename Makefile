# PROLoop build.
#
# Pack protocol (run by pack_install/1): all, check, install.
# User targets: demo, demo-net, test, bench, examples, python, fuzz, clean.
#
# SWIPL, SWIARCH, PACKSODIR and SOEXT come from the environment when the
# pack is built by SWI-Prolog; the defaults suit a checkout.
#
# On a fresh machine `deps` installs swipl, so nothing here may run a tool
# while the Makefile is parsed: every variable that calls one is expanded
# lazily (`=`, never `:=`), and the targets that need swipl run in a
# sub-make started after `deps`.

SHELL     := /bin/bash
SWIPL     ?= swipl
SWIARCH   ?= $(shell $(SWIPL) -q -g "current_prolog_flag(arch,A),write(A)" -t halt 2>/dev/null)
PACKSODIR ?= lib/$(SWIARCH)
SOEXT     ?= so
CARGO     ?= cargo
CARGO_TARGET_DIR ?= target
export CARGO_TARGET_DIR

NATIVE     = $(PACKSODIR)/proloop_native.$(SOEXT)
BUILT      = $(CARGO_TARGET_DIR)/release/libproloop_native.$(SOEXT)
PLRUN     := $(SWIPL) -p library=prolog
# The tests' Python, in a virtual environment of the checkout, with the
# packages of test/python/requirements.txt and the package proloop built
# from native/python.
VENV       = .venv
PYTHON     = $(VENV)/bin/python
PIP        = $(PYTHON) -m pip --quiet --disable-pip-version-check
PY_NEEDS   = test/python/requirements.txt
PY_READY   = $(VENV)/.requirements
WHEELS     = $(CARGO_TARGET_DIR)/wheels
TESTS     := $(sort $(wildcard test/test_*.pl))
BENCHES   := $(sort $(wildcard bench/*.pl))
PY_BENCHES := $(sort $(wildcard bench/*.py))

.PHONY: all check install deps native venv python demo demo-run demo-net demo-net-run test \
        test-run test-cargo test-prolog test-python test-make test-pack bench bench-run \
        examples examples-run fuzz fuzz-run clean

all: native

native:
	$(CARGO) build --release --locked -p proloop-swipl
	mkdir -p $(PACKSODIR)
	# A new file renamed into place: a process that has the old one loaded keeps it.
	cp $(BUILT) $(NATIVE).new
	mv -f $(NATIVE).new $(NATIVE)

check:
	$(PLRUN) -g "use_module(library(proloop/kinematics))" -t halt

install:

# Installs what a fresh Debian machine lacks.
deps:
	@sh .ci/install-deps

demo: deps
	@$(MAKE) --no-print-directory demo-run

demo-run: all
	$(PLRUN) examples/sorting_cell.pl
	@echo
	$(PLRUN) examples/plan_and_schedule.pl

# Each stage appends "N passed, N failed" to out/test/summary; the last
# line sums them.
# One cell sorted by two processes over the network (library(proloop/net)).
demo-net: deps
	@$(MAKE) --no-print-directory demo-net-run

demo-net-run: all
	$(PLRUN) examples/two_processes.pl

test: deps
	@$(MAKE) --no-print-directory test-run

$(PYTHON):
	python3 -m venv $(VENV)

$(PY_READY): $(PY_NEEDS) | $(PYTHON)
	$(PIP) install -r $(PY_NEEDS)
	touch $@

venv: $(PY_READY)

# The Python package proloop (native/python), built by maturin in the
# workspace's target directory beside the Prolog library and installed
# into the virtual environment; `pip install ./native/python` does the
# same for any other environment.
python: venv
	rm -f $(WHEELS)/proloop-*.whl
	$(VENV)/bin/maturin build --release --locked --quiet -m native/python/Cargo.toml --out $(WHEELS)
	$(PIP) install --force-reinstall --no-deps $(WHEELS)/proloop-*.whl

test-run: all venv
	@rm -rf out/test && mkdir -p out/test
	@status=0; \
	$(MAKE) --no-print-directory test-cargo || status=1; \
	$(MAKE) --no-print-directory test-prolog || status=1; \
	$(MAKE) --no-print-directory test-python || status=1; \
	$(MAKE) --no-print-directory test-make || status=1; \
	$(MAKE) --no-print-directory test-pack || status=1; \
	sh .ci/sum-results out/test/summary || status=1; \
	exit $$status

# The Python bindings are tested through Python (test-python): a Rust test
# binary of them would have to link libpython, which Debian's python3 lacks.
test-cargo:
	@set -o pipefail; \
	$(CARGO) test --release --locked --workspace --exclude proloop-py 2>&1 | tee out/test/cargo.log; \
	status=$$?; \
	sed -n 's/^test result: [a-zA-Z]*\. \([0-9]*\) passed; \([0-9]*\) failed.*/\1 passed, \2 failed/p' \
	    out/test/cargo.log >> out/test/summary; \
	[ $$status -eq 0 ] || echo "0 passed, 1 failed" >> out/test/summary; \
	exit $$status

test-prolog:
	@timeout 1500 $(PLRUN) test/run.pl -- $(TESTS) > out/test/plunit.log; \
	status=$$?; cat out/test/plunit.log; \
	sed -n 's/^plunit: \([0-9]*\) passed, \([0-9]*\) failed.*/\1 passed, \2 failed/p' \
	    out/test/plunit.log >> out/test/summary; \
	grep -q '^plunit:' out/test/plunit.log || echo "0 passed, 1 failed" >> out/test/summary; \
	exit $$status

# pytest's closing line, e.g. "3 failed, 41 passed in 9.1s", as
# "N passed, N failed" (errors count as failures).
test-python: python
	@set -o pipefail; \
	$(PYTHON) -m pytest -p no:cacheprovider test/python 2>&1 | tee out/test/pytest.log; \
	status=$$?; \
	line=$$(grep -E '[0-9]+ (passed|failed|errors?)' out/test/pytest.log | tail -n 1); \
	count() { echo "$$line" | grep -Eo "[0-9]+ $$1" | grep -Eo '[0-9]+' || echo 0; }; \
	passed=$$(count passed); failed=$$(( $$(count failed) + $$(count 'errors?') )); \
	[ $$status -eq 0 ] || [ $$failed -gt 0 ] || failed=1; \
	echo "$$passed passed, $$failed failed" >> out/test/summary; \
	exit $$status

test-make:
	@sh test/make_order.sh >> out/test/summary

test-pack:
	@sh test/pack_install.sh >> out/test/summary

# OR-Tools for the CP-SAT side of `bench/schedule.pl --versus cpsat`; the
# benches install it, `make test` does without.
ORTOOLS_PY = ortools==9.15.6755
ORTOOLS    = $(VENV)/.ortools

$(ORTOOLS): | $(PYTHON)
	$(PYTHON) -m pip install --quiet --disable-pip-version-check $(ORTOOLS_PY)
	touch $@

bench: deps
	@$(MAKE) --no-print-directory bench-run

bench-run: all python $(ORTOOLS)
	@mkdir -p out/bench
	@for b in $(BENCHES); do echo "== $$b"; $(SWIPL) -O -p library=prolog $$b || exit 1; done
	@for b in $(PY_BENCHES); do echo "== $$b"; $(PYTHON) $$b || exit 1; done

examples: deps
	@$(MAKE) --no-print-directory examples-run

examples-run: all python
	@for e in examples/*.pl; do echo "== $$e"; $(PLRUN) $$e || exit 1; done
	@for e in examples/python/*.py; do echo "== $$e"; $(PYTHON) $$e || exit 1; done

# The property tests of `make test` with many more cases (PROLOOP_FUZZ_CASES).
FUZZ_CASES ?= 20000
fuzz: deps
	@$(MAKE) --no-print-directory fuzz-run

fuzz-run: all
	PROLOOP_FUZZ_CASES=$(FUZZ_CASES) $(CARGO) test --release --locked -p proloop-core --test properties
	PROLOOP_FUZZ_CASES=$(FUZZ_CASES) $(PLRUN) test/run.pl -- test/test_fuzz.pl

clean:
	rm -rf lib out $(VENV)
	$(CARGO) clean
