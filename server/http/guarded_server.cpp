#include "http/guarded_server.hpp"

#include <fcntl.h>
#include <httplib.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "http/errors.hpp"
#include "http/security_headers.hpp"

namespace prefpush::http {
namespace {

using Clock = std::chrono::steady_clock;

thread_local ConnectionState* t_connection = nullptr;

struct ConnectionScope {
  explicit ConnectionScope(ConnectionState* s) { t_connection = s; }
  ~ConnectionScope() { t_connection = nullptr; }
};

int ms_until(Clock::time_point t) {
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(t - Clock::now()).count();
  return static_cast<int>(std::clamp<long long>(ms, 0, 1 << 30));
}

bool poll_for(int fd, short events, int timeout_ms) {
  pollfd p{fd, events, 0};
  int r;
  do {
    r = ::poll(&p, 1, timeout_ms);
  } while (r < 0 && errno == EINTR);
  return r > 0 && (p.revents & (events | POLLHUP | POLLERR));
}

// Bytes in and out of one accepted socket, plain or TLS.
struct PlainTransport {
  int fd;
  bool pending() const { return false; }
  ssize_t recv_some(char* p, std::size_t n) {
    ssize_t r;
    do {
      r = ::recv(fd, p, n, 0);
    } while (r < 0 && errno == EINTR);
    return r;
  }
  ssize_t send_some(const char* p, std::size_t n) {
    ssize_t r;
    do {
      r = ::send(fd, p, n, MSG_NOSIGNAL);
    } while (r < 0 && errno == EINTR);
    return r;
  }
};

struct TlsTransport {
  SSL* ssl;
  int fd;
  bool pending() const { return SSL_pending(ssl) > 0; }
  ssize_t recv_some(char* p, std::size_t n) {
    const int r = SSL_read(ssl, p, static_cast<int>(std::min<std::size_t>(n, 1 << 30)));
    if (r > 0) return r;
    return SSL_get_error(ssl, r) == SSL_ERROR_ZERO_RETURN ? 0 : -1;
  }
  ssize_t send_some(const char* p, std::size_t n) {
    const int r = SSL_write(ssl, p, static_cast<int>(std::min<std::size_t>(n, 1 << 30)));
    return r > 0 ? r : -1;
  }
};

// The httplib::Stream of one connection: buffered reads under the request deadlines, the head
// measured as it arrives (its size, its longest line, where it ends).
template <class Transport>
class GuardedStream final : public httplib::Stream {
 public:
  GuardedStream(Transport& t, ConnectionState& s, const HttpLimits& l, int read_timeout_s,
                int write_timeout_s)
      : t_(t), s_(s), l_(l), read_ms_(read_timeout_s * 1000), write_ms_(write_timeout_s * 1000) {}

  bool is_readable() const override {
    return pos_ < len_ || t_.pending() || poll_for(t_.fd, POLLIN, read_ms_);
  }
  bool is_writable() const override {
    if (!poll_for(t_.fd, POLLOUT, write_ms_)) return false;
    char c;
    return ::recv(t_.fd, &c, 1, MSG_PEEK | MSG_DONTWAIT) != 0;  // 0: the peer has closed
  }
  ssize_t read(char* ptr, std::size_t size) override {
    if (s_.head_error != HeadError::none) return -1;
    if (pos_ == len_) {
      const Clock::time_point deadline =
          s_.request_start +
          std::chrono::seconds(s_.head_complete ? l_.request_deadline_s : l_.head_deadline_s);
      if (!t_.pending() && !poll_for(t_.fd, POLLIN, std::min(read_ms_, ms_until(deadline)))) {
        if (!s_.head_complete) s_.head_error = HeadError::timeout;
        return -1;
      }
      const ssize_t n = t_.recv_some(buf_, sizeof buf_);
      if (n <= 0) return n;
      pos_ = 0;
      len_ = static_cast<std::size_t>(n);
    }
    const std::size_t k = std::min(size, len_ - pos_);
    std::memcpy(ptr, buf_ + pos_, k);
    pos_ += k;
    if (!s_.head_complete) measure_head(ptr, k);
    return static_cast<ssize_t>(k);
  }
  ssize_t write(const char* ptr, std::size_t size) override {
    s_.answered = true;
    std::size_t done = 0;
    while (done < size) {
      if (!poll_for(t_.fd, POLLOUT, write_ms_)) return -1;
      const ssize_t n = t_.send_some(ptr + done, size - done);
      if (n <= 0) return -1;
      done += static_cast<std::size_t>(n);
    }
    return static_cast<ssize_t>(size);
  }
  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    address(::getpeername, ip, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    address(::getsockname, ip, port);
  }
  socket_t socket() const override { return t_.fd; }

  // Waits up to the keep-alive timeout for the next request; false when idle or stopping.
  bool wait_request(const std::atomic<socket_t>& listening) {
    const Clock::time_point until = Clock::now() + std::chrono::seconds(l_.keep_alive_s);
    while (listening != INVALID_SOCKET) {
      if (pos_ < len_ || t_.pending()) return true;
      const int step = std::min(100, ms_until(until));
      if (poll_for(t_.fd, POLLIN, step)) return true;
      if (step < 100) return false;
    }
    return false;
  }

 private:
  void measure_head(const char* p, std::size_t n) {
    for (std::size_t i = 0; i < n && !s_.head_complete; ++i) {
      ++s_.head_bytes;
      if (p[i] == '\n') {
        // An empty line (just "\r\n" or "\n") ends the head.
        if (s_.line_bytes == 0 || (s_.line_bytes == 1 && last_ == '\r')) s_.head_complete = true;
        s_.longest_line = std::max(s_.longest_line, s_.line_bytes);
        s_.line_bytes = 0;
      } else {
        ++s_.line_bytes;
      }
      last_ = p[i];
    }
    if (!s_.head_complete) s_.longest_line = std::max(s_.longest_line, s_.line_bytes);
    if (!s_.head_complete && s_.head_bytes > l_.max_head_bytes)
      s_.head_error = HeadError::too_large;
  }
  template <class F>
  void address(F getname, std::string& ip, int& port) const {
    sockaddr_storage a{};
    socklen_t len = sizeof a;
    if (getname(t_.fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) return;
    char host[NI_MAXHOST], serv[NI_MAXSERV];
    if (::getnameinfo(reinterpret_cast<sockaddr*>(&a), len, host, sizeof host, serv, sizeof serv,
                      NI_NUMERICHOST | NI_NUMERICSERV) == 0) {
      ip = host;
      port = std::atoi(serv);
    }
  }

  Transport& t_;
  ConnectionState& s_;
  const HttpLimits& l_;
  const int read_ms_, write_ms_;
  char buf_[8192];
  std::size_t pos_ = 0, len_ = 0;
  char last_ = 0;
};

// The error answer for a request that could not be read, when httplib wrote none itself.
std::string raw_error(int status, const char* reason, const std::string& code,
                      const std::string& message) {
  const std::string body = error_body(code, message);
  std::string head = "HTTP/1.1 " + std::to_string(status) + " " + reason +
                     "\r\nContent-Type: application/json\r\nConnection: close\r\n";
  for (const auto& [name, value] : security_headers()) head += name + ": " + value + "\r\n";
  return head + "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
}

// One thread per connection, created when all are busy, up to a maximum; httplib's own pool has
// a fixed size and queues a new connection (a health check) behind slow ones.
class GrowingPool final : public httplib::TaskQueue {
 public:
  GrowingPool(std::size_t ready, std::size_t max) : max_(std::max(ready, max)) {
    std::lock_guard lock(mutex_);
    for (std::size_t i = 0; i < ready; ++i) spawn();
  }
  void enqueue(std::function<void()> fn) override {
    {
      std::lock_guard lock(mutex_);
      jobs_.push_back(std::move(fn));
      if (jobs_.size() > idle_ && threads_.size() < max_) spawn();
    }
    cv_.notify_one();
  }
  void shutdown() override {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    cv_.notify_all();
    for (auto& t : threads_) t.join();
  }

 private:
  void spawn() {
    threads_.emplace_back([this] { work(); });
  }
  void work() {
    for (;;) {
      std::function<void()> fn;
      {
        std::unique_lock lock(mutex_);
        ++idle_;
        cv_.wait(lock, [this] { return !jobs_.empty() || stopping_; });
        --idle_;
        if (jobs_.empty()) return;  // stopping
        fn = std::move(jobs_.front());
        jobs_.pop_front();
      }
      fn();
    }
  }

  const std::size_t max_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> jobs_;
  std::vector<std::thread> threads_;
  std::size_t idle_ = 0;
  bool stopping_ = false;
};

// Threads kept beyond max_connections to refuse connections quickly while all slots are held.
constexpr int kRefusalThreads = 4;

template <class Base>
class GuardedServer final : public Base {
 public:
  template <class... Args>
  explicit GuardedServer(const HttpLimits& limits, int ready_threads, Args&&... args)
      : Base(std::forward<Args>(args)...), limits_(limits) {
    const auto ready = static_cast<std::size_t>(std::max(1, ready_threads));
    const auto max = static_cast<std::size_t>(limits.max_connections + kRefusalThreads);
    this->new_task_queue = [ready, max] { return new GrowingPool(std::min(ready, max), max); };
    this->set_keep_alive_timeout(limits.keep_alive_s);  // what the Keep-Alive header announces
  }

 private:
  bool process_and_close_socket(socket_t sock) override {
    bool ret = false;
    const std::string peer = peer_address(sock);
    if (open_.fetch_add(1) >= limits_.max_connections) {
      refuse(sock, "too many open connections; retry shortly");
    } else if (!enter(peer)) {
      refuse(sock, "too many open connections from your address; close some");
    } else {
      ret = serve_socket(sock);
      leave(peer);
    }
    --open_;
    ::shutdown(sock, SHUT_RDWR);
    ::close(sock);
    return ret;
  }

  static std::string peer_address(socket_t sock) {
    sockaddr_storage a{};
    socklen_t len = sizeof a;
    char host[NI_MAXHOST] = "";
    if (::getpeername(sock, reinterpret_cast<sockaddr*>(&a), &len) == 0)
      ::getnameinfo(reinterpret_cast<sockaddr*>(&a), len, host, sizeof host, nullptr, 0,
                    NI_NUMERICHOST);
    return host;
  }
  // A place among the peer's connections; false at max_connections_per_peer.
  bool enter(const std::string& peer) {
    std::lock_guard lock(peers_mutex_);
    int& n = peers_[peer];  // max_connections_per_peer >= 1: a new entry always enters
    if (n >= limits_.max_connections_per_peer) return false;
    ++n;
    return true;
  }
  void leave(const std::string& peer) {
    std::lock_guard lock(peers_mutex_);
    if (--peers_[peer] <= 0) peers_.erase(peer);
  }

  bool serve_socket(socket_t sock);
  void refuse(socket_t sock, const std::string& message);

  template <class Transport>
  bool serve(Transport& t, const std::function<void(httplib::Request&)>& setup) {
    ConnectionState state;
    ConnectionScope scope(&state);
    GuardedStream<Transport> strm(t, state, limits_, static_cast<int>(this->read_timeout_sec_),
                                  static_cast<int>(this->write_timeout_sec_));
    bool ret = false;
    for (std::size_t left = this->keep_alive_max_count_; left > 0; --left) {
      if (!strm.wait_request(this->svr_sock_)) break;
      state = ConnectionState{};
      state.socket = t.fd;
      state.request_start = Clock::now();
      bool closed = false;
      ret = this->process_request(strm, left == 1, closed, setup);
      if (!state.answered && state.head_error != HeadError::none) answer_unread(strm, state);
      if (!ret || closed || state.close_after || state.head_error != HeadError::none) break;
    }
    return ret;
  }

  // httplib closes without a word when the request line itself does not arrive in time.
  template <class Stream>
  static void answer_unread(Stream& strm, const ConnectionState& s) {
    const std::string r = s.head_error == HeadError::too_large
                              ? raw_error(431, "Request Header Fields Too Large",
                                          "headers_too_large", "request headers too large")
                              : raw_error(408, "Request Timeout", "request_timeout",
                                          "the request head did not arrive in time");
    strm.write(r.data(), r.size());
  }

  const HttpLimits limits_;
  std::atomic<int> open_{0};
  std::mutex peers_mutex_;
  std::map<std::string, int> peers_;  // open connections by peer address
};

template <>
bool GuardedServer<httplib::Server>::serve_socket(socket_t sock) {
  PlainTransport t{sock};
  return serve(t, nullptr);
}

template <>
void GuardedServer<httplib::Server>::refuse(socket_t sock, const std::string& message) {
  const std::string r = raw_error(503, "Service Unavailable", "unavailable", message);
  PlainTransport{sock}.send_some(r.data(), r.size());
}

template <>
bool GuardedServer<httplib::SSLServer>::serve_socket(socket_t sock) {
  SSL* ssl = SSL_new(ssl_context());
  if (!ssl) return false;
  SSL_set_fd(ssl, sock);
  // The handshake, non-blocking, within the head deadline.
  const int flags = ::fcntl(sock, F_GETFL);
  ::fcntl(sock, F_SETFL, flags | O_NONBLOCK);
  const auto deadline = Clock::now() + std::chrono::seconds(limits_.head_deadline_s);
  int rc;
  while ((rc = SSL_accept(ssl)) != 1) {
    const int err = SSL_get_error(ssl, rc);
    const short ev = err == SSL_ERROR_WANT_READ    ? POLLIN
                     : err == SSL_ERROR_WANT_WRITE ? POLLOUT
                                                   : 0;
    if (ev == 0 || !poll_for(sock, ev, ms_until(deadline))) break;
  }
  ::fcntl(sock, F_SETFL, flags);
  bool ret = false;
  if (rc == 1) {
    TlsTransport t{ssl, sock};
    ret = serve(t, [ssl](httplib::Request& req) { req.ssl = ssl; });
    SSL_shutdown(ssl);
  }
  SSL_free(ssl);
  return ret;
}

// No handshake: just close.
template <>
void GuardedServer<httplib::SSLServer>::refuse(socket_t, const std::string&) {}

}  // namespace

ConnectionState* current_connection() {
  return t_connection;
}

bool client_gone() {
  if (!t_connection || t_connection->socket < 0) return false;
  pollfd p{t_connection->socket, POLLRDHUP, 0};
  int r;
  do {
    r = ::poll(&p, 1, 0);
  } while (r < 0 && errno == EINTR);
  return r > 0 && (p.revents & (POLLRDHUP | POLLHUP | POLLERR | POLLNVAL)) != 0;
}

std::unique_ptr<httplib::Server> make_guarded_server(const HttpLimits& limits, int ready_threads,
                                                     const std::optional<std::string>& tls_cert,
                                                     const std::optional<std::string>& tls_key) {
  if (tls_cert && tls_key) {
    auto s = std::make_unique<GuardedServer<httplib::SSLServer>>(
        limits, ready_threads, tls_cert->c_str(), tls_key->c_str());
    if (!s->is_valid()) return nullptr;
    return s;
  }
  return std::make_unique<GuardedServer<httplib::Server>>(limits, ready_threads);
}

void raise_listen_backlog(httplib::Server& server, int backlog) {
  // svr_sock_ is protected; a pointer to it, formed in a derived class, reads it from any server.
  struct Access : httplib::Server {
    static socket_t listening(const httplib::Server& s) { return (s.*(&Access::svr_sock_)).load(); }
  };
  const socket_t fd = Access::listening(server);
  if (fd != INVALID_SOCKET) ::listen(fd, backlog);
}

}  // namespace prefpush::http
