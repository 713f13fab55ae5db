#pragma once
/// Runs a piece of meshing work in a forked child process with a wall-clock bound, so that
/// a hang, a crash (segfault, abort) or an exception inside Gmsh or CGAL becomes one
/// AlgorithmError in the caller instead of a stuck or dead process.
#include <functional>
#include <string>

namespace ecgtwin::remesh {

/// Forks; the child runs `work` with stdout/stderr sent to /dev/null and returns its
/// result bytes through a pipe. The child must not use TBB (only the forking thread
/// exists in it). Throws AlgorithmError "<what>: ..." naming the child's exception
/// message, the signal that killed it, or "timed out after S s" (the child is killed).
/// `seconds` ≤ 0: no bound.
std::string run_bounded(const std::string& what, double seconds,
                        const std::function<std::string()>& work);

} // namespace ecgtwin::remesh
