#pragma once
// IT&E's search (M-BOA, src/ite) on a behaviour map file, as `tres adapt --algorithm ite` runs
// it and as the opening of t-resilience-ite (resilience/opening.hpp): its option, its settings
// in config.json, and the map read back for a run.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/field_reader.hpp"
#include "harness/adapt_algorithms.hpp"
#include "harness/ite_map_file.hpp"
#include "ite/mboa.hpp"
#include "resilience/opening.hpp"

namespace tres::harness {

inline const AlgorithmOption kMapOption = {
    "--map", "the behaviour map (tres ite-map) [data/ite-map-PLATFORM.json]", true};

struct IteSearchSettings {
  std::string map;              // the behaviour map file
  std::string map_fingerprint;  // its bytes' hash (harness/ite_map_file.hpp)
  ite::MboaParams params;
};

// From the options: the map of --map or the platform's shipped one, read now so that a bad map
// is refused before the first trial.
IteSearchSettings configure_ite_search(const AdaptOptions& options,
                                       const platform::Platform& platform);
// config.json's fields: "map", "map_fingerprint" and "params" (M-BOA's); read back from under
// `prefix` ("" for ite's own, "opening." for an opening's).
nlohmann::ordered_json ite_search_json(const IteSearchSettings& settings);
IteSearchSettings read_ite_search(const core::FieldReader& reader, const std::string& prefix);
// The map, refused (core::InputError) when its file changed since the run started.
IteMapFile open_ite_map(const IteSearchSettings& settings, const platform::Platform& platform);
std::string ite_search_header(const IteSearchSettings& settings);

// M-BOA as an opening: it proposes the map's controllers, one a trial, until its own stop rule
// (a measured performance at stop_fraction of its best prediction, or max_trials).
class MboaOpening final : public resilience::Opening {
 public:
  MboaOpening(const ite::MboaParams& params, IteMapFile map);
  MboaOpening(const MboaOpening&) = delete;  // the search holds the map's entries
  MboaOpening& operator=(const MboaOpening&) = delete;
  std::optional<adaptation::Parameters> next() override;
  void learn(const adaptation::Measurement& measurement) override;
  const ite::Mboa& search() const { return search_; }

 private:
  IteMapFile map_;
  ite::Mboa search_;
};

}  // namespace tres::harness
