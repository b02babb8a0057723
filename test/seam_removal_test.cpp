// SPDX-License-Identifier: GPL-3.0-or-later
#include "test_meshes.h"

#include <plushseg/pipeline.h>
#include <plushseg/seam_removal.h>

#include <gtest/gtest.h>

#include <set>

using namespace plushseg;

namespace {

struct Pipeline_run {
  Prepared_mesh prepared;
  Seam_removal_result removal;
  std::size_t local_pieces = 0;
};

Pipeline_run run_pipeline(Prepared_mesh prepared, Strategy_kind strategy = Strategy_kind::smallest,
                 std::size_t threads = 0, Structural_seam_options structural = {}) {
  Pipeline_run r;
  r.prepared = std::move(prepared);
  structural.threads = threads;
  Structural_seams s = generate_structural_seams(r.prepared, structural);
  const Developable_patch_options patch_options;
  Local_seam_result local = generate_developable_patches(r.prepared, s, patch_options);
  r.local_pieces = local.patches.size();
  Seam_removal_pipeline_options options;
  options.strategy = strategy;
  options.removal.threads = threads;
  r.removal = remove_unneeded_seams(r.prepared, s, std::move(local), patch_options, options);
  return r;
}

// Every piece: a disc of the final seams, its stored flattening within h, unflipped, and with
// an outline that does not cross itself; together the pieces cover every face once.
void expect_valid_pieces(const Pipeline_run& r, double h = 0.05) {
  const Surface_mesh& mesh = r.prepared.mesh;
  const auto seams = mesh.property_map<Edge_index, bool>("e:seam").first;
  const auto seam_vertices = mesh.property_map<Vertex_index, bool>("v:seam").first;
  std::vector<int> covered(mesh.number_of_faces(), 0);
  for (const Flattened_patch& p : r.removal.pieces) {
    const Patch_view view(mesh, seams, seam_vertices, p.faces);
    ASSERT_TRUE(view.is_disc());
    ASSERT_EQ(view.number_of_wedges(), p.uv.size());
    for (std::size_t f = 0; f < view.number_of_faces(); ++f) EXPECT_EQ(view.wedges(f), p.corner_wedges[f]);
    Developability_result measured;
    measured.uv = p.uv;
    measure_flattening(view, Patch_geometry(view), {h}, measured);
    EXPECT_TRUE(measured.passes) << "delta " << measured.delta << " flipped " << measured.flipped_faces
                                 << " overlaps " << measured.boundary_overlaps;
    for (Face_index f : p.faces) ++covered[f];
  }
  for (int c : covered) EXPECT_EQ(c, 1);
  std::vector<std::size_t> patch(mesh.number_of_faces());
  EXPECT_EQ(label_patches(mesh, seams, CGAL::make_property_map(patch)), r.removal.pieces.size());
}

// The pieces as sets of input face indices, to compare runs on differently numbered input.
std::set<std::vector<std::size_t>> pieces_by_input_face(const Pipeline_run& r,
                                                        const std::vector<std::size_t>& input_of = {}) {
  const auto input = input_face_index_map(r.prepared.mesh);
  std::set<std::vector<std::size_t>> out;
  for (const Flattened_patch& p : r.removal.pieces) {
    std::vector<std::size_t> faces;
    for (Face_index f : p.faces) faces.push_back(input_of.empty() ? input[f] : input_of[input[f]]);
    std::sort(faces.begin(), faces.end());
    out.insert(faces);
  }
  return out;
}

}  // namespace

static_assert(is_segment_importance_v<Mean_unnaturalness>);
static_assert(is_segment_importance_v<Total_unnaturalness>);
static_assert(!is_segment_importance_v<int>);

TEST(SeamRemoval, ACapsuleAndARoundedCubeEndWithAFewPieces) {
  for (int shape = 0; shape < 2; ++shape) {
    const Surface_mesh mesh = shape == 0 ? test::capsule(0.15, 0.45, 32, 24, 10)
                                         : test::rounded_cube(0.5, 0.25, 12);
    const Pipeline_run greedy = run_pipeline(prepare_mesh(test::soup_of(mesh)), Strategy_kind::greedy);
    const Pipeline_run smallest = run_pipeline(prepare_mesh(test::soup_of(mesh)), Strategy_kind::smallest);
    SCOPED_TRACE(shape == 0 ? "capsule" : "rounded cube");
    expect_valid_pieces(greedy);
    expect_valid_pieces(smallest);
    EXPECT_GT(greedy.local_pieces, 10u);  // over-segmented before removal
    EXPECT_GE(smallest.removal.pieces.size(), 2u);
    EXPECT_LE(smallest.removal.pieces.size(), shape == 0 ? 6u : 10u);
    EXPECT_LE(greedy.removal.pieces.size(), shape == 0 ? 8u : 12u);
    EXPECT_LT(smallest.removal.segments_after, smallest.removal.segments_before);
  }
}

TEST(SeamRemoval, RemovalNeverBreaksTheTesterOnADataMesh) {
  const Pipeline_run r = run_pipeline(load_mesh(test::data_path("triceratops.off")));
  expect_valid_pieces(r);
  EXPECT_LT(r.removal.pieces.size(), r.local_pieces / 3);
  EXPECT_GT(r.removal.removed_segments, 0u);
}

TEST(SeamRemoval, HardSeamsSurvive) {
  Structural_seam_options options;
  options.seam_chains = {{0, 1500}, {200, 2500}};
  const Pipeline_run r = run_pipeline(load_mesh(test::data_path("triceratops.off")), Strategy_kind::smallest,
                             0, options);
  const Surface_mesh& mesh = r.prepared.mesh;
  const auto hard = mesh.property_map<Edge_index, bool>("e:hard_seam").first;
  const auto seams = mesh.property_map<Edge_index, bool>("e:seam").first;
  std::size_t n_hard = 0;
  for (Edge_index e : mesh.edges()) {
    if (!hard[e]) continue;
    ++n_hard;
    EXPECT_TRUE(seams[e]);
  }
  EXPECT_GT(n_hard, 10u);
  EXPECT_GT(r.removal.hard_segments, 0u);
  expect_valid_pieces(r);
}

TEST(SeamRemoval, SameForAnyThreadCountAndNumbering) {
  const Polygon_soup soup = read_polygon_soup_file(test::data_path("cow.off"));
  const Pipeline_run one = run_pipeline(prepare_mesh(soup), Strategy_kind::smallest, 1);
  const Pipeline_run two = run_pipeline(prepare_mesh(soup), Strategy_kind::smallest, 2);
  EXPECT_EQ(pieces_by_input_face(one), pieces_by_input_face(two));
  EXPECT_EQ(one.removal.tests, two.removal.tests);
  // Faces and vertices renumbered.
  Polygon_soup renumbered = soup;
  const std::size_t nv = soup.points.size(), nf = soup.polygons.size();
  std::vector<std::size_t> to_new(nv);
  for (std::size_t i = 0; i < nv; ++i) to_new[i] = (i * 769 + 5) % nv;
  for (std::size_t i = 0; i < nv; ++i) renumbered.points[to_new[i]] = soup.points[i];
  std::vector<std::size_t> face_old(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    face_old[nf - 1 - f] = f;
    renumbered.polygons[nf - 1 - f] = soup.polygons[f];
    for (std::size_t& v : renumbered.polygons[nf - 1 - f]) v = to_new[v];
  }
  const Pipeline_run other = run_pipeline(prepare_mesh(renumbered), Strategy_kind::smallest, 2);
  EXPECT_EQ(pieces_by_input_face(other, face_old), pieces_by_input_face(one));
}

TEST(SeamGraph, SegmentsFromAnEdgeListMatchAFullScan) {
  Prepared_mesh m = load_mesh(test::data_path("stuffedtoy.obj"));
  generate_structural_seams(m);
  const auto seams = m.mesh.property_map<Edge_index, bool>("e:seam").first;
  std::vector<Edge_index> list;
  for (Edge_index e : m.mesh.edges())
    if (seams[e]) list.push_back(e);
  std::reverse(list.begin(), list.end());  // any order
  const auto a = extract_seam_segments(m.mesh, seams);
  const auto b = extract_seam_segments(m.mesh, seams, list);
  ASSERT_EQ(a.size(), b.size());
  std::size_t edges = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].halfedges, b[k].halfedges);
    edges += a[k].halfedges.size();
    // A segment runs between junctions: its inner vertices have seam valence 2.
    const auto valence = seam_valence(m.mesh, seams);
    for (std::size_t i = 0; i + 1 < a[k].halfedges.size(); ++i)
      EXPECT_EQ(valence[m.mesh.target(a[k].halfedges[i])], 2u);
  }
  EXPECT_EQ(edges, list.size());
}
