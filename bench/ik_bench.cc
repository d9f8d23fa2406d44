// IK throughput (frames/s), single thread: Wu shoulder model with 22 synthetic markers and
// the OpenSim bone-pin abduction trial (10 weighted markers, AC point constraint, setup
// accuracy 1e-6). Argument /1: Gauss-Newton predictor + Assembler (default); /0: the
// Assembler alone (IkOptions::gauss_newton_predictor = false), for comparison.
//   build/bench/ik_bench            (Google Benchmark; items_per_second = frames/s)
//   build/bench/ik_bench --benchmark_repetitions=5   (median of 5 on a noisy machine)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <string>

#include "mocap/trc.h"
#include "multibody/ik.h"

namespace {

using namespace cosim;
// Repository root: $COSIM_SOURCE_DIR, else derived from this file's path.
std::string DataDir() {
  if (const char* env = std::getenv("COSIM_SOURCE_DIR")) return std::string(env) + "/multibody/testdata/";
  const std::string here = __FILE__;
  return here.substr(0, here.rfind("/bench/")) + "/multibody/testdata/";
}
const std::string kData = DataDir();

void BM_IkWuSynthetic22Markers(benchmark::State& st) {
  multibody::SkeletonSystem sys(multibody::ReadOsim(kData + "Wu_Shoulder_Model_via_points.osim", false));
  const Eigen::VectorXd q0 = sys.DefaultCoordinates();
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.001);
  std::vector<std::string> names;
  for (const auto& m : sys.model().markers) names.push_back(m.name);
  std::vector<std::vector<Eigen::Vector3d>> frames;
  for (int f = 0; f < 200; ++f) {  // 2 s of smooth motion at 100 Hz
    Eigen::VectorXd q = q0;
    for (int i = 0; i < q.size(); ++i)
      if (!sys.coordinate(i).locked && sys.coordinate(i).rotational)
        q[i] = std::clamp(q0[i], sys.coordinate(i).range_min + 0.3, sys.coordinate(i).range_max - 0.3) +
               0.25 * std::sin(2 * M_PI * 0.5 * f / 100.0 + i);
    q[sys.CoordinateIndex("shoulder_ele")] += 0.8;
    auto p = sys.MarkerPositions(q);
    for (auto& v : p) v += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    frames.push_back(p);
  }
  for (auto _ : st) {
    st.PauseTiming();
    multibody::IkOptions opt;
    opt.gauss_newton_predictor = st.range(0) != 0;
    multibody::InverseKinematics ik(sys, names, opt);
    st.ResumeTiming();
    for (size_t f = 0; f < frames.size(); ++f) benchmark::DoNotOptimize(ik.SolveFrame(f / 100.0, frames[f]));
  }
  st.SetItemsProcessed(st.iterations() * frames.size());
}
BENCHMARK(BM_IkWuSynthetic22Markers)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

void BM_IkBonePinTrial(benchmark::State& st) {
  multibody::SkeletonSystem sys(multibody::ReadOsim(kData + "subject1_abdbonepin.osim", false));
  const auto trial = mocap::ReadTrc(kData + "abdbonepin_every5th.trc");
  auto opt = multibody::ReadIkSetup(kData + "setup_ik_abdbonepin.xml");
  opt.gauss_newton_predictor = st.range(0) != 0;
  for (auto _ : st) {
    st.PauseTiming();
    multibody::InverseKinematics ik(sys, trial.names, opt);
    st.ResumeTiming();
    for (int f = 0; f < trial.NumFrames(); ++f)
      benchmark::DoNotOptimize(ik.SolveFrame(trial.time_s[f], trial.positions[f]));
  }
  st.SetItemsProcessed(st.iterations() * trial.NumFrames());
}
BENCHMARK(BM_IkBonePinTrial)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
