#!/usr/bin/env bash
# Runs the ROS node against a real rosmaster on a free loopback port, with test_ros_client
# checking what it publishes: `node` runs vote3deep_ros_node itself, `nodelet` runs
# launch/vote3deep.launch with a nodelet manager and the nodelet loaded into it.  Every process
# it starts is stopped on exit (SIGINT, as roslaunch needs to stop its children), and each has
# a time limit.
#
#   run_ros_test.sh node|nodelet NODE_BIN CLIENT_BIN PACKAGE_PREFIX MODELS_DIR
set -euo pipefail
mode=$1
node=$(realpath "$2") client=$(realpath "$3") package_prefix=$(realpath "$4") models=$(realpath "$5")

work=$(mktemp -d)
pids=()
cleanup() {
  local rc=$?
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    kill -INT "${pids[i]}" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "${pids[i]}" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "${pids[i]}" 2>/dev/null || true
    wait "${pids[i]}" 2>/dev/null || true
  done
  if [ "$rc" != 0 ]; then
    for f in "$work"/*.log; do echo "== $f"; tail -n 30 "$f"; done
  fi
  rm -rf "$work"
  exit "$rc"
}
trap cleanup EXIT

# Everything on loopback; logs and rospack's cache in the scratch folder.
port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://127.0.0.1:$port ROS_IP=127.0.0.1 ROS_HOSTNAME=127.0.0.1
export ROS_HOME=$work/ros_home ROS_LOG_DIR=$work/ros_log ROSCONSOLE_STDOUT_LINE_BUFFERED=1
# roslaunch and pluginlib find the package (package.xml, plugin description, launch file) on
# ROS_PACKAGE_PATH, and the node and the nodelet library under <CMAKE_PREFIX_PATH>/lib.
export ROS_PACKAGE_PATH=$package_prefix/vote3deep_ros:/usr/share
export CMAKE_PREFIX_PATH=$package_prefix

timeout -s INT 300 rosmaster --core -p "$port" >"$work/rosmaster.log" 2>&1 &
pids+=($!)
for _ in $(seq 200); do
  /usr/bin/python3 -c "import xmlrpc.client as x; x.ServerProxy('$ROS_MASTER_URI').getPid('/t')" \
    2>/dev/null && break
  sleep 0.1
done

case "$mode" in
  node)
    timeout -s INT 300 "$node" __name:=vote3deep _models:="$models" _threads:=2 \
      >"$work/node.log" 2>&1 &
    pids+=($!)
    ;;
  nodelet)
    timeout -s INT 300 roslaunch "$package_prefix/vote3deep_ros/launch/vote3deep.launch" \
      nodelet_manager:=manager start_manager:=true models:="$models" threads:=2 \
      >"$work/launch.log" 2>&1 &
    pids+=($!)
    ;;
  *)
    echo "run_ros_test.sh: error: mode '$mode' is neither node nor nodelet" >&2
    exit 2
    ;;
esac

timeout 240 "$client" >"$work/client.log" 2>&1 || { echo "client failed"; exit 1; }
cat "$work/client.log"
# The node's latency line for the frames it detected on.
# The node's latency lines (one per cloud).
grep -h "vote3deep: cloud" "$work"/*.log
