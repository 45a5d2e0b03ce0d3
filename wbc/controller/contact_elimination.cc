#include "wbc/controller/contact_elimination.h"

#include "wbc/controller/triangular_columns.h"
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
    Lc_Jcd_qd_ = Jcd_qd;
    llt_.solveInPlace(Lc_Jcd_qd_);
    if (printed_form_) {
      Lc_.setIdentity(k, k);
      llt_.solveInPlace(Lc_);
      Jcbar_.noalias() = M_inv_Jc_T_ * Lc_;  // Lc is symmetric
    } else {
      // With Jc inv(M) Jc' = R R' (its Cholesky factor), W = inv(M) Jc' R^-T gives
      // Jcbar = W R^-1 and inv(M) Jc' Lc Jc inv(M) = W W': both by substitution on whole
      // columns (3nc x 3nc triangular, nv-long columns), and Phi below as a rank-3nc update.
      const auto& R = llt_.matrixLLT();  // R in the lower triangle
      W_ = M_inv_Jc_T_;
      SolveRightLowerTransposed(R, &W_);
      Jcbar_ = W_;
      SolveRightLower(R, &Jcbar_);
    }
    // Ac' = -Jcbar' S': the actuated rows of Jcbar, transposed.
    Ac_T_ = -Jcbar_.bottomRows(na).transpose();
    Bc_.noalias() = Jcbar_.transpose() * h;
    Bc_ -= Lc_Jcd_qd_;
    if (compute_phi_) {
      Phi_ = M_inv;
      if (printed_form_) {
        Phi_.noalias() -= Jcbar_ * M_inv_Jc_T_.transpose();
      } else {
        Phi_.selfadjointView<Eigen::Lower>().rankUpdate(W_, -1.0);
        Phi_.triangularView<Eigen::StrictlyUpper>() = Phi_.transpose();
      }
      qdd_contact_.noalias() = -M_inv_Jc_T_ * Lc_Jcd_qd_;
    }
  } else {
    Phi_ = M_inv;
    qdd_contact_.setZero(n);
    M_inv_Jc_T_.resize(n, 0);
    Jcbar_.resize(n, 0);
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
  if (compute_phi_ && !printed_form_) {
    // (11) through Phi: inv(M) (Jc' Ac' + S') = (inv(M) - inv(M) Jc' Lc Jc inv(M)) S' = Phi S',
    // the actuated columns of Phi, and Bq = -Phi h - inv(M) Jc' Lc Jcd qd.
    Aq_T_ = Phi_.rightCols(na);
    Bq_ = qdd_contact_;
    Bq_.noalias() -= Phi_ * h;
  } else {
    // (11) without forming Jc' Ac' + S': Aq' = inv(M) S' + inv(M) Jc' Ac', whose first term is
    // the actuated columns of inv(M); Bq = inv(M) Jc' Bc - inv(M) h.
    Aq_T_ = M_inv.rightCols(na);
    Bq_.noalias() = -M_inv * h;
    if (k > 0) {
      Aq_T_.noalias() += M_inv_Jc_T_ * Ac_T_;
      Bq_.noalias() += M_inv_Jc_T_ * Bc_;
    }
  }
  return ok && Aq_T_.allFinite() && Bq_.allFinite();
}

}  // namespace wbc
