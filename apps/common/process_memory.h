// Resident memory of this process, for the apps' and benchmarks' memory figures (Linux).
#pragma once

namespace pcl_vote3deep {
namespace app {

/// Peak resident set size so far (MiB), from getrusage (ru_maxrss, KiB on Linux).
double peakRssMiB();

/// Current resident set size (MiB), from /proc/self/statm: unlike the peak, it shows growth
/// (and shrinking) over a run; 0 where the file cannot be read.
double currentRssMiB();

}  // namespace app
}  // namespace pcl_vote3deep
