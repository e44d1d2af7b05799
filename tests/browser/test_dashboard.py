"""The dashboard in a real browser: what a person sees must be what the API
says, checked against values computed here (numpy, closed forms), not
against the page's own arithmetic."""

import json
import math
import urllib.error
import urllib.parse

import numpy as np

from conftest import shot

LAWS = ["formation_displacement", "connectivity_potential", "hybrid_links"]
FIG1 = {"n": 5, "edges": [[0, 1], [1, 2], [2, 3], [1, 3], [3, 4], [0, 4]]}
# Which way each metric is better (the page must star exactly these).
HIGHER = {"lambda2_min", "lambda2_final", "min_pairwise_distance", "min_obstacle_clearance"}
LOWER = {"link_breaks", "time_disconnected", "collisions", "invasiveness", "control_effort",
         "time_to_goal", "formation_error", "infeasible_rate", "estimator_error",
         "solver_time_us_p50", "solver_time_us_p95"}


def open_compare(page, query):
    page.goto(f"{page.base}/ui?{query}")
    page.wait_for_selector("#compare-results:not([hidden]), #compare-error:not([hidden])", timeout=60_000)


def laplacian(n, edges, weights=None):
    L = np.zeros((n, n))
    for k, (i, j) in enumerate(edges):
        w = 1.0 if weights is None else weights[k]
        L[i, i] += w; L[j, j] += w; L[i, j] -= w; L[j, i] -= w
    return L


def assert_table_is(page, want):
    """The page's metrics table holds the API's table, cell by cell."""
    rows = page.locator("#metrics-table tbody tr")
    assert rows.count() == len(want["table"])
    for r, expected in enumerate(want["table"]):
        row = rows.nth(r)
        assert row.get_attribute("data-law") == expected["law"]
        assert row.locator("td.ending").inner_text() == expected["ending"]
        for key, value in expected["metrics"].items():
            cell = row.locator(f'td[data-key="{key}"]')
            if cell.count() == 0 or key.startswith("solver_time"):
                continue  # not a column, or differs between two runs
            text = cell.inner_text().replace("★", "").strip()
            if value is None:
                assert text == "—", (key, text)
            else:
                assert math.isclose(float(text), value, rel_tol=5e-4, abs_tol=1e-12), (expected["law"], key, text, value)


def test_the_page_compares_the_laws_the_api_compares_on_every_shipped_scenario(page, api):
    # A ticked law left at its defaults is the bare name of POST /v1/compare:
    # the law with the scenario's task. On stress_split the API's lambda_2
    # minima are 0.0266 and 0.0275; the page once showed 0.2258 for both, the
    # laws without their formation.
    laws = ["connectivity_potential", "hybrid_links"]
    for sc in api.get("/v1/scenarios")["scenarios"]:
        key = sc["key"]
        scenario = api.get(f"/v1/scenarios/{key}")
        open_compare(page, f"scenario={key}&laws=" + ",".join(laws))
        try:
            want = api.post("/v1/compare", {"scenario": scenario, "laws": laws})
        except urllib.error.HTTPError as e:
            problem = json.load(e)
            box = page.locator("#compare-error")
            assert box.is_visible(), key
            shown = page.locator("#compare-error code.pointer").all_inner_texts()
            assert shown == [f["pointer"] for f in problem.get("errors", [])], (key, shown, problem)
            continue
        assert page.locator("#compare-error").is_hidden(), key
        assert_table_is(page, want)


def test_compare_deep_link_shows_what_the_api_returns(page, api):
    open_compare(page, "scenario=stress_split&laws=" + ",".join(LAWS))
    assert page.locator("#compare-error").is_hidden()
    scenario = api.get("/v1/scenarios/stress_split")
    want = api.post("/v1/compare", {"scenario": scenario, "laws": LAWS, "trajectories": True})

    # The table: one row per law, each cell the API's value.
    assert_table_is(page, want)
    rows = page.locator("#metrics-table tbody tr")
    # The stars: exactly the best value of each column, where there is a contest.
    for key in HIGHER | LOWER:
        if key.startswith("solver_time"):
            continue
        vals = [t["metrics"][key] for t in want["table"]]
        present = [v for v in vals if v is not None]
        starred = [r for r in range(len(vals))
                   if "best" in (rows.nth(r).locator(f'td[data-key="{key}"]').get_attribute("class") or "")]
        if len(present) < 2 or len(set(present)) == 1:
            assert starred == [], key
        else:
            best = max(present) if key in HIGHER else min(present)
            assert starred == [r for r, v in enumerate(vals) if v == best], key

    # Playback: one panel per law, one track and one robot per agent.
    n = len(want["trajectories"][0]["positions"][0])
    assert n == 6
    panels = page.locator("#playback svg.playback")
    assert panels.count() == len(LAWS)
    for p in range(len(LAWS)):
        assert panels.nth(p).locator("path.track").count() == n
        assert panels.nth(p).locator("circle.robot").count() == n

    # The slider moves the robots, and the links drawn are the pairs within range.
    slider = page.locator("#time-slider")
    samples = len(want["trajectories"][0]["t"])
    assert slider.get_attribute("max") == str(max(len(t["t"]) for t in want["trajectories"]) - 1)
    first = panels.nth(0).locator("circle.robot").nth(5)
    x_start = float(first.get_attribute("cx"))
    chart_cursor = page.locator("#chart-lambda2 line.cursor")
    c_start = float(chart_cursor.get_attribute("x1"))
    k = samples // 2
    slider.fill(str(k))
    x_mid = float(first.get_attribute("cx"))
    assert x_mid != x_start, "the slider did not move the robots"
    assert float(chart_cursor.get_attribute("x1")) > c_start, "the chart cursor did not follow"
    t_k = want["trajectories"][0]["t"][k]
    assert page.locator("#time-label").inner_text() == f"t = {t_k:.2f} s"
    R = want["scene"]["range"]
    for p, traj in enumerate(want["trajectories"]):
        x = np.array(traj["positions"][min(k, len(traj["positions"]) - 1)])
        d = np.linalg.norm(x[:, None, :] - x[None, :, :], axis=2)
        pairs = {f"{i}-{j}" for i in range(n) for j in range(i + 1, n) if d[i, j] < R}
        drawn = set(panels.nth(p).locator("line.link").evaluate_all("ls => ls.map(l => l.dataset.pair)"))
        assert drawn == pairs, (p, drawn ^ pairs)
        # A link's weight: the smooth weight, 1 at d = 0 and 0 at R.
        for line in panels.nth(p).locator("line.link").all()[:3]:
            i, j = map(int, line.get_attribute("data-pair").split("-"))
            w = math.expm1((R * R - d[i, j] ** 2) ** 2 * math.log(2) / R ** 4)
            assert abs(float(line.get_attribute("data-weight")) - w) < 1e-4
    shot(page, "compare")

    # Sorting by a column, both ways.
    value = {t["law"]: t["metrics"]["lambda2_min"] for t in want["table"]}

    def shown():
        return [value[rows.nth(r).get_attribute("data-law")] for r in range(rows.count())]

    page.locator('button[data-sort="lambda2_min"]').click()
    assert shown() == sorted(value.values())
    assert page.locator('th[data-key="lambda2_min"]').get_attribute("aria-sort") == "ascending"
    page.locator('button[data-sort="lambda2_min"]').click()
    assert shown() == sorted(value.values(), reverse=True)

    # Play runs the slider forward; pause stops it.
    slider.fill("0")
    page.locator("#play").click()
    page.wait_for_function("() => Number(document.getElementById('time-slider').value) > 3")
    page.locator("#play").click()
    assert page.locator("#play").get_attribute("aria-label") == "play"
    # The state is in the URL: opening it again shows the same view.
    assert "scenario=stress_split" in page.url and "laws=" + "%2C".join(LAWS) in page.url


def test_a_bad_scenario_shows_the_servers_field_pointer(page, api):
    scenario = api.get("/v1/scenarios/stress_split")
    scenario["dt"] = -0.05
    q = urllib.parse.urlencode({"scenario_json": json.dumps(scenario), "laws": "consensus"})
    open_compare(page, q)
    box = page.locator("#compare-error")
    assert box.is_visible()
    assert "422" in box.locator("h3").inner_text()
    assert "/scenario/dt" in box.locator("code.pointer").all_inner_texts()
    shot(page, "compare-422")
    # An unknown law is the server's to judge, and its pointer is shown too.
    open_compare(page, "scenario=stress_split&laws=consensus,not_a_law")
    pointers = page.locator("#compare-error code.pointer").all_inner_texts()
    assert any(p.startswith("/laws/1") for p in pointers), pointers


def test_a_scenario_name_is_looked_up_never_opened(page):
    for name in ["..%2F..%2F..%2Fetc%2Fpasswd", "%2Fetc%2Fpasswd", "..%2FCargo.toml"]:
        open_compare(page, f"scenario={name}&laws=consensus")
        box = page.locator("#compare-error")
        assert box.is_visible()
        text = box.inner_text()
        assert "404" in text and "no built-in scenario" in text, text
        assert "root:" not in text
        assert page.locator("#compare-results").is_hidden()


def test_graph_view_of_the_problem_sets_fig1(page, api):
    q = urllib.parse.urlencode({"view": "graph", "graph": json.dumps(FIG1)})
    page.goto(f"{page.base}/ui?{q}")
    page.wait_for_selector("#rigidity-verdict")
    page.wait_for_function("() => document.querySelectorAll('#graph-svg line.edge[data-weight]').length === 6")
    eig = page.locator("#eigenvalues li").all_inner_texts()
    assert eig == ["0.000", "1.382", "2.382", "3.618", "4.618"], eig
    assert page.locator("#rigidity-verdict").inner_text() == "flexible"
    assert page.locator("#graph-svg line.suggested").count() == 1
    # The node colours are a Fiedler vector: L v = lambda_2 v.
    L = laplacian(5, FIG1["edges"])
    v = np.array([float(x) for x in page.locator("#graph-svg g.node").evaluate_all(
        "ns => ns.map(n => n.dataset.fiedler)")])
    lam2 = (5 - math.sqrt(5)) / 2  # 1.381966..., the closed form
    assert np.linalg.norm(L @ v - lam2 * v) < 1e-5 and abs(np.linalg.norm(v) - 1) < 1e-5
    # The widths are optimal weights: the budget spent, and lambda_2 no worse than uniform.
    w = [float(x) for x in page.locator("#graph-svg line.edge").evaluate_all(
        "ls => ls.map(l => l.dataset.weight)")]
    assert abs(sum(w) - 6) < 1e-3
    assert np.linalg.eigvalsh(laplacian(5, FIG1["edges"], w))[1] >= lam2 - 1e-4
    widths = {float(x) for x in page.locator("#graph-svg line.edge").evaluate_all(
        "ls => ls.map(l => l.getAttribute('stroke-width'))")}
    assert len(widths) > 1, "every edge drawn alike"
    shot(page, "graph")


def test_graph_view_digraph_spectrum_is_complex(page):
    cycle = {"n": 4, "edges": [[0, 1], [1, 2], [2, 3], [3, 0]], "directed": True}
    q = urllib.parse.urlencode({"view": "graph", "graph": json.dumps(cycle)})
    page.goto(f"{page.base}/ui?{q}")
    page.wait_for_selector("#eigenvalues li")
    # L = I - P for the directed 4-cycle: eigenvalues 1 - i^k.
    eig = page.locator("#eigenvalues li").all_inner_texts()
    assert sorted(eig) == sorted(["0.000", "1.000 − 1.000i", "1.000 + 1.000i", "2.000"]), eig
    assert page.locator("#graph-svg line.edge[marker-end]").count() == 4
    shot(page, "graph-digraph")


def test_drawing_a_graph_by_clicks_and_drags(page):
    q = urllib.parse.urlencode({"view": "graph", "graph": json.dumps({"n": 0, "edges": []})})
    page.goto(f"{page.base}/ui?{q}")
    page.wait_for_selector("#graph-svg")
    for fx, fy in [(0.3, 0.5), (0.7, 0.5), (0.5, 0.2)]:
        box = page.locator("#graph-svg").bounding_box()
        page.mouse.click(box["x"] + fx * box["width"], box["y"] + fy * box["height"])
    assert page.locator("#graph-svg g.node").count() == 3

    def settled():
        # The nodes are redrawn when an analysis comes back: measure after it.
        page.wait_for_function("() => !document.getElementById('graph-progress').classList.contains('busy')")

    def centre(i):
        settled()
        b = page.locator(f'#graph-svg g.node[data-node="{i}"] circle').bounding_box()
        return b["x"] + b["width"] / 2, b["y"] + b["height"] / 2

    for a, b in [(0, 1), (1, 2)]:
        page.mouse.move(*centre(a)); page.mouse.down(); page.mouse.move(*centre(b), steps=5); page.mouse.up()
    page.wait_for_function("() => document.querySelectorAll('#eigenvalues li').length === 3")
    doc = json.loads(page.locator("#graph-json").input_value())
    assert doc["n"] == 3 and doc["edges"] == [[0, 1], [1, 2]]
    # The path on three nodes: eigenvalues 0, 1, 3.
    page.wait_for_function("() => document.querySelector('#eigenvalues li:nth-child(3)')?.textContent === '3.000'")
    assert page.locator("#eigenvalues li").all_inner_texts() == ["0.000", "1.000", "3.000"]
    # The proximity radius over the drawn positions links every pair within it.
    page.locator("#graph-radius").fill("1000")
    page.locator("#graph-proximity").click()
    page.wait_for_function("() => document.querySelectorAll('#graph-svg line.edge').length === 3")
    settled()
    assert page.locator("#eigenvalues li").all_inner_texts() == ["0.000", "3.000", "3.000"]
    assert "view=graph" in page.url


def test_narrow_window_and_keyboard(browser, server):
    ctx = browser.new_context(viewport={"width": 400, "height": 800})
    pg = ctx.new_page()
    pg.goto(f"{server}/ui?scenario=stress_split&laws=consensus,hybrid_links")
    pg.wait_for_selector("#compare-results:not([hidden])", timeout=60_000)
    overflow = pg.evaluate("document.documentElement.scrollWidth - window.innerWidth")
    assert overflow <= 1, f"the page is {overflow}px wider than a 400px window"
    shot(pg, "compare-narrow")
    # Every control is reachable with Tab, and Enter works the player.
    reached = set()
    pg.locator("body").focus()
    for _ in range(80):
        pg.keyboard.press("Tab")
        reached.add(pg.evaluate("document.activeElement.id || document.activeElement.dataset.sort || ''"))
    for wanted in ["tab-graph", "scenario-select", "scenario-json", "law-consensus", "run-compare", "play", "time-slider", "lambda2_min"]:
        assert wanted in reached, (wanted, sorted(reached))
    pg.locator("#play").focus()
    pg.keyboard.press("Enter")
    assert pg.locator("#play").get_attribute("aria-label") == "pause"
    pg.keyboard.press("Enter")
    ctx.close()


def test_uploaded_scenario_draws_its_obstacles_and_goal(page, api, tmp_path):
    scenario = api.get("/v1/scenarios/formation_obstacles")
    scenario["horizon"] = 2.0  # a short run is enough to draw the world
    path = tmp_path / "mine.json"
    path.write_text(json.dumps(scenario))
    page.goto(f"{page.base}/ui")
    page.wait_for_selector("#law-consensus")
    page.locator("#scenario-file").set_input_files(str(path))
    page.wait_for_function("() => document.getElementById('scenario-json').value.includes('\"horizon\": 2')"
                           " || document.getElementById('scenario-json').value.includes('\"horizon\":2')")
    page.locator("#law-consensus").check()
    page.locator("#law-tangent_cone").check()
    page.locator("#run-compare").click()
    page.wait_for_selector("#compare-results:not([hidden])", timeout=60_000)
    assert page.locator("#compare-progress").inner_text() == "2 laws done"
    panels = page.locator("#playback svg.playback")
    assert panels.count() == 2
    for p in range(2):
        obstacles = panels.nth(p).locator("circle.obstacle")
        assert obstacles.count() == len(scenario["obstacles"])
        # Drawn to scale: the two radii keep their ratio 0.8 : 0.7.
        r = [float(obstacles.nth(k).get_attribute("r")) for k in range(2)]
        assert abs(r[0] / r[1] - 0.8 / 0.7) < 1e-3
        assert panels.nth(p).locator("g.goal").count() == 1
    # A pasted scenario travels in the URL, so the view can be shared.
    assert "scenario_json=" in page.url and "laws=consensus%2Ctangent_cone" in page.url
    shot(page, "compare-uploaded")


def test_a_drawn_graph_survives_its_url(page):
    q = urllib.parse.urlencode({"view": "graph", "graph": json.dumps(FIG1)})
    page.goto(f"{page.base}/ui?{q}")
    page.wait_for_selector("#rigidity-verdict")
    page.locator("#graph-directed").check()
    page.wait_for_function("() => document.querySelectorAll('#graph-svg line.edge[marker-end]').length === 6")
    url = page.url
    page.goto(url)
    page.wait_for_selector("#eigenvalues li")
    doc = json.loads(page.locator("#graph-json").input_value())
    assert doc["directed"] is True and doc["edges"] == FIG1["edges"] and doc["n"] == 5
    assert page.locator("#graph-directed").is_checked()


def test_per_agent_goals_are_drawn_one_per_robot(page, api):
    scenario = api.get("/v1/scenarios/stress_split")
    n = 6
    scenario["goal"] = [[0.5 * i, 1.0] for i in range(n)]
    scenario["horizon"] = 2.0
    q = urllib.parse.urlencode({"scenario_json": json.dumps(scenario), "laws": "goal"})
    open_compare(page, q)
    assert page.locator("#compare-error").is_hidden(), page.locator("#compare-error").inner_text()
    goals = page.locator("#playback svg.playback g.goal")
    assert goals.count() == n
    assert goals.nth(3).text_content() == "goal 3"


def test_moving_obstacles_move_and_teams_in_space_link_by_3d_distance(page, api):
    # A moving obstacle: drawn at centre + velocity * t at every sample.
    open_compare(page, "scenario=double_integrator_braking&laws=goal")
    assert page.locator("#compare-error").is_hidden()
    scenario = api.get("/v1/scenarios/double_integrator_braking")
    want = api.post("/v1/compare", {"scenario": scenario, "laws": ["goal"], "trajectories": True})
    traj, scene = want["trajectories"][0], want["scene"]
    assert scene["model"] == "double_integrator" and scene["dim"] == 2
    panel = page.locator("#playback svg.playback").nth(0)
    slider = page.locator("#time-slider")
    for k in [0, len(traj["t"]) // 3, len(traj["t"]) - 1]:
        slider.fill(str(k))
        robots = panel.locator("circle.robot")
        (x0, y0), (_, y2) = traj["positions"][k][0], traj["positions"][k][2]
        cx0, cy0 = float(robots.nth(0).get_attribute("cx")), float(robots.nth(0).get_attribute("cy"))
        cy2 = float(robots.nth(2).get_attribute("cy"))
        scale = (cy0 - cy2) / (y2 - y0)  # pixels per metre (y up on the page)
        o = scene["obstacles"][0]
        drawn = x0 + (float(panel.locator("circle.obstacle").get_attribute("cx")) - cx0) / scale
        assert abs(drawn - (o["center"][0] + o["velocity"][0] * traj["t"][k])) < 0.02, (k, drawn)

    # A team in space: the links drawn are the pairs within range in 3-D.
    open_compare(page, "scenario=drones_3d&laws=formation_displacement")
    assert page.locator("#compare-error").is_hidden()
    scenario = api.get("/v1/scenarios/drones_3d")
    want = api.post("/v1/compare", {"scenario": scenario, "laws": ["formation_displacement"], "trajectories": True})
    assert want["scene"]["dim"] == 3
    traj, R = want["trajectories"][0], want["scene"]["range"]
    k = len(traj["t"]) // 2
    page.locator("#time-slider").fill(str(k))
    x = np.array(traj["positions"][k])
    assert x.shape[1] == 3
    d = np.linalg.norm(x[:, None, :] - x[None, :, :], axis=2)
    n = len(x)
    pairs = {f"{i}-{j}" for i in range(n) for j in range(i + 1, n) if d[i, j] < R}
    drawn = set(page.locator("#playback svg.playback").nth(0).locator("line.link").evaluate_all("ls => ls.map(l => l.dataset.pair)"))
    assert drawn == pairs, drawn ^ pairs


def test_deep_links_the_page_cannot_draw_are_refused_readably(page):
    # A billion nodes would spin the page for minutes: refused at once.
    page.goto(f"{page.base}/ui?" + urllib.parse.urlencode({"view": "graph", "graph": json.dumps({"n": 1_000_000_000})}))
    page.wait_for_selector("#graph-error:not([hidden])", timeout=5_000)
    text = page.locator("#graph-error").inner_text()
    assert "at most 2000 nodes" in text and "1000000000" in text, text
    page.goto(f"{page.base}/ui?" + urllib.parse.urlencode({"view": "graph", "graph": json.dumps({"n": 3, "edges": [[0, "x"]]})}))
    page.wait_for_selector("#graph-error:not([hidden])", timeout=5_000)
    assert "pairs of node numbers" in page.locator("#graph-error").inner_text()
    # law_params must be a list of laws; null used to throw in the page.
    page.goto(f"{page.base}/ui?scenario=stress_split&law_params=null")
    page.wait_for_selector("#compare-error:not([hidden])", timeout=30_000)
    text = page.locator("#compare-error").inner_text()
    assert "not a list of laws" in text and "null" not in text.split("\n")[-1], text


def test_the_dashboard_sends_its_token_and_never_in_the_url(browser):
    from conftest import start_server

    token = "dashboard-token-0123456789"
    proc, base = start_server({"CONNCTL_TOKENS": token})
    try:
        ctx = browser.new_context(viewport={"width": 1280, "height": 800})
        pg = ctx.new_page()
        auth = []
        pg.on("request", lambda r: r.url.startswith(base + "/v1/") and auth.append((r.url, r.headers.get("authorization"))))
        # Without a token the page loads (static files are open) and says
        # what it needs instead of failing silently.
        pg.goto(f"{base}/ui?scenario=stress_split&laws=consensus")
        pg.wait_for_selector("#compare-error:not([hidden])", timeout=30_000)
        assert "Token field" in pg.locator("#compare-error").inner_text()
        pg.fill("#api-token", token)
        pg.dispatch_event("#api-token", "change")
        pg.goto(f"{base}/ui?scenario=stress_split&laws=consensus")
        pg.wait_for_selector("#compare-results:not([hidden])", timeout=60_000)
        sent = [h for u, h in auth if h]
        assert sent and all(h == f"Bearer {token}" for h in sent), auth
        assert all(token not in u for u, _ in auth), "the token went into a URL"
        assert pg.evaluate("sessionStorage.getItem('connctl.token')") == token
        shot(pg, "token")
        ctx.close()
    finally:
        proc.terminate()
        proc.wait(timeout=30)


def _pixels_per_metre(panel, positions):
    """The page's scale, from the two robots farthest apart (y up on the page)."""
    robots = panel.locator("circle.robot")
    x = np.array(positions)[:, :2]
    d = np.linalg.norm(x[:, None] - x[None, :], axis=2)
    i, j = np.unravel_index(np.argmax(d), d.shape)
    p = [np.array([float(robots.nth(int(r)).get_attribute(a)) for a in ("cx", "cy")]) for r in (i, j)]
    return np.linalg.norm(p[0] - p[1]) / d[i, j]


def test_playback_draws_what_each_model_adds_to_positions(page, api):
    # A unicycle's heading: the line from its centre points along theta
    # (y up in the plane, down on the page).
    open_compare(page, "scenario=unicycle_swap&laws=goal")
    assert page.locator("#compare-error").is_hidden()
    want = api.post("/v1/compare", {"scenario": api.get("/v1/scenarios/unicycle_swap"), "laws": ["goal"], "trajectories": True})
    traj = want["trajectories"][0]
    assert want["scene"]["model"] == "unicycle" and traj["velocities"] is None
    panel = page.locator("#playback svg.playback").nth(0)
    slider = page.locator("#time-slider")
    for k in [0, len(traj["t"]) // 2, len(traj["t"]) - 1]:
        slider.fill(str(k))
        lines = panel.locator("line.heading")
        assert lines.count() == len(traj["positions"][k])
        for i, theta in enumerate(traj["headings"][k]):
            x1, y1, x2, y2 = (float(lines.nth(i).get_attribute(a)) for a in ("x1", "y1", "x2", "y2"))
            drawn = math.atan2(-(y2 - y1), x2 - x1)
            off = (drawn - theta + math.pi) % (2 * math.pi) - math.pi
            assert abs(off) < 0.02, (k, i, drawn, theta)

    # A double integrator's velocity: the arrow ends where the robot would be
    # one second later at that velocity.
    open_compare(page, "scenario=double_integrator_braking&laws=goal")
    want = api.post("/v1/compare", {"scenario": api.get("/v1/scenarios/double_integrator_braking"), "laws": ["goal"], "trajectories": True})
    traj = want["trajectories"][0]
    assert traj["headings"] is None
    panel = page.locator("#playback svg.playback").nth(0)
    for k in [0, len(traj["t"]) // 3, len(traj["t"]) - 1]:
        slider.fill(str(k))
        scale = _pixels_per_metre(panel, traj["positions"][k])
        arrows = panel.locator("line.velocity")
        assert arrows.count() == len(traj["positions"][k])
        for i, (vx, vy) in enumerate(traj["velocities"][k]):
            x1, y1, x2, y2 = (float(arrows.nth(i).get_attribute(a)) for a in ("x1", "y1", "x2", "y2"))
            drawn = np.array([x2 - x1, -(y2 - y1)]) / scale
            assert np.linalg.norm(drawn - [vx, vy]) < 0.01 + 0.01 * math.hypot(vx, vy), (k, i, drawn, vx, vy)
    assert any(math.hypot(*v) > 0.5 for v in traj["velocities"][0]), "the team starts cruising"

    # A team in space: beside the top view, each robot's altitude on one
    # linear z axis whose ends are the run's lowest and highest z.
    open_compare(page, "scenario=drones_3d&laws=formation_displacement")
    want = api.post("/v1/compare", {"scenario": api.get("/v1/scenarios/drones_3d"), "laws": ["formation_displacement"], "trajectories": True})
    traj = want["trajectories"][0]
    z_all = [p[2] for row in traj["positions"] for p in row]
    strip = page.locator("#playback svg.altitude").nth(0)
    assert float(strip.locator("text.z-min").text_content()) == round(min(z_all), 2)
    assert float(strip.locator("text.z-max").text_content()) == round(max(z_all), 2)
    for k in [0, len(traj["t"]) - 1]:
        slider.fill(str(k))
        z = np.array([p[2] for p in traj["positions"][k]])
        cy = np.array([float(c.get_attribute("cy")) for c in strip.locator("circle.altitude-robot").all()])
        assert len(cy) == len(z) and np.ptp(z) > 0.1, (k, z)
        slope, offset = np.polyfit(z, cy, 1)
        assert slope < 0, "higher robots are drawn higher"
        assert np.max(np.abs(cy - (slope * z + offset))) < 0.05, (k, cy, z)
        # The axis: its ends map to the tick labels' z.
        span = float(strip.locator("line").nth(0).get_attribute("y2")) - float(strip.locator("line").nth(0).get_attribute("y1"))
        assert abs(-slope * (max(z_all) - min(z_all)) - span) < 0.05
    shot(page, "playback-3d")


def test_a_running_comparison_shows_how_far_it_has_got(page):
    # The page asks for server-sent events and moves its bar with each
    # report, before the answer arrives.
    laws = ["consensus", "connectivity_potential", "hybrid_links"]
    page.goto(f"{page.base}/ui?scenario=stress_split&laws=" + ",".join(laws))
    # Bar, note and results read in one frame: read from here, the note can
    # already say the run is done.
    page.wait_for_function(
        """() => { const b = document.getElementById('compare-bar');
                   const n = document.getElementById('compare-progress').textContent;
                   return !b.hidden && b.value > 0 && b.value < 1
                     && n.includes('period') && n.includes('of 3')
                     && document.getElementById('compare-results').hidden; }""", timeout=60_000)
    page.wait_for_selector("#compare-results:not([hidden])", timeout=60_000)
    assert page.locator("#compare-bar").is_hidden()
    assert page.locator("#compare-error").is_hidden()


def test_watching_live_through_a_session_draws_the_closed_loop_of_the_stateless_steps(page, api):
    # The page is the simulator: it opens a session, applies each tick's
    # controls for dt and draws the team. Its final positions must be those
    # of the same closed loop run here through POST /v1/control/step, the
    # state sent back each step.
    scenario = api.get("/v1/scenarios/formation_obstacles")
    scenario["horizon"] = 1.0
    page.goto(f"{page.base}/ui?scenario=formation_obstacles")
    # The page's CSP forbids evaluated strings: poll the field from here.
    for _ in range(400):
        if "formation" in page.input_value("#scenario-json"):
            break
        page.wait_for_timeout(25)
    page.fill("#scenario-json", json.dumps(scenario))
    page.click("#watch-live")
    page.wait_for_selector("#live-panel[data-final]", timeout=60_000)
    assert page.locator("#compare-error").is_hidden()
    ticks = round(scenario["horizon"] / scenario["dt"])
    assert page.get_attribute("#live-panel", "data-ticks") == str(ticks)
    shown = np.array(json.loads(page.get_attribute("#live-panel", "data-final")))
    x = np.array(scenario["initial"]["positions"], dtype=float)
    state = None
    for _ in range(ticks):
        req = {k: scenario[k] for k in ("law", "goal", "formation", "graph", "u_max", "obstacles", "dt") if k in scenario}
        req["positions"] = x.tolist()
        if state is not None:
            req["state"] = state
        r = api.post("/v1/control/step", req)
        state = r["state"]
        x = x + scenario["dt"] * np.array(r["controls"])
    assert np.allclose(shown, x, rtol=0, atol=1e-9), (shown, x)
    assert np.linalg.norm(x - np.array(scenario["initial"]["positions"])) > 0.1, "the team moved"
    assert page.locator("#live-panel circle.robot").count() == len(x)
    assert "ticks through session" in page.inner_text("#live-status")
    shot(page, "live-session")
