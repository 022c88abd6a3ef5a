// Runs body(k) for k = 0 .. count - 1 on every hardware thread: thread t of T takes k = t, t + T, t + 2T, ...
// (interleaved, so that neighbouring items of similar cost spread over the threads). Each body(k) must write only
// its own results: then what it computes does not depend on the thread count. One item, or one hardware thread,
// runs on the calling thread. An exception from body(k) does not stop the other items; once all have run, the one
// thrown by the lowest k is rethrown on the calling thread.
#pragma once
#include <algorithm>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace envbake {

template <class Body>
void parallelFor(size_t count, const Body& body) {
  const size_t threads = std::min<size_t>(std::max(1u, std::thread::hardware_concurrency()), count);
  if (threads <= 1) {
    for (size_t k = 0; k < count; ++k) body(k);
    return;
  }
  std::mutex m;
  std::exception_ptr first;
  size_t firstK = count;
  std::vector<std::thread> pool;
  pool.reserve(threads);
  for (size_t t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      for (size_t k = t; k < count; k += threads) {
        try {
          body(k);
        } catch (...) {
          const std::lock_guard lock(m);
          if (k < firstK) {
            firstK = k;
            first = std::current_exception();
          }
        }
      }
    });
  for (std::thread& th : pool) th.join();
  if (first) std::rethrow_exception(first);
}

}  // namespace envbake
