// The binary form of a TrainingExample (see the header).
#include "example_encoding.h"

#include <cstdint>

namespace pcl_vote3deep {

void putExample(ByteWriter& w, const TrainingExample& e, bool with_points) {
  w.put<std::int32_t>(e.frame);
  w.put<std::int32_t>(e.label);
  w.put<std::uint8_t>(static_cast<std::uint8_t>(e.source));
  w.put<float>(e.heading);
  w.put<float>(e.centre.x());
  w.put<float>(e.centre.y());
  w.put<float>(e.centre.z());
  w.put<float>(e.score);
  if (with_points) w.putFloats(e.points);
}

TrainingExample getExample(ByteReader<TrainingDataError>& r, bool with_points) {
  TrainingExample e;
  e.frame = r.get<std::int32_t>();
  e.label = r.get<std::int32_t>();
  e.source = static_cast<ExampleSource>(r.get<std::uint8_t>());
  e.heading = r.get<float>();
  const float x = r.get<float>(), y = r.get<float>(), z = r.get<float>();
  e.centre = Eigen::Vector3f(x, y, z);
  e.score = r.get<float>();
  if (with_points) e.points = r.getFloats();
  return e;
}

}  // namespace pcl_vote3deep
