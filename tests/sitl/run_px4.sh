#!/usr/bin/env bash
# pymavlink as PX4: makes its own virtual environment (target/pymavlink-venv), installs
# pymavlink from PyPI into it, and runs px4_client.py. Exit 77 when pymavlink cannot be had
# here (no venv module, no PyPI). Usage: tests/sitl/run_px4.sh HOST:PORT LAT LON ALT_M
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
venv="${X2C_PYMAVLINK_VENV:-$root/target/pymavlink-venv}"
if ! "$venv/bin/python" -c "import pymavlink" 2>/dev/null; then
  python3 -m venv "$venv" >&2 && "$venv/bin/pip" install --quiet --disable-pip-version-check "pymavlink==2.4.50" >&2
fi
if ! "$venv/bin/python" -c "import pymavlink" 2>/dev/null; then
  echo "pymavlink is not available: python3 -m venv $venv or pip install pymavlink failed" >&2
  exit 77
fi
exec "$venv/bin/python" "$here/px4_client.py" "$@"
