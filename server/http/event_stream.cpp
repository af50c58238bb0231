// Eigen (through the campaign headers) before httplib.h: see request_parsing.cpp.
#include "http/event_stream.hpp"

#include <httplib.h>

#include <memory>

#include "campaign/access.hpp"
#include "http/errors.hpp"
#include "text/whole_number.hpp"

namespace prefpush::http {

void stream_events(Call& call, campaign::EventHub& hub, std::int64_t campaign_id,
                   std::shared_ptr<void> lease, std::function<bool()> still_valid) {
  auto last = std::make_shared<std::uint64_t>(hub.last_id());
  // Two different values would leave the replay to whichever one was read (a probe).
  for (std::size_t i = 1; i < call.req.get_header_value_count("Last-Event-ID"); ++i)
    if (call.req.get_header_value("Last-Event-ID", i) != call.req.get_header_value("Last-Event-ID"))
      throw bad_request("Last-Event-ID: given twice with different values");
  const std::string hdr = call.req.get_header_value("Last-Event-ID");
  if (!hdr.empty()) {
    std::uint64_t seen = 0;
    if (!text::parse_whole(hdr, seen)) throw bad_request("Last-Event-ID: must be an event id");
    *last = hub.resume_after(seen);
  }
  campaign::EventHub* h = &hub;
  const std::int64_t viewer = call.caller.id;
  const bool remote = campaign::is_remote(call.caller);
  call.res.set_header("Cache-Control", "no-cache");
  call.res.set_header("X-Accel-Buffering", "no");  // nginx: do not buffer the stream
  call.res.set_chunked_content_provider(
      "text/event-stream",
      [h, campaign_id, last, lease, viewer, remote, still_valid = std::move(still_valid)](
          size_t offset, httplib::DataSink& sink) {
        if (offset == 0) {
          const std::string hello = "retry: 2000\n: connected\n\n";
          if (!sink.write(hello.data(), hello.size())) return false;
        }
        if (!sink.is_writable() || h->is_shut_down()) return false;
        const auto events = h->wait(campaign_id, *last, std::chrono::seconds(15));
        if (h->is_shut_down()) {
          sink.done();
          return true;
        }
        if (still_valid && !still_valid()) return false;  // revoked: no more events for it
        std::string out;
        for (const auto& e : events) {
          *last = e.id;
          if (!e.visible_to(viewer, remote)) continue;
          out +=
              "id: " + std::to_string(e.id) + "\nevent: " + e.type + "\ndata: " + e.data + "\n\n";
        }
        if (out.empty()) {
          // Events none of which this viewer sees: nothing, as if none had come. A keep-alive at
          // once told a remote expert when the lab voted (an attack probe).
          if (!events.empty()) return true;
          out = ": keep-alive\n\n";  // 15 s without an event
        }
        return sink.write(out.data(), out.size());
      });
}

}  // namespace prefpush::http
