// The method table (sim/method.h) against what the methods do and what docs/methods.md says:
// a new method's row is checked by these without a test of its own.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "sim/integrators.h"
#include "sim/memory.h"
#include "support.h"

namespace flurry::sim {
namespace {

TEST(MethodTraits, NamesRoundTripThroughParse) {
  std::string list;
  for (const MethodTraits& t : kMethodTraits) {
    EXPECT_EQ(parseMethod(t.name), t.method) << t.name;
    EXPECT_EQ(methodName(t.method), t.name);
    list += (list.empty() ? "" : ", ") + std::string(t.name);
  }
  EXPECT_EQ(methodList(), list);
  EXPECT_EQ(parseMethod("rk5"), std::nullopt);
}

// One step of the oscillator (a spring: the general path) and of a particle under gravity alone
// (the fused fast paths of symplectic Euler and RK4) costs the row's evaluations.
TEST(MethodTraits, ForceEvaluationsAStepAreTheRows) {
  for (const MethodTraits& t : kMethodTraits) {
    EXPECT_EQ(test::runSteps(test::oscillator(1, 0.01, t.method), 1)->forceEvaluations(),
              t.forceEvaluations)
        << t.name;
    Model falling = test::oscillator(1, 0.01, t.method);
    falling.springs.clear();
    falling.forces = {Gravity{}};
    EXPECT_EQ(test::runSteps(falling, 1)->forceEvaluations(), t.forceEvaluations) << t.name;
  }
}

// The memory estimate counts the vectors the integrator holds: 2 * dim reals a particle each.
TEST(MethodTraits, ScratchVectorsAreTheIntegratorsAndTheEstimates) {
  for (const MethodTraits& t : kMethodTraits) {
    const Model m = test::oscillator(1, 0.01, t.method);
    const System<double> system(m);
    EXPECT_EQ(Integrator<double>(system, t.method).scratchVectors(), t.scratchVectors) << t.name;
    Model euler = m;
    euler.method = Method::Euler;
    const double perVector = 2.0 * m.dimension * sizeof(double) * double(m.particleCount());
    const double more = estimateMemory(m, 0).particles - estimateMemory(euler, 0).particles;
    EXPECT_EQ(more, (t.scratchVectors - methodTraits(Method::Euler).scratchVectors) * perVector)
        << t.name;
  }
}

// docs/methods.md's table: | `name` | order | evaluations | stable for wh < | energy |.
std::vector<std::vector<std::string>> docsMethodRows() {
  std::ifstream in(std::string(FLURRY_SOURCE_DIR) + "/docs/methods.md");
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("| `", 0) != 0) continue;
    std::vector<std::string> cells;
    std::stringstream cellsOf(line.substr(1));
    for (std::string cell; std::getline(cellsOf, cell, '|');) {
      const std::size_t first = cell.find_first_not_of(' '), last = cell.find_last_not_of(' ');
      cells.push_back(first == std::string::npos ? "" : cell.substr(first, last + 1 - first));
    }
    rows.push_back(cells);
  }
  return rows;
}

// "never (grows at any h)": 0; "unbounded": infinity; "2√2 ≈ 2.83": 2.83; "2": 2.
double docsLimit(const std::string& cell) {
  if (cell.rfind("never", 0) == 0) return 0;
  if (cell == "unbounded") return kUnconditionallyStable;
  const std::size_t approx = cell.find("≈");
  return std::stod(approx == std::string::npos ? cell : cell.substr(approx + 3));
}

// The docs round the limits to 2 decimals (2√2 ≈ 2.83).
constexpr double kDocsLimitRounding = 0.005;

TEST(MethodTraits, DocsTableGivesEachRowsOrderCostAndLimit) {
  const auto rows = docsMethodRows();
  ASSERT_EQ(rows.size(), kMethodTraits.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const MethodTraits& t = kMethodTraits[i];
    ASSERT_GE(rows[i].size(), 4u);
    // append, not "`" + string: GCC 12 flags that with a false -Wrestrict.
    EXPECT_EQ(rows[i][0], std::string("`").append(t.name).append("`"));
    EXPECT_EQ(std::stoi(rows[i][1]), t.order) << t.name;
    EXPECT_EQ(std::stoi(rows[i][2]), t.forceEvaluations) << t.name;  // "1 + a linear solve": 1
    const double limit = docsLimit(rows[i][3]);
    if (std::isinf(limit) || limit == 0)
      EXPECT_EQ(limit, t.oscillatorLimit) << t.name;
    else
      EXPECT_NEAR(limit, t.oscillatorLimit, kDocsLimitRounding) << t.name;
  }
}

}  // namespace
}  // namespace flurry::sim
