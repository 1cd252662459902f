#include "protocol/remote_robot.hpp"

#include <chrono>
#include <thread>

#include <fmt/format.h>

#include "core/clock.hpp"
#include "core/error.hpp"
#include "core/json_input.hpp"

namespace tres::protocol {
namespace {

using nlohmann::json;
using Fault = RobotLinkError::Fault;

// The last whole line of the request log (nothing when there is none). Requests are
// appended with one write and sent only after it, so a line cut short by a crash (or ended
// afterwards) was never sent: it does not count.
std::optional<json> last_logged_request(const std::filesystem::path& path, bool& cut) {
  cut = false;
  if (!core::path_exists(path)) return std::nullopt;
  const std::string text = core::read_input_file(path, "the request log", core::kMaxJournalBytes);
  cut = !text.empty() && text.back() != '\n';
  const std::string whole = text.substr(0, text.rfind('\n') + 1);  // "" when no newline
  if (whole.empty()) return std::nullopt;
  const std::size_t previous = whole.rfind('\n', whole.size() - 2);
  const std::string line = whole.substr(previous == std::string::npos ? 0 : previous + 1);
  try {
    json entry = core::parse_json(line, "the request log's last line");
    if (entry.is_object() && entry.contains("request")) return entry;
  } catch (const core::InputError&) {
  }
  return std::nullopt;  // a line cut short by a crash (and then ended): never sent
}

}  // namespace

RemoteRobot::RemoteRobot(Address address, RemoteRobotOptions options)
    : address_(std::move(address)), options_(std::move(options)) {
  bool cut = false;
  if (options_.request_log)
    if (auto last = last_logged_request(*options_.request_log, cut)) last_request_ = *last;
  connect();
  // Only once the robot answered: a robot that cannot be reached leaves no empty log behind.
  if (options_.request_log) {
    log_ = std::make_unique<adaptation::LineAppender>(*options_.request_log, false, true);
    if (cut) log_->append("");  // ends the cut line, so the next request has a line of its own
  }
}

RemoteRobot::~RemoteRobot() = default;

void RemoteRobot::fail(Fault fault, const std::string& what) {
  connection_.reset();
  throw RobotLinkError(fault, fmt::format("robot at {}: {}", address_.text(), what));
}

void RemoteRobot::connect() {
  connection_.reset();
  double delay = options_.retry_delay;
  std::string failure;
  for (int attempt = 1; attempt <= options_.connect_attempts; ++attempt) {
    if (attempt > 1) {
      std::this_thread::sleep_for(std::chrono::duration<double>(delay));
      delay *= 2;
    }
    try {
      connection_ = Connection::open(address_, options_.connect_timeout);
    } catch (const ConnectError& e) {
      failure = e.what();
      continue;
    }
    connection_->write_line(
        encode(Hello{kProtocolVersion, options_.token, options_.session, options_.client}));
    const ReadResult read = connection_->read_line(options_.hello_timeout, options_.max_line_bytes);
    if (read.status == ReadResult::Status::closed || read.status == ReadResult::Status::timeout) {
      // Nothing was asked of the robot yet: trying again is safe.
      failure = fmt::format("cannot connect to the robot at {}: it {}", address_.text(),
                            read.status == ReadResult::Status::closed
                                ? "accepted the connection and closed it without a hello"
                                : fmt::format("sent no hello within {} s", options_.hello_timeout));
      connection_.reset();
      continue;
    }
    if (read.status == ReadResult::Status::too_long)
      fail(Fault::oversized,
           fmt::format("its hello is longer than {} bytes", options_.max_line_bytes));
    json message;
    try {
      message = parse_message(read.line);
    } catch (const MessageError& e) {
      fail(Fault::garbage, fmt::format("its hello is not a protocol message: {}", e.what()));
    }
    if (message["type"] == "error") {
      const ErrorReply error = decode_error(message);
      if (error.code == code::busy) {
        failure = fmt::format("the robot at {} is busy: {}", address_.text(), error.message);
        connection_.reset();
        continue;
      }
      if (error.code == code::unauthorized)
        fail(Fault::unauthorized,
             fmt::format("the token was refused ({}): give the robot's token with --robot-token",
                         error.message));
      if (error.code == code::unsupported_version)
        fail(Fault::version,
             fmt::format("it refused protocol version {}: {}", kProtocolVersion, error.message));
      fail(Fault::refused_request,
           fmt::format("it refused the hello: {} ({})", error.message, error.code));
    }
    if (message["type"] != "hello")
      fail(Fault::garbage, fmt::format("it answered the hello with a '{}' message",
                                       message["type"].get<std::string>()));
    if (message.contains("protocol") && message["protocol"] != kProtocolVersion)
      fail(Fault::version, fmt::format("it speaks protocol version {}; this tres speaks {}",
                                       message["protocol"].dump(), kProtocolVersion));
    RobotHello hello;
    try {
      hello = decode_robot_hello(message);
    } catch (const MessageError& e) {
      fail(Fault::garbage, fmt::format("its hello is malformed: {}", e.what()));
    }
    if (!hello_.message.is_null() && hello.message != hello_.message)
      fail(Fault::wrong_reply,
           fmt::format("the robot changed since the run began: it said {}, and now {}",
                       hello_.message.dump(), hello.message.dump()));
    hello_ = std::move(hello);
    return;
  }
  connection_.reset();
  throw RobotLinkError(Fault::unreachable,
                       fmt::format("{} (after {} attempts); is the robot server running?", failure,
                                   options_.connect_attempts));
}

void RemoteRobot::ensure_connected() {
  if (connection_ && !connection_->closed_or_noisy() && connection_->write_line(ping_message())) {
    // A round trip before each request, so a connection the robot dropped while idle is
    // found now, when reconnecting is safe, and not after the request went out.
    const ReadResult read = connection_->read_line(options_.hello_timeout, options_.max_line_bytes);
    if (read.status == ReadResult::Status::line) {
      try {
        if (parse_message(read.line)["type"] == "pong") return;
      } catch (const MessageError&) {
      }
      fail(Fault::garbage, fmt::format("it answered a ping with '{}'", read.line.substr(0, 200)));
    }
  }
  connect();
}

bool RemoteRobot::logged_as_sent(const json& request) const {
  if (last_request_.is_null() || last_request_.value("session", "") != options_.session)
    return false;
  const json& last = last_request_["request"];
  if (last.value("type", "") != request["type"] ||
      last.value(request["type"] == "trial" ? "trial_id" : "action_id", json()) !=
          request[request["type"] == "trial" ? "trial_id" : "action_id"])
    return false;
  if (last != request)
    throw core::InputError(
        fmt::format("{}: its last request has the id of this one but was another request: this log "
                    "belongs to another run",
                    options_.request_log->string()));
  return true;
}

std::optional<json> RemoteRobot::await(const char* kind, std::uint64_t id, double timeout,
                                       Fault& lost) {
  const ReadResult read = connection_->read_line(timeout, options_.max_line_bytes);
  if (read.status == ReadResult::Status::closed) {
    lost = Fault::closed;
    return std::nullopt;
  }
  if (read.status == ReadResult::Status::timeout) {
    lost = Fault::timeout;
    return std::nullopt;
  }
  if (read.status == ReadResult::Status::too_long)
    fail(Fault::oversized, fmt::format("its answer to {} {} is longer than {} bytes", kind, id,
                                       options_.max_line_bytes));
  json message;
  try {
    message = parse_message(read.line);
  } catch (const MessageError& e) {
    fail(Fault::garbage, fmt::format("its answer to {} {} is not a protocol message ({}): '{}'",
                                     kind, id, e.what(), read.line.substr(0, 200)));
  }
  return message;
}

template <class Request>
json RemoteRobot::request(Request request, const char* kind, std::uint64_t id) {
  json canonical = core::parse_json(encode(request), "a request");
  canonical.erase("resend");
  // Sent by an earlier process without an answer that reached the journal: it may have run.
  request.resend = logged_as_sent(canonical);
  if (!request.resend && log_) {
    json entry = {
        {"session", options_.session}, {"request", canonical}, {"time", core::utc_timestamp()}};
    log_->append(entry.dump());
    last_request_ = entry;
  }
  const std::string expected_type = kind == std::string("trial") ? "result" : "one_leg_result";
  const char* id_field = kind == std::string("trial") ? "trial_id" : "action_id";
  Fault lost = Fault::closed;
  for (int resend = 0;; ++resend) {
    try {
      ensure_connected();
    } catch (const RobotLinkError& e) {
      if (!request.resend) throw;
      throw RobotLinkError(Fault::outcome_unknown,
                           fmt::format("{}; {} {} was sent before and its answer never came: once "
                                       "the robot is back, resume and it will be asked again (a "
                                       "robot that ran it answers from its record)",
                                       e.what(), kind, id));
    }
    std::optional<json> reply;
    if (connection_->write_line(encode(request)))
      reply = await(kind, id, options_.reply_timeout, lost);
    else
      lost = Fault::closed;
    if (reply) {
      const std::string type = (*reply)["type"].get<std::string>();
      if (type == "error") {
        ErrorReply error;
        try {
          error = decode_error(*reply);
        } catch (const MessageError& e) {
          fail(Fault::garbage,
               fmt::format("a malformed error reply to {} {}: {}", kind, id, e.what()));
        }
        if (error.code == code::no_record)
          fail(Fault::outcome_unknown,
               fmt::format("{} {} was sent and no answer came back, and the robot has no record of "
                           "it ({}). Whether it ran is unknown, so it is not run again "
                           "silently: check the robot; to run it again, delete the last line "
                           "of {} and resume",
                           kind, id, error.message,
                           options_.request_log ? options_.request_log->string()
                                                : std::string("the request log")));
        if (error.code == code::robot_failure)
          fail(Fault::robot_failure,
               fmt::format("the robot failed while running {} {}: {}", kind, id, error.message));
        if (error.code == code::unauthorized)
          fail(Fault::unauthorized, fmt::format("{} {} refused: {}", kind, id, error.message));
        fail(Fault::refused_request,
             fmt::format("it refused {} {}: {} ({})", kind, id, error.message, error.code));
      }
      if (type != expected_type)
        fail(Fault::garbage, fmt::format("it answered {} {} with a '{}' message", kind, id, type));
      const json& answered = (*reply)[id_field];
      if (answered != id)
        fail(Fault::wrong_reply, fmt::format("it answered {} {} with the answer of {} {}", kind, id,
                                             kind, answered.dump()));
      return *reply;
    }
    // The request may have reached the robot: from now on, only ever resend it.
    connection_.reset();
    request.resend = true;
    if (resend >= options_.resends)
      fail(Fault::outcome_unknown,
           fmt::format("{} while {} {} was under way, {} times; the robot may have run it. Resume "
                       "once the robot answers again: the same {} id is sent, with resend, and "
                       "a robot that ran it answers from its record",
                       lost == Fault::closed
                           ? "the connection closed"
                           : fmt::format("no answer within {} s", options_.reply_timeout),
                       kind, id, resend + 1, kind));
  }
}

adaptation::Measurement RemoteRobot::trial(std::span<const double> parameters,
                                           std::uint64_t trial_id) {
  if (!hello_.can(kGaitTrial))
    fail(Fault::refused_request, "it does not declare the 'gait_trial' capability");
  TrialRequest request{trial_id, adaptation::Parameters(parameters.begin(), parameters.end()),
                       options_.trial_duration, false};
  const json reply = this->request(request, "trial", trial_id);
  TrialAnswer answer;
  try {
    answer = decode_trial_answer(reply);
  } catch (const MessageError& e) {
    fail(Fault::garbage,
         fmt::format("its answer to trial {} is malformed: {}", trial_id, e.what()));
  }
  if (answer.replayed) ++replayed_;
  last_readings_ = answer.readings;
  return answer.measurement;
}

OneLegAnswer RemoteRobot::one_leg_action(OneLegAction action) {
  if (!hello_.can(kOneLegAction))
    fail(Fault::refused_request, "it does not declare the 'one_leg_action' capability");
  action.resend = false;
  const std::uint64_t id = action.action_id;
  const json reply = request(action, "action", id);
  OneLegAnswer answer;
  try {
    answer = decode_one_leg_answer(reply);
  } catch (const MessageError& e) {
    fail(Fault::garbage, fmt::format("its answer to action {} is malformed: {}", id, e.what()));
  }
  if (answer.replayed) ++replayed_;
  return answer;
}

}  // namespace tres::protocol
