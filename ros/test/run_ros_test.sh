#!/usr/bin/env bash
# Runs the ROS node against a real rosmaster on a free loopback port, with test_ros_client
# checking what it publishes.  Every process it starts is stopped on exit (SIGINT, as roslaunch
# needs to stop its children), and each has a time limit.
#
#   run_ros_test.sh MODE NODE_BIN CLIENT_BIN PACKAGE_PREFIX MODELS_DIR
#
# MODE:
#   node        vote3deep_ros_node; the client compares its detections with the library's
#   nodelet     launch/vote3deep.launch with a nodelet manager and the nodelet, the same client
#   rate        real 360-degree scans at 10 Hz for 20 s (issue 35 item 4: drops counted, no
#               backlog, latency bounded)
#   bad_clouds  several kinds of bad cloud in a few seconds: each kind logged, the intensity hint
#               only on the intensity error (issue 37 rows 5, 9, 15, 17)
#   restart     the rosmaster restarted under the node: a log line, and the node answers the
#               new master's clients (issue 37 row 8)
#   reconfigure threshold, classes and crop changed while the node runs (dynamic_reconfigure)
#   target_frame  boxes published in ~target_frame through tf2
#   refusals    bad parameters stop the node at start with exit 2, naming the parameter
#               (issue 37 rows 4, 16)
set -euo pipefail
mode=$1
node=$(realpath "$2") client=$(realpath "$3") package_prefix=$(realpath "$4") models=$(realpath "$5")

source "$(dirname "$0")/ros_harness.sh"
# roslaunch and pluginlib find the package (package.xml, plugin description, launch file) on
# ROS_PACKAGE_PATH, and the node and the nodelet library under <CMAKE_PREFIX_PATH>/lib.
export ROS_PACKAGE_PATH=$package_prefix/vote3deep_ros:/usr/share
export CMAKE_PREFIX_PATH=$package_prefix

master_pid=
start_master() {
  timeout -s INT 300 rosmaster --core -p "$port" >>"$work/rosmaster.log" 2>&1 &
  master_pid=$!
  pids+=($master_pid)
  wait_master 20
}
start_node() {  # start_node PARAMS...: the node in the background, its log node.log
  timeout -s INT 300 "$node" __name:=vote3deep _models:="$models" "$@" >>"$work/node.log" 2>&1 &
  node_pid=$!
  pids+=($node_pid)
}
run_client() {  # run_client FILTER
  timeout 240 "$client" --gtest_filter="$1" >>"$work/client.log" 2>&1 ||
    { echo "client failed"; exit 1; }
}
wait_for_log() {  # wait_for_log TEXT SECONDS
  for _ in $(seq $((10 * $2))); do grep -qF -- "$1" "$work/node.log" && return 0; sleep 0.1; done
  echo "the node never logged: $1"
  exit 1
}
expect_log() {  # expect_log TEXT: a line of the node's log contains TEXT
  grep -F -- "$1" "$work/node.log" || { echo "the node did not log: $1"; exit 1; }
}

start_master
case "$mode" in
  node)
    start_node _threads:=2
    run_client 'RosNode.*'
    ;;
  nodelet)
    timeout -s INT 300 roslaunch "$package_prefix/vote3deep_ros/launch/vote3deep.launch" \
      nodelet_manager:=manager start_manager:=true models:="$models" threads:=2 \
      >"$work/launch.log" 2>&1 &
    pids+=($!)
    run_client 'RosNode.*'
    ;;
  rate)
    start_node _threads:=2 _log_period:=2
    run_client 'RosRate.*'
    expect_log "clouds received"
    ;;
  reconfigure)
    start_node _threads:=2
    run_client 'RosReconfigure.*'
    expect_log "reconfiguration refused"
    ;;
  target_frame)
    start_node _threads:=2 _target_frame:=map
    run_client 'RosTargetFrame.*'
    ;;
  bad_clouds)
    start_node _threads:=2 _intensity_scale:=1
    run_client 'RosBadClouds.*'
    # Each kind of error has its own line (throttled per kind, not one line for all kinds).
    expect_log "cloud in frame 'uint8_intensity' not detected on"
    expect_log "cloud in frame 'short_row_step' not read: PointCloud2 data"
    expect_log "cloud in frame 'point_step_zero' not read: PointCloud2 field 'x' (offset 0) does not fit in point_step 0"
    expect_log "cloud in frame 'two_x' not read: PointCloud2 has two fields named 'x'"
    expect_log "cloud in frame 'datatype_9' not read: PointCloud2 field 'intensity' has unknown datatype 9"
    expect_log "cloud in frame 'int32_millimetres': 115384 points read, 0 dropped (not finite)"
    # The ~intensity_scale hint on the intensity error only.
    hints=$(grep -c -F "(node parameter: ~intensity_scale)" "$work/node.log" || true)
    grep -F "uint8_intensity" "$work/node.log" | grep -qF "(node parameter: ~intensity_scale)" ||
      { echo "no ~intensity_scale hint on the intensity error"; exit 1; }
    [ "$hints" = 1 ] || { echo "the ~intensity_scale hint on $hints lines, not 1"; exit 1; }
    ;;
  restart)
    start_node _threads:=2
    run_client 'RosNode.*'
    stop "$master_pid"
    wait_for_log "does not answer; waiting for it" 20
    start_master
    wait_for_log "a ROS master is back" 20
    run_client 'RosNode.*'  # a client of the new master gets detections
    ;;
  refusals)
    refusal=0
    refuse() {  # refuse TEXT PARAMS...: the node exits 2 with an error containing TEXT
      local text=$1 rc=0
      shift
      # A name of its own each time: private parameters stay on the master after a node exits.
      refusal=$((refusal + 1))
      timeout -s INT 60 "$node" __name:=refusal$refusal _models:="$models" "$@" \
        >"$work/refusal.log" 2>&1 || rc=$?
      if [ "$rc" != 2 ] || ! grep -qF -- "$text" "$work/refusal.log"; then
        echo "node $* exited $rc, expected 2 with: $text"
        cat "$work/refusal.log"
        exit 1
      fi
      grep -F "vote3deep_ros_node: error:" "$work/refusal.log"
    }
    refuse "~refine_box 'car': no such class among the models" _refine_box:=car
    refuse "~refine_heading 'Truck': no such class among the models" _refine_heading:=Truck
    refuse "~refine_centre 'Pedestrain': no such class" _refine_centre:=Pedestrain
    refuse "no model for class 'car' (~classes)" _classes:=car
    refuse "~crop_box: each minimum must be below its maximum" "_crop_box:=[0, -1, -1, 0, 1, 1]"
    refuse "~threads is not an integer" _threads:=-1
    ;;
  *)
    echo "run_ros_test.sh: error: mode '$mode' is not one of node, nodelet, rate, reconfigure, target_frame, bad_clouds, restart, refusals" >&2
    exit 2
    ;;
esac
cat "$work/client.log" 2>/dev/null || true
# The node's summary lines.
grep -h "vote3deep: last" "$work"/*.log || true
