#!/usr/bin/env node
// Usage: node validate.js FILE [--json]
// Runs Khronos glTF-Validator on FILE (.gltf or .glb, external buffers and images resolved next to
// it) and prints the report's issues.numErrors on one line (with --json: the whole report).
// Exits 0 whenever a report was produced, whatever it says; 2 on a usage error or when the
// validator itself throws (a file it cannot read at all).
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
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 0,  // no limit
    externalResourceFunction: (uri) =>
      new Promise((resolve, reject) => {
        const resource = path.resolve(path.dirname(file), decodeURIComponent(uri));
        fs.readFile(resource, (err, data) => (err ? reject(err.toString()) : resolve(data)));
      }),
  });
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
