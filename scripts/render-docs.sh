#!/usr/bin/env bash
# Renders the README's pictures from the example scenes into docs/images/.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -p shadekit-cli
bin=target/release/shadekit
out=docs/images
mkdir -p "$out"
$bin render examples/scenes/demo.json -o "$out/demo.png" --aov ambient,diffuse,specular,emissive,normal,depth,washout --size 480x270
for scene in shading-modes components washout lights; do
  $bin render "examples/scenes/$scene.json" -o "$out/$scene.png"
done
$bin render examples/scenes/washout.json -o "$out/washout-mask.png" --aov washout
mv "$out/washout-mask.washout.png" "$out/washout.washout.png" && rm "$out/washout-mask.png"
$bin render examples/scenes/lights.json -o "$out/lights-textbook.png" --model textbook
