#!/usr/bin/env bash
# The optimize report in a browser: a tiny optimize (a texture, an emitter's radiance, a
# translation and a rotation, with references; 24x24, 4 iterations of ReSTIR), then index.html in
# headless Chromium. Passes when the page loads, its script runs (the slider's label is set), the
# browser logs no console message (errors and uncaught exceptions are logged as CONSOLE lines),
# every image, SVG and file the page links exists, and every SVG is well-formed XML with a <title>.
# Usage: report_in_chromium.sh BUILD_DIR. Exit 77 (skipped) when chromium is not installed.
set -euo pipefail
cli=$(cd "$1" && pwd)/apps/psdr-restir
if ! command -v chromium >/dev/null; then
  echo "chromium is not installed (scripts/setup.sh installs it); skipped"
  exit 77
fi
work=$(mktemp -d)
browser=""
cleanup() {
  # Chromium starts helper processes: end the whole process group this script started, by its id.
  if [ -n "$browser" ] && kill -0 "$browser" 2>/dev/null; then kill -- "-$browser" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
cd "$work"

python3 - <<'EOF'
import json
def scene(tex, radiance, z, angle):
    return {"camera": {"eye": [0, 0, 2], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y_deg": 28, "width": 24, "height": 24},
            "materials": {"canvas": {"type": "diffuse", "albedo": {"texture": tex}}},
            "shapes": [{"name": "canvas", "type": "rectangle", "size": [1, 1], "material": "canvas"},
                       {"name": "fill", "type": "rectangle", "size": [2, 2], "emitter": {"radiance": [0.5, 0.5, 0.5]},
                        "transform": {"translate": [0, 0, z], "rotate": {"axis": [1, 0, 0], "angle_deg": angle}}},
                       {"name": "spot", "type": "rectangle", "size": [0.1, 0.1], "emitter": {"radiance": radiance, "exponent": 4},
                        "transform": {"translate": [0.6, 0.4, 1.2], "rotate": {"axis": [1, 0, 0], "angle_deg": 180}}}]}
json.dump(scene("start.exr", [100, 100, 100], 2.5, 180), open("scene.json", "w"))
json.dump(scene("true.exr", [150, 120, 150], 2.3, 175), open("target.json", "w"))
json.dump({"scene": "scene.json", "target_scene": "target.json", "target_spp": 16,
           "parameters": [{"name": "canvas.albedo", "lr": 0.05}, {"name": "spot.radiance", "lr": 5},
                          {"name": "fill.translate", "lr": 0.01}, {"name": "fill.rotate", "lr": 0.5}],
           "reference": {"canvas.albedo": "target_scene", "spot.radiance": "target_scene",
                         "fill.translate": "target_scene", "fill.rotate": "target_scene"},
           "iterations": 4, "method": "restir", "burn_in": 2, "spp": 1, "candidates": 2, "snapshot_every": 2},
          open("config.json", "w"), indent=1)
EOF
oiiotool --pattern constant:color=0.5,0.5,0.5 8x8 3 -d float -o start.exr
oiiotool --pattern noise:type=uniform:min=0.1:max=0.9 8x8 3 -d float -o true.exr
"$cli" optimize config.json -o out --threads 2 2> optimize.log || { cat optimize.log; exit 1; }

# setsid: chromium and its helpers in a process group of their own, whose id is $browser.
setsid timeout -k 5 120 chromium --headless --no-sandbox --disable-gpu --user-data-dir="$work/profile" \
  --enable-logging=stderr --v=0 --virtual-time-budget=5000 --dump-dom "file://$work/out/index.html" \
  > dom.html 2> chromium.log &
browser=$!
status=0
wait "$browser" || status=$?
browser=""
if [ "$status" -ne 0 ]; then
  echo "FAIL: chromium exited with status $status"; grep -v dbus chromium.log | tail -n 20; exit 1
fi

python3 - "$work/out" dom.html chromium.log <<'EOF'
import os, re, sys, urllib.parse, xml.etree.ElementTree as ET
out, dom, log = sys.argv[1], open(sys.argv[2]).read(), open(sys.argv[3]).read()
failures = []
if "<h1>psdr-restir optimize</h1>" not in dom:
    failures.append("the page did not load (no <h1> in the DOM)")
# The script sets the slider's label: snapshots 0, 2 and 4, the latest shown.
if "iteration 4 (3 of 3)</span>" not in dom:
    failures.append("the snapshot slider's script did not run (label not set)")
console = [line for line in log.splitlines() if ":CONSOLE" in line]
failures += ["console: " + line for line in console]
links = re.findall(r'(?:src|href)="([^"]+)"', dom)
for link in links:
    path = os.path.join(out, urllib.parse.unquote(link.split("#")[0]))
    if not os.path.isfile(path):
        failures.append("linked file missing: " + link)
svgs = [l for l in links if l.endswith(".svg")]
for expected in ["loss.svg", "plots/parameter_error.svg", "plots/spot.radiance.svg", "plots/fill.translate.svg", "plots/fill.rotate.svg"]:
    if expected not in svgs:
        failures.append("the page does not show " + expected)
for svg in svgs:
    try:
        root = ET.parse(os.path.join(out, urllib.parse.unquote(svg))).getroot()
        title = root.find("{http://www.w3.org/2000/svg}title")
        if title is None or not (title.text or "").strip():
            failures.append(svg + ": no <title>")
    except (ET.ParseError, OSError) as e:
        failures.append(svg + ": " + str(e))
images = [l for l in links if l.endswith(".png")]
if not any(l.startswith("snapshots/") and "/view0.png" in l for l in images):
    failures.append("no view snapshot on the page")
for f in failures:
    print("FAIL:", f)
print(f"{len(links)} links ({len(svgs)} SVG, {len(images)} PNG), {len(console)} console messages")
sys.exit(1 if failures else 0)
EOF
