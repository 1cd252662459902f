#include "harness/algorithms/ite_search.hpp"

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/number_fields.hpp"

namespace tres::harness {
using nlohmann::ordered_json;

namespace {

// M-BOA's parameters as config.json's "params" records them.
constexpr core::NumberField<ite::MboaParams> kMboaFields[] = {
    {"kappa", &ite::MboaParams::kappa},
    {"stop_fraction", &ite::MboaParams::stop_fraction},
    {"length_scale", &ite::MboaParams::length_scale},
    {"signal_variance", &ite::MboaParams::signal_variance},
    {"noise_variance", &ite::MboaParams::noise_variance},
    {"max_trials", &ite::MboaParams::max_trials}};

}  // namespace

IteSearchSettings configure_ite_search(const AdaptOptions& o, const platform::Platform& platform) {
  IteSearchSettings s;
  s.map = o.text(kMapOption.flag).value_or(default_ite_map_path(platform.name()));
  read_ite_map(s.map, platform);
  s.map_fingerprint = file_fingerprint(s.map);
  ite::validate(s.params);
  return s;
}

ordered_json ite_search_json(const IteSearchSettings& s) {
  ordered_json j;
  j["map"] = s.map;
  j["map_fingerprint"] = s.map_fingerprint;
  j["params"] = core::numbers_json(s.params, kMboaFields);
  return j;
}

IteSearchSettings read_ite_search(const core::FieldReader& r, const std::string& prefix) {
  IteSearchSettings s;
  s.map = r.get<std::string>(prefix + "map");
  s.map_fingerprint = r.get<std::string>(prefix + "map_fingerprint");
  s.params = core::read_numbers(r, prefix + "params.", kMboaFields);
  ite::validate(s.params);
  return s;
}

IteMapFile open_ite_map(const IteSearchSettings& s, const platform::Platform& platform) {
  if (file_fingerprint(s.map) != s.map_fingerprint)
    throw core::InputError(fmt::format(
        "the IT&E map {} has changed since this run started (fingerprint {} recorded): restore "
        "it to resume",
        s.map, s.map_fingerprint));
  return read_ite_map(s.map, platform);
}

std::string ite_search_header(const IteSearchSettings& s) {
  return fmt::format(
      "M-BOA on the map {}: UCB (kappa {}), stops at {} of the best prediction or after {} trials",
      s.map, s.params.kappa, s.params.stop_fraction, s.params.max_trials);
}

MboaOpening::MboaOpening(const ite::MboaParams& params, IteMapFile map)
    : map_(std::move(map)), search_(params, map_.entries) {}

std::optional<adaptation::Parameters> MboaOpening::next() {
  const std::optional<ite::MboaTrial> t = search_.next();
  if (!t) return std::nullopt;
  return t->parameters;
}

void MboaOpening::learn(const adaptation::Measurement& measurement) {
  search_.learn(measurement);
}

}  // namespace tres::harness
