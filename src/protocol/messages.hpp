#pragma once
// The robot protocol's messages (docs/robot-protocol.md): one JSON object per line, each with
// a "type". Decoding checks every field and throws MessageError naming the field, so a peer's
// mistake becomes an error reply, never a crash. Generic: a trial is a list of parameters and
// a performance; nothing here knows what a leg is beyond "one limb, by index".
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "adaptation/robot.hpp"

namespace tres::protocol {

inline constexpr int kProtocolVersion = 1;
inline constexpr std::size_t kMaxLineBytes = 1 << 20;  // 1 MiB: far above any real message
inline constexpr std::size_t kMaxDepth = 32;  // arrays and objects nested; real messages: 3

// Capabilities a robot may declare in its hello.
inline constexpr const char* kGaitTrial = "gait_trial";
inline constexpr const char* kOneLegAction = "one_leg_action";

// Error codes of an "error" message.
namespace code {
inline constexpr const char* bad_request = "bad_request";      // not JSON, missing/mistyped field
inline constexpr const char* line_too_long = "line_too_long";  // then the server closes
inline constexpr const char* hello_first = "hello_first";      // anything before the hello
inline constexpr const char* unsupported_version = "unsupported_version";
inline constexpr const char* unauthorized = "unauthorized";  // wrong or missing token
inline constexpr const char* unsupported = "unsupported";    // a capability it does not have
inline constexpr const char* invalid_parameters = "invalid_parameters";  // robot refuses them
inline constexpr const char* conflict = "conflict";                      // known id, other request
inline constexpr const char* no_record = "no_record";  // a resend of a request it never answered
inline constexpr const char* robot_failure = "robot_failure";  // the robot failed while running
inline constexpr const char* busy = "busy";                    // too many connections
inline constexpr const char* timeout = "timeout";  // no hello, or no whole line, in time; closes
}  // namespace code

// A message that does not follow the protocol.
class MessageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An error the robot side reports, with its code.
class ServiceError : public std::runtime_error {
 public:
  ServiceError(std::string code, const std::string& message)
      : std::runtime_error(message), code_(std::move(code)) {}
  const std::string& code() const { return code_; }

 private:
  std::string code_;
};

// Parses one line as a JSON object with a string "type"; throws MessageError.
nlohmann::json parse_message(const std::string& line);

// --- client -> robot -------------------------------------------------------------------

struct Hello {
  std::int64_t protocol = kProtocolVersion;  // as sent: any whole number, to answer it by value
  std::optional<std::string> token;
  std::string session;  // the client's run: trial ids are unique within it
  std::string client;   // free text, e.g. "tres 0.1.0"
};

struct TrialRequest {
  std::uint64_t trial_id = 0;  // >= 1, chosen by the client, unique in its session
  adaptation::Parameters parameters;
  std::optional<double> duration;  // asked length of the trial [s]; absent: the robot's own
  bool resend = false;  // "I sent this before and do not know if it ran: answer, never run it"
};

struct OneLegAction {
  std::uint64_t action_id = 0;  // like trial_id, in the same session
  int leg = 0;
  std::vector<double> joint_targets;  // [rad], one per joint of that leg, root first
  std::optional<double> duration;     // [s]
  bool resend = false;
};

// --- robot -> client -------------------------------------------------------------------

struct RobotHello {
  std::int64_t protocol = kProtocolVersion;
  std::string robot;  // its name
  std::vector<std::string> capabilities;
  std::optional<std::size_t> parameter_count;
  std::optional<double> trial_duration;
  nlohmann::json message;  // the whole hello, for fields a client may know (e.g. "simulation")
  bool can(const std::string& capability) const;
};

struct TrialAnswer {
  std::uint64_t trial_id = 0;
  adaptation::Measurement measurement;
  nlohmann::json readings = nlohmann::json::object();  // optional extra sensor values
  bool replayed = false;  // answered from the robot's record, not run again
};

struct Orientation {
  double roll = 0, pitch = 0, yaw = 0;  // [rad]
};

struct OneLegAnswer {
  std::uint64_t action_id = 0;
  std::optional<Orientation> orientation;  // empty when the reading failed ...
  std::string failure;                     // ... and then why
  double duration = 0;
  nlohmann::json readings = nlohmann::json::object();
  bool replayed = false;
};

struct ErrorReply {
  std::string code;
  std::string message;
  std::optional<std::uint64_t> id;  // the trial_id / action_id it answers, when known
};

// Encoders (one line each, no newline) and decoders (of an already parsed message; they
// throw MessageError naming the bad field).
std::string encode(const Hello& m);
std::string encode(const TrialRequest& m);
std::string encode(const OneLegAction& m);
std::string encode(const RobotHello& m);  // m.message's extra fields are kept
std::string encode(const TrialAnswer& m);
std::string encode(const OneLegAnswer& m);
std::string encode(const ErrorReply& m);
std::string ping_message();
std::string pong_message();

Hello decode_hello(const nlohmann::json& m);
TrialRequest decode_trial(const nlohmann::json& m);
OneLegAction decode_one_leg_action(const nlohmann::json& m);
RobotHello decode_robot_hello(const nlohmann::json& m);
TrialAnswer decode_trial_answer(const nlohmann::json& m);
OneLegAnswer decode_one_leg_answer(const nlohmann::json& m);
ErrorReply decode_error(const nlohmann::json& m);

}  // namespace tres::protocol
