// SPDX-License-Identifier: GPL-3.0-or-later
//
// The sewing sheet: pieces at true size, seam allowance, notches, pairs, packing, the SVG and
// the tiled PDF; and the final flattening's seam lengths on every data mesh.
#include "test_meshes.h"

#include <plushseg/pipeline.h>
#include <plushseg_io/model_pictures.h>
#include <plushseg_io/pattern_sheet.h>
#include <plushseg_io/sheet_drawing.h>
#include <plushseg_io/sheet_labels.h>

#include <gtest/gtest.h>
#include <libxml/parser.h>
#include <libxml/tree.h>

#include <map>
#include <set>

namespace plushseg {
namespace {

using test::Temporary_directory;

// A box of sides `size` (file units), each face an n × n grid of rectangles split in two,
// with one OBJ material per face.
std::string box_obj(const std::array<double, 3>& size, int n) {
  std::ostringstream obj;
  std::map<std::array<long, 3>, int> index;
  std::vector<std::array<long, 3>> points;
  auto vertex = [&](std::array<long, 3> p) {
    const auto [it, fresh] = index.emplace(p, static_cast<int>(points.size()) + 1);
    if (fresh) points.push_back(p);
    return it->second;
  };
  std::ostringstream faces;
  for (int axis = 0; axis < 3; ++axis)
    for (int high = 0; high < 2; ++high) {
      faces << "usemtl face" << axis << high << "\n";
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          std::array<int, 4> q;
          const int corners[4][2] = {{i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j + 1}};
          for (int c = 0; c < 4; ++c) {
            std::array<long, 3> p{};
            p[axis] = high * n;
            p[u] = corners[c][0];
            p[v] = corners[c][1];
            q[c] = vertex(p);
          }
          if (high) {  // outward normals: +axis side counter-clockwise seen from outside
            faces << "f " << q[0] << ' ' << q[1] << ' ' << q[2] << "\nf " << q[0] << ' ' << q[2] << ' ' << q[3] << "\n";
          } else {
            faces << "f " << q[0] << ' ' << q[2] << ' ' << q[1] << "\nf " << q[0] << ' ' << q[3] << ' ' << q[2] << "\n";
          }
        }
    }
  for (const auto& p : points) obj << "v " << p[0] * size[0] / n << ' ' << p[1] * size[1] / n << ' ' << p[2] * size[2] / n << "\n";
  obj << faces.str();
  return obj.str();
}

// A cube of side `side`, as box_obj().
std::string cube_obj(double side, int n) { return box_obj({side, side, side}, n); }

// The whole pipeline and the sheet, as the tool runs them.
struct Sheet_run {
  Prepared_mesh prepared;
  Structural_seams structural;
  std::vector<Flattened_patch> pieces;
  Final_flattening_result final;
  Pattern_check check;
  io::Pattern_sheet sheet;
};

Sheet_run make_sheet(const std::string& path, const io::Sheet_options& options, const Read_options& read = {}) {
  Sheet_run run;
  run.prepared = load_mesh(path, read);
  Structural_seam_options structural;
  structural.label_seams = read.labels != Face_label_source::none;
  run.structural = generate_structural_seams(run.prepared, structural);
  Developable_patch_options patches;
  Local_seam_result developable = generate_developable_patches(run.prepared, run.structural, patches);
  Seam_removal_result removed =
      remove_unneeded_seams(run.prepared, run.structural, std::move(developable), patches);
  run.pieces = std::move(removed.pieces);
  run.final = finalize_flattening(run.prepared, run.structural, run.pieces, patches);
  Surface_mesh& mesh = run.prepared.mesh;
  run.check = check_patterns(mesh, mesh.property_map<Edge_index, bool>("e:seam").first,
                             mesh.property_map<Vertex_index, bool>("v:seam").first, run.pieces);
  run.sheet = io::make_pattern_sheet(run.prepared, run.pieces, options);
  return run;
}

double distance_to_polygon(const Point_2& q, const std::vector<Point_2>& polygon) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < polygon.size(); ++i)
    best = std::min(best, CGAL::squared_distance(q, Kernel::Segment_2(polygon[i], polygon[(i + 1) % polygon.size()])));
  return std::sqrt(best);
}

double area(const std::vector<Point_2>& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    a += p[i].x() * p[(i + 1) % p.size()].y() - p[(i + 1) % p.size()].x() * p[i].y();
  return a / 2;
}

const io::Sheet_seam_side* find_side(const io::Pattern_sheet& sheet, const std::string& label) {
  for (const auto& piece : sheet.pieces)
    for (const auto& side : piece.seams)
      if (side.label == label) return &side;
  return nullptr;
}

// Both sides of every seam carry their notches at the same arc lengths: one side's from its
// start are the other's from its end (the sides run in opposite directions).
void expect_matching_notches(const io::Pattern_sheet& sheet) {
  std::size_t pairs = 0;
  for (const auto& piece : sheet.pieces)
    for (const auto& side : piece.seams) {
      if (side.dart) {  // a dart is marked by its fold line and tip, not notched
        EXPECT_TRUE(side.notch_arc.empty()) << side.label;
        continue;
      }
      for (const std::string& label : side.partners) {
        const io::Sheet_seam_side* other = find_side(sheet, label);
        ASSERT_NE(other, nullptr) << side.label << " -> " << label;
        ASSERT_EQ(side.notch_arc.size(), other->notch_arc.size()) << side.label << " / " << label;
        std::vector<double> mine = side.notch_arc, theirs;
        mine.push_back(side.length);
        theirs.push_back(0);
        for (double s : other->notch_arc) theirs.push_back(other->length - s);
        std::sort(theirs.begin(), theirs.end());
        for (std::size_t i = 0; i < mine.size(); ++i)
          EXPECT_NEAR(mine[i], theirs[i], 0.005 * side.length + 1e-6) << side.label << " / " << label;
        ++pairs;
      }
    }
  EXPECT_GT(pairs, 0u);
}

TEST(PatternSheet, CubeGivesSixSquaresWithExactAllowance) {
  Temporary_directory dir;
  Read_options read;
  read.labels = Face_label_source::obj_material;
  io::Sheet_options options;  // file units are millimetres
  options.allowance = 6;
  options.notch_spacing = 50;
  const Sheet_run run = make_sheet(dir.write("cube.obj", cube_obj(100, 6)), options, read);
  const io::Pattern_sheet& sheet = run.sheet;
  EXPECT_EQ(run.pieces.size(), 6u);
  EXPECT_EQ(sheet.pieces_to_cut, 6u);
  // Congruent squares are drawn once and cut six times.
  ASSERT_EQ(sheet.pieces.size(), 1u);
  const io::Sheet_piece& square = sheet.pieces.front();
  EXPECT_EQ(square.copies, 6);
  EXPECT_EQ(square.also.size(), 5u);
  EXPECT_NEAR(area(square.sewing), 100.0 * 100.0, 1e-6 * 1e4);
  EXPECT_NEAR(square.area, 1e4, 1e-6 * 1e4);
  // Rotated to its smallest box: axis-aligned, 100 × 100.
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const Point_2& p : square.sewing) {
    x0 = std::min(x0, p.x());
    x1 = std::max(x1, p.x());
    y0 = std::min(y0, p.y());
    y1 = std::max(y1, p.y());
  }
  EXPECT_NEAR(x1 - x0, 100, 1e-6);
  EXPECT_NEAR(y1 - y0, 100, 1e-6);
  // Four sides, each 100 long, sewn to sides of the other squares.
  ASSERT_EQ(square.seams.size(), 4u);
  for (const auto& side : square.seams) {
    EXPECT_NEAR(side.length, 100, 1e-6);
    EXPECT_NEAR(side.length_3d, 100, 1e-6);  // the working copy is rounded to 2^-32
    EXPECT_FALSE(side.dart);
    EXPECT_FALSE(side.partners.empty()) << side.label;
    ASSERT_EQ(side.notch_arc.size(), 2u);  // at the corner and halfway
    EXPECT_NEAR(side.notch_arc[0], 0, 1e-9);
    EXPECT_NEAR(side.notch_arc[1], 50, 1e-6);
  }
  EXPECT_EQ(square.notches.size(), 8u);
  // The cutting line is the sewing line offset by exactly the allowance: every point of it is
  // 6 mm from the square, and its area is the rounded square's s² + 4·s·a + π·a².
  ASSERT_EQ(square.cutting.size(), 1u);
  for (const Point_2& p : square.cutting.front()) EXPECT_NEAR(distance_to_polygon(p, square.sewing), 6.0, 0.025);
  const double rounded = 1e4 + 4 * 100 * 6 + M_PI * 36;
  EXPECT_NEAR(area(square.cutting.front()), rounded, 2e-4 * rounded);
  EXPECT_LT(sheet.worst_mismatch, 1e-6);
  expect_matching_notches(sheet);
  // Room for everything: the name, the cut count, "(also …)", the grain label and all four seam
  // labels at full size, each at its side's middle.
  const std::vector<io::Sheet_label> labels = io::place_piece_labels(square, io::sheet_text_measure());
  ASSERT_EQ(labels.size(), 8u);
  std::set<int> sides;
  for (const io::Sheet_label& l : labels) {
    EXPECT_GT(l.width, 0);
    EXPECT_GT(l.height, 0);
    if (l.side < 0) continue;
    sides.insert(l.side);
    const io::Sheet_seam_side& side = square.seams[static_cast<std::size_t>(l.side)];
    EXPECT_NEAR(l.size, io::Sheet_label_options().seam_size, 1e-12);
    EXPECT_NEAR(distance_to_polygon(l.at, square.sewing), io::Sheet_label_options().inset, 1e-6);
    EXPECT_NEAR(CGAL::squared_distance(l.at, CGAL::midpoint(side.line.front(), side.line.back())),
                std::pow(io::Sheet_label_options().inset, 2), 1e-6);
  }
  EXPECT_EQ(sides.size(), 4u);
}

TEST(PatternSheet, TriceratopsSheetIsSewableAndItsFilesAreRight) {
  io::Sheet_options options;
  options.millimetres_per_input_unit = 1;
  const Sheet_run run = make_sheet(test::data_path("triceratops.off"), options);
  const io::Pattern_sheet& sheet = run.sheet;
  EXPECT_EQ(run.check.flipped_faces, 0u);
  EXPECT_EQ(run.check.self_overlapping_pieces, 0u);
  EXPECT_LT(run.check.worst_seam_mismatch, 0.005);
  EXPECT_LT(sheet.worst_mismatch, 0.005);
  EXPECT_NEAR(sheet.worst_mismatch, run.check.worst_seam_mismatch, 1e-9);
  EXPECT_TRUE(io::pieces_are_disjoint(sheet));
  expect_matching_notches(sheet);
  // Its pieces are a few millimetres wide here, with many short sides and darts: the labels
  // that are drawn never cover each other, and each dart is named once.
  const io::Text_measure measure = io::sheet_text_measure();
  std::size_t darts = 0, dart_labels = 0, labelled = 0, sides = 0;
  for (const auto& piece : sheet.pieces) {
    const std::vector<io::Sheet_label> labels = io::place_piece_labels(piece, measure);
    ASSERT_GE(labels.size(), 2u);  // name and cut count always
    for (std::size_t i = 0; i < labels.size(); ++i) {
      for (std::size_t j = i + 1; j < labels.size(); ++j)
        if (labels[i].side >= 0 || labels[j].side >= 0)
          EXPECT_FALSE(io::labels_overlap(labels[i], labels[j])) << piece.name << ": " << labels[i].text << " / " << labels[j].text;
      if (labels[i].side >= 0) {
        ++labelled;
        dart_labels += piece.seams[static_cast<std::size_t>(labels[i].side)].dart;
      }
    }
    for (const auto& side : piece.seams) darts += side.dart, sides += !side.dart;
  }
  EXPECT_GT(darts, 0u);
  EXPECT_LE(2 * dart_labels, darts);
  EXPECT_GT(labelled, 0u);
  // Every piece is cut: drawn ones count their copies, and every final piece maps to one.
  std::size_t cut = 0;
  for (const auto& piece : sheet.pieces) cut += static_cast<std::size_t>(piece.copies);
  EXPECT_EQ(cut, run.pieces.size());
  EXPECT_EQ(sheet.pieces_to_cut, run.pieces.size());
  ASSERT_EQ(sheet.drawn_as.size(), run.pieces.size());
  // Labels: each side's partners name it back (through a copy's drawn piece).
  for (const auto& piece : sheet.pieces)
    for (const auto& side : piece.seams)
      for (const std::string& label : side.partners) {
        const io::Sheet_seam_side* other = find_side(sheet, label);
        ASSERT_NE(other, nullptr);
        EXPECT_NE(std::find(other->partners.begin(), other->partners.end(), side.label), other->partners.end());
      }
  // Everything inside the sheet, which is as large as what is on it.
  double x1 = 0, y1 = 0;
  for (const auto& piece : sheet.pieces) {
    EXPECT_GE(piece.min_x, 0);
    EXPECT_GE(piece.min_y, 0);
    x1 = std::max(x1, piece.max_x);
    y1 = std::max(y1, piece.max_y);
    for (const auto& cut_line : piece.cutting)
      for (const Point_2& p : cut_line) EXPECT_TRUE(p.x() >= piece.min_x && p.x() <= piece.max_x);
  }
  x1 = std::max(x1, sheet.check_square.x() + sheet.check_size);
  y1 = std::max(y1, sheet.check_square.y() + sheet.check_size);
  EXPECT_LE(x1, sheet.width);
  EXPECT_LE(y1, sheet.height);
  EXPECT_LT(sheet.width - x1, 30.0);
  EXPECT_LT(sheet.height - y1, 30.0);

  // The SVG is XML, sized in millimetres as the sheet.
  std::ostringstream svg;
  io::write_sheet_svg(svg, sheet, "triceratops");
  const std::string text = svg.str();
  xmlDocPtr doc = xmlReadMemory(text.data(), static_cast<int>(text.size()), "patterns.svg", nullptr, XML_PARSE_NONET);
  ASSERT_NE(doc, nullptr);
  xmlNodePtr root = xmlDocGetRootElement(doc);
  ASSERT_NE(root, nullptr);
  EXPECT_STREQ(reinterpret_cast<const char*>(root->name), "svg");
  auto attribute = [&](const char* name) {
    xmlChar* value = xmlGetProp(root, reinterpret_cast<const xmlChar*>(name));
    std::string out = value ? reinterpret_cast<const char*>(value) : "";
    xmlFree(value);
    return out;
  };
  const std::string width = attribute("width"), height = attribute("height");
  xmlFreeDoc(doc);
  ASSERT_GE(width.size(), 3u);
  EXPECT_EQ(width.substr(width.size() - 2), "mm");
  EXPECT_EQ(height.substr(height.size() - 2), "mm");
  EXPECT_NEAR(std::stod(width), sheet.width, 1e-3);
  EXPECT_NEAR(std::stod(height), sheet.height, 1e-3);

  // The PDF has the page map and one page per tile that carries something.
  for (const char* paper : {"a4", "letter"}) {
    const io::Page_format page = io::page_format(paper);
    const io::Sheet_tiling tiling = io::tile_sheet(sheet, page);
    EXPECT_EQ(tiling.columns, static_cast<int>(std::ceil(sheet.width / page.printable_width())));
    EXPECT_EQ(tiling.rows, static_cast<int>(std::ceil(sheet.height / page.printable_height())));
    std::ostringstream pdf;
    const std::size_t pages = io::write_sheet_pdf(pdf, sheet, page, "triceratops");
    EXPECT_EQ(pages, 1 + tiling.printed_tiles());
    const std::string bytes = pdf.str();
    EXPECT_EQ(bytes.rfind("%PDF-", 0), 0u);
    std::size_t page_objects = 0;
    for (std::size_t at = bytes.find("/Type /Page"); at != std::string::npos; at = bytes.find("/Type /Page", at + 1))
      page_objects += bytes.compare(at, 12, "/Type /Pages") != 0;
    EXPECT_EQ(page_objects, pages) << paper;
  }
  EXPECT_THROW(io::page_format("a5"), Invalid_argument);

  // The pictures are PNG files.
  std::vector<std::size_t> face_piece(run.prepared.mesh.number_of_faces(), 0);
  for (std::size_t k = 0; k < run.pieces.size(); ++k)
    for (Face_index f : run.pieces[k].faces) face_piece[f] = k;
  std::ostringstream png;
  io::write_preview_png(png, run.prepared, face_piece, sheet, Vector_3(0, 1, 0), "triceratops");
  EXPECT_EQ(png.str().substr(1, 3), "PNG");
}

// A right prism over a scalene triangle, `n` subdivisions per edge and along its height,
// one material per face: its two end caps, seen from outside, are mirror images.
std::string prism_obj(int n) {
  const Point_3 a(0, 0, 0), b(80, 0, 0), c(20, 50, 0);
  const Vector_3 height(0, 0, 100);
  std::map<std::array<long, 3>, int> index;
  std::ostringstream vertices, faces;
  int count = 0;
  auto vertex = [&](const Point_3& p) {
    const std::array<long, 3> key{std::lround(p.x() * 1e6), std::lround(p.y() * 1e6), std::lround(p.z() * 1e6)};
    const auto [it, fresh] = index.emplace(key, count + 1);
    if (fresh) {
      ++count;
      vertices << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << "\n";
    }
    return it->second;
  };
  auto lattice = [&](int i, int j, bool top) {
    return vertex(a + (i / double(n)) * (b - a) + (j / double(n)) * (c - a) + (top ? height : Vector_3(0, 0, 0)));
  };
  for (int top = 0; top < 2; ++top) {
    faces << "usemtl cap" << top << "\n";
    for (int i = 0; i < n; ++i)
      for (int j = 0; i + j < n; ++j) {
        std::array<int, 3> t{lattice(i, j, top), lattice(i + 1, j, top), lattice(i, j + 1, top)};
        if (!top) std::swap(t[1], t[2]);  // the bottom faces down
        faces << "f " << t[0] << ' ' << t[1] << ' ' << t[2] << "\n";
        if (i + j + 2 <= n) {
          std::array<int, 3> u{lattice(i + 1, j, top), lattice(i + 1, j + 1, top), lattice(i, j + 1, top)};
          if (!top) std::swap(u[1], u[2]);
          faces << "f " << u[0] << ' ' << u[1] << ' ' << u[2] << "\n";
        }
      }
  }
  const Point_3 corner[3] = {a, b, c};
  for (int e = 0; e < 3; ++e) {
    faces << "usemtl side" << e << "\n";
    const Point_3 &p = corner[e], &q = corner[(e + 1) % 3];
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < n; ++k) {
        auto at = [&](int s, int t) { return vertex(p + (s / double(n)) * (q - p) + (t / double(n)) * height); };
        faces << "f " << at(i, k) << ' ' << at(i + 1, k) << ' ' << at(i + 1, k + 1) << "\n";
        faces << "f " << at(i, k) << ' ' << at(i + 1, k + 1) << ' ' << at(i, k + 1) << "\n";
      }
  }
  return vertices.str() + faces.str();
}

TEST(PatternSheet, MirrorImagePiecesAreDrawnOnceAndCutReversed) {
  Temporary_directory dir;
  Read_options read;
  read.labels = Face_label_source::obj_material;
  const Sheet_run run = make_sheet(dir.write("prism.obj", prism_obj(6)), io::Sheet_options(), read);
  ASSERT_EQ(run.pieces.size(), 5u);
  EXPECT_EQ(run.sheet.pieces_to_cut, 5u);
  ASSERT_EQ(run.sheet.pieces.size(), 4u);  // the caps drawn once
  int pairs = 0;
  for (const auto& piece : run.sheet.pieces) {
    if (piece.copies == 1) continue;
    ++pairs;
    EXPECT_EQ(piece.copies, 2);
    EXPECT_TRUE(piece.mirrored_copy);
    EXPECT_NEAR(std::abs(area(piece.sewing)), 80.0 * 50 / 2, 1e-3);
    // The drawn cap's sides are sewn to the sides of the box, once for each cap.
    ASSERT_EQ(piece.seams.size(), 3u);
    for (const auto& side : piece.seams) EXPECT_EQ(side.partners.size(), 2u) << side.label;
  }
  EXPECT_EQ(pairs, 1);
  expect_matching_notches(run.sheet);
}

// A box (100 × 60 × 40 mm, a face per material) mirrors onto itself across x = 50, the plane
// of the shortest cut. Cut as the tool cuts a symmetric toy, the four faces across the plane
// are drawn as their halves on the fold, exactly: 50 × 60 and 50 × 40, the cutting line the
// allowance outside on the three other sides and ending at the fold, which runs the whole
// height of the cutting line. The two ends are one piece cut twice. Told not to, the whole
// faces are drawn.
TEST(PatternSheet, SymmetricPiecesAcrossThePlaneAreDrawnOnTheFold) {
  Temporary_directory dir;
  Read_options read;
  read.labels = Face_label_source::obj_material;
  Prepared_mesh prepared = load_mesh(dir.write("box.obj", box_obj({100, 60, 40}, 6)), read);
  const Mirror_symmetry symmetry = find_mirror_symmetry(prepared.mesh);
  ASSERT_TRUE(symmetry.symmetric);
  prepared = make_mirror_symmetric(prepared, symmetry.plane);
  Structural_seam_options structural;
  structural.label_seams = true;
  Structural_seams seams = generate_structural_seams(prepared, structural);
  const Developable_patch_options patches;
  std::vector<Flattened_patch> pieces =
      remove_unneeded_seams(prepared, seams, generate_developable_patches(prepared, seams, patches), patches).pieces;
  finalize_flattening(prepared, seams, pieces, patches);
  mirror_kept_half(prepared, symmetry.plane, pieces);
  merge_mirror_pairs(prepared, pieces, patches);
  ASSERT_EQ(pieces.size(), 6u);
  constexpr double a = 6;  // the allowance
  for (bool fold : {true, false}) {
    io::Sheet_options options;  // file units are millimetres
    options.allowance = a;
    options.place_on_fold = fold;
    const io::Pattern_sheet sheet = io::make_pattern_sheet(prepared, pieces, options);
    EXPECT_EQ(sheet.pieces_to_cut, 6u);
    ASSERT_EQ(sheet.pieces.size(), 3u);
    EXPECT_TRUE(io::pieces_are_disjoint(sheet));
    std::multiset<long> folded_heights;
    for (const io::Sheet_piece& piece : sheet.pieces) {
      EXPECT_EQ(piece.copies, 2) << piece.name;
      const bool end = std::abs(std::abs(area(piece.sewing)) - 60 * 40) < 1;
      EXPECT_EQ(piece.on_fold, fold && !end) << piece.name;
      for (const Point_2& p : piece.cutting.front()) EXPECT_NEAR(distance_to_polygon(p, piece.sewing), a, 0.025);
      if (!piece.on_fold) {
        EXPECT_EQ(io::cut_text(piece).find("fold"), std::string::npos);
        continue;
      }
      const double height = std::abs(area(piece.sewing)) / 50;  // the half is 50 wide
      folded_heights.insert(std::lround(height));
      EXPECT_NEAR(std::abs(area(piece.sewing)), 50 * height, 1e-3 * 50 * height);
      EXPECT_EQ(io::cut_text(piece), "cut 2 on fold");
      // The fold: the sewing line's closing edge on it, the cutting line's edge along it.
      EXPECT_NEAR(std::sqrt(CGAL::squared_distance(piece.fold_from, piece.fold_to)), height + 2 * a, 0.05);
      EXPECT_NEAR(std::sqrt(CGAL::squared_distance(piece.sewing.back(), piece.sewing.front())), height, 1e-3);
      ASSERT_EQ(piece.cutting.size(), 1u);
      const double rounded = (50 + a) * (height + 2 * a) - 2 * a * a * (1 - M_PI / 4);
      EXPECT_NEAR(std::abs(area(piece.cutting.front())), rounded, 2e-4 * rounded);
      // The two long sides run on across the fold, their halves drawn; of the two short ones
      // one is drawn, sewn to both ends.
      ASSERT_EQ(piece.seams.size(), 3u);
      std::size_t to_fold = 0;
      for (const io::Sheet_seam_side& side : piece.seams) {
        if (side.to_fold) {
          ++to_fold;
          EXPECT_NEAR(side.length, 50, 1e-3);
        } else {
          EXPECT_NEAR(side.length, height, 1e-3);
          EXPECT_EQ(side.partners.size(), 2u) << side.label;
        }
      }
      EXPECT_EQ(to_fold, 2u);
      bool says_so = false;
      for (const io::Sheet_label& label : io::place_piece_labels(piece, io::sheet_text_measure()))
        says_so = says_so || label.text == "place on fold";
      EXPECT_TRUE(says_so);
    }
    EXPECT_EQ(folded_heights, fold ? std::multiset<long>({40, 60}) : std::multiset<long>());
    // Each side's partners name it back, through the labels the fold gave away.
    for (const auto& piece : sheet.pieces)
      for (const auto& side : piece.seams)
        for (const std::string& label : side.partners) {
          const io::Sheet_seam_side* other = find_side(sheet, label);
          ASSERT_NE(other, nullptr) << side.label << " -> " << label;
          EXPECT_NE(std::find(other->partners.begin(), other->partners.end(), side.label), other->partners.end())
              << side.label << " -> " << label;
        }
  }
}

// Both sides of every seam agree to 0.5 % on every data mesh, with no flip and no overlap.
class Data_mesh_seams : public ::testing::TestWithParam<const char*> {};

// Label boxes: overlap by the separating axes of the two boxes.
TEST(SheetLabels, BoxesOverlapOnlyWhereTheyMeet) {
  auto box = [](double x, double y, double angle, double w, double h) {
    io::Sheet_label l;
    l.at = Point_2(x, y);
    l.direction = Vector_2(std::cos(angle), std::sin(angle));
    l.width = w;
    l.height = h;
    return l;
  };
  const io::Sheet_label a = box(0, 0, 0, 10, 2);
  EXPECT_TRUE(io::labels_overlap(a, box(9, 0, 0, 10, 2)));
  EXPECT_FALSE(io::labels_overlap(a, box(10.5, 0, 0, 10, 2)));
  EXPECT_TRUE(io::labels_overlap(a, box(10.5, 0, 0, 10, 2), 1.0));  // clearance 1: they come within 0.5
  EXPECT_FALSE(io::labels_overlap(a, box(0, 2.5, 0, 10, 2)));
  // Crossed: a vertical box through the middle of a horizontal one; one beside its end.
  EXPECT_TRUE(io::labels_overlap(a, box(0, 0, M_PI / 2, 10, 2)));
  EXPECT_FALSE(io::labels_overlap(a, box(6.5, 0, M_PI / 2, 10, 2)));
  // A square turned by 45° off a corner: its bounding box meets the other square, it does not
  // (its side is 0.9·√2 > 1 from its centre along the diagonal); nearer in, it does.
  EXPECT_FALSE(io::labels_overlap(box(0, 0, 0, 2, 2), box(1.9, 1.9, M_PI / 4, 2, 2)));
  EXPECT_TRUE(io::labels_overlap(box(0, 0, 0, 2, 2), box(1.6, 1.6, M_PI / 4, 2, 2)));
}

// A hand-made piece: a 60 mm square whose bottom is cut into ten 6 mm sides, with a 20 mm dart
// into it from the top. With labels 0.6 × size wide per byte, the short sides' labels cannot
// all stand inside: none touches another, the long sides keep theirs at full size inside, the
// short ones alternate with the seam allowance, and the dart gets one label.
TEST(SheetLabels, ShortSidesGiveWayAndADartIsNamedOnce) {
  io::Sheet_piece piece;
  piece.name = "Q";
  const auto side = [&](const std::string& label, const std::string& partner, std::vector<Point_2> line, bool dart) {
    io::Sheet_seam_side s;
    s.label = label;
    if (!partner.empty()) s.partners = {partner};
    s.dart = dart;
    s.line = std::move(line);
    for (std::size_t i = 1; i < s.line.size(); ++i) s.length += std::sqrt(CGAL::squared_distance(s.line[i - 1], s.line[i]));
    for (std::size_t i = 0; i + 1 < s.line.size(); ++i) piece.sewing.push_back(s.line[i]);  // counter-clockwise
    piece.seams.push_back(s);
  };
  for (int k = 0; k < 10; ++k)
    side("Q" + std::to_string(k + 1), "R" + std::to_string(k + 1), {Point_2(6 * k, 0), Point_2(6 * k + 6, 0)}, false);
  side("Q11", "S1", {Point_2(60, 0), Point_2(60, 60)}, false);                      // 10
  side("Q12", "", {Point_2(60, 60), Point_2(33, 60)}, false);                       // 11
  side("Q13", "Q14", {Point_2(33, 60), Point_2(30, 40)}, true);                     // 12, the dart
  side("Q14", "Q13", {Point_2(30, 40), Point_2(27, 60)}, true);                     // 13
  side("Q15", "", {Point_2(27, 60), Point_2(0, 60), Point_2(0, 0)}, false);         // 14
  piece.label_at = Point_2(45, 30);
  piece.grain_from = Point_2(45, 40);
  piece.grain_to = Point_2(45, 20);
  const io::Text_measure fixed = [](const std::string& text, double size, bool) {
    return std::pair<double, double>(0.6 * size * static_cast<double>(text.size()), size);
  };
  const std::vector<io::Sheet_label> labels = io::place_piece_labels(piece, fixed);
  std::map<int, const io::Sheet_label*> by_side;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    for (std::size_t j = i + 1; j < labels.size(); ++j)
      EXPECT_FALSE(io::labels_overlap(labels[i], labels[j], io::Sheet_label_options().clearance))
          << labels[i].text << " / " << labels[j].text;
    if (labels[i].side >= 0) by_side[labels[i].side] = &labels[i];
  }
  EXPECT_EQ(labels[0].text, "Q");
  EXPECT_TRUE(labels[0].bold);
  EXPECT_EQ(labels[1].text, "cut 1");
  // The long sides, at full size, at their middles.
  for (int s : {10, 11, 14}) {
    ASSERT_TRUE(by_side.count(s)) << s;
    EXPECT_NEAR(by_side[s]->size, io::Sheet_label_options().seam_size, 1e-12);
  }
  EXPECT_EQ(by_side[10]->text, "Q11 \u2194 S1");
  EXPECT_NEAR(by_side[10]->at.x(), 60 - io::Sheet_label_options().inset, 1e-9);
  EXPECT_NEAR(by_side[10]->at.y(), 30, 1e-9);
  EXPECT_EQ(by_side[14]->text, "Q15 hem");
  // One dart: from the middle of its mouth, (30, 60), to its tip at (30, 40); named once.
  const std::vector<io::Sheet_dart> darts = io::piece_darts(piece);
  ASSERT_EQ(darts.size(), 1u);
  EXPECT_EQ(darts[0].side_a, 12u);
  EXPECT_EQ(darts[0].side_b, 13u);
  EXPECT_NEAR(CGAL::squared_distance(darts[0].mouth, Point_2(30, 60)), 0, 1e-18);
  EXPECT_NEAR(CGAL::squared_distance(darts[0].tip, Point_2(30, 40)), 0, 1e-18);
  EXPECT_EQ(by_side.count(12) + by_side.count(13), 1u);
  EXPECT_EQ((by_side.count(12) ? by_side[12] : by_side[13])->text, "dart");
  // "Q1 ↔ R1" is 9 bytes: 14 mm at full size, 9.7 mm at the smallest, on sides 6 mm apart. No
  // two neighbours' labels fit on one side of the sewing line, so most take turns inside and
  // in the seam allowance (below the bottom, y < 0).
  std::size_t short_labelled = 0, in_allowance = 0;
  for (int s = 0; s < 10; ++s) {
    if (!by_side.count(s)) continue;
    ++short_labelled;
    in_allowance += by_side[s]->at.y() < 0;
    if (s + 1 < 10 && by_side.count(s + 1)) EXPECT_NE(by_side[s]->at.y() > 0, by_side[s + 1]->at.y() > 0) << s;
  }
  EXPECT_GE(short_labelled, 7u);
  EXPECT_GE(in_allowance, 3u);
}

TEST_P(Data_mesh_seams, SidesAgreeWithinHalfAPercent) {
  const Sheet_run run = make_sheet(test::data_path(GetParam()), io::Sheet_options());
  EXPECT_EQ(run.check.flipped_faces, 0u);
  EXPECT_EQ(run.check.self_overlapping_pieces, 0u);
  EXPECT_LT(run.check.worst_seam_mismatch, 0.005);
  EXPECT_LE(run.check.worst_delta, 0.05 + 1e-9);
  EXPECT_TRUE(io::pieces_are_disjoint(run.sheet));
}

INSTANTIATE_TEST_SUITE_P(Data, Data_mesh_seams,
                         ::testing::Values("armadillo.off", "bear.off", "cow.off", "dino.off", "elephant.off",
                                           "fish_low_resolution.obj", "knot1.off", "sphere966.off", "spot.obj",
                                           "spot_low_resolution.obj", "stuffedtoy.obj", "torus.obj",
                                           "triceratops.off"),
                         [](const auto& info) {
                           std::string name = info.param;
                           name = name.substr(0, name.find('.'));
                           return name;
                         });

}  // namespace
}  // namespace plushseg
