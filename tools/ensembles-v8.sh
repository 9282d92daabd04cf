#!/bin/bash
# The v8 ensembles: tools/ensembles.sh v8 (kept under this name for the commands of the README
# and the notes of 2026-12-24).
exec "$(dirname "$0")/ensembles.sh" v8 "$@"
