#!/usr/bin/env bash
# The spec as TypeScript users meet it: types from openapi-typescript (the
# generator they pick, pinned in package-lock.json) with
# --default-non-nullable false (otherwise every property with a default is
# required, in requests too: openapi-typescript's documented behaviour), a
# client of every example request type-checked by tsc --strict, then run
# with openapi-fetch against a connctl on a free loopback port.
set -euo pipefail
cd "$(dirname "$0")"
command -v npm >/dev/null || bash ../../scripts/system-deps.sh nodejs npm
npm ci --silent --no-audit --no-fund
rm -rf generated out
mkdir -p generated
npx --no-install openapi-typescript ../../openapi.yaml -o generated/schema.d.ts --default-non-nullable false --silent
python3 build.py
npx --no-install tsc -p .
cd ../..
source scripts/loopback-server.sh
trap 'stop_servers' EXIT
start_server
node api/typescript/out/client.js "$URL"
