#!/usr/bin/env bash
# Builds the viewer bundle that `motionopt view` inlines into its HTML page:
# installs the pinned npm packages (package-lock.json) and bundles src/ with three.js into
# one JavaScript file. Usage: experiments/viewer/build.sh [OUTPUT_JS]
# (default: experiments/viewer/dist/viewer.bundle.js). Needs npm and node >= 18; the browser
# tests' playwright-core needs node >= 20.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
out="${1:-$here/dist/viewer.bundle.js}"
cd "$here"
if ! command -v npm >/dev/null 2>&1; then
  echo "viewer/build.sh: npm not found (Debian: apt-get install nodejs npm)" >&2
  exit 1
fi
# npm ci only when the installed packages are missing or older than the lock file.
if [ ! -x node_modules/.bin/esbuild ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  npm ci --no-audit --no-fund --loglevel=error
fi
mkdir -p "$(dirname "$out")"
node_modules/.bin/esbuild src/main.js --bundle --minify --format=iife --target=es2020 \
  --log-level=warning --outfile="$out"
echo "viewer bundle: $out"
