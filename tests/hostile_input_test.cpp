// Hostile input: one regression test per kind of hostile input, with a typical input of each.
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "adaptation/journal.hpp"
#include "core/error.hpp"
#include "core/json_input.hpp"
#include "core/parse.hpp"
#include "harness/platform_tools.hpp"
#include "hexapod/controller.hpp"
#include "hexapod/damage.hpp"
#include "hexapod/ode_robot.hpp"
#include "hexapod/platform/bindings.hpp"
#include "hexapod/platform/hexapod_platform.hpp"
#include "protocol/connection.hpp"
#include "protocol/messages.hpp"
#include "protocol/remote_robot.hpp"
#include "protocol/server.hpp"

namespace tres {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace protocol;

const std::string kHello = R"({"type":"hello","protocol":1,"session":"hostile"})";

// A robot whose performance is the sum of its parameters, counting its runs.
class SumRobot final : public RobotService {
 public:
  RobotHello describe() const override {
    RobotHello hello;
    hello.robot = "sum robot";
    hello.capabilities = {kGaitTrial};
    return hello;
  }
  TrialAnswer run_trial(const TrialRequest& request) override {
    ++runs;
    TrialAnswer answer;
    double sum = 0;
    for (double p : request.parameters) sum += p;
    answer.measurement = {.performance = sum, .duration = 1.0};
    return answer;
  }
  std::atomic<int> runs = 0;
};

struct LiveServer {
  explicit LiveServer(ServerOptions options = {}) : server(robot, std::move(options)) {
    server.start();
  }
  Address address() const { return {"127.0.0.1", server.port()}; }
  SumRobot robot;
  Server server;
};

// Sends each line and reads one reply to each, until the server closes.
std::vector<json> exchange(const Address& address, const std::vector<std::string>& lines,
                           double timeout = 5) {
  Connection c = Connection::open(address, 2);
  std::vector<json> replies;
  for (const std::string& line : lines) {
    if (!c.write_line(line)) break;
    const ReadResult r = c.read_line(timeout, 1 << 22);
    if (r.status != ReadResult::Status::line) break;
    replies.push_back(core::parse_json(r.line, "a reply"));
  }
  return replies;
}

std::string code_of(const json& reply) {
  return reply.value("type", "") == "error" ? reply.value("code", "") : reply.value("type", "");
}

// The server still serves a well-behaved client.
void expect_alive(const LiveServer& s) {
  const std::vector<json> replies =
      exchange(s.address(), {kHello, R"({"type":"trial","trial_id":99,"parameters":[0.5]})"});
  ASSERT_EQ(replies.size(), 2u);
  EXPECT_EQ(replies[1]["type"], "result");
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(accepted)";
}

fs::path temp_path(const std::string& name) {
  return fs::temp_directory_path() / fmt::format("tres-hostile-{}-{}", ::getpid(), name);
}

// --- 1: invalid UTF-8 ------------------------------------------------------------------

TEST(HostileInput, Item1InvalidUtf8GetsAnErrorReplyAndTheServerLives) {
  LiveServer s;
  const std::vector<json> replies = exchange(s.address(), {"\xff"});  // "\xff\n" on the wire
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(code_of(replies[0]), code::bad_request);
  EXPECT_NE(replies[0]["message"].get<std::string>().find("not valid UTF-8"), std::string::npos)
      << replies[0].dump();
  // Inside a string, after the hello, too.
  const std::vector<json> after = exchange(s.address(), {kHello, "{\"type\":\"tr\xc3\x28ial\"}"});
  ASSERT_EQ(after.size(), 2u);
  EXPECT_EQ(code_of(after[1]), code::bad_request);
  expect_alive(s);
  // An encoder never throws on bad UTF-8 in a robot's free text.
  const json error = core::parse_json(encode(ErrorReply{"x", "bad \xff text", {}}), "a reply");
  EXPECT_EQ(error["code"], "x");
}

// --- 2: deep nesting -------------------------------------------------------------------

TEST(HostileInput, Item2DeepNestingIsRefusedNotACrash) {
  LiveServer s;
  const std::string deep = R"({"type":"trial","trial_id":1,"parameters":[0.5],"x":)" +
                           std::string(100000, '[') + std::string(100000, ']') + "}";
  ASSERT_GT(deep.size(), 200000u);
  const std::vector<json> replies = exchange(s.address(), {kHello, deep});
  ASSERT_EQ(replies.size(), 2u);
  EXPECT_EQ(code_of(replies[1]), code::bad_request);
  EXPECT_NE(replies[1]["message"].get<std::string>().find("deep"), std::string::npos);
  EXPECT_EQ(s.robot.runs, 0);
  expect_alive(s);

  const fs::path file = temp_path("deep-damage.json");
  std::ofstream(file) << "{\"items\":" << std::string(1000000, '[') << std::string(1000000, ']')
                      << "}";
  const std::string message = message_of([&] { hexapod::parse_damage(file.string()); });
  EXPECT_NE(message.find("more than 64 deep"), std::string::npos) << message;
  EXPECT_NE(message.find(file.string()), std::string::npos) << message;
  fs::remove(file);
}

// --- 3: shorten factors the simulators cannot take ---------------------------------------

TEST(HostileInput, Item3ShortenFactorsBelowTheBoundAreRefusedNamingIt) {
  const std::string bound = fmt::format("{}", hexapod::kMinShortenFactor);
  for (const char* text : {"shorten:0.femur:1e-4", "shorten:0.femur:1e-5", "shorten:0.femur:1e-9",
                           "shorten:0.tibia:1e-300", "shorten:2.coxa:0.01"}) {
    const std::string message = message_of([&] { hexapod::parse_damage(text); });
    EXPECT_NE(message.find(bound), std::string::npos) << text << ": " << message;
  }
  const std::string json_message = message_of([] {
    hexapod::damage_from_json(core::parse_json(
        R"({"items":[{"type":"shorten","leg":0,"segment":"tibia","factor":1e-300}]})", "d"));
  });
  EXPECT_NE(json_message.find(bound), std::string::npos) << json_message;
  // At the bound itself, every segment is accepted, and ODE runs a trial without aborting.
  for (const char* segment : {"coxa", "femur", "tibia"}) {
    const hexapod::Damage d = hexapod::parse_damage(fmt::format("shorten:0.{}:{}", segment, bound));
    const hexapod::RolloutOutcome outcome =
        hexapod::OdeHexapod(hexapod::paper_hexapod(), d).simulate(hexapod::reference_gait());
    EXPECT_TRUE(std::holds_alternative<hexapod::Rollout>(outcome)) << segment;
  }
}

// --- 4: numbers that would wrap ----------------------------------------------------------

TEST(HostileInput, Item4NumbersAreRangeCheckedBeforeAnyCast) {
  const std::string message = message_of([] {
    hexapod::damage_from_json(
        core::parse_json(R"({"items":[{"type":"lose","leg":4294967297}]})", "d"));
  });
  EXPECT_NE(message.find("4294967297 does not exist"), std::string::npos) << message;

  LiveServer s;
  const std::vector<json> replies =
      exchange(s.address(), {R"({"type":"hello","protocol":4294967297})"});
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(code_of(replies[0]), code::unsupported_version) << replies[0].dump();
  EXPECT_NE(replies[0]["message"].get<std::string>().find("4294967297"), std::string::npos);
  const std::vector<json> huge =
      exchange(s.address(), {R"({"type":"hello","protocol":18446744073709551615})"});
  ASSERT_EQ(huge.size(), 1u);
  EXPECT_EQ(code_of(huge[0]), code::bad_request) << "it would be -1 as an int64";
  const std::vector<json> leg = exchange(
      s.address(),
      {kHello,
       R"({"type":"one_leg_action","action_id":1,"leg":18446744073709551615,"joint_targets":[0]})"});
  ASSERT_EQ(leg.size(), 2u);
  EXPECT_EQ(code_of(leg[1]), code::bad_request);

  // The checked helpers.
  EXPECT_EQ(core::json_integer<int>(json(4294967297ULL)), std::nullopt);
  EXPECT_EQ(core::json_integer<int>(json(-3)), -3);
  EXPECT_EQ(core::json_integer<std::uint64_t>(json(-1)), std::nullopt);
  EXPECT_EQ(core::parse_integer<std::uint64_t>("-1"), std::nullopt);
  EXPECT_EQ(core::parse_integer<std::uint64_t>("18446744073709551616"), std::nullopt);
  EXPECT_EQ(core::parse_integer<std::uint64_t>(" 42 "), 42u);
  EXPECT_EQ(core::parse_integer<int>("4294967297"), std::nullopt);
}

// --- 5: idle connections -------------------------------------------------------------------

TEST(HostileInput, Item5IdleAndDrippingConnectionsTimeOutAndFreeTheirPlace) {
  ServerOptions options;
  ASSERT_EQ(options.max_connections, 16u);
  options.hello_timeout = 0.5;
  options.idle_timeout = 1.0;
  LiveServer s(options);
  // 16 idle connections, one of them after its hello, take every place: a client is busy ...
  std::vector<Connection> silent;
  for (int i = 0; i < 15; ++i) silent.push_back(Connection::open(s.address(), 2));
  Connection after_hello = Connection::open(s.address(), 2);
  after_hello.write_line(kHello);
  EXPECT_EQ(after_hello.read_line(2, 1 << 20).status, ReadResult::Status::line);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(code_of(exchange(s.address(), {kHello}).at(0)), code::busy);
  // ... until they time out: those without a hello first, then the idle one.
  const auto start = std::chrono::steady_clock::now();
  for (Connection& c : silent) {
    const ReadResult r = c.read_line(5, 1 << 20);
    ASSERT_EQ(r.status, ReadResult::Status::line);
    EXPECT_EQ(code_of(core::parse_json(r.line, "reply")), code::timeout);
    EXPECT_NE(r.line.find("no hello within 0.5 s"), std::string::npos) << r.line;
    EXPECT_EQ(c.read_line(5, 1 << 20).status, ReadResult::Status::closed);
  }
  const ReadResult r = after_hello.read_line(5, 1 << 20);
  ASSERT_EQ(r.status, ReadResult::Status::line);
  EXPECT_NE(r.line.find("no whole line within 1 s"), std::string::npos) << r.line;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 3);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the server reaps them
  expect_alive(s);

  // A partial line dripping a byte every 0.1 s is idle too: one deadline per line.
  Connection drip = Connection::open(s.address(), 2);
  drip.write_line(kHello);
  drip.read_line(2, 1 << 20);
  const std::string partial = R"({"type":"ping","padding":"xxxxxxxxxxxxxxxxxxxxxxxx)";
  const auto drip_start = std::chrono::steady_clock::now();
  bool closed = false;
  for (std::size_t i = 0; i < partial.size() && !closed; ++i) {
    if (::send(drip.fd(), &partial[i], 1, MSG_NOSIGNAL) != 1) closed = true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (drip.closed_or_noisy()) closed = true;
  }
  const double dripped =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - drip_start).count();
  EXPECT_TRUE(closed) << "a dripping client was still served after " << dripped << " s";
  EXPECT_LT(dripped, 2.0);
}

// --- 6: the request log ------------------------------------------------------------------------

TEST(HostileInput, Item6NoRequestLogIsWrittenBeforeTheConnectionIsUp) {
  const fs::path log = temp_path("requests.jsonl");
  fs::remove(log);
  std::uint16_t free_port = 0;
  {
    Listener probe("127.0.0.1", 0);  // a port nothing listens on once it is closed
    free_port = probe.port();
  }
  RemoteRobotOptions options;
  options.session = "hostile";
  options.connect_attempts = 1;
  options.connect_timeout = 0.5;
  options.request_log = log;
  EXPECT_THROW(RemoteRobot({"127.0.0.1", free_port}, options), RobotLinkError);
  EXPECT_FALSE(fs::exists(log)) << "the log was created for a robot that never answered";
  LiveServer s;
  {
    RemoteRobot robot(s.address(), options);
    robot.trial(std::vector<double>{0.5}, 1);
  }
  EXPECT_TRUE(fs::exists(log));
  fs::remove(log);
}

// --- 8: a repeat is the same typed request ---------------------------------------------------

TEST(HostileInput, Item8RepeatsAreComparedAsTypedRequestsNotText) {
  LiveServer s;
  const std::vector<json> replies = exchange(
      s.address(), {kHello, R"({"type":"trial","trial_id":1,"parameters":[1,0.5]})",
                    R"({"type":"trial","trial_id":1,"parameters":[1.0,0.5]})",
                    R"({"type":"trial","trial_id":1,"parameters":[1e0,0.50],"extra":{"a":[1]}})",
                    R"({"type":"trial","trial_id":1,"parameters":[1.0,0.5],"resend":true})",
                    R"({"type":"trial","trial_id":1,"parameters":[1.0,0.25]})",
                    R"({"type":"trial","trial_id":1,"parameters":[1.0,0.5],"duration":3})"});
  ASSERT_EQ(replies.size(), 7u);
  EXPECT_EQ(replies[1]["type"], "result");
  for (int i = 2; i <= 4; ++i) {
    EXPECT_EQ(replies[i]["type"], "result") << i << ": " << replies[i].dump();
    EXPECT_EQ(replies[i].value("replayed", false), true) << i;
  }
  EXPECT_EQ(code_of(replies[5]), code::conflict);
  EXPECT_EQ(code_of(replies[6]), code::conflict) << "another duration is another request";
  EXPECT_EQ(s.robot.runs, 1);
}

// --- 10: the record survives a restart --------------------------------------------------------

TEST(HostileInput, Item10ARestartedServerAnswersFromItsRecordFile) {
  const fs::path record = temp_path("record.jsonl");
  fs::remove(record);
  const std::string trial = R"({"type":"trial","trial_id":1,"parameters":[0.25,0.5]})";
  const std::string resend =
      R"({"type":"trial","trial_id":1,"parameters":[0.25,0.5],"resend":true})";
  ServerOptions options;
  options.record = record;
  {
    LiveServer s(options);
    EXPECT_EQ(exchange(s.address(), {kHello, trial}).at(1)["performance"], 0.75);
    // On disk by the time the answer arrives: it was appended (and synced) before sending.
    std::ifstream file(record);
    std::string line;
    ASSERT_TRUE(std::getline(file, line));
    EXPECT_EQ(core::parse_json(line, "record line")["answer"]["performance"], 0.75);
    // A connection without a session: nobody can repeat its requests later, nothing is written.
    exchange(s.address(), {R"({"type":"hello","protocol":1})", trial});
    EXPECT_EQ(s.robot.runs, 2);
    EXPECT_FALSE(std::getline(file, line)) << line;
    // A second server on the same file is refused: the file is locked.
    SumRobot other;
    const std::string message = message_of([&] { Server second(other, options); });
    EXPECT_NE(message.find("in use by another robot server"), std::string::npos) << message;
  }
  // A crash while appending leaves a cut last line: it was never answered, so it is dropped.
  std::ofstream(record, std::ios::app) << R"({"session":"hostile","type":"tri)";
  LiveServer restarted(options);
  EXPECT_EQ(restarted.server.recorded(), 1u);
  const std::vector<json> replies = exchange(restarted.address(), {kHello, resend, trial});
  ASSERT_EQ(replies.size(), 3u);
  for (int i = 1; i <= 2; ++i) {
    EXPECT_EQ(replies[i]["type"], "result") << replies[i].dump();
    EXPECT_EQ(replies[i]["performance"], 0.75);
    EXPECT_EQ(replies[i]["replayed"], true);
  }
  EXPECT_EQ(restarted.robot.runs, 0) << "nothing ran again after the restart";
  const std::vector<json> conflict = exchange(
      restarted.address(), {kHello, R"({"type":"trial","trial_id":1,"parameters":[0.5]})"});
  EXPECT_EQ(code_of(conflict.at(1)), code::conflict);
}

TEST(HostileInput, Item10ARecordFileThatDoesNotReadIsRefusedWithItsLine) {
  const fs::path record = temp_path("bad-record.jsonl");
  std::ofstream(record, std::ios::trunc) << "{\"session\":\"s\"}\n";
  ServerOptions options;
  options.record = record;
  SumRobot robot;
  const std::string message = message_of([&] { Server server(robot, options); });
  EXPECT_NE(message.find("line 1"), std::string::npos) << message;
  EXPECT_NE(message.find(record.string()), std::string::npos) << message;
  fs::remove(record);
}

// --- messages, sizes and the rest ---------------------------------------------------------

TEST(HostileInput, MessagesNameTheProblemNotTheLibrary) {
  const fs::path dir = temp_path("damage-dir.json");
  fs::create_directories(dir);
  std::string message = message_of([&] { hexapod::parse_damage(dir.string()); });
  EXPECT_NE(message.find("is a directory"), std::string::npos) << message;
  EXPECT_EQ(message.find("basic_filebuf"), std::string::npos) << message;
  fs::remove(dir);

  const fs::path file = temp_path("broken-damage.json");
  std::ofstream(file) << "{\"items\": [\xff";
  message = message_of([&] { hexapod::parse_damage(file.string()); });
  EXPECT_NE(message.find("not valid UTF-8"), std::string::npos) << message;
  std::ofstream(file, std::ios::trunc) << "{\"items\": [}";
  message = message_of([&] { hexapod::parse_damage(file.string()); });
  EXPECT_NE(message.find("is not valid JSON"), std::string::npos) << message;
  EXPECT_EQ(message.find("json.exception"), std::string::npos) << message;
  fs::remove(file);

  message = message_of([] { parse_message("{\"type\":"); });
  EXPECT_EQ(message.find("json.exception"), std::string::npos) << message;
}

TEST(HostileInput, ControllersWithATrailingCommaOrHexFloatsAreRefused) {
  const std::string reference = hexapod::to_string(hexapod::reference_gait());
  const auto parse_controller_list = [](const std::string& text) {
    return hexapod::to_controller(harness::platform_controller(hexapod::hexapod_platform(), text));
  };
  std::string message = message_of([&] { parse_controller_list(reference + ","); });
  EXPECT_NE(message.find("parameter 24 is empty"), std::string::npos) << message;
  std::string hex = reference;
  hex.replace(hex.find(",0.5,"), 5, ",0x1p-1,");
  message = message_of([&] { parse_controller_list(hex); });
  EXPECT_NE(message.find("'0x1p-1', not a decimal number"), std::string::npos) << message;
  EXPECT_EQ(core::parse_number("0x1p-1"), std::nullopt);
  EXPECT_EQ(core::parse_number(" 0.5 "), 0.5);
  EXPECT_EQ(core::parse_number("+0.25"), 0.25);
  EXPECT_EQ(core::parse_number("+-0.25"), std::nullopt);
  EXPECT_EQ(core::parse_number("0.5,"), std::nullopt);
  // The same list without them still reads.
  EXPECT_EQ(parse_controller_list(reference), hexapod::reference_gait());
}

// nlohmann's parser alone keeps the last of a key given twice, so a damage file's "leg" written
// twice would silently name one of the two legs.
TEST(HostileInput, AKeyGivenTwiceInOneObjectIsRefusedNamingIt) {
  const fs::path file = temp_path("twice-damage.json");
  std::ofstream(file, std::ios::trunc) << R"({"items": [{"type": "lose", "leg": 1, "leg": 2}]})";
  const std::string message = message_of([&] { hexapod::parse_damage(file.string()); });
  EXPECT_NE(message.find("gives the key 'leg' twice in one object"), std::string::npos) << message;
  EXPECT_NE(message.find(file.filename().string()), std::string::npos) << message;
  fs::remove(file);
  // The same key in different objects, or nested within itself, is no repeat.
  const json ok = core::parse_json(R"({"a": {"a": 1}, "b": [{"a": 2}, {"a": 3}]})", "a test");
  EXPECT_EQ(ok["b"][1]["a"], 3);
  EXPECT_THROW(core::parse_json(R"({"a": 1, "b": {"c": 2}, "a": 1})", "a test"), core::JsonError);
}

TEST(HostileInput, JournalLinesGoThroughTheReader) {
  const fs::path journal = temp_path("deep-trials.jsonl");
  std::ofstream(journal, std::ios::trunc)
      << "{\"trial_id\":1,\"x\":" << std::string(50000, '[') << std::string(50000, ']') << "}\n";
  const std::string message = message_of([&] { adaptation::read_journal(journal, "a run"); });
  EXPECT_NE(message.find("line 1"), std::string::npos) << message;
  EXPECT_NE(message.find("deep"), std::string::npos) << message;
  fs::remove(journal);
}

}  // namespace
}  // namespace tres
