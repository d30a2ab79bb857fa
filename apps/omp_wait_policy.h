#pragma once
/// @file
/// The OpenMP wait policy of a dataset run (grasp-bench): idle threads sleep. Linked into
/// executables only (an OBJECT library): a host program's threads are the host's decision.

namespace grasp::io {

/// Call first in main(). When OMP_WAIT_POLICY is not set, sets it to "passive" and executes
/// the program again with the same arguments (libgomp reads the variable once, before
/// main(), so setting it in this process is too late; so is .preinit_array, whose changes to
/// the environment glibc's own start-up replaces). Returns (keeping libgomp's default) if the
/// variable is set, whatever its value, or if the execution fails.
///
/// Why: with its default policy libgomp spins up to 300 000 rounds at every barrier; two
/// forked planning jobs of two threads each on two cores (grasp-bench --jobs 2 --threads 2)
/// then spend a third of their CPU spinning against each other (BENCHMARKS.md, issue 17).
void PreferPassiveOpenMpWaiting(char** argv);

}  // namespace grasp::io
