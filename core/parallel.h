#pragma once
// Parallel loops: fn(i) for i in [0, n) on worker threads (the caller's thread included). Items are handed out
// one at a time, so uneven items balance. The first exception thrown stops the hand-out and is rethrown to the
// caller. ParallelFor starts its threads (at most `threads`, at most n) for the one loop; a ParallelTeam keeps them.
#include <functional>
#include <memory>

namespace ddvnb {

void ParallelFor(int n, int threads, const std::function<void(int)>& fn);

// A team of threads that outlives its loops, for loops too short to start threads for: the
// renders of one registration (~0.1 ms each, hundreds in a row). Between loops the helpers spin for a moment
// before they sleep, so a loop that follows within it starts at once, and an idle team costs no CPU. One caller
// at a time; For is not re-entrant.
class ParallelTeam {
 public:
  explicit ParallelTeam(int threads);  // the caller's thread and threads - 1 helpers
  ~ParallelTeam();
  ParallelTeam(const ParallelTeam&) = delete;
  ParallelTeam& operator=(const ParallelTeam&) = delete;

  int threads() const;
  void For(int n, const std::function<void(int)>& fn);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace ddvnb
