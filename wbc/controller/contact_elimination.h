#pragma once
// Contact elimination, Belhadj et al., eq. (9)-(11) (docs/controller.md, "The tick", step 4; the
// rolling constraint: docs/dynamics.md, "Rolling contact"): with the rolling constraint Jc qdd +
// Jcd qd = 0 (6), the contact forces and the accelerations become affine in the actuated torques:
//   Lc    = inv(Jc inv(M) Jc')                  contact-space inertia
//   Jcbar = inv(M) Jc' Lc                       dynamically consistent inverse of Jc
//   Fc    = Ac' tau + Bc,   Ac' = -Jcbar' S',   Bc = Jcbar' h - Lc Jcd qd              (9, 10)
//   qdd   = Aq' tau + Bq,   Aq' = inv(M) (Jc' Ac' + S'),   Bq = inv(M) (Jc' Bc - h)     (11)
// with h = C + G and S = [0 I] selecting the actuated joints (tau has nv - 6 entries).
//
// Generalized forces that are known before the QP (the impedance torques of eq. 26-31) enter by
// passing h - tau_im instead of h: they sit on the right-hand side of (2) like -h. This replaces
// the printed signs of eq. (28), which are not consistent with each other (derived and checked
// numerically in test/controller/contact_elimination_test.cc).

#include <Eigen/Cholesky>

#include "wbc/controller/fixed_size.h"

namespace wbc {

class ContactElimination {
 public:
  using MatrixN = BoundedMatrix<kMaxDof, kMaxDof>;
  using MatrixCN = BoundedMatrix<kMaxContactRows, kMaxDof>;
  using MatrixCA = BoundedMatrix<kMaxContactRows, kMaxActuated>;
  using MatrixNA = BoundedMatrix<kMaxDof, kMaxActuated>;
  using MatrixC = BoundedMatrix<kMaxContactRows, kMaxContactRows>;
  using VectorN = BoundedVector<kMaxDof>;
  using VectorC = BoundedVector<kMaxContactRows>;

  /// \param nv velocity dimension (floating base first, 6 + actuated), <= kMaxDof
  explicit ContactElimination(int nv);

  /// Computes the maps for the current state. No allocation, no exception.
  /// \param M_inv  inverse mass matrix (nv x nv)
  /// \param h      C(q, qd) + G(q) minus any known generalized force (nv) [N m, N]
  /// \param Jc     stacked translational contact Jacobians (3 nc x nv), nc = 0..4
  /// \param Jcd_qd Jcd qd of the contacts (3 nc) [m/s^2]
  /// \return false if Jc inv(M) Jc' is not positive definite (dependent contacts).
  bool Compute(const MatrixN& M_inv, const VectorN& h, const MatrixCN& Jc,
               const VectorC& Jcd_qd) noexcept;

  /// Whether Compute forms Phi and ContactAcceleration (on by default; only Algorithm 1 with the
  /// contact-consistent metric reads them, so the controller turns them off otherwise).
  void set_compute_phi(bool on) { compute_phi_ = on; }
  /// Whether Compute forms GeneralizedForce_A and _B (on by default; only the printed recursion
  /// of Algorithm 1 reads them, NullspaceTaskMaps::ComputeRecursive).
  void set_compute_generalized_force(bool on) { compute_force_ = on; }
  /// Whether Compute forms Jcbar, Phi, Aq' and Bq by the printed products of eq. (9)-(11)
  /// (the reference tick, ControllerSetup::reference_tick) instead of through the Cholesky
  /// factor of Jc inv(M) Jc' and Phi (Aq' = Phi S'): the same matrices within rounding.
  void set_printed_form(bool on) { printed_form_ = on; }

  int nv() const { return nv_; }
  int na() const { return nv_ - 6; }
  int contact_rows() const { return static_cast<int>(Jc_.rows()); }

  const MatrixCN& Jc() const { return Jc_; }
  /// Ac' (3 nc x na) and Bc (3 nc): Fc = Ac' tau + Bc [N].
  const MatrixCA& Ac_T() const { return Ac_T_; }
  const VectorC& Bc() const { return Bc_; }
  /// Aq' (nv x na) and Bq (nv): qdd = Aq' tau + Bq.
  const MatrixNA& Aq_T() const { return Aq_T_; }
  const VectorN& Bq() const { return Bq_; }
  /// Jc' Ac' + S' (nv x na) and Jc' Bc (nv): the generalized force that tau and the contacts
  /// apply, Jc' Fc + S' tau, as an affine map of tau; the recursion of Algorithm 1 uses it
  /// (set_compute_generalized_force).
  const MatrixNA& GeneralizedForce_A() const { return force_A_; }
  /// Phi = Nc inv(M) = inv(M) - inv(M) Jc' Lc Jc inv(M) (nv x nv, symmetric): the inverse
  /// inertia of the robot held by its contacts, qdd = Phi (S' tau - h) + ContactAcceleration().
  const MatrixN& Phi() const { return Phi_; }
  /// -Jcbar Jcd qd (nv): the acceleration the rolling constraint itself imposes.
  const VectorN& ContactAcceleration() const { return qdd_contact_; }
  const VectorN& GeneralizedForce_B() const { return force_B_; }

 private:
  int nv_;
  MatrixCN Jc_;
  BoundedMatrix<kMaxDof, kMaxContactRows> M_inv_Jc_T_;  // inv(M) Jc' (nv x 3nc)
  MatrixC Lc_;                                          // the printed form only
  VectorC Lc_Jcd_qd_;
  BoundedMatrix<kMaxDof, kMaxContactRows> Jcbar_;  // inv(M) Jc' Lc (nv x 3nc)
  BoundedMatrix<kMaxDof, kMaxContactRows> W_;      // inv(M) Jc' R^-T, Jc inv(M) Jc' = R R'
  MatrixCA Ac_T_;
  VectorC Bc_;
  MatrixNA force_A_;
  VectorN force_B_;
  MatrixNA Aq_T_;
  VectorN Bq_;
  MatrixN Phi_;
  VectorN qdd_contact_;
  bool compute_phi_ = true;
  bool compute_force_ = true;
  bool printed_form_ = false;
  Eigen::LLT<MatrixC> llt_;
};

}  // namespace wbc
