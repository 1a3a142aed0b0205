// The C++ side of scripts/bench-export: the generated C of dynbook export (M, cg, fd)
// and Pinocchio (crba, nonLinearEffects, aba) timed in the same process and the same
// rounds, over 64 random states. Prints "robot function generated_ns pinocchio_ns ratio".
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>
#include <pinocchio/serialization.hpp>

extern "C" {
#include "panda.h"
#include "puma560.h"
}

constexpr int POOL = 64;
constexpr int ROUNDS = 101;
constexpr int CALLS = 2000;

template <class F> double mean_ns(F f) {
  auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < CALLS; ++i) f(i % POOL);
  return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / CALLS;
}

struct Gen {
  const char *name;
  int n;
  void (*m)(const double *, double *);
  void (*cg)(const double *, const double *, double *);
  void (*fd)(const double *, const double *, const double *, double *);
};

int main(int argc, char **argv) {
  Gen gens[2] = {{"puma560", PUMA560_N, puma560_M, puma560_cg, puma560_fd},
                 {"panda", PANDA_N, panda_M, panda_cg, panda_fd}};
  std::mt19937_64 rng(28);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int r = 0; r < 2 && r + 1 < argc; ++r) {
    const Gen &g = gens[r];
    pinocchio::Model model;
    model.loadFromText(argv[r + 1]);
    pinocchio::Data data(model);
    const int n = g.n;
    if (model.nv != n) { std::fprintf(stderr, "%s: nv %d != %d\n", g.name, model.nv, n); return 1; }
    std::vector<Eigen::VectorXd> Q(POOL, Eigen::VectorXd(n)), V(POOL, Eigen::VectorXd(n)), T(POOL, Eigen::VectorXd(n));
    for (int s = 0; s < POOL; ++s)
      for (int i = 0; i < n; ++i) { Q[s][i] = 1.5 * u(rng); V[s][i] = u(rng); T[s][i] = 5 * u(rng); }
    std::vector<double> out(n * n);
    // The same numbers on both sides (a check that the two models are the same robot).
    g.m(Q[0].data(), out.data());
    pinocchio::crba(model, data, Q[0]);
    data.M.triangularView<Eigen::StrictlyLower>() = data.M.transpose().triangularView<Eigen::StrictlyLower>();
    double dm = 0, dc = 0, dq = 0, sm = 0, sc = 0, sq = 0;
    for (int i = 0; i < n * n; ++i) { dm = std::max(dm, std::abs(out[i] - data.M(i / n, i % n))); sm = std::max(sm, std::abs(out[i])); }
    g.cg(Q[0].data(), V[0].data(), out.data());
    pinocchio::nonLinearEffects(model, data, Q[0], V[0]);
    for (int i = 0; i < n; ++i) { dc = std::max(dc, std::abs(out[i] - data.nle[i])); sc = std::max(sc, std::abs(out[i])); }
    g.fd(Q[0].data(), V[0].data(), T[0].data(), out.data());
    pinocchio::aba(model, data, Q[0], V[0], T[0]);
    for (int i = 0; i < n; ++i) { dq = std::max(dq, std::abs(out[i] - data.ddq[i])); sq = std::max(sq, std::abs(out[i])); }
    std::printf("# %s: generated C and Pinocchio agree to %.1e (M), %.1e (c + g), %.1e (qdd) of the scale\n",
                g.name, dm / sm, dc / sc, dq / sq);
    double best[6];
    std::fill(best, best + 6, 1e300);
    double sink = 0;
    for (int round = 0; round < ROUNDS; ++round) {
      best[0] = std::min(best[0], mean_ns([&](int s) { g.m(Q[s].data(), out.data()); sink += out[1]; }));
      best[1] = std::min(best[1], mean_ns([&](int s) { pinocchio::crba(model, data, Q[s]); sink += data.M(0, 1); }));
      best[2] = std::min(best[2], mean_ns([&](int s) { g.cg(Q[s].data(), V[s].data(), out.data()); sink += out[1]; }));
      best[3] = std::min(best[3], mean_ns([&](int s) { sink += pinocchio::nonLinearEffects(model, data, Q[s], V[s])[1]; }));
      best[4] = std::min(best[4], mean_ns([&](int s) { g.fd(Q[s].data(), V[s].data(), T[s].data(), out.data()); sink += out[1]; }));
      best[5] = std::min(best[5], mean_ns([&](int s) { sink += pinocchio::aba(model, data, Q[s], V[s], T[s])[1]; }));
    }
    const char *what[3] = {"M (crba)", "c+g (nonLinearEffects)", "fd (aba)"};
    for (int k = 0; k < 3; ++k)
      std::printf("%s %-24s generated %8.1f ns  pinocchio %8.1f ns  ratio %.2f\n", g.name, what[k], best[2 * k],
                  best[2 * k + 1], best[2 * k] / best[2 * k + 1]);
    std::fprintf(stderr, "(%g)\n", sink);
  }
}
