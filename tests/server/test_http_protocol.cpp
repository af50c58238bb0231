// HTTP protocol details (issue 9, item 13): the bearer scheme is case-insensitive, a malformed
// request line or oversized headers get a JSON 400/431 that names the cause (also on a GET), a
// method a known path does not take gets 405 with Allow, and a POST without body on a route that
// takes none is answered at once.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "http/bearer.hpp"
#include "http/protocol.hpp"
#include "raw_http.hpp"
#include "test_support.hpp"

using namespace prefpush;
using test::json;
using test::RawSocket;

namespace {

class HttpProtocol : public ::testing::Test {
 protected:
  test::TestServer srv;

  std::string exchange(const std::string& request) {
    RawSocket s(srv.port);
    EXPECT_TRUE(s.ok());
    EXPECT_TRUE(s.send(request));
    return s.read_response();
  }
  std::string get_me(const std::string& authorization) {
    return exchange("GET /api/v1/me HTTP/1.1\r\nHost: x\r\nAuthorization: " + authorization +
                    "\r\nConnection: close\r\n\r\n");
  }
  std::int64_t none_campaign() {
    auto c = srv.client();
    json body = {{"name", "p"},
                 {"backend", "none"},
                 {"method", "random"},
                 {"space", json::array({{{"name", "x"}, {"low", 0.0}, {"high", 1.0}}})},
                 {"init_duels", 1},
                 {"budget", 3},
                 {"seed", 1}};
    auto r = c.post("/api/v1/campaigns", srv.admin, body);
    EXPECT_EQ(r.status, 201) << r.text;
    return r.body.value("id", std::int64_t{0});
  }
};

json error_body(const std::string& response) {
  const json j = json::parse(test::body_of(response), nullptr, false);
  EXPECT_TRUE(j.is_object() && j.contains("error")) << response;
  return j.is_object() && j.contains("error") ? j["error"] : json::object();
}

// A request whose body the server refuses unread: its head alone gets the answer (no body is
// sent, so an answer that waited for one never comes), whole, and the connection closes.
void expect_refused_unread(RawSocket& s, const std::string& head, int status,
                           const std::string& code) {
  ASSERT_TRUE(s.ok());
  ASSERT_TRUE(s.send(head));
  const std::string r = s.read_response();
  EXPECT_EQ(test::status_of(r), status) << r;
  EXPECT_EQ(error_body(r).value("code", ""), code);  // whole JSON, whatever Range asked
  EXPECT_EQ(test::header_of(r, "Connection"), "close") << r;
}

}  // namespace

TEST_F(HttpProtocol, BearerSchemeIsCaseInsensitiveAndToleratesExtraSpaces) {
  for (const std::string& h : std::vector<std::string>{
           "Bearer " + srv.admin, "bearer " + srv.admin, "BEARER " + srv.admin,
           "Bearer   " + srv.admin, "  Bearer " + srv.admin + "  ", "Bearer\t" + srv.admin}) {
    const std::string r = get_me(h);
    EXPECT_EQ(test::status_of(r), 200) << "'" << h << "'\n" << r;
  }
  for (const std::string& h :
       std::vector<std::string>{"Basic " + srv.admin, "Bearer", "Bearer ", "Bearer" + srv.admin,
                                "Bearer " + srv.admin + " extra", "Token " + srv.admin}) {
    const std::string r = get_me(h);
    EXPECT_EQ(test::status_of(r), 401) << "'" << h << "'\n" << r;
    EXPECT_EQ(error_body(r).value("code", ""), "unauthenticated") << r;
  }
}

TEST_F(HttpProtocol, GarbageRequestLineGetsAJsonBadRequestNamingIt) {
  for (const char* line : {"GARBAGE\r\n\r\n", "GET\r\n\r\n", "GET / HTTP/1.1 extra\r\n\r\n",
                           "GET /api/v1/health\r\n\r\n"}) {
    const std::string r = exchange(line);
    EXPECT_EQ(test::status_of(r), 400) << r;
    const json e = error_body(r);
    EXPECT_EQ(e.value("code", ""), "bad_request") << r;
    EXPECT_EQ(e.value("message", "").find("Content-Length"), std::string::npos) << r;
    EXPECT_NE(e.value("message", "").find("request line"), std::string::npos) << r;
  }
}

TEST_F(HttpProtocol, OversizedHeadersGet431OnGetAndPost) {
  const std::string big(20000, 'a');
  for (const std::string method : {"GET", "POST"}) {
    // One huge header line, and many lines that are each short.
    std::string many;
    for (int i = 0; i < 400; ++i)
      many += "X-Filler-" + std::to_string(i) + ": " + std::string(200, 'b') + "\r\n";
    for (const std::string& headers : {"X-Big: " + big + "\r\n", many}) {
      const std::string r =
          exchange(method + " /api/v1/health HTTP/1.1\r\nHost: x\r\n" + headers + "\r\n");
      EXPECT_EQ(test::status_of(r), 431) << method << "\n" << r.substr(0, 300);
      const json e = error_body(r);
      EXPECT_EQ(e.value("code", ""), "headers_too_large") << r.substr(0, 300);
      EXPECT_EQ(e.value("message", "").find("Content-Length"), std::string::npos) << r;
    }
  }
}

TEST_F(HttpProtocol, UnsupportedMethodOnAKnownPathIs405WithAllow) {
  const std::int64_t id = none_campaign();
  const std::string campaign = "/api/v1/campaigns/" + std::to_string(id);
  struct Case {
    std::string method, path, allow;
  };
  for (const Case& c :
       {Case{"PUT", campaign, "GET"}, Case{"PATCH", campaign, "GET"},
        Case{"DELETE", "/api/v1/health", "GET"}, Case{"GET", "/api/v1/duels/1/vote", "POST"},
        Case{"PUT", "/api/v1/campaigns", "GET, POST"},
        Case{"PATCH", "/api/v1/votes/3", "DELETE"}}) {
    const std::string r =
        exchange(c.method + " " + c.path + " HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " +
                 srv.admin + "\r\nContent-Length: 2\r\nConnection: close\r\n\r\n{}");
    EXPECT_EQ(test::status_of(r), 405) << c.method << " " << c.path << "\n" << r;
    EXPECT_EQ(test::header_of(r, "Allow"), c.allow) << c.method << " " << c.path << "\n" << r;
    EXPECT_EQ(error_body(r).value("code", ""), "method_not_allowed") << r;
  }
  // An unknown path stays 404.
  const std::string r =
      exchange("PUT /api/v1/nothing HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(test::status_of(r), 404) << r;
}

TEST_F(HttpProtocol, PostWithoutBodyOrContentLengthIsAnsweredAtOnce) {
  const std::int64_t id = none_campaign();
  // A client such as `curl -X POST` sends neither Content-Length nor a body: the body is empty
  // (RFC 9112, 6.3), so the server must not wait for one until its read timeout.
  RawSocket s(srv.port, 3);
  ASSERT_TRUE(s.send("POST /api/v1/campaigns/" + std::to_string(id) +
                     "/duels:next?wait=0&trajectories=false HTTP/1.1\r\nHost: x\r\n"
                     "Authorization: Bearer " +
                     srv.admin + "\r\n\r\n"));
  const std::string r = s.read_response();
  const int status = test::status_of(r);
  EXPECT_TRUE(status == 200 || status == 202) << r;
  // The connection stays usable for the next request.
  ASSERT_TRUE(s.send("GET /api/v1/health HTTP/1.1\r\nHost: x\r\n\r\n"));
  EXPECT_EQ(test::status_of(s.read_response()), 200);
}

// Bytes that are not UTF-8, echoed in an error message (a query value, the JSON parser's "last
// read"), once made the answer's serialisation throw: a 500 "internal error" for a bad request.
TEST_F(HttpProtocol, BytesThatAreNotUtf8GetA400WithAJsonMessage) {
  const std::int64_t id = none_campaign();
  const std::string auth = "Authorization: Bearer " + srv.admin + "\r\n";
  const std::string base = "/api/v1/campaigns/" + std::to_string(id);
  for (const std::string& target : {base + "/export?format=%ff", base + "/model?vary=%ff"}) {
    const std::string r =
        exchange("GET " + target + " HTTP/1.1\r\nHost: x\r\n" + auth + "Connection: close\r\n\r\n");
    EXPECT_EQ(test::status_of(r), 400) << target << "\n" << r;
    EXPECT_EQ(error_body(r).value("code", ""), "invalid_argument") << target;
  }
  const std::string body = "{\"name\": \"\xff\"}";
  const std::string r =
      exchange("POST /api/v1/campaigns HTTP/1.1\r\nHost: x\r\n" + auth +
               "Content-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) +
               "\r\nConnection: close\r\n\r\n" + body);
  EXPECT_EQ(test::status_of(r), 400) << r;
  EXPECT_FALSE(error_body(r).value("message", "").empty());
}

// A chunked body was read whole before the token was checked, past the 4 MiB body limit (a
// client without a token held 750 MB of the server's memory), and after a bad chunk line the rest
// of the stream was served as a second request. Such a request is refused before its body is
// read, and its connection closed.
TEST_F(HttpProtocol, AChunkedBodyIsRefusedBeforeItIsReadAndTheConnectionCloses) {
  RawSocket s(srv.port, 5);
  expect_refused_unread(
      s,
      "POST /api/v1/campaigns HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n"
      "Content-Type: application/json\r\nRange: bytes=0-5\r\n\r\n",
      411, "length_required");
  // What follows on the socket is not served as another request.
  s.send("-1\r\nGET /api/v1/me HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " + srv.admin +
         "\r\n\r\n");
  EXPECT_EQ(s.read_all(), "");
}

// An attack probe: httplib unpacked a gzip body whole (2 GB from 1.9 MB on the wire) before the
// token was checked, past the body limit. A compressed body is refused unread.
TEST_F(HttpProtocol, ACompressedBodyIsRefusedBeforeItIsRead) {
  RawSocket s(srv.port, 5);
  expect_refused_unread(s,
                        "POST /api/v1/experts HTTP/1.1\r\nHost: x\r\nContent-Encoding: gzip\r\n"
                        "Content-Type: application/json\r\nContent-Length: 1000000\r\n\r\n",
                        415, "unsupported_media_type");
}

// An attack probe: httplib read Content-Length "abc" as 0 (the body then served as the next
// request), "1e3" as 1, "+2" as 2, and of two lengths the first, where a proxy may take the last
// and see another request in the same bytes (request smuggling).
TEST_F(HttpProtocol, ContentLengthIsOneDecimalNumber) {
  const std::string me =
      "GET /api/v1/me HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " + srv.admin + "\r\n\r\n";
  for (const std::string& lengths : std::vector<std::string>{
           "Content-Length: abc", "Content-Length: 1e3", "Content-Length: +2", "Content-Length: -1",
           "Content-Length: 0\r\nContent-Length: " + std::to_string(me.size())}) {
    RawSocket s(srv.port, 5);
    ASSERT_TRUE(s.ok());
    ASSERT_TRUE(s.send("POST /api/v1/health HTTP/1.1\r\nHost: x\r\n" + lengths + "\r\n\r\n" + me));
    const std::string r = s.read_all();
    EXPECT_EQ(test::status_of(r), 400) << lengths << "\n" << r;
    EXPECT_NE(error_body(r).value("message", "").find("Content-Length"), std::string::npos) << r;
    EXPECT_EQ(r.find("\"role\""), std::string::npos) << lengths << ": the hidden GET was served\n"
                                                     << r;
  }
  // Repeated with the same value is one length.
  const std::string ok = exchange(
      "POST /api/v1/experts HTTP/1.1\r\nHost: x\r\nContent-Length: 2\r\nContent-Length: 2\r\n"
      "Authorization: Bearer " +
      srv.admin + "\r\nConnection: close\r\n\r\n{}");
  EXPECT_EQ(test::status_of(ok), 400) << ok;  // the body's own error: it was read as one
  EXPECT_NE(error_body(ok).value("message", "").find("body.name"), std::string::npos) << ok;
}

// An attack probe: httplib cut any answer to the ranges asked for: GET /me with "bytes=0-10" was
// a 200 with invalid JSON, and 2,500 ranges "0-" made a 320 MB answer of the 128 KB openapi.json.
TEST_F(HttpProtocol, RangeIsIgnoredAndEveryAnswerIsWhole) {
  const std::string me = exchange("GET /api/v1/me HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " +
                                  srv.admin + "\r\nRange: bytes=0-10\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(test::status_of(me), 200) << me;
  EXPECT_TRUE(json::parse(test::body_of(me), nullptr, false).is_object()) << me;
  EXPECT_EQ(test::header_of(me, "Content-Range"), "") << me;
  std::string many = "bytes=0-";
  for (int i = 0; i < 2500; ++i) many += ",0-";
  RawSocket s(srv.port, 20);
  ASSERT_TRUE(s.ok());
  ASSERT_TRUE(s.send("GET /api/v1/openapi.json HTTP/1.1\r\nHost: x\r\nRange: " + many +
                     "\r\nConnection: close\r\n\r\n"));
  const std::string spec = s.read_all(64u << 20);
  EXPECT_EQ(test::status_of(spec), 200) << spec.substr(0, 300);
  EXPECT_TRUE(json::parse(test::body_of(spec), nullptr, false).is_object());
  EXPECT_LT(spec.size(), 1u << 20);
}

// Errors made before any route (414 and 431 from httplib or the guarded stream) carried none of
// the security headers every other answer has.
TEST_F(HttpProtocol, ErrorsMadeBeforeRoutingCarryTheSecurityHeaders) {
  const std::string too_large = exchange(
      "GET /api/v1/health HTTP/1.1\r\nHost: x\r\nX-Big: " + std::string(20000, 'a') + "\r\n\r\n");
  const std::string too_long = exchange("GET /" + std::string(70000, 'a') + " HTTP/1.1\r\n\r\n");
  for (const std::string* r : {&too_large, &too_long}) {
    EXPECT_GE(test::status_of(*r), 400) << r->substr(0, 300);
    EXPECT_EQ(test::header_of(*r, "X-Content-Type-Options"), "nosniff") << r->substr(0, 500);
    EXPECT_EQ(test::header_of(*r, "X-Frame-Options"), "DENY") << r->substr(0, 500);
  }
}

// `curl -d` sends JSON as application/x-www-form-urlencoded; httplib parsed such a body as a form
// and refused one over 8 KiB with 413. It is read as the JSON it is; multipart is refused.
TEST_F(HttpProtocol, AJsonBodySentAsAFormIsReadAsJsonWhateverItsSize) {
  json body = {
      {"name", "form"},     {"backend", "none"},
      {"method", "random"}, {"space", json::array({{{"name", "x"}, {"low", 0.0}, {"high", 1.0}}})},
      {"init_duels", 1},    {"budget", 2},
      {"seed", 1}};
  const std::string text = body.dump() + std::string(10000, ' ');
  auto post = [&](const std::string& type) {
    return exchange("POST /api/v1/campaigns HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " +
                    srv.admin + "\r\nContent-Type: " + type + "\r\nContent-Length: " +
                    std::to_string(text.size()) + "\r\nConnection: close\r\n\r\n" + text);
  };
  const std::string r = post("application/x-www-form-urlencoded");
  EXPECT_EQ(test::status_of(r), 201) << r;
  EXPECT_EQ(json::parse(test::body_of(r), nullptr, false).value("name", ""), "form") << r;
  const std::string m = post("multipart/form-data; boundary=x");
  EXPECT_EQ(test::status_of(m), 415) << m;
  EXPECT_EQ(error_body(m).value("code", ""), "unsupported_media_type");
}

// Last-Event-ID is an event id in digits: std::stoull took "-1" as 2^64 - 1 (no event came
// after it) and "5x" as 5.
TEST_F(HttpProtocol, LastEventIdIsDigitsOnly) {
  const std::int64_t id = none_campaign();
  for (const char* bad : {"-1", "+5", "0x10", "5x"}) {
    const std::string r =
        exchange("GET /api/v1/campaigns/" + std::to_string(id) +
                 "/events HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " + srv.admin +
                 "\r\nLast-Event-ID: " + bad + "\r\nConnection: close\r\n\r\n");
    EXPECT_EQ(test::status_of(r), 400) << bad << "\n" << r;
  }
}

// Two different Last-Event-IDs would leave the replay to whichever was read (an attack probe).
TEST_F(HttpProtocol, LastEventIdGivenTwiceDifferentlyIs400) {
  const std::int64_t id = none_campaign();
  const std::string head = "GET /api/v1/campaigns/" + std::to_string(id) +
                           "/events HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " + srv.admin +
                           "\r\nLast-Event-ID: 1\r\nLast-Event-ID: ";
  EXPECT_EQ(test::status_of(exchange(head + "2\r\nConnection: close\r\n\r\n")), 400);
}

TEST(Bearer, SchemeInAnyCaseSpacesAroundOneWordToken) {
  EXPECT_EQ(http::bearer_token("Bearer abc"), "abc");
  EXPECT_EQ(http::bearer_token("bEaReR abc"), "abc");
  EXPECT_EQ(http::bearer_token(" \tBearer \t abc \t"), "abc");
  EXPECT_EQ(http::bearer_token("Bearer a.b-c_d~e+f/g="), "a.b-c_d~e+f/g=");
  for (const char* bad :
       {"", "Bearer", "Bearer ", "Bearerabc", "Basic abc", "Bearer a b", "Bearers abc", "B abc"})
    EXPECT_FALSE(http::bearer_token(bad).has_value()) << "'" << bad << "'";
}

TEST(RouteTemplates, MatchSegmentsAndListAllowedMethods) {
  const http::RouteTable routes = {{"GET", "/api/v1/campaigns"},
                                   {"POST", "/api/v1/campaigns"},
                                   {"GET", "/api/v1/campaigns/{id}"},
                                   {"POST", "/api/v1/campaigns/{id}:remote"},
                                   {"DELETE", "/api/v1/votes/{id}"}};
  EXPECT_EQ(http::match_route(routes, "/api/v1/campaigns"), "/api/v1/campaigns");
  EXPECT_EQ(http::match_route(routes, "/api/v1/campaigns/12"), "/api/v1/campaigns/{id}");
  EXPECT_EQ(http::match_route(routes, "/api/v1/campaigns/12:remote"),
            "/api/v1/campaigns/{id}:remote");
  for (const char* none : {"/api/v1/campaigns/x", "/api/v1/campaigns/", "/api/v1/campaigns/12/",
                           "/api/v1/campaigns/1234567890123456789", "/api/v1/campaigns/:remote",
                           "/api/v1/votes", "/api/v1"})
    EXPECT_EQ(http::match_route(routes, none), "") << none;
  EXPECT_EQ(http::allowed_methods(routes, "/api/v1/campaigns"), "GET, POST");
  EXPECT_EQ(http::allowed_methods(routes, "/api/v1/votes/{id}"), "DELETE");
}
