// A number through a printf format, for error messages and log lines.
#pragma once

#include <cstdio>
#include <string>

namespace fbmr {

// `value` printed with `format`, which holds one floating-point conversion (e.g. "%.3g").
inline std::string formatted(const char* format, double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, value);
  return buf;
}

// Six significant digits: how messages quote a scene or grid value.
inline std::string formatNumber(double value) { return formatted("%.6g", value); }

}  // namespace fbmr
