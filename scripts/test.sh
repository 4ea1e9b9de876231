#!/usr/bin/env bash
# Sets up what is missing (scripts/setup.sh), then runs every test: linters, core, nodes over DDS.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
# Tests talk over loopback and shared memory only, whatever the shell's AVAR_DDS says.
# shellcheck disable=SC1091
AVAR_DDS=loopback source "$root/scripts/env.sh"
cd "$root"
python -m pytest -q -ra "$@"
