#!/usr/bin/env bash
# Runs clear_table.launch with rviz under Xvfb (real-time trajectories) and saves a screenshot
# mid-task: doc/images/clear_table.png (or $2). The robot is $1 (default pr2).
#   bash scripts/clear_table_screenshot.sh pr2 [out.png]        WAIT=... COUNT=... WS=... override
# Needs a built workspace (WS, default <clone>_ws), Xvfb, rviz, xwd and ImageMagick's convert (see
# scripts/dependencies.tsv). Own ROS master port and display: no clash with a roscore.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
WS="${WS:-${ROOT}_ws}"
ROBOT="${1:-pr2}"
OUT="${2:-$ROOT/doc/images/clear_table.png}"
COUNT="${COUNT:-5}"
SEED="${SEED:-3}"
DISPLAY_NUM="${DISPLAY_NUM:-95}"
PORT="${ROS_PORT:-11395}"
WAIT="${WAIT:-45}"  # [s] rviz start-up under software GL, then the first attempts
export PATH=/usr/bin:/bin:$PATH
for tool in Xvfb xwd convert rviz roslaunch; do
  command -v "$tool" > /dev/null || { echo "clear_table_screenshot: $tool not found" >&2; exit 1; }
done
set +u
# shellcheck disable=SC1091
source "$WS/devel/setup.bash"
set -u
LOG="${TMPDIR:-/tmp}/haf_clear_table_screenshot.log"
export ROS_MASTER_URI="http://localhost:$PORT" ROS_LOG_DIR="${TMPDIR:-/tmp}/haf_clear_table_screenshot_log"
export DISPLAY=":$DISPLAY_NUM" LIBGL_ALWAYS_SOFTWARE=1
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done; wait 2> /dev/null || true; }
trap cleanup EXIT
Xvfb "$DISPLAY" -screen 0 1200x900x24 -nolisten tcp > /dev/null 2>&1 &
pids+=($!)
sleep 1
roslaunch -p "$PORT" haf_grasp clear_table.launch robot:="$ROBOT" count:="$COUNT" seed:="$SEED" \
  rviz:=true time_scale:=1 > "$LOG" 2>&1 &
pids+=($!)
sleep "$WAIT"
mkdir -p "$(dirname "$OUT")"
xwd -root -silent -display "$DISPLAY" | convert xwd:- -crop 1200x900+0+0 "$OUT"
echo "clear_table_screenshot: wrote $OUT"
