#!/usr/bin/env bash
# The whole test suite: formatting, lints, docs, every test, and a build of
# the benches and fuzz targets so they never rot. Installs what is missing first.
set -euo pipefail
cd "$(dirname "$0")/.."
source .ci/setup.sh

echo "== cargo fmt --check"
cargo fmt --all --check
echo "== cargo clippy"
cargo clippy --workspace --all-targets --quiet -- -D warnings
echo "== cargo clippy, the engine alone (its shadows feature off: Meadow turns it on)"
cargo clippy -p zoetrope --all-targets --quiet -- -D warnings
echo "== cargo doc (warnings are errors: broken links, docs on private items)"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --quiet
echo "== cargo test"
cargo test --workspace --quiet
echo "== hello_sprite example, headless"
out="$(mktemp -d)"
root="$(pwd)"
(cd "$out" && cargo run --quiet --manifest-path "$root/Cargo.toml" --example hello_sprite -- --headless)
test -s "$out/hello_sprite.png"
rm -rf "$out"
echo "== stress example, headless, a short run"
cargo run --quiet --example stress -- --sprites 1000 --frames 10 --headless | grep -q "^stress: 1000 sprites, mean"
echo "== cargo bench --no-run"
cargo bench --workspace --no-run --quiet
echo "== the fuzz targets build (they are their own workspace, on nightly)"
if cargo +nightly --version >/dev/null 2>&1; then
  (cd fuzz && cargo +nightly check --quiet --bins)
else
  echo "no nightly toolchain here: the fuzz targets are not checked"
fi
echo "== all checks passed"
