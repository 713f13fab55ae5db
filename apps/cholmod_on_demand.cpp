// The CHOLMOD calls of the libraries (forward/leadfield.cpp, anatomy/transmural.cpp),
// defined in the binary and forwarded to libcholmod, which is opened on the first call.
// CHOLMOD brings 13 shared libraries (OpenBLAS, LAPACK, gfortran, METIS, AMD, ...), and
// OpenBLAS starts a thread pool when loaded: linked directly, every ecgtwin process paid
// for them at start-up (about 10 ms CPU of `ecgtwin --version`), whatever its verb.
// Because these definitions come first in the link, --as-needed drops libcholmod from
// the binary; the libraries and the tests still link it directly. The function types are
// taken from cholmod.h (decltype), so a changed signature fails to compile; a call of a
// CHOLMOD function not forwarded here fails to link the binary.
#include "core/errors.h"
#include "core/process.h"

#include <cholmod.h>
#include <dlfcn.h>
#include <string>

namespace {

// RTLD_GLOBAL so that initialise_process() finds OpenBLAS's openblas_set_num_threads.
void* cholmod_library() {
  static void* handle = [] {
    ecgtwin::initialise_process(); // OPENBLAS_NUM_THREADS=1 before OpenBLAS loads
    void* h = dlopen(ECGTWIN_CHOLMOD_SONAME, RTLD_NOW | RTLD_GLOBAL);
    if (h != nullptr) ecgtwin::initialise_process(); // pins the BLAS now loaded
    return h;
  }();
  if (handle == nullptr) {
    const char* why = dlerror();
    throw ecgtwin::AlgorithmError(std::string("CHOLMOD: cannot load " ECGTWIN_CHOLMOD_SONAME ": ") +
                                  (why ? why : "unknown error"));
  }
  return handle;
}

template <class Function>
Function cholmod_symbol(const char* name) {
  void* address = dlsym(cholmod_library(), name);
  if (address == nullptr)
    throw ecgtwin::AlgorithmError(std::string("CHOLMOD: " ECGTWIN_CHOLMOD_SONAME " has no symbol ") + name);
  return reinterpret_cast<Function>(address);
}

} // namespace

// Each forwarder looks its function up once, on its first call.
#define ECGTWIN_CHOLMOD_REAL(name) static const auto real = cholmod_symbol<decltype(&name)>(#name)

extern "C" {

int cholmod_l_start(cholmod_common* c) {
  ECGTWIN_CHOLMOD_REAL(cholmod_l_start);
  return real(c);
}

int cholmod_l_finish(cholmod_common* c) {
  ECGTWIN_CHOLMOD_REAL(cholmod_l_finish);
  return real(c);
}

cholmod_triplet* cholmod_l_allocate_triplet(size_t nrow, size_t ncol, size_t nzmax, int stype, int xtype,
                                            cholmod_common* c) {
  ECGTWIN_CHOLMOD_REAL(cholmod_l_allocate_triplet);
  return real(nrow, ncol, nzmax, stype, xtype, c);
}

int cholmod_l_free_triplet(cholmod_triplet** t, cholmod_common* c) {
  ECGTWIN_CHOLMOD_REAL(cholmod_l_free_triplet);
  return real(t, c);
}

cholmod_sparse* cholmod_l_triplet_to_sparse(cholmod_triplet* t, size_t nzmax, cholmod_common* c) {
  ECGTWIN_CHOLMOD_REAL(cholmod_l_triplet_to_sparse);
  return real(t, nzmax, c);
}

int cholmod_l_free_sparse(cholmod_sparse** a, cholmod_common* c) {
  ECGTWIN_CHOLMOD_REAL(cholmod_l_free_sparse);
  return real(a, c);
}

cholmod_factor* cholmod_l_analyze(cholmod_sparse* a, cholmod_common* c) {
  ECGTWIN_CHOLMOD_REAL(cholmod_l_analyze);
  return real(a, c);
}

int cholmod_l_factorize(cholmod_sparse* a, cholmod_factor* l, cholmod_common* c) {
  ECGTWIN_CHOLMOD_REAL(cholmod_l_factorize);
  return real(a, l, c);
}

cholmod_dense* cholmod_l_solve(int sys, cholmod_factor* l, cholmod_dense* b, cholmod_common* c) {
  ECGTWIN_CHOLMOD_REAL(cholmod_l_solve);
  return real(sys, l, b, c);
}

cholmod_dense* cholmod_l_zeros(size_t nrow, size_t ncol, int xtype, cholmod_common* c) {
  ECGTWIN_CHOLMOD_REAL(cholmod_l_zeros);
  return real(nrow, ncol, xtype, c);
}

int cholmod_l_free_dense(cholmod_dense** x, cholmod_common* c) {
  ECGTWIN_CHOLMOD_REAL(cholmod_l_free_dense);
  return real(x, c);
}

int cholmod_l_free_factor(cholmod_factor** l, cholmod_common* c) {
  ECGTWIN_CHOLMOD_REAL(cholmod_l_free_factor);
  return real(l, c);
}

} // extern "C"
