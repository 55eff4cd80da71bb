// The reliability issue's defects in the io, evaluation-report and simulation libraries, one
// test each (each failed before the fix): hostile PCD/PLY headers, double-precision and integer
// fields, long header comments, non-numeric tokens, negative label sizes, write failures seen only
// after close, and resume over foreign or damaged folders.
#include <gtest/gtest.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "common/child_process_test_support.h"
#include "common/dirs_test_support.h"
#include "common/io_test_support.h"
#include "pcl_vote3deep/evaluation/evaluation_report.h"
#include "pcl_vote3deep/io/file_io.h"
#include "pcl_vote3deep/io/pcd_file.h"
#include "pcl_vote3deep/io/point_cloud_io.h"
#include "pcl_vote3deep/kitti/kitti_calibration.h"
#include "pcl_vote3deep/kitti/kitti_label.h"
#include "pcl_vote3deep/render/rgb_image.h"

namespace fs = std::filesystem;
using namespace pcl_vote3deep;

namespace {

void writeBytes(const std::string& path, const std::string& b) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << b;
}

/// Reads path in a child under a 256 MiB budget; returns its error message ("" if it loaded).
/// Fails the test on a crash, a hang or a std::bad_alloc.
std::string childLoadError(const std::string& path) {
  SCOPED_TRACE(path);
  const test::ChildResult r = test::runInChild(
      [&] {
        pcl::PointCloud<pcl::PointXYZI> c;
        loadPointCloud(path, c);
      },
      256u << 20, 20);
  EXPECT_TRUE(r.kind == test::ChildResult::kReturned || r.kind == test::ChildResult::kError)
      << path << ": " << test::kindName(r.kind) << " (signal " << r.signal << ") " << r.message;
  if (r.kind == test::ChildResult::kError) {
    EXPECT_NE(r.message.find(path), std::string::npos) << r.message;
    EXPECT_EQ(r.message.find("out of memory"), std::string::npos) << r.message;
  }
  std::cout << "  " << r.message << "\n";
  return r.kind == test::ChildResult::kReturned ? std::string() : r.message;
}

const std::string kHeader4 = "VERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\n";

pcl::PCLPointCloud2 typedCloud(std::uint8_t xyz_type, std::uint8_t intensity_type, int n) {
  pcl::PCLPointCloud2 d;
  d.width = static_cast<std::uint32_t>(n);
  d.height = 1;
  const char* names[4] = {"x", "y", "z", "intensity"};
  for (int k = 0; k < 4; ++k) {
    pcl::PCLPointField f;
    f.name = names[k];
    f.offset = static_cast<std::uint32_t>(8 * k);
    f.datatype = k < 3 ? xyz_type : intensity_type;
    f.count = 1;
    d.fields.push_back(f);
  }
  d.point_step = 32;
  d.row_step = 32 * d.width;
  d.data.assign(d.row_step, 0);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 4; ++k) {
      const double v = k < 3 ? 1000.25 + i + 0.5 * k : 7 + i;  // exact in float
      std::uint8_t* p = &d.data[static_cast<std::size_t>(i) * 32 + 8 * k];
      const std::uint8_t t = k < 3 ? xyz_type : intensity_type;
      if (t == pcl::PCLPointField::FLOAT64) {
        std::memcpy(p, &v, 8);
      } else if (t == pcl::PCLPointField::FLOAT32) {
        const float f = static_cast<float>(v);
        std::memcpy(p, &f, 4);
      } else if (t == pcl::PCLPointField::UINT16) {
        const std::uint16_t u = static_cast<std::uint16_t>(v);
        std::memcpy(p, &u, 2);
      } else if (t == pcl::PCLPointField::INT32) {
        const std::int32_t u = static_cast<std::int32_t>(v);
        std::memcpy(p, &u, 4);
      } else if (t == pcl::PCLPointField::UINT8) {
        const std::uint8_t u = static_cast<std::uint8_t>(v);
        std::memcpy(p, &u, 1);
      }
    }
  }
  return d;
}

void expectTypedValues(const pcl::PointCloud<pcl::PointXYZI>& c, int n, bool integer_xyz = false) {
  ASSERT_EQ(c.size(), static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double base = integer_xyz ? 1000 + i : 1000.25 + i;
    EXPECT_FLOAT_EQ(c[i].x, static_cast<float>(base));
    EXPECT_FLOAT_EQ(c[i].y, static_cast<float>(integer_xyz ? base : base + 0.5));
    EXPECT_FLOAT_EQ(c[i].z, static_cast<float>(integer_xyz ? base + 1 : base + 1.0));
    EXPECT_FLOAT_EQ(c[i].intensity, static_cast<float>(7 + i));
  }
}

}  // namespace

// Defect 1: COUNT 2^62 overflowed points x point_size, PCL then segfaulted in readBodyBinary.
TEST(Reliability, PcdCountOverflowIsAnErrorNotACrash) {
  const fs::path dir = test::freshTestDir("rel_pcd_overflow");
  const std::string p = (dir / "co.pcd").string();
  writeBytes(p, kHeader4 +
                    "COUNT 1 1 1 4611686018427387904\nWIDTH 4\nHEIGHT 1\nPOINTS 4\n"
                    "DATA binary\n" +
                    std::string(64, '\0'));
  EXPECT_NE(childLoadError(p).find("COUNT"), std::string::npos);
  // Overflow through WIDTH x HEIGHT and through many large fields.
  writeBytes(p, kHeader4 + "WIDTH 4294967296\nHEIGHT 4294967296\nDATA binary\n");
  EXPECT_NE(childLoadError(p), "");
  writeBytes(p,
             "FIELDS x y z a b c\nSIZE 8 8 8 8 8 8\nTYPE F F F F F F\nCOUNT 1 1 1 1048576 "
             "1048576 1048576\nWIDTH 268435456\nHEIGHT 1\nDATA binary\n" +
                 std::string(64, '\0'));
  EXPECT_NE(childLoadError(p).find("truncated"), std::string::npos);
}

// Defect 2: a 300-byte binary_compressed file claiming 4 GiB uncompressed, and an ascii file
// with an oversized COUNT, made PCL allocate gigabytes.
TEST(Reliability, DeclaredSizesAreBoundedByTheFileBeforeAllocation) {
  const fs::path dir = test::freshTestDir("rel_pcd_bomb");
  const std::string p = (dir / "bomb.pcd").string();
  std::string body(8, '\0');
  const std::uint32_t comp = 200, uncomp = 0xFFFFFFF0u;
  std::memcpy(&body[0], &comp, 4);
  std::memcpy(&body[4], &uncomp, 4);
  writeBytes(p, kHeader4 +
                    "COUNT 1 1 1 1\nWIDTH 268435455\nHEIGHT 1\nPOINTS 268435455\n"
                    "DATA binary_compressed\n" +
                    body + std::string(200, 'x'));
  EXPECT_NE(childLoadError(p).find("impossible"), std::string::npos);
  const std::uint32_t uncomp1 = 12345;
  std::memcpy(&body[4], &uncomp1, 4);
  writeBytes(p, kHeader4 + "WIDTH 1000\nHEIGHT 1\nDATA binary_compressed\n" + body +
                    std::string(200, 'x'));
  EXPECT_NE(childLoadError(p).find("uncompressed size"), std::string::npos);
  // Uncompressed size consistent with the header, impossible for the compressed bytes.
  const std::uint32_t uncomp2 = 16 * 1000000;  // 1M points of 16 bytes
  std::memcpy(&body[4], &uncomp2, 4);
  writeBytes(p, kHeader4 + "WIDTH 1000000\nHEIGHT 1\nDATA binary_compressed\n" + body +
                    std::string(200, 'x'));
  EXPECT_NE(childLoadError(p).find("impossible"), std::string::npos);
  writeBytes(p,
             "FIELDS x y z normal\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1000000\n"
             "WIDTH 100000000\nHEIGHT 1\nDATA ascii\n1 2 3 4\n");
  EXPECT_NE(childLoadError(p).find("truncated"), std::string::npos);
  writeBytes(p, kHeader4 + "COUNT 1 1 1 1\nWIDTH 268435456\nHEIGHT 1\nDATA binary\n" +
                    std::string(64, '\0'));
  EXPECT_NE(childLoadError(p).find("truncated"), std::string::npos);
  // A PLY with a huge vertex count and a 1 GiB .bin-sized claim.
  const std::string ply = (dir / "bomb.ply").string();
  writeBytes(ply,
             "ply\nformat binary_little_endian 1.0\nelement vertex 268435455\nproperty float x\n"
             "property float y\nproperty float z\nend_header\n" +
                 std::string(24, '\0'));
  EXPECT_NE(childLoadError(ply).find("truncated"), std::string::npos);
  writeBytes(ply,
             "ply\nformat ascii 1.0\nelement face 100000000000\nproperty list uchar int v\n"
             "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
             "end_header\n3 0 1 2\n1 2 3\n");
  EXPECT_NE(childLoadError(ply).find("truncated"), std::string::npos);
}

// A 1 GiB .bin under a memory limit printed only std::bad_alloc: now an error naming the file.
TEST(Reliability, CloudTooBigForMemoryIsAnErrorNamingTheFile) {
  const fs::path dir = test::freshTestDir("rel_big_bin");
  const std::string p = (dir / "big.bin").string();
  { std::ofstream f(p, std::ios::binary); }
  fs::resize_file(p, std::uintmax_t(1) << 30);  // sparse: no disk space used
  const test::ChildResult r = test::runInChild(
      [&] {
        pcl::PointCloud<pcl::PointXYZI> c;
        loadPointCloud(p, c);
      },
      256u << 20, 60);
  EXPECT_EQ(r.kind, test::ChildResult::kError) << test::kindName(r.kind) << " " << r.message;
  EXPECT_NE(r.message.find(p), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("out of memory"), std::string::npos) << r.message;
  fs::remove(p);
}

// Defect 3: double (and integer) x y z intensity came back as 0 with only a hidden PCL warning.
TEST(Reliability, DoubleFloatAndIntegerFieldsAreConverted) {
  const fs::path dir = test::freshTestDir("rel_types");
  pcl::PCDWriter w;
  pcl::PLYWriter pw;
  const int n = 50;
  for (const auto xyz : {pcl::PCLPointField::FLOAT64, pcl::PCLPointField::FLOAT32}) {
    for (const auto in :
         {pcl::PCLPointField::UINT16, pcl::PCLPointField::FLOAT64, pcl::PCLPointField::UINT8}) {
      const pcl::PCLPointCloud2 d = typedCloud(xyz, in, n);
      const std::string tag = std::to_string(xyz) + "_" + std::to_string(in);
      const std::string pb = (dir / ("b" + tag + ".pcd")).string(),
                        pa = (dir / ("a" + tag + ".pcd")).string(),
                        pc = (dir / ("c" + tag + ".pcd")).string(),
                        yb = (dir / ("b" + tag + ".ply")).string(),
                        ya = (dir / ("a" + tag + ".ply")).string();
      ASSERT_EQ(w.writeBinary(pb, d), 0);
      ASSERT_EQ(w.writeASCII(pa, d), 0);
      ASSERT_EQ(w.writeBinaryCompressed(pc, d), 0);
      ASSERT_EQ(pw.writeBinary(yb, d), 0);
      ASSERT_EQ(pw.writeASCII(ya, d), 0);
      for (const std::string& p : {pb, pa, pc, yb, ya}) {
        SCOPED_TRACE(p);
        pcl::PointCloud<pcl::PointXYZI> c;
        const CloudLoadStats st = loadPointCloud(p, c);
        EXPECT_EQ(st.points_read, static_cast<std::size_t>(n));
        expectTypedValues(c, n);
      }
    }
  }
  // Integer coordinates (I 4) and a big-endian PLY of int x y z.
  const pcl::PCLPointCloud2 ints =
      typedCloud(pcl::PCLPointField::INT32, pcl::PCLPointField::UINT8, n);
  const std::string pi = (dir / "int.pcd").string();
  ASSERT_EQ(w.writeBinary(pi, ints), 0);
  pcl::PointCloud<pcl::PointXYZI> c;
  loadPointCloud(pi, c);
  // INT32 of 1000.25 + i + 0.5k truncates to 1000 + i (k = 0, 1) and 1001 + i (k = 2).
  expectTypedValues(c, n, true);
  std::string be =
      "ply\nformat binary_big_endian 1.0\nelement vertex 2\nproperty int x\n"
      "property int y\nproperty int z\nproperty ushort intensity\nend_header\n";
  const unsigned char pts[] = {0, 0, 0, 1, 0, 0, 0, 2, 0xff, 0xff, 0xff, 0xfd, 0x01, 0x00,
                               0, 0, 1, 0, 0, 0, 0, 0, 0,    0,    0,    0,    0,    5};
  be.append(reinterpret_cast<const char*>(pts), sizeof(pts));
  const std::string pbe = (dir / "be.ply").string();
  writeBytes(pbe, be);
  loadPointCloud(pbe, c);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].x, 1.0f);
  EXPECT_EQ(c[0].y, 2.0f);
  EXPECT_EQ(c[0].z, -3.0f);
  EXPECT_EQ(c[0].intensity, 256.0f);
  EXPECT_EQ(c[1].x, 256.0f);
  EXPECT_EQ(c[1].intensity, 5.0f);
}

// Defect 3 (cont.): junk ascii tokens became 0, unknown TYPE / SIZE 3 were PCL warnings.
TEST(Reliability, BadTypesAndTokensAreErrors) {
  const fs::path dir = test::freshTestDir("rel_bad_types");
  const std::string p = (dir / "t.pcd").string();
  const std::string tail = "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n";
  writeBytes(p, "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n" + tail + "1 2 3\n4 abc 6\n");
  test::expectIoError(
      [&] {
        pcl::PointCloud<pcl::PointXYZI> c;
        loadPointCloud(p, c);
      },
      {"t.pcd:9", "'abc' is not a number"});
  writeBytes(p, "FIELDS x y z\nSIZE 4 4 4\nTYPE F X F\n" + tail + "1 2 3\n4 5 6\n");
  test::expectIoError(
      [&] {
        pcl::PointCloud<pcl::PointXYZI> c;
        loadPointCloud(p, c);
      },
      {"t.pcd", "TYPE X"});
  writeBytes(p, "FIELDS x y z\nSIZE 4 3 4\nTYPE F F F\n" + tail + "1 2 3\n4 5 6\n");
  test::expectIoError(
      [&] {
        pcl::PointCloud<pcl::PointXYZI> c;
        loadPointCloud(p, c);
      },
      {"t.pcd", "SIZE 3"});
  writeBytes(p, "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n" + tail + "1 2 3\n4 5\n");
  test::expectIoError(
      [&] {
        pcl::PointCloud<pcl::PointXYZI> c;
        loadPointCloud(p, c);
      },
      {"t.pcd:9", "2 values, expected 3"});
  const std::string y = (dir / "t.ply").string();
  writeBytes(y,
             "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
             "property float z\nend_header\n1 2 3\n4 five 6\n");
  test::expectIoError(
      [&] {
        pcl::PointCloud<pcl::PointXYZI> c;
        loadPointCloud(y, c);
      },
      {"t.ply:9", "'five' is not a number"});
  writeBytes(y, "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n1\n");
  test::expectIoError(
      [&] {
        pcl::PointCloud<pcl::PointXYZI> c;
        loadPointCloud(y, c);
      },
      {"t.ply:4", "unknown type"});
}

// A PCD header with more than 64 lines (long comments) was rejected as having no DATA line.
TEST(Reliability, PcdHeaderWithLongCommentsLoads) {
  const fs::path dir = test::freshTestDir("rel_comments");
  std::string text;
  for (int i = 0; i < 500; ++i)
    text += "# comment line " + std::to_string(i) + " " + std::string(100, 'c') + "\n";
  text += "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nDATA ascii\n1.5 2.5 3.5\n";
  const std::string p = (dir / "c.pcd").string();
  writeBytes(p, text);
  pcl::PointCloud<pcl::PointXYZI> c;
  loadPointCloud(p, c);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].z, 3.5f);
}

// Intensities near 1e38 gave an inf variance in the features PCD: such points are dropped and
// counted at load.
TEST(Reliability, HugeIntensitiesAreDroppedAndCounted) {
  const fs::path dir = test::freshTestDir("rel_intensity");
  pcl::PointCloud<pcl::PointXYZI> c;
  c.resize(3);
  c[0].intensity = 0.5f;
  c[1].intensity = 1e38f;
  c[2].intensity = -3e37f;
  const std::string p = (dir / "i.bin").string();
  saveVelodyneBin(p, c);
  pcl::PointCloud<pcl::PointXYZI> back;
  const CloudLoadStats st = loadPointCloud(p, back);
  EXPECT_EQ(st.points_read, 3u);
  EXPECT_EQ(st.points_dropped, 2u);
  EXPECT_EQ(st.intensity_out_of_range, 2u);
  ASSERT_EQ(back.size(), 1u);
}

// Defect 4: negative box sizes were accepted (identical GT and results then scored AP 0).
TEST(Reliability, NegativeLabelDimensionsAreErrorsExceptDontCare) {
  const std::string ok_dc =
      "DontCare -1 -1 -10 503.89 169.71 590.61 190.13 -1 -1 -1 -1000 -1000 -1000 -10";
  EXPECT_NO_THROW(parseKittiLabelLine(ok_dc, "l.txt", 1));
  test::expectIoError(
      [] { parseKittiLabelLine("Car 0 0 0 1 2 3 4 1.5 -1.6 3.9 1 1 10 0", "l.txt", 3); },
      {"l.txt:3", "width", "negative"});
  test::expectIoError(
      [] { parseKittiLabelLine("Pedestrian 0 0 0 1 2 3 4 -1 0.6 0.8 1 1 10 0", "l.txt", 2); },
      {"l.txt:2", "height"});
  test::expectIoError(
      [] {
        parseKittiLabelLine("DontCare -1 -1 -10 1 2 3 4 -2 -1 -1 -1000 -1000 -1000 -10", "l.txt",
                            5);
      },
      {"l.txt:5", "height"});
  test::expectIoError(
      [] { parseKittiLabelLine("Car 0 0 0 1 2 3 4 1.5 1.6 inf 1 1 10 0", "l.txt", 4); },
      {"l.txt:4", "length"});
}

// Defect 7: writes to a full disk gave exit 0 and a short file; now every writer checks after
// close.  /dev/full accepts open() and fails on the first flush.
TEST(Reliability, WriteFailuresAreSeenAfterClose) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const fs::path dir = test::freshTestDir("rel_full");
  pcl::PointCloud<pcl::PointXYZI> empty, one;
  one.resize(1);
  for (const char* ext : {".bin", ".pcd", ".ply"}) {
    const std::string link = (dir / (std::string("full") + ext)).string();
    fs::create_symlink("/dev/full", link);
    test::expectIoError([&] { savePointCloud(link, one); }, {link, "write failed"});
    test::expectIoError([&] { savePcdBinary(link, one); }, {link, "write failed"});
  }
  test::expectIoError([&] { savePcdBinary("/dev/full", empty); }, {"/dev/full", "write failed"});
  test::expectIoError([&] { writeKittiLabels("/dev/full", {KittiObject()}); }, {"/dev/full"});
  test::expectIoError([&] { KittiCalibration().save("/dev/full"); }, {"/dev/full"});
  test::expectIoError([&] { writeWholeFile("/dev/full", "x"); }, {"/dev/full", "write failed"});
  EXPECT_THROW(RgbImage(4, 4).savePng("/dev/full"), std::runtime_error);
  KittiEvaluationResult result;
  test::expectIoError([&] { writeKittiResultJson(result, "/dev/full"); }, {"/dev/full"});
}
