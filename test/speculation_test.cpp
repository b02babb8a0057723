// SPDX-License-Identifier: GPL-3.0-or-later
// Work run ahead of its turn (internal/speculation.h): each job runs once, by whichever thread
// starts it; a cancelled job never starts; finish() leaves the job's result ready.
#include <plushseg/internal/speculation.h>

#include <boost/property_map/property_map.hpp>
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <thread>
#include <vector>

using namespace plushseg::internal;

TEST(Speculation, AJobRunsOnceWhoeverStartsIt) {
  std::atomic<int> runs{0};
  Speculative_job<int> job([&](int& r) {
    ++runs;
    r = 42;
  });
  EXPECT_FALSE(job.started());
  std::vector<std::thread> threads;
  std::atomic<int> ran_here{0};
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&] { ran_here += job.try_run(); });
  for (auto& t : threads) t.join();
  EXPECT_EQ(runs.load(), 1);
  EXPECT_EQ(ran_here.load(), 1);
  EXPECT_TRUE(job.finished());
  EXPECT_EQ(job.result(), 42);
  EXPECT_FALSE(job.try_run());
}

TEST(Speculation, ACancelledJobNeverStarts) {
  int runs = 0;
  Speculative_job<int> job([&](int&) { ++runs; });
  job.cancel();
  EXPECT_TRUE(job.started());
  EXPECT_FALSE(job.try_run());
  EXPECT_FALSE(job.finished());
  EXPECT_EQ(runs, 0);
}

// Jobs offered to the workers and finished in order, with the deciding thread helping:
// every result is there, every job ran exactly once, on any thread count.
TEST(Speculation, FinishingInOrderGivesEveryResultOnce) {
  for (const std::size_t threads : {1, 2, 0}) {
    SCOPED_TRACE(threads);
    constexpr int count = 200;
    std::vector<std::atomic<int>> runs(count);
    std::vector<std::shared_ptr<Speculative_job<long>>> jobs;
    run_with_threads(threads, [&] {
      Speculation speculation(threads != 1);
      for (int i = 0; i < count; ++i) {
        jobs.push_back(std::make_shared<Speculative_job<long>>([&runs, i](long& r) {
          ++runs[i];
          long sum = 0;
          for (long k = 0; k <= 1000 * (i % 7); ++k) sum += k;  // uneven sizes
          r = sum;
        }));
        speculation.launch(jobs.back());
      }
      for (int i = 0; i < count; ++i) {
        std::size_t next = static_cast<std::size_t>(i) + 1;
        Speculation::finish(*jobs[i], [&] { return next < jobs.size() && jobs[next++]->try_run(); });
        const long n = 1000 * (i % 7);
        EXPECT_EQ(jobs[i]->result(), n * (n + 1) / 2);
      }
    });
    for (const auto& r : runs) EXPECT_EQ(r.load(), 1);
  }
}

TEST(Speculation, SharedFlagsStartAsTheMapAndFollowSet) {
  std::vector<char> source = {1, 0, 1, 1, 0};
  const std::vector<std::size_t> keys = {0, 1, 2, 3, 4};
  Shared_flags<std::size_t> flags(keys, source.size(),
                                  boost::make_iterator_property_map(source.begin(), boost::identity_property_map()));
  for (std::size_t k : keys) EXPECT_EQ(get(flags.map(), k), source[k] != 0);
  flags.set(1, true);
  flags.set(2, false);
  EXPECT_TRUE(get(flags.map(), 1));
  EXPECT_FALSE(get(flags.map(), 2));
  EXPECT_TRUE(flags[3]);
}
