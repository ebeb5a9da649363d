#include "core/parallel.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "core/error.h"

namespace ddvnb {

namespace {

// A loop's items are handed out through one 64-bit ticket: the loop's number (16 bits, wrapping), its item count
// and the next item (24 bits each). A helper that reads a ticket reads all three at once, so it never takes an
// item of a loop it has not seen begin, nor one past a loop's end.
constexpr int kCountBits = 24;
constexpr uint64_t kCountMask = (uint64_t(1) << kCountBits) - 1;
constexpr uint64_t kLoopMask = (uint64_t(1) << (64 - 2 * kCountBits)) - 1;
uint64_t Ticket(uint64_t loop, uint64_t count, uint64_t next) {
  return (loop << (2 * kCountBits)) | (count << kCountBits) | next;
}
uint64_t LoopOf(uint64_t ticket) { return ticket >> (2 * kCountBits); }
uint64_t CountOf(uint64_t ticket) { return (ticket >> kCountBits) & kCountMask; }
uint64_t NextOf(uint64_t ticket) { return ticket & kCountMask; }

// How long a helper spins for the next loop before it sleeps: longer than the gap between two renders of a
// registration (its comparison and the optimiser's step, ~10-30 us), short enough not to matter when idle.
constexpr std::chrono::microseconds kSpin(200);

}  // namespace

struct ParallelTeam::State {
  std::atomic<uint64_t> ticket{0};
  std::atomic<int> done{0};  // items of the current loop finished
  std::atomic<int> sleepers{0};
  std::atomic<bool> stop{false};
  std::atomic<bool> failed{false};               // an item of the current loop threw: the rest are skipped
  const std::function<void(int)>* fn = nullptr;  // the current loop's; set before its ticket is published
  std::mutex mutex;                              // guards the sleep, and `error`
  std::condition_variable wake;
  std::exception_ptr error;
  std::vector<std::thread> helpers;

  // Takes and runs the items of loop `loop` until none is left.
  void Work(uint64_t loop) {
    for (uint64_t t = ticket.load(); LoopOf(t) == loop && NextOf(t) < CountOf(t);) {
      if (!ticket.compare_exchange_weak(t, t + 1)) continue;  // t reloaded
      try {
        if (!failed) (*fn)(int(NextOf(t)));
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
      ++done;
      t = ticket.load();
    }
  }

  void Help() {
    uint64_t seen = 0;
    while (true) {
      const auto spin_until = std::chrono::steady_clock::now() + kSpin;
      while (LoopOf(ticket.load()) == seen && !stop) {
        if (std::chrono::steady_clock::now() < spin_until) {
          std::this_thread::yield();
          continue;
        }
        std::unique_lock<std::mutex> lock(mutex);
        ++sleepers;
        wake.wait(lock, [&] { return LoopOf(ticket.load()) != seen || stop; });
        --sleepers;
      }
      if (stop) return;
      seen = LoopOf(ticket.load());
      Work(seen);
    }
  }
};

ParallelTeam::ParallelTeam(int threads) : state_(std::make_unique<State>()) {
  if (threads < 1) throw Error(Cat("parallel team: ", threads, " threads (must be >= 1)"));
  for (int t = 1; t < threads; ++t) state_->helpers.emplace_back([state = state_.get()] { state->Help(); });
}

ParallelTeam::~ParallelTeam() {
  {
    std::lock_guard<std::mutex> lock(state_->mutex);
    state_->stop = true;
  }
  state_->wake.notify_all();
  for (std::thread& helper : state_->helpers) helper.join();
}

int ParallelTeam::threads() const { return int(state_->helpers.size()) + 1; }

void ParallelTeam::For(int n, const std::function<void(int)>& fn) {
  if (n <= 0) return;
  if (uint64_t(n) > kCountMask) throw Error(Cat("parallel team: ", n, " items (at most ", kCountMask, ")"));
  State& s = *state_;
  if (s.helpers.empty()) {
    for (int i = 0; i < n; ++i) fn(i);
    return;
  }
  s.fn = &fn;
  s.error = nullptr;
  s.failed = false;
  s.done = 0;
  const uint64_t loop = (LoopOf(s.ticket.load()) + 1) & kLoopMask;
  s.ticket.store(Ticket(loop, uint64_t(n), 0));
  // A helper counts itself a sleeper before it checks the ticket, under the mutex: seen here, it is woken; not
  // seen, it has yet to check and will find the new loop.
  if (s.sleepers.load() > 0) {
    std::lock_guard<std::mutex> lock(s.mutex);
    s.wake.notify_all();
  }
  s.Work(loop);
  while (s.done.load() < n) std::this_thread::yield();
  if (s.error) std::rethrow_exception(s.error);
}

void ParallelFor(int n, int threads, const std::function<void(int)>& fn) {
  ParallelTeam(std::max(1, std::min(threads, n))).For(n, fn);
}

}  // namespace ddvnb
