// SPDX-License-Identifier: GPL-3.0-or-later
//
// The paper's Table 1, rerun: the whole pipeline on every bundled model, each run repeated
// (median of --repeat, default 5), printed as a table and written as JSON, next to the
// paper's figures where the model is the same (Triceratops) or a stand-in (bear for Teddy).
//
// Seam generation = structural seams and local seams (the paper's steps up to a set of
// developable patches); seam removal = removal, straightening and the final flattening (what
// the printed pieces need). Load and repair are timed apart.
#include <plushseg/pipeline.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

using namespace plushseg;

namespace {

struct Paper_row {
  const char* model;
  const char* paper_model;
  double generation;  // s, the paper's Table 1
  double removal;
};
// Table 1 of the paper (2.7 GHz dual-core laptop): Triceratops 2832 vertices, Teddy 12561.
const Paper_row paper_rows[] = {{"triceratops", "Triceratops", 3.81, 53.26}, {"bear", "Teddy", 17.50, 132.74}};

struct Run {
  double load = 0, generation = 0, removal = 0;
  std::size_t pieces = 0;
  double worst_delta = 0, seam_ratio = 0;
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Seam length over the square root of the surface area (scale-free).
double seam_length_ratio(const Surface_mesh& mesh) {
  const auto seams = mesh.property_map<Edge_index, bool>("e:seam").first;
  double length = 0, area = 0;
  for (Edge_index e : mesh.edges())
    if (seams[e] || mesh.is_border(e)) {
      const Halfedge_index h = mesh.halfedge(e);
      length += std::sqrt(CGAL::squared_distance(mesh.point(mesh.source(h)), mesh.point(mesh.target(h))));
    }
  for (Face_index f : mesh.faces()) {
    const Halfedge_index h = mesh.halfedge(f);
    area += std::sqrt(CGAL::squared_area(mesh.point(mesh.source(h)), mesh.point(mesh.target(h)),
                                         mesh.point(mesh.target(mesh.next(h)))));
  }
  return length / std::sqrt(area);
}

Run run_once(const std::string& path, const Developable_patch_options& test, Strategy_kind strategy) {
  Run r;
  auto start = std::chrono::steady_clock::now();
  Prepared_mesh mesh = load_mesh(path);
  r.load = seconds_since(start);
  start = std::chrono::steady_clock::now();
  Structural_seams seams = generate_structural_seams(mesh);
  Local_seam_result local = generate_developable_patches(mesh, seams, test);
  r.generation = seconds_since(start);
  start = std::chrono::steady_clock::now();
  Seam_removal_pipeline_options removal;
  removal.strategy = strategy;
  std::vector<Flattened_patch> pieces = remove_unneeded_seams(mesh, seams, std::move(local), test, removal).pieces;
  straighten_piece_seams(mesh, seams, pieces, test);
  split_branching_pieces(mesh, seams, pieces, test);
  smooth_piece_seams(mesh, seams, pieces, test);
  finalize_flattening(mesh, seams, pieces, test);
  r.removal = seconds_since(start);
  r.pieces = pieces.size();
  for (const Flattened_patch& p : pieces) r.worst_delta = std::max(r.worst_delta, p.delta);
  r.seam_ratio = seam_length_ratio(mesh.mesh);
  return r;
}

double median(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  const std::size_t n = x.size();
  return n % 2 ? x[n / 2] : (x[n / 2 - 1] + x[n / 2]) / 2;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"paper_table: the paper's Table 1, rerun on the bundled models"};
  std::string data_dir = PLUSHSEG_DATA_DIR;
  std::vector<std::string> models = {"triceratops.off", "bear.off", "cow.off", "dino.off", "elephant.off",
                                     "stuffedtoy.obj", "spot.obj", "armadillo.off"};
  int repeat = 5;
  std::string json_path = "paper_table.json", tester = "arap", strategy = "compact";
  app.add_option("--data", data_dir, "Directory of the models")->capture_default_str();
  app.add_option("--models", models, "Model files in that directory")->capture_default_str();
  app.add_option("--repeat", repeat, "Runs per model; the median is reported")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--json", json_path, "Where to write the table as JSON")->capture_default_str();
  app.add_option("--tester", tester, "Developability tester")->check(CLI::IsMember({"arap", "lpfb"}))->capture_default_str();
  app.add_option("--strategy", strategy, "Seam removal strategy")->check(CLI::IsMember({"compact", "smallest", "greedy"}))->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  Developable_patch_options test;
  test.tester = tester == "lpfb" ? Tester_kind::lpfb : Tester_kind::arap;
  const Strategy_kind kind = strategy == "greedy"     ? Strategy_kind::greedy
                            : strategy == "smallest" ? Strategy_kind::smallest
                                                     : Strategy_kind::compact;

  nlohmann::json rows = nlohmann::json::array();
  std::printf("%-12s %7s %7s %9s %9s %9s %6s %7s %6s  %s\n", "model", "verts", "faces", "seams s", "removal s",
              "total s", "pieces", "worst d", "L/sqA", "paper (s)  speed-up");
  for (const std::string& file : models) {
    const std::string path = data_dir + "/" + file;
    std::vector<double> load, generation, removal, total;
    Run last;
    try {
      for (int k = 0; k < repeat; ++k) {
        last = run_once(path, test, kind);
        load.push_back(last.load);
        generation.push_back(last.generation);
        removal.push_back(last.removal);
        total.push_back(last.load + last.generation + last.removal);
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "paper_table: %s: %s\n", file.c_str(), e.what());
      return 1;
    }
    const Prepared_mesh mesh = load_mesh(path);
    const std::string model = file.substr(0, file.find('.'));
    nlohmann::json row = {{"model", model},
                          {"vertices", mesh.mesh.number_of_vertices()},
                          {"faces", mesh.mesh.number_of_faces()},
                          {"load_seconds", median(load)},
                          {"seam_generation_seconds", median(generation)},
                          {"seam_removal_seconds", median(removal)},
                          {"total_seconds", median(total)},
                          {"runs", repeat},
                          {"pieces", last.pieces},
                          {"worst_delta", last.worst_delta},
                          {"seam_length_over_sqrt_area", last.seam_ratio}};
    std::string paper = "";
    for (const Paper_row& p : paper_rows)
      if (model == p.model) {
        const double paper_total = p.generation + p.removal;
        row["paper"] = {{"model", p.paper_model}, {"seam_generation_seconds", p.generation},
                        {"seam_removal_seconds", p.removal}, {"total_seconds", paper_total},
                        {"speed_up", paper_total / median(total)}};
        char text[96];
        std::snprintf(text, sizeof text, "%s %.2f + %.2f  %.0fx", p.paper_model, p.generation, p.removal,
                      paper_total / median(total));
        paper = text;
      }
    std::printf("%-12s %7zu %7zu %9.3f %9.3f %9.3f %6zu %7.4f %6.1f  %s\n", model.c_str(),
                mesh.mesh.number_of_vertices(), mesh.mesh.number_of_faces(), median(generation), median(removal),
                median(total), last.pieces, last.worst_delta, last.seam_ratio, paper.c_str());
    std::fflush(stdout);
    rows.push_back(row);
  }
  nlohmann::json out = {{"tester", tester}, {"strategy", strategy}, {"repeat", repeat}, {"rows", rows}};
  std::ofstream file(json_path);
  file << out.dump(2) << '\n';
  if (!file) {
    std::fprintf(stderr, "paper_table: cannot write %s\n", json_path.c_str());
    return 1;
  }
  return 0;
}
