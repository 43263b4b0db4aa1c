// Per-call time of Pinocchio's rnea and computeJointTorqueRegressor on one URDF chain
// (issue 13's scaling benchmark, the Pinocchio side). See README.md beside this file.
//
//   bench <model.txt> <label> [--states K] [--rounds R]
//
// Reads a pinocchio::Model saved by the driver (run.py: Pinocchio's URDF parser, the Panda's
// fingers locked with buildReducedModel as ../fixtures.py does, then Model.saveToText — a
// Boost text archive, independent of the memory layout, so this program may be compiled
// with other flags than the wheel's libraries; see README.md), draws K random states
// (q uniform in the position limits, v and a uniform in ±2, std::mt19937_64 with a fixed seed)
// into memory, then times R rounds of K calls of each algorithm (one data object, states
// cycled in order) with std::chrono::steady_clock, and prints one JSON object: the fastest and
// the median round divided by K, in nanoseconds per call, plus τ and Y at state 0 for the
// driver's cross-check against Pinocchio's Python bindings.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "pinocchio/algorithm/regressor.hpp"
#include "pinocchio/algorithm/rnea.hpp"
#include "pinocchio/multibody.hpp"
#include "pinocchio/serialization.hpp"

namespace
{
  // Keeps the compiler from dropping a result it would otherwise see as unused.
  volatile double sink = 0.0;

  struct Stats
  {
    double fastest, median;
  };

  Stats summarise(std::vector<double> per_call)
  {
    std::sort(per_call.begin(), per_call.end());
    const std::size_t n = per_call.size();
    const double median =
      n % 2 ? per_call[n / 2] : 0.5 * (per_call[n / 2 - 1] + per_call[n / 2]);
    return {per_call.front(), median};
  }

  template<typename F>
  Stats time_rounds(int rounds, int states, F && call)
  {
    using clock = std::chrono::steady_clock;
    for (int k = 0; k < states; ++k) // warm-up: caches, branch predictors, page faults
      call(k);
    std::vector<double> per_call;
    per_call.reserve(rounds);
    for (int r = 0; r < rounds; ++r)
    {
      const auto t0 = clock::now();
      for (int k = 0; k < states; ++k)
        call(k);
      const auto t1 = clock::now();
      per_call.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / states);
    }
    return summarise(per_call);
  }

  void print_vector(const Eigen::VectorXd & x)
  {
    std::printf("[");
    for (Eigen::Index i = 0; i < x.size(); ++i)
      std::printf("%s%.17g", i ? "," : "", x[i]);
    std::printf("]");
  }
} // namespace

int main(int argc, char ** argv)
{
  if (argc < 3)
  {
    std::fprintf(
      stderr, "usage: %s model.txt label [--states K] [--rounds R]\n", argv[0]);
    return 2;
  }
  const std::string path = argv[1], label = argv[2];
  int states = 1000, rounds = 200;
  for (int i = 3; i + 1 < argc; i += 2)
  {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--states")
      states = std::atoi(value.c_str());
    else if (flag == "--rounds")
      rounds = std::atoi(value.c_str());
    else
    {
      std::fprintf(stderr, "unknown flag %s\n", flag.c_str());
      return 2;
    }
  }

  pinocchio::Model model;
  model.loadFromText(path);
  pinocchio::Data data(model);
  const int nq = model.nq, nv = model.nv;

  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> unit(0.0, 1.0), rate(-2.0, 2.0);
  std::vector<Eigen::VectorXd> q(states, Eigen::VectorXd(nq)), v(states, Eigen::VectorXd(nv)),
    a(states, Eigen::VectorXd(nv));
  for (int k = 0; k < states; ++k)
  {
    for (int i = 0; i < nq; ++i)
      q[k][i] = model.lowerPositionLimit[i]
                + unit(rng) * (model.upperPositionLimit[i] - model.lowerPositionLimit[i]);
    for (int i = 0; i < nv; ++i)
      v[k][i] = rate(rng), a[k][i] = rate(rng);
  }

  const Stats rnea = time_rounds(rounds, states, [&](int k) {
    pinocchio::rnea(model, data, q[k], v[k], a[k]);
    sink = sink + data.tau[0];
  });
  const Stats regressor = time_rounds(rounds, states, [&](int k) {
    pinocchio::computeJointTorqueRegressor(model, data, q[k], v[k], a[k]);
    sink = sink + data.jointTorqueRegressor(0, 0);
  });

  // State 0 again, for the driver's cross-check.
  const Eigen::VectorXd tau0 = pinocchio::rnea(model, data, q[0], v[0], a[0]);
  const Eigen::MatrixXd Y0 = pinocchio::computeJointTorqueRegressor(model, data, q[0], v[0], a[0]);
  const Eigen::Map<const Eigen::VectorXd> Y0flat(Y0.data(), Y0.size()); // column-major

  std::printf("{\"robot\":\"%s\",\"n\":%d,\"states\":%d,\"rounds\":%d,", label.c_str(), nv, states,
              rounds);
  std::printf("\"rnea_ns\":{\"fastest\":%.2f,\"median\":%.2f},", rnea.fastest, rnea.median);
  std::printf(
    "\"regressor_ns\":{\"fastest\":%.2f,\"median\":%.2f},", regressor.fastest, regressor.median);
  std::printf("\"check\":{\"q\":");
  print_vector(q[0]);
  std::printf(",\"v\":");
  print_vector(v[0]);
  std::printf(",\"a\":");
  print_vector(a[0]);
  std::printf(",\"tau\":");
  print_vector(tau0);
  std::printf(",\"Y_column_major\":");
  print_vector(Y0flat);
  std::printf("}}\n");
  return 0;
}
