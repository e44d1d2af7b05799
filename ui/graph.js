// The graph view: draw or paste a graph, then its spectrum (complex for
// digraphs), the Fiedler vector as node colours and labels, connectivity,
// rigidity (suggested edges dashed) and λ2-optimal edge weights as widths.

import { h, s, fmt, bounds, worldFrame, divergingColor } from "./dom.js";
import { call, showProblem, clearProblem, busy, ProblemError } from "./api.js";

const $ = (id) => document.getElementById(id);
const WIDTH = 520;

let g = { n: 0, edges: [], positions: [], directed: false };
let analysis = null;
let frame = null;
let drag = null;
let seq = 0; // only the latest analysis is drawn

/** Nodes on a circle, for graphs given without positions. */
function circle(n) {
  return Array.from({ length: n }, (_, i) => {
    const a = Math.PI / 2 + (2 * Math.PI * i) / n;
    return [Number(Math.cos(a).toFixed(4)), Number(Math.sin(a).toFixed(4))];
  });
}

function undirectedEdges(edges) {
  const seen = new Set(), out = [];
  for (const [a, b] of edges) {
    const k = a < b ? `${a},${b}` : `${b},${a}`;
    if (a !== b && !seen.has(k)) { seen.add(k); out.push(a < b ? [a, b] : [b, a]); }
  }
  return out;
}

function syncJson() {
  $("graph-json").value = JSON.stringify({ n: g.n, edges: g.edges, positions: g.positions, directed: g.directed });
  $("graph-directed").checked = g.directed;
  const q = new URLSearchParams({ view: "graph", graph: JSON.stringify({ n: g.n, edges: g.edges, positions: g.positions, directed: g.directed }) });
  history.replaceState(null, "", `/ui?${q}`);
}

let svg = null; // one element for the view's life, so a pointer gesture survives a redraw

function canvas() {
  svg = s("svg", { role: "img", "aria-label": "graph drawing", id: "graph-svg" });
  svg.addEventListener("pointerup", (ev) => {
    if (drag) { drag = null; return; }
    const r = svg.getBoundingClientRect();
    const f = frame;
    const [px, py] = [((ev.clientX - r.left) / r.width) * f.width, ((ev.clientY - r.top) / r.height) * f.height];
    const [x, y] = f.invert(px, py);
    g.positions.push([Number(x.toFixed(3)), Number(y.toFixed(3))]);
    g.n += 1;
    changed();
  });
  $("graph-canvas").replaceChildren(svg);
}

function draw() {
  frame = worldFrame(bounds([...g.positions, [-1.4, -1.4], [1.4, 1.4]], 0.25), WIDTH);
  const f = frame;
  svg.setAttribute("viewBox", `0 0 ${f.width} ${f.height}`);
  const parts = [s("defs", {}, s("marker", { id: "arrow", viewBox: "0 0 10 10", refX: 22, refY: 5, markerWidth: 7, markerHeight: 7, orient: "auto-start-reverse" },
    s("path", { d: "M0,0L10,5L0,10z", fill: "#57606a" })))];
  const a = analysis || {};
  const weights = a.weights?.weights;
  const wmax = weights ? Math.max(...weights, 1e-12) : 1;
  g.edges.forEach(([i, j], k) => {
    const [p, q] = [g.positions[i], g.positions[j]];
    if (!p || !q) return;
    const w = weights ? weights[k] : null;
    parts.push(s("line", {
      class: "edge", "data-edge": `${i}-${j}`, "data-weight": w === null ? null : w.toFixed(4),
      x1: f.x(p[0]), y1: f.y(p[1]), x2: f.x(q[0]), y2: f.y(q[1]), stroke: "#1b1f24",
      "stroke-width": w === null ? 2 : (1 + 7 * (w / wmax)).toFixed(2),
      "marker-end": g.directed ? "url(#arrow)" : null,
    }, s("title", { text: w === null ? `edge ${i}–${j}` : `edge ${i}–${j}: weight ${fmt(w)}` })));
  });
  for (const [i, j] of a.rigidity?.suggested_edges || []) {
    const [p, q] = [g.positions[i], g.positions[j]];
    parts.push(s("line", {
      class: "suggested", "data-edge": `${i}-${j}`, x1: f.x(p[0]), y1: f.y(p[1]), x2: f.x(q[0]), y2: f.y(q[1]),
      stroke: "#D55E00", "stroke-width": 2.5, "stroke-dasharray": "7 5",
    }, s("title", { text: `add ${i}–${j} to make it rigid` })));
  }
  const fiedler = a.spectrum?.fiedler_vector;
  const fmax = fiedler ? Math.max(...fiedler.map(Math.abs), 1e-12) : 1;
  g.positions.forEach((p, i) => {
    const v = fiedler ? fiedler[i] : null;
    const node = s("g", { class: "node", "data-node": i, "data-fiedler": v === null ? null : v.toFixed(6) },
      s("circle", { cx: f.x(p[0]), cy: f.y(p[1]), r: 13, fill: v === null ? "#ffffff" : divergingColor(v / fmax), stroke: "#1b1f24", "stroke-width": 1.5 }),
      s("text", { x: f.x(p[0]), y: f.y(p[1]) + 4, "text-anchor": "middle", "font-weight": "bold", text: String(i) }),
      v === null ? null : s("text", { x: f.x(p[0]) + 15, y: f.y(p[1]) - 12, class: "fiedler-label", text: v.toFixed(2) }));
    node.addEventListener("pointerdown", (ev) => { ev.stopPropagation(); drag = { from: i }; });
    node.addEventListener("pointerup", (ev) => {
      ev.stopPropagation();
      if (drag && drag.from !== i) addEdge(drag.from, i);
      drag = null;
    });
    parts.push(node);
  });
  svg.replaceChildren(...parts);
}

function addEdge(i, j) {
  const dup = g.edges.some(([a, b]) => (a === i && b === j) || (!g.directed && a === j && b === i));
  if (!dup) g.edges.push([i, j]);
  changed();
}

function complexLabel(re, im) {
  const r = Math.abs(re) < 5e-13 ? 0 : re;
  if (Math.abs(im) < 5e-13) return r.toFixed(3);
  return `${r.toFixed(3)} ${im < 0 ? "−" : "+"} ${Math.abs(im).toFixed(3)}i`;
}

function results() {
  const a = analysis;
  const box = $("graph-results");
  if (!a) { box.replaceChildren(); return; }
  const sp = a.spectrum, rg = a.rigidity, w = a.weights;
  const eig = sp.eigenvalues.map((v, i) => h("li", { class: "eigenvalue", "data-value": v }, complexLabel(v, sp.eigenvalues_imag?.[i] || 0)));
  const rows = [
    ["nodes, edges", `${g.n}, ${g.edges.length}`],
    ["connected", sp.connected ? "yes" : `no (${sp.components} components)`],
    ["λ2", sp.algebraic_connectivity === null || sp.algebraic_connectivity === undefined ? "—" : fmt(sp.algebraic_connectivity)],
  ];
  if (g.directed) rows.push(["balanced", sp.balanced ? "yes" : "no"], ["rooted out-branching", sp.rooted_out_branching ? "yes" : "no"]);
  if (rg) {
    rows.push(["rigidity", h("span", { id: "rigidity-verdict" }, rg.rigid ? "rigid" : "flexible")],
      ["rank", `${rg.rank} of ${rg.max_rank}`],
      ["edges to add", rg.suggested_edges.length ? rg.suggested_edges.map(([i, j]) => `${i}–${j}`).join(", ") : "none"]);
  }
  if (w?.weights) rows.push(["λ2-optimal weights", `λ2 = ${fmt(w.lambda2_check)} at budget ${g.edges.length} (uniform: ${fmt(sp.algebraic_connectivity)})`]);
  else if (a.weightsNote) rows.push(["λ2-optimal weights", a.weightsNote]);
  box.replaceChildren(
    h("h3", {}, "Laplacian spectrum"), h("ol", { id: "eigenvalues", start: 1 }, eig),
    h("dl", {}, rows.flatMap(([k, v]) => [h("dt", {}, k), h("dd", {}, v)])),
  );
}

async function analyze() {
  const mine = ++seq;
  clearProblem($("graph-error"));
  if (g.n === 0) { analysis = null; draw(); results(); return; }
  const stop = busy($("graph-progress"), "analyzing");
  try {
    const base = { n: g.n, edges: g.edges };
    const spectrum = await call("/v1/graph/spectrum", { ...base, directed: g.directed });
    const plain = undirectedEdges(g.edges);
    const rigidity = g.n >= 2 ? await call("/v1/graph/rigidity", { n: g.n, edges: plain, positions: g.positions }) : null;
    let weights = null, weightsNote = null;
    if (g.directed) weightsNote = "for undirected graphs";
    else if (!spectrum.connected || !g.edges.length) weightsNote = "the edges must connect the graph";
    else weights = await call("/v1/optimize/edge-weights", { ...base, budget: g.edges.length });
    if (mine !== seq) return;
    analysis = { spectrum, rigidity, weights, weightsNote };
    stop();
  } catch (e) {
    if (mine !== seq) return;
    analysis = null;
    stop("failed");
    showProblem($("graph-error"), e);
  }
  draw();
  results();
}

function changed() {
  analysis = null;
  syncJson();
  draw();
  analyze();
}

/** The most nodes this page draws (the API takes far larger graphs). */
export const MAX_DRAWN_NODES = 2000;

/** Replaces the graph with a document {n, edges, positions?, directed?};
 *  throws a readable Error for one this page cannot draw. */
function setGraph(doc) {
  if (typeof doc !== "object" || doc === null || Array.isArray(doc)) throw new Error("the graph must be a JSON object");
  const edges = doc.edges ?? [];
  if (!Array.isArray(edges) || !edges.every((e) => Array.isArray(e) && e.length === 2 && e.every(Number.isInteger))) {
    throw new Error("edges must be a list of [i, j] pairs of node numbers");
  }
  let hi = -1;
  for (const [i, j] of edges) hi = Math.max(hi, i, j);
  const n = doc.n ?? hi + 1;
  if (!Number.isInteger(n) || n < 0) throw new Error(`n must be a whole number of nodes, got ${JSON.stringify(n)}`);
  if (n > MAX_DRAWN_NODES) {
    throw new Error(`this page draws at most ${MAX_DRAWN_NODES} nodes, and the graph has ${n}; POST it to /v1/graph/spectrum instead`);
  }
  if (doc.positions !== undefined && !(Array.isArray(doc.positions) && doc.positions.length === n
      && doc.positions.every((p) => Array.isArray(p) && p.length >= 2 && p.every(Number.isFinite)))) {
    throw new Error(`positions must be ${n} [x, y] points`);
  }
  // Values go to the server as given: its 422 names any bad field.
  g = { n, edges, positions: doc.positions ?? circle(Number(n) || 0), directed: !!doc.directed };
}

function applyJson() {
  try {
    setGraph(JSON.parse($("graph-json").value));
  } catch (e) {
    const title = e instanceof SyntaxError ? "The graph is not valid JSON" : "This graph cannot be drawn";
    showProblem($("graph-error"), new ProblemError(0, { title, detail: e.message }));
    return;
  }
  changed();
}

function proximityEdges() {
  const r = Number($("graph-radius").value);
  g.edges = [];
  for (let i = 0; i < g.n; i++) {
    for (let j = i + 1; j < g.n; j++) {
      const [p, q] = [g.positions[i], g.positions[j]];
      if (Math.hypot(p[0] - q[0], p[1] - q[1]) <= r) g.edges.push([i, j]);
    }
  }
  changed();
}

/** Sets the view up from the URL's query (`graph`: URL-encoded JSON). */
export function initGraph(query) {
  canvas();
  $("graph-apply").addEventListener("click", applyJson);
  $("graph-proximity").addEventListener("click", proximityEdges);
  $("graph-clear").addEventListener("click", () => { g = { n: 0, edges: [], positions: [], directed: g.directed }; changed(); });
  $("graph-directed").addEventListener("change", (ev) => { g.directed = ev.target.checked; changed(); });
  const text = query.get("graph") || JSON.stringify({ n: 5, edges: [[0, 1], [1, 2], [2, 3], [1, 3], [3, 4], [0, 4]] });
  $("graph-json").value = text;
  applyJson();
}
