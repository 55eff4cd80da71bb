// Fuzz test of every reader: the sample PCD (ascii, binary, binary_compressed, double fields),
// PLY (ascii, binary), velodyne .bin, label, calib and model files are mutated -- truncated at
// many offsets, random bytes flipped, header numbers replaced by huge / negative / junk values,
// type words replaced, clouds given other sensors' intensity field names and scales -- and each
// mutant is read in a child process under a memory limit and a time limit.  Every read must
// either return a result or throw an error naming the file: never a crash, a hang, an unbounded
// allocation or an exception of another kind; a cloud read must report its intensity field and
// range consistently, and the detector's scale decision on it must map it or refuse it.
//
// Seeded and quick by default (a few seconds).  A longer run:
//   VOTE3DEEP_FUZZ_ITERATIONS=20000 VOTE3DEEP_FUZZ_SEED=$RANDOM build/test/fuzz/test_reader_fuzz
#include <gtest/gtest.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/child_process_test_support.h"
#include "common/dirs_test_support.h"
#include "common/files_test_support.h"
#include "pcl_vote3deep/detection/intensity_scale.h"
#include "pcl_vote3deep/engine/model_file.h"
#include "pcl_vote3deep/evaluation/label_frames.h"
#include "pcl_vote3deep/io/point_cloud_io.h"
#include "pcl_vote3deep/kitti/kitti_calibration.h"
#include "pcl_vote3deep/kitti/kitti_label.h"

namespace fs = std::filesystem;
using namespace pcl_vote3deep;

namespace {

using pcl_vote3deep::test::slurp;
using pcl_vote3deep::test::writeText;

const std::string kSample = std::string(VOTE3DEEP_DATA_DIR) + "/kitti_sample";

std::size_t envOr(const char* name, std::size_t fallback) {
  const char* v = std::getenv(name);
  return v ? static_cast<std::size_t>(std::strtoull(v, nullptr, 10)) : fallback;
}

/// A reader under test: reads the file, throws on bad input.
struct Reader {
  std::string name, extension;
  std::function<void(const std::string&)> read;
  std::vector<std::string> samples;  // bytes of valid files
  bool text = false;
};

/// The first n points of a real frame.
pcl::PointCloud<pcl::PointXYZI> smallCloud(std::size_t n) {
  pcl::PointCloud<pcl::PointXYZI> full, out;
  loadPointCloud(kSample + "/velodyne/000000.bin", full);
  out.points.assign(full.points.begin(), full.points.begin() + static_cast<long>(n));
  out.width = static_cast<std::uint32_t>(n);
  out.height = 1;
  return out;
}

std::vector<Reader> makeReaders(const fs::path& dir) {
  const pcl::PointCloud<pcl::PointXYZI> cloud = smallCloud(60);
  std::vector<Reader> readers;
  auto cloudReader = [](const std::string& p) {
    pcl::PointCloud<pcl::PointXYZI> c;
    const CloudLoadStats s = loadPointCloud(p, c);
    std::vector<float> v;
    for (const auto& q : c) v.push_back(q.intensity);
    // No logic_error message names the file: the check reports it as a failure.
    if (s.has_intensity == s.intensity_field.empty() || s.intensity_min > s.intensity_max)
      throw std::logic_error("inconsistent intensity field / range in the load stats");
    if (!c.empty() && (*std::min_element(v.begin(), v.end()) != s.intensity_min ||
                       *std::max_element(v.begin(), v.end()) != s.intensity_max))
      throw std::logic_error("load stats range differs from the cloud's");
    if (!s.has_intensity && s.intensity_max != 0.0f)
      throw std::logic_error("a cloud without intensity has intensities");
    // What the detector does with it (as the apps report it, naming the file).
    try {
      // With the scale the field's type proves, as the apps pass it (a uint16 field of small
      // values is 16-bit, not an ambiguous 0-100 cloud).
      chooseIntensityScale(v, kAutoIntensityScale, s.intensity_type_scale);
    } catch (const std::runtime_error& e) {
      throw IoError(p, e.what());
    }
  };
  // PCD written by PCL itself, in its three encodings, plus double x y z / uint16 intensity.
  Reader pcd{"pcd", ".pcd", cloudReader, {}, false};
  pcl::PCDWriter w;
  const std::string tmp = (dir / "sample.pcd").string();
  w.writeASCII(tmp, cloud);
  pcd.samples.push_back(slurp(tmp));
  w.writeBinary(tmp, cloud);
  pcd.samples.push_back(slurp(tmp));
  w.writeBinaryCompressed(tmp, cloud);
  pcd.samples.push_back(slurp(tmp));
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(cloud, blob);
  {
    pcl::PCLPointCloud2 d;
    d.width = blob.width;
    d.height = 1;
    const char* names[4] = {"x", "y", "z", "intensity"};
    for (int k = 0; k < 4; ++k) {
      pcl::PCLPointField f;
      f.name = names[k];
      f.offset = static_cast<std::uint32_t>(8 * k);
      f.datatype = k < 3 ? pcl::PCLPointField::FLOAT64 : pcl::PCLPointField::UINT16;
      f.count = 1;
      d.fields.push_back(f);
    }
    d.point_step = 32;
    d.row_step = d.point_step * d.width;
    d.data.resize(d.row_step);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const double xyz[3] = {cloud[i].x, cloud[i].y, cloud[i].z};
      const std::uint16_t in = static_cast<std::uint16_t>(cloud[i].intensity * 100);
      std::memcpy(&d.data[i * 32], xyz, 24);
      std::memcpy(&d.data[i * 32 + 24], &in, 2);
    }
    w.writeBinary(tmp, d);
    pcd.samples.push_back(slurp(tmp));
    w.writeASCII(tmp, d);
    pcd.samples.push_back(slurp(tmp));
  }
  {
    // A ROS Velodyne driver's layout: x y z intensity ring time, intensity 0-255 as U1.
    std::ostringstream o;
    o << "VERSION 0.7\nFIELDS x y z intensity ring time\nSIZE 4 4 4 1 2 4\nTYPE F F F U U F\n"
         "COUNT 1 1 1 1 1 1\nWIDTH "
      << cloud.size() << "\nHEIGHT 1\nPOINTS " << cloud.size() << "\nDATA ascii\n";
    for (const auto& p : cloud)
      o << p.x << ' ' << p.y << ' ' << p.z << ' ' << static_cast<int>(255 * p.intensity + 0.5f)
        << " 3 0.05\n";
    pcd.samples.push_back(o.str());
  }
  readers.push_back(pcd);
  Reader ply{"ply", ".ply", cloudReader, {}, false};
  pcl::PLYWriter pw;
  const std::string tmp_ply = (dir / "sample.ply").string();
  pw.write(tmp_ply, cloud, false);
  ply.samples.push_back(slurp(tmp_ply));
  pw.write(tmp_ply, cloud, true);
  ply.samples.push_back(slurp(tmp_ply));
  readers.push_back(ply);
  Reader bin{"bin", ".bin", cloudReader, {}, false};
  bin.samples.push_back(slurp(kSample + "/velodyne/000000.bin").substr(0, 16 * 60));
  readers.push_back(bin);
  Reader label{"label", ".txt", [](const std::string& p) { readKittiLabels(p); }, {}, true};
  label.samples.push_back(slurp(kSample + "/label_2/000000.txt"));
  label.samples.push_back(slurp(kSample + "/label_2/000001.txt"));
  readers.push_back(label);
  Reader calib{"calib", ".txt", [](const std::string& p) { KittiCalibration::load(p); }, {}, true};
  calib.samples.push_back(slurp(kSample + "/calib/000000.txt"));
  readers.push_back(calib);
  Reader ids{"idlist", ".txt", [](const std::string& p) { readIdList(p); }, {}, true};
  ids.samples.push_back("000000\n000001\r\n\n  000007  \n");
  readers.push_back(ids);
  Reader model{"model", ".v3d", [](const std::string& p) { loadModel(p); }, {}, false};
  {
    Network net(paperModel('B', KernelSize{5, 5, 3}, 4));
    net.initializeHe(9);
    for (auto& p : net.parameters())
      if (p.is_bias)
        for (std::size_t i = 0; i < p.size; ++i) p.data[i] = -0.125f * static_cast<float>(i);
    ModelMetadata meta;
    meta.box = ObjectBox{1.0f, 0.9f, 1.9f};
    const std::vector<std::uint8_t> b = serializeModel(net, meta);
    model.samples.emplace_back(b.begin(), b.end());
  }
  readers.push_back(model);
  return readers;
}

/// Replaces the n-th number in the first header_bytes of s by `value`.
std::string replaceNumber(const std::string& s, std::size_t header_bytes, std::mt19937_64& rng,
                          const std::string& value) {
  const std::string head = s.substr(0, std::min(header_bytes, s.size()));
  std::vector<std::pair<std::size_t, std::size_t>> numbers;
  const std::regex re("[0-9]+(\\.[0-9]+)?(e[-+]?[0-9]+)?");
  for (auto it = std::sregex_iterator(head.begin(), head.end(), re); it != std::sregex_iterator();
       ++it)
    numbers.emplace_back(static_cast<std::size_t>(it->position()),
                         static_cast<std::size_t>(it->length()));
  if (numbers.empty()) return s;
  const auto& n = numbers[rng() % numbers.size()];
  return s.substr(0, n.first) + value + s.substr(n.first + n.second);
}

/// Replaces one word of the header by another.
std::string replaceWord(const std::string& s, std::size_t header_bytes, std::mt19937_64& rng) {
  static const char* kFrom[] = {" F",     " U",     " I", " 4",        " 8",     "float",
                                "uchar",  "double", "x",  "intensity", "binary", "ascii",
                                "vertex", "Car",    "P2", "DATA"};
  static const char* kTo[] = {" X",
                              " F",
                              " 3",
                              " 0",
                              " 16",
                              "float128",
                              "list",
                              "double",
                              "junk",
                              "x",
                              "binary_compressed",
                              "end_header",
                              "DontCare",
                              "-1",
                              "nan",
                              "1e400",
                              "",
                              "\n",
                              "COUNT",
                              "#"};
  const std::string from = kFrom[rng() % (sizeof(kFrom) / sizeof(*kFrom))];
  const std::size_t at =
      s.find(from, rng() % std::max<std::size_t>(1, std::min(header_bytes, s.size()) / 2));
  if (at == std::string::npos || at > header_bytes) return s;
  return s.substr(0, at) + kTo[rng() % (sizeof(kTo) / sizeof(*kTo))] + s.substr(at + from.size());
}

std::size_t headerBytes(const std::string& s, bool text);

/// Another sensor's cloud: the intensity field renamed (CloudCompare, Ouster, colour-only
/// clouds, a duplicated name) or, in a .bin, the reflectance on another scale (8 bit, 16 bit,
/// negative, tiny, huge).
std::string foreignCloud(const std::string& s, const Reader& r, std::mt19937_64& rng) {
  if (r.name == "bin") {
    static const float kScales[] = {255.0f, 65535.0f, -1.0f, 1e-3f, 1e6f, 4e9f};
    const float f = kScales[rng() % (sizeof(kScales) / sizeof(*kScales))];
    std::string m = s;
    for (std::size_t at = 12; at + 4 <= m.size(); at += 16) {
      float v;
      std::memcpy(&v, &m[at], 4);
      v *= f;
      std::memcpy(&m[at], &v, 4);
    }
    return m;
  }
  static const char* kNames[] = {"scalar_Intensity",   "Intensity", "reflectivity", "reflectance",
                                 "remission",          "i",         "rgb",          "intensity x",
                                 "intensity intensity"};
  const std::size_t hb = headerBytes(s, r.text);
  const std::size_t at = s.find("intensity");
  if (at == std::string::npos || at > hb) return s;
  return s.substr(0, at) + kNames[rng() % (sizeof(kNames) / sizeof(*kNames))] +
         s.substr(at + std::strlen("intensity"));
}

std::size_t headerBytes(const std::string& s, bool text) {
  if (text) return s.size();
  for (const char* end :
       {"DATA ascii\n", "DATA binary\n", "DATA binary_compressed\n", "end_header\n"}) {
    const std::size_t p = s.find(end);
    if (p != std::string::npos) return p + std::strlen(end);
  }
  return std::min<std::size_t>(s.size(), 512);
}

std::string mutate(const std::string& s, const Reader& r, std::mt19937_64& rng) {
  const std::size_t hb = headerBytes(s, r.text);
  static const char* kValues[] = {"0",
                                  "1",
                                  "4294967295",
                                  "4294967296",
                                  "18446744073709551615",
                                  "4611686018427387904",
                                  "99999999999999999999999",
                                  "-1",
                                  "-7",
                                  "268435456",
                                  "1e400",
                                  "nan",
                                  "abc",
                                  "3",
                                  "0x10",
                                  ""};
  std::string m = s;
  const bool cloud = r.name == "pcd" || r.name == "ply" || r.name == "bin";
  if (cloud && rng() % 4 == 0) return foreignCloud(s, r, rng);
  switch (rng() % 7) {
    case 0:  // truncate
      m = s.substr(0, rng() % (s.size() + 1));
      break;
    case 1:  // flip 1-8 random bytes
      for (int k = 0, n = 1 + static_cast<int>(rng() % 8); k < n && !m.empty(); ++k)
        m[rng() % m.size()] = static_cast<char>(rng());
      break;
    case 2:  // flip bytes in the header
      for (int k = 0, n = 1 + static_cast<int>(rng() % 3); k < n && hb > 0; ++k)
        m[rng() % hb] = static_cast<char>(rng());
      break;
    case 3:  // a header number -> huge / negative / junk
      m = replaceNumber(s, hb, rng, kValues[rng() % (sizeof(kValues) / sizeof(*kValues))]);
      break;
    case 4:  // a header word -> another
      m = replaceWord(s, hb, rng);
      break;
    case 5:  // duplicate or delete a header line
    {
      std::size_t a = rng() % std::max<std::size_t>(1, hb);
      a = s.rfind('\n', a);
      a = a == std::string::npos ? 0 : a + 1;
      const std::size_t b = s.find('\n', a);
      if (b == std::string::npos) break;
      const std::string line = s.substr(a, b - a + 1);
      m = rng() % 2 ? s.substr(0, a) + line + s.substr(a) : s.substr(0, a) + s.substr(b + 1);
      break;
    }
    default:  // append junk
      for (int k = 0, n = 1 + static_cast<int>(rng() % 64); k < n; ++k)
        m += static_cast<char>(rng());
  }
  // Model files: with a fixed checksum the damage reaches the parser behind the CRC.
  if (r.name == "model" && m.size() >= 4 && rng() % 2) {
    const std::uint32_t c = crc32(reinterpret_cast<const std::uint8_t*>(m.data()), m.size() - 4);
    for (int i = 0; i < 4; ++i) m[m.size() - 4 + i] = static_cast<char>(c >> (8 * i));
  }
  return m;
}

}  // namespace

TEST(ReaderFuzz, EveryReaderReturnsOrNamesTheFileOnMutatedInput) {
  const fs::path dir = pcl_vote3deep::test::freshTestDir("reader_fuzz");
  const std::vector<Reader> readers = makeReaders(dir);
  const std::size_t iterations = envOr("VOTE3DEEP_FUZZ_ITERATIONS", 250);
  const std::uint64_t seed = envOr("VOTE3DEEP_FUZZ_SEED", 20261216);
  std::mt19937_64 rng(seed);
  // The samples are a few KB; 256 MiB more than the parent has is far beyond any honest need.
  constexpr std::size_t kBudget = 256u << 20;
  std::size_t returned = 0, errors = 0;
  for (const Reader& r : readers) {
    // The unmutated samples load.
    for (std::size_t k = 0; k < r.samples.size(); ++k) {
      const std::string path = (dir / ("ok_" + r.name + std::to_string(k) + r.extension)).string();
      writeText(path, r.samples[k]);
      EXPECT_NO_THROW(r.read(path)) << r.name << " sample " << k;
    }
    std::vector<std::string> paths, contents;
    for (std::size_t i = 0; i < iterations; ++i) {
      contents.push_back(mutate(r.samples[i % r.samples.size()], r, rng));
      paths.push_back((dir / ("m_" + r.name + "_" + std::to_string(i) + r.extension)).string());
      writeText(paths.back(), contents.back());
    }
    // One mutant in a child: returned / refused properly, or a failure description.
    const auto check = [&](std::size_t i) -> std::string {
      const test::ChildResult res = test::runInChild([&] { r.read(paths[i]); }, kBudget, 10);
      const bool ok = res.kind == test::ChildResult::kReturned ||
                      (res.kind == test::ChildResult::kError &&
                       res.message.find(paths[i]) != std::string::npos &&
                       res.message.find("out of memory") == std::string::npos);
      (res.kind == test::ChildResult::kReturned ? returned : errors)++;
      if (ok) return "";
      return std::string(test::kindName(res.kind)) + " (signal " + std::to_string(res.signal) +
             "): " + res.message;
    };
    // Batches of 25 mutants per child (forking is the cost); a batch that does not end well is
    // re-run one mutant per child to name the culprit.
    constexpr std::size_t kBatch = 25;
    for (std::size_t b0 = 0; b0 < paths.size(); b0 += kBatch) {
      const std::size_t b1 = std::min(paths.size(), b0 + kBatch);
      std::size_t batch_returned = 0;
      const test::ChildResult batch = test::runInChild(
          [&] {
            for (std::size_t i = b0; i < b1; ++i) {
              try {
                r.read(paths[i]);
                ++batch_returned;
              } catch (const std::bad_alloc&) {
                throw;
              } catch (const std::exception& e) {
                const std::string m = e.what();
                if (m.find(paths[i]) == std::string::npos ||
                    m.find("out of memory") != std::string::npos)
                  throw std::logic_error("bad message");
              }
            }
            if (batch_returned > 0)
              throw std::runtime_error("RETURNED " + std::to_string(batch_returned));
          },
          kBudget, 60);
      const bool batch_ok =
          batch.kind == test::ChildResult::kReturned ||
          (batch.kind == test::ChildResult::kError && batch.message.rfind("RETURNED ", 0) == 0);
      if (batch_ok) {
        const std::size_t n_ret =
            batch.kind == test::ChildResult::kReturned ? 0 : std::stoul(batch.message.substr(9));
        returned += n_ret;
        errors += (b1 - b0) - n_ret;
        for (std::size_t i = b0; i < b1; ++i) fs::remove(paths[i]);
        continue;
      }
      for (std::size_t i = b0; i < b1; ++i) {
        const std::string failure = check(i);
        if (failure.empty()) {
          fs::remove(paths[i]);
          continue;
        }
        const std::string keep =
            (dir / ("FAILED_" + r.name + "_" + std::to_string(i) + r.extension)).string();
        writeText(keep, contents[i]);
        ADD_FAILURE() << r.name << " mutant " << i << " (seed " << seed << ", kept as " << keep
                      << "): " << failure;
      }
    }
  }
  std::cout << "fuzz: " << readers.size() << " readers x " << iterations << " mutants (seed "
            << seed << "): " << returned << " read, " << errors << " refused with the file named\n";
  // The mutations must exercise both outcomes, or the test proves nothing.
  EXPECT_GT(returned, iterations / 10);
  EXPECT_GT(errors, iterations);
}
