#pragma once
// Long analyses (the learned cost's k + 1 fits, BO on it) ask `stop` between their steps: the
// HTTP routes answer true once the client has left, since nobody would read the result.
#include <functional>
#include <stdexcept>
#include <string>

namespace prefpush::analysis {

using StopAsked = std::function<bool()>;  // empty: never stop

struct Stopped : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline void stop_if_asked(const StopAsked& stop, const std::string& what) {
  if (stop && stop()) throw Stopped(what + " stopped");
}

}  // namespace prefpush::analysis
