#!/usr/bin/env bash
# Generates a Python client from openapi.yaml with a third-party generator
# (openapi-python-client), failing on any warning it prints, then calls
# every endpoint through it against a connctl on a free loopback port.
set -euo pipefail
cd "$(dirname "$0")/../.."
VENV=${VENV:-.venv}
PY="$VENV/bin/python"
OUT=$(mktemp -d /tmp/connctl-generated.XXXXXX)
log="$OUT/generate.log"
(cd "$OUT" && "$OLDPWD/$VENV/bin/openapi-python-client" generate --meta none \
  --path "$OLDPWD/openapi.yaml" --config "$OLDPWD/api/generated-client/config.yaml") >"$log" 2>&1 \
  || { cat "$log"; exit 1; }
if grep -qi 'warning' "$log"; then
  echo "openapi-python-client warned about openapi.yaml:" >&2
  cat "$log" >&2
  exit 1
fi
source scripts/loopback-server.sh
trap 'stop_servers; rm -rf "$OUT"' EXIT
start_server
"$PY" api/generated-client/check.py --url "$URL" --package "$OUT"
