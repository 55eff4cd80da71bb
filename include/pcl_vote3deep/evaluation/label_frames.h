// Label frames: reading a KITTI label_2-style folder (ground truth or results, one <id>.txt per
// frame) into FrameLabels for the evaluator, with id lists from split files.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "pcl_vote3deep/evaluation/kitti_evaluator.h"
#include "pcl_vote3deep/io/io_error.h"

namespace pcl_vote3deep {

/// What to do about a frame whose <id>.txt does not exist.
enum class MissingLabelFile {
  kError,  ///< throw IoError (ground truth)
  kEmpty,  ///< an empty frame (results: no detections)
};

/// Stems of the *.txt files in dir, sorted.  Throws IoError if dir is not a directory.
std::vector<std::string> listLabelIds(const std::string& dir);

/// Reads a split file (ImageSets/val.txt style): one id per line, blank lines and surrounding
/// white space ignored.  Throws IoError naming file and line for a line with several tokens or
/// an id listed twice.
std::vector<std::string> readIdList(const std::string& path);

/// Loads dir/<id>.txt for every id through readKittiLabels (so a bad line throws IoError naming
/// file and line).  files_found (optional) receives how many ids had a file.
std::vector<FrameLabels> loadLabelFrames(const std::string& dir,
                                         const std::vector<std::string>& ids,
                                         MissingLabelFile missing,
                                         std::size_t* files_found = nullptr);

/// Loads result files dir/<id>.txt through readKittiResults: every line needs its score (16
/// fields), so a label folder given as results is refused; a missing file is a frame without
/// detections.
std::vector<FrameLabels> loadResultFrames(const std::string& dir,
                                          const std::vector<std::string>& ids,
                                          std::size_t* files_found = nullptr);

}  // namespace pcl_vote3deep
