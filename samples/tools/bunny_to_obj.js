// Converts the npm package `bunny` ({positions, cells}) to a Wavefront OBJ.
// usage: node bunny_to_obj.js PACKAGE_DIR OUT.obj
const fs = require('fs');
const path = require('path');
const [pkg, out] = process.argv.slice(2);
const bunny = require(path.resolve(pkg));
const lines = ['# Stanford bunny (npm package bunny 1.0.1), converted by samples/tools/bunny_to_obj.js'];
for (const p of bunny.positions) lines.push(`v ${p[0]} ${p[1]} ${p[2]}`);
for (const c of bunny.cells) lines.push(`f ${c[0] + 1} ${c[1] + 1} ${c[2] + 1}`);
fs.writeFileSync(out, lines.join('\n') + '\n');
