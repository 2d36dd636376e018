#pragma once
#include <vector>

#include "fluidbed/cfd/linear/stencil7.hpp"

namespace fluidbed {

// BiCGSTAB with point-Jacobi preconditioning, for the (non-symmetric, upwinded) momentum systems.
class JacobiBicgstab {
 public:
  SolveStats solve(const Stencil7& a, std::vector<double>& x, double tolerance, int max_iterations);

 private:
  std::vector<double> r_, r0_, p_, v_, s_, t_, ph_, sh_, dinv_, partial_;
};

}  // namespace fluidbed
