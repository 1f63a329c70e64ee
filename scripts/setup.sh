#!/usr/bin/env bash
# Installs what the project needs and is missing on this machine; safe to run again (each step checks first).
#   scripts/setup.sh          toolchain for building and serving (wasm target, wasm-pack, wasm-bindgen, Node packages)
#   scripts/setup.sh --test   the same, plus Chromium and ChromeDriver for the browser tests
# Everything comes from the package registries (crates.io, npm, Debian): nothing else is reachable here.
set -euo pipefail
cd "$(dirname "$0")/.."
want_browser=0
[[ "${1:-}" == "--test" ]] && want_browser=1
export PATH="$HOME/.cargo/bin:$PATH"
say() { printf '[setup] %s\n' "$*"; }

if ! rustup target list --installed 2>/dev/null | grep -qx wasm32-unknown-unknown; then
  say "adding the wasm32-unknown-unknown target"
  rustup target add wasm32-unknown-unknown
fi

if ! command -v wasm-pack >/dev/null 2>&1; then
  say "installing wasm-pack from crates.io (about 1.5 minutes, once)"
  cargo install wasm-pack --locked
fi

# wasm-pack needs a wasm-bindgen CLI of exactly the version in Cargo.lock; its own download of
# prebuilt binaries cannot work here, so build it from crates.io (about 4 minutes, once).
bindgen_version=$(awk '/^name = "wasm-bindgen"$/{getline; gsub(/[^0-9.]/,""); print; exit}' Cargo.lock)
if [[ -z "$bindgen_version" ]]; then
  say "Cargo.lock names no wasm-bindgen version"; exit 1
fi
if ! wasm-bindgen --version 2>/dev/null | grep -q " $bindgen_version\b"; then
  say "installing wasm-bindgen-cli $bindgen_version from crates.io (about 4 minutes, once)"
  # --locked first (reproducible); if its lock file names a crate version the registry does not
  # serve (seen: webpki-roots 1.0.11 for 0.2.130), let cargo resolve the dependencies itself.
  cargo install wasm-bindgen-cli --version "$bindgen_version" --locked --force \
    || cargo install wasm-bindgen-cli --version "$bindgen_version" --force
fi

if [[ ! -d node_modules/playwright-core ]] || [[ package-lock.json -nt node_modules/.package-lock.json ]]; then
  say "installing Node packages (npm ci)"
  npm ci --no-audit --no-fund
fi

if (( want_browser )); then
  if ! command -v chromium >/dev/null 2>&1 || ! command -v chromedriver >/dev/null 2>&1; then
    say "installing Debian's chromium and chromium-driver"
    if [[ $(id -u) -eq 0 ]]; then SUDO=""; else SUDO="sudo"; fi
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq chromium chromium-driver
  fi
fi
# The build and the tests need about 3 GB under target/ (native test profile about 1 GB, wasm about
# 0.7 GB, the CLI tools in ~/.cargo); a disk that filled up once ended a CI run in the compiler.
free_kb=$(df -Pk . 2>/dev/null | awk 'NR==2 {print $4}' || true)
if [[ "$free_kb" =~ ^[0-9]+$ ]]; then
  if (( free_kb < 4 * 1024 * 1024 )); then
    say "warning: only $((free_kb / 1024)) MB free on this disk; the build and tests need about 3 GB"
  fi
  say "ready ($((free_kb / 1024 / 1024)) GB free)"
else
  say "ready"
fi
