#include "serve/page.h"

namespace chop::serve {

namespace {
std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}
}  // namespace

std::string login_page_html(const std::string& note) {
  return R"(<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>chop serve: sign in</title>
<style>body{font:16px system-ui,sans-serif;margin:4em auto;max-width:30em}input{font:inherit;width:100%;margin:.5em 0}#note{color:#c62828}</style></head>
<body><h1>chop serve</h1><p>This robot's page needs an access token: a viewer's, a caregiver's or an admin's.</p>
)" + (note.empty() ? std::string() : "<p id=\"note\">" + html_escape(note) + "</p>\n") +
         R"(<form method="post" action="/login"><label>Token <input name="token" type="password" autocomplete="off" autofocus></label>
<button type="submit">Open the page</button></form></body></html>
)";
}

}  // namespace chop::serve

namespace chop::serve {

// One self-contained page: no external URL. It reads the state from the API (the
// cookie set at sign-in authenticates it) and follows /events to draw the time axis.
const std::string& live_page_html() {
  static const std::string page = R"PAGE(<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>chop serve: the robot, live</title>
<meta name="viewport" content="width=device-width, initial-scale=1">
<style>
:root{--emergency:#d62728;--real-time:#1f77b4;--daily:#2ca02c;--other:#7f7f7f}
body{font:14px system-ui,sans-serif;margin:0;background:#fafafa;color:#222}
header{background:#263238;color:#fff;padding:.6em 1em;display:flex;gap:2em;align-items:baseline}
#who{margin-left:auto}[hidden]{display:none!important}
header h1{font-size:1.2em;margin:0}
#conn.down{color:#ff8a80}
main{display:grid;grid-template-columns:minmax(0,3fr) minmax(0,2fr);gap:1em;padding:1em}
section{background:#fff;border:1px solid #ddd;border-radius:6px;padding:.6em .8em}
section h2{font-size:1em;margin:.2em 0 .6em}
#axis-section{grid-column:1 / span 2}
table{border-collapse:collapse;width:100%}
th,td{text-align:left;padding:.25em .4em;border-bottom:1px solid #eee;vertical-align:top}
.cat{display:inline-block;padding:0 .4em;border-radius:3px;color:#fff;font-size:.85em}
.status-done{color:#2e7d32}.status-impossible{color:#c62828}.status-cancelled{color:#999}.status-running{font-weight:bold}
.reason{color:#c62828;font-size:.85em}
#plan ul{list-style:none;margin:0;padding-left:1.1em}#plan>ul{padding-left:0}
#plan li.running{font-weight:bold}#plan li.done{color:#999;text-decoration:line-through}#plan small{color:#777}
#log{font:12px ui-monospace,monospace;max-height:14em;overflow:auto;margin:0;padding:0;list-style:none}
#form-error{color:#c62828;white-space:pre;font:12px ui-monospace,monospace}
form{display:flex;gap:.5em;flex-wrap:wrap;align-items:center}
svg text{font:11px system-ui,sans-serif}
.legend span{margin-right:1em}
</style></head>
<body>
<header><h1>chop serve</h1><span>robot time <b id="clock">0</b> s</span><span id="conn">connecting…</span><span id="counts"></span>
<span id="who"></span><form id="logout" method="post" action="/logout"><button type="submit">Sign out</button></form></header>
<main>
<section id="axis-section"><h2>Time axis</h2>
<div class="legend"><span>● arrival</span><span>▭ waiting</span><span style="color:var(--emergency)">■ emergency</span><span style="color:var(--real-time)">■ real-time</span><span style="color:var(--daily)">■ daily</span><span>✕ failure</span><span>▼ preemption</span><span>| replan</span></div>
<svg id="axis" width="100%" height="80" role="img" aria-label="time axis"></svg></section>
<section><h2>Queue</h2>
<form id="add"><label>Task <select id="task-kind"></select></label>
<label>Arguments <input id="task-args" placeholder="person1" size="14"></label>
<button id="submit" type="submit">Add request</button></form>
<div id="form-error"></div>
<table id="queue"><thead><tr><th>#</th><th>Task</th><th>Category</th><th>Status</th><th>Arrival</th><th>Start</th><th>Finish</th><th></th></tr></thead><tbody></tbody></table></section>
<section><h2>Current plan</h2><div id="running"></div><div id="plan"></div>
<h2>Events</h2><ul id="log"></ul></section>
</main>
<script>
"use strict";
const state = {requests: [], byId: {}, totals: null, kinds: [], plan: {steps: [], running: null, plans: []}, events: [], now: 0, actions: [], marks: []};
// Who is signed in (GET /me): what the role may not do is not shown.
const me = {role: "", name: "", may: []};
const may = what => me.may.includes(what);
// The axis labels come from the server (GET /axis), by the rule of chop run's page.
const ticks = {end: null, values: [], asked: null};
const open = {};  // request -> the action running for it: {start, text}
const el = id => document.getElementById(id);
const esc = s => String(s).replace(/[&<>"']/g, c => ({"&":"&amp;","<":"&lt;",">":"&gt;","\"":"&quot;","'":"&#39;"}[c]));
const fmt = t => t === null || t === undefined ? "" : Number(t).toFixed(1);
const color = cat => ({emergency: "var(--emergency)", "real-time": "var(--real-time)", daily: "var(--daily)"}[cat] || "var(--other)");

// A call of the API; a network failure is status 0 with the browser's reason.
async function api(method, path, body) {
  const opts = {method, headers: {}};
  if (body !== undefined) { opts.headers["Content-Type"] = "application/json"; opts.body = JSON.stringify(body); }
  try {
    const r = await fetch(path, opts);
    const text = await r.text();
    return {status: r.status, json: text && (r.headers.get("Content-Type") || "").startsWith("application/json") ? JSON.parse(text) : null};
  } catch (e) {
    return {status: 0, json: null, reason: String(e)};
  }
}
const failure = r => r.json && r.json.error ? r.json.error.rendered : r.status ? "HTTP " + r.status : "no answer: " + r.reason;

async function refresh() {
  const [q, p, t] = await Promise.all([api("GET", "/requests"), api("GET", "/plan"), api("GET", "/schedule")]);
  if (q.status === 200) {
    state.requests = q.json.requests;
    state.byId = Object.fromEntries(state.requests.map(r => [r.id, r]));
  }
  if (p.status === 200) state.plan = p.json;
  if (t.status === 200) state.totals = t.json;
  draw();
}
let pending = null;
let drawnQueue = "";  // the queue's rows as last drawn
function refreshSoon() { if (!pending) pending = setTimeout(() => { pending = null; refresh(); }, 100); }

function category(r) { const q = state.byId[r]; return q ? q.category : ""; }

function onEvent(e) {
  state.events.push(e);
  if (state.events.length > 5000) state.events.shift();
  state.now = Math.max(state.now, e.time);
  const m = /^(start|finish|fail)\s+(\(.*?\))/.exec(e.text);
  if (e.kind === "start") open[e.request] = {start: e.time, text: m ? m[2] : e.text};
  if ((e.kind === "finish" || e.kind === "fail") && open[e.request]) {
    const a = open[e.request];
    state.actions.push({request: e.request, start: a.start, end: e.time, text: a.text, failed: e.kind === "fail"});
    delete open[e.request];
  }
  if (["arrive", "preempt", "replan", "fail", "impossible", "cancel", "done"].includes(e.kind))
    state.marks.push({kind: e.kind, request: e.request, time: e.time});
  const li = document.createElement("li");
  li.textContent = fmt(e.time) + "  " + e.text;
  li.dataset.kind = e.kind;
  el("log").prepend(li);
  while (el("log").children.length > 200) el("log").lastChild.remove();
  refreshSoon();
}

// The labels for an axis to `end` (rounded up to the second, so one answer serves a
// second of redraws); the axis is redrawn when they come.
async function askTicks(end) {
  const want = Math.ceil(end);
  if (ticks.end === want || ticks.asked === want) return;
  ticks.asked = want;
  const r = await api("GET", "/axis?end=" + want);
  if (r.status === 200) { ticks.end = want; ticks.values = r.json.ticks; drawAxis(); }
  if (ticks.asked === want) ticks.asked = null;
}

function drawAxis() {
  const svg = el("axis");
  const rows = state.requests.slice(-60);
  const first = rows.length ? rows[0].id : 0;
  const width = svg.clientWidth || 900, label = 190, top = 22, rowH = 18;
  const end = Math.max(10, state.now, ...state.requests.map(r => r.finish || 0));
  const x = t => label + (width - label - 10) * t / end;
  let s = "";
  askTicks(end);
  for (const t of ticks.values.filter(t => t <= end))
    s += `<line x1="${x(t)}" x2="${x(t)}" y1="${top - 6}" y2="${top + rows.length * rowH}" stroke="#eee"/><text class="tick" x="${x(t)}" y="${top - 9}" text-anchor="middle" fill="#888">${t}</text>`;
  for (const m of state.marks) if (m.kind === "replan") s += `<line class="replan" x1="${x(m.time)}" x2="${x(m.time)}" y1="${top - 4}" y2="${top}" stroke="#555"/>`;
  rows.forEach((r, i) => {
    const y = top + i * rowH;
    s += `<text x="4" y="${y + 12}">${esc(r.id + " " + r.task).slice(0, 34)}</text>`;
    const waitEnd = r.start !== null ? r.start : (r.finish !== null ? r.finish : state.now);
    s += `<rect class="waiting" x="${x(r.arrival)}" y="${y + 5}" width="${Math.max(0, x(waitEnd) - x(r.arrival))}" height="6" fill="none" stroke="#bbb"/>`;
    s += `<circle class="arrival" cx="${x(r.arrival)}" cy="${y + 8}" r="3" fill="#333"/>`;
  });
  const rowOf = r => r - first;
  const bar = (a, cls) => {
    const i = rowOf(a.request);
    if (i < 0 || i >= rows.length) return "";
    const y = top + i * rowH;
    return `<rect class="${cls}" data-request="${a.request}" x="${x(a.start)}" y="${y + 2}" width="${Math.max(1, x(a.end) - x(a.start))}" height="12" fill="${color(category(a.request))}" opacity="${a.failed ? 0.45 : 0.9}"><title>${esc(a.text)}</title></rect>`;
  };
  for (const a of state.actions) s += bar(a, "action");
  for (const [r, a] of Object.entries(open)) s += bar({request: Number(r), start: a.start, end: Math.max(state.now, a.start + 0.1), text: a.text}, "action running");
  for (const m of state.marks) {
    const i = rowOf(m.request);
    if (i < 0 || i >= rows.length) continue;
    const y = top + i * rowH;
    if (m.kind === "fail") s += `<text class="failure" x="${x(m.time)}" y="${y + 13}" text-anchor="middle" fill="#c62828">✕</text>`;
    if (m.kind === "preempt") s += `<text class="preemption" x="${x(m.time)}" y="${y + 2}" text-anchor="middle" fill="#ef6c00">▼</text>`;
  }
  svg.setAttribute("height", top + rows.length * rowH + 8);
  svg.innerHTML = s;
}

// One part of the plan as a nested list: the request's task, its methods, its actions
// (struck through when done, bold while running: the running action is the first part's).
function planTree(part, first) {
  const nodes = part.plan.tree.nodes;
  const item = id => {
    const n = nodes[id];
    if (n.primitive) {
      const cls = n.step !== null && n.step <= part.executed ? "done"
        : first && n.step === part.executed + 1 && state.plan.running ? "running" : "";
      return `<li class="${cls}" data-step="${n.step}">${esc(n.task)}</li>`;
    }
    return `<li>${esc(n.task)} <small>${esc(n.method)}${n.branch ? " · " + esc(n.branch) : ""}</small><ul>${n.children.map(item).join("")}</ul></li>`;
  };
  return part.requests.map((r, k) => `<ul data-request="${r}"><li><small>for request ${r}</small><ul>${part.roots[k].map(item).join("")}</ul></li></ul>`).join("");
}

function draw() {
  el("clock").textContent = fmt(state.now);
  const c = {waiting: 0, running: 0, done: 0, impossible: 0, cancelled: 0};
  for (const r of state.requests) c[r.status]++;
  // Finished requests leave the queue after a while (retired); the totals still count them.
  const t = state.totals;
  if (t) Object.assign(c, {done: t.done, impossible: t.impossible, cancelled: t.cancelled});
  el("counts").textContent = Object.entries(c).map(([k, v]) => v + " " + k).join(" · ") +
    (t && t.retired ? ` (${t.retired} finished earlier, not in the queue)` : "");
  const body = el("queue").tBodies[0];
  const rows = state.requests.slice(-200).reverse().map(r => `<tr data-request="${r.id}" data-status="${r.status}">
    <td>${r.id}</td><td>${esc(r.task)}${r.reason ? `<div class="reason">${esc(r.reason)}</div>` : ""}</td>
    <td>${r.category ? `<span class="cat" style="background:${color(r.category)}">${esc(r.category)}</span>` : ""}</td>
    <td class="status status-${r.status}">${r.status}${r.preemptions ? " (preempted " + r.preemptions + "×)" : ""}</td>
    <td>${fmt(r.arrival)}</td><td>${fmt(r.start)}</td><td>${fmt(r.finish)}</td>
    <td>${may("cancel") && (r.status === "waiting" || r.status === "running") ? `<button class="cancel" data-request="${r.id}">Cancel</button>` : ""}</td></tr>`).join("");
  // Redrawn only when it changed: a click on a cancel button must find the button it pressed.
  if (rows !== drawnQueue) { body.innerHTML = rows; drawnQueue = rows; }
  const run = state.plan.running;
  el("running").innerHTML = run ? `Running: <b>${esc(run.action)}</b> for request ${run.request}` : "The robot is idle.";
  el("plan").innerHTML = (state.plan.plans || []).map((part, k) => planTree(part, k === 0)).join("");
  drawAxis();
}

el("queue").addEventListener("click", async ev => {
  const b = ev.target.closest("button.cancel");
  if (!b) return;
  const r = await api("DELETE", "/requests/" + b.dataset.request);
  el("form-error").textContent = r.status === 200 ? "" : "cancelling request " + b.dataset.request + ": " + failure(r);
  refresh();
});

el("add").addEventListener("submit", async ev => {
  ev.preventDefault();
  const kind = state.kinds[el("task-kind").value];
  const args = el("task-args").value.trim();
  const task = "(" + kind.name + (args ? " " + args : "") + ")";
  const r = await api("POST", "/requests", {task});
  el("form-error").textContent = r.status === 201 ? "" : failure(r);
  if (r.status === 201) el("task-args").value = "";
  refresh();
});

async function start() {
  const w = await api("GET", "/me");
  if (w.status === 200) Object.assign(me, w.json);
  el("who").textContent = me.role ? `signed in: ${me.name} (${me.role})` : "";
  el("who").dataset.role = me.role;
  el("add").hidden = !may("submit");
  const k = await api("GET", "/task-kinds");
  if (k.status === 200) {
    state.kinds = k.json.kinds.slice().sort((a, b) => (a.rank || 99) - (b.rank || 99) || a.name.localeCompare(b.name));
    el("task-kind").innerHTML = state.kinds.map((t, i) => `<option value="${i}">${esc(t.name)}/${t.arity}${t.category ? " (" + esc(t.category) + ")" : ""}</option>`).join("");
  }
  await refresh();
  const source = new EventSource("/events");
  source.onopen = () => { el("conn").textContent = "live"; el("conn").className = ""; };
  source.onerror = () => { el("conn").textContent = "reconnecting…"; el("conn").className = "down"; };
  source.onmessage = m => onEvent(JSON.parse(m.data));
  setInterval(() => { if (Object.keys(open).length) { state.now += 0.5; drawAxis(); el("clock").textContent = fmt(state.now); } }, 500);
}
start();
</script></body></html>
)PAGE";
  return page;
}

}  // namespace chop::serve
