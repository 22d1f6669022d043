// The ZeroMQ transport (docs/stream.md). This header and transport.cpp are the
// only places that know about ZeroMQ (docs/style.md practice 7); stages use MessageSink/MessageSource.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>

#include "common/message_io.h"

namespace fbmr {

class BoundIpcSocket;

struct PublisherOptions {
  std::string endpoint;          // tcp://interface:port or ipc:///path; bound by the publisher
  int waitForSubscribers = 0;    // block until this many connections have subscribed
  double waitTimeout_s = 120.0;  // ... but no longer than this
  int highWaterMark = 32;        // messages queued per subscriber before back-pressure
  // A subscriber that holds the publisher back this long is dropped from the stream (it misses
  // the rest and reports the gap); close() also waits no longer than this for queued messages.
  double stallTimeout_s = 60.0;
  // The study's key directory (common/stream_keys.h): CURVE authentication and encryption.
  // Required for tcp://; optional for ipc:// (whose socket only this user can open).
  std::string keysDir;
  // Receives one line per stream event (a subscriber joining or leaving, a slow subscriber
  // holding the publisher back, a refused connection), so that users and tests can follow it.
  std::function<void(const std::string&)> log;
};

// Binds an XPUB socket with ZMQ_XPUB_NODROP: a slow subscriber applies back-pressure instead of
// losing messages, up to the stall timeout; a subscriber that dies is dropped by ZeroMQ and no
// longer holds anyone up. Subscribers are counted per connection (each gets its own ZAP user id),
// so one connection that subscribes twice counts once, and a silent connection not at all.
class Publisher final : public MessageSink {
 public:
  explicit Publisher(const PublisherOptions& options);
  ~Publisher() override;
  void write(const SnapshotView& message) override;
  // Connections currently subscribed to "end".
  int subscriberCount() const noexcept { return subscribers_; }
  // True when a subscription that has reached the publisher matches the topic by ZeroMQ's prefix
  // rule, so that a message of it would go to someone; false, ZeroMQ would drop the message, so
  // the caller need not build it. A subscription still on its way is not seen: a subscriber that
  // joins without --wait may miss more than the messages before it joined (docs/stream.md).
  bool hasSubscriptionTo(Topic topic);
  // Total time write() spent waiting for slow subscribers.
  double blockedSeconds() const noexcept { return blocked_s_; }

 private:
  void bindEndpoint();
  void waitForSubscribers();
  void drainEvents();
  void handleMonitorEvent(unsigned event, unsigned value);
  void countSubscription(const std::string& connection);
  void countUnsubscription(const char* connection);
  void noteSubscription(const char* message, std::size_t bytes);
  void sendPart(const void* data, std::size_t bytes, bool more, const std::string& what);
  void dropStalledSubscriber(const void* data, std::size_t bytes, bool more, const std::string& what);
  void log(const std::string& line) const;
  std::string countText() const;
  struct Zmq;
  std::unique_ptr<Zmq> zmq_;
  std::unique_ptr<BoundIpcSocket> ipc_;
  PublisherOptions options_;
  std::set<std::string> subscribedConnections_;  // ZAP user ids that subscribed to "end"
  int subscribers_ = 0;                          // of those, the connections still open
  // Per prefix, subscriptions less unsubscriptions (XPUB_VERBOSER passes both, and one
  // unsubscription per prefix of a connection that closes): a prefix is held while its count is
  // positive. A connection that subscribes to a prefix twice over-counts it, which only keeps a
  // topic sampled that nobody takes; the count never goes below zero.
  std::map<std::string, int> subscribedPrefixes_;
  double blocked_s_ = 0.0;
};

// Connects a SUB socket to a publisher. A silence longer than the timeout, or the publisher's
// connection dropping before its end message, is a ProtocolError that says so.
class Subscriber final : public MessageSource {
 public:
  Subscriber(const std::string& endpoint, const SourceOptions& options);
  ~Subscriber() override;
  bool next(Snapshot& out) override;
  std::string describe() const override { return endpoint_; }

 private:
  struct Zmq;
  std::unique_ptr<Zmq> zmq_;
  std::string endpoint_;
  SourceOptions options_;
  StreamChecker checker_;
  bool disconnected_ = false;
  bool ended_ = false;
};

// Makes a new key directory for a study's streams (common/stream_keys.h) with libzmq's
// zmq_curve_keypair; InputError if this libzmq has no CURVE.
void makeStreamKeys(const std::string& dir);

}  // namespace fbmr
