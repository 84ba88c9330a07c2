#!/usr/bin/env bash
# Builds the dashboard into web/dist (served by `floatarm serve` at /).
# Front-end packages come from the npm registry, pinned in web/package-lock.json
# and installed by `npm ci`; nothing is fetched from a CDN or at run time.
# Idempotent and fast when nothing changed: `npm ci` runs only when the lock
# file differs from the one the installed node_modules came from.
set -euo pipefail
cd "$(dirname "$0")/../web"

if ! command -v node > /dev/null || ! command -v npm > /dev/null; then
  echo "build-web: node and npm are needed (scripts/install-deps.sh installs them)" >&2
  exit 1
fi

stamp=node_modules/.floatarm-lock.sha256
want=$(sha256sum package-lock.json | cut -d' ' -f1)
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$want" ]; then
  echo "build-web: npm ci"
  npm ci --no-audit --no-fund --loglevel=error
  echo "$want" > "$stamp"
fi

node scripts/build.mjs
