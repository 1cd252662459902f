#include "ite/behaviour_map.hpp"

#include <string>

#include <fmt/format.h>

#include "core/error.hpp"
#include "optimizer/variation.hpp"

namespace tres::ite {

void validate(const MapParams& p) {
  auto refuse = [](const std::string& what) { throw core::InputError("IT&E map: " + what); };
  if (p.bins < 2) refuse(fmt::format("{} bins per foot; at least 2 are needed", p.bins));
  if (p.levels < 2) refuse("the controller needs at least 2 levels per parameter");
  if (!(p.mutation_probability >= 0 && p.mutation_probability <= 1))
    refuse("the mutation probability must be in [0, 1]");
  optimizer::validate(optimizer::MapElitesParams{{p.bins}, p.evaluations, p.initial, p.batch});
}

std::vector<double> duty_factors(std::span<const double> contacts, std::size_t feet) {
  if (feet == 0 || contacts.empty() || contacts.size() % feet != 0)
    throw core::InputError(fmt::format(
        "a descriptor of {} values is not a contact matrix of {} feet", contacts.size(), feet));
  const std::size_t steps = contacts.size() / feet;
  std::vector<double> duty(feet, 0.0);
  for (std::size_t foot = 0; foot < feet; ++foot)
    for (std::size_t step = 0; step < steps; ++step)
      duty[foot] += contacts[foot * steps + step] / static_cast<double>(steps);
  return duty;
}

std::vector<MapEntry> make_map(const MapParams& params, const adaptation::SelfModel& self_model,
                               std::size_t feet, std::uint64_t seed,
                               const std::function<void(const optimizer::MapProgress&)>& progress) {
  validate(params);
  const optimizer::DiscreteMutation variation(
      {self_model.parameter_count(), params.levels, params.mutation_probability});
  optimizer::MapElitesProblem<optimizer::DiscreteGenome> problem;
  problem.evaluate =
      [&](const optimizer::DiscreteGenome& genome) -> std::optional<optimizer::Behaviour> {
    const std::optional<adaptation::Prediction> p =
        self_model.predict(variation.to_unit_interval(genome));
    if (!p) return std::nullopt;
    return optimizer::Behaviour{p->performance, duty_factors(p->descriptor, feet)};
  };
  problem.random = [&](core::Rng& rng) { return variation.random(rng); };
  problem.mutate = [&](optimizer::DiscreteGenome& genome, core::Rng& rng) {
    variation.mutate(genome, rng);
  };
  const optimizer::MapElitesParams elites{std::vector<std::size_t>(feet, params.bins),
                                          params.evaluations, params.initial, params.batch};
  const auto map = optimizer::map_elites(elites, problem, seed, progress);
  std::vector<MapEntry> entries;
  for (std::size_t cell : map.filled()) {
    const auto& elite = *map.cell(cell);
    entries.push_back({variation.to_unit_interval(elite.genome), elite.behaviour.fitness,
                       elite.behaviour.descriptor});
  }
  return entries;
}

}  // namespace tres::ite
