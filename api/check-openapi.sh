#!/usr/bin/env bash
# Validates openapi.yaml against the OpenAPI 3.1 specification and checks
# that every example file it references exists and is JSON.
set -euo pipefail
cd "$(dirname "$0")/.."
VENV=${VENV:-.venv}
"$VENV/bin/openapi-spec-validator" openapi.yaml
"$VENV/bin/python" - <<'PY'
import json, pathlib, re, sys
refs = re.findall(r"externalValue:\s*(\S+)", pathlib.Path("openapi.yaml").read_text())
bad = [r for r in refs if not pathlib.Path(r).is_file()]
for r in refs:
    if r not in bad:
        json.loads(pathlib.Path(r).read_text())
if bad:
    sys.exit(f"openapi.yaml references missing examples: {bad}")
print(f"openapi.yaml: {len(refs)} example files present and valid JSON")
PY
