// Entry point: picks the view from the URL (`view=graph` or the compare view)
// and wires the tabs; each view keeps its own state in the query string.

import { setToken, token } from "./api.js";
import { initCompare } from "./compare.js";
import { initGraph } from "./graph.js";

const query = new URLSearchParams(location.search);
const views = { compare: null, graph: null };

function open(name) {
  for (const v of Object.keys(views)) {
    document.getElementById(`view-${v}`).hidden = v !== name;
    document.getElementById(`tab-${v}`).setAttribute("aria-selected", String(v === name));
  }
  if (!views[name]) views[name] = name === "graph" ? initGraph(query) : initCompare(query);
  document.body.dataset.view = name;
}

// The token is kept per tab in sessionStorage and sent as a Bearer header.
const tokenBox = document.getElementById("api-token");
tokenBox.value = token();
tokenBox.addEventListener("change", () => setToken(tokenBox.value.trim()));

document.getElementById("tab-compare").addEventListener("click", () => open("compare"));
document.getElementById("tab-graph").addEventListener("click", () => open("graph"));
open(query.get("view") === "graph" ? "graph" : "compare");
