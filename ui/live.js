// Watching a scenario run live, tick by tick, through one control session
// (GET /v1/control/session): the page is the simulator. It opens the session
// with the scenario's scene at its explicit start, sends each period's state,
// applies the controls for dt (Euler, in the model's own inputs), and draws
// the team after every tick with the comparison's playback panel.
//
// A browser cannot put a bearer token on a WebSocket upgrade, so a server
// with tokens is refused here with a message instead of a failed upgrade.

import { token, ProblemError } from "./api.js";
import { playback } from "./playback.js";

// The most ticks one live run takes (the compare view's own runs are bounded
// by the server; this one by the page).
const MAX_TICKS = 5000;

const problem = (title, detail, pointer) =>
  new ProblemError(0, { title, detail, errors: pointer ? [{ pointer, detail }] : [] });

/** The session's open request and the team's start, or why the scenario
 * cannot run live. */
function plan(scenario, law) {
  const init = scenario.initial || {};
  const model = scenario.model?.kind || "single_integrator";
  const rows = model === "unicycle" ? init.poses : init.positions;
  if (init.kind !== "explicit" || !Array.isArray(rows) || !rows.length) {
    throw problem("The live view needs an explicit start",
      "watching live needs initial.kind \"explicit\" with its rows (the page integrates them)", "/scenario/initial");
  }
  const dt = scenario.dt ?? 0.05;
  const ticks = Math.min(MAX_TICKS, Math.round((scenario.horizon ?? 10) / dt));
  const request = { law: law ?? scenario.law, dt };
  for (const k of ["model", "goal", "formation", "graph", "u_max", "filter", "obstacles"]) {
    if (scenario[k] !== undefined) request[k] = scenario[k];
  }
  const team = {
    model,
    x: rows.map((r) => (model === "unicycle" ? r.slice(0, 2) : r.slice())),
    heading: model === "unicycle" ? rows.map((r) => r[2]) : null,
    v: model === "double_integrator" ? (init.velocities || rows.map((r) => r.map(() => 0))).map((r) => r.slice()) : null,
  };
  return { request, team, dt, ticks };
}

/** The tick's rows, as the model reads them. */
function rowsOf(team) {
  if (team.model === "unicycle") return { poses: team.x.map((p, i) => [p[0], p[1], team.heading[i]]) };
  if (team.model === "double_integrator") return { positions: team.x, velocities: team.v };
  return { positions: team.x };
}

/** One period under the controls (the model's inputs), by Euler. */
function advance(team, u, dt) {
  team.x.forEach((p, i) => {
    if (team.model === "unicycle") {
      p[0] += dt * u[i][0] * Math.cos(team.heading[i]);
      p[1] += dt * u[i][0] * Math.sin(team.heading[i]);
      team.heading[i] += dt * u[i][1];
    } else if (team.model === "double_integrator") {
      for (let c = 0; c < p.length; c++) { p[c] += dt * team.v[i][c]; team.v[i][c] += dt * u[i][c]; }
    } else {
      for (let c = 0; c < p.length; c++) p[c] += dt * u[i][c];
    }
  });
}

function minDistance(x) {
  let d = Infinity;
  for (let i = 0; i < x.length; i++) {
    for (let j = i + 1; j < x.length; j++) d = Math.min(d, Math.hypot(...x[i].map((v, c) => v - x[j][c])));
  }
  return Number.isFinite(d) ? d : 0;
}

/** Obstacles after time t, moved along their velocities. */
const movedObstacles = (obstacles, t) => obstacles.map((o) => ({
  ...o, center: o.velocity ? o.center.map((c, k) => c + t * o.velocity[k]) : o.center,
}));

/** Runs `scenario` under `law` (its own when null) through one session,
 * drawing into `container`; `status(text, done)` reports progress. Resolves
 * with the run ({ticks, session, final}); rejects with a ProblemError. */
export function watchLive(container, scenario, law, name, status) {
  if (token()) {
    return Promise.reject(problem("Live view needs a server without tokens",
      "browsers cannot send a bearer token on a WebSocket upgrade; use the comparison, or a client that sends the header"));
  }
  const { request, team, dt, ticks } = plan(scenario, law);
  const obstacles = scenario.obstacles || [];
  const moving = obstacles.some((o) => o.velocity);
  const dim = team.x[0].length;
  const goal = scenario.goal;
  const scene = {
    obstacles, dim,
    goal: Array.isArray(goal) && !Array.isArray(goal[0]) ? goal : null,
    goals: Array.isArray(goal) && Array.isArray(goal[0]) ? goal : null,
    safety_distance: scenario.safety_distance ?? scenario.filter?.safety_distance ?? 0.2,
    range: scenario.graph?.communication_radius ?? 1.0,
  };
  const traj = { t: [], positions: [], lambda2: [], min_distance: [], headings: team.heading ? [] : null, velocities: team.v ? [] : null };
  const record = (t, lambda2) => {
    traj.t.push(t);
    traj.positions.push(team.x.map((p) => p.slice()));
    traj.lambda2.push(lambda2 ?? null);
    traj.min_distance.push(minDistance(team.x));
    if (traj.headings) traj.headings.push(team.heading.slice());
    if (traj.velocities) traj.velocities.push(team.v.map((v) => v.slice()));
  };
  const draw = () => playback(container, [name], [traj], scene).show(traj.t.length - 1);
  return new Promise((resolve, reject) => {
    const ws = new WebSocket(`${location.origin.replace(/^http/, "ws")}/v1/control/session`);
    let seq = 0, session = "";
    const tick = () => {
      const msg = { type: "tick", seq, ...rowsOf(team) };
      if (moving) msg.obstacles = movedObstacles(obstacles, seq * dt);
      ws.send(JSON.stringify(msg));
    };
    const fail = (e) => { ws.onclose = null; ws.close(); reject(e); };
    ws.onopen = () => ws.send(JSON.stringify({ type: "open", request: { ...request, ...rowsOf(team) }, send_state: "never" }));
    ws.onmessage = (ev) => {
      const m = JSON.parse(ev.data);
      if (m.type === "opened") {
        session = m.session;
        tick();
      } else if (m.type === "controls") {
        if (!m.controls) return fail(problem("The step gave no controls", `tick ${m.seq}: ${m.status}`));
        if (seq === 0) record(0, m.lambda2);
        advance(team, m.controls, dt);
        seq += 1;
        record(seq * dt, m.lambda2);
        if (moving) scene.obstacles = obstacles; // playback moves them along t itself
        draw();
        status(`tick ${seq} of ${ticks} · session ${session} · ${m.server_us} µs on the server`, false);
        if (seq < ticks) tick();
        else ws.send(JSON.stringify({ type: "close" }));
      } else if (m.type === "error") {
        fail(new ProblemError(m.problem.status, m.problem));
      } else if (m.type === "closed") {
        ws.onclose = null;
        ws.close();
        container.dataset.ticks = String(seq);
        container.dataset.final = JSON.stringify(team.x);
        status(`${seq} ticks through session ${session}`, true);
        resolve({ ticks: seq, session, final: team.x });
      }
    };
    ws.onclose = (ev) => reject(problem("The session closed", `close ${ev.code}: ${ev.reason || "the connection ended"}`));
  });
}
