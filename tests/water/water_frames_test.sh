#!/usr/bin/env bash
# Runs glint-water at a small size with validation on, then checks its frames with water-check:
# a real picture with water in it, water that moves, and a wake where the boat went (the same run
# without the boat differs from it along the boat's path).
# A 64 x 64 simulation grid (the demo's is 128): at this image size a frame's cost is mostly the
# water grid's triangles, drawn twice (the caustics and the surface), and the coarser grid took a run
# from 32 s to 22 s here, with the checks' margins as wide (a wake of 0.077 against a threshold of 0.01).
# usage: water_frames_test.sh GLINT_WATER WATER_CHECK OUTPUT_DIR
set -euo pipefail
water=$1 check=$2 out=$3
width=320 height=180 frames=90 grid=64
rm -rf "$out"
"$water" --validate --width $width --height $height --grid $grid --frames $frames --every 45 --out "$out/boat"
"$check" frames "$out/boat/frame_0045.png" "$out/boat/frame_0090.png"
"$water" --validate --width $width --height $height --grid $grid --frames $frames --every $frames --no-boat --out "$out/noboat"
"$check" wake "$out/boat/frame_0090.png" "$out/noboat/frame_0090.png" $frames $width $height
