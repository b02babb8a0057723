// SPDX-License-Identifier: GPL-3.0-or-later
//
// Lengths on the command line: "30cm", "6mm", "12in", "2.5 cm"; a bare number is millimetres.
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

namespace plushseg::tool {

/// The length in millimetres, or nothing if `text` is not a positive length.
std::optional<double> parse_length_mm(const std::string& text);

/// A CLI11 check: a positive length with an optional unit (mm, cm, in).
const CLI::Validator& length_validator();

}  // namespace plushseg::tool
