// The message of the std::invalid_argument that a call throws ("" if none), for tests that
// check what an error says.
#pragma once

#include <stdexcept>
#include <string>

namespace motif::test {

template <class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace motif::test
