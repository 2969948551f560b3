// What the browser tests of `chop serve` share: the certificate, the credentials, the
// server on an example, and calls over HTTPS checked against the test's own certificate.
"use strict";
const { spawn, spawnSync } = require("node:child_process");
const crypto = require("node:crypto");
const fs = require("node:fs");
const https = require("node:https");
const path = require("node:path");
const readline = require("node:readline");

const source = process.env.CHOP_SOURCE_DIR || path.join(__dirname, "..", "..", "..");
const tool = process.env.CHOP_TOOL || path.join(source, "build", "release", "chop");
const chromium = process.env.CHROMIUM_PATH || "/usr/bin/chromium";

// An example's files for `chop serve`: examples/NAME's domain, problem, priorities, durations.
function exampleArgs(name, priorities, durations) {
  const dir = path.join(source, "examples", name);
  return [path.join(dir, "domain.jshop"), path.join(dir, "problem.jshop"), "--priorities", path.join(dir, priorities),
    "--durations", path.join(dir, durations)];
}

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

// The server on `example` (exampleArgs()) over HTTPS, with a caregiver's, a viewer's and
// each robot's credential (token.robot is the first robot's).
function startServer(dir, tls, example, robots = ["r1"]) {
  const tokens = path.join(dir, "tokens");
  const token = { caregiver: newCredential(tokens, "caregiver", "nurse"), viewer: newCredential(tokens, "viewer", "hall") };
  for (const r of robots) token[r] = newCredential(tokens, "robot", r);
  token.robot = token[robots[0]];
  const args = ["serve", ...example,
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

module.exports = { source, tool, chromium, exampleArgs, makeCertificate, spkiHash, newCredential, startServer, request };
