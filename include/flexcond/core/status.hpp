#pragma once
// Status values of the run-time path. The step never throws; it returns one of these and leaves
// the caller's state either advanced (ok, iteration_limit) or untouched (every other value).
#include <string_view>

namespace flexcond {

enum class Status {
  ok,
  singular_matrix,  ///< a factorisation met a zero or negative pivot (dependent constraints, bad mass)
  not_converged,    ///< an iterative step (Newton) did not meet its tolerance
  non_finite,       ///< NaN or Inf in the input state or produced by the step
  step_too_small,   ///< adaptive step control went below h_min
  step_unstable,    ///< an explicit method's step exceeds its stability limit h omega_max
  not_assembled,    ///< the state given violates its constraints beyond the integrator's assembly check
                    ///< (system::assemble makes it consistent)
  invalid_step,     ///< the step size given is not positive and finite
  not_unit_quaternion,  ///< a body's rotation in the state given is not a unit quaternion
  iteration_limit,  ///< the step was finished at its iteration cap without meeting the Newton tolerance
                    ///< (generalized-alpha, Options::accept_iteration_limit): the state is advanced and
                    ///< meets its constraints, its accelerations those of the last iterate
  inconsistent_joint,  ///< a joint's modal Jacobian Ja is not Ca [Phi_k; Psi_k] (a user joint that fills
                       ///< one without the other; system::first_inconsistent_joint names it)
};

constexpr std::string_view to_string(Status s) noexcept {
  switch (s) {
    case Status::ok: return "ok";
    case Status::singular_matrix: return "singular_matrix";
    case Status::not_converged: return "not_converged";
    case Status::non_finite: return "non_finite";
    case Status::step_too_small: return "step_too_small";
    case Status::step_unstable: return "step_unstable";
    case Status::not_assembled: return "not_assembled";
    case Status::invalid_step: return "invalid_step";
    case Status::not_unit_quaternion: return "not_unit_quaternion";
    case Status::iteration_limit: return "iteration_limit";
    case Status::inconsistent_joint: return "inconsistent_joint";
  }
  return "unknown";
}

}  // namespace flexcond
