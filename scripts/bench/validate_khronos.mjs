// Runs the Khronos glTF-Validator (npm gltf-validator, its JS API) on each file named on the
// command line, resolving external resources beside the file, and prints one JSON line per file:
// {"file", "ms" (validation time, resources included, after the module has loaded), "numErrors",
// "numWarnings", "codes" (the Error codes)}. Used by scripts/bench/validate.
import { readFile } from "node:fs/promises";
import path from "node:path";
import { createRequire } from "node:module";

const require = createRequire(process.env.GLTF_VALIDATOR_DIR + "/");
const validator = require("gltf-validator");

for (const file of process.argv.slice(2)) {
  const dir = path.dirname(file);
  const start = process.hrtime.bigint();
  const bytes = new Uint8Array(await readFile(file));
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 0,
    externalResourceFunction: (uri) => readFile(path.resolve(dir, decodeURIComponent(uri))).then((b) => new Uint8Array(b)),
  });
  const ms = Number(process.hrtime.bigint() - start) / 1e6;
  const codes = [...new Set(report.issues.messages.filter((m) => m.severity === 0).map((m) => m.code))].sort();
  console.log(JSON.stringify({ file, ms, numErrors: report.issues.numErrors, numWarnings: report.issues.numWarnings, codes }));
}
