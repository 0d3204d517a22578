// SPDX-License-Identifier: BSD-3-Clause
#include "config.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <map>

#include "kfb/errors.hpp"
#include "kfb/io/read-file.hpp"

namespace kfb::cli {
namespace {

using nlohmann::json;

std::string typeName(const json& value) {
  if (value.is_boolean()) return "a boolean";
  if (value.is_number()) return "a number";
  if (value.is_string()) return "a string";
  if (value.is_array()) return "an array";
  if (value.is_object()) return "an object";
  return "null";
}

[[noreturn]] void wrongType(const std::string& key, const json& value, const std::string& want) {
  throw InvalidArgument("config key '" + key + "' must be " + want + ", got " + typeName(value));
}

double readNumber(const json& value, const std::string& key) {
  if (!value.is_number() || value.is_boolean()) wrongType(key, value, "a number");
  return value.get<double>();
}

int readInteger(const json& value, const std::string& key) {
  if (!value.is_number() || value.is_boolean()) wrongType(key, value, "an integer");
  const double v = value.get<double>();
  if (std::floor(v) != v) wrongType(key, value, "an integer");
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    throw InvalidArgument("config key '" + key + "' = " + value.dump() +
                          " is out of range: expected an integer that fits in 32 bits");
  return static_cast<int>(v);
}

// A table of setters per object: unknown keys are detected by lookup, so a misspelt key never
// goes unnoticed.
using Setter = std::function<void(const json&, const std::string&)>;

void readObject(const json& object,
                const std::string& path,
                const std::map<std::string, Setter>& setters) {
  const std::string where = path.empty() ? "the top level" : "'" + path + "'";
  if (!object.is_object())
    throw InvalidArgument("config " + (path.empty() ? std::string("document") : where) +
                          " must be an object, got " + typeName(object));
  for (const auto& [key, value] : object.items()) {
    const std::string full = path.empty() ? key : path + "." + key;
    const auto it = setters.find(key);
    if (it == setters.end()) {
      std::string known;
      for (const auto& entry : setters) known += (known.empty() ? "" : ", ") + entry.first;
      throw InvalidArgument("unknown config key '" + full + "' (known keys at " + where + ": " +
                            known + ")");
    }
    it->second(value, full);
  }
}

Setter number(double& target) {
  return [&target](const json& v, const std::string& key) { target = readNumber(v, key); };
}
Setter stringValue(std::string& target) {
  return [&target](const json& v, const std::string& key) {
    if (!v.is_string()) wrongType(key, v, "a string");
    target = v.get<std::string>();
  };
}
Setter gammaSelection(GammaSelection& target) {
  return [&target](const json& v, const std::string& key) {
    if (!v.is_string()) wrongType(key, v, "a string");
    try {
      target = gammaSelectionFromString(v.get<std::string>());
    } catch (const InvalidArgument& e) {
      throw InvalidArgument("config key '" + key + "': " + e.what());  // e lists the names
    }
  };
}
Setter integer(int& target) {
  return [&target](const json& v, const std::string& key) { target = readInteger(v, key); };
}
template <typename Vector2>
Setter point(Vector2& target) {
  return [&target](const json& v, const std::string& key) {
    if (!v.is_array() || v.size() != 2) wrongType(key, v, "an array of 2 numbers");
    // Both read before assigning: a throw inside Eigen's comma initializer would leave it
    // half-filled (and assert in its destructor).
    const double first = readNumber(v[0], key + "[0]"), second = readNumber(v[1], key + "[1]");
    target << first, second;
  };
}
Setter range(GridRange& target) {
  return [&target](const json& v, const std::string& key) {
    if (!v.is_array() || v.size() != 3) wrongType(key, v, "an array [first, last, step]");
    target = {readNumber(v[0], key + "[0]"), readNumber(v[1], key + "[1]"),
              readNumber(v[2], key + "[2]")};
    (void)target.values(key.c_str());  // validates
  };
}
Setter interval(std::array<double, 2>& target) {
  return [&target](const json& v, const std::string& key) {
    if (!v.is_array() || v.size() != 2) wrongType(key, v, "an array [min, max]");
    target = {readNumber(v[0], key + "[0]"), readNumber(v[1], key + "[1]")};
    if (!(target[0] <= target[1]))
      throw InvalidArgument("config key '" + key + "' = " + v.dump() + " must have min <= max");
  };
}
// An array of numbers; `may_be_empty` where an empty array means "none" (a default `kfb config`
// prints, so it must read back).
Setter numbers(std::vector<double>& target, bool may_be_empty = false) {
  return [&target, may_be_empty](const json& v, const std::string& key) {
    if (!v.is_array() || (v.empty() && !may_be_empty))
      wrongType(key, v, may_be_empty ? "an array of numbers" : "a non-empty array of numbers");
    target.clear();
    for (std::size_t i = 0; i < v.size(); ++i)
      target.push_back(readNumber(v[i], key + "[" + std::to_string(i) + "]"));
  };
}
Setter count(int& target, int min, int max) {
  return [&target, min, max](const json& v, const std::string& key) {
    target = readInteger(v, key);
    if (target < min || target > max)
      throw InvalidArgument("config key '" + key + "' = " + v.dump() +
                            " is out of range: expected an integer in [" + std::to_string(min) +
                            ", " + std::to_string(max) + "]");
  };
}
Setter count(long& target, long min, long max) {
  return [&target, min, max](const json& v, const std::string& key) {
    int value = 0;
    count(value, static_cast<int>(min), static_cast<int>(max))(v, key);
    target = value;
  };
}
// null unsets an optional key (what toJson() prints for one that is not set).
Setter optionalCount(std::optional<int>& target, int min, int max) {
  return [&target, min, max](const json& v, const std::string& key) {
    if (v.is_null()) return target.reset();
    int value = 0;
    count(value, min, max)(v, key);
    target = value;
  };
}
Setter optionalFraction(std::optional<double>& target) {
  return [&target](const json& v, const std::string& key) {
    if (v.is_null()) return target.reset();
    const double value = readNumber(v, key);
    if (!(value > 0 && value < 1))
      throw InvalidArgument("config key '" + key + "' = " + v.dump() +
                            " is out of range: expected a number in (0, 1)");
    target = value;
  };
}
Setter boolean(bool& target) {
  return [&target](const json& v, const std::string& key) {
    if (!v.is_boolean()) wrongType(key, v, "true or false");
    target = v.get<bool>();
  };
}
Setter positive(double& target) {
  return [&target](const json& v, const std::string& key) {
    target = readNumber(v, key);
    if (!(target > 0))
      throw InvalidArgument("config key '" + key + "' = " + v.dump() +
                            " is out of range: expected a number > 0");
  };
}

Setter object(const std::map<std::string, Setter>& setters) {
  return [setters](const json& v, const std::string& key) { readObject(v, key, setters); };
}

Setter startBox(StartBox& box) {
  return object({{"dx", interval(box.dx)},
                 {"dy", interval(box.dy)},
                 {"vx", interval(box.vx)},
                 {"vy", interval(box.vy)}});
}

Setter nonNegative(double& target) {
  return [&target](const json& v, const std::string& key) {
    target = readNumber(v, key);
    if (!(target >= 0))
      throw InvalidArgument("config key '" + key + "' = " + v.dump() +
                            " is out of range: expected a number >= 0");
  };
}

Setter startList(std::vector<std::array<double, 4>>& target) {
  return [&target](const json& v, const std::string& key) {
    if (!v.is_array()) wrongType(key, v, "an array of [dx, dy, vx, vy] arrays");
    std::vector<std::array<double, 4>> starts;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::string at = key + "[" + std::to_string(i) + "]";
      if (!v[i].is_array() || v[i].size() != 4) wrongType(at, v[i], "an array [dx, dy, vx, vy]");
      std::array<double, 4> s{};
      for (std::size_t j = 0; j < 4; ++j)
        s[j] = readNumber(v[i][j], at + "[" + std::to_string(j) + "]");
      starts.push_back(s);
    }
    target = std::move(starts);
  };
}

Setter pulseList(std::vector<PulseConfig>& target) {
  return [&target](const json& v, const std::string& key) {
    if (!v.is_array()) wrongType(key, v, "an array of {start, duration, force} objects");
    std::vector<PulseConfig> pulses(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      PulseConfig& p = pulses[i];
      const std::string at = key + "[" + std::to_string(i) + "]";
      readObject(v[i], at,
                 {{"start", nonNegative(p.start)},
                  {"duration", positive(p.duration)},
                  {"force", [&p](const json& f, const std::string& k) {
                     if (!f.is_array() || f.size() != 2) wrongType(k, f, "an array [fx, fy]");
                     p.force = {readNumber(f[0], k + "[0]"), readNumber(f[1], k + "[1]")};
                   }}});
    }
    target = std::move(pulses);
  };
}

Setter seed(std::uint64_t& target) {
  return [&target](const json& v, const std::string& key) {
    const int value = readInteger(v, key);
    if (value < 0)
      throw InvalidArgument("config key '" + key + "' = " + v.dump() +
                            " is out of range: expected an integer >= 0");
    target = static_cast<std::uint64_t>(value);
  };
}

}  // namespace

Config parseConfig(const std::string& text, const std::string& source) {
  json document;
  try {
    document = json::parse(text);
  } catch (const json::exception& e) {  // syntax errors, and numbers that overflow a double
    throw InvalidArgument("config " + source + " is not valid JSON: " + e.what());
  }
  Config config;
  auto& g = config.gst;
  auto& r = config.robustness;
  auto& c = config.coverage;
  auto& a = config.pipeline.aggregation;
  readObject(
      document, "",
      {{"model", object({{"matrix_market", stringValue(config.model.matrix_market)}})},
       {"mesh", object({{"Lx", number(g.mesh.Lx)},
                        {"Ly", number(g.mesh.Ly)},
                        {"nx", integer(g.mesh.nx)},
                        {"ny", integer(g.mesh.ny)},
                        {"thickness", number(g.mesh.thickness)}})},
       {"material", object({{"young", number(g.material.young)},
                            {"poisson", number(g.material.poisson)},
                            {"density", number(g.material.density)}})},
       {"gripper", object({{"mass", number(g.gripper.mass)}})},
       {"damping", object({{"alpha", number(g.damping.alpha)}, {"beta", number(g.damping.beta)}})},
       {"cost", object({{"q_pos", number(g.cost.q_pos)},
                        {"q_vel", number(g.cost.q_vel)},
                        {"r_u", number(g.cost.r_u)}})},
       {"obstacle", object({{"center", point(g.obstacle.center)},
                            {"radius", number(g.obstacle.radius)},
                            {"beta", number(g.obstacle.beta)}})},
       {"horizon", number(g.horizon)},
       {"pipeline",
        object(
            {{"grid", object({{"dx", range(config.pipeline.grid_dx)},
                              {"dy", range(config.pipeline.grid_dy)}})},
             {"moving", object({{"starts", count(config.pipeline.moving_starts, 0, 1000000)},
                                {"skip", seed(config.pipeline.moving_skip)},
                                {"box", startBox(config.pipeline.moving_box)}})},
             {"aggregation",
              object(
                  {{"rounds", count(a.rounds, 0, 1000)},
                   {"pool", object({{"starts", count(config.pipeline.aggregation_pool, 0, 1000000)},
                                    {"skip", seed(config.pipeline.aggregation_skip)},
                                    {"box", startBox(config.pipeline.aggregation_box)}})},
                   {"validation",
                    object({{"starts", count(config.pipeline.aggregation_validation, 0, 1000000)},
                            {"skip", seed(config.pipeline.aggregation_validation_skip)}})},
                   {"candidate_step", positive(a.candidate_step)},
                   {"candidate_until", nonNegative(a.candidate_until)},
                   {"relative_power", nonNegative(a.relative_power)},
                   {"near_obstacle_level", nonNegative(a.near_obstacle_level)},
                   {"approach_time", nonNegative(a.approach_time)},
                   {"max_constraint", number(a.max_constraint)},
                   {"states_per_loop", count(a.states_per_loop, 1L, 1000000L)},
                   {"pick_spacing", nonNegative(a.pick_spacing)},
                   {"max_solves_per_round", count(a.max_solves_per_round, 1L, 1000000L)},
                   {"reselect_gamma", boolean(a.reselect_gamma)},
                   {"gamma_selection", gammaSelection(a.gamma_selection)},
                   {"regularization_grid", numbers(a.regularization_grid, true)},
                   {"noise_reference_grid", numbers(a.noise_reference_grid, true)},
                   {"initial_data_noise", positive(a.initial_data_noise)},
                   {"refit_with_validation", boolean(a.refit_with_validation)},
                   {"keep_best_fit", boolean(a.keep_best_fit)}})},
             {"sample_step", positive(config.pipeline.sample_step)},
             {"sample_until", positive(config.pipeline.sample_until)},
             {"open_loop_tol", positive(config.pipeline.open_loop_tol)},
             {"open_loop_max_nodes", count(config.pipeline.open_loop_max_nodes, 3, 10000000)},
             {"lqr", object({{"trajectories", count(config.pipeline.lqr_trajectories, 1, 1000000)},
                             {"seed", seed(config.pipeline.lqr_seed)},
                             {"dx", interval(config.pipeline.lqr_dx)},
                             {"dy", interval(config.pipeline.lqr_dy)},
                             {"vx", interval(config.pipeline.lqr_vx)},
                             {"vy", interval(config.pipeline.lqr_vy)}})},
             {"vkoga",
              object({{"linear_centers", count(config.pipeline.linear_centers, 1, 100000000)},
                      {"centers", count(config.pipeline.centers, 1, 100000000)},
                      {"gamma_grid", numbers(config.pipeline.gamma_grid)},
                      {"folds", count(config.pipeline.folds, 2, 1000)},
                      {"select_on", stringValue(config.pipeline.select_on)},
                      {"velocity_scale", positive(config.pipeline.velocity_scale)},
                      {"regularization", nonNegative(config.pipeline.regularization)},
                      {"noise_reference", nonNegative(config.pipeline.noise_reference)}})},
             {"threads", count(config.pipeline.threads, 0, 1024)}})},
       {"robustness", object({{"starts", startList(r.starts)},
                              {"grid", object({{"dx", range(r.dx)},
                                               {"dy", range(r.dy)},
                                               {"vx", range(r.vx)},
                                               {"vy", range(r.vy)}})},
                              {"pulses", pulseList(r.pulses)},
                              {"mismatch", nonNegative(r.mismatch)},
                              {"noise", object({{"sigma", nonNegative(r.noise_sigma)},
                                                {"hold", positive(r.noise_hold)},
                                                {"seed", seed(r.noise_seed)}})},
                              {"success_factor", positive(r.success_factor)},
                              {"penetration_tolerance", nonNegative(r.penetration_tolerance)}})},
       {"reduction", object({{"enabled", boolean(config.reduction.enabled)},
                             {"method", stringValue(config.reduction.method)},
                             {"modes", optionalCount(config.reduction.modes, 0, 100000)},
                             {"tol", optionalFraction(config.reduction.tol)}})},
       {"coverage",
        object({{"starts", count(c.starts, 1, 1000000)},
                {"seed", seed(c.seed)},
                {"box", startBox(c.box)},
                {"success_factor", positive(c.success_factor)},
                {"penetration_tolerance", nonNegative(c.penetration_tolerance)},
                {"cost_factor", positive(c.cost_factor)},
                {"replanning", object({{"enabled", boolean(c.replan)},
                                       {"threshold", positive(c.replanning.threshold)},
                                       {"look_ahead", nonNegative(c.replanning.look_ahead)},
                                       {"check_step", positive(c.replanning.check_step)},
                                       {"deviation", nonNegative(c.replanning.deviation)},
                                       {"warm_start", boolean(c.replanning.warm_start)},
                                       {"max_replans", count(c.replanning.max_replans, 1, 1000)},
                                       {"plan_tol", positive(c.plan_tol)},
                                       {"near_obstacle_level",
                                        nonNegative(c.replanning.near_obstacle_level)}})}})}});
  if (!(c.plan_tol >= 1e-13 && c.plan_tol <= 1e-3))
    throw InvalidArgument("config key 'coverage.replanning.plan_tol' = " + json(c.plan_tol).dump() +
                          " is out of range: expected a number in [1e-13, 1e-3] (at most the "
                          "continuation's tolerance)");
  if (!(c.replanning.threshold <= 1))
    throw InvalidArgument(
        "config key 'coverage.replanning.threshold' = " + json(c.replanning.threshold).dump() +
        " is out of range: expected a number in (0, 1]");
  if (!(c.cost_factor >= 1))
    throw InvalidArgument("config key 'coverage.cost_factor' = " + json(c.cost_factor).dump() +
                          " is out of range: expected a number >= 1");
  if (config.pipeline.select_on != "costate" && config.pipeline.select_on != "control")
    throw InvalidArgument("config key 'pipeline.vkoga.select_on' = \"" + config.pipeline.select_on +
                          "\" is unknown: expected costate or control");
  if (config.pipeline.aggregation.gamma_selection == GammaSelection::kValidationSuccess &&
      config.pipeline.aggregation_validation == 0)
    throw InvalidArgument(
        "config key 'pipeline.aggregation.gamma_selection' = \"validation_success\" needs "
        "validation starts: set 'pipeline.aggregation.validation.starts' > 0");
  for (const auto& [name, grid] : {std::pair{"regularization_grid", &a.regularization_grid},
                                   std::pair{"noise_reference_grid", &a.noise_reference_grid}}) {
    const std::string key = "pipeline.aggregation." + std::string(name);
    for (std::size_t i = 0; i < grid->size(); ++i)
      if (!((*grid)[i] >= 0))
        throw InvalidArgument("config key '" + key + "[" + std::to_string(i) + "]' = " +
                              json((*grid)[i]).dump() + " is out of range: expected a number >= 0");
    if (!grid->empty() && a.gamma_selection == GammaSelection::kCrossValidation)
      throw InvalidArgument("config key '" + key +
                            "' needs a closed-loop selection: set "
                            "'pipeline.aggregation.gamma_selection' to \"pool_cost\" or "
                            "\"validation_success\"");
  }
  for (const auto& [name, set] : {std::pair{"keep_best_fit", a.keep_best_fit},
                                  std::pair{"refit_with_validation", a.refit_with_validation}})
    if (set && a.gamma_selection != GammaSelection::kValidationSuccess)
      throw InvalidArgument("config key 'pipeline.aggregation." + std::string(name) +
                            "' = true needs 'pipeline.aggregation.gamma_selection' = "
                            "\"validation_success\"");
  if (config.reduction.method != "craig-bampton")
    throw InvalidArgument("config key 'reduction.method' = \"" + config.reduction.method +
                          "\" is unknown: expected craig-bampton");
  if (config.reduction.modes && config.reduction.tol)
    throw InvalidArgument(
        "config keys 'reduction.modes' and 'reduction.tol' both set: give the number of modes "
        "or the tolerance that picks it, not both");
  if (config.reduction.enabled && !config.model.matrix_market.empty())
    throw InvalidArgument(
        "config key 'reduction.enabled' = true needs the GST model's mesh, but "
        "'model.matrix_market' is set");
  if (!(a.relative_power <= 1))
    throw InvalidArgument(
        "config key 'pipeline.aggregation.relative_power' = " + json(a.relative_power).dump() +
        " is out of range: expected a number in [0, 1]");
  if (!(r.mismatch < 1))
    throw InvalidArgument("config key 'robustness.mismatch' = " + json(r.mismatch).dump() +
                          " is out of range: expected a number in [0, 1)");
  for (double gamma : config.pipeline.gamma_grid)
    if (!(gamma > 0) || !std::isfinite(gamma))
      throw InvalidArgument("config key 'pipeline.vkoga.gamma_grid' has " +
                            nlohmann::json(gamma).dump() + ": expected numbers > 0");
  try {
    g.validate();
  } catch (const InvalidArgument& e) {
    throw InvalidArgument("config " + source + ": " + e.what());
  }
  return config;
}

Config loadConfig(const std::string& path) {
  return parseConfig(readFile(path, "config file"), "'" + path + "'");
}

namespace {

json robustnessJson(const RobustnessConfig& r) {
  auto range = [](const GridRange& g) { return json::array({g.first, g.last, g.step}); };
  json pulses = json::array();
  for (const auto& p : r.pulses)
    pulses.push_back({{"start", p.start}, {"duration", p.duration}, {"force", p.force}});
  return {{"starts", r.starts},
          {"grid",
           {{"dx", range(r.dx)}, {"dy", range(r.dy)}, {"vx", range(r.vx)}, {"vy", range(r.vy)}}},
          {"pulses", pulses},
          {"mismatch", r.mismatch},
          {"noise", {{"sigma", r.noise_sigma}, {"hold", r.noise_hold}, {"seed", r.noise_seed}}},
          {"success_factor", r.success_factor},
          {"penetration_tolerance", r.penetration_tolerance}};
}

json boxJson(const StartBox& b) { return {{"dx", b.dx}, {"dy", b.dy}, {"vx", b.vx}, {"vy", b.vy}}; }

json aggregationJson(const PipelineConfig& p) {
  const AggregationOptions& a = p.aggregation;
  return {{"rounds", a.rounds},
          {"pool",
           {{"starts", p.aggregation_pool},
            {"skip", p.aggregation_skip},
            {"box", boxJson(p.aggregation_box)}}},
          {"validation",
           {{"starts", p.aggregation_validation}, {"skip", p.aggregation_validation_skip}}},
          {"candidate_step", a.candidate_step},
          {"candidate_until", a.candidate_until},
          {"relative_power", a.relative_power},
          {"near_obstacle_level", a.near_obstacle_level},
          {"approach_time", a.approach_time},
          {"max_constraint", a.max_constraint},
          {"states_per_loop", a.states_per_loop},
          {"pick_spacing", a.pick_spacing},
          {"max_solves_per_round", a.max_solves_per_round},
          {"reselect_gamma", a.reselect_gamma},
          {"gamma_selection", toString(a.gamma_selection)},
          {"regularization_grid", a.regularization_grid},
          {"noise_reference_grid", a.noise_reference_grid},
          {"initial_data_noise", a.initial_data_noise},
          {"refit_with_validation", a.refit_with_validation},
          {"keep_best_fit", a.keep_best_fit}};
}

json coverageJson(const CoverageConfig& c) {
  return {{"starts", c.starts},
          {"seed", c.seed},
          {"box", boxJson(c.box)},
          {"success_factor", c.success_factor},
          {"penetration_tolerance", c.penetration_tolerance},
          {"cost_factor", c.cost_factor},
          {"replanning",
           {{"enabled", c.replan},
            {"threshold", c.replanning.threshold},
            {"look_ahead", c.replanning.look_ahead},
            {"check_step", c.replanning.check_step},
            {"deviation", c.replanning.deviation},
            {"warm_start", c.replanning.warm_start},
            {"max_replans", c.replanning.max_replans},
            {"plan_tol", c.plan_tol},
            {"near_obstacle_level", c.replanning.near_obstacle_level}}}};
}

json pipelineJson(const PipelineConfig& p) {
  auto r = [](const GridRange& g) { return json::array({g.first, g.last, g.step}); };
  return {{"grid", {{"dx", r(p.grid_dx)}, {"dy", r(p.grid_dy)}}},
          {"moving",
           {{"starts", p.moving_starts}, {"skip", p.moving_skip}, {"box", boxJson(p.moving_box)}}},
          {"aggregation", aggregationJson(p)},
          {"sample_step", p.sample_step},
          {"sample_until", p.sample_until},
          {"open_loop_tol", p.open_loop_tol},
          {"open_loop_max_nodes", p.open_loop_max_nodes},
          {"lqr",
           {{"trajectories", p.lqr_trajectories},
            {"seed", p.lqr_seed},
            {"dx", p.lqr_dx},
            {"dy", p.lqr_dy},
            {"vx", p.lqr_vx},
            {"vy", p.lqr_vy}}},
          {"vkoga",
           {{"linear_centers", p.linear_centers},
            {"centers", p.centers},
            {"gamma_grid", p.gamma_grid},
            {"folds", p.folds},
            {"select_on", p.select_on},
            {"velocity_scale", p.velocity_scale},
            {"regularization", p.regularization},
            {"noise_reference", p.noise_reference}}},
          {"threads", p.threads}};
}

}  // namespace

ClosedLoopVerdictRuleTpl<double> verdictRule(const Config& config) {
  const double r_ob = config.gst.obstacle.radius;
  ClosedLoopVerdictRuleTpl<double> rule;
  rule.success_factor = config.robustness.success_factor;
  rule.penetration_allowance = config.robustness.penetration_tolerance * r_ob * r_ob;
  return rule;
}

ClosedLoopVerdictRuleTpl<double> coverageRule(const Config& config) {
  const double r_ob = config.gst.obstacle.radius;
  ClosedLoopVerdictRuleTpl<double> rule;
  rule.success_factor = config.coverage.success_factor;
  rule.penetration_allowance = config.coverage.penetration_tolerance * r_ob * r_ob;
  rule.cost_factor = config.coverage.cost_factor;
  return rule;
}

Config loadConfigOrDefaults(const std::string& path) {
  return path.empty() ? Config{} : loadConfig(path);
}

json toJson(const Config& config) {
  const auto& g = config.gst;
  return {{"model", {{"matrix_market", config.model.matrix_market}}},
          {"mesh",
           {{"Lx", g.mesh.Lx},
            {"Ly", g.mesh.Ly},
            {"nx", g.mesh.nx},
            {"ny", g.mesh.ny},
            {"thickness", g.mesh.thickness}}},
          {"material",
           {{"young", g.material.young},
            {"poisson", g.material.poisson},
            {"density", g.material.density}}},
          {"gripper", {{"mass", g.gripper.mass}}},
          {"damping", {{"alpha", g.damping.alpha}, {"beta", g.damping.beta}}},
          {"cost", {{"q_pos", g.cost.q_pos}, {"q_vel", g.cost.q_vel}, {"r_u", g.cost.r_u}}},
          {"obstacle",
           {{"center", {g.obstacle.center(0), g.obstacle.center(1)}},
            {"radius", g.obstacle.radius},
            {"beta", g.obstacle.beta}}},
          {"horizon", g.horizon},
          {"pipeline", pipelineJson(config.pipeline)},
          {"robustness", robustnessJson(config.robustness)},
          {"coverage", coverageJson(config.coverage)},
          {"reduction",
           {{"enabled", config.reduction.enabled},
            {"method", config.reduction.method},
            {"modes", config.reduction.modes ? json(*config.reduction.modes) : json(nullptr)},
            {"tol", config.reduction.modes ? json(nullptr) : json(config.reduction.tolerance())}}}};
}

}  // namespace kfb::cli
