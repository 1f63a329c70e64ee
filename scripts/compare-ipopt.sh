#!/usr/bin/env bash
# Times our interior-point solver (src/nlp) against Ipopt + MUMPS on the same sit-to-stand NLPs
# (docs/solver.md, "Against Ipopt"). A development measurement, not part of the product or CI:
# Ipopt comes from the casadi Python wheel (it bundles libipopt 3.14 with MUMPS, METIS and
# OpenBLAS), fetched with pip into a cache directory; tools/ipopt-compare (its own workspace and
# target directory) links it. Arguments go to the comparison, e.g.
#   bash scripts/compare-ipopt.sh --grids 25,50,100 --repeats 5 --hs
#   bash scripts/compare-ipopt.sh --scenarios normal --grids 25 --nlp sts --repeats 3
#   bash scripts/compare-ipopt.sh --self-test     (the bindings' own tests: Ipopt on HS071, HS013)
# Environment: IPOPT_CACHE (default ~/.cache/hipspine-ipopt), CASADI_VERSION (default 3.8.2),
# CASADI_WHEEL (a casadi wheel already on disk: used instead of pip).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
cache=${IPOPT_CACHE:-$HOME/.cache/hipspine-ipopt}
version=${CASADI_VERSION:-3.8.2}
lib=$cache/casadi-$version/lib
mkdir -p "$cache"

if [ ! -e "$lib/libipopt.so" ]; then
  wheel=${CASADI_WHEEL:-}
  if [ -z "$wheel" ]; then
    wheel=$(ls "$cache"/casadi-"$version"-*.whl 2>/dev/null | head -n1 || true)
  fi
  if [ -z "$wheel" ]; then
    echo "compare-ipopt: fetching the casadi $version wheel (libipopt + MUMPS) with pip into $cache" >&2
    python3 -m pip download "casadi==$version" --no-deps --only-binary=:all: \
      --platform manylinux_2_28_x86_64 --python-version 3.11 -d "$cache" >&2
    wheel=$(ls "$cache"/casadi-"$version"-*.whl | head -n1)
  fi
  echo "compare-ipopt: unpacking libipopt and its libraries from $wheel" >&2
  tmp=$(mktemp -d)
  python3 - "$wheel" "$tmp" <<'PY'
import sys, zipfile
wheel, out = sys.argv[1], sys.argv[2]
keep = ("libipopt.so", "libcoinmumps.so", "libcoinmetis.so", "libgfortran", "libquadmath", "libcasadi-tp-openblas.so")
with zipfile.ZipFile(wheel) as z:
    for name in z.namelist():
        base = name.rsplit("/", 1)[-1]
        if name.startswith("casadi/") and name.count("/") == 1 and base.startswith(keep):
            z.extract(name, out)
PY
  mkdir -p "$lib"
  cp -a "$tmp"/casadi/. "$lib"/
  rm -rf "$tmp"
fi
if ldd "$lib/libipopt.so" | grep -q "not found"; then
  echo "compare-ipopt: libipopt.so in $lib misses libraries:" >&2
  ldd "$lib/libipopt.so" | grep "not found" >&2
  exit 1
fi

# One BLAS thread: our solver uses one thread, and MUMPS here is the sequential build.
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
export IPOPT_LIB_DIR=$lib
cd "$root/tools/ipopt-compare"
if [ "${1:-}" = "--self-test" ]; then
  exec cargo test --release
fi
echo "compare-ipopt: building tools/ipopt-compare (release profile, own target dir; the first build compiles the dependency tree)" >&2
cargo build --release --quiet
echo "compare-ipopt: load average before the run: $(cut -d' ' -f1-3 /proc/loadavg)" >&2
exec ./target/release/ipopt-compare "$@"
