// Runs the Khronos glTF validator (npm gltf-validator) on an exported .glb: the file must
// have no errors and no warnings, and hold the animation and draw calls it should.
// node gltf_validator_test.mjs FILE.glb   (MOTIONOPT_VIEWER_DIR: experiments/viewer)
import { createRequire } from 'node:module';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';

const require = createRequire(join(process.env.MOTIONOPT_VIEWER_DIR, 'package.json'));
const validator = require('gltf-validator');
const report = await validator.validateBytes(new Uint8Array(readFileSync(process.argv[2])),
                                             { maxIssues: 100 });
let passed = 0, failed = 0;
function check(condition, what) {
  if (condition) { passed += 1; console.log(`ok: ${what}`); }
  else { failed += 1; console.log(`FAILED: ${what}`); }
}
for (const message of report.issues.messages) {
  console.log(`${message.severity === 0 ? 'error' : 'issue'}: ${message.code} ${message.pointer || ''}: ${message.message}`);
}
check(report.issues.numErrors === 0, `no validator errors (${report.issues.numErrors})`);
check(report.issues.numWarnings === 0, `no validator warnings (${report.issues.numWarnings})`);
check(report.info.animationCount === 1, `one animation (${report.info.animationCount})`);
check(report.info.drawCallCount > 0, `draw calls (${report.info.drawCallCount})`);
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
