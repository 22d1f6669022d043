// Benchmark helper (not a test): subscribes to a stream, decodes and verifies every message
// (sequence numbers, end totals) and reports messages/s and MB/s. Stands in for a subscriber
// whose own work is negligible, so the numbers are the transport's.
//
//   build/bin/stream_sink ENDPOINT [frame|mr] [KEYS_DIR]   (KEYS_DIR: --keys, needed for tcp)
#include <chrono>
#include <cstdio>
#include <cstring>

#include "common/errors.h"
#include "common/message_io.h"

int main(int argc, char** argv) {
  using namespace fbmr;
  if (argc < 2) {
    std::fprintf(stderr, "usage: stream_sink ENDPOINT [frame|mr] [KEYS_DIR]\n");
    return 2;
  }
  const Topic topic = argc > 2 && std::strcmp(argv[2], "frame") == 0 ? Topic::frame : Topic::mr;
  try {
    SourceOptions options;
    options.topics = {topic};
    options.timeout_s = 120.0;
    if (argc > 3) options.keysDir = argv[3];
    auto source = openSource(argv[1], options);
    Snapshot s;
    std::uint64_t messages = 0, bytes = 0;
    std::chrono::steady_clock::time_point t0;
    while (source->next(s)) {
      if (messages == 0) t0 = std::chrono::steady_clock::now();
      ++messages;
      bytes += sizeof(MessageHeader) + 8 * (s.position.size() + s.velocity.size() + s.radius.size());
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("stream_sink %s: %llu %s messages, %.1f MB in %.2f s: %.0f messages/s, %.0f MB/s\n", argv[1],
                static_cast<unsigned long long>(messages), std::string(topicName(topic)).c_str(), bytes / 1e6, secs,
                messages / secs, bytes / 1e6 / secs);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stream_sink: error: %s\n", e.what());
    return 4;
  }
  return 0;
}
