#include "stats/bootstrap.hpp"

#include <stdexcept>
#include <vector>

#include "core/rng.hpp"

namespace tres::stats {

void for_each_resample(std::size_t n, std::size_t resamples, std::uint64_t seed,
                       const std::function<void(std::span<const std::size_t>)>& visit) {
  if (n == 0) throw std::invalid_argument("bootstrap of an empty sample");
  if (resamples == 0) throw std::invalid_argument("bootstrap with no resamples");
  core::Rng rng(seed);
  std::vector<std::size_t> indices(n);
  for (std::size_t r = 0; r < resamples; ++r) {
    for (std::size_t& i : indices) i = static_cast<std::size_t>(rng.below(n));
    visit(indices);
  }
}

}  // namespace tres::stats
