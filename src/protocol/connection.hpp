#pragma once
// A TCP connection that carries lines of text (POSIX sockets, blocking with poll() timeouts),
// and the listening socket a server accepts them on. Knows nothing of what the lines mean.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

namespace tres::protocol {

// The robot's address, parsed from "tcp://HOST:PORT" (HOST a name, an IPv4 address or
// [IPv6]). Throws core::InputError naming what is wrong.
struct Address {
  std::string host;
  std::uint16_t port = 0;
  std::string text() const;  // back to "tcp://HOST:PORT"
};
Address parse_address(const std::string& text);

// Why a connection could not be opened.
class ConnectError : public std::runtime_error {
 public:
  enum class Reason { refused, unreachable, timeout, unresolved };
  ConnectError(Reason reason, const std::string& message)
      : std::runtime_error(message), reason_(reason) {}
  Reason reason() const { return reason_; }

 private:
  Reason reason_;
};

// What reading a line gave.
struct ReadResult {
  enum class Status { line, closed, timeout, too_long };
  Status status = Status::closed;
  std::string line;  // without its '\n' (and a '\r' before it)
};

class Connection {
 public:
  explicit Connection(int fd);  // takes ownership of a connected socket
  ~Connection();
  Connection(Connection&& other) noexcept;
  Connection& operator=(Connection&& other) noexcept;
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  // Opens a connection within `timeout_s`; throws ConnectError.
  static Connection open(const Address& address, double timeout_s);

  // Sends `line` and a newline; false when the peer has gone (no SIGPIPE).
  bool write_line(const std::string& line);
  // Waits at most `timeout_s` (negative: forever) for a whole line of at most `max_bytes`.
  ReadResult read_line(double timeout_s, std::size_t max_bytes);
  // True when the peer has closed its side (or sent bytes nobody asked for) while idle.
  bool closed_or_noisy();
  // A write that cannot go on for `timeout_s` fails (a peer that stopped reading); negative:
  // writes wait forever.
  void set_send_timeout(double timeout_s);
  // Wakes a reader blocked on this connection from another thread (it then reads `closed`).
  void shut_down();
  int fd() const { return fd_; }

 private:
  void close_fd();
  int fd_ = -1;
  std::string buffer_;  // bytes received after the last line handed out
};

// A listening TCP socket.
class Listener {
 public:
  // Binds and listens; port 0 picks a free port. Throws std::runtime_error naming the address.
  Listener(const std::string& host, std::uint16_t port);
  ~Listener();
  Listener(const Listener&) = delete;
  Listener& operator=(const Listener&) = delete;

  std::uint16_t port() const { return port_; }
  // Waits at most `timeout_s` for a client; nullopt on timeout (or a failed accept).
  std::optional<Connection> accept(double timeout_s);

 private:
  int fd_ = -1;
  std::uint16_t port_ = 0;
};

}  // namespace tres::protocol
