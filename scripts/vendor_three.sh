#!/usr/bin/env bash
# Installs three.js into viewer/node_modules from the npm registry, exactly as
# viewer/package-lock.json pins it (npm ci checks its integrity hash). The viewer page loads
# viewer/node_modules/three/build/three.min.js; nothing is copied by hand.
set -euo pipefail
cd "$(dirname "$0")/../viewer"
command -v npm >/dev/null || { echo "vendor_three.sh: npm not found" >&2; exit 1; }
want=$(node -p 'require("./package-lock.json").packages["node_modules/three"].version')
have=$(node -p 'require("./node_modules/three/package.json").version' 2>/dev/null || true)
[ "$want" = "$have" ] && [ -f node_modules/three/build/three.min.js ] && exit 0
npm ci --no-audit --no-fund --loglevel=error
test -f node_modules/three/build/three.min.js
echo "three.js $(node -p 'require("./node_modules/three/package.json").version') in viewer/node_modules"
