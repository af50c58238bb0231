#pragma once
// Long analyses go in steps (the learned cost's k + 1 fits, one fit per expert against the
// others, the seeds of BO on the learned cost). Before each step they tell `progress` which one
// begins, so a caller can show how far the run is (the CLI on stderr, the server as events of
// the campaign), and ask `stop` whether to go on (the learned cost's fits ask it inside, at each
// evaluation of the evidence, too): the HTTP routes answer true once the client has left, since
// nobody would read the result.
#include <functional>
#include <string>

#include "core/stop.hpp"

namespace prefpush::analysis {

struct Step {
  std::string stage;  // "learned cost", "experts", "bo"
  int index = 0;      // 1-based: the step that begins
  int count = 0;      // steps of this stage
};

using Stopped = engine::Stopped;  // one type for a stop, asked here or inside an engine fit

struct Watch {
  engine::StopAsked stop;                     // empty: never stop
  std::function<void(const Step&)> progress;  // empty: nobody watches

  // Throws Stopped, naming `what`, if the caller asked to stop.
  void stop_if_asked(const std::string& what) const {
    if (stop && stop()) throw Stopped(what + " stopped");
  }
  // Stops if asked, else tells that the step begins.
  void begin(const Step& step, const std::string& what) const {
    stop_if_asked(what);
    if (progress) progress(step);
  }
};

}  // namespace prefpush::analysis
