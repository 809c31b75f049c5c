#pragma once
/// @file
/// The processes of a campaign: one, or the ranks of an MPI job (OpenMPI's
/// mpirun, Slurm's srun). Rank 0 hands out tasks one at a time to whichever
/// rank asks (dynamic load balancing: runs differ in length by orders of
/// magnitude) and runs tasks itself on a worker thread; every result comes
/// back to rank 0's calling thread. Only task_pool.cc sees MPI.

#include <deque>
#include <exception>
#include <functional>
#include <string>
#include <vector>

#include "model/yaml_reader.h"

namespace apverify::verifier {

class TaskPool {
 public:
  /// Joins the MPI job when a launcher started the process (its environment
  /// names the rank: OMPI_COMM_WORLD_SIZE, PMIX_RANK or PMI_RANK), else one
  /// process, MPI left alone (the binary runs without mpirun as before).
  TaskPool();
  ~TaskPool();  ///< MPI_Finalize (collective: every rank gets there)
  TaskPool(const TaskPool&) = delete;
  TaskPool& operator=(const TaskPool&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool distributed() const { return mpi_; }

  /// Collective: whether `ok` holds on every rank.
  bool AllOk(bool ok);

  /// Collective: rank 0's `strings` on every rank.
  std::vector<std::string> Broadcast(const std::vector<std::string>& strings);

  /// A task's result: its payload, or (failed) the error it threw.
  struct Result {
    int task{0};
    int rank{0};  ///< the rank that ran it
    bool failed{false};
    std::string payload;
  };
  using Work = std::function<std::string(int task)>;

  /// Collective. Rank 0: runs `tasks` (ids, handed out in this order) over
  /// every rank and calls `on_result` on the calling thread as each one
  /// finishes (in completion order); returns true when all are done, false
  /// as soon as `stop()` turns true (the tasks in flight are abandoned: the
  /// caller then ends the process, see Abandon). The other ranks run what
  /// rank 0 hands them until it says stop; `tasks` and `on_result` are
  /// unused there.
  bool Run(const std::vector<int>& tasks, const Work& work,
           const std::function<void(const Result&)>& on_result,
           const std::function<bool()>& stop);

  /// Ends the job after Run returned false: MPI_Abort when distributed (the
  /// other ranks are still computing), else _exit; never returns.
  [[noreturn]] void Abandon(int exit_code);

 private:
  // Rank 0's loop: results in, tasks out; false when stop() turned true.
  bool Coordinate(size_t total, std::deque<int>* queue, void* local_worker,
                  const std::function<void(const Result&)>& on_result,
                  const std::function<bool()>& stop);
  bool mpi_{false};
  int rank_{0}, size_{1};
  int runs_{0}, tag_base_{0};  ///< Runs so far; this Run's first tag
};

/// Runs a collective step of every rank: `step` on rank 0 (or on every rank
/// when `all`), then agreement. Rank 0 rethrows its error (or, if only
/// another rank failed, an error saying so: `what` names what it loads);
/// the other ranks return false quietly.
template <class F>
bool Collective(TaskPool& pool, bool all, const char* what, F step) {
  std::exception_ptr error;
  if (all || pool.rank() == 0) {
    try {
      step();
    } catch (...) {
      error = std::current_exception();
    }
  }
  if (pool.AllOk(!error)) return true;
  if (pool.rank() != 0) return false;
  if (error) std::rethrow_exception(error);
  throw model::InputError({std::string("another rank of the MPI job could not load ") + what +
                           " (are its files the same on every machine?)"});
}

}  // namespace apverify::verifier
