#include "verifier/task_pool.h"

#include <mpi.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace apverify::verifier {
namespace {

// The tags of one Run: a worker that finished one Run starts the next while
// rank 0 may still be in the first, so each Run has tags of its own
// (base = 10 + 3 x its number; MPI guarantees tags up to 32767).
constexpr int kTagReady = 0;   // worker -> 0: give me a task (no payload)
constexpr int kTagTask = 1;    // 0 -> worker: an int task id, -1 = stop
constexpr int kTagResult = 2;  // worker -> 0: "ID F\n" + payload (F: 0 ok, 1 failed)

bool Launched() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

// Idle waits sleep rather than spin: OpenMPI's blocking calls busy-poll a
// core, which a rank's own worker thread needs.
void Nap() { std::this_thread::sleep_for(std::chrono::milliseconds(1)); }

std::string Encode(const TaskPool::Result& r) {
  return std::to_string(r.task) + (r.failed ? " 1\n" : " 0\n") + r.payload;
}

TaskPool::Result Decode(const std::string& msg, int rank) {
  TaskPool::Result r;
  r.rank = rank;
  const size_t nl = msg.find('\n');
  if (nl == std::string::npos || std::sscanf(msg.c_str(), "%d", &r.task) != 1)
    throw std::runtime_error("rank " + std::to_string(rank) + " sent a malformed result");
  r.failed = nl >= 1 && msg[nl - 1] == '1';
  r.payload = msg.substr(nl + 1);
  return r;
}

TaskPool::Result RunOne(const TaskPool::Work& work, int task, int rank) {
  TaskPool::Result r;
  r.task = task;
  r.rank = rank;
  try {
    r.payload = work(task);
  } catch (const std::exception& e) {
    r.failed = true;
    r.payload = e.what();
  }
  return r;
}

void SendInt(int value, int dest, int tag) {
  MPI_Send(&value, 1, MPI_INT, dest, tag, MPI_COMM_WORLD);
}

// Rank 0's own worker: a thread taking tasks from the shared queue.
struct LocalWorker {
  std::mutex mutex;
  std::deque<int>* queue{nullptr};
  std::deque<TaskPool::Result> results;
  std::thread thread;

  bool Take(int* task) {
    std::lock_guard<std::mutex> lock(mutex);
    if (queue->empty()) return false;
    *task = queue->front();
    queue->pop_front();
    return true;
  }
};

}  // namespace

TaskPool::TaskPool() {
  if (!Launched()) return;
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  mpi_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

TaskPool::~TaskPool() {
  if (!mpi_) return;
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}

bool TaskPool::AllOk(bool ok) {
  if (!mpi_) return ok;
  int in = ok ? 1 : 0, out = 0;
  MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  return out == 1;
}

std::vector<std::string> TaskPool::Broadcast(const std::vector<std::string>& strings) {
  if (!mpi_) return strings;
  std::string joined;  // each string and a NUL
  for (const std::string& s : strings) joined += s + '\0';
  long size = static_cast<long>(joined.size());
  MPI_Bcast(&size, 1, MPI_LONG, 0, MPI_COMM_WORLD);
  joined.resize(static_cast<size_t>(size));
  MPI_Bcast(joined.data(), static_cast<int>(size), MPI_CHAR, 0, MPI_COMM_WORLD);
  std::vector<std::string> out;
  for (size_t at = 0; at < joined.size();) {
    const size_t end = joined.find('\0', at);
    out.push_back(joined.substr(at, end - at));
    at = end + 1;
  }
  return out;
}

void TaskPool::Abandon(int code) {
  std::fflush(stdout);
  std::fflush(stderr);
  if (mpi_) MPI_Abort(MPI_COMM_WORLD, code);
  ::_exit(code);
}

bool TaskPool::Run(const std::vector<int>& tasks, const Work& work,
                   const std::function<void(const Result&)>& on_result,
                   const std::function<bool()>& stop) {
  tag_base_ = 10 + 3 * (runs_++ % 10000);
  if (rank_ != 0) {  // a worker rank: ask, run, answer, until told to stop
    MPI_Send(nullptr, 0, MPI_CHAR, 0, tag_base_ + kTagReady, MPI_COMM_WORLD);
    for (;;) {
      int task = -1, done = 0;
      MPI_Request req;
      MPI_Irecv(&task, 1, MPI_INT, 0, tag_base_ + kTagTask, MPI_COMM_WORLD, &req);
      while (MPI_Test(&req, &done, MPI_STATUS_IGNORE), !done) Nap();
      if (task < 0) return true;
      const std::string msg = Encode(RunOne(work, task, rank_));
      MPI_Send(msg.data(), static_cast<int>(msg.size()), MPI_CHAR, 0, tag_base_ + kTagResult,
               MPI_COMM_WORLD);
    }
  }
  std::deque<int> queue(tasks.begin(), tasks.end());
  auto local = std::make_unique<LocalWorker>();
  local->queue = &queue;
  LocalWorker* lw = local.get();
  local->thread = std::thread([lw, &work, this] {
    int task = 0;
    while (lw->Take(&task)) {
      Result r = RunOne(work, task, rank_);
      std::lock_guard<std::mutex> lock(lw->mutex);
      lw->results.push_back(std::move(r));
    }
  });
  try {
    if (!Coordinate(tasks.size(), &queue, lw, on_result, stop)) {
      // The tasks in flight are abandoned with the thread running them.
      local->thread.detach();
      local.release();  // the detached thread still uses it
      return false;
    }
  } catch (const std::exception& e) {
    local->thread.detach();
    local.release();
    if (mpi_) {  // the other ranks wait for tasks: end the job
      std::fprintf(stderr, "error: %s\n", e.what());
      Abandon(1);
    }
    throw;
  }
  local->thread.join();
  return true;
}

bool TaskPool::Coordinate(size_t total, std::deque<int>* queue_ptr, void* worker,
                          const std::function<void(const Result&)>& on_result,
                          const std::function<bool()>& stop) {
  std::deque<int>& queue = *queue_ptr;
  LocalWorker* lw = static_cast<LocalWorker*>(worker);
  size_t finished = 0;
  int retired = 0;  // worker ranks told to stop
  const auto next_task = [&]() {
    std::lock_guard<std::mutex> lock(lw->mutex);
    if (queue.empty()) return -1;
    const int t = queue.front();
    queue.pop_front();
    return t;
  };
  while (finished < total || retired < size_ - 1) {
    bool idle = true;
    std::deque<Result> mine;
    {
      std::lock_guard<std::mutex> lock(lw->mutex);
      mine.swap(lw->results);
    }
    for (Result& r : mine) {  // a finished run is kept, even when stopping
      idle = false;
      ++finished;
      on_result(r);
    }
    if (stop()) return false;
    if (mpi_) {
      // This Run's messages only (a worker may already be in the next).
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(MPI_ANY_SOURCE, tag_base_ + kTagResult, MPI_COMM_WORLD, &flag, &st);
      if (!flag) MPI_Iprobe(MPI_ANY_SOURCE, tag_base_ + kTagReady, MPI_COMM_WORLD, &flag, &st);
      if (flag) {
        idle = false;
        int count = 0;
        MPI_Get_count(&st, MPI_CHAR, &count);
        std::string msg(static_cast<size_t>(count), '\0');
        MPI_Recv(msg.data(), count, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE);
        if (st.MPI_TAG == tag_base_ + kTagResult) {
          ++finished;
          on_result(Decode(msg, st.MPI_SOURCE));
        }
        const int t = next_task();
        if (t < 0) ++retired;
        SendInt(t, st.MPI_SOURCE, tag_base_ + kTagTask);
      }
    }
    if (idle) Nap();
  }
  return true;
}

}  // namespace apverify::verifier
