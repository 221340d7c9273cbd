#!/usr/bin/env bash
# Runs clear_table.launch with rviz under Xvfb (real-time trajectories) and saves a screenshot
# mid-task: doc/images/clear_table.png (or $2). The robot is $1 (default pr2).
#   bash scripts/clear_table_screenshot.sh pr2 [out.png]        WAIT=... COUNT=... WS=... override
# Needs a built workspace (WS, default <clone>_ws), Xvfb, rviz, xwd and ImageMagick's convert (see
# scripts/dependencies.tsv). Own ROS master port and display: no clash with a roscore.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
# shellcheck source=lib/rviz_capture.sh
source "$ROOT/scripts/lib/rviz_capture.sh"
ROBOT="${1:-pr2}"
OUT="${2:-$ROOT/doc/images/clear_table.png}"
WAIT="${WAIT:-45}"  # [s] rviz start-up under software GL, then the first attempts
LOG="${TMPDIR:-/tmp}/haf_clear_table_screenshot.log"
rviz_capture_start clear_table_screenshot "${WS:-${ROOT}_ws}" "${DISPLAY_NUM:-95}" "${ROS_PORT:-11395}"
rviz_capture_launch "$LOG" haf_grasp clear_table.launch robot:="$ROBOT" count:="${COUNT:-5}" \
  seed:="${SEED:-3}" rviz:=true time_scale:=1
sleep "$WAIT"
rviz_capture_save "$OUT"
