"""``client.session``: the same steps as the stateless stepper, over one
WebSocket; a bad tick raises and the session goes on; a session resumes
from its state on a new connection (as on another replica) with no step
lost or repeated."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from connctl import Client, ProblemError

SCENE: dict[str, Any] = dict(graph={"communication_radius": 1.0}, filter={"safety_distance": 0.3}, u_max=0.5, dt=0.05)
LAW = {"kind": "hybrid_links", "nominal": {"kind": "goal", "mode": "all"}}
GOAL = [[3.0, 1.0], [3.0, 0.0], [0.0, 1.0], [0.0, 0.0]]


def start() -> np.ndarray:
    return np.array([[0.0, 0.0], [0.6, 0.0], [1.2, 0.0], [1.8, 0.0]])


def chain(client: Client, ticks: int) -> list[np.ndarray]:
    """The stateless steps' controls along the rollout they drive."""
    stepper = client.stepper(LAW, goal=GOAL, **SCENE)
    x, out = start(), []
    for _ in range(ticks):
        r = stepper(positions=x)
        assert r.controls is not None
        out.append(r.controls)
        x = x + 0.05 * r.controls
    return out


def test_a_session_ticks_as_the_stateless_stepper_steps(client: Client) -> None:
    reference = chain(client, 60)
    x = start()
    with client.session(LAW, goal=GOAL, **SCENE) as s:
        for k, want in enumerate(reference):
            r = s.tick(positions=x)
            assert r.controls is not None
            np.testing.assert_allclose(r.controls, want, rtol=0, atol=1e-12, err_msg=f"tick {k}")
            x = x + 0.05 * r.controls
        assert s.opened is not None and s.opened["n"] == 4
        assert s.state is not None and s.state["links"]
    assert s.ticks == 60


def test_a_bad_tick_raises_with_its_pointer_and_the_session_goes_on(client: Client) -> None:
    with client.session(LAW, goal=GOAL, **SCENE) as s:
        s.tick(positions=start())
        with pytest.raises(ProblemError) as e:
            s.tick(positions=start()[:3])
        assert e.value.status == 422 and e.value.pointers == ["/positions"]
        assert s.tick(positions=start()).controls is not None


def test_a_lost_connection_resumes_from_the_last_state_losing_and_repeating_no_step(client: Client) -> None:
    reference = chain(client, 40)
    x = start()
    with client.session(LAW, goal=GOAL, **SCENE) as s:
        for k, want in enumerate(reference):
            if k in (10, 25):
                # The server (or its replica) vanishes between two ticks.
                assert s._ws is not None
                s._ws._sock.close()
            r = s.tick(positions=x)
            assert r.controls is not None
            np.testing.assert_allclose(r.controls, want, rtol=0, atol=1e-12, err_msg=f"tick {k}")
            x = x + 0.05 * r.controls
        assert s.reopened == 2


def test_a_closed_session_hands_back_the_state_a_new_one_resumes_from(client: Client) -> None:
    reference = chain(client, 30)
    x = start()
    with client.session(LAW, goal=GOAL, send_state="on_close", **SCENE) as s:
        for want in reference[:15]:
            r = s.tick(positions=x)
            assert r.state is None and r.controls is not None
            x = x + 0.05 * r.controls
        closed = s.close()
    assert closed is not None and closed["ticks"] == 15
    with client.session(LAW, goal=GOAL, state=closed["state"], **SCENE) as s:
        for k, want in enumerate(reference[15:], start=15):
            r = s.tick(positions=x)
            assert r.controls is not None
            np.testing.assert_allclose(r.controls, want, rtol=0, atol=1e-12, err_msg=f"tick {k}")
            x = x + 0.05 * r.controls
