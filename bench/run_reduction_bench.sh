#!/usr/bin/env bash
# Runs the scan-reduction benchmark. Usage: run_reduction_bench.sh BIN_DIR TUM_DIR OUT_DIR [args...]
# Peers from PyPI live in a venv (with Debian's site packages for Open3D and NumPy), used here only.
set -euo pipefail
export PATH=/usr/bin:$PATH
bin=$1 tum=$2 out=$3
shift 3
venv=${BENCH_VENV:-/tmp/polyhedral_exploration_bench_venv}
if ! "$venv/bin/python" -c 'import fast_simplification' 2>/dev/null; then
  /usr/bin/python3 -m venv --system-site-packages "$venv"
  "$venv/bin/pip" install --quiet 'fast-simplification==0.2.0'
fi
exec "$venv/bin/python" "$(dirname "$0")/reduction_bench.py" --bin "$bin" --tum "$tum" --out "$out" "$@"
