// tres ite-map: the behaviour map of Intelligent Trial and Error (src/experiments/ite_map.hpp),
// for tres adapt --algorithm ite.
#include <memory>

#include <fmt/format.h>

#include "cli/commands.hpp"
#include "cli/platform_option.hpp"
#include "core/thread_cap.hpp"
#include "core/whole_number_option.hpp"
#include "experiments/ite_map.hpp"
#include "harness/run_directory.hpp"

namespace tres::cli {

void add_ite_map_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "ite-map",
      "Compute the behaviour map of Intelligent Trial and Error (MAP-Elites in the undamaged "
      "self-model, duty factors 5 bins per foot) for tres adapt --algorithm ite");
  struct Arguments {
    experiments::IteMapOptions options;
    long long threads = 0;
    std::string out;
  };
  auto a = std::make_shared<Arguments>();
  a->options.platform = platforms::kDefaultPlatform;
  add_platform_option(*cmd, a->options.platform);
  cmd->add_option("--evaluations", a->options.evaluations, "Self-model evaluations in all")
      ->required()
      ->check(core::whole_number<std::size_t>(1, experiments::kMaxMapEvaluations));
  cmd->add_option("--initial", a->options.initial,
                  "Random controllers first (0: a tenth of the evaluations) [0]")
      ->check(core::whole_number<std::size_t>(0, experiments::kMaxMapEvaluations));
  cmd->add_option("--batch", a->options.batch,
                  "Controllers bred and evaluated together [200]; the map does not depend on "
                  "--threads, it does on this")
      ->check(core::whole_number<std::size_t>(1, experiments::kMaxMapBatch));
  cmd->add_option("--seed", a->options.seed, "Seed [1]")->check(core::seed_number());
  cmd->add_option("--out", a->out, "The file to write (JSON), e.g. data/ite-map-hexapod.json")
      ->required();
  cmd->add_option("--threads", a->threads, "Worker threads (0: all cores; same map)")
      ->check(core::whole_number<long long>(0, core::kMaxThreads));
  cmd->callback([=] {
    const core::ThreadCap threads_cap(a->threads);
    const harness::IteMapFile map = experiments::compute_ite_map(a->options, stdout);
    harness::write_atomically(a->out, harness::ite_map_json(map).dump() + "\n");
    fmt::print("wrote {} of {} cells ({} evaluations, {:.1f} s) to {}\n", map.entries.size(),
               map.cells, map.params.evaluations, map.compute_time_s, a->out);
  });
}

}  // namespace tres::cli
