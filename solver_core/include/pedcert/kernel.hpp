// Kernel entry points: step(model, state) and the whole-run loop.
#pragma once
#include <atomic>
#include <functional>
#include <string>

#include "pedcert/state.hpp"

namespace pedcert {

// Advance the state by one explicit central-difference step.
void step(const Model& m, State& s);

// Stable step of the current configuration over every stage (before tssfac).
double stable_dt(const Model& m, const State& s);

// The element that controls the time step now, e.g. "hexa element 12 of part 3" (diagnostics).
std::string controlling_element(const Model& m, const State& s);

// Progress: (time ms, step) -> false to cancel. Called every control.progress_every_s.
using Progress = std::function<bool(double, int64_t)>;

// Run to t_end (or the termination channel, or an error). Never throws on instability:
// the state carries status, message and the history recorded so far.
void run(const Model& m, State& s, const Progress& progress);

// Set asynchronously (the binding's SIGINT handler) to stop run() before its next step with
// Status::error and "interrupted"; run() never clears it (the caller does). Lock-free, so a
// signal handler may store to it.
extern std::atomic<bool> interrupt_requested;

// Unrecoverable numerical failure inside a stage (negative volume, NaN): names the entity.
struct KernelError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace pedcert
