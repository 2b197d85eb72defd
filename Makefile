# Two commands do all set-up: `make run` (server with a seeded anchor space) and `make test`.
# Every prerequisite is a file target, so a second run with nothing missing costs a few checks.

SHELL := /bin/bash
PYTHON ?= python3.11
VENV := .venv
PY := $(VENV)/bin/python
VAR := var
LAUNCHER := $(VAR)/bin/ferretdb-launcher
PY_STAMP := $(VENV)/.installed-$(shell cat pyproject.toml | sha1sum | cut -c1-12)
WORDNET := $(VAR)/nltk_data/.wordnet-ready
CNN_MODEL := $(VAR)/models/efficientnet_lite0.onnx

export NLTK_DATA := $(abspath $(VAR)/nltk_data)
export ANCHOR_VAR_DIR := $(abspath $(VAR))

.PHONY: run test lint bench setup setup-test debian debian-test lexicon clean distclean

run: setup
	$(VENV)/bin/anchor-server run

test: setup-test
	$(PY) -m pytest $(PYTEST_ARGS)

lint: $(PY_STAMP)
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .
	$(VENV)/bin/mypy

bench: setup
	$(PY) -m bench

setup: debian $(PY_STAMP) $(LAUNCHER) $(WORDNET) $(CNN_MODEL) lexicon

setup-test: debian-test setup

debian:
	@scripts/ensure-debian.sh libusb-1.0-0

# Browser tests need Debian's Chromium (never `playwright install`); speech tests use espeak-ng.
debian-test:
	@scripts/ensure-debian.sh libusb-1.0-0 chromium espeak-ng

$(PY_STAMP): pyproject.toml
	@scripts/ensure-venv.sh "$(PYTHON)" "$(VENV)"
	@rm -f $(VENV)/.installed-*
	@touch $@

$(LAUNCHER): tools/ferretdb/main.go tools/ferretdb/go.mod tools/ferretdb/go.sum
	@mkdir -p $(dir $@)
	@echo "building the embedded FerretDB launcher (first time about 1-2 min)"
	cd tools/ferretdb && go build -trimpath -o $(abspath $@) .

$(WORDNET): $(PY_STAMP) scripts/provision_wordnet.py
	$(PY) scripts/provision_wordnet.py --dest $(VAR)/nltk_data --cache $(VAR)/cache

# WordNet compiled for the semantic layer (var/cache/lexicon; named by a digest of the corpus
# and the code that makes it, so the command itself tells whether it is current: ~1 s).
lexicon: $(WORDNET)
	@$(PY) -m semantic.lexicon_cache

$(CNN_MODEL): $(PY_STAMP)
	$(PY) -m anchoring.grounding.convert_efficientnet --out $@ --cache $(VAR)/cache

clean:
	rm -rf .pytest_cache .mypy_cache .ruff_cache

# Removes the database too.
distclean: clean
	rm -rf $(VENV) $(VAR)
