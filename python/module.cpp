// swarmsim._core: the C++ engine for Python (pybind11). The Python package (python/swarmsim)
// wraps it in the Gymnasium shape; everything here is a thin binding of experiments/ and VecEnv.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "engine/atomic_file.hpp"
#include "engine/config_io.hpp"
#include "engine/digest.hpp"
#include "engine/reward.hpp"
#include "experiments/experiment.hpp"
#include "experiments/policy_factory.hpp"
#include "experiments/resources.hpp"
#include "experiments/results.hpp"
#include "experiments/runner.hpp"
#include "policies/rl_actor.hpp"
#include "python/vec_env.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace swarmsim::python {
namespace {

// A YAML scalar for an override value given from Python.
std::string yaml_text(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  return py::str(v).cast<std::string>();  // numbers, and lists as Python prints them: valid flow YAML
}

experiments::Experiment load(const std::string& path, const py::dict& overrides) {
  std::vector<std::string> set;
  for (const auto& [k, v] : overrides) set.push_back(py::str(k).cast<std::string>() + "=" + yaml_text(v));
  return experiments::load_experiment(path, set);
}

// A numpy view of `data` shaped `shape`, kept alive by `owner` (the VecEnv's Python object).
template <class T>
py::array view(std::span<const T> data, std::vector<py::ssize_t> shape, py::handle owner) {
  return py::array_t<T>(shape, data.data(), owner);
}
template <class T>
py::array view(const std::vector<T>& data, std::vector<py::ssize_t> shape, py::handle owner) {
  return view(std::span<const T>(data), std::move(shape), owner);
}

// The observations as a dict of views (or of copies, with `copy`).
py::dict observations(const VecEnv& env, const ObservationViews& o, py::handle owner, bool copy) {
  const py::ssize_t E = env.num_envs(), N = env.num_agents();
  const auto& s = env.model().cfg.sensors;
  py::dict out;
  const auto take = [&](py::array a) { return copy ? py::array(a.attr("copy")()) : a; };
  const auto put = [&](const char* name, py::array a) { out[name] = take(a); };
  if (env.reads(Observation::kGray)) put("gray", view(o.gray, {E, N, s.gray.height, s.gray.width}, owner));
  if (env.reads(Observation::kDepth)) put("depth", view(o.depth, {E, N, s.depth.height, s.depth.width}, owner));
  if (env.reads(Observation::kDetections)) {
    put("detections", view(o.detections, {E, N, s.max_detections, engine::kBoxSize}, owner));
    put("detection_count", view(o.count, {E, N}, owner));
  }
  if (env.reads(Observation::kImu)) put("imu", view(o.imu, {E, N, engine::kImuSize}, owner));
  if (env.reads(Observation::kDirection)) put("direction", view(o.direction, {E, N, 3}, owner));
  if (env.reads(Observation::kFeatures)) put("features", view(o.features, {E, N, env.feature_size()}, owner));
  if (env.reads(Observation::kState)) {
    py::dict state;
    state["position"] = take(view(o.position, {E, N, 3}, owner));
    state["velocity"] = take(view(o.velocity, {E, N, 3}, owner));
    state["obstacle"] = take(view(o.obstacle, {E, N, 3}, owner));
    out["state"] = state;
  }
  return out;
}

py::array_t<double> actions_array(const VecEnv& env) {
  return py::array_t<double>({py::ssize_t(env.num_envs()), py::ssize_t(env.num_agents()), py::ssize_t(3)});
}

py::dict metrics_dict(const std::vector<experiments::EpisodeResult>& episodes) {
  return py::module_::import("json").attr("loads")(experiments::metrics_json(episodes).dump());
}

// config.yaml, metrics.json and digest.txt as `swarmsim run` writes them (episodes in seed order);
// config.yaml names the policy `label` (what `swarmsim collect` groups by).
py::dict write_results(experiments::Experiment e, const std::string& label,
                       std::vector<experiments::EpisodeResult> episodes, const std::string& out) {
  e.policy = label;
  std::sort(episodes.begin(), episodes.end(), [](const auto& a, const auto& b) { return a.seed < b.seed; });
  std::vector<std::string> digests;
  for (const auto& r : episodes) digests.push_back(r.digest);
  experiments::begin_result_folder(out, experiments::resolved_yaml(e));
  experiments::finish_result_folder(out, episodes, engine::combine_digests(digests));
  return metrics_dict(episodes);
}

}  // namespace
}  // namespace swarmsim::python

PYBIND11_MODULE(_core, m) {
  using namespace swarmsim;
  using python::VecEnv;
  m.doc() = "swarmsim's C++ engine (see the swarmsim package for the Gymnasium-style API)";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const engine::ConfigError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const engine::WriteError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });

  py::class_<experiments::Experiment>(m, "Experiment")
      .def(py::init(&python::load), "path"_a, "overrides"_a = py::dict(),
           "Loads and validates an experiment YAML as the CLI does; bad input raises ValueError.")
      .def_property_readonly("file", [](const experiments::Experiment& e) { return e.file; })
      .def_property_readonly("scene", [](const experiments::Experiment& e) { return e.scene.name; })
      .def_property_readonly("agents", [](const experiments::Experiment& e) { return e.scene.starts.size(); })
      .def_property_readonly("seed", [](const experiments::Experiment& e) { return e.seed; })
      .def_property_readonly("episodes", [](const experiments::Experiment& e) { return e.episodes; })
      .def_property_readonly("policy", [](const experiments::Experiment& e) { return e.policy; })
      .def_property_readonly("waypoints", [](const experiments::Experiment& e) { return e.scene.waypoints; })
      .def_property_readonly("v_max", [](const experiments::Experiment& e) { return e.engine.limits.v_max; })
      .def_property_readonly("a_max", [](const experiments::Experiment& e) { return e.engine.limits.a_max; })
      .def_property_readonly("dt", [](const experiments::Experiment& e) { return e.engine.sim.dt_control; })
      .def("yaml", &experiments::resolved_yaml, "The resolved config, as config.yaml holds it.");

  py::class_<policies::Policy, std::shared_ptr<policies::Policy>>(m, "Policy")
      .def_property_readonly("name", &policies::Policy::name)
      .def_property_readonly("reads_frames", &policies::Policy::reads_frames);
  m.def(
      "policy",
      [](const std::string& spec, const experiments::Experiment& e) {
        return std::shared_ptr<policies::Policy>(experiments::make_policy(e, spec));
      },
      "spec"_a, "experiment"_a, "A built-in policy: goal | flocking | expert | student:WEIGHTS.");

  py::class_<VecEnv>(m, "VecEnv")
      .def(py::init<const experiments::Experiment&, int, std::uint64_t, int, const std::vector<std::string>&,
                    const std::string&>(),
           "experiment"_a, "num_envs"_a, "seed"_a, "threads"_a, "observations"_a, "features"_a = "")
      .def_property_readonly("feature_layout", [](const VecEnv& env) { return engine::write_config(env.feature_layout()); })
      .def_property_readonly("num_envs", &VecEnv::num_envs)
      .def_property_readonly("num_agents", &VecEnv::num_agents)
      .def("reset", [](VecEnv& env, std::optional<std::uint64_t> seed) {
        py::gil_scoped_release free;
        env.reset(seed);
      }, "seed"_a = py::none())
      .def("step", [](VecEnv& env, py::array_t<double, py::array::c_style | py::array::forcecast> actions) {
        const std::span<const double> a(actions.data(), std::size_t(actions.size()));
        py::gil_scoped_release free;
        env.step(a);
      })
      .def("observations", [](py::object self) {
        const VecEnv& env = self.cast<const VecEnv&>();
        return python::observations(env, env.obs(), self, false);
      }, "Views of the current observations; the next reset() or step() overwrites them in place.")
      .def("final_observations", [](py::object self) {
        const VecEnv& env = self.cast<const VecEnv&>();
        return python::observations(env, env.final_obs(), self, true);
      }, "Copies of the terminal observations of the envs that ended on the last step.")
      .def("rewards", [](py::object self) {
        const VecEnv& env = self.cast<const VecEnv&>();
        const py::ssize_t E = env.num_envs(), N = env.num_agents();
        py::dict terms;
        for (int r = 0; r < engine::kRewardTerms; ++r)
          terms[engine::kRewardTermNames[r]] =
              py::array_t<double>({E, N}, env.reward_terms().data() + r * E * N, self).attr("copy")();
        return py::make_tuple(python::view(env.reward(), {E, N}, self).attr("copy")(), terms);
      })
      .def("flags", [](py::object self) {
        const VecEnv& env = self.cast<const VecEnv&>();
        const py::ssize_t E = env.num_envs(), N = env.num_agents();
        auto as_bool = [&](const std::vector<std::uint8_t>& v, std::vector<py::ssize_t> shape) {
          return python::view(v, shape, self).attr("astype")("bool");
        };
        return py::make_tuple(as_bool(env.terminated(), {E, N}), as_bool(env.truncated(), {E, N}),
                              as_bool(env.ended(), {E}));
      })
      .def_property_readonly("episode_seeds", [](const VecEnv& env) { return env.episode_seed(); })
      .def("scene", [](const VecEnv& env, int e) { return engine::write_config(env.scene(e)); }, "env"_a,
           "The scene env `e`'s current episode flies, as YAML (scene_<seed>.yaml when drawn per episode).")
      .def("waypoints", [](const VecEnv& env, int e) { return env.scene(e).waypoints; }, "env"_a)
      .def("act", [](VecEnv& env, policies::Policy& policy) {
        auto out = python::actions_array(env);
        const std::span<double> o(out.mutable_data(), std::size_t(out.size()));
        py::gil_scoped_release free;
        env.act(policy, o);
        return out;
      }, "policy"_a)
      .def("expert_actions", [](VecEnv& env) {
        auto out = python::actions_array(env);
        const std::span<double> o(out.mutable_data(), std::size_t(out.size()));
        py::gil_scoped_release free;
        env.expert_actions(o);
        return out;
      })
      .def("metrics", [](const VecEnv& env) { return python::metrics_dict(env.finished()); })
      .def("digests", [](const VecEnv& env) {
        py::dict out;
        for (const auto& r : env.finished()) out[py::int_(r.seed)] = r.digest;
        return out;
      })
      .def("write_results", [](const VecEnv& env, const experiments::Experiment& e, const std::string& label,
                               int episodes, const std::string& out) {
        std::vector<experiments::EpisodeResult> first;
        for (const auto& r : env.finished())
          if (r.seed < e.seed + std::uint64_t(episodes)) first.push_back(r);
        return python::write_results(e, label, first, out);
      }, "experiment"_a, "label"_a, "episodes"_a, "out"_a);

  m.def(
      "save_actor",
      [](const std::string& path, const experiments::Experiment& e, const std::string& layout,
         const std::string& algorithm, const std::string& activation, std::vector<int> sizes, double action_scale,
         float clip, std::vector<float> mean, std::vector<float> std, std::vector<float> params) {
        policies::Actor a;
        a.layout = engine::read_config<policies::FeatureLayout>(YAML::Load(layout), "features");
        a.frames = policies::frames_of(e.engine.sensors);
        a.algorithm = algorithm;
        if (activation != "tanh" && activation != "relu")
          throw engine::ConfigError("activation: '" + activation + "' is not one of tanh, relu");
        a.activation = activation == "tanh" ? policies::Activation::kTanh : policies::Activation::kRelu;
        a.sizes = std::move(sizes);
        a.action_scale = action_scale;
        a.clip = clip;
        a.mean = std::move(mean);
        a.std = std::move(std);
        a.params = std::move(params);
        policies::save_actor(path, a);
      },
      "path"_a, "experiment"_a, "layout"_a, "algorithm"_a, "activation"_a, "sizes"_a, "action_scale"_a, "clip"_a,
      "mean"_a, "std"_a, "params"_a,
      "Writes an RL actor file (policies/rl_actor.hpp) for `swarmsim eval --policy rl:FILE`, recording the "
      "experiment's sensors; params per layer: W (out x in, row-major), then b.");
  m.def(
      "load_actor",
      [](const std::string& path) {
        const policies::Actor a = policies::load_actor(path);
        py::dict out;
        out["layout"] = engine::write_config(a.layout);
        out["algorithm"] = a.algorithm;
        out["activation"] = a.activation == policies::Activation::kTanh ? "tanh" : "relu";
        out["sizes"] = a.sizes;
        out["action_scale"] = a.action_scale;
        out["clip"] = a.clip;
        out["mean"] = py::array_t<float>(py::ssize_t(a.mean.size()), a.mean.data());
        out["std"] = py::array_t<float>(py::ssize_t(a.std.size()), a.std.data());
        out["params"] = py::array_t<float>(py::ssize_t(a.params.size()), a.params.data());
        return out;
      },
      "path"_a, "An RL actor file's contents; refuses bad files with ValueError, as the CLI does.");
  m.def("combine_digests", &engine::combine_digests, "digests"_a,
        "Folds episode digests (in seed order) into one, as `swarmsim digest` prints it.");
  m.def(
      "evaluate_native",
      [](experiments::Experiment e, policies::Policy& policy, const std::string& label, int episodes,
         const std::string& out, bool yes) {
        if (episodes < 1) throw engine::ConfigError("episodes: must be >= 1");
        e.episodes = episodes;
        experiments::check_resources(experiments::estimate_run(e), yes);
        experiments::RunOptions opt;
        opt.progress = false;
        std::vector<experiments::EpisodeResult> results;
        {
          py::gil_scoped_release free;
          policy.check(e.engine);
          results = experiments::run_episodes(e, policy, opt).episodes;
        }
        return python::write_results(e, label, results, out);
      },
      "experiment"_a, "policy"_a, "label"_a, "episodes"_a, "out"_a, "yes"_a = false);
}
