#pragma once
// Fuzzing of every reader of outside input: the protocol's message parser, a real Server on
// loopback, the damage parser (text and JSON file), the controller parser (text and JSON
// file), the journal reader and the readers of the files a user gives (fuzz_description...). Inputs
// are random bytes and structured mutations of valid inputs, drawn from a fixed seed so a failure
// is reproducible. Each input must get an answer or an error message naming the problem; never a
// signal, a hang, an exception of another kind, or a message quoting the JSON library's internals.
// Used by tests/fuzz_test.cpp (a few thousand inputs each) and tests/fuzz_main.cpp (tres_fuzz).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/rng.hpp"

namespace tres::fuzz {

struct Counts {
  std::size_t inputs = 0;
  std::size_t accepted = 0;  // read as valid (or, for the server: answered without an error)
  std::size_t refused = 0;   // refused with an error message
  std::size_t crashes = 0;   // a signal (counted by tres_fuzz, which runs each target in a child)
  std::size_t hangs = 0;     // an input that took longer than the limit, or no reply in time
  std::size_t bad = 0;       // an answer that was not one JSON line, an unexpected exception,
                             // an empty message or one showing library internals
  std::vector<std::string> examples;  // the first few bad inputs and why, for the report
  void add_bad(const std::string& input, const std::string& why);
};

Counts fuzz_protocol_parser(std::size_t inputs, std::uint64_t seed);
Counts fuzz_server(std::size_t inputs, std::uint64_t seed);
Counts fuzz_damage(std::size_t inputs, std::uint64_t seed);
Counts fuzz_controller(std::size_t inputs, std::uint64_t seed);
Counts fuzz_journal(std::size_t inputs, std::uint64_t seed);
// Files a user gives, mutated, and 1 time in 16 not a regular file (a link to /dev/zero, a
// FIFO, a directory, a loop of links): a robot description (and its model), a run's
// config.json and result.json, an IT&E map, a predefined-controllers file.
Counts fuzz_description(std::size_t inputs, std::uint64_t seed);
Counts fuzz_run_configuration(std::size_t inputs, std::uint64_t seed);
Counts fuzz_run_result(std::size_t inputs, std::uint64_t seed);
Counts fuzz_ite_map(std::size_t inputs, std::uint64_t seed);
Counts fuzz_controllers_file(std::size_t inputs, std::uint64_t seed);

// Random bytes and mutations, exposed for the tests of the fuzzer itself.
class Mutator {
 public:
  explicit Mutator(std::uint64_t seed);
  std::string random_bytes(std::size_t max_length);
  // One to four structured edits of `valid`: bytes flipped, inserted or deleted, ranges
  // duplicated, hostile tokens (huge numbers, deep nesting, bad UTF-8, hex floats) spliced in.
  std::string mutate(const std::string& valid);
  // One to three edits of the values of `valid` JSON: a value replaced by a hostile one
  // (numbers that wrap, wrong types, deep nesting), a field added or removed. Bytes are
  // mutated instead when `valid` is not JSON.
  std::string mutate_values(const std::string& valid);
  std::uint64_t below(std::uint64_t n) { return rng_.below(n); }

 private:
  core::Rng rng_;
};

}  // namespace tres::fuzz
