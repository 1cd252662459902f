// Hostile files and sizes: the one reader of input files (core/input_file.hpp), the checks of
// the files an MJCF model names, a description's ranges, the maxima of the algorithms'
// options. The same cases through the program: tests/hostile_files_test.sh.
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/json_input.hpp"
#include "harness/adapt.hpp"
#include "harness/adapt_algorithms.hpp"
#include "mjcf_robot/description.hpp"

namespace tres {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class HostileFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           fmt::format("tres-hostile-files-{}-{}",
                       ::testing::UnitTest::GetInstance()->current_test_info()->name(), ::getpid());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The message of the InputError `f` throws, which must come within a second.
  static std::string refusal(const std::function<void()>& f) {
    const auto start = std::chrono::steady_clock::now();
    std::string message;
    try {
      f();
      ADD_FAILURE() << "accepted";
    } catch (const core::InputError& e) {
      message = e.what();
    }
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
    EXPECT_EQ(message.find("basic_filebuf"), std::string::npos) << message;
    EXPECT_EQ(message.find("filesystem error"), std::string::npos) << message;
    return message;
  }
  fs::path dir_;
};

TEST_F(HostileFiles, ARegularFileIsReadWhole) {
  const fs::path file = dir_ / "a.txt";
  std::ofstream(file, std::ios::binary) << "one\ntwo\n";
  EXPECT_EQ(core::read_input_file(file, "test file"), "one\ntwo\n");
  fs::create_symlink(file, dir_ / "link.txt");  // a link to a regular file is fine
  EXPECT_EQ(core::read_input_file(dir_ / "link.txt", "test file"), "one\ntwo\n");
}

TEST_F(HostileFiles, WhatIsNotARegularFileIsRefusedBeforeReading) {
  fs::create_symlink("/dev/zero", dir_ / "zero.json");
  ::mkfifo((dir_ / "fifo.json").c_str(), 0600);
  fs::create_directory(dir_ / "dir.json");
  fs::create_symlink(dir_ / "b", dir_ / "a");
  fs::create_symlink(dir_ / "a", dir_ / "b");
  struct Case {
    fs::path path;
    std::string expected;
  };
  for (const Case& c : {Case{dir_ / "zero.json", "is a character device (such as /dev/zero)"},
                        Case{dir_ / "fifo.json", "is a FIFO (a named pipe)"},
                        Case{dir_ / "dir.json", "is a directory, not a file"},
                        Case{dir_ / "a", "a loop of symbolic links"},
                        Case{dir_ / "missing.json", "no such file"}}) {
    const std::string message = refusal([&] { core::read_json_file(c.path, "damage file"); });
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
    EXPECT_NE(message.find("damage file '" + c.path.string() + "'"), std::string::npos) << message;
  }
}

TEST_F(HostileFiles, AFileAboveTheLimitIsRefusedWithoutReadingIt) {
  const fs::path file = dir_ / "huge.json";
  std::ofstream(file).close();
  fs::resize_file(file, std::uintmax_t{8} << 30);  // 8 GiB, sparse: reading it would take long
  const std::string message = refusal([&] { core::read_input_file(file, "map"); });
  EXPECT_NE(message.find("is 8589934592 bytes; at most 67108864 are read"), std::string::npos)
      << message;
}

TEST_F(HostileFiles, PathKindSaysALoopInWords) {
  fs::create_symlink(dir_ / "loop", dir_ / "loop");
  EXPECT_EQ(core::path_kind(dir_ / "nothing", "--out"), core::PathKind::missing);
  EXPECT_EQ(core::path_kind(dir_, "--out"), core::PathKind::directory);
  const std::string message = refusal([&] { core::path_kind(dir_ / "loop", "--out"); });
  EXPECT_NE(message.find("--out '" + (dir_ / "loop").string() + "': a loop of symbolic links"),
            std::string::npos)
      << message;
  EXPECT_TRUE(core::path_exists(dir_ / "loop"));  // something is there, to be refused in words
  EXPECT_FALSE(core::path_exists(dir_ / "nothing"));
}

// The quadruped's description in dir_, with `edit` applied to its JSON and, when given, the
// MJCF text `model` as its model.
fs::path quadruped(const fs::path& dir, const std::function<void(json&)>& edit,
                   const std::string& model = "") {
  const fs::path shipped = fs::path(TRES_SOURCE_DIR) / "robots" / "quadruped";
  json j = core::read_json_file(shipped / "quadruped.json", "the shipped description");
  if (model.empty()) {
    fs::copy_file(shipped / "quadruped.xml", dir / "quadruped.xml",
                  fs::copy_options::overwrite_existing);
  } else {
    std::ofstream(dir / "main.xml") << model;
    j["model"] = "main.xml";
  }
  edit(j);
  std::ofstream(dir / "robot.json") << j.dump(1);
  return dir / "robot.json";
}

std::string shipped_model() {
  return core::read_input_file(fs::path(TRES_SOURCE_DIR) / "robots" / "quadruped" / "quadruped.xml",
                               "the shipped model");
}

// The shipped model with `text` inserted before its <worldbody>.
std::string with_before_worldbody(const std::string& text) {
  std::string model = shipped_model();
  model.insert(model.find("<worldbody>"), text);
  return model;
}

TEST_F(HostileFiles, TheFilesAModelNamesAreCheckedBeforeMuJoCoReadsThem) {
  ::mkfifo((dir_ / "part.xml").c_str(), 0600);
  std::string message = refusal([&] {
    mjcf_robot::read_description(quadruped(
        dir_, [](json&) {}, with_before_worldbody("<include file=\"part.xml\"/>")));
  });
  EXPECT_NE(message.find("MJCF file included by"), std::string::npos) << message;
  EXPECT_NE(message.find("is a FIFO"), std::string::npos) << message;

  message = refusal([&] {
    mjcf_robot::read_description(quadruped(
        dir_, [](json&) {}, with_before_worldbody("<include file='main.xml'/>")));
  });
  EXPECT_NE(message.find("which includes itself"), std::string::npos) << message;

  fs::create_symlink("/dev/zero", dir_ / "m.stl");
  message = refusal([&] {
    mjcf_robot::read_description(quadruped(
        dir_, [](json&) {},
        with_before_worldbody("<compiler meshdir=\".\"/><asset><mesh name=\"m\" "
                              "file=\"m.stl\"/></asset>")));
  });
  EXPECT_NE(message.find("file named by the MJCF model"), std::string::npos) << message;
  EXPECT_NE(message.find("is a character device"), std::string::npos) << message;

  fs::create_symlink(dir_ / "loop.xml", dir_ / "loop.xml");
  message = refusal([&] {
    mjcf_robot::read_description(quadruped(dir_, [](json& j) { j["model"] = "loop.xml"; }));
  });
  EXPECT_NE(message.find("a loop of symbolic links"), std::string::npos) << message;
}

TEST_F(HostileFiles, EveryRealNumberOfADescriptionIsInItsStatedRange) {
  struct Case {
    std::string field;
    double value;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"controller.control_step", 1e-300, "it must be a number in [0.001, 1] s"},
      {"controller.control_step", 1e12, "it must be a number in [0.001, 1] s"},
      {"trial.duration", 1e-300, "(at least one)"},
      {"trial.duration", 1e9, "it must be a number in (0, 120] s"},
      {"trial.settle_time", 1e12, "it must be a number in [0, 60] s"},
      {"trial.reset_time", -1, "it must be a number in [0, 3600] s"},
      {"controller.period", 1e308, "it must be a number in (0, 60] s"},
      {"reality_gap.timestep", 1e-300, "it must be a number in [0.0001, 0.1] s"},
      {"reality_gap.mass_spread", 0.5, "it must be a number in [0, 0.5)"},
      {"servo.max_speed", 1e300, "it must be a number in (0, 1000] rad/s"},
  };
  for (const Case& c : cases) {
    const fs::path file = quadruped(dir_, [&](json& j) {
      const std::size_t dot = c.field.find('.');
      j[c.field.substr(0, dot)][c.field.substr(dot + 1)] = c.value;
    });
    const std::string message = refusal([&] { mjcf_robot::read_description(file); });
    EXPECT_NE(message.find("field '" + c.field + "'"), std::string::npos) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
  }
  // The shipped one reads.
  EXPECT_NO_THROW(mjcf_robot::read_description(quadruped(dir_, [](json&) {})));
}

TEST(HostileSizes, EveryWholeNumberOptionHasAMaximumAboveItsMinimum) {
  // A declaration that forgot its maximum (or took `campaign` for it) would accept nothing.
  for (const harness::AlgorithmFlag& f : harness::algorithm_flags()) {
    if (f.option.text) continue;
    EXPECT_GT(f.option.maximum, f.option.minimum) << f.option.flag;
  }
}

TEST(HostileSizes, SizesAboveTheirMaximumAreRefusedBeforeAnythingRuns) {
  struct Case {
    std::string algorithm, flag;
    long long value;
    std::string expected;
  };
  for (const Case& c : std::vector<Case>{
           {"t-resilience", "--population", 2147483648LL, "at most 10000 (got 2147483648)"},
           {"t-resilience", "--generations", 2147483647LL, "at most 100000"},
           {"local-search", "--trials", 2147483648LL, "at most 100000"},
           {"policy-gradient", "--perturbations", 2147483647LL, "at most 1000"},
       }) {
    harness::AdaptOptions o;
    o.damage = "C";
    o.algorithm = c.algorithm;
    o.set(c.flag, c.value);
    try {
      harness::new_run_config(o);
      ADD_FAILURE() << c.flag << " " << c.value << " was accepted";
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.flag), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.expected), std::string::npos) << e.what();
    }
  }
  // Each within its maximum, but together too many trials.
  harness::AdaptOptions o;
  o.damage = "C";
  o.algorithm = "policy-gradient";
  o.set("--iterations", 10000LL);
  o.set("--perturbations", 1000LL);
  try {
    harness::new_run_config(o);
    ADD_FAILURE() << "10^7 trials were accepted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("at most 100000 are allowed"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace tres
