#pragma once
// Thin POSIX socket wrappers (IPv4) with timeouts and a Waker, so every blocking wait of the
// source can be cut short by interrupt() (Ctrl-C must end a run within a second).

#include <chrono>
#include <memory>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace bebop::net {

struct Endpoint {
  std::string address;  // dotted IPv4
  std::uint16_t port = 0;
  std::string to_string() const { return address + ":" + std::to_string(port); }
};

// A self-pipe: wake() makes every wait that includes it return at once (and stay woken).
class Waker {
 public:
  Waker();
  ~Waker();
  Waker(const Waker&) = delete;
  Waker& operator=(const Waker&) = delete;
  void wake();  // async-signal and thread safe
  bool woken() const;
  int fd() const { return fds_[0]; }

 private:
  int fds_[2] = {-1, -1};
};

enum class WaitResult { kReady, kTimeout, kWoken };
// Waits until `fd` is readable (or writable), the timeout passes or `waker` fires.
WaitResult wait_fd(int fd, bool for_write, std::chrono::milliseconds timeout, const Waker* waker);

// Waits until any of `fds` is readable, the timeout passes or `waker` fires.
WaitResult wait_fds(const std::vector<int>& fds, std::chrono::milliseconds timeout, const Waker* waker);

class UdpSocket {
 public:
  // Binds to address:port (port 0: any free port). Throws std::runtime_error naming both.
  UdpSocket(const std::string& address, std::uint16_t port);
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;
  std::uint16_t local_port() const;
  void set_receive_buffer(int bytes);
  bool send_to(const Endpoint& to, const std::uint8_t* data, std::size_t size);
  // One datagram, or nullopt on timeout / wake. `from` gets the sender.
  std::optional<std::vector<std::uint8_t>> receive(std::chrono::milliseconds timeout, const Waker* waker,
                                                   Endpoint* from = nullptr);
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
};

class TcpStream {
 public:
  explicit TcpStream(int fd) : fd_(fd) {}
  ~TcpStream();
  TcpStream(const TcpStream&) = delete;
  TcpStream& operator=(const TcpStream&) = delete;
  // Connects within `timeout`; throws std::runtime_error ("connect to A:P: reason"), or returns
  // nullptr when woken.
  static std::unique_ptr<TcpStream> connect(const Endpoint& to, std::chrono::milliseconds timeout, const Waker* waker);
  bool send_all(const std::uint8_t* data, std::size_t size, std::chrono::milliseconds timeout, const Waker* waker);
  // Some bytes (appended), 0 on orderly close, -1 on timeout / wake / error.
  long receive_some(std::string* out, std::chrono::milliseconds timeout, const Waker* waker);
  Endpoint peer() const;
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
};

class TcpListener {
 public:
  TcpListener(const std::string& address, std::uint16_t port);
  ~TcpListener();
  std::unique_ptr<TcpStream> accept(std::chrono::milliseconds timeout, const Waker* waker);
  std::uint16_t local_port() const;

 private:
  int fd_ = -1;
};

bool is_loopback(const std::string& ipv4);

}  // namespace bebop::net
