#pragma once
// Matrices of the controller with a dynamic size and a compile-time maximum size: Eigen stores
// them inline (no heap), so that the tick cannot allocate whatever sizes the configuration
// chose. The maxima bound the robots the controller accepts; Controller::Configure checks them.

#include <Eigen/Core>

namespace wbc {

inline constexpr int kMaxDof = 32;          ///< nv of the largest model (TowrISIR: 28)
inline constexpr int kMaxActuated = 26;     ///< actuated joints (TowrISIR: 22)
inline constexpr int kMaxContactRows = 12;  ///< 3 rows per wheel contact, 4 wheels
inline constexpr int kMaxTaskDim = 26;      ///< one task (a posture task has one row a joint)
inline constexpr int kMaxStackDim = 64;     ///< all tasks stacked

template <int MaxRows, int MaxCols>
using BoundedMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, MaxRows, MaxCols>;
template <int MaxRows>
using BoundedVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, MaxRows, 1>;

}  // namespace wbc
