// Argument checks at API boundaries: a broken precondition throws std::invalid_argument
// whose message names the argument and the offending value.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace motif::detail {

[[noreturn]] inline void fail_argument(std::string_view where, std::string_view what, const std::string& detail) {
  std::ostringstream os;
  os << where << ": argument '" << what << "' " << detail;
  throw std::invalid_argument(os.str());
}

template <class T>
std::string describe(const T& value) {
  std::ostringstream os;
  os << value;
  return os.str();
}

/// value must be finite and > 0.
inline void require_positive(std::string_view where, std::string_view what, double value) {
  if (!(value > 0.0) || !std::isfinite(value))
    fail_argument(where, what, "must be finite and positive, got " + describe(value));
}

/// value must be finite and >= 0.
inline void require_non_negative(std::string_view where, std::string_view what, double value) {
  if (!(value >= 0.0) || !std::isfinite(value))
    fail_argument(where, what, "must be finite and non-negative, got " + describe(value));
}

inline void require_at_least(std::string_view where, std::string_view what, long long value, long long minimum) {
  if (value < minimum) fail_argument(where, what, "must be at least " + describe(minimum) + ", got " + describe(value));
}

inline void require_in_range(std::string_view where, std::string_view what, double value, double lo, double hi) {
  if (!(value >= lo && value <= hi))
    fail_argument(where, what, "must lie in [" + describe(lo) + ", " + describe(hi) + "], got " + describe(value));
}

template <class Derived>
void require_finite(std::string_view where, std::string_view what, const Eigen::DenseBase<Derived>& m) {
  // x - x is 0 for finite x and NaN otherwise: one vectorised pass on the common path.
  if (!(m.derived().array() - m.derived().array()).isNaN().any()) [[likely]]
    return;
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      if (!std::isfinite(m(i, j)))
        fail_argument(where, what,
                      "must be finite, but entry (" + describe(i) + ", " + describe(j) + ") is " + describe(m(i, j)));
}

[[noreturn]] inline void fail_size(std::string_view where, std::string_view what, Eigen::Index got,
                                   Eigen::Index expected, std::string_view dimension) {
  fail_argument(where, what,
                "has " + std::string(dimension) + " " + describe(got) + ", expected " + describe(expected));
}

inline void require_size(std::string_view where, std::string_view what, Eigen::Index got, Eigen::Index expected,
                         std::string_view dimension = "size") {
  if (got != expected) [[unlikely]]
    fail_size(where, what, got, expected, dimension);
}

}  // namespace motif::detail
