// SPDX-License-Identifier: GPL-3.0-or-later
//
// The command-line tool, run as a user runs it.
#include "test_meshes.h"

#include <CGAL/IO/PLY.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <sys/wait.h>

using namespace plushseg;
using plushseg::test::Temporary_directory;

namespace {

struct Tool_run {
  int status = -1;
  std::string err;
};

// Runs the tool with `arguments` (shell words), capturing stderr.
Tool_run run_tool(const std::string& arguments, const Temporary_directory& dir) {
  const std::string err_file = dir.file("stderr.txt");
  const std::string command =
      std::string(PLUSHSEG_TOOL_PATH) + " " + arguments + " 2> '" + err_file + "' > /dev/null";
  const int raw = std::system(command.c_str());
  Tool_run r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream in(err_file);
  std::stringstream text;
  text << in.rdbuf();
  r.err = text.str();
  return r;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

TEST(Tool, StopAfterSeamsWritesTheThreeFiles) {
  Temporary_directory dir;
  const std::string out = dir.file("tri");
  const Tool_run r = run_tool(test::data_path("triceratops.off") + " -o " + out + " --stop-after seams --timings", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");  // not a terminal: no progress bar

  const auto report = nlohmann::json::parse(read_file(out + "/report.json"));
  EXPECT_EQ(report["input"]["vertices"], 2832);
  EXPECT_EQ(report["input"]["faces"], 5660);
  const int extrema = report["structural_seams"]["extrema"];
  EXPECT_GT(extrema, 4);
  EXPECT_LE(extrema, 53);  // floor(sqrt(2832))
  const int seam_edges = report["structural_seams"]["seam_edges"];
  EXPECT_GT(seam_edges, 100);
  EXPECT_GT(report["patches"].get<int>(), 1);
  for (const char* stage : {"load and prepare", "conformal factor", "skeleton", "candidate seams", "total"})
    EXPECT_GE(report["seconds"][stage].get<double>(), 0.0) << stage;
  EXPECT_EQ(report["parameters"]["alpha_geodesic"], 0.3);

  // Polylines: "n x1 y1 z1 ...", every point an input vertex, edges adding up to S.
  const Polygon_soup input = read_polygon_soup_file(test::data_path("triceratops.off"));
  std::set<std::tuple<double, double, double>> input_points;
  for (const Point_3& p : input.points) input_points.insert({p.x(), p.y(), p.z()});
  std::istringstream lines(read_file(out + "/seams.polylines.txt"));
  std::string line;
  int edges = 0;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    int n = 0;
    words >> n;
    ASSERT_GE(n, 2);
    for (int k = 0; k < n; ++k) {
      double x, y, z;
      ASSERT_TRUE(static_cast<bool>(words >> x >> y >> z));
      EXPECT_TRUE(input_points.count({x, y, z}));
    }
    std::string extra;
    EXPECT_FALSE(static_cast<bool>(words >> extra));
    edges += n - 1;
  }
  EXPECT_EQ(edges, seam_edges);

  // The segmentation: the input mesh, in input order, with a patch per face.
  Surface_mesh mesh;
  std::ifstream ply(out + "/segmentation.ply");
  ASSERT_TRUE(CGAL::IO::read_PLY(ply, mesh));
  EXPECT_EQ(mesh.number_of_vertices(), 2832u);
  EXPECT_EQ(mesh.number_of_faces(), 5660u);
  for (Vertex_index v : mesh.vertices()) EXPECT_EQ(mesh.point(v), input.points[v]);
  auto [patch, found] = mesh.property_map<Face_index, int>("f:patch");
  ASSERT_TRUE(found);
  std::set<int> ids;
  for (Face_index f : mesh.faces()) ids.insert(patch[f]);
  EXPECT_EQ(static_cast<int>(ids.size()), report["patches"].get<int>());
  EXPECT_TRUE((mesh.property_map<Face_index, CGAL::IO::Color>("f:color").second));
}

TEST(Tool, SameOutputForAnyThreadCount) {
  Temporary_directory dir;
  ASSERT_EQ(run_tool(test::data_path("triceratops.off") + " -o " + dir.file("a") + " --threads 1", dir).status, 0);
  ASSERT_EQ(run_tool(test::data_path("triceratops.off") + " -o " + dir.file("b") + " --threads 2", dir).status, 0);
  for (const char* name : {"seams.polylines.txt", "segmentation.ply", "patterns.obj", "patterns.svg",
                           "patterns.pdf", "preview.png", "stages.png", "report.json"})
    EXPECT_EQ(read_file(dir.file("a") + "/" + name), read_file(dir.file("b") + "/" + name)) << name;
}

TEST(Tool, ExitCodesAndOneLineErrors) {
  Temporary_directory dir;
  const std::string tri = test::data_path("triceratops.off");
  struct Case {
    std::string arguments;
    int status;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"", 2, "input is required"},
      {tri + " --no-such-option", 2, "no-such-option"},
      {tri + " --stop-after nothing", 2, "stop-after"},
      {tri + " --alpha -1", 2, "alpha"},
      {tri + " --shape-budget -1", 2, "shape-budget"},
      {tri + " --max-outline-ratio -0.5", 2, "max-outline-ratio"},
      {tri + " --split zigzag", 2, "split"},
      {tri + " --peel sideways", 2, "peel"},
      {tri + " --strategy sideways", 2, "strategy"},
      {dir.file("missing.off"), 3, "no such file"},
      {dir.write("empty.off", ""), 3, "the file is empty"},
      {dir.write("mesh.txt", "OFF\n"), 3, "unsupported file type"},
      {tri + " --seams " + dir.write("seams.txt", "0 99999\n"), 3, "seams.txt"},
  };
  for (const Case& c : cases) {
    const Tool_run r = run_tool(c.arguments + " -o " + dir.file("out"), dir);
    EXPECT_EQ(r.status, c.status) << c.arguments << ": " << r.err;
    EXPECT_EQ(r.err.rfind("plushseg: ", 0), 0u) << c.arguments << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.arguments << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.arguments << ": " << r.err;
  }
}

TEST(Tool, AFailedRunLeavesTheOutputDirectoryAsItWas) {
  Temporary_directory dir;
  const std::string out = dir.file("out");
  std::filesystem::create_directories(out);
  dir.write("out/report.json", "{\"earlier\": true}\n");
  dir.write("out/notes.txt", "mine\n");
  const Tool_run r = run_tool(dir.write("bad.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n") + " -o " + out, dir);
  EXPECT_EQ(r.status, 3);
  EXPECT_EQ(read_file(out + "/report.json"), "{\"earlier\": true}\n");
  EXPECT_EQ(read_file(out + "/notes.txt"), "mine\n");
  std::size_t entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(out)) entries += e.is_regular_file();
  EXPECT_EQ(entries, 2u);
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find(".partial-"), std::string::npos) << e.path();
  // A run into a directory that does not exist yet and fails does not create it.
  EXPECT_EQ(run_tool(dir.file("bad.off") + " -o " + dir.file("fresh"), dir).status, 3);
  EXPECT_FALSE(std::filesystem::exists(dir.file("fresh")));
}

TEST(Tool, StopAfterLocalWritesTruthfulPatterns) {
  Temporary_directory dir;
  const std::string out = dir.file("tri");
  // The input's mesh as it is (a symmetric layout cuts it along the plane; see below).
  const Tool_run r =
      run_tool(test::data_path("triceratops.off") + " -o " + out + " --stop-after local --symmetry off", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto report = nlohmann::json::parse(read_file(out + "/report.json"));
  EXPECT_EQ(report["local_seams"]["tester"], "arap");
  const auto& local = report["pieces"];
  EXPECT_EQ(local["list"].size(), report["patches"].get<std::size_t>());
  EXPECT_LE(local["worst_delta"].get<double>(), 0.05);

  // Read patterns.obj back and measure it independently of the library.
  std::vector<std::array<double, 3>> v;
  std::vector<std::array<double, 2>> vt;
  struct Corner {
    std::size_t v, vt;
  };
  std::vector<std::array<Corner, 3>> faces;
  std::vector<int> face_group;
  int groups = 0;
  std::istringstream lines(read_file(out + "/patterns.obj"));
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream w(line);
    std::string tag;
    w >> tag;
    if (tag == "v") {
      std::array<double, 3> p;
      w >> p[0] >> p[1] >> p[2];
      v.push_back(p);
    } else if (tag == "vt") {
      std::array<double, 2> p;
      w >> p[0] >> p[1];
      vt.push_back(p);
    } else if (tag == "g") {
      ++groups;
    } else if (tag == "f") {
      std::array<Corner, 3> f;
      for (auto& c : f) {
        std::string token;
        w >> token;
        const auto slash = token.find('/');
        c = {std::stoul(token.substr(0, slash)) - 1, std::stoul(token.substr(slash + 1)) - 1};
      }
      faces.push_back(f);
      face_group.push_back(groups - 1);
    }
  }
  EXPECT_EQ(v.size(), 2832u);
  EXPECT_EQ(faces.size(), 5660u);
  EXPECT_EQ(groups, report["patches"].get<int>());
  double worst = 0;
  for (const auto& f : faces) {
    auto p = [&](int k) { return v[f[k].v]; };
    auto q = [&](int k) { return vt[f[k].vt]; };
    const std::array<double, 3> a{p(1)[0] - p(0)[0], p(1)[1] - p(0)[1], p(1)[2] - p(0)[2]};
    const std::array<double, 3> b{p(2)[0] - p(0)[0], p(2)[1] - p(0)[1], p(2)[2] - p(0)[2]};
    const double area3 = 0.5 * std::sqrt(std::pow(a[1] * b[2] - a[2] * b[1], 2) +
                                         std::pow(a[2] * b[0] - a[0] * b[2], 2) +
                                         std::pow(a[0] * b[1] - a[1] * b[0], 2));
    const double area2 = 0.5 * ((q(1)[0] - q(0)[0]) * (q(2)[1] - q(0)[1]) -
                                (q(2)[0] - q(0)[0]) * (q(1)[1] - q(0)[1]));
    EXPECT_GT(area2, 0);  // not flipped: every piece keeps the faces' orientation
    worst = std::max(worst, std::abs(area2 / area3 - 1));
  }
  EXPECT_NEAR(worst, local["worst_delta"].get<double>(), 1e-9);
  // Faces of different pieces never share a vt; faces sharing an edge's two vt are one piece.
  std::vector<int> group_of_vt(vt.size(), -1);
  for (std::size_t i = 0; i < faces.size(); ++i)
    for (const auto& c : faces[i]) {
      if (group_of_vt[c.vt] < 0) group_of_vt[c.vt] = face_group[i];
      EXPECT_EQ(group_of_vt[c.vt], face_group[i]);
    }
}

TEST(Tool, FullRunWritesATrueSizeSewingSheet) {
  Temporary_directory dir;
  const std::string out = dir.file("toy");
  const Tool_run r = run_tool(test::data_path("triceratops.off") + " -o " + out +
                                  " --size 30cm --allowance 1cm --notch-spacing 40 --page letter --up z",
                              dir);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* name : {"patterns.svg", "patterns.pdf", "preview.png", "stages.png", "patterns.obj"})
    EXPECT_TRUE(std::filesystem::exists(out + "/" + name)) << name;
  EXPECT_EQ(read_file(out + "/preview.png").substr(1, 3), "PNG");
  EXPECT_EQ(read_file(out + "/stages.png").substr(1, 3), "PNG");
  EXPECT_EQ(read_file(out + "/patterns.pdf").rfind("%PDF-", 0), 0u);
  const std::string svg = read_file(out + "/patterns.svg");
  EXPECT_NE(svg.find("mm\" height=\""), std::string::npos);

  const auto report = nlohmann::json::parse(read_file(out + "/report.json"));
  const auto& sheet = report["sheet"];
  EXPECT_EQ(sheet["units"], "mm");
  EXPECT_EQ(sheet["allowance"].get<double>(), 10.0);
  EXPECT_EQ(sheet["notch_spacing"].get<double>(), 40.0);
  EXPECT_EQ(sheet["page"], "letter");
  EXPECT_GE(sheet["pdf_pages"].get<int>(), 2);
  EXPECT_TRUE(sheet["pieces_disjoint"].get<bool>());
  EXPECT_TRUE(report["final_flattening"]["checks"]["passed"].get<bool>());
  EXPECT_EQ(report["final_flattening"]["checks"]["flipped_faces"], 0);
  EXPECT_EQ(report["final_flattening"]["checks"]["self_overlapping_pieces"], 0);
  EXPECT_LT(report["final_flattening"]["checks"]["worst_seam_mismatch"].get<double>(), 0.005);
  // Every pass of the final scrap absorption after the first leaves one more scrap alone.
  const auto& finished = report["final_flattening"];
  EXPECT_LE(finished["absorption_rounds"].get<int>(), 4);
  EXPECT_GE(finished["scraps_left_alone"].get<int>() + 1, finished["absorption_rounds"].get<int>());
  // The scraps' unions leave pairs worth dividing anew, and their seams follow.
  EXPECT_GT(finished["reshaped_pairs"].get<int>(), 0);
  EXPECT_EQ(finished["reshapes_given_back"].get<int>(), 0);
  // Teeth and fans are left at the end, most move across, and the seams still agree.
  EXPECT_GT(finished["moved_teeth"].get<int>(), 0);
  EXPECT_LE(finished["moved_teeth"].get<int>(), finished["teeth"].get<int>());
  EXPECT_EQ(finished["teeth_given_back"].get<int>(), 0);
  const auto& necks = report["neck_splitting"];
  // Each cut is made while a piece is tried.
  EXPECT_LE(necks["cuts"].get<int>() + necks["parts_given_to_a_neighbour"].get<int>(), necks["pieces_tried"].get<int>());
  for (const char* key : {"chords_traced", "tests", "seam_length_added"}) EXPECT_TRUE(necks.contains(key)) << key;

  // --size: the input's largest extent becomes 300 mm, and the pieces' areas add up to the
  // model's surface at that scale.
  const Polygon_soup input = read_polygon_soup_file(test::data_path("triceratops.off"));
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (const Point_3& p : input.points)
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], p[i]);
      hi[i] = std::max(hi[i], p[i]);
    }
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  const double scale = sheet["millimetres_per_input_unit"].get<double>();
  EXPECT_NEAR(scale * extent, 300.0, 1e-5);  // its mirror image's points, rounded, are the sewn toy's
  double surface = 0;
  for (const auto& f : input.polygons) {
    const Vector_3 n = CGAL::cross_product(input.points[f[1]] - input.points[f[0]], input.points[f[2]] - input.points[f[0]]);
    surface += std::sqrt(n.squared_length()) / 2;
  }
  double pieces = 0;
  std::size_t fabric = 0;
  for (const auto& piece : sheet["pieces"]) {
    pieces += piece["area_mm2"].get<double>() * piece["copies"].get<double>();
    fabric += piece["copies"].get<std::size_t>();
  }
  EXPECT_NEAR(pieces, surface * scale * scale, 1e-3 * pieces);
  EXPECT_EQ(fabric, sheet["fabric_pieces"].get<std::size_t>());
  EXPECT_EQ(fabric, report["pieces"]["count"].get<std::size_t>());

  // Every piece's shape, and the totals over them, as the evaluator measures them.
  const auto& shape = report["pieces"]["shape"];
  double solidity_min = 1, outline_max = 1, width_min = 1e300;
  std::size_t spiky = 0;
  for (const auto& piece : report["pieces"]["list"]) {
    const double solidity = piece["solidity"].get<double>(), outline = piece["outline_ratio"].get<double>();
    EXPECT_GT(solidity, 0);
    EXPECT_LE(solidity, 1 + 1e-9);
    EXPECT_GE(outline, 1 - 1e-9);
    EXPECT_GT(piece["width_mm"].get<double>(), 0);
    if (!piece["narrowest_neck_mm"].is_null())
      EXPECT_GE(piece["narrowest_neck_mm"].get<double>(), 0);
    solidity_min = std::min(solidity_min, solidity);
    outline_max = std::max(outline_max, outline);
    width_min = std::min(width_min, piece["width_mm"].get<double>());
    spiky += solidity < 0.6;
  }
  EXPECT_DOUBLE_EQ(shape["solidity_min"].get<double>(), solidity_min);
  EXPECT_DOUBLE_EQ(shape["outline_ratio_max"].get<double>(), outline_max);
  EXPECT_DOUBLE_EQ(shape["width_min_mm"].get<double>(), width_min);
  EXPECT_EQ(shape["pieces_solidity_below_0.6"].get<std::size_t>(), spiky);
  EXPECT_GE(shape["solidity_mean"].get<double>(), solidity_min);
  EXPECT_LE(shape["outline_ratio_mean"].get<double>(), outline_max);
  EXPECT_EQ(report["seam_removal"]["strategy"], "compact");
  EXPECT_EQ(report["local_seams"]["split_method"], "straight");
}

// The shape options reach the stages: without a shape budget or floor and with the paper's
// isoline splits, removal refuses nothing for its shape; with --final-teeth false, no teeth
// are looked for at the end.
TEST(Tool, ShapeOptionsReachTheStages) {
  Temporary_directory dir;
  const std::string out = dir.file("toy");
  const Tool_run r = run_tool(test::data_path("elephant.off") + " -o " + out +
                                  " --size 30cm --split isoline --darts 0 --shape-budget inf --min-solidity 0"
                                  " --max-outline-ratio inf --strategy smallest --reshape-rounds 0"
                                  " --final-teeth false -q",
                              dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto report = nlohmann::json::parse(read_file(out + "/report.json"));
  EXPECT_EQ(report["local_seams"]["split_method"], "isoline");
  EXPECT_EQ(report["local_seams"]["darts"], 0);
  EXPECT_EQ(report["local_seams"]["straight_splits"], 0);
  EXPECT_EQ(report["seam_removal"]["strategy"], "smallest");
  EXPECT_EQ(report["seam_removal"]["refused_for_shape"], 0);
  EXPECT_EQ(report["seam_removal"]["reshaped_pairs"], 0);
  EXPECT_EQ(report["final_flattening"]["reshaped_pairs"], 0);
  EXPECT_EQ(report["final_flattening"]["reshapes_given_back"], 0);
  EXPECT_EQ(report["final_flattening"]["teeth"], 0);
  EXPECT_EQ(report["final_flattening"]["moved_teeth"], 0);
  EXPECT_TRUE(report["final_flattening"]["checks"]["passed"].get<bool>());
}

// --merge-reweight: the tests of the merges re-weighted towards the faces beyond h pass more
// merges, so seam removal ends with fewer pieces; every guarantee holds as without.
TEST(Tool, MergeReweightMergesMoreWithTheSameChecks) {
  Temporary_directory dir;
  nlohmann::json reports[2];
  for (int k = 0; k < 2; ++k) {
    const std::string out = dir.file(k == 0 ? "plain" : "reweighted");
    const Tool_run r = run_tool(test::data_path("fish_low_resolution.obj") + " -o " + out + " --size 30cm -q --symmetry off" +
                                    (k == 0 ? "" : " --merge-reweight 2"),
                                dir);
    ASSERT_EQ(r.status, 0) << r.err;
    reports[k] = nlohmann::json::parse(read_file(out + "/report.json"));
    EXPECT_TRUE(reports[k]["final_flattening"]["checks"]["passed"].get<bool>());
    EXPECT_LE(reports[k]["final_flattening"]["checks"]["worst_delta"].get<double>(), 0.05);
  }
  EXPECT_EQ(reports[0]["seam_removal"]["arap_reweight_rounds"], 0);
  EXPECT_EQ(reports[1]["seam_removal"]["arap_reweight_rounds"], 2);
  // The local seams test plainly either way: the same patches go into removal.
  EXPECT_EQ(reports[1]["seam_removal"]["pieces_before"], reports[0]["seam_removal"]["pieces_before"]);
  // Measured: 17 pieces after removal without, 13 with (22 and 18 at the end).
  EXPECT_LT(reports[1]["seam_removal"]["pieces_after"].get<int>(), reports[0]["seam_removal"]["pieces_after"].get<int>());
  EXPECT_LT(reports[1]["pieces"]["count"].get<int>(), reports[0]["pieces"]["count"].get<int>());
}

TEST(Tool, SmoothSeamCurvesRefineTheMeshAndTheOutputsFollow) {
  Temporary_directory dir;
  const std::string out = dir.file("tri");
  const Tool_run r =
      // smooth: the default; the input's own mesh (a symmetric layout rebuilds one half)
      run_tool(test::data_path("triceratops.off") + " -o " + out + " --size 30cm -q --symmetry off", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto report = nlohmann::json::parse(read_file(out + "/report.json"));
  const auto& curves = report["seam_curves"];
  const std::size_t added_vertices = curves["added_vertices"], added_faces = curves["added_faces"];
  EXPECT_GT(curves["smoothed"].get<std::size_t>(), 0u);
  EXPECT_GT(added_vertices, 0u);
  // Darts drawn straight (and the points and faces they added counted with the curves'); a
  // dart is given back only after it was drawn straight.
  EXPECT_GT(curves["darts"].get<std::size_t>(), 0u);
  EXPECT_GT(curves["straight_darts"].get<std::size_t>(), 0u);
  EXPECT_LE(curves["darts_given_back"].get<std::size_t>(), curves["straight_darts"].get<std::size_t>());
  EXPECT_TRUE(report["final_flattening"]["checks"]["passed"].get<bool>());
  EXPECT_LE(report["pieces"]["worst_delta"].get<double>(), 0.05);
  // Every scrap left (under 10 faces or 0.5 % of the surface) is listed once, with what
  // stopped the union nearest to taking it: over h, or within h and refused for another reason.
  const auto& scraps = report["final_flattening"]["scraps_left"];
  ASSERT_TRUE(scraps.is_array());
  std::set<std::size_t> listed;
  for (const auto& s : scraps) {
    const std::size_t piece = s["piece"];
    EXPECT_TRUE(listed.insert(piece).second) << piece;
    const std::string obstacle = s["obstacle"];
    const std::set<std::string> known{"area change", "self-overlap", "flipped faces", "tester's rule",
                                      "shape",       "seam lengths", "no union"};
    EXPECT_TRUE(known.count(obstacle)) << obstacle;
    if (!s["nearest_union_delta"].is_null()) {
      const double delta = s["nearest_union_delta"];
      if (obstacle == "area change") EXPECT_GT(delta, 0.05);
      else EXPECT_LE(delta, 0.05) << obstacle;
    }
    if (!s["neighbour"].is_null()) EXPECT_NE(s["neighbour"].get<std::size_t>(), piece);
  }
  double total_area = 0;
  for (const auto& p : report["pieces"]["list"]) total_area += p["area"].get<double>();
  for (const auto& p : report["pieces"]["list"])  // at 30 cm today: the horn tips and toes
    if (p["faces"].get<std::size_t>() < 10 || p["area"].get<double>() < 0.005 * total_area)
      EXPECT_TRUE(listed.count(p["piece"].get<std::size_t>())) << p["piece"];
  // patterns.obj: the input's vertices first, in input order, then the ones the curves added.
  const Polygon_soup input = read_polygon_soup_file(test::data_path("triceratops.off"));
  std::istringstream lines(read_file(out + "/patterns.obj"));
  std::vector<Point_3> v;
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("v ", 0) == 0) {
      std::istringstream words(line.substr(2));
      double x, y, z;
      words >> x >> y >> z;
      v.emplace_back(x, y, z);
    }
  ASSERT_EQ(v.size(), input.points.size() + added_vertices);
  for (std::size_t i = 0; i < input.points.size(); ++i) EXPECT_EQ(v[i], input.points[i]) << i;
  // segmentation.ply: the refined mesh, every face naming the input face it lies in.
  Surface_mesh segmentation;
  std::ifstream ply(out + "/segmentation.ply");
  ASSERT_TRUE(CGAL::IO::read_PLY(ply, segmentation));
  EXPECT_EQ(segmentation.number_of_faces(), input.polygons.size() + added_faces);
  auto [input_face, found] = segmentation.property_map<Face_index, int>("f:input_face");
  ASSERT_TRUE(found);
  for (Face_index f : segmentation.faces()) {
    EXPECT_GE(input_face[f], 0);
    EXPECT_LT(input_face[f], static_cast<int>(input.polygons.size()));
  }
  // --seam-curves edges keeps every seam on the edges: the input mesh as it is (a small mesh:
  // this test runs under the sanitizers too).
  const std::string fish = test::data_path("fish_low_resolution.obj");
  const Tool_run edges = run_tool(fish + " -o " + dir.file("edges") + " --seam-curves edges -q --symmetry off", dir);
  ASSERT_EQ(edges.status, 0) << edges.err;
  EXPECT_FALSE(nlohmann::json::parse(read_file(dir.file("edges") + "/report.json")).contains("seam_curves"));
  Surface_mesh on_edges;
  std::ifstream edges_ply(dir.file("edges") + "/segmentation.ply");
  ASSERT_TRUE(CGAL::IO::read_PLY(edges_ply, on_edges));
  EXPECT_EQ(on_edges.number_of_faces(), read_polygon_soup_file(fish).polygons.size());
}

TEST(Tool, RejectsLengthsWithoutAUnitItKnows) {
  Temporary_directory dir;
  const std::string tri = test::data_path("triceratops.off");
  for (const std::string& bad : {"--size 30furlongs", "--size -3cm", "--allowance 0", "--notch-spacing x",
                                 "--page a3", "--up w"}) {
    const Tool_run r = run_tool(tri + " " + bad + " -o " + dir.file("out"), dir);
    EXPECT_EQ(r.status, 2) << bad << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << bad << ": " << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("out")));
}

// An icosahedron (edge 2) in OFF, its coordinates times `scale`, optionally with a fin: a
// triangle on one of its edges, which makes that edge non-manifold.
std::string icosahedron_off(double scale, bool fin) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  const double v[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                           {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  const int f[20][3] = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                        {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                        {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  std::ostringstream off;
  off.precision(17);
  off << "OFF\n" << 12 + fin << ' ' << 20 + fin << " 0\n";
  for (const auto& p : v) off << p[0] * scale << ' ' << p[1] * scale << ' ' << p[2] * scale << '\n';
  if (fin) off << 0 << ' ' << 5 * scale << ' ' << 5 * scale << '\n';
  for (const auto& q : f) off << "3 " << q[0] << ' ' << q[1] << ' ' << q[2] << '\n';
  if (fin) off << "3 0 11 12\n";
  return off.str();
}

TEST(Tool, NonManifoldFinIsSplitOffAndItsBorderStays) {
  // Regression: a border edge among the seams crashed seam removal.
  Temporary_directory dir;
  const Tool_run r = run_tool(dir.write("fin.off", icosahedron_off(50, true)) + " -o " + dir.file("out"), dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto report = nlohmann::json::parse(read_file(dir.file("out") + "/report.json"));
  EXPECT_TRUE(report["final_flattening"]["checks"]["passed"].get<bool>());
  EXPECT_GE(report["pieces"]["count"].get<int>(), 2);  // the fin is a piece of its own
}

TEST(Tool, HugeAndTinyFileUnitsAreDrawnAtAToySizeAndSaySo) {
  Temporary_directory dir;
  std::vector<nlohmann::json> reports;
  for (const double scale : {1e6, 1e-6}) {
    const std::string out = dir.file("out" + std::to_string(reports.size()));
    const Tool_run r = run_tool(dir.write("ico.off", icosahedron_off(scale, false)) + " -o " + out, dir);
    ASSERT_EQ(r.status, 0) << scale << ": " << r.err;
    reports.push_back(nlohmann::json::parse(read_file(out + "/report.json")));
    const auto& sheet = reports.back()["sheet"];
    EXPECT_NE(sheet["note"].get<std::string>().find("use --size"), std::string::npos);
    EXPECT_NEAR(sheet["millimetres_per_input_unit"].get<double>() * 2 * (1 + std::sqrt(5.0)) / 2 * scale, 300, 1e-6);
  }
  // The same pieces either way.
  EXPECT_EQ(reports[0]["pieces"]["count"], reports[1]["pieces"]["count"]);
  for (std::size_t k = 0; k < reports[0]["pieces"]["list"].size(); ++k)
    EXPECT_EQ(reports[0]["pieces"]["list"][k]["faces"], reports[1]["pieces"]["list"][k]["faces"]);
  // A size that would need a pallet of paper is refused before anything is written.
  const Tool_run r = run_tool(dir.file("ico.off") + " --size 5000cm -o " + dir.file("huge"), dir);
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("smaller --size"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir.file("huge")));
}

TEST(Tool, AwkwardSmallMeshesGetSewablePieces) {
  Temporary_directory dir;
  const std::string tetra = "OFF\n4 4 0\n0 0 0\n100 0 0\n0 100 0\n0 0 100\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const std::string quad_cube =
      "OFF\n8 6 0\n0 0 0\n90 0 0\n90 90 0\n0 90 0\n0 0 90\n90 0 90\n90 90 90\n0 90 90\n"
      "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n";
  const std::string open_square = "OFF\n4 2 0\n0 0 0\n100 0 0\n100 100 0\n0 100 0\n3 0 1 2\n3 0 2 3\n";
  // Two icosahedra, the second with every third face turned the wrong way.
  std::string two = icosahedron_off(40, false);
  {
    std::istringstream in(two);
    std::string line;
    std::vector<std::string> vertices, faces;
    std::getline(in, line);
    std::getline(in, line);
    for (int i = 0; i < 12 && std::getline(in, line); ++i) vertices.push_back(line);
    while (std::getline(in, line)) faces.push_back(line);
    std::ostringstream out;
    out << "OFF\n24 40 0\n";
    for (const auto& v : vertices) out << v << '\n';
    for (const auto& v : vertices) {
      std::istringstream w(v);
      double x, y, z;
      w >> x >> y >> z;
      out << x + 300 << ' ' << y << ' ' << z << '\n';
    }
    for (const auto& f : faces) out << f << '\n';
    for (std::size_t k = 0; k < faces.size(); ++k) {
      std::istringstream w(faces[k]);
      int n, a, b, c;
      w >> n >> a >> b >> c;
      if (k % 3 == 0) std::swap(b, c);
      out << "3 " << a + 12 << ' ' << b + 12 << ' ' << c + 12 << '\n';
    }
    two = out.str();
  }
  // Found by the pipeline fuzzer (fuzz/regressions/pipeline/): a soup that repairs into a
  // handle whose boundary runs along a slit, which the disc cutter once split in two ...
  const std::string slit_handle =
      "OFF\n24 48 0\n"
      "2.8125 0 0\n2 0 0.8125\n1.1875 0 0\n2 0 -0.8125\n1.375 2.4375 0\n1 1.75 0.8125\n"
      "0.625 1.0625 0\n1 1.75 -0.8125\n-1.375 2.4375 0\n-1 1.75 0.8125\n-0.625 1.0625 0\n"
      "-1 1.375 -0.8125\n-2.8125 0 0\n-2 0 0.8125\n-1.1875 0 0\n-2 0 -0.8125\n-1.375 -2.4375 0\n"
      "-1 -1.75 0.8125\n-0.625 -1.0625 0\n-1 -1.75 -0.8125\n1.375 -2.4375 0\n1 -1.75 0.8125\n"
      "0.625 -1.0625 0\n1 -1.75 -0.8125\n3 0 4 5\n3 0 5 1\n3 1 5 6\n3 1 6 2\n3 2 6 7\n3 2 7 3\n"
      "3 3 7 4\n3 3 4 0\n3 4 8 9\n3 4 9 5\n3 5 9 10\n3 5 10 6\n3 6 10 11\n3 6 1 0\n3 0 0 0\n"
      "3 0 0 4\n3 8 12 13\n3 8 13 9\n3 9 13 14\n3 9 14 10\n3 10 14 15\n3 10 15 11\n3 11 15 12\n"
      "3 11 12 8\n3 12 16 17\n3 12 17 13\n3 13 17 18\n3 13 18 14\n3 14 18 19\n3 14 19 15\n"
      "3 15 19 16\n3 15 16 12\n3 16 20 21\n3 16 21 17\n3 17 21 22\n3 17 22 18\n3 18 22 23\n"
      "3 18 23 19\n3 19 23 20\n3 19 20 16\n3 20 0 1\n3 20 1 21\n3 21 1 2\n3 21 2 22\n3 22 2 3\n"
      "3 22 3 23\n3 23 3 0\n3 23 0 20\n";
  // ... and loose slivers beside larger triangles, whose conformal-factor system the mass
  // shift did not make definite.
  const std::string slivers =
      "OFF\n24 22 0\n"
      "2.8125 0 0\n2 0 0.8125\n1.1875 -7.25 -2.25\n-2.25 0 -0.75\n0 1 -1.75\n-0.8125 1.5625 -8\n"
      "-7.75 -7.6875 -8\n-7.6875 -7.9375 -7.9375\n-7.6875 -7.625 -7.9375\n-7.625 -7.875 -7.875\n"
      "-7.625 -7.5625 -7.875\n0.75 0.4375 -0.75\n0.75 0.0625 1.5625\n1.5625 1.5625 1.5625\n"
      "1.5625 1.5625 1.5625\n1.5625 1.5625 1.5625\n1.5625 1.5625 1.5625\n1.5625 1.5625 0.75\n"
      "0.75 0 0\n-2 0 -0.8125\n-1.375 -2.4375 0\n-1 -1.75 0.8125\n-0.625 -1.0625 0\n"
      "-1 -1.75 -0.8125\n3 6 17 8\n3 0 4 21\n3 18 15 8\n3 0 4 19\n3 9 0 4\n3 5 0 5\n3 1 1 5\n"
      "3 6 1 6\n3 2 2 6\n3 7 2 7\n3 3 3 7\n3 4 3 4\n3 0 4 8\n3 9 4 9\n3 5 5 9\n3 10 5 10\n"
      "3 6 8 10\n3 11 6 11\n3 7 7 11\n3 8 7 21\n3 6 6 6\n3 6 6 6\n";
  // ... and one where only single triangles fail the final flattening's test (which then
  // returned its pieces emptied). A triangle cannot change its side lengths, so one seam stays
  // a little over the 0.5 % the checks allow: the pieces must be whole, unflipped and apart.
  const std::string failing_triangles =
      "OFF\n24 48 0\n"
      "2.8125 0 0\n2 0 0.8125\n-7.0625 0 0\n-7.9375 -8 -8\n-8 -8 -8\n-8 -7.8125 0.8125\n"
      "0.625 1.0625 0\n2.9375 -1.875 -6.75\n-6.8125 -6.75 -7\n-6.75 -8 -7.9375\n"
      "-7.9375 -7.875 -6.6875\n-7.9375 -6.6875 -6.75\n-6.6875 -7.3125 -7.625\n"
      "-7.3125 -7.5625 -7.5625\n-7.3125 -7.5 -7.5625\n-7.5 -7.75 -7.5\n-7.25 -7.1875 -7.25\n"
      "-7.1875 -7.4375 -7.4375\n-7.1875 -7.125 -7.4375\n-7.125 -7.375 -7.375\n"
      "-7.125 -7.0625 -7.375\n-7.0625 -7.3125 -7.3125\n0.625 -8 -8\n-8 -7.5 -5.25\n3 16 17 12\n"
      "3 17 13 13\n3 17 18 13\n3 18 14 14\n3 18 19 14\n3 19 15 22\n3 23 18 23\n3 19 19 23\n"
      "3 20 19 20\n3 16 20 0\n3 1 20 1\n3 21 21 1\n3 2 21 11\n3 6 11 7\n3 7 1 8\n3 7 8 4\n"
      "3 8 12 13\n3 8 13 9\n3 9 13 14\n3 9 14 10\n3 10 14 15\n3 10 15 11\n3 11 15 12\n3 3 12 8\n"
      "3 12 16 17\n3 12 17 13\n3 13 22 21\n3 2 21 1\n3 1 21 20\n3 14 19 15\n3 15 19 16\n"
      "3 15 16 12\n3 16 20 21\n3 16 21 17\n3 17 21 22\n3 17 22 18\n3 18 22 23\n3 18 23 19\n"
      "3 19 23 20\n3 19 20 16\n3 20 0 1\n3 20 1 0\n3 0 0 22\n3 21 2 22\n3 22 2 3\n3 22 3 23\n"
      "3 23 3 0\n3 23 0 20\n";
  struct Case {
    std::string name, contents;
    int min_pieces;
    bool sides_agree = true;
  };
  for (const Case& c : std::vector<Case>{{"slit_handle.off", slit_handle, 1},
                                         {"failing_triangles.off", failing_triangles, 1, false},
                                         {"slivers.off", slivers, 7},
                                         {"tetrahedron.off", tetra, 1},
                                         {"quad_cube.off", quad_cube, 1},
                                         {"open_square.off", open_square, 1},
                                         {"two_icosahedra.off", two, 2}}) {
    const std::string out = dir.file(c.name + ".out");
    const Tool_run r = run_tool(dir.write(c.name, c.contents) + " -o " + out, dir);
    ASSERT_EQ(r.status, 0) << c.name << ": " << r.err;
    const auto report = nlohmann::json::parse(read_file(out + "/report.json"));
    EXPECT_GE(report["pieces"]["count"].get<int>(), c.min_pieces) << c.name;
    const auto& checks = report["final_flattening"]["checks"];
    EXPECT_TRUE(checks["passed"].get<bool>() || !c.sides_agree) << c.name;
    // A pattern that fails its checks says so on stderr, one that passes stays quiet.
    EXPECT_EQ(r.err.find("warning: the pattern fails its checks") != std::string::npos,
              !checks["passed"].get<bool>())
        << c.name << ": " << r.err;
    EXPECT_EQ(checks["flipped_faces"].get<int>(), 0) << c.name;
    EXPECT_EQ(checks["self_overlapping_pieces"].get<int>(), 0) << c.name;
    EXPECT_LT(checks["worst_seam_mismatch"].get<double>(), 0.02) << c.name;
    // Every face written is in one piece (a symmetric toy's mesh is rebuilt from one half).
    std::size_t faces = 0, written = 0;
    for (const auto& piece : report["pieces"]["list"]) faces += piece["faces"].get<std::size_t>();
    std::istringstream obj(read_file(out + "/patterns.obj"));
    for (std::string line; std::getline(obj, line);) written += line.rfind("f ", 0) == 0;
    EXPECT_EQ(faces, written) << c.name;
    if (!report["symmetry"]["layout_made_symmetric"].get<bool>())
      EXPECT_EQ(faces, report["preparation"]["faces"].get<std::size_t>()) << c.name;
    EXPECT_TRUE(report["sheet"]["pieces_disjoint"].get<bool>()) << c.name;
    EXPECT_GE(report["sheet"]["pdf_pages"].get<int>(), 2) << c.name;
  }
}

TEST(Tool, RefusesUpFrontWhatDoesNotFitInMemory) {
  Temporary_directory dir;
  const std::string tri = test::data_path("triceratops.off");
  const Tool_run r = run_tool(tri + " --memory-limit 50 -o " + dir.file("out"), dir);
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("5660 faces need about 75 MB, but only 50 MB are available"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("out")));
}

TEST(Tool, AnInterruptedRunLeavesTheOutputAsItWasAndTheNextCleansUp) {
  Temporary_directory dir;
  const std::string out = dir.file("out");
  std::filesystem::create_directories(out);
  dir.write("out/report.json", "{\"earlier\": true}\n");
  // Start a long run, stop it hard while it works, and look.
  const std::string command = std::string(PLUSHSEG_TOOL_PATH) + " " + test::data_path("armadillo.off") + " -q -o " +
                              out + " > /dev/null 2>&1 & pid=$!; sleep 1; kill -KILL $pid; wait $pid";
  EXPECT_NE(std::system(command.c_str()), 0);
  EXPECT_EQ(read_file(out + "/report.json"), "{\"earlier\": true}\n");
  std::size_t entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(out)) entries += e.is_regular_file();
  EXPECT_EQ(entries, 1u);
  // The next run into the same place removes what the killed one staged.
  ASSERT_EQ(run_tool(dir.write("tet.off", "OFF\n4 4 0\n0 0 0\n100 0 0\n0 100 0\n0 0 100\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n") +
                         " -o " + out,
                     dir)
                .status,
            0);
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find(".partial-"), std::string::npos) << e.path();
}

TEST(Tool, TargetFacesSegmentsACopyAndCutsTheOriginal) {
  Temporary_directory dir;
  const std::string out = dir.file("tri");
  const Tool_run r = run_tool(test::data_path("triceratops.off") + " -o " + out + " --target-faces 2000", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto report = nlohmann::json::parse(read_file(out + "/report.json"));
  const auto& simplification = report["simplification"];
  EXPECT_EQ(simplification["target_faces"], 2000);
  EXPECT_LE(simplification["faces"].get<std::size_t>(), 2002u);
  EXPECT_GE(simplification["pieces_found"].get<std::size_t>(), 1u);
  EXPECT_TRUE(report["final_flattening"]["checks"]["passed"].get<bool>());
  EXPECT_LE(report["pieces"]["worst_delta"].get<double>(), 0.05);
  // The pieces are the original's: every one of its faces (cut along the seam curves) is in the
  // segmentation and the patterns.
  std::size_t faces = 0;  // the pieces' (on the symmetric mesh, one half and its image)
  for (const auto& piece : report["pieces"]["list"]) faces += piece["faces"].get<std::size_t>();
  EXPECT_TRUE(report["symmetry"]["layout_made_symmetric"].get<bool>());
  Surface_mesh segmentation;
  std::ifstream ply(out + "/segmentation.ply", std::ios::binary);
  ASSERT_TRUE(CGAL::IO::read_PLY(ply, segmentation));
  EXPECT_EQ(segmentation.number_of_faces(), faces);
  std::size_t pattern_faces = 0;
  std::istringstream lines(read_file(out + "/patterns.obj"));
  for (std::string line; std::getline(lines, line);) pattern_faces += line.rfind("f ", 0) == 0;
  EXPECT_EQ(pattern_faces, faces);

  // Every stage to stop after works on a copy too; a mesh already small enough is not simplified.
  for (const char* stage : {"seams", "local"}) {
    const Tool_run s = run_tool(test::data_path("triceratops.off") + " -o " + dir.file(stage) +
                                    " --target-faces 2000 --stop-after " + stage, dir);
    ASSERT_EQ(s.status, 0) << stage << ": " << s.err;
    const auto j = nlohmann::json::parse(read_file(dir.file(stage) + "/report.json"));
    EXPECT_GE(j["simplification"]["pieces_on_original"].get<std::size_t>(), 1u) << stage;
  }
  const Tool_run whole = run_tool(test::data_path("triceratops.off") + " -o " + dir.file("whole") +
                                      " --stop-after seams --target-faces 10000", dir);
  ASSERT_EQ(whole.status, 0) << whole.err;
  EXPECT_FALSE(nlohmann::json::parse(read_file(dir.file("whole") + "/report.json")).contains("simplification"));
}

TEST(Tool, RotatedScaledMovedAndRenumberedInputGivesTheSamePieces) {
  Temporary_directory dir;
  Polygon_soup soup = read_polygon_soup_file(test::data_path("triceratops.off"));
  Polygon_soup moved = soup;
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  std::vector<std::size_t> permutation(soup.points.size());
  for (std::size_t i = 0; i < permutation.size(); ++i) permutation[i] = (i * 7919) % permutation.size();
  for (std::size_t i = 0; i < soup.points.size(); ++i) {
    const Point_3& p = soup.points[i];
    const Eigen::Vector3d q = 25.0 * (rotation * Eigen::Vector3d(p.x(), p.y(), p.z())) + Eigen::Vector3d(300, -40, 7);
    moved.points[permutation[i]] = Point_3(q.x(), q.y(), q.z());
  }
  for (auto& polygon : moved.polygons)
    for (std::size_t& v : polygon) v = permutation[v];
  std::reverse(moved.polygons.begin(), moved.polygons.end());
  const std::string original = dir.write("original.off", test::off_text(soup));
  const std::string changed = dir.write("changed.off", test::off_text(moved));
  ASSERT_EQ(run_tool(original + " -o " + dir.file("a") + " --size 30cm", dir).status, 0);
  ASSERT_EQ(run_tool(changed + " -o " + dir.file("b") + " --size 30cm", dir).status, 0);
  const auto a = nlohmann::json::parse(read_file(dir.file("a") + "/report.json"));
  const auto b = nlohmann::json::parse(read_file(dir.file("b") + "/report.json"));
  const auto& pa = a["pieces"]["list"];
  const auto& pb = b["pieces"]["list"];
  ASSERT_EQ(pa.size(), pb.size());
  for (std::size_t k = 0; k < pa.size(); ++k) {
    EXPECT_EQ(pa[k]["faces"], pb[k]["faces"]) << k;
    EXPECT_NEAR(pb[k]["area"].get<double>() / pa[k]["area"].get<double>(), 625.0, 625e-6) << k;
    EXPECT_NEAR(pa[k]["delta"].get<double>(), pb[k]["delta"].get<double>(), 1e-6) << k;
  }
  EXPECT_EQ(a["sheet"]["pattern_pieces"], b["sheet"]["pattern_pieces"]);
  EXPECT_EQ(a["sheet"]["fabric_pieces"], b["sheet"]["fabric_pieces"]);
  EXPECT_NEAR(a["final_flattening"]["checks"]["worst_seam_mismatch"].get<double>(),
              b["final_flattening"]["checks"]["worst_seam_mismatch"].get<double>(), 1e-6);
}

// The mirror plane in report.json, in input coordinates: the triceratops' vertices pair up
// across z = 0.01571. The layout is made symmetric: every piece has its mirror image (or is
// its own), each pair drawn once; every check still holds. Elephant, not symmetric, comes out
// as with --symmetry off; off leaves the plane out; an axis is a start.
TEST(Tool, MakesTheLayoutOfASymmetricToySymmetric) {
  Temporary_directory dir;
  const std::string out = dir.file("tri");
  ASSERT_EQ(run_tool(test::data_path("triceratops.off") + " -o " + out + " --size 30cm", dir).status, 0);
  const auto report = nlohmann::json::parse(read_file(out + "/report.json"));
  const auto& s = report["symmetry"];
  EXPECT_EQ(s["mode"], "auto");
  EXPECT_TRUE(s["symmetric"].get<bool>());
  EXPECT_LT(s["residual"].get<double>(), 1e-6);
  EXPECT_GT(std::abs(s["plane"]["normal"][2].get<double>()), 1 - 1e-9);
  EXPECT_NEAR(s["plane"]["point"][2].get<double>(), 0.01571, 1e-5);
  ASSERT_TRUE(s["layout_made_symmetric"].get<bool>());
  EXPECT_GT(s["halves"]["plane_vertices"].get<std::size_t>(), 100u);
  const auto& layout = s["layout"];
  EXPECT_GT(layout["mirrored_area_fraction"].get<double>(), 0.99);
  const std::size_t pieces = report["pieces"]["count"];
  const std::size_t to_draw = layout["pieces_to_draw"];
  EXPECT_EQ(to_draw + layout["mirror_pairs"].get<std::size_t>(), pieces);
  EXPECT_LE(static_cast<double>(to_draw), 0.6 * static_cast<double>(pieces));
  EXPECT_EQ(report["sheet"]["pattern_pieces"].get<std::size_t>(), to_draw);  // a pair drawn once
  EXPECT_LE(report["pieces"]["worst_delta"].get<double>(), 0.05);
  EXPECT_EQ(report["pieces"]["flipped_faces"].get<std::size_t>(), 0u);
  EXPECT_LE(report["sheet"]["worst_seam_mismatch"].get<double>(), 0.005);
  EXPECT_TRUE(report["sheet"]["pieces_disjoint"].get<bool>());

  // Not symmetric: the output of --symmetry off, byte for byte.
  ASSERT_EQ(run_tool(test::data_path("elephant.off") + " -o " + dir.file("e") + " --size 30cm", dir).status, 0);
  ASSERT_EQ(run_tool(test::data_path("elephant.off") + " -o " + dir.file("e_off") + " --size 30cm --symmetry off", dir)
                .status, 0);
  const auto elephant = nlohmann::json::parse(read_file(dir.file("e") + "/report.json"))["symmetry"];
  EXPECT_FALSE(elephant["symmetric"].get<bool>());
  EXPECT_FALSE(elephant["layout_made_symmetric"].get<bool>());
  EXPECT_GT(elephant["residual"].get<double>(), elephant["max_residual"].get<double>());
  for (const char* file : {"patterns.obj", "segmentation.ply", "seams.polylines.txt", "patterns.svg"})
    EXPECT_EQ(read_file(dir.file("e") + "/" + file), read_file(dir.file("e_off") + "/" + file)) << file;

  ASSERT_EQ(run_tool(test::data_path("triceratops.off") + " -o " + dir.file("off") + " --stop-after seams --symmetry off",
                     dir).status, 0);
  EXPECT_EQ(nlohmann::json::parse(read_file(dir.file("off") + "/report.json"))["symmetry"],
            nlohmann::json({{"mode", "off"}}));

  ASSERT_EQ(run_tool(test::data_path("triceratops.off") + " -o " + dir.file("x") + " --stop-after seams --symmetry x",
                     dir).status, 0);
  const auto x = nlohmann::json::parse(read_file(dir.file("x") + "/report.json"))["symmetry"];
  ASSERT_EQ(x["candidates"].size(), 1u);
  EXPECT_NEAR(std::abs(x["candidates"][0]["start_normal"][0].get<double>()), 1.0, 1e-9);
  EXPECT_FALSE(x["layout_made_symmetric"].get<bool>());  // only for the whole pipeline

  EXPECT_EQ(run_tool(test::data_path("triceratops.off") + " -o " + dir.file("w") + " --symmetry w", dir).status, 2);
}

// Seam chains of input vertices and the local seams' pieces get a symmetric layout too: the
// chains with their mirror images, as hard seams.
TEST(Tool, SeamChainsAndLocalSeamsGetASymmetricLayout) {
  Temporary_directory dir;
  for (const std::string extra : {" --seams " + test::data_path("triceratops_seams.txt"), std::string(" --stop-after local")}) {
    const std::string out = dir.file(extra.find("seams") != std::string::npos ? "chains" : "local");
    const Tool_run r = run_tool(test::data_path("triceratops.off") + " -o " + out + " --size 30cm -q" + extra, dir);
    ASSERT_EQ(r.status, 0) << r.err;
    const auto report = nlohmann::json::parse(read_file(out + "/report.json"));
    ASSERT_TRUE(report["symmetry"]["layout_made_symmetric"].get<bool>()) << extra;
    EXPECT_GT(report["symmetry"]["layout"]["mirrored_area_fraction"].get<double>(), 0.99) << extra;
    EXPECT_LE(report["pieces"]["worst_delta"].get<double>(), 0.05);
    EXPECT_EQ(report["pieces"]["flipped_faces"].get<std::size_t>(), 0u);
    if (extra.find("seams") != std::string::npos)
      EXPECT_GT(report["structural_seams"]["chain_seam_edges"].get<std::size_t>(), 0u);
  }
}

// The torus' pieces across its mirror plane that mirror onto themselves are drawn as halves on
// the fold: as many pattern pieces and pieces to cut as drawn whole, on a smaller sheet.
// A piece that can go on the fold stays whole unless --split-folds-for-shape asks for the cut
// for shape: torus' fold piece then becomes a mirror pair, one piece more, as many to draw.
TEST(Tool, FoldPiecesAreCutForShapeOnlyWhenAsked) {
  Temporary_directory dir;
  std::map<bool, nlohmann::json> report;
  for (bool split : {false, true}) {
    const std::string out = dir.file(split ? "split" : "whole");
    ASSERT_EQ(run_tool(test::data_path("torus.obj") + " -o " + out + " --size 30cm -q --split-folds-for-shape " +
                           (split ? "true" : "false"), dir).status, 0);
    report[split] = nlohmann::json::parse(read_file(out + "/report.json"));
  }
  EXPECT_EQ(report[false]["symmetry"]["halves"]["split_for_shape"], 0);
  const std::size_t cut = report[true]["symmetry"]["halves"]["split_for_shape"].get<std::size_t>();
  EXPECT_GE(cut, 1u);
  EXPECT_EQ(report[true]["pieces"]["count"].get<std::size_t>(), report[false]["pieces"]["count"].get<std::size_t>() + cut);
  EXPECT_EQ(report[true]["symmetry"]["layout"]["pieces_to_draw"], report[false]["symmetry"]["layout"]["pieces_to_draw"]);
}

TEST(Tool, SymmetricPiecesGoOnTheFoldUnlessTold) {
  Temporary_directory dir;
  std::map<bool, nlohmann::json> sheet;
  for (bool fold : {true, false}) {
    const std::string out = dir.file(fold ? "fold" : "whole");
    ASSERT_EQ(run_tool(test::data_path("torus.obj") + " -o " + out + " --size 30cm -q --place-on-fold " +
                           (fold ? "true" : "false"), dir).status, 0);
    sheet[fold] = nlohmann::json::parse(read_file(out + "/report.json"))["sheet"];
  }
  std::size_t folded = 0;
  for (const auto& piece : sheet[true]["pieces"]) folded += piece["on_fold"].get<bool>();
  for (const auto& piece : sheet[false]["pieces"]) EXPECT_FALSE(piece["on_fold"].get<bool>());
  EXPECT_GT(folded, 0u);
  EXPECT_EQ(sheet[true]["pattern_pieces"], sheet[false]["pattern_pieces"]);
  EXPECT_EQ(sheet[true]["fabric_pieces"], sheet[false]["fabric_pieces"]);
  EXPECT_LT(sheet[true]["width"].get<double>() * sheet[true]["height"].get<double>(),
            sheet[false]["width"].get<double>() * sheet[false]["height"].get<double>());
  EXPECT_TRUE(sheet[true]["pieces_disjoint"].get<bool>());
}
