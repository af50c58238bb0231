#pragma once
// HTTP details around httplib's routing (issue 9, item 13): a JSON error that names the cause
// for what httplib refuses by itself (a malformed request line, headers too large or too slow,
// an unknown path), 405 with Allow for a method a known path does not take, and an empty body
// for a request with neither Content-Length nor Transfer-Encoding (RFC 9112, 6.3) instead of
// reading until the read timeout.
#include <string>
#include <utility>
#include <vector>

namespace httplib {
class Server;
struct Response;
}  // namespace httplib

namespace prefpush::http {

// (method, path template) of every route, e.g. ("POST", "/api/v1/duels/{id}/vote").
using RouteTable = std::vector<std::pair<std::string, std::string>>;

// The template a path matches ("/api/v1/campaigns/{id}:remote"), or "" if none.
std::string match_route(const RouteTable& routes, const std::string& path);
// The methods a template takes, as an Allow header value ("GET, POST").
std::string allowed_methods(const RouteTable& routes, const std::string& tmpl);

// Installs the pre-routing check and the error handler.
void install_protocol_handlers(httplib::Server& server, RouteTable routes);

void send_json_error(httplib::Response& res, int status, const std::string& code,
                     const std::string& message);

}  // namespace prefpush::http
