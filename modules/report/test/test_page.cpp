#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "ropecage/core/shapes.hpp"
#include "ropecage/report/page.hpp"

using namespace ropecage;
using core::Vec3;
using nlohmann::json;

namespace {

std::string message(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

// The page's embedded data, parsed back.
json embedded(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"rc-data\">";
  const auto a = html.find(open);
  EXPECT_NE(a, std::string::npos);
  const auto b = html.find("</script>", a);
  return json::parse(html.substr(a + open.size(), b - a - open.size()));
}

std::vector<float> decodeFloats(const std::string& b64) {
  auto val = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    return c == '+' ? 62 : 63;
  };
  std::string bytes;
  for (size_t i = 0; i + 3 < b64.size(); i += 4) {
    const int v = (val(b64[i]) << 18) | (val(b64[i + 1]) << 12) | ((b64[i + 2] == '=' ? 0 : val(b64[i + 2])) << 6) |
                  (b64[i + 3] == '=' ? 0 : val(b64[i + 3]));
    bytes += static_cast<char>(v >> 16);
    if (b64[i + 2] != '=') bytes += static_cast<char>((v >> 8) & 255);
    if (b64[i + 3] != '=') bytes += static_cast<char>(v & 255);
  }
  std::vector<float> f(bytes.size() / 4);
  std::memcpy(f.data(), bytes.data(), f.size() * 4);
  return f;
}

json vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

// A circle of radius r around the z axis at height z (n points).
json circle(double r, double z, int n) {
  json pts = json::array();
  for (int i = 0; i < n; ++i) pts.push_back(vec(Vec3(r * std::cos(2 * M_PI * i / n), r * std::sin(2 * M_PI * i / n), z)));
  return pts;
}

// A result in rc-plan's format for a torus lying on z = -0.1: its tube
// circle (a linked ring), its outer equator (not linked: the older spelling
// "length"), and three grasp candidates (accepted, rejected, whole-ring reject).
json torusResult() {
  json tube = json::array();
  for (int i = 0; i < 24; ++i) {
    const double a = 2 * M_PI * i / 24;
    tube.push_back(vec(Vec3(0.4 + 0.1 * std::cos(a), 0, 0.1 * std::sin(a))));
  }
  const json rot = {{0, 1, 0}, {-1, 0, 0}, {0, 0, 1}};  // columns x_p = (0,-1,0), y_p = (1,0,0), z_p = (0,0,1)
  json grasps = json::array(
      {{{"ring", 0}, {"sample", 0}, {"position", {0.5, 0.005, 0}}, {"rotation", rot},
        {"fingertips", {{0.55, -0.06, 0}, {0.45, -0.06, 0}}}, {"approach", {0, -1, 0}}, {"ring_point", {0.5, 0, 0}},
        {"score", 3.95}, {"accepted", true}, {"clearance", 0.004}},
       {{"ring", 1}, {"sample", 3}, {"position", {0, 0.505, 0}}, {"quaternion", {1, 0, 0, 0}},
        {"fingertips", {{0.05, 0.44, 0}, {-0.05, 0.44, 0}}}, {"approach", {1, 0, 0}}, {"score", 0},
        {"accepted", false}, {"reason", "object collision </script><b>x</b>"}, {"clearance", nullptr}},
       {{"ring", 1}, {"sample", -1}, {"accepted", false}, {"reason", "degenerate ring: all points equal"}}});
  json ring0{{"points", tube}, {"cage", "linked"}, {"length", 0.628}, {"initial_length", 0.7},
             {"escape_margin", nullptr}, {"residual", {{"max", 1e-8}}}};
  json ring1{{"points", circle(0.5, 0, 40)}, {"cage", "length"}, {"length", 3.14}, {"escape_margin", 0.2}};
  json comp{{"index", 0}, {"status", "ok"}, {"mesh", {{"ground_height", -0.1}}}, {"rings", json::array({ring0, ring1})},
            {"grasps", grasps}};
  json gripper{{"name", "soft"},
               {"type", "soft_two_finger"},
               {"reach", 0.09},
               {"dimensions", {{"palm.x", 0.03}, {"palm.y", 0.1}, {"palm.z", 0.04}, {"finger.length", 0.09},
                               {"finger.width", 0.02}, {"finger.thickness", 0.01}, {"finger.max_opening", 0.08}}}};
  json r;
  r["input"] = {{"path", "torus & <co>.off"}};
  r["up"] = {0, 0, 1};
  r["gripper"] = gripper;
  r["components"] = json::array({comp});
  return r;
}

}  // namespace

TEST(Base64, KnownAnswers) {
  EXPECT_EQ(report::base64("", 0), "");
  EXPECT_EQ(report::base64("M", 1), "TQ==");
  EXPECT_EQ(report::base64("Ma", 2), "TWE=");
  EXPECT_EQ(report::base64("Man", 3), "TWFu");
  EXPECT_EQ(report::base64("hello world", 11), "aGVsbG8gd29ybGQ=");
  const unsigned char all[3] = {0xff, 0xef, 0xbe};
  EXPECT_EQ(report::base64(all, 3), "/+++");
}

TEST(Page, DrawsEveryRingAndGraspOfTheResult) {
  const auto mesh = core::shapes::torus(0.4, 0.1, 48, 24);
  const auto r = report::makePage(torusResult(), {mesh});
  EXPECT_EQ(r.components, 1);
  EXPECT_EQ(r.rings, 2);
  EXPECT_EQ(r.grasps, 3);
  EXPECT_EQ(r.grasps_drawn, 2);
  EXPECT_EQ(r.grasps_accepted, 1);
  EXPECT_EQ(r.mesh_triangles, 48 * 24 * 2);
  EXPECT_EQ(r.display_triangles, r.mesh_triangles);  // under the display budget: as is
  const json d = embedded(r.html);
  ASSERT_EQ(d["components"][0]["rings"].size(), 2u);
  EXPECT_EQ(d["components"][0]["rings"][0]["cage"], "linked");
  EXPECT_EQ(d["components"][0]["rings"][1]["cage"], "waist");  // "length" is the older spelling
  EXPECT_EQ(d["components"][0]["rings"][1]["rank"], 2);
  EXPECT_DOUBLE_EQ(d["components"][0]["rings"][1]["escape_margin"].get<double>(), 0.2);
  EXPECT_TRUE(d["components"][0]["rings"][0]["escape_margin"].is_null());
  // Ring points survive the float32 base64 round trip.
  const auto f = decodeFloats(d["components"][0]["rings"][1]["points"]);
  ASSERT_EQ(f.size(), 3u * 40);
  for (int i = 0; i < 40; ++i) {
    EXPECT_NEAR(f[3 * i], 0.5 * std::cos(2 * M_PI * i / 40), 1e-6);
    EXPECT_NEAR(f[3 * i + 1], 0.5 * std::sin(2 * M_PI * i / 40), 1e-6);
  }
  // The mesh: positions and 16-bit indices of every triangle.
  ASSERT_EQ(d["meshes"].size(), 1u);
  EXPECT_EQ(d["meshes"][0]["triangles"], 48 * 24 * 2);
  EXPECT_EQ(d["meshes"][0]["index_bytes"], 2);
  EXPECT_EQ(decodeFloats(d["meshes"][0]["positions"]).size(), 3 * mesh.points.size());
  // Grasps: hand axes from rotation (rows) or quaternion (w, x, y, z); the ring point = p_g when absent.
  const json& g = d["components"][0]["grasps"];
  EXPECT_EQ(g[0]["axes"], json({0, -1, 0, 1, 0, 0, 0, 0, 1}));
  EXPECT_EQ(g[1]["axes"], json({1, 0, 0, 0, 1, 0, 0, 0, 1}));
  EXPECT_NEAR(g[1]["ring_point"][1].get<double>(), 0.505, 1e-12);  // p_g
  EXPECT_FALSE(g[2].contains("position"));                           // sample −1: listed, not drawn
  EXPECT_EQ(d["ground"], -0.1);
  EXPECT_EQ(d["title"], "torus & <co>.off");
  // Self-contained: three.js and the controls inlined, no marker left, no
  // script ended early by a string from the result, the title escaped.
  EXPECT_NE(r.html.find("three.js r111"), std::string::npos);
  EXPECT_NE(r.html.find("OrbitControls"), std::string::npos);
  EXPECT_EQ(r.html.find("@DATA@"), std::string::npos);
  EXPECT_EQ(r.html.find("/*@VIEWER@*/"), std::string::npos);
  EXPECT_EQ(r.html.find("</script><b>"), std::string::npos);
  EXPECT_EQ(g[1]["reason"], "object collision </script><b>x</b>");
  EXPECT_NE(r.html.find("<title>torus &amp; &lt;co&gt;.off — ropecage</title>"), std::string::npos);
  EXPECT_EQ(r.html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(r.html.find("<link"), std::string::npos);
}

TEST(Page, LargeMeshesAreDecimatedForDisplay) {
  const auto big = core::shapes::icosphere(1.0, 6);  // 81920 faces
  report::PageOptions o;
  o.max_display_triangles = 20000;
  const auto r = report::makePage(json{{"components", json::array()}}, {big, core::shapes::icosphere(1.0, 1)}, {}, o);
  EXPECT_EQ(r.mesh_triangles, 81920 + 80);
  EXPECT_LE(r.display_triangles, 20000);
  EXPECT_GE(r.display_triangles, 5000);
  const json d = embedded(r.html);
  EXPECT_EQ(d["meshes"][0]["source_triangles"], 81920);
  EXPECT_LE(d["meshes"][0]["triangles"].get<int>(), 20000 * 81920 / 82000);
  EXPECT_EQ(d["meshes"][0]["component"], -1);  // two meshes, zero components: not per component
}

TEST(Page, MeshesWithManyVerticesGet32BitIndices) {
  const auto big = core::shapes::icosphere(1.0, 7);  // 163 842 vertices, 327 680 faces
  report::PageOptions o;
  o.max_display_triangles = 400000;
  const json d = embedded(report::makePage(json{{"components", json::array()}}, {big}, {}, o).html);
  EXPECT_EQ(d["meshes"][0]["index_bytes"], 4);
  EXPECT_EQ(d["meshes"][0]["triangles"], 327680);
  // 4 bytes per index, base64: 4 characters per 3 bytes.
  EXPECT_EQ(d["meshes"][0]["indices"].get<std::string>().size(), (327680u * 3 * 4 + 2) / 3 * 4);
}

TEST(Page, HandLoopsAreCarriedWhenTheResultHasThem) {
  json r = torusResult();
  r["components"][0]["grasps"][0]["hand_loop"] = {{0.5, 0.005, 0}, {0.55, -0.06, 0}, {0.45, -0.06, 0}};
  const json d = embedded(report::makePage(r, {}).html);
  EXPECT_EQ(d["components"][0]["grasps"][0]["hand_loop"].size(), 3u);
  EXPECT_FALSE(d["components"][0]["grasps"][1].contains("hand_loop"));
  r["components"][0]["grasps"][0]["hand_loop"][1] = "x";
  EXPECT_EQ(message([&] { report::makePage(r, {}); }),
            "result: components[0].grasps[0].hand_loop[1]: expected [x, y, z] of finite numbers");
}

TEST(Page, InputPointsAreThinnedToTheBudget) {
  std::vector<Vec3> pts;
  for (int i = 0; i < 1000; ++i) pts.emplace_back(i * 1e-3, 0, 0);
  pts.emplace_back(std::nan(""), 0, 0);
  report::PageOptions o;
  o.max_display_points = 300;
  const auto r = report::makePage(json{{"components", json::array()}}, {}, pts, o);
  EXPECT_EQ(r.points, 1000);
  EXPECT_LE(r.display_points, 300);
  EXPECT_GE(r.display_points, 250);
  const json d = embedded(r.html);
  EXPECT_EQ(d["points"]["count"], r.display_points);
  EXPECT_TRUE(d["ground"].is_null());
}

TEST(Page, EmptyResultStillMakesAPage) {
  const auto r = report::makePage(json{{"components", json::array()}}, {});
  EXPECT_EQ(r.rings, 0);
  EXPECT_EQ(r.grasps, 0);
  const json d = embedded(r.html);
  EXPECT_TRUE(d["meshes"].empty());
  EXPECT_EQ(d["title"], "ropecage result");
}

TEST(Page, RingsWithoutCageGetTheirKindFromTheirFlags) {
  json res{{"components",
            {{{"rings",
               {{{"points", circle(1, 0, 8)}, {"length", 6.2}, {"simple", true}, {"separating", false}},
                {{"points", circle(1, 1, 8)}, {"length", 6.2}, {"simple", true}, {"separating", true},
                 {"escape_margin", -1}},
                {{"points", circle(1, 2, 8)}, {"length", 6.2}, {"simple", false}, {"separating", true}}}}}}}};
  const json d = embedded(report::makePage(res, {}).html);
  EXPECT_EQ(d["components"][0]["rings"][0]["cage"], "linked");
  EXPECT_EQ(d["components"][0]["rings"][1]["cage"], "waist");
  EXPECT_TRUE(d["components"][0]["rings"][1]["escape_margin"].is_null());  // ring_t's −1
  EXPECT_EQ(d["components"][0]["rings"][2]["cage"], "none");
}

TEST(Page, ComponentsThatFailedAreListedWithoutRings) {
  json res{{"components", {{{"index", 0}, {"status", "error"}, {"error", "no ground"}}}}};
  const auto r = report::makePage(res, {});
  EXPECT_EQ(r.components, 1);
  EXPECT_EQ(embedded(r.html)["components"][0]["error"], "no ground");
}

TEST(Page, RejectsAResultNotInTheFormatNamingTheKey) {
  const std::vector<core::TriangleSoup> none;
  EXPECT_EQ(message([&] { report::makePage(json::array(), none); }), "result: expected a JSON object, got array");
  EXPECT_EQ(message([&] { report::makePage(json::object(), none); }),
            "result: (top level): missing key 'components'");
  json r = torusResult();
  r["components"][0]["rings"][0]["points"][1] = {0, "x", 0};
  EXPECT_EQ(message([&] { report::makePage(r, none); }),
            "result: components[0].rings[0].points[1]: expected [x, y, z] of finite numbers");
  r = torusResult();
  r["components"][0]["rings"][1]["cage"] = "loose";
  EXPECT_EQ(message([&] { report::makePage(r, none); }),
            "result: components[0].rings[1].cage: unknown cage kind 'loose' (expected linked, waist or none, or the "
            "older topological, length, unknown)");
  r = torusResult();
  r["components"][0]["grasps"][0]["ring"] = 7;
  EXPECT_EQ(message([&] { report::makePage(r, none); }),
            "result: components[0].grasps[0].ring: ring index 7 out of range (2 rings)");
  r = torusResult();
  r["components"][0]["grasps"][1].erase("quaternion");
  EXPECT_EQ(message([&] { report::makePage(r, none); }),
            "result: components[0].grasps[1]: has neither 'rotation' nor 'quaternion'");
  r = torusResult();
  r["components"][0]["rings"][0].erase("length");
  EXPECT_EQ(message([&] { report::makePage(r, none); }), "result: components[0].rings[0]: missing key 'length'");
  r = torusResult();
  r["components"][0]["rings"][0]["points"] = json::array({{0, 0, 0}});
  EXPECT_EQ(message([&] { report::makePage(r, none); }),
            "result: components[0].rings[0].points: a ring needs at least 2 points (got 1)");
  r = torusResult();
  r["gripper"].erase("dimensions");
  EXPECT_EQ(message([&] { report::makePage(r, none); }), "result: gripper: missing key 'dimensions'");
  r = torusResult();
  r["gripper"]["dimensions"]["palm.x"] = "wide";
  EXPECT_NE(message([&] { report::makePage(r, none); }).find("gripper.dimensions.palm.x"), std::string::npos);
}

TEST(Page, RejectsBadMeshesAndOptions) {
  core::TriangleSoup bad;
  bad.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  bad.triangles = {{0, 1, 5}};
  const json empty{{"components", json::array()}};
  EXPECT_EQ(message([&] { report::makePage(empty, {core::shapes::icosphere(1, 1), bad}); }),
            "page: mesh 1: triangle 0 has vertex index 5 out of range (3 vertices)");
  report::PageOptions o;
  o.max_display_triangles = 10;
  EXPECT_EQ(message([&] { report::makePage(empty, {}, {}, o); }),
            "page: max_display_triangles must be in [1000, 5000000] (got 10)");
  o = {};
  o.max_display_points = -1;
  EXPECT_EQ(message([&] { report::makePage(empty, {}, {}, o); }),
            "page: max_display_points must be in [0, 10000000] (got -1)");
  EXPECT_EQ(message([&] { report::writePage("/nonexistent-dir/x.html", empty, {}); }),
            "/nonexistent-dir/x.html: cannot open the file for writing");
}
