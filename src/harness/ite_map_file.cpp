#include "harness/ite_map_file.hpp"

#include <filesystem>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/field_reader.hpp"
#include "core/json_input.hpp"
#include "platforms/shared_files.hpp"

namespace tres::harness {
using nlohmann::json;
using nlohmann::ordered_json;

std::string default_ite_map_path(const std::string& platform) {
  return platforms::data_file(fmt::format("ite-map-{}.json", platform)).string();
}

ordered_json ite_map_json(const IteMapFile& m) {
  ordered_json j;
  j["platform"] = m.platform;
  j["self_model"] = m.self_model;
  j["descriptor"] = "duty factors: per foot, the fraction of control steps it touches the ground";
  j["params"] = {
      {"bins", m.params.bins},       {"evaluations", m.params.evaluations},
      {"initial", m.params.initial}, {"batch", m.params.batch},
      {"levels", m.params.levels},   {"mutation_probability", m.params.mutation_probability}};
  j["seed"] = m.seed;
  j["cells"] = m.cells;
  j["filled"] = m.entries.size();
  j["compute_time_s"] = m.compute_time_s;
  j["threads"] = m.threads;
  j["tres_version"] = m.tres_version;
  j["finished"] = m.finished;
  ordered_json entries = ordered_json::array();
  for (const ite::MapEntry& e : m.entries)
    entries.push_back({{"controller", e.parameters},
                       {"performance", e.performance},
                       {"duty_factors", e.descriptor}});
  j["entries"] = std::move(entries);
  return j;
}

IteMapFile read_ite_map(const std::string& path, const platform::Platform& platform) {
  if (!core::path_exists(path))
    throw core::InputError(fmt::format(
        "the IT&E map '{}' does not exist (make it with: tres ite-map --platform {} --out {})",
        path, platform.name(), path));
  const json root = core::read_json_file(path, "IT&E map");
  const core::FieldReader r(root, path);
  IteMapFile m;
  m.platform = r.get<std::string>("platform");
  if (m.platform != platform.name())
    throw core::InputError(
        fmt::format("{}: a map of the {} platform, not of {}", path, m.platform, platform.name()));
  m.self_model = r.get<json>("self_model");
  m.params.bins = r.get<std::size_t>("params.bins");
  m.params.evaluations = r.get<std::size_t>("params.evaluations");
  m.params.initial = r.get<std::size_t>("params.initial");
  m.params.batch = r.get<std::size_t>("params.batch");
  m.params.levels = r.get<int>("params.levels");
  m.params.mutation_probability = r.get<double>("params.mutation_probability");
  m.seed = r.get<std::uint64_t>("seed");
  m.cells = r.get<std::size_t>("cells");
  m.compute_time_s = r.get<double>("compute_time_s");
  m.threads = r.get<std::size_t>("threads");
  m.tres_version = r.get<std::string>("tres_version");
  m.finished = r.get<std::string>("finished");
  const json entries = r.get<json>("entries");
  if (!entries.is_array() || entries.empty())
    throw core::InputError(fmt::format("{}: 'entries' is not a non-empty list", path));
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const core::FieldReader e(entries[i], path, fmt::format("entries[{}].", i));
    ite::MapEntry entry{e.get<std::vector<double>>("controller"), e.get<double>("performance"),
                        e.get<std::vector<double>>("duty_factors")};
    try {
      platform.check_controller(entry.parameters);
    } catch (const core::InputError& error) {
      throw core::InputError(fmt::format("{}: entry {}: {}", path, i + 1, error.what()));
    }
    if (entry.descriptor.size() != platform.contact_feet().value_or(0))
      throw core::InputError(fmt::format("{}: entry {} has {} duty factors; the {} has {} feet",
                                         path, i + 1, entry.descriptor.size(), platform.name(),
                                         platform.contact_feet().value_or(0)));
    m.entries.push_back(std::move(entry));
  }
  return m;
}

std::string file_fingerprint(const std::string& path) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (const char c : core::read_input_file(path, "IT&E map"))
    hash = (hash ^ static_cast<unsigned char>(c)) * 0x100000001b3ULL;
  return fmt::format("{:016x}", hash);
}

}  // namespace tres::harness
