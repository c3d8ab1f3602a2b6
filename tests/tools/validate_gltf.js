// Runs the Khronos glTF validator (npm gltf-validator) on .glb files, for test_gltf_validator.cpp:
//   node validate_gltf.js VALIDATOR_PREFIX FILE...
// Prints one line per file ("NAME: errors E warnings W infos I hints H") and each issue; exits 1
// when any file has an error, 2 when the validator cannot be loaded or fails.
const fs = require('fs');
const path = require('path');

let validator;
try {
  validator = require(path.join(path.resolve(process.argv[2]), 'node_modules', 'gltf-validator'));
} catch (e) {
  console.error('cannot load gltf-validator from ' + process.argv[2] + ': ' + e.message);
  process.exit(2);
}
const severity = ['error', 'warning', 'info', 'hint'];
(async () => {
  let failed = false;
  for (const file of process.argv.slice(3)) {
    const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {uri: file, maxIssues: 100});
    const issues = report.issues;
    console.log(`${path.basename(file)}: errors ${issues.numErrors} warnings ${issues.numWarnings} infos ${issues.numInfos} hints ${issues.numHints}`);
    for (const m of issues.messages) console.log(`  ${severity[m.severity]} ${m.code} ${m.pointer || ''}: ${m.message}`);
    if (issues.numErrors > 0) failed = true;
  }
  process.exit(failed ? 1 : 0);
})().catch((e) => {
  console.error(e);
  process.exit(2);
});
