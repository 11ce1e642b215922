#!/usr/bin/env bash
# docs/images/rviz_embedding.png: rviz with the shipped config (ftncfm_bringup/rviz/embedding.rviz)
# on the generated scene of `embedding.launch demo:=true`, under Xvfb, captured with xwd.
# Usage: scripts/rviz_screenshot.sh [OUT.png]   (needs xvfb, x11-apps and rviz: scripts/setup.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-docs/images/rviz_embedding.png}"
display=":${SCREENSHOT_DISPLAY:-97}"
port="${SCREENSHOT_ROS_PORT:-11397}"
settle_s="${SCREENSHOT_SETTLE_S:-20}"
work="$(mktemp -d)"
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

Xvfb "$display" -screen 0 1280x800x24 -nolisten tcp > "$work/xvfb.log" 2>&1 &
pids+=($!)
export DISPLAY="$display" ROS_MASTER_URI="http://localhost:$port" LIBGL_ALWAYS_SOFTWARE=1
sleep 2
bash scripts/with-ros.sh roslaunch -p "$port" ftncfm_bringup embedding.launch demo:=true \
  > "$work/roslaunch.log" 2>&1 &
pids+=($!)
sleep "$settle_s"  # the master, the scene, the PCA and rviz's first frames (software GL is slow)
xwd -root -silent -display "$display" > "$work/screen.xwd"
mkdir -p "$(dirname "$out")"
bash scripts/with-ros.sh python3 scripts/xwd_to_png.py "$work/screen.xwd" "$out"
echo "rviz screenshot: $out"
