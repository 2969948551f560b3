// The live page of `chop serve`, over HTTPS with the test's own certificate, driven in
// headless Chromium as a person would: sign in with a caregiver's token, add a request
// through the form and see it in the queue, let a simulated robot (with a robot's token)
// run, add an emergency while the robot cleans and see it preempt the cleaning on the
// page (the queue and the time axis, whose labels are round), cancel a request; then
// sign out and in as a viewer, who sees no form and no cancel button. Keeps screenshots.
"use strict";
const { spawn, spawnSync } = require("node:child_process");
const crypto = require("node:crypto");
const fs = require("node:fs");
const https = require("node:https");
const os = require("node:os");
const path = require("node:path");
const readline = require("node:readline");
const puppeteer = require("puppeteer-core");

const source = process.env.CHOP_SOURCE_DIR || path.join(__dirname, "..", "..", "..");
const tool = process.env.CHOP_TOOL || path.join(source, "build", "release", "chop");
const chromium = process.env.CHROMIUM_PATH || "/usr/bin/chromium";
const shot = process.env.CHOP_SCREENSHOT || path.join(os.tmpdir(), "chop-serve-page.png");
const endShot = path.join(os.tmpdir(), "chop-serve-page-end.png");
const home = path.join(source, "examples", "home-dynamic");

// A self-signed certificate for 127.0.0.1, made with the openssl tool.
function makeCertificate(dir) {
  const cert = path.join(dir, "cert.pem"), key = path.join(dir, "key.pem");
  const r = spawnSync("openssl", ["req", "-x509", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes",
    "-keyout", key, "-out", cert, "-days", "2", "-subj", "/CN=chop serve page test", "-addext", "subjectAltName=IP:127.0.0.1"]);
  if (r.error || r.status !== 0) return null;
  return { cert, key, pem: fs.readFileSync(cert) };
}

// Chromium trusts this certificate's key, and only it: the SHA-256 of its public key.
function spkiHash(pem) {
  const der = new crypto.X509Certificate(pem).publicKey.export({ type: "spki", format: "der" });
  return crypto.createHash("sha256").update(der).digest("base64");
}

function newCredential(tokens, role, name) {
  const r = spawnSync(tool, ["serve", "--new-credential", role, name, "--tokens", tokens], { encoding: "utf8" });
  if (r.status !== 0) throw new Error("--new-credential " + role + ": " + r.stderr);
  return r.stdout.trim();
}

function startServer(dir, tls) {
  const tokens = path.join(dir, "tokens");
  const token = { caregiver: newCredential(tokens, "caregiver", "nurse"), viewer: newCredential(tokens, "viewer", "hall"),
    robot: newCredential(tokens, "robot", "r1") };
  const args = ["serve", path.join(home, "domain.jshop"), path.join(home, "problem.jshop"),
    "--priorities", path.join(home, "home.priorities"), "--durations", path.join(home, "home.durations"),
    "--port", "0", "--tokens", tokens, "--journal", path.join(dir, "journal"), "--tls-cert", tls.cert, "--tls-key", tls.key];
  const started = Date.now();  // about when the server's clock starts (robot time 0)
  const proc = spawn(tool, args, { stdio: ["ignore", "pipe", "inherit"] });
  return new Promise((resolve, reject) => {
    const lines = readline.createInterface({ input: proc.stdout });
    lines.on("line", line => {
      const m = /listening on (https:\/\/127\.0\.0\.1:\d+)/.exec(line);
      if (m) resolve({ proc, url: m[1], token, started });
    });
    proc.on("exit", code => reject(new Error("chop serve stopped with " + code)));
  });
}

// One call over HTTPS, checking the server's certificate against the test's own.
function request(url, method, token, body, ca) {
  return new Promise((resolve, reject) => {
    const data = body ? JSON.stringify(body) : "";
    const headers = { Authorization: "Bearer " + token, "Content-Length": Buffer.byteLength(data) };
    if (body) headers["Content-Type"] = "application/json";
    const req = https.request(url, { method, headers, ca }, res => {
      let text = "";
      res.on("data", d => { text += d; });
      res.on("end", () => resolve({ status: res.statusCode, json: text ? JSON.parse(text) : null }));
    });
    req.on("error", reject);
    req.end(data);
  });
}

// Empty when the labels are round: from 0, in equal steps of 1, 2 or 5 times a power of ten.
function roundTicksProblem(ticks) {
  if (ticks.length < 2) return "fewer than two ticks: " + ticks.join(", ");
  if (ticks[0] !== 0) return "the first tick is " + ticks[0];
  const step = ticks[1], mantissa = step / Math.pow(10, Math.floor(Math.log10(step) + 1e-12));
  if (![1, 2, 5].some(m => Math.abs(mantissa - m) < 1e-9)) return "step " + step + " is not 1, 2 or 5 times a power of ten";
  const off = ticks.findIndex((t, k) => Math.abs(t - k * step) > 1e-9 * Math.max(1, t));
  return off < 0 ? "" : "tick " + off + " is " + ticks[off] + ", not " + off * step;
}

const sleep = ms => new Promise(r => setTimeout(r, ms));

async function main() {
  if (!fs.existsSync(chromium)) {
    console.log("skipped: no Chromium at " + chromium);
    process.exit(process.env.CI === "true" ? 1 : 77);
  }
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "chop-page-"));
  const tls = makeCertificate(dir);
  if (!tls) {
    console.log("skipped: the openssl tool is missing");
    process.exit(process.env.CI === "true" ? 1 : 77);
  }
  const server = await startServer(dir, tls);
  // The robot's calls with the robot's token; the caregiver's with the caregiver's.
  const api = (method, route, body, role = "caregiver") => request(server.url + route, method, server.token[role], body, tls.pem);
  const robotApi = (method, route) => api(method, route, undefined, "robot");
  // The robot: claims an action, "runs" it for a moment, reports it done.
  let robotOn = false, robotStopped = false;
  const robot = (async () => {
    while (!robotStopped) {
      if (!robotOn) { await sleep(20); continue; }
      const a = await robotApi("POST", "/actions/next");
      if (a.status === 204) { await sleep(50); continue; }
      await sleep(250);
      await robotApi("POST", `/actions/${a.json.id}/done`);
    }
  })();
  const browser = await puppeteer.launch({
    executablePath: chromium, headless: true,
    args: ["--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
      "--disable-sync", "--no-first-run", "--window-size=1400,1000",
      // Trusts the test's certificate by its key (Chromium honours this with a profile of
      // its own, which puppeteer gives it); every other certificate is checked as usual.
      "--ignore-certificate-errors-spki-list=" + spkiHash(tls.pem)],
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
    await page.type("input[name=token]", server.token.caregiver);
    await Promise.all([page.waitForNavigation(), page.click("button[type=submit]")]);
    await page.waitForSelector("#task-kind option");
    await page.waitForFunction(() => document.querySelector("#conn").textContent === "live");
    check(page.url().startsWith("https://"), "the page is served over HTTPS: " + page.url());
    check(await page.$eval("#who", w => w.textContent) === "signed in: nurse (caregiver)", "the page says who is signed in");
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
    // Find and click the button in one script run: $eval takes two round trips, between
    // which a redraw of the queue could replace the button it found.
    await page.evaluate(() => document.querySelector("#queue tr[data-request='3'] button.cancel").click());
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
    // The axis's end at 3 to 8 s past a multiple of 10 (a world change then, the robot
    // idle): tenths of it are no round numbers (the page once labelled 0, 1, 3, 4, 6, ...
    // over 14 s), and the labels must still be round.
    step = "checking the time axis's labels";
    robotOn = false;
    await sleep(300);
    const since = () => (Date.now() - server.started) / 1000;
    // On a fast machine the run so far may take under 10 s: wait for 13 s then.
    if (since() < 13) await sleep((13 - since()) * 1000);
    else if (since() % 10 < 3 || since() % 10 >= 8) await sleep(((13 - since() % 10) % 10) * 1000);
    const changed = since();
    await api("POST", "/world", { delete: ["(blocked kitchen)"] });
    await page.waitForFunction(t => Number(document.querySelector("#clock").textContent) >= t, { timeout: 30000 }, changed - 0.5);
    await sleep(300);  // the labels for the new end
    const clock = Number(await page.$eval("#clock", c => c.textContent));
    const ticks = await page.$$eval("svg text.tick", ts => ts.map(t => Number(t.textContent)));
    const tickProblem = roundTicksProblem(ticks);
    check(clock > 10 && clock % 10 > 2 && clock % 10 < 9 && tickProblem === "",
      `over ${clock} s the time axis is labelled at round steps: ` + ticks.join(", ") + (tickProblem ? " (" + tickProblem + ")" : ""));

    // A viewer watches: no form, no cancel button, but the same queue and axis.
    step = "signing out and in as a viewer";
    robotOn = false;
    await api("POST", "/requests", { task: "(open_tv tv)" });
    await Promise.all([page.waitForNavigation(), page.click("#logout button")]);
    check(await page.$("form[action='/login']") !== null, "signing out leads back to the sign-in form");
    await page.type("input[name=token]", server.token.viewer);
    await Promise.all([page.waitForNavigation(), page.click("button[type=submit]")]);
    await page.waitForFunction(() => document.querySelector("#who").textContent === "signed in: hall (viewer)");
    await page.waitForSelector("#queue tr[data-status='waiting']");
    check(await page.$eval("#add", f => f.hidden && getComputedStyle(f).display === "none"), "a viewer sees no form to add a request");
    check((await page.$$("#queue button.cancel")).length === 0, "a viewer sees no cancel button, though a request waits");
    check((await page.$$("svg text.tick")).length >= 2, "a viewer sees the time axis");
    check((await api("POST", "/requests", { task: "(open_tv tv)" }, "viewer")).status === 403, "a viewer's token cannot add a request");
    // A robot's token opens no page.
    await page.click("#logout button");
    await page.waitForSelector("input[name=token]");
    await page.type("input[name=token]", server.token.robot);
    await Promise.all([page.waitForNavigation(), page.click("button[type=submit]")]);
    const note = await page.$eval("#note", n => n.textContent).catch(() => "");
    check(/has the role robot/.test(note), "a robot's token is refused the page: " + note);
  } catch (e) {
    const queue = await pageRef?.$eval("#queue", q => q.innerText).catch(() => "?");
    const said = await pageRef?.$eval("#form-error", f => f.textContent).catch(() => "?");
    check(false, "the page did what a person expects: " + e.message + " (" + step + "); the page's error line: '" + said + "'; the queue: " + queue);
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
