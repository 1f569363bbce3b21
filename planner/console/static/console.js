// skillplan console: plain JS, no build step, nothing fetched but this server's API.
"use strict";

const $ = (id) => document.getElementById(id);
const COLORS = ["#1f6feb", "#d6336c", "#2f9e44", "#e8590c", "#7048e8", "#0c8599"];
const SVG = "http://www.w3.org/2000/svg";
const state = {
  scenario: "", world: null, plan: null, robotColor: {}, run: null, current: {},
  goalSeq: 0, renders: 0, poses: 0, prevWhere: {}, blocking: [], following: false,
  fleetWorld: false,  // the map shows the fleet's world (orders), not the scenario's start
};
// the server's fleet: its clock (read at ``at``, moving at ``pace``), schedule and orders
const fleet = { scenario: "", backend: "", pace: 1, now: 0, at: 0, steps: [], orders: [], open: false, robots: [] };

// --- API ---------------------------------------------------------------------------------
// The token: from the address the server printed (#token=...), kept for this tab only, and the
// address cleaned at once; asked for once when the server wants it (one dialog for every call).
const TOKEN_KEY = "skillplan-token";
(() => {
  const m = location.hash.match(/token=([^&]+)/);
  if (m) {
    sessionStorage.setItem(TOKEN_KEY, decodeURIComponent(m[1]));
    history.replaceState(null, "", location.pathname + location.search);
  }
})();
const token = () => sessionStorage.getItem(TOKEN_KEY);
let asking = null, declined = false;

function askToken(refused) {
  if (asking) return asking;
  asking = new Promise((resolve) => {
    const dlg = $("token-dialog");
    $("token-message").textContent = refused
      ? "The server refused that token. Give the token `skillplan serve --token` was started with."
      : "This console needs its token: the one given to `skillplan serve --token`.";
    dlg.classList.toggle("refused", refused);
    $("token-input").value = "";
    dlg.addEventListener("close", () => {
      const t = $("token-input").value.trim();
      if (t) sessionStorage.setItem(TOKEN_KEY, t);
      asking = null;
      resolve(Boolean(t));
    }, { once: true });
    dlg.showModal();
  });
  return asking;
}

function headers(json) {
  const h = json ? { "Content-Type": "application/json" } : {};
  if (token()) h.Authorization = "Bearer " + token();
  return h;
}

// fetch with the token; a 401 asks for it (once for all calls waiting) and tries again
async function request(path, method, body) {
  const opts = { method, headers: headers(body !== undefined) };
  if (body !== undefined) opts.body = JSON.stringify(body);
  let res;
  try {
    res = await fetch(path, opts);
    $("conn").classList.remove("down");
  } catch (e) {
    $("conn").classList.add("down");
    throw new Error("the server does not answer: " + e.message);
  }
  if (res.status === 401 && !declined) {
    const refused = Boolean(token());
    if (refused) sessionStorage.removeItem(TOKEN_KEY);
    if (await askToken(refused)) return request(path, method, body);
    declined = true;  // dismissed: not asked again by every call; said once, on the page
    show("upload-error", "This console needs its token: reload the page to give it.");
  }
  return res;
}

async function api(path, body, method) {
  const res = await request(path, method || (body === undefined ? "GET" : "POST"), body);
  const data = await res.json().catch(() => ({ detail: res.statusText }));
  if (!res.ok) throw new Error(data.detail || res.statusText);
  return data;
}

async function blobUrl(path) {
  const res = await request(path, "GET");
  if (!res.ok) throw new Error(res.statusText);
  return URL.createObjectURL(await res.blob());
}

// Server-sent events over fetch (EventSource cannot send the Authorization header).
async function streamEvents(path, onEvent) {
  const res = await request(path, "GET");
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
  const call = (...a) => { clearTimeout(t); t = setTimeout(() => fn(...a), ms); };
  call.cancel = () => clearTimeout(t);
  return call;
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
  state.fleetWorld = false;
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
  state.blocking = [];
  if (!body.goal.trim()) { $("resolution").replaceChildren(); offerPlan(null); return; }
  // a run followed while this goal plans, or going on when it was asked, keeps the card
  const runBefore = state.run, during = !!(state.run && state.run.live);
  try {
    const ex = await api("/api/goal/explain", body);
    if (seq !== state.goalSeq) return;
    state.blocking = ex.blocking || [];
    renderResolution(ex);
    if (!ex.ok) { show("goal-error", ex.clauses.every((c) => c.ok) ? ex.error : ""); offerPlan(null); return; }
    if (!(state.run && state.run.live)) $("plan").replaceChildren(el("p", { class: "muted", text: "planning…" }));
    const plan = await api("/api/plan", { ...body, planner: $("planner").value });
    if (seq !== state.goalSeq || state.run !== runBefore || during) return;
    if (state.run && !state.run.live) state.run = null;  // a new plan: the last run's marks go
    offerPlan(plan);
  } catch (e) {
    if (seq === state.goalSeq) { show("goal-error", e.message); offerPlan(null); }
  }
}, 250);

function offerPlan(plan) {
  // the typed goal's plan; while a run goes on its plan stays on show (with its marks)
  if (state.run && state.run.live) return;
  renderPlan(plan);
}

// "cannot read 'box' as a goal. Write ... each one of:\n  <form>   example\n..." -> a hint
function softHint(c) {
  const lines = c.error.split("\n");
  const form = lines.find((l) => /^\s+<\w/.test(l));
  const example = form ? form.trim().split(/\s{2,}/)[1] : "";
  const hint = el("div", { class: "hint", text: `keep typing: '${c.text}' is not a goal yet` +
    (example ? ` (e.g. ${example})` : "") });
  const forms = el("details", { class: "grammar" }, el("summary", { text: "goal forms" }),
    el("pre", { class: "mono small", text: lines.slice(1).join("\n").trim() }));
  return [hint, forms];
}

function renderResolution(ex) {
  $("resolution").replaceChildren(...ex.clauses.map((c) => {
    const names = el("div", { class: "names" });
    for (const n of c.names) {
      const cls = n.ids.length === 0 ? "chip none" : n.unresolved ? "chip picked" : n.ambiguous ? "chip amb" : "chip";
      const what = n.ids.length === 0 ? "names nothing" : n.ids.join(", ");
      names.append(el("span", { class: cls, title: n.tier || "", text: `${n.phrase} → ${what}` }));
    }
    for (const w of c.unknown) names.append(el("span", { class: "chip unknown", text: `unknown word: ${w}` }));
    if (!c.ok && c.error.startsWith("cannot read")) {
      return el("li", { class: "typing" }, ...softHint(c), names);
    }
    const head = c.ok ? el("div", { class: "meaning", text: c.meaning })
      : el("div", { class: "error-text", text: c.error });
    return el("li", { class: c.ok ? "ok" : "bad" }, head, names);
  }));
  for (const b of ex.blocking || []) {
    $("resolution").append(el("li", { class: "blocking" }, el("div", { text: b })));
  }
  const r = ex.refusal;
  if (r) {
    $("resolution").append(el("li", { class: "refused", "data-cause": r.cause },
      el("div", { class: "error-text", text: `'${r.clause}' cannot be met (${r.cause}): ${r.reason}.` }),
      el("div", { class: "muted", text: r.way_out })));
  }
}

function planOk() { return Boolean(state.plan && state.plan.status === "solved"); }

function updateButtons() {
  const live = Boolean(state.run && state.run.live);
  const fleetBusy = state.scenario === fleet.scenario &&
    fleet.orders.some((o) => !["done", "failed", "cancelled"].includes(o.state));
  $("run").disabled = live || fleetBusy || !planOk() || state.blocking.length > 0 || state.following;
  $("stop").disabled = !live || state.run.stopAsked;
  const goalReads = planOk() && state.blocking.length === 0;
  $("order-add").disabled = !goalReads || (fleet.scenario !== "" && state.scenario !== fleet.scenario);
  $("order-add").title = state.scenario !== fleet.scenario && fleet.scenario
    ? `the fleet works on ${fleet.scenario}` : "";
  $("run-hint").textContent = live ? "a run is going on: Stop it, or wait for its end"
    : planOk() && state.blocking.length ? "say which name you mean first"
      : fleetBusy ? "the fleet works on orders here: add the goal as an order" : "";
}

function renderPlan(plan) {
  state.plan = plan;
  $("show-pddl").disabled = !plan;
  updateButtons();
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
  const parts = [];
  if (plan.chosen.length) parts.push(el("p", { class: "small muted", text: "chosen: " + plan.chosen.join(", ") }));
  const out = plan.ruled_out || [];
  if (out.length) {
    const what = out.map((r) => `${r.robot}: ${r.object || r.surface} (${r.reason})`).join("; ");
    parts.push(el("p", { class: "small muted ruled-out", text: "ruled out: " + what }));
  }
  for (const [robot, steps] of Object.entries(byRobot(plan))) {
    const list = el("ol", { class: "steps", "data-robot": robot });
    for (const [k, step] of steps) {
      list.append(el("li", { value: k, "data-step": k, "data-robot": robot, text: callText(step) },
        el("span", { class: "dur", text: duration(step) })));
    }
    parts.push(el("div", { class: "robot-plan" },
      el("h3", {}, el("span", { class: "swatch", style: `background:${colorOf(robot)}` }), robot), list));
  }
  $("plan").replaceChildren(...parts);
  drawMap();
}

function byRobot(plan) {
  // robot -> [[plan index (1-based), step], ...] in plan order
  const out = {};
  plan.plan.forEach((step, i) => {
    const r = step.args.robot || "?";
    (out[r] = out[r] || []).push([i + 1, step]);
  });
  return out;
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
  // labels of at least 11 px (9 px the small ones) whatever the map's width on screen
  const perM = (map.clientWidth || 600) / (W + 0.4);
  const big = Math.max(0.16, 11 / perM), small = Math.max(0.12, 9 / perM);  // [m]
  map.style.setProperty("--label", `${big.toFixed(3)}px`);
  map.style.setProperty("--label-small", `${small.toFixed(3)}px`);
  const g = [svg("rect", { class: "floor", x: 0, y: 0, width: W, height: H })];
  for (let x = 1; x < W; x++) g.push(svg("line", { class: "grid-line", x1: x, y1: 0, x2: x, y2: H }));
  for (let y = 1; y < H; y++) g.push(svg("line", { class: "grid-line", x1: 0, y1: y, x2: W, y2: y }));
  for (const o of w.obstacles) {
    g.push(svg("polygon", { class: "obstacle", points: o.corners.map(P).join(" ") }));
    g.push(svg("text", { class: "label small", x: P(o.corners[3]).split(",")[0], y: H - o.corners[3][1] - 0.05 }, o.label));
  }
  for (const s of w.surfaces) {
    g.push(svg("polygon", { class: "surface" + (s.carried_by ? " carried" : ""), points: s.corners.map(P).join(" "), "data-id": s.id }));
    const xs = s.corners.map((c) => c[0]);
    const wide = Math.max(...xs) - Math.min(...xs);
    if (!s.carried_by && s.label.length * 0.55 * small <= wide * 1.15) {  // else its station names it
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
    let lx = side ? x + 0.25 * sn : x + 0.1 * c;
    const ly = side ? y : y + 0.4;
    let anchor = side ? (sn > 0 ? "start" : "end") : (c > 0 ? "end" : "start");
    const long = s.label.length * 0.55 * big;  // the label's width [m], about
    let lyy = ly;
    if ((anchor === "start" && lx + long > W + 0.2) || (anchor === "end" && lx - long < -0.2)) {
      // past the floor's edge: centred above the station instead, kept inside the floor
      anchor = "middle";
      lx = Math.min(Math.max(x, long / 2 - 0.2), W + 0.2 - long / 2);
      lyy = y + 0.25 + big;
    }
    g.push(svg("text", { class: "label", x: lx, y: H - lyy + 0.05, "text-anchor": anchor }, s.label));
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
  // the planned routes: from each robot's pose through the stations its drive steps still go
  // to; none once a run has ended (what is drawn is what is still to come)
  const out = [];
  if (!planOk() || !state.world || (state.run && state.run.ended)) return out;
  if (state.fleetWorld && !(state.run && state.run.live)) return out;  // the fleet's world: its own plan
  const done = state.run ? state.run.done : new Set();
  for (const r of state.world.robots) {
    const pts = [r.xy];
    state.plan.plan.forEach((step, i) => {
      if (!done.has(i + 1) && step.args.robot === r.id && step.args.station && step.skill.startsWith("drive")) {
        pts.push(stations[step.args.station]);
      }
    });
    if (pts.length > 1) {
      out.push(svg("polyline", { class: "route", points: pts.filter(Boolean).map(P).join(" "), stroke: colorOf(r.id), "data-robot": r.id }));
    }
  }
  return out;
}

function onPoses(p) {
  // the robots' base poses read from the physics while they drive: move them on the map
  if (!state.world) return;
  for (const r of state.world.robots) {
    const pose = p.robots[r.id];
    if (pose) { r.xy = [pose[0], pose[1]]; r.yaw = pose[2]; }
  }
  state.poses += 1;
  drawMap();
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
function newRun(id) {
  return { id, live: true, stopAsked: false, ended: false, done: new Set(), outcome: {},
    faults: 0, replans: [], failed: [], status: "queued", message: "", unmet: [], steps: 0 };
}

async function startRun() {
  show("run-error", "");
  const body = {
    ...goalBody(), planner: $("planner").value, backend: $("backend").value,
    faults: $("faults").value.trim() || null, seed: Number($("seed").value || 0), video: $("video").checked,
  };
  state.following = true;  // no second click while the request is on its way
  updateButtons();
  let id;
  try {
    ({ id } = await api("/api/runs", body));
  } catch (e) {
    show("run-error", e.message);
    return;
  } finally {
    state.following = false;
    updateButtons();
  }
  await follow(id);
}

async function follow(id) {
  // follow run ``id`` from its first event (a run started here, or found running on load); a
  // goal's plan still to be asked (the page's load asks one) or on its way is not: the run's
  // plan is on show, and one asked once the run has ended would replace it and draw its routes
  onGoal.cancel();
  state.goalSeq += 1;
  state.run = newRun(id);
  state.current = {};
  state.fleetWorld = false;
  $("run-id").textContent = id;
  $("log").replaceChildren();
  $("robots-now").replaceChildren();
  $("camera").hidden = true;
  setStatus("queued");
  renderSummary();
  updateButtons();
  const run = state.run;
  try {
    await streamEvents(`/api/runs/${encodeURIComponent(id)}/events`, onRunEvent);
    const final = await api(`/api/runs/${encodeURIComponent(id)}`);  // also after a cut stream
    if (final.state === "done") {
      Object.assign(run, { status: final.status, message: final.message || run.message, unmet: final.unmet || run.unmet, ended: true });
      drawMap();
      setStatus(final.status);
    } else setStatus(final.state + " (stream lost)");
  } catch (e) {
    show("run-error", e.message);
  } finally {
    run.live = false;
    run.ended = true;
    renderSummary();
    drawMap();
    updateButtons();
    loadHistory();
  }
}

async function reattach() {
  // a run this server is running (the page was reloaded, or opened on another screen): follow it
  const { runs } = await api("/api/runs");
  const going = runs.find((r) => r.live && r.state !== "done");
  if (!going || (state.run && state.run.live)) return;
  if (going.scenario && going.scenario !== state.scenario && [...$("scenario").options].some((o) => o.value === going.scenario)) {
    $("scenario").value = going.scenario;
    await selectScenario(going.scenario);
  }
  $("goal").value = going.goal_text || "";
  follow(going.id);
}

async function stopRun() {
  if (!state.run || !state.run.live) return;
  try {
    state.run.stopAsked = true;
    updateButtons();
    const r = await api(`/api/runs/${encodeURIComponent(state.run.id)}/stop`, {});
    log("warn", "stop requested", r.message);
  } catch (e) {
    state.run.stopAsked = false;
    updateButtons();
    show("run-error", e.message);
  }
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
    state.run.status = data.state === "done" ? data.status : data.state;
    if (data.state === "done") {  // ended: its routes go before the status says so
      state.run.ended = true;
      drawMap();
    }
    setStatus(state.run.status);
    renderSummary();
  } else if (kind === "world") {
    setWorld(data);
  } else if (kind === "poses") {
    onPoses(data);
  } else if (kind === "progress") {
    onProgress(data);
  } else if (kind === "keyframe") {
    showKeyframe(data);
  } else if (kind === "trace") {
    onTrace(data);
  }
}

function onProgress(p) {
  // step k of the plan (1-based) starts: its robot's card shows it, as step i of its own m
  const mine = planOk() ? (byRobot(state.plan)[p.robot] || []) : [];
  const at = mine.findIndex(([k]) => k === p.k);
  state.current[p.robot] = { ...p, i: at + 1, m: mine.length, outcome: null };
  markStep(p.robot, p.k, "current");
  renderRobotsNow();
}

function onTrace(t) {
  const run = state.run;
  if (t.event === "plan") {
    run.done = new Set();
    if (t.status === "solved") renderPlan(t);
    log(t.status === "solved" ? "ok" : "bad", t.attempt ? `new plan (attempt ${t.attempt})` : "plan",
      t.status === "solved" ? `${t.plan.length} steps, ${t.planner}` : t.message);
  } else if (t.event === "step") {
    run.outcome[t.args.robot] = t;  // its plan step comes with step_end, next
    run.steps += 1;
    const ok = t.outcome === "succeeded";
    const why = ok ? "" : ` — ${failureText(t)}`;
    log(ok ? "ok" : "bad", `${ok ? "✓" : "✗"} ${callText(t)}`, `[${t.args.robot}] ${t.outcome}${why}`,
      [...t.preconditions, ...t.postconditions]);
    if (!ok) run.failed.push({ robot: t.args.robot, call: callText(t), why: failureText(t) });
    renderSummary();
  } else if (t.event === "step_end") {
    const rec = run.outcome[t.robot];
    const ok = rec ? rec.outcome === "succeeded" : true;
    run.done.add(t.plan_step);
    markStep(t.robot, t.plan_step, ok ? "done" : "failed");
    const card = state.current[t.robot];
    if (card && card.k === t.plan_step) card.outcome = rec ? rec.outcome : "done";
    renderRobotsNow();
    drawMap();
  } else if (t.event === "fault") {
    run.faults += 1;
    log("warn", "⚠ fault", String(t.what));
    renderSummary();
  } else if (t.event === "replan") {
    run.replans.push(t.reason);
    log("warn", `↻ replan ${t.attempt}`, t.reason);
    renderSummary();
  } else if (t.event === "end") {
    Object.assign(run, { status: t.status, message: t.message, unmet: t.unmet || [], ended: true });
    log(t.status === "succeeded" ? "ok" : "bad", `end: ${t.status}`, t.message +
      (t.unmet && t.unmet.length ? ` (not reached: ${t.unmet.join(", ")})` : ""));
    renderSummary();
    drawMap();
  }
}

function failureText(t) {
  // why a step failed, in words: its failed primitive and reason, or the conditions that failed
  if (t.reason) return `${t.failed_step ? t.failed_step + ": " : ""}${t.reason}`;
  const failed = [...(t.preconditions || []), ...(t.postconditions || [])].filter((c) => !c.ok);
  const kind = t.outcome.replace("_failed", "").replace("_", " ");
  return failed.length ? `${kind} failed: ` + failed.map((c) => `'${c.name}'${c.detail ? " (" + c.detail + ")" : ""}`).join("; ")
    : t.outcome;
}

function renderSummary() {
  // the run at a glance, above everything else: status, why, faults, replans, what is not met,
  // and every failed step (kept when a replan replaces the plan)
  const run = state.run, box = $("run-summary");
  box.hidden = !run;
  if (!run) return;
  const line = el("div", { class: "sum-line" },
    el("span", { class: "badge " + String(run.status).split(" ")[0], text: run.status }),
    el("span", { text: `${run.steps} steps · ${run.faults} fault${run.faults === 1 ? "" : "s"} · ${run.replans.length} replan${run.replans.length === 1 ? "" : "s"}` }));
  const parts = [line];
  if (run.message) parts.push(el("div", { class: "sum-why", text: run.message }));
  if (run.unmet.length) parts.push(el("div", { class: "sum-unmet", text: "not met: " + run.unmet.join(", ") }));
  if (run.failed.length) {
    const after = run.replans.length ? "failed steps (each followed by a replan)" : "failed steps";
    parts.push(el("div", { class: "muted small", text: after }));
    parts.push(el("ul", { class: "sum-failed" }, ...run.failed.map((f) =>
      el("li", { text: `✗ [${f.robot}] ${f.call}: ${f.why}` }))));
  }
  box.className = "run-summary " + String(run.status).split(" ")[0];
  box.replaceChildren(...parts);
}

function markStep(robot, k, cls) {
  // the mark of plan step k; "current" moves within that robot's list only
  if (cls === "current") {
    $("plan").querySelectorAll(`.steps li.current[data-robot="${robot}"]`).forEach((li) => li.classList.remove("current"));
  }
  const li = $("plan").querySelector(`.steps li[data-step="${k}"]`);
  if (li) { li.classList.remove("done", "failed", "current"); li.classList.add(cls); }
}

function renderRobotsNow() {
  $("robots-now").replaceChildren(...Object.entries(state.current).map(([robot, p]) =>
    el("div", { class: "robot-now " + (p.outcome || "running"), "data-robot": robot },
      el("b", {}, el("span", { class: "swatch", style: `background:${colorOf(robot)}` }), robot),
      el("div", { class: "card-step", text: `step ${p.i || "?"}/${p.m || "?"}: ${callText(p)}` }),
      el("div", { class: "muted small card-outcome", text: p.outcome ? p.outcome : "running…" }))));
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
      const result = r.status || r.state;
      return el("tr", { "data-id": r.id },
        el("td", { class: "mono small", text: r.id }), el("td", { "data-label": "goal", text: r.goal_text || "" }),
        el("td", { "data-label": "backend", text: r.backend || "" }),
        el("td", {}, el("span", { class: "badge " + result, text: result })),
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

// --- orders: the fleet's queue and its per-robot Gantt -------------------------------------

function fleetNow() {
  // the fleet's clock between its events: the last reading moved on at its pace
  const pace = fleet.pace || 0;
  return fleet.now + (pace ? ((performance.now() - fleet.at) / 1000) * pace : 0);
}

async function loadFleet() {
  const f = await api("/api/fleet");
  Object.assign(fleet, { scenario: f.scenario, backend: f.backend, pace: f.pace, open: f.open });
  onFleet({ now_s: f.now_s, steps: f.steps });
  if (f.world) onFleetWorld(f.world);
  await loadOrders();
}

async function loadOrders() {
  const data = await api("/api/orders");
  fleet.orders = data.orders;
  fleet.now = data.now_s; fleet.at = performance.now();
  renderOrders();
  updateButtons();
}
const reloadOrders = debounce(() => loadOrders().catch(() => {}), 150);

function renderOrders() {
  $("fleet-meta").textContent = `fleet on ${fleet.scenario} · ${fleet.backend} · clock ${fleetNow().toFixed(0)} s`;
  $("orders-empty").hidden = fleet.orders.length > 0;
  const now = fleetNow();
  const rows = fleet.orders.slice().reverse().map((o) => {
    const live = !["done", "failed", "cancelled"].includes(o.state);
    const cancel = el("button", { class: "ghost small", text: "Cancel", "data-order": o.id });
    cancel.disabled = !live;
    cancel.onclick = () => cancelOrder(o.id);
    return el("tr", { "data-id": o.id, "data-state": o.state },
      el("td", { class: "mono", text: o.id }),
      el("td", { "data-label": "goal", text: o.goal }),
      el("td", {}, el("span", { class: "badge " + o.state, text: o.state })),
      el("td", { "data-label": "priority", text: String(o.priority) }),
      el("td", { class: "eta", "data-label": "ETA", text: eta(o, now) }),
      el("td", {}, live ? cancel : el("span", { class: "why", text: o.reason || o.put_down || "" })));
  });
  $("orders-table").tBodies[0].replaceChildren(...rows);
}

function eta(o, now) {
  if ((o.state === "planned" || o.state === "running") && typeof o.eta_s === "number") {
    const left = o.eta_s - now;
    return left > 0 ? `in ${left.toFixed(0)} s (at ${o.eta_s.toFixed(0)} s)` : `due (${o.eta_s.toFixed(0)} s)`;
  }
  if (o.state === "done" && typeof o.finished_s === "number") return `done at ${o.finished_s.toFixed(0)} s`;
  return o.state === "queued" ? "waiting to be planned" : "";
}

async function addOrder() {
  show("order-error", "");
  const deadline = $("order-deadline").value.trim();
  const body = { goal: $("goal").value, priority: Number($("order-priority").value || 0),
    robot: $("robot").value || null, deadline_s: deadline ? Number(deadline) : null };
  try {
    await api("/api/orders", body);
    fleet.open = true;
    await loadOrders();
  } catch (e) { show("order-error", e.message); }
}

async function cancelOrder(id) {
  show("order-error", "");
  try { await api(`/api/orders/${encodeURIComponent(id)}`, undefined, "DELETE"); await loadOrders(); }
  catch (e) { show("order-error", e.message); }
}

function onFleet(f) {
  fleet.now = f.now_s; fleet.at = performance.now();
  fleet.steps = f.steps || [];
  drawGantt();
}

function onFleetWorld(world) {
  fleet.robots = world.robots.map((r) => r.id);
  // the fleet's world on the map when it is the scenario on show and no single run goes on
  if (state.scenario === fleet.scenario && !(state.run && state.run.live)) {
    state.fleetWorld = true;
    setWorld(world);
  }
}

async function followOrders() {
  // the orders' live stream, for as long as the page is open (again after a cut)
  for (;;) {
    try {
      await streamEvents("/api/orders/events", (kind, data) => {
        if (kind === "order") reloadOrders();
        else if (kind === "fleet") onFleet(data);
        else if (kind === "world") onFleetWorld(data);
        else if (kind === "poses" && state.fleetWorld && !(state.run && state.run.live)) onPoses(data);
      });
    } catch (e) { /* the server went away: try again */ }
    await new Promise((r) => setTimeout(r, 2000));
  }
}

function drawGantt() {
  const g = $("gantt");
  const steps = fleet.steps;
  g.hidden = steps.length === 0;
  if (!steps.length) return;
  const robots = [...new Set([...fleet.robots, ...steps.map((s) => s.robot)])].sort();
  const W = Math.max(320, g.clientWidth || 600), row = 26, top = 18, left = 92, right = 10;
  const H = top + robots.length * row + 6;
  const now = fleetNow();
  const t0 = Math.min(...steps.map((s) => s.start_s));
  const t1 = Math.max(now, ...steps.map((s) => s.end_s)) + 1;
  const X = (t) => left + ((t - t0) / (t1 - t0)) * (W - left - right);
  g.setAttribute("viewBox", `0 0 ${W} ${H}`);
  g.setAttribute("height", String(H));
  const parts = [];
  const every = niceStep((t1 - t0) / 6);
  for (let t = Math.ceil(t0 / every) * every; t <= t1; t += every) {
    parts.push(svg("line", { class: "tick", x1: X(t), y1: top - 4, x2: X(t), y2: H }));
    parts.push(svg("text", { class: "axis", x: X(t), y: 11, "text-anchor": "middle" }, `${t.toFixed(0)} s`));
  }
  robots.forEach((r, i) => {
    const y = top + i * row;
    parts.push(svg("text", { class: "row-label", x: 4, y: y + row / 2 + 4 }, r));
    for (const s of steps.filter((x) => x.robot === r)) {
      const x = X(s.start_s), w = Math.max(2, X(s.end_s) - x);
      parts.push(svg("rect", { class: "bar " + s.state, x, y: y + 3, width: w, height: row - 8, rx: 3,
        fill: colorOf(r), "data-state": s.state, "data-orders": s.orders.join(" ") },
      ));
      if (w > 44) {
        parts.push(svg("text", { class: "bar-label " + s.state, x: x + 3, y: y + row / 2 + 3 },
          `${s.skill.replace("drive_to_station", "drive")} ${s.orders.join(",")}`.slice(0, Math.floor(w / 5.5))));
      }
    }
  });
  parts.push(svg("line", { class: "now", x1: X(now), y1: top - 6, x2: X(now), y2: H, "data-now": now.toFixed(1) }));
  parts.push(svg("text", { class: "now-label", x: Math.min(X(now) + 3, W - 30), y: top - 8 + 10 }, "now"));
  g.replaceChildren(...parts);
}

function niceStep(raw) {
  for (const s of [1, 2, 5, 10, 20, 30, 60, 120, 300, 600, 1800, 3600]) if (s >= raw) return s;
  return 7200;
}

setInterval(() => {
  // the "now" line and the ETAs move with the fleet's clock between its events
  if (fleet.steps.length) drawGantt();
  if (fleet.orders.length) renderOrders();
}, 500);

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
  window.addEventListener("resize", debounce(() => { drawMap(); drawGantt(); }, 150));
  $("order-add").addEventListener("click", addOrder);
  loadScenarios().then(reattach).then(loadFleet).then(followOrders)
    .catch((e) => show("upload-error", e.message));
  loadHistory();
});
