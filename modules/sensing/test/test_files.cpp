// The sensing module's files: PCD/PLY clouds, 16-bit depth PNGs (single and
// folders with sidecars), the frame YAML and views files; corrupt inputs
// name the file and the defect.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "ropecage/core/io.hpp"
#include "ropecage/core/shapes.hpp"
#include "ropecage/sensing/backproject.hpp"
#include "ropecage/sensing/depth_png.hpp"
#include "ropecage/sensing/frame_yaml.hpp"
#include "ropecage/sensing/pcd.hpp"
#include "ropecage/sensing/ply_cloud.hpp"
#include "ropecage/sensing/simulator.hpp"
#include "ropecage/sensing/views.hpp"
#include "ropecage/testing/files.hpp"
#include "ropecage/testing/errors.hpp"

using namespace ropecage;
using namespace ropecage::sensing;
namespace fs = std::filesystem;

namespace {

const std::string kData = ROPECAGE_DATA_DIR;
const std::string kMugPcd = kData + "/clouds/coffee_mug_1_4_186.pcd";

using ropecage::test::slurp;
using ropecage::test::tempPath;
std::string writeFile(const std::string& name, const std::string& content) {
  return ropecage::test::writeTemp(name, content);
}

Eigen::Isometry3d somePose() {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  pose.translation() = Vec3(0.5, -0.25, 1.0);
  return pose;
}

using ropecage::test::expectInputError;

const char* kPcdHeader =
    "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\n";

}  // namespace

// ------------------------------------------------------------ clouds

TEST(ImportCloud, RealKinectCaptureExactly) {
  const View c = readPcd(kMugPcd);
  ASSERT_EQ(c.size(), 4382);
  EXPECT_EQ(c.width, 4382);
  EXPECT_EQ(c.height, 1);
  ASSERT_EQ(c.rgb.size(), 4382u);
  EXPECT_TRUE(c.sensor_pose.matrix().isIdentity(0)) << "identity VIEWPOINT";
  // Every value equals the file's ASCII text parsed as float (rgb: the float's bits).
  std::ifstream in(kMugPcd);
  std::string line;
  for (int i = 0; i < 10; ++i) std::getline(in, line);
  int mismatches = 0, dark = 0;
  for (int i = 0; i < c.size(); ++i) {
    ASSERT_TRUE(std::getline(in, line));
    std::istringstream s(line);
    std::string t[6];
    for (auto& v : t) s >> v;
    const float x = std::strtof(t[0].c_str(), nullptr), y = std::strtof(t[1].c_str(), nullptr),
                z = std::strtof(t[2].c_str(), nullptr), rgbf = std::strtof(t[3].c_str(), nullptr);
    std::uint32_t rgb;
    std::memcpy(&rgb, &rgbf, 4);
    dark += std::fpclassify(rgbf) == FP_SUBNORMAL;  // colours with red < 128 are subnormal floats
    mismatches += c.points[i].x() != x || c.points[i].y() != y || c.points[i].z() != z || c.rgb[i] != (rgb & 0xFFFFFF);
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(dark, 0) << "the file has subnormal rgb values, and they survive";
  // Depth along +y, about 0.78 m.
  double mean_y = 0;
  for (const Vec3& p : c.points) mean_y += p.y();
  EXPECT_NEAR(mean_y / c.size(), 0.78, 0.03);
}

TEST(ImportCloud, ViewpointIsTheSensorPose) {
  const std::string path = writeFile("vp.pcd", std::string(kPcdHeader) +
                                                   "VIEWPOINT 1 2 3 0.70710678 0 0.70710678 0\nPOINTS 3\nDATA ascii\n"
                                                   "0 0 1\n1 nan 1\n0.5 0.25 -2e-3\n");
  const View c = readPcd(path);
  EXPECT_TRUE(c.sensor_pose.translation().isApprox(Vec3(1, 2, 3)));
  const Eigen::Quaterniond q(c.sensor_pose.rotation());
  EXPECT_NEAR(std::abs(q.w()), std::sqrt(0.5), 1e-7);
  EXPECT_NEAR(std::abs(q.y()), std::sqrt(0.5), 1e-7);
  ASSERT_EQ(c.size(), 3);
  EXPECT_TRUE(std::isnan(c.points[1].y()));
  EXPECT_EQ(c.finitePoints(), 2);
  EXPECT_EQ(c.points[2].z(), static_cast<double>(-2e-3f));
  EXPECT_TRUE(c.rgb.empty());
  // The points are in the sensor frame: the world sees them through VIEWPOINT.
  EXPECT_TRUE(c.worldPoints()[0].isApprox(c.sensor_pose * c.points[0]));
}

TEST(ImportCloud, OrganizedBinaryPcdRoundTrip) {
  const DepthSimulator sim(core::shapes::testObject("spool"));
  DepthSimulator::RenderOptions o;
  o.intrinsics = Intrinsics{64, 48, 52.5, 52.5, 31.5, 23.5};
  DepthFrame f = sim.render(lookAt(Vec3(0.5, 0, 0.3), Vec3(0, 0, 0.05)), o, 1, 5, 6);
  View c = backProject(f);
  for (int i = 0; i < c.size(); ++i) c.rgb.push_back(i * 997 & 0xFFFFFF);
  const std::string path = tempPath("organized.pcd");
  writePcd(path, c);
  const View back = readPcd(path);
  EXPECT_EQ(back.width, 64);
  EXPECT_EQ(back.height, 48);
  ASSERT_EQ(back.size(), c.size());
  EXPECT_EQ(back.finitePoints(), c.finitePoints());
  for (int i = 0; i < c.size(); ++i) {
    if (!c.points[i].allFinite()) {
      EXPECT_FALSE(back.points[i].allFinite());
      continue;
    }
    EXPECT_EQ(back.points[i], c.points[i].cast<float>().cast<double>()) << "float precision, exactly";
  }
  EXPECT_EQ(back.rgb, c.rgb);
  EXPECT_TRUE(back.sensor_pose.isApprox(c.sensor_pose, 1e-6));
}

// PCL's header loop reads on past DATA, skipping empty and "#" lines: binary
// data that merely starts with such bytes is still data, read exactly.
TEST(ImportCloud, BinaryBodyStartingWithCommentOrNewlineBytesIsData) {
  for (const char* first : {"#\n\0\0", "\n\n\0\0", "\n#\n\0"}) {
    std::string body(first, 4);
    const float rest[8] = {1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f, 8.0f};
    body.append(reinterpret_cast<const char*>(rest), sizeof rest);
    const std::string path = writeFile("body_bytes.pcd", std::string(kPcdHeader) + "POINTS 3\nDATA binary\n" + body);
    SCOPED_TRACE(::testing::PrintToString(std::string(first, 4)));
    const View v = readPcd(path);
    ASSERT_EQ(v.size(), 3);
    float x0 = 0;
    std::memcpy(&x0, first, 4);
    EXPECT_EQ(v.points[0], Vec3(static_cast<double>(x0), 1.0, 2.0));
    EXPECT_EQ(v.points[2], Vec3(6.0, 7.0, 8.0));
  }
}

TEST(ImportCloud, PlyVerticesAreTheCloud) {
  const std::string path = tempPath("sphere.ply");
  const core::TriangleSoup s = core::shapes::icosphere(0.1, 1);
  core::saveMesh(path, s);
  const View c = readPlyCloud(path);
  ASSERT_EQ(c.size(), static_cast<int>(s.points.size()));
  for (int i = 0; i < c.size(); ++i) EXPECT_NEAR(c.points[i].norm(), 0.1, 1e-6);
  const std::string ascii = writeFile("tri.ply",
                                      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                      "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
                                      "end_header\n0 0 1 255 0 0\n1 0 1 0 255 0\n0 1 1 0 0 255\n");
  const View t = readPlyCloud(ascii);
  ASSERT_EQ(t.size(), 3);
  ASSERT_EQ(t.rgb.size(), 3u);
  EXPECT_EQ(t.rgb[0], 0xFF0000);
  EXPECT_EQ(t.rgb[1], 0x00FF00);
  EXPECT_EQ(t.rgb[2], 0x0000FF);
}

// The issue's check: an importer fed a corrupt PCD fails with a message naming the file.
TEST(ImportCloud, CorruptPcdNamesTheFile) {
  const std::string mug = slurp(kMugPcd);
  struct Case {
    const char* name;
    std::string content;
    const char* why;
  };
  std::string binary_header = std::string(kPcdHeader) + "POINTS 3\nDATA binary\n";
  const std::vector<Case> cases = {
      {"garbage.pcd", std::string("\x89\x00\x01garbage\xff\xfe", 12) + std::string(200, '\x07'), "binary bytes in the header"},
      {"text.pcd", "hello world\nthis is not a cloud\n", "unknown header line"},
      {"truncated_header.pcd", mug.substr(0, 60), "no DATA line"},
      {"truncated_data.pcd", mug.substr(0, mug.size() / 2), "values, the header declares 6"},
      {"missing_points.pcd", mug.substr(0, mug.rfind('\n', mug.size() - 2) + 1), "ASCII data holds 4381 points, the header declares 4382"},
      {"not_a_number.pcd", std::string(kPcdHeader) + "POINTS 3\nDATA ascii\n0 0 1\n1 zero 1\n0 1 1\n", "'zero' is not a number"},
      // A NUL inside a value ends strtod, not the value (fuzz finding 9's cause, in the mesh readers).
      {"nul_in_number.pcd", std::string(kPcdHeader) + "POINTS 3\nDATA ascii\n0 0 1\n1" + std::string(1, '\0') + "5 0 1\n0 1 1\n",
       "line 12: '1?5' is not a number"},
      // PCL resizes the data at each POINTS line: the first asked for 24 GB (fuzz finding 10).
      {"points_twice.pcd", std::string(kPcdHeader) + "POINTS 1999999999\nPOINTS 3\nDATA binary\n" + std::string(36, '\0'),
       "line 10: POINTS given twice (first on line 9)"},
      {"width_mismatch.pcd", std::string(kPcdHeader) + "POINTS 4\nDATA ascii\n0 0 1\n1 0 1\n0 1 1\n0 0 0\n", "POINTS = 4"},
      {"truncated_binary.pcd", binary_header + std::string(20, '\0'), "binary data holds 20 bytes, the header needs 36"},
      {"bad_type.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F Q F\nCOUNT 1 1 1\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n", "TYPE 'Q'"},
      {"no_xyz.pcd", "FIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n", "no x, y, z fields"},
      {"empty.pcd", "", "empty file"},
      {"infinite.pcd", std::string(kPcdHeader) + "POINTS 3\nDATA ascii\n0 0 1\n1 inf 1\n0 1 1\n", "infinite coordinate"},
      {"all_nan.pcd", std::string(kPcdHeader) + "POINTS 3\nDATA ascii\nnan nan nan\nnan nan nan\nnan nan nan\n", "every point is NaN"},
      // Issue 13's PCD reproducers (more in fuzz/regress/pcd/).
      {"negative_count.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 -1 1\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
       "line 5: COUNT value '-1' is not a positive integer"},
      {"data_zip.pcd", binary_header.substr(0, binary_header.size() - 12) + "DATA zip\n" + std::string(36, '\0'),
       "DATA must be ascii, binary or binary_compressed"},
      {"version_banana.pcd", "VERSION banana\n" + binary_header + std::string(36, '\0'), "line 1: VERSION 'banana'"},
      {"x_uint8.pcd", "FIELDS x y z\nSIZE 1 4 4\nTYPE U F F\nWIDTH 1\nPOINTS 1\nDATA binary\n" + std::string(9, '\0'),
       "field 'x' is TYPE U SIZE 1 COUNT 1 (expected TYPE F, SIZE 4 or 8, COUNT 1)"},
      {"count_1e6.pcd", "FIELDS x y z w\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1000000\nWIDTH 1\nPOINTS 1\nDATA ascii\n" +
                            std::string(10000, '1'),
       "POINTS 1 need at least 1000003 bytes of ascii data, the file holds 10000"},
      {"huge_points.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 99999999999\nPOINTS 99999999999\nDATA binary\n",
       "WIDTH, HEIGHT or POINTS above the limit of 4294967296"},
      {"compressed_claim.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 100000\nPOINTS 100000\nDATA binary_compressed\n" +
                                   std::string("\x04\0\0\0\x80\x4f\x12\0", 8) + std::string(4, '\0'),
       "binary_compressed data claims 1200000 bytes from 4 compressed"},
      {"cr_line.pcd", "\r\n" + binary_header + std::string(36, '\0'), "line 1: header line starts with a space, tab or CR"},
      {"fields_in_body.pcd", binary_header + "FIELDS" + std::string(30, '\0'),
       "the binary data begins with the header keyword FIELDS (PCL would read it as a header line)"},
      {"columns_in_body.pcd", binary_header + "COLUMNS" + std::string(29, '\0'),
       "the binary data begins with the header keyword COLUMNS (PCL would read it as a header line)"},
      {"comment_then_size_in_body.pcd", binary_header + "#\n  SIZE" + std::string(28, '\0'),
       "the binary data has a line beginning with the header keyword SIZE (PCL would read it as a header line)"},
      {"bad_viewpoint.pcd", std::string(kPcdHeader) + "VIEWPOINT 0 0 0 1 0\nPOINTS 3\nDATA ascii\n0 0 1\n1 0 1\n0 1 1\n", "VIEWPOINT needs 7 numbers"},
  };
  for (const auto& k : cases) {
    SCOPED_TRACE(k.name);
    const std::string path = writeFile(k.name, k.content);
    expectInputError([&] { readPcd(path); }, {path, k.why});
  }
  expectInputError([&] { readPcd(tempPath("nope.pcd")); }, {"nope.pcd: no such file"});
  expectInputError([&] { readPcd(writeFile("cloud.xyz", "1 2 3\n")); }, {"cloud.xyz", "expected a .pcd file"});
}

TEST(ImportCloud, CorruptPlyNamesTheFile) {
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"garbage.ply", std::string("\x01\x02garbage\x00", 10)},
      {"truncated.ply", head + "0 0 1\n1 0\n"},
      {"nonnumeric.ply", head + "0 0 1\n1 0 zz\n0 1 1\n"},
      {"no_end_header.ply", "ply\nformat ascii 1.0\nelement vertex 3\n"},
      {"short_binary.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 300\nproperty float x\nproperty float y\n"
                           "property float z\nend_header\n0123456789"},
  };
  for (const auto& [name, content] : cases) {
    SCOPED_TRACE(name);
    const std::string path = writeFile(name, content);
    expectInputError([&] { readPlyCloud(path); }, {path, "corrupt PLY file"});
  }
}

namespace {

/// A binary PLY whose header claims `vertex_count` vertices of x y z (float)
/// and red green blue (uchar) and `face_count` faces (a list: uchar length,
/// int indices); its data is the vertices `xyz` (colours 10, 11, 12, ...)
/// and then `face_data` as given.
std::string binaryPly(bool big_endian, int vertex_count, const std::vector<std::array<float, 3>>& xyz,
                      int face_count, const std::string& face_data) {
  std::string h = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\nelement vertex " + std::to_string(vertex_count) +
                  "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\n"
                  "property uchar blue\nelement face " + std::to_string(face_count) +
                  "\nproperty list uchar int vertex_indices\nend_header\n";
  auto put = [&](const void* p, size_t n) {
    std::string b(static_cast<const char*>(p), n);
    if (big_endian) std::reverse(b.begin(), b.end());
    h += b;
  };
  std::uint8_t rgb = 10;
  for (const auto& p : xyz) {
    for (float v : p) put(&v, 4);
    for (int k = 0; k < 3; ++k) h += static_cast<char>(rgb++);
  }
  return h + face_data;
}

std::string binaryTriangle(bool big_endian, int a, int b, int c) {
  std::string s(1, '\3');
  for (int v : {a, b, c}) {
    std::string w(reinterpret_cast<const char*>(&v), 4);
    if (big_endian) std::reverse(w.begin(), w.end());
    s += w;
  }
  return s;
}

}  // namespace

// A binary PLY with faces (a list property) is read in either byte order.
TEST(ImportCloud, BinaryPlyWithFacesIsRead) {
  const std::vector<std::array<float, 3>> xyz = {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1.5f}};
  for (bool big : {false, true}) {
    SCOPED_TRACE(big ? "big endian" : "little endian");
    const std::string faces = binaryTriangle(big, 0, 1, 2) + binaryTriangle(big, 1, 3, 2);
    const View v = readPlyCloud(writeFile(big ? "faces_be.ply" : "faces_le.ply", binaryPly(big, 4, xyz, 2, faces)));
    ASSERT_EQ(v.size(), 4);
    EXPECT_EQ(v.points[3], Vec3(1, 1, 1.5));
    ASSERT_EQ(v.rgb.size(), 4u);
    EXPECT_EQ(v.rgb[0], 0x0A0B0Cu);
  }
}

// PCL sizes the cloud from the vertex count before it reads any data; the
// size check used to give up on files with a list property (faces), and a
// 190-byte file claiming 1 999 999 999 vertices took PCL 23 GB and 67 s
// (fuzz/regress/ply_cloud/found_vertex_count_with_faces_23gb.ply).
TEST(ImportCloud, BinaryPlyCountsMustFitTheData) {
  const std::vector<std::array<float, 3>> xyz = {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
  const std::string tri = binaryTriangle(false, 0, 1, 2);
  struct Case {
    std::string name, content, why;
  };
  const std::vector<Case> cases = {
      {"vertices_beyond_data.ply", binaryPly(false, 1999999999, xyz, 1, tri),
       "binary data ends inside element 'vertex' (1999999999 records of 15 bytes; 58 bytes of data left)"},
      {"faces_beyond_data.ply", binaryPly(false, 3, xyz, 2, tri), "binary data ends inside element 'face', record 1 of 2"},
      {"list_beyond_data.ply", binaryPly(false, 3, xyz, 1, std::string(1, '\xC8') + tri.substr(1)),
       "binary data ends inside element 'face', record 0 of 1"},
      {"float_list_length.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 1\nproperty list float int vertex_indices\nend_header\n" + std::string(12, '\0') + tri,
       "list length of type 'float' (an integer type expected)"},
      {"negative_list_length.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 1\nproperty list char int vertex_indices\nend_header\n" + std::string(36, '\0') + "\xFF",
       "negative list length in element 'face' 0"},
      {"records_without_properties.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "element junk 1999999999\nend_header\n" + std::string(36, '\0'),
       "element 'junk' has 1999999999 records but no property"},
  };
  for (const auto& k : cases) {
    SCOPED_TRACE(k.name);
    const std::string path = writeFile(k.name, k.content);
    expectInputError([&] { readPlyCloud(path); }, {path, "corrupt PLY file", k.why});
  }
}

// Layouts PCL's PLY reader asserts on (Debian builds it with assertions:
// the process aborts), misreads (a colour split up: coordinates written
// where its field table does not have them) or sizes the cloud from (the
// obj_info grid): rejected before PCL reads them
// (fuzz/regress/ply_cloud/found_blue_without_red_assert.ply, found_num_cols_after_vertex_assert.ply).
TEST(ImportCloud, PlyLayoutsPclCannotReadAreRejected) {
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  auto ply = [](const std::string& header, const std::string& data) {
    return "ply\nformat ascii 1.0\n" + header + "end_header\n" + data;
  };
  const std::string three = "0 0 1\n1 0 1\n0 1 1\n";
  struct Case {
    std::string name, content, why;
  };
  const std::string colour_order = "uchar colour in element 'vertex' must be red, green and blue, side by side in that order";
  const std::vector<Case> cases = {
      {"blue_alone.ply", ply("element vertex 1\n" + xyz + "property uchar blue\n", "7 8 9 5\n"), colour_order},
      {"blue_without_xyz.ply", ply("element vertex 1\nproperty uchar blue\n", "5\n"), colour_order},
      {"no_blue.ply", ply("element vertex 1\n" + xyz + "property uchar red\nproperty uchar green\n", "0 0 1 5 6\n"),
       colour_order},
      {"colour_apart.ply",
       ply("element vertex 1\nproperty uchar red\n" + xyz + "property uchar green\nproperty uchar blue\n", "1 7 8 9 5 6\n"),
       colour_order},
      {"vertex_twice.ply", ply("element vertex 3\n" + xyz + "element vertex 1\n" + xyz, three + "0 0 2\n"),
       "element 'vertex' given twice"},
      {"x_twice.ply", ply("element vertex 3\n" + xyz + "property float x\n", "0 0 1 0\n1 0 1 1\n0 1 1 0\n"),
       "property 'x' given twice in element 'vertex'"},
      {"vertex_list.ply", ply("element vertex 3\n" + xyz + "property list uint float w\n", "0 0 1 1 7\n1 0 1 1 7\n0 1 1 5 7 7 7 7 7\n"),
       "list property 'w' in element 'vertex' (a cloud's vertices have scalar properties only)"},
      {"range_grid_short.ply", ply("element vertex 3\n" + xyz + "element range_grid 1\nproperty list uchar int vertex_indices\n",
                                   three + "1 0\n"),
       "the vertex count makes the cloud 3 × 1 but element 'range_grid' has 1 records"},
      {"grid_without_range_grid.ply", ply("obj_info num_cols 3\nobj_info num_rows 2\nelement vertex 3\n" + xyz, three),
       "obj_info num_cols × num_rows = 3 × 2 but element 'vertex' has 3 and no range_grid places them"},
      {"grid_mismatch.ply", ply("obj_info num_cols 1\nobj_info num_rows 1\nelement vertex 3\n" + xyz, three),
       "obj_info num_cols × num_rows = 1 × 1 but element 'vertex' has 3"},
      {"grid_120gb.ply", ply("obj_info num_cols 100000\nobj_info num_rows 100000\nelement vertex 3\n" + xyz, three),
       "obj_info num_cols × num_rows = 100000 × 100000 but element 'vertex' has 3 and no range_grid places them"},
      {"cols_after_vertex.ply", ply("element vertex 3\n" + xyz + "obj_info num_cols 2\n", three),
       "obj_info num_cols × num_rows = 2 × 1 but element 'vertex' has 3"},
      {"ascii_records_without_properties.ply", ply("element vertex 3\n" + xyz + "element junk 1999999999\n", three),
       "element 'junk' has 1999999999 records but no property"},
      {"indented_obj_info.ply", ply("\tobj_info num_cols 3\nelement vertex 3\n" + xyz, three),
       "header line '?obj_info num_cols 3' starts with a space, tab or CR"},
      {"grid_huge.ply", ply("obj_info num_cols 99999999999\nelement vertex 3\n" + xyz, three),
       "obj_info num_cols '99999999999' is not a positive integer below 2^31"},
  };
  for (const auto& k : cases) {
    SCOPED_TRACE(k.name);
    const std::string path = writeFile(k.name, k.content);
    expectInputError([&] { readPlyCloud(path); }, {path, "corrupt PLY file", k.why});
  }
  // The header ends at a line whose first word is end_header, as in PCL's
  // parser: a name ending in "end_header" used to end the check's header
  // there, and PCL's 120 GB grid below was taken for binary data
  // (fuzz/regress/ply_cloud/found_end_header_inside_a_name_oom.ply).
  const std::string inside = writeFile(
      "end_header_inside.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                               "property float zend_header\nobj_info num_cols 100000\nobj_info num_rows 100000\nend_header\n" +
                                   std::string(12, '\0'));
  expectInputError([&] { readPlyCloud(inside); },
                   {inside, "obj_info num_cols × num_rows = 100000 × 100000 but element 'vertex' has 1 and no range_grid places them"});
  // What PCL does read: a colour with alpha (anywhere after it; before it PCL
  // ignores alpha), and a grid that matches the count.
  const View rgba = readPlyCloud(writeFile(
      "rgba.ply", ply("element vertex 1\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n" + xyz +
                      "property uchar alpha\n", "1 2 3 7 8 9 4\n")));
  ASSERT_EQ(rgba.size(), 1);
  EXPECT_EQ(rgba.points[0], Vec3(7, 8, 9));
  ASSERT_EQ(rgba.rgb.size(), 1u);
  EXPECT_EQ(rgba.rgb[0], 0x010203u);
  const View alpha = readPlyCloud(writeFile("alpha.ply", ply("element vertex 1\n" + xyz + "property uchar alpha\n", "7 8 9 4\n")));
  ASSERT_EQ(alpha.size(), 1);
  EXPECT_EQ(alpha.points[0], Vec3(7, 8, 9));
  EXPECT_TRUE(alpha.rgb.empty());
  const std::string six = three + "0 0 2\n1 0 2\n0 1 2\n";
  const View grid = readPlyCloud(writeFile("grid.ply", ply("obj_info num_cols 3\nobj_info num_rows 2\nelement vertex 6\n" + xyz, six)));
  EXPECT_EQ(grid.width, 3);
  EXPECT_EQ(grid.height, 2);
  // CRLF line ends (and a blank CRLF line in the header) are read.
  const View crlf = readPlyCloud(writeFile(
      "crlf.ply", "ply\r\nformat ascii 1.0\r\n\r\nelement vertex 3\r\nproperty float x\r\nproperty float y\r\n"
                  "property float z\r\nend_header\r\n0 0 1\r\n1 0 1\r\n0 1 1\r\n"));
  ASSERT_EQ(crlf.size(), 3);
  EXPECT_EQ(crlf.points[2], Vec3(0, 1, 1));
  // What PCL's own writer writes without a camera element (PLYWriter::write
  // with use_camera = false), NaN points dropped: an organised 3 × 2 cloud
  // placed by a range_grid, and a flat one of 6 whose last point is PCL's
  // zeros. The dropped points come back as NaN.
  const std::string pcl_points = "0 1 2\n1 1 2\n2 1 2\n3 1 2\n5 1 2\n";
  const View organised = readPlyCloud(writeFile(
      "pcl_organised.ply", ply("obj_info num_cols 3\nobj_info num_rows 2\nelement vertex 5\n" + xyz +
                                   "element face 0\nelement range_grid 6\nproperty list uchar int vertex_indices\n",
                               pcl_points + "1 0\n1 1\n1 2\n1 3\n0\n1 4\n")));
  ASSERT_EQ(organised.size(), 6);
  EXPECT_EQ(organised.width, 3);
  EXPECT_EQ(organised.height, 2);
  EXPECT_FALSE(organised.points[4].allFinite());
  EXPECT_EQ(organised.points[5], Vec3(5, 1, 2));
  const View flat = readPlyCloud(writeFile(
      "pcl_flat.ply", ply("obj_info num_cols 6\nobj_info num_rows 1\nelement vertex 5\n" + xyz + "element face 0\n", pcl_points)));
  ASSERT_EQ(flat.size(), 6);
  EXPECT_EQ(flat.points[4], Vec3(5, 1, 2));
  EXPECT_FALSE(flat.points[5].allFinite()) << "PCL's zeros taken for a point at the sensor";
  // One side alone before the vertex element: PCL takes the vertex count.
  const View cols = readPlyCloud(writeFile("cols.ply", ply("obj_info num_cols 2\nelement vertex 3\n" + xyz, three)));
  EXPECT_EQ(cols.width, 3);
  EXPECT_EQ(cols.height, 1);
}

TEST(FrameMeta, YamlKeysAreChecked) {
  expectInputError([&] { loadFrameMeta(writeFile("unknown.yaml", "utime: 5\nposition: [1, 2, 3]\n")); },
                   {"unknown.yaml", "unknown key 'position'"});
  expectInputError([&] { loadFrameMeta(writeFile("quat.yaml", "sensor_pose: {position: [0, 0, 0], orientation: [1, 1, 0, 0]}\n")); },
                   {"quat.yaml", "not a unit quaternion"});
  expectInputError([&] { loadFrameMeta(writeFile("partial.yaml", "width: 640\nheight: 480\nfx: 525\n")); },
                   {"partial.yaml", "need all of width, height, fx, fy, cx, cy"});
  expectInputError([&] { loadFrameMeta(writeFile("type.yaml", "seq: many\n")); }, {"type.yaml", "'seq' has the wrong type"});
  expectInputError([&] { loadFrameMeta(writeFile("broken.yaml", "a: [1, 2\n")); }, {"broken.yaml", "not valid YAML"});
  const FrameMeta m = loadFrameMeta(writeFile("good.yaml",
                                              "utime: 1700000000000001\nseq: 4\nframe_name: map\n"
                                              "sensor_pose: {position: [1, 2, 3], orientation: [0, 0, 0, 1]}\n"
                                              "width: 320\nheight: 240\nfx: 262.5\nfy: 262.5\ncx: 159.5\ncy: 119.5\ndepth_scale: 0.0002\n"));
  EXPECT_EQ(*m.utime, 1700000000000001);
  EXPECT_EQ(*m.seq, 4);
  EXPECT_EQ(*m.frame_name, "map");
  EXPECT_TRUE(m.sensor_pose->linear().isApprox(Eigen::Quaterniond(0, 0, 0, 1).toRotationMatrix()));
  EXPECT_TRUE(m.sensor_pose->translation().isApprox(Vec3(1, 2, 3)));
  expectInputError([&] { loadFrameMeta(writeFile("camera_pose.yaml", "camera_pose: {position: [0, 0, 0], orientation: [1, 0, 0, 0]}\n")); },
                   {"camera_pose.yaml", "unknown key 'camera_pose'"});
  EXPECT_EQ(m.intrinsics->width, 320);
  EXPECT_EQ(*m.depth_scale, 0.0002);
}

// ------------------------------------------------------------ depth PNGs

TEST(DepthPng, FolderRoundTripIsExact) {
  const DepthSimulator sim(core::shapes::testObject("mug"));
  SequenceOptions o;
  o.render.intrinsics = Intrinsics{160, 120, 131.25, 131.25, 79.5, 59.5};
  o.render.crop_margin = 5;  // per-frame intrinsics differ
  const auto frames = simulateSequence(sim, circleViews(Vec3(0, 0, 0.05), ViewCircle{3, 0.5, 0.4, 0}), o);
  const std::string dir = tempPath("frames");
  writeFrameFolder(dir, frames);
  ASSERT_TRUE(fs::exists(dir + "/000000.png"));
  ASSERT_TRUE(fs::exists(dir + "/000002.yaml"));
  ASSERT_TRUE(fs::exists(dir + "/intrinsics.yaml"));
  const auto back = importDepthFolder(dir);
  ASSERT_EQ(back.size(), frames.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(back[i].depth, frames[i].depth);
    EXPECT_TRUE(back[i].intrinsics == frames[i].intrinsics);
    EXPECT_EQ(back[i].depth_scale, frames[i].depth_scale);
    EXPECT_EQ(back[i].utime, frames[i].utime);
    EXPECT_EQ(back[i].seq, frames[i].seq);
    EXPECT_EQ(back[i].frame_name, "world");
    EXPECT_TRUE(back[i].sensor_pose.isApprox(frames[i].sensor_pose, 1e-15)) << "17 digits in YAML";
  }
  // The same PNGs bytes on a second write (deterministic encoder).
  const std::string dir2 = tempPath("frames2");
  writeFrameFolder(dir2, frames);
  EXPECT_EQ(slurp(dir + "/000001.png"), slurp(dir2 + "/000001.png"));
}

TEST(DepthPng, TumStyleFolderWithSharedIntrinsics) {
  // 16-bit PNGs at 1/5000 m per unit (TUM RGB-D), no sidecars.
  const std::string dir = tempPath("tum");
  fs::create_directories(dir);
  cv::Mat img(4, 5, CV_16UC1);
  for (int v = 0; v < 4; ++v)
    for (int u = 0; u < 5; ++u) img.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(5000 + 100 * v + u);
  img.at<std::uint16_t>(0, 0) = 0;
  img.at<std::uint16_t>(3, 4) = 40000;  // 8 m: beyond int16, dropped
  ASSERT_TRUE(cv::imwrite(dir + "/1305031102.160407.png", img));
  ASSERT_TRUE(cv::imwrite(dir + "/1305031102.194330.png", img));
  const std::string k = writeFile("tum_intrinsics.yaml", "width: 5\nheight: 4\nfx: 517.3\nfy: 516.5\ncx: 318.6\ncy: 255.3\ndepth_scale: 0.0002\n");
  DepthFolderOptions o;
  o.intrinsics_yaml = k;
  o.start_utime = 1000;
  o.period_us = 10;
  const auto frames = importDepthFolder(dir, o);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].at(0, 0), 0);
  EXPECT_EQ(frames[0].at(1, 0), 5001);
  EXPECT_EQ(frames[0].at(4, 3), 0);
  EXPECT_NEAR(frames[0].metres(2, 1), 1.0204, 1e-12);
  EXPECT_EQ(frames[1].utime, 1010);
  EXPECT_EQ(frames[1].seq, 1);
  EXPECT_EQ(frames[1].frame_name, "camera");
  EXPECT_EQ(frames[1].intrinsics.fx, 517.3);
}

// The issue's check: an importer fed a corrupt PNG fails with a message naming the file.
TEST(DepthPng, CorruptPngNamesTheFile) {
  const Intrinsics k{8, 6, 10, 10, 3.5, 2.5};
  DepthFrame f;
  f.intrinsics = k;
  f.depth.assign(48, 700);
  const std::string good = tempPath("good.png");
  writeDepthPng(good, f);
  const std::string png = slurp(good);
  EXPECT_EQ(readDepthPng(good, k, 0.001).depth, f.depth);

  const std::string garbage = writeFile("garbage.png", "this is not a png at all");
  expectInputError([&] { readDepthPng(garbage, k, 0.001); }, {garbage, "cannot decode"});
  const std::string truncated = writeFile("truncated.png", png.substr(0, png.size() / 2));
  expectInputError([&] { readDepthPng(truncated, k, 0.001); }, {truncated});
  std::string flipped = png;
  for (size_t i = 40; i < flipped.size() - 12; ++i) flipped[i] = static_cast<char>(flipped[i] ^ 0x5a);
  const std::string damaged = writeFile("damaged.png", flipped);
  expectInputError([&] { readDepthPng(damaged, k, 0.001); }, {damaged});
  const std::string empty = writeFile("empty.png", "");
  expectInputError([&] { readDepthPng(empty, k, 0.001); }, {empty, "empty file"});
  expectInputError([&] { readDepthPng(tempPath("missing.png"), k, 0.001); }, {"missing.png: no such file"});

  const std::string eight_bit = tempPath("eight.png");
  ASSERT_TRUE(cv::imwrite(eight_bit, cv::Mat(6, 8, CV_8UC1, cv::Scalar(7))));
  expectInputError([&] { readDepthPng(eight_bit, k, 0.001); }, {eight_bit, "not a 16-bit single-channel depth image (8-bit, 1 channel"});
  const std::string colour = tempPath("colour16.png");
  ASSERT_TRUE(cv::imwrite(colour, cv::Mat(6, 8, CV_16UC3, cv::Scalar(1, 2, 3))));
  expectInputError([&] { readDepthPng(colour, k, 0.001); }, {colour, "16-bit, 3 channel"});
  expectInputError([&] { readDepthPng(good, Intrinsics{9, 6, 10, 10, 4, 2.5}, 0.001); }, {good, "image is 8x6 but the intrinsics say 9x6"});

  // In a folder, the error names the bad PNG.
  const std::string dir = tempPath("folder");
  fs::create_directories(dir);
  fs::copy_file(good, dir + "/000000.png");
  fs::copy_file(truncated, dir + "/000001.png");
  writeTextFile(dir + "/intrinsics.yaml", "width: 8\nheight: 6\nfx: 10\nfy: 10\ncx: 3.5\ncy: 2.5\ndepth_scale: 0.001\n");
  expectInputError([&] { importDepthFolder(dir); }, {dir + "/000001.png"});
  const std::string none = tempPath("no_png");
  fs::create_directories(none);
  expectInputError([&] { importDepthFolder(none); }, {none, "no .png depth images"});
  const std::string no_k = tempPath("no_intrinsics");
  fs::create_directories(no_k);
  fs::copy_file(good, no_k + "/a.png");
  expectInputError([&] { importDepthFolder(no_k); }, {no_k + "/a.png", "no intrinsics"});
}

// ------------------------------------------------------------ views files

TEST(Views, PcdRoundTripKeepsPoseOrganizationAndNaNs) {
  View v;
  v.width = 3;
  v.height = 2;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  v.points = {Vec3(0, 0, 1), Vec3(nan, nan, nan), Vec3(0.25, 0.5, 1), Vec3(1, 2, 3), Vec3(-1, 0, 2), Vec3(nan, nan, nan)};
  v.sensor_pose = somePose();
  writePcd(tempPath("v.pcd"), v);
  const auto back = loadViews({tempPath("v.pcd")});
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].width, 3);
  EXPECT_EQ(back[0].height, 2);
  EXPECT_EQ(back[0].finitePoints(), 4);
  EXPECT_LT((back[0].sensor_pose.matrix() - v.sensor_pose.matrix()).norm(), 1e-5) << "VIEWPOINT is text with PCL's 6 digits";
  EXPECT_EQ(back[0].name, tempPath("v.pcd"));
}

TEST(Views, PlyAndPngViewsTakeTheirPoseFromTheViewsFile) {
  const std::string ply = writeFile("side.ply",
                                    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                    "property float z\nend_header\n0 0 1\n0.5 0 1\n0 0.5 1.5\n");
  expectInputError([&] { loadViews({ply}); }, {ply, "a PLY view needs its sensor_pose in the views file (no views file given)"});
  const std::string yaml = writeFile("views.yaml", "views:\n  - file: side.ply\n    sensor_pose: {position: [0.6, 0, 0.3], "
                                                   "orientation: [0.5, -0.5, 0.5, -0.5]}\n    seq: 7\n");
  const auto views = loadViews({ply}, yaml);
  ASSERT_EQ(views.size(), 1u);
  ASSERT_EQ(views[0].points.size(), 3u);
  EXPECT_LT((views[0].points[2] - Vec3(0, 0.5, 1.5)).norm(), 1e-7) << "points stay in the sensor frame";
  EXPECT_LT((views[0].sensorOrigin() - Vec3(0.6, 0, 0.3)).norm(), 1e-12);
  EXPECT_LT((views[0].sensor_pose.linear() - Eigen::Quaterniond(0.5, -0.5, 0.5, -0.5).toRotationMatrix()).norm(), 1e-12);
  EXPECT_EQ(views[0].seq, 7);
  // A views entry also overrides a PCD's VIEWPOINT.
  View v;
  v.points = {Vec3(1, 1, 1)};
  v.width = 1;
  v.height = 1;
  writePcd(tempPath("top.pcd"), v);
  const std::string yaml2 = writeFile("views2.yaml", "views:\n  - file: top.pcd\n    sensor_pose: {position: [0, 0, 2], "
                                                     "orientation: [1, 0, 0, 0]}\n");
  EXPECT_LT((loadViews({tempPath("top.pcd")}, yaml2)[0].sensorOrigin() - Vec3(0, 0, 2)).norm(), 1e-12);
  // A depth PNG: intrinsics and pose from the file, back-projected into the optical frame.
  DepthFrame f;
  f.intrinsics = Intrinsics{8, 6, 10, 10, 3.5, 2.5};
  f.depth.assign(48, 0);
  f.depth[2 * 8 + 3] = 1000;  // (u, v) = (3, 2): 1 m, half a pixel left and above the principal point
  writeDepthPng(tempPath("d.png"), f);
  const std::string yaml3 = writeFile("views3.yaml", "views:\n  - file: d.png\n    sensor_pose: {position: [0, 0, 1], "
                                                     "orientation: [1, 0, 0, 0]}\n    width: 8\n    height: 6\n"
                                                     "    fx: 10\n    fy: 10\n    cx: 3.5\n    cy: 2.5\n");
  const auto png = loadViews({tempPath("d.png")}, yaml3);
  ASSERT_EQ(png[0].finitePoints(), 1);
  EXPECT_TRUE(png[0].points[2 * 8 + 3].isApprox(Vec3(-0.05, -0.05, 1.0), 1e-6));
  EXPECT_TRUE(png[0].worldPoints()[2 * 8 + 3].isApprox(Vec3(-0.05, -0.05, 2.0), 1e-6));
  expectInputError([&] { loadViews({tempPath("d.png")}); }, {"d.png", "needs its sensor_pose and intrinsics"});
}

TEST(Views, ViewsFileRejectsWhatItDoesNotKnow) {
  expectInputError([&] { loadViewSpecs(writeFile("bad1.yaml", "views:\n  - file: a.ply\n    viewpoint: [0, 0, 0, 1, 0, 0, 0]\n")); },
                   {"bad1.yaml", "views[0]: unknown key 'viewpoint'"});
  expectInputError([&] { loadViewSpecs(writeFile("bad3.yaml", "views:\n  - file: a.ply\n  - file: a.ply\n")); },
                   {"bad3.yaml", "views[1]: file 'a.ply' is listed twice"});
  expectInputError([&] { loadViewSpecs(writeFile("bad4.yaml", "cameras: []\n")); },
                   {"bad4.yaml", "expected a mapping with a 'views' list"});
  expectInputError([&] { loadViewSpecs(tempPath("none.yaml")); }, {"views: cannot read", "none.yaml"});
  // A key that is not a scalar: the file's fault, not an uncaught yaml-cpp error.
  expectInputError([&] { loadViewSpecs(writeFile("bad5.yaml", "? [a]\n: 1\nviews: []\n")); },
                   {"views '", "bad5.yaml' has a value of the wrong kind: "});
  expectInputError([&] { loadViews({tempPath("a.xyz")}); }, {"a.xyz", "unknown view extension '.xyz' (known: .pcd, .ply, .png)"});
  expectInputError([&] { loadViews({}); }, {"no view files given"});
}

TEST(BackProject, PinholeModelAndBadFrames) {
  DepthFrame f;
  f.intrinsics = Intrinsics{4, 3, 2, 4, 1.5, 1.0};
  f.depth.assign(12, 0);
  f.depth[1 * 4 + 3] = 2000;  // (u, v) = (3, 1)
  const View v = backProject(f);
  EXPECT_EQ(v.width, 4);
  EXPECT_EQ(v.height, 3);
  EXPECT_TRUE(v.points[1 * 4 + 3].isApprox(Vec3((3 - 1.5) * 2.0 / 2, 0.0, 2.0), 1e-6));
  EXPECT_EQ(v.finitePoints(), 1);
  EXPECT_EQ(dropMissing(v).size(), 1);
  f.depth.pop_back();
  expectInputError([&] { backProject(f, "frame 9"); }, {"frame 9: 11 depth values for a 4x3 image"});
  f.depth.push_back(0);
  f.depth_scale = 0;
  expectInputError([&] { backProject(f, "frame 9"); }, {"frame 9: depth_scale must be > 0"});
  f.depth_scale = 0.001;
  // Issue 13: a frame that decodes cleanly but would scatter its points kilometres away.
  f.intrinsics = Intrinsics{4, 3, 0.01, 4, 1.5, 1.0};
  expectInputError([&] { backProject(f, "frame 9"); },
                   {"frame 9: field of view wider than 170 degrees (fx 0.01, fy 4 for 4x3 pixels): not a pinhole depth camera"});
}
