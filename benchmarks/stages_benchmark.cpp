// SPDX-License-Identifier: GPL-3.0-or-later
//
// Google Benchmark of the stages after the structural seams (DESIGN.md stages 5-8): local
// seams, seam removal (both strategies), seam straightening, final flattening and the pattern
// output (sheet layout, patterns.obj, SVG and PDF, into memory). Each stage starts from the
// state the stages before it leave, computed once per mesh and copied (untimed) into every
// iteration, because each stage changes the mesh's seam maps. Wall-clock, all cores. Run:
// benchmarks/stages_benchmark [--benchmark_filter=bear].
#include <plushseg/pipeline.h>

#include <plushseg_io/pattern_sheet.h>
#include <plushseg_io/patterns_obj.h>
#include <plushseg_io/sheet_drawing.h>

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <sstream>
#include <string>

using namespace plushseg;

namespace {

const char* const meshes[] = {"triceratops.off", "bear.off", "stuffedtoy.obj", "armadillo.off"};

// Every stage's input for one mesh.
struct Stage_inputs {
  Prepared_mesh structural;  // after structural seams
  Structural_seams seams;
  Prepared_mesh local;  // after local seams
  Local_seam_result developable;
  Prepared_mesh removed;  // after seam removal
  std::vector<Flattened_patch> removed_pieces;
  Prepared_mesh straightened;  // after seam straightening
  std::vector<Flattened_patch> straightened_pieces;
  Prepared_mesh split;  // after piece splitting
  std::vector<Flattened_patch> split_pieces;
  Prepared_mesh curved;  // after the seam curves
  std::vector<Flattened_patch> curved_pieces;
  Prepared_mesh final;  // after the final flattening
  std::vector<Flattened_patch> final_pieces;
};

const Developable_patch_options test_options;

const Stage_inputs& inputs(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Stage_inputs>> cache;
  auto& slot = cache[name];
  if (slot) return *slot;
  slot = std::make_unique<Stage_inputs>();
  Stage_inputs& s = *slot;
  s.structural = load_mesh(std::string(PLUSHSEG_DATA_DIR) + "/" + name);
  s.seams = generate_structural_seams(s.structural);
  s.local = s.structural;
  s.developable = generate_developable_patches(s.local, s.seams, test_options);
  s.removed = s.local;
  Local_seam_result developable = s.developable;
  s.removed_pieces = remove_unneeded_seams(s.removed, s.seams, std::move(developable), test_options).pieces;
  s.straightened = s.removed;
  s.straightened_pieces = s.removed_pieces;
  straighten_piece_seams(s.straightened, s.seams, s.straightened_pieces, test_options);
  s.split = s.straightened;
  s.split_pieces = s.straightened_pieces;
  split_branching_pieces(s.split, s.seams, s.split_pieces, test_options);
  s.curved = s.split;
  s.curved_pieces = s.split_pieces;
  smooth_piece_seams(s.curved, s.seams, s.curved_pieces, test_options);
  s.final = s.curved;
  s.final_pieces = s.curved_pieces;
  finalize_flattening(s.final, s.seams, s.final_pieces, test_options);
  return s;
}

void local_seams(benchmark::State& state, const std::string& name) {
  const Stage_inputs& in = inputs(name);
  std::size_t patches = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Prepared_mesh m = in.structural;
    Structural_seams seams = in.seams;
    state.ResumeTiming();
    patches = generate_developable_patches(m, seams, test_options).patches.size();
  }
  state.counters["patches"] = static_cast<double>(patches);
}

void seam_removal(benchmark::State& state, const std::string& name, Strategy_kind strategy) {
  const Stage_inputs& in = inputs(name);
  Seam_removal_pipeline_options options;
  options.strategy = strategy;
  std::size_t pieces = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Prepared_mesh m = in.local;
    Local_seam_result developable = in.developable;
    Structural_seams seams = in.seams;
    state.ResumeTiming();
    pieces = remove_unneeded_seams(m, seams, std::move(developable), test_options, options).pieces.size();
  }
  state.counters["pieces"] = static_cast<double>(pieces);
}

void seam_straightening(benchmark::State& state, const std::string& name) {
  const Stage_inputs& in = inputs(name);
  for (auto _ : state) {
    state.PauseTiming();
    Prepared_mesh m = in.removed;
    std::vector<Flattened_patch> pieces = in.removed_pieces;
    Structural_seams seams = in.seams;
    state.ResumeTiming();
    straighten_piece_seams(m, seams, pieces, test_options);
  }
}

void piece_splitting(benchmark::State& state, const std::string& name) {
  const Stage_inputs& in = inputs(name);
  std::size_t pieces = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Prepared_mesh m = in.straightened;
    std::vector<Flattened_patch> result = in.straightened_pieces;
    Structural_seams seams = in.seams;
    state.ResumeTiming();
    split_branching_pieces(m, seams, result, test_options);
    pieces = result.size();
  }
  state.counters["pieces"] = static_cast<double>(pieces);
}

void seam_curves(benchmark::State& state, const std::string& name) {
  const Stage_inputs& in = inputs(name);
  std::size_t curves = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Prepared_mesh m = in.split;
    std::vector<Flattened_patch> result = in.split_pieces;
    Structural_seams seams = in.seams;
    state.ResumeTiming();
    const Seam_curve_result r = smooth_piece_seams(m, seams, result, test_options);
    curves = r.smoothed_curves - r.undone_curves;
  }
  state.counters["smooth_curves"] = static_cast<double>(curves);
}

void final_flattening(benchmark::State& state, const std::string& name) {
  const Stage_inputs& in = inputs(name);
  std::size_t pieces = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Prepared_mesh m = in.curved;
    std::vector<Flattened_patch> result = in.curved_pieces;
    Structural_seams seams = in.seams;
    state.ResumeTiming();
    finalize_flattening(m, seams, result, test_options);
    pieces = result.size();
  }
  state.counters["pieces"] = static_cast<double>(pieces);
}

void pattern_output(benchmark::State& state, const std::string& name) {
  const Stage_inputs& in = inputs(name);
  const io::Page_format page = io::page_format("a4");
  io::Sheet_options options;
  options.millimetres_per_input_unit = 1.0;
  options.page_width = page.printable_width();
  std::size_t bytes = 0;
  for (auto _ : state) {
    const io::Pattern_sheet sheet = io::make_pattern_sheet(in.final, in.final_pieces, options);
    std::ostringstream obj, svg, pdf;
    io::write_patterns_obj(obj, in.final, in.final_pieces, 1.0 / in.final.normalization.scale);
    io::write_sheet_svg(svg, sheet, name);
    io::write_sheet_pdf(pdf, sheet, page, name);
    bytes = obj.str().size() + svg.str().size() + pdf.str().size();
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}

const bool registered = [] {
  for (const char* file : meshes) {
    const std::string n(file);
    const std::string tag = n.substr(0, n.find('.'));
    auto add = [&](const std::string& stage, auto function) {
      benchmark::RegisterBenchmark((stage + "/" + tag).c_str(), function)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    };
    add("local_seams", [n](benchmark::State& s) { local_seams(s, n); });
    for (Strategy_kind k : {Strategy_kind::compact, Strategy_kind::smallest, Strategy_kind::greedy})
      add(std::string("seam_removal_") + strategy_name(k), [n, k](benchmark::State& s) { seam_removal(s, n, k); });
    add("seam_straightening", [n](benchmark::State& s) { seam_straightening(s, n); });
    add("piece_splitting", [n](benchmark::State& s) { piece_splitting(s, n); });
    add("seam_curves", [n](benchmark::State& s) { seam_curves(s, n); });
    add("final_flattening", [n](benchmark::State& s) { final_flattening(s, n); });
    add("pattern_output", [n](benchmark::State& s) { pattern_output(s, n); });
  }
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
