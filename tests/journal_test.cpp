#include "adaptation/journal.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"

namespace tres::adaptation {
namespace {

namespace fs = std::filesystem;

// What the journals of these tests are tied to (JournalChain): a run's configuration would be.
constexpr const char* kTie = R"({"seed":1})";

// `text`'s lines (JSON objects without checksums) with their checksums, as the journal
// writes them.
std::string sealed(const std::string& text, const char* tie = kTie) {
  JournalChain chain(tie);
  std::istringstream lines(text);
  std::string result, line;
  while (std::getline(lines, line)) result += chain.seal(line) + "\n";
  return result;
}

// A robot that counts its trials and answers from the parameters: performance = their sum,
// lost when the first parameter is 1.
class CountingRobot final : public Robot {
 public:
  Measurement trial(std::span<const double> parameters, std::uint64_t trial_id) override {
    ++calls;
    ids.push_back(trial_id);
    if (fail) throw std::runtime_error("the robot broke");
    Measurement m;
    m.duration = 13;
    if (parameters[0] == 1.0) {
      m.lost_reason = "tracking lost";
      m.attitude = Attitude{-0.125, 0.3 + 0.01 * static_cast<double>(trial_id), 0.7};
      return m;
    }
    double sum = 0;
    for (double p : parameters) sum += p;
    m.performance = sum + 0.1;  // not a multiple of 0.25: the journal must keep every bit
    return m;
  }
  int calls = 0;
  bool fail = false;
  std::vector<std::uint64_t> ids;
};

class JournalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           fmt::format("tres-journal-{}-{}",
                       ::testing::UnitTest::GetInstance()->current_test_info()->name(), ::getpid());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    path_ = dir_ / "trials.jsonl";
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string contents() const {
    std::ifstream file(path_, std::ios::binary);
    std::stringstream text;
    text << file.rdbuf();
    return text.str();
  }
  void write(const std::string& text) const { std::ofstream(path_, std::ios::binary) << text; }

  // The message of the InputError that constructing a JournaledRobot on path_ throws.
  std::string refusal() {
    CountingRobot robot;
    try {
      JournaledRobot journal(robot, path_, kTie);
    } catch (const core::InputError& e) {
      EXPECT_EQ(robot.calls, 0);
      return e.what();
    }
    ADD_FAILURE() << "the journal was accepted";
    return "";
  }

  fs::path dir_, path_;
  const Parameters a_ = {0.25, 0.5, 0.75}, b_ = {0.0, 1.0, 0.5}, lost_ = {1.0, 0.0, 0.0};
};

std::string line(std::uint64_t id, const std::string& extra = "") {
  return fmt::format(
             R"({{"trial_id":{},"parameters":[0.25,0.5],"performance":0.3,"lost_reason":"","duration":13{}}})",
             id, extra) +
         "\n";
}

TEST_F(JournalTest, ReplayNeverCallsTheRobotAndWhatIsWrittenSurvives) {
  CountingRobot robot;
  Measurement first, lost;
  {
    JournaledRobot journal(robot, path_, kTie);
    EXPECT_EQ(journal.opened_with(), 0u);
    first = journal.trial(a_, 1);
    lost = journal.trial(lost_, 2);
    EXPECT_EQ(robot.calls, 2);
    EXPECT_EQ(journal.recorded(), 2u);
    EXPECT_EQ(journal.replayed(), 0u);
  }
  EXPECT_FALSE(lost.performance);
  EXPECT_EQ(lost.lost_reason, "tracking lost");

  JournaledRobot journal(robot, path_, kTie);
  EXPECT_EQ(journal.opened_with(), 2u);
  const Measurement again = journal.trial(a_, 1);
  const Measurement lost_again = journal.trial(lost_, 2);
  EXPECT_EQ(robot.calls, 2) << "a journaled trial reached the robot";
  EXPECT_EQ(again.performance, first.performance);  // every bit
  EXPECT_EQ(again.duration, 13);
  EXPECT_FALSE(lost_again.performance);
  EXPECT_EQ(lost_again.lost_reason, "tracking lost");
  // The attitude of a lost trial is kept, every bit; a trial without one has none.
  ASSERT_TRUE(lost_again.attitude);
  EXPECT_EQ(lost_again.attitude->forward, lost.attitude->forward);
  EXPECT_EQ(lost_again.attitude->left, lost.attitude->left);
  EXPECT_EQ(lost_again.attitude->up, lost.attitude->up);
  EXPECT_FALSE(again.attitude);
  EXPECT_EQ(journal.replayed(), 2u);

  journal.trial(b_, 3);  // a new trial runs on the robot, with its own id
  EXPECT_EQ(robot.calls, 3);
  EXPECT_EQ(robot.ids.back(), 3u);
  EXPECT_EQ(journal.recorded(), 1u);
  EXPECT_EQ(read_journal(path_, kTie).size(), 3u);
}

TEST_F(JournalTest, EveryLineIsOneWholeTrialWithATime) {
  CountingRobot robot;
  {
    JournaledRobot journal(robot, path_, kTie);
    journal.trial(a_, 1);
    journal.trial(b_, 2);
  }
  const std::string text = contents();
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  std::istringstream lines(text);
  std::string l;
  int n = 0;
  while (std::getline(lines, l)) {
    const auto json = nlohmann::json::parse(l);
    EXPECT_EQ(json["trial_id"], ++n);
    EXPECT_TRUE(json["time"].is_string());
    EXPECT_EQ(json["time"].get<std::string>().back(), 'Z');
  }
  EXPECT_EQ(n, 2);
}

TEST_F(JournalTest, AForeignJournalIsRefusedAndLeftAsItWas) {
  CountingRobot robot;
  { JournaledRobot(robot, path_, kTie).trial(a_, 1); }
  const std::string before = contents();
  JournaledRobot journal(robot, path_, kTie);
  try {
    journal.trial(b_, 1);
    FAIL() << "a trial for another controller was answered";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("trial 1 in"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("was for another controller"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("another run"), std::string::npos);
  }
  // Another number of parameters is another controller too.
  EXPECT_THROW(journal.trial(Parameters{0.25, 0.5}, 1), core::InputError);
  EXPECT_EQ(robot.calls, 1);
  EXPECT_EQ(contents(), before);
}

TEST_F(JournalTest, ACorruptLineIsRefusedWithItsNumber) {
  struct Case {
    std::string text, expected;
  };
  const std::vector<Case> cases = {
      {line(1) + "not json\n" + line(3), "line 2: not JSON"},
      {line(1) + line(2) + "[1, 2]\n", "line 3: not a JSON object"},
      {line(1) + R"({"trial_id":2,"parameters":[0.25],"performance":0.3,"lost_reason":""})"
                 "\n",
       "line 2: no 'duration' field"},
      {line(1) + line(3), "line 2: 'trial_id' is 3, expected 2"},
      {line(2), "line 1: 'trial_id' is 2, expected 1"},
      {line(1) +
           R"({"trial_id":2,"parameters":[0.25],"performance":"far","lost_reason":"","duration":1})"
           "\n",
       "line 2: 'performance' is neither a number nor null"},
      {line(1) +
           R"({"trial_id":2,"parameters":["a"],"performance":null,"lost_reason":"","duration":1})"
           "\n",
       "line 2: 'parameters' holds something that is not a number"},
      {line(1) + "\n" + line(2), "line 2: empty line"},
  };
  for (const Case& c : cases) {
    write(c.text);
    const std::string message = refusal();
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
    EXPECT_NE(message.find(path_.string()), std::string::npos) << message;
    EXPECT_EQ(contents(), c.text) << "the journal was modified";
  }
}

TEST_F(JournalTest, AMalformedAttitudeIsRefusedNamingIt) {
  write(sealed(line(1, R"(,"attitude":{"forward":0.1,"left":"x","up":0.9})")));
  const std::string error = refusal();
  EXPECT_NE(error.find("line 1"), std::string::npos) << error;
  EXPECT_NE(error.find("'attitude' has no number 'left'"), std::string::npos) << error;
}

TEST_F(JournalTest, APartialLastLineIsRefusedWithTheFix) {
  const std::string text = line(1) + R"({"trial_id":2,"parameters":[0.2)";
  write(text);
  const std::string message = refusal();
  EXPECT_NE(message.find("line 2 is incomplete"), std::string::npos) << message;
  EXPECT_NE(message.find("Delete that last line"), std::string::npos) << message;
  EXPECT_EQ(contents(), text);
}

TEST_F(JournalTest, ExtraFieldsAreTolerated) {
  write(sealed(
      line(1, R"(,"self_performance":0.4,"harness":{"x":[1,2]})") +
      R"({"time":"2025-01-01T00:00:00Z","trial_id":2,"parameters":[1,0],"performance":null,"lost_reason":"lost","duration":13,"note":"hand-written"})"
      "\n"));
  const std::vector<JournalEntry> entries = read_journal(path_, kTie);
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[0].parameters, (Parameters{0.25, 0.5}));
  EXPECT_EQ(entries[0].measurement.performance, 0.3);
  EXPECT_FALSE(entries[1].measurement.performance);
  EXPECT_EQ(entries[1].measurement.lost_reason, "lost");
}

TEST_F(JournalTest, TrialsComeInOrderWithoutGaps) {
  CountingRobot robot;
  JournaledRobot journal(robot, path_, kTie);
  EXPECT_THROW(journal.trial(a_, 0), std::invalid_argument);
  EXPECT_THROW(journal.trial(a_, 2), std::invalid_argument);
  EXPECT_EQ(robot.calls, 0);
  EXPECT_EQ(contents(), "");
}

TEST_F(JournalTest, AFailedTrialIsNotJournaled) {
  CountingRobot robot;
  JournaledRobot journal(robot, path_, kTie);
  journal.trial(a_, 1);
  robot.fail = true;
  EXPECT_THROW(journal.trial(b_, 2), std::runtime_error);
  EXPECT_EQ(read_journal(path_, kTie).size(), 1u);
  robot.fail = false;
  journal.trial(b_, 2);  // the same trial can be asked again
  EXPECT_EQ(read_journal(path_, kTie).size(), 2u);
}

TEST_F(JournalTest, OneProcessAtATime) {
  CountingRobot robot;
  JournaledRobot first(robot, path_, kTie);
  EXPECT_THROW(JournaledRobot(robot, path_, kTie), core::InputError);
}

// An action robot that counts its actions: the orientation is (action / 10 + 0.01, -trial id),
// and action 0 is a failed reading.
class CountingActionRobot final : public ActionRobot {
 public:
  std::size_t action_count() const override { return 36; }
  ActionMeasurement act(std::size_t action, std::uint64_t trial_id) override {
    ++calls;
    ActionMeasurement m;
    m.duration = 2.5;
    if (action == 0)
      m.failure = "no reading";
    else
      m.orientation =
          Orientation{static_cast<double>(action) / 10 + 0.01, -static_cast<double>(trial_id)};
    return m;
  }
  int calls = 0;
};

TEST_F(JournalTest, JournaledActionsAreReplayedBitForBitAndCheckedForTheirAction) {
  const fs::path path = dir_ / "actions.jsonl";
  CountingActionRobot robot;
  ActionMeasurement first;
  {
    JournaledActionRobot journal(robot, path, kTie);
    EXPECT_EQ(journal.action_count(), 36u);
    first = journal.act(17, 1);
    journal.act(0, 2);
    EXPECT_EQ(journal.recorded(), 2u);
  }
  JournaledActionRobot journal(robot, path, kTie);
  EXPECT_EQ(journal.opened_with(), 2u);
  const ActionMeasurement again = journal.act(17, 1);
  ASSERT_TRUE(again.orientation);
  EXPECT_EQ(again.orientation->roll, first.orientation->roll);  // every bit
  EXPECT_EQ(again.orientation->pitch, -1.0);
  EXPECT_EQ(again.duration, 2.5);
  const ActionMeasurement failed = journal.act(0, 2);
  EXPECT_FALSE(failed.orientation);
  EXPECT_EQ(failed.failure, "no reading");
  EXPECT_EQ(robot.calls, 2) << "a journaled action reached the robot";
  journal.act(5, 3);
  EXPECT_EQ(robot.calls, 3);
  EXPECT_EQ(read_action_journal(path, kTie).size(), 3u);

  { JournaledActionRobot(robot, dir_ / "other.jsonl", kTie).act(4, 1); }
  JournaledActionRobot reopened_foreign(robot, dir_ / "other.jsonl", kTie);
  try {
    reopened_foreign.act(5, 1);
    FAIL() << "another action was answered from the journal";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is action 4, but this run asks for action 5"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(JournalTest, ACorruptActionLineIsRefusedWithItsNumber) {
  const std::string good =
      R"({"trial_id":1,"action":3,"orientation":{"roll":0.1,"pitch":0.2},"failure":"","duration":2})"
      "\n";
  struct Case {
    std::string line, expected;
  };
  const std::vector<Case> cases = {
      {R"({"trial_id":2,"action":-1,"orientation":null,"failure":"","duration":2})",
       "line 2: 'action' is not an integer >= 0"},
      {R"({"trial_id":2,"action":1,"orientation":{"roll":0.1},"failure":"","duration":2})",
       "line 2: 'orientation' has no number 'pitch'"},
      {R"({"trial_id":2,"action":1,"orientation":[0,1],"failure":"","duration":2})",
       "line 2: 'orientation' is neither an object nor null"},
      {R"({"trial_id":2,"action":1,"orientation":null,"duration":2})",
       "line 2: no 'failure' field"},
      {R"({"trial_id":3,"action":1,"orientation":null,"failure":"","duration":2})",
       "line 2: 'trial_id' is 3, expected 2"},
  };
  const fs::path path = dir_ / "actions.jsonl";
  for (const Case& c : cases) {
    std::ofstream(path, std::ios::binary) << good << c.line << "\n";
    CountingActionRobot robot;
    try {
      JournaledActionRobot journal(robot, path, kTie);
      ADD_FAILURE() << "accepted: " << c.line;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expected), std::string::npos) << e.what();
    }
  }
}

// --- the checksums (JournalChain) -------------------------------------------------------------

// The journal's lines, each as written.
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}
std::string joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  return text;
}

class JournalChainTest : public JournalTest {
 protected:
  // Three trials journaled, the second lost (performance null).
  std::vector<std::string> recorded() {
    CountingRobot robot;
    JournaledRobot journal(robot, path_, kTie);
    journal.trial(a_, 1);
    journal.trial(lost_, 2);
    journal.trial(b_, 3);
    return lines_of(contents());
  }
  // Writes `text`, expects the journal refused with `expected` and left byte for byte.
  void expect_refused(const std::string& text, const std::string& expected,
                      const char* tie = kTie) {
    write(text);
    CountingRobot robot;
    try {
      JournaledRobot journal(robot, path_, tie);
      ADD_FAILURE() << "accepted:\n" << text;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path_.string()), std::string::npos) << e.what();
    }
    EXPECT_EQ(robot.calls, 0);
    EXPECT_EQ(contents(), text) << "the journal was modified";
  }
};

TEST_F(JournalChainTest, EveryLineCarriesItsChecksums) {
  for (const std::string& l : recorded()) {
    const auto json = nlohmann::json::parse(l);
    EXPECT_TRUE(json["config"].is_string()) << l;
    EXPECT_EQ(json["chain"].get<std::string>().size(), 16u) << l;
  }
}

TEST_F(JournalChainTest, AnEditedValueIsRefused) {
  std::vector<std::string> lines = recorded();
  // A lost trial's performance changed from null to 9.99: an edit that parses.
  const std::size_t at = lines[1].find("\"performance\":null");
  ASSERT_NE(at, std::string::npos) << lines[1];
  lines[1].replace(at, 18, "\"performance\":9.99");
  expect_refused(joined(lines), "line 2: its checksum does not match its content");
}

TEST_F(JournalChainTest, AnEditedLastLineIsRefused) {
  std::vector<std::string> lines = recorded();
  const std::size_t at = lines[2].find("\"duration\":13");
  ASSERT_NE(at, std::string::npos) << lines[2];
  lines[2].replace(at, 13, "\"duration\":14");
  expect_refused(joined(lines), "line 3: its checksum does not match");
}

TEST_F(JournalChainTest, ReorderedOrRemovedLinesAreRefusedEvenRenumbered) {
  const std::vector<std::string> lines = recorded();
  auto renumbered = [](std::string l, int id) {
    const std::size_t start = l.find("\"trial_id\":") + 11;
    l.replace(start, l.find(',', start) - start, std::to_string(id));
    return l;
  };
  expect_refused(joined({lines[0], renumbered(lines[2], 2), renumbered(lines[1], 3)}),
                 "line 2: its checksum does not match");
  expect_refused(joined({lines[0], renumbered(lines[2], 2)}),
                 "line 2: its checksum does not match");
  expect_refused(joined({lines[0], lines[2]}), "line 2: 'trial_id' is 3, expected 2");
}

TEST_F(JournalChainTest, AnotherConfigurationIsRefused) {
  const std::string text = joined(recorded());
  expect_refused(text, "line 1: it was recorded for another configuration", R"({"seed":2})");
}

TEST_F(JournalChainTest, AJournalWithoutChecksumsIsRefusedWithHowToFinishIt) {
  expect_refused(line(1) + line(2), "carried no checksums");
  expect_refused(line(1) + line(2), "finish the run with the release that started it");
  // A line without checksums after chained ones was not written by the journal.
  fs::remove(path_);
  expect_refused(joined(recorded()) + line(4), "line 4: it has no checksums");
}

TEST_F(JournalChainTest, ReformattedLinesStillRead) {
  std::string text;  // each line spread out with blanks, ended by CRLF
  for (const std::string& l : recorded()) {
    std::string spread = nlohmann::ordered_json::parse(l).dump(2);
    std::erase(spread, '\n');
    text += spread + "\r\n";
  }
  write(text);
  CountingRobot robot;
  JournaledRobot journal(robot, path_, kTie);
  EXPECT_EQ(journal.opened_with(), 3u);
  journal.trial(a_, 1);
  journal.trial(lost_, 2);
  journal.trial(b_, 3);
  EXPECT_EQ(robot.calls, 0);
  journal.trial(a_, 4);  // appended after reformatted lines, chained to them
  EXPECT_EQ(read_journal(path_, kTie).size(), 4u);
}

TEST_F(JournalChainTest, ACutLastLineIsStillRefusedWithTheFix) {
  const std::vector<std::string> lines = recorded();
  const std::string text = joined({lines[0], lines[1]}) + lines[2].substr(0, 30);
  expect_refused(text, "line 3 is incomplete");
}

}  // namespace
}  // namespace tres::adaptation
