#!/usr/bin/env bash
# Runs every check and test of the project on a fresh machine: formatting, clippy, the API
# docs (warnings denied), the Rust test suite (physics with optimised dependencies, see
# Cargo.toml), packaging of each crate, then the Python wheel:
# built by maturin into a fresh virtual environment (.venv-test, with maturin, numpy, pytest and pytest-xdist,
# mypy and hypothesis from PyPI, the `viz` extra's rerun-sdk and pygltflib, ray, mujoco and cma), its stubs
# checked against the built module, and its pytest suite.
set -euo pipefail
cd "$(dirname "$0")/.."
# One build from scratch: incremental compilation would only add its caches to the disk.
export CARGO_INCREMENTAL="${CARGO_INCREMENTAL:-0}"

cargo fmt --all -- --check
cargo clippy --workspace --all-targets -- -D warnings
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --quiet
# Every library and test (the binaries are built for the tests to run; the examples are
# compiled by clippy above and, like the binaries, hold no tests), then the documentation's examples.
cargo test --lib --tests
cargo test --doc
# Each published crate packs on its own (no file reached outside it; mtran-py and
# mtran-benches are not published). The two without workspace dependencies are also
# compiled from their packages alone (checked, with the workspace's lock file, rather than
# built as `cargo package` would: the same errors in a fraction of the time); the other two
# would compile against copies of those that cargo keeps from an earlier run.
cargo package --workspace --exclude mtran-py --exclude mtran-benches --allow-dirty --quiet --no-verify
version="$(sed -n 's/^version = "\(.*\)"/\1/p' Cargo.toml | head -1)"
unpacked="$(mktemp -d)"
for crate in mtran-core mtran-rrt; do
    tar -xzf "target/package/$crate-$version.crate" -C "$unpacked"
    cp Cargo.lock "$unpacked/$crate-$version/"
    CARGO_TARGET_DIR="$PWD/target" cargo check --quiet --manifest-path "$unpacked/$crate-$version/Cargo.toml"
done
rm -rf "$unpacked"

PYTHON="${PYTHON:-python3}"
rm -rf .venv-test
"$PYTHON" -m venv .venv-test
# shellcheck disable=SC1091
source .venv-test/bin/activate
python -m pip install --quiet --upgrade pip
python -m pip install --quiet "maturin>=1.7,<2" "numpy>=1.21" "pytest>=7" "pytest-xdist>=3" "mypy>=1.8" "hypothesis>=6" \
    "pygltflib>=1.16" "rerun-sdk>=0.46" "ray>=2.9" "mujoco>=3.2" "cma>=3.3"
# The dev profile builds the dependencies optimised (Cargo.toml), reusing `cargo test`'s.
maturin develop --quiet
python -m mypy.stubtest mtran._mtran
# Two workers, each test file in one of them (a file's shared fixtures are made once).
python -m pytest -q --durations=10 -n 2 --dist loadfile tests
