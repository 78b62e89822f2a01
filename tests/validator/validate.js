#!/usr/bin/env node
// Usage: node validate.js FILE [--json]
// Runs Khronos glTF-Validator on FILE (.gltf or .glb, external buffers and images resolved next to
// it) and prints the report's issues.numErrors on one line (with --json: the whole report).
// Exits 0 whenever the file was judged, whatever the verdict; 2 on a usage error or an unreadable
// file. Bytes the validator refuses outright (not glTF at all: it throws instead of reporting)
// count as 1 error, with its reason on stderr.
'use strict';
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

async function main() {
  const args = process.argv.slice(2);
  const json = args.includes('--json');
  const files = args.filter((a) => a !== '--json');
  if (files.length !== 1) {
    console.error('usage: node validate.js FILE [--json]');
    return 2;
  }
  const file = path.resolve(files[0]);
  const bytes = new Uint8Array(fs.readFileSync(file));
  let report;
  try {
    report = await validator.validateBytes(bytes, {
      uri: path.basename(file),
      maxIssues: 0,  // no limit
      externalResourceFunction: (uri) =>
        new Promise((resolve, reject) => {
          const resource = path.resolve(path.dirname(file), decodeURIComponent(uri));
          fs.readFile(resource, (err, data) => (err ? reject(err.toString()) : resolve(data)));
        }),
    });
  } catch (err) {
    console.error(`validate.js: ${files[0]}: the validator refused it: ${err}`);
    console.log(json ? JSON.stringify({refused: String(err)}) : 1);
    return 0;
  }
  if (json) {
    console.log(JSON.stringify(report, null, 2));
  } else {
    console.log(report.issues.numErrors);
  }
  return 0;
}

main().then(
  (code) => process.exit(code),
  (err) => {
    console.error(`validate.js: ${err}`);
    process.exit(2);
  });
