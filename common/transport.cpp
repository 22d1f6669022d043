#include "common/transport.h"

#include <zmq.h>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <thread>

#include "common/errors.h"
#include "common/stage.h"

namespace fbmr {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

int toMilliseconds(double s) { return static_cast<int>(std::min(s * 1e3, 2.0e9)); }

// zmq::poll, treating a signal (EINTR) as a timeout: the caller then checks stopRequested().
void pollFor(zmq::pollitem_t* items, std::size_t n, int ms) {
  try {
    zmq::poll(items, n, std::chrono::milliseconds(ms));
  } catch (const zmq::error_t& e) {
    if (e.num() != EINTR) throw;
    for (std::size_t k = 0; k < n; ++k) items[k].revents = 0;
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
struct Publisher::Zmq {
  zmq::context_t context{1};
  zmq::socket_t socket{context, zmq::socket_type::xpub};
};

Publisher::Publisher(const PublisherOptions& options)
    : zmq_(std::make_unique<Zmq>()), options_(options) {
  auto& s = zmq_->socket;
  s.set(zmq::sockopt::xpub_nodrop, 1);
  s.set(zmq::sockopt::xpub_verbose, 1);  // every subscriber's subscription reaches us
  s.set(zmq::sockopt::sndhwm, options.highWaterMark);
  s.set(zmq::sockopt::linger, toMilliseconds(options.linger_s));
  try {
    s.bind(options.endpoint);
  } catch (const zmq::error_t& e) {
    throw IoError("--publish " + options.endpoint + ": cannot bind: " + e.what());
  }
  if (options.waitForSubscribers <= 0) return;
  const auto t0 = Clock::now();
  while (subscribers_ < options.waitForSubscribers) {
    if (secondsSince(t0) > options.waitTimeout_s)
      throw ProtocolError("--wait " + std::to_string(options.waitForSubscribers) + ": only " +
                          std::to_string(subscribers_) + " subscriber(s) on " + options.endpoint +
                          " after " + std::to_string(static_cast<int>(options.waitTimeout_s)) + " s");
    zmq::pollitem_t item{s.handle(), 0, ZMQ_POLLIN, 0};
    pollFor(&item, 1, 100);
    drainSubscriptions();
    throwIfStopRequested("--wait on " + options.endpoint);
  }
}

Publisher::~Publisher() = default;

void Publisher::drainSubscriptions() {
  zmq::message_t msg;
  while (zmq_->socket.recv(msg, zmq::recv_flags::dontwait)) {
    const auto* b = static_cast<const unsigned char*>(msg.data());
    if (msg.size() < 1) continue;
    const std::string_view topic(reinterpret_cast<const char*>(b + 1), msg.size() - 1);
    if (topic != "end") continue;
    const bool joined = b[0] == 1;
    subscribers_ += joined ? 1 : -1;
    const std::string count = std::to_string(subscribers_) +
                              (options_.waitForSubscribers > 0 ? "/" + std::to_string(options_.waitForSubscribers) : "");
    log(joined ? "subscriber " + count + " connected on " + options_.endpoint
               : "a subscriber left " + options_.endpoint + " (" + count + " remain)");
  }
}

void Publisher::log(const std::string& line) const {
  if (options_.log) options_.log(line);
}

void Publisher::sendPart(const void* data, std::size_t bytes, bool more) {
  const auto flags = (more ? zmq::send_flags::sndmore : zmq::send_flags::none) | zmq::send_flags::dontwait;
  constexpr double reportBlockedAfter_s = 1.0;
  Clock::time_point blockedSince{};
  bool blocked = false;
  bool reported = false;
  for (;;) {
    zmq::message_t part(data, bytes);
    if (zmq_->socket.send(part, flags)) break;
    // EAGAIN: a subscriber's queue is full (XPUB_NODROP). Wait for it; a dead subscriber's queue
    // disappears when ZeroMQ notices the closed connection, so this cannot stall for ever on it.
    if (!blocked) {
      blocked = true;
      blockedSince = Clock::now();
    }
    if (!reported && secondsSince(blockedSince) >= reportBlockedAfter_s) {
      reported = true;
      log("held back by a slow subscriber on " + options_.endpoint + " for 1 s");
    }
    drainSubscriptions();
    throwIfStopRequested("publisher on " + options_.endpoint);
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  if (blocked) blocked_s_ += secondsSince(blockedSince);
}

void Publisher::write(const SnapshotView& m) {
  drainSubscriptions();
  const std::string_view topic = topicName(static_cast<Topic>(m.header.topic));
  sendPart(topic.data(), topic.size(), true);
  if (static_cast<Topic>(m.header.topic) == Topic::end) {
    sendPart(&m.header, sizeof m.header, true);
    sendPart(&m.totals, sizeof m.totals, true);
    sendPart(m.endReason.data(), m.endReason.size(), false);
    return;
  }
  if (static_cast<Topic>(m.header.topic) == Topic::checkpoint) {
    sendPart(&m.header, sizeof m.header, true);
    sendPart(&m.checkpoint, sizeof m.checkpoint, false);
    return;
  }
  std::vector<std::span<const double>> arrays;
  if (!m.position.empty()) arrays.push_back(m.position);
  if (!m.velocity.empty()) arrays.push_back(m.velocity);
  if (!m.radius.empty()) arrays.push_back(m.radius);
  sendPart(&m.header, sizeof m.header, !arrays.empty());
  for (std::size_t i = 0; i < arrays.size(); ++i)
    sendPart(arrays[i].data(), arrays[i].size_bytes(), i + 1 < arrays.size());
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
  // Watch the connection, so that a publisher that vanishes is reported at once.
  static int counter = 0;
  const std::string monitorAddress = "inproc://fbmr-monitor-" + std::to_string(++counter);
  if (zmq_socket_monitor(s.handle(), monitorAddress.c_str(), ZMQ_EVENT_DISCONNECTED) != 0)
    throw IoError(endpoint + ": cannot monitor the connection: " + zmq_strerror(zmq_errno()));
  zmq_->monitor.connect(monitorAddress);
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

Subscriber::~Subscriber() {
  zmq_socket_monitor(zmq_->socket.handle(), nullptr, 0);
}

bool Subscriber::next(Snapshot& out) {
  if (ended_) return false;
  const auto t0 = Clock::now();
  for (;;) {
    throwIfStopRequested("subscriber of " + endpoint_);
    // After a disconnect, only what is already queued can still arrive: allow a short grace.
    const double limit_s = disconnected_ ? std::min(options_.timeout_s, 2.0) : options_.timeout_s;
    const double left_s = limit_s - secondsSince(t0);
    if (left_s <= 0)
      throw ProtocolError(endpoint_ + (disconnected_ ? ": publisher disconnected before its end message"
                                                     : ": no message for " + std::to_string(limit_s) +
                                                           " s (publisher gone or stalled?)") +
                          " after " + std::to_string(checker_.seen(Topic::frame)) + " frame and " +
                          std::to_string(checker_.seen(Topic::mr)) + " mr messages");
    zmq::pollitem_t items[2] = {{zmq_->socket.handle(), 0, ZMQ_POLLIN, 0},
                                {zmq_->monitor.handle(), 0, ZMQ_POLLIN, 0}};
    pollFor(items, 2, std::max(1, std::min(toMilliseconds(left_s), 200)));
    if (items[1].revents & ZMQ_POLLIN) {
      std::vector<zmq::message_t> event;
      (void)zmq::recv_multipart(zmq_->monitor, std::back_inserter(event));
      disconnected_ = true;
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

}  // namespace fbmr
