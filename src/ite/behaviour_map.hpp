#pragma once
// Intelligent Trial and Error (Cully, Clune, Tarapore & Mouret, Nature 2015), step 1: a map of
// behaviours made once in the self-model by MAP-Elites, each cell holding the best controller
// whose duty factors (per foot, the fraction of control steps it touches the ground) fall in
// it. Generic: a SelfModel whose descriptor is a contact matrix, foot by foot.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "adaptation/robot.hpp"
#include "optimizer/map_elites.hpp"

namespace tres::ite {

// One filled cell of a map.
struct MapEntry {
  adaptation::Parameters parameters;
  double performance = 0;          // in the self-model (the GP's prior mean)
  std::vector<double> descriptor;  // duty factors, one per foot, in [0, 1]
};

struct MapParams {
  std::size_t bins = 5;  // per foot (Cully et al. 2015: 5, i.e. 0, 0.25, 0.5, 0.75, 1)
  std::size_t evaluations = 0;
  std::size_t initial = 0;  // random controllers first
  std::size_t batch = 0;
  int levels = 5;                      // of each controller parameter
  double mutation_probability = 0.10;  // per parameter: one level up or down
};
// core::InputError naming the bad parameter.
void validate(const MapParams& params);

// Per foot, the mean of its row of a feet x steps contact matrix stored foot by foot;
// core::InputError when the descriptor does not divide into `feet` rows.
std::vector<double> duty_factors(std::span<const double> contacts, std::size_t feet);

// The map's filled cells in cell order. Self-model evaluations run in parallel; the seed fixes
// the map whatever the number of threads.
std::vector<MapEntry> make_map(const MapParams& params, const adaptation::SelfModel& self_model,
                               std::size_t feet, std::uint64_t seed,
                               const std::function<void(const optimizer::MapProgress&)>& progress);

}  // namespace tres::ite
