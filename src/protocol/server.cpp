#include "protocol/server.hpp"

#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "core/clock.hpp"
#include "core/error.hpp"
#include "core/json_input.hpp"

namespace tres::protocol {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

// A reply as a line; never throws on bad UTF-8 (see messages.cpp).
std::string line_of(const json& j) {
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

bool same_token(const std::string& a, const std::string& b) {
  // Compares every byte whatever the first difference, so timing does not leak the token.
  unsigned char difference = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < a.size(); ++i)
    difference |= static_cast<unsigned char>(a[i] ^ (i < b.size() ? b[i] : 0));
  return difference == 0;
}

std::string error_line(const std::string& code, const std::string& message,
                       std::optional<std::uint64_t> id = std::nullopt) {
  return encode(ErrorReply{code, message, id});
}

// The id a request names, when it is a readable one (for the error reply).
std::optional<std::uint64_t> request_id(const json& m, const char* field) {
  const auto it = m.find(field);
  if (it != m.end() && it->is_number_unsigned()) return it->get<std::uint64_t>();
  return std::nullopt;
}

}  // namespace

OneLegAnswer RobotService::one_leg_action(const OneLegAction&) {
  throw ServiceError(code::unsupported, "this robot does not do one-leg actions");
}

PacedService::PacedService(RobotService& inner, double factor) : inner_(&inner), factor_(factor) {
  if (!std::isfinite(factor) || factor < 0)
    throw std::invalid_argument(fmt::format("pace factor {} is not a number >= 0", factor));
}

namespace {
// Sleeps until `factor` x `robot_time` seconds after `start`.
void hold_until(std::chrono::steady_clock::time_point start, double factor, double robot_time) {
  std::this_thread::sleep_until(start +
                                std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                    std::chrono::duration<double>(factor * robot_time)));
}
}  // namespace

TrialAnswer PacedService::run_trial(const TrialRequest& request) {
  const auto start = std::chrono::steady_clock::now();
  TrialAnswer answer = inner_->run_trial(request);
  hold_until(start, factor_, answer.measurement.duration);
  return answer;
}

OneLegAnswer PacedService::one_leg_action(const OneLegAction& action) {
  const auto start = std::chrono::steady_clock::now();
  OneLegAnswer answer = inner_->one_leg_action(action);
  hold_until(start, factor_, answer.duration);
  return answer;
}

Server::Server(RobotService& service, ServerOptions options)
    : service_(&service),
      description_(service.describe()),
      options_(std::move(options)),
      listener_(options_.host, options_.port) {
  description_.protocol = kProtocolVersion;
  if (options_.record) open_record(*options_.record);
}

Server::~Server() {
  stop();
  if (background_.joinable()) background_.join();
  reap(true);
}

void Server::start() {
  background_ = std::thread([this] { serve(); });
}

void Server::stop() {
  stopping_ = true;
  {
    std::lock_guard lock(clients_mutex_);
    for (auto& client : clients_) client->connection.shut_down();
  }
  std::lock_guard lock(record_mutex_);
  record_changed_.notify_all();
}

void Server::log(const std::string& line) {
  if (!options_.log) return;
  std::lock_guard lock(log_mutex_);
  fmt::print(options_.log, "{}\n", line);
  std::fflush(options_.log);
}

void Server::reap(bool all) {
  std::list<std::unique_ptr<Client>> finished;
  {
    std::lock_guard lock(clients_mutex_);
    for (auto it = clients_.begin(); it != clients_.end();) {
      if (all) (*it)->connection.shut_down();
      if (all || (*it)->done) {
        finished.push_back(std::move(*it));
        it = clients_.erase(it);
      } else {
        ++it;
      }
    }
  }
  for (auto& client : finished)
    if (client->thread.joinable()) client->thread.join();
}

void Server::serve() {
  std::uint64_t accepted = 0;
  while (!stopping_) {
    reap(false);
    std::optional<Connection> connection = listener_.accept(0.1);
    if (!connection) continue;
    ++accepted;
    std::lock_guard lock(clients_mutex_);
    if (clients_.size() >= options_.max_connections) {
      connection->write_line(
          error_line(code::busy, fmt::format("this robot serves at most {} connections at once",
                                             options_.max_connections)));
      log(fmt::format("connection {} refused: {} connections already", accepted, clients_.size()));
      continue;
    }
    auto client = std::make_unique<Client>(std::move(*connection));
    Client& c = *client;
    clients_.push_back(std::move(client));
    if (stopping_) c.connection.shut_down();
    c.thread = std::thread([this, &c, accepted] { handle(c, accepted); });
  }
  reap(true);
}

void Server::handle(Client& client, std::uint64_t number) {
  log(fmt::format("connection {} opened", number));
  // Nothing a client sends may end the process: an exception escaping a connection thread
  // would (std::terminate). Whatever happens, only this connection closes.
  try {
    converse(client.connection, number);
  } catch (const std::exception& e) {
    log(fmt::format("connection {}: closed on an internal error: {}", number, e.what()));
  } catch (...) {
    log(fmt::format("connection {}: closed on an unknown internal error", number));
  }
  log(fmt::format("connection {} closed", number));
  client.done = true;
}

// Reads lines and answers each until the client leaves, breaks the framing, or is silent past
// its deadline: the hello's (from connecting), then the idle timeout for each whole line.
void Server::converse(Connection& connection, std::uint64_t number) {
  std::optional<Session> session;
  const Clock::time_point hello_deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(std::max(options_.hello_timeout, 0.0)));
  connection.set_send_timeout(options_.idle_timeout);  // a client that never reads its replies
  while (!stopping_) {
    double wait = options_.idle_timeout;
    if (!session && options_.hello_timeout >= 0) {
      const double left = std::chrono::duration<double>(hello_deadline - Clock::now()).count();
      wait = wait < 0 ? std::max(left, 0.0) : std::clamp(left, 0.0, wait);
    }
    const ReadResult read = connection.read_line(wait, options_.max_line_bytes);
    if (read.status == ReadResult::Status::closed) return;
    if (read.status == ReadResult::Status::timeout) {
      const std::string why =
          session ? fmt::format("no whole line within {} s", options_.idle_timeout)
                  : fmt::format("no hello within {} s of connecting", options_.hello_timeout);
      connection.write_line(error_line(code::timeout, why + "; closing this connection"));
      log(fmt::format("connection {}: {}, closed", number, why));
      return;
    }
    if (read.status == ReadResult::Status::too_long) {
      connection.write_line(error_line(
          code::line_too_long, fmt::format("a line is at most {} bytes; closing this connection",
                                           options_.max_line_bytes)));
      log(fmt::format("connection {}: line too long, closed", number));
      return;
    }
    const Reply reply = answer(read.line, session, number);
    if (!connection.write_line(reply.line) || reply.close) return;
  }
}

Server::Reply Server::answer(const std::string& line, std::optional<Session>& session,
                             std::uint64_t number) {
  try {
    return dispatch(parse_message(line), session, number);
  } catch (const MessageError& e) {
    return {error_line(code::bad_request, e.what())};
  } catch (const std::exception& e) {
    return {error_line(code::robot_failure, e.what())};
  }
}

namespace {

TrialRequest decode(const json& m, const TrialRequest*) {
  return decode_trial(m);
}
OneLegAction decode(const json& m, const OneLegAction*) {
  return decode_one_leg_action(m);
}
std::uint64_t& request_number(TrialAnswer& answer) {
  return answer.trial_id;
}
std::uint64_t& request_number(OneLegAnswer& answer) {
  return answer.action_id;
}
std::uint64_t request_number(const TrialRequest& request) {
  return request.trial_id;
}
std::uint64_t request_number(const OneLegAction& action) {
  return action.action_id;
}
void decode_answer(const json& answer, const TrialAnswer*) {
  decode_trial_answer(answer);
}
void decode_answer(const json& answer, const OneLegAnswer*) {
  decode_one_leg_answer(answer);
}

// The encoded answer, checked to decode as clients will decode it: a record that no client
// can read would be replayed, unreadable, to every resend.
template <class Answer>
json checked_encoding(const Answer& answer) {
  json encoded;
  try {
    encoded = core::parse_json(encode(answer), "the robot's answer",
                               {.max_depth = kMaxDepth, .max_bytes = kMaxLineBytes});
  } catch (const core::InputError& e) {
    throw std::runtime_error(fmt::format("{}; nothing was recorded", e.what()));
  }
  try {
    decode_answer(encoded, &answer);
  } catch (const MessageError& e) {
    throw std::runtime_error(fmt::format(
        "the robot's answer is not a valid message ({}); nothing was recorded", e.what()));
  }
  return encoded;
}

double canonical_number(double x) {
  return x == 0 ? 0.0 : x;  // -0 and 0 are the same request
}
void canonical_numbers(std::vector<double>& values) {
  for (double& x : values) x = canonical_number(x);
}

// What tells a repeat from a conflict: the typed request, encoded. Unknown fields, "resend",
// and the spelling of numbers (1, 1.0, 1e0) do not count; the protocol ignores them.
std::string canonical(TrialRequest request) {
  request.resend = false;
  canonical_numbers(request.parameters);
  if (request.duration) request.duration = canonical_number(*request.duration);
  return encode(request);
}
std::string canonical(OneLegAction action) {
  action.resend = false;
  canonical_numbers(action.joint_targets);
  if (action.duration) action.duration = canonical_number(*action.duration);
  return encode(action);
}

// The canonical request of a record file's entry (of either type).
std::string canonical_of(const std::string& type, const json& request) {
  if (type == "trial") return canonical(decode_trial(request));
  if (type == "one_leg_action") return canonical(decode_one_leg_action(request));
  throw MessageError(fmt::format("unknown request type '{}'", type));
}

}  // namespace

// A trial or a one-leg action: decoded, refused when the robot cannot do it, run at most once
// per (session, type, id); every failure becomes the protocol's error line for that id.
template <class Request, class Run>
Server::Reply Server::measurement(const json& m, const Session& session, const char* id_field,
                                  const char* capability, const char* unsupported, Run run) {
  const std::string type = m["type"].get<std::string>();
  const std::optional<std::uint64_t> id = request_id(m, id_field);
  try {
    const Request request = decode(m, static_cast<const Request*>(nullptr));
    if (!description_.can(capability)) throw ServiceError(code::unsupported, unsupported);
    const std::uint64_t number = request_number(request);
    const Key key{session.name, type, number};
    json reply = recorded(key, canonical(request), request.resend, session.durable, [&] {
      auto answer = run(request);
      request_number(answer) = number;
      answer.replayed = false;
      return checked_encoding(answer);
    });
    const std::string line = line_of(reply);
    log(fmt::format("session '{}' {} {}: {}", session.name, type, number, line));
    return {line};
  } catch (const ServiceError& e) {
    return {error_line(e.code(), e.what(), id)};
  } catch (const MessageError& e) {
    return {error_line(code::bad_request, e.what(), id)};
  } catch (const std::exception& e) {
    return {error_line(code::robot_failure, e.what(), id)};
  }
}

Server::Reply Server::dispatch(const json& m, std::optional<Session>& session,
                               std::uint64_t number) {
  const std::string type = m["type"].get<std::string>();
  if (type == "hello") {
    const Hello hello = decode_hello(m);
    if (hello.protocol != kProtocolVersion)
      return {error_line(code::unsupported_version,
                         fmt::format("this robot speaks protocol version {}, not {}",
                                     kProtocolVersion, hello.protocol)),
              true};
    if (options_.token && !(hello.token && same_token(*hello.token, *options_.token)))
      return {error_line(code::unauthorized,
                         hello.token ? "wrong token" : "this robot requires a token"),
              true};
    // Without a session of its own, a client's requests are recorded for its connection only.
    session = hello.session.empty() ? Session{fmt::format("connection-{}", number), false}
                                    : Session{hello.session, true};
    log(fmt::format("connection {}: hello from '{}', session '{}'", number, hello.client,
                    session->name));
    return {encode(description_)};
  }
  if (!session) return {error_line(code::hello_first, "send a hello first")};
  if (type == "ping") return {pong_message()};
  if (type == "trial")
    return measurement<TrialRequest>(m, *session, "trial_id", kGaitTrial,
                                     "this robot does not run gait trials",
                                     [&](const TrialRequest& r) { return service_->run_trial(r); });
  if (type == "one_leg_action")
    return measurement<OneLegAction>(
        m, *session, "action_id", kOneLegAction, "this robot does not do one-leg actions",
        [&](const OneLegAction& a) { return service_->one_leg_action(a); });
  return {error_line(code::bad_request, fmt::format("unknown message type '{}'", type))};
}

// Runs a request at most once per (session, type, id): a repeat waits for the first to finish
// and gets its answer; a failed or refused run leaves no record (nothing was measured).
template <class Run>
json Server::recorded(const Key& key, const std::string& request, bool resend, bool durable,
                      Run run) {
  std::unique_lock lock(record_mutex_);
  while (true) {
    const auto it = record_.find(key);
    if (it == record_.end()) break;
    if (it->second.request != request)
      throw ServiceError(code::conflict,
                         fmt::format("{} {} of this session was another request: {}",
                                     std::get<1>(key), std::get<2>(key), it->second.request));
    if (!it->second.running) {
      json reply = it->second.reply;
      reply["replayed"] = true;
      return reply;
    }
    record_changed_.wait(lock);
    if (stopping_) throw ServiceError(code::robot_failure, "the robot server is stopping");
  }
  if (resend)
    throw ServiceError(code::no_record,
                       fmt::format("no record of {} {} in this session: it never ran here, or "
                                   "the server was restarted since",
                                   std::get<1>(key), std::get<2>(key)));
  record_[key] = Entry{request, json(), true};
  lock.unlock();
  json reply;
  try {
    std::lock_guard robot(robot_mutex_);
    reply = run();
    ++requests_run_;
    // On disk before anyone is answered (and under the robot's lock: one append at a time).
    if (durable) keep(key, Entry{request, reply, false});
  } catch (...) {
    lock.lock();
    record_.erase(key);
    record_changed_.notify_all();
    throw;
  }
  lock.lock();
  Entry& entry = record_.at(key);
  entry.reply = reply;
  entry.running = false;
  record_changed_.notify_all();
  return reply;
}

std::size_t Server::recorded() const {
  std::lock_guard lock(record_mutex_);
  return record_.size();
}

// --- the record file -----------------------------------------------------------------
// One line per answer: {"session": S, "type": "trial", "id": N, "request": {...},
// "answer": {...}, "time": "..."}. Appended with one write and fsynced before the answer is
// sent, so a line cut short by a crash was never answered: it is dropped on reading.

namespace {

core::InputError record_error(const std::filesystem::path& path, std::size_t number,
                              const std::string& what) {
  return core::InputError(
      fmt::format("record file '{}' line {}: {} (was it written by another program, or edited?)",
                  path.string(), number, what));
}

std::string read_text(const std::filesystem::path& path) {
  return core::read_input_file(path, "the record file", core::kMaxJournalBytes);
}

// The key and canonical request of one record line; MessageError when it is not one.
std::pair<std::tuple<std::string, std::string, std::uint64_t>, std::string> record_entry(
    const json& entry) {
  const auto text = [&](const char* name) {
    if (!entry.is_object() || !entry.contains(name) || !entry[name].is_string())
      throw MessageError(fmt::format("no string '{}'", name));
    return entry[name].get<std::string>();
  };
  const std::string session = text("session"), type = text("type");
  if (!entry.contains("id") || !entry["id"].is_number_unsigned())
    throw MessageError("no whole number 'id'");
  for (const char* name : {"request", "answer"})
    if (!entry.contains(name) || !entry[name].is_object())
      throw MessageError(fmt::format("no object '{}'", name));
  // An answer no client could read would be replayed, unreadable, to every repeat.
  if (type == "trial")
    decode_trial_answer(entry["answer"]);
  else
    decode_one_leg_answer(entry["answer"]);
  return {{session, type, entry["id"].get<std::uint64_t>()}, canonical_of(type, entry["request"])};
}

}  // namespace

void Server::open_record(const std::filesystem::path& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error))
    throw core::InputError(
        fmt::format("record file '{}' is a directory; give a file name", path.string()));
  try {
    record_file_ = std::make_unique<adaptation::LineAppender>(path, false, true);
  } catch (const std::runtime_error& e) {
    throw core::InputError(e.what());
  }
  if (::flock(record_file_->fd(), LOCK_EX | LOCK_NB) != 0)
    throw core::InputError(fmt::format(
        "record file '{}' is in use by another robot server: give each its own", path.string()));
  const std::string text = read_text(path);
  const std::size_t whole = text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
  if (whole < text.size() && ::ftruncate(record_file_->fd(), static_cast<off_t>(whole)) != 0)
    throw core::InputError(core::system_error_text("cannot drop the cut last line of", path));
  std::size_t number = 0;
  for (std::size_t start = 0; start < whole; start = text.find('\n', start) + 1)
    restore(path, ++number, std::string_view(text).substr(start, text.find('\n', start) - start));
}

// One line of the record file back into the record.
void Server::restore(const std::filesystem::path& path, std::size_t number, std::string_view line) {
  // A line holds a request and an answer, each a message within the protocol's limits.
  const core::JsonLimits limits{.max_depth = kMaxDepth + 1, .max_bytes = 3 * kMaxLineBytes};
  const json entry = core::parse_json(
      line, fmt::format("record file '{}' line {}", path.string(), number), limits);
  try {
    const auto [key, request] = record_entry(entry);
    record_[key] = Entry{request, entry["answer"], false};
  } catch (const MessageError& e) {
    throw record_error(path, number, e.what());
  }
}

void Server::keep(const Key& key, const Entry& entry) {
  if (!record_file_) return;
  nlohmann::ordered_json line{
      {"session", std::get<0>(key)}, {"type", std::get<1>(key)},
      {"id", std::get<2>(key)},      {"request", core::parse_json(entry.request, "a request")},
      {"answer", entry.reply},       {"time", core::utc_timestamp()}};
  try {
    record_file_->append(line.dump(-1, ' ', false, json::error_handler_t::replace));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(fmt::format(
        "the robot ran it, but its answer could not be recorded ({}); it is not answered",
        e.what()));
  }
}

}  // namespace tres::protocol
