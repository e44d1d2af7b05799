// Talking to the service (same origin only) and showing its problems.

import { h } from "./dom.js";

/** A failed request: the RFC 9457 problem the server sent, or a network failure. */
export class ProblemError extends Error {
  constructor(status, problem) {
    super(problem.detail || problem.title || `HTTP ${status}`);
    this.status = status;
    this.problem = problem;
  }
}

const TOKEN_KEY = "connctl.token";

/** The bearer token this tab was given (sessionStorage: never in the URL). */
export function token() {
  try { return sessionStorage.getItem(TOKEN_KEY) || ""; } catch { return ""; }
}

/** Keeps `t` for this tab's API calls (empty forgets it). */
export function setToken(t) {
  try {
    if (t) sessionStorage.setItem(TOKEN_KEY, t); else sessionStorage.removeItem(TOKEN_KEY);
  } catch { /* storage disabled: calls go without a token */ }
}

/** GET or POST JSON to this origin; throws ProblemError on any non-2xx. */
export async function call(path, body) {
  const headers = body === undefined ? {} : { "Content-Type": "application/json" };
  if (token()) headers.Authorization = `Bearer ${token()}`;
  const init = body === undefined
    ? { method: "GET", headers }
    : { method: "POST", headers, body: JSON.stringify(body) };
  let res;
  try {
    res = await fetch(path, init);
  } catch (e) {
    throw new ProblemError(0, { title: "Network error", detail: `could not reach the service: ${e.message}` });
  }
  const text = await res.text();
  let doc;
  try {
    doc = text ? JSON.parse(text) : {};
  } catch {
    doc = { title: res.statusText, detail: text.slice(0, 500) };
  }
  if (res.status === 401 || res.status === 403) {
    doc = { ...doc, detail: `${doc.detail || ""} Enter this server's token in the Token field above.`.trim() };
  }
  if (!res.ok) throw new ProblemError(res.status, doc);
  return doc;
}

/** Renders an error into `box` (a problem with its field pointers, or any Error). */
export function showProblem(box, err) {
  const p = err instanceof ProblemError ? err.problem : { title: "Error", detail: String(err.message || err) };
  const status = err instanceof ProblemError && err.status ? `${err.status} ` : "";
  const items = (p.errors || []).map((e) =>
    h("li", { class: "field-error" }, h("code", { class: "pointer" }, e.pointer || "(body)"), ": ", e.detail));
  // replaceChildren would write an absent part as the text "null".
  box.replaceChildren(...[
    h("h3", {}, `${status}${p.title || "Error"}`),
    p.detail ? h("p", { class: "detail" }, p.detail) : null,
    items.length ? h("ul", {}, items) : null,
  ].filter(Boolean));
  box.hidden = false;
}

/** Clears and hides an error box. */
export function clearProblem(box) {
  box.replaceChildren();
  box.hidden = true;
}

/** Shows a busy indicator with elapsed seconds until the returned stop() is called. */
export function busy(el, what) {
  const t0 = performance.now();
  el.classList.add("busy");
  const tick = () => { el.textContent = `${what}… ${((performance.now() - t0) / 1000).toFixed(1)} s`; };
  tick();
  const id = setInterval(tick, 100);
  return (msg) => {
    clearInterval(id);
    el.classList.remove("busy");
    el.textContent = msg === undefined ? `done in ${((performance.now() - t0) / 1000).toFixed(2)} s` : msg;
  };
}
