#!/usr/bin/env bash
# The node at a sensor's rate (issue 35 item 4; docs/ros.md "Keeping up at 10 Hz"): real
# 360-degree scans published at 10 Hz for 20 s (vote3deep_ros_play --no-wait) to
# vote3deep_ros_node under a real rosmaster on a free loopback port; prints the share of clouds
# processed, the latency from stamp to detections, the node's own summary lines and the machine.
#
#   bash ros/bench/ros_rate_benchmark.sh [BUILD_DIR] [SCANS_DIR]
#
# SCANS_DIR: a folder of KITTI .bin scans (default: shared/data/kitti_raw_unlabelled/velodyne
# beside the checkout or one folder up, read in place; else the bundled full scans in data/).
# RATE (10), DURATION (20 s), THREADS (2) from the environment.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=$(realpath "${1:-$root/build}")
scans=${2:-}
if [ -z "$scans" ]; then
  for d in "$root/../shared" "$root/../../shared"; do
    [ -d "$d/data/kitti_raw_unlabelled/velodyne" ] && scans=$d/data/kitti_raw_unlabelled/velodyne && break
  done
fi
rate=${RATE:-10} seconds=${DURATION:-20} threads=${THREADS:-2}
files=()
if [ -n "$scans" ] && [ -d "$scans" ]; then
  files=("$scans"/*.bin)
else
  files=("$root"/data/kitti_sample/velodyne/*.bin "$root"/data/kitti_extra/velodyne/*.bin)
  scans="bundled data/ (kitti_sample, kitti_extra)"
fi
package=$build/ros/package
source "$root/ros/test/ros_harness.sh"
rosmaster --core -p "$port" >"$work/rosmaster.log" 2>&1 &
pids+=($!)
wait_master 30
"$package/lib/vote3deep_ros/vote3deep_ros_node" _threads:="$threads" >"$work/node.log" 2>&1 &
pids+=($!)
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "scans: ${#files[@]} from $scans, published at $rate Hz for $seconds s; node: $threads detector threads"
"$package/lib/vote3deep_ros/vote3deep_ros_play" --no-wait --rate "$rate" --duration "$seconds" \
  --wait 120 "${files[@]}" | tail -n 1
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
grep -h "vote3deep: last" "$work/node.log" | sed 's/^.*vote3deep: /  node: /; s/\x1b\[[0-9;]*m//g'
