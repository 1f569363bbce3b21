// skillplan console: plain JS, no build step, nothing fetched but this server's API.
"use strict";

const $ = (id) => document.getElementById(id);
const COLORS = ["#1f6feb", "#d6336c", "#2f9e44", "#e8590c", "#7048e8", "#0c8599"];
const SVG = "http://www.w3.org/2000/svg";
const state = {
  scenario: "", world: null, plan: null, robotColor: {}, run: null, current: {},
  goalSeq: 0, renders: 0, prevWhere: {},
};

// --- API ---------------------------------------------------------------------------------
const token = (() => {
  const m = location.hash.match(/token=([^&]+)/);
  if (m) sessionStorage.setItem("skillplan-token", decodeURIComponent(m[1]));
  return () => sessionStorage.getItem("skillplan-token");
})();

function headers(json) {
  const h = json ? { "Content-Type": "application/json" } : {};
  if (token()) h.Authorization = "Bearer " + token();
  return h;
}

async function api(path, body) {
  const opts = body === undefined ? { headers: headers(false) }
    : { method: "POST", headers: headers(true), body: JSON.stringify(body) };
  let res;
  try {
    res = await fetch(path, opts);
    $("conn").classList.remove("down");
  } catch (e) {
    $("conn").classList.add("down");
    throw new Error("the server does not answer: " + e.message);
  }
  if (res.status === 401) {
    const t = prompt("This console needs its token (skillplan serve --token):");
    if (t) { sessionStorage.setItem("skillplan-token", t); return api(path, body); }
  }
  const data = await res.json().catch(() => ({ detail: res.statusText }));
  if (!res.ok) throw new Error(data.detail || res.statusText);
  return data;
}

async function blobUrl(path) {
  const res = await fetch(path, { headers: headers(false) });
  if (!res.ok) throw new Error(res.statusText);
  return URL.createObjectURL(await res.blob());
}

// Server-sent events over fetch (EventSource cannot send the Authorization header).
async function streamEvents(path, onEvent) {
  const res = await fetch(path, { headers: headers(false) });
  if (!res.ok || !res.body) throw new Error("no event stream: " + res.statusText);
  const reader = res.body.getReader();
  const decoder = new TextDecoder();
  let buffer = "";
  for (;;) {
    const { value, done } = await reader.read();
    if (done) break;
    buffer += decoder.decode(value, { stream: true });
    let cut;
    while ((cut = buffer.indexOf("\n\n")) >= 0) {
      const block = buffer.slice(0, cut);
      buffer = buffer.slice(cut + 2);
      let kind = "message", data = "";
      for (const line of block.split("\n")) {
        if (line.startsWith("event: ")) kind = line.slice(7);
        else if (line.startsWith("data: ")) data += line.slice(6);
      }
      if (data) onEvent(kind, JSON.parse(data));
    }
  }
}

// --- helpers -----------------------------------------------------------------------------
function el(tag, attrs = {}, ...children) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === "class") node.className = v; else if (k === "text") node.textContent = v;
    else node.setAttribute(k, v);
  }
  for (const c of children) node.append(c);
  return node;
}
function svg(tag, attrs = {}, text) {
  const node = document.createElementNS(SVG, tag);
  for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, v);
  if (text !== undefined) node.textContent = text;
  return node;
}
function debounce(fn, ms) {
  let t;
  return (...a) => { clearTimeout(t); t = setTimeout(() => fn(...a), ms); };
}
function callText(step) {
  const args = Object.entries(step.args || {}).filter(([k]) => k !== "robot")
    .map(([k, v]) => `${k}=${typeof v === "number" ? v.toFixed(3) : v}`);
  return `${step.skill}(${args.join(", ")})`;
}
function duration(step) {
  // estimated durations when the plan has them: a schedule's start_s / end_s, or a duration_s
  if (typeof step.start_s === "number" && typeof step.end_s === "number") {
    return `~${(step.end_s - step.start_s).toFixed(1)} s, at ${step.start_s.toFixed(1)} s`;
  }
  return typeof step.duration_s === "number" ? `~${step.duration_s.toFixed(1)} s` : "";
}
function show(id, text) { const n = $(id); n.textContent = text || ""; n.hidden = !text; }
function setStatus(text) {
  const b = $("run-status");
  b.textContent = text; b.className = "badge " + text.split(" ")[0];
}
function colorOf(robot) {
  if (!(robot in state.robotColor)) {
    state.robotColor[robot] = COLORS[Object.keys(state.robotColor).length % COLORS.length];
  }
  return state.robotColor[robot];
}
function clock(t) { return t ? new Date(t * 1000).toLocaleTimeString() : "from the scenario"; }

// --- scenarios ---------------------------------------------------------------------------
async function loadScenarios(choose) {
  const data = await api("/api/scenarios");
  const sel = $("scenario");
  sel.replaceChildren(...data.scenarios.map((s) =>
    el("option", { value: s.name, title: s.description, text: s.origin === "upload" ? `${s.name} (uploaded)` : s.name })));
  sel.value = choose || state.scenario || data.default;
  await selectScenario(sel.value);
}

async function selectScenario(name) {
  state.scenario = name;
  state.robotColor = {};
  const world = await api(`/api/scenarios/${encodeURIComponent(name)}/world`);
  const robotSel = $("robot");
  robotSel.replaceChildren(el("option", { value: "", text: "any" }),
    ...world.robots.map((r) => el("option", { value: r.id, text: r.label })));
  world.robots.forEach((r) => colorOf(r.id));
  state.prevWhere = {};
  setWorld(world);
  state.plan = null;
  renderPlan(null);
  onGoal();
}

async function upload(file) {
  show("upload-error", ""); show("upload-ok", "");
  try {
    const text = await file.text();
    const s = await api("/api/scenarios", { filename: file.name, toml: text });
    show("upload-ok", `uploaded ${file.name} as scenario "${s.name}"`);
    await loadScenarios(s.name);
  } catch (e) {
    show("upload-error", `${file.name} was refused: ${e.message}`);
  }
  $("upload").value = "";
}

// --- goal, resolution, plan --------------------------------------------------------------
function goalBody() {
  return { scenario: state.scenario, goal: $("goal").value, robot: $("robot").value || null };
}

const onGoal = debounce(async () => {
  const seq = ++state.goalSeq;
  const body = goalBody();
  show("goal-error", "");
  if (!body.goal.trim()) { $("resolution").replaceChildren(); renderPlan(null); return; }
  try {
    const ex = await api("/api/goal/explain", body);
    if (seq !== state.goalSeq) return;
    renderResolution(ex);
    if (!ex.ok) { show("goal-error", ex.clauses.every((c) => c.ok) ? ex.error : ""); renderPlan(null); return; }
    $("plan").replaceChildren(el("p", { class: "muted", text: "planning…" }));
    const plan = await api("/api/plan", { ...body, planner: $("planner").value });
    if (seq !== state.goalSeq) return;
    renderPlan(plan);
  } catch (e) {
    if (seq === state.goalSeq) { show("goal-error", e.message); renderPlan(null); }
  }
}, 250);

function renderResolution(ex) {
  $("resolution").replaceChildren(...ex.clauses.map((c) => {
    const names = el("div", { class: "names" });
    for (const n of c.names) {
      const cls = n.ids.length === 0 ? "chip none" : n.ambiguous ? "chip amb" : "chip";
      const what = n.ids.length === 0 ? "names nothing" : n.ids.join(", ");
      names.append(el("span", { class: cls, title: n.tier || "" , text: `${n.phrase} → ${what}` }));
    }
    for (const w of c.unknown) names.append(el("span", { class: "chip unknown", text: `unknown word: ${w}` }));
    const head = c.ok ? el("div", { class: "meaning", text: c.meaning })
      : el("div", { class: "error-text", text: c.error });
    return el("li", { class: c.ok ? "ok" : "bad" }, head, names);
  }));
  const r = ex.refusal;
  if (r) {
    $("resolution").append(el("li", { class: "refused", "data-cause": r.cause },
      el("div", { class: "error-text", text: `'${r.clause}' cannot be met (${r.cause}): ${r.reason}.` }),
      el("div", { class: "muted", text: r.way_out })));
  }
}

function renderPlan(plan) {
  state.plan = plan;
  $("show-pddl").disabled = !plan;
  $("run").disabled = !plan || plan.status !== "solved";
  if (!plan) {
    $("plan-meta").textContent = "";
    $("plan").replaceChildren(el("p", { class: "muted", text: "Type a goal to see its plan." }));
    drawMap();
    return;
  }
  const makespan = typeof plan.makespan_s === "number" ? ` · makespan ~${plan.makespan_s.toFixed(0)} s` : "";
  $("plan-meta").textContent = `${plan.status} · ${plan.planner} · ${(plan.time_s * 1000).toFixed(0)} ms${makespan}`;
  if (plan.status !== "solved") {
    $("plan").replaceChildren(el("p", { class: "error-text", text: `${plan.status}: ${plan.message}` }));
    drawMap();
    return;
  }
  const byRobot = {};
  plan.plan.forEach((step, i) => {
    const r = step.args.robot || "?";
    (byRobot[r] = byRobot[r] || []).push([i + 1, step]);
  });
  const parts = [];
  if (plan.chosen.length) parts.push(el("p", { class: "small muted", text: "chosen: " + plan.chosen.join(", ") }));
  const out = plan.ruled_out || [];
  if (out.length) {
    const what = out.map((r) => `${r.robot}: ${r.object || r.surface} (${r.reason})`).join("; ");
    parts.push(el("p", { class: "small muted ruled-out", text: "ruled out: " + what }));
  }
  for (const [robot, steps] of Object.entries(byRobot)) {
    const list = el("ol", { class: "steps" });
    for (const [k, step] of steps) {
      list.append(el("li", { value: k, "data-step": k, text: callText(step) },
        el("span", { class: "dur", text: duration(step) })));
    }
    parts.push(el("div", { class: "robot-plan" },
      el("h3", {}, el("span", { class: "swatch", style: `background:${colorOf(robot)}` }), robot), list));
  }
  $("plan").replaceChildren(...parts);
  drawMap();
}

async function showPddl() {
  try {
    const p = await api("/api/pddl", goalBody());
    const dlg = $("pddl-dialog");
    const pick = (tab) => {
      $("pddl-text").textContent = p[tab];
      dlg.querySelectorAll(".tab").forEach((b) => b.classList.toggle("active", b.dataset.tab === tab));
    };
    dlg.querySelectorAll(".tab").forEach((b) => { b.onclick = () => pick(b.dataset.tab); });
    pick("domain");
    dlg.showModal();
  } catch (e) { show("goal-error", e.message); }
}

// --- map ---------------------------------------------------------------------------------
function setWorld(world) {
  state.world = world;
  drawMap();
  renderWorldTable();
}

function drawMap() {
  const w = state.world;
  const map = $("map");
  if (!w) return;
  const [W, H] = w.floor;
  const P = ([x, y]) => `${x.toFixed(3)},${(H - y).toFixed(3)}`;
  map.setAttribute("viewBox", `-0.2 -0.2 ${W + 0.4} ${H + 0.4}`);
  const g = [svg("rect", { class: "floor", x: 0, y: 0, width: W, height: H })];
  for (let x = 1; x < W; x++) g.push(svg("line", { class: "grid-line", x1: x, y1: 0, x2: x, y2: H }));
  for (let y = 1; y < H; y++) g.push(svg("line", { class: "grid-line", x1: 0, y1: y, x2: W, y2: y }));
  for (const o of w.obstacles) {
    g.push(svg("polygon", { class: "obstacle", points: o.corners.map(P).join(" ") }));
    g.push(svg("text", { class: "label small", x: P(o.corners[3]).split(",")[0], y: H - o.corners[3][1] - 0.05 }, o.label));
  }
  for (const s of w.surfaces) {
    g.push(svg("polygon", { class: "surface" + (s.carried_by ? " carried" : ""), points: s.corners.map(P).join(" "), "data-id": s.id }));
    if (!s.carried_by) {
      const cx = s.corners.reduce((a, c) => a + c[0], 0) / 4, cy = s.corners.reduce((a, c) => a + c[1], 0) / 4;
      g.push(svg("text", { class: "label small", x: cx, y: H - cy, "text-anchor": "middle" }, s.label));
    }
  }
  const stations = {};
  for (const s of w.stations) {
    stations[s.id] = s.xy;
    const [x, y] = s.xy;
    g.push(svg("rect", { class: "station", x: x - 0.07, y: H - y - 0.07, width: 0.14, height: 0.14, transform: `rotate(45 ${x} ${H - y})` }));
    // the label on the station's right-hand side, clear of its surface and of a docked robot
    const c = Math.cos(s.yaw), sn = Math.sin(s.yaw);
    const side = Math.abs(sn) > 0.5;  // facing up or down: the label beside it, else above it
    const lx = side ? x + 0.25 * sn : x + 0.1 * c, ly = side ? y : y + 0.4;
    const anchor = side ? (sn > 0 ? "start" : "end") : (c > 0 ? "end" : "start");
    g.push(svg("text", { class: "label", x: lx, y: H - ly + 0.05, "text-anchor": anchor }, s.label));
  }
  g.push(...routes(stations, P));
  for (const o of w.objects) {
    g.push(svg("polygon", { class: "object " + o.state, points: o.corners.map(P).join(" "), "data-id": o.id },));
  }
  for (const r of w.robots) {
    const [x, y] = r.xy;
    const hx = x + 0.38 * Math.cos(r.yaw), hy = y + 0.38 * Math.sin(r.yaw);
    const grp = svg("g", { class: "robot", "data-id": r.id, "data-x": x.toFixed(3), "data-y": y.toFixed(3), "data-station": r.station || "" });
    grp.append(svg("circle", { class: "robot-body", cx: x, cy: H - y, r: 0.3, fill: colorOf(r.id) }));
    grp.append(svg("line", { class: "heading", x1: x, y1: H - y, x2: hx, y2: H - hy }));
    grp.append(svg("text", { class: "label", x: x, y: H - y + 0.48, "text-anchor": "middle" }, r.label + (r.holding ? ` (holding ${r.holding})` : "")));
    g.push(grp);
  }
  map.replaceChildren(...g);
  state.renders += 1;
  map.dataset.renders = String(state.renders);
}

function routes(stations, P) {
  // the planned routes: from each robot's pose through the stations its drive steps go to
  const out = [];
  if (!state.plan || state.plan.status !== "solved" || !state.world) return out;
  const done = state.run ? state.run.stepsDone : 0;
  for (const r of state.world.robots) {
    const pts = [r.xy];
    state.plan.plan.forEach((step, i) => {
      if (i + 1 > done && step.args.robot === r.id && step.args.station && step.skill.startsWith("drive")) {
        pts.push(stations[step.args.station]);
      }
    });
    if (pts.length > 1) {
      out.push(svg("polyline", { class: "route", points: pts.filter(Boolean).map(P).join(" "), stroke: colorOf(r.id), "data-robot": r.id }));
    }
  }
  return out;
}

function renderWorldTable() {
  const rows = state.world.objects.map((o) => {
    const changed = state.prevWhere[o.id] !== undefined && state.prevWhere[o.id] !== o.where;
    state.prevWhere[o.id] = o.where;
    return el("tr", { class: changed ? "changed" : "", "data-id": o.id },
      el("td", { class: "mono", text: o.id }), el("td", { text: o.label }),
      el("td", { text: o.where }), el("td", { class: "small", text: clock(o.last_seen) }));
  });
  $("world-table").tBodies[0].replaceChildren(...rows);
}

// --- runs --------------------------------------------------------------------------------
async function startRun() {
  show("run-error", "");
  const body = {
    ...goalBody(), planner: $("planner").value, backend: $("backend").value,
    faults: $("faults").value.trim() || null, seed: Number($("seed").value || 0), video: $("video").checked,
  };
  try {
    const { id } = await api("/api/runs", body);
    state.run = { id, stepsDone: 0 };
    state.current = {};
    $("run-id").textContent = id;
    $("log").replaceChildren();
    $("robots-now").replaceChildren();
    $("camera").hidden = true;
    $("stop").disabled = false;
    $("run").disabled = true;
    setStatus("queued");
    await streamEvents(`/api/runs/${encodeURIComponent(id)}/events`, onRunEvent);
    const final = await api(`/api/runs/${encodeURIComponent(id)}`);  // also after a cut stream
    if (final.state === "done") setStatus(final.status); else setStatus(final.state + " (stream lost)");
  } catch (e) {
    show("run-error", e.message);
  } finally {
    $("stop").disabled = true;
    $("run").disabled = !state.plan || state.plan.status !== "solved";
    loadHistory();
  }
}

async function stopRun() {
  if (!state.run) return;
  try {
    const r = await api(`/api/runs/${encodeURIComponent(state.run.id)}/stop`, {});
    log("warn", "stop requested", r.message);
    $("stop").disabled = true;
  } catch (e) { show("run-error", e.message); }
}

function log(kind, title, detail, conds) {
  const li = el("li", {}, el("span", { class: "ev " + kind, text: title }));
  if (detail) li.append(" ", el("span", { text: detail }));
  if (conds && conds.length) {
    li.append(el("ul", { class: "conds" }, ...conds.map((c) =>
      el("li", { class: c.ok ? "" : "fail", text: `${c.ok ? "✓" : "✗"} ${c.name}: ${c.expr}${c.detail ? " — " + c.detail : ""}` }))));
  }
  $("log").append(li);
  const box = $("log");
  box.scrollTop = box.scrollHeight;
}

function onRunEvent(kind, data) {
  if (kind === "state") {
    setStatus(data.state === "done" ? data.status : data.state);
  } else if (kind === "world") {
    setWorld(data);
  } else if (kind === "progress") {
    state.current[data.robot] = data;
    markStep(data.k - 1, "current");
    renderRobotsNow();
    drawMap();
  } else if (kind === "keyframe") {
    showKeyframe(data);
  } else if (kind === "trace") {
    onTrace(data);
  }
}

function onTrace(t) {
  if (t.event === "plan") {
    state.run.stepsDone = 0;
    if (t.status === "solved") renderPlan(t);
    log(t.status === "solved" ? "ok" : "bad", t.attempt ? `new plan (attempt ${t.attempt})` : "plan",
      t.status === "solved" ? `${t.plan.length} steps, ${t.planner}` : t.message);
  } else if (t.event === "step") {
    state.run.stepsDone += 1;
    const ok = t.outcome === "succeeded";
    markStep(state.run.stepsDone - 1, ok ? "done" : "failed");
    const robot = t.args.robot;
    if (state.current[robot]) state.current[robot].outcome = t.outcome;
    renderRobotsNow();
    const why = ok ? "" : ` — ${t.failed_step || ""} ${t.reason || ""}`;
    log(ok ? "ok" : "bad", `${ok ? "✓" : "✗"} ${callText(t)}`, `[${robot}] ${t.outcome}${why}`,
      [...t.preconditions, ...t.postconditions]);
  } else if (t.event === "fault") {
    log("warn", "⚠ fault", String(t.what));
  } else if (t.event === "replan") {
    log("warn", `↻ replan ${t.attempt}`, t.reason);
  } else if (t.event === "end") {
    log(t.status === "succeeded" ? "ok" : "bad", `end: ${t.status}`, t.message +
      (t.unmet && t.unmet.length ? ` (not reached: ${t.unmet.join(", ")})` : ""));
  }
}

function markStep(index, cls) {
  const items = $("plan").querySelectorAll(".steps li");
  items.forEach((li) => { if (li.classList.contains("current")) li.classList.remove("current"); });
  const li = $("plan").querySelector(`.steps li[data-step="${index + 1}"]`);
  if (li) { li.classList.remove("done", "failed", "current"); li.classList.add(cls); }
}

function renderRobotsNow() {
  $("robots-now").replaceChildren(...Object.entries(state.current).map(([robot, p]) =>
    el("div", { class: "robot-now" },
      el("b", {}, el("span", { class: "swatch", style: `background:${colorOf(robot)}` }), robot),
      el("div", { text: `step ${p.k}/${p.n}: ${callText(p)}` }),
      el("div", { class: "muted small", text: p.outcome ? p.outcome : "running…" }))));
}

async function showKeyframe(k) {
  try {
    $("camera-img").src = await blobUrl(`/api/runs/${encodeURIComponent(state.run.id)}/keyframes/${k.index}`);
    $("camera-caption").textContent = `simulator camera: keyframe ${k.index + 1} (${k.name})`;
    $("camera").hidden = false;
  } catch (e) { /* a keyframe that cannot be read is skipped */ }
}

// --- history -----------------------------------------------------------------------------
async function loadHistory() {
  try {
    const { runs } = await api("/api/runs");
    $("history-table").tBodies[0].replaceChildren(...runs.map((r) => {
      const b = el("button", { class: "ghost", text: "details" });
      b.onclick = () => showRun(r);
      return el("tr", { "data-id": r.id },
        el("td", { class: "mono small", text: r.id }), el("td", { text: r.goal_text || "" }),
        el("td", { text: r.backend || "" }),
        el("td", {}, el("span", { class: "badge " + (r.status || r.state), text: r.status || r.state })),
        el("td", {}, b));
    }));
  } catch (e) { /* the history is a convenience */ }
}

async function showRun(r) {
  const box = $("history-detail");
  box.hidden = false;
  const id = encodeURIComponent(r.id);
  const trace = await api(`/api/runs/${id}/trace`).catch(() => []);
  const frames = el("div", { class: "frames" });
  for (let k = 0; k < r.keyframes; k++) {
    blobUrl(`/api/runs/${id}/keyframes/${k}`).then((u) => frames.append(el("img", { src: u, alt: `keyframe ${k + 1}` }))).catch(() => {});
  }
  const parts = [el("h3", { class: "mono", text: r.id }),
    el("p", { text: `${r.status || r.state}: ${r.message || ""}` })];
  if (r.video) {
    const v = el("video", { controls: "", width: "100%" });
    blobUrl(`/api/runs/${id}/video`).then((u) => { v.src = u; }).catch(() => {});
    parts.push(v);
  }
  if (r.keyframes) parts.push(el("h4", { text: `keyframes (${r.keyframes})` }), frames);
  parts.push(el("details", {}, el("summary", { text: `result (${(r.steps || []).length} steps)` }), el("pre", { class: "mono", text: JSON.stringify(r, null, 2) })));
  parts.push(el("details", {}, el("summary", { text: `trace (${trace.length} events)` }), el("pre", { class: "mono", text: trace.map((t) => JSON.stringify(t)).join("\n") })));
  box.replaceChildren(...parts);
}

// --- wiring ------------------------------------------------------------------------------
window.addEventListener("DOMContentLoaded", () => {
  $("scenario").addEventListener("change", (e) => selectScenario(e.target.value).catch((err) => show("upload-error", err.message)));
  $("upload").addEventListener("change", (e) => { if (e.target.files[0]) upload(e.target.files[0]); });
  $("goal").addEventListener("input", onGoal);
  $("robot").addEventListener("change", onGoal);
  $("planner").addEventListener("change", onGoal);
  $("show-pddl").addEventListener("click", showPddl);
  $("close-pddl").addEventListener("click", () => $("pddl-dialog").close());
  $("run").addEventListener("click", startRun);
  $("stop").addEventListener("click", stopRun);
  $("refresh-history").addEventListener("click", loadHistory);
  loadScenarios().catch((e) => show("upload-error", e.message));
  loadHistory();
});
