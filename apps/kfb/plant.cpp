// SPDX-License-Identifier: BSD-3-Clause
#include "plant.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "kfb/errors.hpp"
#include "kfb/io/atomic-file.hpp"
#include "kfb/ocp/bound-constraints.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "matrix-market.hpp"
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

}  // namespace

Plant loadPlant(const Config& config) {
  if (!config.model.matrix_market.empty()) return importPlant(config.model.matrix_market);
  return gstPlant(assembleModel(config));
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
  std::ostringstream csv;
  csv.precision(17);
  csv << "dof,x,y\n";
  for (int i = 0; i < obstacle.numConstraints(); ++i)
    csv << obstacle.positionDof(i) << "," << obstacle.referencePositions()(0, i) << ","
        << obstacle.referencePositions()(1, i) << "\n";
  writeFileAtomically((root / "obstacle.csv").string(), [&](std::ostream& o) { o << csv.str(); },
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
  return parseStartState(text, plant.ocp.stateDim(), plant.shorthand, option);
}

}  // namespace kfb::cli
