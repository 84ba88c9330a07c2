#!/usr/bin/env bash
# The main job (README): installs what the project needs, builds floatarm and
# the dashboard, and starts `floatarm serve` on data/floatarm.db, listening on
# 127.0.0.1:8080 with the dashboard at / (extra arguments go to serve, e.g.
# --port 9000 or --token SECRET). Ctrl-C stops it cleanly.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build-web.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build -j"$(nproc 2>/dev/null || echo 2)" --target floatarm
exec ./build/bin/floatarm serve --db data/floatarm.db "$@"
