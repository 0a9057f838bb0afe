# Shared by scripts/app and scripts/test: installs what a fresh clone needs. Sourced, not run.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

need() { command -v "$1" >/dev/null 2>&1 || { echo "chahan: '$1' is required ($2)" >&2; exit 1; }; }
need cargo "install Rust from https://rustup.rs"
need node "install Node.js 20 or newer"
need npm "install Node.js 20 or newer"

if command -v rustup >/dev/null 2>&1 && ! rustup target list --installed 2>/dev/null | grep -q '^wasm32-unknown-unknown$'; then
  echo "chahan: adding the wasm32-unknown-unknown target" >&2
  rustup target add wasm32-unknown-unknown >&2
fi

# npm ci only when the lock file changed since the last install.
stamp="web/node_modules/.chahan-lock"
if [ ! -f "$stamp" ] || ! cmp -s web/package-lock.json "$stamp"; then
  echo "chahan: installing the web app's packages (npm ci)" >&2
  (cd web && npm ci --no-audit --no-fund >&2)
  cp web/package-lock.json "$stamp"
fi
