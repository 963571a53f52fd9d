#include "learner/thread_pair.h"

namespace copo::learner {

ThreadPair::ThreadPair(bool two_threads) : two_threads_(two_threads) {
  if (two_threads_) helper_ = std::thread([this] { HelperLoop(); });
}

ThreadPair::~ThreadPair() {
  if (!two_threads_) return;
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  helper_.join();
}

void ThreadPair::Run(const std::function<void(int)>& fn) {
  if (!two_threads_) {
    fn(0);
    fn(1);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mu_);
    job_ = &fn;
    ++posted_;
  }
  cv_.notify_all();
  fn(0);
  std::unique_lock<std::mutex> lock(mu_);
  cv_.wait(lock, [this] { return finished_ == posted_; });
  job_ = nullptr;
}

void ThreadPair::HelperLoop() {
  long seen = 0;
  std::unique_lock<std::mutex> lock(mu_);
  while (true) {
    cv_.wait(lock, [&] { return stop_ || posted_ != seen; });
    if (stop_) return;
    seen = posted_;
    const std::function<void(int)>* job = job_;
    lock.unlock();
    (*job)(1);
    lock.lock();
    finished_ = seen;
    cv_.notify_all();
  }
}

}  // namespace copo::learner
