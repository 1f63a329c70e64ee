#!/usr/bin/env bash
# Every test of the project, in order: native Rust (unit, integration, CLI), Rust in headless
# Chromium (wasm_bindgen_test), then the page in headless Chromium (Playwright). Stops at the first failure.
#
# Each target's dependency tree is compiled once:
#   native: the `test` profile (opt-level 2) builds the tests and, for them, the `hipspine` binary
#           (target/debug/hipspine), which the page tests also use: no separate release build;
#   wasm32: the browser tests run on the `release` profile, the profile of the page's own build.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"
# On CI every build is from scratch: cargo's incremental caches (1.5 GB for our test binaries)
# would only cost time and disk.
if [[ -n "${CI:-}" ]]; then export CARGO_INCREMENTAL="${CARGO_INCREMENTAL:-0}"; fi
step() { printf '\n=== %s (%s)\n' "$*" "$(date -u +%H:%M:%S)"; }
started=$SECONDS

step "cargo test (native, test profile; also builds target/debug/hipspine for the page tests)"
cargo test --all-targets

step "wasm_bindgen_test in headless Chromium (release profile, shared with the page build)"
wasm-pack test --release --headless --chrome --chromedriver /usr/bin/chromedriver -- --test wasm_browser --test nlp_wasm

step "build the page (wasm, release, with the page tests' exports) and the static/offline bundles"
bash scripts/build-wasm.sh --test-exports
node scripts/build-dist.mjs

step "page tests (Playwright + Chromium)"
HIPSPINE_CLI="$PWD/target/debug/hipspine" node --test --test-concurrency=1 web-tests/

printf '\n=== every test passed in %d s\n' $((SECONDS - started))
