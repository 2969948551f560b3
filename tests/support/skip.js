// The one way a JavaScript test skips (C++: skip.h, Python: skip.py, shell: skip.sh): a
// missing prerequisite exits with CTest's skip code 77, but under CI=true, where every
// prerequisite is installed, with 1, failing the run.
//
//   const { skip } = require("../../support/skip.js");
//   if (!fs.existsSync(chromium)) skip("no Chromium at " + chromium);
"use strict";

function skip(why) {
  const failing = process.env.CI === "true";
  console.log("skipped: " + why + (failing ? " (CI=true: a skip fails the run)" : ""));
  process.exit(failing ? 1 : 77);
}

module.exports = { skip };
