#include "core/thread_pool.h"

namespace baryon {

ThreadPool::ThreadPool(int threads) {
    if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    for (int i = 1; i < threads; ++i) workers_.emplace_back([this, i] { worker_loop(i); });
}

ThreadPool::~ThreadPool() {
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : workers_) t.join();
}

// Tasks are claimed one at a time under the lock; a task is a whole chunk or tile, so the lock
// is taken a few hundred times per frame, not per pixel.
void ThreadPool::run_tasks(int worker) {
    std::unique_lock lock(mutex_);
    while (next_ < count_) {
        const std::size_t i = next_++;
        const auto* task = task_;
        lock.unlock();
        (*task)(i, worker);
        lock.lock();
        if (--unfinished_ == 0) done_.notify_all();
    }
}

void ThreadPool::worker_loop(int worker) {
    std::size_t seen = 0;
    for (;;) {
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
            if (stopping_) return;
            seen = generation_;
        }
        run_tasks(worker);
    }
}

void ThreadPool::parallel_for(std::size_t count, const std::function<void(std::size_t)>& task) {
    parallel_for_workers(count, [&](std::size_t i, int) { task(i); });
}

void ThreadPool::parallel_for_workers(std::size_t count,
                                      const std::function<void(std::size_t, int)>& task) {
    if (count == 0) return;
    if (workers_.empty() || count == 1) {
        for (std::size_t i = 0; i < count; ++i) task(i, 0);
        return;
    }
    {
        std::lock_guard lock(mutex_);
        task_ = &task;
        count_ = count;
        next_ = 0;
        unfinished_ = count;
        ++generation_;
    }
    wake_.notify_all();
    run_tasks(0);
    std::unique_lock lock(mutex_);
    done_.wait(lock, [&] { return unfinished_ == 0; });
    task_ = nullptr;
    count_ = 0;
}

}  // namespace baryon
