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

async function send(path, body, accept) {
  const headers = body === undefined ? {} : { "Content-Type": "application/json" };
  if (accept) headers.Accept = accept;
  if (token()) headers.Authorization = `Bearer ${token()}`;
  const init = body === undefined
    ? { method: "GET", headers }
    : { method: "POST", headers, body: JSON.stringify(body) };
  try {
    return await fetch(path, init);
  } catch (e) {
    throw new ProblemError(0, { title: "Network error", detail: `could not reach the service: ${e.message}` });
  }
}

/** GET or POST JSON to this origin; throws ProblemError on any non-2xx. */
export async function call(path, body) {
  return answer(await send(path, body));
}

/** POSTs asking for server-sent events: calls onProgress with each
 * `progress` event's data while the work runs and returns the `result`
 * event's answer; a `problem` event, or a refusal before the stream,
 * throws ProblemError. */
export async function callWithProgress(path, body, onProgress) {
  const res = await send(path, body, "text/event-stream");
  if (!(res.headers.get("Content-Type") || "").startsWith("text/event-stream")) return answer(res);
  const reader = res.body.getReader();
  const decoder = new TextDecoder();
  let buffer = "";
  for (;;) {
    const { value, done } = await reader.read();
    if (done) break;
    buffer += decoder.decode(value, { stream: true });
    let end;
    while ((end = buffer.indexOf("\n\n")) >= 0) {
      const block = buffer.slice(0, end);
      buffer = buffer.slice(end + 2);
      let name = "message", data = "";
      for (const line of block.split("\n")) {
        if (line.startsWith("event: ")) name = line.slice(7);
        else if (line.startsWith("data: ")) data += line.slice(6);
      }
      const doc = JSON.parse(data);
      if (name === "progress") onProgress(doc);
      else if (name === "result") return doc;
      else if (name === "problem") throw new ProblemError(doc.status || 500, doc);
    }
  }
  throw new ProblemError(0, { title: "Network error", detail: "the service closed the stream before its answer" });
}

async function answer(res) {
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

/** Shows a busy indicator with elapsed seconds until the returned stop() is
 * called; stop.note(text) adds what the work last reported. */
export function busy(el, what) {
  const t0 = performance.now();
  let note = "";
  el.classList.add("busy");
  const tick = () => { el.textContent = `${what}… ${((performance.now() - t0) / 1000).toFixed(1)} s${note ? ` · ${note}` : ""}`; };
  tick();
  const id = setInterval(tick, 100);
  const stop = (msg) => {
    clearInterval(id);
    el.classList.remove("busy");
    el.textContent = msg === undefined ? `done in ${((performance.now() - t0) / 1000).toFixed(2)} s` : msg;
  };
  stop.note = (text) => { note = text; tick(); };
  return stop;
}
