// The fuzzers of tests/fuzz.hpp, a few thousand inputs each with a fixed seed (a few seconds
// each); build/tres_fuzz runs many more. A crash fails the whole binary, a hang the timeout.
#include <gtest/gtest.h>

#include "fuzz.hpp"

namespace tres::fuzz {
namespace {

// No input may crash, hang or get an answer that is not one; and the mutations must reach
// both sides, accepted and refused, or the fuzzer tests only one path.
void expect_clean(const Counts& c, std::size_t inputs) {
  EXPECT_EQ(c.inputs, inputs);
  EXPECT_EQ(c.hangs, 0u);
  EXPECT_EQ(c.bad, 0u);
  for (const std::string& example : c.examples) ADD_FAILURE() << example;
  EXPECT_GT(c.accepted, 0u) << "no input was accepted: the mutations are too crude";
  EXPECT_GT(c.refused, 0u) << "no input was refused: nothing hostile was tried";
  EXPECT_EQ(c.accepted + c.refused, c.inputs);
}

TEST(Fuzz, ProtocolMessageParser) {
  expect_clean(fuzz_protocol_parser(20000, 1), 20000);
}

TEST(Fuzz, ServerLoopOnLoopback) {
  expect_clean(fuzz_server(10000, 2), 10000);
}

TEST(Fuzz, DamageTextAndJsonFiles) {
  expect_clean(fuzz_damage(2000, 3), 2000);
}

TEST(Fuzz, ControllerTextAndJsonFiles) {
  expect_clean(fuzz_controller(3000, 4), 3000);
}

TEST(Fuzz, JournalReader) {
  expect_clean(fuzz_journal(1000, 5), 1000);
}

TEST(Fuzz, RobotDescriptionFiles) {
  expect_clean(fuzz_description(300, 6), 300);
}

TEST(Fuzz, RunConfigurationFiles) {
  expect_clean(fuzz_run_configuration(1000, 7), 1000);
}

TEST(Fuzz, RunResultFiles) {
  expect_clean(fuzz_run_result(1000, 8), 1000);
}

TEST(Fuzz, IteMapFiles) {
  expect_clean(fuzz_ite_map(1000, 9), 1000);
}

TEST(Fuzz, PredefinedControllersFiles) {
  expect_clean(fuzz_controllers_file(1000, 10), 1000);
}

TEST(Fuzz, MutationsAreReproducibleFromTheSeed) {
  Mutator a(7), b(7), c(8);
  const std::string valid = R"({"type":"trial","trial_id":1,"parameters":[0.5]})";
  std::vector<std::string> from_a, from_b, from_c;
  for (int i = 0; i < 20; ++i) {
    from_a.push_back(a.mutate(valid));
    from_b.push_back(b.mutate(valid));
    from_c.push_back(c.mutate(valid));
  }
  EXPECT_EQ(from_a, from_b);
  EXPECT_NE(from_a, from_c);
}

}  // namespace
}  // namespace tres::fuzz
