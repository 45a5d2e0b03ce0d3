#include "wbc/controller/controller_params.h"

namespace wbc {

const char* ToString(Formulation formulation) {
  switch (formulation) {
    case Formulation::kNullspaceOpspace:
      return "nullspace_opspace";
    case Formulation::kNullspaceJointspace:
      return "nullspace_jointspace";
    case Formulation::kWeighted:
      return "weighted";
    case Formulation::kHierarchical:
      return "hierarchical";
  }
  return "unknown";
}

}  // namespace wbc
