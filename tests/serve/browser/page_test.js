// The live page of `chop serve`, driven in headless Chromium as a person would: sign in
// with the token, add a request through the form and see it in the queue, let a
// simulated robot run, add an emergency while the robot cleans and see it preempt the
// cleaning on the page (the queue and the time axis). Keeps a screenshot of the end.
"use strict";
const { spawn } = require("node:child_process");
const fs = require("node:fs");
const os = require("node:os");
const path = require("node:path");
const readline = require("node:readline");
const puppeteer = require("puppeteer-core");
const { skip } = require("../../support/skip.js");

const source = process.env.CHOP_SOURCE_DIR || path.join(__dirname, "..", "..", "..");
const tool = process.env.CHOP_TOOL || path.join(source, "build", "release", "chop");
const chromium = process.env.CHROMIUM_PATH || "/usr/bin/chromium";
const shot = process.env.CHOP_SCREENSHOT || path.join(os.tmpdir(), "chop-serve-page.png");
const endShot = path.join(os.tmpdir(), "chop-serve-page-end.png");
const home = path.join(source, "examples", "home-dynamic");

function startServer(dir) {
  const args = ["serve", path.join(home, "domain.jshop"), path.join(home, "problem.jshop"),
    "--priorities", path.join(home, "home.priorities"), "--durations", path.join(home, "home.durations"),
    "--port", "0", "--token-file", path.join(dir, "token"), "--journal", path.join(dir, "journal")];
  const proc = spawn(tool, args, { stdio: ["ignore", "pipe", "inherit"] });
  return new Promise((resolve, reject) => {
    const lines = readline.createInterface({ input: proc.stdout });
    lines.on("line", line => {
      const m = /listening on (http:\/\/127\.0\.0\.1:\d+)/.exec(line);
      if (m) resolve({ proc, url: m[1], token: fs.readFileSync(path.join(dir, "token"), "utf8").trim() });
    });
    proc.on("exit", code => reject(new Error("chop serve stopped with " + code)));
  });
}

const sleep = ms => new Promise(r => setTimeout(r, ms));

async function main() {
  if (!fs.existsSync(chromium)) skip("no Chromium at " + chromium);
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "chop-page-"));
  const server = await startServer(dir);
  const api = async (method, route, body) => {
    const headers = { Authorization: "Bearer " + server.token };
    if (body) headers["Content-Type"] = "application/json";
    const r = await fetch(server.url + route, { method, headers, body: body ? JSON.stringify(body) : undefined });
    return { status: r.status, json: r.status === 204 ? null : await r.json() };
  };
  // The robot: claims an action, "runs" it for a moment, reports it done.
  let robotOn = false, robotStopped = false;
  const robot = (async () => {
    while (!robotStopped) {
      if (!robotOn) { await sleep(20); continue; }
      const a = await api("POST", "/actions/next");
      if (a.status === 204) { await sleep(50); continue; }
      await sleep(250);
      await api("POST", `/actions/${a.json.id}/done`);
    }
  })();
  const browser = await puppeteer.launch({
    executablePath: chromium, headless: true,
    args: ["--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
      "--disable-sync", "--no-first-run", "--window-size=1400,1000"],
  });
  const checks = [];
  const check = (ok, what) => { checks.push([ok, what]); console.log((ok ? "ok: " : "FAILED: ") + what); };
  let step = "the steps before the cancel";  // said when a wait times out
  let pageRef = null;
  try {
    const page = await browser.newPage();
    pageRef = page;
    await page.setViewport({ width: 1400, height: 1000 });
    const external = [];
    page.on("request", r => { if (!r.url().startsWith(server.url)) external.push(r.url()); });
    page.on("pageerror", e => console.log("page error: " + e.message));  // a script error, shown to explain a failure
    await page.goto(server.url + "/", { waitUntil: "load" });
    check(await page.$("form[action='/login']") !== null, "without the token the page asks for it");
    await page.type("input[name=token]", server.token);
    await Promise.all([page.waitForNavigation(), page.click("button[type=submit]")]);
    await page.waitForSelector("#task-kind option");
    await page.waitForFunction(() => document.querySelector("#conn").textContent === "live");
    const kinds = await page.$$eval("#task-kind option", os => os.map(o => o.textContent));
    check(kinds.some(k => k.startsWith("emergency_fall/1 (emergency)")), "the form offers the domain's tasks with their categories: " + kinds.join(", "));

    const choose = async name => {
      const value = await page.$$eval("#task-kind option", (os, n) => os.find(o => o.textContent.startsWith(n + "/")).value, name);
      await page.select("#task-kind", value);
    };
    await choose("send_water");
    await page.type("#task-args", "person1");
    await page.click("#submit");
    await page.waitForFunction(() => [...document.querySelectorAll("#queue tbody tr")].some(r => r.textContent.includes("(send_water person1)")));
    check(true, "the request added through the form appears in the queue");
    const row = await page.$eval("#queue tr[data-request='1']", r => r.textContent);
    check(row.includes("real-time"), "its row shows its category");

    robotOn = true;
    // Wait until the robot is cleaning (request 0), then the emergency.
    await page.waitForFunction(() => /for request 0/.test(document.querySelector("#running").textContent), { timeout: 60000 });
    check(true, "the robot runs the cleaning after the glass of water");
    await api("POST", "/world", { add: ["(on-floor person2)"] });
    await choose("emergency_fall");
    await page.type("#task-args", "person2");
    await page.click("#submit");
    await page.waitForFunction(() => {
      const r = document.querySelector("#queue tr[data-request='0'] .status");
      return r && /preempted 1/.test(r.textContent);
    }, { timeout: 60000 });
    check(true, "the queue shows the cleaning preempted");
    await page.waitForSelector("svg .preemption", { timeout: 30000 });
    check(true, "the time axis marks the preemption");
    await page.screenshot({ path: shot, fullPage: true });
    console.log("screenshot: " + shot);
    await page.waitForFunction(() => document.querySelector("#queue tr[data-request='2']").dataset.status === "done", { timeout: 60000 });
    const order = await api("GET", "/schedule");
    const rows = order.json.rows;
    check(rows[2].start < rows[0].finish || rows[0].status !== "done", "the emergency started before the cleaning finished");
    const bars = await page.$$eval("svg rect.action", rs => new Set(rs.map(r => r.getAttribute("fill"))).size);
    check(bars >= 3, "actions are drawn in their categories' colours (" + bars + " colours)");
    // Cancel a request with its button.
    step = "adding (open_tv tv) through the form";
    await choose("open_tv");
    await page.type("#task-args", "tv");
    robotOn = false;
    await sleep(400);
    await page.click("#submit");
    step = "waiting for request 3's cancel button";
    await page.waitForSelector("#queue tr[data-request='3'] button.cancel", { timeout: 60000 });
    // The queue is redrawn on every event: find and click the button in one step.
    await page.$eval("#queue tr[data-request='3'] button.cancel", b => b.click());
    step = "waiting for request 3 to show cancelled";
    await page.waitForFunction(() => document.querySelector("#queue tr[data-request='3']").dataset.status === "cancelled", { timeout: 60000 });
    check((await api("GET", "/requests/3")).json.status === "cancelled", "the cancel button cancels the request");
    robotOn = true;
    step = "waiting for the cleaning to be done";
    await page.waitForFunction(() => document.querySelector("#queue tr[data-request='0']").dataset.status === "done", { timeout: 60000 });
    await sleep(300);
    check(external.length === 0, "the page loads nothing from elsewhere" + (external.length ? ": " + external.join(" ") : ""));
    await page.screenshot({ path: endShot, fullPage: true });
    console.log("screenshot of the end: " + endShot);
  } catch (e) {
    const queue = await pageRef?.$eval("#queue", q => q.innerText).catch(() => "?");
    check(false, "the page did what a person expects: " + e.message + " (" + step + "); the queue: " + queue);
  } finally {
    robotStopped = true;
    await robot.catch(() => {});
    await browser.close();
    server.proc.kill("SIGTERM");
  }
  const failed = checks.filter(c => !c[0]).length;
  console.log(`${failed ? 0 : 1} passed, ${failed ? 1 : 0} failed`);
  process.exit(failed ? 1 : 0);
}

main().catch(e => { console.error(e); process.exit(1); });
