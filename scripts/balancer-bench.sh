#!/usr/bin/env bash
# Throughput of control/step (n = 20, hybrid_links) through HAProxy with 1,
# 2 and 3 replicas, and the balancer's added latency against a direct
# connection (one connection, sequential). Markdown on stdout. Bounded:
# hey -n per row.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
N="${REQUESTS:-6000}"
BODY="$(mktemp)"
trap 'rm -f "$BODY"; bash "$ROOT/scripts/replicas.sh" stop' EXIT
python3 - "$BODY" <<'PY'
import json, sys
x = [[0.4 * (i % 5), 0.4 * (i // 5)] for i in range(20)]
json.dump({"positions": x, "law": "hybrid_links", "graph": {"communication_radius": 0.6}}, open(sys.argv[1], "w"))
PY
PORT="$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"
row() {  # name url concurrency
  hey -n "$N" -c "$3" -m POST -T application/json -D "$BODY" "$2" > /tmp/hey.out
  rps="$(awk '/Requests\/sec/ {print $2}' /tmp/hey.out)"
  p50="$(awk '/ 50%/ {print $3 * 1000}' /tmp/hey.out)"
  p99="$(awk '/ 99%/ {print $3 * 1000}' /tmp/hey.out)"
  ok="$(awk '/\[200\]/ {print $2}' /tmp/hey.out)"
  echo "| $1 | $3 | ${rps%.*} | $p50 | $p99 | ${ok:-0} / $N |"
}
echo "| target | connections | req/s | p50 (ms) | p99 (ms) | 200s |"
echo "| --- | --- | --- | --- | --- | --- |"
for k in 1 2 3; do
  bash "$ROOT/scripts/replicas.sh" start "$k" "$PORT" >/dev/null
  first="$(head -1 "$ROOT/target/replicas/ports")"
  if [ "$k" = 1 ]; then
    row "direct, 1 replica" "http://127.0.0.1:$first/v1/control/step" 1
    row "HAProxy, 1 replica" "http://127.0.0.1:$PORT/v1/control/step" 1
    row "direct, 1 replica" "http://127.0.0.1:$first/v1/control/step" 16
  fi
  row "HAProxy, $k replicas" "http://127.0.0.1:$PORT/v1/control/step" 16
done
