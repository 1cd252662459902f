#pragma once
// The behaviour map of `tres adapt --algorithm ite` (Intelligent Trial and Error), as a file:
// made once per platform by `tres ite-map` and shipped like data/predefined-G.json, with what
// making it cost. One writer (ite_map_json) and one reader (read_ite_map).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ite/behaviour_map.hpp"
#include "platform/platform.hpp"

namespace tres::harness {

struct IteMapFile {
  std::string platform;
  nlohmann::ordered_json self_model;  // the self-model settings it was made in
  ite::MapParams params;
  std::uint64_t seed = 0;
  std::size_t cells = 0;      // bins ^ feet
  double compute_time_s = 0;  // making it, wall time
  std::size_t threads = 0;    // worker threads it had
  std::string tres_version;
  std::string finished;  // UTC
  std::vector<ite::MapEntry> entries;
};

// Where a platform's shipped map is: data/ite-map-PLATFORM.json among the program's shipped
// files (platforms/shared_files.hpp), whatever the working directory.
std::string default_ite_map_path(const std::string& platform);

nlohmann::ordered_json ite_map_json(const IteMapFile& map);
// core::InputError naming the file and the field, when it is missing, not a map, of another
// platform, or holds a controller the platform refuses.
IteMapFile read_ite_map(const std::string& path, const platform::Platform& platform);
// FNV-1a of the file's bytes in hex: a run records it, and a resume refuses a changed map.
std::string file_fingerprint(const std::string& path);

}  // namespace tres::harness
