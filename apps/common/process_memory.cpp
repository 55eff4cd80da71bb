// Resident memory of this process (see the header).
#include "process_memory.h"

#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>

namespace pcl_vote3deep {
namespace app {

double peakRssMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;  // Linux: KiB
}

double currentRssMiB() {
  FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  long pages_total = 0, pages_resident = 0;
  const int n = std::fscanf(f, "%ld %ld", &pages_total, &pages_resident);
  std::fclose(f);
  return n == 2 ? pages_resident * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0)
                : 0;
}

}  // namespace app
}  // namespace pcl_vote3deep
