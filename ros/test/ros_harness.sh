# Sourced (after `set -euo pipefail`) by run_ros_test.sh, run_ros_workflow_test.sh and
# ros/bench/ros_rate_benchmark.sh: a scratch folder `work`, every process listed in `pids`
# stopped on exit in reverse order (SIGINT first, as roslaunch needs to stop its children, then
# SIGKILL after 8 s) with the logs of work/ printed when the script fails, and the ROS variables
# for a master on a free loopback port (`port`; logs and rospack's cache in the scratch folder).
work=$(mktemp -d)
pids=()
stop() {  # stop PID
  kill -INT "$1" 2>/dev/null || true
  for _ in $(seq 80); do kill -0 "$1" 2>/dev/null || break; sleep 0.1; done
  kill -KILL "$1" 2>/dev/null || true
  wait "$1" 2>/dev/null || true
}
cleanup() {
  local rc=$?
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do stop "${pids[i]}"; done
  if [ "$rc" != 0 ]; then
    for f in "$work"/*.log; do [ -f "$f" ] && { echo "== $f"; tail -n 40 "$f"; }; done
  fi
  rm -rf "$work"
  exit "$rc"
}
trap cleanup EXIT

port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://127.0.0.1:$port ROS_IP=127.0.0.1 ROS_HOSTNAME=127.0.0.1
export ROS_HOME=$work/ros_home ROS_LOG_DIR=$work/ros_log ROSCONSOLE_STDOUT_LINE_BUFFERED=1

wait_master() {  # wait_master SECONDS: 0 once the master at ROS_MASTER_URI answers, else 1
  for _ in $(seq $((10 * $1))); do
    /usr/bin/python3 -c "import xmlrpc.client as x; x.ServerProxy('$ROS_MASTER_URI').getPid('/t')" \
      2>/dev/null && return 0
    sleep 0.1
  done
  echo "no rosmaster at $ROS_MASTER_URI"
  return 1
}
