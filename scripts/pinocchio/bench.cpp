// Times Pinocchio's counterparts of denoc's dynamics kernels on one URDF, by the method of
// `denoc bench` (crates/denoc/src/bench.rs), and prints one JSON object on stdout:
//
//   bench ARM.urdf [--batches B] [--batch-ms T] [--seed S]
//
// Method (the same steps as bench.rs): 64 random states drawn before any timing (q uniform
// within the URDF limits when both are finite, else in [-pi, pi]; v and a uniform in [-1, 1];
// tau uniform in [-10, 10]); every kernel run once on every state; the calls per batch N
// doubled from 1 until a batch lasts 1/8 of the target, scaled to the target, then grown
// until a whole batch reaches 90 % of it (that batch is the warm-up); B timed batches of N
// calls cycling over the states; the reported figure is the median batch, in ns per call.
// The random numbers differ from denoc's (another generator), their distribution does not.
//
// Kernels, by denoc's keys (the Pinocchio functions they call):
//   gim              crba, then the lower triangle filled from the upper (denoc fills both)
//   inverse          rnea
//   forward          aba
//   forward_cholesky nonLinearEffects + crba + cholesky::decompose + cholesky::solve
//   gravity          computeGeneralizedGravity
//   coriolis         computeCoriolisMatrix
// Built by build.sh in this folder against the headers and libraries of the `pin` wheel.
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/cholesky.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>
#include <pinocchio/parsers/urdf.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace {

constexpr int kStates = 64;
constexpr std::uint64_t kMaxCallsPerBatch = std::uint64_t(1) << 32;

// Keeps the compiler from hoisting a call out of the loop or dropping its result
// (the counterpart of Rust's std::hint::black_box).
template <class T>
inline void keep(T const& value) {
  asm volatile("" : : "r,m"(value) : "memory");
}

struct States {
  std::vector<Eigen::VectorXd> q, v, a, tau;
};

States random_states(const pinocchio::Model& model, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  States s;
  const int n = model.nv;
  for (int k = 0; k < kStates; ++k) {
    Eigen::VectorXd q(n), v(n), a(n), tau(n);
    for (int i = 0; i < n; ++i) {
      double lo = model.lowerPositionLimit[i], hi = model.upperPositionLimit[i];
      bool limited = std::isfinite(lo) && std::isfinite(hi) && lo <= hi;
      q[i] = limited ? uniform(lo, hi) : uniform(-M_PI, M_PI);
    }
    for (int i = 0; i < n; ++i) v[i] = uniform(-1.0, 1.0);
    for (int i = 0; i < n; ++i) a[i] = uniform(-1.0, 1.0);
    for (int i = 0; i < n; ++i) tau[i] = uniform(-10.0, 10.0);
    s.q.push_back(q);
    s.v.push_back(v);
    s.a.push_back(a);
    s.tau.push_back(tau);
  }
  return s;
}

using Call = std::function<void(int)>;

// Seconds taken by `calls` calls cycling over the states.
double batch(const Call& call, std::uint64_t calls) {
  auto start = std::chrono::steady_clock::now();
  for (std::uint64_t i = 0; i < calls; ++i) call(int(i % kStates));
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

struct Timing {
  double median_ns, min_ns, max_ns;
  std::uint64_t calls;
};

Timing time_kernel(const Call& call, int batches, double target) {
  for (int k = 0; k < kStates; ++k) call(k);
  std::uint64_t calls = 1;
  for (;;) {
    double dt = batch(call, calls);
    if (dt >= target / 8.0 || calls >= kMaxCallsPerBatch) {
      if (dt > 0.0) calls = std::min(std::max(calls, std::uint64_t(std::ceil(calls * target / dt))), kMaxCallsPerBatch);
      break;
    }
    calls *= 2;
  }
  for (int k = 0; k < 8; ++k) {
    double dt = batch(call, calls);
    if (dt >= 0.9 * target || calls >= kMaxCallsPerBatch || dt <= 0.0) break;
    calls = std::min(std::uint64_t(std::ceil(calls * target / dt)), kMaxCallsPerBatch);
  }
  std::vector<double> ns;
  for (int b = 0; b < batches; ++b) ns.push_back(batch(call, calls) * 1e9 / double(calls));
  std::sort(ns.begin(), ns.end());
  std::size_t m = ns.size() / 2;
  double median = ns.size() % 2 ? ns[m] : 0.5 * (ns[m - 1] + ns[m]);
  return {median, ns.front(), ns.back(), calls};
}

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr, "bench: %s\nusage: bench ARM.urdf [--batches B] [--batch-ms T] [--seed S]\n", why);
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) usage("no URDF given");
  std::string urdf = argv[1];
  int batches = 20;
  double batch_ms = 10.0;
  std::uint64_t seed = 4242;
  for (int i = 2; i < argc; i += 2) {
    std::string flag = argv[i];
    if (i + 1 >= argc) usage(("no value after " + flag).c_str());
    if (flag == "--batches") batches = std::atoi(argv[i + 1]);
    else if (flag == "--batch-ms") batch_ms = std::atof(argv[i + 1]);
    else if (flag == "--seed") seed = std::strtoull(argv[i + 1], nullptr, 10);
    else usage(("unknown option " + flag).c_str());
  }
  if (batches < 1 || !(batch_ms > 0.0)) usage("--batches and --batch-ms must be positive");

  pinocchio::Model model;
  pinocchio::urdf::buildModel(urdf, model);
  if (model.nq != model.nv) usage("the model has joints with nq != nv (continuous joints?)");
  pinocchio::Data data(model);
  States s = random_states(model, seed);
  Eigen::VectorXd x(model.nv);

  const std::vector<std::pair<const char*, Call>> kernels = {
      {"gim",
       [&](int k) {
         pinocchio::crba(model, data, s.q[k]);
         data.M.triangularView<Eigen::StrictlyLower>() = data.M.transpose().triangularView<Eigen::StrictlyLower>();
         keep(data.M.data()[0]);
       }},
      {"inverse", [&](int k) { keep(pinocchio::rnea(model, data, s.q[k], s.v[k], s.a[k]).data()[0]); }},
      {"forward", [&](int k) { keep(pinocchio::aba(model, data, s.q[k], s.v[k], s.tau[k]).data()[0]); }},
      {"forward_cholesky",
       [&](int k) {
         pinocchio::nonLinearEffects(model, data, s.q[k], s.v[k]);
         pinocchio::crba(model, data, s.q[k]);
         pinocchio::cholesky::decompose(model, data);
         x = s.tau[k] - data.nle;
         pinocchio::cholesky::solve(model, data, x);
         keep(x.data()[0]);
       }},
      {"gravity", [&](int k) { keep(pinocchio::computeGeneralizedGravity(model, data, s.q[k]).data()[0]); }},
      {"coriolis", [&](int k) { keep(pinocchio::computeCoriolisMatrix(model, data, s.q[k], s.v[k]).data()[0]); }},
  };

  std::printf("{\n  \"model\": \"%s\",\n  \"dof\": %d,\n  \"pinocchio_version\": \"%s\",\n  \"batches\": %d,\n",
              model.name.c_str(), int(model.nv), PINOCCHIO_VERSION, batches);
#ifdef BENCH_COMPILER
  std::printf("  \"compiler\": \"%s\",\n", BENCH_COMPILER);
#endif
  std::printf("  \"kernels\": [\n");
  for (std::size_t i = 0; i < kernels.size(); ++i) {
    Timing t = time_kernel(kernels[i].second, batches, batch_ms * 1e-3);
    std::printf("    {\"kernel\": \"%s\", \"ns_per_call\": %.3f, \"min_ns\": %.3f, \"max_ns\": %.3f, \"calls_per_batch\": %llu}%s\n",
                kernels[i].first, t.median_ns, t.min_ns, t.max_ns, (unsigned long long)t.calls,
                i + 1 < kernels.size() ? "," : "");
  }
  std::printf("  ]\n}\n");
  return 0;
}
