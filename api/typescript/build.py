#!/usr/bin/env python3
"""Writes generated/client.ts: every request in api/examples/, each typed as
the request body of its endpoint in the types openapi-typescript generated
(generated/schema.d.ts), sent with openapi-fetch, and checked to answer 200.
A request the types refuse fails `tsc --strict`; one the server refuses
fails the run."""

import glob
import json
import os
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
# The example files are named by endpoint: the longest prefix wins.
PATHS = {
    "laplacian": "/v1/graph/laplacian",
    "spectrum": "/v1/graph/spectrum",
    "rigidity": "/v1/graph/rigidity",
    "safe_velocity": "/v1/control/safe-velocity",
    "step": "/v1/control/step",
    "edge_weights": "/v1/optimize/edge-weights",
    "add_edges": "/v1/optimize/add-edges",
    "simulate": "/v1/simulate",
    "compare": "/v1/compare",
}


def main() -> None:
    files = sorted(glob.glob(os.path.join(ROOT, "api", "examples", "*.request.json")))
    lines = [
        'import createClient from "openapi-fetch";',
        'import type { paths } from "./schema.js";',
        "",
        "const client = createClient<paths>({ baseUrl: process.argv[2] });",
        "let failed = 0;",
        "",
    ]
    for f in files:
        name = os.path.basename(f)
        key = next((p for p in sorted(PATHS, key=len, reverse=True) if name.startswith(p + "_")), None)
        if key is None:
            sys.exit(f"{name}: no endpoint for this example's name")
        body = json.dumps(json.load(open(f)))
        lines += [
            "{",
            f"  const {{ data, error, response }} = await client.POST({json.dumps(PATHS[key])}, {{ body: {body} }});",
            f"  if (response.status !== 200 || data === undefined) {{ failed++; console.error({json.dumps(name)}, response.status, error); }}",
            "}",
        ]
    # GET /v1/laws: each law's defaults can be sent back as a step's law
    # without a cast (sum's empty terms filled in).
    lines += [
        "{",
        '  const { data } = await client.GET("/v1/laws");',
        '  for (const law of data?.laws ?? []) {',
        '    const spec = law.defaults.kind === "sum" ? { kind: "sum" as const, terms: ["consensus" as const] } : law.defaults;',
        '    const { response } = await client.POST("/v1/control/step", {',
        "      body: { positions: [[0, 0], [1, 0], [0, 1]], law: spec, goal: [2, 2], formation: [[0, 0], [1, 0], [0, 1]] },",
        "    });",
        "    if (response.status !== 200 && response.status !== 422) { failed++; console.error(law.kind, response.status); }",
        "  }",
        "}",
        f'console.log(`typescript client: {len(files)} examples and the law defaults, ${{failed}} failed`);',
        "process.exit(failed === 0 ? 0 : 1);",
    ]
    os.makedirs(os.path.join(os.path.dirname(os.path.abspath(__file__)), "generated"), exist_ok=True)
    with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "generated", "client.ts"), "w") as out:
        out.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
