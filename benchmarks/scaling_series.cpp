// SPDX-License-Identifier: GPL-3.0-or-later
//
// The scaling series: one model remeshed (CGAL's isotropic remeshing) to about 2k, 5k, 10k,
// 20k, 50k, 100k and 200k vertices, the whole pipeline run on each, with the seconds of every
// stage, the peak memory, and the growth exponent fitted to total time (least squares of
// log t against log n). Each size runs in a process of its own (this program, started again
// with --run), so that its peak resident size is its own. Remeshed models are kept in --cache
// and reused.
#include <plushseg/pipeline.h>

#include <CGAL/IO/OFF.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <spawn.h>
#include <string>
#include <vector>

extern char** environ;

using namespace plushseg;
namespace fs = std::filesystem;

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The model remeshed to about `vertices` vertices: a closed mesh of V vertices has about 2V
// equilateral-ish triangles of area A / 2V, so edges of length sqrt(2A / (√3 V)).
void remesh(const std::string& model, std::size_t vertices, const std::string& out) {
  Prepared_mesh prepared = load_mesh(model);
  Surface_mesh& mesh = prepared.mesh;
  const double area = CGAL::Polygon_mesh_processing::area(mesh);
  const double length = std::sqrt(2 * area / (std::sqrt(3.0) * static_cast<double>(vertices)));
  CGAL::Polygon_mesh_processing::isotropic_remeshing(
      faces(mesh), length, mesh, CGAL::parameters::number_of_iterations(3).protect_constraints(false));
  mesh.collect_garbage();
  std::ofstream file(out);
  file.precision(17);
  if (!CGAL::IO::write_OFF(file, mesh)) throw std::runtime_error("cannot write " + out);
}

// One size, in this process: the stages and their seconds, as one JSON object on stdout.
int run_one(const std::string& path) {
  nlohmann::json j;
  std::map<std::string, double> stages;
  auto start = std::chrono::steady_clock::now();
  const auto begin = start;
  Prepared_mesh mesh = load_mesh(path);
  stages["load and prepare"] = seconds_since(start);
  Structural_seams seams = generate_structural_seams(mesh);
  for (const Stage_timing& t : seams.timings) stages[t.stage] += t.seconds;
  const Developable_patch_options test;
  start = std::chrono::steady_clock::now();
  Local_seam_result local = generate_developable_patches(mesh, seams, test);
  stages["local seams"] = seconds_since(start);
  start = std::chrono::steady_clock::now();
  std::vector<Flattened_patch> pieces = remove_unneeded_seams(mesh, seams, std::move(local), test).pieces;
  stages["seam removal"] = seconds_since(start);
  start = std::chrono::steady_clock::now();
  straighten_piece_seams(mesh, seams, pieces, test);
  stages["seam straightening"] = seconds_since(start);
  start = std::chrono::steady_clock::now();
  split_branching_pieces(mesh, seams, pieces, test);
  stages["piece splitting"] = seconds_since(start);
  start = std::chrono::steady_clock::now();
  smooth_piece_seams(mesh, seams, pieces, test);
  stages["seam curves"] = seconds_since(start);
  start = std::chrono::steady_clock::now();
  finalize_flattening(mesh, seams, pieces, test);
  stages["final flattening"] = seconds_since(start);
  j["total_seconds"] = seconds_since(begin);
  j["vertices"] = mesh.mesh.number_of_vertices();
  j["faces"] = mesh.mesh.number_of_faces();
  j["pieces"] = pieces.size();
  j["stages"] = stages;
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  j["peak_memory_mb"] = static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in kB on Linux
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

// Runs `self --run path` and parses its one line of JSON.
nlohmann::json run_child(const std::string& self, const std::string& path) {
  int pipe_fds[2];
  if (pipe(pipe_fds) != 0) throw std::runtime_error("pipe failed");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[0]);
  std::vector<std::string> args = {self, "--run", path};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, self.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(pipe_fds[1]);
  if (spawned != 0) throw std::runtime_error("cannot start " + self);
  std::string output;
  char buffer[4096];
  for (ssize_t n; (n = read(pipe_fds[0], buffer, sizeof buffer)) > 0;) output.append(buffer, static_cast<std::size_t>(n));
  close(pipe_fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) throw std::runtime_error("the run on " + path + " failed");
  return nlohmann::json::parse(output);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"scaling_series: the pipeline on one model remeshed to sizes from 2k to 200k vertices"};
  std::string model = std::string(PLUSHSEG_DATA_DIR) + "/bear.off", cache = "scaling_meshes",
              json_path = "scaling_series.json", one;
  std::vector<std::size_t> sizes = {2000, 5000, 10000, 20000, 50000, 100000, 200000};
  app.add_option("--model", model, "The model to remesh")->capture_default_str();
  app.add_option("--sizes", sizes, "Target vertex counts")->capture_default_str();
  app.add_option("--cache", cache, "Directory for the remeshed models (reused)")->capture_default_str();
  app.add_option("--json", json_path, "Where to write the series as JSON")->capture_default_str();
  app.add_option("--run", one, "Run the pipeline on one mesh file and print JSON (used by the series)");
  CLI11_PARSE(app, argc, argv);
  try {
    if (!one.empty()) return run_one(one);
    fs::create_directories(cache);
    const std::string self = fs::canonical("/proc/self/exe").string();
    nlohmann::json rows = nlohmann::json::array();
    std::printf("%9s %9s %8s %7s %8s  %s\n", "vertices", "faces", "total s", "pieces", "peak MB", "largest stages");
    for (std::size_t n : sizes) {
      const std::string path = cache + "/" + fs::path(model).stem().string() + "_" + std::to_string(n) + ".off";
      if (!fs::exists(path)) remesh(model, n, path);
      nlohmann::json row = run_child(self, path);
      std::vector<std::pair<double, std::string>> by_time;
      for (auto& [stage, s] : row["stages"].items()) by_time.emplace_back(s.get<double>(), stage);
      std::sort(by_time.rbegin(), by_time.rend());
      std::string largest;
      for (std::size_t k = 0; k < std::min<std::size_t>(3, by_time.size()); ++k) {
        char text[64];
        std::snprintf(text, sizeof text, "%s%s %.2f s", k ? ", " : "", by_time[k].second.c_str(), by_time[k].first);
        largest += text;
      }
      std::printf("%9zu %9zu %8.2f %7zu %8.0f  %s\n", row["vertices"].get<std::size_t>(), row["faces"].get<std::size_t>(),
                  row["total_seconds"].get<double>(), row["pieces"].get<std::size_t>(),
                  row["peak_memory_mb"].get<double>(), largest.c_str());
      std::fflush(stdout);
      rows.push_back(row);
    }
    // Growth exponent: slope of log t against log n.
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double m = static_cast<double>(rows.size());
    for (const auto& r : rows) {
      const double x = std::log(r["vertices"].get<double>()), y = std::log(r["total_seconds"].get<double>());
      sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    const double exponent = rows.size() > 1 ? (m * sxy - sx * sy) / (m * sxx - sx * sx) : 0.0;
    std::printf("fitted growth: total seconds ~ n^%.2f\n", exponent);
    std::ofstream file(json_path);
    file << nlohmann::json{{"model", model}, {"rows", rows}, {"growth_exponent", exponent}}.dump(2) << '\n';
    if (!file) throw std::runtime_error("cannot write " + json_path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scaling_series: %s\n", e.what());
    return 1;
  }
  return 0;
}
