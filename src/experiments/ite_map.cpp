#include "experiments/ite_map.hpp"

#include <algorithm>
#include <chrono>

#include <fmt/format.h>
#include <tbb/global_control.h>

#include "core/clock.hpp"
#include "core/error.hpp"
#include "harness/progress.hpp"
#include "harness/version.hpp"
#include "platforms/platforms.hpp"

namespace tres::experiments {

harness::IteMapFile compute_ite_map(const IteMapOptions& o, std::FILE* out) {
  const platforms::Choice choice = platforms::choose(o.platform);
  const platform::Platform& platform = *choice;
  const std::optional<std::size_t> feet = platform.contact_feet();
  if (!feet)
    throw core::InputError(fmt::format(
        "the {} platform's behaviour descriptor ({}) is not a foot-contact matrix: IT&E's duty "
        "factors need one",
        platform.name(), platform.descriptor_text()));
  harness::IteMapFile m;
  m.platform = platform.name();
  m.self_model = platform.self_model_settings();
  m.params.evaluations = o.evaluations;
  m.params.batch = o.batch;
  m.params.initial = o.initial ? o.initial : std::max(o.batch, o.evaluations / 10);
  m.params.initial = std::min(m.params.initial, o.evaluations);
  m.params.levels = platform.levels();
  m.seed = o.seed;
  m.cells = 1;
  for (std::size_t f = 0; f < *feet; ++f) m.cells *= m.params.bins;
  ite::validate(m.params);
  m.threads = tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);

  const auto self_model = platform.self_model(m.self_model);
  if (out) {
    fmt::print(out,
               "tres ite-map: {} platform, {} self-model evaluations ({} random first, batches "
               "of {}), {} cells ({} bins x {} feet), seed {}, {} threads\n",
               m.platform, m.params.evaluations, m.params.initial, m.params.batch, m.cells,
               m.params.bins, *feet, m.seed, m.threads);
    std::fflush(out);
  }
  const auto start = std::chrono::steady_clock::now();
  auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  std::size_t next_line = 0;
  auto progress = [&](const optimizer::MapProgress& p) {
    if (!out || (p.evaluations < next_line && p.evaluations < p.planned)) return;
    next_line = p.evaluations + std::max<std::size_t>(1, p.planned / 20);
    const double elapsed = seconds();
    const double eta = elapsed / p.evaluations * (p.planned - p.evaluations);
    fmt::print(out,
               "  {:>9}/{} evaluations  {:>5}/{} cells filled  best {:+.3f} m  {:.0f} eval/s  "
               "ETA {}\n",
               p.evaluations, p.planned, p.filled, p.cells, p.best_fitness,
               elapsed > 0 ? p.evaluations / elapsed : 0.0, harness::clock_text(eta));
    std::fflush(out);
  };
  m.entries = ite::make_map(m.params, *self_model, *feet, o.seed, progress);
  m.compute_time_s = seconds();
  m.tres_version = harness::kVersion;
  m.finished = core::utc_timestamp();
  return m;
}

}  // namespace tres::experiments
