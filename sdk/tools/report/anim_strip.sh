#!/usr/bin/env bash
# A video-like strip of one approach-and-sit (docs/animation.md): roam_host animate on the
# bundled chair, the viewer page opened paused on every 30th frame (index.html#frame=N) in
# headless Chromium, the shots tiled into one PNG.
#   sdk/tools/report/anim_strip.sh BUILD_DIR OUT_DIR     (writes OUT_DIR/approach_strip.png)
set -euo pipefail
build=$1
out=$(mkdir -p "$2" && cd "$2" && pwd)  # absolute: Chromium opens file:// URLs of it
root=$(cd "$(dirname "$0")/../../.." && pwd)
seat="$root/sdk/data/seats/blendswap-cc-0-antiquechair.obj"
"$build/samples/host/roam_host" animate --object "$seat" --start 1.2,2.8 --frames 300 \
  --out "$out/anim.json" --gltf "$out/anim.gltf"
node "$root/samples/viewer/build_page.mjs" --gltf "$out/anim.gltf" --seat "$seat" --view side \
  --title "approach and sit" --out "$out/page" >/dev/null
chromium=$(command -v chromium || command -v chromium-browser)
mkdir -p "$out/shots"
frames=(0 30 60 90 120 150 180 210 240 270)
for f in "${frames[@]}"; do
  timeout 120 "$chromium" --headless --no-sandbox --disable-gpu --no-first-run --user-data-dir="$out/profile" \
    --virtual-time-budget=6000 --run-all-compositor-stages-before-draw --window-size=400,400 \
    --screenshot="$out/shots/$(printf %03d "$f").png" "file://$out/page/index.html#frame=$f" >/dev/null 2>&1
done
sheet="$out/strip.html"
{
  echo '<!doctype html><html><body style="margin:0;background:#1b1e24;display:grid;grid-template-columns:repeat(5,300px);gap:0;font:14px sans-serif;color:#ddd">'
  for f in "${frames[@]}"; do
    echo "<div style=\"position:relative\"><img src=\"shots/$(printf %03d "$f").png\" width=300 height=300><span style=\"position:absolute;left:6px;bottom:6px\">frame $f</span></div>"
  done
  echo '</body></html>'
} >"$sheet"
timeout 120 "$chromium" --headless --no-sandbox --disable-gpu --no-first-run --user-data-dir="$out/profile" \
  --virtual-time-budget=3000 --window-size=1500,600 --screenshot="$out/approach_strip.png" "file://$sheet" >/dev/null 2>&1
rm -rf "$out/profile"
echo "wrote $out/approach_strip.png"
