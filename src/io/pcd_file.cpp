// PCD files: a reader that checks every size the header declares against the file's real size
// and hard limits before anything is allocated, reads ascii, binary and binary_compressed data
// of any numeric field type (converted to float), and a binary writer for any point type.
#include "pcl_vote3deep/io/pcd_file.h"

#include <pcl/io/lzf.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <map>
#include <new>
#include <sstream>
#include <vector>

#include "cloud_fields.h"
#include "pcl_vote3deep/io/file_io.h"

namespace pcl_vote3deep {
namespace io_detail {

namespace {

struct PcdField {
  std::string name;
  ScalarType type = ScalarType::kFloat32;
  std::uint64_t size = 4, count = 1;
  std::uint64_t offset = 0;  ///< byte offset within a packed point record
};

struct PcdHeader {
  std::vector<PcdField> fields;
  std::uint64_t width = 0, height = 1, points = 0, point_size = 0;
  std::string data;            ///< ascii | binary | binary_compressed
  std::size_t data_begin = 0;  ///< offset of the first data byte in the file
  int lines = 0;               ///< header lines (for ascii line numbers)
  std::string viewpoint;       ///< the VIEWPOINT values as given, if not the identity
};

ScalarType pcdType(char type, std::uint64_t size, bool& ok) {
  ok = true;
  if (type == 'F' && size == 4) return ScalarType::kFloat32;
  if (type == 'F' && size == 8) return ScalarType::kFloat64;
  if (type == 'I' && size == 1) return ScalarType::kInt8;
  if (type == 'I' && size == 2) return ScalarType::kInt16;
  if (type == 'I' && size == 4) return ScalarType::kInt32;
  if (type == 'I' && size == 8) return ScalarType::kInt64;
  if (type == 'U' && size == 1) return ScalarType::kUInt8;
  if (type == 'U' && size == 2) return ScalarType::kUInt16;
  if (type == 'U' && size == 4) return ScalarType::kUInt32;
  if (type == 'U' && size == 8) return ScalarType::kUInt64;
  ok = false;
  return ScalarType::kFloat32;
}

std::uint64_t parseCount(const std::string& path, const std::string& key, const std::string& t,
                         std::uint64_t lo, std::uint64_t hi, int lineno) {
  errno = 0;
  char* e = nullptr;
  const unsigned long long v = std::strtoull(t.c_str(), &e, 10);
  if (t.empty() || t[0] == '-' || t[0] == '+' || *e != '\0' || errno == ERANGE || v < lo || v > hi)
    throw IoError(path,
                  "PCD header " + key + " value '" + t.substr(0, 40) + "' is not a count in [" +
                      std::to_string(lo) + ", " + std::to_string(hi) + "]",
                  lineno);
  return static_cast<std::uint64_t>(v);
}

PcdHeader parseHeader(const std::string& path, const std::string& bytes) {
  PcdHeader h;
  std::map<std::string, int> seen;
  std::vector<std::string> names, sizes, types, counts;
  bool have_width = false, have_points = false, have_data = false;
  std::size_t pos = 0;
  int lineno = 0;
  std::vector<std::string> tok;
  while (!have_data) {
    if (pos >= bytes.size()) throw IoError(path, "not a PCD file (no DATA line in the header)");
    if (pos > kMaxHeaderBytes)
      throw IoError(path, "not a PCD file (no DATA line in the first " +
                              std::to_string(kMaxHeaderBytes) + " bytes)");
    std::string line;
    nextLine(bytes, pos, line, kMaxHeaderBytes + 1);
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find('\0') != std::string::npos)
      throw IoError(path, "not a PCD file (binary bytes in the header)", lineno);
    splitTokens(line, tok);
    if (tok.empty() || tok[0][0] == '#') continue;
    const std::string key = tok[0];
    tok.erase(tok.begin());
    if (seen[key]++) throw IoError(path, "PCD header line " + key + " appears twice", lineno);
    auto count = [&](const std::string& t, std::uint64_t lo, std::uint64_t hi) {
      return parseCount(path, key, t, lo, hi, lineno);
    };
    if (key == "VERSION") {
      continue;
    } else if (key == "VIEWPOINT") {
      // tx ty tz qw qx qy qz: anything but 0 0 0 1 0 0 0 (or unparsable) is reported.
      static const double kIdentity[7] = {0, 0, 0, 1, 0, 0, 0};
      bool identity = tok.size() == 7;
      for (std::size_t k = 0; identity && k < 7; ++k) {
        double v = 0;
        identity = parseAsciiNumber(tok[k], v) && v == kIdentity[k];
      }
      if (!identity)
        for (const std::string& t : tok) h.viewpoint += (h.viewpoint.empty() ? "" : " ") + t;
      continue;
    } else if (key == "FIELDS") {
      names = tok;
    } else if (key == "SIZE") {
      sizes = tok;
    } else if (key == "TYPE") {
      types = tok;
    } else if (key == "COUNT") {
      counts = tok;
    } else if (key == "WIDTH" && tok.size() == 1) {
      h.width = count(tok[0], 0, kMaxCloudPoints);
      have_width = true;
    } else if (key == "HEIGHT" && tok.size() == 1) {
      h.height = count(tok[0], 0, kMaxCloudPoints);
    } else if (key == "POINTS" && tok.size() == 1) {
      h.points = count(tok[0], 0, kMaxCloudPoints);
      have_points = true;
    } else if (key == "DATA" && tok.size() == 1) {
      h.data = tok[0];
      have_data = true;
    } else {
      throw IoError(path, "not a PCD file (unexpected header line '" + line.substr(0, 40) + "')",
                    lineno);
    }
    if ((key == "FIELDS" || key == "SIZE" || key == "TYPE" || key == "COUNT") &&
        (tok.empty() || tok.size() > 4096))
      throw IoError(path, "PCD header " + key + " needs 1 to 4096 values", lineno);
  }
  h.data_begin = std::min(pos, bytes.size());
  h.lines = lineno;
  if (names.empty() || sizes.empty() || types.empty())
    throw IoError(path, "PCD header FIELDS/SIZE/TYPE lines are missing");
  if (sizes.size() != names.size() || types.size() != names.size() ||
      (!counts.empty() && counts.size() != names.size()))
    throw IoError(path, "PCD header FIELDS (" + std::to_string(names.size()) + "), SIZE (" +
                            std::to_string(sizes.size()) + "), TYPE (" +
                            std::to_string(types.size()) + ") and COUNT (" +
                            std::to_string(counts.size()) + ") lengths disagree");
  if (!have_width) throw IoError(path, "PCD header has no WIDTH");
  std::uint64_t wh = 0;
  if (!mulChecked(h.width, h.height, wh) || wh > kMaxCloudPoints)
    throw IoError(path, "PCD header WIDTH * HEIGHT is more than the " +
                            std::to_string(kMaxCloudPoints) + " points this reader accepts");
  if (!have_points) h.points = wh;
  if (h.points != wh)
    throw IoError(path, "PCD header POINTS (" + std::to_string(h.points) + ") != WIDTH * HEIGHT (" +
                            std::to_string(wh) + ")");
  std::uint64_t offset = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    PcdField f;
    f.name = names[i];
    f.size = parseCount(path, "SIZE", sizes[i], 1, 8, 0);
    if (types[i].size() != 1)
      throw IoError(path, "PCD field '" + f.name + "' has TYPE '" + types[i].substr(0, 20) +
                              "' (expected F, I or U)");
    bool ok = false;
    f.type = pcdType(types[i][0], f.size, ok);
    if (!ok)
      throw IoError(path, "PCD field '" + f.name + "' has TYPE " + types[i] + " with SIZE " +
                              sizes[i] + " (expected F 4/8, I or U 1/2/4/8)");
    f.count =
        counts.empty() ? 1 : parseCount(path, "COUNT", counts[i], 1, std::uint64_t(1) << 20, 0);
    f.offset = offset;
    offset += f.size * f.count;  // <= 4096 fields * 8 bytes * 2^20: no overflow
    h.fields.push_back(f);
  }
  h.point_size = offset;
  if (h.data != "ascii" && h.data != "binary" && h.data != "binary_compressed")
    throw IoError(path, "PCD header DATA '" + h.data.substr(0, 40) +
                            "' is not ascii, binary or binary_compressed");
  return h;
}

struct XyziFields {
  int index[4] = {-1, -1, -1, -1};  // x, y, z, intensity
  std::string intensity_name;       // "" if the cloud has none
};

XyziFields findXyzi(const std::string& path, const PcdHeader& h) {
  XyziFields xf;
  std::vector<std::string> names;
  for (const PcdField& f : h.fields) names.push_back(f.name);
  const int intensity = bestIntensityField(names);
  if (intensity >= 0) xf.intensity_name = names[static_cast<std::size_t>(intensity)];
  const std::string wanted[4] = {"x", "y", "z", xf.intensity_name};
  for (std::size_t i = 0; i < h.fields.size(); ++i)
    for (int k = 0; k < 4; ++k) {
      if (wanted[k].empty() || h.fields[i].name != wanted[k]) continue;
      if (xf.index[k] >= 0) throw IoError(path, "PCD field '" + wanted[k] + "' appears twice");
      if (h.fields[i].count != 1)
        throw IoError(path, "PCD field '" + wanted[k] + "' has COUNT " +
                                std::to_string(h.fields[i].count) + " (expected 1)");
      xf.index[k] = static_cast<int>(i);
    }
  if (xf.index[0] < 0 || xf.index[1] < 0 || xf.index[2] < 0)
    throw IoError(path, "cloud has no x, y, z fields");
  return xf;
}

void readAscii(const std::string& path, const std::string& bytes, const PcdHeader& h,
               const XyziFields& xf, pcl::PointCloud<pcl::PointXYZI>& cloud) {
  std::uint64_t tokens_per_point = 0;
  for (const PcdField& f : h.fields) tokens_per_point += f.count;
  const std::uint64_t remaining = bytes.size() - h.data_begin;
  // Every value takes at least one character: a bound on the points before reserving memory.
  std::uint64_t min_bytes = 0;
  if (!mulChecked(h.points, tokens_per_point, min_bytes) || min_bytes > remaining)
    throw IoError(path, "PCD ascii data is truncated (" + std::to_string(h.points) + " points of " +
                            std::to_string(tokens_per_point) + " values declared, " +
                            std::to_string(remaining) + " bytes of data)");
  checkCloudFits(path, h.points);
  // Column of each of x, y, z, intensity in a line.
  std::uint64_t column[4] = {0, 0, 0, 0};
  for (int k = 0; k < 4; ++k) {
    if (xf.index[k] < 0) continue;
    for (int i = 0; i < xf.index[k]; ++i) column[k] += h.fields[static_cast<std::size_t>(i)].count;
  }
  cloud.points.reserve(static_cast<std::size_t>(h.points));
  std::size_t pos = h.data_begin;
  int lineno = h.lines;
  std::vector<std::string> tok;
  std::string line;
  while (pos < bytes.size()) {
    nextLine(bytes, pos, line);
    ++lineno;
    splitTokens(line, tok);
    if (tok.empty()) continue;
    if (cloud.points.size() == h.points)
      throw IoError(
          path, "PCD ascii data holds more points than the header's " + std::to_string(h.points),
          lineno);
    if (tok.size() != tokens_per_point)
      throw IoError(path,
                    "PCD ascii point has " + std::to_string(tok.size()) + " values, expected " +
                        std::to_string(tokens_per_point),
                    lineno);
    double v[4] = {0, 0, 0, 0};
    for (std::size_t t = 0; t < tok.size(); ++t) {
      double value = 0;
      if (!parseAsciiNumber(tok[t], value))
        throw IoError(path, "PCD ascii value '" + tok[t].substr(0, 40) + "' is not a number",
                      lineno);
      for (int k = 0; k < 4; ++k)
        if (xf.index[k] >= 0 && column[k] == t) v[k] = value;
    }
    appendXyzi(v, cloud);
  }
  if (cloud.points.size() != h.points)
    throw IoError(path, "PCD ascii data is truncated: " + std::to_string(cloud.points.size()) +
                            " of " + std::to_string(h.points) + " points");
}

/// Fills the cloud from field-major (compressed) or point-major (binary) data.
void convertBinary(const unsigned char* data, const PcdHeader& h, const XyziFields& xf,
                   bool field_major, pcl::PointCloud<pcl::PointXYZI>& cloud) {
  const std::size_t n = static_cast<std::size_t>(h.points);
  cloud.points.resize(n);
  for (int k = 0; k < 4; ++k) {
    if (xf.index[k] < 0) continue;
    const PcdField& f = h.fields[static_cast<std::size_t>(xf.index[k])];
    const unsigned char* base =
        data + (field_major ? f.offset * h.points : f.offset);  // offset * points <= data size
    const std::size_t stride = static_cast<std::size_t>(field_major ? f.size : h.point_size);
    // Little-endian: PCL writes its memory as it is, and every host writing PCD files is.
    for (std::size_t i = 0; i < n; ++i) {
      const float v =
          static_cast<float>(readScalar(base + i * stride, f.type, ByteOrder::kLittleEndian));
      pcl::PointXYZI& p = cloud.points[i];
      (k == 0 ? p.x : k == 1 ? p.y : k == 2 ? p.z : p.intensity) = v;
    }
  }
}

std::uint32_t readU32(const std::string& bytes, std::size_t at) {
  std::uint32_t v;
  std::memcpy(&v, bytes.data() + at, 4);
  return v;
}

}  // namespace

CloudLoadStats readPcdFile(const std::string& path, pcl::PointCloud<pcl::PointXYZI>& cloud) {
  const std::string bytes = readWholeFile(path, kMaxCloudFileBytes);
  const PcdHeader h = parseHeader(path, bytes);
  const XyziFields xf = findXyzi(path, h);
  cloud.clear();
  const std::uint64_t remaining = bytes.size() - h.data_begin;
  std::uint64_t data_size = 0;
  if (!mulChecked(h.points, h.point_size, data_size))
    throw IoError(path, "PCD header sizes overflow (" + std::to_string(h.points) + " points of " +
                            std::to_string(h.point_size) + " bytes)");
  try {
    if (h.data == "ascii") {
      readAscii(path, bytes, h, xf, cloud);
    } else if (h.data == "binary") {
      // PCL's own writer pads binary files by up to a page: trailing bytes are ignored.
      if (remaining < data_size)
        throw IoError(path, "PCD binary data is truncated: " + std::to_string(remaining) +
                                " bytes, the header declares " + std::to_string(h.points) +
                                " points of " + std::to_string(h.point_size) +
                                " bytes = " + std::to_string(data_size));
      checkCloudFits(path, h.points);
      convertBinary(reinterpret_cast<const unsigned char*>(bytes.data() + h.data_begin), h, xf,
                    false, cloud);
    } else {
      if (remaining < 8)
        throw IoError(path, "PCD binary_compressed data is truncated (no size words)");
      const std::uint32_t compressed = readU32(bytes, h.data_begin);
      const std::uint32_t uncompressed = readU32(bytes, h.data_begin + 4);
      if (uncompressed != data_size)
        throw IoError(path, "PCD binary_compressed uncompressed size " +
                                std::to_string(uncompressed) + " != " + std::to_string(h.points) +
                                " points of " + std::to_string(h.point_size) + " bytes");
      if (compressed > remaining - 8)
        throw IoError(path, "PCD binary_compressed data is truncated (" +
                                std::to_string(compressed) + " compressed bytes declared, " +
                                std::to_string(remaining - 8) + " present)");
      // LZF expands at most 264 bytes per 3-byte back reference (88x): a larger claim is corrupt.
      if (uncompressed > 0 &&
          static_cast<std::uint64_t>(uncompressed) > 90 * std::uint64_t(compressed) + 64)
        throw IoError(path, "PCD binary_compressed sizes are impossible (" +
                                std::to_string(compressed) + " bytes cannot hold " +
                                std::to_string(uncompressed) + ")");
      checkCloudFits(path, h.points);
      std::vector<unsigned char> raw(uncompressed);
      if (uncompressed > 0 && pcl::lzfDecompress(bytes.data() + h.data_begin + 8, compressed,
                                                 raw.data(), uncompressed) != uncompressed)
        throw IoError(path, "PCD binary_compressed data is corrupt (decompression failed)");
      convertBinary(raw.data(), h, xf, true, cloud);
    }
  } catch (const std::bad_alloc&) {
    throw IoError(path, "out of memory for " + std::to_string(h.points) + " points");
  }
  CloudLoadStats stats = finishCloud(cloud, h.points, xf.intensity_name);
  stats.viewpoint = h.viewpoint.substr(0, 200);
  if (xf.index[3] >= 0)
    stats.intensity_type_scale =
        typeFullScale(h.fields[static_cast<std::size_t>(xf.index[3])].type);
  return stats;
}

}  // namespace io_detail

namespace {
bool pcdTypeOf(std::uint8_t datatype, char& type, int& size) {
  switch (datatype) {
    case pcl::PCLPointField::INT8:
      type = 'I';
      size = 1;
      return true;
    case pcl::PCLPointField::UINT8:
      type = 'U';
      size = 1;
      return true;
    case pcl::PCLPointField::INT16:
      type = 'I';
      size = 2;
      return true;
    case pcl::PCLPointField::UINT16:
      type = 'U';
      size = 2;
      return true;
    case pcl::PCLPointField::INT32:
      type = 'I';
      size = 4;
      return true;
    case pcl::PCLPointField::UINT32:
      type = 'U';
      size = 4;
      return true;
    case pcl::PCLPointField::INT64:
      type = 'I';
      size = 8;
      return true;
    case pcl::PCLPointField::UINT64:
      type = 'U';
      size = 8;
      return true;
    case pcl::PCLPointField::FLOAT32:
      type = 'F';
      size = 4;
      return true;
    case pcl::PCLPointField::FLOAT64:
      type = 'F';
      size = 8;
      return true;
    default:
      return false;
  }
}
}  // namespace

void savePcdBinary(const std::string& path, const pcl::PCLPointCloud2& blob) {
  std::vector<pcl::PCLPointField> fields(blob.fields.begin(), blob.fields.end());
  std::sort(
      fields.begin(), fields.end(),
      [](const pcl::PCLPointField& a, const pcl::PCLPointField& b) { return a.offset < b.offset; });
  std::ostringstream head;
  std::string line_size = "SIZE", line_type = "TYPE", line_count = "COUNT";
  head << "# .PCD v0.7 - Point Cloud Data file format (pcl_vote3deep)\nVERSION 0.7\nFIELDS";
  std::vector<int> sizes;
  for (const auto& f : fields) {
    char type = 0;
    int size = 0;
    if (!pcdTypeOf(f.datatype, type, size) || f.count == 0)
      throw IoError(path, "savePcdBinary: field '" + f.name + "' has an unsupported type");
    if (f.offset + static_cast<std::uint64_t>(size) * f.count > blob.point_step)
      throw IoError(path, "savePcdBinary: field '" + f.name + "' lies outside the point");
    head << ' ' << f.name;
    line_size += ' ' + std::to_string(size);
    line_type += std::string(" ") + type;
    line_count += ' ' + std::to_string(f.count);
    sizes.push_back(size * static_cast<int>(f.count));
  }
  const std::uint64_t n = static_cast<std::uint64_t>(blob.width) * blob.height;
  if (blob.data.size() < n * blob.point_step)
    throw IoError(path, "savePcdBinary: the cloud's data is shorter than its points");
  head << '\n'
       << line_size << '\n'
       << line_type << '\n'
       << line_count << "\nWIDTH " << blob.width << "\nHEIGHT " << blob.height
       << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n << '\n';
  // Empty clouds get an ascii header-only file: PCL's own reader rejects empty binary data.
  head << (n == 0 ? "DATA ascii\n" : "DATA binary\n");
  std::string out = head.str();
  std::size_t packed = 0;
  for (int s : sizes) packed += static_cast<std::size_t>(s);
  const std::size_t header_size = out.size();
  out.resize(header_size + packed * n);
  char* dst = &out[0] + header_size;
  for (std::uint64_t i = 0; i < n; ++i) {
    const std::uint8_t* src = blob.data.data() + i * blob.point_step;
    for (std::size_t k = 0; k < fields.size(); ++k) {
      std::memcpy(dst, src + fields[k].offset, static_cast<std::size_t>(sizes[k]));
      dst += sizes[k];
    }
  }
  writeWholeFile(path, out);
}

}  // namespace pcl_vote3deep
