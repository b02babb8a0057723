// SPDX-License-Identifier: GPL-3.0-or-later
#include <plushseg_io/output_directory.h>

#include <algorithm>
#include <stdexcept>
#include <system_error>

#include <cerrno>
#include <csignal>
#include <unistd.h>

namespace plushseg::io {

namespace fs = std::filesystem;

Output_directory::Output_directory(fs::path directory) : directory_(std::move(directory)) {
  if (directory_.filename().empty()) directory_ = directory_.parent_path();
  const fs::path parent = directory_.has_parent_path() ? directory_.parent_path() : fs::path(".");
  std::error_code ec;
  if (fs::exists(directory_, ec) && !fs::is_directory(directory_, ec))
    throw std::runtime_error(directory_.string() + ": exists and is not a directory");
  fs::create_directories(parent, ec);
  const std::string prefix = "." + directory_.filename().string() + ".partial-";
  staging_ = parent / (prefix + std::to_string(static_cast<long>(::getpid())));
  fs::remove_all(staging_, ec);
  // What an interrupted run (killed, out of power) left behind: staging directories of
  // processes that no longer exist.
  for (const auto& entry : fs::directory_iterator(parent, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(digits));
    if (::kill(pid, 0) != 0 && errno == ESRCH) fs::remove_all(entry.path(), ec);
  }
  if (!fs::create_directory(staging_, ec))
    throw std::runtime_error(staging_.string() + ": cannot create the staging directory (" +
                             ec.message() + ")");
}

Output_directory::~Output_directory() {
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

fs::path Output_directory::staged_path(const std::string& name) {
  if (std::find(files_.begin(), files_.end(), name) == files_.end()) files_.push_back(name);
  return staging_ / name;
}

std::ofstream Output_directory::create(const std::string& name, bool binary) {
  const fs::path path = staged_path(name);
  std::ofstream out(path, binary ? std::ios::out | std::ios::binary : std::ios::out);
  if (!out) throw std::runtime_error(path.string() + ": cannot create the file");
  return out;
}

void Output_directory::commit(const std::vector<std::string>& stale) {
  std::error_code ec;
  fs::create_directories(directory_, ec);
  if (!fs::is_directory(directory_, ec))
    throw std::runtime_error(directory_.string() + ": cannot create the output directory");
  for (const std::string& name : files_) {
    fs::rename(staging_ / name, directory_ / name, ec);
    if (ec)
      throw std::runtime_error((directory_ / name).string() + ": cannot move the result into place (" +
                               ec.message() + ")");
  }
  for (const std::string& name : stale)
    if (std::find(files_.begin(), files_.end(), name) == files_.end()) fs::remove(directory_ / name, ec);
  committed_ = true;
}

}  // namespace plushseg::io
