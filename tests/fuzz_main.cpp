// tres_fuzz: many more fuzz inputs than the test suite runs, each target in a child process so
// that a crash (a signal) or a hang is counted, not fatal. Prints one line per target:
//   build/tres_fuzz [--protocol N] [--server N] [--damage N] [--controller N] [--journal N]
//                   [--description N] [--config N] [--result N] [--map N] [--controllers N]
//                   [--seed S]
// Defaults: 100000 protocol lines to the parser and 100000 to a real server on loopback,
// 10000 each of damage, controller and journal inputs, and 10000 mutated files to each reader
// of a file a user gives (a robot description, config.json, result.json, an IT&E map, a
// predefined-controllers file). Exit status 1 when anything was bad.
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "fuzz.hpp"

namespace {

using tres::fuzz::Counts;

struct Target {
  std::string name;
  std::size_t inputs;
  std::function<Counts(std::size_t, std::uint64_t)> run;
};

// The child's counts, written as text to `fd`.
void report(int fd, const Counts& c) {
  std::string text =
      fmt::format("{} {} {} {} {}\n", c.inputs, c.accepted, c.refused, c.hangs, c.bad);
  for (const std::string& example : c.examples) text += example + "\n";
  ssize_t ignored = ::write(fd, text.data(), text.size());
  (void)ignored;
}

// Reads everything the child writes, waiting at most `limit_s` in all.
std::string drain(int fd, double limit_s, bool& timed_out) {
  std::string text;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit_s);
  timed_out = false;
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    pollfd p{fd, POLLIN, 0};
    if (left.count() <= 0 || ::poll(&p, 1, static_cast<int>(left.count())) == 0) {
      timed_out = true;
      return text;
    }
    char buffer[4096];
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n <= 0) return text;
    text.append(buffer, static_cast<std::size_t>(n));
  }
}

// Runs one target in a child; a signal is a crash, running past the limit a hang.
Counts run_isolated(const Target& target, std::uint64_t seed, std::vector<std::string>& notes) {
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) throw std::runtime_error("pipe failed");
  std::fflush(stdout);
  const pid_t child = ::fork();
  if (child == 0) {
    ::close(pipe_fds[0]);
    report(pipe_fds[1], target.run(target.inputs, seed));
    std::_Exit(0);
  }
  ::close(pipe_fds[1]);
  bool timed_out = false;
  const double limit = 60.0 + static_cast<double>(target.inputs) * 0.01;  // generous
  const std::string text = drain(pipe_fds[0], limit, timed_out);
  ::close(pipe_fds[0]);
  if (timed_out) ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  Counts counts;
  std::sscanf(text.c_str(), "%zu %zu %zu %zu %zu", &counts.inputs, &counts.accepted,
              &counts.refused, &counts.hangs, &counts.bad);
  if (timed_out) ++counts.hangs;
  if (!timed_out && WIFSIGNALED(status)) {
    ++counts.crashes;
    notes.push_back(fmt::format("{}: killed by signal {} (rerun with --seed {} in a debugger)",
                                target.name, WTERMSIG(status), seed));
  }
  std::size_t line_end = text.find('\n');
  while (line_end != std::string::npos && line_end + 1 < text.size()) {
    const std::size_t next = text.find('\n', line_end + 1);
    notes.push_back(target.name + ": " + text.substr(line_end + 1, next - line_end - 1));
    line_end = next;
  }
  return counts;
}

std::size_t count_option(const std::string& value) {
  char* end = nullptr;
  const unsigned long long n = std::strtoull(value.c_str(), &end, 10);
  if (value.empty() || *end != '\0' || value[0] == '-') {
    fmt::print(stderr, "tres_fuzz: '{}' is not a count of inputs\n", value);
    std::exit(2);
  }
  return n;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<Target> targets = {{"protocol", 100000, tres::fuzz::fuzz_protocol_parser},
                                 {"server", 100000, tres::fuzz::fuzz_server},
                                 {"damage", 10000, tres::fuzz::fuzz_damage},
                                 {"controller", 10000, tres::fuzz::fuzz_controller},
                                 {"journal", 10000, tres::fuzz::fuzz_journal},
                                 {"description", 10000, tres::fuzz::fuzz_description},
                                 {"config", 10000, tres::fuzz::fuzz_run_configuration},
                                 {"result", 10000, tres::fuzz::fuzz_run_result},
                                 {"map", 10000, tres::fuzz::fuzz_ite_map},
                                 {"controllers", 10000, tres::fuzz::fuzz_controllers_file}};
  std::uint64_t seed = 17;
  for (int i = 1; i < argc; ++i) {
    const std::string option = argv[i];
    if (i + 1 >= argc) {
      fmt::print(stderr, "tres_fuzz: {} needs a value\n", option);
      return 2;
    }
    const std::string value = argv[++i];
    if (option == "--seed") {
      seed = count_option(value);
      continue;
    }
    bool known = false;
    for (Target& t : targets)
      if (option == "--" + t.name) {
        t.inputs = count_option(value);
        known = true;
      }
    if (!known) {
      fmt::print(stderr, "tres_fuzz: unknown option {}; see the comment in tests/fuzz_main.cpp\n",
                 option);
      return 2;
    }
  }
  fmt::print("{:<11} {:>8} {:>9} {:>8} {:>8} {:>6} {:>14}  (seed {})\n", "target", "inputs",
             "accepted", "refused", "crashes", "hangs", "bad answers", seed);
  std::vector<std::string> notes;
  bool clean = true;
  for (const Target& t : targets) {
    if (t.inputs == 0) continue;
    const auto start = std::chrono::steady_clock::now();
    const Counts c = run_isolated(t, seed, notes);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    fmt::print("{:<11} {:>8} {:>9} {:>8} {:>8} {:>6} {:>14}  {:.1f} s\n", t.name, c.inputs,
               c.accepted, c.refused, c.crashes, c.hangs, c.bad, seconds);
    std::fflush(stdout);
    clean = clean && c.crashes == 0 && c.hangs == 0 && c.bad == 0 && c.inputs == t.inputs;
  }
  for (const std::string& note : notes) fmt::print("  {}\n", note);
  return clean ? 0 : 1;
}
