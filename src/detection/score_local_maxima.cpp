// Local maxima of a sparse score grid (see score_local_maxima.h).
#include "pcl_vote3deep/detection/score_local_maxima.h"

#include "pcl_vote3deep/engine/cell_hash_map.h"

namespace pcl_vote3deep {

std::vector<ScoredCell> scoreLocalMaxima(const std::vector<ScoredCell>& cells) {
  CellHashMap index;
  index.reserve(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i)
    index.insert(packCellCoord(cells[i].cell), static_cast<std::int64_t>(i));
  std::vector<ScoredCell> out;
  for (const ScoredCell& c : cells) {
    const std::uint64_t key = packCellCoord(c.cell);
    bool beaten = false;
    for (int dx = -1; dx <= 1 && !beaten; ++dx)
      for (int dy = -1; dy <= 1 && !beaten; ++dy)
        for (int dz = -1; dz <= 1 && !beaten; ++dz) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const CellCoord n{c.cell.x + dx, c.cell.y + dy, c.cell.z + dz};
          const std::uint64_t nk = packCellCoord(n);
          const std::int64_t j = index.find(nk);
          if (j < 0) continue;
          const float s = cells[static_cast<std::size_t>(j)].score;
          beaten = s > c.score || (s == c.score && nk < key);
        }
    if (!beaten) out.push_back(c);
  }
  return out;
}

}  // namespace pcl_vote3deep
