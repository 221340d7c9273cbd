#!/usr/bin/env bash
# Trials like the paper's Tables 7 and 8 (doc/task.md): for each robot, ROUNDS rounds of COUNT
# procedural objects on a table, and basket mode for one robot (BASKET_ROBOT), each round a new
# scene (sim_world/reset, seed SEED + round). Runs launch/clear_table.launch (no rviz) on its own
# ROS master port, niced; writes out/clear_table/<robot>_<mode>.json and prints a Markdown table.
#   bash scripts/clear_table_trials.sh                    ROUNDS=10 COUNT=5 SEED=100 ROBOTS="pr2 ..."
#   CAMERAS=2 (the second camera's cloud goes to calc_grasps as additional_clouds)
#   SENSOR=true (clear_table.launch sensor_at_cloud_origin: the server checks seen finger zones)
# Needs a built workspace (WS, default <clone>_ws).
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
WS="${WS:-${ROOT}_ws}"
ROUNDS="${ROUNDS:-10}"
COUNT="${COUNT:-5}"
SEED="${SEED:-100}"
ROBOTS="${ROBOTS:-schunk_lwa pr2 kuka_lwr}"
BASKET_ROBOT="${BASKET_ROBOT-pr2}"  # empty: no basket run
TIME_SCALE="${TIME_SCALE:-10}"
CAMERAS="${CAMERAS:-1}"
SENSOR="${SENSOR:-false}"  # clear_table.launch sensor_at_cloud_origin
PORT="${ROS_PORT:-11397}"
OUT="${OUT:-$ROOT/out/clear_table}"
export PATH=/usr/bin:/bin:$PATH
set +u
# shellcheck disable=SC1091
source "$WS/devel/setup.bash"
set -u
export ROS_MASTER_URI="http://localhost:$PORT" ROS_LOG_DIR="${TMPDIR:-/tmp}/haf_clear_table_trials_log"
mkdir -p "$OUT"
launch_pid=""
cleanup() { [ -n "$launch_pid" ] && kill "$launch_pid" 2> /dev/null; wait 2> /dev/null || true; }
trap cleanup EXIT

run() {  # robot scene mode
  local robot=$1 scene=$2 mode=$3
  nice -n 10 roslaunch -p "$PORT" haf_grasp clear_table.launch robot:="$robot" scene:="$scene" \
    count:="$COUNT" seed:="$SEED" time_scale:="$TIME_SCALE" cameras:="$CAMERAS" \
    sensor_at_cloud_origin:="$SENSOR" run:=false \
    > "$OUT/${robot}_${mode}.log" 2>&1 &
  launch_pid=$!
  nice -n 10 /usr/bin/python3 "$ROOT/scripts/clear_table_client.py" --robot "$robot" --mode "$mode" \
    --rounds "$ROUNDS" --count "$COUNT" --seed "$SEED" --json "$OUT/${robot}_${mode}.json" \
    | tee -a "$OUT/tables.md"
  kill "$launch_pid" 2> /dev/null || true
  wait "$launch_pid" 2> /dev/null || true
  launch_pid=""
}

: > "$OUT/tables.md"
for robot in $ROBOTS; do run "$robot" pile table; done
[ -n "$BASKET_ROBOT" ] && run "$BASKET_ROBOT" basket basket
echo "clear_table_trials: results in $OUT (tables.md, <robot>_<mode>.json)"
