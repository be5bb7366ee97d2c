#!/usr/bin/env bash
# Everything xdio_bench needs on a fresh machine, into the active Python environment.
#  1. Debian libraries for headless (EGL / OSMesa) rendering, and chromium for the web
#     leaderboard's browser test, when run as root with apt-get.
#  2. torch 2.13.0 first, by exact version: that release's CPU wheel is what this machine
#     provides; letting pip resolve torch through the package's dependencies could pull a
#     multi-GB CUDA build instead.
#  3. The package itself, editable, with the test extras.
set -euo pipefail
cd "$(dirname "$0")/.."

if command -v apt-get >/dev/null 2>&1 && [ "$(id -u)" = 0 ]; then
    if ! dpkg -s libegl1 libosmesa6 libgl1 chromium >/dev/null 2>&1; then
        apt-get update -qq
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libegl1 libosmesa6 libgl1 chromium >/dev/null
    fi
else
    echo "setup: not root or no apt-get; install libegl1 libosmesa6 libgl1 (offscreen rendering) and" \
         "chromium (the web leaderboard's browser test) yourself" >&2
fi

python -m pip install -q --disable-pip-version-check "torch==2.13.0"
python -m pip install -q --disable-pip-version-check -e ".[test]"
python -c "import torch, xdio_bench; print(f'xdio_bench {xdio_bench.__version__} ready (torch {torch.__version__})')"
