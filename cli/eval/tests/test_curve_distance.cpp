// Hausdorff and discrete Fréchet: hand-worked cases, scipy's reference values
// (data/make_reference.py), and the pruned Fréchet programme against the plain one.

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "test_util.hpp"
#include "yolotag_eval/curve_distance.hpp"
#include "yolotag_eval/errors.hpp"

using namespace yolotag::eval;
using Points = std::vector<Eigen::Vector3d>;

namespace {

Points xs(std::initializer_list<double> v) {
  Points p;
  for (double x : v) p.emplace_back(x, 0, 0);
  return p;
}

// The Eiter–Mannila table filled whole, straight from the definition: the test's own
// reference, independent of the library's one-row programme.
double frechet_full_table(const Points& a, const Points& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<double>> c(n, std::vector<double>(m));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < m; ++j) {
      const double d = (a[i] - b[j]).norm();
      if (i == 0 && j == 0) c[i][j] = d;
      else if (i == 0) c[i][j] = std::max(c[i][j - 1], d);
      else if (j == 0) c[i][j] = std::max(c[i - 1][j], d);
      else c[i][j] = std::max(std::min({c[i - 1][j], c[i - 1][j - 1], c[i][j - 1]}), d);
    }
  return c[n - 1][m - 1];
}

struct Case {
  Points a, b;
};

std::map<std::string, Case> read_cases() {
  std::ifstream in(std::string(YOLOTAG_EVAL_TEST_DATA) + "/curve_cases.csv");
  EXPECT_TRUE(in) << "curve_cases.csv missing";
  std::map<std::string, Case> cases;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string name, set, x, y, z;
    std::getline(s, name, ',');
    std::getline(s, set, ',');
    std::getline(s, x, ',');
    std::getline(s, y, ',');
    std::getline(s, z, ',');
    Eigen::Vector3d p(std::stod(x), std::stod(y), std::stod(z));
    (set == "A" ? cases[name].a : cases[name].b).push_back(p);
  }
  return cases;
}

}  // namespace

TEST(Hausdorff, HandWorkedCase) {
  // A = {(0,0), (1,0)}, B = {(0,0), (0,2)}: h(A,B) = 1, h(B,A) = 2.
  const Points a{{0, 0, 0}, {1, 0, 0}}, b{{0, 0, 0}, {0, 2, 0}};
  EXPECT_DOUBLE_EQ(directed_hausdorff(a, b), 1.0);
  EXPECT_DOUBLE_EQ(directed_hausdorff(b, a), 2.0);
  EXPECT_DOUBLE_EQ(hausdorff(a, b), 2.0);
  EXPECT_DOUBLE_EQ(hausdorff(a, a), 0.0);
}

TEST(Hausdorff, TwoDimensionalIgnoresHeight) {
  const Points a{{0, 0, 0}, {1, 0, 5}}, b{{0, 0, 3}, {1, 0, 0}};
  EXPECT_DOUBLE_EQ(hausdorff(flatten_xy(a), flatten_xy(b)), 0.0);
  // 3-D: (1,0,5) is sqrt(5) from (0,0,3), its nearest point in B; no point of B is farther.
  EXPECT_NEAR(hausdorff(a, b), std::sqrt(5.0), 1e-12);
}

TEST(Frechet, HandWorkedCases) {
  // A on y = 0 at x = 0, 1, 2; B on y = 1 at x = 0, 2: A's middle point pairs with an end of
  // B: sqrt(2).
  const Points a{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, b{{0, 1, 0}, {2, 1, 0}};
  EXPECT_DOUBLE_EQ(discrete_frechet(a, b), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(discrete_frechet(b, a), std::sqrt(2.0));
  // 0,1,2,3 against 0,3: couple (0,0) (1,0) (2,1) (3,1): 1.
  EXPECT_DOUBLE_EQ(discrete_frechet(xs({0, 1, 2, 3}), xs({0, 3})), 1.0);
  // Walking the same path backwards: the starts are 2 apart.
  EXPECT_DOUBLE_EQ(discrete_frechet(xs({0, 1, 2}), xs({2, 1, 0})), 2.0);
  // Hausdorff ignores the order, Fréchet does not.
  EXPECT_DOUBLE_EQ(hausdorff(xs({0, 1, 2}), xs({2, 1, 0})), 0.0);
  EXPECT_DOUBLE_EQ(discrete_frechet(a, a), 0.0);
  EXPECT_DOUBLE_EQ(discrete_frechet(xs({5}), xs({1, 2})), 4.0);
}

TEST(CurveDistance, EmptyInputsAreErrors) {
  EXPECT_THROW(hausdorff({}, xs({1})), EvalError);
  EXPECT_THROW(discrete_frechet(xs({1}), {}), EvalError);
  EXPECT_THROW(discrete_frechet_plain({}, {}), EvalError);
}

TEST(CurveDistance, MatchesScipyReference) {
  const auto cases = read_cases();
  ASSERT_EQ(cases.size(), 8u);
  std::ifstream in(std::string(YOLOTAG_EVAL_TEST_DATA) + "/curve_reference.csv");
  ASSERT_TRUE(in);
  std::string line;
  std::getline(in, line);
  int checked = 0;
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string name, dims, h_ab, h_ba, h, fr;
    std::getline(s, name, ',');
    std::getline(s, dims, ',');
    std::getline(s, h_ab, ',');
    std::getline(s, h_ba, ',');
    std::getline(s, h, ',');
    std::getline(s, fr, ',');
    const Case& c = cases.at(name);
    const Points a = dims == "2" ? flatten_xy(c.a) : c.a;
    const Points b = dims == "2" ? flatten_xy(c.b) : c.b;
    SCOPED_TRACE(name + " " + dims + "-D");
    EXPECT_NEAR(directed_hausdorff(a, b), std::stod(h_ab), 1e-12);
    EXPECT_NEAR(directed_hausdorff(b, a), std::stod(h_ba), 1e-12);
    EXPECT_NEAR(hausdorff(a, b), std::stod(h), 1e-12);
    EXPECT_NEAR(discrete_frechet(a, b), std::stod(fr), 1e-12);
    EXPECT_NEAR(discrete_frechet_plain(a, b), std::stod(fr), 1e-12);
    ++checked;
  }
  EXPECT_EQ(checked, 16);
}

TEST(Frechet, PrunedEqualsPlainEqualsFullTable) {
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> len(1, 60);
  std::uniform_real_distribution<double> u(-1, 1);
  // Drawn one by one, the last component first: the order gcc gave these draws when they were
  // one call's arguments (an order C++ leaves open), so that clang draws the same points.
  const auto draw = [&](bool third) {
    const double z = third ? u(rng) : 0.0;
    const double y = u(rng);
    const double x = u(rng);
    return Eigen::Vector3d(x, y, z);
  };
  for (int trial = 0; trial < 300; ++trial) {
    Points a, b;
    const int n = len(rng), m = len(rng);
    // Half random clouds (loose bounds, wide bands), half noisy copies of one walk.
    const bool close = trial % 2 == 0;
    Eigen::Vector3d w = Eigen::Vector3d::Zero();
    for (int i = 0; i < std::max(n, m); ++i) {
      w += draw(true) * 0.3;
      if (i < n) a.push_back(close ? Eigen::Vector3d(w + draw(false) * 0.05) : draw(true));
      if (i < m) b.push_back(close ? w : draw(true));
    }
    const double ref = frechet_full_table(a, b);
    ASSERT_NEAR(discrete_frechet(a, b), ref, 1e-12) << "trial " << trial;
    ASSERT_NEAR(discrete_frechet_plain(a, b), ref, 1e-12) << "trial " << trial;
    ASSERT_GE(ref + 1e-12, hausdorff(a, b)) << "Fréchet is never below Hausdorff";
  }
}

TEST(Frechet, IgnoresPureTimeLagButNotOffsets) {
  // An estimate that starts 0.5 s late (it holds the first point meanwhile) and then flies
  // the same path: a coupling can wait, so the discrete Fréchet distance is zero. It compares
  // paths, not timing; timing shows in ATE and RPE.
  const Trajectory gt = synth::eight(600);
  const Points gtp = gt.valid_positions();
  Points late(15, gtp.front());
  late.insert(late.end(), gtp.begin(), gtp.end());
  EXPECT_EQ(hausdorff(late, gtp), 0.0);
  EXPECT_EQ(discrete_frechet(late, gtp), 0.0);
  // The same path shifted by 0.1 m in x: the index coupling gives exactly 0.1, and the
  // full table agrees with the pruned programme.
  Points shifted;
  for (const auto& p : gtp) shifted.push_back(p + Eigen::Vector3d(0.1, 0, 0));
  const double f = discrete_frechet(shifted, gtp);
  EXPECT_NEAR(f, frechet_full_table(shifted, gtp), 1e-12);
  EXPECT_LE(f, 0.1 + 1e-12);
  EXPECT_GE(f, hausdorff(shifted, gtp));
}
