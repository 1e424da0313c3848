// A small fixed pool of worker threads for the renderer's stages. The caller's thread takes part,
// so a pool of size 1 runs everything inline. Work is handed out per task (a chunk of triangles,
// a tile), never per pixel, and each task writes only its own output: results do not depend on
// which thread ran what.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace baryon {

class ThreadPool {
  public:
    // `threads` <= 0 means one per hardware thread.
    explicit ThreadPool(int threads = 0);
    ~ThreadPool();
    ThreadPool(const ThreadPool&) = delete;
    ThreadPool& operator=(const ThreadPool&) = delete;

    int size() const { return static_cast<int>(workers_.size()) + 1; }

    // Runs task(i) for every i in [0, count) and returns when all have finished.
    // Tasks must not throw.
    void parallel_for(std::size_t count, const std::function<void(std::size_t)>& task);
    // The same, also telling each task which thread runs it: task(i, worker) with worker in
    // [0, size()), so that a task can use scratch memory of its own thread.
    void parallel_for_workers(std::size_t count, const std::function<void(std::size_t, int)>& task);

  private:
    void worker_loop(int worker);
    void run_tasks(int worker);

    std::vector<std::thread> workers_;
    std::mutex mutex_;
    std::condition_variable wake_;
    std::condition_variable done_;
    const std::function<void(std::size_t, int)>* task_ = nullptr;
    std::size_t count_ = 0;
    std::size_t next_ = 0;
    std::size_t unfinished_ = 0;
    std::size_t generation_ = 0;
    bool stopping_ = false;
};

}  // namespace baryon
