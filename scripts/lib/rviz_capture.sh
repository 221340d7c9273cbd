# Shared by the *_screenshot.sh scripts (source it): a launch file with rviz under Xvfb on its
# own display and ROS master port (no clash with a running roscore), then a screenshot.
#   rviz_capture_start NAME WS DISPLAY_NUM PORT   checks the tools, sources WS, starts Xvfb
#   rviz_capture_launch LOG ARGS...               roslaunch -p PORT ARGS > LOG, in the background
#   rviz_capture_save OUT                         the 1200x900 screen as OUT (png)
# Everything started is stopped when the calling script exits.
# Needs Xvfb, rviz, xwd and ImageMagick's convert (scripts/dependencies.tsv).

rviz_capture_start() {
  RVIZ_CAPTURE_NAME=$1
  local ws=$2 display_num=$3
  RVIZ_CAPTURE_PORT=$4
  export PATH=/usr/bin:/bin:$PATH
  for tool in Xvfb xwd convert rviz roslaunch; do
    command -v "$tool" > /dev/null || { echo "$RVIZ_CAPTURE_NAME: $tool not found" >&2; exit 1; }
  done
  set +u
  # shellcheck disable=SC1091
  source "$ws/devel/setup.bash"
  set -u
  export ROS_MASTER_URI="http://localhost:$RVIZ_CAPTURE_PORT"
  export ROS_LOG_DIR="${TMPDIR:-/tmp}/haf_${RVIZ_CAPTURE_NAME}_log"
  export DISPLAY=":$display_num" LIBGL_ALWAYS_SOFTWARE=1
  RVIZ_CAPTURE_PIDS=()
  trap rviz_capture_stop EXIT
  Xvfb "$DISPLAY" -screen 0 1200x900x24 -nolisten tcp > /dev/null 2>&1 &
  RVIZ_CAPTURE_PIDS+=($!)
  sleep 1
}

rviz_capture_stop() {
  for p in "${RVIZ_CAPTURE_PIDS[@]}"; do kill "$p" 2> /dev/null || true; done
  wait 2> /dev/null || true
}

rviz_capture_launch() {
  local log=$1
  shift
  roslaunch -p "$RVIZ_CAPTURE_PORT" "$@" > "$log" 2>&1 &
  RVIZ_CAPTURE_PIDS+=($!)
}

rviz_capture_save() {
  mkdir -p "$(dirname "$1")"
  xwd -root -silent -display "$DISPLAY" | convert xwd:- -crop 1200x900+0+0 "$1"
  echo "$RVIZ_CAPTURE_NAME: wrote $1"
}
