// SPDX-License-Identifier: GPL-3.0-or-later
#include "test_meshes.h"

#include <plushseg/candidate_seams.h>
#include <plushseg/developability.h>
#include <plushseg/flattening.h>
#include <plushseg/internal/memoized_tester.h>
#include <plushseg/local_seams.h>
#include <plushseg/patches.h>
#include <plushseg/pipeline.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>

using namespace plushseg;

namespace {

// A mesh with seam maps, all faces one patch.
struct Patch_fixture {
  Surface_mesh mesh;
  Seam_edge_map seams;
  Seam_vertex_map seam_vertices;
  Surface_mesh::Property_map<Edge_index, double> weight;
  explicit Patch_fixture(Surface_mesh m) : mesh(std::move(m)) {
    seams = mesh.add_property_map<Edge_index, bool>("e:seam", false).first;
    seam_vertices = mesh.add_property_map<Vertex_index, bool>("v:seam", false).first;
    weight = mesh.add_property_map<Edge_index, double>("e:weight", 1.0).first;
    for (Edge_index e : mesh.edges())
      weight[e] = std::sqrt(CGAL::squared_distance(mesh.point(mesh.vertex(e, 0)), mesh.point(mesh.vertex(e, 1))));
  }
  std::vector<Face_index> all_faces() const { return {mesh.faces().begin(), mesh.faces().end()}; }
  Patch_view view() const { return Patch_view(mesh, seams, seam_vertices, all_faces()); }
};

// Largest relative difference between 2D and 3D boundary edge lengths.
double boundary_length_error(const Patch_view& view, const std::vector<Eigen::Vector2d>& uv) {
  double worst = 0;
  for (const auto& loop : view.boundary_loops())
    for (Halfedge_index h : loop) {
      const int a = view.wedge_at_source(h), b = view.wedge_at_target(h);
      const double l3 = std::sqrt(CGAL::squared_distance(view.point(a), view.point(b)));
      worst = std::max(worst, std::abs((uv[a] - uv[b]).norm() - l3) / l3);
    }
  return worst;
}

Surface_mesh flat_disc() {
  // Irregular on purpose: the rings are not equally spaced.
  return test::polar_patch(6, 14, [](double s, double t) {
    const double r = 0.3 * s * (1 + 0.2 * s * std::sin(3 * t));
    return Point_3(r * std::cos(t), r * std::sin(t), 0.0);
  });
}

// A cone without its apex: an annulus, developable (vertices on rulings, so every quad of
// the triangulation is planar).
Surface_mesh cone_frustum() {
  return test::polar_patch(6, 20, [](double s, double t) {
    const double r = 0.1 + 0.2 * s;
    return Point_3(r * std::cos(t), r * std::sin(t), r * std::sqrt(3.0));
  }, false, false);
}

Surface_mesh hemisphere(int rings = 10, int sectors = 24) {
  return test::polar_patch(rings, sectors, [](double s, double t) {
    const double a = s * M_PI / 2;
    return Point_3(std::sin(a) * std::cos(t), std::sin(a) * std::sin(t), std::cos(a));
  });
}

}  // namespace

static_assert(is_developability_tester_v<Lpfb_tester>);
static_assert(is_developability_tester_v<Arap_tester>);
static_assert(!is_developability_tester_v<int>);

TEST(PatchView, CountsWedgesLoopsAndEuler) {
  Patch_fixture disc(flat_disc());
  const Patch_view v = disc.view();
  EXPECT_TRUE(v.is_disc());
  EXPECT_EQ(v.number_of_wedges(), disc.mesh.number_of_vertices());
  EXPECT_EQ(v.boundary_loops().size(), 1u);
  EXPECT_EQ(v.boundary_loops()[0].size(), 14u);
  Patch_fixture annulus(cone_frustum());
  EXPECT_EQ(annulus.view().boundary_loops().size(), 2u);
  EXPECT_EQ(annulus.view().euler_characteristic(), 0);
  EXPECT_FALSE(annulus.view().is_disc());
}

namespace {

// A seam map that reads one edge as a seam and not a seam in turn, as a map another thread is
// writing may: what a test run ahead of its turn sees while a cut is applied.
struct Flickering_seam_map {
  using key_type = Edge_index;
  using value_type = bool;
  using reference = bool;
  using category = boost::readable_property_map_tag;
  Edge_index flickering;
  std::shared_ptr<int> reads = std::make_shared<int>(0);
};
bool get(const Flickering_seam_map& map, Edge_index e) { return e == map.flickering && (*map.reads)++ % 2 == 0; }

}  // namespace

// Each edge is read once for both its sides: the view is of one state of the seams, and its
// loops close (two readings that disagreed left a boundary with one side, which never closed).
TEST(PatchView, AnEdgeReadTwiceDifferentlyStillGivesClosedLoops) {
  Patch_fixture disc(flat_disc());
  Edge_index inner;
  for (Edge_index e : disc.mesh.edges())
    if (!disc.mesh.is_border(disc.mesh.vertex(e, 0)) && !disc.mesh.is_border(disc.mesh.vertex(e, 1))) inner = e;
  ASSERT_NE(inner, Edge_index());
  const Flickering_seam_map seams{inner};
  const Patch_view v(disc.mesh, seams, disc.seam_vertices, disc.all_faces());
  EXPECT_GE(*seams.reads, 2);
  // The rim, and the slit along the inner edge where the reading that counted saw a seam.
  const std::size_t loops = v.boundary_loops().size();
  ASSERT_TRUE(loops == 1 || loops == 2) << loops;
  std::size_t halfedges = 0;
  for (const auto& loop : v.boundary_loops()) {
    ASSERT_FALSE(loop.empty());
    EXPECT_EQ(disc.mesh.source(loop.front()), disc.mesh.target(loop.back()));
    halfedges += loop.size();
  }
  EXPECT_EQ(halfedges, 14u + 2 * (loops - 1));
}

TEST(PatchView, ADartOpensAlongItsSlit) {
  Patch_fixture cap(hemisphere());
  // A dart: a path of edges from the rim towards the pole, stopping halfway.
  Vertex_index rim, inner;
  double best_rim = -1, best_inner = 1e9;
  for (Vertex_index v : cap.mesh.vertices()) {
    const Point_3& x = cap.mesh.point(v);
    if (cap.mesh.is_border(v) && x.x() > best_rim) best_rim = x.x(), rim = v;
    const double d = CGAL::squared_distance(x, Point_3(std::sin(0.7), 0, std::cos(0.7)));
    if (d < best_inner) best_inner = d, inner = v;
  }
  const std::vector<Edge_index> dart = shortest_path(cap.mesh, cap.weight, rim, inner);
  ASSERT_GE(dart.size(), 3u);
  for (Edge_index e : dart) set_seam(cap.mesh, cap.seams, cap.seam_vertices, e, true);
  const Patch_view v = cap.view();
  EXPECT_TRUE(v.is_disc());
  // Each dart vertex but the tip has two wedges; the rim vertex of the dart too.
  EXPECT_EQ(v.number_of_wedges(), cap.mesh.number_of_vertices() + dart.size());
  const Developability_result r = Lpfb_tester{}(v, {0.5, Area_measure::absolute});
  ASSERT_FALSE(r.uv.empty()) << r.message;
  // The two sides of the dart separate in the plane: the wedges of a dart vertex differ.
  std::map<Vertex_index, std::vector<int>> wedges_of;
  for (std::size_t w = 0; w < v.number_of_wedges(); ++w) wedges_of[v.vertex(w)].push_back(static_cast<int>(w));
  int opened = 0;
  for (const auto& [vertex, ws] : wedges_of)
    if (ws.size() == 2 && (r.uv[ws[0]] - r.uv[ws[1]]).norm() > 1e-3) ++opened;
  EXPECT_EQ(opened, static_cast<int>(dart.size()));
}

// Counts the tests it runs (ARAP's), to see which a memoized tester answers from memory.
struct Counting_tester {
  static constexpr const char* name = "counting";
  static constexpr double bound_factor = Arap_tester::bound_factor;
  int* calls;
  Developability_result operator()(const Patch_view& v, const Developability_options& o) const {
    ++*calls;
    return Arap_tester{}(v, o);
  }
  Developability_result operator()(const Patch_view& v, const Developability_options& o,
                                   const std::vector<Eigen::Vector2d>& start) const {
    ++*calls;
    return Arap_tester{}(v, o, start);
  }
};

TEST(Developability, AMemoizedTesterAnswersFromMemoryOnlyTheSameQuestion) {
  Patch_fixture cap(hemisphere());
  // The cap cut in two from rim to rim over the pole; the patch is the side of the first face.
  Vertex_index east, west, pole;
  for (Vertex_index v : cap.mesh.vertices()) {
    const Point_3& x = cap.mesh.point(v);
    if (pole == Vertex_index() || x.z() > cap.mesh.point(pole).z()) pole = v;
    if (!cap.mesh.is_border(v)) continue;
    if (east == Vertex_index() || x.x() > cap.mesh.point(east).x()) east = v;
    if (west == Vertex_index() || x.x() < cap.mesh.point(west).x()) west = v;
  }
  std::vector<Edge_index> cut = shortest_path(cap.mesh, cap.weight, east, pole);
  for (Edge_index e : shortest_path(cap.mesh, cap.weight, pole, west)) cut.push_back(e);
  ASSERT_GE(cut.size(), 4u);
  for (Edge_index e : cut) set_seam(cap.mesh, cap.seams, cap.seam_vertices, e, true);
  std::vector<std::size_t> label(cap.mesh.number_of_faces());
  ASSERT_EQ(label_patches(cap.mesh, cap.seams, CGAL::make_property_map(label)), 2u);
  std::vector<Face_index> side, other;
  for (Face_index f : cap.mesh.faces()) (label[f] == label[*cap.mesh.faces().begin()] ? side : other).push_back(f);
  auto view = [&] { return Patch_view(cap.mesh, cap.seams, cap.seam_vertices, side); };

  int calls = 0;
  const Counting_tester counting{&calls};
  const internal::Memoized_tester<Counting_tester> memo(counting);
  const Developability_options test{0.05, Area_measure::absolute};
  const Developability_result first = memo(view(), test);
  const Developability_result again = memo(view(), test);  // a view built anew, the same patch
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(again.passes, first.passes);
  EXPECT_EQ(again.delta, first.delta);
  ASSERT_EQ(again.uv.size(), first.uv.size());
  for (std::size_t w = 0; w < first.uv.size(); ++w) EXPECT_EQ(again.uv[w], first.uv[w]);
  // A copy shares the memory, as the stages pass testers by value.
  const internal::Memoized_tester<Counting_tester> copy = memo;
  copy(view(), test);
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(memo.counts(), std::make_pair(std::size_t(2), std::size_t(1)));

  // Another threshold, or a start, is another question.
  memo(view(), {0.2, Area_measure::absolute});
  EXPECT_EQ(calls, 2);
  ASSERT_FALSE(first.uv.empty());
  memo(view(), test, first.uv);
  memo(view(), test, first.uv);
  EXPECT_EQ(calls, 3);

  // The same faces with a seam of the other patch now meeting the patch's outline: the cut's
  // sides split into two runs there, which the run springs pull apart, so it is asked again.
  const Patch_view before = view();
  Edge_index spoke;
  for (std::size_t k = 1; k + 1 < cut.size() && spoke == Edge_index(); ++k) {
    const Vertex_index v = cap.mesh.vertex(cut[k], 0);
    for (Halfedge_index h : CGAL::halfedges_around_target(cap.mesh.halfedge(v), cap.mesh)) {
      const Edge_index e = cap.mesh.edge(h);
      if (cap.seams[e] || cap.mesh.is_border(e)) continue;
      if (label[cap.mesh.face(h)] != label[other.front()] || label[cap.mesh.face(cap.mesh.opposite(h))] != label[other.front()]) continue;
      spoke = e;
      break;
    }
  }
  ASSERT_NE(spoke, Edge_index());
  set_seam(cap.mesh, cap.seams, cap.seam_vertices, spoke, true);
  const Patch_view after = view();
  ASSERT_EQ(after.number_of_wedges(), before.number_of_wedges());
  ASSERT_EQ(after.boundary_runs().size(), before.boundary_runs().size() + 1);
  memo(after, test);
  EXPECT_EQ(calls, 4);
  // The spoke gone again, the first question again: remembered.
  set_seam(cap.mesh, cap.seams, cap.seam_vertices, spoke, false);
  memo(view(), test);
  EXPECT_EQ(calls, 4);
}

TEST(Flattening, DevelopablePatchesFlattenExactlyAtTrueScale) {
  std::vector<std::pair<std::string, Surface_mesh>> cases;
  cases.emplace_back("flat disc", flat_disc());
  cases.emplace_back("cylinder strip", test::cylinder_strip(0.2, 2.5, 0.5, 20, 8));
  cases.emplace_back("cone frustum", cone_frustum());
  for (auto& [name, mesh] : cases) {
    Patch_fixture p(std::move(mesh));
    // The frustum is an annulus: cut it first.
    std::vector<std::size_t> patch(p.mesh.number_of_faces(), 0);
    const auto cut = cut_patches_to_discs(p.mesh, p.seams, p.seam_vertices, p.weight,
                                          CGAL::make_property_map(patch), 1);
    EXPECT_EQ(cut.patches_cut, name == "cone frustum" ? 1u : 0u) << name;
    const Patch_view v = p.view();
    ASSERT_TRUE(v.is_disc()) << name;
    for (int t = 0; t < 2; ++t) {
      const Developability_result r =
          t == 0 ? Lpfb_tester{}(v, {}) : Arap_tester{}(v, {});
      EXPECT_TRUE(r.passes) << name << " " << r.tester << " " << r.message;
      EXPECT_LT(r.delta, 1e-6) << name << " " << r.tester;
      EXPECT_EQ(r.flipped_faces, 0u);
      ASSERT_EQ(r.uv.size(), v.number_of_wedges());
      EXPECT_LT(boundary_length_error(v, r.uv), 1e-6) << name << " " << r.tester;
    }
  }
}

TEST(Flattening, ArapFillPutsTheFreeWedgesOfAFlatPatchBackAroundTheHeldOnes) {
  Patch_fixture p(flat_disc());
  const Patch_view v = p.view();
  const Patch_geometry g(v);
  // The held wedges (the outer ring) turned and moved; the layout that fits them exactly is
  // the plane turned and moved the same way, and ARAP's energy there is 0.
  const Eigen::Rotation2Dd turn(0.7);
  const Eigen::Vector2d shift(2.0, -1.0);
  std::vector<Eigen::Vector2d> exact(v.number_of_wedges()), uv(v.number_of_wedges());
  std::vector<char> held(v.number_of_wedges(), 0);
  for (const auto& loop : v.boundary_loops())
    for (Halfedge_index h : loop) held[static_cast<std::size_t>(v.wedge_at_target(h))] = 1;
  for (std::size_t k = 0; k < v.number_of_wedges(); ++k) {
    const Point_3& x = v.point(k);
    exact[k] = turn * Eigen::Vector2d(x.x(), x.y()) + shift;
    // The free ones start a tenth of the disc's radius off.
    uv[k] = held[k] ? exact[k] : exact[k] + 0.03 * Eigen::Vector2d(std::sin(7.0 * k), std::cos(5.0 * k));
  }
  ASSERT_GT(std::count(held.begin(), held.end(), 0), 20);
  const std::vector<Eigen::Vector2d> before = uv;
  ASSERT_TRUE(internal::arap_fill(v, g, uv, held, 40));
  double worst = 0;
  for (std::size_t k = 0; k < uv.size(); ++k) {
    if (held[k]) EXPECT_EQ(uv[k], before[k]) << k;  // untouched, to the bit
    worst = std::max(worst, (uv[k] - exact[k]).norm());
  }
  EXPECT_LT(worst, 1e-6);
  // Nothing free: nothing to do.
  std::vector<Eigen::Vector2d> same = exact;
  EXPECT_TRUE(internal::arap_fill(v, g, same, std::vector<char>(v.number_of_wedges(), 1), 5));
  EXPECT_EQ(same, exact);
}

TEST(Flattening, ReweightingLowersTheWorstAreaChangeWhereArapLeftItOnSmallFaces) {
  // A cap whose outer ring is thin: its faces are a tenth of the others' area, cheap for ARAP
  // to distort, and the worst area change lands there.
  Patch_fixture cap(test::polar_patch(8, 24, [](double s, double t) {
    const double a = 0.6 * (s <= 7.0 / 8 ? s : 7.0 / 8 + 0.1 * (s - 7.0 / 8));
    return Point_3(std::sin(a) * std::cos(t), std::sin(a) * std::sin(t), std::cos(a));
  }));
  const Patch_view v = cap.view();
  const Patch_geometry g(v);
  const Flattening start = flatten_lscm(v, g);
  ASSERT_TRUE(start.ok);
  auto worst_change = [&](const std::vector<Eigen::Vector2d>& uv, std::size_t* where = nullptr) {
    double worst = 0;
    for (std::size_t f = 0; f < v.number_of_faces(); ++f) {
      const double c = std::abs(flattened_area(v, uv, f) / g.area[f] - 1);
      if (c > worst && where) *where = f;
      worst = std::max(worst, c);
    }
    return worst;
  };
  Arap_options plain;
  const Flattening a = flatten_arap(v, g, start.uv, plain);
  ASSERT_TRUE(a.ok);
  std::size_t where = 0;
  const double before = worst_change(a.uv, &where);
  const double mean_area = g.total_area / static_cast<double>(v.number_of_faces());
  EXPECT_LT(g.area[where], 0.5 * mean_area);  // the premise: the worst face is a small one
  Arap_options reweighted = plain;
  reweighted.reweight_rounds = 4;
  const Flattening b = flatten_arap(v, g, start.uv, reweighted);
  ASSERT_TRUE(b.ok);
  EXPECT_LT(worst_change(b.uv), 0.8 * before);
  for (std::size_t f = 0; f < v.number_of_faces(); ++f) EXPECT_GT(flattened_area(v, b.uv, f), 0) << f;
  // Iterations the monitor ends are not re-weighted: the layout is plain ARAP's, to the bit.
  const Flattening_monitor at_five = [](const std::vector<Eigen::Vector2d>&, std::size_t it) { return it == 5; };
  EXPECT_EQ(flatten_arap(v, g, start.uv, reweighted, at_five).uv, flatten_arap(v, g, start.uv, plain, at_five).uv);
}

TEST(Flattening, ClosestRotationIsTheRotationPartAtAnyScale) {
  const Eigen::Matrix2d turn = Eigen::Rotation2Dd(0.9).toRotationMatrix();
  const Eigen::Matrix2d stretch = (Eigen::Matrix2d() << 3, 0.5, 0.5, 1).finished();  // symmetric positive
  // Squares that would underflow or overflow as well as ordinary ones.
  for (const double scale : {1.0, 1e-170, 1e170}) {
    const Eigen::Matrix2d r = internal::closest_rotation(scale * turn * stretch);
    EXPECT_LT((r - turn).norm(), 1e-12) << scale;
  }
  EXPECT_EQ(internal::closest_rotation(Eigen::Matrix2d::Zero()), Eigen::Matrix2d::Identity());
  // Never a reflection: for a matrix that mirrors, the rotation nearest it.
  const Eigen::Matrix2d mirrored = turn * (Eigen::Matrix2d() << 3, 0, 0, -1).finished();
  ASSERT_LT(mirrored.determinant(), 0);
  EXPECT_LT((internal::closest_rotation(mirrored) - turn).norm(), 1e-12);
}

TEST(Flattening, RefactorizingInTheOrderFoundBeforeSolvesAsAFreshFactorisationDoes) {
  // Both orderings: under 400 unknowns the natural order, over it AMD.
  for (const int rings : {8, 24}) {
    Patch_fixture cap(test::polar_patch(rings, 3 * rings, [](double s, double t) {
      return Point_3(std::sin(s) * std::cos(t), std::sin(s) * std::sin(t), std::cos(s));
    }));
    const Patch_view v = cap.view();
    Patch_geometry g(v);
    auto system = [&](const Patch_geometry& weights) {  // wedge 0 fixed, as ARAP has it
      std::vector<Eigen::Triplet<double>> reduced;
      for (const auto& e : internal::patch_laplacian_entries(v, weights))
        if (e.row() > 0 && e.col() > 0) reduced.emplace_back(e.row() - 1, e.col() - 1, e.value());
      const int n = static_cast<int>(v.number_of_wedges()) - 1;
      Eigen::SparseMatrix<double> a(n, n);
      a.setFromTriplets(reduced.begin(), reduced.end());
      return a;
    };
    const Eigen::SparseMatrix<double> a = system(g);
    ASSERT_EQ(a.rows() >= 400, rings == 24);
    internal::Spd_solver reused;
    ASSERT_TRUE(reused.compute(a));
    for (std::size_t f = 0; f < v.number_of_faces(); f += 3)  // new values, the same pattern
      for (double& c : g.cotangent[f]) c *= 4;
    const Eigen::SparseMatrix<double> b = system(g);
    ASSERT_TRUE(reused.refactorize(b));
    internal::Spd_solver fresh;
    ASSERT_TRUE(fresh.compute(b));
    Eigen::MatrixXd rhs(b.rows(), 2);
    for (Eigen::Index i = 0; i < b.rows(); ++i) rhs(i, 0) = std::sin(0.3 * i), rhs(i, 1) = std::cos(0.7 * i);
    const Eigen::MatrixXd x = reused.solve(rhs);
    EXPECT_EQ(x, fresh.solve(rhs));  // the same order and values: the same factor, to the bit
    EXPECT_LT((b * x - rhs).norm(), 1e-9 * rhs.norm());
    EXPECT_GT((a * x - rhs).norm(), 1e-3 * rhs.norm());  // and not the old system's answer
  }
}

TEST(Flattening, LpfbKeepsEveryBoundaryEdgeAtItsLengthOnCurvedPatches) {
  // A shallow cap: not developable, but LPFB's boundary keeps its 3D lengths exactly.
  Patch_fixture cap(test::polar_patch(8, 20, [](double s, double t) {
    const double a = s * 0.35;
    return Point_3(std::sin(a) * std::cos(t), std::sin(a) * std::sin(t), std::cos(a));
  }));
  const Patch_view v = cap.view();
  const Developability_result r = Lpfb_tester{}(v, {0.5, Area_measure::absolute});
  ASSERT_FALSE(r.uv.empty()) << r.message;
  EXPECT_LT(boundary_length_error(v, r.uv), 1e-9);
  EXPECT_GT(r.delta, 1e-3);  // but the area changes somewhere
  EXPECT_EQ(r.flipped_faces, 0u);
}

TEST(Developability, AHemisphereFailsAndItsLocalSeamsPass) {
  Patch_fixture cap(hemisphere());
  const Developability_result lpfb = Lpfb_tester{}(cap.view(), {});
  EXPECT_FALSE(lpfb.passes);
  EXPECT_GT(lpfb.delta, 0.05);
  // Boundary 2π, area 2π: at most π of area fits inside the boundary, so the bound rejects it
  // before any solve.
  EXPECT_TRUE(lpfb.rejected_by_bound);
  EXPECT_NEAR(lpfb.delta, 0.5, 0.02);
  EXPECT_FALSE(Arap_tester{}(cap.view(), {}).passes);
  for (int t = 0; t < 2; ++t) {
    Patch_fixture p(hemisphere());
    const Local_seam_result local =
        t == 0 ? generate_local_seams(p.mesh, p.seams, p.seam_vertices, p.weight, Lpfb_tester{})
               : generate_local_seams(p.mesh, p.seams, p.seam_vertices, p.weight, Arap_tester{});
    EXPECT_GE(local.patches.size(), 3u);
    std::size_t faces = 0;
    for (const Flattened_patch& fp : local.patches) {
      EXPECT_LE(fp.delta, 0.05);
      EXPECT_EQ(fp.flipped_faces, 0u);
      faces += fp.faces.size();
    }
    EXPECT_EQ(faces, p.mesh.number_of_faces());
    EXPECT_GT(local.local_seam_edges, 0u);
  }
}

TEST(Developability, ASingleTrianglePasses) {
  Surface_mesh one;
  one.add_face(one.add_vertex(Point_3(0, 0, 0)), one.add_vertex(Point_3(1, 0, 0)),
               one.add_vertex(Point_3(0.2, 0.01, 0.3)));
  Patch_fixture p(std::move(one));
  for (const Developability_result& r : {Lpfb_tester{}(p.view(), {}), Arap_tester{}(p.view(), {})}) {
    EXPECT_TRUE(r.passes) << r.tester << " " << r.message;
    EXPECT_LT(r.delta, 1e-12);
  }
}

TEST(Developability, ExpansionMeasureIgnoresShrinkage) {
  // A cap flattened with LPFB shrinks in the middle and grows nowhere much.
  Patch_fixture cap(test::polar_patch(8, 20, [](double s, double t) {
    const double a = s * 0.6;
    return Point_3(std::sin(a) * std::cos(t), std::sin(a) * std::sin(t), std::cos(a));
  }));
  const Developability_result absolute = Lpfb_tester{}(cap.view(), {1.0, Area_measure::absolute});
  const Developability_result expansion = Lpfb_tester{}(cap.view(), {1.0, Area_measure::expansion});
  ASSERT_FALSE(absolute.uv.empty());
  double shrink = 0, grow = 0;
  for (double d : absolute.face_area_change) {
    shrink = std::max(shrink, -d);
    grow = std::max(grow, d);
  }
  EXPECT_NEAR(absolute.delta, std::max(shrink, grow), 1e-12);
  EXPECT_NEAR(expansion.delta, grow, 1e-12);
  EXPECT_GT(shrink, grow);
}

TEST(Patches, AnnulusAndHandlesGetTheirCut) {
  for (const char* name : {"torus.obj", "knot1.off"}) {
    Prepared_mesh m = load_mesh(test::data_path(name));
    Patch_fixture p(std::move(m.mesh));
    std::vector<std::size_t> patch(p.mesh.number_of_faces(), 0);
    // One closed genus-1 patch: a slit, then the two generators.
    const auto cut = cut_patches_to_discs(p.mesh, p.seams, p.seam_vertices, p.weight,
                                          CGAL::make_property_map(patch), 1);
    EXPECT_EQ(cut.patches_cut, 1u) << name;
    EXPECT_GT(cut.cut_edges, 0u);
    EXPECT_TRUE(p.view().is_disc()) << name;
    EXPECT_EQ(p.view().genus(), 0);
  }
  // Found by fuzzing: a handle whose one boundary is a slit along a single edge. The
  // shortest-path tree runs along one side of the slit; the other side must stay in the
  // cotree (it was dropped with its edge), or no generator is left and nothing is cut.
  for (std::size_t k : {0u, 17u, 101u}) {
    Prepared_mesh m = load_mesh(test::data_path("torus.obj"));
    Patch_fixture p(std::move(m.mesh));
    set_seam(p.mesh, p.seams, p.seam_vertices, *std::next(p.mesh.edges().begin(), static_cast<long>(k)), true);
    ASSERT_EQ(p.view().boundary_loops().size(), 1u);
    ASSERT_EQ(p.view().genus(), 1);
    EXPECT_FALSE(disc_cut(p.view(), p.weight).empty()) << "edge " << k;
    EXPECT_GT(cut_to_disc(p.mesh, p.seams, p.seam_vertices, p.weight, p.all_faces()), 0u);
    EXPECT_TRUE(p.view().is_disc()) << "edge " << k;
  }
  // The genus-3 elephant cut by its structural seams: every patch a disc afterwards.
  Prepared_mesh elephant = load_mesh(test::data_path("elephant.off"));
  generate_structural_seams(elephant);
  Surface_mesh& mesh = elephant.mesh;
  auto seams = mesh.property_map<Edge_index, bool>("e:seam").first;
  auto seam_vertices = mesh.add_property_map<Vertex_index, bool>("v:seam", false).first;
  update_seam_vertices(mesh, seams, seam_vertices);
  auto weight = mesh.property_map<Edge_index, double>("e:weight").first;
  std::vector<std::size_t> patch(mesh.number_of_faces());
  const std::size_t n = label_patches(mesh, seams, CGAL::make_property_map(patch));
  cut_patches_to_discs(mesh, seams, seam_vertices, weight, CGAL::make_property_map(patch), n);
  for (const auto& faces : faces_by_patch(mesh, CGAL::make_property_map(patch), n))
    EXPECT_TRUE(Patch_view(mesh, seams, seam_vertices, faces).is_disc());
}

TEST(Developability, BoundIsSafeForArapOnCapsAndDataPatches) {
  // ARAP may stretch the boundary, so the isoperimetric bound is not strict for it; it rejects
  // only above 2h. On every patch here its δ stays above half the bound.
  std::vector<std::pair<double, double>> bound_and_delta;
  for (double extent : {0.3, 0.5, 0.7, 0.9, 1.2}) {
    Patch_fixture cap(test::polar_patch(8, 20, [&](double s, double t) {
      const double a = s * extent;
      return Point_3(std::sin(a) * std::cos(t), std::sin(a) * std::sin(t), std::cos(a));
    }));
    const Patch_view v = cap.view();
    bound_and_delta.push_back({isoperimetric_bound(v, Patch_geometry(v)), Arap_tester{}(v, {1e9}).delta});
  }
  Prepared_mesh m = load_mesh(test::data_path("stuffedtoy.obj"));
  generate_structural_seams(m);
  auto seams = m.mesh.property_map<Edge_index, bool>("e:seam").first;
  auto seam_vertices = m.mesh.add_property_map<Vertex_index, bool>("v:seam", false).first;
  update_seam_vertices(m.mesh, seams, seam_vertices);
  std::vector<std::size_t> patch(m.mesh.number_of_faces());
  const std::size_t n = label_patches(m.mesh, seams, CGAL::make_property_map(patch));
  for (const auto& faces : faces_by_patch(m.mesh, CGAL::make_property_map(patch), n)) {
    const Patch_view v(m.mesh, seams, seam_vertices, faces);
    if (!v.is_disc()) continue;
    bound_and_delta.push_back({isoperimetric_bound(v, Patch_geometry(v)), Arap_tester{}(v, {1e9}).delta});
  }
  int informative = 0;
  for (const auto& [bound, delta] : bound_and_delta) {
    if (bound < 0.01) continue;
    ++informative;
    EXPECT_GE(delta, bound / Arap_tester::bound_factor) << "bound " << bound;
  }
  EXPECT_GE(informative, 5);
}

namespace {

// Triceratops through local seams with the default options, and its seam maps.
struct Triceratops_local_seams {
  Prepared_mesh mesh = load_mesh(test::data_path("triceratops.off"));
  Structural_seams structural = generate_structural_seams(mesh);
  Local_seam_result result = generate_developable_patches(mesh, structural);
  Seam_edge_map seams = mesh.mesh.property_map<Edge_index, bool>("e:seam").first;
  Seam_vertex_map seam_vertices = mesh.mesh.property_map<Vertex_index, bool>("v:seam").first;
};

}  // namespace

TEST(LocalSeams, EveryPieceOfADataMeshPassesAndIsADisc) {
  const Triceratops_local_seams t;
  const Prepared_mesh& m = t.mesh;
  const Local_seam_result& r = t.result;
  const Seam_edge_map seams = t.seams;
  const Seam_vertex_map seam_vertices = t.seam_vertices;
  std::size_t faces = 0;
  for (const Flattened_patch& p : r.patches) {
    EXPECT_LE(p.delta, 0.05);
    EXPECT_EQ(p.flipped_faces, 0u);
    EXPECT_TRUE(Patch_view(m.mesh, seams, seam_vertices, p.faces).is_disc());
    faces += p.faces.size();
  }
  EXPECT_EQ(faces, m.mesh.number_of_faces());
  EXPECT_GT(r.patches.size(), t.structural.extrema.size());
  // The patches are exactly the components the grown seam set cuts out.
  std::vector<std::size_t> patch(m.mesh.number_of_faces());
  EXPECT_EQ(label_patches(m.mesh, seams, CGAL::make_property_map(patch)), r.patches.size());
  // And the result is the same the second time.
  Prepared_mesh again = load_mesh(test::data_path("triceratops.off"));
  Structural_seams s2 = generate_structural_seams(again);
  const Local_seam_result r2 = generate_developable_patches(again, s2);
  ASSERT_EQ(r2.patches.size(), r.patches.size());
  for (std::size_t k = 0; k < r.patches.size(); ++k) EXPECT_EQ(r2.patches[k].faces, r.patches[k].faces);
}

// Darts tried before a cut: each dart a patch passes with is a cut it is spared, so more darts
// leave fewer patches (triceratops: 86 with three, 77 with six), each still passing and a disc.
TEST(LocalSeams, MoreDartsLeaveFewerPatchesThatStillPass) {
  auto patches_with = [](std::size_t darts) {
    Prepared_mesh m = load_mesh(test::data_path("triceratops.off"));
    Structural_seams structural = generate_structural_seams(m);
    Developable_patch_options options;
    options.local.max_darts = darts;
    const Local_seam_result r = generate_developable_patches(m, structural, options);
    const auto seams = m.mesh.property_map<Edge_index, bool>("e:seam").first;
    const auto seam_vertices = m.mesh.property_map<Vertex_index, bool>("v:seam").first;
    std::size_t faces = 0;
    for (const Flattened_patch& p : r.patches) {
      EXPECT_LE(p.delta, options.local.test.threshold);
      EXPECT_EQ(p.flipped_faces, 0u);
      EXPECT_TRUE(Patch_view(m.mesh, seams, seam_vertices, p.faces).is_disc());
      faces += p.faces.size();
    }
    EXPECT_EQ(faces, m.mesh.number_of_faces());
    if (darts > 0) EXPECT_GT(r.darts, 0u);
    return r.patches.size();
  };
  EXPECT_EQ(Local_seam_options{}.max_darts, 6u);
  const std::size_t none = patches_with(0), three = patches_with(3), six = patches_with(6);
  EXPECT_LT(three, none);
  EXPECT_LT(six, three);
}

namespace {

// The edge between grid points (i, j) and (k, l) of a make_grid mesh with points (i, j, 0).
Edge_index grid_edge(const Surface_mesh& mesh, int i, int j, int k, int l) {
  Vertex_index a, b;
  for (Vertex_index v : mesh.vertices()) {
    if (mesh.point(v) == Point_3(i, j, 0)) a = v;
    if (mesh.point(v) == Point_3(k, l, 0)) b = v;
  }
  const auto [h, found] = CGAL::halfedge(a, b, mesh);
  EXPECT_TRUE(found) << i << "," << j << " - " << k << "," << l;
  return mesh.edge(h);
}

}  // namespace

TEST(LocalSeams, ASnappedZigzagCutIsSmoothedOntoTheStraightRow) {
  Surface_mesh grid;
  CGAL::make_grid(8, 8, grid, [](std::size_t i, std::size_t j) { return Point_3(double(i), double(j), 0); }, true);
  Patch_fixture f(std::move(grid));
  // A cut across the grid from (0, 4) to (8, 4), stepping up to row 5 and back: 14 edges.
  std::vector<Edge_index> zigzag;
  for (int i = 0; i < 6; i += 2) {
    zigzag.push_back(grid_edge(f.mesh, i, 4, i + 1, 4));
    zigzag.push_back(grid_edge(f.mesh, i + 1, 4, i + 1, 5));
    zigzag.push_back(grid_edge(f.mesh, i + 1, 5, i + 2, 5));
    zigzag.push_back(grid_edge(f.mesh, i + 2, 5, i + 2, 4));
  }
  zigzag.push_back(grid_edge(f.mesh, 6, 4, 7, 4));
  zigzag.push_back(grid_edge(f.mesh, 7, 4, 8, 4));
  const std::vector<Edge_index> smooth = internal::smooth_cut(f.view(), zigzag, f.weight, 2);
  // The cheapest path between the same ends is the row itself: 8 unit edges at y = 4.
  ASSERT_EQ(smooth.size(), 8u);
  for (Edge_index e : smooth)
    for (int k = 0; k < 2; ++k) EXPECT_EQ(f.mesh.point(f.mesh.vertex(e, k)).y(), 4.0);
  // With no room (0 rings) it stays as it was.
  EXPECT_EQ(internal::smooth_cut(f.view(), zigzag, f.weight, 0).size(), zigzag.size());
}

// The smaller part's share of the faces once `cut` is cut.
double smaller_share(const Patch_view& view, const std::vector<Edge_index>& cut) {
  const std::size_t n = view.number_of_faces();
  internal::Union_find parts(n);
  for (const auto& e : view.interior_edges())
    if (std::find(cut.begin(), cut.end(), e.edge) == cut.end())
      parts.unite(static_cast<std::size_t>(e.face_a), static_cast<std::size_t>(e.face_b));
  std::size_t first = 0;
  for (std::size_t f = 0; f < n; ++f) first += parts.find(f) == parts.find(0);
  return static_cast<double>(std::min(first, n - first)) / static_cast<double>(n);
}

TEST(LocalSeams, ALargePatchIsCutByAChordThatDividesIt) {
  // A flat disc of 1104 faces, distorted only at one face on its boundary: no isoline splits
  // it usefully, so a chord through that face does.
  Patch_fixture f(test::polar_patch(12, 48, [](double s, double t) {
    return Point_3(s * std::cos(t), s * std::sin(t), 0);
  }));
  const Patch_view view = f.view();
  ASSERT_EQ(view.number_of_faces(), 1104u);
  Developability_result field;
  field.face_area_change.assign(view.number_of_faces(), 0.0);
  for (std::size_t face = 0; face < view.number_of_faces(); ++face)
    if (view.is_boundary(face, 0) || view.is_boundary(face, 1) || view.is_boundary(face, 2)) {
      field.face_area_change[face] = 0.5;
      break;
    }
  Local_seam_options options;
  options.split = Split_method::isoline;  // straight cuts would halve it first
  const auto [cut, kind] = split_patch(view, field, f.weight, options);
  EXPECT_STREQ(kind, "chord");
  EXPECT_GE(smaller_share(view, cut), options.min_part_fraction);
  // The nearest chord leaves the boundary and comes straight back: a sliver, after which the
  // rest, nearly the whole patch, would be tested again.
  options.even_chord_faces = 100000;
  const auto [nearest, nearest_kind] = split_patch(view, field, f.weight, options);
  EXPECT_STREQ(nearest_kind, "chord");
  EXPECT_LT(smaller_share(view, nearest), 0.01);
}

// A straight cut across a flat rectangle's layout: the best-shaped parts are its two halves,
// cut along the grid column in the middle, not a zigzag around it.
TEST(LocalSeams, AStraightCutHalvesAFlatRectangleAlongAColumn) {
  Surface_mesh grid;
  CGAL::make_grid(8, 2, grid, [](std::size_t i, std::size_t j) { return Point_3(double(i), double(j), 0); }, true);
  Patch_fixture f(std::move(grid));
  const Patch_view view = f.view();
  std::vector<Eigen::Vector2d> layout;
  for (std::size_t w = 0; w < view.number_of_wedges(); ++w) layout.emplace_back(view.point(w).x(), view.point(w).y());
  const std::vector<Edge_index> cut = internal::best_shaped_cut(view, layout, Compact_shape{}, 1);
  ASSERT_EQ(cut.size(), 2u);  // the column x = 4, two unit edges
  for (Edge_index e : cut)
    for (int k = 0; k < 2; ++k) EXPECT_EQ(f.mesh.point(f.mesh.vertex(e, k)).x(), 4.0);
  const auto parts = internal::parts_after_cut(view, cut);
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(parts[0].size(), parts[1].size());
  for (const auto& part : parts) {
    std::vector<char> in(view.number_of_faces(), 0);
    for (int g : part) in[g] = 1;
    const Piece_shape shape = internal::part_shape(view, layout, in);
    EXPECT_NEAR(shape.solidity, 1, 1e-12);
    EXPECT_NEAR(shape.outline_ratio, 1, 1e-12);
  }
}

// A cone flattens exactly once it is slit from its apex to its rim: one dart, and no other
// cut. Without darts it must be cut into several pieces.
TEST(LocalSeams, ADartToTheApexLetsAConePass) {
  auto cone = [] {
    return test::polar_patch(6, 24, [](double s, double t) { return Point_3(s * std::cos(t), s * std::sin(t), s); },
                             true, false);
  };
  Patch_fixture with(cone());
  Local_seam_options options;
  const Local_seam_result darted =
      generate_local_seams(with.mesh, with.seams, with.seam_vertices, with.weight, Arap_tester{}, options);
  ASSERT_EQ(darted.patches.size(), 1u);
  EXPECT_EQ(darted.darts, 1u);
  EXPECT_LT(darted.patches.front().delta, 1e-6);
  std::size_t slit = 0;
  for (Edge_index e : with.mesh.edges()) slit += with.seams[e];
  EXPECT_EQ(slit, 6u);  // apex to rim along one ruling
  Patch_fixture without(cone());
  options.max_darts = 0;
  const Local_seam_result cut =
      generate_local_seams(without.mesh, without.seams, without.seam_vertices, without.weight, Arap_tester{}, options);
  EXPECT_GE(cut.patches.size(), 2u);
  EXPECT_EQ(cut.darts, 0u);
}

// Peeling a hemisphere with straight cuts leaves fewer pieces than isolines, and convex ones.
TEST(LocalSeams, StraightCutsPeelAHemisphereIntoFewerConvexPieces) {
  auto shapes = [](Split_method split, std::size_t& count) {
    Patch_fixture p(hemisphere(20, 48));
    Local_seam_options options;
    options.split = split;
    options.max_darts = 0;
    const Local_seam_result local =
        generate_local_seams(p.mesh, p.seams, p.seam_vertices, p.weight, Arap_tester{}, options);
    count = local.patches.size();
    std::vector<Piece_shape> shape;
    std::vector<double> area;
    for (const Flattened_patch& fp : local.patches) {
      EXPECT_LE(fp.delta, 0.05);
      shape.push_back(measure_piece_shape(Patch_view(p.mesh, p.seams, p.seam_vertices, fp.faces), fp.uv));
      area.push_back(fp.area);
    }
    return summarize_piece_shapes(shape, area);
  };
  std::size_t straight_count = 0, isoline_count = 0;
  const Piece_shape_summary straight = shapes(Split_method::straight, straight_count);
  const Piece_shape_summary isoline = shapes(Split_method::isoline, isoline_count);
  EXPECT_LT(straight_count, isoline_count);
  EXPECT_GT(straight.solidity_mean, 0.85);
  EXPECT_GT(straight.solidity_mean, isoline.solidity_mean);
  EXPECT_LT(straight.outline_ratio_mean, 1.1);
}

// A cut that ends on the outline of a piece that already passed splits one of its seam sides
// in two; that piece is tested again, so that on the final seams every piece's layout still
// holds every side near its 3D length (the tester's springs aim at 0.2 %, but a layout that
// passes on δ when its iterations run out is not held to that). Measured on triceratops: at
// most 0.71 % with the second test, 6.3 % without it.
TEST(LocalSeams, EveryPieceKeepsItsSeamSidesAtLengthOnTheFinalSeams) {
  const Triceratops_local_seams t;
  EXPECT_GT(t.result.darts, 0u);
  EXPECT_GT(t.result.straight_splits, 0u);
  double worst = 0;
  for (const Flattened_patch& p : t.result.patches) {
    const Patch_view view(t.mesh.mesh, t.seams, t.seam_vertices, p.faces);
    ASSERT_EQ(view.number_of_wedges(), p.uv.size());
    worst = std::max(worst, worst_run_error(boundary_run_targets(view), p.uv));
  }
  EXPECT_LT(worst, 0.01);
}

namespace {

// A data mesh through seam removal at the default options: where the later stages start.
struct After_removal {
  Prepared_mesh prepared;
  Structural_seams structural;
  std::vector<Flattened_patch> pieces;
};

After_removal through_seam_removal(const char* mesh_file, const Seam_removal_pipeline_options& removal = {},
                                   const Developable_patch_options& options = {}) {
  After_removal r{load_mesh(test::data_path(mesh_file)), {}, {}};
  r.structural = generate_structural_seams(r.prepared);
  Local_seam_result developable = generate_developable_patches(r.prepared, r.structural, options);
  r.pieces = remove_unneeded_seams(r.prepared, r.structural, std::move(developable), options, removal).pieces;
  return r;
}

// Every face in exactly one piece, and every piece a disc.
void expect_partition_into_discs(const Surface_mesh& mesh, const std::vector<Flattened_patch>& pieces) {
  const auto seams = mesh.property_map<Edge_index, bool>("e:seam").first;
  const auto seam_vertices = mesh.property_map<Vertex_index, bool>("v:seam").first;
  std::vector<int> owner(mesh.number_of_faces(), 0);
  for (const Flattened_patch& p : pieces) {
    EXPECT_TRUE(Patch_view(mesh, seams, seam_vertices, p.faces).is_disc());
    for (Face_index f : p.faces) ++owner[f];
  }
  for (int n : owner) EXPECT_EQ(n, 1);
}

}  // namespace

// Tries run ahead on other threads (seam_straightening.h) give the serial moves exactly.
TEST(SeamStraightening, SameForAnyThreadCount) {
  After_removal elephant = through_seam_removal("elephant.off");
  Prepared_mesh& one = elephant.prepared;
  Structural_seams& structural_one = elephant.structural;
  std::vector<Flattened_patch>& pieces_one = elephant.pieces;
  const Developable_patch_options options;
  Prepared_mesh two = one;
  Structural_seams structural_two = structural_one;
  std::vector<Flattened_patch> pieces_two = pieces_one;
  Seam_straightening_options serial, parallel;
  serial.threads = 1;
  parallel.threads = 2;
  const Seam_straightening_result r1 = straighten_piece_seams(one, structural_one, pieces_one, options, serial);
  const Seam_straightening_result r2 = straighten_piece_seams(two, structural_two, pieces_two, options, parallel);
  EXPECT_GT(r1.straightened, 0u);
  EXPECT_EQ(r1.segments, r2.segments);
  EXPECT_EQ(r1.tried, r2.tried);
  EXPECT_EQ(r1.straightened, r2.straightened);
  EXPECT_EQ(r1.tests, r2.tests);
  ASSERT_EQ(pieces_one.size(), pieces_two.size());
  for (std::size_t k = 0; k < pieces_one.size(); ++k) {
    EXPECT_EQ(pieces_one[k].faces, pieces_two[k].faces);
    EXPECT_EQ(pieces_one[k].uv, pieces_two[k].uv);
  }
  const auto seams_one = one.mesh.property_map<Edge_index, bool>("e:seam").first;
  const auto seams_two = two.mesh.property_map<Edge_index, bool>("e:seam").first;
  std::size_t differ = 0;
  for (Edge_index e : one.mesh.edges()) differ += seams_one[e] != seams_two[e];
  EXPECT_EQ(differ, 0u);
}

// The elephant's pieces after removal and straightening, cut at their necks and finished:
// more compact pieces, still a partition of discs that pass h with seams whose sides agree.
TEST(PieceSplitting, TheElephantsPiecesGetCompactAndStayValid) {
  // Local seams, seam removal and neck splitting as they were (three darts a patch, no merges
  // with darts, neck gain 0.005): on these pieces the final flattening below meets the scraps
  // it must leave alone, which it is checked on.
  Seam_removal_pipeline_options removal;
  removal.removal.merge_darts = 0;
  Developable_patch_options three_darts;
  three_darts.local.max_darts = 3;
  After_removal elephant = through_seam_removal("elephant.off", removal, three_darts);
  Prepared_mesh& prepared = elephant.prepared;
  Structural_seams& structural = elephant.structural;
  std::vector<Flattened_patch>& pieces = elephant.pieces;
  const Developable_patch_options options;
  straighten_piece_seams(prepared, structural, pieces, options);
  Surface_mesh& mesh = prepared.mesh;
  const auto seams = mesh.property_map<Edge_index, bool>("e:seam").first;
  const auto seam_vertices = mesh.property_map<Vertex_index, bool>("v:seam").first;
  const auto hard = mesh.property_map<Edge_index, bool>("e:hard_seam").first;
  std::vector<Edge_index> hard_edges;
  for (Edge_index e : mesh.edges())
    if (hard[e]) hard_edges.push_back(e);
  const Pattern_check before = check_patterns(mesh, seams, seam_vertices, pieces);
  const std::size_t count = pieces.size();
  Piece_splitting_options splitting;
  splitting.min_gain = 0.005;
  const Piece_splitting_result r = split_branching_pieces(prepared, structural, pieces, options, splitting);
  EXPECT_GT(r.tried, 0u);
  EXPECT_GT(r.split + r.exchanged, 0u);
  EXPECT_EQ(pieces.size(), count + r.split);
  for (Edge_index e : hard_edges) EXPECT_TRUE(seams[e]);
  const Pattern_check after = check_patterns(mesh, seams, seam_vertices, pieces);
  EXPECT_GT(after.shape.solidity_mean, before.shape.solidity_mean);
  EXPECT_LT(after.shape.outline_ratio_mean, before.shape.outline_ratio_mean);
  EXPECT_EQ(after.flipped_faces, 0u);
  EXPECT_EQ(after.self_overlapping_pieces, 0u);
  EXPECT_LE(after.worst_delta, options.local.test.threshold);
  expect_partition_into_discs(mesh, pieces);
  // Finished three times: with a single round of final scrap absorption, whose merges all hold
  // now that a union is taken only where its seams can follow (before, one that could not made
  // the round undo all its merges); with the default rounds, which then need no second; and
  // with blended layouts too.
  Prepared_mesh prepared_once = prepared;
  Structural_seams structural_once = structural;
  std::vector<Flattened_patch> pieces_once = pieces;
  Prepared_mesh prepared_blended = prepared;
  Structural_seams structural_blended = structural;
  std::vector<Flattened_patch> pieces_blended = pieces;
  // The first two without blended layouts (Final_flattening_options::blend_steps): with them,
  // here, the pieces that cannot follow their seams are pieces no merge made, and the seams
  // that disagree lie between them and merged scraps, which the next round leaves alone
  // (before it did, two rounds gave up with all 70 pieces; now 65 remain).
  const Final_flattening_result blended =
      finalize_flattening(prepared_blended, structural_blended, pieces_blended, options, Final_flattening_options{});
  EXPECT_GT(blended.absorbed_small + blended.dissolved_small + blended.darted_small, 0u);
  EXPECT_GT(blended.absorption_rounds, 1u);
  EXPECT_GT(blended.scraps_left_alone, 0u);
  // The check of finished pieces on a copy's own seams.
  const auto check_finished = [](Prepared_mesh& copy, const std::vector<Flattened_patch>& finished_pieces) {
    return check_patterns(copy.mesh, copy.mesh.property_map<Edge_index, bool>("e:seam").first,
                          copy.mesh.property_map<Vertex_index, bool>("v:seam").first, finished_pieces);
  };
  const Pattern_check finished_blended = check_finished(prepared_blended, pieces_blended);
  EXPECT_LT(finished_blended.worst_seam_mismatch, 0.005);
  EXPECT_LE(finished_blended.worst_delta, options.local.test.threshold);
  EXPECT_EQ(finished_blended.flipped_faces + finished_blended.self_overlapping_pieces, 0u);
  expect_partition_into_discs(prepared_blended.mesh, pieces_blended);
  Final_flattening_options several;
  several.blend_steps = 0;
  Final_flattening_options once = several;
  once.max_absorption_rounds = 1;
  const Final_flattening_result one_round = finalize_flattening(prepared_once, structural_once, pieces_once, options, once);
  const Final_flattening_result rounds = finalize_flattening(prepared, structural, pieces, options, several);
  EXPECT_GT(one_round.absorbed_small + one_round.dissolved_small + one_round.darted_small, 0u);
  EXPECT_EQ(rounds.absorbed_small + rounds.dissolved_small + rounds.darted_small,
            one_round.absorbed_small + one_round.dissolved_small + one_round.darted_small);
  EXPECT_EQ(pieces.size(), pieces_once.size());
  EXPECT_EQ(one_round.absorption_rounds, 1u);
  EXPECT_EQ(rounds.absorption_rounds, 1u);
  EXPECT_EQ(rounds.scraps_left_alone, 0u);
  const Pattern_check finished_once = check_finished(prepared_once, pieces_once);
  EXPECT_LT(finished_once.worst_seam_mismatch, 0.005);
  const Pattern_check finished = check_patterns(mesh, seams, seam_vertices, pieces);
  EXPECT_LT(finished.worst_seam_mismatch, 0.005);
  EXPECT_LE(finished.worst_delta, options.local.test.threshold);
  EXPECT_EQ(finished.flipped_faces + finished.self_overlapping_pieces, 0u);
  expect_partition_into_discs(mesh, pieces);
}

namespace {

// Triceratops through seam removal, then straightened with `objective` (and its outline teeth
// moved when `teeth` is given, which it then receives); checks that the pieces stay a partition
// of passing discs and that hard seams stay, and returns what straightening did (with the
// seams' W before and after in `weight_before` / `weight_after`).
Seam_straightening_result straighten_triceratops(Seam_path_objective objective, double& weight_before,
                                                 double& weight_after, Outline_teeth_result* teeth = nullptr) {
  After_removal triceratops = through_seam_removal("triceratops.off");
  Prepared_mesh& prepared = triceratops.prepared;
  Structural_seams& structural = triceratops.structural;
  std::vector<Flattened_patch>& pieces = triceratops.pieces;
  const Developable_patch_options options;
  Surface_mesh& mesh = prepared.mesh;
  auto seams = mesh.property_map<Edge_index, bool>("e:seam").first;
  auto hard = mesh.property_map<Edge_index, bool>("e:hard_seam").first;
  const auto weight = mesh.property_map<Edge_index, double>("e:weight").first;
  auto total_weight = [&] {
    double w = 0;
    for (Edge_index e : mesh.edges()) w += seams[e] ? weight[e] : 0;
    return w;
  };
  const std::size_t count = pieces.size();
  weight_before = total_weight();
  std::vector<Edge_index> hard_edges;
  for (Edge_index e : mesh.edges())
    if (hard[e]) hard_edges.push_back(e);
  Seam_straightening_options straightening;
  straightening.objective = objective;
  Outline_teeth_options teeth_options;
  if (!teeth) teeth_options.max_sweeps = 0;  // the straightening alone
  const Seam_straightening_result r =
      straighten_piece_seams(prepared, structural, pieces, options, straightening, teeth_options, teeth);
  weight_after = total_weight();
  EXPECT_GT(r.straightened, 0u);
  EXPECT_LE(r.straightened, r.tried);
  EXPECT_EQ(pieces.size(), count);
  for (Edge_index e : hard_edges) EXPECT_TRUE(seams[e]);
  // Every face in exactly one piece; every piece a disc that passes h.
  expect_partition_into_discs(mesh, pieces);
  auto seam_vertices = mesh.property_map<Vertex_index, bool>("v:seam").first;
  const Pattern_check check = check_patterns(mesh, seams, seam_vertices, pieces);
  EXPECT_EQ(check.flipped_faces, 0u);
  EXPECT_EQ(check.self_overlapping_pieces, 0u);
  EXPECT_LE(check.worst_delta, options.local.test.threshold);
  return r;
}

}  // namespace

TEST(SeamStraightening, CheapestPathsKeepAPassingPartitionAndSeamsGetCheaper) {
  double before = 0, after = 0;
  const Seam_straightening_result r = straighten_triceratops(Seam_path_objective::cheapest, before, after);
  EXPECT_LT(r.cost_after, r.cost_before);
  EXPECT_NEAR(after, before - (r.cost_before - r.cost_after), 1e-9 * before);
}

// After the straightening, the teeth of the outlines move across: some do, every move shortens
// the seams, and the pieces stay a partition of passing discs (straighten_triceratops()).
TEST(OutlineTeeth, OnTriceratopsTheSeamsGetShorterAndThePiecesStayValid) {
  double before = 0, after = 0;
  Outline_teeth_result teeth;
  straighten_triceratops(Seam_path_objective::smooth, before, after, &teeth);
  EXPECT_GT(teeth.teeth, 0u);
  EXPECT_GT(teeth.moved, 0u);
  EXPECT_LT(teeth.seam_length_after, teeth.seam_length_before);
}

// The default re-traces each segment near its own smoothed curve: the moved seams zigzag less
// (length over smoothed length, the evaluator's jaggedness; each moved segment gains at least
// min_roughness_gain).
TEST(SeamStraightening, SmoothPathsKeepAPassingPartitionAndZigzagLess) {
  double before = 0, after = 0;
  const Seam_straightening_result r = straighten_triceratops(Seam_path_objective::smooth, before, after);
  ASSERT_GT(r.smoothed_length_before, 0);
  ASSERT_GT(r.smoothed_length_after, 0);
  const double rough_before = r.length_before / r.smoothed_length_before;
  const double rough_after = r.length_after / r.smoothed_length_after;
  EXPECT_LT(rough_after, rough_before);
  EXPECT_NEAR(after, before - (r.cost_before - r.cost_after), 1e-9 * before);
}

// A scrap cut off the largest piece of cow (its faces round one of its outline's vertices)
// goes back before the seam curves are traced: the union is the piece that passed. Every piece
// still passes and the pieces still partition the mesh into discs. (On triceratops, since
// stop 53 held the scraps' merges in removal to the shape floor, the scrap so cut off its
// largest piece stays; on dino, elephant and spot it goes back too.)
TEST(ScrapAbsorption, BeforeTheSeamCurvesAScrapGoesBackIntoItsPiece) {
  After_removal r = through_seam_removal("cow.off");
  Surface_mesh& mesh = r.prepared.mesh;
  const internal::Seam_maps m(mesh);
  const Developable_patch_options options;
  const std::size_t largest = static_cast<std::size_t>(
      std::max_element(r.pieces.begin(), r.pieces.end(),
                       [](const auto& a, const auto& b) { return a.faces.size() < b.faces.size(); }) -
      r.pieces.begin());
  const std::set<Face_index> in_piece(r.pieces[largest].faces.begin(), r.pieces[largest].faces.end());
  // The first outline vertex whose faces in the piece, two to six, leave the rest a disc.
  std::vector<Face_index> scrap, rest;
  for (Face_index f : r.pieces[largest].faces) {
    for (Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      if (!m.seam_vertices[v]) continue;
      std::vector<Face_index> fan;
      for (Face_index g : CGAL::faces_around_target(mesh.halfedge(v), mesh))
        if (g != Surface_mesh::null_face() && in_piece.count(g)) fan.push_back(g);
      if (fan.size() < 2 || fan.size() > 6) continue;
      std::vector<Face_index> others;
      for (Face_index g : r.pieces[largest].faces)
        if (std::find(fan.begin(), fan.end(), g) == fan.end()) others.push_back(g);
      std::vector<Edge_index> cut;
      for (Face_index g : fan)
        for (Halfedge_index h : CGAL::halfedges_around_face(mesh.halfedge(g), mesh)) {
          const Face_index o = mesh.face(mesh.opposite(h));
          if (o != Surface_mesh::null_face() && in_piece.count(o) && std::find(fan.begin(), fan.end(), o) == fan.end())
            cut.push_back(mesh.edge(h));
        }
      for (Edge_index e : cut) set_seam(mesh, m.seams, m.seam_vertices, e, true);
      if (Patch_view(mesh, m.seams, m.seam_vertices, fan).is_disc() &&
          Patch_view(mesh, m.seams, m.seam_vertices, others).is_disc()) {
        scrap = fan;
        rest = others;
        break;
      }
      for (Edge_index e : cut) set_seam(mesh, m.seams, m.seam_vertices, e, false);
    }
    if (!scrap.empty()) break;
  }
  ASSERT_FALSE(scrap.empty());
  const auto piece_of = [&](const std::vector<Face_index>& faces) {
    const Patch_view view(mesh, m.seams, m.seam_vertices, faces);
    const Patch_geometry g(view);
    Developability_result laid;
    laid.uv = flatten_lscm(view, g).uv;
    measure_flattening(view, g, options.local.test, laid);
    return make_flattened_patch(view, faces, std::move(laid));
  };
  r.pieces[largest] = piece_of(rest);
  r.pieces.push_back(piece_of(scrap));
  const std::size_t before = r.pieces.size();
  const Final_flattening_result absorbed = absorb_scraps(r.prepared, r.structural, r.pieces, options);
  EXPECT_GE(absorbed.absorbed_small + absorbed.darted_small + absorbed.dissolved_small, 1u);
  EXPECT_LT(r.pieces.size(), before);
  // The scrap's faces lie in a piece that is no scrap.
  for (const Flattened_patch& p : r.pieces)
    if (std::find(p.faces.begin(), p.faces.end(), scrap.front()) != p.faces.end()) EXPECT_GE(p.faces.size(), 10u);
  for (const Flattened_patch& p : r.pieces) {
    EXPECT_LE(p.delta, options.local.test.threshold);
    EXPECT_EQ(p.flipped_faces, 0u);
  }
  expect_partition_into_discs(mesh, r.pieces);
}

// The pieces a scrap absorption takes in, and whose being left alone changes a round
// (absorb_small_final_pieces() skips a round that would repeat the last): the scraps by size,
// and with min_piece_width the pieces narrower than it.
TEST(ScrapAbsorption, TheScrapsAndTheNarrowPiecesAreTheOnesTakenIn) {
  After_removal r = through_seam_removal("triceratops.off");
  Surface_mesh& mesh = r.prepared.mesh;
  const internal::Seam_maps m(mesh);
  const Arap_tester tester;
  const Seam_removal_options options;
  ASSERT_EQ(options.min_piece_width, 0.0);
  const Removal_state<Arap_tester> state(mesh, m.seams, m.seam_vertices, m.hard, m.weight, r.pieces, tester, options);
  double total = 0;
  for (const Flattened_patch& p : r.pieces) total += p.area;
  std::size_t scraps = 0;
  std::vector<double> widths;
  for (int p = 0; p < static_cast<int>(r.pieces.size()); ++p) {
    const Flattened_patch& piece = r.pieces[static_cast<std::size_t>(p)];
    const bool scrap = piece.faces.size() < options.small_piece_faces || piece.area < options.small_piece_area * total;
    EXPECT_EQ(internal::is_scrap_by_size(state, p, options), scrap);
    EXPECT_EQ(internal::is_scrap_or_narrow(state, p, options), scrap);  // no width asked
    scraps += scrap;
    if (!scrap) widths.push_back(state.width(p));
  }
  EXPECT_GT(scraps, 0u);
  ASSERT_GT(widths.size(), 2u);
  // A width between the pieces' that are no scraps: those under it are narrow, the others not.
  std::sort(widths.begin(), widths.end());
  Seam_removal_options narrow = options;
  narrow.min_piece_width = widths[widths.size() / 2];
  std::size_t narrow_pieces = 0, wide_pieces = 0;
  for (int p = 0; p < static_cast<int>(r.pieces.size()); ++p) {
    if (internal::is_scrap_by_size(state, p, narrow)) {
      EXPECT_TRUE(internal::is_scrap_or_narrow(state, p, narrow));
      continue;
    }
    const bool taken = internal::is_scrap_or_narrow(state, p, narrow);
    EXPECT_EQ(taken, state.width(p) < narrow.min_piece_width);
    ++(taken ? narrow_pieces : wide_pieces);
  }
  EXPECT_GT(narrow_pieces, 0u);
  EXPECT_GT(wide_pieces, 0u);
}

TEST(SeamCurves, OnTriceratopsThePiecesStayValidAndTheSameForAnyThreadCount) {
  After_removal one = through_seam_removal("triceratops.off");
  After_removal two = one;
  const Developable_patch_options options;
  const std::size_t vertices = one.prepared.mesh.number_of_vertices();
  const std::size_t faces = one.prepared.mesh.number_of_faces();
  const Seam_curve_result r1 = smooth_piece_seams(one.prepared, one.structural, one.pieces, options, {}, 1);
  const Seam_curve_result r2 = smooth_piece_seams(two.prepared, two.structural, two.pieces, options, {}, 2);
  Surface_mesh& mesh = one.prepared.mesh;
  // Some seams came off the edges and most stayed off (the tool at --size 30cm gives back 15
  // of 162 with the re-weighted layouts, 36 without).
  EXPECT_GT(r1.smoothed_curves, 0u);
  EXPECT_LT(5 * r1.undone_curves, r1.smoothed_curves);
  EXPECT_LT(r1.restored_pieces, one.pieces.size());
  EXPECT_EQ(mesh.number_of_vertices(), vertices + r1.added_vertices);
  EXPECT_EQ(mesh.number_of_faces(), faces + r1.added_faces);
  EXPECT_GT(r1.added_vertices, 0u);
  EXPECT_TRUE(CGAL::is_valid_polygon_mesh(mesh));
  EXPECT_TRUE(CGAL::is_triangle_mesh(mesh));
  // Every piece passes the test it passed before, and they still partition the mesh into discs.
  for (const Flattened_patch& p : one.pieces) {
    EXPECT_LE(p.delta, options.local.test.threshold);
    EXPECT_EQ(p.flipped_faces, 0u);
  }
  expect_partition_into_discs(mesh, one.pieces);
  // New vertices name no input vertex and sit where their input position says; new faces lie
  // in an input face.
  const auto input_vertex = input_vertex_index_map(mesh);
  const auto input_face = input_face_index_map(mesh);
  std::size_t added = 0;
  for (Vertex_index v : mesh.vertices()) added += input_vertex[v] == std::numeric_limits<std::size_t>::max();
  EXPECT_EQ(added, r1.added_vertices);
  for (Face_index f : mesh.faces()) EXPECT_LT(input_face[f], one.prepared.report.input_faces);
  // The refinement made no needle: every face with a point the curves added has all its
  // angles over 1° (issue 17), though the input has faces under 0.01°.
  std::size_t refined = 0;
  for (Face_index f : mesh.faces()) {
    bool new_corner = false;
    for (Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      new_corner = new_corner || input_vertex[v] == std::numeric_limits<std::size_t>::max();
    if (!new_corner) continue;
    ++refined;
    EXPECT_GT(test::smallest_face_angle(mesh, f), CGAL_PI / 180);
  }
  EXPECT_GT(refined, 0u);
  // The same for any thread count.
  EXPECT_EQ(r2.smoothed_curves, r1.smoothed_curves);
  EXPECT_EQ(r2.restored_pieces, r1.restored_pieces);
  ASSERT_EQ(two.pieces.size(), one.pieces.size());
  for (std::size_t p = 0; p < one.pieces.size(); ++p) {
    EXPECT_EQ(two.pieces[p].faces, one.pieces[p].faces);
    EXPECT_EQ(two.pieces[p].uv, one.pieces[p].uv);
  }
  // The final flattening runs on the refined mesh and keeps its promises. Its scraps' unions
  // fail on the refinement's small faces as the curves' layouts did: with the re-weighting it
  // takes more of them in (8 here) than without (the other copy).
  Final_flattening_options plain;
  plain.arap_reweight_rounds = 0;
  const Final_flattening_result without = finalize_flattening(two.prepared, two.structural, two.pieces, options, plain);
  const Final_flattening_result f = finalize_flattening(one.prepared, one.structural, one.pieces, options);
  EXPECT_GT(f.absorbed_small, without.absorbed_small);
  EXPECT_EQ(f.split_pieces, 0u);  // every moved outline's seams were checked to follow
  EXPECT_LE(f.worst_delta, options.local.test.threshold);
  EXPECT_LE(f.worst_mismatch_after, Final_flattening_options().max_mismatch);
  expect_partition_into_discs(mesh, one.pieces);
}
