// The robot protocol on loopback with real sockets: a fault-injecting server against the
// client (RemoteRobot), malformed clients against the real server, and the server's record
// of answered trials. Generic: a fake robot whose performance is the sum of its parameters.
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "protocol/connection.hpp"
#include "protocol/messages.hpp"
#include "protocol/remote_robot.hpp"
#include "protocol/server.hpp"

namespace tres::protocol {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Fault = RobotLinkError::Fault;

const std::vector<double> kParameters = {0.25, 0.5, 1.0};

double sum(const std::vector<double>& values) {
  double total = 0;
  for (double v : values) total += v;
  return total;
}

// Runs `script` on each accepted connection, one after the other, on a thread of its own.
class FaultServer {
 public:
  using Script = std::function<void(Connection&, int number)>;
  explicit FaultServer(Script script)
      : script_(std::move(script)), listener_("127.0.0.1", 0), thread_([this] { loop(); }) {}
  ~FaultServer() {
    stop_ = true;
    thread_.join();
  }
  Address address() const { return {"127.0.0.1", listener_.port()}; }
  int connections() const { return connections_; }

 private:
  void loop() {
    while (!stop_) {
      std::optional<Connection> c = listener_.accept(0.02);
      if (c) script_(*c, ++connections_);
    }
  }
  Script script_;
  Listener listener_;
  std::atomic<bool> stop_ = false;
  std::atomic<int> connections_ = 0;
  std::thread thread_;
};

json read_message(Connection& c) {
  const ReadResult r = c.read_line(2.0, kMaxLineBytes);
  if (r.status != ReadResult::Status::line) return json();
  return json::parse(r.line);
}

void send_hello(Connection& c, int protocol = kProtocolVersion) {
  read_message(c);  // the client's hello
  c.write_line(json{{"type", "hello"},
                    {"protocol", protocol},
                    {"robot", "fault robot"},
                    {"capabilities", {kGaitTrial}}}
                   .dump());
}

// Answers pings until a trial request comes; returns it (null when the client went away).
json next_trial(Connection& c) {
  while (true) {
    const json m = read_message(c);
    if (m.is_null() || m["type"] != "ping") return m;
    c.write_line(pong_message());
  }
}

std::string answer(const json& trial, double performance, bool replayed = false) {
  json reply = {{"type", "result"},
                {"trial_id", trial["trial_id"]},
                {"performance", performance},
                {"lost_reason", ""},
                {"duration", 13.0}};
  if (replayed) reply["replayed"] = true;
  return reply.dump();
}

RemoteRobotOptions fast_options() {
  RemoteRobotOptions o;
  o.session = "test-session";
  o.connect_timeout = 1;
  o.hello_timeout = 1;
  o.reply_timeout = 0.3;
  o.connect_attempts = 3;
  o.retry_delay = 0.01;
  o.resends = 1;
  return o;
}

// The fault a trial (or the connection) ends with, and its message.
RobotLinkError link_error(const std::function<void()>& action) {
  try {
    action();
  } catch (const RobotLinkError& e) {
    return e;
  }
  ADD_FAILURE() << "no RobotLinkError";
  return RobotLinkError(Fault::garbage, "none");
}

void expect_fault(const RobotLinkError& e, Fault fault, const std::string& text) {
  EXPECT_EQ(e.fault(), fault) << e.what();
  EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
}

// ---------------------------------------------------------------------------------------
// Client faults

TEST(RobotProtocolFaults, NotThere) {
  Address address;
  {
    Listener gone("127.0.0.1", 0);  // a port that was free a moment ago, now closed
    address = {"127.0.0.1", gone.port()};
  }
  expect_fault(link_error([&] { RemoteRobot robot(address, fast_options()); }), Fault::unreachable,
               "connection refused");
}

TEST(RobotProtocolFaults, RefusedAtHelloIsRetriedThenReported) {
  FaultServer server([](Connection&, int) {});  // accepts and closes at once
  const RobotLinkError e = link_error([&] { RemoteRobot robot(server.address(), fast_options()); });
  expect_fault(e, Fault::unreachable, "closed it without a hello");
  EXPECT_EQ(server.connections(), 3);  // connecting is safe to retry: every attempt was made
}

TEST(RobotProtocolFaults, ClosedMidTrialIsResentAndAnsweredFromTheRecord) {
  std::vector<bool> resent;
  FaultServer server([&](Connection& c, int number) {
    send_hello(c);
    const json trial = next_trial(c);
    resent.push_back(trial.value("resend", false));
    if (number == 1) return;  // closes with the trial under way
    c.write_line(answer(trial, 0.42, true));
  });
  RemoteRobot robot(server.address(), fast_options());
  const adaptation::Measurement m = robot.trial(kParameters, 1);
  ASSERT_TRUE(m.performance);
  EXPECT_DOUBLE_EQ(*m.performance, 0.42);
  EXPECT_EQ(robot.replayed(), 1u);
  EXPECT_EQ(resent, (std::vector<bool>{false, true}));  // the repeat says it is one
}

TEST(RobotProtocolFaults, ClosedMidTrialWithoutARecordStops) {
  FaultServer server([](Connection& c, int number) {
    send_hello(c);
    const json trial = next_trial(c);
    if (number == 1) return;
    c.write_line(encode(ErrorReply{code::no_record, "no record of trial 1", 1}));
  });
  RemoteRobot robot(server.address(), fast_options());
  expect_fault(link_error([&] { robot.trial(kParameters, 1); }), Fault::outcome_unknown,
               "not run again silently");
}

TEST(RobotProtocolFaults, SilentPastTheTimeoutIsResent) {
  FaultServer server([](Connection& c, int number) {
    send_hello(c);
    const json trial = next_trial(c);
    if (number == 1) {
      std::this_thread::sleep_for(std::chrono::milliseconds(500));  // past the 0.3 s timeout
      return;
    }
    c.write_line(answer(trial, 0.5, true));
  });
  RemoteRobot robot(server.address(), fast_options());
  EXPECT_DOUBLE_EQ(*robot.trial(kParameters, 1).performance, 0.5);
  EXPECT_EQ(server.connections(), 2);
}

TEST(RobotProtocolFaults, SilentEveryTimeStopsWithTheTimeout) {
  FaultServer server([](Connection& c, int) {
    send_hello(c);
    next_trial(c);
    std::this_thread::sleep_for(std::chrono::milliseconds(400));
  });
  RemoteRobot robot(server.address(), fast_options());
  expect_fault(link_error([&] { robot.trial(kParameters, 1); }), Fault::outcome_unknown,
               "no answer within 0.3 s");
}

TEST(RobotProtocolFaults, GarbageLine) {
  FaultServer server([](Connection& c, int) {
    send_hello(c);
    next_trial(c);
    c.write_line("OK 0.42 metres");
  });
  RemoteRobot robot(server.address(), fast_options());
  expect_fault(link_error([&] { robot.trial(kParameters, 1); }), Fault::garbage,
               "not a protocol message");
}

TEST(RobotProtocolFaults, OversizedLine) {
  FaultServer server([](Connection& c, int) {
    send_hello(c);
    next_trial(c);
    c.write_line(std::string(kMaxLineBytes + 1000, 'x'));
  });
  RemoteRobot robot(server.address(), fast_options());
  expect_fault(link_error([&] { robot.trial(kParameters, 1); }), Fault::oversized,
               "longer than 1048576 bytes");
}

TEST(RobotProtocolFaults, WrongProtocolVersion) {
  FaultServer server([](Connection& c, int) { send_hello(c, 2); });
  expect_fault(link_error([&] { RemoteRobot robot(server.address(), fast_options()); }),
               Fault::version, "protocol version 2");
}

TEST(RobotProtocolFaults, ReplyForAnotherTrialId) {
  FaultServer server([](Connection& c, int) {
    send_hello(c);
    json trial = next_trial(c);
    trial["trial_id"] = 8;
    c.write_line(answer(trial, 0.1));
  });
  RemoteRobot robot(server.address(), fast_options());
  expect_fault(link_error([&] { robot.trial(kParameters, 7); }), Fault::wrong_reply,
               "answered trial 7 with the answer of trial 8");
}

TEST(RobotProtocolFaults, RobotFailureIsReported) {
  FaultServer server([](Connection& c, int) {
    send_hello(c);
    next_trial(c);
    c.write_line(encode(ErrorReply{code::robot_failure, "servo 12 overheated", 1}));
  });
  RemoteRobot robot(server.address(), fast_options());
  expect_fault(link_error([&] { robot.trial(kParameters, 1); }), Fault::robot_failure,
               "servo 12 overheated");
}

TEST(RobotProtocolFaults, AnIdleConnectionClosedByTheRobotIsReopenedBeforeTheTrial) {
  FaultServer server([](Connection& c, int number) {
    send_hello(c);
    if (number == 1) return;  // drops the connection while the client computes
    const json trial = next_trial(c);
    EXPECT_FALSE(trial.value("resend", false)) << "a trial that was never sent is no resend";
    c.write_line(answer(trial, 0.3));
  });
  RemoteRobot robot(server.address(), fast_options());
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_DOUBLE_EQ(*robot.trial(kParameters, 1).performance, 0.3);
}

TEST(RobotProtocolFaults, ATrialSentByAnEarlierProcessIsResent) {
  const fs::path log =
      fs::temp_directory_path() / fmt::format("tres-requests-{}.jsonl", ::getpid());
  fs::remove(log);
  std::vector<bool> resent;
  FaultServer server([&](Connection& c, int) {
    send_hello(c);
    while (true) {
      const json trial = next_trial(c);
      if (trial.is_null()) return;
      resent.push_back(trial.value("resend", false));
      c.write_line(answer(trial, 0.2, trial.value("resend", false)));
    }
  });
  {
    RemoteRobotOptions o = fast_options();
    o.request_log = log;
    RemoteRobot first(server.address(), o);
    first.trial(kParameters, 1);  // logged, answered
  }
  // A new process asks trial 1 again (its answer never reached the journal), then trial 2.
  RemoteRobotOptions o = fast_options();
  o.request_log = log;
  {
    RemoteRobot second(server.address(), o);
    second.trial(kParameters, 1);
    second.trial(kParameters, 2);
  }
  EXPECT_EQ(resent, (std::vector<bool>{false, true, false}));
  // The same id for another request means the log is another run's.
  RemoteRobot third(server.address(), o);
  EXPECT_THROW(third.trial(std::vector<double>{0.0, 0.0, 0.0}, 2), core::InputError);
  fs::remove(log);
}

// ---------------------------------------------------------------------------------------
// The real server

class CountingRobot final : public RobotService {
 public:
  RobotHello describe() const override {
    RobotHello hello;
    hello.robot = "counting robot";
    hello.capabilities = {kGaitTrial};
    hello.parameter_count = 3;
    return hello;
  }
  TrialAnswer run_trial(const TrialRequest& request) override {
    if (request.parameters.size() != 3)
      throw ServiceError(code::invalid_parameters, "this robot takes 3 parameters");
    ++runs;
    TrialAnswer answer;
    answer.measurement = {.performance = sum(request.parameters), .duration = 1.0};
    if (request.parameters[0] < 0) answer.measurement.performance = std::nan("");  // a bad sensor
    answer.readings = {{"runs", runs.load()}};
    return answer;
  }
  std::atomic<int> runs = 0;
};

struct RealServer {
  explicit RealServer(ServerOptions options = {}) : server(robot, options) { server.start(); }
  Address address() const { return {"127.0.0.1", server.port()}; }
  CountingRobot robot;
  Server server;
};

TEST(RobotProtocolServer, ARepeatedTrialIsAnsweredFromTheRecord) {
  RealServer s;
  RemoteRobot a(s.address(), fast_options());
  EXPECT_DOUBLE_EQ(*a.trial(kParameters, 1).performance, 1.75);
  EXPECT_EQ(a.last_readings()["runs"], 1);
  // Another connection of the same session asking trial 1 again: answered, not run.
  RemoteRobot b(s.address(), fast_options());
  EXPECT_DOUBLE_EQ(*b.trial(kParameters, 1).performance, 1.75);
  EXPECT_EQ(b.replayed(), 1u);
  EXPECT_EQ(s.robot.runs, 1);
  // The same id for other parameters is a conflict, refused without running.
  expect_fault(link_error([&] {
                 b.trial(std::vector<double>{0.0, 0.0, 0.0}, 1);
               }),
               Fault::refused_request, "conflict");
  // Another session has trials of its own.
  RemoteRobotOptions other = fast_options();
  other.session = "other-session";
  RemoteRobot c(s.address(), other);
  c.trial(kParameters, 1);
  EXPECT_EQ(s.robot.runs, 2);
  // Bad parameters are refused by the robot, and nothing is recorded.
  expect_fault(link_error([&] { c.trial(std::vector<double>{0.5}, 2); }), Fault::refused_request,
               "3 parameters");
  EXPECT_DOUBLE_EQ(*c.trial(kParameters, 2).performance, 1.75);
  EXPECT_EQ(s.robot.runs, 3);
  // An answer that would not decode (NaN) is a robot failure, and not recorded: a resend
  // would otherwise replay it, unreadable, forever.
  const std::vector<double> bad_sensor = {-1.0, 0.0, 0.0};
  expect_fault(link_error([&] { c.trial(bad_sensor, 3); }), Fault::robot_failure,
               "not a valid message");
  expect_fault(link_error([&] { c.trial(bad_sensor, 3); }), Fault::robot_failure,
               "not a valid message");
  EXPECT_EQ(s.robot.runs, 5) << "the failed trial was answered from a record";
}

TEST(RobotProtocolServer, TokenRequired) {
  ServerOptions options;
  options.token = "s3cret";
  RealServer s(options);
  expect_fault(link_error([&] { RemoteRobot robot(s.address(), fast_options()); }),
               Fault::unauthorized, "requires a token");
  RemoteRobotOptions wrong = fast_options();
  wrong.token = "guess";
  expect_fault(link_error([&] { RemoteRobot robot(s.address(), wrong); }), Fault::unauthorized,
               "wrong token");
  RemoteRobotOptions right = fast_options();
  right.token = "s3cret";
  RemoteRobot robot(s.address(), right);
  EXPECT_TRUE(robot.trial(kParameters, 1).performance);
}

// Sends raw lines and returns the replies (one per line sent, until the server closes).
std::vector<json> raw_exchange(const Address& address, const std::vector<std::string>& lines) {
  Connection c = Connection::open(address, 1);
  std::vector<json> replies;
  for (const std::string& line : lines) {
    if (!c.write_line(line)) break;
    const ReadResult r = c.read_line(2, kMaxLineBytes);
    if (r.status != ReadResult::Status::line) break;
    replies.push_back(json::parse(r.line));
  }
  return replies;
}

std::string error_code(const json& reply) {
  return reply.value("type", "") == "error" ? reply.value("code", "") : "not an error";
}

TEST(RobotProtocolServer, MalformedClientsGetErrorsAndOthersAreStillServed) {
  RealServer s;
  const std::string hello = encode(Hello{kProtocolVersion, std::nullopt, "raw", "raw test"});
  // A silent client holds a connection the whole time: others are not blocked by it.
  Connection silent = Connection::open(s.address(), 1);
  // A client that sends half a line and goes away.
  {
    Connection half = Connection::open(s.address(), 1);
    ::send(half.fd(), "{\"type\":\"hel", 12, MSG_NOSIGNAL);
  }

  struct Case {
    std::string line;
    std::string code;
  };
  const std::vector<Case> before_hello = {
      {"not json at all", code::bad_request},
      {"[1, 2, 3]", code::bad_request},
      {"{\"type\": 5}", code::bad_request},
      {std::string("{\"type\":\"hello\"\0}", 17), code::bad_request},
      {"{\"type\":\"trial\",\"trial_id\":1,\"parameters\":[0.5]}", code::hello_first},
      {"{\"type\":\"hello\",\"protocol\":\"one\"}", code::bad_request},
  };
  for (const Case& c : before_hello) {
    const std::vector<json> replies = raw_exchange(s.address(), {c.line});
    ASSERT_EQ(replies.size(), 1u) << c.line;
    EXPECT_EQ(error_code(replies[0]), c.code) << c.line << " -> " << replies[0].dump();
  }
  const std::vector<Case> after_hello = {
      {"{\"type\":\"trial\"}", code::bad_request},
      {"{\"type\":\"trial\",\"trial_id\":0,\"parameters\":[0.5]}", code::bad_request},
      {"{\"type\":\"trial\",\"trial_id\":-3,\"parameters\":[0.5]}", code::bad_request},
      {"{\"type\":\"trial\",\"trial_id\":\"1\",\"parameters\":[0.5]}", code::bad_request},
      {"{\"type\":\"trial\",\"trial_id\":1,\"parameters\":\"0.5\"}", code::bad_request},
      {"{\"type\":\"trial\",\"trial_id\":1,\"parameters\":[0.5,null]}", code::bad_request},
      {"{\"type\":\"trial\",\"trial_id\":1,\"parameters\":[0.5],\"duration\":-1}",
       code::bad_request},
      {"{\"type\":\"trial\",\"trial_id\":1,\"parameters\":[0.5]}", code::invalid_parameters},
      {"{\"type\":\"trial\",\"trial_id\":9,\"parameters\":[0,0,0],\"resend\":true}",
       code::no_record},
      {"{\"type\":\"one_leg_action\",\"action_id\":1,\"leg\":0,\"joint_targets\":[0,0,0]}",
       code::unsupported},
      {"{\"type\":\"teleport\"}", code::bad_request},
  };
  for (const Case& c : after_hello) {
    const std::vector<json> replies = raw_exchange(s.address(), {hello, c.line});
    ASSERT_EQ(replies.size(), 2u) << c.line;
    EXPECT_EQ(replies[0]["type"], "hello");
    EXPECT_EQ(error_code(replies[1]), c.code) << c.line << " -> " << replies[1].dump();
  }
  // Errors that end the connection: another protocol version, a line over the limit.
  std::vector<json> replies =
      raw_exchange(s.address(), {"{\"type\":\"hello\",\"protocol\":2}", hello});
  ASSERT_EQ(replies.size(), 1u) << "the connection stays open after a version refusal";
  EXPECT_EQ(error_code(replies[0]), code::unsupported_version);
  replies = raw_exchange(s.address(), {std::string(kMaxLineBytes + 10, '{'), hello});
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(error_code(replies[0]), code::line_too_long);
  // Nothing above ran a trial, and the server still serves a well-behaved client.
  EXPECT_EQ(s.robot.runs, 0);
  RemoteRobot robot(s.address(), fast_options());
  EXPECT_DOUBLE_EQ(*robot.trial(kParameters, 1).performance, 1.75);
  EXPECT_EQ(s.robot.runs, 1);
}

TEST(RobotProtocolServer, TooManyConnectionsAreTurnedAwayWithBusy) {
  ServerOptions options;
  options.max_connections = 1;
  RealServer s(options);
  RemoteRobot first(s.address(), fast_options());
  RemoteRobotOptions o = fast_options();
  o.connect_attempts = 2;
  expect_fault(link_error([&] { RemoteRobot second(s.address(), o); }), Fault::unreachable, "busy");
}

// tres robot-server --realtime: an answer is held back until factor x its robot time has passed,
// and is otherwise the inner robot's.
TEST(RobotProtocolPacing, AnAnswerIsHeldBackForItsRobotTime) {
  CountingRobot robot;  // its trials take 1 s of robot time
  PacedService paced(robot, 0.2);
  TrialRequest request;
  request.trial_id = 1;
  request.parameters = {0.1, 0.2, 0.3};
  const auto start = std::chrono::steady_clock::now();
  const TrialAnswer answer = paced.run_trial(request);
  const double held =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GE(held, 0.2);
  EXPECT_DOUBLE_EQ(*answer.measurement.performance, 0.6);
  EXPECT_EQ(paced.describe().robot, "counting robot");
  EXPECT_THROW(PacedService(robot, -1), std::invalid_argument);
  EXPECT_THROW(PacedService(robot, std::nan("")), std::invalid_argument);
}

TEST(RobotProtocolAddress, ParsesAndRefuses) {
  EXPECT_EQ(parse_address("tcp://127.0.0.1:5555").port, 5555);
  EXPECT_EQ(parse_address("tcp://[::1]:80").host, "::1");
  EXPECT_EQ(parse_address("tcp://[::1]:80").text(), "tcp://[::1]:80");
  EXPECT_EQ(parse_address("tcp://robot.local:7").text(), "tcp://robot.local:7");
  for (const char* bad : {"127.0.0.1:5555", "tcp://127.0.0.1", "tcp://:5555", "tcp://h:0",
                          "tcp://h:70000", "tcp://h:12x", "udp://h:1", "tcp://[::1:5"})
    EXPECT_THROW(parse_address(bad), core::InputError) << bad;
}

TEST(RobotProtocolMessages, RoundTrip) {
  const TrialRequest trial{3, {0.5, 1.0}, 3.0, true};
  const TrialRequest back = decode_trial(parse_message(encode(trial)));
  EXPECT_EQ(back.trial_id, 3u);
  EXPECT_EQ(back.parameters, trial.parameters);
  EXPECT_EQ(back.duration, 3.0);
  EXPECT_TRUE(back.resend);
  TrialAnswer lost;
  lost.trial_id = 3;
  lost.measurement = {.lost_reason = "tracking lost",
                      .duration = 13,
                      .attitude = adaptation::Attitude{-0.25, 0.5, 0.75}};
  const TrialAnswer lost_back = decode_trial_answer(parse_message(encode(lost)));
  EXPECT_FALSE(lost_back.measurement.performance);
  EXPECT_EQ(lost_back.measurement.lost_reason, "tracking lost");
  ASSERT_TRUE(lost_back.measurement.attitude);
  EXPECT_EQ(lost_back.measurement.attitude->left, 0.5);
  EXPECT_EQ(lost_back.measurement.attitude->up, 0.75);
  TrialAnswer without;
  without.trial_id = 4;
  without.measurement = {.performance = 0.25, .duration = 13};
  EXPECT_FALSE(decode_trial_answer(parse_message(encode(without))).measurement.attitude);
  EXPECT_THROW(decode_trial_answer(parse_message(
                   R"({"type":"result","trial_id":1,"performance":null,"lost_reason":"lost",)"
                   R"("duration":1,"attitude":{"forward":0,"left":0}})")),
               MessageError);
  const OneLegAction action{2, 4, {0.1, -0.2, 0.3}, 2.0, false};
  const OneLegAction action_back = decode_one_leg_action(parse_message(encode(action)));
  EXPECT_EQ(action_back.leg, 4);
  EXPECT_EQ(action_back.joint_targets, action.joint_targets);
  OneLegAnswer tilt;
  tilt.action_id = 2;
  tilt.orientation = Orientation{0.1, -0.05, 0};
  EXPECT_DOUBLE_EQ(decode_one_leg_answer(parse_message(encode(tilt))).orientation->pitch, -0.05);
  OneLegAnswer failed;
  failed.action_id = 3;
  failed.failure = "simulation failed during the action";
  const OneLegAnswer failed_back = decode_one_leg_answer(parse_message(encode(failed)));
  EXPECT_FALSE(failed_back.orientation);
  EXPECT_EQ(failed_back.failure, failed.failure);
  // No orientation and no reason is not an answer.
  EXPECT_THROW(decode_one_leg_answer(parse_message(
                   R"({"type":"one_leg_result","action_id":1,"orientation":null,"duration":1})")),
               MessageError);
  // A result with neither a performance nor a reason is not a result.
  EXPECT_THROW(decode_trial_answer(parse_message(
                   R"({"type":"result","trial_id":1,"performance":null,"duration":1})")),
               MessageError);
}

}  // namespace
}  // namespace tres::protocol
