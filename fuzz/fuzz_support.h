// SPDX-License-Identifier: GPL-3.0-or-later
//
// What the fuzz targets share: a scratch file per process for the readers (they take paths),
// and a check that aborts, so that libFuzzer (or the replay driver) records the input.
#pragma once

#include <plushseg/types.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#define PLUSHSEG_FUZZ_CHECK(condition)                                                       \
  do {                                                                                       \
    if (!(condition)) plushseg::fuzz::fail(#condition, __FILE__, __LINE__);                  \
  } while (false)

namespace plushseg::fuzz {

[[noreturn]] inline void fail(const char* what, const char* file, int line) {
  std::fprintf(stderr, "%s:%d: fuzz check failed: %s\n", file, line, what);
  std::abort();
}

/// A file in a directory of this process's own, removed when the process ends.
inline std::string scratch_file(const std::string& name) {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("plushseg-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(std::filesystem::temp_directory_path() /
                                      ("plushseg-fuzz-" + std::to_string(::getpid())),
                                  ignored);
    });
    return d;
  }();
  return (dir / name).string();
}

inline void write_file(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) fail("cannot write the scratch file", __FILE__, __LINE__);
}

inline bool is_finite(const Point_3& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
}

/// The error contract: one line, starting with the file's path.
inline void check_one_line_naming(const std::string& message, const std::string& path) {
  PLUSHSEG_FUZZ_CHECK(message.rfind(path + ": ", 0) == 0);
  PLUSHSEG_FUZZ_CHECK(message.find('\n') == std::string::npos);
  PLUSHSEG_FUZZ_CHECK(message.size() > path.size() + 2);
}

}  // namespace plushseg::fuzz
