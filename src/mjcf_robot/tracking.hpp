#pragma once
// A described robot's tracking conditions (TrackingLoss) and the parts it names, as the
// description and config.json's "robot.sensors" give them: one reader and one writer for both.
#include <string>

#include <nlohmann/json.hpp>

#include "mjcf_robot/description.hpp"

namespace tres::mjcf_robot {

// A geom's name, {"geom": NAME} or {"body": NAME}; core::InputError naming `what` and `field`.
Part read_part(const nlohmann::json& node, const std::string& what, const std::string& field);
nlohmann::ordered_json part_json(const Part& part);
std::string part_text(const Part& part);  // "geom 'x'", "body 'y'"

// {"tilt_above": RAD, "upside_down": BOOL, "turn_rate_above": RAD/S, "floor_contact": [PART...]},
// each key optional; `field` is where the object sits ("trial.sensors.lost_when"). Names are
// checked against the model elsewhere (Layout).
TrackingLoss read_tracking(const nlohmann::json& node, const std::string& what,
                           const std::string& field);
nlohmann::ordered_json tracking_json(const TrackingLoss& tracking);

// What a config.json written before tracking conditions were described meant: lost beyond
// `lost_tilt` or when a geom of the root body touched the floor.
TrackingLoss tracking_before_described(double lost_tilt, const std::string& root_body);

}  // namespace tres::mjcf_robot
