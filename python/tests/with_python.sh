#!/bin/sh
# with_python.sh PREFERRED FALLBACK ARGS...: runs PREFERRED ARGS... if PREFERRED is an
# executable (the OpenSim venv's python3, .ci/run), else FALLBACK ARGS...
preferred="$1"
fallback="$2"
shift 2
if [ -x "$preferred" ]; then exec "$preferred" "$@"; fi
exec "$fallback" "$@"
