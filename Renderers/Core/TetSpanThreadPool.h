// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file TetSpanThreadPool.h
 * @brief A small persistent thread pool with a dynamic parallel-for.
 *
 * vtkSMPTools defaults to its Sequential backend in Debian's build, and the core must not depend
 * on VTK, so the core owns its threads. Work items are handed out through an atomic counter, so
 * results never depend on the number of threads as long as each item writes only its own output.
 */
#ifndef TetSpanThreadPool_h
#define TetSpanThreadPool_h

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace tetspan
{

class ThreadPool
{
public:
  /// numThreads <= 0: all hardware threads.
  explicit ThreadPool(int numThreads = 0);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int GetNumberOfThreads() const { return this->NumThreads; }
  /// Changes the number of threads (joins and restarts workers when it differs).
  void SetNumberOfThreads(int numThreads);

  /**
   * Calls body(item, threadIndex) for item in [0, numItems), items handed out one at a time in
   * increasing order. threadIndex is in [0, GetNumberOfThreads()). Blocks until all are done.
   */
  void ParallelFor(int64_t numItems, const std::function<void(int64_t, int)>& body);

  /// The threads "all cores" (0) means: the CPUs this process may run on (its affinity, e.g. an
  /// MPI launcher's binding of the rank), else the hardware's threads; when that is the whole
  /// node and the launcher says several ranks share it (OMPI_COMM_WORLD_LOCAL_SIZE,
  /// MPI_LOCALNRANKS), their share of it, so that ranks do not oversubscribe the node.
  static int HardwareThreads();

private:
  void Start();
  void Stop();
  void WorkerLoop(int threadIndex, uint64_t seenGeneration);
  void RunItems(int threadIndex);

  int NumThreads = 1;
  std::vector<std::thread> Workers;
  std::mutex Mutex;
  std::condition_variable WakeWorkers;
  std::condition_variable JobDone;
  uint64_t JobGeneration = 0;
  int ActiveWorkers = 0; // workers in the current job's items
  bool JobOpen = false;   // workers may still join the current job
  bool Quit = false;
  const std::function<void(int64_t, int)>* Body = nullptr;
  int64_t NumItems = 0;
  std::atomic<int64_t>* NextItem = nullptr;
};

} // namespace tetspan

#endif
