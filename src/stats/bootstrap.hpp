#pragma once
// Efron's bootstrap: resamples of a sample's indices drawn with replacement.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>

namespace tres::stats {

// Calls `visit` `resamples` times, each with n indices in [0, n) drawn uniformly with
// replacement from a stream fixed by `seed` (core/rng.hpp: the same on every platform).
// Throws std::invalid_argument when n or resamples is 0.
void for_each_resample(std::size_t n, std::size_t resamples, std::uint64_t seed,
                       const std::function<void(std::span<const std::size_t>)>& visit);

}  // namespace tres::stats
