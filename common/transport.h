// The ZeroMQ transport (docs/stream.md). This header and transport.cpp are the
// only places that know about ZeroMQ (docs/style.md practice 7); stages use MessageSink/MessageSource.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include "common/message_io.h"

namespace fbmr {

struct PublisherOptions {
  std::string endpoint;          // tcp://host:port or ipc:///path; bound by the publisher
  int waitForSubscribers = 0;    // block until this many subscribers have subscribed
  double waitTimeout_s = 120.0;  // ... but no longer than this
  int highWaterMark = 32;        // messages queued per subscriber before back-pressure
  double linger_s = 120.0;       // how long close() waits for queued messages to leave
  // Receives one line per stream event (a subscriber joining or leaving, a slow subscriber
  // holding the publisher back), so that users and tests can follow the stream.
  std::function<void(const std::string&)> log;
};

// Binds an XPUB socket with ZMQ_XPUB_NODROP: a slow subscriber applies back-pressure instead of
// losing messages; a subscriber that dies is dropped by ZeroMQ and no longer holds anyone up.
class Publisher final : public MessageSink {
 public:
  explicit Publisher(const PublisherOptions& options);
  ~Publisher() override;
  void write(const SnapshotView& message) override;
  // Subscribers currently subscribed (each subscribes to "end" exactly once).
  int subscriberCount() const noexcept { return subscribers_; }
  // Total time write() spent waiting for slow subscribers.
  double blockedSeconds() const noexcept { return blocked_s_; }

 private:
  void drainSubscriptions();
  void sendPart(const void* data, std::size_t bytes, bool more);
  void log(const std::string& line) const;
  struct Zmq;
  std::unique_ptr<Zmq> zmq_;
  PublisherOptions options_;
  int subscribers_ = 0;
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

}  // namespace fbmr
