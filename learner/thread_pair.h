// Two-way parallelism for one update: fn(0) runs on the calling thread and fn(1) on one
// helper thread that lives as long as the ThreadPair, so an update with hundreds of
// minibatches starts one thread instead of one per minibatch. Built for one thread, both
// halves run on the caller, fn(0) first. The work split never depends on the thread count,
// so results are the same bit for bit either way.
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace copo::learner {

class ThreadPair {
 public:
  explicit ThreadPair(bool two_threads);
  ~ThreadPair();
  ThreadPair(const ThreadPair&) = delete;
  ThreadPair& operator=(const ThreadPair&) = delete;

  // Runs fn(0) and fn(1) and returns when both have finished.
  void Run(const std::function<void(int)>& fn);

 private:
  void HelperLoop();

  bool two_threads_;
  std::mutex mu_;
  std::condition_variable cv_;
  const std::function<void(int)>* job_ = nullptr;  // set while a Run is in progress
  long posted_ = 0, finished_ = 0;                 // jobs handed over and done
  bool stop_ = false;
  std::thread helper_;
};

}  // namespace copo::learner
