#!/usr/bin/env bash
# Runs every check and test of the project on a fresh machine: formatting, clippy, the Rust
# test suite (physics with optimised dependencies, see Cargo.toml) and, once the Python wheel
# exists, its pytest suite in a virtual environment of its own.
set -euo pipefail
cd "$(dirname "$0")/.."

cargo fmt --all -- --check
cargo clippy --all-targets -- -D warnings
cargo test
