#include "daqp_qp.hpp"

#include <chrono>
#include <cstdlib>

extern "C" {
#include "utils.h"  // daqp_update_ldp
}

namespace footfall {

void DaqpWorkspace::reset() {
  if (work_ != nullptr) {
    free_daqp_workspace(work_);
    free_daqp_ldp(work_);
    std::free(work_);
    work_ = nullptr;
  }
  solved_ = false;
}

QpOutcome DaqpWorkspace::solve(const Ref<Matrix>& H, const Ref<Vector>& f,
                               const Ref<Vector>& lower, const Ref<Vector>& upper,
                               const Ref<Matrix>& A, const Ref<Vector>& a_lower,
                               const Ref<Vector>& a_upper) {
  const auto start = std::chrono::steady_clock::now();
  H_ = H;
  A_ = A;
  return solve_loaded(f, lower, upper, a_lower, a_upper, start);
}

QpOutcome DaqpWorkspace::solve(QpMatrices& problem) {
  const auto start = std::chrono::steady_clock::now();
  H_.swap(problem.H);
  A_.swap(problem.A);
  return solve_loaded(problem.f, problem.lower, problem.upper, problem.a_lower, problem.a_upper,
                      start);
}

QpOutcome DaqpWorkspace::solve_loaded(const Ref<Vector>& f, const Ref<Vector>& lower,
                                      const Ref<Vector>& upper, const Ref<Vector>& a_lower,
                                      const Ref<Vector>& a_upper,
                                      std::chrono::steady_clock::time_point start) {
  const Eigen::Index n = H_.rows(), m_general = A_.rows(), m = n + m_general;
  if (H_.cols() != n || f.size() != n || lower.size() != n || upper.size() != n ||
      (m_general > 0 && A_.cols() != n) || a_lower.size() != m_general ||
      a_upper.size() != m_general)
    throw InvalidInput("QP matrices of inconsistent sizes");
  // DAQP's workspace holds the dimensions it was set up for: others start it afresh.
  const bool fresh = work_ == nullptr || problem_.n != n || problem_.m != m;
  f_ = -f;  // DAQP minimises ½ xᵀHx + fᵀx
  upper_.resize(m);
  lower_.resize(m);
  upper_ << upper, a_upper;  // the first n constraints bound u itself
  lower_ << lower, a_lower;
  int flag;
  if (fresh) {
    reset();
    x_.resize(n);
    lambda_.resize(m);
    sense_.assign(static_cast<std::size_t>(m), 0);
    problem_ = DAQPProblem{};
    problem_.n = static_cast<int>(n);
    problem_.m = static_cast<int>(m);
    problem_.ms = static_cast<int>(n);
    problem_.sense = sense_.data();
    work_ = static_cast<DAQPWorkspace*>(std::calloc(1, sizeof(DAQPWorkspace)));
  }
  problem_.H = H_.data();
  problem_.f = f_.data();
  problem_.A = m_general > 0 ? A_.data() : nullptr;
  problem_.bupper = upper_.data();
  problem_.blower = lower_.data();
  if (fresh) {
    flag = setup_daqp(&problem_, work_, nullptr);
  } else {
    // The working set of the last solve is DAQP's own sense: handed back, it is kept.
    problem_.sense = solved_ ? work_->sense : sense_.data();
    flag = daqp_update_ldp(DAQP_UPDATE_Rinv | DAQP_UPDATE_M | DAQP_UPDATE_v | DAQP_UPDATE_d |
                               DAQP_UPDATE_sense,
                           work_, &problem_);
  }
  auto seconds = [&start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  if (flag < 0) {
    reset();
    return {flag, Vector(), 0, seconds()};
  }
  DAQPResult result{};
  result.x = x_.data();
  result.lam = lambda_.data();
  daqp_solve(&result, work_);
  solved_ = true;
  if (result.exitflag < 1) return {result.exitflag, Vector(), result.iter, seconds()};
  return {result.exitflag, x_, result.iter, seconds()};
}

}  // namespace footfall
