#pragma once
// An adaptation::Robot on the other end of a TCP connection (docs/robot-protocol.md). It
// retries what is safe to retry (connecting, the hello) and never runs a trial twice by
// accident: a trial whose answer did not come is sent again with the same id and
// "resend": true, which a robot answers from its record and never runs; a robot without a
// record stops the run with a message (the outcome is unknown, a human decides).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "adaptation/journal.hpp"
#include "adaptation/robot.hpp"
#include "protocol/connection.hpp"
#include "protocol/messages.hpp"

namespace tres::protocol {

// Why the robot link failed; the message names the robot, the problem and what to do.
class RobotLinkError : public std::runtime_error {
 public:
  enum class Fault {
    unreachable,      // nothing listens, or it refused every connection attempt
    closed,           // the robot closed the connection before answering
    timeout,          // no answer in time
    garbage,          // a line that is not a protocol message, or not the one expected
    oversized,        // a line longer than the limit
    version,          // another protocol version
    wrong_reply,      // an answer for another trial id, or a robot that changed
    unauthorized,     // token refused
    refused_request,  // the robot refused the request (error reply), nothing ran
    robot_failure,    // the robot failed while running it
    outcome_unknown,  // it may or may not have run, and the robot has no record of it
  };
  RobotLinkError(Fault fault, const std::string& message)
      : std::runtime_error(message), fault_(fault) {}
  Fault fault() const { return fault_; }

 private:
  Fault fault_;
};

struct RemoteRobotOptions {
  std::optional<std::string> token;
  std::string session;  // names the client's run; the same across its resumptions
  std::string client = "tres";
  // The last request sent, fsynced before sending (JSON lines): a later process that asks
  // the same trial again knows it may have run, and resends it instead of running it.
  std::optional<std::filesystem::path> request_log;
  std::optional<double> trial_duration;  // asked of the robot; absent: the robot's own
  double connect_timeout = 5;            // [s] per attempt
  double hello_timeout = 10;             // [s] for the hello and ping answers
  double reply_timeout = 600;            // [s] for a trial's answer
  int connect_attempts = 4;              // connecting is always safe to retry
  double retry_delay = 0.5;              // [s] before the 2nd attempt, doubled after each
  int resends = 2;                       // reconnections while a trial's answer is missing
  std::size_t max_line_bytes = kMaxLineBytes;
};

class RemoteRobot final : public adaptation::Robot {
 public:
  // Connects and exchanges hellos; throws RobotLinkError, or core::InputError for a request
  // log that belongs to another run.
  RemoteRobot(Address address, RemoteRobotOptions options);
  ~RemoteRobot() override;

  adaptation::Measurement trial(std::span<const double> parameters,
                                std::uint64_t trial_id) override;
  OneLegAnswer one_leg_action(OneLegAction action);

  const RobotHello& hello() const { return hello_; }
  const Address& address() const { return address_; }
  const nlohmann::json& last_readings() const { return last_readings_; }
  std::size_t replayed() const { return replayed_; }  // answers from the robot's record

 private:
  template <class Request>
  nlohmann::json request(Request request, const char* kind, std::uint64_t id);
  void connect();
  void ensure_connected();
  std::optional<nlohmann::json> await(const char* kind, std::uint64_t id, double timeout,
                                      RobotLinkError::Fault& lost);
  bool logged_as_sent(const nlohmann::json& request) const;
  [[noreturn]] void fail(RobotLinkError::Fault fault, const std::string& what);

  Address address_;
  RemoteRobotOptions options_;
  std::optional<Connection> connection_;
  RobotHello hello_;
  nlohmann::json last_request_;  // the request log's last line, when there is one
  std::unique_ptr<adaptation::LineAppender> log_;
  nlohmann::json last_readings_ = nlohmann::json::object();
  std::size_t replayed_ = 0;
};

}  // namespace tres::protocol
