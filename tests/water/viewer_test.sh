#!/usr/bin/env bash
# Starts its own X server (Xvfb), runs glint-water-viewer in a real window with validation on, takes a
# screenshot of the screen with xwd while the viewer shows its frame, and checks that it shows water.
# A 64 x 64 simulation grid, as in water_frames_test.sh: the run took 17 s here against 26 s at the
# viewer's default 128.
# usage: viewer_test.sh GLINT_WATER_VIEWER WATER_CHECK OUTPUT_DIR
set -euo pipefail
viewer=$1 check=$2 out=$3
width=640 height=360
rm -rf "$out" && mkdir -p "$out"

# -displayfd: Xvfb picks a free display and writes its number to the given descriptor.
exec 3> "$out/display"
Xvfb -displayfd 3 -screen 0 ${width}x${height}x24 -nolisten tcp > "$out/xvfb.log" 2>&1 &
xvfb=$!
exec 3>&-
trap 'kill $xvfb 2>/dev/null || true; [[ -n ${viewer_pid:-} ]] && kill $viewer_pid 2>/dev/null || true' EXIT
for _ in $(seq 100); do [[ -s $out/display ]] && break; sleep 0.1; done
[[ -s $out/display ]] || { echo "viewer_test: Xvfb did not start"; cat "$out/xvfb.log"; exit 1; }
export DISPLAY=:$(cat "$out/display")

"$viewer" --validate --width $width --height $height --grid 64 --frames 41 --screenshot-frame 40 --marker "$out/shown" &
viewer_pid=$!
for _ in $(seq 1200); do
  [[ -e $out/shown ]] && break
  kill -0 $viewer_pid 2>/dev/null || break
  sleep 0.1
done
[[ -e $out/shown ]] || { echo "viewer_test: the viewer never showed its frame"; wait $viewer_pid; exit 1; }
xwd -root -silent -out "$out/window.xwd"
rm -f "$out/shown"  # the viewer holds frame 40 until this, then draws its last frame and exits
wait $viewer_pid
viewer_pid=
"$check" window "$out/window.xwd" $width $height "$out/window.png"
