// SPDX-License-Identifier: GPL-3.0-or-later
//
// plushseg: from a toy's triangle mesh to plush sewing patterns.
//
// Exit status: 0 success, 2 bad usage, 3 an input that cannot be used, 1 any other failure.
// Errors are one line on stderr; a progress bar is drawn on stderr when it is a terminal.
#include "length_option.h"
#include "progress_bar.h"
#include "report.h"

#include <plushseg/patches.h>
#include <plushseg/pipeline.h>
#include <plushseg_io/model_pictures.h>
#include <plushseg_io/output_directory.h>
#include <plushseg_io/pattern_sheet.h>
#include <plushseg_io/patterns_obj.h>
#include <plushseg_io/sheet_drawing.h>
#include <plushseg_io/seam_polylines.h>
#include <plushseg_io/segmentation_ply.h>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <algorithm>
#include <map>
#include <new>
#include <optional>
#include <sstream>
#include <string>

#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using plushseg::tool::Json;

enum Exit_code { success = 0, failure = 1, usage = 2, bad_input = 3 };

// Every file the tool may write; a run removes the ones it did not write this time.
const std::vector<std::string> all_outputs = {"seams.polylines.txt", "segmentation.ply", "report.json",
                                              "patterns.obj", "patterns.svg", "patterns.pdf",
                                              "preview.png", "stages.png"};

struct Command_line {
  std::string input;
  std::string output;
  std::string stop_after = "removal";
  std::string seams_file;
  std::string skeleton_file;
  std::string labels = "material";
  std::string ply_label_property = "label";
  bool no_skeleton = false;
  bool quiet = false;
  bool timings = false;
  double memory_limit = 0;  // MB; 0: what the machine has available
  std::size_t target_faces = 0;  // 0: segment the mesh as it is
  plushseg::Structural_seam_options structural;
  std::string composition = "product";
  plushseg::Developable_patch_options developable;
  // Arap_options::reweight_rounds of the tests from seam removal on (local seams test plainly).
  std::size_t merge_reweight_rounds = 0;
  std::string tester = "arap";
  std::string measure = "absolute";
  plushseg::Seam_removal_pipeline_options removal;
  plushseg::Piece_splitting_options splitting;
  plushseg::Seam_curve_options curves;
  bool split_necks = true;
  bool final_teeth = true;
  std::string seam_curves = "smooth";
  std::string strategy = "compact";
  std::string split = "straight";
  std::string peel = "across";
  std::string size;  // empty: file units are millimetres
  std::string allowance = "6mm";
  std::string notch_spacing = "5cm";
  std::string page = "a4";
  std::string up = "y";
  std::string symmetry = "auto";
  bool merge_mirror_pairs = true;
  bool split_folds_for_shape = false;
  plushseg::Mirror_pair_merge_options mirror_merge;
  bool place_on_fold = true;
};

// CLI11's NonNegativeNumber prints the largest double in its message; say it plainly.
CLI::Validator non_negative_number(bool infinity_allowed) {
  return CLI::Validator(
      [infinity_allowed](std::string& text) {
        try {
          std::size_t used = 0;
          const double x = std::stod(text, &used);
          if (used == text.size() && x >= 0 && (std::isfinite(x) || infinity_allowed)) return std::string();
        } catch (const std::exception&) {
        }
        return "'" + text + "' is not a non-negative number" + (infinity_allowed ? " (or inf)" : "");
      },
      infinity_allowed ? "NONNEGATIVE|inf" : "NONNEGATIVE");
}
const CLI::Validator non_negative = non_negative_number(false);
const CLI::Validator non_negative_or_infinity = non_negative_number(true);

void add_options(CLI::App& app, Command_line& cl) {
  app.add_option("input", cl.input, "Mesh file: .off, .obj, .ply or .stl")->required();
  app.add_option("-o,--output", cl.output,
                 "Output directory (default: out/<input name>); changed only when the run "
                 "succeeds");
  app.add_option("--stop-after", cl.stop_after,
                 "Last stage to run: seams (candidate seams S), local (every patch developable), "
                 "removal (the seams that are not needed removed: the whole pipeline)")
      ->check(CLI::IsMember({"seams", "local", "removal"}))
      ->capture_default_str();
  app.add_option("--threshold", cl.developable.local.test.threshold,
                 "Developability threshold h: the largest area change a face may have")
      ->check(non_negative)
      ->capture_default_str();
  app.add_option("--tester", cl.tester, "Flattening that tests developability")
      ->check(CLI::IsMember({"lpfb", "arap"}))
      ->capture_default_str();
  app.add_option("--seam-length-weight", cl.developable.arap_run_length_weight,
                 "How hard the ARAP tester holds every seam side at its 3D length (0: free; the "
                 "final flattening equalises them anyway)")
      ->check(non_negative)
      ->capture_default_str();
  app.add_option("--seam-smoothing", cl.developable.local.smoothing_rings,
                 "Local seams are smoothed onto the cheapest path within this many face rings of "
                 "the snapped isoline (0: not smoothed)")
      ->capture_default_str();
  app.add_option("--split", cl.split,
                 "How local seams cut a failing patch: straight (straight lines across its "
                 "layout, peeling the largest piece that passes) or isoline (the paper's)")
      ->check(CLI::IsMember({"straight", "isoline"}))
      ->capture_default_str();
  app.add_option("--peel", cl.peel,
                 "Which way straight cuts run across a failing patch's layout: across its major "
                 "axis (shorter pieces) or along it (gores, for bodies of revolution)")
      ->check(CLI::IsMember({"across", "along"}))
      ->capture_default_str();
  app.add_option("--darts", cl.developable.local.max_darts,
                 "Darts tried on a failing patch before it is cut (0: none)")
      ->capture_default_str();
  app.add_option("--dissolve-scraps", cl.removal.removal.dissolve_scraps,
                 "Share a scrap that no neighbour takes whole out among its neighbours, each "
                 "face to the nearest, where each grown neighbour passes (true/false)")
      ->capture_default_str();
  app.add_option("--scrap-darts", cl.removal.removal.scrap_darts,
                 "Darts with which a scrap no neighbour takes as it is may still be absorbed, "
                 "before it is cut anew with one (0: none)")
      ->capture_default_str();
  app.add_option("--close-crossing-darts", cl.removal.removal.close_crossing_darts,
                 "A scrap whose union with a neighbour is within the threshold but whose layout's "
                 "outline crosses itself where a dart's sides cross is tried again with that dart "
                 "sewn shut, whole or from its tip (true/false)")
      ->capture_default_str();
  app.add_option("--merge-darts", cl.removal.removal.merge_darts,
                 "Darts with which two pieces whose union fails by little may still merge, "
                 "where the darted piece's shape passes (0: none)")
      ->capture_default_str();
  app.add_option("--straight-slits", cl.curves.straight_slits,
                 "With --seam-curves smooth, draw straight not only the darts but the other slits "
                 "inside a piece (a tree of darts between its branches, the cut that opens a tube), "
                 "each given back where its piece no longer passes (true/false)")
      ->capture_default_str();
  app.add_option("--split-necks", cl.split_necks,
                 "After seam removal, cut a branching piece at its neck where both parts keep "
                 "its layout and the shapes gain, the part cut off given to a neighbour where "
                 "their union passes (true/false)")
      ->capture_default_str();
  app.add_option("--final-teeth", cl.final_teeth,
                 "At the end, move the triangles still sticking into a neighbour across, each "
                 "piece relaxed until it passes (true/false)")
      ->capture_default_str();
  app.add_option("--seam-curves", cl.seam_curves,
                 "smooth: the seams between pieces re-traced as smooth curves across the faces, "
                 "the mesh refined along them, where both pieces still pass; edges: every seam "
                 "along the mesh's edges")
      ->check(CLI::IsMember({"smooth", "edges"}))
      ->capture_default_str();
  app.add_option("--neck-gain", cl.splitting.min_gain,
                 "A neck whose part cut off no neighbour takes is cut on its own (a piece more) "
                 "when that lowers the piece's shape defect by at least this share of the "
                 "surface's area; so is a piece its own mirror image along the plane")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--shape-budget", cl.removal.removal.shape_budget,
                 "Seam removal refuses a merge that adds more than this share of the surface's "
                 "area to the pieces' shape defect (area x (1 - solidity / outline ratio)); "
                 "inf: no budget")
      ->check(non_negative_or_infinity)
      ->capture_default_str();
  app.add_option("--reshape-rounds", cl.removal.removal.reshape_rounds,
                 "After seam removal, and again after the final flattening's scraps, rounds in "
                 "which two neighbours are divided anew along a straight chord between corners "
                 "of their outline where that leaves better shapes (0: none)")
      ->capture_default_str();
  app.add_option("--merge-reweight", cl.merge_reweight_rounds,
                 "From seam removal on, the ARAP test goes on from a layout with faces beyond the "
                 "threshold for this many rounds, those faces weighted more: more merges pass, so "
                 "fewer and larger pieces on smooth models (bear 59 -> 49), more scraps on "
                 "low-poly ones, a fifth more time (0: plain ARAP, as for the local seams)")
      ->capture_default_str();
  app.add_flag("--remove-after-reshape", cl.removal.removal.remove_after_reshape,
               "After reshaping, try the merges of the reshaped pieces again, and reshape once more: "
               "fewer pieces, at about twice seam removal's time");
  app.add_option("--min-solidity", cl.removal.shape.min_solidity,
                 "Seam removal makes no piece less solid than this (2D area over its convex "
                 "hull's); 0: no floor")
      ->check(non_negative)
      ->capture_default_str();
  app.add_option("--max-outline-ratio", cl.removal.shape.max_outline_ratio,
                 "Seam removal makes no piece whose outline is longer than this times its convex "
                 "hull's perimeter; inf: no limit")
      ->check(non_negative_or_infinity)
      ->capture_default_str();
  app.add_option("--strategy", cl.strategy,
                 "Seam removal: compact (the merges that keep shapes best first), smallest (the "
                 "smallest piece merges first) or greedy (the paper's, least important segment "
                 "first)")
      ->check(CLI::IsMember({"compact", "greedy", "smallest"}))
      ->capture_default_str();
  app.add_option("--measure", cl.measure,
                 "Area change measure: absolute max|A'-A|/A, or expansion max(A'-A)/A (eq. 9)")
      ->check(CLI::IsMember({"absolute", "expansion"}))
      ->capture_default_str();
  app.add_option("--threads", cl.structural.threads, "Worker threads, 0 = all (results do not "
                                                     "depend on it)")
      ->capture_default_str();
  app.add_option("--max-extrema", cl.structural.extrema.max_count,
                 "Most conformal-factor extrema to join, 0 = floor(sqrt(|V|))")
      ->capture_default_str();
  app.add_option("--weight", cl.composition, "How the edge-weight terms combine")
      ->check(CLI::IsMember({"product", "sum"}))
      ->capture_default_str();
  app.add_option("--alpha", cl.structural.weight.geodesic, "Exponent of the geodesic term Wg")
      ->check(non_negative)
      ->capture_default_str();
  app.add_option("--beta", cl.structural.weight.skeleton, "Exponent of the skeleton term Ws")
      ->check(non_negative)
      ->capture_default_str();
  app.add_option("--gamma", cl.structural.weight.curvature, "Exponent of the curvature term Wc")
      ->check(non_negative)
      ->capture_default_str();
  app.add_flag("--no-skeleton", cl.no_skeleton, "Do not use a skeleton (Ws = 1)");
  app.add_option("--skeleton", cl.skeleton_file,
                 "Your own bones, one per line: x1 y1 z1 x2 y2 z2 (input coordinates, head "
                 "first)")
      ->check(CLI::ExistingFile);
  app.add_option("--seams", cl.seams_file,
                 "Hard seams: chains of input vertex indices, one chain per line")
      ->check(CLI::ExistingFile);
  app.add_option("--labels", cl.labels,
                 "Face labels whose boundaries are hard seams: OBJ materials, OBJ groups, or "
                 "none (PLY files use --ply-label-property unless none)")
      ->check(CLI::IsMember({"material", "group", "none"}))
      ->capture_default_str();
  app.add_option("--ply-label-property", cl.ply_label_property,
                 "Integer face property of a PLY file holding labels")
      ->capture_default_str();
  app.add_flag("--sdf-seams", cl.structural.sdf_seams,
               "Add segmentation seams from CGAL's shape-diameter-function segmentation");
  app.add_option("--sdf-clusters", cl.structural.sdf.clusters, "SDF segmentation clusters")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--size", cl.size,
                 "Largest extent of the toy, e.g. 30cm, 300mm, 12in (default: file units are mm)")
      ->check(plushseg::tool::length_validator());
  app.add_option("--allowance", cl.allowance, "Seam allowance between sewing and cutting line")
      ->check(plushseg::tool::length_validator())
      ->capture_default_str();
  app.add_option("--notch-spacing", cl.notch_spacing, "Notches along every seam about this far apart")
      ->check(plushseg::tool::length_validator())
      ->capture_default_str();
  app.add_option("--page", cl.page, "Paper of patterns.pdf")
      ->check(CLI::IsMember({"a4", "letter"}))
      ->capture_default_str();
  app.add_option("--symmetry", cl.symmetry,
                 "Mirror plane of the toy: auto (found by reflective ICP from its principal axes), off, "
                 "or the input axis x, y or z its normal lies along (refined). report.json gives the plane, "
                 "how far the surface is from mirroring onto itself across it, and how much of the "
                 "layout does. A symmetric toy is cut on one half and its mirror image: each piece has its "
                 "image, drawn once and cut twice")
      ->check(CLI::IsMember({"auto", "off", "x", "y", "z"}))
      ->capture_default_str();
  app.add_option("--merge-mirror-pairs", cl.merge_mirror_pairs,
                 "With a symmetric layout, merge each piece with its mirror image across the centre seam "
                 "where the union passes the test, whole or with a centre dart along the plane: one piece "
                 "cut once instead of two")
      ->capture_default_str();
  app.add_option("--absorb-mirror-pairs", cl.mirror_merge.absorb_into_symmetric_pieces,
                 "With --merge-mirror-pairs, join to each piece that is its own mirror image the mirror pairs "
                 "and such pieces beside it where the union passes the test and keeps its shape: a gusset "
                 "that takes in the two sides it sits between")
      ->capture_default_str();
  app.add_option("--split-unfoldable", cl.mirror_merge.split_unfoldable,
                 "With --merge-mirror-pairs, cut each piece that is its own mirror image but cannot be cut on "
                 "the fold (one half folds over the other, or a deep centre dart leaves a short fold) in two "
                 "along the centre: a mirror pair, drawn once and cut twice")
      ->capture_default_str();
  app.add_option("--split-folds-for-shape", cl.split_folds_for_shape,
                 "With --merge-mirror-pairs, also cut in two along the centre each piece that could go on the "
                 "fold but whose halves are better shaped than the whole by the price of a piece (--neck-gain). "
                 "Off by default: the sheet draws such a piece as its half all the same, and the cut only adds "
                 "a piece to cut and a centre seam to sew")
      ->capture_default_str();
  app.add_option("--place-on-fold", cl.place_on_fold,
                 "With a symmetric layout, draw each piece that straddles the centre and mirrors onto itself "
                 "as its half, to be placed on the fold of the fabric: cut once, half the drawing")
      ->capture_default_str();
  app.add_option("--up", cl.up,
                 "The toy's up axis in the file: grain lines follow it, pictures stand on it")
      ->check(CLI::IsMember({"x", "y", "z", "-x", "-y", "-z"}))
      ->capture_default_str();
  app.add_flag("--timings", cl.timings,
               "Seconds per stage in report.json (which then differs from run to run)");
  app.add_option("--memory-limit", cl.memory_limit,
                 "Megabytes the run may use (default: what is available); larger inputs are "
                 "refused up front")
      ->check(non_negative);
  app.add_option("--target-faces", cl.target_faces,
                 "Find the pieces on a copy simplified to about this many faces (edge collapse), "
                 "then cut the original along them; for large scans (0: off)")
      ->capture_default_str();
  app.add_flag("-q,--quiet", cl.quiet, "No progress display");
  app.set_version_flag("--version", std::string("plushseg ") + PLUSHSEG_VERSION_STRING);
}

template <class Reader>
auto read_text_file(const std::string& path, Reader reader) {
  std::ifstream in(path);
  if (!in) throw plushseg::Input_error(path + ": cannot open the file");
  return reader(in, path);
}

// The largest side of the input's bounding box, in file units (what --size sets).
double input_extent(const plushseg::Prepared_mesh& prepared) {
  const auto points = prepared.mesh.property_map<plushseg::Vertex_index, plushseg::Point_3>("v:input_point").first;
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (plushseg::Vertex_index v : prepared.mesh.vertices())
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], points[v][i]);
      hi[i] = std::max(hi[i], points[v][i]);
    }
  return std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
}

// The largest side of the working mesh's bounding box (its own axes, normalised units): the
// same however the input is turned or scaled.
double working_extent(const plushseg::Prepared_mesh& prepared) {
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (plushseg::Vertex_index v : prepared.mesh.vertices())
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], prepared.mesh.point(v)[i]);
      hi[i] = std::max(hi[i], prepared.mesh.point(v)[i]);
    }
  return std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]}) / prepared.normalization.scale;
}

plushseg::Vector_3 up_axis(const std::string& name) {
  const double sign = name[0] == '-' ? -1 : 1;
  const char axis = name.back();
  return plushseg::Vector_3(axis == 'x' ? sign : 0, axis == 'y' ? sign : 0, axis == 'z' ? sign : 0);
}

// Peak memory of a whole run, from the data meshes (bear, 27.6k faces: 42 MB; armadillo,
// 52k faces: 74 MB) with room to spare: 64 MB + 2 kB per face.
double needed_megabytes(std::size_t faces) { return 64 + 2.0 * static_cast<double>(faces) / 1024; }

// MemAvailable from /proc/meminfo, in MB; 0 if it cannot be read.
double available_megabytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kb = 0;
  std::string unit;
  while (in >> key >> kb >> unit)
    if (key == "MemAvailable:") return kb / 1024;
  return 0;
}

// Says up front, before hours of work, that the input is larger than the memory allows.
void check_memory(const Command_line& cl, std::size_t faces) {
  const double limit = cl.memory_limit > 0 ? cl.memory_limit : available_megabytes();
  const double needed = needed_megabytes(faces);
  if (limit > 0 && needed > limit)
    throw plushseg::Input_error(cl.input + ": " + std::to_string(faces) + " faces need about " +
                                std::to_string(std::lround(needed)) + " MB, but only " +
                                std::to_string(std::lround(limit)) + " MB are available");
}

// "f:patch" from the seams of "e:seam" (--stop-after seams); returns the number of patches.
std::size_t label_seam_patches(plushseg::Surface_mesh& mesh) {
  const auto seams = mesh.property_map<plushseg::Edge_index, bool>("e:seam").first;
  auto patch = mesh.add_property_map<plushseg::Face_index, std::size_t>("f:patch", 0).first;
  return plushseg::label_patches(mesh, seams, patch);
}

int run(Command_line& cl) {
  using clock = std::chrono::steady_clock;
  plushseg::tool::Progress_bar bar(!cl.quiet && ::isatty(STDERR_FILENO));
  const auto progress = bar.callback();

  if (cl.output.empty()) cl.output = (fs::path("out") / fs::path(cl.input).stem()).string();
  cl.structural.use_skeleton = !cl.no_skeleton;
  cl.structural.weight.composition = cl.composition == "sum"
                                         ? plushseg::Appearance_weight_options::Composition::sum
                                         : plushseg::Appearance_weight_options::Composition::product;
  plushseg::Read_options read;
  read.labels = cl.labels == "none"    ? plushseg::Face_label_source::none
                : cl.labels == "group" ? plushseg::Face_label_source::obj_group
                                       : plushseg::Face_label_source::obj_material;
  if (read.labels != plushseg::Face_label_source::none &&
      plushseg::file_extension(cl.input) == "ply")
    read.labels = plushseg::Face_label_source::ply_property;
  read.ply_label_property = cl.ply_label_property;
  cl.structural.label_seams = read.labels != plushseg::Face_label_source::none;
  if (!cl.seams_file.empty())
    cl.structural.seam_chains = read_text_file(cl.seams_file, plushseg::read_vertex_chains);
  if (!cl.skeleton_file.empty())
    cl.structural.user_skeleton = read_text_file(cl.skeleton_file, plushseg::read_skeleton);

  // Stage the outputs first: a directory we cannot write to fails before the work.
  plushseg::io::Output_directory out(cl.output);

  const auto start = clock::now();
  plushseg::internal::report_progress(progress, "load", 0.0);
  plushseg::Prepared_mesh prepared = plushseg::load_mesh(cl.input, read);
  const double load_seconds = std::chrono::duration<double>(clock::now() - start).count();
  check_memory(cl, prepared.mesh.number_of_faces());
  std::optional<plushseg::Mirror_symmetry> symmetry;
  double symmetry_seconds = 0;
  if (cl.symmetry != "off") {
    const auto symmetry_start = clock::now();
    plushseg::Mirror_symmetry_options mirror_options;
    if (cl.symmetry != "auto") {  // the input axis, in the working frame
      const int i = cl.symmetry == "x" ? 0 : cl.symmetry == "y" ? 1 : 2;
      const auto& axes = prepared.normalization.axes;
      mirror_options.start_normals = {plushseg::Vector_3(axes[0][i], axes[1][i], axes[2][i])};
    }
    symmetry = plushseg::find_mirror_symmetry(prepared.mesh, mirror_options);
    symmetry_seconds = std::chrono::duration<double>(clock::now() - symmetry_start).count();
  }
  // A symmetric toy is cut on a symmetric mesh, one half and its mirror image, with the plane
  // a hard seam (as the input's label boundaries are); the kept half's pieces are mirrored
  // at the end (mirror_halves.h). --size is the size of that toy, the one sewn.
  std::optional<plushseg::Mirror_half_report> halves;
  int layout_side = 0;  // the half whose pieces are the layout (mirror_kept_half())
  plushseg::Mirror_pair_merge_result merged_mirror_pairs;
  std::string symmetry_note;
  if (symmetry && !symmetry->symmetric) {
    symmetry_note = "the surface is not symmetric enough: residual over max_residual";
  } else if (symmetry && cl.stop_after == "seams") {
    symmetry_note = "made symmetric only with pieces (--stop-after local or removal)";
  } else if (symmetry) {
    const auto halves_start = clock::now();
    try {
      plushseg::Mirror_half_report counts;
      prepared = plushseg::make_mirror_symmetric(prepared, symmetry->plane, {}, &counts);
      halves = counts;
      cl.structural.label_seams = true;
    } catch (const plushseg::Topology_error& e) {
      symmetry_note = std::string("the halves could not be made into one mesh: ") + e.what();
    }
    symmetry_seconds += std::chrono::duration<double>(clock::now() - halves_start).count();
  }

  // The sheet's scale, known before the pieces are: no piece may be narrower than twice the
  // seam allowance at the size it will be sewn.
  plushseg::io::Sheet_options sheet_options;
  std::string sheet_note;
  if (!cl.size.empty()) {
    sheet_options.millimetres_per_input_unit = *plushseg::tool::parse_length_mm(cl.size) / input_extent(prepared);
  } else if (const double mm = input_extent(prepared); mm < 10 || mm > 5000) {
    // File units taken as millimetres would make a toy nobody can sew (or print).
    sheet_options.millimetres_per_input_unit = 300 / mm;
    std::ostringstream note;
    note << "in file units as millimetres the toy would be " << mm << " mm; drawn 300 mm instead (use --size)";
    sheet_note = note.str();
  }
  sheet_options.allowance = *plushseg::tool::parse_length_mm(cl.allowance);
  sheet_options.place_on_fold = cl.place_on_fold;
  sheet_options.min_fold_share = cl.mirror_merge.min_fold_share;
  sheet_options.notch_spacing = *plushseg::tool::parse_length_mm(cl.notch_spacing);
  const double millimetres_per_working_unit =
      sheet_options.millimetres_per_input_unit / prepared.normalization.scale;
  // The pieces must not depend on how the file is turned: the threshold comes from the extent
  // along the toy's own axes (the working frame), the sheet's scale from the file's axes.
  cl.removal.removal.min_piece_width =
      2 * sheet_options.allowance * working_extent(prepared) / (input_extent(prepared) * millimetres_per_working_unit);

  // Large inputs are segmented on a simplified copy and their pieces carried back.
  std::optional<plushseg::Prepared_mesh> simplified;
  double simplify_seconds = 0;
  if (cl.target_faces > 0 && prepared.mesh.number_of_faces() > cl.target_faces) {
    plushseg::internal::report_progress(progress, "simplification", 0.0);
    plushseg::Simplification_options simplification;
    simplification.target_faces = cl.target_faces;
    const auto simplification_start = clock::now();
    simplified = plushseg::simplify_mesh(prepared, simplification);
    simplify_seconds = std::chrono::duration<double>(clock::now() - simplification_start).count();
  }
  plushseg::Prepared_mesh& segmented = simplified ? *simplified : prepared;
  plushseg::Structural_seam_options segmented_options = cl.structural;
  if (simplified) segmented_options.seam_chains.clear();  // on the original only: its numbering

  plushseg::Structural_seams seams;
  try {
    seams = plushseg::generate_structural_seams(segmented, segmented_options, progress);
  } catch (const plushseg::Input_error& e) {
    // Seam chains and skeletons are inputs too; name the file they came from.
    const std::string source = !cl.seams_file.empty() ? cl.seams_file : cl.input;
    throw plushseg::Input_error(source + ": " + e.what());
  }
  // S, for stages.png (with a simplified copy: the pieces carried over to the original).
  std::vector<bool> initial_seams;
  const auto keep_initial_seams = [&initial_seams](const plushseg::Surface_mesh& m) {
    const auto s = m.property_map<plushseg::Edge_index, bool>("e:seam").first;
    initial_seams.assign(m.number_of_edges(), false);
    for (plushseg::Edge_index e : m.edges()) initial_seams[e] = s[e];
  };
  if (!simplified) keep_initial_seams(prepared.mesh);
  std::size_t patches = 0;
  std::size_t report_pieces_before_removal = 0, removed_pieces = 0;
  plushseg::Local_seam_result developable;
  const bool local = cl.stop_after != "seams";
  const bool removal = cl.stop_after == "removal";
  std::vector<plushseg::Flattened_patch> pieces;
  plushseg::Seam_removal_result removed;
  plushseg::Seam_straightening_result straightened;
  plushseg::Outline_teeth_result teeth;
  plushseg::Piece_splitting_result necks;
  plushseg::Seam_curve_result curves;
  plushseg::Final_flattening_result scraps_before_curves;  // absorb_scraps()
  plushseg::Final_flattening_result finalized;
  // The options of the stages that merge, and of every one after them: the re-weighting asked
  // for (--merge-reweight) on top of the local seams' own.
  plushseg::Developable_patch_options merging;
  if (local) {
    cl.developable.tester = cl.tester == "arap" ? plushseg::Tester_kind::arap : plushseg::Tester_kind::lpfb;
    cl.developable.local.test.measure = cl.measure == "expansion" ? plushseg::Area_measure::expansion
                                                                  : plushseg::Area_measure::absolute;
    cl.developable.local.threads = cl.structural.threads;
    cl.developable.local.split =
        cl.split == "isoline" ? plushseg::Split_method::isoline : plushseg::Split_method::straight;
    cl.developable.local.peel =
        cl.peel == "along" ? plushseg::Peel_direction::along : plushseg::Peel_direction::across;
    developable = plushseg::generate_developable_patches(segmented, seams, cl.developable, progress);
    merging = cl.developable;
    merging.arap.reweight_rounds = std::max(merging.arap.reweight_rounds, cl.merge_reweight_rounds);
    if (removal) {
      cl.removal.strategy = cl.strategy == "greedy"     ? plushseg::Strategy_kind::greedy
                            : cl.strategy == "smallest" ? plushseg::Strategy_kind::smallest
                                                        : plushseg::Strategy_kind::compact;
      cl.removal.removal.threads = cl.structural.threads;
      report_pieces_before_removal = developable.patches.size();
      // Takes the pieces; the counts stay in `developable` for the report.
      removed = plushseg::remove_unneeded_seams(segmented, seams, std::move(developable),
                                                merging, cl.removal, progress);
      pieces = std::move(removed.pieces);
      removed_pieces = pieces.size();
    } else {
      pieces = std::move(developable.patches);
    }
  } else {
    patches = label_seam_patches(segmented.mesh);
  }
  Json simplification_report;
  std::vector<plushseg::Stage_timing> simplification_timings;
  if (simplified) {
    plushseg::Structural_seams carried = plushseg::transfer_seams(prepared, *simplified, seams, cl.structural);
    simplification_report = {{"target_faces", cl.target_faces},
                              {"faces", simplified->mesh.number_of_faces()},
                              {"pieces_found", local ? pieces.size() : patches},
                              {"extrema", seams.extrema.size()},
                              {"bones", seams.skeleton.bones.size()}};
    for (const plushseg::Stage_timing& t : seams.timings)
      simplification_timings.push_back({"simplified copy: " + t.stage, t.seconds});
    seams = std::move(carried);
    keep_initial_seams(prepared.mesh);
    simplified.reset();  // the original is the one cut from here on
    pieces.clear();
    if (local) {
      // The original's finer surface may fail where the copy passed: test and split again.
      developable = plushseg::generate_developable_patches(prepared, seams, cl.developable, progress);
      simplification_report["pieces_on_original"] = developable.patches.size();
      if (removal) {
        // …and merge again what the splits made needlessly small.
        plushseg::Seam_removal_result merged = plushseg::remove_unneeded_seams(
            prepared, seams, std::move(developable), merging, cl.removal, progress);
        pieces = std::move(merged.pieces);
        removed.removed_segments += merged.removed_segments;
        removed_pieces = pieces.size();
      } else {
        pieces = std::move(developable.patches);
      }
    } else {
      patches = label_seam_patches(prepared.mesh);
      simplification_report["pieces_on_original"] = patches;
    }
  }
  plushseg::Surface_mesh& mesh = prepared.mesh;
  auto seam_map = mesh.property_map<plushseg::Edge_index, bool>("e:seam").first;
  auto patch = mesh.add_property_map<plushseg::Face_index, std::size_t>("f:patch", 0).first;
  if (local) {
    if (removal) {
      plushseg::Seam_straightening_options straightening;
      straightening.threads = cl.structural.threads;
      straightened =
          plushseg::straighten_piece_seams(prepared, seams, pieces, merging, straightening, {}, &teeth);
      if (cl.split_necks) {
        cl.splitting.small_piece_faces = cl.removal.removal.small_piece_faces;
        cl.splitting.small_piece_area = cl.removal.removal.small_piece_area;
        cl.splitting.min_piece_width = cl.removal.removal.min_piece_width;
        necks = plushseg::split_branching_pieces(prepared, seams, pieces, merging, cl.splitting);
      }
    }
    plushseg::Final_flattening_options final_options;
    if (!removal) final_options.small_piece_faces = 0;  // local seams' pieces as they are, sewable
    final_options.threads = cl.structural.threads;
    if (removal) final_options.min_piece_width = cl.removal.removal.min_piece_width;
    final_options.scrap_darts = cl.removal.removal.scrap_darts;
    final_options.reshape_rounds = cl.removal.removal.reshape_rounds;
    if (!removal || !cl.final_teeth) final_options.teeth_reweight_rounds = 0;
    final_options.dissolve_scraps = cl.removal.removal.dissolve_scraps;
    final_options.close_crossing_darts = cl.removal.removal.close_crossing_darts;
    if (removal && cl.seam_curves == "smooth") {  // local seams' pieces stay as the paper's stage left them
      // The scraps first, so that the curves are traced along the seams that stay.
      scraps_before_curves = plushseg::absorb_scraps(prepared, seams, pieces, merging, final_options);
      curves = plushseg::smooth_piece_seams(prepared, seams, pieces, merging, cl.curves, cl.structural.threads);
      initial_seams.resize(mesh.number_of_edges(), false);  // the refinement's edges were no seams
    }
    finalized = plushseg::finalize_flattening(prepared, seams, pieces, merging, final_options);
    if (halves) {
      const auto mirror_start = clock::now();
      const plushseg::Mirror_half_remap remap = plushseg::mirror_kept_half(prepared, symmetry->plane, pieces);
      layout_side = remap.layout_side;
      std::vector<std::size_t> unmerged_piece(mesh.number_of_faces());  // each face's piece before the merges
      for (std::size_t k = 0; k < pieces.size(); ++k)
        for (plushseg::Face_index f : pieces[k].faces) unmerged_piece[f] = k;
      if (cl.merge_mirror_pairs && removal) {  // local seams' pieces stay as that stage left them
        plushseg::Mirror_pair_merge_options mirror_merge = cl.mirror_merge;
        if (cl.split_folds_for_shape)
          mirror_merge.split_gain = cl.splitting.min_gain;  // a cut along the plane priced as one at a neck
        merged_mirror_pairs = plushseg::merge_mirror_pairs(prepared, pieces, merging, final_options, mirror_merge);
      }
      std::vector<bool> carried(mesh.number_of_edges(), false);
      for (std::size_t e = 0; e < initial_seams.size() && e < remap.edge.size(); ++e)
        if (initial_seams[e])
          for (plushseg::Edge_index image : {remap.edge[e], remap.mirror_edge[e]})
            if (image != plushseg::Edge_index()) carried[image] = true;
      initial_seams = std::move(carried);
      // The scraps left, by their faces: the kept half's and their images.
      std::vector<plushseg::Scrap_left> scraps;
      for (const plushseg::Scrap_left& left : finalized.scraps_left) {
        if (left.faces.empty() || remap.face[left.faces.front()] == plushseg::Face_index()) continue;
        for (const auto* image : {&remap.face, &remap.mirror_face}) {
          plushseg::Scrap_left carried = left;
          for (plushseg::Face_index& f : carried.faces) f = (*image)[f];
          if (left.neighbour_face != plushseg::Face_index()) carried.neighbour_face = (*image)[left.neighbour_face];
          scraps.push_back(std::move(carried));
        }
      }
      finalized.scraps_left = std::move(scraps);
      std::vector<plushseg::Vertex_index> extrema;  // the kept half's
      for (plushseg::Vertex_index v : seams.extrema)
        if (remap.vertex[v] != plushseg::Vertex_index()) extrema.push_back(remap.vertex[v]);
      seams.extrema = std::move(extrema);
      plushseg::internal::label_faces_by_piece(mesh, pieces);  // the rebuilt mesh's maps
      seam_map = mesh.property_map<plushseg::Edge_index, bool>("e:seam").first;
      patch = mesh.property_map<plushseg::Face_index, std::size_t>("f:patch").first;
      // A scrap the mirror merges joined to a larger piece is no longer left. (Its faces are
      // the absorption's: the outline teeth moved since may have shifted a few.)
      scraps.clear();
      for (plushseg::Scrap_left& left : finalized.scraps_left) {
        const std::size_t was = unmerged_piece[left.faces.front()];
        const auto& now = pieces[patch[left.faces.front()]].faces;
        if (std::all_of(now.begin(), now.end(), [&](plushseg::Face_index f) { return unmerged_piece[f] == was; }))
          scraps.push_back(std::move(left));
      }
      finalized.scraps_left = std::move(scraps);
      symmetry_seconds += std::chrono::duration<double>(clock::now() - mirror_start).count();
    }
    patches = pieces.size();
  }
  std::vector<std::size_t> face_piece(mesh.number_of_faces(), 0);  // for the pictures and the symmetry
  for (std::size_t k = 0; k < pieces.size(); ++k)
    for (plushseg::Face_index f : pieces[k].faces) face_piece[f] = k;
  const auto write_start = clock::now();
  {
    auto file = out.create("seams.polylines.txt");
    plushseg::io::write_seam_polylines(file, mesh, seam_map);
    if (!file) throw std::runtime_error("cannot write seams.polylines.txt");
  }
  {
    auto file = out.create("segmentation.ply");
    plushseg::io::write_segmentation_ply(file, prepared, patch);
    if (!file) throw std::runtime_error("cannot write segmentation.ply");
  }
  plushseg::io::Pattern_sheet sheet;
  plushseg::Pattern_check check;
  std::size_t pdf_pages = 0;
  const plushseg::io::Page_format page = plushseg::io::page_format(cl.page);
  sheet_options.page_width = page.printable_width();
  sheet_options.up = up_axis(cl.up);
  if (local) {
    {
      auto file = out.create("patterns.obj");
      plushseg::io::write_patterns_obj(file, prepared, pieces, 1.0 / prepared.normalization.scale);
      if (!file) throw std::runtime_error("cannot write patterns.obj");
    }
    plushseg::internal::report_progress(progress, "pattern sheet", 0.0);
    auto seam_vertices = mesh.property_map<plushseg::Vertex_index, bool>("v:seam").first;
    check = plushseg::check_patterns(mesh, seam_map, seam_vertices, pieces);
    sheet = plushseg::io::make_pattern_sheet(prepared, pieces, sheet_options);
    const double pages = sheet.width * sheet.height / (page.printable_width() * page.printable_height());
    if (pages > 2000)
      throw plushseg::Input_error("at --size " + cl.size + " the sheet would fill about " +
                                  std::to_string(std::lround(pages)) + " pages; choose a smaller --size");
    const std::string title = fs::path(cl.input).stem().string();
    {
      auto file = out.create("patterns.svg");
      plushseg::io::write_sheet_svg(file, sheet, title);
      if (!file) throw std::runtime_error("cannot write patterns.svg");
    }
    {
      auto file = out.create("patterns.pdf");
      pdf_pages = plushseg::io::write_sheet_pdf(file, sheet, page, title);
      if (!file) throw std::runtime_error("cannot write patterns.pdf");
    }
    plushseg::internal::report_progress(progress, "pictures", 0.0);
    std::ostringstream caption;
    caption << title << ": " << sheet.pieces.size() << " pattern pieces, " << sheet.pieces_to_cut
            << " to cut, largest extent " << std::lround(sheet_options.millimetres_per_input_unit * input_extent(prepared))
            << " mm";
    {
      auto file = out.create("preview.png");
      plushseg::io::write_preview_png(file, prepared, face_piece, sheet, sheet_options.up, caption.str());
      if (!file) throw std::runtime_error("cannot write preview.png");
    }
    {
      auto file = out.create("stages.png");
      plushseg::io::write_stages_png(file, prepared, seams.extrema, initial_seams, face_piece, sheet,
                                     sheet_options.up, title + " (as in the paper's Figure 9)");
      if (!file) throw std::runtime_error("cannot write stages.png");
    }
  }
  const double write_seconds = std::chrono::duration<double>(clock::now() - write_start).count();

  Json report;
  report["plushseg_version"] = PLUSHSEG_VERSION_STRING;
  report["input"] = {{"path", cl.input},
                     {"vertices", prepared.report.input_vertices},
                     {"faces", prepared.report.input_faces}};
  report["preparation"] = plushseg::tool::preparation_json(prepared.report);
  report["stop_after"] = cl.stop_after;
  if (!simplification_report.is_null()) report["simplification"] = simplification_report;
  report["parameters"] = plushseg::tool::structural_parameters_json(cl.structural);
  report["structural_seams"] = plushseg::tool::structural_seams_json(seams, mesh, prepared.normalization);
  report["patches"] = patches;
  if (symmetry) {
    std::optional<plushseg::Layout_symmetry> layout;
    if (local) {
      const auto layout_start = clock::now();
      layout = plushseg::measure_layout_symmetry(mesh, plushseg::mirror_faces(mesh, symmetry->plane), face_piece,
                                                 pieces.size());
      symmetry_seconds += std::chrono::duration<double>(clock::now() - layout_start).count();
    }
    report["symmetry"] = plushseg::tool::symmetry_json(cl.symmetry, *symmetry, layout ? &*layout : nullptr,
                                                       merged_mirror_pairs,
                                                       halves ? &*halves : nullptr, layout_side, symmetry_note,
                                                       prepared.normalization);
  } else {
    report["symmetry"] = {{"mode", "off"}};
  }
  if (local) {
    const auto measures = plushseg::io::measure_pieces(prepared, pieces, 1.0 / prepared.normalization.scale);
    report["local_seams"] = plushseg::tool::local_seams_json(developable, cl.developable, seams.sliver_seam_edges);
    if (removal) {
      report["seam_removal"] = plushseg::tool::seam_removal_json(removed, report_pieces_before_removal,
                                                                 removed_pieces);
      report["seam_removal"]["arap_reweight_rounds"] = cl.merge_reweight_rounds;
      report["seam_straightening"] = plushseg::tool::seam_straightening_json(straightened);
      report["outline_teeth"] = plushseg::tool::outline_teeth_json(teeth);
      report["neck_splitting"] = plushseg::tool::piece_splitting_json(necks);
    }
    if (removal && cl.seam_curves == "smooth") {
      report["scraps_before_curves"] = plushseg::tool::scrap_absorption_json(scraps_before_curves);
      report["seam_curves"] = plushseg::tool::seam_curves_json(curves);
    }
    report["final_flattening"] = plushseg::tool::final_flattening_json(finalized, check, pieces);
    const plushseg::tool::Piece_units units{millimetres_per_working_unit, sheet_options.allowance};
    report["pieces"] = plushseg::tool::pieces_json(pieces, measures, check, cl.developable, units);
    report["sheet"] = plushseg::tool::sheet_json(sheet, sheet_options, page, pdf_pages);
    if (!sheet_note.empty()) report["sheet"]["note"] = sheet_note;
  }
  std::vector<plushseg::Stage_timing> timings{{"load and prepare", load_seconds}};
  if (!simplification_timings.empty()) {
    timings.push_back({"simplification", simplify_seconds});
    timings.insert(timings.end(), simplification_timings.begin(), simplification_timings.end());
  }
  timings.insert(timings.end(), seams.timings.begin(), seams.timings.end());
  if (symmetry) timings.push_back({"symmetry", symmetry_seconds});
  timings.push_back({"write outputs", write_seconds});
  if (cl.timings) report["seconds"] = plushseg::tool::timings_json(timings);
  {
    auto file = out.create("report.json");
    file << report.dump(2) << '\n';
    if (!file) throw std::runtime_error("cannot write report.json");
  }
  out.commit(all_outputs);
  bar.clear();
  // The outputs are written either way (a person may still cut from them), but a pattern that
  // breaks a promise says so where it is seen, not only in report.json.
  if (const std::string broken = check.broken_promise(); local && !broken.empty())
    std::fprintf(stderr, "plushseg: warning: the pattern fails its checks: %s (see report.json)\n", broken.c_str());
  return success;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"plushseg: cut a toy's triangle mesh into plush sewing-pattern pieces"};
  Command_line cl;
  add_options(app, cl);
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --version
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "plushseg: %s (see plushseg --help)\n", e.what());
    return usage;
  }
  try {
    return run(cl);
  } catch (const plushseg::Input_error& e) {
    std::fprintf(stderr, "plushseg: %s\n", e.what());
    return bad_input;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "plushseg: out of memory\n");
    return failure;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "plushseg: %s\n", e.what());
    return failure;
  }
}
