# BondStudio: the two commands.
#   make run    set up (venv, backend, editor build) and serve at http://127.0.0.1:8000
#   make test   set up what the tests need and run every test (backend, API, editor, browser)
# Setup steps leave stamp files, so a second run skips what is already installed.

SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
.DEFAULT_GOAL := help

HOST ?= 127.0.0.1
PORT ?= 8000
PYTHON ?= $(shell command -v python3.11 || command -v python3 || echo python3)
VENV := .venv
BIN := $(abspath $(VENV))/bin
BACKEND_STAMP := $(VENV)/.bondstudio-backend
HAVE_FRONTEND := $(wildcard frontend/package.json)
FRONTEND_DEPS_STAMP := frontend/node_modules/.bondstudio-deps
FRONTEND_SRC := $(shell find frontend/src frontend/public frontend/index.html frontend/vite.config.ts \
                  frontend/tsconfig.json frontend/scripts -type f 2>/dev/null)
CHROMIUM := /usr/bin/chromium

.PHONY: help run test lint setup backend frontend chromium postgresql bench clean

help:
	@echo "make run    - install and start BondStudio at http://$(HOST):$(PORT)"
	@echo "make test   - install what the tests need and run them all (lint first)"
	@echo "make lint   - ruff, pyright and ESLint only"
	@echo "make bench  - engine and API latency benchmarks (server on loopback)"

$(BIN)/python:
	@$(PYTHON) -c 'import sys; sys.exit(0 if sys.version_info >= (3, 11) else "BondStudio needs Python 3.11 or later (set PYTHON=...)")'
	$(PYTHON) -m venv $(VENV)

# (setup.py builds the C library of LSODA stepped from C: a change to its sources installs again)
$(BACKEND_STAMP): backend/pyproject.toml backend/setup.py $(wildcard backend/bondstudio/solving/clsoda/*.[ch]) | $(BIN)/python
	$(BIN)/python -m pip install --disable-pip-version-check -q -e 'backend[test]'
	@touch $@

backend: $(BACKEND_STAMP)

ifneq ($(HAVE_FRONTEND),)
$(FRONTEND_DEPS_STAMP): frontend/package.json $(wildcard frontend/package-lock.json)
	cd frontend && if [ -f package-lock.json ]; then npm ci --no-audit --no-fund; else npm install --no-audit --no-fund; fi
	@touch $@

frontend/dist/index.html: $(FRONTEND_DEPS_STAMP) $(FRONTEND_SRC) | $(BACKEND_STAMP)
	cd frontend && PATH="$(BIN):$$PATH" npm run build
	@touch $@

frontend: frontend/dist/index.html
else
frontend:
	@true
endif

# Playwright drives Debian's Chromium (browsers cannot be downloaded any other way here).
chromium:
	@if [ ! -x $(CHROMIUM) ]; then \
	  echo "installing Debian's chromium for the browser tests"; \
	  SUDO=$$( [ "$$(id -u)" = 0 ] && echo "" || echo sudo ); \
	  $$SUDO apt-get update -qq; \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq chromium; \
	fi

# The PostgreSQL store's tests start a throwaway server from Debian's binaries (initdb, pg_ctl).
postgresql:
	@if ! ls /usr/lib/postgresql/*/bin/initdb >/dev/null 2>&1 && ! command -v initdb >/dev/null; then \
	  echo "installing Debian's postgresql for the PostgreSQL store tests"; \
	  SUDO=$$( [ "$$(id -u)" = 0 ] && echo "" || echo sudo ); \
	  $$SUDO apt-get update -qq; \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq postgresql; \
	fi

setup: backend frontend

run: setup
	@echo ""
	@echo "  BondStudio: http://$(HOST):$(PORT)"
	@echo ""
	$(BIN)/bondstudio serve --host $(HOST) --port $(PORT)

# The checkers: ruff (lint and format) over the Python, pyright's basic mode over the package,
# ESLint (typescript-eslint, React's rules of hooks) over the editor. About a minute of CPU.
lint: setup
	$(BIN)/ruff check backend tests bench tools
	$(BIN)/ruff format --check backend tests bench tools
	$(BIN)/basedpyright --pythonpath $(BIN)/python -p backend/pyproject.toml
ifneq ($(HAVE_FRONTEND),)
	cd frontend && npm run lint
endif

test: setup lint postgresql $(if $(HAVE_FRONTEND),chromium)
	$(BIN)/python -m pytest tests -q
ifneq ($(HAVE_FRONTEND),)
	cd frontend && PATH="$(BIN):$$PATH" npm test
	cd frontend && PATH="$(BIN):$$PATH" npm run e2e
endif

bench: backend postgresql $(if $(HAVE_FRONTEND),frontend chromium)
	$(BIN)/python bench/engine_bench.py
	$(BIN)/python bench/large_models_bench.py
	$(BIN)/python bench/cache_memory_bench.py
	$(BIN)/python bench/linearize_bench.py
	$(BIN)/python bench/events_bench.py
	$(BIN)/python bench/impacts_bench.py
	$(BIN)/python bench/fit_bench.py
	$(BIN)/python bench/study_bench.py
	$(BIN)/python bench/api_latency.py
	$(BIN)/python bench/store_bench.py
	$(BIN)/python bench/workers_bench.py
	$(BIN)/python bench/follow_bench.py
	$(BIN)/python bench/auth_bench.py
ifneq ($(HAVE_FRONTEND),)
	cd frontend && node scripts/bench-frequency-slider.mjs
endif

clean:
	rm -rf $(VENV) frontend/node_modules frontend/dist
