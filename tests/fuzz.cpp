#include "fuzz.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "adaptation/journal.hpp"
#include "core/error.hpp"
#include "core/json_input.hpp"
#include "harness/adapt.hpp"
#include "harness/adapt_algorithms.hpp"
#include "harness/algorithms/controllers.hpp"
#include "harness/ite_map_file.hpp"
#include "harness/platform_tools.hpp"
#include "harness/run_format.hpp"
#include "hexapod/controller.hpp"
#include "hexapod/damage.hpp"
#include "hexapod/platform/bindings.hpp"
#include "hexapod/platform/hexapod_platform.hpp"
#include "mjcf_robot/description.hpp"
#include "protocol/connection.hpp"
#include "protocol/messages.hpp"
#include "protocol/server.hpp"

namespace tres::fuzz {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

constexpr double kHangSeconds = 2.0;  // no input of a few KB may take this long to read
constexpr std::size_t kExamples = 5;

// Tokens a hostile peer would try, spliced into valid inputs.
const std::vector<std::string> kTokens = {"4294967297",
                                          "-1",
                                          "18446744073709551615",
                                          "18446744073709551616",
                                          "9223372036854775808",
                                          "-9223372036854775809",
                                          "1e308",
                                          "1e400",
                                          "-1e400",
                                          "1e-300",
                                          "0x1p-1",
                                          "NaN",
                                          "Infinity",
                                          "-0",
                                          "0.0",
                                          "1.0",
                                          "null",
                                          "true",
                                          "false",
                                          "\"\"",
                                          "[]",
                                          "{}",
                                          ",",
                                          ":",
                                          "\"",
                                          "\\",
                                          "\xff",
                                          "\xc0\x80",
                                          "\xed\xa0\x80",
                                          "\"\\ud800\"",
                                          "\"\\u0000\"",
                                          "\xe2\x82",
                                          std::string(200, '['),
                                          std::string(100, '{') + "\"a\":"};

// The JSON library's exception text: a message for a user must name the problem instead.
bool shows_internals(const std::string& message) {
  for (const char* internal : {"json.exception", "basic_filebuf", "filesystem error",
                               "std::", "bad_alloc", "bad_variant_access"})
    if (message.find(internal) != std::string::npos) return true;
  return false;
}

// Runs one input through `read` (which returns true when it accepted the input) and counts
// what happened: an accepted input, an error message, or something that should not be.
void judge(Counts& counts, const std::string& input, const std::function<bool()>& read) {
  ++counts.inputs;
  const auto start = Clock::now();
  try {
    if (read())
      ++counts.accepted;
    else
      ++counts.refused;
  } catch (const core::InputError& e) {
    ++counts.refused;
    const std::string message = e.what();
    if (message.empty() || shows_internals(message)) counts.add_bad(input, "message: " + message);
  } catch (const protocol::MessageError& e) {
    ++counts.refused;
    const std::string message = e.what();
    if (message.empty() || shows_internals(message)) counts.add_bad(input, "message: " + message);
  } catch (const std::exception& e) {
    counts.add_bad(input, fmt::format("unexpected exception: {}", e.what()));
  }
  if (std::chrono::duration<double>(Clock::now() - start).count() > kHangSeconds) {
    ++counts.hangs;
    if (counts.examples.size() < kExamples) counts.examples.push_back("slow: " + input);
  }
}

// The valid inputs mutations start from.
std::vector<std::string> protocol_seeds() {
  using namespace protocol;
  TrialAnswer result;
  result.trial_id = 3;
  result.measurement = {.performance = 0.31, .duration = 13.0};
  OneLegAnswer tilt;
  tilt.action_id = 4;
  tilt.orientation = Orientation{0.1, -0.2, 0};
  RobotHello hello;
  hello.robot = "fuzz";
  hello.capabilities = {kGaitTrial, kOneLegAction};
  hello.parameter_count = 3;
  return {encode(Hello{kProtocolVersion, std::nullopt, "fuzz", "fuzzer"}),
          encode(TrialRequest{1, {0.25, 0.5, 1.0}, 3.0, false}),
          encode(TrialRequest{2, {1, 0, 0.75}, std::nullopt, true}),
          encode(OneLegAction{1, 2, {0.3, -0.5, 0.5}, std::nullopt, false}),
          ping_message(),
          encode(hello),
          encode(result),
          encode(tilt),
          encode(ErrorReply{code::conflict, "another request", 3})};
}

// A random input, or a mutation of a random one of `seeds` (of its bytes, or of its values
// when it is JSON), on one line.
std::string next_input(Mutator& m, const std::vector<std::string>& seeds, std::size_t max_bytes) {
  const std::string& seed = seeds[m.below(seeds.size())];
  const std::uint64_t kind = m.below(5);
  std::string input = kind == 0   ? m.random_bytes(max_bytes)
                      : kind <= 2 ? m.mutate(seed)
                                  : m.mutate_values(seed);
  for (char& c : input)
    if (c == '\n') c = ' ';
  return input;
}

// Every decoder on one parsed message: each returns or throws MessageError.
bool decode_all(const json& message) {
  using namespace protocol;
  bool any = false;
  const std::array<std::function<void()>, 7> decoders = {
      [&] { decode_hello(message); },          [&] { decode_trial(message); },
      [&] { decode_one_leg_action(message); }, [&] { decode_robot_hello(message); },
      [&] { decode_trial_answer(message); },   [&] { decode_one_leg_answer(message); },
      [&] { decode_error(message); }};
  for (const auto& decode : decoders) {
    try {
      decode();
      any = true;
    } catch (const MessageError&) {
    }
  }
  return any;
}

// A reply must be one JSON object with a string "type".
bool one_message(const std::string& line) {
  try {
    const json reply = core::parse_json(line, "the reply");
    return reply.is_object() && reply.contains("type") && reply["type"].is_string();
  } catch (const core::InputError&) {
    return false;
  }
}

// A robot that answers at once: the server's loop is under test, not a simulation.
class FuzzRobot final : public protocol::RobotService {
 public:
  protocol::RobotHello describe() const override {
    protocol::RobotHello hello;
    hello.robot = "fuzz robot";
    hello.capabilities = {protocol::kGaitTrial, protocol::kOneLegAction};
    return hello;
  }
  protocol::TrialAnswer run_trial(const protocol::TrialRequest& request) override {
    if (request.parameters.size() > 64)
      throw protocol::ServiceError(protocol::code::invalid_parameters, "at most 64 parameters");
    protocol::TrialAnswer answer;
    double sum = 0;
    for (double p : request.parameters) sum += p;
    answer.measurement = {.performance = std::isfinite(sum) ? std::optional(sum) : std::nullopt,
                          .lost_reason = std::isfinite(sum) ? "" : "overflow",
                          .duration = 1.0};
    return answer;
  }
  protocol::OneLegAnswer one_leg_action(const protocol::OneLegAction&) override {
    protocol::OneLegAnswer answer;
    answer.orientation = protocol::Orientation{0.1, 0.2, 0};
    return answer;
  }
};

// Error codes after which the server closes the connection.
bool closes(const std::string& reply) {
  for (const char* code :
       {protocol::code::line_too_long, protocol::code::unsupported_version,
        protocol::code::unauthorized, protocol::code::timeout, protocol::code::busy})
    if (reply.find(fmt::format("\"code\":\"{}\"", code)) != std::string::npos) return true;
  return false;
}

// A client of the fuzzed server: reconnects (and says hello, mostly) whenever it must.
class Client {
 public:
  Client(std::uint16_t port, Mutator& m, const std::string& hello)
      : port_(port), m_(m), hello_(hello) {}

  // Sends one line; its reply, or nothing when the server closed without one or was silent.
  std::optional<std::string> exchange(const std::string& line, bool& silent) {
    silent = false;
    if (!connection_) {
      try {
        open();
      } catch (const protocol::ConnectError&) {
        return std::nullopt;
      }
    }
    if (!connection_->write_line(line)) {
      connection_.reset();
      return std::nullopt;
    }
    const protocol::ReadResult read = connection_->read_line(5.0, 1 << 22);
    if (read.status == protocol::ReadResult::Status::timeout) silent = true;
    if (read.status != protocol::ReadResult::Status::line) {
      connection_.reset();
      return std::nullopt;
    }
    return read.line;
  }
  // True when the server sent bytes nobody asked for (a second line for one input).
  bool noisy() { return connection_ && connection_->closed_or_noisy(); }
  void drop() { connection_.reset(); }

 private:
  void open() {
    connection_ = protocol::Connection::open({"127.0.0.1", port_}, 5.0);
    if (m_.below(8) == 0) return;  // sometimes no hello: the server must still answer
    connection_->write_line(hello_);
    connection_->read_line(5.0, 1 << 22);
  }
  std::uint16_t port_;
  Mutator& m_;
  std::string hello_;
  std::optional<protocol::Connection> connection_;
};

// A temporary file for readers that take a path; removed with this object.
class TempFile {
 public:
  explicit TempFile(const std::string& name)
      : path_(fs::temp_directory_path() / fmt::format("tres-fuzz-{}-{}", ::getpid(), name)) {}
  ~TempFile() {
    std::error_code ignored;
    fs::remove(path_, ignored);
  }
  const fs::path& write(const std::string& text) {
    std::ofstream(path_, std::ios::binary | std::ios::trunc) << text;
    return path_;
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// Values a hostile peer would put where a valid one was: well-formed JSON, so that the
// readers' checks of types and ranges are reached, not only the parser's.
json hostile_value(Mutator& m) {
  switch (m.below(16)) {
    case 0:
      return 4294967297ULL;
    case 1:
      return -1;
    case 2:
      return 18446744073709551615ULL;
    case 3:
      return std::numeric_limits<std::int64_t>::min();
    case 4:
      return 1e308;
    case 5:
      return 1e-300;
    case 6:
      return 0.5;
    case 7:
      return "";
    case 8:
      return std::string(m.below(300), 'x');
    case 9:
      return json::array();
    case 10:
      return json::object();
    case 11:
      return nullptr;
    case 12:
      return true;
    case 13:
      return json::array({0.5, "a", nullptr});
    case 14:
      return m.below(7);  // small integers: legs, ids, versions
    default: {
      json deep = json::array();
      for (std::uint64_t i = m.below(80); i > 0; --i) deep = json::array({deep});
      return deep;
    }
  }
}

// A random value inside `j` (itself, or one of its members or elements, recursively).
json& random_node(Mutator& m, json& j) {
  json* node = &j;
  while ((node->is_object() || node->is_array()) && !node->empty() && m.below(3) != 0) {
    auto it = node->begin();
    std::advance(it, static_cast<long>(m.below(node->size())));
    node = &*it;
  }
  return *node;
}

}  // namespace

void Counts::add_bad(const std::string& input, const std::string& why) {
  ++bad;
  if (examples.size() < kExamples)
    examples.push_back(fmt::format("{} <- {:?}", why, input.substr(0, 200)));
}

Mutator::Mutator(std::uint64_t seed) : rng_(seed) {}

std::string Mutator::mutate_values(const std::string& valid) {
  json j;
  try {
    j = core::parse_json(valid, "a seed");
  } catch (const core::InputError&) {
    return mutate(valid);  // not JSON (a damage text, a controller list): bytes, then
  }
  const std::size_t edits = 1 + below(3);
  for (std::size_t e = 0; e < edits; ++e) {
    json& node = random_node(*this, j);
    if (node.is_object() && below(2) == 0) {
      const char* names[] = {"type", "leg", "trial_id", "protocol", "items", "factor", "x"};
      node[names[below(std::size(names))]] = hostile_value(*this);  // a field added or replaced
    } else if (node.is_object() && !node.empty() && below(2) == 0) {
      auto it = node.begin();
      std::advance(it, static_cast<long>(below(node.size())));
      node.erase(it.key());  // a field removed
    } else {
      node = hostile_value(*this);
    }
  }
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string Mutator::random_bytes(std::size_t max_length) {
  std::string bytes(below(max_length + 1), '\0');
  for (char& c : bytes) c = static_cast<char>(below(256));
  return bytes;
}

std::string Mutator::mutate(const std::string& valid) {
  std::string s = valid;
  const std::size_t edits = 1 + below(4);
  for (std::size_t e = 0; e < edits; ++e) {
    const std::size_t at = below(s.size() + 1);
    switch (below(7)) {
      case 0:  // flip a byte
        if (!s.empty()) s[std::min(at, s.size() - 1)] ^= static_cast<char>(1 + below(255));
        break;
      case 1:  // insert a random byte
        s.insert(at, 1, static_cast<char>(below(256)));
        break;
      case 2:  // delete a range
        s.erase(at, below(8));
        break;
      case 3: {  // duplicate a range
        const std::string range = s.substr(at, below(16));
        s.insert(std::min(at + range.size(), s.size()), range);
        break;
      }
      case 4:  // truncate
        s.resize(at);
        break;
      default:  // splice in a hostile token, often over a number or a value
        const std::string& token = kTokens[below(kTokens.size())];
        s.replace(at, below(3) == 0 ? 0 : below(6), token);
        break;
    }
  }
  return s;
}

Counts fuzz_protocol_parser(std::size_t inputs, std::uint64_t seed) {
  Mutator m(seed);
  const std::vector<std::string> seeds = protocol_seeds();
  Counts counts;
  for (std::size_t i = 0; i < inputs; ++i) {
    const std::string input = next_input(m, seeds, 256);
    judge(counts, input, [&] {
      std::string message = "accepted";
      bool accepted = false;
      try {
        accepted = decode_all(protocol::parse_message(input));
      } catch (const protocol::MessageError& e) {
        message = e.what();
        if (message.empty() || shows_internals(message)) counts.add_bad(input, message);
      }
      // What the server would answer: it must encode, as one JSON line, whatever the input.
      const std::string reply =
          protocol::encode(protocol::ErrorReply{protocol::code::bad_request, message, {}});
      if (!one_message(reply)) counts.add_bad(input, "the error reply is not one JSON line");
      return accepted;
    });
  }
  return counts;
}

Counts fuzz_server(std::size_t inputs, std::uint64_t seed) {
  FuzzRobot robot;
  protocol::ServerOptions options;
  options.max_line_bytes = 4096;  // so that mutations reach the limit too
  options.hello_timeout = 5;
  options.idle_timeout = 5;
  protocol::Server server(robot, options);
  server.start();
  Mutator m(seed);
  const std::vector<std::string> seeds = protocol_seeds();
  Client client(server.port(), m, seeds[0]);
  Counts counts;
  for (std::size_t i = 0; i < inputs; ++i) {
    // Mostly short lines; now and then one over the limit.
    const std::string input =
        m.below(200) == 0 ? std::string(5000, '[') : next_input(m, seeds, 512);
    ++counts.inputs;
    bool silent = false;
    const std::optional<std::string> reply = client.exchange(input, silent);
    if (silent) {
      ++counts.hangs;
      counts.add_bad(input, "no reply within 5 s");
      continue;
    }
    if (!reply) {
      counts.add_bad(input, "the server closed the connection without a reply");
      continue;
    }
    if (!one_message(*reply)) {
      counts.add_bad(input, "reply is not one JSON message: " + reply->substr(0, 200));
      continue;
    }
    const bool error = reply->find("\"type\":\"error\"") != std::string::npos;
    ++(error ? counts.refused : counts.accepted);
    if (closes(*reply)) {
      client.drop();
    } else if (client.noisy()) {
      counts.add_bad(input, "more than one line for one input, or closed after a reply");
      client.drop();
    }
  }
  server.stop();
  return counts;
}

Counts fuzz_damage(std::size_t inputs, std::uint64_t seed) {
  Mutator m(seed);
  const std::vector<std::string> text_seeds = {"C",
                                               "lose:1+lose:5",
                                               "shorten:0.tibia:0.5",
                                               "unpower:4.j2+block:1",
                                               "block:1+block:4",
                                               "F+shorten:3.femur:0.75",
                                               "none"};
  const std::vector<std::string> json_seeds = {
      R"({"items":[{"type":"lose","leg":4}]})",
      R"({"items":[{"type":"shorten","leg":0,"segment":"tibia","factor":0.5}]})",
      R"({"items":[{"type":"block","leg":4,"joint":"j1"},{"type":"unpower","leg":2}]})",
      R"({"items":[]})"};
  TempFile file("damage.json");
  Counts counts;
  for (std::size_t i = 0; i < inputs; ++i) {
    const bool as_json = m.below(2) == 0;
    const std::string input =
        as_json ? next_input(m, json_seeds, 128) : next_input(m, text_seeds, 48);
    judge(counts, input, [&] {
      std::string text = input;
      if (as_json) {
        text = file.write(input).string();
      } else if (text.ends_with(".json")) {
        text += "x";  // a text that ends in .json would be read as a path
      }
      const hexapod::Damage damage = hexapod::parse_damage(text);
      // What was accepted must read back the same from its canonical forms.
      if (hexapod::parse_damage(hexapod::to_string(damage)) != damage ||
          hexapod::damage_from_json(hexapod::to_json(damage)) != damage)
        counts.add_bad(input, "accepted, but does not read back from its canonical form");
      return true;
    });
  }
  return counts;
}

Counts fuzz_controller(std::size_t inputs, std::uint64_t seed) {
  Mutator m(seed);
  const std::string reference = hexapod::to_string(hexapod::reference_gait());
  const std::vector<std::string> text_seeds = {
      reference, hexapod::to_string(hexapod::random_controller(3)),
      "0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,"
      "0.5,0.5"};
  const std::vector<std::string> json_seeds = {"[" + reference + "]",
                                               "{\"controller\": [" + reference + "]}"};
  TempFile file("controller.json");
  Counts counts;
  for (std::size_t i = 0; i < inputs; ++i) {
    const bool as_json = m.below(3) == 0;
    const std::string input =
        as_json ? next_input(m, json_seeds, 256) : next_input(m, text_seeds, 160);
    judge(counts, input, [&] {
      const auto read = [](const std::string& text) {
        return hexapod::to_controller(
            harness::platform_controller(hexapod::hexapod_platform(), text));
      };
      const hexapod::Controller c = as_json ? read(file.write(input).string()) : read(input);
      if (read(hexapod::to_string(c)) != c)
        counts.add_bad(input, "accepted, but does not read back from its canonical form");
      return true;
    });
  }
  return counts;
}

Counts fuzz_journal(std::size_t inputs, std::uint64_t seed) {
  Mutator m(seed);
  const adaptation::JournalEntry first{1, {0.25, 0.5}, {.performance = 0.31, .duration = 13.0}};
  const adaptation::JournalEntry second{
      2, {1.0, 0.0}, {.lost_reason = "tracking lost", .duration = 13.0}};
  const adaptation::ActionJournalEntry action{1, 17, {adaptation::Orientation{0.01, -0.2}, "", 2}};
  const char* tie = R"({"seed":1})";  // a run's configuration would be
  adaptation::JournalChain trial_chain(tie), action_chain(tie);
  const std::string trials =
      trial_chain.seal(adaptation::journal_line(first, "2025-01-31T12:00:00Z")) + "\n" +
      trial_chain.seal(adaptation::journal_line(second)) + "\n";
  const std::string actions = action_chain.seal(adaptation::journal_line(action)) + "\n";
  TempFile file("journal.jsonl");
  Counts counts;
  for (std::size_t i = 0; i < inputs; ++i) {
    const bool of_actions = m.below(3) == 0;
    // Whole files: byte mutations may cut or add lines; value mutations edit the last line.
    const std::string& valid = of_actions ? actions : trials;
    const std::uint64_t kind = m.below(6);
    const std::size_t last = valid.rfind('\n', valid.size() - 2) + 1;  // 0 for one line
    const std::string input =
        kind == 0   ? m.random_bytes(256)
        : kind <= 3 ? m.mutate(valid)
                    : valid.substr(0, last) + m.mutate_values(valid.substr(last)) + "\n";
    judge(counts, input, [&] {
      const fs::path& path = file.write(input);
      if (of_actions)
        adaptation::read_action_journal(path, tie);
      else
        adaptation::read_journal(path, tie);
      return true;
    });
  }
  return counts;
}

// --- files: every reader of a file a user gives -------------------------------------------------

namespace {

// A folder of one input file, which is sometimes not a regular file at all: a link to
// /dev/zero, a FIFO, a directory or a loop of links, as a hostile user would give.
class HostileFolder {
 public:
  explicit HostileFolder(const std::string& name)
      : dir_(fs::temp_directory_path() / fmt::format("tres-fuzz-{}-{}", ::getpid(), name)) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~HostileFolder() {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  const fs::path& dir() const { return dir_; }
  // `name` in the folder: `text` as a regular file, or (1 time in 16) something hostile.
  fs::path write(Mutator& m, const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    std::error_code ignored;
    fs::remove_all(path, ignored);
    switch (m.below(16)) {
      case 0:
        fs::create_symlink("/dev/zero", path);
        break;
      case 1:
        ::mkfifo(path.c_str(), 0600);
        break;
      case 2:
        fs::create_directory(path);
        break;
      case 3:
        fs::create_symlink(path, path);  // a loop of links
        break;
      default:
        std::ofstream(path, std::ios::binary) << text;
    }
    return path;
  }

 private:
  fs::path dir_;
};

std::string file_input(Mutator& m, const std::string& valid) {
  const std::uint64_t kind = m.below(8);
  return kind == 0 ? m.random_bytes(512) : kind <= 3 ? m.mutate(valid) : m.mutate_values(valid);
}

std::string text_of(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

}  // namespace

Counts fuzz_description(std::size_t inputs, std::uint64_t seed) {
  Mutator m(seed);
  const fs::path shipped = fs::path(TRES_SOURCE_DIR) / "robots" / "quadruped";
  const std::string valid = text_of(shipped / "quadruped.json");
  HostileFolder folder("description");
  fs::copy_file(shipped / "quadruped.xml", folder.dir() / "quadruped.xml");
  fs::create_symlink("/dev/zero", folder.dir() / "zero.xml");
  ::mkfifo((folder.dir() / "fifo.xml").c_str(), 0600);
  fs::create_symlink(folder.dir() / "loop.xml", folder.dir() / "loop.xml");
  const std::vector<std::string> hostile_models = {"zero.xml", "fifo.xml", "loop.xml", "."};
  Counts counts;
  for (std::size_t i = 0; i < inputs; ++i) {
    std::string input = file_input(m, valid);
    if (m.below(16) == 0) {  // the model itself hostile
      json j = json::parse(valid);
      j["model"] = hostile_models[m.below(hostile_models.size())];
      input = j.dump(1);
    }
    judge(counts, input, [&] {
      mjcf_robot::read_description(folder.write(m, "robot.json", input));
      return true;
    });
  }
  return counts;
}

Counts fuzz_run_configuration(std::size_t inputs, std::uint64_t seed) {
  Mutator m(seed);
  std::vector<std::string> seeds;
  for (const char* algorithm : {"t-resilience", "local-search", "policy-gradient", "reference"}) {
    harness::AdaptOptions o;
    o.damage = "C";
    o.algorithm = algorithm;
    seeds.push_back(harness::config_json(harness::new_run_config(o)).dump(2));
  }
  HostileFolder folder("config");
  Counts counts;
  for (std::size_t i = 0; i < inputs; ++i) {
    const std::string input = file_input(m, seeds[m.below(seeds.size())]);
    judge(counts, input, [&] {
      const std::string path = folder.write(m, "config.json", input).string();
      harness::config_from_json(core::read_json_file(path, "run configuration"), path);
      return true;
    });
  }
  return counts;
}

Counts fuzz_run_result(std::size_t inputs, std::uint64_t seed) {
  Mutator m(seed);
  harness::RunResult r;
  r.algorithm = "local-search";
  r.damage = "C";
  r.seed = 3;
  r.budget = "tests";
  r.trials = r.planned_trials = 25;
  r.robot_time_s = 325;
  r.controller = hexapod::hexapod_platform().reference_controller();
  r.best_trial = 7;
  r.measured_displacement = 0.8;
  r.true_displacement = 0.75;
  r.reference_true_displacement = 0.2;
  r.best_so_far = std::vector<harness::BestSoFar>{{1, 0.1, 0.12}, {7, 0.8, 0.75}};
  r.tres_version = "fuzz";
  r.finished = "2025-01-31T12:00:00Z";
  const std::string valid = harness::result_json(r).dump(2);
  HostileFolder folder("result");
  Counts counts;
  for (std::size_t i = 0; i < inputs; ++i) {
    const std::string input = file_input(m, valid);
    judge(counts, input, [&] {
      folder.write(m, harness::kResultFile, input);
      harness::read_result(folder.dir());
      return true;
    });
  }
  return counts;
}

Counts fuzz_ite_map(std::size_t inputs, std::uint64_t seed) {
  Mutator m(seed);
  const platform::Platform& hexapod = hexapod::hexapod_platform();
  harness::IteMapFile map;
  map.platform = hexapod.name();
  map.self_model = hexapod.self_model_settings();
  map.seed = 1;
  map.cells = 2;
  map.tres_version = "fuzz";
  map.finished = "2025-01-31T12:00:00Z";
  const std::vector<double> duty(hexapod.contact_feet().value_or(0), 0.5);
  map.entries = {{hexapod.reference_controller(), 0.3, duty},
                 {adaptation::Parameters(hexapod.parameter_count(), 0.5), 0.1, duty}};
  const std::string valid = harness::ite_map_json(map).dump(1);
  HostileFolder folder("map");
  Counts counts;
  for (std::size_t i = 0; i < inputs; ++i) {
    const std::string input = file_input(m, valid);
    judge(counts, input, [&] {
      const std::string path = folder.write(m, "map.json", input).string();
      harness::read_ite_map(path, hexapod);
      harness::file_fingerprint(path);
      return true;
    });
  }
  return counts;
}

Counts fuzz_controllers_file(std::size_t inputs, std::uint64_t seed) {
  Mutator m(seed);
  const platform::Platform& hexapod = hexapod::hexapod_platform();
  const json valid = {
      {"controllers",
       {{{"controller", hexapod.reference_controller()}, {"learned_on", "G"}},
        {{"controller", adaptation::Parameters(hexapod.parameter_count(), 0.25)}}}}};
  HostileFolder folder("controllers");
  Counts counts;
  for (std::size_t i = 0; i < inputs; ++i) {
    const std::string input = file_input(m, valid.dump(1));
    judge(counts, input, [&] {
      harness::read_controllers_file(hexapod, folder.write(m, "controllers.json", input).string());
      return true;
    });
  }
  return counts;
}

}  // namespace tres::fuzz
