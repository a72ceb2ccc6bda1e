#!/usr/bin/env bash
# evaluate_map beside an independent evaluator (trimesh, in the bench venv) on the exploration
# benchmark's maps. Usage: run_independent_evaluation.sh RUNS_DIR [args...]
set -euo pipefail
source "$(dirname "$0")/bench_venv.sh"
ensure_bench_venv trimesh 'trimesh==5.1.0'
exec "$venv/bin/python" "$(dirname "$0")/independent_evaluation.py" --runs "$@"
