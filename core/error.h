#pragma once
// The one exception family of ddvnb: bad input from a user (file, field, value), thrown by library code and
// caught at main, which prints the message on one line and exits 2.
#include <sstream>
#include <stdexcept>
#include <string>

namespace ddvnb {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// Options that fail their Check(): names the field and the value.
class InvalidOptions : public Error {
 public:
  using Error::Error;
};

// Concatenates its arguments with operator<<, for messages built inline: Error(Cat(path, ": fx must be > 0")).
template <typename... Args>
std::string Cat(const Args&... args) {
  std::ostringstream out;
  (out << ... << args);
  return out.str();
}

// Throws InvalidOptions("<context>: <field> <requirement> (got <value>)") unless `ok`.
template <typename T>
void CheckOption(bool ok, const std::string& context, const std::string& field, const std::string& requirement,
                 const T& value) {
  if (!ok) throw InvalidOptions(Cat(context, ": ", field, " ", requirement, " (got ", value, ")"));
}

}  // namespace ddvnb
