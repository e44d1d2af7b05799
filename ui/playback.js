// Side-by-side playback of every law's trajectory: robots, their tracks, the
// communication links of the watched graph (colour and width by weight),
// obstacles (moving along their velocities) and the goal, all at one shared
// sample index. Each model shows the state positions leave out: a
// unicycle's heading (a line from its centre), a double integrator's
// velocity (an arrow to where it would be in one second), a team in space
// from above beside a strip of every robot's altitude; its links and their
// weights are those of the 3-D distances.

import { s, h, bounds, worldFrame, weightColor, smoothWeight, seriesStyle } from "./dom.js";

const WIDTH = 420;
const STRIP = 90;
// One second of a double integrator's velocity, drawn as an arrow.
const ARROW_SECONDS = 1;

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
  const paths = [], dots = [], labels = [], pointers = [];
  // The marker's id is per panel: ids are document-wide.
  const head = `arrow-${k}`;
  if (traj.velocities) {
    svg.append(s("defs", {}, s("marker", { id: head, viewBox: "0 0 10 10", refX: 9, refY: 5, markerWidth: 6, markerHeight: 6, orient: "auto-start-reverse" },
      s("path", { d: "M0,0L10,5L0,10z", fill: "#24292f" }))));
  }
  for (let i = 0; i < n; i++) {
    const p = s("path", { class: "track", "data-robot": i, fill: "none", stroke: color, "stroke-opacity": 0.45, "stroke-width": 1.5 });
    const c = s("circle", { class: "robot", "data-robot": i, r: radius, fill: color, stroke: "#fff", "stroke-width": 1 });
    const t = s("text", { class: "robot-label", "text-anchor": "middle", "font-size": 9, fill: "#fff", text: String(i) });
    paths.push(p); dots.push(c); labels.push(t);
    tracks.append(p);
    robots.append(c, t);
    if (traj.headings) pointers.push(s("line", { class: "heading", "data-robot": i, stroke: "#24292f", "stroke-width": 2, "stroke-linecap": "round" }));
    else if (traj.velocities) pointers.push(s("line", { class: "velocity", "data-robot": i, stroke: "#24292f", "stroke-width": 1.5, "marker-end": `url(#${head})` }));
  }
  robots.append(...pointers);
  svg.append(tracks, linkLayer, robots);
  const status = h("p", { class: "panel-status" });
  const strip = scene.dim === 3 ? altitudeStrip(traj, color, f.height, n) : null;
  const views = strip ? h("div", { class: "panel-views" }, svg, strip.svg) : svg;
  const box = h("div", { class: "panel", "data-law": name }, h("h4", {}, name), views, status);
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
        if (traj.headings) {
          // Past the disc, so the heading reads on a robot of any size.
          const th = traj.headings[i0][i], len = radius + 8;
          setLine(pointers[i], px, py, px + len * Math.cos(th), py - len * Math.sin(th));
        } else if (traj.velocities) {
          const [x, y] = row[i], [vx, vy] = traj.velocities[i0][i];
          setLine(pointers[i], px, py, f.x(x + vx * ARROW_SECONDS), f.y(y + vy * ARROW_SECONDS));
        }
      }
      if (strip) strip.show(i0);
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

function setLine(el, x1, y1, x2, y2) {
  el.setAttribute("x1", x1.toFixed(2)); el.setAttribute("y1", y1.toFixed(2));
  el.setAttribute("x2", x2.toFixed(2)); el.setAttribute("y2", y2.toFixed(2));
}

/** Every robot's altitude z at the sample, one column per robot, on the
 * z range of the whole run (ticks at its ends). */
function altitudeStrip(traj, color, height, n) {
  const zs = traj.positions.flatMap((row) => row.map((p) => p[2]));
  let [z0, z1] = [Math.min(...zs), Math.max(...zs)];
  if (!(z1 - z0 > 1e-9)) [z0, z1] = [z0 - 0.5, z1 + 0.5];
  const [top, bottom] = [14, height - 14];
  const y = (z) => bottom - ((z - z0) / (z1 - z0)) * (bottom - top);
  const x = (i) => 34 + ((i + 0.5) * (STRIP - 40)) / Math.max(n, 1);
  const svg = s("svg", { viewBox: `0 0 ${STRIP} ${height}`, role: "img", class: "altitude", "aria-label": "altitude of every robot" },
    s("line", { x1: 30, y1: top, x2: 30, y2: bottom, stroke: "#57606a" }),
    s("text", { class: "z-max", x: 27, y: top + 3, "text-anchor": "end", "font-size": 9, text: `${z1.toFixed(2)}` }),
    s("text", { class: "z-min", x: 27, y: bottom + 3, "text-anchor": "end", "font-size": 9, text: `${z0.toFixed(2)}` }),
    s("text", { x: 2, y: height / 2, "font-size": 9, text: "z (m)" }));
  const dots = [];
  for (let i = 0; i < n; i++) {
    const c = s("circle", { class: "altitude-robot", "data-robot": i, cx: x(i).toFixed(2), r: 3.5, fill: color });
    dots.push(c);
    svg.append(c);
  }
  return {
    svg,
    show(i0) {
      traj.positions[i0].forEach((p, i) => dots[i].setAttribute("cy", y(p[2]).toFixed(2)));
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
