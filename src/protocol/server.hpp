#pragma once
// Serves any robot over the protocol (docs/robot-protocol.md): one thread per connection, the
// robot itself used by one request at a time, a record of every answered trial and action per
// client session so that a repeated request is answered from the record instead of being run
// again. Malformed input gets an error reply; nothing a client sends can stop the server.
// The record can be kept in a file, so that a restarted server still answers repeats.
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <tuple>

#include <nlohmann/json.hpp>

#include "adaptation/journal.hpp"
#include "protocol/connection.hpp"
#include "protocol/messages.hpp"

namespace tres::protocol {

// What a robot must offer to be served. The server calls it from one thread at a time.
class RobotService {
 public:
  virtual ~RobotService() = default;
  // The hello's content (the server sets the protocol version).
  virtual RobotHello describe() const = 0;
  // Runs one trial. Throw ServiceError (e.g. code::invalid_parameters) to refuse it before
  // anything ran; any other exception is reported as code::robot_failure.
  virtual TrialAnswer run_trial(const TrialRequest& request) = 0;
  // One leg moved alone, the body's orientation measured; only for robots that declare
  // kOneLegAction.
  virtual OneLegAnswer one_leg_action(const OneLegAction& action);
};

// A robot that takes real time, for measuring what overlapping computation buys: each answer of
// `inner` is held back until `factor` times its robot time (reset included) has passed since
// the request arrived. Factor 1: a robot as slow as the one it simulates.
class PacedService final : public RobotService {
 public:
  // std::invalid_argument unless factor is finite and >= 0.
  PacedService(RobotService& inner, double factor);
  RobotHello describe() const override { return inner_->describe(); }
  TrialAnswer run_trial(const TrialRequest& request) override;
  OneLegAnswer one_leg_action(const OneLegAction& action) override;

 private:
  RobotService* inner_;
  double factor_;
};

struct ServerOptions {
  std::string host = "127.0.0.1";    // loopback unless told otherwise
  std::uint16_t port = 0;            // 0: a free port (see Server::port)
  std::optional<std::string> token;  // when set, a hello must carry it
  std::size_t max_connections = 16;
  std::size_t max_line_bytes = kMaxLineBytes;
  // A connection is closed (with a "timeout" error) when it has not said hello this many
  // seconds after connecting, or later sends no whole line for idle_timeout seconds: else
  // max_connections silent or dripping clients would lock every other client out. A line is
  // given one deadline however its bytes trickle in. Negative: no limit. RemoteRobot finds a
  // connection closed while it was idle by its ping, and reconnects.
  double hello_timeout = 5;
  double idle_timeout = 120;
  // Where to keep the record of answered trials and actions: every answer is appended and
  // forced to disk before it is sent, and the file is read back at start, so a restarted
  // server answers repeats and resends from it. Empty: the record is in memory only.
  std::optional<std::filesystem::path> record;
  std::FILE* log = nullptr;  // a line per connection and per request; nullptr: silent
};

class Server {
 public:
  // Listens at once (so port() is known before serve()); throws std::runtime_error when the
  // address cannot be bound, core::InputError when the record file cannot be read or is in
  // use by another server.
  Server(RobotService& service, ServerOptions options);
  ~Server();  // stops and joins every thread
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  std::uint16_t port() const { return listener_.port(); }
  void serve();  // accepts clients until stop()
  void start();  // serve() on a thread of its own
  void stop();   // from any thread; closes every connection
  std::size_t requests_run() const { return requests_run_; }  // reached the robot
  std::size_t recorded() const;  // answers in the record, those read from its file included

 private:
  struct Client {
    Connection connection;
    std::thread thread;
    std::atomic<bool> done = false;
  };
  struct Entry {
    std::string request;  // canonical encoding of the typed request: a repeat has the same
    nlohmann::json reply;
    bool running = true;
  };
  struct Reply {
    std::string line;
    bool close = false;
  };
  using Key = std::tuple<std::string, std::string, std::uint64_t>;  // session, type, id
  struct Session {
    std::string name;
    // false for a connection without a session of its own: no later connection can repeat
    // its requests, so they are not written to the record file.
    bool durable = true;
  };

  void handle(Client& client, std::uint64_t number);
  void converse(Connection& connection, std::uint64_t number);
  Reply answer(const std::string& line, std::optional<Session>& session, std::uint64_t number);
  Reply dispatch(const nlohmann::json& message, std::optional<Session>& session,
                 std::uint64_t number);
  template <class Request, class Run>
  Reply measurement(const nlohmann::json& message, const Session& session, const char* id_field,
                    const char* capability, const char* unsupported, Run run);
  template <class Run>
  nlohmann::json recorded(const Key& key, const std::string& request, bool resend, bool durable,
                          Run run);
  void open_record(const std::filesystem::path& path);
  void restore(const std::filesystem::path& path, std::size_t number, std::string_view line);
  void keep(const Key& key, const Entry& entry);
  void reap(bool all);
  void log(const std::string& line);

  RobotService* service_;
  RobotHello description_;  // asked once: a robot's hello does not change
  ServerOptions options_;
  Listener listener_;
  std::atomic<bool> stopping_ = false;
  std::mutex clients_mutex_;
  std::list<std::unique_ptr<Client>> clients_;
  std::mutex robot_mutex_;  // one request at a time on the robot
  mutable std::mutex record_mutex_;
  std::condition_variable record_changed_;
  std::map<Key, Entry> record_;
  std::unique_ptr<adaptation::LineAppender> record_file_;  // holds a lock on it
  std::atomic<std::size_t> requests_run_ = 0;
  std::mutex log_mutex_;
  std::thread background_;
};

}  // namespace tres::protocol
