# connctl: `make run` sets up and serves; `make test` sets up and runs every test and check.
SHELL := /bin/bash
.DEFAULT_GOAL := run

# Debian packages the build needs (libopenblas-dev: clarabel's SDP support).
SYSTEM_PACKAGES := libopenblas-dev pkg-config
VENV := .venv
# Debian packages the browser tests need: Chromium (driven headless; no
# browser is downloaded) and a font for its text.
BROWSER_PACKAGES := chromium fonts-dejavu-core
# Python tools the tests use: the OpenAPI validator, the example simulator
# client's requests + numpy, schemathesis for contract fuzzing,
# openapi-python-client (a third-party generator the spec must satisfy), and
# pytest + Playwright (its DevTools-protocol driver, pointed at Debian's
# Chromium) for the dashboard.
PY_TOOLS := openapi-spec-validator==0.9.0 requests==2.32.3 numpy==2.2.6 schemathesis==4.32.5 openapi-python-client==0.29.1 pytest==9.0.2 playwright==1.66.0
BIND ?= 127.0.0.1:8080

.PHONY: run test setup system-deps venv build lint unit contract client generated-client typescript python-client balancer deploy-check schemathesis hostile browser bench fuzz mutants mutants-diff clean

setup: system-deps venv

system-deps:
	@bash scripts/system-deps.sh $(SYSTEM_PACKAGES)

$(VENV)/.installed: Makefile
	python3 -m venv $(VENV)
	$(VENV)/bin/pip install --quiet --disable-pip-version-check $(PY_TOOLS)
	touch $@

venv: $(VENV)/.installed

# The same features as the tests: `make test` then builds nothing twice (the
# feature adds the benchmark instances, which the server never calls).
build: system-deps
	cargo build --release --locked --features workloads

run: build
	./target/release/connctl serve --bind $(BIND)

lint:
	cargo fmt --all -- --check
	cargo clippy --release --locked --all-targets --features workloads -- -D warnings

unit:
	cargo test --release --locked --features workloads

contract: venv
	bash api/check-openapi.sh

# The Python simulator client against a server on loopback.
client: build venv
	bash scripts/run-client.sh

# A client generated from openapi.yaml by a third-party generator (no
# warnings allowed), calling every endpoint against a server on loopback.
generated-client: build venv
	bash api/generated-client/run.sh

# The spec as TypeScript users meet it: openapi-typescript's types, every
# example request type-checked by tsc --strict and sent with openapi-fetch
# to a server on loopback (api/typescript/run.sh).
typescript: build
	bash api/typescript/run.sh

# The Python package (clients/python) from a clean venv: mypy --strict, its
# tests against a server on loopback, the IR-SIM example, a latency run.
python-client: build
	bash scripts/python-client.sh

# Replicas behind HAProxy on loopback (scripts/replicas.sh): the same
# trajectory through three replicas as through one, failover losing no step,
# 503 + Retry-After passed through, tokens over TLS at the balancer.
BALANCER_PACKAGES := haproxy openssl curl
balancer: build
	@bash scripts/system-deps.sh $(BALANCER_PACKAGES)
	@test -x target/pyclient/bin/pytest || bash scripts/python-client.sh
	cd tests/balancer && ../../target/pyclient/bin/pytest -q -s -p no:cacheprovider .

# The Kubernetes manifests against the Kubernetes schemas, offline
# (kubernetes-validate bundles them). The Dockerfile is not built here.
deploy-check: venv
	@test -x $(VENV)/bin/kubernetes-validate || $(VENV)/bin/pip install --quiet --disable-pip-version-check kubernetes-validate==1.37.0
	$(VENV)/bin/kubernetes-validate --strict deploy/k8s/*.yaml

# Contract fuzzing of the running server against openapi.yaml.
schemathesis: build venv
	bash api/schemathesis.sh

# The hostile-input suite: plausible large-team requests, two at a time, to
# one default server (peak RSS, lateness, work left running after a 504,
# SIGTERM with and without a drain timeout); docs/bounded-work.md.
hostile: build
	python3 tests/hostile/suite.py target/release/connctl --markdown target/hostile.md

# The dashboard in headless Chromium: deep links, what the page shows against
# what the API returns, keyboard and narrow-window checks; screenshots of each
# view go to target/browser/.
browser: build venv
	@bash scripts/system-deps.sh $(BROWSER_PACKAGES)
	$(VENV)/bin/pytest -q -p no:cacheprovider tests/browser

test: setup lint unit contract client generated-client typescript python-client balancer deploy-check schemathesis hostile browser

# Criterion benchmarks, then the peer comparison and load runs into BENCHMARKS.md
# (installs the peers in benches/peers/.venv and `hey` from Debian).
bench: system-deps
	@bash scripts/system-deps.sh hey curl
	cargo bench --locked --features workloads
	bash scripts/benchmarks.sh

# cargo-fuzz on every endpoint's request path (stable toolchain, no
# sanitizer), seeded from the OpenAPI examples. Not part of `make test`.
FUZZ_SECONDS ?= 300
fuzz:
	command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --locked
	bash fuzz/seed-corpus.sh
	cd fuzz && cargo fuzz run --sanitizer none requests corpus/requests -- -max_total_time=$(FUZZ_SECONDS) -timeout=5

# Mutation testing with cargo-mutants over the laws, the safe-velocity QP,
# the scenario metrics and the integrators (about 1240 mutants: a day on 2
# cores, so it runs one shard at a time, MUTANTS_SHARD=k/n; round-robin
# shards are systematic samples. Not part of `make test`). Results go to
# mutants.out/; docs/mutants.md records them.
MUTANTS_SHARD ?= 0/1
mutants:
	command -v cargo-mutants >/dev/null || cargo install cargo-mutants --locked
	cargo mutants --shard $(MUTANTS_SHARD) --sharding round-robin --profile mutants --timeout 180 --features workloads \
	  -f 'src/control/**/*.rs' -f src/optimize/rows.rs \
	  -f src/scenario/metrics.rs -f 'src/ode/*.rs'

# Mutants on every change: cargo-mutants over what changed since the last
# commit whose mutants were all run (MUTANTS_BASE, kept in
# docs/mutants-base), in the files where a bug hurts a robot or lets a
# request through: the laws, the safety filters of every model, the
# metrics and integrators, the admission costs and budget, and auth. A
# change to those files leaves no missed mutant in its diff
# (ARCHITECTURE.md, "Mutants on every change").
MUTANTS_BASE ?= $(shell cat docs/mutants-base)
MUTANTS_SCOPE = -f 'src/control/**/*.rs' -f src/optimize/rows.rs -f src/optimize/team.rs \
  -f src/optimize/unicycle.rs -f src/optimize/double_integrator.rs -f src/optimize/decentralized.rs \
  -f src/optimize/barrier_qp.rs -f src/optimize/tiny_qp.rs -f src/scenario/metrics.rs -f 'src/ode/*.rs' \
  -f 'src/app/*.rs' -f src/cost.rs -f src/api/budget.rs -f src/api/auth.rs -f src/app/nulls.rs \
  -f src/scenario/placement.rs -f src/control/laws/bounded.rs -f src/api/extract.rs -f src/api/listener.rs
mutants-diff:
	command -v cargo-mutants >/dev/null || cargo install cargo-mutants --locked
	mkdir -p target
	git diff $(MUTANTS_BASE) -- src > target/mutants.diff
	cargo mutants --in-diff target/mutants.diff --profile mutants --timeout 180 --features workloads $(MUTANTS_SCOPE)

clean:
	cargo clean
	rm -rf $(VENV)
