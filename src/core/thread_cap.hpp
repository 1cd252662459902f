#pragma once
// A cap on oneTBB's worker threads while the object lives, as every command's --threads asks:
// 0 leaves all cores. Results never depend on it (every seed is derived, never drawn in
// order of completion).
#include <cstddef>
#include <memory>

#include <fmt/format.h>
#include <tbb/global_control.h>

#include "core/error.hpp"

namespace tres::core {

// The most worker threads --threads may ask: far above any machine's cores; beyond, oneTBB
// would try to start each of them.
inline constexpr long long kMaxThreads = 1024;

class ThreadCap {
 public:
  explicit ThreadCap(long long threads) {
    if (threads < 0 || threads > kMaxThreads)
      throw InputError(
          fmt::format("--threads must be 0 (all cores) or a number of threads up to {} (got {})",
                      kMaxThreads, threads));
    if (threads > 0)
      control_ = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                       static_cast<std::size_t>(threads));
  }

 private:
  std::unique_ptr<tbb::global_control> control_;
};

}  // namespace tres::core
