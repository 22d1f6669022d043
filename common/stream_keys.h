// The study's CURVE keys (docs/stream.md, "Who can join"): a directory made once by
// `simulate --make-keys DIR` and copied to every host of the study. Each file holds one key, 40
// Z85 characters (ZeroMQ's text form of a 32-byte key), and a newline:
//   publisher.public   publisher.secret   subscriber.public   subscriber.secret
// The publisher admits only clients that prove they hold subscriber.secret; a subscriber trusts
// only a publisher that proves it holds publisher.secret. Secret files must be private (0600).
#pragma once

#include <string>

namespace fbmr {

struct CurveKeyPair {
  std::string public_z85;
  std::string secret_z85;
};

struct StreamKeys {
  CurveKeyPair publisher;   // a subscriber's copy has no publisher secret
  CurveKeyPair subscriber;  // a publisher's copy has no subscriber secret
};

// The keys a publisher needs from dir, or InputError naming the missing, malformed or
// world-readable file.
StreamKeys readPublisherKeys(const std::string& dir);
// The keys a subscriber needs from dir.
StreamKeys readSubscriberKeys(const std::string& dir);

// Writes the four files of a new key directory (created with mode 0700 if missing); IoError if
// any of the files exists already (keys are never replaced behind a running study) or a write fails.
void writeStreamKeys(const std::string& dir, const StreamKeys& keys);

}  // namespace fbmr
