// SPDX-License-Identifier: BSD-3-Clause
#include "plant.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "kfb/errors.hpp"
#include "kfb/io/atomic-file.hpp"
#include "kfb/io/csv-writer.hpp"
#include "kfb/kernels/surrogate-file.hpp"
#include "kfb/ocp/bound-constraints.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb/ocp/reduced-ball-obstacle.hpp"
#include "kfb/ocp/reduced-gst-ocp.hpp"
#include "matrix-market.hpp"
#include "pipeline.hpp"
#include "resource-check.hpp"

namespace kfb::cli {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

const char* const kShorthandKeys[4] = {"dx", "dy", "vx", "vy"};

json readProblemJson(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw FileError("cannot open '" + file.string() + "' (model.matrix_market)");
  try {
    json problem;
    in >> problem;
    if (!problem.is_object()) throw FileError("'" + file.string() + "' is not a JSON object");
    return problem;
  } catch (const json::exception& e) {
    throw FileError("'" + file.string() + "' is not valid JSON: " + e.what());
  }
}

template <typename T>
T field(const json& j, const std::string& key, const fs::path& file) {
  try {
    return j.at(key).get<T>();
  } catch (const json::exception&) {
    throw FileError("'" + file.string() + "': key '" + key + "' is missing or of the wrong type");
  }
}

// obstacle.csv: one line "dof,x,y" per watched node (the header first).
BallObstacleTpl<double> readObstacle(const fs::path& dir, const json& obstacle, Eigen::Index n) {
  const fs::path file = dir / "obstacle.csv", problem = dir / "problem.json";
  std::ifstream in(file);
  if (!in) throw FileError("cannot open '" + file.string() + "' (problem.json has an obstacle)");
  std::string line;
  std::getline(in, line);
  std::vector<int> dofs;
  std::vector<double> xs, ys;
  for (long number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    std::istringstream row(line);
    long long dof = 0;
    double x = 0, y = 0;
    char c1 = 0, c2 = 0;
    if (!(row >> dof >> c1 >> x >> c2 >> y) || c1 != ',' || c2 != ',' || dof < 0 || dof + 1 >= n)
      throw FileError("'" + file.string() + "' line " + std::to_string(number) +
                      ": expected 'dof,x,y' with 0 <= dof < N - 1 = " + std::to_string(n - 1));
    dofs.push_back(static_cast<int>(dof));
    xs.push_back(x);
    ys.push_back(y);
  }
  Eigen::Matrix2Xd positions(2, static_cast<Eigen::Index>(xs.size()));
  for (std::size_t i = 0; i < xs.size(); ++i) positions.col(Eigen::Index(i)) << xs[i], ys[i];
  const auto center = field<std::vector<double>>(obstacle, "center", problem);
  if (center.size() != 2)
    throw FileError("'" + problem.string() + "': obstacle.center must have 2 entries");
  return BallObstacleTpl<double>(Eigen::Vector2d(center[0], center[1]),
                                 field<double>(obstacle, "radius", problem), positions,
                                 std::move(dofs), static_cast<int>(n));
}

// problem.json "bounds": {"beta": β, "upper": [[entry, value], …], "lower": [[entry, value], …]}.
BoundConstraintsTpl<double> readBounds(const json& bounds, const fs::path& file, Eigen::Index n) {
  std::vector<BoundConstraintsTpl<double>::Bound> list;
  for (const bool upper : {true, false}) {
    const char* key = upper ? "upper" : "lower";
    if (!bounds.contains(key)) continue;
    for (const auto& pair : field<std::vector<std::pair<long long, double>>>(bounds, key, file)) {
      if (pair.first < 0 || pair.first >= n)
        throw FileError("'" + file.string() + "': bounds." + key + " entry " +
                        std::to_string(pair.first) + " outside [0, N = " + std::to_string(n) + ")");
      list.push_back({static_cast<int>(pair.first), pair.second, upper});
    }
  }
  if (list.empty())
    throw FileError("'" + file.string() + "': bounds has neither 'upper' nor 'lower' entries");
  return BoundConstraintsTpl<double>(static_cast<int>(n), list);
}

// The penalised constraints of problem.json: a ball obstacle or entry bounds (one kind).
std::optional<ExponentialPenaltyTpl<double>> readPenalty(const fs::path& root,
                                                         const json& problem,
                                                         Eigen::Index n) {
  const fs::path file = root / "problem.json";
  if (problem.contains("obstacle") && problem.contains("bounds"))
    throw FileError("'" + file.string() + "': give either 'obstacle' or 'bounds', not both");
  if (problem.contains("obstacle")) {
    const json& obstacle = problem.at("obstacle");
    return ExponentialPenaltyTpl<double>(readObstacle(root, obstacle, n),
                                         field<double>(obstacle, "beta", file));
  }
  if (problem.contains("bounds")) {
    const json& bounds = problem.at("bounds");
    return ExponentialPenaltyTpl<double>(readBounds(bounds, file, n),
                                         field<double>(bounds, "beta", file));
  }
  return std::nullopt;
}

std::optional<StartShorthand> readShorthand(const json& problem, const fs::path& file) {
  if (!problem.contains("start_shorthand")) return std::nullopt;
  StartShorthand s;
  for (int k = 0; k < 4; ++k)
    s.entries[std::size_t(k)] =
        field<std::vector<int>>(problem.at("start_shorthand"), kShorthandKeys[k], file);
  return s;
}

// The full shorthand through the basis: each unit start projected, its non-zero entries with
// their values as weights. A rigid translation lies in the range of the static modes, so the
// projection is exact; in mass-orthonormal coordinates it is one entry of weight √(total mass).
StartShorthand projectedShorthand(const StartShorthand& full,
                                  const CraigBamptonReductionTpl<double>& reduction,
                                  Eigen::Index n) {
  StartShorthand reduced;
  for (std::size_t k = 0; k < 4; ++k) {
    std::array<double, 4> unit{};
    unit[k] = 1;
    const Eigen::VectorXd x = full.apply(StartSpec{unit[0], unit[1], unit[2], unit[3]}, n);
    const Eigen::VectorXd z = reduction.projectState(x);
    if ((reduction.liftState(z) - x).norm() > 1e-10 * x.norm())
      throw NumericalError("the reduction does not represent the start shorthand's " +
                           std::string(kShorthandKeys[k]) + " exactly");
    for (Eigen::Index i = 0; i < z.size(); ++i)
      if (std::abs(z(i)) > 1e-12 * z.norm()) {
        reduced.entries[k].push_back(static_cast<int>(i));
        reduced.weights[k].push_back(z(i));
      }
  }
  return reduced;
}

// The mechanics the reduction is of (not the pipeline, nor how r was chosen: the description
// says which r).
std::string reductionKey(const Config& config) {
  json j = toJson(config);
  for (const char* key : {"pipeline", "robustness", "coverage", "model", "reduction"}) j.erase(key);
  return hashedKey(std::move(j));
}

}  // namespace

Plant loadPlant(const Config& config) {
  if (!config.model.matrix_market.empty()) return importPlant(config.model.matrix_market);
  if (!config.reduction.enabled) return gstPlant(assembleModel(config));
  return reducedGstPlant(assembleModel(config), config.reduction, reductionKey(config));
}

namespace {

// r as the config gives it, or the fewest modes that leave at most reduction.tol of the
// effective mass out.
CraigBamptonReductionTpl<double> gstReduction(const GstModelTpl<double>& model,
                                              const ReductionConfig& config) {
  if (config.modes) return reduceGstModel(model, *config.modes);
  auto reduction = reduceGstModelToNeglectedEffectiveMass(model, config.tolerance());
  if (reduction.numModes() > ReductionConfig::kMaxModesFromTol)
    throw InvalidArgument("config key 'reduction.tol' = " + json(config.tolerance()).dump() +
                          " needs " + std::to_string(reduction.numModes()) +
                          " modes, more than the " +
                          std::to_string(ReductionConfig::kMaxModesFromTol) +
                          " a tolerance may pick: give a larger tol, or reduction.modes");
  return reduction;
}

}  // namespace

Plant reducedGstPlant(const GstModelTpl<double>& model,
                      const ReductionConfig& config,
                      const std::string& key) {
  CraigBamptonReductionTpl<double> basis_of_modes = gstReduction(model, config).orthonormalized();
  const int modes = basis_of_modes.numModes();
  auto full_plant = std::make_shared<const FullOrderPlant>(
      FullOrderPlant{makeGstOcp(model), basis_of_modes.basis(), basis_of_modes.projector(), 2});
  auto reduction = std::make_shared<PlantReduction>(PlantReduction{
      std::move(basis_of_modes), std::move(full_plant), gstStartShorthand(model), {}});
  const auto& basis = reduction->basis;
  DescriptorOcpTpl<double> ocp = makeReducedGstOcp(model, basis);
  const double neglected = basis.firstNeglectedOmega();
  reduction->description = {
      {"method", config.method},
      {"coordinates", "mass-orthonormal"},
      {"modes", modes},
      {"modes_from", config.modes ? "reduction.modes" : "reduction.tol"},
      {"tol", config.modes ? json(nullptr) : json(config.tolerance())},
      {"neglected_effective_mass", basis.neglectedEffectiveMass(modes)},
      {"N", model.stateDim()},
      {"reduced_N", ocp.stateDim()},
      {"first_neglected_omega", std::isfinite(neglected) ? json(neglected) : json(nullptr)},
      {"key", key}};
  StartShorthand shorthand = projectedShorthand(reduction->full_shorthand, basis, model.stateDim());
  auto constraints = std::make_shared<const ReducedBallObstacleTpl<double>>(
      makeGstBodyObstacle(model), basis.basis(), static_cast<int>(ocp.stateDim()));
  Plant plant{std::move(ocp), std::move(shorthand), Plant::kGstSource, std::move(constraints)};
  plant.reduction = std::move(reduction);
  return plant;
}

const DescriptorOcpTpl<double>& Plant::closedLoopOcp() const {
  return reduction ? reduction->full_plant->ocp : ocp;
}

Eigen::MatrixXd Plant::lift(const Eigen::MatrixXd& states) const {
  return reduction ? reduction->full_plant->lift(states) : states;
}

Eigen::MatrixXd Plant::project(const Eigen::MatrixXd& states) const {
  return reduction ? reduction->full_plant->project(states) : states;
}

json Plant::reductionJson() const { return reduction ? reduction->description : json("none"); }

json reductionIdentity(const json& description) {
  if (!description.is_object()) return description;
  json identity = json::object();
  for (const char* key : {"method", "coordinates", "modes", "N", "reduced_N", "key"})
    identity[key] = description.value(key, json());
  return identity;
}

std::string Plant::coordinates() const {
  return reduction ? reductionIdentity(reduction->description).dump() : std::string();
}

void Plant::requireSurrogateOf(const std::string& coordinates_tag, const std::string& file) const {
  if (coordinates_tag == coordinates()) return;
  auto describe = [](const std::string& tag) {
    return tag.empty() ? std::string("the full-order model's state") : "the reduced model " + tag;
  };
  throw InvalidArgument("surrogate '" + file + "' was trained on " + describe(coordinates_tag) +
                        ", but the config's plant is " + describe(coordinates()) +
                        " (config key 'reduction')");
}

MultiStageSurrogateTpl<double> loadSurrogateOf(const Plant& plant, const std::string& file) {
  std::string coordinates;
  MultiStageSurrogateTpl<double> surrogate = loadSurrogate(file, &coordinates);
  plant.requireSurrogateOf(coordinates, file);
  return surrogate;
}

ClosedLoopLaw::ClosedLoopLaw(const Plant& plant, const FeedbackLaw& law) : law_(law) {
  if (plant.reduction)
    projected_ = std::make_unique<ProjectedFeedbackLaw>(law, plant.reduction->basis.projector(), 2);
}

Plant gstPlant(const GstModelTpl<double>& model) {
  return {makeGstOcp(model), gstStartShorthand(model), Plant::kGstSource,
          std::make_shared<const BallObstacleTpl<double>>(makeGstBodyObstacle(model))};
}

const StartShorthand& Plant::requireShorthand(const std::string& what) const {
  if (!shorthand)
    throw InvalidArgument(what + " needs starts [dx dy vx vy], but " + source +
                          " has no start_shorthand in its problem.json");
  return *shorthand;
}

Plant importPlant(const std::string& dir) {
  const fs::path root(dir);
  const fs::path problem_file = root / "problem.json";
  const json problem = readProblemJson(problem_file);
  auto matrix = [&](const char* name) {
    return readMatrixMarket((root / (std::string(name) + ".mtx")).string());
  };
  const Eigen::SparseMatrix<double> e = matrix("E"), a = matrix("A"), d = matrix("D"),
                                    q = matrix("Q");
  const Eigen::MatrixXd r = Eigen::MatrixXd(matrix("R"));
  const auto n = field<long long>(problem, "N", problem_file);
  if (n != e.rows())
    throw InvalidArgument("model.matrix_market '" + dir +
                          "': problem.json says N = " + std::to_string(n) + " but E.mtx is " +
                          std::to_string(e.rows()) + " × " + std::to_string(e.cols()));
  try {
    DescriptorOcpTpl<double> ocp(e, a, d, q, r, field<double>(problem, "horizon", problem_file),
                                 readPenalty(root, problem, e.rows()));
    SharedStateConstraints<double> constraints;
    if (ocp.hasConstraints()) constraints = ocp.penalty().sharedConstraints();
    return {std::move(ocp), readShorthand(problem, problem_file), "matrix_market '" + dir + "'",
            std::move(constraints)};
  } catch (const InvalidArgument& error) {
    throw InvalidArgument("model.matrix_market '" + dir + "': " + error.what());
  }
}

void exportGstPlant(const GstModelTpl<double>& model, const std::string& dir) {
  const fs::path root(dir);
  std::error_code ec;
  fs::create_directories(root, ec);
  if (ec) throw FileError("cannot create export directory '" + dir + "': " + ec.message());
  const DescriptorOcpTpl<double> ocp = makeGstOcp(model);
  const auto write = [&](const char* name, const Eigen::SparseMatrix<double>& m) {
    writeMatrixMarket((root / (std::string(name) + ".mtx")).string(), m);
  };
  write("E", ocp.E());
  write("A", ocp.A());
  write("D", ocp.D());
  write("Q", ocp.Q());
  write("R", ocp.R().sparseView());
  // The obstacle constraints, so that kfb (config model.matrix_market) and other solvers
  // (benchmarks/scipy/solve-bvp-compare.py) set up the same penalised problem.
  const BallObstacleTpl<double> obstacle = makeGstObstacle(model);
  writeFileAtomically((root / "obstacle.csv").string(),
                      [&](std::ostream& out) {
                        CsvWriter csv(out);
                        csv.field("dof").field("x").field("y").endRow();
                        for (int i = 0; i < obstacle.numConstraints(); ++i)
                          csv.field(obstacle.positionDof(i))
                              .field(obstacle.referencePositions()(0, i))
                              .field(obstacle.referencePositions()(1, i))
                              .endRow();
                        csv.flush();
                      },
                      false);
  const StartShorthand shorthand = gstStartShorthand(model);
  json problem = {{"N", ocp.stateDim()},
                  {"horizon", ocp.horizon()},
                  {"obstacle",
                   {{"center", {obstacle.center()(0), obstacle.center()(1)}},
                    {"radius", obstacle.radius()},
                    {"beta", ocp.penalty().beta()}}}};
  for (int k = 0; k < 4; ++k)
    problem["start_shorthand"][kShorthandKeys[k]] = shorthand.entries[std::size_t(k)];
  writeFileAtomically((root / "problem.json").string(),
                      [&](std::ostream& o) { o << problem.dump(2) << "\n"; }, false);
}

Eigen::VectorXd parseStartState(const std::string& text,
                                const Plant& plant,
                                const std::string& option) {
  if (!plant.reduction) return parseStartState(text, plant.ocp.stateDim(), plant.shorthand, option);
  // Four numbers are the shorthand; a full state is the full-order one, projected.
  if (std::count(text.begin(), text.end(), ',') == 3)
    return parseStartState(text, plant.ocp.stateDim(), plant.shorthand, option);
  return plant.reduction->basis.projectState(
      parseStartState(text, plant.closedLoopOcp().stateDim(), std::nullopt, option));
}

}  // namespace kfb::cli
