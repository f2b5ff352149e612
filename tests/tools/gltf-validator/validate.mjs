// Validates one glTF or GLB file with the Khronos glTF Validator (the npm package pinned in
// package.json) and prints every issue of its report, one a line:
//   SEVERITY CODE POINTER: MESSAGE
// then a summary line. Exit status: 0 when the report has no error, 1 when it has errors, 2 when
// the validator cannot run (bad arguments, an unreadable file, a file it cannot parse at all).
//
// Usage: node validate.mjs FILE
import { readFile } from 'node:fs/promises';
import path from 'node:path';

const severities = ['error', 'warning', 'info', 'hint'];

function fail(message) {
  console.error(`validate.mjs: ${message}`);
  process.exit(2);
}

if (process.argv.length !== 3) fail('usage: node validate.mjs FILE');
const file = process.argv[2];

let validator;
try {
  validator = await import('gltf-validator');
} catch (error) {
  fail(`cannot load the gltf-validator package (${error.message}); ` +
       'run scripts/install-deps, which runs `npm ci` in tests/tools/gltf-validator');
}

let bytes;
try {
  bytes = new Uint8Array(await readFile(file));
} catch (error) {
  fail(`${file}: cannot be read: ${error.message}`);
}

let report;
try {
  report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 0,  // no limit: the whole report
    // Buffers a .gltf names by URI are read beside it; a .glb that LIVE writes names none.
    externalResourceFunction: (uri) =>
      readFile(path.resolve(path.dirname(file), decodeURIComponent(uri)))
        .then((data) => new Uint8Array(data)),
  });
} catch (error) {
  fail(`${file}: the validator could not read it: ${error}`);
}

const issues = report.issues;
for (const issue of issues.messages) {
  const severity = severities[issue.severity] ?? `severity ${issue.severity}`;
  const where = issue.pointer ? ` ${issue.pointer}` : '';
  console.log(`${severity} ${issue.code}${where}: ${issue.message}`);
}
console.log(`${file}: glTF Validator ${report.validatorVersion}: ${issues.numErrors} errors, ` +
            `${issues.numWarnings} warnings, ${issues.numInfos} infos, ${issues.numHints} hints` +
            (issues.truncated ? ' (truncated)' : ''));
process.exit(issues.numErrors > 0 ? 1 : 0);
