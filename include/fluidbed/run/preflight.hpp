#pragma once
// Checks made before a run computes anything, for the inputs that parse fine one by one but do
// not fit together or do not fit the machine: the thread count against the hardware, the end
// time against the step counter, the grid and the particles against the memory. Each failure is
// a ConfigError naming the key or option, the numbers and what would fit (docs/reliability.md).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fluidbed/run/config.hpp"

namespace fluidbed {

// --- Threads -------------------------------------------------------------------------------
// libgomp starts a team by putting one start record per thread on the caller's stack (alloca):
// with ~70 000 threads that overflows an 8 MiB stack (SIGSEGV); above the kernel's thread limit
// (pid_max, 32 768 by default) thread creation fails and libgomp exits. Far below both, and far
// above any useful count, fluidbed stops at this many (or the hardware threads, if more).
inline constexpr int kMaxThreads = 1024;

// Hardware threads this process may run on (its CPU affinity mask, as OpenMP counts them).
int hardware_threads();

// OpenMP threads wait at every barrier. libgomp's default is to spin for a long time first: beside
// one other busy process on a 2-core machine a spinning thread holds the core its partner needs,
// and a 2-thread run became up to 20x slower than a 1-thread one; sleeping at once (passive)
// costs the gas solver's many short parallel regions a futex wake-up each (the paper case's
// 2-thread step 1.5x slower on an idle machine). fluidbed's default is a short spin, GOMP_SPINCOUNT
// = kDefaultSpinCount (docs/performance.md, "Threads beside other work", has the measurements),
// unless the user set OMP_WAIT_POLICY or GOMP_SPINCOUNT. libgomp reads both only when it is
// loaded, before main, so the process executes itself again, once, with the variable set.
// Returns when nothing had to change (or the re-execution failed: then libgomp's default stays).
inline constexpr const char* kDefaultSpinCount = "300";
void apply_default_openmp_wait_policy(char** argv);
// The largest thread count accepted: max(kMaxThreads, hardware_threads()).
int max_threads();

// What is wrong with a requested thread count, as "got ...; must be ..." (nullopt if fine).
std::optional<std::string> thread_count_problem(long long threads);
// The warning for more threads than hardware threads (nullopt if not more).
std::optional<std::string> oversubscription_warning(long long threads, const std::string& option);

// The thread count a run will use and the option or variable that set it: `--threads` when
// given (requested > 0), else OMP_NUM_THREADS when set, else the OpenMP default. Throws
// ConfigError for a count outside [1, max_threads()] (OMP_NUM_THREADS is checked as --threads).
struct ThreadChoice {
  int threads = 1;
  std::string source;  // "--threads", "OMP_NUM_THREADS" or "" (the default: all hardware threads)
  std::optional<std::string> warning;
};
ThreadChoice choose_threads(int requested);

// --- Step counts ---------------------------------------------------------------------------
// Step numbers are int64 and the time of step n is n * dt in double: beyond 2^53 steps the
// double no longer tells neighbouring steps apart (and llround(end / dt) overflows soon after).
inline constexpr double kMaxSteps = 9007199254740992.0;  // 2^53

// Throws ConfigError naming `time_name` when time_s / dt_s is more than kMaxSteps steps, with the
// largest time that dt allows.
void check_step_count(double time_s, const std::string& time_name, double dt_s, const std::string& dt_name);
// time.end (named `end_name`: "time.end" or "--end") and the output intervals against the outer
// step (gas.dt, or dem.dt without gas) and the DEM step.
void check_step_counts(const Config& config, const std::string& end_name);

// --- Memory --------------------------------------------------------------------------------
// Bytes the arrays of a run need, counted from the classes that allocate them (the comments in
// preflight.cpp list every array). Not an upper bound (allocator overhead, the neighbour list's
// per-particle vectors and HDF5's buffers beyond the file image are not counted) but within
// tens of percent of the peak, which is all a check made before the run needs.
struct MemoryEstimate {
  double gas_solver_bytes = 0.0;       // GasSolver with its linear solvers, after its first step
  double gas_other_bytes = 0.0;        // coupling fields, run scratch, the checkpoint in memory
  double particle_solver_bytes = 0.0;  // ParticleState + DemSolver (neighbour list, springs, thread buffers)
  double particle_other_bytes = 0.0;   // coupling per particle, the checkpoint in memory
  double neighbor_grid_bytes = 0.0;    // the DEM's cell list over the box
  double neighbor_grid_cells = 0.0;
  double particles = 0.0;              // 0 when read from a file (counted when read)
  double gas_cells = 0.0;
  double total() const {
    return gas_solver_bytes + gas_other_bytes + particle_solver_bytes + particle_other_bytes + neighbor_grid_bytes;
  }
};

// GasSolver alone: per cell and per face, as derived in preflight.cpp.
double gas_solver_bytes(const GasConfig& gas);
// ParticleState + DemSolver for n particles with this many Verlet-list pairs per particle.
double particle_solver_bytes(double particles, double pairs_per_particle, int threads);
// A settled bed of the paper's rods lists 6.6 pairs per particle (docs/performance.md); denser
// or more elongated beds list more, so 7 is used for the estimate.
inline constexpr double kListPairsPerParticle = 7.0;

MemoryEstimate estimate_memory(const Config& config, int threads);

// Memory this process can still allocate: the least of MemAvailable (/proc/meminfo), the cgroup
// limit less its usage (cgroup v2 memory.max, for containers and batch jobs) and the address
// space limit (ulimit -v) less what is mapped. nullopt where none can be read.
std::optional<double> available_memory_bytes();

// Throws ConfigError naming gas.cells, particles.initial.count or domain.size (whichever needs
// the most) when the estimate exceeds `available`, with both amounts; also when a grid has more
// cells than the int indices of the solvers hold, whatever the memory.
void check_memory(const Config& config, int threads, std::optional<double> available);

// "1.5 GiB", "867 PiB": three significant digits.
std::string format_bytes(double bytes);

// Every check above for a run about to start with `threads` threads; end_name names the source
// of config.end_time_s. Throws ConfigError; returns nothing (warnings come from choose_threads).
void preflight(const Config& config, int threads, const std::string& end_name);

}  // namespace fluidbed
