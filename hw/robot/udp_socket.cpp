#include "robot/udp_socket.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace prefpush::hw::robot {
namespace {

std::string endpoint_text(const Endpoint& e) {
  return e.address + ":" + std::to_string(e.port);
}

in_addr parse_address(const std::string& address) {
  in_addr a{};
  if (inet_pton(AF_INET, address.c_str(), &a) != 1)
    throw std::runtime_error("not an IPv4 address: \"" + address + "\"");
  return a;
}

sockaddr_in to_sockaddr(const Endpoint& e) {
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(e.port);
  sa.sin_addr = parse_address(e.address);
  return sa;
}

Endpoint from_sockaddr(const sockaddr_in& sa) {
  char text[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &sa.sin_addr, text, sizeof text);
  return {text, ntohs(sa.sin_port)};
}

std::runtime_error sys_error(const std::string& what) {
  return std::runtime_error(what + ": " + std::strerror(errno));
}

}  // namespace

UdpSocket::UdpSocket(const Endpoint& bind_to, bool reuse) {
  const sockaddr_in sa = to_sockaddr(bind_to);
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw sys_error("socket");
  if (reuse) {
    const int one = 1;
    ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  }
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&sa), sizeof sa) != 0) {
    const auto err = sys_error("bind UDP " + endpoint_text(bind_to));
    ::close(fd_);
    throw err;
  }
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

Endpoint UdpSocket::local() const {
  sockaddr_in sa{};
  socklen_t len = sizeof sa;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&sa), &len);
  return from_sockaddr(sa);
}

bool UdpSocket::send_to(const Endpoint& to, std::span<const std::uint8_t> bytes) {
  const sockaddr_in sa = to_sockaddr(to);
  const auto n = ::sendto(fd_, bytes.data(), bytes.size(), MSG_DONTWAIT,
                          reinterpret_cast<const sockaddr*>(&sa), sizeof sa);
  return n == static_cast<ssize_t>(bytes.size());
}

bool UdpSocket::send_to(const Endpoint& to, const std::string& text) {
  return send_to(to, std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
}

std::optional<UdpSocket::Received> UdpSocket::receive(std::span<std::uint8_t> buffer,
                                                      std::chrono::milliseconds timeout,
                                                      bool* truncated) {
  pollfd p{fd_, POLLIN, 0};
  const int ready = ::poll(&p, 1, static_cast<int>(timeout.count()));
  if (ready <= 0) return std::nullopt;
  sockaddr_in sa{};
  socklen_t len = sizeof sa;
  const auto n = ::recvfrom(fd_, buffer.data(), buffer.size(), MSG_DONTWAIT | MSG_TRUNC,
                            reinterpret_cast<sockaddr*>(&sa), &len);
  if (n < 0) return std::nullopt;
  const auto size = static_cast<std::size_t>(n);
  if (truncated != nullptr) *truncated = size > buffer.size();
  return Received{std::min(size, buffer.size()), from_sockaddr(sa)};
}

void UdpSocket::join_multicast(const std::string& group, const std::string& interface_address) {
  ip_mreq m{};
  m.imr_multiaddr = parse_address(group);
  m.imr_interface = parse_address(interface_address);
  if (::setsockopt(fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &m, sizeof m) != 0)
    throw sys_error("join multicast group " + group + " on " + interface_address);
}

void UdpSocket::set_multicast_interface(const std::string& interface_address) {
  const in_addr a = parse_address(interface_address);
  if (::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_IF, &a, sizeof a) != 0)
    throw sys_error("multicast interface " + interface_address);
  const unsigned char loop = 1;
  ::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof loop);
}

}  // namespace prefpush::hw::robot
