"""Robots cross the Robotarium's arena to their antipodal points in the
Robotarium's own simulator (``rps``, headless), filtered by the barrier
certificate of ``connctl.robotarium``: the one line a Robotarium script
changes is the certificate's import.

    python examples/python/robotarium_crossing.py [--certificate connctl|session|none] [-n 10] [--iterations 1200]

Prints the simulator's own error counts (its collision, boundary and
actuator checks) and the farthest robot's distance to its goal, as JSON.
``--certificate none`` drives the same robots unfiltered: they collide.
``--certificate session`` runs the whole controller on connctl through one
control session, on the shipped ``unicycle_swap`` scenario (eight GRITS
bots; a goal law at the projection points, the unicycle model with the
bot's wheels, the Robotarium's certificate as the step's filter; ``-n`` is
the scenario's): each iteration sends the poses and applies [v; omega].
"""

from __future__ import annotations

import argparse
import json
import math
import os
import pathlib

os.environ.setdefault("MPLBACKEND", "Agg")

import numpy as np  # noqa: E402
import rps.robotarium as robotarium  # noqa: E402
from rps.utilities.controllers import create_si_position_controller  # noqa: E402
from rps.utilities.transformations import create_si_to_uni_mapping  # noqa: E402

# The one changed line; the Robotarium's is
# from rps.utilities.barrier_certificates import create_uni_barrier_certificate_with_boundary
from connctl.robotarium import create_uni_barrier_certificate_with_boundary  # noqa: E402
from connctl import Client  # noqa: E402

# The session's crossing: the shipped unicycle_swap scenario (eight GRITS
# bots, the goal law at their projection points, the Robotarium's
# certificate as the step's filter).
SWAP = pathlib.Path(__file__).resolve().parents[2] / "examples" / "scenarios" / "unicycle_swap.json"


def through_a_session(iterations: int) -> None:
    """The shipped crossing, every iteration one tick of one session."""
    doc = json.loads(SWAP.read_text())
    start, goals = np.array(doc["initial"]["poses"]).T, np.array(doc["goal"]).T
    n = start.shape[1]
    r = robotarium.Robotarium(number_of_robots=n, show_figure=False, sim_in_real_time=False,
                              initial_conditions=start)
    _, uni_to_si_states = create_si_to_uni_mapping()
    client = Client(os.environ.get("CONNCTL_URL", "http://127.0.0.1:8080"))
    scene = {k: doc[k] for k in ("model", "goal", "filter", "graph", "dt")}
    with client.session(doc["law"], **scene) as s:
        for _ in range(iterations):
            r.set_velocities(np.arange(n), s.tick(poses=r.get_poses().T).controls.T)
            r.step()
    report(r, n, goals, uni_to_si_states)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--certificate", choices=["connctl", "session", "none"], default="connctl")
    ap.add_argument("-n", type=int, default=10)
    ap.add_argument("--iterations", type=int, default=1200)
    args = ap.parse_args()
    if args.certificate == "session":
        through_a_session(args.iterations)
        return
    n = args.n
    # On an ellipse inside the arena, facing the centre; goals across it.
    t = 2 * math.pi * np.arange(n) / n
    start = np.vstack((1.2 * np.cos(t), 0.75 * np.sin(t), t + math.pi))
    goals = -start[:2]
    r = robotarium.Robotarium(number_of_robots=n, show_figure=False, sim_in_real_time=False,
                              initial_conditions=start)
    si_to_uni_dyn, uni_to_si_states = create_si_to_uni_mapping()
    controller = create_si_position_controller()
    certificate = create_uni_barrier_certificate_with_boundary() if args.certificate == "connctl" else None
    for _ in range(args.iterations):
        x = r.get_poses()
        dxi = controller(uni_to_si_states(x), goals)
        dxu = si_to_uni_dyn(dxi, x)
        if certificate is not None:
            dxu = certificate(dxu, x)
        r.set_velocities(np.arange(n), dxu)
        r.step()
    report(r, n, goals, uni_to_si_states)


def report(r: robotarium.Robotarium, n: int, goals: np.ndarray, uni_to_si_states: object) -> None:
    """The simulator's own error counts and the farthest robot from its goal."""
    x = r.get_poses()
    errors = {k: v for k, v in r._errors.items() if not k.endswith("_string")}
    far = float(np.max(np.linalg.norm(uni_to_si_states(x) - goals, axis=0)))  # type: ignore[operator]
    print(json.dumps({"errors": errors, "farthest_from_goal": far}))


if __name__ == "__main__":
    main()
