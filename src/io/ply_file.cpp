// PLY files: a reader for the vertex element (x, y, z and an optional intensity of any numeric
// type, ascii or binary of either byte order; other elements and list properties are skipped),
// with every declared count checked against the file's real size before anything is allocated.
#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <new>
#include <vector>

#include "cloud_fields.h"
#include "pcl_vote3deep/io/file_io.h"

namespace pcl_vote3deep {
namespace io_detail {

namespace {

struct PlyProperty {
  std::string name;
  ScalarType type = ScalarType::kFloat32;
  bool is_list = false;
  ScalarType count_type = ScalarType::kUInt8;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyFormat { kAscii, kBinaryLittle, kBinaryBig };

bool plyType(const std::string& t, ScalarType& out) {
  static const std::pair<const char*, ScalarType> kTypes[] = {
      {"char", ScalarType::kInt8},      {"int8", ScalarType::kInt8},
      {"uchar", ScalarType::kUInt8},    {"uint8", ScalarType::kUInt8},
      {"short", ScalarType::kInt16},    {"int16", ScalarType::kInt16},
      {"ushort", ScalarType::kUInt16},  {"uint16", ScalarType::kUInt16},
      {"int", ScalarType::kInt32},      {"int32", ScalarType::kInt32},
      {"uint", ScalarType::kUInt32},    {"uint32", ScalarType::kUInt32},
      {"float", ScalarType::kFloat32},  {"float32", ScalarType::kFloat32},
      {"double", ScalarType::kFloat64}, {"float64", ScalarType::kFloat64}};
  for (const auto& k : kTypes)
    if (t == k.first) {
      out = k.second;
      return true;
    }
  return false;
}

/// What the header declares, and where the body starts.
struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  std::size_t body = 0;  ///< offset of the first byte after end_header
  int lines = 0;         ///< header lines (the body's line numbers continue from here)
};

/// Reads the header (magic, format, elements and their properties, end_header).
PlyHeader readPlyHeader(const std::string& path, const std::string& bytes) {
  std::size_t pos = 0;
  int lineno = 0;
  bool have_format = false, ended = false;
  PlyHeader h;
  PlyFormat& format = h.format;
  std::vector<PlyElement>& elements = h.elements;
  std::vector<std::string> tok;
  std::string line;
  while (!ended) {
    if (pos >= bytes.size() || pos > kMaxHeaderBytes)
      throw IoError(path,
                    lineno == 0 ? "not a PLY file (empty)" : "PLY header has no end_header line");
    nextLine(bytes, pos, line, kMaxHeaderBytes + 1);
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (lineno == 1) {
      if (line != "ply") throw IoError(path, "not a PLY file (missing 'ply' magic)", 1);
      continue;
    }
    splitTokens(line, tok);
    if (tok.empty()) continue;
    const std::string& key = tok[0];
    if (key == "comment" || key == "obj_info") continue;
    if (key == "end_header" && tok.size() == 1) {
      ended = true;
    } else if (key == "format" && tok.size() == 3 && !have_format) {
      if (tok[1] == "ascii")
        format = PlyFormat::kAscii;
      else if (tok[1] == "binary_little_endian")
        format = PlyFormat::kBinaryLittle;
      else if (tok[1] == "binary_big_endian")
        format = PlyFormat::kBinaryBig;
      else
        throw IoError(path, "PLY format '" + tok[1].substr(0, 40) + "' is not recognised", lineno);
      have_format = true;
    } else if (key == "element" && tok.size() == 3) {
      PlyElement e;
      e.name = tok[1];
      errno = 0;
      char* stop = nullptr;
      const unsigned long long n = std::strtoull(tok[2].c_str(), &stop, 10);
      if (tok[2][0] == '-' || *stop != '\0' || errno == ERANGE)
        throw IoError(
            path, "PLY element " + e.name + " count '" + tok[2].substr(0, 40) + "' is not a count",
            lineno);
      e.count = n;
      elements.push_back(e);
    } else if (key == "property" && !elements.empty() && (tok.size() == 3 || tok.size() == 5)) {
      PlyProperty p;
      bool ok = true;
      if (tok.size() == 5 && tok[1] == "list") {
        p.is_list = true;
        ok =
            plyType(tok[2], p.count_type) && isIntegerType(p.count_type) && plyType(tok[3], p.type);
        p.name = tok[4];
      } else if (tok.size() == 3) {
        ok = plyType(tok[1], p.type);
        p.name = tok[2];
      } else {
        ok = false;
      }
      if (!ok)
        throw IoError(path, "PLY property line '" + line.substr(0, 60) + "' has an unknown type",
                      lineno);
      if (elements.back().properties.size() >= 4096)
        throw IoError(path, "PLY element has more than 4096 properties", lineno);
      elements.back().properties.push_back(p);
    } else {
      throw IoError(path, "not a PLY file (unexpected header line '" + line.substr(0, 40) + "')",
                    lineno);
    }
  }
  if (!have_format) throw IoError(path, "PLY header has no format line");
  h.body = pos;
  h.lines = lineno;
  return h;
}

/// The vertex element's x, y, z and intensity properties (index[k] = -1 where absent).
struct PlyVertexFields {
  const PlyElement* vertex = nullptr;
  int index[4] = {-1, -1, -1, -1};  // x, y, z, intensity
  std::string intensity_name;       // "" if the cloud has none
};

PlyVertexFields plyVertexFields(const std::string& path, const std::vector<PlyElement>& elements) {
  PlyVertexFields f;
  const PlyElement*& vertex = f.vertex;
  for (const auto& e : elements)
    if (e.name == "vertex") vertex = &e;
  if (!vertex) throw IoError(path, "PLY file has no vertex element");
  if (vertex->count > kMaxCloudPoints)
    throw IoError(path, "PLY vertex count " + std::to_string(vertex->count) + " is more than the " +
                            std::to_string(kMaxCloudPoints) + " points this reader accepts");
  int* index = f.index;
  std::vector<std::string> names;
  for (const PlyProperty& p : vertex->properties) names.push_back(p.is_list ? "" : p.name);
  const int intensity = bestIntensityField(names);
  if (intensity >= 0) f.intensity_name = names[static_cast<std::size_t>(intensity)];
  const std::string& intensity_name = f.intensity_name;
  for (std::size_t i = 0; i < vertex->properties.size(); ++i) {
    const PlyProperty& p = vertex->properties[i];
    const int k = p.name == "x"                                ? 0
                  : p.name == "y"                              ? 1
                  : p.name == "z"                              ? 2
                  : intensity >= 0 && p.name == intensity_name ? 3
                                                               : -1;
    if (k < 0) continue;
    if (p.is_list) throw IoError(path, "PLY vertex property '" + p.name + "' is a list");
    if (index[k] >= 0) throw IoError(path, "PLY vertex property '" + p.name + "' appears twice");
    index[k] = static_cast<int>(i);
  }
  if (index[0] < 0 || index[1] < 0 || index[2] < 0)
    throw IoError(path, "cloud has no x, y, z fields");

  return f;
}

/// Reads one ascii item of element e (one line) at bytes[pos], the vertex's values into v (tok
/// and line: the caller's scratch).
void readPlyAsciiItem(const std::string& path, const std::string& bytes, const PlyElement& e,
                      std::uint64_t item, const int (&index)[4], bool is_vertex, std::size_t& pos,
                      int& lineno, std::vector<std::string>& tok, std::string& line,
                      double (&v)[4]) {
  // One item per line.
  while (true) {
    if (pos >= bytes.size())
      throw IoError(path, "PLY element " + e.name + " is truncated: " + std::to_string(item) +
                              " of " + std::to_string(e.count) + " items");
    nextLine(bytes, pos, line);
    ++lineno;
    splitTokens(line, tok);
    if (!tok.empty()) break;
  }
  std::size_t t = 0;
  for (std::size_t k = 0; k < e.properties.size(); ++k) {
    const PlyProperty& p = e.properties[k];
    double value = 0;
    if (t >= tok.size() || !parseAsciiNumber(tok[t], value))
      throw IoError(path,
                    "PLY " + e.name + " property '" + p.name + "': " +
                        (t >= tok.size() ? std::string("missing value")
                                         : "'" + tok[t].substr(0, 40) + "' is not a number"),
                    lineno);
    ++t;
    if (p.is_list) {
      if (!(value >= 0) || value != static_cast<double>(static_cast<std::uint64_t>(value)) ||
          value > static_cast<double>(tok.size()))
        throw IoError(path, "PLY " + e.name + " list '" + p.name + "' has a bad length", lineno);
      for (std::uint64_t j = 0; j < static_cast<std::uint64_t>(value); ++j, ++t) {
        double dummy = 0;
        if (t >= tok.size() || !parseAsciiNumber(tok[t], dummy))
          throw IoError(path, "PLY " + e.name + " list '" + p.name + "' is short or not numeric",
                        lineno);
      }
    } else if (is_vertex) {
      for (int c = 0; c < 4; ++c)
        if (index[c] == static_cast<int>(k)) v[c] = value;
    }
  }
  if (t != tok.size())
    throw IoError(path,
                  "PLY " + e.name + " item has " + std::to_string(tok.size()) +
                      " values, expected " + std::to_string(t),
                  lineno);
}

/// Reads one binary item of element e at bytes[pos] in the given byte order, the vertex's
/// values into v.
void readPlyBinaryItem(const std::string& path, const std::string& bytes, const PlyElement& e,
                       std::uint64_t item, const int (&index)[4], bool is_vertex, ByteOrder order,
                       std::size_t& pos, double (&v)[4]) {
  const unsigned char* data = reinterpret_cast<const unsigned char*>(bytes.data());
  for (std::size_t k = 0; k < e.properties.size(); ++k) {
    const PlyProperty& p = e.properties[k];
    const std::size_t s = scalarSize(p.is_list ? p.count_type : p.type);
    if (bytes.size() - std::min(pos, bytes.size()) < s)
      throw IoError(path,
                    "PLY element " + e.name + " is truncated at item " + std::to_string(item));
    const double value = readScalar(data + pos, p.is_list ? p.count_type : p.type, order);
    pos += s;
    if (p.is_list) {
      if (!(value >= 0))
        throw IoError(path, "PLY " + e.name + " list '" + p.name + "' has a negative length");
      std::uint64_t skip = 0;
      if (!mulChecked(static_cast<std::uint64_t>(value), scalarSize(p.type), skip) ||
          skip > bytes.size() - pos)
        throw IoError(path, "PLY element " + e.name + " is truncated (list '" + p.name + "')");
      pos += static_cast<std::size_t>(skip);
    } else if (is_vertex) {
      for (int c = 0; c < 4; ++c)
        if (index[c] == static_cast<int>(k)) v[c] = value;
    }
  }
}

}  // namespace

CloudLoadStats readPlyFile(const std::string& path, pcl::PointCloud<pcl::PointXYZI>& cloud) {
  const std::string bytes = readWholeFile(path, kMaxCloudFileBytes);
  const PlyHeader h = readPlyHeader(path, bytes);
  const PlyFormat format = h.format;
  const PlyVertexFields fields = plyVertexFields(path, h.elements);
  const PlyElement* vertex = fields.vertex;
  std::size_t pos = h.body;
  int lineno = h.lines;
  std::vector<std::string> tok;  // scratch of the ascii items
  std::string line;

  // ---- body ----
  const ByteOrder order =
      format == PlyFormat::kBinaryBig ? ByteOrder::kBigEndian : ByteOrder::kLittleEndian;
  cloud.clear();
  try {
    for (const PlyElement& e : h.elements) {
      const bool is_vertex = &e == vertex;
      if (e.count > 0 && e.properties.empty())
        throw IoError(path, "PLY element " + e.name + " has items but no properties");
      // Smallest item: every scalar, and every list's count with no entries.
      std::uint64_t min_item = 0;
      for (const PlyProperty& p : e.properties)
        min_item += format == PlyFormat::kAscii ? 2 : scalarSize(p.is_list ? p.count_type : p.type);
      std::uint64_t min_bytes = 0;
      const std::uint64_t remaining = bytes.size() - std::min(pos, bytes.size());
      if (!mulChecked(e.count, min_item, min_bytes) || min_bytes > remaining + 1)
        throw IoError(path, "PLY element " + e.name + " is truncated (" + std::to_string(e.count) +
                                " items declared, " + std::to_string(remaining) + " bytes left)");
      if (is_vertex) {
        checkCloudFits(path, e.count);
        cloud.points.reserve(static_cast<std::size_t>(e.count));
      }
      for (std::uint64_t item = 0; item < e.count; ++item) {
        double v[4] = {0, 0, 0, 0};
        if (format == PlyFormat::kAscii)
          readPlyAsciiItem(path, bytes, e, item, fields.index, is_vertex, pos, lineno, tok, line,
                           v);
        else
          readPlyBinaryItem(path, bytes, e, item, fields.index, is_vertex, order, pos, v);
        if (is_vertex) appendXyzi(v, cloud);
      }
      if (is_vertex) break;  // later elements (faces, ...) are not needed
    }
  } catch (const std::bad_alloc&) {
    throw IoError(path, "out of memory for " + std::to_string(vertex->count) + " points");
  }
  CloudLoadStats stats = finishCloud(cloud, vertex->count, fields.intensity_name);
  if (fields.index[3] >= 0)
    stats.intensity_type_scale =
        typeFullScale(vertex->properties[static_cast<std::size_t>(fields.index[3])].type);
  return stats;
}

}  // namespace io_detail
}  // namespace pcl_vote3deep
