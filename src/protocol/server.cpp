#include "protocol/server.hpp"

#include <fmt/format.h>

namespace tres::protocol {
namespace {

using nlohmann::json;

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

Server::Server(RobotService& service, ServerOptions options)
    : service_(&service),
      description_(service.describe()),
      options_(std::move(options)),
      listener_(options_.host, options_.port) {
  description_.protocol = kProtocolVersion;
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
  std::optional<std::string> session;
  log(fmt::format("connection {} opened", number));
  while (!stopping_) {
    const ReadResult read = client.connection.read_line(-1, options_.max_line_bytes);
    if (read.status == ReadResult::Status::closed) break;
    if (read.status == ReadResult::Status::too_long) {
      client.connection.write_line(error_line(
          code::line_too_long, fmt::format("a line is at most {} bytes; closing this connection",
                                           options_.max_line_bytes)));
      log(fmt::format("connection {}: line too long, closed", number));
      break;
    }
    Reply reply;
    try {
      reply = dispatch(parse_message(read.line), session, number);
    } catch (const MessageError& e) {
      reply.line = error_line(code::bad_request, e.what());
    } catch (const std::exception& e) {
      reply.line = error_line(code::robot_failure, e.what());
    }
    if (!client.connection.write_line(reply.line) || reply.close) break;
  }
  log(fmt::format("connection {} closed", number));
  client.done = true;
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
  json encoded = json::parse(encode(answer));
  try {
    decode_answer(encoded, &answer);
  } catch (const MessageError& e) {
    throw std::runtime_error(fmt::format(
        "the robot's answer is not a valid message ({}); nothing was recorded", e.what()));
  }
  return encoded;
}

}  // namespace

// A trial or a one-leg action: decoded, refused when the robot cannot do it, run at most once
// per (session, type, id); every failure becomes the protocol's error line for that id.
template <class Request, class Run>
Server::Reply Server::measurement(const json& m, const std::string& session, const char* id_field,
                                  const char* capability, const char* unsupported, Run run) {
  const std::string type = m["type"].get<std::string>();
  const std::optional<std::uint64_t> id = request_id(m, id_field);
  try {
    const Request request = decode(m, static_cast<const Request*>(nullptr));
    if (!description_.can(capability)) throw ServiceError(code::unsupported, unsupported);
    const std::uint64_t number = request_number(request);
    json reply = recorded({session, type, number}, m, request.resend, [&] {
      auto answer = run(request);
      request_number(answer) = number;
      answer.replayed = false;
      return checked_encoding(answer);
    });
    log(fmt::format("session '{}' {} {}: {}", session, type, number, reply.dump()));
    return {reply.dump()};
  } catch (const ServiceError& e) {
    return {error_line(e.code(), e.what(), id)};
  } catch (const MessageError& e) {
    return {error_line(code::bad_request, e.what(), id)};
  } catch (const std::exception& e) {
    return {error_line(code::robot_failure, e.what(), id)};
  }
}

Server::Reply Server::dispatch(const json& m, std::optional<std::string>& session,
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
    session = hello.session.empty() ? fmt::format("connection-{}", number) : hello.session;
    log(fmt::format("connection {}: hello from '{}', session '{}'", number, hello.client,
                    *session));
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
json Server::recorded(const Key& key, const json& message, bool resend, Run run) {
  json canonical = message;
  canonical.erase("resend");
  const std::string request = canonical.dump();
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

}  // namespace tres::protocol
