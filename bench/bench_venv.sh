# Sourced by the benchmark runners: the venv of the PyPI peers (with Debian's site packages for
# Open3D, NumPy and Matplotlib), used by benchmarks only. ensure_bench_venv MODULE PIP_SPEC sets
# $venv and installs PIP_SPEC there unless MODULE already imports.
export PATH=/usr/bin:$PATH
venv=${BENCH_VENV:-/tmp/polyhedral_exploration_bench_venv}
ensure_bench_venv() {
  if ! "$venv/bin/python" -c "import $1" 2>/dev/null; then
    [ -x "$venv/bin/python" ] || /usr/bin/python3 -m venv --system-site-packages "$venv"
    "$venv/bin/pip" install --quiet "$2"
  fi
}
