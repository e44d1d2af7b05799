// The comparison's metrics table: one row per law, sortable by any column,
// the best value of each column marked with a star (not by colour alone).

import { h, fmt } from "./dom.js";

// Column, header, and which way is better (+1 higher, -1 lower, 0 neither).
export const COLUMNS = [
  ["lambda2_min", "λ2 min", 1],
  ["lambda2_final", "λ2 final", 1],
  ["link_breaks", "link breaks", -1],
  ["time_disconnected", "time disconnected (s)", -1],
  ["min_pairwise_distance", "min distance (m)", 1],
  ["min_obstacle_clearance", "min clearance (m)", 1],
  ["collisions", "collisions", -1],
  ["invasiveness", "invasiveness", -1],
  ["control_effort", "control effort", -1],
  ["time_to_goal", "time to goal (s)", -1],
  ["formation_error", "formation error", -1],
  ["infeasible_rate", "infeasible rate", -1],
  ["estimator_error", "estimator error", -1],
  ["solver_time_us_p50", "solver p50 (µs)", -1],
  ["solver_time_us_p95", "solver p95 (µs)", -1],
  ["periods", "periods", 0],
];

function bestOf(rows, key, sense) {
  const vals = rows.map((r) => r.metrics[key]).filter((v) => v !== null && v !== undefined);
  if (sense === 0 || vals.length < 2 || vals.every((v) => v === vals[0])) return null;
  return sense > 0 ? Math.max(...vals) : Math.min(...vals);
}

/** Fills `table` with the comparison's rows (CompareResponse.table). */
export function metricsTable(table, rows) {
  const best = Object.fromEntries(COLUMNS.map(([k, , sense]) => [k, bestOf(rows, k, sense)]));
  let order = rows.map((_, i) => i), sortKey = null, dir = 1;
  const render = () => {
    const head = h("tr", {},
      h("th", { scope: "col", "aria-sort": sortKey === "law" ? (dir > 0 ? "ascending" : "descending") : null },
        h("button", { type: "button", "data-sort": "law", onclick: () => sortBy("law") }, "law")),
      h("th", { scope: "col" }, "ending"),
      COLUMNS.map(([k, label]) => h("th", {
        scope: "col", "data-key": k,
        "aria-sort": sortKey === k ? (dir > 0 ? "ascending" : "descending") : null,
      }, h("button", { type: "button", "data-sort": k, onclick: () => sortBy(k) }, label))));
    const body = order.map((i) => {
      const r = rows[i];
      return h("tr", { "data-law": r.law },
        h("th", { scope: "row" }, r.law),
        h("td", { class: "ending", title: r.detail || r.failure?.status || null }, r.ending),
        COLUMNS.map(([k]) => {
          const v = r.metrics[k];
          const isBest = best[k] !== null && v === best[k];
          return h("td", {
            "data-key": k, "data-value": v === null ? "" : v,
            class: isBest ? "best" : null, title: isBest ? "best in this column" : null,
          }, isBest ? "★ " : "", fmt(v));
        }));
    });
    table.replaceChildren(h("thead", {}, head), h("tbody", {}, body));
  };
  const sortBy = (k) => {
    dir = sortKey === k ? -dir : 1;
    sortKey = k;
    const val = (i) => (k === "law" ? rows[i].law : rows[i].metrics[k]);
    order.sort((a, b) => {
      const [va, vb] = [val(a), val(b)];
      if (va === vb) return a - b;
      if (va === null || va === undefined) return 1; // missing values last either way
      if (vb === null || vb === undefined) return -1;
      return (va < vb ? -1 : 1) * dir;
    });
    render();
    table.querySelector(`button[data-sort="${k}"]`)?.focus();
  };
  render();
}
