#include "sim_backend/multibody_builder.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "sim_backend/bullet_convert.h"
#include "wbc/errors.h"

namespace wbcd::sim {

namespace {

BulletLinkFrame LinkFrameOf(const wbc::SpatialInertia& inertia) {
  // Principal axes of the inertia about the CoM, as a proper rotation (det +1).
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia.inertia_com());
  Eigen::Matrix3d R = eig.eigenvectors();
  if (R.determinant() < 0.0) R.col(2) = -R.col(2);
  // Keep the body axes when the inertia is already diagonal (eigenvectors only permuted/signed).
  const Eigen::Matrix3d& I = inertia.inertia_com();
  if (I.isDiagonal(1e-14 * std::max(1.0, I.norm()))) {
    R.setIdentity();
  }
  BulletLinkFrame f;
  f.X_BL = wbc::RigidTransform(R, inertia.com());
  f.principal_inertia = (R.transpose() * I * R).diagonal();
  return f;
}

}  // namespace

namespace {

std::vector<wbc::SpatialInertia> ModelInertias(const wbc::Model& model) {
  std::vector<wbc::SpatialInertia> inertias;
  for (const wbc::Body& b : model.bodies()) inertias.push_back(b.inertia);
  return inertias;
}

}  // namespace

MultiBodyBuilder::MultiBodyBuilder(const wbc::Model& model)
    : MultiBodyBuilder(model, ModelInertias(model)) {}

MultiBodyBuilder::MultiBodyBuilder(const wbc::Model& model,
                                   std::vector<wbc::SpatialInertia> inertias)
    : model_(model), inertias_(std::move(inertias)) {
  if (inertias_.size() != model.bodies().size()) {
    throw wbc::ConfigError("sim world: " + std::to_string(inertias_.size()) +
                           " plant inertias for the " + std::to_string(model.bodies().size()) +
                           " bodies of " + model.source());
  }
  for (std::size_t i = 0; i < inertias_.size(); ++i) {
    const wbc::Body& b = model.bodies()[i];
    if (b.joint_type == wbc::JointType::kFloating && b.parent >= 0) {
      throw wbc::ConfigError(model.source() + ":" + std::to_string(b.urdf_line) + ": link '" +
                             b.name + "': floating joint below the root (Bullet cannot build it)");
    }
    frames_.push_back(LinkFrameOf(inertias_[i]));
  }
}

std::unique_ptr<btMultiBody> MultiBodyBuilder::Build() const {
  const int n_links = model_.num_bodies() - 1;
  auto mb = std::make_unique<btMultiBody>(n_links, inertias_[0].mass(),
                                          ToBt(frames_[0].principal_inertia),
                                          /*fixedBase=*/false, /*canSleep=*/false);
  for (int i = 1; i < model_.num_bodies(); ++i) {
    const wbc::Body& b = model_.bodies()[static_cast<std::size_t>(i)];
    const BulletLinkFrame& f = frames_[static_cast<std::size_t>(i)];
    const BulletLinkFrame& fp = frames_[static_cast<std::size_t>(b.parent)];
    const Eigen::Matrix3d& R_BL = f.X_BL.rotation();
    const Eigen::Matrix3d& R_PLp = fp.X_BL.rotation();
    const Eigen::Matrix3d R_L_Lp = R_BL.transpose() * b.X_PJ.rotation().transpose() * R_PLp;
    const Eigen::Vector3d axis_L = R_BL.transpose() * b.axis_B;
    const Eigen::Vector3d parent_com_to_pivot =
        R_PLp.transpose() * (b.X_PJ.translation() - fp.X_BL.translation());
    const Eigen::Vector3d pivot_to_com = R_BL.transpose() * f.X_BL.translation();
    if (b.joint_type == wbc::JointType::kPrismatic) {
      mb->setupPrismatic(i - 1, inertias_[static_cast<std::size_t>(i)].mass(),
                         ToBt(f.principal_inertia), b.parent - 1, ToBt(R_L_Lp), ToBt(axis_L),
                         ToBt(parent_com_to_pivot), ToBt(pivot_to_com),
                         /*disableParentCollision=*/true);
    } else {
      mb->setupRevolute(i - 1, inertias_[static_cast<std::size_t>(i)].mass(),
                        ToBt(f.principal_inertia), b.parent - 1, ToBt(R_L_Lp), ToBt(axis_L),
                        ToBt(parent_com_to_pivot), ToBt(pivot_to_com),
                        /*disableParentCollision=*/true);
    }
  }
  mb->finalizeMultiDof();
  mb->setLinearDamping(0.0);
  mb->setAngularDamping(0.0);
  mb->setMaxCoordinateVelocity(1e4);
  mb->setUseGyroTerm(true);
  mb->setCanSleep(false);
  return mb;
}

void MultiBodyBuilder::SetState(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                btMultiBody* mb) const {
  const Eigen::Matrix3d R_WB =
      Eigen::Quaterniond(q(6), q(3), q(4), q(5)).normalized().toRotationMatrix();
  const wbc::RigidTransform& X_BL0 = frames_[0].X_BL;
  const Eigen::Matrix3d R_WL0 = R_WB * X_BL0.rotation();
  const Eigen::Vector3d w_B = v.head<3>();
  mb->setBasePos(ToBt(Eigen::Vector3d(q.head<3>() + R_WB * X_BL0.translation())));
  mb->setWorldToBaseRot(ToBt(Eigen::Matrix3d(R_WL0.transpose())));
  mb->setBaseOmega(ToBt(Eigen::Vector3d(R_WB * w_B)));
  mb->setBaseVel(ToBt(Eigen::Vector3d(R_WB * (v.segment<3>(3) + w_B.cross(X_BL0.translation())))));
  for (int i = 1; i < model_.num_bodies(); ++i) {
    const wbc::Body& b = model_.bodies()[static_cast<std::size_t>(i)];
    mb->setJointPos(i - 1, q(b.q_index));
    mb->setJointVel(i - 1, v(b.v_index));
  }
}

void MultiBodyBuilder::GetState(const btMultiBody& mb, Eigen::VectorXd* q,
                                Eigen::VectorXd* v) const {
  q->resize(model_.nq());
  v->resize(model_.nv());
  const wbc::RigidTransform& X_BL0 = frames_[0].X_BL;
  const Eigen::Matrix3d R_WL0 = FromBt(mb.getWorldToBaseRot()).transpose();
  const Eigen::Matrix3d R_WB = R_WL0 * X_BL0.rotation().transpose();
  const Eigen::Quaterniond quat(R_WB);
  q->head<3>() = FromBt(mb.getBasePos()) - R_WB * X_BL0.translation();
  (*q)(3) = quat.x();
  (*q)(4) = quat.y();
  (*q)(5) = quat.z();
  (*q)(6) = quat.w();
  const Eigen::Vector3d w_B = R_WB.transpose() * FromBt(mb.getBaseOmega());
  v->head<3>() = w_B;
  v->segment<3>(3) = R_WB.transpose() * FromBt(mb.getBaseVel()) - w_B.cross(X_BL0.translation());
  for (int i = 1; i < model_.num_bodies(); ++i) {
    const wbc::Body& b = model_.bodies()[static_cast<std::size_t>(i)];
    (*q)(b.q_index) = mb.getJointPos(i - 1);
    (*v)(b.v_index) = mb.getJointVel(i - 1);
  }
}

Eigen::VectorXd MultiBodyBuilder::AccelerationFromBullet(const Eigen::VectorXd& q,
                                                         const Eigen::VectorXd& v,
                                                         const btScalar* acc) const {
  const Eigen::Matrix3d R_WB =
      Eigen::Quaterniond(q(6), q(3), q(4), q(5)).normalized().toRotationMatrix();
  const Eigen::Vector3d c = frames_[0].X_BL.translation();
  const Eigen::Vector3d w = v.head<3>();
  const Eigen::Vector3d u = v.segment<3>(3);
  // With p_WC = p_WB + R c: w_W = R w gives wd_W = R wd; v_WC = R (u + w x c) gives
  // a_WC = R (w x (u + w x c) + ud + wd x c), solved for ud.
  const Eigen::Vector3d wd = R_WB.transpose() * Eigen::Vector3d(acc[0], acc[1], acc[2]);
  const Eigen::Vector3d a_C = R_WB.transpose() * Eigen::Vector3d(acc[3], acc[4], acc[5]);
  Eigen::VectorXd vd(model_.nv());
  vd.head<3>() = wd;
  vd.segment<3>(3) = a_C - w.cross(u + w.cross(c)) - wd.cross(c);
  for (int i = 1; i < model_.num_bodies(); ++i) {
    vd(model_.bodies()[static_cast<std::size_t>(i)].v_index) = acc[6 + i - 1];
  }
  return vd;
}

BulletForwardDynamics::BulletForwardDynamics(const wbc::Model& model)
    : model_(model), builder_(model), mb_(builder_.Build()) {}

Eigen::VectorXd BulletForwardDynamics::Compute(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                               const Eigen::VectorXd& tau,
                                               const Eigen::Vector3d& gravity_W) {
  builder_.SetState(q, v, mb_.get());
  mb_->clearForcesAndTorques();
  mb_->addBaseForce(ToBt(Eigen::Vector3d(model_.bodies()[0].inertia.mass() * gravity_W)));
  for (int i = 1; i < model_.num_bodies(); ++i) {
    const wbc::Body& b = model_.bodies()[static_cast<std::size_t>(i)];
    mb_->addLinkForce(i - 1, ToBt(Eigen::Vector3d(b.inertia.mass() * gravity_W)));
    mb_->addJointTorque(i - 1, tau(b.v_index));
  }
  mb_->computeAccelerationsArticulatedBodyAlgorithmMultiDof(0.0, scratch_r_, scratch_v_, scratch_m_,
                                                            false, false, false);
  // The accelerations sit after the first getNumDofs() scratch entries (btMultiBody.cpp).
  return builder_.AccelerationFromBullet(q, v, &scratch_r_[mb_->getNumDofs()]);
}

}  // namespace wbcd::sim
