#pragma once
// Thin RAII wrapper over a POSIX UDP socket (IPv4): bind, send, receive with a timeout, multicast.
// No protocol knowledge; the codecs live elsewhere.
#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace prefpush::hw::robot {

struct Endpoint {
  std::string address = "127.0.0.1";  // dotted IPv4
  std::uint16_t port = 0;
  friend bool operator==(const Endpoint&, const Endpoint&) = default;
};

class UdpSocket {
 public:
  // Binds to address:port (port 0: the OS picks one). reuse sets SO_REUSEADDR (multicast data
  // port shared by several clients). Throws std::runtime_error naming the address on failure.
  explicit UdpSocket(const Endpoint& bind_to, bool reuse = false);
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  Endpoint local() const;
  // Returns false when the kernel refused the datagram (e.g. no route); never blocks for long.
  bool send_to(const Endpoint& to, std::span<const std::uint8_t> bytes);
  bool send_to(const Endpoint& to, const std::string& text);

  struct Received {
    std::size_t size = 0;
    Endpoint from;
  };
  // Waits at most timeout for one datagram into buffer; nullopt on timeout. A datagram larger
  // than the buffer is reported with truncated = true (size = buffer size).
  std::optional<Received> receive(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout,
                                  bool* truncated = nullptr);

  // Multicast: join group on the local interface address (an explicit address, not INADDR_ANY,
  // since several NICs make the latter land on the wrong one). Throws on failure.
  void join_multicast(const std::string& group, const std::string& interface_address);
  // Outgoing multicast interface and loopback of own datagrams (fake server on lo).
  void set_multicast_interface(const std::string& interface_address);

  int fd() const { return fd_; }

 private:
  int fd_ = -1;
};

}  // namespace prefpush::hw::robot
