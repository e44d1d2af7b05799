"""Differential-drive robots in IR-SIM (a simulator from the package
registry, not written here) crossing to their antipodes, driven by connctl.

    python examples/python/irsim_swap.py [BASE_URL] [--steps K] [--robots N]

IR-SIM integrates its own robots and checks its own collisions; every step
this script reads the poses from IR-SIM, asks connctl for [v, omega] (a goal
law kept connected by the lambda_2 barrier, through the unicycle model and
its barrier certificate), and hands them back to IR-SIM. What it reports
comes from IR-SIM's state: its collision flags, the arrivals, and lambda_2
of the disk graph computed here from IR-SIM's poses with NumPy.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile

import numpy as np

os.environ.setdefault("MPLBACKEND", "Agg")

import irsim  # noqa: E402

from connctl import Client  # noqa: E402

RADIUS = 0.2  # IR-SIM's robot discs (m)
RANGE = 4.0  # communication range of the lambda_2 barrier and of the check (m)


def world(n: int, ring: float, path: str) -> np.ndarray:
    """An IR-SIM world of n diff-drive robots on a ring facing its centre; returns the goals."""
    angles = 2 * np.pi * np.arange(n) / n + 0.1 * (np.arange(n) % 2)
    start = np.stack([5 + ring * np.cos(angles), 5 + ring * np.sin(angles), angles + np.pi], axis=1)
    goals = np.stack([10 - start[:, 0], 10 - start[:, 1]], axis=1)
    robots = "\n".join(
        f"  - kinematics: {{name: 'diff'}}\n"
        f"    shape: {{name: 'circle', radius: {RADIUS}}}\n"
        f"    state: [{s[0]:.4f}, {s[1]:.4f}, {s[2]:.4f}]\n"
        f"    goal: [{g[0]:.4f}, {g[1]:.4f}, 0]\n"
        f"    vel_min: [-1.0, -3.0]\n"
        f"    vel_max: [1.0, 3.0]\n"
        f"    goal_threshold: 0.3\n"  # the law drives the projection point (l = 0.2 m) to the goal
        for s, g in zip(start, goals)
    )
    with open(path, "w") as f:
        f.write(
            "world:\n  height: 10\n  width: 10\n  step_time: 0.05\n  sample_time: 0.05\n"
            "  offset: [0, 0]\n  collision_mode: 'unobstructed'\n  control_mode: 'auto'\n\n"
            "robot:\n" + robots
        )
    return goals


def lambda2(p: np.ndarray, r: float) -> float:
    """lambda_2 of the unit-weight disk graph of radius r (NumPy, not connctl)."""
    d = np.linalg.norm(p[:, None, :] - p[None, :, :], axis=2)
    a = ((d < r) & (d > 0)).astype(float)
    return float(np.linalg.eigvalsh(np.diag(a.sum(1)) - a)[1])


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("base_url", nargs="?", default="http://127.0.0.1:8080")
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--robots", type=int, default=8)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "swap.yaml")
        goals = world(a.robots, 3.5, path)
        env = irsim.make(path, display=False, disable_all_plot=True, log_level="WARNING")
        robots = env.robot_list
        client = Client(a.base_url, strict=False)
        stepper = client.stepper(
            {"kind": "lambda2_barrier", "min_lambda2": 0.05, "range": RANGE,
             "nominal": {"kind": "goal", "mode": "all", "gain": 0.6}},
            model={"kind": "unicycle", "projection_distance": 0.2, "v_max": 0.8, "omega_max": 3.0},
            goal=goals,
            filter={"safety_distance": 2 * RADIUS + 0.1, "gamma": 5.0, "barrier": "linear"},
            dt=0.05,
        )
        collisions, lowest, relaxed, arrived_at = 0, np.inf, 0, None
        for k in range(a.steps):
            poses = np.array([r.state[:3, 0] for r in robots])
            lowest = min(lowest, lambda2(poses[:, :2], RANGE))
            step = stepper(poses=poses)
            if step.controls is None:
                print(f"step {k}: connctl gave no controls ({step.status})", file=sys.stderr)
                return 1
            relaxed += int(not step.ok)
            env.step([u.reshape(2, 1) for u in step.controls], action_id=list(range(len(robots))))
            collisions += sum(bool(r.collision_flag) for r in robots)
            if arrived_at is None and all(r.arrive_flag for r in robots):
                arrived_at = (k + 1) * 0.05
                break
        env.end(0)
        final = np.array([r.state[:2, 0] for r in robots])
        gap = float(np.max(np.linalg.norm(final - goals, axis=1)))
        print(f"IR-SIM {irsim.__version__}: {len(robots)} diff-drive robots, {k + 1} steps of 0.05 s")
        print(f"  collisions flagged by IR-SIM: {collisions}")
        print(f"  smallest lambda_2 of the {RANGE} m disk graph (IR-SIM's poses, NumPy): {lowest:.4f}")
        print(f"  all arrived (IR-SIM's flags): {'at %.2f s' % arrived_at if arrived_at else 'no'}; farthest from its goal {gap:.3f} m")
        print(f"  steps whose filter relaxed a row: {relaxed}")
        return 0 if collisions == 0 and lowest > 0 and arrived_at is not None else 1


if __name__ == "__main__":
    sys.exit(main())
