// Which BLAS the sparse Cholesky factorisation actually calls. Several BLAS
// libraries can be loaded into one process (Debian's Ceres brings ATLAS's,
// the system's libblas.so.3 may be another); the first one loaded that
// defines dgemm_ wins, and that choice decides most of a solve's time.
#ifndef LIEGRAPH_SOLVER_INTERNAL_BLAS_H_
#define LIEGRAPH_SOLVER_INTERNAL_BLAS_H_

#include <string>

namespace liegraph {

// The file of the shared library that provides the process's dgemm_ (as the
// dynamic linker resolved it), or "" when no loaded library defines it.
std::string BlasLibraryInUse();

}  // namespace liegraph

#endif  // LIEGRAPH_SOLVER_INTERNAL_BLAS_H_
