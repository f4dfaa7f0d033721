// A learned foothold model on disk: the weights of a LinearFootholdScorer and the templates
// they keep (an L1 fit zeroes most of the 946; only templates with a non-zero weight in the
// front or the hind model are written), so the foothold experiment's model can drive the
// planner. A plain text format, one number per token, full precision:
//
//   motif-foothold-model 1
//   scales <9 numbers: small, medium, large as (resolution, offset x, offset y)>
//   templates <s> <m> <l>    the kept counts per scale
//   h <h_small> <h_medium> <h_large>
//   <s rows of 64 heights> <m rows of 81> <l rows of 96>
//   front <26 + 27 + s + m + l weights>
//   hind  <the same>
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <istream>
#include <limits>
#include <ostream>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "motif/core/check.hpp"
#include "motif/locomotion/foothold_scorer.hpp"

namespace motif {

namespace detail {

template <class Set>
Set kept_rows(const Set& set, const std::vector<Index>& keep) {
  typename Set::Centres c(static_cast<Index>(keep.size()), set.centres().cols());
  for (std::size_t k = 0; k < keep.size(); ++k) c.row(static_cast<Index>(k)) = set.centres().row(keep[k]);
  return keep.empty() ? Set(typename Set::Centres(0, set.centres().cols()), set.h()) : Set(c, set.h());
}

inline void expect_token(std::istream& in, std::string_view token) {
  std::string got;
  if (!(in >> got) || got != token)
    fail_argument("motif::load_foothold_model", "in", "expected '" + std::string(token) + "', got '" + got + "'");
}

inline double read_number(std::istream& in) {
  double v = 0.0;
  if (!(in >> v) || !std::isfinite(v)) fail_argument("motif::load_foothold_model", "in", "has a missing or bad number");
  return v;
}

}  // namespace detail

/// Writes the model of `front` and `hind` (FootholdLayout over `lib`) with only the kept templates.
inline void save_foothold_model(std::ostream& out, const FootholdScales& scales, const TemplateLibrary& lib,
                                const Eigen::VectorXd& front, const Eigen::VectorXd& hind) {
  constexpr std::string_view where = "motif::save_foothold_model";
  const FootholdLayout layout = layout_of(lib);
  detail::require_size(where, "front", front.size(), layout.size());
  detail::require_size(where, "hind", hind.size(), layout.size());
  detail::require_finite(where, "front", front);
  detail::require_finite(where, "hind", hind);
  std::vector<Index> keep[3];
  const Index counts[3] = {layout.templates_small, layout.templates_medium, layout.templates_large};
  Index at = FootholdLayout::templates;
  std::vector<Index> columns;  // the weights' columns written, in order
  for (Index j = 0; j < FootholdLayout::templates; ++j) columns.push_back(j);
  for (int s = 0; s < 3; ++s) {
    for (Index k = 0; k < counts[s]; ++k)
      if (front(at + k) != 0.0 || hind(at + k) != 0.0) keep[s].push_back(k), columns.push_back(at + k);
    at += counts[s];
  }
  const auto sm = detail::kept_rows(lib.small, keep[0]);
  const auto md = detail::kept_rows(lib.medium, keep[1]);
  const auto lg = detail::kept_rows(lib.large, keep[2]);
  out.precision(17);
  out << "motif-foothold-model 1\nscales";
  const auto grid = [&](const auto& g) {
    out << ' ' << g.resolution() << ' ' << g.offset().x() << ' ' << g.offset().y();
  };
  grid(scales.small);
  grid(scales.medium);
  grid(scales.large);
  out << "\ntemplates " << sm.size() << ' ' << md.size() << ' ' << lg.size() << "\nh " << lib.small.h() << ' '
      << lib.medium.h() << ' ' << lib.large.h() << '\n';
  const auto rows = [&](const auto& set) {
    for (Index k = 0; k < set.size(); ++k) {
      for (Index j = 0; j < set.centres().cols(); ++j) out << (j ? " " : "") << set.centres()(k, j);
      out << '\n';
    }
  };
  rows(sm);
  rows(md);
  rows(lg);
  for (const auto& [name, w] : {std::pair<const char*, const Eigen::VectorXd*>{"front", &front}, {"hind", &hind}}) {
    out << name;
    for (Index c : columns) out << ' ' << (*w)(c);
    out << '\n';
  }
}

/// Reads a model written by save_foothold_model: the scorer with the kept templates.
inline LinearFootholdScorer load_foothold_model(std::istream& in) {
  constexpr std::string_view where = "motif::load_foothold_model";
  detail::expect_token(in, "motif-foothold-model");
  if (detail::read_number(in) != 1.0) detail::fail_argument(where, "in", "has an unknown version");
  detail::expect_token(in, "scales");
  double spec[9];
  for (double& v : spec) v = detail::read_number(in);
  using S = FootholdScales;
  const auto grid = [&](auto tag, int k) {
    using G = decltype(tag);
    const double r = spec[3 * k];
    return G(G::nx * r, G::ny * r, r, Eigen::Vector2d(spec[3 * k + 1], spec[3 * k + 2]));
  };
  const FootholdScales scales{grid(S::Small(0.024, 0.024, 0.003), 0), grid(S::Medium(0.054, 0.054, 0.006), 1),
                              grid(S::Large(0.144, 0.054, 0.009), 2)};
  detail::expect_token(in, "templates");
  Index n[3];
  for (Index& v : n) {
    const double c = detail::read_number(in);
    if (c < 0 || c != std::floor(c) || c > 1e6) detail::fail_argument(where, "in", "has a bad template count");
    v = static_cast<Index>(c);
  }
  detail::expect_token(in, "h");
  double h[3];
  for (double& v : h) v = detail::read_number(in);
  TemplateLibrary lib;
  const auto read_set = [&](auto& set, Index count, double hs) {
    using Set = std::decay_t<decltype(set)>;
    typename Set::Centres c(count, Set::Centres::ColsAtCompileTime);
    for (Index k = 0; k < count; ++k)
      for (Index j = 0; j < c.cols(); ++j) c(k, j) = detail::read_number(in);
    set = Set(std::move(c), hs);
  };
  read_set(lib.small, n[0], h[0]);
  read_set(lib.medium, n[1], h[1]);
  read_set(lib.large, n[2], h[2]);
  const Index width = layout_of(lib).size();
  Eigen::VectorXd w[2];
  const char* names[2] = {"front", "hind"};
  for (int k = 0; k < 2; ++k) {
    detail::expect_token(in, names[k]);
    w[k].resize(width);
    for (Index j = 0; j < width; ++j) w[k](j) = detail::read_number(in);
  }
  return LinearFootholdScorer(scales, std::move(lib), std::move(w[0]), std::move(w[1]));
}

}  // namespace motif
