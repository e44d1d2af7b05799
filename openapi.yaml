openapi: 3.1.0
info:
  title: connctl
  version: 0.1.0
  summary: Multi-robot connectivity control as a service.
  description: |
    Multi-robot connectivity control: graph Laplacians, spectra and rigidity;
    convex programs on clarabel; control laws, one step at a time; and
    simulation and comparison of laws on scenarios.

    Conventions (see `ARCHITECTURE.md`):
    - JSON field names are snake_case; unknown fields are rejected (422).
    - `null` as the value of an object member means the member is absent (what
      generated clients send for unset optional fields); `null` inside an array
      is a 422. Request objects are objects: an array in an object's place is a
      422 naming the field.
    - Per-agent vectors and matrices are arrays of rows: `positions` has shape (n, d).
    - Nodes are 0-based. A directed edge `[i, j]` means agent i uses agent j's
      state (i pursues j) and puts `-w` at `L[i][j]`.
    - Every 4xx/5xx body is an RFC 9457 problem (`application/problem+json`).
      Validation failures (422) list every offending value with a JSON pointer.
    - How a computation ended is data (`status`), never an error status code.
    - Every answer carries `Server-Timing: app;dur=<ms>` (W3C Server Timing):
      the server's own handling time, from the request's arrival at the
      router to the encoded answer, so a client can tell its own cost apart.
    - Limits (defaults; `GET /version` reports the values in force):
      100 000 nodes, 2 000 000 edges, 32 MiB bodies, dense spectra up to 2000
      nodes, dense matrices up to 1000 nodes, 10 s per request.
  license:
    name: MIT OR Apache-2.0
    identifier: MIT OR Apache-2.0
servers:
  - url: http://127.0.0.1:8080
security:
  - {}
  - bearer: []
paths:
  /v1/graph/laplacian:
    post:
      operationId: graphLaplacian
      summary: Incidence, adjacency, degree and Laplacian matrices of a graph.
      description: |
        The oriented incidence matrix is m x n, row-edge column-vertex, +1 at
        the edge's first node (tail) and -1 at its second (head). Undirected:
        L = B^T W B = D - A. Directed: L = D_out - A. At most 1000 nodes.
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/LaplacianRequest'}
            examples:
              fig1:
                summary: The problem set's Fig. 1 graph
                externalValue: api/examples/laplacian_fig1.request.json
      responses:
        '200':
          description: The matrices.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/LaplacianResponse'}
              examples:
                fig1:
                  externalValue: api/examples/laplacian_fig1.response.json
        '400': {$ref: '#/components/responses/MalformedJson'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '408': {$ref: '#/components/responses/BodyTimeout'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Invalid'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '503': {$ref: '#/components/responses/Overloaded'}
        '504': {$ref: '#/components/responses/Timeout'}
  /v1/graph/spectrum:
    post:
      operationId: graphSpectrum
      summary: Laplacian spectrum, connectivity, Fiedler vector and lambda_2 gradients.
      description: |
        Undirected graphs: real eigenvalues ascending, lambda_2 and the unit
        Fiedler vector (first significant entry positive). Directed graphs:
        complex eigenvalues (general eigensolver) sorted by real then imaginary
        part, `balanced` and `rooted_out_branching` with its root set.

        `method`: `dense` (full spectrum, at most 2000 nodes), `sparse`
        (shift-invert Lanczos on a sparse Cholesky factor: lambda_2 and the
        Fiedler vector only, `complete: false`, undirected only) or `auto`
        (dense up to 2000 nodes, sparse above).

        An eigenvalue is zero when its modulus is at most `zero_tolerance`
        = 1000 n eps ||L||_inf. Components are counted from the edge list.
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/SpectrumRequest'}
            examples:
              fig1:
                summary: The problem set's Fig. 1 graph
                externalValue: api/examples/spectrum_fig1.request.json
              cyclic_pursuit:
                summary: Cyclic pursuit of four robots
                externalValue: api/examples/spectrum_cyclic_pursuit.request.json
              proximity_gradient:
                summary: Smooth proximity graph with lambda_2 gradients
                externalValue: api/examples/spectrum_proximity.request.json
      responses:
        '200':
          description: The spectrum (or a structured `numerical_error` status).
          content:
            application/json:
              schema: {$ref: '#/components/schemas/SpectrumResponse'}
              examples:
                fig1:
                  externalValue: api/examples/spectrum_fig1.response.json
                cyclic_pursuit:
                  externalValue: api/examples/spectrum_cyclic_pursuit.response.json
        '400': {$ref: '#/components/responses/MalformedJson'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '408': {$ref: '#/components/responses/BodyTimeout'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Invalid'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '503': {$ref: '#/components/responses/Overloaded'}
        '504': {$ref: '#/components/responses/Timeout'}
  /v1/graph/rigidity:
    post:
      operationId: graphRigidity
      summary: Generic and infinitesimal rigidity, rigid components, and the fewest edges that make the graph rigid.
      description: |
        Any dimension from 1 to 12. 1-D (`dim: 1`): rigid means connected
        (`method: connected_components`, exact; the rigid components are the
        connected ones, the redundant edges the cycle-closing ones).
        2-D (`dim: 2`): exact generic answers by the (2,3) pebble game
        (`method: pebble_game`), with redundant edges (each dependent on the
        edges before it, in input order) and rigid components. 3-D and above: exact rank of
        the rigidity matrix over the prime field F_p, p = 2^61 - 1, at seeded
        uniformly random positions (`method: generic_rank_mod_p`, n x dim at most
        15000). An unlucky draw can only lower the rank, with probability at
        most rank/p < 1e-14 by Schwartz-Zippel; the higher rank of two draws
        is reported. From 3-D on, where no counting characterisation exists,
        the rigid components are the maximal sets whose every pair distance
        the framework implies (its rigidity row lies in the row space at the
        same generic point); two of them may share up to dim - 1 nodes (bodies
        on a hinge). They are `null` when n^2 dim (dim n - rank) / 2 exceeds
        10^8 (the work limit of that test).

        With `positions` (n x dim): the numeric rank there (singular values
        above max(m, dn) eps sigma_max), infinitesimal rigidity, and the
        rigidity eigenvalue (the (dn - max_rank + 1)-th smallest eigenvalue
        of R^T R; d(d+1)/2 + 1-th when n > d).

        `suggested_edges`: a minimum set of non-edges that makes the graph
        rigid, chosen greedily by length when positions are given (shortest
        first, optionally only within `max_length`), among `candidate_edges`
        when given. Matroid greedy: minimum in count and in total length.
        When the candidates cannot make it rigid, `augmentation.complete` is
        false and `deficit` says how far the rank stays short.
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/RigidityRequest'}
            examples:
              problem_set:
                summary: The problem set's graph (not rigid; add 14 or 25)
                externalValue: api/examples/rigidity_fig1.request.json
      responses:
        '200':
          description: The analysis.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/RigidityResponse'}
              examples:
                problem_set:
                  externalValue: api/examples/rigidity_fig1.response.json
        '400': {$ref: '#/components/responses/MalformedJson'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '408': {$ref: '#/components/responses/BodyTimeout'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Invalid'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '503': {$ref: '#/components/responses/Overloaded'}
        '504': {$ref: '#/components/responses/Timeout'}
  /v1/control/safe-velocity:
    post:
      operationId: safeVelocity
      summary: Minimally invasive safe velocities (barrier-certificate QP on clarabel).
      description: |
        minimise ||u - nominal||^2 subject to control-barrier rows
        `a^T u <= gamma alpha(h)`, alpha(h) = h (`linear`) or h^3 (`cubic`):
        pairs (h = ||x_ij||^2 - D_s^2), circular obstacles (h = ||x_i - c||^2 -
        (r + D_s/2)^2: agents are discs of radius D_s/2, the Robotarium's rule
        for walls; its point obstacles use a margin of D_s), workspace walls,
        kept edges (h = R^2 - ||x_ij||^2) and the global lambda_2 barrier on
        smooth proximity weights with range R; speeds ||u_i|| <= u_max as a
        second-order cone (`euclidean`) or |u_ik| <= u_max (`box`).
        Rows the speed limit already implies are dropped (pairs found with a
        spatial grid); the optimum is unchanged.

        When the hard problem is infeasible, the response solves a relaxation
        with a penalised slack on every barrier row (`status:
        infeasible_relaxed`) and lists each relaxed row with its slack; the
        speed limit is never relaxed. `controls` is null only when no usable
        solution exists (see `status`). Defaults are the Robotarium's: cubic
        barrier, gamma = 100, D_s = 0.15 m.
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/SafeVelocityRequest'}
            examples:
              head_on:
                summary: Two robots driving at each other, with an obstacle
                externalValue: api/examples/safe_velocity_head_on.request.json
              drones_3d:
                summary: Three drones in a box with a moving obstacle, per-agent radii, keep-outs twice as tall
                externalValue: api/examples/safe_velocity_drones_3d.request.json
              unicycle:
                summary: Robotarium GRITS bots (its certificate's parameters, wheel limits in the QP)
                externalValue: api/examples/safe_velocity_unicycle.request.json
              double_integrator:
                summary: Two double integrators closing, braking-distance rows, a moving obstacle
                externalValue: api/examples/safe_velocity_double_integrator.request.json
              decentralized:
                summary: One QP per agent, per-agent statuses
                externalValue: api/examples/safe_velocity_decentralized.request.json
      responses:
        '200':
          description: The solve (its `status` says how it ended).
          content:
            application/json:
              schema: {$ref: '#/components/schemas/SafeVelocityResponse'}
        '400': {$ref: '#/components/responses/MalformedJson'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '408': {$ref: '#/components/responses/BodyTimeout'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Invalid'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '503': {$ref: '#/components/responses/Overloaded'}
        '504': {$ref: '#/components/responses/Timeout'}
  /v1/control/step:
    post:
      operationId: controlStep
      summary: One control step of any law (stateless; the law's state travels with the call).
      description: |
        The external simulator POSTs its agents' positions every control step
        and applies the returned `controls` for `dt` seconds. `law` is a
        tagged object (`{"kind": "edge_tension", "delta": 1.0}`) or a bare
        kind name meaning that law with its defaults. Laws compose: `sum`
        adds laws (a task law plus obstacle terms), `tangent_cone` projects a
        nominal law near obstacles, `lambda2_barrier` filters a nominal law
        through the safe-velocity QP with the global lambda_2 barrier, and a
        request-level `filter` runs that QP on the result of `law`.

        Stateful laws (`edge_tension`, `hybrid_links`: the link set;
        `lambda2_ascent`: the Yang et al. estimator) return `state`; send it
        back unchanged with the next step. Without a state they start from
        the documented initial state. A state that was edited (its digest no
        longer matches) or does not fit the team is a 422.

        `status` is `ok`, or the status of the solve that produced no control
        (then `controls` is null and `diagnostics.failure` names the law).
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/StepRequest'}
            examples:
              unicycle:
                summary: A goal law driving three GRITS bots through their projection points
                externalValue: api/examples/step_unicycle.request.json
              double_integrator:
                summary: Consensus driving double integrators by velocity tracking
                externalValue: api/examples/step_double_integrator.request.json
              unicycle_filtered:
                summary: GRITS bots with the unicycle barrier certificate in the loop (the request's filter is the model's own)
                externalValue: api/examples/step_unicycle_filtered.request.json
              drones_3d:
                summary: A team in space kept connected by the lambda_2 barrier around a goal law
                externalValue: api/examples/step_drones_3d.request.json
              consensus:
                externalValue: api/examples/step_consensus.request.json
              cyclic_pursuit:
                externalValue: api/examples/step_cyclic_pursuit.request.json
              formation_displacement:
                externalValue: api/examples/step_formation_displacement.request.json
              formation_distance:
                externalValue: api/examples/step_formation_distance.request.json
              goal:
                externalValue: api/examples/step_goal.request.json
              obstacle_repulsion:
                externalValue: api/examples/step_obstacle_repulsion.request.json
              tangent_cone:
                externalValue: api/examples/step_tangent_cone.request.json
              lambda2_barrier:
                externalValue: api/examples/step_lambda2_barrier.request.json
              lambda2_max:
                externalValue: api/examples/step_lambda2_max.request.json
              lambda2_ascent:
                externalValue: api/examples/step_lambda2_ascent.request.json
              edge_tension:
                externalValue: api/examples/step_edge_tension.request.json
              connectivity_potential:
                externalValue: api/examples/step_connectivity_potential.request.json
              hybrid_links:
                externalValue: api/examples/step_hybrid_links.request.json
              composed:
                externalValue: api/examples/step_composed.request.json
      responses:
        '200':
          description: The controls, the graph used, diagnostics, events and the new state.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/StepResponse'}
        '400': {$ref: '#/components/responses/MalformedJson'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '408': {$ref: '#/components/responses/BodyTimeout'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Invalid'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '503': {$ref: '#/components/responses/Overloaded'}
        '504': {$ref: '#/components/responses/Timeout'}
  /v1/control/session:
    get:
      operationId: controlSession
      summary: A control session over one WebSocket (RFC 6455); the same answers as control/step, faster.
      description: |
        Upgrades to a WebSocket whose frames are JSON text, one message each,
        every message with a `type`. The client sends one `open`
        (`SessionOpen`), then a `tick` per control period (`SessionTick`),
        and may end with `close` (`SessionClose`); the server answers
        `opened` (`SessionOpened`), one `controls` per tick
        (`SessionControls`) or an `error` (`SessionError`), and `closed`
        (`SessionClosed`) before it closes the socket.

        Each tick's answer is the answer of `POST /v1/control/step` for the
        open request with the tick's rows (and `obstacles`, `goal` when the
        tick moves them) and the `state` of the previous tick: the server
        keeps the validated scene and the law's state, so a tick carries only
        what changes. `send_state` says when the state comes back (`every`
        tick, `on_close`, `never`); with it, a client resumes on any replica
        by opening there with `state`.

        A bad tick is an `error` with the RFC 9457 problem (its pointers name
        the fields of the step request the tick completes: `/positions/3`,
        `/seq`) and the session goes on; a refused tick does not use up its
        `seq`. Over a full solve budget a tick's error has status 503 and
        `retry_after_ms`. Ticks are answered in order, one at a time.

        Close codes: 1000 after the client's `close`; 1001 when the server
        shuts down (after the drain, and after `closed`); 1003 for a binary
        frame; 1007 for text that is not a message (not JSON, no known
        `type`); 1008 for a tick before `open`, a second `open`, or the idle
        timeout; 1009 for a message over the size limit. The close reason
        says why. The limits are in `GET /version` (`max_sessions`,
        `session_idle_ms`, `session_max_message_bytes`, `tick_timeout_ms`,
        `session_send_timeout_ms`).

        An example exchange is in `api/examples/session_exchange.json`.
      responses:
        '101':
          description: Switching protocols; the session's messages follow.
        '400':
          description: Not a WebSocket upgrade request (a header it needs is missing or wrong).
          content:
            application/problem+json:
              schema: {$ref: '#/components/schemas/Problem'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '426':
          description: The connection cannot be upgraded (HTTP/2 without extended CONNECT, or a proxy that strips the upgrade).
          content:
            application/problem+json:
              schema: {$ref: '#/components/schemas/Problem'}
        '503':
          description: The server holds its maximum of sessions, or is shutting down; retry after `Retry-After` seconds.
          headers:
            Retry-After:
              schema: {type: integer, minimum: 0}
          content:
            application/problem+json:
              schema: {$ref: '#/components/schemas/Problem'}
  /v1/simulate:
    post:
      operationId: simulate
      summary: Run a scenario on the server (RK4 or Dormand-Prince) and return its trajectory and metrics.
      description: |
        Each control period of `dt` seconds starts with the law's discrete
        update (hybrid link events) and holds it while positions and the
        estimator flow. Unicycles and double integrators take the law's step
        at the period's start, their mapping and (with `filter`) their own
        filter, and move exactly under the inputs held over the period (an
        arc of constant (v, omega); a parabola of constant a); obstacles move
        along their velocities. `trajectory.positions` is samples x n x d
        (unicycles: their centres; every `sample_every`-th period plus the
        last; default about 200 samples); `trajectory.headings` holds a
        unicycle team's headings and `trajectory.velocities` a double
        integrator team's velocities at the same samples.
        With `Accept: text/event-stream` the answer streams `progress`
        events, then a `result` (this SimulateResponse) or `problem` event,
        as `POST /v1/compare` describes.
        The metrics watch the disk graph of the scenario's communication
        radius (1 m without one): link breaks and disconnection on unit
        weights, lambda_2 on the smooth weights. A run stops at 90 % of the
        request's time budget and comes back with `truncated: true` and
        `ending: out_of_time`; a solver that gives no control ends it with
        `ending: solver_failed` and names the law and status.
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/SimulateRequest'}
            examples:
              split:
                summary: The split stress scenario under the lambda_2 barrier, with a plot
                externalValue: api/examples/simulate_split.request.json
              unicycle_swap:
                summary: Eight GRITS bots crossing to their antipodes under the unicycle barrier certificate
                externalValue: api/examples/simulate_unicycle_swap.request.json
              drones_3d:
                summary: A 3-D formation between spheres, kept connected
                externalValue: api/examples/simulate_drones_3d.request.json
              double_integrator_braking:
                summary: Double integrators braking before a moving obstacle
                externalValue: api/examples/simulate_double_integrator_braking.request.json
      responses:
        '200':
          description: The run (its `ending` says how it stopped).
          content:
            application/json:
              schema: {$ref: '#/components/schemas/SimulateResponse'}
        '400': {$ref: '#/components/responses/MalformedJson'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '408': {$ref: '#/components/responses/BodyTimeout'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Invalid'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '503': {$ref: '#/components/responses/Overloaded'}
        '504': {$ref: '#/components/responses/Timeout'}
  /v1/compare:
    post:
      operationId: compare
      summary: Run one scenario under several laws; a table of metrics and SVG plots.
      description: |
        `laws` are law objects or bare kind names. A bare name of a law that
        takes a nominal task law (tangent_cone, lambda2_barrier,
        lambda2_ascent, connectivity_potential, hybrid_links) gets the
        scenario's own law as its nominal, so connectivity laws are compared
        on the scenario's task; the scenario's `filter`, if any, wraps every
        law. `table` has one row per law in the given order (repeated kinds
        are numbered `kind#2`). With `plot`, `plots` holds three SVG
        documents: trajectories side by side, lambda_2(t) of every law on one
        axis, and the minimum pairwise distance over time. The time budget
        is shared by the runs; later runs may come back truncated.

        **Progress.** With `Accept: text/event-stream` the answer is a stream
        of server-sent events: `progress` events while the runs go (at most
        one every 100 ms; data `{"run", "runs", "period", "periods"}`, the
        run counted from 0, every run `periods` long), then one `result`
        event whose data is this CompareResponse, or one `problem` event
        whose data is an RFC 9457 document (a failure after the first
        period, such as a 504). A request refused before its first period
        (400, 413, 415, 422, 503) gets its usual status and problem document.
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/CompareRequest'}
            examples:
              families:
                summary: The three connectivity families on the split stress scenario
                externalValue: api/examples/compare_families.request.json
      responses:
        '200':
          description: The comparison.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/CompareResponse'}
        '400': {$ref: '#/components/responses/MalformedJson'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '408': {$ref: '#/components/responses/BodyTimeout'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Invalid'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '503': {$ref: '#/components/responses/Overloaded'}
        '504': {$ref: '#/components/responses/Timeout'}
  /v1/optimize/edge-weights:
    post:
      operationId: edgeWeights
      summary: Edge weights maximising lambda_2 under a budget (SDP on clarabel).
      description: |
        maximise t subject to Q^T (L(w) - t I) Q PSD, 1^T w = budget (or
        c^T w <= budget with `costs`), 0 <= w <= max_weight. Q is a banded basis
        of the complement of 1 along a reverse Cuthill-McKee order, so the PSD
        block is banded (`bandwidth`) and clarabel's chordal decomposition
        applies. `lambda2_check` is lambda_2 of L(w) from the spectral module;
        it agrees with `lambda2` to the solver tolerance. Interior point up to
        300 nodes. Above, `dual_embedding` (the default) descends the smoothed
        dual over low-rank embeddings Y (n x 24) and returns a certified
        bracket `[lower_bound, upper_bound]` of the optimum: `lower_bound` is
        lambda_2 of the returned weights, `upper_bound` is max over feasible w
        of sum_e w_e ||y_i - y_j||^2 at a centred unit-norm Y, which no
        weighting exceeds. It stops at a relative gap of 1e-3.
        `supergradient` (projected supergradient ascent, the same bracket) is
        kept as a baseline.
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/EdgeWeightsRequest'}
            examples:
              k5:
                summary: K5 with unit budget (optimum 0.5, all weights 0.1)
                externalValue: api/examples/edge_weights_k5.request.json
      responses:
        '200':
          description: The solve.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/EdgeWeightsResponse'}
        '400': {$ref: '#/components/responses/MalformedJson'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '408': {$ref: '#/components/responses/BodyTimeout'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Invalid'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '503': {$ref: '#/components/responses/Overloaded'}
        '504': {$ref: '#/components/responses/Timeout'}
  /v1/optimize/add-edges:
    post:
      operationId: addEdges
      summary: Choose k candidate edges to add so lambda_2 grows most (Ghosh & Boyd 2006).
      description: |
        Returns the better of two choices, the SDP relaxation's top-k rounding
        and the Fiedler-vector greedy (each step adds the candidate with the
        largest (v_i - v_j)^2), with both reported, and the relaxation value
        `upper_bound`, which no choice of k candidates exceeds; `gap` is
        `upper_bound - lambda2_after`. Added edges have weight 1. At most 300 nodes.
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/AddEdgesRequest'}
            examples:
              path:
                summary: Close a path of 6 robots with one of the chords
                externalValue: api/examples/add_edges_path.request.json
      responses:
        '200':
          description: The choice, its lambda_2, and the bound.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/AddEdgesResponse'}
        '400': {$ref: '#/components/responses/MalformedJson'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '408': {$ref: '#/components/responses/BodyTimeout'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Invalid'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '503': {$ref: '#/components/responses/Overloaded'}
        '504': {$ref: '#/components/responses/Timeout'}
  /healthz:
    get:
      operationId: healthz
      summary: Liveness.
      responses:
        '200':
          description: The process is alive.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Status'}
  /readyz:
    get:
      operationId: readyz
      summary: Readiness; 503 once shutdown has begun.
      responses:
        '200':
          description: Ready to take requests.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Status'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /version:
    get:
      operationId: version
      summary: Name, version and the limits in force.
      responses:
        '200':
          description: Version and limits.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Version'}
  /metrics:
    get:
      operationId: metrics
      summary: Prometheus metrics (text exposition format).
      responses:
        '200':
          description: Metrics.
          content:
            text/plain:
              schema: {type: string}
  /openapi.yaml:
    get:
      operationId: openapi
      summary: This document.
      responses:
        '200':
          description: The OpenAPI document.
          content:
            application/yaml:
              schema: {description: 'This document, as YAML (text; any YAML value when parsed).'}
  /v1/scenarios:
    get:
      operationId: listScenarios
      summary: The scenarios shipped with the service (examples/scenarios), by key.
      responses:
        '200':
          description: Every shipped scenario.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/ScenarioList'}
  /v1/scenarios/{key}:
    get:
      operationId: getScenario
      summary: One shipped scenario document, ready to send to simulate or compare.
      description: |
        `key` is looked up among the scenarios compiled into the binary; it is
        never opened as a path, so `..%2Fetc%2Fpasswd` is an unknown name (404).
      parameters:
        - name: key
          in: path
          required: true
          schema:
            type: string
            enum: [formation_obstacles, stress_split, stress_corridor, cyclic_pursuit_square, cyclic_pursuit_random, cyclic_pursuit_added_edge, unicycle_swap, drones_3d, double_integrator_braking]
      responses:
        '200':
          description: The scenario.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Scenario'}
        '404': {$ref: '#/components/responses/NotFound'}
  /v1/laws:
    get:
      operationId: listLaws
      summary: Every control law with all its parameters at their defaults.
      responses:
        '200':
          description: The laws, in a stable order.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/LawList'}
  /:
    get:
      operationId: root
      summary: Redirects to the dashboard.
      responses:
        '307':
          description: To /ui.
          headers:
            Location:
              schema: {type: string, const: /ui}
  /ui:
    get:
      operationId: dashboard
      summary: The dashboard (HTML; no external resources, strict Content-Security-Policy).
      description: |
        Deep links: `/ui?scenario=KEY&laws=a,b,c` opens the compare view and
        runs it (optional `law_params`: a JSON array of law objects;
        `scenario_json`: a pasted scenario instead of a key);
        `/ui?view=graph&graph=<URL-encoded JSON {n, edges, positions?, directed?}>`
        opens the graph view on that graph.
      responses:
        '200':
          description: The page.
          content:
            text/html:
              schema: {type: string}
  /ui/{file}:
    get:
      operationId: dashboardAsset
      summary: One of the dashboard's scripts or its style sheet (a fixed set compiled into the binary).
      parameters:
        - name: file
          in: path
          required: true
          schema:
            type: string
            enum: [index.html, app.css, main.js, api.js, dom.js, chart.js, compare.js, playback.js, live.js, table.js, graph.js]
      responses:
        '200':
          description: The file.
          content:
            text/javascript:
              schema: {type: string}
            text/css:
              schema: {type: string}
            text/html:
              schema: {type: string}
        '404': {$ref: '#/components/responses/NotFound'}
components:
  securitySchemes:
    bearer:
      type: http
      scheme: bearer
      description: >-
        With tokens configured (CONNCTL_TOKENS, CONNCTL_TOKENS_FILE), every
        request but /healthz, /readyz and /metrics carries
        `Authorization: Bearer <token>`; without tokens the server is open
        (and refuses to bind beyond loopback unless started with --insecure).
        A token in the query string is refused even when it is right,
        however it is spelt (percent-encoded names, `;` separators). The
        dashboard's static files (/, /ui, /ui/*) and /openapi.yaml are open.
        A loopback server answers only the Host names localhost, 127.0.0.1,
        ::1, its bind address and those given with --allowed-host
        (CONNCTL_ALLOWED_HOSTS); any other Host gets a 421 problem, so a web
        page cannot reach it through DNS rebinding.
  responses:
    Unauthorized:
      description: No bearer token (or one in the URL) while the server has tokens.
      headers:
        WWW-Authenticate: {schema: {type: string}}
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    Forbidden:
      description: The bearer token is none of the server's tokens.
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    MalformedJson:
      description: The body is not JSON.
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    TooLarge:
      description: The body exceeds the size limit.
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    BodyTimeout:
      description: The body did not arrive within the body timeout (slow client).
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    UnsupportedMediaType:
      description: The Content-Type is not application/json.
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    Invalid:
      description: JSON of the wrong shape or with invalid values; `errors` names each field.
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    NotFound:
      description: No resource by that name; `detail` lists the names there are.
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    Overloaded:
      description: The solve budget is full (or the server is shutting down); retry after `Retry-After` seconds.
      headers:
        Retry-After:
          schema: {type: integer, minimum: 0}
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    Timeout:
      description: >-
        The computation exceeded the request's time budget outside a solver that could answer
        what it had (see SolveStatus for `max_time` answers), and was stopped; the worker is free
        again within the grace of 250 ms plus at most one uninterruptible step (`max_step_ms`).
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
  schemas:
    Problem:
      type: object
      description: RFC 9457 problem details.
      required: [type, title, status, detail]
      properties:
        type: {type: string, description: 'A URI reference: /problems/validation, /problems/not-found, ...'}
        title: {type: string}
        status: {type: integer, minimum: 400, maximum: 599}
        detail: {type: string}
        errors:
          type: array
          items:
            type: object
            required: [pointer, detail]
            properties:
              pointer: {type: string, description: RFC 6901 JSON pointer into the request body.}
              detail: {type: string}
            additionalProperties: false
      additionalProperties: false
    Status:
      type: object
      required: [status]
      properties:
        status: {type: string}
      additionalProperties: false
    Version:
      type: object
      required: [name, version, limits]
      properties:
        name: {type: string}
        version: {type: string}
        limits:
          type: object
          required: [max_nodes, max_edges, dense_max_nodes, matrix_max_nodes, rigidity_dense_max_nodes, max_agents, max_fleet_agents, sdp_max_nodes, max_sim_steps, max_body_bytes,
                     max_body_in_flight_bytes, max_connections, solve_workers, max_pending, request_timeout_ms, body_timeout_ms, drain_delay_ms, drain_timeout_ms,
                     max_request_memory_bytes, memory_budget_bytes, max_step_ms, max_sessions, session_idle_ms, session_max_message_bytes,
                     tick_timeout_ms, session_send_timeout_ms]
          properties:
            max_nodes: {type: integer, minimum: 1}
            max_edges: {type: integer, minimum: 0}
            dense_max_nodes: {type: integer, minimum: 1}
            matrix_max_nodes: {type: integer, minimum: 1}
            rigidity_dense_max_nodes: {type: integer, minimum: 1}
            max_agents: {type: integer, minimum: 1}
            max_fleet_agents: {type: integer, minimum: 1, description: Most agents in one decentralized safe-velocity request (its work is linear in the team).}
            sdp_max_nodes: {type: integer, minimum: 1}
            max_sim_steps: {type: integer, minimum: 1, description: Most control periods (horizon / dt) in one simulated run.}
            max_body_bytes: {type: integer, minimum: 1}
            max_body_in_flight_bytes: {type: integer, minimum: 1, description: Request body bytes all requests may hold at once while they are read and parsed; past it a request gets a 503.}
            max_connections: {type: integer, minimum: 1, description: Open connections at once; further ones wait in the listen backlog.}
            solve_workers: {type: integer, minimum: 1}
            max_pending: {type: integer, minimum: 1}
            request_timeout_ms: {type: integer, minimum: 0}
            body_timeout_ms: {type: integer, minimum: 0}
            drain_delay_ms: {type: integer, minimum: 0, description: After SIGTERM, how long /readyz answers 503 before the listener closes.}
            drain_timeout_ms: {type: integer, minimum: 0, description: After SIGTERM, how long in-flight requests may finish before the process exits anyway.}
            max_request_memory_bytes: {type: integer, minimum: 0, description: "Estimated peak memory of one request's work; a request above it is a 422 naming the field to change."}
            memory_budget_bytes: {type: integer, minimum: 0, description: Estimated memory of all admitted requests together; a request that does not fit waits, then gets a 503.}
            max_step_ms: {type: integer, minimum: 0, description: Estimated length of the longest step that cannot poll its deadline (one factorisation, one dense eigensolve); above it a request is a 422.}
            max_sessions: {type: integer, minimum: 0, description: Control sessions open at once; past it an upgrade is a 503.}
            session_idle_ms: {type: integer, minimum: 0, description: How long a session may stay silent before it is closed with 1008.}
            session_max_message_bytes: {type: integer, minimum: 1, description: Largest message a session reads; a larger one closes it with 1009.}
            tick_timeout_ms: {type: integer, minimum: 0, description: Time budget of one tick, passed into the solvers.}
            session_send_timeout_ms: {type: integer, minimum: 0, description: How long an answer may wait for a client to read it before the session is dropped.}
          additionalProperties: false
      additionalProperties: false
    Node:
      type: integer
      minimum: 0
      description: 0-based node index, below `n`.
    Edge:
      type: array
      items: {$ref: '#/components/schemas/Node'}
      minItems: 2
      maxItems: 2
      description: '[i, j]; for directed graphs, i pursues j.'
    Weight:
      type: number
      exclusiveMinimum: 0
      maximum: 1.0e+12
    Point:
      type: array
      items: {type: number, minimum: -1.0e+9, maximum: 1.0e+9}
      minItems: 1
      maxItems: 3
    Proximity:
      type: object
      description: |
        Disk graph: i and j are linked when ||p_i - p_j|| <= radius. `weight`:
        `constant` (1) or `smooth`: a(d) = exp((R^2 - d^2)^2 / sigma) - 1,
        sigma = R^4 / ln 2, so a(0) = 1, a(R) = 0, C^1 at R.
      required: [positions, radius]
      properties:
        positions:
          type: array
          minItems: 1
          items: {$ref: '#/components/schemas/Point'}
          description: n x d, all rows the same length d in 1..3.
        radius: {type: number, exclusiveMinimum: 0, maximum: 1.0e+9}
        weight: {type: [string, 'null'], enum: [constant, smooth, null], default: constant}
      additionalProperties: false
    LaplacianRequest:
      type: object
      description: 'A graph: `n` and `edges` (optional `weights`, `directed`), or `proximity`.'
      properties:
        n: {type: [integer, 'null'], minimum: 1, description: Node count.}
        edges:
          type: [array, 'null']
          items: {$ref: '#/components/schemas/Edge'}
          description: No self loops or duplicates ([i, j] and [j, i] are the same undirected edge).
        weights:
          type: [array, 'null']
          items: {$ref: '#/components/schemas/Weight'}
          description: Parallel to `edges`; default all 1.
        directed: {type: [boolean, 'null'], default: false}
        proximity: {oneOf: [{$ref: '#/components/schemas/Proximity'}, {type: 'null'}]}
        normalization:
          type: [string, 'null']
          enum: [combinatorial, symmetric, random_walk, null]
          default: combinatorial
          description: 'Which Laplacian: `combinatorial` L = D - A; `symmetric` D^-1/2 L D^-1/2 (undirected only, spectrum in [0, 2]); `random_walk` D^-1 L (out-degrees for digraphs). A node of degree 0 has a zero row in both scaled ones (NetworkX''s convention).'
      additionalProperties: false
    SpectrumRequest:
      type: object
      description: 'The graph (as in LaplacianRequest) plus spectrum options.'
      properties:
        n: {type: [integer, 'null'], minimum: 1}
        edges:
          type: [array, 'null']
          items: {$ref: '#/components/schemas/Edge'}
        weights:
          type: [array, 'null']
          items: {$ref: '#/components/schemas/Weight'}
        directed: {type: [boolean, 'null'], default: false}
        proximity: {oneOf: [{$ref: '#/components/schemas/Proximity'}, {type: 'null'}]}
        eigenvectors: {type: [boolean, 'null'], default: false, description: Return eigenvectors (dense method only).}
        method: {type: [string, 'null'], enum: [dense, sparse, auto, null], default: auto}
        gradient: {type: [boolean, 'null'], default: false, description: 'Return d lambda_2 / d w (and d lambda_2 / d x for proximity graphs); undirected only.'}
        normalization:
          type: [string, 'null']
          enum: [combinatorial, symmetric, random_walk, null]
          default: combinatorial
          description: 'Which Laplacian: `combinatorial` L = D - A; `symmetric` D^-1/2 L D^-1/2 (undirected only, spectrum in [0, 2]); `random_walk` D^-1 L (out-degrees for digraphs). A node of degree 0 has a zero row in both scaled ones (NetworkX''s convention). Normalized spectra are dense, without gradients; the Fiedler fields then belong to the chosen matrix (for random_walk, its right eigenvector D^-1/2 u, unit length).'
      additionalProperties: false
    Matrix:
      type: array
      items:
        type: array
        items: {type: number}
    LaplacianResponse:
      type: object
      required: [n, directed, edges, weights, incidence, adjacency, degree, normalization, laplacian]
      properties:
        n: {type: integer, minimum: 1}
        directed: {type: boolean}
        edges:
          type: array
          items: {$ref: '#/components/schemas/Edge'}
          description: Edge order of the incidence rows.
        weights:
          type: array
          items: {type: number}
        incidence: {$ref: '#/components/schemas/Matrix'}
        adjacency: {$ref: '#/components/schemas/Matrix'}
        degree:
          type: array
          items: {type: number}
          description: Weighted degrees (out-degrees when directed).
        normalization: {type: string, enum: [combinatorial, symmetric, random_walk]}
        laplacian: {$ref: '#/components/schemas/Matrix', description: The Laplacian `normalization` names.}
      additionalProperties: false
    Lambda2Gradient:
      type: object
      required: [weights, positions, simple]
      properties:
        weights:
          type: array
          items: {type: number}
          description: d lambda_2 / d w_ij = (v_i - v_j)^2 per edge; a supergradient when lambda_2 is not simple.
        positions:
          oneOf:
            - {$ref: '#/components/schemas/Matrix'}
            - {type: 'null'}
          description: d lambda_2 / d x (n x d) for proximity graphs, else null.
        simple: {type: boolean, description: 'True when lambda_2 is simple (and the graph connected), so these are gradients.'}
      additionalProperties: false
    SpectrumResponse:
      type: object
      required: [status, n, directed, method, normalization, complete, eigenvalues, eigenvalues_imag, zero_tolerance,
                 zero_multiplicity, components, component_labels, connected, algebraic_connectivity,
                 fiedler_vector, lambda2_multiplicity, fiedler_residual, iterations, convergence_rate,
                 balanced, rooted_out_branching, roots]
      properties:
        status:
          type: string
          enum: [solved, numerical_error]
          description: '`numerical_error`: the eigensolver failed; spectral fields are empty or null, combinatorial ones stand.'
        status_detail: {type: string}
        n: {type: integer, minimum: 1}
        directed: {type: boolean}
        method: {type: string, enum: [dense, sparse, auto]}
        normalization: {type: string, enum: [combinatorial, symmetric, random_walk], description: Which Laplacian the spectrum is of.}
        complete: {type: boolean, description: False when only the smallest eigenvalues were computed (sparse).}
        eigenvalues:
          type: array
          items: {type: number}
          description: Real parts, ascending (ties by imaginary part). Sparse method, [0, lambda_2].
        eigenvalues_imag:
          type: array
          items: {type: number}
        eigenvectors:
          $ref: '#/components/schemas/Matrix'
          description: n x n, column k pairs with eigenvalue k (real parts).
        eigenvectors_imag:
          $ref: '#/components/schemas/Matrix'
          description: Imaginary parts (directed graphs).
        zero_tolerance: {type: number, minimum: 0}
        zero_multiplicity: {type: ['integer', 'null'], minimum: 0}
        components: {type: integer, minimum: 1, description: 'Connected (weak) components, from the edge list.'}
        component_labels:
          type: array
          items: {type: integer, minimum: 0}
        connected: {type: boolean}
        algebraic_connectivity: {type: ['number', 'null'], description: 'lambda_2 (undirected, n >= 2).'}
        fiedler_vector:
          type: ['array', 'null']
          items: {type: number}
        lambda2_multiplicity: {type: ['integer', 'null'], minimum: 1}
        fiedler_residual: {type: ['number', 'null'], minimum: 0, description: '||L v - lambda_2 v||.'}
        iterations: {type: integer, minimum: 0, description: Lanczos steps (sparse); 0 for dense.}
        convergence_rate: {type: ['number', 'null'], description: Smallest real part over the nonzero eigenvalues.}
        balanced: {type: ['boolean', 'null'], description: 'Directed only: 1^T L = 0.'}
        rooted_out_branching: {type: ['boolean', 'null'], description: 'Directed only: consensus is reached.'}
        roots:
          type: ['array', 'null']
          items: {type: integer, minimum: 0}
          description: Directed only, the agents whose state reaches everyone.
        edges:
          type: array
          items: {$ref: '#/components/schemas/Edge'}
          description: Proximity requests only, the edges built.
        weights:
          type: array
          items: {type: number}
        gradient: {$ref: '#/components/schemas/Lambda2Gradient'}
      additionalProperties: false
    RigidityRequest:
      type: object
      required: [n]
      properties:
        n: {type: integer, minimum: 1}
        edges:
          type: [array, 'null']
          items: {$ref: '#/components/schemas/Edge'}
        dim: {type: [integer, 'null'], minimum: 1, maximum: 12, default: 2, description: 'Dimension. 1: rigid means connected (exact). 2: the pebble game (exact). 3 and above: the generic rank over F_p at random positions (exact with probability 1 - 1e-15; rigid components by implied distances, null past their work limit).'}
        positions:
          type: [array, 'null']
          items: {$ref: '#/components/schemas/Point'}
          description: n x dim; endpoints of an edge must not coincide. At most 1000 nodes.
        candidate_edges:
          type: [array, 'null']
          items: {$ref: '#/components/schemas/Edge'}
          description: Only these pairs may be suggested (default every non-edge; required above 2000 nodes unless positions and max_length are given).
        max_length: {type: [number, 'null'], exclusiveMinimum: 0, maximum: 1.0e+9, description: 'Only pairs at most this far apart (needs positions).'}
      additionalProperties: false
    RigidityResponse:
      type: object
      required: [n, dim, rank, max_rank, rigid, infinitesimally_rigid, positions_rank, minimally_rigid, independent,
                 redundant_edges, rigid_components, rigidity_eigenvalue, suggested_edges, augmentation, method]
      properties:
        n: {type: integer, minimum: 1}
        dim: {type: integer, minimum: 1, maximum: 12}
        rank: {type: integer, minimum: 0, description: Generic rank of the rigidity matrix.}
        max_rank: {type: integer, minimum: 0, description: 'dn - d(d+1)/2, or n(n-1)/2 when n <= d + 1.'}
        rigid: {type: boolean, description: Generically rigid.}
        infinitesimally_rigid: {type: ['boolean', 'null'], description: At the given positions; null without.}
        positions_rank: {type: ['integer', 'null'], minimum: 0}
        minimally_rigid: {type: boolean}
        independent: {type: boolean}
        redundant_edges:
          type: array
          items: {$ref: '#/components/schemas/Edge'}
        rigid_components:
          type: ['array', 'null']
          items:
            type: array
            items: {type: integer, minimum: 0}
          description: >-
            Maximal rigid vertex sets (a vertex in no rigid pair is one by itself), sorted. In 1-D the
            connected components; in 2-D from the pebble game, each edge in exactly one. From 3-D on no
            counting characterisation exists: a pair's distance is implied when every generic
            infinitesimal motion (the kernel of the rigidity matrix over F_p at random positions) keeps
            it, and the components are the maximal sets of pairwise implied vertices, exact but for a
            chance below (rank + 1) / (2^61 - 1) per pair; two may share up to dim - 1 vertices (bodies
            on a hinge). Null from 3-D on when n^2 dim (dim n - rank) / 2 exceeds 10^8.
        rigidity_eigenvalue: {type: ['number', 'null'], minimum: 0}
        suggested_edges:
          type: array
          items: {$ref: '#/components/schemas/Edge'}
        augmentation:
          type: object
          required: [complete, rank_after, deficit, candidates_considered, skipped]
          properties:
            complete: {type: boolean}
            rank_after: {type: integer, minimum: 0}
            deficit: {type: integer, minimum: 0}
            candidates_considered: {type: integer, minimum: 0}
            skipped:
              type: ['string', 'null']
              description: Why no augmentation was searched (a non-rigid graph above 2000 nodes without `candidate_edges`, or `positions` with `max_length`, has too many non-edges to rank); null when it was. Every other answer stands.
          additionalProperties: false
        method: {type: string, enum: [connected_components, pebble_game, generic_rank_mod_p]}
      additionalProperties: false
    SolverSettings:
      type: object
      description: clarabel settings; absent fields keep the defaults.
      properties:
        eps_abs: {type: [number, 'null'], exclusiveMinimum: 0, exclusiveMaximum: 1, default: 1.0e-8, description: Absolute duality-gap tolerance.}
        eps_rel: {type: [number, 'null'], exclusiveMinimum: 0, exclusiveMaximum: 1, default: 1.0e-8, description: Relative gap and feasibility tolerance.}
        max_iter: {type: [integer, 'null'], minimum: 1, default: 200}
        time_limit_ms: {type: [integer, 'null'], minimum: 0, description: Also capped by the request's time budget.}
      additionalProperties: false
    Vec2Out:
      type: array
      description: A planar vector in a response (any finite value).
      items: {type: number}
      minItems: 2
      maxItems: 2
    Vec2:
      type: array
      items: {type: number, minimum: -1.0e+9, maximum: 1.0e+9}
      minItems: 2
      maxItems: 2
    SolveStatus:
      type: string
      enum: [solved, solved_inaccurate, infeasible_relaxed, infeasible, max_iterations, max_time, numerical_error]
      description: >-
        How a solve ended. `max_time` means the request's time budget ran out inside the solver,
        which then answered what it had: the safe-velocity QP its last iterate only when it is usable
        (else `controls` is null); edge weights always a feasible weighting (at least the uniform one
        projected onto the budget) with `lower_bound` its certified lambda_2 and `upper_bound` the best
        bound proven so far (null when none). When the budget runs out outside a solver the answer is
        a 504; simulations stop early and answer the periods done, with `truncated: true`.
    Goal:
      description: |
        One point for the team, or one per agent (agent i's goal is the i-th
        point). With per-agent goals the goal law's `all`, `leader` and
        `reach` modes pull each agent to its own goal, `centroid` pulls the
        centroid to the goals' centroid, and a scenario's `time_to_goal` is
        when every agent is within `goal_tolerance` of its own goal.
      oneOf:
        - {$ref: '#/components/schemas/Vec'}
        - {type: array, minItems: 1, items: {$ref: '#/components/schemas/Vec'}}
    Vec:
      type: array
      description: A point or vector of the team's dimension d (2 or 3), set by the first state row.
      items: {type: number, minimum: -1.0e+9, maximum: 1.0e+9}
      minItems: 2
      maxItems: 3
    VecOut:
      type: array
      description: A vector in a response, d or the model's input width entries.
      items: {type: number}
      minItems: 2
      maxItems: 3
    RobotModel:
      description: |
        The robot model (docs/dynamics.md); absent is `single_integrator`.
        - `single_integrator`: `positions` (n x d) in, velocities out.
        - `unicycle` (planar): `poses` [x, y, theta] in, [v, omega] out. The
          filter acts on the projection points p = (x, y) + l e(theta)
          (u = v e + l omega e_perp) with every radius grown by l, plus
          actuator rows |v| <= v_max, |omega| <= omega_max and, with `wheel`,
          |v| + (L/2)|omega| <= r max_speed (the Robotarium's GRITS bot: r =
          0.016 m, L = 0.11 m, max_speed = 12.5 rad/s). Never relaxed.
        - `double_integrator`: `positions` and `velocities` (n x d) in,
          accelerations out, ||a_i|| <= a_max,i (never relaxed). `barrier`:
          `braking` (default) or `ecbf`; see DoubleIntegratorModel.
      oneOf:
        - {$ref: '#/components/schemas/SingleIntegratorModel'}
        - {$ref: '#/components/schemas/UnicycleModel'}
        - {$ref: '#/components/schemas/DoubleIntegratorModel'}
    SingleIntegratorModel:
      type: object
      required: [kind]
      properties:
        kind: {const: single_integrator}
      additionalProperties: false
    Wheel:
      type: object
      description: 'A differential drive: wheel radius r (m), base length L (m), wheel speed limit (rad/s).'
      required: [radius, base_length, max_speed]
      properties:
        radius: {type: number, exclusiveMinimum: 0, maximum: 1.0e+9}
        base_length: {type: number, exclusiveMinimum: 0, maximum: 1.0e+9}
        max_speed: {type: number, exclusiveMinimum: 0, maximum: 1.0e+9}
      additionalProperties: false
    UnicycleModel:
      type: object
      required: [kind]
      properties:
        kind: {const: unicycle}
        projection_distance: {type: [number, 'null'], exclusiveMinimum: 0, maximum: 1.0e+9, default: 0.05}
        v_max: {type: [number, 'null'], exclusiveMinimum: 0, maximum: 1.0e+9}
        omega_max: {type: [number, 'null'], exclusiveMinimum: 0, maximum: 1.0e+9}
        wheel: {oneOf: [{$ref: '#/components/schemas/Wheel'}, {type: 'null'}]}
      additionalProperties: false
    AccelerationBound:
      oneOf:
        - {type: number, exclusiveMinimum: 0, maximum: 1.0e+9}
        - {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0, maximum: 1.0e+9}}
    DoubleIntegratorModel:
      type: object
      description: |
        Accelerations a_i bounded by ||a_i|| <= a_max,i (never relaxed).
        A velocity law (control/step, scenarios) drives it through the
        tracking layer a = k_v (u - v) (`velocity_gain` k_v), scaled into the
        bounds; `safe-velocity` takes accelerations as its nominal and
        refuses `velocity_gain`. The second-order filter: `barrier`
        `braking` (h = sqrt(2 A gap) + closing rate, Wang, Ames & Egerstedt
        2017) or `ecbf` (h'' + (p1 + p2) h' + p1 p2 h >= 0, `poles`
        [p1, p2], default [2, 2]), with gain `gamma` (default 5; on
        safe-velocity the request's `gamma` may give it instead, not both)
        and alpha linear; `v_max` is kept by the row
        2 v . a <= 10 (v_max^2 - ||v||^2) (relaxable).
      required: [kind, a_max]
      properties:
        kind: {const: double_integrator}
        a_max: {$ref: '#/components/schemas/AccelerationBound'}
        velocity_gain: {type: [number, 'null'], exclusiveMinimum: 0, maximum: 1.0e+9, default: 2}
        v_max: {type: [number, 'null'], exclusiveMinimum: 0, maximum: 1.0e+9}
        barrier: {type: [string, 'null'], enum: [braking, ecbf, null], default: braking}
        poles:
          type: [array, 'null']
          items: {type: number, exclusiveMinimum: 0, maximum: 1.0e+9}
          minItems: 2
          maxItems: 2
        gamma: {type: [number, 'null'], exclusiveMinimum: 0, maximum: 1.0e+9, default: 5}
      additionalProperties: false
    SafeVelocityRequest:
      type: object
      required: [nominal]
      description: |
        One dimension per request: d is the width of `positions` (2 or 3);
        every per-agent vector, obstacle and workspace corner has d entries
        (unicycles: planar). Give `positions` for integrators, `poses` for
        unicycles, and `velocities` as well for double integrators.
      properties:
        model: {oneOf: [{$ref: '#/components/schemas/RobotModel'}, {type: 'null'}]}
        positions: {type: [array, 'null'], minItems: 1, items: {$ref: '#/components/schemas/Vec'}, description: n x d (m).}
        poses:
          type: [array, 'null']
          minItems: 1
          description: 'Unicycles: n x [x, y, theta] (m, rad; theta counter-clockwise from +x, any real).'
          items: {type: array, items: {type: number, minimum: -1.0e+9, maximum: 1.0e+9}, minItems: 3, maxItems: 3}
        velocities: {type: [array, 'null'], items: {$ref: '#/components/schemas/Vec'}, description: 'Double integrators: n x d (m/s).'}
        nominal: {type: array, items: {$ref: '#/components/schemas/Vec'}, description: 'n desired inputs in the model''s input space: velocities (n x d), [v, omega] (n x 2) or accelerations (n x d).'}
        safety_distance: {type: [number, 'null'], exclusiveMinimum: 0, maximum: 1.0e+9, default: 0.15, description: 'Centre-to-centre D_s (m); absent with `radii`.'}
        radii:
          type: [array, 'null']
          items: {type: number, exclusiveMinimum: 0, maximum: 1.0e+9}
          description: 'Heterogeneous teams: agent i is a disc (ball) of radius r_i; pairs keep r_i + r_j apart, obstacles rho + r_i, walls r_i. Not with safety_distance.'
        gamma: {type: [number, 'null'], exclusiveMinimum: 0, maximum: 1.0e+9, description: 'Barrier gain; default 100 (5 for double integrators).'}
        barrier: {type: [string, 'null'], enum: [linear, cubic, null], description: 'alpha(h); default cubic (linear for double integrators).'}
        obstacles:
          type: [array, 'null']
          items:
            type: object
            required: [center, radius]
            properties:
              center: {$ref: '#/components/schemas/Vec'}
              radius: {type: number, minimum: 0, maximum: 1.0e+9, description: 0 for a point obstacle.}
              velocity:
                oneOf: [{$ref: '#/components/schemas/Vec'}, {type: 'null'}]
                description: 'Constant velocity w (m/s); the row loses -2 (p_i - c) . w (static when absent).'
            additionalProperties: false
        u_max: {type: number, exclusiveMinimum: 0, maximum: 1.0e+9, description: 'Single integrators: speed limit (m/s); absent leaves speeds free.'}
        speed_norm: {type: string, enum: [euclidean, box], default: euclidean}
        speed_polygon:
          type: [array, 'null']
          minItems: 3
          maxItems: 64
          items: {type: array, items: {type: number}, minItems: 3, maxItems: 3}
          description: >-
            Single integrators in the plane: rows [a_x, a_y, b], each a_x u_x + a_y u_y <= b
            for every agent, never relaxed and exact in the answer (besides u_max when both
            are given). Every b must be positive (standing still is allowed) and the normals
            must bound the polygon. Rows it cannot bind are pruned at its farthest vertex.
            The Robotarium's octagon: (cos k pi/4, sin k pi/4, m cos(pi/8)), k = 0..7.
        workspace: {oneOf: [{$ref: '#/components/schemas/Workspace'}, {type: 'null'}]}
        wall_gain_factor: {type: [number, 'null'], exclusiveMinimum: 0, maximum: 1.0e+9, default: 1, description: 'f: wall rows use f gamma (0.4 reproduces the Robotarium).'}
        vertical_scale: {type: [number, 'null'], minimum: 1, maximum: 1.0e+9, default: 1, description: 'c_z: in 3-D the pair keep-out is an ellipsoid c_z times taller (S = diag(1, 1, 1/c_z^2)).'}
        keep_edges: {type: array, items: {$ref: '#/components/schemas/Edge'}, description: Links that must stay within `range`.}
        range: {type: number, exclusiveMinimum: 0, maximum: 1.0e+9, description: Communication range R (m).}
        min_lambda2: {type: number, minimum: 0, maximum: 1.0e+9, description: Keep lambda_2 of the smooth proximity graph above this.}
        mode:
          type: [string, 'null']
          enum: [centralized, decentralized, null]
          default: centralized
          description: |
            `decentralized`: one small QP per agent over its own inputs, in
            parallel. Each row touching several agents is split so the parts
            add up to it: pairs and kept edges in halves (braking pairs by
            braking authority a_max,i / (a_max,i + a_max,j)), the lambda_2 row
            in n equal shares; obstacle, wall and actuator rows stay whole.
            Kept: if every agent applies its own answer, every row holds, so
            the safe set stays invariant. Given up: optimality (a fixed split
            ignores who could yield), joint feasibility (an agent that cannot
            take its share is relaxed and says so in `statuses`), and any
            cover for agents that do not run the filter (send them as moving
            obstacles). The lambda_2 row still needs the team's positions.
        settings: {$ref: '#/components/schemas/SolverSettings'}
      additionalProperties: false
    Constraint:
      type: object
      required: [kind, agents]
      properties:
        kind: {type: string, enum: [pair, obstacle, workspace, keep_edge, lambda2, speed, actuator]}
        agents: {type: array, items: {type: integer, minimum: 0}}
        obstacle: {type: integer, minimum: 0}
        wall: {type: string, enum: [x_min, x_max, y_min, y_max, z_min, z_max]}
        limit: {type: string, enum: [linear_speed, angular_speed, wheel, acceleration]}
      additionalProperties: false
    SafeVelocityResponse:
      type: object
      required: [status, model, dim, controls, objective, iterations, method, solve_time_us, active_constraints, slacks, pairs_considered, lambda2, mode, statuses]
      properties:
        status: {$ref: '#/components/schemas/SolveStatus'}
        model: {type: string, enum: [single_integrator, unicycle, double_integrator]}
        dim: {type: integer, enum: [2, 3]}
        controls:
          type: ['array', 'null']
          description: 'The filtered inputs in the model''s input space: velocities, [v, omega] (within every actuator limit exactly) or accelerations.'
          items: {$ref: '#/components/schemas/VecOut'}
        objective: {type: ['number', 'null'], minimum: 0, description: '||x - nominal||^2 (unicycles: (v - v^)^2 + l^2 (omega - omega^)^2).'}
        iterations: {type: integer, minimum: 0, description: 'Interior-point iterations (clarabel), or rows the active set added and removed.'}
        method:
          type: string
          enum: [clarabel, active_set, enumeration, mixed]
          description: >-
            Which method answered: a program with linear rows only (no
            euclidean speed limit) goes to the exact dual active set with at
            most 64 variables, or 160 when the request's `state.filter` names
            the last answer's rows; clarabel answers the others, every infeasible
            program (its slack relaxation) and any the active set stops on
            (work cap); a decentralized agent's small program is solved by
            enumeration when it can be; `mixed` when a decentralized team's
            parts differ.
        solve_time_us: {type: integer, minimum: 0}
        active_constraints: {type: array, items: {$ref: '#/components/schemas/Constraint'}}
        slacks:
          type: array
          description: Relaxed rows (status infeasible_relaxed) and by how much.
          items:
            type: object
            required: [kind, agents, slack]
            properties:
              kind: {type: string, enum: [pair, obstacle, workspace, keep_edge, lambda2, speed]}
              agents: {type: array, items: {type: integer, minimum: 0}}
              obstacle: {type: integer, minimum: 0}
              wall: {type: string, enum: [x_min, x_max, y_min, y_max, z_min, z_max]}
              slack: {type: number, minimum: 0}
            additionalProperties: false
        pairs_considered: {type: integer, minimum: 0, description: Pair rows after pruning.}
        lambda2: {type: ['number', 'null'], description: lambda_2 of the smooth proximity graph (with min_lambda2).}
        mode: {type: string, enum: [centralized, decentralized]}
        statuses:
          type: ['array', 'null']
          description: 'Decentralized: each agent''s status; `status` is the worst.'
          items: {$ref: '#/components/schemas/SolveStatus'}
      additionalProperties: false
    PositiveNumber: {type: number, exclusiveMinimum: 0, maximum: 1.0e+9}
    NonNegativeNumber: {type: number, minimum: 0, maximum: 1.0e+9, description: A gain; 0 switches the term off.}
    LawSpec:
      description: A law object, or a bare kind name (that law with its defaults).
      oneOf:
        - type: string
          enum: [consensus, cyclic_pursuit, formation_displacement, formation_distance, goal, obstacle_repulsion, tangent_cone, lambda2_barrier, lambda2_max, lambda2_ascent, edge_tension, connectivity_potential, hybrid_links]
        - {$ref: '#/components/schemas/Law'}
    Law:
      description: One law, tagged by `kind`; every parameter is optional (defaults shown).
      oneOf:
        - {$ref: '#/components/schemas/ConsensusLaw'}
        - {$ref: '#/components/schemas/GoalLaw'}
        - {$ref: '#/components/schemas/ObstacleRepulsionLaw'}
        - {$ref: '#/components/schemas/TangentConeLaw'}
        - {$ref: '#/components/schemas/Lambda2BarrierLaw'}
        - {$ref: '#/components/schemas/Lambda2MaxLaw'}
        - {$ref: '#/components/schemas/Lambda2AscentLaw'}
        - {$ref: '#/components/schemas/EdgeTensionLaw'}
        - {$ref: '#/components/schemas/ConnectivityPotentialLaw'}
        - {$ref: '#/components/schemas/HybridLinksLaw'}
        - {$ref: '#/components/schemas/SumLaw'}
      discriminator:
        propertyName: kind
        # Every kind by name: without the mapping, OpenAPI 3.1 generators
        # take the schema names (`GoalLaw`) as the tag values.
        mapping:
          consensus: '#/components/schemas/ConsensusLaw'
          cyclic_pursuit: '#/components/schemas/ConsensusLaw'
          formation_displacement: '#/components/schemas/ConsensusLaw'
          formation_distance: '#/components/schemas/ConsensusLaw'
          goal: '#/components/schemas/GoalLaw'
          obstacle_repulsion: '#/components/schemas/ObstacleRepulsionLaw'
          tangent_cone: '#/components/schemas/TangentConeLaw'
          lambda2_barrier: '#/components/schemas/Lambda2BarrierLaw'
          lambda2_max: '#/components/schemas/Lambda2MaxLaw'
          lambda2_ascent: '#/components/schemas/Lambda2AscentLaw'
          edge_tension: '#/components/schemas/EdgeTensionLaw'
          connectivity_potential: '#/components/schemas/ConnectivityPotentialLaw'
          hybrid_links: '#/components/schemas/HybridLinksLaw'
          sum: '#/components/schemas/SumLaw'
    ConsensusLaw:
      type: object
      description: |
        `consensus`: u = -k (L kron I) x on `graph` (directed edge [i, j]: i uses j).
        `cyclic_pursuit`: the same on the directed cycle 0 -> 1 -> ... -> n-1 -> 0 (u_i = k (x_{i+1} - x_i)).
        `formation_displacement`: u_i = -k sum_j ((x_i - x_j) - (f_i - f_j)) with `formation` f.
        `formation_distance`: u_i = -k sum_j (||x_ij||^2 - ||f_i - f_j||^2) x_ij; warns, with
        `suggested_edges`, when the graph is not rigid.
      required: [kind]
      properties:
        kind: {type: string, enum: [consensus, cyclic_pursuit, formation_displacement, formation_distance]}
        gain: {anyOf: [{$ref: '#/components/schemas/NonNegativeNumber'}, {type: 'null'}], default: 1, description: 'k (1/s; 1/(s m^2) for formation_distance).'}
      additionalProperties: false
    GoalLaw:
      type: object
      description: 'u_i += k (g - x_i) for all agents (`all`), the `leader` only, the centroid (`centroid`: k (g - xbar)), or `reach`: k (||x_i - g||^2 - d*^2)(g - x_i) with d* = `distance`. Needs `goal`.'
      required: [kind]
      properties:
        kind: {const: goal}
        gain: {anyOf: [{$ref: '#/components/schemas/NonNegativeNumber'}, {type: 'null'}], default: 1}
        mode: {type: [string, 'null'], enum: [all, leader, centroid, reach, null], default: all}
        leader: {type: [integer, 'null'], minimum: 0, default: 0}
        distance: {oneOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}]}
      additionalProperties: false
    ObstacleRepulsionLaw:
      type: object
      description: 'u_i += k (x_i - q)/||x_i - q|| (`inverse`) or /||x_i - q||^2 (`inverse_square`) within `influence` (m) of each obstacle boundary.'
      required: [kind]
      properties:
        kind: {const: obstacle_repulsion}
        gain: {anyOf: [{$ref: '#/components/schemas/NonNegativeNumber'}, {type: 'null'}], default: 1}
        influence: {anyOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}], default: 0.5}
        falloff: {type: [string, 'null'], enum: [inverse, inverse_square, null], default: inverse}
      additionalProperties: false
    TangentConeLaw:
      type: object
      description: 'Projects `nominal` onto the tangent cone {v . n >= 0} within `band` (m) of each obstacle boundary (n the outward normal).'
      required: [kind]
      properties:
        kind: {const: tangent_cone}
        nominal: {anyOf: [{$ref: '#/components/schemas/LawSpec'}, {type: 'null'}], description: 'Default: the all-agents goal.'}
        band: {anyOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}], default: 0.2}
      additionalProperties: false
    Filter:
      type: object
      description: Safe-velocity QP parameters (see /v1/control/safe-velocity); `u_max` and `obstacles` come from the request.
      properties:
        safety_distance: {anyOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}], default: 0.15}
        gamma: {anyOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}], default: 100}
        barrier: {type: [string, 'null'], enum: [linear, cubic, null], default: cubic}
        speed_norm: {type: [string, 'null'], enum: [euclidean, box, null], default: euclidean}
        workspace: {oneOf: [{$ref: '#/components/schemas/Workspace'}, {type: 'null'}]}
        min_lambda2: {type: [number, 'null'], minimum: 0, maximum: 1.0e+9, description: lambda_2 barrier threshold on the smooth proximity graph.}
        range: {anyOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}], description: 'R (m); default the graph''s communication_radius.'}
        keep_graph_edges: {type: [boolean, 'null'], default: false, description: Keep every graph edge within the range (edge-keeping barriers).}
        wall_gain_factor: {type: [number, 'null'], exclusiveMinimum: 0, maximum: 1.0e+9, default: 1, description: 'f: wall rows use f gamma (0.4 reproduces the Robotarium).'}
        radii: {type: [array, 'null'], items: {type: number, exclusiveMinimum: 0, maximum: 1.0e+9}, description: 'One radius per agent (m): pair (i, j) keeps r_i + r_j apart; replaces safety_distance / 2.'}
        mode: {type: [string, 'null'], enum: [centralized, decentralized, null], default: centralized, description: 'One QP for the team, or one per agent with its share of each pair row.'}
        deadlock: {oneOf: [{$ref: '#/components/schemas/Deadlock'}, {type: 'null'}]}
        settings: {oneOf: [{$ref: '#/components/schemas/SolverSettings'}, {type: 'null'}]}
      additionalProperties: false
    Deadlock:
      type: object
      description: 'A deadlock-resolution rule on the filter''s nominal, off by default. `keep_right`: each agent with a neighbour ahead within `reach` times their safety distance gains a sideways term to its right (clockwise about the vertical) of up to `gain` times its nominal speed, weighted by closeness and by how head-on the neighbour is; the barrier rows are unchanged. Breaks symmetric standoffs at the price of longer paths; no guarantee.'
      required: [rule]
      properties:
        rule: {type: string, enum: [keep_right]}
        gain: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 0.5, description: 'kappa: the largest sideways term as a fraction of the nominal speed.'}
        reach: {type: number, minimum: 1, maximum: 1000, default: 3, description: 'Neighbours within reach times the pair''s safety distance count.'}
      additionalProperties: false
    Lambda2BarrierLaw:
      type: object
      description: 'The centralized lambda_2 barrier (Capelli & Sabattini 2020): `nominal` filtered by the safe-velocity QP. Defaults here: min_lambda2 0.05, linear barrier, gamma 5, nominal the all-agents goal.'
      required: [kind]
      properties:
        kind: {const: lambda2_barrier}
        nominal: {oneOf: [{$ref: '#/components/schemas/LawSpec'}, {type: 'null'}]}
        safety_distance: {anyOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}], default: 0.15}
        gamma: {anyOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}], default: 5}
        barrier: {type: [string, 'null'], enum: [linear, cubic, null], default: linear}
        speed_norm: {type: [string, 'null'], enum: [euclidean, box, null], default: euclidean}
        workspace: {oneOf: [{$ref: '#/components/schemas/Workspace'}, {type: 'null'}]}
        min_lambda2: {type: [number, 'null'], minimum: 0, maximum: 1.0e+9, default: 0.05}
        range: {oneOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}]}
        keep_graph_edges: {type: [boolean, 'null'], default: false}
        wall_gain_factor: {type: [number, 'null'], exclusiveMinimum: 0, maximum: 1.0e+9, default: 1, description: 'f: wall rows use f gamma.'}
        radii: {type: [array, 'null'], items: {type: number, exclusiveMinimum: 0, maximum: 1.0e+9}}
        mode: {type: [string, 'null'], enum: [centralized, decentralized, null], default: centralized}
        deadlock: {oneOf: [{$ref: '#/components/schemas/Deadlock'}, {type: 'null'}]}
        settings: {oneOf: [{$ref: '#/components/schemas/SolverSettings'}, {type: 'null'}]}
      additionalProperties: false
    Lambda2MaxLaw:
      type: object
      description: 'Kim & Mesbahi (2006): each step solves an SDP for the displacement dx maximising lambda_2 of the linearized smooth proximity Laplacian, with ||dx_i|| <= trust_region and a conservative linearized minimum separation; u = dx / tau.'
      required: [kind]
      properties:
        kind: {const: lambda2_max}
        range: {oneOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}]}
        trust_region: {anyOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}], default: 0.05}
        min_separation: {anyOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}], default: 0.15}
        tau: {anyOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}], default: 0.5}
        settings: {oneOf: [{$ref: '#/components/schemas/SolverSettings'}, {type: 'null'}]}
      additionalProperties: false
    Lambda2AscentLaw:
      type: object
      description: 'Distributed supergradient ascent of lambda_2 on the Yang et al. (2010) estimate: u_i = u_nom,i + k csch^2(lambda2_hat_i - epsilon) d lambda_2/d x_i with Gaussian weights exp(-d^2/(2 sigma^2)) within range. The estimator (gains k1..ki, 1/s) advances over `dt` each call.'
      required: [kind]
      properties:
        kind: {const: lambda2_ascent}
        range: {oneOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}]}
        sigma: {anyOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}], description: 'Default range / 3.'}
        epsilon: {type: [number, 'null'], minimum: 0, maximum: 1.0e+9, default: 0.1}
        gain: {anyOf: [{$ref: '#/components/schemas/NonNegativeNumber'}, {type: 'null'}], default: 0.1}
        k1: {anyOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}], default: 10}
        k2: {anyOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}], default: 1}
        k3: {anyOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}], default: 20}
        gamma: {anyOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}], default: 25}
        kp: {anyOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}], default: 50}
        ki: {anyOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}], default: 200}
        nominal: {oneOf: [{$ref: '#/components/schemas/LawSpec'}, {type: 'null'}]}
      additionalProperties: false
    EdgeTensionLaw:
      type: object
      description: 'Ji & Egerstedt (2007): links join at ||x_ij|| <= delta - epsilon and are kept; u_i = -k sum (2 delta - ||x_ij||)/(delta - ||x_ij||)^2 x_ij. With `formation: true`, on x_ij - d_ij with delta_ij = delta - ||d_ij||.'
      required: [kind]
      properties:
        kind: {const: edge_tension}
        delta: {anyOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}], default: 1}
        epsilon: {anyOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}], default: 0.1}
        gain: {anyOf: [{$ref: '#/components/schemas/NonNegativeNumber'}, {type: 'null'}], default: 1}
        formation: {type: [boolean, 'null'], default: false}
      additionalProperties: false
    ConnectivityPotentialLaw:
      type: object
      description: 'Zavlanos & Pappas (2007): u = u_nom - k grad phi with phi = 1/det(P^T L P) (`determinant`) or 1/lambda_2, L on smooth proximity weights with range R.'
      required: [kind]
      properties:
        kind: {const: connectivity_potential}
        variant: {type: [string, 'null'], enum: [determinant, lambda2, null], default: determinant}
        gain: {anyOf: [{$ref: '#/components/schemas/NonNegativeNumber'}, {type: 'null'}], default: 0.1}
        range: {oneOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}]}
        nominal: {oneOf: [{$ref: '#/components/schemas/LawSpec'}, {type: 'null'}]}
      additionalProperties: false
    HybridLinksLaw:
      type: object
      description: 'Zavlanos & Pappas (2008): links are added within add_radius (default 0.8 range) and deleted only when the graph stays connected, one granted deletion per step (longest first); kept links are held by potentials that blow up at range.'
      required: [kind]
      properties:
        kind: {const: hybrid_links}
        range: {oneOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}]}
        add_radius: {oneOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}]}
        gain: {anyOf: [{$ref: '#/components/schemas/NonNegativeNumber'}, {type: 'null'}], default: 1}
        nominal: {oneOf: [{$ref: '#/components/schemas/LawSpec'}, {type: 'null'}]}
      additionalProperties: false
    SumLaw:
      type: object
      description: The sum of several laws' controls.
      required: [kind, terms]
      properties:
        kind: {const: sum}
        terms: {type: array, minItems: 1, items: {$ref: '#/components/schemas/LawSpec'}}
      additionalProperties: false
    SumLawDefaults:
      type: object
      description: '`sum` at its defaults in `GET /v1/laws`: its terms have none, so they show empty (fill them in to send it).'
      required: [kind, terms]
      properties:
        kind: {const: sum}
        terms: {type: array, maxItems: 0, items: {$ref: '#/components/schemas/LawSpec'}}
      additionalProperties: false
    GraphRule:
      type: object
      description: 'Explicit `edges` (optional `weights`, `directed`), or the disk graph of `communication_radius` (m). Absent: the complete graph.'
      properties:
        edges: {type: [array, 'null'], items: {$ref: '#/components/schemas/Edge'}}
        weights: {type: [array, 'null'], items: {$ref: '#/components/schemas/Weight'}}
        directed: {type: [boolean, 'null'], default: false}
        communication_radius: {oneOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}]}
      additionalProperties: false
    StepObstacle:
      type: object
      description: A disc (a ball in 3-D), optionally moving at a constant velocity; `center` and `velocity` have the team's dimension.
      required: [center, radius]
      properties:
        center: {$ref: '#/components/schemas/Vec'}
        radius: {type: number, minimum: 0, maximum: 1.0e+9, description: 0 for a point obstacle.}
        velocity: {oneOf: [{$ref: '#/components/schemas/Vec'}, {type: 'null'}], description: 'm/s; absent is static. Scenarios move the obstacle along it.'}
      additionalProperties: false
    ObstacleOut:
      type: object
      required: [center, radius, velocity]
      properties:
        center: {$ref: '#/components/schemas/VecOut'}
        radius: {type: number, minimum: 0}
        velocity: {$ref: '#/components/schemas/VecOut'}
      additionalProperties: false
    LawState:
      type: object
      description: Opaque to clients; send it back exactly as received.
      required: [digest]
      properties:
        links: {type: [array, 'null'], items: {$ref: '#/components/schemas/Edge'}}
        estimator:
          type: [object, 'null']
          required: [y, z1, w1, z2, w2]
          properties:
            y: {type: array, items: {type: number}}
            z1: {type: array, items: {type: number}}
            w1: {type: array, items: {type: number}}
            z2: {type: array, items: {type: number}}
            w2: {type: array, items: {type: number}}
          additionalProperties: false
        filter:
          type: [array, 'null']
          description: >-
            The filter's rows active at the last answer (`pair:0:1`,
            `obstacle:3:0`, `workspace:2:5`, `keep_edge:0:4`, `lambda2`,
            `speed:7`, `actuator:1:wheel`, `#k` for the k-th row of a label):
            the next step's warm start. It changes the work of the solve,
            never its answer.
          items: {type: string, pattern: '^[a-z_0-9]+(:[a-z_0-9]+)*(#[0-9]+)?$'}
        digest: {type: string, pattern: '^[0-9a-f]{16}$'}
      additionalProperties: false
    StepRequest:
      type: object
      required: [law]
      description: |
        The team's dimension d (2 or 3) is the width of `positions`; `goal`,
        `formation`, obstacles and the filter's workspace have it too (else
        422). Every law holds in R^3 (each is built from differences of
        positions: consensus, pursuit, formations, goals, repulsion, the
        tangent cone, the connectivity potentials, tension, hybrid links,
        the lambda_2 barrier, ascent and Kim & Mesbahi's SDP with d
        variables per agent); cyclic pursuit in space is pursuit of the next
        agent, not a planar rotation.
        Every law computes velocities for points; `model` maps them to the
        robots' inputs (docs/dynamics.md §1). `unicycle` (planar): send `poses`
        [x, y, theta]; the law runs at the projection points
        p = (x, y) + l e(theta) and its velocities leave as v = e . u,
        omega = e_perp . u / l, scaled into the actuator limits.
        `double_integrator`: send `positions` and `velocities`; the law runs at
        the positions and a = k_v (u - v) (`velocity_gain` k_v, default 2 1/s)
        leaves, scaled into ||a_i|| <= a_max,i. The response's `velocities`
        are the law's output before the mapping. A mapping alone certifies
        nothing: with `filter`, a single-integrator team's velocities pass the
        safe-velocity QP, and a unicycle or double-integrator team's inputs
        pass the model's own filter (the rows of /v1/control/safe-velocity
        with the same `model`, reported in `diagnostics.qp`).
      properties:
        model:
          oneOf:
            - {$ref: '#/components/schemas/RobotModel'}
            - {type: 'null'}
        positions: {type: [array, 'null'], minItems: 1, items: {$ref: '#/components/schemas/Vec'}, description: 'n x d (m); unicycles send poses instead.'}
        poses:
          type: [array, 'null']
          minItems: 1
          description: 'Unicycles: n x [x, y, theta] (m, rad).'
          items: {type: array, items: {type: number, minimum: -1.0e+9, maximum: 1.0e+9}, minItems: 3, maxItems: 3}
        velocities: {type: [array, 'null'], items: {$ref: '#/components/schemas/Vec'}, description: 'Double integrators: n x d (m/s).'}
        law: {$ref: '#/components/schemas/LawSpec'}
        goal: {oneOf: [{$ref: '#/components/schemas/Goal'}, {type: 'null'}]}
        formation: {type: [array, 'null'], items: {$ref: '#/components/schemas/Vec'}, description: 'Target shape, one point per agent.'}
        obstacles: {type: [array, 'null'], items: {$ref: '#/components/schemas/StepObstacle'}}
        graph: {oneOf: [{$ref: '#/components/schemas/GraphRule'}, {type: 'null'}]}
        u_max: {anyOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}], description: Speed limit (m/s) every law's output is scaled into.}
        filter: {oneOf: [{$ref: '#/components/schemas/Filter'}, {type: 'null'}]}
        state: {oneOf: [{$ref: '#/components/schemas/LawState'}, {type: 'null'}]}
        dt: {type: [number, 'null'], exclusiveMinimum: 0, maximum: 1.0e+6, default: 0.05, description: Time until the next step (s); the estimator advances by it.}
      additionalProperties: false
    StepEvent:
      type: object
      required: [type, edge]
      properties:
        type: {type: string, enum: [added, deleted, denied, lost]}
        edge: {$ref: '#/components/schemas/Edge'}
        reason: {type: string}
      additionalProperties: false
    StepResponse:
      type: object
      required: [status, controls, model, mapping, velocities, edges, directed, lambda2, diagnostics, events, state]
      properties:
        status: {type: string, description: '`ok`, or the failed solve''s status.'}
        controls: {type: ['array', 'null'], items: {$ref: '#/components/schemas/VecOut'}, description: 'The model''s inputs: velocities (n x d), [v, omega] or accelerations (n x d).'}
        model: {type: string, enum: [single_integrator, unicycle, double_integrator]}
        mapping: {$ref: '#/components/schemas/StepMapping'}
        velocities: {type: ['array', 'null'], items: {$ref: '#/components/schemas/VecOut'}, description: 'The law''s velocities before the mapping (other models than single integrators).'}
        edges: {type: array, items: {$ref: '#/components/schemas/Edge'}, description: The graph the law used.}
        directed: {type: boolean}
        lambda2: {type: ['number', 'null'], description: lambda_2 of `edges` with unit weights (null when directed).}
        diagnostics: {$ref: '#/components/schemas/StepDiagnostics'}
        events: {type: array, items: {$ref: '#/components/schemas/StepEvent'}}
        state: {$ref: '#/components/schemas/LawState'}
      additionalProperties: false
    SessionOpen:
      type: object
      description: 'The first message of a session: the scene, once.'
      required: [type, request]
      properties:
        type: {const: open}
        request:
          allOf: [{$ref: '#/components/schemas/StepRequest'}]
          description: 'A control/step request whose rows (`positions`, or `poses`, `velocities`) are the team at open: they fix its size and dimension, and each tick replaces them. Its own `state` must be absent (the state to resume from goes beside it).'
        state:
          allOf: [{$ref: '#/components/schemas/LawState'}]
          description: The state to resume from, as an earlier answer (from any replica) returned it.
        send_state: {type: string, enum: [every, on_close, never], default: every, description: 'When the state comes back: with every tick''s controls, once in `closed`, or never.'}
      additionalProperties: false
    SessionTick:
      type: object
      description: One control period's rows.
      required: [type, seq]
      properties:
        type: {const: tick}
        seq: {type: integer, minimum: 0, description: 'The client''s number for the tick; each must exceed the last one answered.'}
        positions: {type: array, items: {$ref: '#/components/schemas/Vec'}}
        poses: {type: array, items: {$ref: '#/components/schemas/Vec'}, description: 'Unicycles: [x, y, theta].'}
        velocities: {type: array, items: {$ref: '#/components/schemas/Vec'}, description: Double integrators.}
        obstacles: {type: array, items: {$ref: '#/components/schemas/StepObstacle'}, description: 'The obstacles now, when they move (replace the open request''s).'}
        goal: {description: 'The goal now, when it moves (as the step request''s `goal`).'}
      additionalProperties: false
    SessionClose:
      type: object
      required: [type]
      properties:
        type: {const: close}
      additionalProperties: false
    SessionOpened:
      type: object
      required: [type, session, n, dim, model]
      properties:
        type: {const: opened}
        session: {type: string, description: The session's id (for logs).}
        n: {type: integer, minimum: 1}
        dim: {type: integer, enum: [2, 3]}
        model: {type: string, enum: [single_integrator, unicycle, double_integrator]}
      additionalProperties: false
    SessionControls:
      type: object
      description: 'One tick''s answer: the fields of `StepResponse` (`state` only when `send_state` asks for it), its `seq`, and the server''s time for it.'
      required: [type, seq, server_us, status, controls, model, mapping, velocities, edges, directed, lambda2, diagnostics, events]
      properties:
        type: {const: controls}
        seq: {type: integer, minimum: 0}
        server_us: {type: integer, minimum: 0, description: Microseconds from the tick's arrival to its answer.}
        status: {type: string}
        controls: {type: ['array', 'null'], items: {$ref: '#/components/schemas/VecOut'}}
        model: {type: string, enum: [single_integrator, unicycle, double_integrator]}
        mapping: {$ref: '#/components/schemas/StepMapping'}
        velocities: {type: ['array', 'null'], items: {$ref: '#/components/schemas/VecOut'}}
        edges: {type: array, items: {$ref: '#/components/schemas/Edge'}}
        directed: {type: boolean}
        lambda2: {type: ['number', 'null']}
        diagnostics: {$ref: '#/components/schemas/StepDiagnostics'}
        events: {type: array, items: {$ref: '#/components/schemas/StepEvent'}}
        state: {$ref: '#/components/schemas/LawState'}
      additionalProperties: false
    SessionError:
      type: object
      description: A message the session could not answer; the session goes on.
      required: [type, problem]
      properties:
        type: {const: error}
        seq: {type: integer, minimum: 0, description: The tick's seq, when it could be read.}
        problem: {$ref: '#/components/schemas/Problem'}
        retry_after_ms: {type: integer, minimum: 0, description: With status 503 (a full solve budget), when to send the tick again.}
      additionalProperties: false
    SessionClosed:
      type: object
      description: The last message before the server closes the socket.
      required: [type, ticks]
      properties:
        type: {const: closed}
        ticks: {type: integer, minimum: 0, description: Ticks answered with controls.}
        state: {$ref: '#/components/schemas/LawState'}
      additionalProperties: false
    StepMapping:
      description: How the law's velocities became the model's inputs (null for single integrators).
      type: ['object', 'null']
      required: [kind]
      properties:
        kind: {type: string, enum: [near_identity, velocity_tracking]}
        projection_distance: {type: number}
        velocity_gain: {type: number}
      additionalProperties: false
    StepDiagnostics:
      description: The step's report, one section per law or filter that ran.
      type: object
      required: [qp, sdp, estimator, potential, projected, saturated, warnings, suggested_edges, failure]
      properties:
        qp: {oneOf: [{type: 'null'}, {$ref: '#/components/schemas/SafeVelocityResponse'}]}
        sdp:
          type: ['object', 'null']
          required: [status, iterations, solve_time_us, lambda2_linearized, method, subspace_order]
          properties:
            status: {$ref: '#/components/schemas/SolveStatus'}
            iterations: {type: integer, minimum: 0, description: 'Interior-point iterations, summed over the subspace rounds.'}
            solve_time_us: {type: integer, minimum: 0}
            lambda2_linearized: {type: ['number', 'null'], description: 'lambda_2 of the linearised Laplacian at the step, from an eigendecomposition of it.'}
            method:
              type: string
              enum: [subspace, interior_point]
              description: >-
                Which program answered. `subspace`: the SDP's block restricted to a few
                eigenvectors (a relaxation), solved in rounds until the relaxation's bound and
                the true lambda_2 at its step agree to the solver tolerance, so the step solves
                the full SDP. `interior_point`: the full SDP, when the rounds did not close
                the gap.
            subspace_order: {type: ['integer', 'null'], minimum: 1, description: 'Eigenvectors in the subspace at the end (method subspace).'}
          additionalProperties: false
        estimator:
          type: ['object', 'null']
          required: [lambda2_estimates, lambda2_true, max_error]
          properties:
            lambda2_estimates: {type: array, items: {type: number}}
            lambda2_true: {type: ['number', 'null']}
            max_error: {type: ['number', 'null']}
          additionalProperties: false
        potential: {type: ['number', 'null']}
        projected: {type: integer, minimum: 0}
        saturated: {type: integer, minimum: 0}
        warnings: {type: array, items: {type: string}}
        suggested_edges: {type: array, items: {$ref: '#/components/schemas/Edge'}}
        failure:
          type: ['object', 'null']
          required: [law, status]
          properties:
            law: {type: string}
            status: {type: string}
          additionalProperties: false
      additionalProperties: false
    Initial:
      description: Initial positions, explicit or generated; their width (2 or 3) is the team's dimension. Generated unicycle starts face +x; double integrators start at rest unless `velocities` are given.
      oneOf:
        - type: object
          required: [kind]
          description: '`positions` (n x d), or `poses` [x, y, theta] for unicycles; double integrators may add `velocities`.'
          properties:
            kind: {const: explicit}
            positions: {type: [array, 'null'], minItems: 1, items: {$ref: '#/components/schemas/Vec'}}
            poses:
              type: [array, 'null']
              minItems: 1
              items: {type: array, items: {type: number, minimum: -1.0e+9, maximum: 1.0e+9}, minItems: 3, maxItems: 3}
            velocities: {type: [array, 'null'], items: {$ref: '#/components/schemas/Vec'}}
          additionalProperties: false
        - type: object
          description: n points uniform in the box, seeded (ChaCha8), at least min_separation apart.
          required: [kind, n, min, max]
          properties:
            kind: {const: random}
            n: {type: integer, minimum: 1}
            min: {$ref: '#/components/schemas/Vec'}
            max: {$ref: '#/components/schemas/Vec'}
            seed: {type: [integer, 'null'], minimum: 0, default: 0}
            min_separation: {type: [number, 'null'], minimum: 0, maximum: 1.0e+9, default: 0}
          additionalProperties: false
        - type: object
          description: Four agents on the corners of a square, counter-clockwise from the lower left, level with its centre.
          required: [kind, side]
          properties:
            kind: {const: square}
            center: {anyOf: [{$ref: '#/components/schemas/Vec'}, {type: 'null'}], default: [0, 0]}
            side: {$ref: '#/components/schemas/PositiveNumber'}
          additionalProperties: false
        - type: object
          description: n agents evenly spaced from start to end.
          required: [kind, n, start, end]
          properties:
            kind: {const: line}
            n: {type: integer, minimum: 1}
            start: {$ref: '#/components/schemas/Vec'}
            end: {$ref: '#/components/schemas/Vec'}
          additionalProperties: false
    Scenario:
      type: object
      description: A team, its world and a law; the files in examples/scenarios/ follow this schema.
      required: [initial, horizon]
      properties:
        name: {type: [string, 'null']}
        description: {type: [string, 'null']}
        initial: {$ref: '#/components/schemas/Initial'}
        model:
          description: 'The robot model (default single integrator). Unicycles and double integrators move exactly under inputs held over each period; with `filter`, the model''s own filter runs on its inputs.'
          oneOf:
            - {$ref: '#/components/schemas/RobotModel'}
            - {type: 'null'}
        goal: {oneOf: [{$ref: '#/components/schemas/Goal'}, {type: 'null'}]}
        formation: {type: [array, 'null'], items: {$ref: '#/components/schemas/Vec'}}
        obstacles: {type: [array, 'null'], items: {$ref: '#/components/schemas/StepObstacle'}}
        graph: {oneOf: [{$ref: '#/components/schemas/GraphRule'}, {type: 'null'}]}
        u_max: {oneOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}]}
        law: {anyOf: [{$ref: '#/components/schemas/LawSpec'}, {type: 'null'}], description: 'Default: consensus.'}
        filter: {oneOf: [{$ref: '#/components/schemas/Filter'}, {type: 'null'}]}
        horizon: {allOf: [{$ref: '#/components/schemas/PositiveNumber'}], description: Simulated time (s).}
        dt: {anyOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}], default: 0.05, description: Control period (s).}
        integrator: {type: [string, 'null'], enum: [rk4, dormand_prince, null], default: rk4}
        substeps: {type: [integer, 'null'], minimum: 1, maximum: 1000, default: 1, description: RK4 steps per period (more are added when the estimator needs them).}
        safety_distance: {anyOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}], default: 0.1, description: Centre distance counted as a collision (m).}
        goal_tolerance: {anyOf: [{$ref: '#/components/schemas/PositiveNumber'}, {type: 'null'}], default: 0.05, description: Centroid distance counted as at the goal (m).}
      additionalProperties: false
    SimulateRequest:
      type: object
      required: [scenario]
      properties:
        scenario: {$ref: '#/components/schemas/Scenario'}
        law: {anyOf: [{$ref: '#/components/schemas/LawSpec'}, {type: 'null'}], description: Overrides the scenario's law.}
        sample_every: {type: [integer, 'null'], minimum: 1}
        plot: {type: [boolean, 'null'], default: false}
      additionalProperties: false
    Metrics:
      type: object
      required: [lambda2_min, lambda2_final, link_breaks, time_disconnected, min_pairwise_distance, min_obstacle_clearance, collisions, invasiveness, control_effort, time_to_goal, formation_error, solver_time_us_p50, solver_time_us_p95, solver_time_us_max, infeasible_rate, estimator_error, periods]
      properties:
        lambda2_min: {type: ['number', 'null'], description: Smallest lambda_2 of the smooth-weight communication graph.}
        lambda2_final: {type: ['number', 'null']}
        link_breaks: {type: integer, minimum: 0, description: Communication links lost from one period to the next.}
        time_disconnected: {type: number, minimum: 0, description: Seconds with a disconnected communication graph.}
        min_pairwise_distance: {type: ['number', 'null'], minimum: 0}
        min_obstacle_clearance: {type: ['number', 'null'], description: Smallest distance to an obstacle boundary (negative inside).}
        collisions: {type: integer, minimum: 0, description: Entries of pairs into the safety distance and of agents into obstacles.}
        invasiveness: {type: ['number', 'null'], minimum: 0, description: 'Integral of sum_i ||u_i - u_nom,i|| dt against the nominal task law (null without one).'}
        control_effort: {type: ['number', 'null'], minimum: 0, description: 'Integral of sum_i ||u_i||^2 dt.'}
        time_to_goal: {type: ['number', 'null'], minimum: 0}
        formation_error: {type: ['number', 'null'], minimum: 0, description: RMS distance to the target shape up to translation at the end.}
        solver_time_us_p50: {type: ['number', 'null'], minimum: 0}
        solver_time_us_p95: {type: ['number', 'null'], minimum: 0}
        solver_time_us_max: {type: ['number', 'null'], minimum: 0}
        infeasible_rate: {type: ['number', 'null'], minimum: 0, maximum: 1}
        estimator_error: {type: ['number', 'null'], minimum: 0, description: 'Mean of max_i |lambda2_hat_i - lambda_2| (lambda2_ascent).'}
        periods: {type: integer, minimum: 0}
      additionalProperties: false
    Ending:
      description: 'How a run ended. `crowded`: the team gathered until its next period would cost more than the run was admitted for (its first period''s price with headroom, within the request limit); `detail` says why.'
      type: string
      enum: [completed, stopped, solver_failed, failed, out_of_time, diverged, step_limit, crowded]
    RunFailure:
      description: The solve that ended a run (null when none did).
      type: ['object', 'null']
      required: [law, status]
      properties:
        law: {type: string}
        status: {type: string}
      additionalProperties: false
    Workspace:
      type: object
      description: Axis-aligned box (m) the agents' discs (balls) stay in, one entry per axis of the team; wider than the agents on every axis.
      required: [min, max]
      properties:
        min: {$ref: '#/components/schemas/Vec'}
        max: {$ref: '#/components/schemas/Vec'}
      additionalProperties: false
    RunSummary:
      type: object
      required: [law, ending, truncated, failure, detail, periods, metrics]
      properties:
        law: {type: string}
        ending: {$ref: '#/components/schemas/Ending'}
        truncated: {type: boolean}
        failure: {$ref: '#/components/schemas/RunFailure'}
        detail: {type: ['string', 'null']}
        periods: {type: integer, minimum: 0}
        metrics: {$ref: '#/components/schemas/Metrics'}
      additionalProperties: false
    SimulateResponse:
      type: object
      required: [name, model, dim, law, ending, truncated, failure, detail, periods, metrics, trajectory, plot, altitude_plot]
      properties:
        name: {type: string}
        model: {type: string, enum: [single_integrator, unicycle, double_integrator]}
        dim: {type: integer, enum: [2, 3]}
        law: {type: string}
        ending: {$ref: '#/components/schemas/Ending'}
        truncated: {type: boolean}
        failure: {$ref: '#/components/schemas/RunFailure'}
        detail: {type: ['string', 'null']}
        periods: {type: integer, minimum: 0}
        metrics: {$ref: '#/components/schemas/Metrics'}
        trajectory: {$ref: '#/components/schemas/Trajectory'}
        plot: {type: ['string', 'null'], description: 'SVG of the trajectories (with `plot`; a top view in 3-D).'}
        altitude_plot: {type: ['string', 'null'], description: 'SVG of every agent''s altitude over time (3-D teams, with `plot`).'}
      additionalProperties: false
    Trajectory:
      type: object
      description: A run sampled every `sample_every` periods (plus its last state).
      required: [t, positions, headings, velocities, controls, lambda2, min_distance]
      properties:
        t: {type: array, items: {type: number}}
        positions: {type: array, items: {type: array, items: {$ref: '#/components/schemas/VecOut'}}, description: 'samples x n x d (unicycles: their centres).'}
        headings: {type: ['array', 'null'], items: {type: array, items: {type: number}}, description: 'Unicycles: samples x n headings theta (rad), unwrapped as integrated; null for other models.'}
        velocities: {type: ['array', 'null'], items: {type: array, items: {$ref: '#/components/schemas/VecOut'}}, description: 'Double integrators: samples x n x d velocities (m/s); null for other models.'}
        controls: {type: array, items: {type: array, items: {$ref: '#/components/schemas/VecOut'}}, description: 'samples x n of the inputs applied: velocities, or the model''s own ([v, omega], accelerations); the last sample: empty.'}
        lambda2: {type: array, items: {type: ['number', 'null']}}
        min_distance: {type: array, items: {type: number, minimum: 0}}
      additionalProperties: false
    PlaybackScene:
      type: object
      description: The fixed world a comparison ran in, for drawing it.
      required: [range, safety_distance, model, dim, obstacles, goal, goals, edges, directed]
      properties:
        range:
          type: number
          exclusiveMinimum: 0
          description: >-
            Range R (m) of the communication graph the metrics watch (the scenario's
            communication radius, else 1 m). A pair at distance d < R is a link of weight
            exp((R^2 - d^2)^2 ln 2 / R^4) - 1 (1 at d = 0, 0 at R), the weight lambda_2 uses.
        safety_distance: {type: number, minimum: 0}
        model: {type: string, enum: [single_integrator, unicycle, double_integrator]}
        dim: {type: integer, enum: [2, 3]}
        obstacles: {type: array, items: {$ref: '#/components/schemas/ObstacleOut'}, description: Obstacles where they start and their velocities.}
        goal: {oneOf: [{$ref: '#/components/schemas/VecOut'}, {type: 'null'}], description: 'The goal (with per-agent goals, their centroid).'}
        goals: {type: ['array', 'null'], items: {$ref: '#/components/schemas/VecOut'}, description: 'One goal per agent, when the scenario gives them.'}
        edges: {type: ['array', 'null'], items: {$ref: '#/components/schemas/Edge'}, description: The task graph's fixed edges, when the scenario gives them.}
        directed: {type: boolean}
      additionalProperties: false
    CompareRequest:
      type: object
      required: [scenario, laws]
      properties:
        scenario: {$ref: '#/components/schemas/Scenario'}
        laws: {type: array, minItems: 1, maxItems: 16, items: {$ref: '#/components/schemas/LawSpec'}}
        plot: {type: [boolean, 'null'], default: false}
        sample_every: {type: [integer, 'null'], minimum: 1}
        trajectories: {type: [boolean, 'null'], default: false, description: 'Return every run''s trajectory and the scene (what the dashboard plays back).'}
      additionalProperties: false
    CompareResponse:
      type: object
      required: [name, table, plots, trajectories, scene]
      properties:
        name: {type: string}
        table: {type: array, items: {$ref: '#/components/schemas/RunSummary'}}
        plots:
          type: ['object', 'null']
          required: [trajectories, lambda2, min_distance, altitude]
          properties:
            trajectories: {type: string, description: One panel per law (top views in 3-D).}
            lambda2: {type: string}
            min_distance: {type: string}
            altitude: {type: ['string', 'null'], description: 'Each agent''s altitude over time, one panel per law (3-D teams).'}
          additionalProperties: false
        trajectories:
          type: ['array', 'null']
          items: {$ref: '#/components/schemas/Trajectory'}
          description: One per row of `table`, in its order (with `trajectories`).
        scene:
          oneOf: [{$ref: '#/components/schemas/PlaybackScene'}, {type: 'null'}]
          description: The world of the runs (with `trajectories`).
      additionalProperties: false
    ScenarioList:
      type: object
      required: [scenarios]
      properties:
        scenarios:
          type: array
          items:
            type: object
            required: [key, name, description]
            properties:
              key: {type: string, description: 'The name to fetch it by: GET /v1/scenarios/{key}.'}
              name: {type: string}
              description: {type: string}
            additionalProperties: false
      additionalProperties: false
    LawList:
      type: object
      required: [laws]
      properties:
        laws:
          type: array
          items:
            type: object
            required: [kind, defaults]
            properties:
              kind: {type: string}
              defaults:
                # A law as a request spells it, so it can be sent back as is;
                # sum's terms have no default and show empty.
                anyOf:
                  - {$ref: '#/components/schemas/Law'}
                  - {$ref: '#/components/schemas/SumLawDefaults'}
                description: >-
                  The law with every parameter at its default, as a request spells it. A law
                  with a parameter that has no default (sum's `terms`) shows it empty: fill it
                  in before sending (the 422 names it otherwise).
            additionalProperties: false
      additionalProperties: false
    EdgeWeightsRequest:
      type: object
      required: [n, edges]
      properties:
        n: {type: integer, minimum: 2}
        edges: {type: array, items: {$ref: '#/components/schemas/Edge'}, description: Candidate edges; they must connect the graph.}
        budget: {type: [number, 'null'], exclusiveMinimum: 0, maximum: 1.0e+9, default: 1}
        costs: {type: [array, 'null'], items: {type: number, exclusiveMinimum: 0, maximum: 1.0e+9}}
        max_weight: {type: [number, 'null'], exclusiveMinimum: 0, maximum: 1.0e+9}
        method:
          type: [string, 'null']
          enum: [interior_point, dual_embedding, supergradient, auto, null]
          default: auto
          description: '`auto`: interior point up to 300 nodes, the dual embedding (certified bracket, stops at 1e-3 relative gap) above. `supergradient`: projected supergradient ascent with the same bracket, a baseline.'
        settings: {oneOf: [{$ref: '#/components/schemas/SolverSettings'}, {type: 'null'}]}
      additionalProperties: false
    EdgeWeightsResponse:
      type: object
      required: [status, weights, lambda2, lambda2_check, duality_gap, iterations, solve_time_ms, bandwidth, lower_bound, upper_bound, method]
      properties:
        status: {$ref: '#/components/schemas/SolveStatus'}
        weights: {type: ['array', 'null'], items: {type: number, minimum: 0}}
        lambda2: {type: ['number', 'null'], description: The SDP value t.}
        lambda2_check: {type: ['number', 'null'], description: lambda_2 of L(w) from the spectral module.}
        duality_gap: {type: ['number', 'null'], minimum: 0}
        iterations: {type: integer, minimum: 0}
        solve_time_ms: {type: number, minimum: 0}
        bandwidth: {type: ['integer', 'null'], minimum: 0, description: Bandwidth of the PSD block after reordering (interior point).}
        lower_bound: {type: ['number', 'null'], description: lambda_2 of the returned weights.}
        upper_bound: {type: ['number', 'null'], description: No weighting within the budget exceeds this.}
        method: {type: string, enum: [interior_point, dual_embedding, supergradient]}
      additionalProperties: false
    AddEdgesRequest:
      type: object
      required: [n, edges, candidate_edges, k]
      properties:
        n: {type: integer, minimum: 2}
        edges: {type: array, items: {$ref: '#/components/schemas/Edge'}}
        weights: {type: [array, 'null'], items: {$ref: '#/components/schemas/Weight'}}
        candidate_edges: {type: array, items: {$ref: '#/components/schemas/Edge'}, description: Distinct non-edges.}
        k: {type: integer, minimum: 1}
        settings: {oneOf: [{$ref: '#/components/schemas/SolverSettings'}, {type: 'null'}]}
      additionalProperties: false
    EdgeChoice:
      type: object
      required: [edges, lambda2]
      properties:
        edges: {type: array, items: {$ref: '#/components/schemas/Edge'}}
        lambda2: {type: number}
      additionalProperties: false
    AddEdgesResponse:
      type: object
      required: [status, edges, chosen_by, lambda2_before, lambda2_after, upper_bound, gap, greedy, sdp_rounding, relaxation, iterations, solve_time_ms]
      properties:
        status: {$ref: '#/components/schemas/SolveStatus'}
        edges: {type: array, items: {$ref: '#/components/schemas/Edge'}}
        chosen_by: {type: string, enum: [sdp_rounding, greedy]}
        lambda2_before: {type: number}
        lambda2_after: {type: number}
        upper_bound: {type: ['number', 'null']}
        gap: {type: ['number', 'null'], minimum: 0}
        greedy: {$ref: '#/components/schemas/EdgeChoice'}
        sdp_rounding:
          oneOf:
            - {$ref: '#/components/schemas/EdgeChoice'}
            - {type: 'null'}
        relaxation: {type: ['array', 'null'], items: {type: number}}
        iterations: {type: integer, minimum: 0}
        solve_time_ms: {type: number, minimum: 0}
      additionalProperties: false
