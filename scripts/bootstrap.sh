#!/usr/bin/env bash
# Make .venv with the pinned dependencies (requirements.lock) and the system libraries for off-screen
# rendering. Idempotent: does nothing when the lock file has not changed since the last run.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-python3}
stamp=.venv/.bootstrapped
want=$(sha256sum requirements.lock pyproject.toml | sha256sum | cut -c1-16)

if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ]; then
  exit 0
fi

# Off-screen VTK rendering (pyvista) needs OSMesa; install it where we are allowed to.
if ! ldconfig -p 2>/dev/null | grep -q libOSMesa; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    echo "bootstrap: installing libosmesa6 (off-screen rendering)"
    (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libosmesa6 >/dev/null) \
      || echo "bootstrap: could not install libosmesa6; 3D renders will be skipped with a message"
  else
    echo "bootstrap: libosmesa6 missing and not root; 3D renders will be skipped with a message"
  fi
fi

if [ ! -x .venv/bin/python ]; then
  echo "bootstrap: creating .venv"
  "$PY" -m venv .venv
fi
echo "bootstrap: installing pinned dependencies"
.venv/bin/pip install -q --disable-pip-version-check -r requirements.lock
.venv/bin/pip install -q --disable-pip-version-check --no-deps -e .
echo "$want" > "$stamp"
