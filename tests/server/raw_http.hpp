#pragma once
// Raw loopback sockets for the HTTP-layer tests: requests httplib::Client cannot send (a garbage
// request line, a POST without Content-Length, one header line at a time) and their answers.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <strings.h>
#include <cerrno>
#include <cstdlib>
#include <string>

namespace prefpush::test {

// A connected TCP socket to 127.0.0.1:port; closed on destruction.
class RawSocket {
 public:
  // source: the local address to connect from (any 127.x.y.z is the loopback on Linux), so a
  // test can be two peers.
  explicit RawSocket(int port, int recv_timeout_s = 20, const char* source = nullptr) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    timeval tv{recv_timeout_s, 0};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    if (source) {
      sockaddr_in local{};
      local.sin_family = AF_INET;
      ::inet_pton(AF_INET, source, &local.sin_addr);
      ::bind(fd_, reinterpret_cast<sockaddr*>(&local), sizeof local);
    }
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      ::close(fd_);
      fd_ = -1;
    }
  }
  ~RawSocket() {
    if (fd_ >= 0) ::close(fd_);
  }
  RawSocket(const RawSocket&) = delete;
  RawSocket& operator=(const RawSocket&) = delete;

  bool ok() const { return fd_ >= 0; }
  // False once the peer closed the connection or reset it.
  bool send(const std::string& s) {
    return fd_ >= 0 &&
           ::send(fd_, s.data(), s.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(s.size());
  }
  // Everything until the peer closes, the receive timeout, or max bytes.
  std::string read_all(std::size_t max = 1 << 20) {
    std::string out;
    char buf[4096];
    while (out.size() < max) {
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) break;
      out.append(buf, static_cast<std::size_t>(n));
    }
    return out;
  }
  // One response: the head and a body of its Content-Length.
  std::string read_response() {
    std::string out;
    char c;
    while (out.find("\r\n\r\n") == std::string::npos && ::recv(fd_, &c, 1, 0) == 1) out += c;
    const auto p = out.find("\r\n\r\n");
    if (p == std::string::npos) return out;
    std::size_t len = 0;
    for (const char* key : {"Content-Length: ", "content-length: "}) {
      const auto k = out.find(key);
      if (k != std::string::npos && k < p) len = std::strtoul(out.c_str() + k + 16, nullptr, 10);
    }
    char buf[4096];
    while (out.size() < p + 4 + len) {
      const ssize_t n = ::recv(fd_, buf, std::min(sizeof buf, p + 4 + len - out.size()), 0);
      if (n <= 0) break;
      out.append(buf, static_cast<std::size_t>(n));
    }
    return out;
  }
  // True once the server has answered or closed (nothing is consumed).
  bool answered_or_closed() {
    char c;
    const ssize_t n = ::recv(fd_, &c, 1, MSG_PEEK | MSG_DONTWAIT);
    return n >= 0 || (errno != EAGAIN && errno != EWOULDBLOCK);
  }
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
};

inline int status_of(const std::string& response) {
  if (response.rfind("HTTP/1.", 0) != 0 || response.size() < 12) return -1;
  return std::atoi(response.c_str() + 9);
}

inline std::string body_of(const std::string& response) {
  const auto p = response.find("\r\n\r\n");
  return p == std::string::npos ? std::string() : response.substr(p + 4);
}

inline std::string header_of(const std::string& response, const std::string& name) {
  const auto end = response.find("\r\n\r\n");
  std::size_t pos = response.find("\r\n");
  while (pos != std::string::npos && pos < end) {
    const auto next = response.find("\r\n", pos + 2);
    const std::string line = response.substr(pos + 2, next - pos - 2);
    const auto colon = line.find(':');
    if (colon != std::string::npos && strcasecmp(line.substr(0, colon).c_str(), name.c_str()) == 0)
      return line.substr(line.find_first_not_of(' ', colon + 1));
    pos = next;
  }
  return "";
}

}  // namespace prefpush::test
