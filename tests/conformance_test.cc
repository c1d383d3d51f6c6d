// The simulator reproduces tests/data/vectors, a trajectory computed by two
// independent implementations of the equations (docs/equations.md; they agree to 3e-10), to 1e-9 of
// each column's largest magnitude.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/sim/paper_scenario.h"
#include "core/sim/simulator.h"

namespace usvtune {
namespace {

struct Table {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  int Col(const std::string& n) const {
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == n) return static_cast<int>(i);
    return -1;
  }
};

Table ReadCsv(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "cannot open " << path;
  Table t;
  std::string line, cell;
  std::getline(in, line);
  std::stringstream hs(line);
  while (std::getline(hs, cell, ',')) t.names.push_back(cell);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::stringstream ls(line);
    std::vector<double> row;
    while (std::getline(ls, cell, ',')) row.push_back(std::stod(cell));
    t.rows.push_back(row);
  }
  return t;
}

// The vectors' settings are the paper scenario's (their README), over 20 s.
Scenario PaperHesoScenario() {
  Scenario s = PaperScenario(ObserverKind::kHeso);
  s.sim.T = 20.0;
  return s;
}

TEST(Conformance, PaperHesoCurrentMatchesSharedVectors) {
  const Table ref =
      ReadCsv(std::string(USVTUNE_TEST_DATA_DIR) + "/vectors/paper_HESO_current_w0_10.csv");
  ASSERT_EQ(ref.rows.size(), 2001u);
  std::vector<StepSample> got;
  const Simulator sim(PaperHesoScenario());
  const RunStatus st = sim.Run([&](const StepSample& s) { got.push_back(s); });
  ASSERT_TRUE(st.stable);
  ASSERT_EQ(got.size(), ref.rows.size());

  auto value = [&](const StepSample& s, const std::string& name) -> double {
    static const std::map<std::string, int> state = {{"x", 0}, {"y", 1}, {"psi", 2},
                                                     {"u", 3}, {"v", 4}, {"r", 5}};
    if (name == "t") return s.t;
    if (auto it = state.find(name); it != state.end()) return s.x[it->second];
    const std::string ch[3] = {"x", "y", "n"};
    for (int i = 0; i < 3; ++i) {
      if (name == "tau_" + ch[i]) return s.tau_b[i];
      if (name == "fhat_" + ch[i]) return s.f_hat[i];
    }
    if (name == "xd") return s.ref.r[0];
    if (name == "yd") return s.ref.r[1];
    if (name == "psid") return s.ref.r[2];
    ADD_FAILURE() << "unknown column " << name;
    return 0.0;
  };
  for (const std::string& name : ref.names) {
    const int c = ref.Col(name);
    double scale = 0.0, worst = 0.0;
    size_t worst_row = 0;
    for (const auto& row : ref.rows) scale = std::max(scale, std::abs(row[c]));
    for (size_t k = 0; k < ref.rows.size(); ++k) {
      const double d = std::abs(value(got[k], name) - ref.rows[k][c]);
      if (d > worst) worst = d, worst_row = k;
    }
    EXPECT_LE(worst, 1e-9 * std::max(scale, 1e-300))
        << "column " << name << " row " << worst_row << " scale " << scale;
  }
}

}  // namespace
}  // namespace usvtune
