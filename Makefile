# footmark: the two commands are `make demo` and `make test`.
CARGO ?= cargo
export FOOTMARK_SHARED ?= $(abspath ../shared)

.PHONY: demo test deps build bench fmt fuzz

deps:
	bash scripts/install-deps.sh

demo: deps
	$(CARGO) run --release -p footmark -- demo --out out/demo

test: deps
	$(CARGO) fmt --all --check
	$(CARGO) clippy --workspace --all-targets --all-features -- -D warnings
	# dependency policy, offline (after clippy has fetched every crate): crates.io sources
	# only, permissive licences (listed in docs/dependencies.md), no crate twice without a reason
	python3 scripts/check_deps.py
	RUSTDOCFLAGS="-D warnings" $(CARGO) doc --workspace --no-deps --all-features
	# the EKF alone (no readers, classifier, rand or rayon) keeps building
	$(CARGO) clippy -p footmark-ins --no-default-features --lib -- -D warnings
	$(CARGO) test --workspace --all-features

build: deps
	$(CARGO) build --release -p footmark

bench: deps
	$(CARGO) bench --workspace

fmt:
	$(CARGO) fmt --all

# Longer stable fuzzing of the readers (`make test` runs the same harness for 3 s per
# reader); coverage-guided nightly targets: docs/fuzzing.md.
FUZZ_SECONDS ?= 120
fuzz: deps
	FOOTMARK_FUZZ_SECONDS=$(FUZZ_SECONDS) $(CARGO) test --release -p footmark-io --test fuzz_readers -- --nocapture
