#!/usr/bin/env bash
# Runs pipeline.launch with rviz under Xvfb for one robot and saves a screenshot after the pick
# (the arm holding the lifted grasp): doc/images/pipeline_<robot>.png (or $2).
#   bash scripts/pipeline_screenshot.sh pr2 [out.png]      CLOUD=... WAIT=... WS=... override
# Needs a built workspace (WS, default <clone>_ws), Xvfb, rviz, xwd and ImageMagick's convert (see
# scripts/dependencies.tsv; install_deps.sh installs them). Own ROS master port: no clash with roscore.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
# shellcheck source=lib/rviz_capture.sh
source "$ROOT/scripts/lib/rviz_capture.sh"
ROBOT="${1:-schunk_lwa}"
OUT="${2:-$ROOT/doc/images/pipeline_$ROBOT.png}"
CLOUD="${CLOUD:-$ROOT/data/demo/synthetic_scene.pcd}"
WAIT="${WAIT:-30}"  # [s] rviz start-up under software GL + the pick (about 8 s)
LOG="${TMPDIR:-/tmp}/haf_pipeline_screenshot.log"
rviz_capture_start pipeline_screenshot "${WS:-${ROOT}_ws}" "${DISPLAY_NUM:-96}" "${ROS_PORT:-11396}"
rviz_capture_launch "$LOG" haf_grasp pipeline.launch robot:="$ROBOT" cloud:="$CLOUD" rviz:=true
sleep "$WAIT"
grep -q '"exit_code":0' "$LOG" || echo "pipeline_screenshot: the pick has not succeeded (yet)" >&2
rviz_capture_save "$OUT"
