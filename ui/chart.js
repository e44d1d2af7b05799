// A line chart in SVG: several series over a shared time axis, each with its
// own colour, dash pattern and legend label, and a cursor the playback moves.

import { s, h, fmt, scale, seriesStyle } from "./dom.js";

const W = 560, H = 240, M = { l: 52, r: 12, t: 10, b: 30 };

function ticks(lo, hi, count = 5) {
  if (!(hi > lo)) return [lo];
  const step0 = (hi - lo) / count;
  const mag = 10 ** Math.floor(Math.log10(step0));
  const step = [1, 2, 5, 10].map((m) => m * mag).find((v) => v >= step0);
  const out = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + 1e-12; v += step) out.push(Number(v.toPrecision(12)));
  return out;
}

/**
 * Draws `series` ([{label, t: [...], y: [...]}], nulls leave gaps) into
 * `container`; `onPick(t)` is called when the chart is clicked. Returns
 * `{ cursor(t) }`.
 */
export function lineChart(container, series, { ylabel, onPick }) {
  const all = series.flatMap((d) => d.y.filter((v) => v !== null && Number.isFinite(v)));
  const ts = series.flatMap((d) => d.t);
  const [t0, t1] = [Math.min(...ts, 0), Math.max(...ts, 1e-9)];
  let [y0, y1] = [Math.min(0, ...all), Math.max(...all, 1e-9)];
  y1 += (y1 - y0) * 0.05;
  const x = scale(t0, t1, M.l, W - M.r), y = scale(y0, y1, H - M.b, M.t);
  const svg = s("svg", { viewBox: `0 0 ${W} ${H}`, role: "img", "aria-label": ylabel, class: "chart" });
  for (const v of ticks(y0, y1)) {
    svg.append(s("line", { x1: M.l, x2: W - M.r, y1: y(v), y2: y(v), stroke: "#e5e8eb" }),
      s("text", { x: M.l - 4, y: y(v) + 4, "text-anchor": "end", text: fmt(v) }));
  }
  for (const v of ticks(t0, t1)) {
    svg.append(s("text", { x: x(v), y: H - M.b + 14, "text-anchor": "middle", text: fmt(v) }));
  }
  svg.append(
    s("line", { x1: M.l, x2: M.l, y1: M.t, y2: H - M.b, stroke: "#57606a" }),
    s("line", { x1: M.l, x2: W - M.r, y1: H - M.b, y2: H - M.b, stroke: "#57606a" }),
    s("text", { x: (M.l + W - M.r) / 2, y: H - 2, "text-anchor": "middle", text: "time (s)" }),
  );
  series.forEach((d, k) => {
    const { color, dash } = seriesStyle(k);
    let path = "", pen = false;
    d.t.forEach((tv, i) => {
      const v = d.y[i];
      if (v === null || !Number.isFinite(v)) { pen = false; return; }
      path += `${pen ? "L" : "M"}${x(tv).toFixed(1)},${y(v).toFixed(1)}`;
      pen = true;
    });
    svg.append(s("path", {
      d: path || "M0,0", fill: "none", stroke: color, "stroke-width": 2,
      "stroke-dasharray": dash || null, class: "series", "data-law": d.label,
    }));
  });
  const cursor = s("line", { y1: M.t, y2: H - M.b, stroke: "#1b1f24", "stroke-width": 1, class: "cursor" });
  svg.append(cursor);
  svg.addEventListener("click", (ev) => {
    const r = svg.getBoundingClientRect();
    const px = ((ev.clientX - r.left) / r.width) * W;
    onPick?.(t0 + ((px - M.l) / (W - M.l - M.r)) * (t1 - t0));
  });
  const legend = h("ul", { class: "legend" }, series.map((d, k) => {
    const { color, dash } = seriesStyle(k);
    const key = s("svg", { width: 28, height: 10, viewBox: "0 0 28 10", "aria-hidden": "true" },
      s("line", { x1: 0, x2: 28, y1: 5, y2: 5, stroke: color, "stroke-width": 2, "stroke-dasharray": dash || null }));
    return h("li", {}, key, " ", d.label);
  }));
  container.replaceChildren(svg, legend);
  return {
    cursor(t) {
      const px = x(Math.max(t0, Math.min(t1, t)));
      cursor.setAttribute("x1", px);
      cursor.setAttribute("x2", px);
    },
  };
}
