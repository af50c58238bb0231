// Eigen (through the campaign headers) before httplib.h: see request_parsing.cpp.
#include "http/router.hpp"

#include <httplib.h>

#include <algorithm>
#include <cctype>
#include <set>
#include <string_view>

#include "campaign/errors.hpp"
#include "core/message_text.hpp"
#include "http/access_log.hpp"
#include "http/bearer.hpp"
#include "http/errors.hpp"
#include "http/openapi.hpp"

namespace prefpush::http {
namespace {

using nlohmann::json;

// "/api/v1/duels/{id}/vote" -> "/api/v1/duels/(\d+)/vote" (regex specials escaped).
std::string to_regex(const std::string& tmpl) {
  std::string out;
  for (std::size_t i = 0; i < tmpl.size(); ++i) {
    if (tmpl.compare(i, 4, "{id}") == 0) {
      out += "(\\d{1,18})";
      i += 3;
      continue;
    }
    const char ch = tmpl[i];
    if (std::string(".^$|()[]*+?\\{}").find(ch) != std::string::npos) out += '\\';
    out += ch;
  }
  return out;
}

int status_of(campaign::ErrorKind k) {
  switch (k) {
    case campaign::ErrorKind::invalid:
      return 400;
    case campaign::ErrorKind::forbidden:
      return 403;
    case campaign::ErrorKind::not_found:
      return 404;
    case campaign::ErrorKind::conflict:
      return 409;
  }
  return 500;
}

// The query parameters the API description gives a route: the one list the server takes
// (a misspelt ?trajectory= on a duel was ignored, and of a key given twice the first won).
std::set<std::string> query_keys(const std::string& method, const std::string& tmpl) {
  static const json doc = json::parse(openapi_document());
  std::set<std::string> keys;
  auto take = [&](const json& params) {
    for (const auto& p : params)
      if (p.is_object() && p.value("in", "") == "query") keys.insert(p.value("name", ""));
  };
  const auto path = doc["paths"].find(tmpl);
  if (path == doc["paths"].end()) return keys;
  if (path->contains("parameters")) take((*path)["parameters"]);
  std::string m = method;
  for (char& ch : m) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (path->contains(m) && (*path)[m].contains("parameters")) take((*path)[m]["parameters"]);
  return keys;
}

void check_query(const httplib::Request& req, const std::set<std::string>& keys,
                 const std::string& tmpl) {
  // httplib keeps one of two identical "key=value" pairs, so req.params cannot tell
  // ?folds=5&folds=5 from ?folds=5, reads a value after the last '=' (?folds=abc=3 and
  // ?folds=9;folds=3 as folds=3) and takes ?=folds for a key: the raw query tells them all
  // (attack probes).
  const auto q = req.target.find('?');
  if (q != std::string::npos) {
    std::set<std::string_view> seen;
    std::string_view rest = std::string_view(req.target).substr(q + 1);
    while (!rest.empty()) {
      const auto end = rest.find('&');
      const std::string_view pair = rest.substr(0, end);
      const std::string key = engine::excerpt(pair.substr(0, pair.find('=')));
      if (!pair.empty() && pair.front() == '=')
        throw bad_request("a query parameter has no name: '" + engine::excerpt(pair) + "'");
      if (std::count(pair.begin(), pair.end(), '=') > 1)
        throw bad_request("query parameter '" + key + "': a value holds '=' (write it %3D)");
      if (!pair.empty() && !seen.insert(pair).second)
        throw bad_request("query parameter '" + key + "' is given more than once");
      rest = end == std::string_view::npos ? std::string_view() : rest.substr(end + 1);
    }
  }
  for (auto it = req.params.begin(); it != req.params.end(); ++it) {
    // %00 decodes to a NUL, which would cut the message that names the key or value.
    if (it->first.find('\0') != std::string::npos || it->second.find('\0') != std::string::npos)
      throw bad_request("query parameter '" + engine::excerpt(it->first) +
                        "': holds a NUL character (%00)");
    if (!keys.count(it->first)) {
      std::string known;
      for (const auto& k : keys) known += (known.empty() ? "" : ", ") + k;
      // The key is the client's: at most 64 bytes of it go back in the message.
      throw bad_request("unknown query parameter '" + engine::excerpt(it->first) + "' on " + tmpl +
                        " (it takes " + (known.empty() ? std::string("none") : known) + ")");
    }
    if (req.params.count(it->first) > 1)
      throw bad_request("query parameter '" + it->first + "' is given more than once");
  }
}

bool allowed(Access access, const std::string& role) {
  switch (access) {
    case Access::public_route:
    case Access::any_expert:
      return true;
    case Access::staff:
      return role == "admin" || role == "expert";
    case Access::admin:
      return role == "admin";
  }
  return false;
}

}  // namespace

void send_json(httplib::Response& res, int status, const json& body) {
  res.status = status;
  res.set_content(json_text(body), kJsonType);
}

void send_error(httplib::Response& res, int status, const std::string& code,
                const std::string& message) {
  res.status = status;
  res.set_content(error_body(code, message), kJsonType);
}

std::string code_for_status(int status) {
  switch (status) {
    case 400:
      return "invalid_argument";
    case 401:
      return "unauthenticated";
    case 403:
      return "permission_denied";
    case 404:
      return "not_found";
    case 405:
      return "method_not_allowed";
    case 409:
      return "conflict";
    case 413:
      return "payload_too_large";
    case 414:
      return "uri_too_long";
    default:
      return status >= 500 ? "internal" : "error";
  }
}

void Router::add(const std::string& method, const std::string& tmpl, Access access, Handler h) {
  routes_.push_back(RouteInfo{method, tmpl});
  campaign::Experts* experts = &experts_;
  auto wrapped = [experts, access, h, tmpl, keys = query_keys(method, tmpl)](
                     const httplib::Request& req, httplib::Response& res) {
    try {
      check_query(req, keys, tmpl);
      Call call{req, res, {}, {}, {}};
      for (std::size_t i = 1; i < req.matches.size(); ++i) {
        try {
          call.ids.push_back(std::stoll(req.matches[i].str()));
        } catch (const std::exception&) {
          throw not_found("no such resource");
        }
      }
      if (access != Access::public_route) {
        // Two would leave the caller to whichever one was read (an attack probe).
        if (req.get_header_value_count("Authorization") > 1)
          throw bad_request("Authorization: given more than once");
        std::string token = bearer_token(req.get_header_value("Authorization")).value_or("");
        // EventSource cannot set headers: the event stream also takes ?access_token=.
        if (token.empty() && tmpl.size() > 7 && tmpl.substr(tmpl.size() - 7) == "/events")
          token = req.get_param_value("access_token");
        if (token.empty()) throw unauthorized("missing bearer token (Authorization: Bearer ...)");
        auto e = experts->authenticate(token);
        if (!e) throw unauthorized("invalid or revoked token");
        if (!allowed(access, e->role))
          throw forbidden("role '" + e->role + "' may not call " + req.method + " " + tmpl);
        call.caller = *e;
        call.token = std::move(token);
        request_trace().expert_id = e->id;
      }
      h(call);
    } catch (const ApiError& e) {
      send_error(res, e.status(), e.code(), e.what());
    } catch (const campaign::DomainError& e) {
      const int status = status_of(e.kind());
      send_error(res, status, code_for_status(status), e.what());
    } catch (const std::invalid_argument& e) {
      send_error(res, 400, "invalid_argument", e.what());
    } catch (const json::exception& e) {
      send_error(res, 400, "invalid_argument", e.what());
    } catch (const std::exception& e) {
      send_error(res, 500, "internal", e.what());  // the access log keeps the cause
    }
  };
  const std::string re = to_regex(tmpl);
  if (method == "GET") server_.Get(re, wrapped);
  if (method == "POST") server_.Post(re, wrapped);
  if (method == "DELETE") server_.Delete(re, wrapped);
}

}  // namespace prefpush::http
