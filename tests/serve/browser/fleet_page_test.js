// The live page with several robots (examples/carehome: r1, r2, r3), over HTTPS, in
// headless Chromium: a viewer signs in while three simulated robots (each with its own
// robot credential, asking {"robot": NAME}) work through the morning's requests, and sees
// one lane per robot with the actions each ran, the robot that serves each request in the
// queue, and each robot's running action. Keeps a screenshot.
"use strict";
const fs = require("node:fs");
const os = require("node:os");
const path = require("node:path");
const puppeteer = require("puppeteer-core");
const { skip } = require("../../support/skip.js");
const { chromium, exampleArgs, makeCertificate, spkiHash, startServer, request } = require("./support.js");

const shot = process.env.CHOP_FLEET_SCREENSHOT || path.join(os.tmpdir(), "chop-serve-fleet-page.png");
const robots = ["r1", "r2", "r3"];
const sleep = ms => new Promise(r => setTimeout(r, ms));

async function main() {
  if (!fs.existsSync(chromium)) skip("no Chromium at " + chromium);
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "chop-fleet-page-"));
  const tls = makeCertificate(dir);
  if (!tls) skip("the openssl tool is missing");
  const server = await startServer(dir, tls, exampleArgs("carehome", "carehome.priorities", "carehome.durations"), robots);
  const api = (method, route, body, who = "caregiver") => request(server.url + route, method, server.token[who], body, tls.pem);
  let stopped = false;
  // Each robot claims its own actions with its own credential and "runs" each for 300 ms.
  const workers = robots.map(async r => {
    while (!stopped) {
      const a = await api("POST", "/actions/next", { robot: r }, r);
      if (a.status === 204) { await sleep(50); continue; }
      if (a.status !== 200 || a.json.robot !== r) throw new Error(`${r}: POST /actions/next ${a.status} ${JSON.stringify(a.json)}`);
      await sleep(300);
      await api("POST", `/actions/${a.json.id}/done`, undefined, r);
    }
  });
  const browser = await puppeteer.launch({
    executablePath: chromium, headless: true,
    args: ["--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
      "--disable-sync", "--no-first-run", "--window-size=1400,1000", "--ignore-certificate-errors-spki-list=" + spkiHash(tls.pem)],
  });
  const checks = [];
  const check = (ok, what) => { checks.push([ok, what]); console.log((ok ? "ok: " : "FAILED: ") + what); };
  try {
    const page = await browser.newPage();
    await page.setViewport({ width: 1400, height: 1000 });
    page.on("pageerror", e => console.log("page error: " + e.message));
    await page.goto(server.url + "/?token=" + server.token.viewer, { waitUntil: "load" });
    await page.waitForFunction(() => document.querySelector("#conn").textContent === "live");
    await page.waitForFunction(n => document.querySelectorAll("#lanes text.lane").length === n, { timeout: 30000 }, robots.length);
    const lanes = await page.$$eval("#lanes text.lane", ts => ts.map(t => t.textContent));
    check(JSON.stringify(lanes) === JSON.stringify(robots), "one lane per robot: " + lanes.join(", "));
    await api("POST", "/requests", { task: "(bring tea ben)" });
    await api("POST", "/world", { add: ["(on-floor anna)"] });
    await api("POST", "/requests", { task: "(emergency_fall anna)" });
    await page.waitForFunction(() => /r\d: Running/.test(document.querySelector("#running").textContent), { timeout: 30000 });
    check(true, "the plan's section names the robot of each running action");
    // Wait until every request is done, then read the lanes and the queue.
    await page.waitForFunction(() => {
      const rows = [...document.querySelectorAll("#queue tbody tr")];
      return rows.length >= 5 && rows.every(r => r.dataset.status === "done");
    }, { timeout: 90000 });
    await sleep(300);
    const drawn = await page.$$eval("#lanes rect.lane-action", rs => rs.map(r => r.dataset.robot));
    const laneRobots = [...new Set(drawn)].sort();
    check(laneRobots.length >= 2 && laneRobots.every(r => robots.includes(r)), "the lanes draw actions of several robots: " + laneRobots.join(", "));
    const schedule = (await api("GET", "/schedule")).json.rows;
    const rows = await page.$$eval("#queue tbody tr", trs => trs.map(t => [Number(t.dataset.request), t.querySelector("td.robot").textContent]));
    const want = Object.fromEntries(schedule.map(r => [r.request, r.robots.join(", ")]));
    const wrong = rows.filter(([id, shown]) => want[id] !== shown);
    check(rows.length === schedule.length && wrong.length === 0,
      "the queue shows which robot served each request: " + rows.map(([id, r]) => id + " " + r).join("; ") + (wrong.length ? " (wrong: " + JSON.stringify(wrong) + ")" : ""));
    const ran = await api("GET", "/schedule");
    const lift = ran.json.rows.find(r => r.task === "(emergency_fall anna)");
    const fallBars = await page.$$eval("#lanes rect.lane-action", (rs, id) => rs.filter(r => r.dataset.request === String(id)).map(r => r.dataset.robot), lift.request);
    check(fallBars.length > 0 && fallBars.every(r => lift.robots.includes(r)), `the emergency's actions are in the lane of ${lift.robots.join(", ")}, the robot that served it`);
    await page.screenshot({ path: shot, fullPage: true });
    console.log("screenshot: " + shot);
  } catch (e) {
    check(false, "the page shows the robots: " + e.message);
  } finally {
    stopped = true;
    await Promise.all(workers.map(w => w.catch(e => check(false, String(e)))));
    await browser.close();
    server.proc.kill("SIGTERM");
  }
  const failed = checks.filter(c => !c[0]).length;
  console.log(`${failed ? 0 : 1} passed, ${failed ? 1 : 0} failed`);
  process.exit(failed ? 1 : 0);
}

main().catch(e => { console.error(e); process.exit(1); });
