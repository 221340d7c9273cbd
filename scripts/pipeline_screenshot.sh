#!/usr/bin/env bash
# Runs pipeline.launch with rviz under Xvfb for one robot and saves a screenshot after the pick
# (the arm holding the lifted grasp): doc/images/pipeline_<robot>.png (or $2).
#   bash scripts/pipeline_screenshot.sh pr2 [out.png]      CLOUD=... WAIT=... WS=... override
# Needs a built workspace (WS, default <clone>_ws), Xvfb, rviz, xwd and ImageMagick's convert (see
# scripts/dependencies.tsv; install_deps.sh installs them). Own ROS master port: no clash with roscore.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
WS="${WS:-${ROOT}_ws}"
ROBOT="${1:-schunk_lwa}"
OUT="${2:-$ROOT/doc/images/pipeline_$ROBOT.png}"
CLOUD="${CLOUD:-$ROOT/data/demo/synthetic_scene.pcd}"
DISPLAY_NUM="${DISPLAY_NUM:-96}"
PORT="${ROS_PORT:-11396}"
WAIT="${WAIT:-30}"  # [s] rviz start-up under software GL + the pick (about 8 s)
export PATH=/usr/bin:/bin:$PATH
for tool in Xvfb xwd convert rviz roslaunch; do
  command -v "$tool" > /dev/null || { echo "pipeline_screenshot: $tool not found" >&2; exit 1; }
done
set +u
# shellcheck disable=SC1091
source "$WS/devel/setup.bash"
set -u
export ROS_MASTER_URI="http://localhost:$PORT" ROS_LOG_DIR="${TMPDIR:-/tmp}/haf_pipeline_screenshot_log"
export DISPLAY=":$DISPLAY_NUM" LIBGL_ALWAYS_SOFTWARE=1
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done; wait 2> /dev/null || true; }
trap cleanup EXIT
Xvfb "$DISPLAY" -screen 0 1200x900x24 -nolisten tcp > /dev/null 2>&1 &
pids+=($!)
sleep 1
roslaunch -p "$PORT" haf_grasp pipeline.launch robot:="$ROBOT" cloud:="$CLOUD" rviz:=true \
  > "${TMPDIR:-/tmp}/haf_pipeline_screenshot.log" 2>&1 &
pids+=($!)
sleep "$WAIT"
grep -q '"exit_code":0' "${TMPDIR:-/tmp}/haf_pipeline_screenshot.log" || echo "pipeline_screenshot: the pick has not succeeded (yet)" >&2
mkdir -p "$(dirname "$OUT")"
xwd -root -silent -display "$DISPLAY" | convert xwd:- -crop 1200x900+0+0 "$OUT"
echo "pipeline_screenshot: wrote $OUT"
