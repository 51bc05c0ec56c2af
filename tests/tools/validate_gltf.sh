#!/usr/bin/env bash
# Runs the Khronos glTF validator (npm package gltf-validator, installed into
# tests/tools/node_modules by `npm ci --prefix tests/tools`) on every FILE and
# fails when any file has an error or a warning. Infos and hints are printed
# but do not fail. External buffers/images are resolved beside each file.
#
# Usage: tests/tools/validate_gltf.sh FILE.gltf|FILE.glb...
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
if [[ $# -eq 0 ]]; then
  echo "usage: $0 FILE.gltf|FILE.glb..." >&2
  exit 2
fi
if [[ ! -f "$here/node_modules/gltf-validator/index.js" ]]; then
  echo "$0: gltf-validator is not installed; run: npm ci --prefix $here" >&2
  exit 2
fi
NODE_PATH="$here/node_modules" exec node - "$@" <<'JS'
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

async function validate(file) {
  const full = path.resolve(file);
  const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(full)), {
    uri: path.basename(full),
    maxIssues: 0,
    externalResourceFunction: (uri) => new Promise((resolve, reject) => {
      const p = path.resolve(path.dirname(full), decodeURIComponent(uri));
      fs.readFile(p, (err, data) => err ? reject(err.toString()) : resolve(new Uint8Array(data)));
    }),
  });
  const issues = report.issues;
  const bad = issues.numErrors + issues.numWarnings;
  console.log(`${file}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ` +
              `${issues.numInfos} infos, ${issues.numHints} hints`);
  for (const m of issues.messages) {
    const level = ['error', 'warning', 'info', 'hint'][m.severity] || String(m.severity);
    if (m.severity <= 1 || process.env.VERBOSE) {
      console.log(`  ${level} ${m.code} ${m.pointer || ''}: ${m.message}`);
    }
  }
  return bad === 0;
}

(async () => {
  let ok = true;
  for (const f of process.argv.slice(2)) {
    try {
      if (!(await validate(f))) ok = false;
    } catch (e) {
      console.log(`${f}: validator could not read the file: ${e}`);
      ok = false;
    }
  }
  process.exit(ok ? 0 : 1);
})();
JS
