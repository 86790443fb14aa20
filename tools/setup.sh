#!/usr/bin/env bash
# `make setup`: everything a fresh machine needs, idempotent.
#  1. system tools (python3 with venv, cmake, a C++ compiler): installed with apt-get
#     when missing and possible, else a message naming what is missing;
#  2. .venv with the exact wheels of requirements.txt (reinstalled only when it changes);
#  3. the fixes of docs/ros2-from-pypi.md (tools/fix_ros_wheels.py);
#  4. colcon build of the four packages in ros2_ws.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
PYTHON="${PYTHON:-python3}"

need_apt=()
command -v "$PYTHON" >/dev/null 2>&1 || need_apt+=(python3 python3-venv python3-dev)
command -v cmake >/dev/null 2>&1 || need_apt+=(cmake)
command -v c++ >/dev/null 2>&1 || command -v g++ >/dev/null 2>&1 || need_apt+=(g++)
command -v make >/dev/null 2>&1 || need_apt+=(make)
if command -v "$PYTHON" >/dev/null 2>&1 && ! "$PYTHON" -c "import venv, ensurepip" >/dev/null 2>&1; then
    need_apt+=(python3-venv)
fi
if [ ${#need_apt[@]} -gt 0 ]; then
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
        echo "setup: installing ${need_apt[*]} with apt-get"
        apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need_apt[@]}"
    else
        echo "setup: missing system tools: ${need_apt[*]}; install them (e.g. sudo apt-get install ${need_apt[*]}) and rerun" >&2
        exit 1
    fi
fi

# A headless browser for the report page's test (tests/dynamics/test_report_browser.py):
# Debian's chromium, driven by Playwright through the DevTools protocol. Optional: without
# it that one test is skipped, with its reason.
if ! command -v chromium >/dev/null 2>&1; then
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
        echo "setup: installing chromium (headless browser for the report page test) with apt-get"
        apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium \
            || echo "setup: chromium could not be installed; the report page's browser test will be skipped" >&2
    else
        echo "setup: no chromium: the report page's browser test will be skipped;" \
             "install it with: sudo apt-get install chromium" >&2
    fi
fi

# The headers of the interpreter are needed by rosidl's Python typesupport.
if ! "$PYTHON" -c "import sysconfig, os, sys; sys.exit(not os.path.isfile(os.path.join(sysconfig.get_paths()['include'], 'Python.h')))"; then
    echo "setup: Python.h of $("$PYTHON" --version) not found; install its development headers (python3-dev)" >&2
    exit 1
fi

if [ ! -x .venv/bin/python ]; then
    echo "setup: creating .venv with $("$PYTHON" --version)"
    "$PYTHON" -m venv .venv
fi
stamp=.venv/.requirements.sha256
want="$(sha256sum requirements.txt | cut -d' ' -f1)"
if [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
    echo "setup: installing requirements.txt into .venv"
    .venv/bin/python -m pip install --quiet --disable-pip-version-check -r requirements.txt
    echo "$want" > "$stamp"
else
    echo "setup: .venv is up to date with requirements.txt"
fi

.venv/bin/python tools/fix_ros_wheels.py

# colcon with the environment of setup.bash (the venv as an ament/CMake prefix).
# shellcheck disable=SC1091
set +u  # colcon's setup scripts read unset variables
. ./setup.bash
set -u
cd ros2_ws
# one compile job per core, without colcon's default load limit (-l: serial on a busy machine)
MAKEFLAGS="${NAO_COOP_MAKEFLAGS:--j$(nproc)}" colcon --log-base log build --event-handlers console_direct- summary+ \
    --cmake-args -DPython3_EXECUTABLE="$VIRTUAL_ENV/bin/python" -DBUILD_TESTING=OFF
echo "setup: done. Now: source setup.bash"
