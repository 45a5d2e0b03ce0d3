#include "wbc/dynamics/centroidal.h"

#include "wbc/dynamics/kinematics.h"
#include "wbc/spatial/spatial_inertia.h"

namespace wbc {

namespace {

bool InSubset(const Workspace& ws, BodySubset subset, std::size_t k) {
  return subset == BodySubset::kWholeRobot || ws.in_quadruped[k] != 0;
}

// One body's centre of mass c (body coordinates) in world: position, velocity and acceleration
// at vd = 0, c_dot = R (v + w x c), c_ddot = R (a + wd x c + w x (v + w x c)).
struct BodyCom {
  double mass;
  Eigen::Vector3d p_W;
  Eigen::Vector3d v_W;
  Eigen::Vector3d a_W;
};

BodyCom BodyCenterOfMass(const Workspace& ws, std::size_t k) {
  const double m = ws.inertia[k].mass;
  const Eigen::Vector3d c = ws.inertia[k].h / m;
  const Eigen::Matrix3d& R = ws.X_WB[k].rotation();
  const Eigen::Vector3d w = ws.V[k].head<3>();
  const Eigen::Vector3d v_c = ws.V[k].tail<3>() + w.cross(c);
  const Eigen::Vector3d a_c =
      ws.A_bias[k].tail<3>() + ws.A_bias[k].head<3>().cross(c) + w.cross(v_c);
  return {m, ws.X_WB[k] * c, R * v_c, R * a_c};
}

// |r|^2 I - r r' = S(r) S(r)' (parallel-axis term per unit mass).
Eigen::Matrix3d ParallelAxis(const Eigen::Vector3d& r) {
  Eigen::Matrix3d P = -r * r.transpose();
  P.diagonal().array() += r.squaredNorm();
  return P;
}

}  // namespace

Centroidal::Centroidal(const Model& model)
    : J_G(Matrix6Xd::Zero(6, model.nv())), J_com_W(Eigen::Matrix3Xd::Zero(3, model.nv())) {}

Eigen::Vector3d CenterOfMassAtPlacements(const Model& /*model*/, const Workspace& ws,
                                         BodySubset subset) noexcept {
  double m = 0.0;
  Eigen::Vector3d mc = Eigen::Vector3d::Zero();
  for (int i = 0; i < ws.num_bodies; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!InSubset(ws, subset, k)) continue;
    const RigidTransform& X = ws.X_WB[k];
    m += ws.inertia[k].mass;
    mc += X.rotation() * ws.inertia[k].h + ws.inertia[k].mass * X.translation();
  }
  return mc / m;
}

Eigen::Vector3d ComputeCenterOfMass(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                                    BodySubset subset, Workspace* ws) noexcept {
  ForwardKinematics(model, q, ws);
  return CenterOfMassAtPlacements(model, *ws, subset);
}

void ComputeCentroidal(const Model& model, const Workspace& ws, BodySubset subset,
                       Centroidal* out) noexcept {
  // Pass 1: mass, CoM position, velocity and bias acceleration in world, from each body's CoM.
  double m = 0.0;
  Eigen::Vector3d mc = Eigen::Vector3d::Zero();
  Eigen::Vector3d mcd = Eigen::Vector3d::Zero();
  Eigen::Vector3d mcdd = Eigen::Vector3d::Zero();
  for (int i = 0; i < ws.num_bodies; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!InSubset(ws, subset, k) || ws.inertia[k].mass <= 0.0) continue;
    const BodyCom b = BodyCenterOfMass(ws, k);
    m += b.mass;
    mc += b.mass * b.p_W;
    mcd += b.mass * b.v_W;
    mcdd += b.mass * b.a_W;
  }
  out->mass = m;
  out->p_WG = mc / m;
  out->v_WG = mcd / m;
  out->a_WG_bias = mcdd / m;

  // Pass 2: rotational inertia about G, its rate, the angular momentum about G and its rate at
  // vd = 0, all in world axes (r_i = c_i - p_G; sum m_i r_i = 0 removes the p_G terms):
  //   I_G = sum R I_ci R' + m S(r) S(r)',  kG = sum R I_ci R' w + m r x r_dot,
  //   kG_dot = sum R I_ci R' wd + w x (R I_ci R' w) + m r x c_ddot.
  Eigen::Matrix3d I_W = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d Id_W = Eigen::Matrix3d::Zero();
  Eigen::Vector3d k_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d kd_W = Eigen::Vector3d::Zero();
  for (int i = 0; i < ws.num_bodies; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!InSubset(ws, subset, k) || ws.inertia[k].mass <= 0.0) continue;
    const BodyCom b = BodyCenterOfMass(ws, k);
    const double mi = b.mass;
    const Eigen::Matrix3d& R = ws.X_WB[k].rotation();
    const Eigen::Vector3d r = b.p_W - out->p_WG;
    const Eigen::Vector3d rd = b.v_W - out->v_WG;
    const Eigen::Vector3d w = R * ws.V[k].head<3>();
    const Eigen::Vector3d wd = R * ws.A_bias[k].head<3>();
    const Eigen::Matrix3d J = R * model.bodies()[k].inertia.inertia_com() * R.transpose();
    const Eigen::Vector3d Jw = J * w;
    I_W += J + mi * ParallelAxis(r);
    const Eigen::Matrix3d Sw = Skew(w);
    Eigen::Matrix3d Pd = -rd * r.transpose() - r * rd.transpose();
    Pd.diagonal().array() += 2.0 * r.dot(rd);
    Id_W += Sw * J - J * Sw + mi * Pd;
    k_W += Jw + mi * r.cross(rd);
    kd_W += J * wd + w.cross(Jw) + mi * r.cross(b.a_W);
  }

  const Eigen::Matrix3d& R0 = ws.X_WB[0].rotation();
  const Eigen::Vector3d w0 = ws.V[0].head<3>();
  const Eigen::Matrix3d I_B = R0.transpose() * I_W * R0;
  const Eigen::Matrix3d I_B_inv = I_B.inverse();
  out->I_G.setZero();
  out->I_G.topLeftCorner<3, 3>() = I_B;
  out->I_G.bottomRightCorner<3, 3>().diagonal().setConstant(m);
  out->h_G.head<3>() = R0.transpose() * k_W;
  out->h_G.tail<3>() = R0.transpose() * (m * out->v_WG);

  // d/dt of u = JG v = [R0' inv(I_W) kG; R0' p_G_dot]: the base axes turn with w0.
  const Eigen::Vector3d w_avg = I_W.inverse() * k_W;
  const Eigen::Vector3d wd_avg = I_W.inverse() * (kd_W - Id_W * w_avg);
  const Eigen::Vector3d u_ang = R0.transpose() * w_avg;
  const Eigen::Vector3d u_lin = R0.transpose() * out->v_WG;
  out->JGdot_v.head<3>() = R0.transpose() * wd_avg - w0.cross(u_ang);
  out->JGdot_v.tail<3>() = R0.transpose() * out->a_WG_bias - w0.cross(u_lin);

  // JG = inv(IG) XG' U Mquad: XG' moves the base momentum columns to G (n - c x f), IG is
  // block-diagonal at the CoM.
  const Eigen::MatrixXd& Mx = subset == BodySubset::kQuadruped ? ws.M_quad : ws.M;
  const Eigen::Vector3d c_B = R0.transpose() * (out->p_WG - ws.X_WB[0].translation());
  Eigen::Matrix3d Sc;
  Sc << 0.0, -c_B.z(), c_B.y(), c_B.z(), 0.0, -c_B.x(), -c_B.y(), c_B.x(), 0.0;
  const auto A_ang = Mx.topRows<3>();
  const auto A_lin = Mx.middleRows<3>(3);
  out->J_G.topRows<3>().noalias() = I_B_inv * A_ang;
  out->J_G.topRows<3>().noalias() -= (I_B_inv * Sc) * A_lin;
  out->J_G.bottomRows<3>() = A_lin / m;
  out->J_com_W.noalias() = (R0 / m) * A_lin;
}

}  // namespace wbc
