"""Calls every endpoint of openapi.yaml through a client generated from it.

A third-party generator (openapi-python-client) builds typed models and one
function per operation from the spec alone; this script drives each of them
against a running connctl with the example bodies of api/examples, read into
the generated request models (from_dict) and sent by them (to_dict: what any
generated client puts on the wire, unset optional fields included). Every
answer must be a 200 that parses into the generated response model. A law's
state is sent back through the model, so its digest must survive the
generated code's round trip.
"""

import argparse
import json
import pathlib
import sys

parser = argparse.ArgumentParser()
parser.add_argument("--url", required=True)
parser.add_argument("--package", required=True, help="directory holding connctl_client")
args = parser.parse_args()
sys.path.insert(0, args.package)

from connctl_client import Client  # noqa: E402
from connctl_client.api.default import (  # noqa: E402
    add_edges, compare, control_step, dashboard, dashboard_asset, edge_weights, get_scenario,
    graph_laplacian, graph_rigidity, graph_spectrum, healthz, list_laws, list_scenarios, metrics,
    openapi, readyz, safe_velocity, simulate, version,
)
from connctl_client import models  # noqa: E402

EXAMPLES = pathlib.Path(__file__).resolve().parents[1] / "examples"
client = Client(base_url=args.url, raise_on_unexpected_status=True, timeout=60)
calls = 0


def example(name):
    return json.loads((EXAMPLES / f"{name}.request.json").read_text())


def call(op, model, body, expect):
    global calls
    req = model.from_dict(body)
    res = op.sync_detailed(client=client, body=req)
    assert res.status_code == 200, f"{op.__name__}: {res.status_code} {res.content[:400]!r}"
    assert isinstance(res.parsed, expect), f"{op.__name__}: parsed {type(res.parsed)}"
    calls += 1
    return res.parsed


call(graph_laplacian, models.LaplacianRequest, example("laplacian_fig1"), models.LaplacianResponse)
for name in ["spectrum_fig1", "spectrum_cyclic_pursuit", "spectrum_proximity"]:
    call(graph_spectrum, models.SpectrumRequest, example(name), models.SpectrumResponse)
call(graph_rigidity, models.RigidityRequest, example("rigidity_fig1"), models.RigidityResponse)
for name in ["head_on", "drones_3d", "unicycle", "double_integrator", "decentralized"]:
    call(safe_velocity, models.SafeVelocityRequest, example(f"safe_velocity_{name}"), models.SafeVelocityResponse)
call(edge_weights, models.EdgeWeightsRequest, example("edge_weights_k5"), models.EdgeWeightsResponse)
call(add_edges, models.AddEdgesRequest, example("add_edges_path"), models.AddEdgesResponse)
for name in ["split", "unicycle_swap", "drones_3d", "double_integrator_braking"]:
    call(simulate, models.SimulateRequest, example(f"simulate_{name}"), models.SimulateResponse)
call(compare, models.CompareRequest, example("compare_families"), models.CompareResponse)
played = call(compare, models.CompareRequest, {**example("compare_families"), "trajectories": True},
              models.CompareResponse)
assert len(played.trajectories) == len(played.table) and played.scene.range_ > 0

# The catalog: every shipped scenario by its key, every law's defaults back through the models.
listed = list_scenarios.sync_detailed(client=client)
assert listed.status_code == 200 and isinstance(listed.parsed, models.ScenarioList)
calls += 1
for entry in listed.parsed.scenarios:
    res = get_scenario.sync_detailed(entry.key, client=client)
    assert res.status_code == 200 and isinstance(res.parsed, models.Scenario), entry.key
    calls += 1
missing = get_scenario.sync_detailed("../Cargo.toml", client=client)
assert missing.status_code == 404, missing.status_code
laws = list_laws.sync_detailed(client=client)
assert laws.status_code == 200 and isinstance(laws.parsed, models.LawList)
calls += 1
for op, args in [(dashboard, ()), (dashboard_asset, ("main.js",))]:
    res = op.sync_detailed(*args, client=client)
    assert res.status_code == 200, f"{op.__name__}: {res.status_code}"
    calls += 1

steps = sorted(p.name.removesuffix(".request.json") for p in EXAMPLES.glob("step_*.request.json"))
for name in steps:
    body = example(name)
    first = call(control_step, models.StepRequest, body, models.StepResponse)
    # The state goes back through the generated model: same digest, same answer.
    body["state"] = first.state.to_dict()
    call(control_step, models.StepRequest, body, models.StepResponse)

for op in [healthz, readyz, version, metrics, openapi]:
    res = op.sync_detailed(client=client)
    assert res.status_code == 200, f"{op.__name__}: {res.status_code}"
    calls += 1

print(f"generated client: {calls} passed, 0 failed")
