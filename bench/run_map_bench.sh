#!/usr/bin/env bash
# Runs the world-map benchmark. Usage: run_map_bench.sh BIN_DIR TUM_DIR OUT_DIR [args...]
# The peer (manifold3d, PyPI) lives in a venv with Debian's site packages, used here only.
set -euo pipefail
export PATH=/usr/bin:$PATH
bin=$1 tum=$2 out=$3
shift 3
venv=${BENCH_VENV:-/tmp/polyhedral_exploration_bench_venv}
if ! "$venv/bin/python" -c 'import manifold3d' 2>/dev/null; then
  /usr/bin/python3 -m venv --system-site-packages "$venv"
  "$venv/bin/pip" install --quiet 'manifold3d>=3.5,<4'
fi
exec "$venv/bin/python" "$(dirname "$0")/map_bench.py" --bin "$bin" --tum "$tum" --out "$out" "$@"
