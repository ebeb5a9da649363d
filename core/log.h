#pragma once
// A small thread-safe logger on stderr: "I 20:33:11.123 message". Library code logs progress facts
// and warnings; errors are exceptions, not log lines.
#include <string>

namespace ddvnb {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarning = 2, kError = 3, kSilent = 4 };

void SetLogLevel(LogLevel level);
LogLevel GetLogLevel();
void Log(LogLevel level, const std::string& message);
inline void LogDebug(const std::string& message) { Log(LogLevel::kDebug, message); }
inline void LogInfo(const std::string& message) { Log(LogLevel::kInfo, message); }
inline void LogWarning(const std::string& message) { Log(LogLevel::kWarning, message); }

}  // namespace ddvnb
