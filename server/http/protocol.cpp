#include "http/protocol.hpp"

#include <httplib.h>

#include <nlohmann/json.hpp>

#include "http/access_log.hpp"
#include "http/errors.hpp"
#include "http/guarded_server.hpp"
#include "http/security_headers.hpp"

namespace prefpush::http {
namespace {

constexpr std::size_t kHttplibHeaderLine = 8192;  // CPPHTTPLIB_HEADER_MAX_LENGTH of the library

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto slash = s.find('/', start);
    out.push_back(s.substr(start, slash == std::string::npos ? std::string::npos : slash - start));
    if (slash == std::string::npos) return out;
    start = slash + 1;
  }
}

// One segment of a template: literal text, or "{id}" (1-18 digits) with literal text around it.
bool segment_matches(const std::string& tmpl, const std::string& seg) {
  const auto brace = tmpl.find("{id}");
  if (brace == std::string::npos) return tmpl == seg;
  const std::string before = tmpl.substr(0, brace), after = tmpl.substr(brace + 4);
  if (seg.size() <= before.size() + after.size()) return false;
  if (seg.compare(0, before.size(), before) != 0) return false;
  if (seg.compare(seg.size() - after.size(), after.size(), after) != 0) return false;
  const std::size_t digits = seg.size() - before.size() - after.size();
  if (digits > 18) return false;
  for (std::size_t i = before.size(); i < before.size() + digits; ++i)
    if (seg[i] < '0' || seg[i] > '9') return false;
  return true;
}

bool template_matches(const std::string& tmpl, const std::string& path) {
  const auto t = split(tmpl), p = split(path);
  if (t.size() != p.size()) return false;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (!segment_matches(t[i], p[i])) return false;
  return true;
}

bool takes_body(const std::string& method) {
  return method == "POST" || method == "PUT" || method == "PATCH" || method == "DELETE";
}

// The connection closes once this response is written, and the response says so.
void close_after(httplib::Response& res) {
  if (ConnectionState* c = current_connection()) c->close_after = true;
  res.set_header("Connection", "close");
}

// No Content-Length, or one value of 1-18 digits (however often it is repeated).
bool one_plain_length(const httplib::Request& req) {
  const std::size_t n = req.get_header_value_count("Content-Length");
  if (n == 0) return true;
  const std::string first = req.get_header_value("Content-Length", 0);
  if (first.empty() || first.size() > 18 ||
      first.find_first_not_of("0123456789") != std::string::npos)
    return false;
  for (std::size_t i = 1; i < n; ++i)
    if (req.get_header_value("Content-Length", i) != first) return false;
  return true;
}

bool has_body(const httplib::Request& req) {
  return req.has_header("Content-Length") && req.get_header_value("Content-Length") != "0";
}

std::string code_for_status(int status) {
  switch (status) {
    case 400:
      return "bad_request";
    case 404:
      return "not_found";
    case 405:
      return "method_not_allowed";
    case 408:
      return "request_timeout";
    case 411:
      return "length_required";
    case 413:
      return "payload_too_large";
    case 414:
      return "uri_too_long";
    case 416:
      return "range_not_satisfiable";
    case 431:
      return "headers_too_large";
    default:
      return status >= 500 ? "internal" : "error";
  }
}

// An error httplib made itself (its response has no body): the status and a message naming the
// cause, read from what the guarded stream saw of the request.
void describe_error(const httplib::Request& req, httplib::Response& res) {
  ConnectionState* c = current_connection();
  int status = res.status;
  std::string message;
  const bool head_failed = status == 400 && (req.path.empty() || (c && !c->head_complete));
  if (head_failed) close_after(res);  // the rest of the stream is not a request
  if (head_failed && c &&
      (c->head_error == HeadError::too_large || c->longest_line > kHttplibHeaderLine)) {
    status = 431;
    message = "request headers too large (at most 8192 bytes a line, 32 KiB in all)";
  } else if (head_failed && c && c->head_error == HeadError::timeout) {
    status = 408;
    message = "the request head did not arrive in time";
  } else if (status == 400 && req.path.empty()) {
    message = "malformed request line (expected 'METHOD /path HTTP/1.1')";
  } else if (head_failed) {
    message = "malformed request headers";
  } else if (status == 400) {
    close_after(res);  // what is left of a body that failed is not a request
    message =
        "bad request: the body is shorter than its Content-Length, arrived too slowly, or "
        "the method is not supported";
  } else if (status == 404) {
    message = "no such resource";
  } else if (status == 413) {
    close_after(res);  // the body is left unread
    message = "request body too large";
  } else if (status == 414) {
    message = "request URI too long";
  } else {
    message = "HTTP " + std::to_string(status);
  }
  send_json_error(res, status, code_for_status(status), message);
  // httplib makes some errors (414, 431) before the default headers are set.
  for (const auto& [name, value] : security_headers())
    if (!res.has_header(name)) res.set_header(name, value);
}

}  // namespace

std::string match_route(const RouteTable& routes, const std::string& path) {
  for (const auto& [method, tmpl] : routes)
    if (template_matches(tmpl, path)) return tmpl;
  return "";
}

std::string allowed_methods(const RouteTable& routes, const std::string& tmpl) {
  std::string allow;
  for (const auto& [method, t] : routes)
    if (t == tmpl && allow.find(method) == std::string::npos)
      allow += (allow.empty() ? "" : ", ") + method;
  return allow;
}

void send_json_error(httplib::Response& res, int status, const std::string& code,
                     const std::string& message) {
  res.status = status;
  res.set_content(error_body(code, message), "application/json");
}

void install_protocol_handlers(httplib::Server& server, RouteTable routes) {
  server.set_pre_routing_handler([routes = std::move(routes)](const httplib::Request& creq,
                                                              httplib::Response& res) {
    // httplib passes its own (mutable) request as const; the missing length is filled in here,
    // before it would read a body that never comes.
    auto& req = const_cast<httplib::Request&>(creq);
    // Answers are whole: httplib cut any answer to the ranges asked for, a JSON document into
    // invalid JSON under 200, and built a part for each of 2,500 ranges "0-" (320 MB from the
    // 128 KB openapi.json). Ignoring Range is what RFC 9110 allows a server (first, so
    // the error answers below are whole too; httplib itself answers a Range it cannot parse 416).
    req.ranges.clear();
    req.headers.erase("Range");
    if (req.has_header("Transfer-Encoding")) {
      // httplib buffers a chunked body whole, past the body limit and before any token is
      // checked (300 MiB from a client without one), and a bad chunk left the rest of the stream
      // to be read as the next request. The API's bodies are small JSON documents with a length.
      close_after(res);
      send_json_error(res, 411, "length_required",
                      "a request body needs a Content-Length (chunked transfer is not taken)");
      return httplib::Server::HandlerResponse::Handled;
    }
    if (!one_plain_length(req)) {
      // httplib reads "abc" as 0 and "1e3" as 1, and takes the first of two lengths where a
      // proxy in front may take the last: the two would split the stream into different
      // requests (request smuggling).
      close_after(res);
      send_json_error(res, 400, "bad_request",
                      "Content-Length must be one decimal number (given once, or repeated equal)");
      return httplib::Server::HandlerResponse::Handled;
    }
    if (req.has_header("Content-Encoding") &&
        req.get_header_value("Content-Encoding") != "identity") {
      // httplib unpacks a compressed body whole, past the body limit and before any token is
      // checked (2 GB of zeros from 1.9 MB of gzip); the API's bodies are small JSON documents.
      close_after(res);  // the body is left unread
      send_json_error(res, 415, "unsupported_media_type",
                      "request bodies are not taken compressed (Content-Encoding)");
      return httplib::Server::HandlerResponse::Handled;
    }
    const std::string type = req.get_header_value("Content-Type");
    if (type.rfind("multipart/", 0) == 0) {
      close_after(res);  // the body is left unread
      send_json_error(res, 415, "unsupported_media_type", "request bodies are JSON");
      return httplib::Server::HandlerResponse::Handled;
    }
    if (type.rfind("application/x-www-form-urlencoded", 0) == 0) {
      // curl -d's default type: httplib would parse such a body as a form and refuse one over
      // 8 KiB; the body is read as the JSON it is.
      req.headers.erase("Content-Type");
      req.headers.emplace("Content-Type", "application/json");
    }
    if (takes_body(req.method) && !req.has_header("Content-Length"))
      req.headers.emplace("Content-Length", "0");
    RequestTrace& trace = request_trace();
    trace = RequestTrace{};
    trace.route = match_route(routes, req.path);
    if (trace.route.empty()) return httplib::Server::HandlerResponse::Unhandled;
    const std::string method = req.method == "HEAD" ? "GET" : req.method;
    const std::string allow = allowed_methods(routes, trace.route);
    bool allowed = false;
    for (const auto& [m, t] : routes) allowed = allowed || (t == trace.route && m == method);
    if (allowed) return httplib::Server::HandlerResponse::Unhandled;
    res.set_header("Allow", allow);
    send_json_error(res, 405, "method_not_allowed",
                    req.method + " is not allowed on " + trace.route + " (allowed: " + allow + ")");
    if (has_body(req)) close_after(res);  // the body is left unread
    return httplib::Server::HandlerResponse::Handled;
  });
  // Every error answer carries the JSON error body, also those httplib makes itself.
  server.set_error_handler(
      httplib::Server::HandlerWithResponse([](const httplib::Request& req, httplib::Response& res) {
        if (res.body.empty()) describe_error(req, res);
        return httplib::Server::HandlerResponse::Handled;
      }));
}

}  // namespace prefpush::http
