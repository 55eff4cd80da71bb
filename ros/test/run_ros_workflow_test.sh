#!/usr/bin/env bash
# The ROS workflow as a user meets it (issue 36 items 2 and 3), each under a real rosmaster on a
# free loopback port, every process stopped on exit:
#
#   run_ros_workflow_test.sh MODE SOURCE_DIR BUILD_DIR PLAY_BIN CLIENT_BIN
#
# MODE:
#   readme  the README's ROS lines run as written from a fresh shell (no ROS variables set) in a
#           folder whose build/ is this build: roslaunch starts its own master, and a 0-255 cloud
#           on /velodyne_points gets detections back
#   bag     rosbag record of real scans, then rosbag play of that bag into the node with the
#           detections recorded to a second bag (docs/ros.md, "Bags")
#   rviz    launch/vote3deep_rviz.launch under Xvfb: a screenshot of RViz (ImageMagick's import)
#           with the cloud and no boxes, then with the node's boxes; the boxes' colour (the Car
#           green) is absent from the first and present in the second.  The second is kept as
#           BUILD_DIR/ros/test/ros_rviz.png (docs/images/ros_rviz.png).
set -euo pipefail
mode=$1
src=$(realpath "$2") build=$(realpath "$3") play=$(realpath "$4")
frame=$src/data/kitti_sample/velodyne/000000.bin

source "$(dirname "$0")/ros_harness.sh"

start_master() {
  timeout -s INT 300 rosmaster --core -p "$port" >"$work/rosmaster.log" 2>&1 &
  pids+=($!)
  wait_master 30 || exit 1
}
wait_for() {  # wait_for FILE TEXT SECONDS
  for _ in $(seq $((10 * $3))); do grep -qF -- "$2" "$1" 2>/dev/null && return 0; sleep 0.1; done
  echo "$1 never showed: $2"
  exit 1
}
# The messages of TOPIC in BAG (rosbag info --yaml), and their type.
bag_count() {
  rosbag info --yaml "$1" | /usr/bin/python3 -c "
import sys, yaml
info = yaml.safe_load(sys.stdin)
for t in info.get('topics', []):
    if t['topic'] == '$2':
        print(t['messages'], t['type'])
        break
else:
    print(0, 'none')"
}

case "$mode" in
  readme)
    # The ```bash block under the README's ROS heading, run as written.
    block=$(awk '/^## Detect in a ROS 1 pipeline/ {s = 1; next} s && /^```bash/ {b = 1; next}
                 b && /^```/ {exit} b {print}' "$src/README.md")
    echo "README's ROS lines:"
    echo "$block"
    grep -q "roslaunch vote3deep_ros vote3deep.launch" <<<"$block" ||
      { echo "no roslaunch line in the README's ROS section"; exit 1; }
    mkdir "$work/checkout"
    ln -s "$build" "$work/checkout/build"
    # A fresh login shell's view: no ROS variables but the master's address (a free port here,
    # instead of 11311, so the test never meets another master).
    (cd "$work/checkout" &&
      exec env -i PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin HOME="$work" \
        ROS_MASTER_URI="$ROS_MASTER_URI" ROS_IP=127.0.0.1 ROS_HOSTNAME=127.0.0.1 \
        ROS_HOME="$ROS_HOME" ROS_LOG_DIR="$ROS_LOG_DIR" \
        timeout -s INT 300 bash -c "set -e; $block") >"$work/readme.log" 2>&1 &
    pids+=($!)
    wait_master 30 || exit 1  # roslaunch starts one
    # A 0-255 cloud, as 8-bit drivers publish, on the README's topic.
    timeout 200 "$play" --intensity-scale 255 --wait 150 points:=/velodyne_points "$frame" \
      >"$work/play.log" 2>&1 || { echo "no detections came back"; exit 1; }
    cat "$work/play.log"
    ;;
  bag)
    source "$build/ros/setup.bash"
    start_master
    # 1. A bag of real scans: three KITTI frames published and recorded.
    timeout -s INT 120 rosbag record -O "$work/scans.bag" /points >"$work/record_scans.log" 2>&1 &
    rec=$!
    pids+=($rec)
    timeout 60 "$play" --no-wait --rate 1 --wait 30 "$frame" \
      "$src/data/kitti_sample/velodyne/000001.bin" "$src/data/kitti_sample/velodyne/000002.bin" \
      >"$work/play.log" 2>&1
    sleep 1
    stop "$rec"
    read -r n type < <(bag_count "$work/scans.bag" /points)
    [ "$n" = 3 ] && [ "$type" = sensor_msgs/PointCloud2 ] ||
      { echo "scans.bag: $n messages of $type on /points, expected 3 PointCloud2"; exit 1; }
    # 2. The node on the bag, detections recorded (the bag slowed to the detector's pace).
    timeout -s INT 240 roslaunch vote3deep_ros vote3deep.launch threads:=2 >"$work/node.log" 2>&1 &
    pids+=($!)
    timeout -s INT 240 rosbag record -O "$work/detections.bag" /detections /detections/markers \
      >"$work/record_detections.log" 2>&1 &
    rec=$!
    pids+=($rec)
    for _ in $(seq 600); do
      subs=$(rostopic info /points 2>/dev/null | grep -c '/vote3deep' || true)
      pubs=$(rostopic info /detections 2>/dev/null | grep -c '/record' || true)
      [ "$subs" -ge 1 ] && [ "$pubs" -ge 1 ] && break
      sleep 0.2
    done
    timeout 200 rosbag play --rate 0.2 "$work/scans.bag" >"$work/rosbag_play.log" 2>&1
    for _ in $(seq 600); do
      grep -h "vote3deep: last" "$work/node.log" | grep -q " processed" && break
      sleep 0.2
    done
    sleep 8  # the last scan's detections
    stop "$rec"
    read -r n type < <(bag_count "$work/detections.bag" /detections)
    read -r m mtype < <(bag_count "$work/detections.bag" /detections/markers)
    echo "detections.bag: $n $type on /detections, $m $mtype on /detections/markers"
    [ "$n" = 3 ] && [ "$type" = vote3deep_ros/DetectionArray ] ||
      { echo "expected 3 DetectionArray messages"; exit 1; }
    [ "$m" = 3 ] && [ "$mtype" = visualization_msgs/MarkerArray ] ||
      { echo "expected 3 MarkerArray messages"; exit 1; }
    ;;
  rviz)
    source "$build/ros/setup.bash"
    start_master
    display=:$((100 + port % 800))
    Xvfb "$display" -screen 0 1200x900x24 +extension GLX +render -nolisten tcp >"$work/xvfb.log" 2>&1 &
    pids+=($!)
    export DISPLAY=$display
    for _ in $(seq 100); do xdpyinfo >/dev/null 2>&1 && break; sleep 0.1; done
    # The frame, over and over, as a sensor would send it.
    timeout -s INT 280 "$play" --no-wait --rate 2 --duration 270 --wait 60 "$frame" \
      >"$work/play.log" 2>&1 &
    pids+=($!)
    timeout -s INT 280 roslaunch vote3deep_ros vote3deep_rviz.launch start_detector:=false \
      >"$work/rviz.log" 2>&1 &
    pids+=($!)
    count() {  # count PNG: "grey green" pixels inside RViz's 3D view (the cloud grey, the Car's
      # green); the view is the bounding box of its background colour (20, 20, 20), so the
      # window's widgets (icons, check marks) do not count.
      convert "$1" ppm:- | /usr/bin/python3 -c "
import sys
data = sys.stdin.buffer.read()
parts = data.split(maxsplit=4)  # P6, width, height, maxval, RGB bytes
w, h = int(parts[1]), int(parts[2])
px = parts[4][-3 * w * h:]
rows, cols = [0] * h, [0] * w
for y in range(0, h, 2):
    row = px[3 * w * y:3 * w * (y + 1)]
    for x in range(0, w, 2):
        r, g, b = row[3 * x], row[3 * x + 1], row[3 * x + 2]
        if abs(r - 20) <= 3 and abs(g - 20) <= 3 and abs(b - 20) <= 3:
            rows[y] += 1
            cols[x] += 1
# The view: the rows and columns that are mostly background (text pixels elsewhere are few).
ys = [y for y in range(h) if rows[y] > 0.1 * w]
xs = [x for x in range(w) if cols[x] > 0.1 * h]
x0, x1 = (xs[0], xs[-1]) if xs else (0, -1)
y0, y1 = (ys[0], ys[-1]) if ys else (0, -1)
grey = green = 0
for y in range(y0, y1 + 1):
    row = px[3 * w * y:3 * w * (y + 1)]
    for x in range(x0, x1 + 1):
        r, g, b = row[3 * x], row[3 * x + 1], row[3 * x + 2]
        if g > 120 and g > r + 50 and g > b + 50:
            green += 1
        elif r > 120 and abs(r - g) < 12 and abs(g - b) < 12:
            grey += 1
print(grey, green)"
    }
    # RViz up and drawing the cloud (its grey points), no boxes yet.
    for _ in $(seq 60); do
      sleep 2
      import -display "$display" -window root "$work/cloud.png" 2>/dev/null || continue
      read -r grey green < <(count "$work/cloud.png")
      [ "$grey" -gt 2000 ] && break
    done
    echo "RViz, cloud only: $grey grey pixels, $green green"
    [ "$grey" -gt 2000 ] || { echo "RViz shows no cloud"; exit 1; }
    cp "$work/cloud.png" "$build/ros/test/ros_rviz_cloud_only.png"
    [ "$green" -lt 50 ] || { echo "green before any detection"; exit 1; }
    # The node: its boxes appear in RViz.
    timeout -s INT 240 roslaunch vote3deep_ros vote3deep.launch threads:=2 >"$work/node.log" 2>&1 &
    pids+=($!)
    for _ in $(seq 60); do
      sleep 2
      import -display "$display" -window root "$work/boxes.png" 2>/dev/null || continue
      read -r grey green < <(count "$work/boxes.png")
      [ "$green" -gt 500 ] && break
    done
    echo "RViz with the node: $grey grey pixels, $green green (the Car boxes)"
    [ "$green" -gt 500 ] || { echo "no boxes in RViz"; exit 1; }
    cp "$work/boxes.png" "$build/ros/test/ros_rviz.png"
    echo "screenshot: $build/ros/test/ros_rviz.png"
    ;;
  *)
    echo "run_ros_workflow_test.sh: error: mode '$mode' is not one of readme, bag, rviz" >&2
    exit 2
    ;;
esac
