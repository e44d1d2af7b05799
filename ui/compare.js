// The compare view: a scenario and laws in, /v1/compare out, then playback,
// the λ2 and distance charts, and the metrics table, all on one time cursor.

import { h } from "./dom.js";
import { call, callWithProgress, showProblem, clearProblem, busy, ProblemError } from "./api.js";
import { lineChart } from "./chart.js";
import { playback } from "./playback.js";
import { watchLive } from "./live.js";
import { metricsTable } from "./table.js";

const $ = (id) => document.getElementById(id);

let lawDefaults = new Map(); // kind -> default law object
let scenarioKey = null; // the shipped scenario shown, while unedited
let player = null;

function localProblem(title, detail, pointer) {
  return new ProblemError(0, { title, detail, errors: pointer ? [{ pointer, detail }] : [] });
}

function lawItem(kind, law, id = `law-${kind}`, checked = false) {
  const text = h("textarea", { id: `${id}-params`, rows: 3, spellcheck: "false", hidden: !checked, "aria-label": `${kind} parameters (JSON)` });
  text.value = JSON.stringify(law);
  const box = h("input", { type: "checkbox", id, value: kind, checked, onchange: () => { text.hidden = !box.checked; } });
  return h("div", { class: "law-item" }, box, h("label", { for: id }, String(kind)), text);
}

async function loadCatalog() {
  const [scenarios, laws] = await Promise.all([call("/v1/scenarios"), call("/v1/laws")]);
  const select = $("scenario-select");
  select.replaceChildren(h("option", { value: "" }, "(custom JSON)"),
    ...scenarios.scenarios.map((sc) => h("option", { value: sc.key, title: sc.description }, `${sc.key}: ${sc.name}`)));
  lawDefaults = new Map(laws.laws.map((l) => [l.kind, l.defaults]));
  $("law-list").replaceChildren(...laws.laws.map((l) => lawItem(l.kind, l.defaults)));
}

async function loadScenario(key) {
  const doc = await call(`/v1/scenarios/${encodeURIComponent(key)}`);
  $("scenario-json").value = JSON.stringify(doc, null, 2);
  $("scenario-select").value = key;
  scenarioKey = key;
}

// A law left at its listed defaults goes as its bare name, which the server
// reads as POST /v1/compare documents it: that law with the scenario's task
// (its goal, formation or nominal law). The defaults of GET /v1/laws carry
// no task, so sending them would compare other laws than the API does.
function selectedLaws() {
  return [...document.querySelectorAll("#law-list input[type=checkbox]:checked")].map((box) => {
    const text = $(`${box.id}-params`).value;
    let law;
    try {
      law = JSON.parse(text);
    } catch (e) {
      throw localProblem("Law parameters are not JSON", `${box.value}: ${e.message}`);
    }
    const listed = lawDefaults.get(box.value);
    return listed && JSON.stringify(law) === JSON.stringify(listed) ? box.value : law;
  });
}

const kindOf = (law) => (typeof law === "string" ? law : law.kind);
const names = (laws) => laws.map(kindOf);

function setLaws(laws) {
  for (const box of document.querySelectorAll("#law-list input[type=checkbox]")) {
    box.checked = false;
    $(`${box.id}-params`).hidden = true;
  }
  const extra = [];
  for (const law of laws) {
    const box = $(`law-${law.kind}`);
    if (box && !box.checked) {
      box.checked = true;
      const text = $(`${box.id}-params`);
      text.hidden = false;
      text.value = JSON.stringify(law);
    } else extra.push(law);
  }
  return extra; // unknown kinds and repeats: sent as they are, the server judges them
}

/** The scenario in the text box, or a problem saying it is not JSON. */
function scenarioJson() {
  try {
    return JSON.parse($("scenario-json").value);
  } catch (e) {
    throw localProblem("The scenario is not JSON", e.message, "/scenario");
  }
}

function syncUrl(laws, scenario) {
  const q = new URLSearchParams({ view: "compare" });
  const edited = laws.some((l) => typeof l !== "string");
  if (scenarioKey) q.set("scenario", scenarioKey);
  else q.set("scenario_json", JSON.stringify(scenario));
  q.set("laws", laws.map(kindOf).join(","));
  if (edited) q.set("law_params", JSON.stringify(laws));
  history.replaceState(null, "", `/ui?${q}`);
}

function showResults(res) {
  const names = res.table.map((r) => r.law);
  $("compare-title").textContent = res.name;
  player = playback($("playback"), names, res.trajectories, res.scene);
  const series = (key) => names.map((label, k) => ({ label, t: res.trajectories[k].t, y: res.trajectories[k][key] }));
  const longest = res.trajectories.reduce((a, t) => (t.t.length > a.t.length ? t : a), res.trajectories[0]);
  const slider = $("time-slider");
  const seek = (t) => {
    let k = longest.t.findIndex((v) => v >= t);
    if (k < 0) k = longest.t.length - 1;
    slider.value = String(k);
    show(k);
  };
  const charts = [
    lineChart($("chart-lambda2"), series("lambda2"), { ylabel: "lambda_2", onPick: seek }),
    lineChart($("chart-distance"), series("min_distance"), { ylabel: "distance (m)", onPick: seek }),
  ];
  const show = (k) => {
    player.show(k);
    const t = longest.t[k] ?? 0;
    $("time-label").textContent = `t = ${t.toFixed(2)} s`;
    charts.forEach((c) => c.cursor(t));
  };
  slider.max = String(longest.t.length - 1);
  slider.value = "0";
  slider.oninput = () => show(Number(slider.value));
  show(0);
  metricsTable($("metrics-table"), res.table);
  $("compare-results").hidden = false;
}

async function run() {
  const err = $("compare-error");
  clearProblem(err);
  const stop = busy($("compare-progress"), "running on the server");
  $("run-compare").disabled = true;
  try {
    const scenario = scenarioJson();
    const laws = selectedLaws();
    if (!laws.length) throw localProblem("No law picked", "pick at least one law to compare", "/laws");
    syncUrl(laws, scenario);
    const bar = $("compare-bar");
    bar.value = 0;
    bar.hidden = false;
    const res = await callWithProgress("/v1/compare", { scenario, laws, trajectories: true }, (p) => {
      // Every run has the same periods: the fraction of all periods done.
      bar.value = (p.run * p.periods + p.period) / Math.max(1, p.runs * p.periods);
      bar.dataset.run = String(p.run);
      bar.dataset.period = String(p.period);
      bar.title = `law ${p.run + 1} of ${p.runs} (${names(laws)[p.run] || ""}), period ${p.period} of ${p.periods}`;
      stop.note(bar.title);
    });
    bar.value = 1;
    showResults(res);
    stop(`${laws.length} law${laws.length > 1 ? "s" : ""} done`);
  } catch (e) {
    stop("failed");
    showProblem(err, e);
  } finally {
    $("run-compare").disabled = false;
    $("compare-bar").hidden = true;
  }
}

/** The scenario run here through a control session, drawn tick by tick. */
async function live() {
  const err = $("compare-error");
  clearProblem(err);
  $("watch-live").disabled = true;
  try {
    const scenario = scenarioJson();
    const [picked] = selectedLaws();
    const law = picked ?? null;
    $("live").hidden = false;
    const name = law === null ? "the scenario's law" : kindOf(law);
    await watchLive($("live-panel"), scenario, law, name, (text) => { $("live-status").textContent = text; });
  } catch (e) {
    showProblem(err, e);
  } finally {
    $("watch-live").disabled = false;
  }
}

function togglePlay() {
  const button = $("play"), slider = $("time-slider");
  if (button.dataset.timer) {
    clearInterval(Number(button.dataset.timer));
    delete button.dataset.timer;
    button.textContent = "Play";
    button.setAttribute("aria-label", "play");
    return;
  }
  if (Number(slider.value) >= Number(slider.max)) slider.value = "0";
  button.textContent = "Pause";
  button.setAttribute("aria-label", "pause");
  button.dataset.timer = String(setInterval(() => {
    const k = Number(slider.value) + 1;
    if (k > Number(slider.max)) return togglePlay();
    slider.value = String(k);
    slider.dispatchEvent(new Event("input"));
  }, 50));
}

/** Sets the view up from the URL's query; runs at once when it names laws. */
export async function initCompare(query) {
  $("compare-form").addEventListener("submit", (ev) => { ev.preventDefault(); run(); });
  $("play").addEventListener("click", togglePlay);
  $("watch-live").addEventListener("click", live);
  $("scenario-select").addEventListener("change", async (ev) => {
    if (!ev.target.value) { scenarioKey = null; return; }
    try { await loadScenario(ev.target.value); } catch (e) { showProblem($("compare-error"), e); }
  });
  $("scenario-json").addEventListener("input", () => { scenarioKey = null; $("scenario-select").value = ""; });
  $("scenario-file").addEventListener("change", async (ev) => {
    const file = ev.target.files[0];
    if (!file) return;
    $("scenario-json").value = await file.text();
    scenarioKey = null;
    $("scenario-select").value = "";
  });
  try {
    await loadCatalog();
    if (query.get("scenario_json")) {
      const text = query.get("scenario_json");
      let pretty = text;
      try { pretty = JSON.stringify(JSON.parse(text), null, 2); } catch { /* shown as sent; run() reports it */ }
      $("scenario-json").value = pretty;
    } else {
      await loadScenario(query.get("scenario") || "stress_split");
    }
  } catch (e) {
    showProblem($("compare-error"), e);
    return;
  }
  let laws = (query.get("laws") || "").split(",").filter(Boolean).map((kind) => lawDefaults.get(kind) || { kind });
  if (query.get("law_params")) {
    try { laws = JSON.parse(query.get("law_params")); } catch (e) {
      showProblem($("compare-error"), localProblem("law_params is not JSON", e.message));
      return;
    }
    const named = (l) => typeof l === "string" || (l !== null && typeof l === "object" && !Array.isArray(l) && typeof l.kind === "string");
    if (!Array.isArray(laws) || !laws.every(named)) {
      showProblem($("compare-error"), localProblem("law_params is not a list of laws",
        "law_params must be a JSON list of law names or objects with a \"kind\", e.g. [{\"kind\": \"consensus\"}]"));
      return;
    }
    laws = laws.map((l) => (typeof l === "string" ? lawDefaults.get(l) || { kind: l } : l));
  }
  // Unknown names and repeats still go to the server, whose 422 names them.
  setLaws(laws).forEach((law, k) => $("law-list").append(lawItem(law.kind, law, `law-extra-${k}`, true)));
  if (laws.length) await run();
}
