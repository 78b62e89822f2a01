#!/usr/bin/env node
// Black-box oracle for wrinkle's tangent generation: the reference MikkTSpace (npm `mikktspace`,
// Mikkelsen's algorithm compiled to WebAssembly), run on unindexed triangles.
//
// Usage: node mikktspace_oracle.js POSITIONS NORMALS UVS OUT [--time]
//   POSITIONS, NORMALS: raw little-endian float32, 3 per corner (3 corners per triangle)
//   UVS: raw float32, 2 per corner, passed through unchanged (glTF convention, v down)
//   OUT: receives the reference's raw float32 xyzw per corner, w as MikkTSpace reports it
//        (negate it for glTF's convention)
// --time prints the wall time of loading the module and of generateTangents, as JSON on stdout.
'use strict';

const fs = require('fs');

function readFloats(path) {
  const bytes = fs.readFileSync(path);
  // Copy into an aligned buffer: a Buffer's byteOffset need not be a multiple of 4.
  const floats = new Float32Array(bytes.length / 4);
  new Uint8Array(floats.buffer).set(bytes);
  return floats;
}

function main(argv) {
  const args = argv.filter((a) => a !== '--time');
  const time = args.length !== argv.length;
  if (args.length !== 4) {
    process.stderr.write('usage: node mikktspace_oracle.js POSITIONS NORMALS UVS OUT [--time]\n');
    return 2;
  }
  const [positionsPath, normalsPath, uvsPath, outPath] = args;
  const t0 = process.hrtime.bigint();
  const { generateTangents } = require('mikktspace');
  const t1 = process.hrtime.bigint();
  const positions = readFloats(positionsPath);
  const normals = readFloats(normalsPath);
  const uvs = readFloats(uvsPath);
  const corners = positions.length / 3;
  if (normals.length !== corners * 3 || uvs.length !== corners * 2 || corners % 3 !== 0) {
    process.stderr.write(`inconsistent sizes: ${positions.length} ${normals.length} ${uvs.length}\n`);
    return 2;
  }
  const t2 = process.hrtime.bigint();
  const tangents = generateTangents(positions, normals, uvs);
  const t3 = process.hrtime.bigint();
  if (tangents.length !== corners * 4) {
    process.stderr.write(`reference returned ${tangents.length} floats, expected ${corners * 4}\n`);
    return 1;
  }
  fs.writeFileSync(outPath, Buffer.from(tangents.buffer, tangents.byteOffset, tangents.byteLength));
  if (time) {
    const ms = (a, b) => Number(b - a) / 1e6;
    process.stdout.write(JSON.stringify({
      triangles: corners / 3,
      loadModuleMs: ms(t0, t1),
      generateMs: ms(t2, t3),
      loadAndGenerateMs: ms(t0, t1) + ms(t2, t3),
    }) + '\n');
  }
  return 0;
}

process.exitCode = main(process.argv.slice(2));
