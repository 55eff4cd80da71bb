// CellGrouping: points in the grid frame grouped by their cell -- the part of
// VoxelFeatureEstimation that does not depend on the point type (cell indices, with SSE2 where
// the target has it; the exact path near cell faces; radix sort; cell runs), compiled once in
// the library (src/features/cell_grouping.cpp; PCL_VOTE3DEEP_NO_SIMD there: the scalar path).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "pcl_vote3deep/engine/sparse_feature_grid.h"

namespace pcl_vote3deep {
namespace detail {

struct CellGrouping {
  struct GridPoint {
    float x, y, z, intensity;
  };

  /// Groups pts[0, n), whose input indices are src_index[0, n), by their cells of edge
  /// cell_size: cell (floor(x / s), floor(y / s), floor(z / s)) in double precision.  Drops the
  /// points whose cell is beyond +-kMaxCellCoord and returns how many.  Afterwards
  /// sorted_pts[cell_begin[c] .. cell_begin[c + 1]) are cell c's points in input order,
  /// src_index[order[t]] is the input index of sorted_pts[t], cell_coords[c] is cell c (cells
  /// ordered lexicographically by (i, j, k)), and src_index holds the kept points only.
  std::size_t group(std::size_t n, double cell_size);

  // Filled by the caller (pts, src_index: at least n each); the rest is scratch and results,
  // reused between calls (the detector groups many orientations per frame).
  std::vector<GridPoint> pts;             // kept points, grid frame, input order
  std::vector<std::uint32_t> src_index;   // input index of each kept point
  std::vector<std::uint64_t> keys, tmp;   // packed cells, then sort keys; sort buffer
  std::vector<std::uint32_t> hist;        // radix histograms
  std::vector<std::uint32_t> slow;        // kept points needing the exact cell-index path
  std::vector<std::uint32_t> order;       // kept points grouped by cell
  std::vector<std::uint32_t> cell_begin;  // size cells + 1
  std::vector<GridPoint> sorted_pts;      // kept points (grid frame) in order order
  std::vector<CellCoord> cell_coords;
};

}  // namespace detail
}  // namespace pcl_vote3deep
