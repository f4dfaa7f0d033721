// Iteration callbacks, shared by STOMP, CHOMP and PI2 (docs/concepts.md "Callback").
#pragma once

#include <tuple>
#include <type_traits>

#include "motif/core/status.hpp"

namespace motif {

/// The default callback: never stops a run.
struct NoCallback {
  template <class Info>
  constexpr Control operator()(const Info&) const noexcept {
    return Control::Continue;
  }
};

/// Callbacks. A callback is either callable with the iteration's info (returning Control, or
/// void for Continue), or an object with any of
///   void begin(const IterationInfo<Dof>&)      before the first iteration (iteration 0)
///   Control iteration(const IterationInfo<Dof>&)  after every iteration (or void)
///   void end(const Result<Dof>&)               once the run has ended
/// Several are combined with callbacks(a, b, ...): each sees every event, and the run stops
/// when any asks to.
template <class... C>
struct CallbackList {
  std::tuple<C...> items;
};
template <class... C>
CallbackList<C&...> callbacks(C&... c) {
  return {std::tuple<C&...>(c...)};
}

namespace detail {

template <class C, class Info>
void callback_begin(C& c, const Info& info) {
  if constexpr (requires { c.begin(info); }) c.begin(info);
}
template <class C, class Info>
Control callback_iteration(C& c, const Info& info) {
  if constexpr (requires { c.iteration(info); }) {
    if constexpr (std::is_void_v<decltype(c.iteration(info))>)
      return c.iteration(info), Control::Continue;
    else
      return c.iteration(info);
  } else if constexpr (requires { c(info); }) {
    if constexpr (std::is_void_v<decltype(c(info))>)
      return c(info), Control::Continue;
    else
      return c(info);
  } else {
    return Control::Continue;
  }
}
template <class C, class R>
void callback_end(C& c, const R& result) {
  if constexpr (requires { c.end(result); }) c.end(result);
}
template <class... C, class Info>
void callback_begin(CallbackList<C...>& list, const Info& info) {
  std::apply([&](auto&... c) { (callback_begin(c, info), ...); }, list.items);
}
template <class... C, class Info>
Control callback_iteration(CallbackList<C...>& list, const Info& info) {
  bool stop = false;
  std::apply([&](auto&... c) { ((stop = callback_iteration(c, info) == Control::Stop || stop), ...); }, list.items);
  return stop ? Control::Stop : Control::Continue;
}
template <class... C, class R>
void callback_end(CallbackList<C...>& list, const R& result) {
  std::apply([&](auto&... c) { (callback_end(c, result), ...); }, list.items);
}

}  // namespace detail
}  // namespace motif
