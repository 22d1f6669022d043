#include "common/transport.h"

#include <zmq.h>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstring>
#include <optional>
#include <thread>

#include "common/errors.h"
#include "common/format.h"
#include "common/ipc_socket.h"
#include "common/stage.h"
#include "common/stream_keys.h"

namespace fbmr {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

int toMilliseconds(double s) { return static_cast<int>(std::clamp(s * 1e3, 0.0, 2.0e9)); }

// zmq::poll, treating a signal (EINTR) as a timeout: the caller then checks stopRequested().
void pollFor(zmq::pollitem_t* items, std::size_t n, int ms) {
  try {
    zmq::poll(items, n, std::chrono::milliseconds(ms));
  } catch (const zmq::error_t& e) {
    if (e.num() != EINTR) throw;
    for (std::size_t k = 0; k < n; ++k) items[k].revents = 0;
  }
}

// A disconnect is also how ZeroMQ refuses a part over ZMQ_MAXMSGSIZE: say so when a limit is set.
std::string partLimitNote(std::int64_t limitBytes) {
  if (limitBytes <= 0) return "";
  return " (or it sent a message part over the " + formatted("%.0f", static_cast<double>(limitBytes)) +
         "-byte limit of this scene's messages)";
}

// Whether a stream uses CURVE: always with a key directory, and a tcp stream must have one (it
// may cross a network; an ipc socket is open only to this user). InputError otherwise.
bool usesCurve(const std::string& flag, const std::string& endpoint, const std::string& keysDir) {
  if (keysDir.empty()) {
    if (endpoint.starts_with("tcp://"))
      throw InputError(flag + " " + endpoint +
                       ": a tcp stream is authenticated and encrypted (CURVE): give --keys "
                       "DIR, made once with `simulate --make-keys DIR` and copied to every host (docs/stream.md)");
    return false;
  }
  if (!zmq_has("curve"))
    throw InputError(flag + " " + endpoint +
                     ": this libzmq was built without CURVE (zmq_has(\"curve\") is 0), so "
                     "the stream cannot be authenticated; use ipc:// on one host");
  return true;
}

std::array<std::uint8_t, 32> decodeKey(const std::string& z85) {
  std::array<std::uint8_t, 32> key{};
  if (!zmq_z85_decode(key.data(), z85.c_str())) throw InputError("--keys: not a Z85 key: " + z85);
  return key;
}

// Watches a socket's connections through ZeroMQ's socket monitor: each event is two parts, a
// 6-byte (event uint16, value uint32) part and the endpoint.
void attachMonitor(zmq::socket_t& socket, zmq::socket_t& monitor, int events, const std::string& what) {
  static int counter = 0;
  const std::string address = "inproc://fbmr-monitor-" + std::to_string(++counter);
  if (zmq_socket_monitor(socket.handle(), address.c_str(), events) != 0)
    throw IoError(what + ": cannot monitor the connections: " + zmq_strerror(zmq_errno()));
  monitor.connect(address);
}

bool nextMonitorEvent(zmq::socket_t& monitor, unsigned& event, unsigned& value) {
  std::vector<zmq::message_t> parts;
  if (!zmq::recv_multipart(monitor, std::back_inserter(parts), zmq::recv_flags::dontwait)) return false;
  if (parts.empty() || parts[0].size() < 6) return true;
  std::uint16_t e = 0;
  std::uint32_t v = 0;
  std::memcpy(&e, parts[0].data(), 2);
  std::memcpy(&v, static_cast<const char*>(parts[0].data()) + 2, 4);
  event = e;
  value = v;
  return true;
}

constexpr const char* c_zapEndpoint = "inproc://zeromq.zap.01";  // fixed by ZAP (ZeroMQ RFC 27)

}  // namespace

// ---------------------------------------------------------------------------------------------
// Answers ZeroMQ's authentication requests (ZAP, ZeroMQ RFC 27) for every publisher. With a key
// (a CURVE publisher) a client is admitted only if its public key is the study's subscriber key;
// without one (ipc://, NULL mechanism) every client is. Each admitted connection gets its own
// user id, "connection-K", which ZeroMQ attaches to every message the connection sends
// (property "User-Id"): the subscriptions the publisher reads name their connection. Runs on its
// own thread so a handshake completes while the publisher computes.
class ZapHandler {
 public:
  ZapHandler(zmq::context_t& context, std::optional<std::array<std::uint8_t, 32>> allowedClientKey)
      : allowed_(allowedClientKey),
        requests_(context, zmq::socket_type::rep),
        stop_(context, zmq::socket_type::pair),
        stopped_(context, zmq::socket_type::pair) {
    static int counter = 0;
    const std::string stopAddress = "inproc://fbmr-zap-stop-" + std::to_string(++counter);
    requests_.bind(c_zapEndpoint);
    stop_.bind(stopAddress);
    stopped_.connect(stopAddress);
    thread_ = std::thread([this] { serve(); });
  }
  ~ZapHandler() {
    stop_.send(zmq::str_buffer("stop"), zmq::send_flags::none);
    thread_.join();
  }

 private:
  void serve() {
    for (;;) {
      zmq::pollitem_t items[2] = {{requests_.handle(), 0, ZMQ_POLLIN, 0}, {stopped_.handle(), 0, ZMQ_POLLIN, 0}};
      pollFor(items, 2, -1);
      if (items[1].revents & ZMQ_POLLIN) return;
      if (items[0].revents & ZMQ_POLLIN) answer();
    }
  }
  bool admits(const std::vector<zmq::message_t>& request) const {
    if (request.size() < 6) return false;
    if (!allowed_) return request[5].to_string_view() == "NULL";
    return request.size() >= 7 && request[5].to_string_view() == "CURVE" && request[6].size() == allowed_->size() &&
           std::memcmp(request[6].data(), allowed_->data(), allowed_->size()) == 0;
  }
  // Request: version, request id, domain, address, identity, mechanism, credentials (CURVE: the
  // client's 32-byte key). Reply: version, request id, status code, status text, user id, metadata.
  void answer() {
    std::vector<zmq::message_t> request;
    if (!zmq::recv_multipart(requests_, std::back_inserter(request), zmq::recv_flags::dontwait)) return;
    const bool admitted = admits(request);
    const std::string userId = admitted ? "connection-" + std::to_string(++admittedConnections_) : "";
    std::array<zmq::message_t, 6> reply;
    reply[0] = zmq::message_t(std::string_view("1.0"));
    reply[1] = request.size() >= 2 ? zmq::message_t(request[1].data(), request[1].size()) : zmq::message_t();
    reply[2] = zmq::message_t(std::string_view(admitted ? "200" : "400"));
    reply[3] = zmq::message_t(std::string_view(admitted ? "OK" : "not the study's subscriber key"));
    reply[4] = zmq::message_t(std::string_view(userId));
    reply[5] = zmq::message_t();
    (void)zmq::send_multipart(requests_, reply);
  }
  std::optional<std::array<std::uint8_t, 32>> allowed_;
  std::uint64_t admittedConnections_ = 0;
  zmq::socket_t requests_, stop_, stopped_;
  std::thread thread_;
};

struct Publisher::Zmq {
  zmq::context_t context{1};  // one I/O thread: the monitor's events arrive in the order they happened
  std::unique_ptr<ZapHandler> zap;
  zmq::socket_t monitor{context, zmq::socket_type::pair};
  zmq::socket_t socket{context, zmq::socket_type::xpub};
};

Publisher::Publisher(const PublisherOptions& options) : zmq_(std::make_unique<Zmq>()), options_(options) {
  auto& s = zmq_->socket;
  s.set(zmq::sockopt::xpub_nodrop, 1);
  // Every subscription and unsubscription reaches us, repeated ones too, and one unsubscription
  // per subscribed connection that closes (without a User-Id: ZeroMQ's own).
  s.set(zmq::sockopt::xpub_verboser, 1);
  s.set(zmq::sockopt::sndhwm, options.highWaterMark);
  s.set(zmq::sockopt::linger, toMilliseconds(options.stallTimeout_s));
  std::optional<std::array<std::uint8_t, 32>> allowedClientKey;
  if (usesCurve("--publish", options.endpoint, options.keysDir)) {
    const StreamKeys keys = readPublisherKeys(options.keysDir);
    allowedClientKey = decodeKey(keys.subscriber.public_z85);
    s.set(zmq::sockopt::curve_server, 1);
    s.set(zmq::sockopt::curve_secretkey, keys.publisher.secret_z85);
  }
  // A ZAP domain makes every handshake, NULL included, go through the handler (one user id each).
  zmq_->zap = std::make_unique<ZapHandler>(zmq_->context, allowedClientKey);
  s.set(zmq::sockopt::zap_domain, "fbmr");
  attachMonitor(
      s, zmq_->monitor,
      ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL | ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL | ZMQ_EVENT_HANDSHAKE_FAILED_AUTH,
      "--publish " + options.endpoint);
  bindEndpoint();
  if (options.waitForSubscribers > 0) waitForSubscribers();
}

void Publisher::bindEndpoint() {
  auto& s = zmq_->socket;
  if (options_.endpoint.starts_with("ipc://")) {
    ipc_ = std::make_unique<BoundIpcSocket>(options_.endpoint.substr(6));
    s.set(zmq::sockopt::use_fd, ipc_->fd());
  }
  try {
    s.bind(options_.endpoint);
  } catch (const zmq::error_t& e) {
    throw IoError("--publish " + options_.endpoint + ": cannot bind: " + e.what());
  }
  if (ipc_) ipc_->release();  // ZeroMQ closes it with the socket
}

void Publisher::waitForSubscribers() {
  log("waiting for " + std::to_string(options_.waitForSubscribers) + " subscriber(s) on " + options_.endpoint);
  const auto t0 = Clock::now();
  while (subscribers_ < options_.waitForSubscribers) {
    if (secondsSince(t0) > options_.waitTimeout_s)
      throw ProtocolError("--wait " + std::to_string(options_.waitForSubscribers) + ": only " +
                          std::to_string(subscribers_) + " subscriber(s) on " + options_.endpoint + " after " +
                          std::to_string(static_cast<int>(options_.waitTimeout_s)) + " s");
    zmq::pollitem_t items[2] = {{zmq_->socket.handle(), 0, ZMQ_POLLIN, 0}, {zmq_->monitor.handle(), 0, ZMQ_POLLIN, 0}};
    pollFor(items, 2, 100);
    drainEvents();
    throwIfStopRequested("--wait on " + options_.endpoint);
  }
}

Publisher::~Publisher() {
  // Stopped by a signal: leave at once, whatever is still queued for a stopped subscriber.
  if (stopRequested()) zmq_->socket.set(zmq::sockopt::linger, 0);
}

std::string Publisher::countText() const {
  return std::to_string(subscribers_) +
         (options_.waitForSubscribers > 0 ? "/" + std::to_string(options_.waitForSubscribers) : "");
}

// Subscriptions to end are counted per connection, by the user id the ZAP handler gave it: a
// connection is counted once it has subscribed, once however often it subscribes, and a
// connection that never subscribes is never counted.
void Publisher::drainEvents() {
  zmq::message_t msg;
  while (zmq_->socket.recv(msg, zmq::recv_flags::dontwait)) {
    const auto* b = static_cast<const char*>(msg.data());
    noteSubscription(b, msg.size());
    if (msg.size() < 1 || (b[0] != 0 && b[0] != 1) || std::string_view(b + 1, msg.size() - 1) != "end") continue;
    const char* userId = zmq_msg_gets(msg.handle(), "User-Id");
    if (b[0] == 1)
      countSubscription(userId ? userId : "");
    else
      countUnsubscription(userId);
  }
  unsigned event = 0, value = 0;
  while (nextMonitorEvent(zmq_->monitor, event, value)) handleMonitorEvent(event, value);
}

// An XPUB event is one byte, 1 subscribe or 0 unsubscribe, then the prefix.
void Publisher::noteSubscription(const char* message, std::size_t bytes) {
  if (bytes < 1 || (message[0] != 0 && message[0] != 1)) return;
  const std::string prefix(message + 1, bytes - 1);
  if (message[0] == 1) {
    ++subscribedPrefixes_[prefix];
    return;
  }
  const auto it = subscribedPrefixes_.find(prefix);
  if (it != subscribedPrefixes_.end() && --it->second <= 0) subscribedPrefixes_.erase(it);
}

bool Publisher::hasSubscriptionTo(Topic topic) {
  drainEvents();
  const std::string_view name = topicName(topic);
  for (const auto& [prefix, count] : subscribedPrefixes_)
    if (name.starts_with(prefix)) return true;
  return false;
}

void Publisher::countSubscription(const std::string& connection) {
  if (!subscribedConnections_.insert(connection).second) {
    log("ignored a repeated subscription to end on " + options_.endpoint + " from " + connection + " (" + countText() +
        " subscribers)");
    return;
  }
  ++subscribers_;
  log("subscriber " + countText() + " connected on " + options_.endpoint);
}

// With a user id: the connection unsubscribed itself (it stays open). Without one: ZeroMQ's
// notice that a subscribed connection closed (its user id is not given; it never returns).
void Publisher::countUnsubscription(const char* connection) {
  if (connection && subscribedConnections_.erase(connection) == 0) return;
  subscribers_ = std::max(0, subscribers_ - 1);
  log("a subscriber left " + options_.endpoint + " (" + countText() + " remain)");
}

void Publisher::handleMonitorEvent(unsigned event, unsigned value) {
  switch (event) {
    case ZMQ_EVENT_HANDSHAKE_FAILED_AUTH:
      log("refused a connection on " + options_.endpoint + ": its key is not the study's subscriber key (ZAP " +
          std::to_string(value) + ")");
      return;
    case ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL:
      log("refused a connection on " + options_.endpoint + ": handshake failed (ZMTP protocol error " +
          std::to_string(value) + ": no CURVE, or not the study's publisher key?)");
      return;
    case ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL:
      log("refused a connection on " + options_.endpoint + ": closed during its handshake (" +
          zmq_strerror(static_cast<int>(value)) + ")");
      return;
    default:
      return;
  }
}

void Publisher::log(const std::string& line) const {
  if (options_.log) options_.log(line);
}

void Publisher::sendPart(const void* data, std::size_t bytes, bool more, const std::string& what) {
  const auto flags = (more ? zmq::send_flags::sndmore : zmq::send_flags::none) | zmq::send_flags::dontwait;
  constexpr double reportBlockedAfter_s = 1.0;
  Clock::time_point blockedSince{};
  bool blocked = false;
  bool reported = false;
  for (;;) {
    zmq::message_t part(data, bytes);
    if (zmq_->socket.send(part, flags)) break;
    // EAGAIN: a subscriber's queue is full (XPUB_NODROP). Wait for it; a dead subscriber's queue
    // disappears when ZeroMQ notices the closed connection, a stalled one is dropped below.
    if (!blocked) {
      blocked = true;
      blockedSince = Clock::now();
    }
    const double held_s = secondsSince(blockedSince);
    if (!reported && held_s >= reportBlockedAfter_s) {
      reported = true;
      log("held back by a slow subscriber on " + options_.endpoint + " for 1 s");
    }
    if (held_s >= options_.stallTimeout_s) {
      dropStalledSubscriber(data, bytes, more, what);
      break;
    }
    drainEvents();
    throwIfStopRequested("publisher on " + options_.endpoint);
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  if (blocked) blocked_s_ += secondsSince(blockedSince);
}

// Sends the part once without XPUB_NODROP: ZeroMQ skips every subscriber whose queue is still
// full and takes it out of the stream until it reads again (so it misses this message whole,
// and its next one shows the gap: it stops with an error and writes nothing). The others get it.
void Publisher::dropStalledSubscriber(const void* data, std::size_t bytes, bool more, const std::string& what) {
  auto& s = zmq_->socket;
  s.set(zmq::sockopt::xpub_nodrop, 0);
  zmq::message_t part(data, bytes);
  const bool sent = s.send(part, more ? zmq::send_flags::sndmore : zmq::send_flags::none).has_value();
  s.set(zmq::sockopt::xpub_nodrop, 1);
  if (!sent) throw IoError("publisher on " + options_.endpoint + ": cannot send " + what);
  log("warning: STALLED SUBSCRIBER: a subscriber on " + options_.endpoint + " held the publisher back for " +
      formatNumber(options_.stallTimeout_s) + " s (--stall-timeout-s) at " + what +
      ": dropped from the stream, which goes on for the others");
}

void Publisher::write(const SnapshotView& m) {
  drainEvents();
  const auto topic = static_cast<Topic>(m.header.topic);
  const std::string_view name = topicName(topic);
  const std::string what = std::string(name) + " #" + std::to_string(m.header.sequence);
  sendPart(name.data(), name.size(), true, what);
  if (topic == Topic::end) {
    sendPart(&m.header, sizeof m.header, true, what);
    sendPart(&m.totals, sizeof m.totals, true, what);
    sendPart(m.endReason.data(), m.endReason.size(), false, what);
    return;
  }
  if (topic == Topic::checkpoint) {
    sendPart(&m.header, sizeof m.header, true, what);
    sendPart(&m.checkpoint, sizeof m.checkpoint, false, what);
    return;
  }
  std::vector<std::span<const double>> arrays;
  if (!m.position.empty()) arrays.push_back(m.position);
  if (!m.velocity.empty()) arrays.push_back(m.velocity);
  if (!m.radius.empty()) arrays.push_back(m.radius);
  sendPart(&m.header, sizeof m.header, !arrays.empty(), what);
  for (std::size_t i = 0; i < arrays.size(); ++i)
    sendPart(arrays[i].data(), arrays[i].size_bytes(), i + 1 < arrays.size(), what);
}

// ---------------------------------------------------------------------------------------------
struct Subscriber::Zmq {
  zmq::context_t context{1};
  zmq::socket_t socket{context, zmq::socket_type::sub};
  zmq::socket_t monitor{context, zmq::socket_type::pair};
};

namespace {
std::vector<Topic> withEnd(std::vector<Topic> topics) {
  if (std::find(topics.begin(), topics.end(), Topic::end) == topics.end()) topics.push_back(Topic::end);
  return topics;
}
}  // namespace

Subscriber::Subscriber(const std::string& endpoint, const SourceOptions& options)
    : zmq_(std::make_unique<Zmq>()),
      endpoint_(endpoint),
      options_(options),
      checker_(endpoint, withEnd(options.topics)) {
  auto& s = zmq_->socket;
  s.set(zmq::sockopt::rcvhwm, 64);
  s.set(zmq::sockopt::linger, 0);
  // Heartbeats find a publisher whose host vanished without closing the connection.
  s.set(zmq::sockopt::heartbeat_ivl, 2000);
  s.set(zmq::sockopt::heartbeat_timeout, 10000);
  if (options.maxPartBytes > 0) s.set(zmq::sockopt::maxmsgsize, options.maxPartBytes);
  const bool curve = usesCurve("--from", endpoint, options.keysDir);
  if (curve) {
    const StreamKeys keys = readSubscriberKeys(options.keysDir);
    s.set(zmq::sockopt::curve_serverkey, keys.publisher.public_z85);
    s.set(zmq::sockopt::curve_publickey, keys.subscriber.public_z85);
    s.set(zmq::sockopt::curve_secretkey, keys.subscriber.secret_z85);
  }
  // Watch the connection, so that a publisher that vanishes or refuses us is reported at once (a
  // CURVE publisher that cannot decrypt our greeting just closes the connection mid-handshake).
  attachMonitor(s, zmq_->monitor,
                ZMQ_EVENT_DISCONNECTED | ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL | ZMQ_EVENT_HANDSHAKE_FAILED_AUTH |
                    (curve ? ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL : 0),
                "--from " + endpoint);
  try {
    s.connect(endpoint);
  } catch (const zmq::error_t& e) {
    throw InputError("--from " + endpoint + ": cannot connect: " + e.what());
  }
  std::string topics;
  for (Topic t : withEnd(options.topics)) {
    s.set(zmq::sockopt::subscribe, topicName(t));
    topics += (topics.empty() ? "" : ", ") + std::string(topicName(t));
  }
  if (options.resumeAt) checker_.resumeAt(*options.resumeAt);
  if (options.log) options.log("subscribed to " + endpoint + " (" + topics + ")");
}

Subscriber::~Subscriber() { zmq_socket_monitor(zmq_->socket.handle(), nullptr, 0); }

bool Subscriber::next(Snapshot& out) {
  if (ended_) return false;
  const auto t0 = Clock::now();
  for (;;) {
    throwIfStopRequested("subscriber of " + endpoint_);
    // After a disconnect, only what is already queued can still arrive: allow a short grace.
    const double limit_s = disconnected_ ? std::min(options_.timeout_s, 2.0) : options_.timeout_s;
    const double left_s = limit_s - secondsSince(t0);
    if (left_s <= 0)
      throw ProtocolError(
          endpoint_ +
          (disconnected_ ? ": publisher disconnected before its end message" + partLimitNote(options_.maxPartBytes)
                         : ": no message for " + std::to_string(limit_s) + " s (publisher gone or stalled?)") +
          " after " + std::to_string(checker_.seen(Topic::frame)) + " frame and " +
          std::to_string(checker_.seen(Topic::mr)) + " mr messages");
    zmq::pollitem_t items[2] = {{zmq_->socket.handle(), 0, ZMQ_POLLIN, 0}, {zmq_->monitor.handle(), 0, ZMQ_POLLIN, 0}};
    pollFor(items, 2, std::max(1, std::min(toMilliseconds(left_s), 200)));
    unsigned event = 0, value = 0;
    while (nextMonitorEvent(zmq_->monitor, event, value)) {
      if (event == ZMQ_EVENT_DISCONNECTED) disconnected_ = true;
      if (event != ZMQ_EVENT_DISCONNECTED)
        throw ProtocolError(endpoint_ + ": the publisher refused this subscriber's handshake (" +
                            (event == ZMQ_EVENT_HANDSHAKE_FAILED_AUTH
                                 ? "its key is not the study's subscriber key"
                                 : "no CURVE, or other keys than the publisher's") +
                            "; --keys " + (options_.keysDir.empty() ? "not given" : options_.keysDir) + ")");
    }
    if (!(items[0].revents & ZMQ_POLLIN)) continue;
    std::vector<zmq::message_t> parts;
    (void)zmq::recv_multipart(zmq_->socket, std::back_inserter(parts));
    std::vector<std::span<const std::byte>> spans;
    spans.reserve(parts.size());
    for (auto& p : parts) spans.emplace_back(static_cast<const std::byte*>(p.data()), p.size());
    decodeMessage(spans, endpoint_, out);
    ended_ = checker_.accept(out);
    return !ended_;
  }
}

void makeStreamKeys(const std::string& dir) {
  if (!zmq_has("curve"))
    throw InputError("--make-keys " + dir + ": this libzmq was built without CURVE (zmq_has(\"curve\") is 0)");
  StreamKeys keys;
  for (CurveKeyPair* pair : {&keys.publisher, &keys.subscriber}) {
    char publicKey[41] = {}, secretKey[41] = {};
    if (zmq_curve_keypair(publicKey, secretKey) != 0)
      throw IoError("--make-keys " + dir + ": zmq_curve_keypair failed: " + zmq_strerror(zmq_errno()));
    *pair = {publicKey, secretKey};
  }
  writeStreamKeys(dir, keys);
}

}  // namespace fbmr
