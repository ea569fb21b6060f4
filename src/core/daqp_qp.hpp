// A warm-started DAQP workspace for the whole-body QP (thesis (4.30)–(4.31)).
#pragma once

#include <chrono>

#include "wbc.hpp"

extern "C" {
#include "api.h"
}

namespace footfall {

struct QpOutcome {
  int exitflag;      // DAQP's: ≥ 1 solved; < 0 failed (setup, update or solve)
  Vector u;          // the solution; empty unless solved
  int iterations;    // active-set iterations of the solve
  double seconds;    // wall time of the update (or setup) and solve [s]
};

// min ½ uᵀHu − fᵀu  s.t.  lower ≤ u ≤ upper,  a_lower ≤ A u ≤ a_upper.
//
// One DAQP workspace is kept while the dimensions stay the same: each solve writes the new
// data into it, refactorises H and starts from the previous working set.
class DaqpWorkspace {
 public:
  DaqpWorkspace() = default;
  DaqpWorkspace(const DaqpWorkspace&) = delete;
  DaqpWorkspace& operator=(const DaqpWorkspace&) = delete;
  ~DaqpWorkspace() { reset(); }

  QpOutcome solve(const Ref<Matrix>& H, const Ref<Vector>& f, const Ref<Vector>& lower,
                  const Ref<Vector>& upper, const Ref<Matrix>& A, const Ref<Vector>& a_lower,
                  const Ref<Vector>& a_upper);
  // The same for a problem whose H and A it takes, handing back its previous buffers in
  // their place (of the same sizes while the dimensions stay: a builder reuses them).
  QpOutcome solve(QpMatrices& problem);
  void reset();  // the next solve starts cold

 private:
  // The solve of the problem whose H_ and A_ are in place (``start``: when it began).
  QpOutcome solve_loaded(const Ref<Vector>& f, const Ref<Vector>& lower, const Ref<Vector>& upper,
                         const Ref<Vector>& a_lower, const Ref<Vector>& a_upper,
                         std::chrono::steady_clock::time_point start);

  DAQPWorkspace* work_ = nullptr;
  DAQPProblem problem_{};
  bool solved_ = false;  // DAQP's working set is current
  Matrix H_, A_;         // DAQP reads the problem from these buffers
  Vector f_, upper_, lower_, x_, lambda_;
  std::vector<int> sense_;
};

}  // namespace footfall
