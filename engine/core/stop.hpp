#pragma once
// A long computation its caller no longer wants (a closed page) asks `stop` as it goes, and
// throws Stopped when it answers true: there is no result.
#include <functional>
#include <stdexcept>

namespace prefpush::engine {

using StopAsked = std::function<bool()>;  // empty: never stop

struct Stopped : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace prefpush::engine
