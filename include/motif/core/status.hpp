// Outcomes of motif's algorithms. Algorithms never throw for an outcome; they report it.
#pragma once

#include <string_view>

namespace motif {

enum class Status {
  NotRun,            ///< no run has produced this result yet (every result type's default)
  Converged,         ///< the cost stopped improving by more than the tolerance
  MaxIterations,     ///< the iteration budget was used up
  Cancelled,         ///< the user's callback asked to stop
  NonFinite,         ///< the cost (or its gradient) returned NaN or infinity
  Infeasible,        ///< the problem has no valid solution (e.g. start in collision)
  LineSearchFailed,  ///< a line search found no decrease (OWL-QN): the point may not be optimal
};

constexpr std::string_view to_string(Status s) noexcept {
  switch (s) {
    case Status::NotRun:
      return "NotRun";
    case Status::Converged:
      return "Converged";
    case Status::MaxIterations:
      return "MaxIterations";
    case Status::Cancelled:
      return "Cancelled";
    case Status::NonFinite:
      return "NonFinite";
    case Status::Infeasible:
      return "Infeasible";
    case Status::LineSearchFailed:
      return "LineSearchFailed";
  }
  return "Unknown";
}

/// What an iteration callback answers.
enum class Control { Continue, Stop };

}  // namespace motif
