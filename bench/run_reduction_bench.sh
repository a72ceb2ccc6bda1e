#!/usr/bin/env bash
# Runs the scan-reduction benchmark. Usage: run_reduction_bench.sh BIN_DIR TUM_DIR OUT_DIR [args...]
set -euo pipefail
source "$(dirname "$0")/bench_venv.sh"
bin=$1 tum=$2 out=$3
shift 3
ensure_bench_venv fast_simplification 'fast-simplification==0.2.0'
exec "$venv/bin/python" "$(dirname "$0")/reduction_bench.py" --bin "$bin" --tum "$tum" --out "$out" "$@"
