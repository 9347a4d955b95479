#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "ropecage/core/io.hpp"
#include "ropecage/core/validate.hpp"
#include "ropecage/testing/files.hpp"

using namespace ropecage::core;
namespace fs = std::filesystem;

namespace {

const std::string kMeshes = std::string(ROPECAGE_DATA_DIR) + "/meshes";

using ropecage::test::tempPath;
std::string writeFile(const std::string& name, const std::string& content) {
  return ropecage::test::writeTemp(name, content);
}

/// Loads `path`, expecting an InputError whose message contains the path and `phrase`.
void expectLoadError(const std::string& path, const std::string& phrase) {
  try {
    loadMesh(path);
    ADD_FAILURE() << "no error for " << path << " (expected '" << phrase << "')";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(phrase), std::string::npos) << "message: " << msg << "\nexpected: " << phrase;
    EXPECT_NE(msg.find(path), std::string::npos) << "message lacks the path: " << msg;
  }
}

const Vec3 kOcta[6] = {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1), Vec3(0, 0, -1)};

std::vector<Tri> octaFaces() {
  std::vector<Tri> f;
  for (int sx = 0; sx < 2; ++sx)
    for (int sy = 0; sy < 2; ++sy)
      for (int sz = 0; sz < 2; ++sz) {
        int a = sx, b = 2 + sy, c = 4 + sz;
        if ((sx + sy + sz) % 2 == 1) std::swap(b, c);
        f.push_back({a, b, c});
      }
  return f;
}

/// An octahedron as an unwelded soup: every face has its own 3 corners.
/// corner_pos[3 f + k] is the position of the file's vertex 3 f + k.
std::vector<Vec3> soupCorners(double jitter = 0) {
  std::vector<Vec3> c;
  int i = 0;
  for (const Tri& t : octaFaces())
    for (int v : t) c.push_back(kOcta[v] + Vec3(jitter * ((i++ % 3) - 1), 0, 0));
  return c;
}

void checkWeldedOctahedron(const LoadedMesh& m, const std::vector<Vec3>& corners) {
  EXPECT_EQ(m.input_vertices, 24);
  EXPECT_EQ(m.input_polygons, 8);
  ASSERT_EQ(m.soup.points.size(), 6u);
  ASSERT_EQ(m.soup.triangles.size(), 8u);
  EXPECT_TRUE(m.indices_changed);
  EXPECT_EQ(m.welded_vertices, 18);
  ASSERT_EQ(m.vertex_map.size(), 24u);
  for (int i = 0; i < 24; ++i) {
    ASSERT_GE(m.vertex_map[i], 0);
    ASSERT_LT(m.vertex_map[i], 6);
    EXPECT_LT((m.soup.points[m.vertex_map[i]] - corners[i]).norm(), 1e-6) << "file vertex " << i;
  }
  // Face f of the file uses file vertices 3f, 3f+1, 3f+2.
  for (int f = 0; f < 8; ++f)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(m.soup.triangles[f][k], m.vertex_map[3 * f + k]);
  EXPECT_TRUE(validate(m.soup).ok()) << validate(m.soup).summary();
}

struct OffHeader {
  int v = -1, f = -1;
};
OffHeader readOffHeader(const std::string& path) {
  std::ifstream in(path);
  std::string kw;
  OffHeader h;
  in >> kw >> h.v >> h.f;
  return h;
}

}  // namespace

TEST(LoadMesh, EveryDatasetMeshMatchesItsHeader) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kMeshes)) {
    if (entry.path().extension() != ".off") continue;
    const std::string path = entry.path().string();
    SCOPED_TRACE(path);
    const OffHeader h = readOffHeader(path);
    ASSERT_GT(h.v, 0);
    const LoadedMesh m = loadMesh(path);
    EXPECT_EQ(m.format, "off");
    EXPECT_EQ(m.input_vertices, h.v);
    EXPECT_EQ(m.input_polygons, h.f);
    EXPECT_GE(static_cast<int>(m.soup.triangles.size()), h.f);
    EXPECT_LE(static_cast<int>(m.soup.points.size()), h.v);
    EXPECT_EQ(static_cast<int>(m.vertex_map.size()), h.v);
    if (!m.indices_changed) EXPECT_EQ(static_cast<int>(m.soup.points.size()), h.v);
    for (const Tri& t : m.soup.triangles)
      for (int v : t) {
        ASSERT_GE(v, 0);
        ASSERT_LT(v, static_cast<int>(m.soup.points.size()));
      }
    ++count;
  }
  EXPECT_GE(count, 5);
}

TEST(LoadMesh, SphereIsLoadedUnchanged) {
  const LoadedMesh m = loadMesh(kMeshes + "/sphere.off");
  EXPECT_EQ(m.soup.points.size(), 162u);
  EXPECT_EQ(m.soup.triangles.size(), 320u);
  EXPECT_FALSE(m.indices_changed);
  EXPECT_EQ(m.welded_vertices, 0);
  EXPECT_EQ(m.polygons_triangulated, 0);
  for (int i = 0; i < 162; ++i) EXPECT_EQ(m.vertex_map[i], i);
}

TEST(SaveMesh, RoundTripOffAndPlyKeepsPointsExactly) {
  const LoadedMesh a = loadMesh(kMeshes + "/sphere.off");
  TriangleSoup soup = a.soup;
  soup.points[0] += Vec3(1.0 / 3.0, 1e-17, -2.0 / 7.0);  // digits that need full precision
  for (const std::string ext : {"off", "ply"}) {
    SCOPED_TRACE(ext);
    const std::string path = tempPath("roundtrip." + ext);
    saveMesh(path, soup);
    LoadOptions no_weld;
    no_weld.weld = false;
    const LoadedMesh b = loadMesh(path, no_weld);
    EXPECT_EQ(b.format, ext);
    ASSERT_EQ(b.soup.points.size(), soup.points.size());
    for (std::size_t i = 0; i < soup.points.size(); ++i) EXPECT_EQ(b.soup.points[i], soup.points[i]) << i;
    EXPECT_EQ(b.soup.triangles, soup.triangles);
  }
}

TEST(SaveMesh, RejectsUnknownExtensionAndUnwritablePath) {
  const TriangleSoup soup = loadMesh(kMeshes + "/sphere.off").soup;
  try {
    saveMesh(tempPath("x.xyz"), soup);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("supported for writing: .off, .ply"), std::string::npos) << e.what();
  }
  try {
    saveMesh("/nonexistent_dir_ropecage/x.off", soup);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open the file for writing"), std::string::npos) << e.what();
  }
}

TEST(LoadMesh, AsciiStlTriangleSoupIsWelded) {
  const auto corners = soupCorners();
  std::ostringstream s;
  s.precision(17);
  s << "solid octa\n";
  for (int f = 0; f < 8; ++f) {
    s << "facet normal 0 0 0\nouter loop\n";
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = corners[3 * f + k];
      s << "vertex " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    }
    s << "endloop\nendfacet\n";
  }
  s << "endsolid octa\n";
  const LoadedMesh m = loadMesh(writeFile("octa_ascii.stl", s.str()));
  EXPECT_EQ(m.format, "stl");
  checkWeldedOctahedron(m, corners);
}

TEST(LoadMesh, BinaryStlTriangleSoupIsWelded) {
  const auto corners = soupCorners();
  std::string data(80, ' ');
  data.replace(0, 12, "solid binary");  // binary files may start with "solid" too
  const std::uint32_t n = 8;
  data.append(reinterpret_cast<const char*>(&n), 4);
  for (int f = 0; f < 8; ++f) {
    float v[12] = {0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d) v[3 + 3 * k + d] = static_cast<float>(corners[3 * f + k][d]);
    data.append(reinterpret_cast<const char*>(v), sizeof(v));
    data.append(2, '\0');
  }
  const LoadedMesh m = loadMesh(writeFile("octa_binary.stl", data));
  checkWeldedOctahedron(m, corners);
}

TEST(LoadMesh, ObjTriangleSoupIsWeldedExactlyOrWithinTolerance) {
  for (const double jitter : {0.0, 1e-9}) {
    SCOPED_TRACE(jitter);
    const auto corners = soupCorners(jitter);
    std::ostringstream s;
    s.precision(17);
    s << "# octahedron soup\no octa\n";
    for (const Vec3& p : corners) s << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    for (int f = 0; f < 8; ++f) s << "f " << 3 * f + 1 << "//1 " << 3 * f + 2 << "//1 " << 3 * f + 3 << "//1\n";
    const std::string path = writeFile("octa.obj", s.str());
    LoadOptions opt;
    opt.weld_tolerance = jitter > 0 ? 1e-6 : 0.0;
    const LoadedMesh m = loadMesh(path, opt);
    EXPECT_EQ(m.format, "obj");
    checkWeldedOctahedron(m, corners);
    if (jitter > 0) {
      const LoadedMesh exact = loadMesh(path);  // tolerance 0 merges only identical corners
      EXPECT_GT(exact.soup.points.size(), 6u);
      LoadOptions no_weld;
      no_weld.weld = false;
      const LoadedMesh raw = loadMesh(path, no_weld);
      EXPECT_EQ(raw.soup.points.size(), 24u);
      EXPECT_FALSE(raw.indices_changed);
    }
  }
}

TEST(LoadMesh, PolygonsAreFanTriangulatedAndUnusedVerticesDropped) {
  const std::string path = writeFile("quad.off",
                                     "OFF\n# a quad and a pentagon sharing an edge, plus an unused vertex\n"
                                     "8 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n9 9 9\n2 0 0\n2 1 0\n1.5 2 0\n"
                                     "4 0 1 2 3\n5 1 5 6 7 2\n");
  const LoadedMesh m = loadMesh(path);
  EXPECT_EQ(m.input_polygons, 2);
  EXPECT_EQ(m.polygons_triangulated, 2);
  EXPECT_EQ(m.soup.triangles.size(), 5u);
  EXPECT_EQ(m.soup.points.size(), 7u);
  EXPECT_EQ(m.vertex_map[4], -1);
  EXPECT_EQ(m.vertex_map[5], 4);
  EXPECT_TRUE(m.indices_changed);
  EXPECT_EQ(m.welded_vertices, 0);
  const ValidationReport r = validate(m.soup);
  EXPECT_EQ(r.border_edges, 7);
  EXPECT_EQ(r.holes, 1);
}

TEST(WeldVertices, MergesDuplicatesAndDropsUnused) {
  TriangleSoup s;
  s.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(5, 5, 5), Vec3(1, 0, 0), Vec3(-0.0, 1, 0)};
  s.triangles = {{0, 1, 2}, {4, 5, 0}};
  const std::vector<int> map = weldVertices(s);
  EXPECT_EQ(map, (std::vector<int>{0, 1, 2, -1, 1, 2}));  // -0.0 == 0.0
  EXPECT_EQ(s.points.size(), 3u);
  EXPECT_EQ(s.triangles[1], (Tri{1, 2, 0}));
  TriangleSoup t;
  t.points = {Vec3(0, 0, 0), Vec3(1e-4, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  t.triangles = {{0, 2, 3}, {1, 2, 3}};
  EXPECT_EQ(weldVertices(t, 1e-3), (std::vector<int>{0, 0, 1, 2}));
  TriangleSoup bad;
  bad.points = {Vec3(0, 0, 0)};
  bad.triangles = {{0, 0, 3}};
  EXPECT_THROW(weldVertices(bad), InputError);
}

// ------------------------------------------------------------ bad input ----

TEST(LoadMeshErrors, MissingFileAndUnknownExtension) {
  expectLoadError(tempPath("does_not_exist.off"), "file does not exist");
  expectLoadError(writeFile("mesh.xyz", "OFF\n"), "unsupported file extension '.xyz' (supported: .off, .obj, .ply, .stl)");
  expectLoadError(writeFile("noext", "OFF\n"), "has no extension");
  const std::string dir = tempPath("folder.off");
  fs::create_directories(dir);
  expectLoadError(dir, "is a directory");
}

TEST(LoadMeshErrors, UnreadableFile) {
  if (::geteuid() == 0) GTEST_SKIP() << "running as root: permissions are not enforced";
  const std::string path = writeFile("secret.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  fs::permissions(path, fs::perms::none);
  expectLoadError(path, "cannot open the file for reading");
  fs::permissions(path, fs::perms::owner_all);
}

TEST(LoadMeshErrors, EmptyFiles) {
  for (const std::string ext : {"off", "obj", "ply", "stl"}) expectLoadError(writeFile("empty." + ext, ""), "empty (0 bytes)");
  expectLoadError(writeFile("blank.off", "\n  \n"), "empty (only whitespace)");
}

TEST(LoadMeshErrors, GarbageBytes) {
  std::mt19937 rng(42);
  std::string junk(400, '\0');
  for (char& c : junk) c = static_cast<char>(rng() & 0xff);
  expectLoadError(writeFile("garbage.off", junk), "not an OFF file");
  expectLoadError(writeFile("garbage.obj", junk), "not an OBJ file");
  expectLoadError(writeFile("garbage.ply", junk), "not a PLY file");
  expectLoadError(writeFile("garbage.stl", junk.substr(0, 83)), "not an STL file");
  expectLoadError(writeFile("garbage2.stl", junk), "not an STL file");
  expectLoadError(writeFile("text.off", "hello world\nthis is not a mesh\n"), "expected an 'OFF' header, found 'hello'");
  expectLoadError(writeFile("text.stl", "hello world\nthis is not a mesh\n"), "not an STL file");
  expectLoadError(writeFile("words.off", "OFF\nfour two zero\n"), "invalid OFF header");
  expectLoadError(writeFile("bad_coord.off", "OFF\n3 1 0\n0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n"), "vertex 1 (line 4): cannot parse");
}

TEST(LoadMeshErrors, TruncatedFilesAndHugeCountsDoNotAllocate) {
  expectLoadError(writeFile("huge.off", "OFF\n100000000 2 0\n0 0 0\n"),
                  "file ends after 1 of the 100000000 vertices declared in the header");
  expectLoadError(writeFile("few_faces.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                  "file ends after 1 of the 2 faces");
  expectLoadError(writeFile("huge_poly.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n1000000000 0 1 2\n"),
                  "face 0 (line 6): expected 1000000000 vertex indices, found 3");
  expectLoadError(writeFile("huge_poly.ply",
                            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                            "property float z\nelement face 1\nproperty list int int vertex_indices\nend_header\n"
                            "0 0 0\n1 0 0\n0 1 0\n1000000000 0 1 2\n"),
                  "file ends inside element 'face' 0 of 1");
  expectLoadError(writeFile("binary.off", "OFF BINARY\n"), "binary OFF is not supported");
}

// A NUL byte inside a token ends strtod/strtoll, not the token: "1\0 3"
// was read as the index 1 by the OBJ check while CGAL's reader made a
// 1-corner face of it, whose triangle count then wrapped round (an internal
// error, exit 1; fuzz finding 9).
TEST(LoadMeshErrors, NulInsideANumber) {
  using namespace std::string_literals;
  expectLoadError(writeFile("nul_index.obj", "v 0 0 0\nv 1 0 0\nv 0 0 1\nv 0 0 1\nf 1\0\0 3 4\n"s),
                  "face 0 (line 5): cannot parse vertex index");
  expectLoadError(writeFile("nul_coord.obj", "v 0 0 0\nv 1\0 0 0\nv 0 0 1\nf 1 2 3\n"s),
                  "vertex 2 (line 2): cannot parse 3 coordinates");
  expectLoadError(writeFile("nul_coord.stl",
                            "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1\0 0 0\nvertex 0 1 0\n"
                            "endloop\nendfacet\nendsolid t\n"s),
                  "vertex 1: cannot parse 3 coordinates");
}

// PLY values are read as doubles: a list length or an index no integer type
// holds must be an error, not a cast (fuzz finding 8, CI at stop 24).
TEST(LoadMeshErrors, PlyNumbersNoIntegerHolds) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
  for (const std::string n : {"1e30", "inf", "1e400"}) {
    SCOPED_TRACE(n);
    expectLoadError(writeFile("long_list.ply", head + n + " 0 1 2\n"), "file ends inside element 'face' 0 of 1");
  }
  for (const std::string n : {"nan", "-inf", "-1e30", "2.5"}) {
    SCOPED_TRACE(n);
    expectLoadError(writeFile("bad_list.ply", head + n + " 0 1 2\n"), "invalid list length in element 'face' 0");
  }
  expectLoadError(writeFile("big_index.ply", head + "3 0 1 1e30\n"),
                  "face 0 refers to vertex 1e+30 but the file has 3 vertices");
  expectLoadError(writeFile("inf_index.ply", head + "3 0 1 inf\n"),
                  "face 0 refers to vertex inf but the file has 3 vertices");
  expectLoadError(writeFile("neg_index.ply", head + "3 0 -1e30 1\n"),
                  "face 0 refers to vertex -1e+30 but the file has 3 vertices");
  expectLoadError(writeFile("nan_index.ply", head + "3 0 nan 1\n"), "cannot parse vertex index of face 0");
  {  // binary, with a float list length
    std::string data = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                       "property float z\nelement face 1\nproperty list float int vertex_indices\nend_header\n";
    const float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    data.append(reinterpret_cast<const char*>(v), sizeof(v));
    const float n = 1e30f;
    const std::int32_t idx[3] = {0, 1, 2};
    data.append(reinterpret_cast<const char*>(&n), sizeof(n));
    data.append(reinterpret_cast<const char*>(idx), sizeof(idx));
    expectLoadError(writeFile("long_list_binary.ply", data), "file ends inside element 'face' 0 of 1");
  }
}

TEST(LoadMeshErrors, NonFiniteCoordinates) {
  const std::string faces = "3 0 1 2\n3 0 1 3\n3 1 2 3\n3 0 2 3\n";
  for (const std::string bad : {"nan", "inf", "-inf", "1e400"}) {
    SCOPED_TRACE(bad);
    expectLoadError(writeFile("nonfinite.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n" + bad + " 0 1\n" + faces),
                    "vertex 3 has a non-finite coordinate");
  }
  expectLoadError(writeFile("nan.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 nan 1\nf 1 2 3\nf 1 2 4\n"),
                  "vertex 4 has a non-finite coordinate");  // OBJ numbers vertices from 1
  expectLoadError(writeFile("inf.ply",
                            "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                            "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                            "0 0 0\n1 0 0\n0 1 0\n0 0 inf\n3 0 1 2\n"),
                  "vertex 3 has a non-finite coordinate");
  {
    std::string data = "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                       "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    const float v[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, std::numeric_limits<float>::quiet_NaN()};
    data.append(reinterpret_cast<const char*>(v), sizeof(v));
    const unsigned char n = 3;
    const std::int32_t idx[3] = {0, 1, 2};
    data.append(reinterpret_cast<const char*>(&n), 1);
    data.append(reinterpret_cast<const char*>(idx), sizeof(idx));
    expectLoadError(writeFile("nan_binary.ply", data), "vertex 3 has a non-finite coordinate");
  }
  expectLoadError(writeFile("nan.stl",
                            "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex nan 1 0\n"
                            "endloop\nendfacet\nendsolid t\n"),
                  "vertex 2 has a non-finite coordinate");
}

TEST(LoadMeshErrors, IndicesOutOfRange) {
  std::string off = "OFF\n100 6 0\n";
  for (int i = 0; i < 100; ++i) off += std::to_string(i) + " 0 " + std::to_string(i % 7) + "\n";
  for (int f = 0; f < 5; ++f) off += "3 " + std::to_string(f) + " " + std::to_string(f + 1) + " " + std::to_string(f + 2) + "\n";
  off += "3 0 1 120\n";
  expectLoadError(writeFile("oor.off", off), "face 5 refers to vertex 120 but the file has 100 vertices");
  expectLoadError(writeFile("neg.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"),
                  "face 0 refers to vertex -1 but the file has 3 vertices");
  expectLoadError(writeFile("oor.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 5\n"),
                  "face 1 refers to vertex 5 but the file has 4 vertices");
  expectLoadError(writeFile("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n"), "refers to vertex 0 (OBJ vertex numbers start at 1)");
  expectLoadError(writeFile("oor.ply",
                            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                            "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
                            "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 120\n"),
                  "face 1 refers to vertex 120 but the file has 3 vertices");
}

TEST(LoadMeshErrors, NoFacesAndTooFewCorners) {
  expectLoadError(writeFile("nofaces.off", "OFF\n4 0 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"), "has no faces");
  expectLoadError(writeFile("nofaces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"), "has no faces");
  expectLoadError(writeFile("nofaces.stl", "solid t\nendsolid t\n"), "has no faces");
  expectLoadError(writeFile("nofaces.ply",
                            "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                            "property float z\nend_header\n0 0 0\n"),
                  "has no faces");
  expectLoadError(writeFile("two.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n2 0 1\n"),
                  "face 1 has 2 corners (a polygon needs at least 3)");
  expectLoadError(writeFile("two.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2\n"), "face 1 has 2 corners");
  expectLoadError(writeFile("two.ply",
                            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                            "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                            "0 0 0\n1 0 0\n0 1 0\n2 0 1\n"),
                  "face 0 has 2 corners");
}
