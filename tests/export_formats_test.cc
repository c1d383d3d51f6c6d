// The ROS 2 parameter file and the MATLAB script of `usvtune export`, each
// read back by a parser of its own here (not the writers' code) and checked
// against the controller file's values (io/export/controller_file_reader.h):
//   - YAML: the exact subset emitted (`node:` / `  ros__parameters:` /
//     `    key: value`), every key of docs/runtime.md's list present, no
//     other key, values equal to the JSON's bit for bit (both print the
//     shortest round-trip text);
//   - MATLAB: every `ctrl.<c>.<field> = …;` assignment's numbers against
//     the JSON (indices 1-based there).
#include <gtest/gtest.h>

#include <algorithm>
#include <charconv>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/sim/paper_scenario.h"
#include "core/sim/runtime_params.h"
#include "core/sim/simulator.h"
#include "io/export/controller_file_reader.h"
#include "io/export/controller_json_writer.h"
#include "io/export/matlab_writer.h"
#include "io/export/ros2_yaml_writer.h"

namespace usvtune {
namespace {

struct Case {
  ObserverKind kind;
  ObserverForm form;
  bool limits;
};

runtime::AdrcParams<double> Designed(const Case& c) {
  Scenario s = PaperScenario(c.kind);
  s.controller.adrc.form = c.form;
  if (!c.limits) {
    s.controller.tau_max.reset();
    s.controller.tau_rate_max.reset();
  }
  const Simulator sim(s);
  return AdrcRuntimeParams(s, {sim.design(0), sim.design(1), sim.design(2)});
}

const ExportInfo kInfo{"tuned.json", "HESO", std::nullopt, ""};

double Number(const std::string& s) {
  double x = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  EXPECT_TRUE(ec == std::errc() && end == s.data() + s.size()) << "not a number: \"" << s << "\"";
  return x;
}

// "[a, b, c]" → numbers; a scalar → one number.
std::vector<double> Numbers(std::string v) {
  std::vector<double> out;
  if (!v.empty() && v.front() == '[') {
    EXPECT_EQ(v.back(), ']') << v;
    v = v.substr(1, v.size() - 2);
    std::stringstream ss(v);
    std::string item;
    while (std::getline(ss, item, ',')) {
      const std::size_t b = item.find_first_not_of(' ');
      out.push_back(Number(item.substr(b)));
    }
  } else {
    out.push_back(Number(v));
  }
  return out;
}

// The keys docs/runtime.md documents, in the order the file has them.
std::vector<std::string> DocumentedKeys() {
  std::vector<std::string> keys = {"Ts", "mapping"};
  for (const char* c : {"x", "y", "psi"})
    for (const char* k : {"observer.form", "observer.n", "observer.Ad", "observer.Bd", "observer.L",
                          "observer.output_index", "observer.p_index", "observer.v_index",
                          "observer.f_index", "observer.integral", "kp", "kd", "b0", "feedforward",
                          "mass", "saturate", "tau_max", "rate_limit", "tau_rate_max"})
      keys.push_back(std::string(c) + "." + k);
  return keys;
}

// The strict parse: returns key → raw value text, failing on any line
// outside the emitted grammar, a duplicate key, or a double written
// without '.' or exponent (ROS 2 would type it as an integer).
std::map<std::string, std::string> ParseRos2Yaml(const std::string& text, const std::string& node,
                                                 std::vector<std::string>* order) {
  std::map<std::string, std::string> out;
  std::istringstream in(text);
  std::string line;
  int state = 0;  // 0: before node, 1: before ros__parameters, 2: in parameters
  while (std::getline(in, line)) {
    if (line.empty() || line.find_first_not_of(' ') == std::string::npos) continue;
    if (line[line.find_first_not_of(' ')] == '#') continue;
    if (state == 0) {
      EXPECT_EQ(line, node + ":");
      state = 1;
    } else if (state == 1) {
      EXPECT_EQ(line, "  ros__parameters:");
      state = 2;
    } else {
      EXPECT_EQ(line.rfind("    ", 0), 0u) << line;
      EXPECT_NE(line[4], ' ') << line;
      const std::size_t colon = line.find(": ");
      EXPECT_NE(colon, std::string::npos) << line;
      if (colon == std::string::npos) continue;
      const std::string key = line.substr(4, colon - 4), value = line.substr(colon + 2);
      EXPECT_EQ(out.count(key), 0u) << "duplicate " << key;
      out[key] = value;
      order->push_back(key);
    }
  }
  EXPECT_EQ(state, 2) << "no ros__parameters block";
  return out;
}

bool IsInteger(const std::string& key) {
  return key.find("_index") != std::string::npos ||
         (key.size() > 2 && key.compare(key.size() - 2, 2, ".n") == 0);
}

class ExportFormats : public ::testing::TestWithParam<Case> {};

TEST_P(ExportFormats, Ros2YamlHasEveryDocumentedKeyAndTheJsonValues) {
  const runtime::AdrcParams<double> p =
      ReadControllerText(ControllerJsonText(Designed(GetParam()), kInfo), "c.json").params;
  std::vector<std::string> order;
  const auto yaml =
      ParseRos2Yaml(ControllerRos2YamlText(p, kInfo, "boat_adrc"), "boat_adrc", &order);
  EXPECT_EQ(order, DocumentedKeys());
  const auto value = [&](const std::string& k) {
    EXPECT_EQ(yaml.count(k), 1u) << k;
    return yaml.count(k) ? yaml.at(k) : std::string();
  };
  // Every double carries '.' or an exponent; integers (n, indices) none.
  for (const auto& [k, v] : yaml) {
    const bool numeric =
        v.front() == '[' || v.front() == '-' || (v.front() >= '0' && v.front() <= '9');
    if (!numeric) continue;
    std::stringstream ss(v.front() == '[' ? v.substr(1, v.size() - 2) : v);
    std::string e;
    while (std::getline(ss, e, ','))
      EXPECT_EQ(e.find_first_of(".eE") != std::string::npos, !IsInteger(k)) << k << ": " << e;
  }
  EXPECT_EQ(Numbers(value("Ts")), std::vector<double>{p.Ts});
  EXPECT_EQ(value("mapping"),
            p.mapping == runtime::InputMapping::kRotated ? "rotated" : "diagonal");
  const char* names[3] = {"x", "y", "psi"};
  const char* tf[2] = {"false", "true"};
  for (int c = 0; c < 3; ++c) {
    const std::string k = std::string(names[c]) + ".";
    const auto& ch = p.channel[c];
    const auto& o = ch.observer;
    SCOPED_TRACE(k);
    EXPECT_EQ(value(k + "observer.form"),
              o.form == runtime::ObserverForm::kCurrent ? "current" : "predictive");
    EXPECT_EQ(Numbers(value(k + "observer.n")), std::vector<double>{double(o.n)});
    std::vector<double> ad, bd(o.Bd, o.Bd + o.n), l(o.L, o.L + o.n);
    for (int i = 0; i < o.n; ++i)
      for (int j = 0; j < o.n; ++j) ad.push_back(o.Ad[i][j]);  // row-major
    EXPECT_EQ(Numbers(value(k + "observer.Ad")), ad);
    EXPECT_EQ(Numbers(value(k + "observer.Bd")), bd);
    EXPECT_EQ(Numbers(value(k + "observer.L")), l);
    EXPECT_EQ(Numbers(value(k + "observer.output_index")),
              std::vector<double>{double(o.output_index)});
    EXPECT_EQ(Numbers(value(k + "observer.p_index")), std::vector<double>{double(o.p_index)});
    EXPECT_EQ(Numbers(value(k + "observer.v_index")), std::vector<double>{double(o.v_index)});
    EXPECT_EQ(Numbers(value(k + "observer.f_index")), std::vector<double>{double(o.f_index)});
    EXPECT_EQ(value(k + "observer.integral"), tf[o.integral]);
    EXPECT_EQ(Numbers(value(k + "kp")), std::vector<double>{ch.kp});
    EXPECT_EQ(Numbers(value(k + "kd")), std::vector<double>{ch.kd});
    EXPECT_EQ(Numbers(value(k + "b0")), std::vector<double>{ch.b0});
    EXPECT_EQ(value(k + "feedforward"), tf[ch.feedforward]);
    EXPECT_EQ(Numbers(value(k + "mass")), std::vector<double>{ch.mass});
    EXPECT_EQ(value(k + "saturate"), tf[ch.saturate]);
    EXPECT_EQ(Numbers(value(k + "tau_max")), std::vector<double>{ch.tau_max});
    EXPECT_EQ(value(k + "rate_limit"), tf[ch.rate_limit]);
    EXPECT_EQ(Numbers(value(k + "tau_rate_max")), std::vector<double>{ch.tau_rate_max});
  }
}

// MATLAB assignments `lhs = rhs;`, with `...` continuations joined and
// comments dropped; rhs kept as text.
std::map<std::string, std::string> ParseMatlab(const std::string& text) {
  std::map<std::string, std::string> out;
  std::istringstream in(text);
  std::string line, pending;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '%') continue;
    const std::size_t cont = line.find("...");
    if (cont != std::string::npos) {
      pending += line.substr(0, cont);
      continue;
    }
    pending += line;
    // Several statements on one line: split on "; " after a complete rhs.
    std::string stmt;
    std::stringstream ss(pending);
    pending.clear();
    std::string all = ss.str();
    std::size_t start = 0;
    int depth = 0;
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (all[i] == '[' || all[i] == '(') ++depth;
      if (all[i] == ']' || all[i] == ')') --depth;
      if (all[i] == ';' && depth == 0) {
        stmt = all.substr(start, i - start);
        start = i + 1;
        const std::size_t eq = stmt.find(" = ");
        if (eq == std::string::npos) continue;
        std::string lhs = stmt.substr(stmt.find_first_not_of(' '));
        lhs = lhs.substr(0, lhs.find(" = "));
        out[lhs] = stmt.substr(eq + 3);
      }
    }
  }
  return out;
}

// "[a b; c d]" or "[a; b]" or "a" → numbers in reading (row-major) order.
std::vector<double> MatlabNumbers(std::string v) {
  if (!v.empty() && v.front() == '[') v = v.substr(1, v.size() - 2);
  for (char& ch : v)
    if (ch == ';') ch = ' ';
  std::vector<double> out;
  std::stringstream ss(v);
  std::string item;
  while (ss >> item) out.push_back(Number(item));
  return out;
}

TEST_P(ExportFormats, MatlabScriptHasTheJsonNumbers) {
  const runtime::AdrcParams<double> p =
      ReadControllerText(ControllerJsonText(Designed(GetParam()), kInfo), "c.json").params;
  const auto m = ParseMatlab(ControllerMatlabText(p, kInfo));
  const auto value = [&](const std::string& k) {
    EXPECT_EQ(m.count(k), 1u) << k;
    return m.count(k) ? m.at(k) : std::string();
  };
  EXPECT_EQ(MatlabNumbers(value("ctrl.Ts")), std::vector<double>{p.Ts});
  const char* names[3] = {"x", "y", "psi"};
  const char* tf[2] = {"false", "true"};
  for (int c = 0; c < 3; ++c) {
    const std::string k = std::string("ctrl.") + names[c] + ".";
    const auto& ch = p.channel[c];
    const auto& o = ch.observer;
    SCOPED_TRACE(k);
    std::vector<double> ad, bd(o.Bd, o.Bd + o.n), l(o.L, o.L + o.n);
    for (int i = 0; i < o.n; ++i)
      for (int j = 0; j < o.n; ++j) ad.push_back(o.Ad[i][j]);
    EXPECT_EQ(MatlabNumbers(value(k + "Ad")), ad);
    // Rows: as many ';' separators as n − 1 (an n × n matrix, not a vector).
    const std::string ad_text = value(k + "Ad");
    EXPECT_EQ(std::count(ad_text.begin(), ad_text.end(), ';'), o.n - 1);
    EXPECT_EQ(MatlabNumbers(value(k + "Bd")), bd);
    EXPECT_EQ(MatlabNumbers(value(k + "L")), l);
    EXPECT_EQ(value(k + "C"), "zeros(1, " + std::to_string(o.n) + ")");
    EXPECT_EQ(m.count(k + "C(" + std::to_string(o.output_index + 1) + ")"), 1u);
    EXPECT_EQ(MatlabNumbers(value(k + "output_index")), std::vector<double>{o.output_index + 1.0});
    EXPECT_EQ(MatlabNumbers(value(k + "p_index")), std::vector<double>{o.p_index + 1.0});
    EXPECT_EQ(MatlabNumbers(value(k + "v_index")), std::vector<double>{o.v_index + 1.0});
    EXPECT_EQ(MatlabNumbers(value(k + "f_index")), std::vector<double>{o.f_index + 1.0});
    EXPECT_EQ(value(k + "integral"), tf[o.integral]);
    EXPECT_EQ(value(k + "form"),
              o.form == runtime::ObserverForm::kCurrent ? "'current'" : "'predictive'");
    EXPECT_EQ(MatlabNumbers(value(k + "kp")), std::vector<double>{ch.kp});
    EXPECT_EQ(MatlabNumbers(value(k + "kd")), std::vector<double>{ch.kd});
    EXPECT_EQ(MatlabNumbers(value(k + "b0")), std::vector<double>{ch.b0});
    EXPECT_EQ(MatlabNumbers(value(k + "mass")), std::vector<double>{ch.mass});
    EXPECT_EQ(MatlabNumbers(value(k + "tau_max")), std::vector<double>{ch.tau_max});
    EXPECT_EQ(MatlabNumbers(value(k + "tau_rate_max")), std::vector<double>{ch.tau_rate_max});
    EXPECT_EQ(value(k + "saturate"), tf[ch.saturate]);
    EXPECT_EQ(value(k + "rate_limit"), tf[ch.rate_limit]);
    EXPECT_EQ(value(k + "feedforward"), tf[ch.feedforward]);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Variants, ExportFormats,
    ::testing::Values(Case{ObserverKind::kHeso, ObserverForm::kCurrent, true},
                      Case{ObserverKind::kNgeso, ObserverForm::kPredictive, false},
                      Case{ObserverKind::kNheso, ObserverForm::kCurrent, true}),
    [](const ::testing::TestParamInfo<Case>& i) {
      return std::string(ObserverName(i.param.kind)) +
             (i.param.form == ObserverForm::kCurrent ? "_current" : "_predictive") +
             (i.param.limits ? "_limits" : "");
    });

TEST(Ros2NodeName, AcceptsIdentifiersOnly) {
  EXPECT_TRUE(IsRos2NodeName("usvtune_controller"));
  EXPECT_FALSE(IsRos2NodeName("9boat"));
  EXPECT_FALSE(IsRos2NodeName("boat:\n  x"));
  EXPECT_FALSE(IsRos2NodeName(""));
}

}  // namespace
}  // namespace usvtune
