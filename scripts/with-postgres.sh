#!/usr/bin/env bash
# Runs COMMAND... beside a private, throwaway PostgreSQL 15 server, the shell
# twin of tests/support/postgres_server.hpp, for tests run as separate
# processes (ctest runs each gtest case as one: they all share this server and
# take a database each, instead of an initdb each).
#
#   bash scripts/with-postgres.sh ctest --test-dir build -j2
#
# The server lives in a temporary folder (initdb -A trust -U postgres) and
# listens only on a Unix socket in that folder (listen_addresses=''), so it
# never meets the machine's own clusters. COMMAND sees PGHOST, PGPORT, PGUSER,
# PGDATABASE and FLOATARM_TEST_POSTGRES (the same as a libpq conninfo). On any
# exit the server is stopped and the folder removed; COMMAND's exit status is
# this script's.
set -euo pipefail

if [ "$#" -eq 0 ]; then
  echo "usage: scripts/with-postgres.sh COMMAND [ARG...]" >&2
  exit 2
fi

bindir=$(pg_config --bindir 2>/dev/null || true)
[ -n "$bindir" ] && [ -x "$bindir/initdb" ] || bindir=/usr/lib/postgresql/15/bin
if [ ! -x "$bindir/initdb" ]; then
  echo "with-postgres: no initdb in \`pg_config --bindir\` nor in $bindir (install postgresql-15)" >&2
  exit 1
fi

# initdb and postgres refuse to run as root: as root the server runs as `postgres`.
as_server=()
if [ "$(id -u)" -eq 0 ]; then
  if ! id postgres > /dev/null 2>&1; then
    echo "with-postgres: running as root and there is no 'postgres' user (install postgresql-15)" >&2
    exit 1
  fi
  as_server=(runuser -u postgres --)
fi

# In /tmp: the socket's path must stay short, and reachable by `postgres`.
folder=$(mktemp -d /tmp/floatarm-pg-XXXXXX)
cleanup() {
  "${as_server[@]}" "$bindir/pg_ctl" -D "$folder/data" -m immediate -w stop > /dev/null 2>&1 || true
  rm -rf "$folder"
}
trap cleanup EXIT
trap 'exit 129' HUP
trap 'exit 130' INT
trap 'exit 143' TERM
[ "${#as_server[@]}" -eq 0 ] || chown postgres: "$folder"

# No TCP listener and the socket in a private folder: no other server can hold
# this port, so any number is free here.
port=$(( 20000 + $$ % 40000 ))

if ! "${as_server[@]}" "$bindir/initdb" -A trust -U postgres -N -E UTF8 --locale=C \
    -D "$folder/data" > "$folder/initdb.log" 2>&1; then
  echo "with-postgres: initdb failed:" >&2
  cat "$folder/initdb.log" >&2
  exit 1
fi
if ! "${as_server[@]}" "$bindir/pg_ctl" -D "$folder/data" -l "$folder/server.log" \
    -o "-c listen_addresses='' -k $folder -p $port -c fsync=off -c max_connections=200" \
    -w -t 60 start > "$folder/pg_ctl.log" 2>&1; then
  echo "with-postgres: the server did not start:" >&2
  cat "$folder/pg_ctl.log" "$folder/server.log" >&2 || true
  exit 1
fi

export PGHOST="$folder" PGPORT="$port" PGUSER=postgres PGDATABASE=postgres
export FLOATARM_TEST_POSTGRES="host=$folder port=$port user=postgres dbname=postgres"
echo "with-postgres: PostgreSQL on $folder/.s.PGSQL.$port"

status=0
"$@" || status=$?
exit "$status"
