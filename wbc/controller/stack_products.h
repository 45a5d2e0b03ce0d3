#pragma once
// Products with the stacked task Jacobian J (sum m_i x nv) that know its structure: the rows of
// a joint-space task (wheels, posture) are unit rows e_k', so J X gathers rows of X, with no
// multiplication. With the door stack that is 22 of its 34 rows
// (docs/benchmarks.md, "The controller tick").

#include <array>

#include "wbc/controller/fixed_size.h"

namespace wbc {

class StackProducts {
 public:
  static constexpr int kMaxTasks = 8;

  /// True if every row of J is a unit row e_k'; `columns` receives k for each row.
  template <typename Rows>
  static bool IsSelection(const Rows& J, int* columns) noexcept {
    for (Eigen::Index r = 0; r < J.rows(); ++r) {
      int found = -1;
      for (Eigen::Index c = 0; c < J.cols(); ++c) {
        const double x = J(r, c);
        if (x == 0.0) continue;
        if (x != 1.0 || found >= 0) return false;
        found = static_cast<int>(c);
      }
      if (found < 0) return false;
      columns[r] = found;
    }
    return true;
  }

  /// Finds which tasks of J (rows task_rows[i] .. task_rows[i + 1]) are selections. Returns
  /// false for a stack it cannot hold (more than kMaxTasks tasks or kMaxStackDim rows).
  template <typename Stack>
  bool Analyze(const Stack& J, const int* task_rows, int num_tasks) noexcept {
    if (num_tasks < 0 || num_tasks > kMaxTasks || task_rows[num_tasks] > kMaxStackDim) {
      return false;
    }
    num_tasks_ = num_tasks;
    for (int i = 0; i < num_tasks; ++i) {
      rows_[static_cast<std::size_t>(i)] = task_rows[i];
      rows_[static_cast<std::size_t>(i) + 1] = task_rows[i + 1];
      selection_[static_cast<std::size_t>(i)] =
          IsSelection(J.middleRows(task_rows[i], task_rows[i + 1] - task_rows[i]),
                      columns_.data() + task_rows[i]);
    }
    return true;
  }

  /// out = J X (J as analyzed; out is resized to J's rows x X's columns).
  template <typename Stack, typename X, typename Out>
  void Left(const Stack& J, const X& x, Out* out) const noexcept {
    out->resize(J.rows(), x.cols());
    for (int i = 0; i < num_tasks_; ++i) {
      const int row = rows_[static_cast<std::size_t>(i)];
      const int m = rows_[static_cast<std::size_t>(i) + 1] - row;
      if (selection_[static_cast<std::size_t>(i)]) {
        for (int r = row; r < row + m; ++r) {
          out->row(r) = x.row(columns_[static_cast<std::size_t>(r)]);
        }
      } else {
        out->middleRows(row, m).noalias() = J.middleRows(row, m) * x;
      }
    }
  }

  bool selection(int task) const { return selection_[static_cast<std::size_t>(task)]; }
  /// The column k of each row of a selection task, indexed by stack row.
  const int* columns() const { return columns_.data(); }

 private:
  int num_tasks_ = 0;
  std::array<int, kMaxTasks + 1> rows_{};
  std::array<bool, kMaxTasks> selection_{};
  std::array<int, kMaxStackDim> columns_{};
};

}  // namespace wbc
