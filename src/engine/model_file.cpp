#include "pcl_vote3deep/engine/model_file.h"

#include <zlib.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "pcl_vote3deep/common/number_text.h"
#include "pcl_vote3deep/engine/byte_stream.h"

namespace pcl_vote3deep {

namespace {

constexpr char kMagic[8] = {'V', '3', 'D', 'M', 'O', 'D', 'E', 'L'};
constexpr std::uint32_t kMaxHeader = 16u << 20;

using json = nlohmann::json;

constexpr BoxRefinement kRefinements[] = {BoxRefinement::kNone, BoxRefinement::kHeading,
                                          BoxRefinement::kCentre, BoxRefinement::kBoxFit};

constexpr HeadingMethod kHeadingMethods[] = {HeadingMethod::kBin, HeadingMethod::kCloseness,
                                             HeadingMethod::kPrincipalAxis};

void checkRefinement(const ModelRefinement& r, const std::string& who) {
  const std::string contradiction = headingContradiction(r);
  if (!contradiction.empty())
    throw std::invalid_argument(who + "metadata refinement.heading: " + contradiction);
  const BoxSizePrior& p = r.size_prior;
  const std::string field = who + "metadata refinement.size_prior";
  if (r.method != BoxRefinement::kBoxFit) {
    for (const SizeDistribution* d : {&p.length, &p.width, &p.height})
      if (d->mean != 0.0f || d->sd != 0.0f)
        throw std::invalid_argument(field + " is only for the method box_fit, not " +
                                    boxRefinementName(r.method));
    return;
  }
  if (const char* dim = p.invalidDimension())
    throw std::invalid_argument(field + "." + dim +
                                ": mean and sd must be finite and > 0 (box_fit's size prior)");
  for (const SizeDistribution* d : {&p.length, &p.width, &p.height})
    if (d->mean > kModelBounds.max_box_size || d->sd > kModelBounds.max_box_size)
      throw std::invalid_argument(field + " has a mean or sd over " +
                                  numberText(kModelBounds.max_box_size) + " m");
}

void checkMetadata(const ModelMetadata& m, const std::string& who) {
  auto bad = [&](const std::string& what) { throw std::invalid_argument(who + what); };
  const ModelBounds& k = kModelBounds;
  if (m.class_name.empty()) bad("metadata class_name is empty");
  if (!(m.cell_size > 0.0f) || !std::isfinite(m.cell_size))
    bad("metadata cell_size must be positive");
  if (!(m.cell_size >= k.min_cell_size && m.cell_size <= k.max_cell_size))
    bad("metadata cell_size " + numberText(m.cell_size) + " m is outside [" +
        numberText(k.min_cell_size) + ", " + numberText(k.max_cell_size) + "] m");
  if (!(m.box.length > 0.0f) || !(m.box.width > 0.0f) || !(m.box.height > 0.0f) ||
      !std::isfinite(m.box.length) || !std::isfinite(m.box.width) || !std::isfinite(m.box.height))
    bad("metadata box dimensions must be positive (got " + std::to_string(m.box.length) + " x " +
        std::to_string(m.box.width) + " x " + std::to_string(m.box.height) +
        "; set the class's fixed box, e.g. defaultClassBox() or the 95th percentile of the "
        "training labels)");
  if (m.box.length > k.max_box_size || m.box.width > k.max_box_size ||
      m.box.height > k.max_box_size)
    bad("metadata box " + numberText(m.box.length) + " x " + numberText(m.box.width) + " x " +
        numberText(m.box.height) + " m has a side over " + numberText(k.max_box_size) + " m");
  const ObjectBox& o = m.output_box;
  if (o.length > k.max_box_size || o.width > k.max_box_size || o.height > k.max_box_size)
    bad("metadata output_box has a side over " + numberText(k.max_box_size) + " m");
  const bool unset = o.length == 0.0f && o.width == 0.0f && o.height == 0.0f;
  if (!unset && !(o.length > 0.0f && o.width > 0.0f && o.height > 0.0f && std::isfinite(o.length) &&
                  std::isfinite(o.width) && std::isfinite(o.height)))
    bad("metadata output_box dimensions must all be positive (or all 0: the fixed box)");
  if (m.orientation_bins < 1 || m.orientation_bins > 360)
    bad("metadata orientation_bins must be in [1, 360]");
  if (!(std::abs(m.orientation_span - kPi) < 1e-4 || std::abs(m.orientation_span - kTwoPi) < 1e-4))
    bad("metadata orientation_span must be pi or 2 pi");
  if (!(m.nms_overlap >= 0.0f && m.nms_overlap <= 1.0f))
    bad("metadata nms_overlap must be in [0, 1]");
  if (m.features != kVoxelFeatureDefinition)
    bad("metadata features \"" + m.features + "\" is not supported (expected \"" +
        std::string(kVoxelFeatureDefinition) + "\")");
  if (!std::isfinite(m.score_threshold)) bad("metadata score_threshold must be finite");
  if (std::abs(m.score_threshold) > k.max_abs_score_threshold)
    bad("metadata score_threshold " + numberText(m.score_threshold) + " is outside [-" +
        numberText(k.max_abs_score_threshold) + ", " + numberText(k.max_abs_score_threshold) + "]");
  if (!(m.intensity_scale >= k.min_intensity_scale && m.intensity_scale <= k.max_intensity_scale))
    bad("metadata intensity_scale " + numberText(m.intensity_scale) + " is outside [" +
        numberText(k.min_intensity_scale) + ", " + numberText(k.max_intensity_scale) + "]");
  if (m.refinement) checkRefinement(*m.refinement, who);
  if (m.score_search) {
    const std::string problem = scoreSearchProblem(*m.score_search);
    if (!problem.empty()) bad("metadata score_search: " + problem);
    if (m.score_search->margin > k.max_abs_score_threshold)
      bad("metadata score_search margin " + numberText(m.score_search->margin) + " is over " +
          numberText(k.max_abs_score_threshold));
  }
}

/// Why parameter value v (index i) is refused, or "" if it is fine.
std::string parameterProblem(float v, std::size_t i) {
  if (!std::isfinite(v)) return "parameter " + std::to_string(i) + " is not finite";
  if (std::abs(v) > kModelBounds.max_abs_parameter)
    return "parameter " + std::to_string(i) + " has magnitude " + numberText(std::abs(v)) +
           ", more than " + numberText(kModelBounds.max_abs_parameter);
  return "";
}

/// Typed access to a JSON member; throws std::invalid_argument naming the path.
const json& member(const json& j, const char* key, const std::string& path) {
  if (!j.is_object()) throw std::invalid_argument(path + " must be an object");
  auto it = j.find(key);
  if (it == j.end()) throw std::invalid_argument("missing " + path + "." + key);
  return *it;
}
int getInt(const json& j, const char* key, const std::string& path) {
  const json& v = member(j, key, path);
  if (!v.is_number_integer()) throw std::invalid_argument(path + "." + key + " must be an integer");
  const auto x = v.get<std::int64_t>();
  if (x < -(1LL << 30) || x > (1LL << 30))
    throw std::invalid_argument(path + "." + key + " out of range");
  return static_cast<int>(x);
}
float getFloat(const json& j, const char* key, const std::string& path) {
  const json& v = member(j, key, path);
  if (!v.is_number()) throw std::invalid_argument(path + "." + key + " must be a number");
  return v.get<float>();
}
std::string getString(const json& j, const char* key, const std::string& path) {
  const json& v = member(j, key, path);
  if (!v.is_string()) throw std::invalid_argument(path + "." + key + " must be a string");
  return v.get<std::string>();
}
bool getBool(const json& j, const char* key, const std::string& path) {
  const json& v = member(j, key, path);
  if (!v.is_boolean()) throw std::invalid_argument(path + "." + key + " must be true or false");
  return v.get<bool>();
}

json sizeJson(const SizeDistribution& d) { return {{"mean", d.mean}, {"sd", d.sd}}; }

SizeDistribution sizeFromJson(const json& j, const char* key, const std::string& path) {
  const json& d = member(j, key, path);
  const std::string p = path + "." + key;
  return SizeDistribution{getFloat(d, "mean", p), getFloat(d, "sd", p)};
}

json refinementJson(const ModelRefinement& r) {
  json out = {{"method", boxRefinementName(r.method)}};
  if (r.method == BoxRefinement::kBoxFit)
    out["size_prior"] = {{"length", sizeJson(r.size_prior.length)},
                         {"width", sizeJson(r.size_prior.width)},
                         {"height", sizeJson(r.size_prior.height)}};
  if (r.heading) out["heading"] = headingMethodName(*r.heading);
  return out;
}

ModelRefinement refinementFromJson(const json& j) {
  const std::string path = "metadata.refinement";
  ModelRefinement r;
  r.method = parseBoxRefinement(getString(j, "method", path), path + ".method");
  if (j.contains("size_prior")) {
    const json& p = member(j, "size_prior", path);
    const std::string pp = path + ".size_prior";
    r.size_prior = BoxSizePrior{sizeFromJson(p, "length", pp), sizeFromJson(p, "width", pp),
                                sizeFromJson(p, "height", pp)};
  } else if (r.method == BoxRefinement::kBoxFit) {
    throw std::invalid_argument("missing " + path + ".size_prior (the method box_fit needs it)");
  }
  if (j.contains("heading"))
    r.heading = parseHeadingMethod(getString(j, "heading", path), path + ".heading");
  return r;
}

/// The value of `values` whose name(value) is `name`; throws std::invalid_argument naming
/// `field`, `what` it should be and the names allowed otherwise.
template <class E, std::size_t N>
E parseEnumName(const std::string& name, const std::string& field, const E (&values)[N],
                const char* (*nameOf)(E), const char* what) {
  std::string names;
  for (E v : values) {
    if (name == nameOf(v)) return v;
    names += std::string(names.empty() ? "" : ", ") + nameOf(v);
  }
  throw std::invalid_argument(field + " \"" + name + "\" is not " + what + " (" + names + ")");
}

}  // namespace

const char* boxRefinementName(BoxRefinement method) {
  switch (method) {
    case BoxRefinement::kNone:
      return "none";
    case BoxRefinement::kHeading:
      return "heading";
    case BoxRefinement::kCentre:
      return "centre";
    case BoxRefinement::kBoxFit:
      return "box_fit";
  }
  return "none";
}

BoxRefinement parseBoxRefinement(const std::string& name, const std::string& field) {
  return parseEnumName(name, field, kRefinements, boxRefinementName, "a refinement");
}

const char* headingMethodName(HeadingMethod method) {
  switch (method) {
    case HeadingMethod::kBin:
      return "bin";
    case HeadingMethod::kCloseness:
      return "closeness";
    case HeadingMethod::kPrincipalAxis:
      return "principal_axis";
  }
  return "bin";
}

HeadingMethod parseHeadingMethod(const std::string& name, const std::string& field) {
  return parseEnumName(name, field, kHeadingMethods, headingMethodName, "a heading method");
}

std::string headingContradiction(const ModelRefinement& r) {
  if (!r.heading) return "";
  if (r.method == BoxRefinement::kHeading && *r.heading == HeadingMethod::kBin)
    return "heading bin contradicts the method heading (its heading is refined)";
  if (r.method == BoxRefinement::kBoxFit && *r.heading != HeadingMethod::kCloseness)
    return std::string("heading ") + headingMethodName(*r.heading) +
           " contradicts the method box_fit (the box fit starts with the closeness search)";
  return "";
}

std::uint32_t crc32(const std::uint8_t* data, std::size_t n, std::uint32_t crc) {
  return static_cast<std::uint32_t>(::crc32_z(crc, data, n));  // zlib's CRC-32
}

std::vector<std::uint8_t> serializeModel(const Network& net, const ModelMetadata& m) {
  checkMetadata(m, "serializeModel: ");
  const std::vector<float> params = net.flatParameters();
  for (std::size_t i = 0; i < params.size(); ++i) {
    const std::string problem = parameterProblem(params[i], i);
    if (!problem.empty()) throw std::invalid_argument("serializeModel: " + problem);
  }
  for (std::size_t i = 0; i < net.numLayers(); ++i)
    for (float b : net.layer(i).biases())
      if (b > 0.0f)
        throw std::invalid_argument("serializeModel: layer " + std::to_string(i) +
                                    " has a positive bias (call clampBiases())");
  const ModelDescription& d = net.description();
  json arch;
  arch["name"] = d.name;
  arch["input_channels"] = d.input_channels;
  arch["layers"] = json::array();
  for (std::size_t i = 0; i < net.numLayers(); ++i) {
    const auto& l = net.layer(i);
    arch["layers"].push_back({{"kernel", {l.kernel().x, l.kernel().y, l.kernel().z}},
                              {"in_channels", l.inChannels()},
                              {"out_channels", l.outChannels()},
                              {"relu", l.relu()}});
  }
  json meta = {
      {"class_name", m.class_name},
      {"cell_size", m.cell_size},
      {"box", {{"length", m.box.length}, {"width", m.box.width}, {"height", m.box.height}}},
      {"orientation_bins", m.orientation_bins},
      {"score_threshold", m.score_threshold},
      {"orientation_span", m.orientation_span},
      {"nms_overlap", m.nms_overlap},
      {"features", m.features},
      {"intensity_scale", m.intensity_scale},
      {"provenance", m.provenance}};
  if (m.refinement) meta["refinement"] = refinementJson(*m.refinement);
  if (m.score_search)
    meta["score_search"] = {{"stride", m.score_search->stride},
                            {"margin", m.score_search->margin},
                            {"stride_y", m.score_search->stride_y}};
  if (m.output_box.length > 0.0f)
    meta["output_box"] = {{"length", m.output_box.length},
                          {"width", m.output_box.width},
                          {"height", m.output_box.height}};
  json header = {{"format", "vote3deep-model"},
                 {"architecture", arch},
                 {"metadata", meta},
                 {"parameter_count", params.size()}};
  const std::string h = header.dump(1);
  ByteWriter w;
  w.putBytes(kMagic, sizeof kMagic);
  w.put<std::uint32_t>(kModelFormatVersion);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(h.size()));
  w.putBytes(h.data(), h.size());
  w.putFloats(params);
  w.put<std::uint32_t>(crc32(w.bytes().data(), w.bytes().size()));
  return w.release();
}

Model parseModel(const std::vector<std::uint8_t>& b, const std::string& source) {
  auto fail = [&](const std::string& what) -> void { throw ModelFileError(source, what); };
  const std::size_t n = b.size();
  if (n < 16)
    fail("not a Vote3Deep model file: " + std::to_string(n) +
         " bytes, too short for the file header");
  if (std::memcmp(b.data(), kMagic, 8) != 0)
    fail("not a Vote3Deep model file (bad magic, expected \"V3DMODEL\")");
  // Every read below is inside the sizes checked first (the reader's own check is a backstop).
  ByteReader<> r(b, 8, source);
  const auto version = r.get<std::uint32_t>();
  if (version != kModelFormatVersion)
    fail("unsupported model format version " + std::to_string(version) +
         " (this build reads version " + std::to_string(kModelFormatVersion) + ")");
  const auto hlen = r.get<std::uint32_t>();
  if (hlen == 0 || hlen > kMaxHeader) fail("invalid JSON header length " + std::to_string(hlen));
  if (16ull + hlen > n)
    fail("truncated: the JSON header needs " + std::to_string(hlen) + " bytes, the file has " +
         std::to_string(n - 16) + " after the file header");
  // Damage anywhere shows as a checksum mismatch: a header that no longer parses (or no longer
  // follows the schema) in a file whose checksum fails is reported as the corruption it is.
  const bool checksum_ok =
      ByteReader<>(b, n - 4, source).get<std::uint32_t>() == crc32(b.data(), n - 4);
  const std::string corrupted = "checksum mismatch (file corrupted): ";
  json header;
  try {
    header = json::parse(b.begin() + 16, b.begin() + 16 + hlen);
  } catch (const std::exception& e) {
    fail((checksum_ok ? std::string() : corrupted) + "JSON header does not parse: " + e.what());
  }
  ModelDescription d;
  ModelMetadata m;
  std::uint64_t count = 0;
  try {
    if (getString(header, "format", "header") != "vote3deep-model")
      throw std::invalid_argument("header.format must be \"vote3deep-model\"");
    const json& arch = member(header, "architecture", "header");
    d.name = getString(arch, "name", "architecture");
    d.input_channels = getInt(arch, "input_channels", "architecture");
    const json& layers = member(arch, "layers", "architecture");
    if (!layers.is_array() || layers.empty())
      throw std::invalid_argument("architecture.layers must be a non-empty array");
    if (layers.size() > 64) throw std::invalid_argument("architecture.layers: too many layers");
    int cin = d.input_channels;
    for (std::size_t i = 0; i < layers.size(); ++i) {
      const std::string p = "architecture.layers[" + std::to_string(i) + "]";
      const json& k = member(layers[i], "kernel", p);
      if (!k.is_array() || k.size() != 3)
        throw std::invalid_argument(p + ".kernel must be an array of 3 integers");
      int ks[3];
      for (int a = 0; a < 3; ++a) {
        if (!k[a].is_number_integer())
          throw std::invalid_argument(p + ".kernel must hold integers");
        const auto v = k[a].get<std::int64_t>();
        if (v <= 0 || v % 2 == 0 || v > 255)
          throw std::invalid_argument(p + ".kernel sizes must be odd and in [1, 255], got " +
                                      std::to_string(v));
        ks[a] = static_cast<int>(v);
      }
      LayerDescription l;
      l.kernel = KernelSize{ks[0], ks[1], ks[2]};
      const int lin = getInt(layers[i], "in_channels", p);
      if (lin != cin)
        throw std::invalid_argument(p + ".in_channels is " + std::to_string(lin) +
                                    " but the previous layer gives " + std::to_string(cin));
      l.out_channels = getInt(layers[i], "out_channels", p);
      if (l.out_channels <= 0 || l.out_channels > 4096)
        throw std::invalid_argument(p + ".out_channels must be in [1, 4096]");
      l.relu = getBool(layers[i], "relu", p);
      d.layers.push_back(l);
      cin = l.out_channels;
    }
    if (d.input_channels <= 0 || d.input_channels > 4096)
      throw std::invalid_argument("architecture.input_channels must be in [1, 4096]");
    d.validate();
    const json& meta = member(header, "metadata", "header");
    m.class_name = getString(meta, "class_name", "metadata");
    m.cell_size = getFloat(meta, "cell_size", "metadata");
    const json& box = member(meta, "box", "metadata");
    m.box.length = getFloat(box, "length", "metadata.box");
    m.box.width = getFloat(box, "width", "metadata.box");
    m.box.height = getFloat(box, "height", "metadata.box");
    m.orientation_bins = getInt(meta, "orientation_bins", "metadata");
    m.score_threshold = getFloat(meta, "score_threshold", "metadata");
    m.provenance = getString(meta, "provenance", "metadata");
    // Keys added after version 1's first release: optional, defaults when absent.
    if (meta.contains("orientation_span"))
      m.orientation_span = getFloat(meta, "orientation_span", "metadata");
    if (meta.contains("nms_overlap")) m.nms_overlap = getFloat(meta, "nms_overlap", "metadata");
    if (meta.contains("features")) m.features = getString(meta, "features", "metadata");
    if (meta.contains("intensity_scale"))
      m.intensity_scale = getFloat(meta, "intensity_scale", "metadata");
    if (meta.contains("output_box")) {
      const json& ob = member(meta, "output_box", "metadata");
      m.output_box.length = getFloat(ob, "length", "metadata.output_box");
      m.output_box.width = getFloat(ob, "width", "metadata.output_box");
      m.output_box.height = getFloat(ob, "height", "metadata.output_box");
    }
    if (meta.contains("refinement"))
      m.refinement = refinementFromJson(member(meta, "refinement", "metadata"));
    if (meta.contains("score_search")) {
      const json& ss = member(meta, "score_search", "metadata");
      m.score_search = ScoreSearch{
          getInt(ss, "stride", "metadata.score_search"),
          getFloat(ss, "margin", "metadata.score_search"),
          ss.contains("stride_y") ? getInt(ss, "stride_y", "metadata.score_search") : 1};
    }
    checkMetadata(m, "");
    const json& pc = member(header, "parameter_count", "header");
    if (!pc.is_number_unsigned())
      throw std::invalid_argument("header.parameter_count must be a non-negative integer");
    count = pc.get<std::uint64_t>();
  } catch (const std::invalid_argument& e) {
    fail((checksum_ok ? std::string() : corrupted) + "invalid header: " + e.what());
  }
  auto net = std::make_shared<Network>(d);
  if (count != net->parameterCount())
    fail("header.parameter_count is " + std::to_string(count) + " but the architecture has " +
         std::to_string(net->parameterCount()) + " parameters");
  const std::uint64_t expected = 16ull + hlen + 8 + 4 * count + 4;
  if (n < expected)
    fail("truncated: expected " + std::to_string(expected) + " bytes, the file has " +
         std::to_string(n));
  if (n > expected)
    fail(std::to_string(n - expected) + " unexpected trailing bytes after the checksum");
  const std::uint32_t stored = ByteReader<>(b, n - 4, source).get<std::uint32_t>();
  const std::uint32_t actual = crc32(b.data(), n - 4);
  if (stored != actual) fail("checksum mismatch (file corrupted)");
  ByteReader<> params_reader(b, 16 + hlen, source);
  const auto stored_count = params_reader.get<std::uint64_t>();
  if (stored_count != count)
    fail("parameter block holds " + std::to_string(stored_count) + " values, header says " +
         std::to_string(count));
  std::vector<float> params(count);
  for (std::size_t i = 0; i < count; ++i) {
    params[i] = params_reader.get<float>();
    const std::string problem = parameterProblem(params[i], i);
    if (!problem.empty()) fail(problem);
  }
  net->setFlatParameters(params);
  for (std::size_t i = 0; i < net->numLayers(); ++i)
    for (float v : net->layer(i).biases())
      if (v > 0.0f)
        fail("layer " + std::to_string(i) + " has a positive bias (biases must be <= 0)");
  return Model{m, net};
}

void saveModel(const std::string& path, const Network& net, const ModelMetadata& metadata) {
  std::vector<std::uint8_t> b;
  try {
    b = serializeModel(net, metadata);
  } catch (const std::invalid_argument& e) {
    throw ModelFileError(path, e.what());
  }
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw ModelFileError(path, "cannot open for writing");
  f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  f.close();
  if (!f) throw ModelFileError(path, "write failed");
}

Model loadModel(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ModelFileError(path, "is a folder, not a model file");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw ModelFileError(path, "cannot open for reading");
  std::vector<std::uint8_t> b((std::istreambuf_iterator<char>(f)),
                              std::istreambuf_iterator<char>());
  if (f.bad()) throw ModelFileError(path, "read failed");
  return parseModel(b, path);
}

}  // namespace pcl_vote3deep
