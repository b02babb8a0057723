// SPDX-License-Identifier: GPL-3.0-or-later
//
// One developability test (each tester, and the bound alone) on patches of about 1k, 5k and
// 20k faces, grown from a face of armadillo (the whole local-seam stage: stages_benchmark).
#include <plushseg/developability.h>
#include <plushseg/patches.h>
#include <plushseg/pipeline.h>

#include <benchmark/benchmark.h>

#include <deque>
#include <map>
#include <memory>

using namespace plushseg;

namespace {

std::string path_of(const std::string& name) { return std::string(PLUSHSEG_DATA_DIR) + "/" + name; }

// A disc patch of about `size` faces: faces nearest (by dual BFS) to face 0, its outline and
// any cut that makes it a disc marked as seams.
struct Grown_patch {
  Prepared_mesh prepared;
  Seam_edge_map seams;
  Seam_vertex_map seam_vertices;
  std::vector<Face_index> faces;
};

const Grown_patch& grown_patch(std::size_t size) {
  static std::map<std::size_t, std::unique_ptr<Grown_patch>> cache;
  auto& slot = cache[size];
  if (slot) return *slot;
  slot = std::make_unique<Grown_patch>();
  Grown_patch& g = *slot;
  g.prepared = load_mesh(path_of("armadillo.off"));
  Surface_mesh& mesh = g.prepared.mesh;
  g.seams = mesh.add_property_map<Edge_index, bool>("e:seam", false).first;
  g.seam_vertices = mesh.add_property_map<Vertex_index, bool>("v:seam", false).first;
  std::vector<char> in(mesh.number_of_faces(), 0);
  std::deque<Face_index> queue{*mesh.faces().begin()};
  in[*mesh.faces().begin()] = 1;
  while (!queue.empty() && g.faces.size() < size) {
    const Face_index f = queue.front();
    queue.pop_front();
    g.faces.push_back(f);
    for (Halfedge_index h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh)) {
      const Face_index n = mesh.face(mesh.opposite(h));
      if (!in[n]) {
        in[n] = 1;
        queue.push_back(n);
      }
    }
  }
  std::vector<char> member(mesh.number_of_faces(), 0);
  for (Face_index f : g.faces) member[f] = 1;
  std::vector<std::size_t> patch(mesh.number_of_faces());
  for (Edge_index e : mesh.edges())
    if (member[mesh.face(mesh.halfedge(e, 0))] != member[mesh.face(mesh.halfedge(e, 1))])
      set_seam(mesh, g.seams, g.seam_vertices, e, true);
  const std::size_t n = label_patches(mesh, g.seams, CGAL::make_property_map(patch));
  const auto w = mesh.add_property_map<Edge_index, double>("e:weight", 1.0).first;
  cut_patches_to_discs(mesh, g.seams, g.seam_vertices, w, CGAL::make_property_map(patch), n);
  return g;
}

template <class Tester>
void one_test(benchmark::State& state) {
  const Grown_patch& g = grown_patch(static_cast<std::size_t>(state.range(0)));
  const Tester tester;
  for (auto _ : state) {
    const Patch_view view(g.prepared.mesh, g.seams, g.seam_vertices, g.faces);
    benchmark::DoNotOptimize(tester(view, Developability_options{1e9}));
  }
  state.counters["faces"] = static_cast<double>(g.faces.size());
}

void bound_only(benchmark::State& state) {
  const Grown_patch& g = grown_patch(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    const Patch_view view(g.prepared.mesh, g.seams, g.seam_vertices, g.faces);
    benchmark::DoNotOptimize(isoperimetric_bound(view, Patch_geometry(view)));
  }
}

BENCHMARK_TEMPLATE(one_test, Arap_tester)->Arg(1000)->Arg(5000)->Arg(20000)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(one_test, Lpfb_tester)->Arg(1000)->Arg(5000)->Arg(20000)->Unit(benchmark::kMillisecond);
BENCHMARK(bound_only)->Arg(1000)->Arg(5000)->Arg(20000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
