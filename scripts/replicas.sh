#!/usr/bin/env bash
# Start or stop N connctl replicas behind HAProxy on loopback.
#
#   scripts/replicas.sh start N PORT [--tls CERT.pem]   # balancer on 127.0.0.1:PORT
#   scripts/replicas.sh stop
#
# Replicas listen on free loopback ports; their pids, ports and the HAProxy
# config as used are in target/replicas/ (replica-K.pid, ports, haproxy.cfg).
# Environment given to this script (CONNCTL_*) reaches every replica.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
DIR="${REPLICAS_DIR:-$ROOT/target/replicas}"
BIN="${CONNCTL:-$ROOT/target/release/connctl}"

free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

stop() {
  [ -d "$DIR" ] || return 0
  for f in "$DIR"/*.pid; do
    [ -e "$f" ] || continue
    kill "$(cat "$f")" 2>/dev/null || true
  done
  sleep 0.3
  for f in "$DIR"/*.pid; do
    [ -e "$f" ] || continue
    kill -9 "$(cat "$f")" 2>/dev/null || true
    rm -f "$f"
  done
}

case "${1:-}" in
  start)
    n="${2:?how many replicas}"; port="${3:?balancer port}"; cert=""
    if [ "${4:-}" = "--tls" ]; then cert="${5:?a PEM with the certificate and key}"; fi
    stop
    mkdir -p "$DIR"
    : > "$DIR/ports"
    servers=""
    for k in $(seq 1 "$n"); do
      p="$(free_port)"
      # Readiness goes false 300 ms before the listener closes on SIGTERM,
      # longer than HAProxy's 200 ms check interval: it stops routing first.
      CONNCTL_DRAIN_MS="${CONNCTL_DRAIN_MS:-300}" "$BIN" serve --bind "127.0.0.1:$p" \
        >"$DIR/replica-$k.log" 2>&1 &
      echo $! > "$DIR/replica-$k.pid"
      echo "$p" >> "$DIR/ports"
      servers+="    server r$k 127.0.0.1:$p check"$'\n'
    done
    tls=""
    bind="127.0.0.1:$port"
    if [ -n "$cert" ]; then bind="127.0.0.1:$port ssl crt $cert"; fi
    python3 - "$ROOT/deploy/haproxy.cfg.in" "$DIR/haproxy.cfg" "$bind" "$servers" <<'PY'
import sys
src, dst, bind, servers = sys.argv[1:5]
text = open(src).read().replace("@BIND@", bind).replace("@TLS@\n", "").replace("@SERVERS@\n", servers)
open(dst, "w").write(text)
PY
    for p in $(cat "$DIR/ports"); do
      for _ in $(seq 100); do
        curl -sf "http://127.0.0.1:$p/readyz" >/dev/null && break
        sleep 0.05
      done
    done
    haproxy -f "$DIR/haproxy.cfg" -D -p "$DIR/haproxy.pid"
    # Healthy once every replica has passed its checks (rise 2).
    sleep 0.6
    echo "balancer on $bind in front of $n replicas: $(tr '\n' ' ' < "$DIR/ports")"
    ;;
  stop) stop ;;
  *) echo "usage: $0 start N PORT [--tls CERT.pem] | stop" >&2; exit 2 ;;
esac
