#pragma once
// Runs fn(i) for i in [0, n) on `threads` worker threads (the caller's thread included). Items are handed out
// one at a time, so uneven items balance. The first exception thrown stops the hand-out and is rethrown here.
#include <functional>

namespace ddvnb {

void ParallelFor(int n, int threads, const std::function<void(int)>& fn);

}  // namespace ddvnb
