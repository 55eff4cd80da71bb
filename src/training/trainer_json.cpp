// The JSON form of the trainer's records (see the header).
#include "trainer_json.h"

#include <optional>
#include <vector>

namespace pcl_vote3deep {

namespace {

/// The model letter is stored as a one-character string.
nlohmann::json toJsonValue(char c) { return std::string(1, c); }
template <typename T>
nlohmann::json toJsonValue(const T& v) {
  return v;
}
void fromJsonValue(const nlohmann::json& j, char& c) { c = j.get<std::string>().at(0); }
template <typename T>
void fromJsonValue(const nlohmann::json& j, T& v) {
  v = j.get<T>();
}

}  // namespace

void to_json(nlohmann::json& j, const TrainerOptions& options) {
  TrainerOptions o = options;
  j = nlohmann::json::object();
  describeTrainerOptions(o, [&](const char* key, const auto& member, const auto&... /*absent*/) {
    j[key] = toJsonValue(member);
  });
}

void from_json(const nlohmann::json& j, TrainerOptions& o) {
  describeTrainerOptions(o, [&](const char* key, auto& member, const auto&... absent) {
    if constexpr (sizeof...(absent) == 0) {
      fromJsonValue(j.at(key), member);
    } else if (j.contains(key)) {
      fromJsonValue(j.at(key), member);
    } else {
      ((member = absent), ...);
    }
  });
}

nlohmann::json trainingSetJson(const TrainingSet& s) {
  nlohmann::json j{{"folders", s.folders()}};
  if (s.ids()) j["ids"] = *s.ids();
  return j;
}

TrainingSet loadTrainingSet(const nlohmann::json& j, const std::string& class_name,
                            const std::string& what) {
  std::optional<std::vector<std::string>> ids;
  if (j.contains("ids")) ids = j.at("ids").get<std::vector<std::string>>();
  return TrainingSet::load(j.at("folders").get<std::vector<DataFolder>>(), class_name, ids, what);
}

}  // namespace pcl_vote3deep
