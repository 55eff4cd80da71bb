// bundledModelDirectory(): where the model files shipped with pcl_vote3deep lie, so a program
// linking the library loads them without hard-coding a path.
#pragma once

#include <string>

namespace pcl_vote3deep {

/** \brief The folder of the bundled models (car, pedestrian, cyclist `*.v3dmodel`).
 *
 * In this order:
 *  1. `$VOTE3DEEP_MODEL_DIR`, if set and not empty (returned as given: the caller's choice);
 *  2. the installed models, `<prefix>/share/pcl_vote3deep/models`, found from where the
 *     library (or, linked statically, the program) was loaded, so a relocated or unpacked
 *     install tree finds its own models;
 *  3. in the build tree (the library or program lies under the build folder it was built in),
 *     the source tree's `data/models`.
 *
 * Throws ModelFileError naming the installed location it looked at if none of them exists.
 *
 * \code
 * const std::string dir = pcl_vote3deep::bundledModelDirectory();
 * const pcl_vote3deep::Model car = pcl_vote3deep::loadModel(dir + "/car.v3dmodel");
 * \endcode
 */
std::string bundledModelDirectory();

}  // namespace pcl_vote3deep
