#!/usr/bin/env bash
# Runs the demo game, Meadow (arguments go to it). Installs what is missing first.
set -euo pipefail
cd "$(dirname "$0")/.."
source .ci/setup.sh
cargo run --release --quiet -p meadow -- "$@"
