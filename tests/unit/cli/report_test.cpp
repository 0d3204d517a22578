// SPDX-License-Identifier: BSD-3-Clause
// The report's table of how stage 2's gamma was chosen.
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "figures.hpp"

namespace {

using nlohmann::json;

// The table rows of `markdown` that start with "| <fit> |".
std::vector<std::string> rowsOf(const std::string& markdown, const std::string& fit) {
  std::vector<std::string> rows;
  std::istringstream in(markdown);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("| " + fit + " |", 0) == 0) rows.push_back(line);
  return rows;
}

bool markedKept(const std::string& row) {
  const std::string mark = "| yes |";
  return row.size() >= mark.size() && row.compare(row.size() - mark.size(), mark.size(), mark) == 0;
}

}  // namespace

// With grids of λ and y_ref, candidates share γ and λ and differ in y_ref only: the kept mark
// goes to the one candidate that matches the fit's whole triple, and y_ref has its column.
TEST(Report, GammaSelectionMarksTheOneKeptTriplePerFit) {
  json fits = json::array();
  for (const auto& [name, kept_y_ref] :
       {std::pair{"first", 30.0}, std::pair{"after round 1", 100.0}}) {
    json candidates = json::array();
    for (double y_ref : {10.0, 30.0, 100.0})
      candidates.push_back({{"gamma", 0.03},
                            {"regularization", 100.0},
                            {"noise_reference", y_ref},
                            {"failed_loops", 0},
                            {"missed_target", 1},
                            {"mean_log_cost", 3.5},
                            {"judged", 200},
                            {"successes", int(100 + y_ref)},
                            {"mean_log_cost_ratio", 0.01}});
    fits.push_back({{"fit", name},
                    {"gamma", 0.03},
                    {"regularization", 100.0},
                    {"noise_reference", kept_y_ref},
                    {"candidates", candidates}});
  }
  const json train = {{"aggregation", {{"gamma_selection", fits}}}};
  const std::string md = kfb::cli::gammaSelectionMarkdown(train);
  EXPECT_NE(md.find("| fit | γ | λ | y_ref |"), std::string::npos) << md;
  for (const auto& [name, kept_row] : {std::pair{"first", 1}, std::pair{"after round 1", 2}}) {
    const auto rows = rowsOf(md, name);
    ASSERT_EQ(rows.size(), 3u) << md;
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(markedKept(rows[std::size_t(k)]), k == kept_row) << rows[std::size_t(k)];
  }
}
