#include "apps/bench_runner.h"

#include "apps/trial_setup.h"

#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <new>
#include <stdexcept>

#include "geometry/clearance.h"

namespace grasp::io {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// A mesh being planned in a child process.
struct Running {
  pid_t pid{-1};
  int fd{-1};  // read end of the pipe the child writes its row to
  std::string output;
  Clock::time_point start;
  bool timed_out{false};
  const MeshJob* job{nullptr};
};

/// The child: plan, write the row's CSV line to `fd`, exit without running the parent's
/// destructors or flushing its buffers.
[[noreturn]] void RunChild(const MeshJob& job, const BenchSettings& settings, int fd, pid_t parent) {
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
  signal(SIGPIPE, SIG_DFL);
  prctl(PR_SET_PDEATHSIG, SIGKILL);  // a killed grasp-bench leaves no child running
  if (getppid() != parent) _exit(1);
  if (settings.memory_limit_mib > 0) {
    const auto bytes = static_cast<rlim_t>(settings.memory_limit_mib * 1024.0 * 1024.0);
    const rlimit limit{bytes, bytes};
    setrlimit(RLIMIT_AS, &limit);
  }
  std::string line;
  try {
    line = RowToCsv(RunMesh(job.index, job.entry, settings));
  } catch (...) {
    _exit(3);
  }
  const char* data = line.data();
  std::size_t left = line.size();
  while (left > 0) {
    const ssize_t n = write(fd, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) _exit(4);
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  _exit(0);
}

std::string SignalName(int sig) {
  const char* name = sigdescr_np(sig);
  return "signal " + std::to_string(sig) + (name ? std::string(" (") + name + ")" : std::string());
}

/// The row of a finished child, from its output and how it ended.
BenchRow FinishedRow(const Running& r, int status, const rusage& usage, const BenchSettings& settings) {
  BenchRow row = EmptyRow(r.job->index, r.job->entry.name);
  row["settings"] = settings.settings_id;
  row["dataset"] = settings.dataset_id;
  bool parsed = false;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    try {
      const BenchTable t = ParseBenchCsv(CsvHeader() + r.output, r.job->entry.name);
      if (t.rows.size() == 1 && t.torn_bytes == 0) {
        row = t.rows[0];
        parsed = true;
      }
    } catch (const std::invalid_argument&) {
    }
  }
  if (!parsed) {
    if (r.timed_out) {
      row["status"] = "timeout";
      row["message"] = "killed after the mesh timeout of " + std::to_string(settings.mesh_timeout) + " s";
    } else {
      row["status"] = "crashed";
      row["message"] = WIFSIGNALED(status) ? "the planner was killed by " + SignalName(WTERMSIG(status))
                                           : "the planner's process exited with code " +
                                                 std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                                                 " without a whole row";
    }
    row["total_seconds"] = SecondsSince(r.start);
  }
  row["peak_rss_mib"] = std::round(10.0 * static_cast<double>(usage.ru_maxrss) / 1024.0) / 10.0;  // KiB → MiB
  return row;
}

}  // namespace

int AvailableCpus() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof(set), &set) == 0) return std::max(1, CPU_COUNT(&set));
  return static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
}

BenchRow RunMesh(long index, const DatasetEntry& entry, const BenchSettings& settings) {
  BenchRow row = EmptyRow(index, entry.name);
  row["settings"] = settings.settings_id;
  row["dataset"] = settings.dataset_id;
  const Clock::time_point start = Clock::now();
  try {
    geometry::LoadedMesh loaded;
    try {
      // This process is the mesh's own (RunMeshesInChildren()): a crash in the importer is
      // already a row, so no second process for the import.
      loaded = geometry::LoadMesh(entry.path, settings.load);
    } catch (const std::invalid_argument& e) {
      row["status"] = "load_error";
      row["message"] = e.what();
      return row;
    }
    const double load_seconds = SecondsSince(start);
    const planner::GraspPlanResult result = planner::PlanGrasps(loaded.mesh, settings.hand, settings.request);
    FillRowFromPlan(loaded, load_seconds, result, &row);
    if (settings.simulate_top > 0) {
      try {
        const TrialSetup setup = MakeTrialObject(loaded.mesh, settings.request.mass, settings.request.density,
                                                 settings.default_density);
        FillRowFromTrials(SimulateTopGrasps(setup.object, result, settings.hand, settings.simulate_top), &row);
        if (!setup.report.watertight)
          row["sim_message"] = "the mesh is not watertight: the trials' volume and inertia are estimates";
      } catch (const std::invalid_argument& e) {
        row["sim_message"] = e.what();  // e.g. a mesh without volume: no trials, the plan's row stands
      }
    }
    // The baseline after the plan, so that the plan, not the baseline, pays for the fresh
    // process's first page faults: the ratio errs against the planner.
    if (settings.measure_bvh) {
      const Clock::time_point t = Clock::now();
      const geometry::ClearanceChecker bvh(loaded.mesh);
      row["bvh_seconds"] = SecondsSince(t);
    }
  } catch (const std::bad_alloc&) {
    row["status"] = "out_of_memory";
    row["message"] = "out of memory" + std::string(settings.memory_limit_mib > 0 ? " (--memory-limit)" : "");
    row["total_seconds"] = SecondsSince(start);
  } catch (const std::exception& e) {
    row["status"] = "error";
    row["message"] = e.what();
    row["total_seconds"] = SecondsSince(start);
  }
  return row;
}

bool RunMeshesInChildren(const std::vector<MeshJob>& jobs, const BenchSettings& settings, int parallel,
                         const std::function<void(BenchRow)>& on_row, const std::function<bool()>& stop,
                         const std::function<void()>& on_tick) {
  std::vector<Running> running;
  std::size_t next = 0;
  Clock::time_point last_tick = Clock::now();
  auto kill_all = [&]() {
    for (Running& r : running) {
      kill(r.pid, SIGKILL);
      waitpid(r.pid, nullptr, 0);
      close(r.fd);
    }
    running.clear();
  };
  try {
    while (next < jobs.size() || !running.empty()) {
      if (stop()) {
        kill_all();
        return false;
      }
      while (next < jobs.size() && static_cast<int>(running.size()) < parallel) {
        int fds[2];
        if (pipe(fds) != 0) throw std::runtime_error(std::string("cannot create a pipe: ") + std::strerror(errno));
        const pid_t parent = getpid();
        const pid_t pid = fork();
        if (pid < 0) {
          close(fds[0]);
          close(fds[1]);
          throw std::runtime_error(std::string("cannot start a process: ") + std::strerror(errno));
        }
        if (pid == 0) {
          close(fds[0]);
          RunChild(jobs[next], settings, fds[1], parent);
        }
        close(fds[1]);
        Running r;
        r.pid = pid;
        r.fd = fds[0];
        r.start = Clock::now();
        r.job = &jobs[next++];
        running.push_back(std::move(r));
      }
      std::vector<pollfd> polls;
      for (const Running& r : running) polls.push_back({r.fd, POLLIN, 0});
      // Wake at the earliest mesh deadline (a child may finish well within the 200 ms tick,
      // and a mesh timeout shorter than it must still end the child in time).
      int wait_ms = 200;
      if (settings.mesh_timeout > 0)
        for (const Running& r : running)
          if (!r.timed_out)
            wait_ms = std::min(wait_ms, std::max(0, static_cast<int>(std::ceil(
                                                       1000 * (settings.mesh_timeout - SecondsSince(r.start))))));
      const int ready = poll(polls.data(), polls.size(), wait_ms);
      if (ready < 0 && errno != EINTR) throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
      for (std::size_t i = running.size(); i-- > 0;) {
        Running& r = running[i];
        bool done = false;
        if (ready > 0 && (polls[i].revents & (POLLIN | POLLHUP | POLLERR)) != 0) {
          char buffer[4096];
          const ssize_t n = read(r.fd, buffer, sizeof(buffer));
          if (n > 0)
            r.output.append(buffer, static_cast<std::size_t>(n));
          else if (n == 0 || errno != EINTR)
            done = true;
        }
        if (!done && settings.mesh_timeout > 0 && !r.timed_out && SecondsSince(r.start) > settings.mesh_timeout) {
          kill(r.pid, SIGKILL);
          r.timed_out = true;
        }
        if (!done) continue;
        int status = 0;
        rusage usage{};
        while (wait4(r.pid, &status, 0, &usage) < 0 && errno == EINTR) {
        }
        close(r.fd);
        // A child that an interrupt ended (Ctrl-C reaches the whole process group, so this
        // process is told too, at about the same time) has no row.
        const bool interrupted = WIFSIGNALED(status) && (WTERMSIG(status) == SIGINT || WTERMSIG(status) == SIGTERM);
        for (int wait = 0; interrupted && wait < 10 && !stop(); ++wait) usleep(50000);
        if (stop()) {
          running.erase(running.begin() + static_cast<long>(i));
          continue;
        }
        BenchRow row = FinishedRow(r, status, usage, settings);
        running.erase(running.begin() + static_cast<long>(i));
        on_row(std::move(row));
      }
      if (SecondsSince(last_tick) >= 0.2) {
        on_tick();
        last_tick = Clock::now();
      }
    }
  } catch (...) {  // e.g. on_row could not write: no child outlives the run
    kill_all();
    throw;
  }
  return !stop();
}

}  // namespace grasp::io
