#include "bebop/net/socket.hpp"

#include <arpa/inet.h>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <stdexcept>
#include <sys/socket.h>
#include <unistd.h>

namespace bebop::net {
namespace {

sockaddr_in make_addr(const std::string& address, std::uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  if (inet_pton(AF_INET, address.c_str(), &a.sin_addr) != 1)
    throw std::runtime_error("'" + address + "' is not an IPv4 address");
  return a;
}

Endpoint from_addr(const sockaddr_in& a) {
  char buf[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &a.sin_addr, buf, sizeof buf);
  return Endpoint{buf, ntohs(a.sin_port)};
}

std::uint16_t port_of(int fd) {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  return ntohs(a.sin_port);
}


std::string sys_error() { return std::strerror(errno); }

}  // namespace

Waker::Waker() {
  if (pipe2(fds_, O_NONBLOCK | O_CLOEXEC) != 0) throw std::runtime_error("pipe: " + sys_error());
}
Waker::~Waker() {
  close(fds_[0]);
  close(fds_[1]);
}
void Waker::wake() {
  const char c = 1;
  [[maybe_unused]] const auto r = write(fds_[1], &c, 1);
}
bool Waker::woken() const {
  pollfd p{fds_[0], POLLIN, 0};
  return poll(&p, 1, 0) > 0;
}

WaitResult wait_fd(int fd, bool for_write, std::chrono::milliseconds timeout, const Waker* waker) {
  pollfd p[2] = {{fd, static_cast<short>(for_write ? POLLOUT : POLLIN), 0}, {waker ? waker->fd() : -1, POLLIN, 0}};
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    const int r = poll(p, waker ? 2 : 1, static_cast<int>(std::max<long>(0, left.count())));
    if (r < 0 && errno == EINTR) continue;
    if (waker && (p[1].revents & POLLIN)) return WaitResult::kWoken;
    if (r > 0) return WaitResult::kReady;
    return WaitResult::kTimeout;
  }
}

WaitResult wait_fds(const std::vector<int>& fds, std::chrono::milliseconds timeout, const Waker* waker) {
  std::vector<pollfd> p;
  for (int fd : fds) p.push_back(pollfd{fd, POLLIN, 0});
  if (waker) p.push_back(pollfd{waker->fd(), POLLIN, 0});
  int r;
  do {
    r = poll(p.data(), p.size(), static_cast<int>(timeout.count()));
  } while (r < 0 && errno == EINTR);
  if (waker && (p.back().revents & POLLIN)) return WaitResult::kWoken;
  return r > 0 ? WaitResult::kReady : WaitResult::kTimeout;
}

bool is_loopback(const std::string& ipv4) {
  in_addr a{};
  if (inet_pton(AF_INET, ipv4.c_str(), &a) != 1) return false;
  return (ntohl(a.s_addr) >> 24) == 127;
}

UdpSocket::UdpSocket(const std::string& address, std::uint16_t port) {
  const sockaddr_in a = make_addr(address, port);
  fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd_ < 0) throw std::runtime_error("UDP socket: " + sys_error());
  const int one = 1;
  setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    const std::string why = sys_error();
    close(fd_);
    throw std::runtime_error("cannot bind UDP " + address + ":" + std::to_string(port) + ": " + why);
  }
}
UdpSocket::~UdpSocket() { close(fd_); }
std::uint16_t UdpSocket::local_port() const { return port_of(fd_); }
void UdpSocket::set_receive_buffer(int bytes) { setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &bytes, sizeof bytes); }

bool UdpSocket::send_to(const Endpoint& to, const std::uint8_t* data, std::size_t size) {
  const sockaddr_in a = make_addr(to.address, to.port);
  return sendto(fd_, data, size, 0, reinterpret_cast<const sockaddr*>(&a), sizeof a) == static_cast<ssize_t>(size);
}

std::optional<std::vector<std::uint8_t>> UdpSocket::receive(std::chrono::milliseconds timeout, const Waker* waker,
                                                            Endpoint* from) {
  std::vector<std::uint8_t> buf(65536);
  sockaddr_in a{};
  socklen_t len = sizeof a;
  ssize_t n = recvfrom(fd_, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&a), &len);
  if (n < 0) {
    if (errno != EAGAIN && errno != EWOULDBLOCK && errno != ECONNREFUSED) return std::nullopt;
    if (wait_fd(fd_, false, timeout, waker) != WaitResult::kReady) return std::nullopt;
    len = sizeof a;
    n = recvfrom(fd_, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&a), &len);
    if (n < 0) return std::nullopt;
  }
  buf.resize(static_cast<std::size_t>(n));
  if (from) *from = from_addr(a);
  return buf;
}

TcpStream::~TcpStream() { close(fd_); }

std::unique_ptr<TcpStream> TcpStream::connect(const Endpoint& to, std::chrono::milliseconds timeout,
                                              const Waker* waker) {
  const sockaddr_in a = make_addr(to.address, to.port);
  const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) throw std::runtime_error("TCP socket: " + sys_error());
  auto s = std::make_unique<TcpStream>(fd);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    if (errno != EINPROGRESS) throw std::runtime_error("connect to " + to.to_string() + ": " + sys_error());
    const WaitResult w = wait_fd(fd, true, timeout, waker);
    if (w == WaitResult::kWoken) return nullptr;
    if (w == WaitResult::kTimeout) throw std::runtime_error("connect to " + to.to_string() + ": timed out");
    int err = 0;
    socklen_t len = sizeof err;
    getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
    if (err != 0) throw std::runtime_error("connect to " + to.to_string() + ": " + std::strerror(err));
  }
  const int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  return s;
}

bool TcpStream::send_all(const std::uint8_t* data, std::size_t size, std::chrono::milliseconds timeout,
                         const Waker* waker) {
  std::size_t off = 0;
  while (off < size) {
    const ssize_t n = ::send(fd_, data + off, size - off, MSG_NOSIGNAL);
    if (n > 0) {
      off += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) return false;
    if (wait_fd(fd_, true, timeout, waker) != WaitResult::kReady) return false;
  }
  return true;
}

long TcpStream::receive_some(std::string* out, std::chrono::milliseconds timeout, const Waker* waker) {
  char buf[4096];
  ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
  if (n < 0) {
    if (errno != EAGAIN && errno != EWOULDBLOCK) return -1;
    if (wait_fd(fd_, false, timeout, waker) != WaitResult::kReady) return -1;
    n = ::recv(fd_, buf, sizeof buf, 0);
    if (n < 0) return -1;
  }
  out->append(buf, static_cast<std::size_t>(n));
  return n;
}

Endpoint TcpStream::peer() const {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  getpeername(fd_, reinterpret_cast<sockaddr*>(&a), &len);
  return from_addr(a);
}

TcpListener::TcpListener(const std::string& address, std::uint16_t port) {
  const sockaddr_in a = make_addr(address, port);
  fd_ = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd_ < 0) throw std::runtime_error("TCP socket: " + sys_error());
  const int one = 1;
  setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0 || listen(fd_, 4) != 0) {
    const std::string why = sys_error();
    close(fd_);
    throw std::runtime_error("cannot listen on TCP " + address + ":" + std::to_string(port) + ": " + why);
  }
}
TcpListener::~TcpListener() { close(fd_); }
std::uint16_t TcpListener::local_port() const { return port_of(fd_); }

std::unique_ptr<TcpStream> TcpListener::accept(std::chrono::milliseconds timeout, const Waker* waker) {
  if (wait_fd(fd_, false, timeout, waker) != WaitResult::kReady) return nullptr;
  const int fd = accept4(fd_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
  if (fd < 0) return nullptr;
  return std::make_unique<TcpStream>(fd);
}

}  // namespace bebop::net
