// Benchmarks of the dynamics layer on the TowrISIR model at random states (a fixed pool of 64
// states cycled through, so that the branch predictor and caches see varying inputs).

#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <random>
#include <string>
#include <vector>

#include "wbc/dynamics/centroidal.h"
#include "wbc/dynamics/crba.h"
#include "wbc/dynamics/jacobians.h"
#include "wbc/dynamics/kinematics.h"
#include "wbc/dynamics/rnea.h"
#include "wbc/dynamics/tick_dynamics.h"
#include "wbc/dynamics/wheel_contact.h"
#include "wbc/model.h"

namespace {

const wbc::Model& Model() {
  static const wbc::Model model =
      wbc::Model::FromUrdfFile(std::string(WBCD_SOURCE_DIR) + "/config/towrisir.urdf");
  return model;
}

struct States {
  std::vector<Eigen::VectorXd> q;
  std::vector<Eigen::VectorXd> v;
  std::vector<Eigen::VectorXd> vd;
};

const States& RandomStates() {
  static const States states = [] {
    const wbc::Model& model = Model();
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    States s;
    for (int k = 0; k < 64; ++k) {
      Eigen::VectorXd q(model.nq());
      Eigen::VectorXd v(model.nv());
      Eigen::VectorXd vd(model.nv());
      for (int i = 0; i < model.nq(); ++i) q(i) = u(rng);
      q.segment<4>(3).normalize();
      for (int i = 0; i < model.nv(); ++i) {
        v(i) = 2.0 * u(rng);
        vd(i) = 5.0 * u(rng);
      }
      s.q.push_back(q);
      s.v.push_back(v);
      s.vd.push_back(vd);
    }
    return s;
  }();
  return states;
}

void BM_ForwardKinematics(benchmark::State& state) {
  const wbc::Model& model = Model();
  const States& s = RandomStates();
  wbc::Workspace ws(model);
  std::size_t k = 0;
  for (auto _ : state) {
    wbc::ForwardKinematics(model, s.q[k], s.v[k], &ws);
    benchmark::DoNotOptimize(ws.A_bias.back().data());
    k = (k + 1) % s.q.size();
  }
}
BENCHMARK(BM_ForwardKinematics);

void BM_Crba(benchmark::State& state) {
  const wbc::Model& model = Model();
  const States& s = RandomStates();
  wbc::Workspace ws(model);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(wbc::Crba(model, s.q[k], &ws).data());
    k = (k + 1) % s.q.size();
  }
}
BENCHMARK(BM_Crba);

void BM_Rnea(benchmark::State& state) {
  const wbc::Model& model = Model();
  const States& s = RandomStates();
  wbc::Workspace ws(model);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(wbc::Rnea(model, s.q[k], s.v[k], s.vd[k], &ws).data());
    k = (k + 1) % s.q.size();
  }
}
BENCHMARK(BM_Rnea);

// The 4 wheel contacts (Jc, Jcd v), the end effector (mixed J, Jd v) and the quadruped CoM
// Jacobian with its bias, after forward kinematics (included in the time).
void BM_Jacobians(benchmark::State& state) {
  const wbc::Model& model = Model();
  const States& s = RandomStates();
  wbc::Workspace ws(model);
  const wbc::Frame& ee = model.frames()[static_cast<std::size_t>(model.FindFrame("arm_ee"))];
  const int wheels[4] = {model.FindBody("lf_wheel"), model.FindBody("rf_wheel"),
                         model.FindBody("lh_wheel"), model.FindBody("rh_wheel")};
  Eigen::Matrix3Xd Jc(3, model.nv());
  wbc::Matrix6Xd J(6, model.nv());
  wbc::Centroidal cen(model);
  std::size_t k = 0;
  for (auto _ : state) {
    wbc::ForwardKinematics(model, s.q[k], s.v[k], &ws);
    for (int w : wheels) {
      wbc::WheelContactJacobian(model, ws, w, 0.1, Jc);
      benchmark::DoNotOptimize(wbc::WheelContactJdotV(model, ws, w, 0.1));
      benchmark::DoNotOptimize(Jc.data());
    }
    wbc::FrameJacobian(model, ws, ee.body, ee.X_BF, wbc::JacobianFrame::kMixed, J);
    benchmark::DoNotOptimize(
        wbc::FrameJdotV(model, ws, ee.body, ee.X_BF, wbc::JacobianFrame::kMixed));
    benchmark::DoNotOptimize(J.data());
    // CoM: JG needs Mquad's base rows, so the CRBA is part of this item.
    wbc::CrbaAtPlacements(model, &ws);
    wbc::ComputeCentroidal(model, ws, wbc::BodySubset::kQuadruped, &cen);
    benchmark::DoNotOptimize(cen.J_G.data());
    k = (k + 1) % s.q.size();
  }
}
BENCHMARK(BM_Jacobians);

void BM_DynamicsBundle(benchmark::State& state) {
  const wbc::Model& model = Model();
  const States& s = RandomStates();
  wbc::TickDynamics tick(model, wbc::TickDynamicsConfig{});
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(tick.Update(s.q[k], s.v[k]));
    k = (k + 1) % s.q.size();
  }
}
BENCHMARK(BM_DynamicsBundle);

}  // namespace
