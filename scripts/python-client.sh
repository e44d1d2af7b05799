#!/usr/bin/env bash
# The Python client from a clean venv: install, mypy --strict, its tests
# against a real server, the IR-SIM example (a registry simulator driven by
# the client, headless) and a short latency run.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
VENV="$ROOT/target/pyclient"
BIN="$ROOT/target/release/connctl"
# Pinned so CI resolves the same set on every fresh machine.
# robotarium-python-simulator (rps) is the Robotarium's own simulator, from
# PyPI: the drop-in certificates run inside it; cvxopt and matplotlib are
# what it imports.
PINS=(numpy==2.4.6 orjson==3.13.0 websockets==16.0 pytest==9.0.2 mypy==2.4.1 scipy==1.17.1 ir-sim==2.10.2
      robotarium-python-simulator==0.0.0 cvxopt==1.3.3 matplotlib==3.11.2)

rm -rf "$VENV"
python3 -m venv "$VENV"
rm -rf "$ROOT/clients/python/build"
"$VENV/bin/pip" install --quiet --disable-pip-version-check "$ROOT/clients/python" "${PINS[@]}"
# Installing leaves the source tree as it was.
if [ -e "$ROOT/clients/python/build" ]; then
  echo "pip install wrote clients/python/build into the source tree" >&2
  exit 1
fi

cd "$ROOT/clients/python"
"$VENV/bin/mypy" --strict src tests
CONNCTL="$BIN" "$VENV/bin/pytest" -q -p no:cacheprovider tests

PORT="$("$VENV/bin/python" -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"
"$BIN" serve --bind "127.0.0.1:$PORT" >/dev/null 2>&1 &
SERVER=$!
trap 'kill $SERVER 2>/dev/null || true' EXIT
for _ in $(seq 100); do
  curl -sf "http://127.0.0.1:$PORT/readyz" >/dev/null && break
  sleep 0.1
done
MPLBACKEND=Agg "$VENV/bin/python" "$ROOT/examples/python/irsim_swap.py" "http://127.0.0.1:$PORT" 2> >(grep -v -e WARNING -e backend -e "Failed to use" >&2)
"$VENV/bin/python" bench/latency.py "http://127.0.0.1:$PORT" --calls 300 --markdown
