#!/usr/bin/env bash
# First command of the README: install what is missing, build the release
# preset, and render the default scene once per shading model into out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash cmake/deps.sh
cmake --preset release
cmake --build --preset release
mkdir -p out
for model in constant flat gouraud phong; do
  ./build/release/vkshade render scenes/default.json --shading "$model" -o "out/$model.png"
  echo "out/$model.png"
done
