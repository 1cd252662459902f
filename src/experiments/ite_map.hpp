#pragma once
// `tres ite-map`: the behaviour map of Intelligent Trial and Error, computed by MAP-Elites in
// a platform's undamaged self-model (src/ite), with what it cost.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "harness/ite_map_file.hpp"

namespace tres::experiments {

// The most self-model evaluations of a map (at about a millisecond each, a day of computing)
// and the largest batch (bred and held in memory together).
inline constexpr std::size_t kMaxMapEvaluations = 100'000'000;
inline constexpr std::size_t kMaxMapBatch = 100'000;

struct IteMapOptions {
  std::string platform;
  std::size_t evaluations = 0;  // at most kMaxMapEvaluations
  std::size_t initial = 0;      // 0: a tenth of the evaluations (at least one batch)
  std::size_t batch = 200;      // bred together, evaluated in parallel
  std::uint64_t seed = 1;
};

// Progress to `out` (nullptr: nowhere). core::InputError for bad options or a platform whose
// descriptor is not a contact matrix.
harness::IteMapFile compute_ite_map(const IteMapOptions& options, std::FILE* out);

}  // namespace tres::experiments
