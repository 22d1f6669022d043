// Numbers and lists as text, for error messages and log lines.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace fbmr {

// `value` printed with `format`, which holds one floating-point conversion (e.g. "%.3g").
inline std::string formatted(const char* format, double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, value);
  return buf;
}

// Six significant digits: how messages quote a scene or grid value.
inline std::string formatNumber(double value) { return formatted("%.6g", value); }

// The items with `separator` between them: "a.h5 b.h5".
inline std::string joined(const std::vector<std::string>& items, const std::string& separator = " ") {
  std::string s;
  for (const auto& item : items) s += (s.empty() ? "" : separator) + item;
  return s;
}

}  // namespace fbmr
