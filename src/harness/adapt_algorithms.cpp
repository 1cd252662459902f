#include "harness/adapt_algorithms.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "core/error.hpp"

namespace tres::harness {

// Each algorithm's entry, defined in its file (harness/algorithms/).
Algorithm t_resilience_entry();
Algorithm local_search_entry();
Algorithm policy_gradient_entry();
Algorithm self_modeling_entry();
Algorithm reference_entry();
Algorithm predefined_entry();
Algorithm ite_entry();
std::vector<Algorithm> t_resilience_variant_entries();

// The registry, in the order of --help and of algorithm_names().
const std::vector<Algorithm>& algorithms() {
  static const std::vector<Algorithm> table = [] {
    std::vector<Algorithm> entries = {t_resilience_entry(),
                                      local_search_entry(),
                                      policy_gradient_entry(),
                                      self_modeling_entry(),
                                      reference_entry(),
                                      predefined_entry(),
                                      ite_entry()};
    for (Algorithm& variant : t_resilience_variant_entries()) entries.push_back(std::move(variant));
    return entries;
  }();
  return table;
}

bool on_off_option(const AdaptOptions& o, const char* flag, bool preset) {
  const std::optional<std::string> value = o.text(flag);
  if (!value) return preset;
  if (*value == "on") return true;
  if (*value == "off") return false;
  throw core::InputError(fmt::format("{} '{}' is not allowed: use on or off", flag, *value));
}

std::string algorithm_names() {
  std::string names;
  for (const Algorithm& a : algorithms())
    names += (names.empty() ? "" : " | ") + std::string(a.name);
  return names;
}

namespace {
// The algorithm of that name, or nullptr: for the lenient queries below.
const Algorithm* algorithm_named(const std::string& name) {
  for (const Algorithm& a : algorithms())
    if (name == a.name) return &a;
  return nullptr;
}
}  // namespace

bool has_budget_variants(const std::string& name) {
  const Algorithm* a = algorithm_named(name);
  return a && a->budget_variants;
}

bool is_paper_algorithm(const std::string& name) {
  const Algorithm* a = algorithm_named(name);
  return a && a->campaign.paper;
}

std::string algorithm_label(const std::string& name) {
  const Algorithm* a = algorithm_named(name);
  return a ? a->label : name;
}

const Algorithm& find_algorithm(const std::string& name) {
  if (const Algorithm* a = algorithm_named(name)) return *a;
  throw core::InputError(
      fmt::format("--algorithm '{}' is not an algorithm: use one of {}", name, algorithm_names()));
}

std::vector<AlgorithmFlag> algorithm_flags() {
  std::vector<AlgorithmFlag> flags;
  for (const Algorithm& a : algorithms())
    for (const AlgorithmOption& option : a.options) {
      auto same = [&](const AlgorithmFlag& f) { return std::string(f.option.flag) == option.flag; };
      auto found = std::find_if(flags.begin(), flags.end(), same);
      if (found == flags.end()) found = flags.insert(flags.end(), {option, {}});
      found->owners.push_back(a.name);
    }
  return flags;
}

void check_algorithm_options(const AdaptOptions& o, const std::string& algorithm) {
  const std::vector<AlgorithmFlag> flags = algorithm_flags();
  for (const auto& [flag, value] : o.algorithm_options) {
    const auto f = std::find_if(flags.begin(), flags.end(), [&](const AlgorithmFlag& known) {
      return flag == known.option.flag;
    });
    if (f == flags.end())
      throw core::InputError(fmt::format("{} is not an option of any algorithm", flag));
    if (std::find(f->owners.begin(), f->owners.end(), algorithm) == f->owners.end())
      throw core::InputError(fmt::format("{} applies to --algorithm {} only, not to {}", flag,
                                         fmt::join(f->owners, ", "), algorithm));
    if (const long long* number = std::get_if<long long>(&value);
        number && (*number < f->option.minimum || *number > f->option.maximum))
      throw core::InputError(fmt::format("{} must be at least {} and at most {} (got {})", flag,
                                         f->option.minimum, f->option.maximum, *number));
  }
}

}  // namespace tres::harness
