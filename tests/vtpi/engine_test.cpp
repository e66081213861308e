// Finite-difference checks of every VTPI energy term and constraint block on random inputs,
// and small end-to-end solves of the engine.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "facet/vtpi/detail/stall.h"
#include "facet/vtpi/engine.h"
#include "facet/vtpi/terms.h"

using namespace facet::vtpi;

namespace {

struct Random {
  std::mt19937 rng{12345};
  double uniform(double a = -1, double b = 1) { return std::uniform_real_distribution<>(a, b)(rng); }
  int index(int n) { return std::uniform_int_distribution<>(0, n - 1)(rng); }
  std::array<double, 3> vec() { return {uniform(), uniform(), uniform()}; }
};

const Layout kLayout{7, 5, 0};

std::vector<double> random_x(Random& r, const Layout& l) {
  std::vector<double> x(l.size());
  for (auto& v : x) v = r.uniform();
  return x;
}

void expect_ok(const DerivativeError& e, const char* what) {
  EXPECT_LT(e.gradient, 1e-6) << what << " gradient";
  EXPECT_LT(e.hessian, 1e-6) << what << " hessian";
}

}  // namespace

TEST(VtpiDerivatives, IntersectionConstraints) {
  Random r;
  std::vector<Incidence> inc;
  for (int k = 0; k < 20; ++k) inc.push_back({r.index(kLayout.planes), r.index(kLayout.points)});
  std::vector<std::array<double, 3>> anchors;
  for (int i = 0; i < kLayout.planes; ++i) anchors.push_back(r.vec());
  IntersectionConstraints c(kLayout, inc, anchors);
  for (int trial = 0; trial < 3; ++trial) expect_ok(check_block(c, random_x(r, kLayout)), "C_int");
}

TEST(VtpiDerivatives, UnitNormalConstraints) {
  Random r;
  UnitNormalConstraints c(kLayout);
  for (int trial = 0; trial < 3; ++trial) expect_ok(check_block(c, random_x(r, kLayout)), "C_norm");
}

TEST(VtpiDerivatives, CoplanarityConstraints) {
  Random r;
  // Planes with 3 (no rows), 4, 5 and 7 distinct points.
  const std::vector<std::vector<int>> planes{{0, 1, 2}, {0, 1, 2, 3}, {2, 3, 4, 5, 6}, {0, 1, 2, 3, 4, 5, 6}};
  const std::vector<double> start = random_x(r, kLayout);
  CoplanarityConstraints c(kLayout, planes, start.data());
  EXPECT_EQ(c.rows(), 0 + 1 + 2 + 4);
  for (int trial = 0; trial < 3; ++trial) expect_ok(check_block(c, random_x(r, kLayout)), "C_coplanar");
  // Zero exactly on coplanar points, and the distance of the 4th point from the reference
  // triangle's plane over sqrt(A) when that triangle keeps its start area A (here A = 1).
  std::vector<double> x(kLayout.size(), 0.0);
  const double flat[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.3, 0.4, 0}};
  for (int j = 0; j < 4; ++j)
    for (int k = 0; k < 3; ++k) x[3 * j + k] = flat[j][k];
  CoplanarityConstraints quad(kLayout, {{0, 1, 2, 3}}, x.data());
  double g = 1;
  quad.eval(x.data(), &g);
  EXPECT_EQ(g, 0.0);
  ASSERT_EQ(quad.row_list().at(0).point, (std::array<int, 4>{0, 1, 2, 3}));  // largest triangle
  x[3 * 3 + 2] = 0.25;
  quad.eval(x.data(), &g);
  EXPECT_NEAR(g, 0.25, 1e-15);
}

TEST(VtpiDerivatives, PositionEdgeVectorFairness) {
  Random r;
  std::vector<std::array<double, 3>> pref;
  std::vector<double> w;
  for (int j = 0; j < kLayout.points; ++j) pref.push_back(r.vec()), w.push_back(r.uniform(0.1, 2));
  std::vector<std::array<int, 2>> edges;
  std::vector<std::array<double, 3>> vecs;
  for (int e = 0; e < 12; ++e) {
    int a = r.index(kLayout.points), b = (a + 1 + r.index(kLayout.points - 1)) % kLayout.points;
    edges.push_back({a, b});
    vecs.push_back(r.vec());
  }
  std::vector<std::vector<int>> nb(kLayout.points);
  for (int j = 0; j < kLayout.points; ++j)
    for (int k = 0; k < 3; ++k) nb[j].push_back((j + 1 + r.index(kLayout.points - 1)) % kLayout.points);
  for (int trial = 0; trial < 3; ++trial) {
    auto x = random_x(r, kLayout);
    expect_ok(check_term(*make_position_term(kLayout, pref, w), x), "E_pos");
    expect_ok(check_term(*make_edge_vector_term(kLayout, edges, vecs), x), "E_vec");
    expect_ok(check_term(*make_fairness_term(kLayout, nb), x), "E_fair");
  }
}

TEST(VtpiDerivatives, NormalOffsetSmoothness) {
  Random r;
  std::vector<std::array<double, 3>> pref;
  std::vector<double> off;
  for (int i = 0; i < kLayout.planes; ++i) pref.push_back(r.vec()), off.push_back(r.uniform());
  std::vector<std::vector<int>> nb(kLayout.planes);
  for (int i = 0; i < kLayout.planes; ++i)
    for (int k = 0; k < 2; ++k) nb[i].push_back((i + 1 + r.index(kLayout.planes - 1)) % kLayout.planes);
  for (int trial = 0; trial < 3; ++trial) {
    auto x = random_x(r, kLayout);
    expect_ok(check_term(NormalTerm(kLayout, pref), x), "E_norm");
    expect_ok(check_term(OffsetTerm(kLayout, off), x), "E_off");
    expect_ok(check_term(SmoothnessTerm(kLayout, nb), x), "E_smo");
  }
}

TEST(VtpiDerivatives, EdgeLengthAndCloseness) {
  Random r;
  std::vector<EdgeLengthTerm::Pair> pairs;
  for (int e = 0; e < 12; ++e) {
    int a = r.index(kLayout.points), b = (a + 1 + r.index(kLayout.points - 1)) % kLayout.points;
    pairs.push_back({a, b, r.uniform(0, 2), r.uniform(0.5, 2)});
  }
  std::vector<TangentPlaneTerm::Row> rows;
  for (int j = 0; j < kLayout.points; ++j) rows.push_back({j, r.vec(), r.uniform(), r.uniform(0.1, 1)});
  for (int trial = 0; trial < 3; ++trial) {
    auto x = random_x(r, kLayout);
    expect_ok(check_term(EdgeLengthTerm(kLayout, pairs), x), "E_len");
    expect_ok(check_term(TangentPlaneTerm(kLayout, rows), x), "E_close");
  }
}

TEST(VtpiDerivatives, CheckerCatchesAWrongHessian) {
  // A deliberately wrong term must be caught: guards the checker itself.
  struct Wrong : EnergyTerm {
    std::string name() const override { return "wrong"; }
    double value(const double* x) const override { return x[0] * x[0] * x[1]; }
    void add_gradient(const double* x, double f, double* g) const override {
      g[0] += f * 2 * x[0] * x[1];
      g[1] += f * x[0] * x[0];
    }
    void hessian_pattern(std::vector<Entry>& out) const override { out.push_back({0, 0}); }
    void hessian_values(const double* x, double f, double* v) const override { v[0] = f * 2 * x[1]; }
  };
  auto e = check_term(Wrong(), {0.7, -0.4, 0.2});
  EXPECT_LT(e.gradient, 1e-6);
  EXPECT_GT(e.hessian, 1e-3);  // missing d2/dx0dx1
}

// Three planes through a point with a fixed normal each (via E_norm), E_pos pulling the point
// elsewhere: the point must land on the planes' intersection (TPI as a special case of VTPI).
TEST(VtpiEngine, SolvesASmallQcqp) {
  Layout l{1, 3, 0};
  Problem p;
  p.allocate(l);
  std::vector<std::array<double, 3>> anchors = {{{1, 0, 0}}, {{0, 2, 0}}, {{0, 0, 3}}};
  std::vector<std::array<double, 3>> normals = {{{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 1}}};
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) p.start[l.normal(i) + k] = normals[i][k] + 0.1;
    p.start[l.offset(i)] = 0;
    for (int k = 0; k < 3; ++k) p.fix(l.offset(i));
  }
  p.add_constraint(std::make_shared<IntersectionConstraints>(
      l, std::vector<Incidence>{{0, 0}, {1, 0}, {2, 0}}, anchors));
  p.add_constraint(std::make_shared<UnitNormalConstraints>(l));
  p.add_term(std::make_shared<NormalTerm>(l, normals), 100.0);
  p.add_term(make_position_term(l, {{{0, 0, 0}}}), 1e-4);
  SolverOptions o;
  auto res = solve(p, o, facet::Progress::none());
  ASSERT_TRUE(res.success) << res.status;
  EXPECT_LT(res.max_violation, 1e-10);
  // Normals stay (almost) axis-aligned, so x is close to (1, 2, 3).
  EXPECT_NEAR(res.x[0], 1.0, 1e-3);
  EXPECT_NEAR(res.x[1], 2.0, 1e-3);
  EXPECT_NEAR(res.x[2], 3.0, 1e-3);
  EXPECT_GT(res.iterations, 0);
  EXPECT_EQ(res.term_values.size(), 2u);
}

TEST(VtpiEngine, TimeLimitStopsAndSaysWhy) {
  Layout l{1, 3, 0};
  Problem p;
  p.allocate(l);
  p.add_constraint(std::make_shared<UnitNormalConstraints>(l));
  p.add_term(make_position_term(l, {{{1, 1, 1}}}), 1.0);
  for (int i = 0; i < 3; ++i) p.start[l.normal(i)] = 5;
  SolverOptions o;
  o.time_limit = 1e-9;
  auto res = solve(p, o, facet::Progress::none());
  EXPECT_FALSE(res.success);
  EXPECT_NE(res.status.find("time"), std::string::npos) << res.status;
}

// The Ipopt stall rule (SolverOptions::ipopt_stall_window): a plateau of energy and dual
// infeasibility stops after the window; a solve converging at a constant energy (its dual
// infeasibility falling) and one still far from feasible do not.
TEST(VtpiStall, PlateauStopsConvergenceAndInfeasibleIteratesDoNot) {
  using facet::vtpi::detail::StallRule;
  StallRule plateau(50);
  int stopped = -1;
  for (int it = 0; it < 200 && stopped < 0; ++it) {
    const double e = it < 7 ? 0.5 - 0.05 * it : 0.152, dual = it < 7 ? 1.0 : 0.0437;
    if (plateau.stalled(it, e, it < 4 ? 0.3 : 1e-10, dual)) stopped = it;
  }
  EXPECT_EQ(stopped, 7 + 50);

  StallRule converging(50);
  for (int it = 0; it < 300; ++it)
    EXPECT_FALSE(converging.stalled(it, 0.0634, 1e-12, std::pow(10.0, -0.05 * it))) << it;

  StallRule infeasible(50);
  for (int it = 0; it < 300; ++it) EXPECT_FALSE(infeasible.stalled(it, 0.1, 0.5, 1.0)) << it;
  // The window starts at the first nearly feasible iterate.
  EXPECT_FALSE(infeasible.stalled(300, 0.1, 1e-6, 1.0));
  EXPECT_FALSE(infeasible.stalled(349, 0.1, 1e-6, 1.0));
  EXPECT_TRUE(infeasible.stalled(350, 0.1, 1e-6, 1.0));

  StallRule off(0);
  for (int it = 0; it < 300; ++it) EXPECT_FALSE(off.stalled(it, 0.1, 0.0, 1.0));
}
