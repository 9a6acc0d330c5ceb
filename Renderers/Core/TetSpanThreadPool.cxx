// SPDX-License-Identifier: BSD-3-Clause
#include "TetSpanThreadPool.h"

#include <algorithm>
#include <cstdlib>
#if defined(__linux__)
#include <sched.h>
#endif

namespace tetspan
{

int ThreadPool::HardwareThreads()
{
  const int machine = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  int available = machine;
#if defined(__linux__)
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof(set), &set) == 0)
  {
    available = std::max(1, CPU_COUNT(&set));
  }
#endif
  if (available >= machine)
  {
    for (const char* name : { "OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS" })
    {
      const char* value = std::getenv(name);
      const int ranks = value ? std::atoi(value) : 0;
      if (ranks > 1)
      {
        return std::max(1, available / ranks);
      }
    }
  }
  return available;
}

ThreadPool::ThreadPool(int numThreads)
{
  this->NumThreads = numThreads > 0 ? numThreads : HardwareThreads();
  this->Start();
}

ThreadPool::~ThreadPool()
{
  this->Stop();
}

void ThreadPool::SetNumberOfThreads(int numThreads)
{
  const int n = numThreads > 0 ? numThreads : HardwareThreads();
  if (n == this->NumThreads)
  {
    return;
  }
  this->Stop();
  this->NumThreads = n;
  this->Start();
}

void ThreadPool::Start()
{
  this->Quit = false;
  // The calling thread is worker 0; the pool owns the others. A new worker must not mistake the
  // last finished job for a new one, so it starts from the current generation.
  for (int i = 1; i < this->NumThreads; ++i)
  {
    this->Workers.emplace_back(&ThreadPool::WorkerLoop, this, i, this->JobGeneration);
  }
}

void ThreadPool::Stop()
{
  {
    std::lock_guard<std::mutex> lock(this->Mutex);
    this->Quit = true;
  }
  this->WakeWorkers.notify_all();
  for (auto& w : this->Workers)
  {
    w.join();
  }
  this->Workers.clear();
}

void ThreadPool::RunItems(int threadIndex)
{
  for (;;)
  {
    const int64_t item = this->NextItem->fetch_add(1, std::memory_order_relaxed);
    if (item >= this->NumItems)
    {
      return;
    }
    (*this->Body)(item, threadIndex);
  }
}

void ThreadPool::WorkerLoop(int threadIndex, uint64_t seen)
{
  for (;;)
  {
    {
      std::unique_lock<std::mutex> lock(this->Mutex);
      this->WakeWorkers.wait(lock, [&] { return this->Quit || this->JobGeneration != seen; });
      if (this->Quit)
      {
        return;
      }
      seen = this->JobGeneration;
      if (!this->JobOpen)
      {
        continue; // woken too late: the caller has done all the items
      }
      ++this->ActiveWorkers;
    }
    this->RunItems(threadIndex);
    {
      std::lock_guard<std::mutex> lock(this->Mutex);
      if (--this->ActiveWorkers == 0)
      {
        this->JobDone.notify_all();
      }
    }
  }
}

void ThreadPool::ParallelFor(int64_t numItems, const std::function<void(int64_t, int)>& body)
{
  if (numItems <= 0)
  {
    return;
  }
  if (this->Workers.empty() || numItems == 1)
  {
    for (int64_t i = 0; i < numItems; ++i)
    {
      body(i, 0);
    }
    return;
  }
  std::atomic<int64_t> next(0);
  {
    std::lock_guard<std::mutex> lock(this->Mutex);
    this->Body = &body;
    this->NumItems = numItems;
    this->NextItem = &next;
    this->ActiveWorkers = 0;
    this->JobOpen = true;
    ++this->JobGeneration;
  }
  this->WakeWorkers.notify_all();
  this->RunItems(0);
  // Every item is taken. Wait only for the workers that joined (they may be in an item); one that
  // has not woken yet finds the job closed. Waiting for all of them cost up to 10 ms a call on a
  // virtual machine whose other vCPU was descheduled (a 3 ms projection took 5-15 ms).
  std::unique_lock<std::mutex> lock(this->Mutex);
  this->JobOpen = false;
  this->JobDone.wait(lock, [&] { return this->ActiveWorkers == 0; });
  this->Body = nullptr;
  this->NextItem = nullptr;
}

} // namespace tetspan
