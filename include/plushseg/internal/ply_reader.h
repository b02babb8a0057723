// SPDX-License-Identifier: GPL-3.0-or-later
//
// A PLY reader for what plushseg needs of a PLY file: vertex positions, face corner lists and
// one optional integer face property (material labels). plushseg reads PLY itself because CGAL
// 5.5's PLY reader overflows its buffers on malformed binary files (found by fuzzing; nine
// inputs, none fixable by checking the header first). Every count and index here is checked
// against the bytes that are left before it is used.
//
// The format (Greg Turk's, as documented by Paul Bourke): a text header ("ply", "format ascii |
// binary_little_endian | binary_big_endian 1.0", "element NAME COUNT" followed by its
// "property TYPE NAME" or "property list COUNT_TYPE VALUE_TYPE NAME" lines, "comment" and
// "obj_info" lines, "end_header"), then the elements' records in header order.
#pragma once

#include <plushseg/types.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace plushseg {
namespace internal {

enum class Ply_type { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

inline std::optional<Ply_type> ply_type_named(const std::string& name) {
  if (name == "char" || name == "int8") return Ply_type::int8;
  if (name == "uchar" || name == "uint8") return Ply_type::uint8;
  if (name == "short" || name == "int16") return Ply_type::int16;
  if (name == "ushort" || name == "uint16") return Ply_type::uint16;
  if (name == "int" || name == "int32") return Ply_type::int32;
  if (name == "uint" || name == "uint32") return Ply_type::uint32;
  if (name == "float" || name == "float32") return Ply_type::float32;
  if (name == "double" || name == "float64") return Ply_type::float64;
  return std::nullopt;
}

inline std::size_t ply_type_size(Ply_type type) {
  switch (type) {
    case Ply_type::int8: case Ply_type::uint8: return 1;
    case Ply_type::int16: case Ply_type::uint16: return 2;
    case Ply_type::int32: case Ply_type::uint32: case Ply_type::float32: return 4;
    case Ply_type::float64: return 8;
  }
  return 1;
}

inline bool ply_type_is_integer(Ply_type type) {
  return type != Ply_type::float32 && type != Ply_type::float64;
}

struct Ply_property {
  std::string name;
  bool is_list = false;
  Ply_type count_type = Ply_type::uint8;  // lists only
  Ply_type value_type = Ply_type::float32;
};

struct Ply_element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Ply_property> properties;
};

/// What read_ply() found: `labels` has one value per polygon when the face element has the
/// requested integer property, and is empty otherwise.
struct Ply_contents {
  std::vector<Point_3> points;
  std::vector<std::vector<std::size_t>> polygons;
  std::vector<long long> labels;
};

// Reads the values of a PLY file's data section, ASCII or binary, one at a time. Each read
// says whether a value was there; `problem` says why not.
class Ply_value_reader {
 public:
  enum class Encoding { ascii, little_endian, big_endian };

  Ply_value_reader(const std::string& data, std::size_t begin, Encoding encoding)
      : data_(data), position_(begin), encoding_(encoding) {}

  std::size_t bytes_left() const { return data_.size() - position_; }
  bool is_ascii() const { return encoding_ == Encoding::ascii; }

  /// The next value as a double (integers up to 2^32 are exact).
  bool read(Ply_type type, double& value) {
    return encoding_ == Encoding::ascii ? read_text(type, value) : read_binary(type, value);
  }

 private:
  bool read_text(Ply_type type, double& value) {
    while (position_ < data_.size() && is_space(data_[position_])) ++position_;
    const std::size_t start = position_;
    while (position_ < data_.size() && !is_space(data_[position_])) ++position_;
    if (start == position_) return false;
    const std::string token = data_.substr(start, position_ - start);
    char* end = nullptr;
    if (ply_type_is_integer(type)) {
      const long long integer = std::strtoll(token.c_str(), &end, 10);
      value = static_cast<double>(integer);
    } else {
      value = std::strtod(token.c_str(), &end);
    }
    return end != token.c_str() && *end == '\0';
  }

  bool read_binary(Ply_type type, double& value) {
    const std::size_t size = ply_type_size(type);
    if (bytes_left() < size) return false;
    unsigned char bytes[8];
    std::memcpy(bytes, data_.data() + position_, size);
    position_ += size;
    const std::uint16_t probe = 1;
    const bool host_little = *reinterpret_cast<const unsigned char*>(&probe) == 1;
    if (host_little != (encoding_ == Encoding::little_endian)) std::reverse(bytes, bytes + size);
    switch (type) {
      case Ply_type::int8: value = load<std::int8_t>(bytes); break;
      case Ply_type::uint8: value = load<std::uint8_t>(bytes); break;
      case Ply_type::int16: value = load<std::int16_t>(bytes); break;
      case Ply_type::uint16: value = load<std::uint16_t>(bytes); break;
      case Ply_type::int32: value = load<std::int32_t>(bytes); break;
      case Ply_type::uint32: value = load<std::uint32_t>(bytes); break;
      case Ply_type::float32: value = load<float>(bytes); break;
      case Ply_type::float64: value = load<double>(bytes); break;
    }
    return true;
  }

  template <class T>
  static double load(const unsigned char* bytes) {
    T value;
    std::memcpy(&value, bytes, sizeof(T));
    return static_cast<double>(value);
  }

  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

  const std::string& data_;
  std::size_t position_;
  Encoding encoding_;
};

/// Reads the PLY file at `path`: vertex x, y, z; face `vertex_indices` (or `vertex_index`)
/// lists; and, when `label_property` names an integer face property, its values. Returns false
/// with `problem` (without the path; it may quote the file's bytes) when the file is not such a PLY file.
inline bool read_ply(const std::string& path, const std::string& label_property, Ply_contents& contents,
                     std::string& problem) {
  std::string data;
  {
    std::ifstream in(path, std::ios::binary);
    data.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  auto fail = [&](const std::string& why) {
    problem = why;
    return false;
  };

  // The header.
  std::size_t position = 0;
  std::vector<Ply_element> elements;
  std::optional<Ply_value_reader::Encoding> encoding;
  bool ended = false;
  for (int line_number = 1; position < data.size(); ++line_number) {
    std::size_t end = data.find('\n', position);
    if (end == std::string::npos) end = data.size();
    std::string line = data.substr(position, end - position);
    position = std::min(data.size(), end + 1);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    const std::string where = "header line " + std::to_string(line_number) + ": ";
    if (line_number == 1) {
      if (keyword != "ply") return fail("the file does not start with 'ply'");
      continue;
    }
    if (keyword == "end_header") {
      ended = true;
      break;
    }
    if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "format") {
      std::string name, version;
      words >> name >> version;
      if (name == "ascii") encoding = Ply_value_reader::Encoding::ascii;
      else if (name == "binary_little_endian") encoding = Ply_value_reader::Encoding::little_endian;
      else if (name == "binary_big_endian") encoding = Ply_value_reader::Encoding::big_endian;
      else return fail(where + "unknown format '" + name + "'");
    } else if (keyword == "element") {
      std::string name, count;
      words >> name >> count;
      if (name.empty() || count.empty() || count.size() > 18 || count.find_first_not_of("0123456789") != std::string::npos)
        return fail(where + "an element needs a name and a count");
      Ply_element& element = elements.emplace_back();
      element.name = name;
      element.count = std::stoull(count);
      // Every record takes at least a byte: a count beyond the file's size is not believed.
      if (element.count > data.size())
        return fail(where + "element '" + name + "' has a count (" + count + ") that this file cannot hold");
    } else if (keyword == "property") {
      if (elements.empty()) return fail(where + "a property before any element");
      Ply_property property;
      std::string type;
      words >> type;
      if (type == "list") {
        std::string count_type, value_type;
        words >> count_type >> value_type >> property.name;
        const auto counts = ply_type_named(count_type);
        const auto values = ply_type_named(value_type);
        if (!counts || !values || !ply_type_is_integer(*counts) || property.name.empty())
          return fail(where + "a list property needs an integer count type, a value type and a name");
        property.is_list = true;
        property.count_type = *counts;
        property.value_type = *values;
      } else {
        const auto value = ply_type_named(type);
        words >> property.name;
        if (!value || property.name.empty()) return fail(where + "unknown property type '" + type + "'");
        property.value_type = *value;
      }
      elements.back().properties.push_back(property);
    } else {
      return fail(where + "unknown keyword '" + keyword + "'");
    }
  }
  if (!ended) return fail("the header has no end_header");
  if (!encoding) return fail("the header has no format line");

  // Where the wanted values are.
  const Ply_element* vertex = nullptr;
  const Ply_element* face = nullptr;
  for (const Ply_element& element : elements) {
    if (element.name == "vertex" && !vertex) vertex = &element;
    if (element.name == "face" && !face) face = &element;
  }
  auto find = [](const Ply_element* element, const std::string& name) {
    if (element)
      for (std::size_t k = 0; k < element->properties.size(); ++k)
        if (element->properties[k].name == name) return static_cast<int>(k);
    return -1;
  };
  int corners = find(face, "vertex_indices");
  if (corners < 0) corners = find(face, "vertex_index");
  if (corners < 0 || !face->properties[corners].is_list || !ply_type_is_integer(face->properties[corners].value_type))
    return fail("the mesh has no faces (no 'face' element with an integer 'vertex_indices' list)");
  const int xyz[3] = {find(vertex, "x"), find(vertex, "y"), find(vertex, "z")};
  if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0) return fail("the 'vertex' element has no x, y and z properties");
  for (int k : xyz)
    if (vertex->properties[k].is_list) return fail("the vertex coordinates are lists, not numbers");
  int label = label_property.empty() ? -1 : find(face, label_property);
  if (label >= 0 && (face->properties[label].is_list || !ply_type_is_integer(face->properties[label].value_type)))
    label = -1;

  // The records.
  Ply_value_reader values(data, position, *encoding);
  contents.points.reserve(vertex->count);
  contents.polygons.reserve(face->count);
  if (label >= 0) contents.labels.reserve(face->count);
  for (const Ply_element& element : elements) {
    const bool is_vertex = &element == vertex, is_face = &element == face;
    for (std::uint64_t i = 0; i < element.count; ++i) {
      const std::string record = "element '" + element.name + "' " + std::to_string(i);
      double coordinates[3] = {0, 0, 0};
      for (std::size_t k = 0; k < element.properties.size(); ++k) {
        const Ply_property& property = element.properties[k];
        double value = 0;
        if (!property.is_list) {
          if (!values.read(property.value_type, value))
            return fail("truncated or malformed: " + record + ", property '" + property.name + "'");
          if (is_vertex)
            for (int c = 0; c < 3; ++c)
              if (static_cast<int>(k) == xyz[c]) coordinates[c] = value;
          // Labels beyond int's range are read as "no label".
          if (is_face && static_cast<int>(k) == label)
            contents.labels.push_back(std::abs(value) < 2147483647.0 ? static_cast<long long>(value) : -1);
          continue;
        }
        double count = 0;
        // A list's values take at least a byte each (two in ASCII): longer lists than the
        // rest of the file are not believed.
        const double most = static_cast<double>(values.bytes_left()) /
                            (values.is_ascii() ? 2.0 : static_cast<double>(ply_type_size(property.value_type)));
        if (!values.read(property.count_type, count) || count < 0 || count > most)
          return fail("truncated or malformed: " + record + ", the length of list '" + property.name + "'");
        const auto length = static_cast<std::size_t>(count);
        std::vector<std::size_t>* polygon = nullptr;
        if (is_face && static_cast<int>(k) == corners) {
          polygon = &contents.polygons.emplace_back();
          polygon->reserve(length);
        }
        for (std::size_t j = 0; j < length; ++j) {
          if (!values.read(property.value_type, value))
            return fail("truncated or malformed: " + record + ", list '" + property.name + "'");
          if (!polygon) continue;
          if (!(value >= 0 && value < 4294967296.0))
            return fail(record + " has a corner that is not a vertex index");
          polygon->push_back(static_cast<std::size_t>(value));
        }
      }
      if (is_vertex) contents.points.emplace_back(coordinates[0], coordinates[1], coordinates[2]);
    }
  }
  return true;
}

}  // namespace internal
}  // namespace plushseg
