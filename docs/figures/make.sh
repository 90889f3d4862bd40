#!/usr/bin/env bash
# Regenerates the figures shown in the README from the bundled examples:
# every PNG, the σ and Q-map SVGs, one grasp picture as SVG, and the interactive view.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release --locked -q
# The release binary just built (CARGO_TARGET_DIR if set, as cargo itself places it).
bin="${CARGO_TARGET_DIR:-target}/release/grasplan"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for ex in bulb bottle mug mug_allegro box_franka bottle_barrett; do
  # Exit code 3 (a task no grasp holds) still writes every figure.
  # The bulb also ranks every grasp by ε (its Q-against-ε plots).
  rank=(); [ "$ex" = bulb ] && rank=(--rank-by eps)
  "$bin" plan "examples/$ex.toml" "${rank[@]}" --figures "$tmp/$ex" --png-compression high >/dev/null || [ $? -eq 3 ]
  rm -rf "docs/figures/$ex"
  mkdir -p "docs/figures/$ex"
  cp "$tmp/$ex"/*.png "$tmp/$ex"/sigma-*.svg "$tmp/$ex"/qmap-*.svg "$tmp/$ex/view.html" "docs/figures/$ex/"
  first=$(ls "$tmp/$ex"/grasp-*-oblique.svg | head -1)
  cp "$first" "docs/figures/$ex/"
done
