#!/usr/bin/env bash
# Every test of the project: formatting, lints, then the whole Rust workspace (unit tests,
# integration tests, golden images, CLI tests). .ci/run runs this after installing what it needs.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo fmt --all --check
cargo clippy --workspace --all-targets --locked -- -D warnings
cargo test --workspace --locked
