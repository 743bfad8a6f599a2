#!/usr/bin/env bash
# The goal-pose report over the 36 shared seats (docs/gps-report.md): runs roam-goalcheck
# with the service's defaults (every sit pair tried, 2 threads) once as the seats come and once
# under a random yaw + shift per seat, then renders every goal pose in the viewer (headless
# Chromium) and tiles the pictures into one contact sheet.
#   sdk/tools/report/goal_report.sh BUILD_DIR SHARED_DATA_DIR OUT_DIR
set -euo pipefail
build=$1 data=$2
out=$(mkdir -p "$3" && cd "$3" && pwd)  # absolute: Chromium opens file:// URLs of it
root=$(cd "$(dirname "$0")/../../.." && pwd)
mkdir -p "$out/poses" "$out/shots"
check="$build/sdk/roam-goalcheck --bundle $root/sdk/models/roam_default.roam --seats $data/seats --any-pair 1 --threads 2"
$check --out "$out/poses" --csv "$out/seats.csv" | tee "$out/seats.txt"
$check --random-transform 7 --csv "$out/seats_transformed.csv" | tee "$out/seats_transformed.txt"

chromium=$(command -v chromium || command -v chromium-browser)
shoot() {  # shoot GLB PNG TITLE
  local page; page=$(mktemp -d)
  node "$root/samples/viewer/build_page.mjs" --gltf "$1" --title "$3" --view front --out "$page" >/dev/null
  timeout 120 "$chromium" --headless --no-sandbox --disable-gpu --no-first-run --user-data-dir="$page/profile" \
    --virtual-time-budget=6000 --run-all-compositor-stages-before-draw --window-size=480,360 --screenshot="$2" \
    "file://$page/index.html" >/dev/null 2>&1
  rm -rf "$page"
}
for glb in "$out"/poses/*.glb; do
  name=$(basename "$glb" .glb)
  shoot "$glb" "$out/shots/$name.png" "$name"
done
# The sheet: a 6-column grid page of the shots, itself screenshotted.
sheet="$out/sheet.html"
{
  echo '<!doctype html><html><body style="margin:0;background:#1b1e24;display:grid;grid-template-columns:repeat(6,320px);gap:0">'
  for png in "$out"/shots/*.png; do echo "<img src=\"shots/$(basename "$png")\" width=320 height=240>"; done
  echo '</body></html>'
} >"$sheet"
rows=$(( ( $(ls "$out"/shots/*.png | wc -l) + 5 ) / 6 ))
timeout 120 "$chromium" --headless --no-sandbox --disable-gpu --no-first-run --user-data-dir="$out/profile" \
  --virtual-time-budget=3000 --window-size=1920,$((rows * 240)) --screenshot="$out/goal_contact_sheet.png" "file://$sheet" >/dev/null 2>&1
rm -rf "$out/profile"
python3 "$root/sdk/tools/report/goal_table.py" "$out/seats.csv" "$out/seats_transformed.csv" >"$out/table.md"
echo "wrote $out/goal_contact_sheet.png and $out/table.md"
