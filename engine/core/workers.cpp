#include "core/workers.h"

#include <pthread.h>

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>

namespace wrinkle {
namespace {

// One forEachInParallel call. Every field but the task is read and written under Pool::mutex.
struct Job {
  const std::function<void(std::size_t)>* task = nullptr;
  std::size_t count = 0;
  std::size_t next = 0;     // the next item to hand out
  std::size_t running = 0;  // items handed out and not ended
  std::exception_ptr error;
};

class Pool {
 public:
  void start() {
    std::lock_guard lock(mutex_);
    if (started_) return;
    started_ = true;
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    for (unsigned i = 1; i < cores; ++i) {
      try {
        std::thread([this] { work(); }).detach();
        ++workers_;
      } catch (const std::system_error&) {
        break;  // fewer workers: the callers run the items themselves
      }
    }
  }

  std::size_t threads() {
    start();
    std::lock_guard lock(mutex_);
    return workers_ + 1;
  }

  void run(std::size_t count, const std::function<void(std::size_t)>& task) {
    if (count == 0) return;
    start();
    Job job{.task = &task, .count = count};
    std::unique_lock lock(mutex_);
    if (count > 1) {
      jobs_.push_back(&job);
      wake_.notify_all();
    }
    while (runOne(job, lock)) {
    }
    ended_.wait(lock, [&] { return job.running == 0; });
    if (const auto it = std::find(jobs_.begin(), jobs_.end(), &job); it != jobs_.end())
      jobs_.erase(it);
    if (job.error) std::rethrow_exception(job.error);
  }

 private:
  // Runs the job's next item with the lock released; false when none is left to hand out (or an
  // item failed). The job leaves the queue once its last item is handed out.
  bool runOne(Job& job, std::unique_lock<std::mutex>& lock) {
    if (job.next >= job.count || job.error) return false;
    const std::size_t item = job.next++;
    if (job.next == job.count)
      if (const auto it = std::find(jobs_.begin(), jobs_.end(), &job); it != jobs_.end())
        jobs_.erase(it);
    ++job.running;
    lock.unlock();
    std::exception_ptr error;
    try {
      (*job.task)(item);
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    if (error && !job.error) job.error = error;
    if (--job.running == 0) ended_.notify_all();
    return true;
  }

  void work() {
    pthread_setname_np(pthread_self(), "wrinkle-worker");  // as `top -H` and gdb show it
    std::unique_lock lock(mutex_);
    for (;;) {
      wake_.wait(lock, [&] { return !jobs_.empty(); });
      Job& job = *jobs_.front();
      if (!runOne(job, lock)) {
        // Failed: nothing more of it is handed out; its caller takes it off the queue.
        if (!jobs_.empty() && jobs_.front() == &job) jobs_.pop_front();
      }
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_, ended_;
  std::deque<Job*> jobs_;  // jobs with items left to hand out, oldest first
  bool started_ = false;
  std::size_t workers_ = 0;
};

// Never destroyed: the workers wait on its members until the process ends (reachable, no leak).
Pool& pool() {
  static Pool* const p = new Pool();
  return *p;
}

}  // namespace

void startWorkers() { pool().start(); }

std::size_t parallelThreads() { return pool().threads(); }

void forEachInParallel(std::size_t count, const std::function<void(std::size_t)>& task) {
  pool().run(count, task);
}

}  // namespace wrinkle
