#!/usr/bin/env bash
# Runs the world-map benchmark. Usage: run_map_bench.sh BIN_DIR TUM_DIR OUT_DIR [args...]
set -euo pipefail
source "$(dirname "$0")/bench_venv.sh"
bin=$1 tum=$2 out=$3
shift 3
ensure_bench_venv manifold3d 'manifold3d>=3.5,<4'
exec "$venv/bin/python" "$(dirname "$0")/map_bench.py" --bin "$bin" --tum "$tum" --out "$out" "$@"
