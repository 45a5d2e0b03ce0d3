#include "wbc/controller/contact_elimination.h"

#include "wbc/errors.h"

namespace wbc {

ContactElimination::ContactElimination(int nv) : nv_(nv) {
  WBC_DEMAND(nv > 6 && nv <= kMaxDof && nv - 6 <= kMaxActuated);
  Jc_.resize(0, nv);
  Ac_T_.resize(0, nv - 6);
  Bc_.resize(0);
  force_A_.setZero(nv, nv - 6);
  force_B_.setZero(nv);
  Aq_T_.setZero(nv, nv - 6);
  Bq_.setZero(nv);
}

bool ContactElimination::Compute(const MatrixN& M_inv, const VectorN& h, const MatrixCN& Jc,
                                 const VectorC& Jcd_qd) noexcept {
  const int n = nv_;
  const int na = n - 6;
  const int k = static_cast<int>(Jc.rows());
  Jc_ = Jc;
  bool ok = true;
  if (k > 0) {
    M_inv_Jc_T_.noalias() = M_inv * Jc.transpose();
    MatrixC Lc_inv(k, k);
    Lc_inv.noalias() = Jc * M_inv_Jc_T_;
    llt_.compute(Lc_inv);
    ok = llt_.info() == Eigen::Success;
    Lc_.setIdentity(k, k);
    llt_.solveInPlace(Lc_);
    // Jcbar' = Lc Jc inv(M)   (3nc x nv); inv(M) is symmetric.
    Jcbar_T_.noalias() = Lc_ * M_inv_Jc_T_.transpose();
    // Ac' = -Jcbar' S': the actuated columns of Jcbar'.
    Ac_T_ = -Jcbar_T_.rightCols(na);
    Bc_.noalias() = Jcbar_T_ * h;
    Bc_.noalias() -= Lc_ * Jcd_qd;
    if (compute_phi_) {
      Phi_ = M_inv;
      Phi_.noalias() -= M_inv_Jc_T_ * Jcbar_T_;
      VectorC Lc_Jcd_qd(k);
      Lc_Jcd_qd.noalias() = Lc_ * Jcd_qd;
      qdd_contact_.noalias() = -M_inv_Jc_T_ * Lc_Jcd_qd;
    }
  } else {
    Phi_ = M_inv;
    qdd_contact_.setZero(n);
    M_inv_Jc_T_.resize(n, 0);
    Lc_.resize(0, 0);
    Jcbar_T_.resize(0, n);
    Ac_T_.resize(0, na);
    Bc_.resize(0);
  }
  if (compute_force_) {
    // S' tau places tau in the joint rows: the actuated block of force_A_ is the identity.
    force_A_.setZero(n, na);
    force_A_.bottomRows(na).setIdentity();
    force_A_.noalias() += Jc.transpose() * Ac_T_;
    force_B_.noalias() = Jc.transpose() * Bc_;
  }
  // (11) without forming Jc' Ac' + S': Aq' = inv(M) S' + inv(M) Jc' Ac', whose first term is the
  // actuated columns of inv(M); Bq = inv(M) Jc' Bc - inv(M) h.
  Aq_T_ = M_inv.rightCols(na);
  Bq_.noalias() = -M_inv * h;
  if (k > 0) {
    Aq_T_.noalias() += M_inv_Jc_T_ * Ac_T_;
    Bq_.noalias() += M_inv_Jc_T_ * Bc_;
  }
  return ok && Aq_T_.allFinite() && Bq_.allFinite();
}

}  // namespace wbc
