#pragma once
// Wall-clock time as text, for records and file names.
#include <ctime>
#include <string>

namespace tres::core {

// strftime of the current time, in UTC or in the local time zone.
inline std::string timestamp(const char* format, bool utc) {
  const std::time_t now = std::time(nullptr);
  std::tm parts{};
  if (utc)
    gmtime_r(&now, &parts);
  else
    localtime_r(&now, &parts);
  char text[64];
  std::strftime(text, sizeof text, format, &parts);
  return text;
}

// e.g. 2026-12-13T22:04:33Z
inline std::string utc_timestamp() {
  return timestamp("%Y-%m-%dT%H:%M:%SZ", true);
}

}  // namespace tres::core
