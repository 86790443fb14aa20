#!/usr/bin/env bash
# `make demo`: the main job. The running node suite comes with the node-suite issue;
# until then the demo prints the model summary (never a fake run).
set -euo pipefail
nao-coop summary
