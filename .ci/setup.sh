#!/usr/bin/env bash
# Installs what Zoetrope needs on a Debian/Ubuntu machine, only what is
# missing, and says nothing when everything is already there.
#   - Mesa's software Vulkan (lavapipe): headless GPU rendering without a GPU
#   - ALSA headers + pkg-config: kira's audio backend (cpal) builds against them
#   - Xvfb, xauth, xdotool, ImageMagick: the window tests (a virtual display,
#     simulated clicks, screenshots)
set -euo pipefail

packages=(
  mesa-vulkan-drivers libvulkan1
  libasound2-dev pkg-config
  xvfb xauth xdotool imagemagick
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]})); then
  if ! command -v apt-get >/dev/null 2>&1; then
    echo "setup: please install these packages with your package manager: ${missing[*]}" >&2
    exit 1
  fi
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  echo "setup: installing ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

if ! command -v cargo >/dev/null 2>&1; then
  echo "setup: Rust is not installed; get it from https://rustup.rs and run this again" >&2
  exit 1
fi
for component in rustfmt clippy; do
  if ! cargo "${component/rustfmt/fmt}" --version >/dev/null 2>&1; then
    if command -v rustup >/dev/null 2>&1; then
      rustup component add "$component" >/dev/null
    else
      echo "setup: the Rust component $component is missing" >&2
      exit 1
    fi
  fi
done

# wgpu and Mesa want a private runtime directory; headless machines often
# have none.
if [ -z "${XDG_RUNTIME_DIR:-}" ] || [ ! -d "$XDG_RUNTIME_DIR" ]; then
  export XDG_RUNTIME_DIR="/tmp/zoetrope-runtime-$(id -u)"
  mkdir -p "$XDG_RUNTIME_DIR" && chmod 700 "$XDG_RUNTIME_DIR"
fi
export LIBGL_ALWAYS_SOFTWARE="${LIBGL_ALWAYS_SOFTWARE:-1}"
