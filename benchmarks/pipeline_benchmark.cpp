// SPDX-License-Identifier: GPL-3.0-or-later
//
// The whole pipeline (load, structural seams, local seams, seam removal, seam straightening,
// neck splitting, seam curves, final flattening: the pieces as they are printed) per bundled
// mesh, with all cores.
// Targets (issue 4): triceratops under 1 s, bear under 5 s. The default strategy also runs
// with the seams left on the edges (…/compact/edges, the tool's `--seam-curves edges`):
// issue 17 allows the smooth seam curves 1.3 times that.
#include <plushseg/pipeline.h>

#include <benchmark/benchmark.h>

#include <string>

using namespace plushseg;

namespace {

void whole_pipeline(benchmark::State& state, const std::string& name, Strategy_kind strategy,
                    bool seam_curves) {
  const std::string path = std::string(PLUSHSEG_DATA_DIR) + "/" + name;
  std::size_t pieces = 0;
  for (auto _ : state) {
    Prepared_mesh m = load_mesh(path);
    Structural_seams s = generate_structural_seams(m);
    Developable_patch_options patch_options;
    Local_seam_result local = generate_developable_patches(m, s, patch_options);
    Seam_removal_pipeline_options removal;
    removal.strategy = strategy;
    std::vector<Flattened_patch> result = remove_unneeded_seams(m, s, std::move(local), patch_options, removal).pieces;
    straighten_piece_seams(m, s, result, patch_options);
    split_branching_pieces(m, s, result, patch_options);
    if (seam_curves) smooth_piece_seams(m, s, result, patch_options);
    finalize_flattening(m, s, result, patch_options);
    pieces = result.size();
  }
  state.counters["pieces"] = static_cast<double>(pieces);
}

const bool registered = [] {
  for (const char* name : {"triceratops.off", "bear.off", "cow.off", "dino.off", "stuffedtoy.obj", "spot.obj"}) {
    const std::string n(name);
    const std::string tag = n.substr(0, n.find('.'));
    auto add = [&](const std::string& label, Strategy_kind k, bool seam_curves) {
      benchmark::RegisterBenchmark(("pipeline/" + tag + "/" + label).c_str(),
                                   [n, k, seam_curves](benchmark::State& s) { whole_pipeline(s, n, k, seam_curves); })
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime()
          ->MinTime(2.0);
    };
    for (Strategy_kind k : {Strategy_kind::compact, Strategy_kind::smallest, Strategy_kind::greedy})
      add(strategy_name(k), k, true);
    add(std::string(strategy_name(Strategy_kind::compact)) + "/edges", Strategy_kind::compact, false);
  }
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
