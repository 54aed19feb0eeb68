// Validates glTF/GLB files with the Khronos glTF-Validator, offline.
// Usage: node validate_gltf.cjs FILE...   Prints one JSON line per file: {file, errors, warnings, infos, messages}.
// Exits 1 when any file has an error.
const fs = require('fs');
const validator = require('gltf-validator');

async function main() {
  let failed = false;
  for (const file of process.argv.slice(2)) {
    const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
      maxIssues: 50,
      externalResourceFunction: () => Promise.reject(new Error('external resources are not allowed')),
    });
    const issues = report.issues;
    const messages = issues.messages.filter((m) => m.severity === 0).map((m) => `${m.code}: ${m.message} (${m.pointer})`);
    console.log(JSON.stringify({file, errors: issues.numErrors, warnings: issues.numWarnings, infos: issues.numInfos, messages}));
    if (issues.numErrors > 0) failed = true;
  }
  process.exit(failed ? 1 : 0);
}

main().catch((e) => {
  console.error(String(e));
  process.exit(2);
});
