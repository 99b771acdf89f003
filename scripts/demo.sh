#!/bin/sh
# Installs and builds everything (scripts/setup.sh), then runs libibl's main job on its built-in
# default: `python3 -m ibl demo`. Extra arguments go to the demo (e.g. --out DIR).
set -eu
cd "$(dirname "$0")/.."
scripts/setup.sh build
PYTHONPATH="$(pwd)/build/python${PYTHONPATH:+:$PYTHONPATH}" exec /usr/bin/python3 -m ibl demo "$@"
