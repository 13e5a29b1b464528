#!/usr/bin/env bash
# Reproduces the paper's Fig. 4(b) and Fig. 5 with the coach's own code.
#   tools/coach/reproduce.sh [BUILD_DIR] [OUT_DIR]
# Needs a built dtr-coach (BUILD_DIR/bin/dtr-coach) and python3-matplotlib (plot_coach.py).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../../build/default}
out=${2:-$PWD/coach-figures}
coach=$build/bin/dtr-coach
python=python3; [ -x /usr/bin/python3 ] && python=/usr/bin/python3  # Debian's, with python3-matplotlib
mkdir -p "$out"
"$coach" zones --max-n 100 --out "$out/fig4b_zones.csv"
"$coach" simulate --practices 200 --out "$out/fig5_cps.csv"
"$python" "$here/plot_coach.py" fig4b "$out/fig4b_zones.csv" "$out/fig4b_zones.png"
"$python" "$here/plot_coach.py" fig5 "$out/fig5_cps.csv" "$out/fig5_cps.png"
echo "figures in: $out"
