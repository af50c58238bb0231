#include "pusher/episode.hpp"

namespace prefpush::hw {

const char* to_string(EpisodeStatus s) {
  switch (s) {
    case EpisodeStatus::success:
      return "success";
    case EpisodeStatus::timeout:
      return "timeout";
    case EpisodeStatus::out_of_bounds:
      return "out_of_bounds";
    case EpisodeStatus::contact_lost:
      return "contact_lost";
    case EpisodeStatus::safety_stop:
      return "safety_stop";
  }
  return "?";
}

}  // namespace prefpush::hw
