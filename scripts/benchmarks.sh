#!/usr/bin/env bash
# Writes BENCHMARKS.md: connctl against its peers on the same instances in
# the same run (examples/peers.rs, then benches/peers/compare.py), and the
# bounded load and overload runs (api/load.sh). `make bench` calls it after
# the criterion benchmarks.
set -euo pipefail
cd "$(dirname "$0")/.."
PEERS_VENV=benches/peers/.venv
if [ ! -x "$PEERS_VENV/bin/python" ] || [ benches/peers/requirements.txt -nt "$PEERS_VENV/.installed" ]; then
  python3 -m venv "$PEERS_VENV"
  "$PEERS_VENV/bin/pip" install --quiet --disable-pip-version-check -r benches/peers/requirements.txt
  touch "$PEERS_VENV/.installed"
fi
cargo build --release --locked --features workloads --example peers --example echo_baseline --example overhead --example lambda2_steps --example session_ticks
OUT=target/peers
mkdir -p "$OUT"
./target/release/examples/peers "$OUT"
{
  echo "# Benchmarks"
  echo
  echo "Measured by \`make bench\` on $(date -u +%Y-%m-%d), $(nproc) cores ($(awk -F': ' '/model name/ {print $2; exit}' /proc/cpuinfo))."
  echo "Each table's times come from the same run: connctl's from \`examples/peers.rs\` (best of"
  echo "several runs, in process), the peers' from \`benches/peers/compare.py\` on the same"
  echo "instances (Python, including building the solver inputs, as a Python user would)."
  echo "Criterion results for every benchmark in \`benches/\` are in \`target/criterion/\`."
  echo
  "$PEERS_VENV/bin/python" benches/peers/compare.py "$OUT/instances.json"
  echo
  echo "## lambda2_max (Kim & Mesbahi) per step: the subspace relaxation against the full SDP"
  echo
  echo "In process (\`examples/lambda2_steps.rs\`), on connected teams at about six neighbours each,"
  echo "over consecutive periods of a closed loop. Both answers are scored by the exact lambda_2 of the"
  echo "linearised Laplacian at their step; the subspace answer is certified to the solver tolerance"
  echo "(2e-8 here), so a positive difference means the full SDP stopped further from the optimum."
  echo
  ./target/release/examples/lambda2_steps "$OUT"
  echo
  bash api/load.sh
} > BENCHMARKS.md
echo "wrote BENCHMARKS.md"
