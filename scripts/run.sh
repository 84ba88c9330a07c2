#!/usr/bin/env bash
# The main job (README): installs what the project needs, builds floatarm and
# runs it on the paper's default system.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build-web.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build -j"$(nproc 2>/dev/null || echo 2)" --target floatarm
exec ./build/bin/floatarm run examples/scenarios/paper-default.json "$@"
