// SPDX-License-Identifier: GPL-3.0-or-later
#include "length_option.h"

#include <cctype>
#include <cmath>

namespace plushseg::tool {

std::optional<double> parse_length_mm(const std::string& text) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  std::string unit;
  for (std::size_t i = used; i < text.size(); ++i)
    if (!std::isspace(static_cast<unsigned char>(text[i]))) unit += static_cast<char>(std::tolower(text[i]));
  double factor = 0;
  if (unit.empty() || unit == "mm") factor = 1;
  else if (unit == "cm") factor = 10;
  else if (unit == "in" || unit == "\"") factor = 25.4;
  if (!(factor > 0) || !(value > 0) || !std::isfinite(value)) return std::nullopt;
  return value * factor;
}

const CLI::Validator& length_validator() {
  static const CLI::Validator validator(
      [](std::string& text) {
        return parse_length_mm(text) ? std::string()
                                     : "'" + text + "' is not a positive length (e.g. 30cm, 6mm, 12in)";
      },
      "LENGTH");
  return validator;
}

}  // namespace plushseg::tool
