// The Python module's C++ part, tres._tres: runs of `tres adapt` (harness::run_adapt, the same
// run directory, resumable), a robot written in Python behind the adaptation::Robot interface,
// and a platform's self-model, simulated robot, reference gait and damage cases for one trial.
// The GIL is released while C++ computes; tres/__init__.py adds Ctrl-C and the Python API.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <atomic>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "adaptation/robot.hpp"
#include "core/error.hpp"
#include "core/json_input.hpp"
#include "harness/adapt.hpp"
#include "harness/adapt_algorithms.hpp"
#include "harness/algorithms/t_resilience.hpp"
#include "platform/platform.hpp"
#include "platforms/platforms.hpp"
#include "platforms/shared_files.hpp"

namespace py = pybind11;

namespace tres::python {
namespace {

// JSON to plain Python values (dicts, lists, numbers, strings, None), through the json module.
py::object to_python(const nlohmann::json& value) {
  return py::module_::import("json").attr("loads")(value.dump());
}

// Set from Python (Ctrl-C): the run stops before its next robot trial, resumable.
class StopFlag {
 public:
  void set() { stopped_ = true; }
  bool is_set() const { return stopped_; }

 private:
  std::atomic<bool> stopped_{false};
};

// A robot written in Python: any object with a method `trial(controller)` (it may also take
// `trial_id=`, the trial's number: 1, 2, ... the same again on a resume) returning
// (displacement or None when the measurement was lost, duration [s][, why it was lost]).
class PythonRobot final : public adaptation::Robot {
 public:
  explicit PythonRobot(py::object robot) : robot_(std::move(robot)) {
    const py::object parameters =
        py::module_::import("inspect").attr("signature")(robot_.attr("trial")).attr("parameters");
    takes_trial_id_ = parameters.contains("trial_id");
  }
  ~PythonRobot() override {
    py::gil_scoped_acquire gil;
    robot_ = py::object();
  }

  adaptation::Measurement trial(std::span<const double> parameters,
                                std::uint64_t trial_id) override {
    py::gil_scoped_acquire gil;
    try {
      const std::vector<double> controller(parameters.begin(), parameters.end());
      const py::object answer =
          takes_trial_id_ ? robot_.attr("trial")(controller, py::arg("trial_id") = trial_id)
                          : robot_.attr("trial")(controller);
      return measurement(answer);
    } catch (py::error_already_set& e) {
      throw std::runtime_error(fmt::format("your robot's trial {} raised {}", trial_id, e.what()));
    }
  }

 private:
  static adaptation::Measurement measurement(const py::object& answer) {
    const auto fields = answer.cast<py::tuple>();
    if (fields.size() < 2 || fields.size() > 4)
      throw std::runtime_error(fmt::format(
          "your robot's trial returned {} values; it returns (displacement or None, duration), "
          "(None, duration, why the measurement was lost) or (displacement or None, duration, "
          "why or '', (forward, left, up): the body's mean attitude)",
          fields.size()));
    adaptation::Measurement m;
    if (!fields[0].is_none()) m.performance = fields[0].cast<double>();
    m.duration = fields[1].cast<double>();
    if (fields.size() >= 3) m.lost_reason = fields[2].cast<std::string>();
    if (fields.size() == 4 && !fields[3].is_none()) {
      const auto up = fields[3].cast<std::array<double, 3>>();
      m.attitude = adaptation::Attitude{up[0], up[1], up[2]};
    }
    if (!m.performance && m.lost_reason.empty()) m.lost_reason = "lost (your robot said None)";
    return m;
  }

  py::object robot_;
  bool takes_trial_id_ = false;
};

// The robot the journal runs new trials on, watched: the stop flag before each trial, the
// progress callback after it.
class WatchedRobot final : public adaptation::Robot {
 public:
  WatchedRobot(adaptation::Robot& inner, const StopFlag& stop, py::object progress)
      : inner_(&inner), stop_(&stop), progress_(std::move(progress)) {}
  ~WatchedRobot() override {
    py::gil_scoped_acquire gil;
    progress_ = py::object();
  }
  adaptation::Measurement trial(std::span<const double> parameters,
                                std::uint64_t trial_id) override {
    if (stop_->is_set()) throw std::runtime_error("stopped (Ctrl-C)");
    const adaptation::Measurement m = inner_->trial(parameters, trial_id);
    if (!progress_.is_none()) {
      py::gil_scoped_acquire gil;
      py::dict event;
      event["trial"] = trial_id;
      event["controller"] = std::vector<double>(parameters.begin(), parameters.end());
      event["displacement"] = m.performance ? py::cast(*m.performance) : py::none();
      event["lost_reason"] = m.lost_reason;
      event["duration"] = m.duration;
      try {
        progress_(event);
      } catch (py::error_already_set& e) {
        throw std::runtime_error(fmt::format("your progress callback raised {}", e.what()));
      }
    }
    return m;
  }

 private:
  adaptation::Robot* inner_;
  const StopFlag* stop_;
  py::object progress_;
};

template <class T>
std::optional<T> optional_field(const py::dict& options, const char* key) {
  if (!options.contains(key) || options[key].is_none()) return std::nullopt;
  return options[key].cast<T>();
}

// AdaptOptions from the keyword arguments of tres.adapt; `algorithm_options` maps flags
// ("--preset") to a whole number or a text, as the command line takes them.
harness::AdaptOptions adapt_options(const py::dict& o, const py::dict& algorithm_options) {
  harness::AdaptOptions options;
  options.platform = optional_field<std::string>(o, "platform");
  options.algorithm = optional_field<std::string>(o, "algorithm");
  options.budget = optional_field<std::string>(o, "budget");
  options.damage = optional_field<std::string>(o, "damage");
  options.seed = optional_field<std::uint64_t>(o, "seed");
  options.reset_time = optional_field<double>(o, "reset_time");
  options.out = optional_field<std::string>(o, "out");
  options.resume = optional_field<std::string>(o, "resume");
  options.robot = optional_field<std::string>(o, "remote_robot");
  options.robot_token = optional_field<std::string>(o, "robot_token");
  options.robot_timeout = optional_field<double>(o, "robot_timeout");
  options.threads = optional_field<long long>(o, "threads").value_or(0);
  options.render = optional_field<bool>(o, "render").value_or(false);
  for (const harness::AlgorithmFlag& f : harness::algorithm_flags()) {
    if (!algorithm_options.contains(f.option.flag)) continue;
    const py::object value = algorithm_options[f.option.flag];
    if (f.option.text)
      options.set(f.option.flag, py::str(value).cast<std::string>());
    else
      options.set(f.option.flag, value.cast<long long>());
  }
  return options;
}

py::object adapt(const py::dict& options, const py::dict& algorithm_options, py::object robot,
                 const std::string& robot_name, py::object progress, const StopFlag& stop,
                 bool quiet) {
  harness::AdaptOptions o = adapt_options(options, algorithm_options);
  if (!robot.is_none())
    o.own_robot = harness::OwnRobot{std::make_shared<PythonRobot>(robot), robot_name};
  harness::AdaptHooks hooks;
  hooks.progress = quiet ? nullptr : stdout;
  hooks.decorate_robot = [&](adaptation::Robot& inner) -> std::unique_ptr<adaptation::Robot> {
    py::gil_scoped_acquire gil;
    return std::make_unique<WatchedRobot>(inner, stop, progress);
  };
  harness::AdaptOutcome outcome;
  {
    py::gil_scoped_release released;
    outcome = harness::run_adapt(o, hooks);
    o.own_robot.reset();  // the Python robot is released with the GIL held (its destructor)
  }
  py::dict answer = to_python(outcome.result);
  answer["directory"] = outcome.directory.string();
  answer["replayed"] = outcome.replayed;
  answer["recorded"] = outcome.recorded;
  return answer;
}

// (forward, left, up), or None: the form a robot of your own returns it in.
py::object attitude_tuple(const std::optional<adaptation::Attitude>& a) {
  return a ? py::object(py::make_tuple(a->forward, a->left, a->up)) : py::none();
}

// A platform as Python sees it: its controller, damage, self-model and simulated robot.
class Platform {
 public:
  explicit Platform(const std::string& name_or_path) : choice_(platforms::choose(name_or_path)) {}

  std::string name() const { return choice_->name(); }
  std::string description() const { return choice_->description(); }
  std::size_t parameter_count() const { return choice_->parameter_count(); }
  int levels() const { return choice_->levels(); }
  double trial_duration() const { return choice_->trial_duration(); }
  std::vector<double> reference_controller() const { return choice_->reference_controller(); }

  py::list damage_cases() const {
    py::list cases;
    for (const platform::NamedCase& c : choice_->named_cases()) {
      py::dict item;
      item["name"] = c.name;
      item["title"] = c.title;
      item["damage"] = c.damage.text;
      cases.append(item);
    }
    return cases;
  }
  std::string damage(const std::string& text) const { return choice_->parse_damage(text).text; }
  // The damage items the self-model update's candidates add, one at a time ("lose:2", ...).
  std::vector<std::string> candidate_damage_items() const {
    return choice_->candidate_damage_items();
  }
  // The self-model update's candidates beyond a model of `items` (harness::candidate_damages).
  std::vector<std::vector<std::string>> candidate_damages(
      const std::vector<std::string>& items) const {
    return harness::candidate_damages(*choice_, items);
  }

  // The self-model's prediction, with `damage` put in (as the self-model update's candidates
  // are; "none": the algorithms' undamaged self-model): F_self, the behaviour descriptor
  // (numpy), whether the robot's sensors would keep tracking, the mean attitude (or None).
  // None when the simulation diverged.
  py::object self_model_trial(const std::vector<double>& controller,
                              const std::string& damage) const {
    choice_->check_controller(controller);
    std::optional<platform::Damage> put_in;  // none: exactly the algorithms' self-model
    if (damage != "none") put_in = choice_->parse_damage(damage);
    std::optional<adaptation::Prediction> prediction;
    {
      py::gil_scoped_release released;
      prediction = choice_->self_model(choice_->self_model_settings(), put_in)->predict(controller);
    }
    if (!prediction) return py::none();
    py::dict answer;
    answer["displacement"] = prediction->performance;
    answer["descriptor"] = descriptor_array(prediction->descriptor);
    answer["tracked"] = prediction->tracked;
    answer["attitude"] = attitude_tuple(prediction->attitude);
    return answer;
  }

  // A numpy array: a contact matrix as feet x control steps, any other descriptor flat.
  py::array_t<double> descriptor_array(const std::vector<double>& descriptor) const {
    py::array_t<double> array(static_cast<py::ssize_t>(descriptor.size()), descriptor.data());
    const std::optional<std::size_t> feet = choice_->contact_feet();
    if (!feet || *feet == 0 || descriptor.size() % *feet != 0) return array;
    return array.reshape(
        {static_cast<py::ssize_t>(*feet), static_cast<py::ssize_t>(descriptor.size() / *feet)});
  }

  platform::RobotSpec spec(const std::string& damage, std::uint64_t seed) const {
    return {choice_->parse_damage(damage), harness::sensor_seed_for(seed),
            choice_->robot_settings()};
  }
  const platform::Platform& get() const { return *choice_; }

 private:
  platforms::Choice choice_;
};

// The platform's simulated robot as `tres adapt` builds it for (damage, seed): the same
// readings trial id by trial id.
class SimulatedRobot {
 public:
  SimulatedRobot(const Platform& platform, const std::string& damage, std::uint64_t seed)
      : platform_(&platform.get()),
        spec_(platform.spec(damage, seed)),
        robot_(platform_->simulated_robot(spec_)) {}

  py::tuple trial(const std::vector<double>& controller, std::uint64_t trial_id) {
    platform_->check_controller(controller);
    adaptation::Measurement m;
    {
      py::gil_scoped_release released;
      m = robot_.robot->trial(controller, trial_id);
    }
    return py::make_tuple(m.performance ? py::cast(*m.performance) : py::none(), m.duration,
                          m.lost_reason, attitude_tuple(m.attitude));
  }
  // Ground truth of the same trial on a fresh robot (what motion capture saw).
  py::object true_displacement(const std::vector<double>& controller, std::uint64_t trial_id) {
    platform_->check_controller(controller);
    platform::TrueTrial truth;
    {
      py::gil_scoped_release released;
      truth = platform_->true_trial(spec_, controller, trial_id);
    }
    return truth.displacement ? py::cast(*truth.displacement) : py::none();
  }
  std::string damage() const { return spec_.damage.text; }

 private:
  const platform::Platform* platform_;
  platform::RobotSpec spec_;
  platform::SimulatedRobot robot_;
};

// The self-model update's evidence (through the harness's settings), for scripts that
// calibrate it: `settings` is the JSON text of a config.json's "variant.self_model_update".
double evidence_log_likelihood(const py::object& prediction, std::optional<double> measured,
                               std::optional<std::array<double, 3>> attitude,
                               const std::string& settings) {
  std::optional<adaptation::Prediction> predicted;
  if (!prediction.is_none()) {
    const py::dict d = prediction.cast<py::dict>();
    predicted = adaptation::Prediction{.performance = d["displacement"].cast<double>(),
                                       .tracked = d["tracked"].cast<bool>()};
    if (!d["attitude"].is_none()) {
      const auto a = d["attitude"].cast<std::array<double, 3>>();
      predicted->attitude = adaptation::Attitude{a[0], a[1], a[2]};
    }
  }
  resilience::Observation observed{.measured = measured};
  if (attitude)
    observed.attitude = adaptation::Attitude{(*attitude)[0], (*attitude)[1], (*attitude)[2]};
  return resilience::trial_log_likelihood(
      predicted, observed, harness::read_self_model_update(core::parse_json(settings, "settings")));
}

// The candidate (index among the candidates) the update moves to, from the summed
// log-likelihoods of [the model in use, the candidates...], or None.
std::optional<std::size_t> evidence_move(const std::vector<double>& log_likelihoods,
                                         const std::string& settings) {
  const resilience::InferenceParams p =
      harness::read_self_model_update(core::parse_json(settings, "settings"));
  return resilience::candidate_to_move_to(resilience::posterior(log_likelihoods, p), p);
}

}  // namespace
}  // namespace tres::python

PYBIND11_MODULE(_tres, m) {
  using namespace tres::python;
  m.doc() = "tres's C++ core: use the package tres";
  py::register_exception<tres::core::InputError>(m, "InputError", PyExc_ValueError);
  // pybind11 imports numpy's C API lazily, inside a function-local static whose import lets
  // go of the GIL: the first descriptors made from two threads at once deadlocked there. Made
  // here, once, while the module is imported.
  py::array_t<double> numpy_api_loaded(0);

  py::class_<StopFlag>(m, "StopFlag")
      .def(py::init<>())
      .def("set", &StopFlag::set)
      .def("is_set", &StopFlag::is_set);
  m.def("adapt", &adapt, py::arg("options"), py::arg("algorithm_options"), py::arg("robot"),
        py::arg("robot_name"), py::arg("progress"), py::arg("stop"), py::arg("quiet"));
  m.def("algorithm_names", &tres::harness::algorithm_names);
  m.def("platform_names", &tres::platforms::names);
  m.def("algorithm_flags", [] {
    py::dict flags;  // "--preset" -> True for a text, False for a whole number
    for (const tres::harness::AlgorithmFlag& f : tres::harness::algorithm_flags())
      flags[f.option.flag] = f.option.text;
    return flags;
  });
  m.def("shared_directory", [] { return tres::platforms::shared_directory().string(); });
  m.def("evidence_log_likelihood", &evidence_log_likelihood, py::arg("prediction"),
        py::arg("measured"), py::arg("attitude"), py::arg("settings"));
  m.def("evidence_move", &evidence_move, py::arg("log_likelihoods"), py::arg("settings"));

  py::class_<Platform>(m, "Platform")
      .def(py::init<const std::string&>(), py::arg("name"))
      .def_property_readonly("name", &Platform::name)
      .def_property_readonly("description", &Platform::description)
      .def_property_readonly("parameter_count", &Platform::parameter_count)
      .def_property_readonly("levels", &Platform::levels)
      .def_property_readonly("trial_duration", &Platform::trial_duration)
      .def("reference_controller", &Platform::reference_controller)
      .def("damage_cases", &Platform::damage_cases)
      .def("damage", &Platform::damage, py::arg("text"))
      .def("candidate_damage_items", &Platform::candidate_damage_items)
      .def("candidate_damages", &Platform::candidate_damages, py::arg("items"))
      .def("self_model_trial", &Platform::self_model_trial, py::arg("controller"),
           py::arg("damage") = "none")
      .def(
          "simulated_robot",
          [](const Platform& p, const std::string& damage, std::uint64_t seed) {
            return std::make_unique<SimulatedRobot>(p, damage, seed);
          },
          py::arg("damage") = "none", py::arg("seed") = 1, py::keep_alive<0, 1>());

  py::class_<SimulatedRobot>(m, "SimulatedRobot")
      .def("trial", &SimulatedRobot::trial, py::arg("controller"), py::arg("trial_id"))
      .def("true_displacement", &SimulatedRobot::true_displacement, py::arg("controller"),
           py::arg("trial_id"))
      .def_property_readonly("damage", &SimulatedRobot::damage);
}
