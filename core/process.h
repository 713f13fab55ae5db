#pragma once
/// The process-wide settings of ecgtwin, owned here and nowhere else. Every program that
/// uses the libraries calls initialise_process() once, first thing in main(), before any
/// thread starts: apps/main.cpp and the test main (tests/support/gtest_main.cpp) do.
/// Library code that depends on one of the settings calls it as well (it is idempotent),
/// so a program that forgot still gets them, only later than is safe for setenv.
///
/// What it does:
///  - BLAS on one thread. CHOLMOD's supernodal factorisation calls BLAS; a multi-threaded
///    OpenBLAS splits its sums differently with the thread count (lead weights move by
///    ~6e-16), which would break "the same output at any --threads". Our own parallelism
///    (TBB) is deterministic. OPENBLAS_NUM_THREADS=1 for an OpenBLAS loaded later (the
///    binary opens CHOLMOD on first use), openblas_set_num_threads(1) for one already
///    loaded; BLAS is looked up at run time, as libblas.so.3 may be another implementation.
///  - Open MPI and hwloc defaults for the AMG solver's one-process MPI (only where the
///    user has not set them): the self transport only, no warnings about unused
///    components or fork, no hwloc complaint where /sys is not mounted. Set here because
///    setenv is not safe once other threads may read the environment.
///  - One atexit handler that runs, last registered first, the shutdowns registered with
///    at_process_exit (MPI and hypre, when the AMG solver started them).
namespace ecgtwin {

void initialise_process();

/// For a program's main(), before anything else: malloc in transparent huge pages. The
/// arrays of a heart or torso mesh and its solvers are hundreds of MB; with 4 KiB pages
/// their first touches and TLB misses cost a sixth of a run or more (the paper heart's
/// `eikonal`: 4.6-4.7 -> 3.8-4.1 s CPU), and outputs do not depend on it. glibc takes the setting
/// (GLIBC_TUNABLES=glibc.malloc.hugetlb=1) only at start-up, so when GLIBC_TUNABLES has
/// no glibc.malloc.hugetlb entry this adds it and starts the program again, same
/// arguments (execv of /proc/self/exe); it returns when there was nothing to do or the
/// restart failed (then the run goes on with small pages). An entry of the caller's own,
/// e.g. glibc.malloc.hugetlb=0, is kept as it is: that turns it off.
void start_with_huge_pages(char** argv);

/// Runs `shutdown` once at normal process exit (after main returns or exit()), before
/// static objects of this library are destroyed. The only atexit of ecgtwin.
void at_process_exit(void (*shutdown)());

} // namespace ecgtwin
