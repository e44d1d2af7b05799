#!/usr/bin/env bash
# Bounded load and overload runs against connctl on loopback, with `hey`
# (Debian package): a fixed number of requests per endpoint at a fixed
# concurrency. Prints a markdown report (throughput, p50, p99, error rate,
# peak RSS) on stdout; `make bench` puts it into BENCHMARKS.md.
#
#   LOAD_REQUESTS (default 20000), LOAD_CONNECTIONS (default 32)
set -euo pipefail
cd "$(dirname "$0")/.."
N=${LOAD_REQUESTS:-20000}
C=${LOAD_CONNECTIONS:-32}
BIN=./target/release/connctl
command -v hey >/dev/null || { echo "hey is missing: apt-get install hey" >&2; exit 1; }
[ -x "$BIN" ] || { echo "build first: cargo build --release" >&2; exit 1; }
[ -x ./target/release/examples/echo_baseline ] && [ -x ./target/release/examples/overhead ] &&
  [ -x ./target/release/examples/session_ticks ] ||
  cargo build --release --example echo_baseline --example overhead --example session_ticks
WORK=$(mktemp -d)
source scripts/loopback-server.sh
trap 'stop_servers; kill $(jobs -p) 2>/dev/null || true; rm -rf "$WORK"' EXIT

python3 - "$WORK" <<'PY'
import json, math, random, sys
out = sys.argv[1]
def spread(n, seed, spacing=0.35):
    r = random.Random(seed); side = math.sqrt(n) * spacing * 1.6; pts = []
    while len(pts) < n:
        p = [r.uniform(0, side), r.uniform(0, side)]
        if all(math.hypot(p[0]-q[0], p[1]-q[1]) > spacing * 0.6 for q in pts): pts.append(p)
    return pts
def dump(name, body): json.dump(body, open(f"{out}/{name}.json", "w"))
x20, x50 = spread(20, 1), spread(50, 2)
dump("spectrum", {"proximity": {"positions": spread(100, 3), "radius": 0.6}})
dump("safe_velocity", {"positions": x50, "nominal": [[0.1, -0.05]] * 50, "u_max": 0.2,
                       "obstacles": [{"center": [1.0, 1.0], "radius": 0.2}]})
goal = [5.0, 5.0]
dump("step_consensus", {"positions": x20, "law": "consensus", "graph": {"communication_radius": 0.6}})
dump("step_barrier", {"positions": x20, "law": {"kind": "lambda2_barrier", "nominal": "goal"}, "goal": goal,
                      "graph": {"communication_radius": 0.6}, "u_max": 0.2})
dump("step_hybrid", {"positions": x20, "law": {"kind": "hybrid_links", "nominal": "goal"}, "goal": goal,
                     "graph": {"communication_radius": 0.6}, "u_max": 0.2})
x10 = spread(10, 4)
dump("step_consensus10", {"positions": x10, "law": "consensus", "graph": {"communication_radius": 0.6}})
dump("step_pursuit10", {"positions": x10, "law": "cyclic_pursuit"})
dump("overload", {"n": 1500, "edges": [[i - 1, i] for i in range(1, 1500)], "method": "dense", "eigenvectors": True})
PY

rss() { awk '/VmHWM/ {print $2 / 1024 " MiB"}' "/proc/$PID/status"; }
# hey's summary -> "rps | p50 ms | p99 ms | statuses | errors"
run() {
  run_url "$URL$1" "$2" "$3" "$4"
}
run_url() {
  local url=$1 body=$2 n=$3 c=$4
  hey -n "$n" -c "$c" -m POST -T application/json -D "$WORK/$body.json" "$url" >"$WORK/hey.txt" 2>&1 || true
  awk '
    /Requests\/sec:/ {rps = $2}
    /  50%% in/ || /50% in/ {p50 = $3 * 1000}
    /99% in/ {p99 = $3 * 1000}
    /Status code distribution/ {codes = 1; next}
    /Error distribution/ {codes = 0; errs = 1; next}
    codes && /\[[0-9]+\]/ {gsub(/[\[\]]/, "", $1); st = st (st ? ", " : "") $1 ": " $2; total += $2; if ($1 !~ /^2/) bad += $2}
    errs && /\[[0-9]+\]/ {gsub(/[\[\]]/, "", $1); failed += $1; bad += $1; total += $1}
    END {if (failed) st = st ", transport errors: " failed; printf "%.0f | %.2f | %.2f | %s | %.2f %%", rps, p50, p99, st, 100 * bad / (total ? total : 1)}' "$WORK/hey.txt"
}

echo "## Load (hey, $N requests per row, $C connections, loopback)"
echo
echo "| request | req/s | p50 (ms) | p99 (ms) | statuses | non-2xx |"
echo "| --- | --- | --- | --- | --- | --- |"
start_server
for row in "spectrum:/v1/graph/spectrum:spectrum, proximity n = 100" \
           "safe_velocity:/v1/control/safe-velocity:safe-velocity QP, n = 50" \
           "step_consensus:/v1/control/step:control/step consensus, n = 20" \
           "step_barrier:/v1/control/step:control/step lambda2_barrier (QP), n = 20" \
           "step_hybrid:/v1/control/step:control/step hybrid_links, n = 20"; do
  IFS=: read -r body path label <<<"$row"
  echo "| $label | $(run "$path" "$body" "$N" "$C") |"
done
echo
echo "Peak RSS of the server after these runs: $(rss)."
kill "$PID"; wait "$PID" 2>/dev/null || true

echo
echo "## Service overhead (control/step at n = 10 against a bare axum JSON echo, same run)"
echo
echo "The baseline (\`examples/echo_baseline.rs\`) parses the same body as JSON and echoes it back, on"
echo "the same runtime settings. Latencies at microsecond resolution from \`examples/overhead.rs\`"
echo "(sequential keep-alive requests per connection; one connection gives the latency floor, 32 the"
echo "throughput; the client shares the 2 cores with the server)."
echo
echo "| request | connections | p50 (µs) | p99 (µs) | req/s | p50 / echo's | req/s / echo's |"
echo "| --- | --- | --- | --- | --- | --- | --- |"
ECHO_PORT=$("$PY" -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
./target/release/examples/echo_baseline "127.0.0.1:$ECHO_PORT" >/dev/null 2>&1 &
ECHO_PID=$!
SERVER_PIDS+=("$ECHO_PID")
for _ in $(seq 50); do curl -sf "http://127.0.0.1:$ECHO_PORT/readyz" >/dev/null && break; sleep 0.1; done
start_server
OH=./target/release/examples/overhead
for c in 1 32; do
  read -r e50 e99 ers <<<"$($OH "http://127.0.0.1:$ECHO_PORT/echo" "$WORK/step_consensus10.json" "$N" "$c")"
  for row in "step_consensus10:control/step consensus" "step_pursuit10:control/step cyclic_pursuit"; do
    IFS=: read -r body label <<<"$row"
    read -r p50 p99 rps <<<"$($OH "$URL/v1/control/step" "$WORK/$body.json" "$N" "$c")"
    echo "| $label | $c | $p50 | $p99 | $rps | $(awk -v a="$p50" -v b="$e50" 'BEGIN {printf "%.2f", a / b}') | $(awk -v a="$rps" -v b="$ers" 'BEGIN {printf "%.2f", a / b}') |"
  done
  echo "| axum echo of the consensus body | $c | $e50 | $e99 | $ers | 1 | 1 |"
done
L2MAX=target/peers/lambda2_max_50.json
if [ -f "$L2MAX" ]; then
  echo
  echo "\`lambda2_max\` over loopback HTTP, one connection, on the first 50-agent team of the table above:"
  echo
  echo "| request | connections | p50 (µs) | p99 (µs) | req/s |"
  echo "| --- | --- | --- | --- | --- |"
  read -r p50 p99 rps <<<"$($OH "$URL/v1/control/step" "$L2MAX" 100 1)"
  echo "| control/step lambda2_max, n = 50 | 1 | $p50 | $p99 | $rps |"
fi
kill "$PID" "$ECHO_PID"; wait "$PID" "$ECHO_PID" 2>/dev/null || true

echo
echo "## Control sessions against control/step (the same closed loop, same run)"
echo
echo "\`examples/session_ticks.rs\`: a closed loop paced at 100 Hz, first over \`POST /v1/control/step\`"
echo "on one keep-alive connection (the state sent back each step), then the same states as ticks of"
echo "one session; each latency runs from encoding the request to decoding the answer, client"
echo "included. The two roads' controls are compared tick by tick. Then 64 sessions at once."
echo
start_server
SESSION_TICKS=${SESSION_TICKS:-10000}
./target/release/examples/session_ticks "$URL" "$SESSION_TICKS" 100 64
kill "$PID"; wait "$PID" 2>/dev/null || true

echo
echo "## Overload (solve budget 1 worker, 2 pending; 2000 dense 1500-node spectra, 64 connections)"
echo
start_server CONNCTL_SOLVE_WORKERS=1 CONNCTL_MAX_PENDING=2
echo "| request | req/s | p50 (ms) | p99 (ms) | statuses | non-2xx |"
echo "| --- | --- | --- | --- | --- | --- |"
hey -n 64 -c 64 -m POST -T application/json -D "$WORK/overload.json" "$URL/v1/graph/spectrum" >/dev/null 2>&1 &
HEY=$!
sleep 0.2
RETRY=$(curl -s -o /dev/null -D - -H 'content-type: application/json' --data-binary "@$WORK/overload.json" "$URL/v1/graph/spectrum" | tr -d '\r' | awk -F': ' 'tolower($1) == "retry-after" {print $2}')
wait "$HEY"
echo "| dense spectrum n = 1500 with eigenvectors | $(run /v1/graph/spectrum overload 2000 64) |"
echo
echo "A request refused while the budget was full carried Retry-After: ${RETRY:-none}."
echo "Peak RSS of the overloaded server: $(rss)."
kill "$PID"; wait "$PID" 2>/dev/null || true
