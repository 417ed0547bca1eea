#!/usr/bin/env bash
# Every test of the project: formatting, lints, doc links, the Rust workspace (unit,
# integration, golden images, CLI), the parity harness's own tests, the bench harness's own
# tests, and the three.js parity suite.
# .ci/run runs exactly this. Missing test dependencies are installed first.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-test-deps.sh
cargo fmt --all --check
cargo clippy --workspace --all-targets --locked -- -D warnings
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --workspace --document-private-items --locked   # every doc link resolves
cargo test --workspace --locked
cargo test -p shadekit-cli --locked --features ab --test cli bench_ab   # the A/B switch (bench/NOTES.md, Profiling)
(cd parity && node --test test/)
python3 -m unittest discover -s bench/lib -p 'test_*.py'   # bench/run's own logic (no peers needed)
parity/run
