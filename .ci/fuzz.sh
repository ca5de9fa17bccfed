#!/usr/bin/env bash
# Runs every loader's libFuzzer target for SECONDS each (default 60) on the
# nightly toolchain, corpora under fuzz/corpus/TARGET (seeded from the
# shipped assets and tests/hostile). Installs cargo-fuzz when missing.
# Not part of .ci/run: CI's 90 minutes go to the test suite. A crash
# leaves its input in fuzz/artifacts/TARGET and fails the script.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
if ! cargo +nightly --version >/dev/null 2>&1; then
  echo "fuzz: needs a nightly toolchain (rustup toolchain install nightly)" >&2
  exit 1
fi
if ! cargo +nightly fuzz --version >/dev/null 2>&1; then
  cargo install cargo-fuzz --quiet
fi
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp/zoetrope-runtime-$(id -u)}"
mkdir -p "$XDG_RUNTIME_DIR" && chmod 700 "$XDG_RUNTIME_DIR"

seed() { # seed TARGET FILES...
  local dir="fuzz/corpus/$1"; shift
  mkdir -p "$dir"
  for f in "$@"; do [ -f "$f" ] && cp -n "$f" "$dir/" || true; done
}
seed script assets/meadow/*.script tests/hostile/script-*
seed anim assets/meadow/*.anim tests/hostile/anim-*
seed floor assets/meadow/*.floor assets/orchard/*.floor tests/hostile/floor-*
seed commands assets/walkthrough.replay assets/orchard/walkthrough.replay tests/hostile/commands-*
seed indexed_png assets/meadow/sky.png assets/meadow/river.png tests/hostile/indexed-*
seed ilbm tests/hostile/ilbm-*
seed model assets/orchard/*.glb tests/hostile/model-*
seed sound assets/meadow/*.wav assets/meadow/*.ogg tests/hostile/sound-*

for target in script anim floor commands indexed_png ilbm sound model; do
  echo "== fuzz $target for ${seconds}s"
  (cd fuzz && cargo +nightly fuzz run "$target" "corpus/$target" -- \
    -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=5 -print_final_stats=1 2>&1) \
    | grep -E "^(#[0-9]+.*DONE|stat::number_of_executed_units|stat::peak_rss|==[0-9]+==|SUMMARY|Done )" || true
  if [ -n "$(ls -A "fuzz/artifacts/$target" 2>/dev/null)" ]; then
    echo "fuzz: $target crashed; inputs in fuzz/artifacts/$target" >&2
    exit 1
  fi
done
echo "== fuzzing found nothing"
