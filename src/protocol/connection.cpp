#include "protocol/connection.hpp"

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <utility>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/parse.hpp"

namespace tres::protocol {
namespace {

using Clock = std::chrono::steady_clock;

int milliseconds(double seconds) {
  if (seconds < 0) return -1;
  return static_cast<int>(std::min(seconds * 1000.0, 2.0e9));
}

// Remaining poll() timeout until `deadline` (-1 for none).
int remaining_ms(const std::optional<Clock::time_point>& deadline) {
  if (!deadline) return -1;
  const auto left =
      std::chrono::duration_cast<std::chrono::milliseconds>(*deadline - Clock::now()).count();
  return static_cast<int>(std::max<long long>(0, left));
}

void set_blocking(int fd, bool blocking) {
  const int flags = ::fcntl(fd, F_GETFL, 0);
  ::fcntl(fd, F_SETFL, blocking ? flags & ~O_NONBLOCK : flags | O_NONBLOCK);
}

struct AddressList {
  addrinfo* list = nullptr;
  ~AddressList() {
    if (list) ::freeaddrinfo(list);
  }
};

}  // namespace

std::string Address::text() const {
  const bool ipv6 = host.find(':') != std::string::npos;
  return ipv6 ? fmt::format("tcp://[{}]:{}", host, port) : fmt::format("tcp://{}:{}", host, port);
}

Address parse_address(const std::string& text) {
  auto bad = [&](const std::string& why) {
    return core::InputError(fmt::format(
        "robot address '{}': {} (expected tcp://HOST:PORT, e.g. tcp://127.0.0.1:5555)", text, why));
  };
  const std::string scheme = "tcp://";
  if (!text.starts_with(scheme)) throw bad("it does not start with tcp://");
  const std::string rest = text.substr(scheme.size());
  Address address;
  std::string port_text;
  if (rest.starts_with("[")) {
    const std::size_t close = rest.find(']');
    if (close == std::string::npos || close + 1 >= rest.size() || rest[close + 1] != ':')
      throw bad("an IPv6 host is written [HOST]:PORT");
    address.host = rest.substr(1, close - 1);
    port_text = rest.substr(close + 2);
  } else {
    const std::size_t colon = rest.rfind(':');
    if (colon == std::string::npos) throw bad("there is no :PORT");
    address.host = rest.substr(0, colon);
    port_text = rest.substr(colon + 1);
  }
  if (address.host.empty()) throw bad("there is no host");
  const auto port = core::parse_number(port_text);
  if (!port || *port != static_cast<int>(*port) || *port < 1 || *port > 65535 ||
      port_text.find_first_not_of("0123456789") != std::string::npos)
    throw bad(fmt::format("the port '{}' is not a number from 1 to 65535", port_text));
  address.port = static_cast<std::uint16_t>(*port);
  return address;
}

Connection::Connection(int fd) : fd_(fd) {}
Connection::~Connection() {
  close_fd();
}
Connection::Connection(Connection&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), buffer_(std::move(other.buffer_)) {}
Connection& Connection::operator=(Connection&& other) noexcept {
  if (this != &other) {
    close_fd();
    fd_ = std::exchange(other.fd_, -1);
    buffer_ = std::move(other.buffer_);
  }
  return *this;
}

void Connection::close_fd() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

Connection Connection::open(const Address& address, double timeout_s) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  AddressList found;
  const std::string port = std::to_string(address.port);
  const int status = ::getaddrinfo(address.host.c_str(), port.c_str(), &hints, &found.list);
  if (status != 0)
    throw ConnectError(
        ConnectError::Reason::unresolved,
        fmt::format("cannot find the robot's host '{}': {}", address.host, ::gai_strerror(status)));
  std::string failure = "no address";
  ConnectError::Reason reason = ConnectError::Reason::unreachable;
  for (const addrinfo* a = found.list; a; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    set_blocking(fd, false);
    int result = ::connect(fd, a->ai_addr, a->ai_addrlen);
    if (result != 0 && errno == EINPROGRESS) {
      pollfd p{fd, POLLOUT, 0};
      const int ready = ::poll(&p, 1, milliseconds(timeout_s));
      if (ready == 0) {
        ::close(fd);
        reason = ConnectError::Reason::timeout;
        failure = fmt::format("no answer within {} s", timeout_s);
        continue;
      }
      int error = 0;
      socklen_t length = sizeof error;
      ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &error, &length);
      errno = error;
      result = error == 0 ? 0 : -1;
    }
    if (result != 0) {
      reason =
          errno == ECONNREFUSED ? ConnectError::Reason::refused : ConnectError::Reason::unreachable;
      failure = errno == ECONNREFUSED ? "connection refused: nothing listens there"
                                      : std::string(std::strerror(errno));
      ::close(fd);
      continue;
    }
    set_blocking(fd, true);
    const int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    ::setsockopt(fd, SOL_SOCKET, SO_KEEPALIVE, &one, sizeof one);
    return Connection(fd);
  }
  throw ConnectError(reason,
                     fmt::format("cannot connect to the robot at {}: {}", address.text(), failure));
}

bool Connection::write_line(const std::string& line) {
  std::string text = line;
  text.push_back('\n');
  std::size_t sent = 0;
  while (sent < text.size()) {
    const ssize_t n = ::send(fd_, text.data() + sent, text.size() - sent, MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    sent += static_cast<std::size_t>(n);
  }
  return true;
}

ReadResult Connection::read_line(double timeout_s, std::size_t max_bytes) {
  std::optional<Clock::time_point> deadline;
  if (timeout_s >= 0)
    deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                  std::chrono::duration<double>(timeout_s));
  std::size_t searched = 0;
  while (true) {
    const std::size_t newline = buffer_.find('\n', searched);
    if (newline != std::string::npos) {
      if (newline > max_bytes) return {ReadResult::Status::too_long, {}};
      std::string line = buffer_.substr(0, newline);
      buffer_.erase(0, newline + 1);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      return {ReadResult::Status::line, std::move(line)};
    }
    searched = buffer_.size();
    if (buffer_.size() > max_bytes) return {ReadResult::Status::too_long, {}};
    pollfd p{fd_, POLLIN, 0};
    const int ready = ::poll(&p, 1, remaining_ms(deadline));
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0) return {ReadResult::Status::timeout, {}};
    char chunk[65536];
    const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return {ReadResult::Status::closed, {}};
    buffer_.append(chunk, static_cast<std::size_t>(n));
  }
}

bool Connection::closed_or_noisy() {
  if (!buffer_.empty()) return true;
  pollfd p{fd_, POLLIN, 0};
  return ::poll(&p, 1, 0) != 0;
}

void Connection::set_send_timeout(double timeout_s) {
  timeval limit{};
  if (timeout_s >= 0) {
    const double seconds = std::min(timeout_s, 1.0e9);
    limit.tv_sec = static_cast<time_t>(seconds);
    limit.tv_usec = static_cast<suseconds_t>((seconds - static_cast<double>(limit.tv_sec)) * 1e6);
    if (limit.tv_sec == 0 && limit.tv_usec == 0) limit.tv_usec = 1;  // zero would mean forever
  }
  ::setsockopt(fd_, SOL_SOCKET, SO_SNDTIMEO, &limit, sizeof limit);
}

void Connection::shut_down() {
  if (fd_ >= 0) ::shutdown(fd_, SHUT_RDWR);
}

Listener::Listener(const std::string& host, std::uint16_t port) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE;
  AddressList found;
  const std::string port_text = std::to_string(port);
  const int status = ::getaddrinfo(host.c_str(), port_text.c_str(), &hints, &found.list);
  if (status != 0)
    throw core::InputError(
        fmt::format("--host '{}': cannot find that address ({})", host, ::gai_strerror(status)));
  std::string failure = "no address";
  for (const addrinfo* a = found.list; a; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    const int one = 1;
    ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    if (::bind(fd, a->ai_addr, a->ai_addrlen) != 0 || ::listen(fd, 16) != 0) {
      failure = std::strerror(errno);
      ::close(fd);
      continue;
    }
    sockaddr_storage bound{};
    socklen_t length = sizeof bound;
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &length);
    port_ =
        ntohs(bound.ss_family == AF_INET6 ? reinterpret_cast<const sockaddr_in6*>(&bound)->sin6_port
                                          : reinterpret_cast<const sockaddr_in*>(&bound)->sin_port);
    fd_ = fd;
    return;
  }
  throw std::runtime_error(fmt::format("cannot listen on {} port {}: {}", host, port, failure));
}

Listener::~Listener() {
  if (fd_ >= 0) ::close(fd_);
}

std::optional<Connection> Listener::accept(double timeout_s) {
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, milliseconds(timeout_s)) <= 0) return std::nullopt;
  const int fd = ::accept4(fd_, nullptr, nullptr, SOCK_CLOEXEC);
  if (fd < 0) return std::nullopt;
  const int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  return Connection(fd);
}

}  // namespace tres::protocol
