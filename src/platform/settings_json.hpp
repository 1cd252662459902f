#pragma once
// The JSON around a platform's own settings fields, the same for every platform: config.json's
// "robot" (the settings with their reset time) and the simulated robot server's hello
// ("simulation": the spec). Each platform puts its engine, and what identifies its robot,
// first.
#include <string>

#include <nlohmann/json.hpp>

#include "platform/platform.hpp"

namespace tres::platform {

// {"engine": ENGINE, "reset_time": T, then the settings' fields}.
inline nlohmann::ordered_json settings_json(const std::string& engine,
                                            const RobotSettings& settings) {
  nlohmann::ordered_json j = {{"engine", engine}, {"reset_time", settings.reset_time}};
  j.update(settings.fields);
  return j;
}

// `head`, then the spec's damage (text and JSON), sensor seed, sensors with the reset time
// among them, and physics.
inline nlohmann::ordered_json spec_json(nlohmann::ordered_json head, const RobotSpec& spec) {
  nlohmann::ordered_json sensors = spec.settings.fields.at("sensors");
  sensors["reset_time"] = spec.settings.reset_time;
  head["damage"] = spec.damage.text;
  head["damage_json"] = spec.damage.json;
  head["sensor_seed"] = spec.sensor_seed;
  head["sensors"] = sensors;
  head["physics"] = spec.settings.fields.at("physics");
  return head;
}

}  // namespace tres::platform
