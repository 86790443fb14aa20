#!/usr/bin/env bash
# `make demo`: the node suite on the demo trajectory with a live scheme switch, recorded
# to bags/demo_<time>/, then the run's summary and a plot (nao-coop demo). The demo stops at once,
# with that node's last log lines, if a node exits; the switch and the stop follow simulated time.
set -euo pipefail
cd "$(dirname "$0")/.."
nao-coop summary > /dev/null  # fails early, with a clear message, on a broken config
exec nao-coop demo "$@"  # e.g. tools/demo.sh --lockstep --out bags/mine
