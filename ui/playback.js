// Side-by-side playback of every law's trajectory: robots, their tracks, the
// communication links of the watched graph (colour and width by weight),
// obstacles (moving along their velocities) and the goal, all at one shared
// sample index. A team in space is drawn from above; its links and their
// weights are those of the 3-D distances.

import { s, h, bounds, worldFrame, weightColor, smoothWeight, seriesStyle } from "./dom.js";

const WIDTH = 420;

function worldBox(trajectories, scene) {
  const pts = trajectories.flatMap((t) => t.positions.flat());
  const end = Math.max(0, ...trajectories.map((t) => t.t[t.t.length - 1] || 0));
  for (const o of scene.obstacles) {
    for (const t of [0, end]) {
      const [cx, cy] = [o.center[0] + (o.velocity?.[0] || 0) * t, o.center[1] + (o.velocity?.[1] || 0) * t];
      pts.push([cx - o.radius, cy - o.radius], [cx + o.radius, cy + o.radius]);
    }
  }
  if (scene.goal) pts.push(scene.goal);
  for (const g of scene.goals || []) pts.push(g);
  return bounds(pts, Math.max(0.2, scene.safety_distance));
}

/** The watched links at positions x: pairs within the range, with their weights. */
export function links(x, range) {
  const out = [];
  for (let i = 0; i < x.length; i++) {
    for (let j = i + 1; j < x.length; j++) {
      let d2 = 0;
      for (let c = 0; c < x[i].length; c++) d2 += (x[i][c] - x[j][c]) ** 2;
      const w = smoothWeight(d2, range);
      if (w > 0) out.push([i, j, w]);
    }
  }
  return out;
}

function panel(name, k, traj, scene, f) {
  const svg = s("svg", {
    viewBox: `0 0 ${f.width} ${f.height}`, role: "img", class: "playback",
    "aria-label": `${name}: robots, tracks and links`, "data-law": name,
  });
  const discs = scene.obstacles.map((o) => {
    const c = s("circle", {
      cx: f.x(o.center[0]), cy: f.y(o.center[1]), r: Math.max(2, o.radius * f.k),
      fill: "#c9ced4", stroke: "#57606a", "stroke-width": 1.5, class: "obstacle",
    });
    svg.append(c);
    return [o, c];
  });
  // Per-agent goals: a cross per robot, labelled with its index; else the team's goal.
  const goals = scene.goals ? scene.goals.map((g, i) => [g, `goal ${i}`]) : scene.goal ? [[scene.goal, "goal"]] : [];
  for (const [g, label] of goals) {
    const [gx, gy] = [f.x(g[0]), f.y(g[1])];
    svg.append(s("g", { class: "goal" },
      s("path", { d: `M${gx - 7},${gy - 7}L${gx + 7},${gy + 7}M${gx - 7},${gy + 7}L${gx + 7},${gy - 7}`, stroke: "#1a7f37", "stroke-width": 3 }),
      s("text", { x: gx + 9, y: gy - 6, text: label })));
  }
  const n = traj.positions[0]?.length || 0;
  const tracks = s("g", { class: "tracks" });
  const linkLayer = s("g", { class: "links" });
  const robots = s("g", { class: "robots" });
  const { color } = seriesStyle(k);
  const radius = Math.max(3, (scene.safety_distance / 2) * f.k);
  const paths = [], dots = [], labels = [];
  for (let i = 0; i < n; i++) {
    const p = s("path", { class: "track", "data-robot": i, fill: "none", stroke: color, "stroke-opacity": 0.45, "stroke-width": 1.5 });
    const c = s("circle", { class: "robot", "data-robot": i, r: radius, fill: color, stroke: "#fff", "stroke-width": 1 });
    const t = s("text", { class: "robot-label", "text-anchor": "middle", "font-size": 9, fill: "#fff", text: String(i) });
    paths.push(p); dots.push(c); labels.push(t);
    tracks.append(p);
    robots.append(c, t);
  }
  svg.append(tracks, linkLayer, robots);
  const status = h("p", { class: "panel-status" });
  const box = h("div", { class: "panel", "data-law": name }, h("h4", {}, name), svg, status);
  const xs = traj.positions.map((row) => row.map(([a, b]) => [f.x(a), f.y(b)]));
  return {
    box,
    show(idx) {
      const i0 = Math.min(idx, traj.positions.length - 1);
      const row = traj.positions[i0];
      if (!row) return;
      for (let i = 0; i < n; i++) {
        let d = "";
        for (let m = 0; m <= i0; m++) d += `${m ? "L" : "M"}${xs[m][i][0].toFixed(1)},${xs[m][i][1].toFixed(1)}`;
        paths[i].setAttribute("d", d);
        const [px, py] = xs[i0][i];
        dots[i].setAttribute("cx", px.toFixed(2));
        dots[i].setAttribute("cy", py.toFixed(2));
        labels[i].setAttribute("x", px.toFixed(2));
        labels[i].setAttribute("y", (py + 3).toFixed(2));
      }
      const ls = links(row, scene.range);
      linkLayer.replaceChildren(...ls.map(([a, b, w]) => s("line", {
        class: "link", "data-weight": w.toFixed(4), "data-pair": `${a}-${b}`,
        x1: xs[i0][a][0], y1: xs[i0][a][1], x2: xs[i0][b][0], y2: xs[i0][b][1],
        stroke: weightColor(w), "stroke-width": (0.75 + 3 * w).toFixed(2),
      })));
      const t = traj.t[i0];
      for (const [o, c] of discs) {
        c.setAttribute("cx", f.x(o.center[0] + (o.velocity?.[0] || 0) * t).toFixed(2));
        c.setAttribute("cy", f.y(o.center[1] + (o.velocity?.[1] || 0) * t).toFixed(2));
      }
      const l2 = traj.lambda2[i0];
      status.textContent = `${ls.length} links · λ2 = ${l2 === null ? "—" : l2.toFixed(4)} · dmin = ${traj.min_distance[i0].toFixed(3)} m`;
    },
  };
}

/** Builds the panels into `container`; returns `{ show(sampleIndex) }`. */
export function playback(container, names, trajectories, scene) {
  const f = worldFrame(worldBox(trajectories, scene), WIDTH);
  const panels = names.map((name, k) => panel(name, k, trajectories[k], scene, f));
  container.replaceChildren(...panels.map((p) => p.box));
  return { show: (idx) => panels.forEach((p) => p.show(idx)) };
}
