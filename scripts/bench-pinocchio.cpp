// Pinocchio side of scripts/bench-pinocchio: for each model given (label, a Pinocchio
// model saved by the script with Model.saveToText — the wheel ships no urdfdom headers,
// so the URDF is parsed and reduced to the chain in Python), the median over rounds of
// the mean time per call of crba, rnea, computeGeneralizedGravity, nonLinearEffects,
// aba and computeCoriolisMatrix, at a fixed state. Prints "model kernel ns" lines.
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/model.hpp>
#include <pinocchio/algorithm/rnea-derivatives.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>
#include <pinocchio/serialization.hpp>
#include <algorithm>

// The median over 201 rounds of the mean time of 500 calls.
template <class F> double min_ns(F f) {
  std::vector<double> t(201);
  for (auto &x : t) {
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < 500; ++i) f();
    x = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / 500;
  }
  std::nth_element(t.begin(), t.begin() + 100, t.end());
  return t[100];
}

int main(int argc, char **argv) {
  for (int a = 1; a + 1 < argc; a += 2) {
    std::string label = argv[a];
    pinocchio::Model model;
    model.loadFromText(argv[a + 1]);
    pinocchio::Data data(model);
    Eigen::VectorXd q = pinocchio::neutral(model), v(model.nv), ac(model.nv), tau(model.nv);
    for (int i = 0; i < model.nv; ++i) {
      v[i] = 0.5 - 0.23 * i; ac[i] = 1.0 - 0.31 * i; tau[i] = 0.3 * i - 1.0;
    }
    for (int i = 0; i < model.nq; ++i) q[i] = 0.1 + 0.37 * i - 0.2 * (i % 3);
    double sink = 0;
    auto out = [&](const char *k, double ns) { std::printf("%s %s %.1f\n", label.c_str(), k, ns); };
    out("crba", min_ns([&] { pinocchio::crba(model, data, q); sink += data.M(0, 0); }));
    out("gravity", min_ns([&] { sink += pinocchio::computeGeneralizedGravity(model, data, q)[0]; }));
    out("rnea", min_ns([&] { sink += pinocchio::rnea(model, data, q, v, ac)[0]; }));
    out("c", min_ns([&] { sink += pinocchio::nonLinearEffects(model, data, q, v)[0]; }));
    out("aba", min_ns([&] { sink += pinocchio::aba(model, data, q, v, tau)[0]; }));
    out("coriolis", min_ns([&] { sink += pinocchio::computeCoriolisMatrix(model, data, q, v)(0, 0); }));
    std::fprintf(stderr, "%s: nv = %d (%g)\n", label.c_str(), model.nv, sink);
  }
}
