#!/usr/bin/env bash
# Runs the demo (grasp_server + grasp_client on the bundled synthetic scene) with rviz under
# Xvfb and saves a screenshot: doc/images/rviz_demo.png (or $1).
# Needs: a built workspace (WS, default <clone>_ws of `make build`), xvfb, rviz, x11-apps (xwd) and
# imagemagick (convert). Uses its own ROS master port, so it does not disturb a running roscore.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
# shellcheck source=lib/rviz_capture.sh
source "$ROOT/scripts/lib/rviz_capture.sh"
OUT="${1:-$ROOT/doc/images/rviz_demo.png}"
PCD="${PCD:-$ROOT/data/demo/synthetic_scene.pcd}"
WAIT="${WAIT:-15}"  # [s] rviz start-up and rendering under software GL
# rviz, Xvfb, xwd and convert come from scripts/dependencies.tsv like every other package.
bash "$ROOT/scripts/install_deps.sh"
rviz_capture_start rviz_screenshot "${WS:-${ROOT}_ws}" "${DISPLAY_NUM:-97}" "${ROS_PORT:-11397}"
rviz_capture_launch "${TMPDIR:-/tmp}/haf_rviz_screenshot.log" haf_grasp demo.launch rviz:=true pcd:="$PCD"
sleep "$WAIT"
rviz_capture_save "$OUT"
