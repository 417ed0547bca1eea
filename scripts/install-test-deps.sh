#!/usr/bin/env bash
# Installs what the tests need beyond the toolchains (Rust, Node): rustfmt and clippy, Debian's
# Chromium for the three.js parity suite, and the parity harness's npm packages. Idempotent:
# each step is skipped when its result is already there. apt-get needs root (as on CI).
set -euo pipefail
cd "$(dirname "$0")/.."
rustup component add rustfmt clippy >/dev/null 2>&1 || true
if [ ! -x /usr/lib/chromium/chromium ]; then
  apt-get update
  DEBIAN_FRONTEND=noninteractive apt-get install -y chromium
fi
# npm ci when node_modules is missing or older than the lock file.
if [ ! -d parity/node_modules ] || [ parity/package-lock.json -nt parity/node_modules/.package-lock.json ]; then
  (cd parity && npm ci --no-audit --no-fund)
fi
