// Small helpers the views share: element builders, number formatting, and the
// styles that tell series apart without colour alone.

const SVG_NS = "http://www.w3.org/2000/svg";

function build(el, attrs, children) {
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v === undefined || v === null || v === false) continue;
    if (k === "text") el.textContent = v;
    else if (k.startsWith("on")) el.addEventListener(k.slice(2), v);
    else el.setAttribute(k, v === true ? "" : String(v));
  }
  for (const c of children.flat()) {
    if (c === null || c === undefined || c === false) continue;
    el.append(c instanceof Node ? c : document.createTextNode(String(c)));
  }
  return el;
}

/** An HTML element. */
export function h(tag, attrs, ...children) {
  return build(document.createElement(tag), attrs, children);
}

/** An SVG element. */
export function s(tag, attrs, ...children) {
  return build(document.createElementNS(SVG_NS, tag), attrs, children);
}

/** Four significant digits; integers as they are; null as a dash. */
export function fmt(v) {
  if (v === null || v === undefined) return "—";
  if (typeof v !== "number") return String(v);
  if (Number.isInteger(v)) return String(v);
  return String(Number(v.toPrecision(4)));
}

// Okabe–Ito: distinguishable with the common colour-vision deficiencies.
export const COLORS = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#F0E442"];
// Every series also gets a dash pattern and a marker letter.
export const DASHES = ["", "6 3", "2 3", "8 3 2 3", "1 2", "10 4", "4 4", "3 1"];

/** Colour and dash of series k. */
export function seriesStyle(k) {
  return { color: COLORS[k % COLORS.length], dash: DASHES[k % DASHES.length] };
}

/** Linear map from [d0, d1] onto [r0, r1]. */
export function scale(d0, d1, r0, r1) {
  const span = d1 - d0 || 1;
  return (v) => r0 + ((v - d0) / span) * (r1 - r0);
}

/** Bounding box of points [[x, y], ...] padded by `pad` (at least a unit box). */
export function bounds(points, pad = 0) {
  let [x0, y0, x1, y1] = [Infinity, Infinity, -Infinity, -Infinity];
  for (const [x, y] of points) {
    x0 = Math.min(x0, x); y0 = Math.min(y0, y); x1 = Math.max(x1, x); y1 = Math.max(y1, y);
  }
  if (!Number.isFinite(x0)) [x0, y0, x1, y1] = [0, 0, 1, 1];
  return [x0 - pad, y0 - pad, x1 + pad, y1 + pad];
}

/** A view box that keeps the aspect ratio of the world box. */
export function worldFrame([x0, y0, x1, y1], width) {
  const w = Math.max(x1 - x0, 1e-9), hgt = Math.max(y1 - y0, 1e-9);
  const height = Math.max(80, Math.min(width, (width * hgt) / w));
  const k = Math.min(width / w, height / hgt);
  const ox = (width - k * w) / 2, oy = (height - k * hgt) / 2;
  return {
    width, height, k,
    x: (v) => ox + (v - x0) * k,
    y: (v) => height - oy - (v - y0) * k, // y up, as in the plane
    invert: (px, py) => [x0 + (px - ox) / k, y0 + (height - oy - py) / k],
  };
}

/** Blue (0) to dark blue (1): a link's weight. */
export function weightColor(w) {
  const t = Math.max(0, Math.min(1, w));
  const c = (a, b) => Math.round(a + (b - a) * t);
  return `rgb(${c(198, 8)},${c(219, 48)},${c(239, 107)})`;
}

/** Blue (negative) through white to red (positive), for signed values in [-1, 1]. */
export function divergingColor(v) {
  const t = Math.max(-1, Math.min(1, v));
  const mix = (a, b, u) => Math.round(a + (b - a) * u);
  if (t < 0) return `rgb(${mix(247, 33, -t)},${mix(247, 102, -t)},${mix(247, 172, -t)})`;
  return `rgb(${mix(247, 178, t)},${mix(247, 24, t)},${mix(247, 43, t)})`;
}

/** The smooth proximity weight the metrics use (SceneWire.range's doc). */
export function smoothWeight(d2, r) {
  const r2 = r * r;
  if (d2 > r2) return 0;
  return Math.expm1(((r2 - d2) ** 2 * Math.LN2) / (r2 * r2));
}
