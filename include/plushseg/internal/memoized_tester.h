// SPDX-License-Identifier: GPL-3.0-or-later
//
// A developability tester that remembers its answers: the same patch (faces, and the wedges
// its cuts make), the same options and the same start give the same result, so a test asked
// again is answered from memory. The rounds of scrap absorption (absorb_small_final_pieces())
// start again from the same pieces each time and ask most of their tests again.
#pragma once

#include <plushseg/developability.h>
#include <plushseg/patch_view.h>

#include <cstdint>
#include <cstring>
#include <memory>
#include <mutex>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

namespace plushseg::internal {

template <class Tester>
class Memoized_tester {
 public:
  static constexpr const char* name = Tester::name;
  static constexpr double bound_factor = Tester::bound_factor;

  explicit Memoized_tester(const Tester& tester) : tester_(&tester), memory_(std::make_shared<Memory>()) {}

  Developability_result operator()(const Patch_view& patch, const Developability_options& options) const {
    return recall(patch, options, nullptr, [&] { return (*tester_)(patch, options); });
  }
  template <class T = Tester, std::enable_if_t<supports_warm_start<T>::value, int> = 0>
  Developability_result operator()(const Patch_view& patch, const Developability_options& options,
                                   const std::vector<Eigen::Vector2d>& start) const {
    return recall(patch, options, &start, [&] { return (*tester_)(patch, options, start); });
  }

  /// Tests answered from memory, and tests run.
  std::pair<std::size_t, std::size_t> counts() const {
    std::lock_guard<std::mutex> lock(memory_->mutex);
    return {memory_->recalled, memory_->run};
  }

 private:
  // Everything the answer depends on, compared in full (the hash only finds the bucket).
  struct Key {
    std::vector<std::uint32_t> cells;  // the faces, then per face its three wedges and junction bits
    std::vector<Eigen::Vector2d> start;  // empty without a start
    double threshold = 0;
    int measure = 0;
    bool allow_overlaps = false;
    bool warm = false;
    bool operator==(const Key& o) const {
      return threshold == o.threshold && measure == o.measure && allow_overlaps == o.allow_overlaps &&
             warm == o.warm && cells == o.cells &&
             start.size() == o.start.size() &&
             (start.empty() || std::memcmp(start.data(), o.start.data(), start.size() * sizeof(Eigen::Vector2d)) == 0);
    }
  };
  struct Key_hash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the words
      auto mix = [&h](std::uint64_t w) {
        h ^= w;
        h *= 1099511628211ull;
      };
      for (std::uint32_t c : k.cells) mix(c);
      for (const Eigen::Vector2d& p : k.start)
        for (int i = 0; i < 2; ++i) {
          std::uint64_t w;
          std::memcpy(&w, &p[i], sizeof w);
          mix(w);
        }
      std::uint64_t t;
      std::memcpy(&t, &k.threshold, sizeof t);
      mix(t);
      mix(static_cast<std::uint64_t>(k.measure) * 4 + k.allow_overlaps * 2 + k.warm);
      return static_cast<std::size_t>(h);
    }
  };
  struct Memory {
    std::mutex mutex;
    std::unordered_map<Key, Developability_result, Key_hash> answers;
    std::size_t recalled = 0, run = 0;
    std::size_t bytes = 0;  // held by the keys and answers
  };
  // Past this the answers are no longer kept (armadillo's rounds keep about 60 MB).
  static constexpr std::size_t max_bytes = std::size_t(512) << 20;

  template <class Run>
  Developability_result recall(const Patch_view& patch, const Developability_options& options,
                               const std::vector<Eigen::Vector2d>* start, Run run) const {
    Key key;
    key.cells.reserve(4 * patch.number_of_faces());
    for (std::size_t f = 0; f < patch.number_of_faces(); ++f) key.cells.push_back(static_cast<std::uint32_t>(patch.faces()[f].idx()));
    for (std::size_t f = 0; f < patch.number_of_faces(); ++f) {
      // The wedges say where the patch is cut; the junctions on its outline (where seams
      // outside it meet it) say where its runs end, which the run-length springs pull.
      std::uint32_t junctions = 0;
      for (int k = 0; k < 3; ++k) {
        key.cells.push_back(static_cast<std::uint32_t>(patch.wedges(f)[k]));
        junctions |= static_cast<std::uint32_t>(patch.starts_at_junction(patch.halfedges(f)[k])) << k;
      }
      key.cells.push_back(junctions);
    }
    if (start) {
      key.warm = true;
      key.start = *start;
    }
    key.threshold = options.threshold;
    key.measure = static_cast<int>(options.measure);
    key.allow_overlaps = options.allow_overlaps;
    {
      std::lock_guard<std::mutex> lock(memory_->mutex);
      const auto it = memory_->answers.find(key);
      if (it != memory_->answers.end()) {
        ++memory_->recalled;
        return it->second;
      }
    }
    Developability_result r = run();
    const std::size_t bytes = sizeof(std::uint32_t) * key.cells.size() + sizeof(Eigen::Vector2d) * key.start.size() +
                              sizeof(Eigen::Vector2d) * r.uv.size() + sizeof(double) * r.face_area_change.size();
    std::lock_guard<std::mutex> lock(memory_->mutex);
    ++memory_->run;
    if (memory_->bytes + bytes <= max_bytes) {
      memory_->bytes += bytes;
      memory_->answers.emplace(std::move(key), r);
    }
    return r;
  }

  const Tester* tester_;
  std::shared_ptr<Memory> memory_;  // shared by copies, which testers are passed as
};

}  // namespace plushseg::internal
