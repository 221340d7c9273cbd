#!/usr/bin/env bash
# Runs the demo (grasp_server + grasp_client on the bundled synthetic scene) with rviz under
# Xvfb and saves a screenshot: doc/images/rviz_demo.png (or $1).
# Needs: a built workspace (WS, default <clone>_ws of `make build`), xvfb, rviz, x11-apps (xwd) and
# imagemagick (convert). Uses its own ROS master port, so it does not disturb a running roscore.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
WS="${WS:-${ROOT}_ws}"
OUT="${1:-$ROOT/doc/images/rviz_demo.png}"
PCD="${PCD:-$ROOT/data/demo/synthetic_scene.pcd}"
DISPLAY_NUM="${DISPLAY_NUM:-97}"
PORT="${ROS_PORT:-11397}"
WAIT="${WAIT:-15}"  # [s] rviz start-up and rendering under software GL
export PATH=/usr/bin:/bin:$PATH
# rviz, Xvfb, xwd and convert come from scripts/dependencies.tsv like every other package.
bash "$ROOT/scripts/install_deps.sh"
for tool in Xvfb xwd /usr/bin/convert rviz roslaunch; do
  command -v "$tool" > /dev/null || { echo "rviz_screenshot: $tool not found" >&2; exit 1; }
done
set +u
# shellcheck disable=SC1091
source "$WS/devel/setup.bash"
set -u
export ROS_MASTER_URI="http://localhost:$PORT" ROS_LOG_DIR="${TMPDIR:-/tmp}/haf_rviz_screenshot_log"
export DISPLAY=":$DISPLAY_NUM" LIBGL_ALWAYS_SOFTWARE=1
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done; wait 2> /dev/null || true; }
trap cleanup EXIT
Xvfb "$DISPLAY" -screen 0 1200x900x24 -nolisten tcp > /dev/null 2>&1 &
pids+=($!)
sleep 1
roslaunch -p "$PORT" haf_grasp demo.launch rviz:=true pcd:="$PCD" > "${TMPDIR:-/tmp}/haf_rviz_screenshot.log" 2>&1 &
pids+=($!)
sleep "$WAIT"
mkdir -p "$(dirname "$OUT")"
xwd -root -silent -display "$DISPLAY" | /usr/bin/convert xwd:- -crop 1200x900+0+0 "$OUT"
echo "rviz_screenshot: wrote $OUT"
