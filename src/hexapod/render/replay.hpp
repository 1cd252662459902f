#pragma once
// A recorded trial shown again in MuJoCo: the damaged robot's model (its own copy, with the
// damaged parts coloured), posed from recorded generalized coordinates by forward kinematics
// only. No physics runs here, so what is shown is what the engine that recorded the poses did.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "hexapod/mujoco_self_model.hpp"
#include "hexapod/rollout.hpp"

struct mjModel_;
struct mjData_;

namespace tres::render {

// Colours of the damage marks (RGBA); a lost leg is simply absent.
inline constexpr std::array<float, 4> kShortenedColour{0.90f, 0.10f, 0.10f, 1};
inline constexpr std::array<float, 4> kUnpoweredColour{1.00f, 0.55f, 0.00f, 1};
inline constexpr std::array<float, 4> kBlockedColour{0.60f, 0.20f, 0.85f, 1};

class PoseReplay {
 public:
  // `robot` is the damaged robot (MujocoHexapod(paper_hexapod(), damage)): its plan says
  // which parts to mark, its compiled model is copied.
  explicit PoseReplay(const hexapod::MujocoHexapod& robot);
  ~PoseReplay();
  PoseReplay(const PoseReplay&) = delete;
  PoseReplay& operator=(const PoseReplay&) = delete;

  void show(const hexapod::RobotPose& pose);  // sets qpos, runs mj_kinematics

  std::array<double, 3> body_position() const;
  // Height of the lowest point of the leg's foot (its tibia capsule); empty for a lost leg.
  std::optional<double> foot_bottom(int leg) const;

  // "red: shortened" and the like, for the marks this robot carries.
  std::vector<std::string> legend() const;

  mjModel_* model() { return model_; }  // for the renderer (offscreen buffer size)
  const mjModel_* model() const { return model_; }
  mjData_* data() { return data_; }

 private:
  void mark_damage(const hexapod::BodyPlan& plan);

  mjModel_* model_ = nullptr;
  mjData_* data_ = nullptr;
  int body_ = -1;
  std::array<int, hexapod::kJoints> joint_qpos_{};
  std::array<std::optional<int>, hexapod::kLegs> foot_geom_{};
  bool shortened_ = false, unpowered_ = false, blocked_ = false;
};

}  // namespace tres::render
