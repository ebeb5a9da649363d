#pragma once
// Ctrl-C (SIGINT) or SIGTERM as a request to stop at the next safe point, so that a command writes what it has
// done so far, whole; a second one ends the process at once (the signal's default action again).
#include <stdexcept>
#include <string>

namespace ddvnb {

void CatchInterrupts();
bool Interrupted();

// Thrown by a command that stopped on an interrupt after writing what it had done: RunApp prints its message on
// one line and exits 130 (as a shell reports SIGINT).
class InterruptedError : public std::runtime_error {
 public:
  explicit InterruptedError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace ddvnb
