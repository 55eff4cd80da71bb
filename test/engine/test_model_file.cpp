// Model files: round trip, and every kind of damage rejected with a clear ModelFileError.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>

#include "common/engine_test_support.h"
#include "pcl_vote3deep/engine/model_file.h"

using namespace pcl_vote3deep;

namespace {

Network smallNet(char m = 'B') {
  Network net(paperModel(m, KernelSize{5, 5, 3}, 4));
  net.initializeHe(9);
  for (auto& p : net.parameters())
    if (p.is_bias)
      for (std::size_t i = 0; i < p.size; ++i) p.data[i] = -0.125f * static_cast<float>(i);
  return net;
}

ModelMetadata meta() {
  ModelMetadata m;
  m.class_name = "Pedestrian";
  m.cell_size = 0.2f;
  m.box = ObjectBox{1.0f, 0.9f, 1.9f};
  m.orientation_bins = 8;
  m.score_threshold = -0.25f;
  m.provenance = R"({"epochs": 100, "lr": 0.001})";
  return m;
}

std::string errorOf(const std::vector<std::uint8_t>& b) {
  try {
    parseModel(b, "model.v3d");
  } catch (const ModelFileError& e) {
    EXPECT_EQ(e.file(), "model.v3d");
    return e.what();
  }
  return "";
}

void putU32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void fixCrc(std::vector<std::uint8_t>& b) {
  putU32(b, b.size() - 4, crc32(b.data(), b.size() - 4));
}

/// Rewrites the JSON header with edit(), keeping everything else and fixing lengths + CRC.
template <class Edit>
std::vector<std::uint8_t> editHeader(const std::vector<std::uint8_t>& b, Edit edit) {
  const std::uint32_t h =
      b[12] | (b[13] << 8) | (b[14] << 16) | (static_cast<std::uint32_t>(b[15]) << 24);
  nlohmann::json j = nlohmann::json::parse(b.begin() + 16, b.begin() + 16 + h);
  edit(j);
  const std::string s = j.dump();
  std::vector<std::uint8_t> out;
  out.reserve(b.size() + s.size());
  for (std::size_t i = 0; i < 16; ++i) out.push_back(b[i]);
  putU32(out, 12, static_cast<std::uint32_t>(s.size()));
  for (char c : s) out.push_back(static_cast<std::uint8_t>(c));
  for (std::size_t i = 16 + h; i < b.size(); ++i) out.push_back(b[i]);
  fixCrc(out);
  return out;
}

TEST(ModelFile, RoundTripAllModels) {
  for (char m : {'A', 'B', 'C', 'D', 'E'}) {
    Network net(
        paperModel(m, receptiveFieldForBox(defaultClassBox("Car"), 0.2f), m == 'D' ? 16 : 8));
    net.initializeHe(2);
    const std::string path = std::string(VOTE3DEEP_BINARY_DIR) + "/test_model_" + m + ".v3d";
    saveModel(path, net, meta());
    const Model loaded = loadModel(path);
    std::remove(path.c_str());
    EXPECT_EQ(loaded.network->description(), net.description());
    EXPECT_EQ(loaded.network->flatParameters(), net.flatParameters());
    EXPECT_EQ(loaded.metadata.class_name, "Pedestrian");
    EXPECT_FLOAT_EQ(loaded.metadata.box.height, 1.9f);
    EXPECT_EQ(loaded.metadata.orientation_bins, 8);
    EXPECT_FLOAT_EQ(loaded.metadata.score_threshold, -0.25f);
    EXPECT_EQ(loaded.metadata.provenance, meta().provenance);
    // same outputs
    std::mt19937 rng(4);
    SparseFeatureGrid in =
        v3dtest::randomGrid(rng, 6, 100, CellCoord{-10, -10, -3}, CellCoord{10, 10, 3}, true);
    const auto a = net.forward(in), b = loaded.network->forward(in);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t r = 0; r < a.size(); ++r) EXPECT_EQ(a.row(r)[0], b.row(r)[0]);
  }
}

TEST(ModelFile, OutputBoxRoundTripsAndDefaultsToTheFixedBox) {
  ModelMetadata m = meta();
  EXPECT_FLOAT_EQ(m.detectionBox().height, m.box.height);  // unset: the fixed box
  Model plain = parseModel(serializeModel(smallNet(), m), "plain.v3dmodel");
  EXPECT_EQ(plain.metadata.output_box.length, 0.0f);
  EXPECT_FLOAT_EQ(plain.metadata.detectionBox().length, m.box.length);
  m.output_box = ObjectBox{0.8f, 0.6f, 1.75f};
  const Model back = parseModel(serializeModel(smallNet(), m), "median.v3dmodel");
  EXPECT_FLOAT_EQ(back.metadata.detectionBox().length, 0.8f);
  EXPECT_FLOAT_EQ(back.metadata.detectionBox().width, 0.6f);
  EXPECT_FLOAT_EQ(back.metadata.detectionBox().height, 1.75f);
  EXPECT_FLOAT_EQ(back.metadata.box.height, m.box.height);
}

TEST(ModelFile, ScoreSearchRoundTripsIsAbsentInOlderFilesAndIsChecked) {
  EXPECT_FALSE(parseModel(serializeModel(smallNet(), meta()), "unset.v3dmodel")
                   .metadata.score_search.has_value());
  ModelMetadata m = meta();
  m.score_search = ScoreSearch{2, 1.0f, 3};
  const auto bytes = serializeModel(smallNet(), m);
  const Model back = parseModel(bytes, "search.v3dmodel");
  ASSERT_TRUE(back.metadata.score_search.has_value());
  EXPECT_EQ(back.metadata.score_search->stride, 2);
  EXPECT_FLOAT_EQ(back.metadata.score_search->margin, 1.0f);
  EXPECT_EQ(back.metadata.score_search->stride_y, 3);
  // Without stride_y (a file of the key's first form): every y.
  const auto no_y =
      editHeader(bytes, [](nlohmann::json& j) { j["metadata"]["score_search"].erase("stride_y"); });
  EXPECT_EQ(parseModel(no_y, "no_y.v3dmodel").metadata.score_search->stride_y, 1);
  editHeader(bytes, [](nlohmann::json& j) {
    EXPECT_EQ(j.at("metadata").at("score_search").at("stride"), 2);
  });
  const auto older =
      editHeader(bytes, [](nlohmann::json& j) { j["metadata"].erase("score_search"); });
  EXPECT_FALSE(parseModel(older, "older.v3dmodel").metadata.score_search.has_value());
  for (const ScoreSearch bad :
       {ScoreSearch{0, 1.0f}, ScoreSearch{65, 1.0f}, ScoreSearch{2, -1.0f}, ScoreSearch{2, 1.0f, 0},
        ScoreSearch{2, std::numeric_limits<float>::infinity()}}) {
    m.score_search = bad;
    EXPECT_THROW(serializeModel(smallNet(), m), std::invalid_argument);
  }
  // A crafted file is refused naming the field.
  const auto crafted =
      editHeader(bytes, [](nlohmann::json& j) { j["metadata"]["score_search"]["stride"] = 0; });
  try {
    parseModel(crafted, "crafted.v3dmodel");
    FAIL() << "a stride of 0 loaded";
  } catch (const ModelFileError& e) {
    EXPECT_NE(std::string(e.what()).find("score_search"), std::string::npos) << e.what();
  }
}

TEST(ModelFile, RefinementRoundTripsAndIsAbsentInOlderFiles) {
  // A file written without the key (as every file before it) loads with no refinement.
  const auto older = editHeader(serializeModel(smallNet(), meta()),
                                [](nlohmann::json& j) { j["metadata"].erase("refinement"); });
  EXPECT_FALSE(parseModel(older, "older.v3dmodel").metadata.refinement.has_value());
  EXPECT_FALSE(parseModel(serializeModel(smallNet(), meta()), "unset.v3dmodel")
                   .metadata.refinement.has_value());
  ModelMetadata m = meta();
  m.class_name = "Van";
  m.refinement = ModelRefinement{BoxRefinement::kBoxFit,
                                 BoxSizePrior{{4.9f, 0.35f}, {1.95f, 0.1f}, {2.05f, 0.2f}}};
  const auto bytes = serializeModel(smallNet(), m);
  const Model back = parseModel(bytes, "van.v3dmodel");
  ASSERT_TRUE(back.metadata.refinement.has_value());
  EXPECT_EQ(back.metadata.refinement->method, BoxRefinement::kBoxFit);
  const BoxSizePrior& p = back.metadata.refinement->size_prior;
  EXPECT_FLOAT_EQ(p.length.mean, 4.9f);
  EXPECT_FLOAT_EQ(p.length.sd, 0.35f);
  EXPECT_FLOAT_EQ(p.width.mean, 1.95f);
  EXPECT_FLOAT_EQ(p.width.sd, 0.1f);
  EXPECT_FLOAT_EQ(p.height.mean, 2.05f);
  EXPECT_FLOAT_EQ(p.height.sd, 0.2f);
  // Written as the format comment says.
  editHeader(bytes, [](nlohmann::json& j) {
    const nlohmann::json& r = j.at("metadata").at("refinement");
    EXPECT_EQ(r.at("method"), "box_fit");
    EXPECT_FLOAT_EQ(r.at("size_prior").at("width").at("sd").get<float>(), 0.1f);
  });
  for (BoxRefinement method :
       {BoxRefinement::kNone, BoxRefinement::kHeading, BoxRefinement::kCentre}) {
    m.refinement = ModelRefinement{method, BoxSizePrior()};
    const Model other = parseModel(serializeModel(smallNet(), m), "other.v3dmodel");
    ASSERT_TRUE(other.metadata.refinement.has_value());
    EXPECT_EQ(other.metadata.refinement->method, method);
    EXPECT_EQ(other.metadata.refinement->size_prior.length.mean, 0.0f);
    EXPECT_EQ(parseBoxRefinement(boxRefinementName(method), "x"), method);
  }
}

TEST(ModelFile, InvalidRefinementsAreRefusedNamingTheField) {
  ModelMetadata m = meta();
  const BoxSizePrior good{{4.9f, 0.35f}, {1.95f, 0.1f}, {2.05f, 0.2f}};
  // Writing: a box fit needs a positive prior, the other methods none.
  auto writeError = [&](const ModelRefinement& r) {
    m.refinement = r;
    try {
      serializeModel(smallNet(), m);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  BoxSizePrior zero_width = good;
  zero_width.width.mean = 0.0f;
  BoxSizePrior negative_sd = good;
  negative_sd.height.sd = -0.1f;
  BoxSizePrior nan_length = good;
  nan_length.length.mean = NAN;
  EXPECT_NE(writeError({BoxRefinement::kBoxFit, zero_width}).find("size_prior.width"),
            std::string::npos);
  EXPECT_NE(writeError({BoxRefinement::kBoxFit, negative_sd}).find("size_prior.height"),
            std::string::npos);
  EXPECT_NE(writeError({BoxRefinement::kBoxFit, nan_length}).find("size_prior.length"),
            std::string::npos);
  EXPECT_NE(writeError({BoxRefinement::kBoxFit, BoxSizePrior()}).find("size_prior"),
            std::string::npos);
  EXPECT_NE(writeError({BoxRefinement::kCentre, good}).find("only for the method box_fit"),
            std::string::npos);
  EXPECT_EQ(writeError({BoxRefinement::kBoxFit, good}), "");
  EXPECT_THROW(parseBoxRefinement("Box_Fit", "--set-refinement"), std::invalid_argument);
  try {
    parseBoxRefinement("fit", "--set-refinement");
    ADD_FAILURE() << "'fit' accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--set-refinement \"fit\""), std::string::npos);
  }
  // Reading: the same rules, and the schema.
  const auto b = serializeModel(smallNet(), m);
  EXPECT_EQ(errorOf(b), "");
  struct Case {
    std::function<void(nlohmann::json&)> edit;
    std::string expect;
  };
  const std::vector<Case> cases = {
      {[](nlohmann::json& j) { j["metadata"]["refinement"]["method"] = "boxfit"; },
       "metadata.refinement.method \"boxfit\" is not a refinement"},
      {[](nlohmann::json& j) { j["metadata"]["refinement"]["method"] = 3; },
       "metadata.refinement.method must be a string"},
      {[](nlohmann::json& j) { j["metadata"]["refinement"].erase("method"); },
       "missing metadata.refinement.method"},
      {[](nlohmann::json& j) { j["metadata"]["refinement"] = "box_fit"; },
       "metadata.refinement must be an object"},
      {[](nlohmann::json& j) { j["metadata"]["refinement"].erase("size_prior"); },
       "missing metadata.refinement.size_prior"},
      {[](nlohmann::json& j) { j["metadata"]["refinement"]["size_prior"].erase("height"); },
       "missing metadata.refinement.size_prior.height"},
      {[](nlohmann::json& j) { j["metadata"]["refinement"]["size_prior"]["length"]["sd"] = 0; },
       "size_prior.length"},
      {[](nlohmann::json& j) { j["metadata"]["refinement"]["size_prior"]["width"]["mean"] = -1.5; },
       "size_prior.width"},
      {[](nlohmann::json& j) {
         j["metadata"]["refinement"]["size_prior"]["height"]["mean"] = "tall";
       },
       "metadata.refinement.size_prior.height.mean must be a number"},
      {[](nlohmann::json& j) {
         j["metadata"]["refinement"]["size_prior"]["height"]["mean"] = 1000;
       },
       "size_prior has a mean or sd over"},
      {[](nlohmann::json& j) { j["metadata"]["refinement"]["method"] = "centre"; },
       "only for the method box_fit"},
  };
  for (const auto& c : cases) {
    const std::string e = errorOf(editHeader(b, c.edit));
    EXPECT_NE(e.find(c.expect), std::string::npos) << "expected '" << c.expect << "' in: " << e;
  }
}

// The heading method: every method with every heading it allows round-trips (the key written only
// when set), files without the key get the method's own, contradictions and unknown names are
// refused naming the field, on writing and on reading.
TEST(ModelFile, HeadingMethodRoundTripsAndDefaultsToTheMethodsOwn) {
  ModelMetadata m = meta();
  m.class_name = "Cyclist";
  const BoxSizePrior prior{{1.76f, 0.1f}, {0.6f, 0.05f}, {1.74f, 0.1f}};
  const std::vector<HeadingMethod> all = {HeadingMethod::kBin, HeadingMethod::kCloseness,
                                          HeadingMethod::kPrincipalAxis};
  int round_trips = 0;
  for (BoxRefinement method : {BoxRefinement::kNone, BoxRefinement::kHeading,
                               BoxRefinement::kCentre, BoxRefinement::kBoxFit}) {
    const BoxSizePrior p = method == BoxRefinement::kBoxFit ? prior : BoxSizePrior();
    // Unset: not written, read back unset, the method's own.
    m.refinement = ModelRefinement{method, p, std::nullopt};
    const auto unset = serializeModel(smallNet(), m);
    editHeader(unset, [](nlohmann::json& j) {
      EXPECT_FALSE(j.at("metadata").at("refinement").contains("heading"));
    });
    const Model u = parseModel(unset, "unset.v3dmodel");
    ASSERT_TRUE(u.metadata.refinement.has_value());
    EXPECT_FALSE(u.metadata.refinement->heading.has_value());
    const bool refines = method == BoxRefinement::kHeading || method == BoxRefinement::kBoxFit;
    EXPECT_EQ(u.metadata.refinement->headingMethod(),
              refines ? HeadingMethod::kCloseness : HeadingMethod::kBin);
    for (HeadingMethod h : all) {
      m.refinement = ModelRefinement{method, p, h};
      const bool contradicts = !headingContradiction(*m.refinement).empty();
      EXPECT_EQ(contradicts,
                (method == BoxRefinement::kHeading && h == HeadingMethod::kBin) ||
                    (method == BoxRefinement::kBoxFit && h != HeadingMethod::kCloseness))
          << boxRefinementName(method) << " " << headingMethodName(h);
      if (contradicts) {
        try {
          serializeModel(smallNet(), m);
          ADD_FAILURE() << "written: " << boxRefinementName(method) << " " << headingMethodName(h);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("refinement.heading"), std::string::npos);
        }
        // Read from a file edited to say it: refused the same way.
        m.refinement = ModelRefinement{method, p, std::nullopt};
        const auto edited = editHeader(serializeModel(smallNet(), m), [&](nlohmann::json& j) {
          j["metadata"]["refinement"]["heading"] = headingMethodName(h);
        });
        EXPECT_NE(errorOf(edited).find("contradicts the method"), std::string::npos);
        continue;
      }
      const auto bytes = serializeModel(smallNet(), m);
      editHeader(bytes, [&](nlohmann::json& j) {
        EXPECT_EQ(j.at("metadata").at("refinement").at("heading"), headingMethodName(h));
      });
      const Model back = parseModel(bytes, "cyclist.v3dmodel");
      ASSERT_TRUE(back.metadata.refinement.has_value());
      EXPECT_EQ(back.metadata.refinement->method, method);
      ASSERT_TRUE(back.metadata.refinement->heading.has_value());
      EXPECT_EQ(*back.metadata.refinement->heading, h);
      EXPECT_EQ(back.metadata.refinement->headingMethod(), h);
      // Serialised again: the same bytes.
      EXPECT_EQ(serializeModel(smallNet(), back.metadata), bytes);
      EXPECT_EQ(parseHeadingMethod(headingMethodName(h), "x"), h);
      ++round_trips;
    }
  }
  EXPECT_EQ(round_trips, 9);
  m.refinement = ModelRefinement{BoxRefinement::kCentre, BoxSizePrior(), std::nullopt};
  const auto b = serializeModel(smallNet(), m);
  EXPECT_NE(
      errorOf(
          editHeader(b, [](nlohmann::json& j) { j["metadata"]["refinement"]["heading"] = "pca"; }))
          .find("metadata.refinement.heading \"pca\" is not a heading method"),
      std::string::npos);
  EXPECT_NE(
      errorOf(editHeader(b, [](nlohmann::json& j) { j["metadata"]["refinement"]["heading"] = 2; }))
          .find("metadata.refinement.heading must be a string"),
      std::string::npos);
  EXPECT_THROW(parseHeadingMethod("Principal_Axis", "--set-heading"), std::invalid_argument);
}

TEST(ModelFile, TruncatedAnywhereIsRejected) {
  const auto b = serializeModel(smallNet(), meta());
  for (std::size_t n = 0; n < b.size(); ++n) {
    const std::vector<std::uint8_t> t(b.begin(), b.begin() + n);
    const std::string e = errorOf(t);
    ASSERT_FALSE(e.empty()) << "truncation at " << n << " accepted";
  }
  EXPECT_NE(errorOf(std::vector<std::uint8_t>(b.begin(), b.end() - 1)).find("truncated"),
            std::string::npos);
  std::vector<std::uint8_t> longer = b;
  longer.push_back(0);
  EXPECT_NE(errorOf(longer).find("trailing"), std::string::npos);
}

TEST(ModelFile, FlippedBytesAreRejected) {
  const auto b = serializeModel(smallNet(), meta());
  for (std::size_t i = 0; i < b.size(); ++i) {
    std::vector<std::uint8_t> c = b;
    c[i] ^= static_cast<std::uint8_t>(1u << (i % 8));
    ASSERT_FALSE(errorOf(c).empty()) << "flip at " << i << " accepted";
  }
  std::vector<std::uint8_t> c = b;
  c[b.size() - 10] ^= 0x40;  // inside the weights
  EXPECT_NE(errorOf(c).find("checksum"), std::string::npos);
}

TEST(ModelFile, WrongMagicAndVersion) {
  auto b = serializeModel(smallNet(), meta());
  auto m = b;
  m[0] = 'X';
  EXPECT_NE(errorOf(m).find("magic"), std::string::npos);
  auto v = b;
  putU32(v, 8, 2);
  fixCrc(v);
  EXPECT_NE(errorOf(v).find("version 2"), std::string::npos);
  EXPECT_NE(errorOf({}).find("too short"), std::string::npos);
}

TEST(ModelFile, SchemaViolationsAreRejected) {
  const auto b = serializeModel(smallNet(), meta());
  EXPECT_EQ(errorOf(b), "");
  struct Case {
    std::function<void(nlohmann::json&)> edit;
    std::string expect;
  };
  const std::vector<Case> cases = {
      {[](nlohmann::json& j) { j["parameter_count"] = 5; }, "parameter_count"},
      {[](nlohmann::json& j) {
         j["architecture"]["layers"][1]["kernel"] = {5, 3, 3};
       },
       "parameters"},
      {[](nlohmann::json& j) {
         j["architecture"]["layers"][0]["kernel"] = {4, 3, 3};
       },
       "odd"},
      {[](nlohmann::json& j) {
         j["architecture"]["layers"][0]["kernel"] = {0, 3, 3};
       },
       "odd"},
      {[](nlohmann::json& j) {
         j["architecture"]["layers"][0]["kernel"] = {3, 3};
       },
       "3 integers"},
      {[](nlohmann::json& j) { j["architecture"]["layers"][1]["in_channels"] = 7; },
       "previous layer"},
      {[](nlohmann::json& j) { j["architecture"]["layers"][1]["relu"] = true; }, "linear"},
      {[](nlohmann::json& j) { j["architecture"]["layers"][0]["relu"] = 1; }, "true or false"},
      {[](nlohmann::json& j) { j["architecture"]["input_channels"] = "six"; }, "integer"},
      {[](nlohmann::json& j) { j["architecture"].erase("layers"); }, "missing architecture.layers"},
      {[](nlohmann::json& j) { j["metadata"]["cell_size"] = -0.2; }, "cell_size"},
      {[](nlohmann::json& j) { j["metadata"]["box"]["width"] = 0; }, "box"},
      {[](nlohmann::json& j) { j["metadata"]["orientation_bins"] = 0; }, "orientation_bins"},
      {[](nlohmann::json& j) {
         j["metadata"]["output_box"] = {{"length", 3.9}, {"width", 0}, {"height", 1.5}};
       },
       "output_box"},
      {[](nlohmann::json& j) {
         j["metadata"]["output_box"] = {{"length", 3.9}};
       },
       "width"},
      {[](nlohmann::json& j) { j["metadata"].erase("provenance"); }, "provenance"},
      {[](nlohmann::json& j) { j["format"] = "other"; }, "format"},
      {[](nlohmann::json& j) { j = nlohmann::json::array(); }, "object"},
  };
  for (const auto& c : cases) {
    const std::string e = errorOf(editHeader(b, c.edit));
    EXPECT_NE(e.find(c.expect), std::string::npos) << "expected '" << c.expect << "' in: " << e;
  }
  // JSON that does not parse
  auto bad = b;
  bad[16] = '#';
  fixCrc(bad);
  EXPECT_NE(errorOf(bad).find("JSON"), std::string::npos);
}

TEST(ModelFile, NonFiniteWeightsAndPositiveBiasesAreRejected) {
  const Network net = smallNet();
  auto b = serializeModel(net, meta());
  const std::size_t n = net.parameterCount();
  const std::size_t first = b.size() - 4 - 4 * n;
  auto nan = b;
  putU32(nan, first + 4 * 3, 0x7FC00000u);
  fixCrc(nan);
  EXPECT_NE(errorOf(nan).find("parameter 3 is not finite"), std::string::npos);
  auto inf = b;
  putU32(inf, first, 0x7F800000u);
  fixCrc(inf);
  EXPECT_NE(errorOf(inf).find("not finite"), std::string::npos);
  auto pos = b;  // last parameter is the score layer's bias
  putU32(pos, b.size() - 8, 0x3F800000u);
  fixCrc(pos);
  EXPECT_NE(errorOf(pos).find("positive bias"), std::string::npos);
  Network p = smallNet();
  p.layer(0).biases()[0] = 1.0f;
  EXPECT_THROW(serializeModel(p, meta()), std::invalid_argument);
  ModelMetadata m = meta();
  m.cell_size = 0;
  EXPECT_THROW(serializeModel(net, m), std::invalid_argument);
}

TEST(ModelFile, MissingFileAndCrcReference) {
  EXPECT_THROW(loadModel("/nonexistent/dir/model.v3d"), ModelFileError);
  const std::uint8_t s[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(crc32(s, 9), 0xCBF43926u);  // the standard CRC-32 check value
}

}  // namespace
