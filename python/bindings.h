// What the binding files share: the status → exception translation, the
// array readers that check shape and dtype and name the argument, and the
// Bind* entry points liegraph_module.cc calls.
#ifndef LIEGRAPH_PYTHON_BINDINGS_H_
#define LIEGRAPH_PYTHON_BINDINGS_H_

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <csignal>
#include <string>
#include <vector>

#include "liegraph/core/status.h"

namespace liegraph {
namespace python {

namespace py = pybind11;

// Raises the Python exception for a failed status (liegraph.InvalidInputError,
// InvalidArgumentError — both ValueErrors —, IoError (an OSError),
// NumericalFailureError (an ArithmeticError)), with the status's message as
// the tools print it and, when the status suggests an option, "; pass
// keyword=value". Does nothing for ok.
void ThrowIfError(const Status& status);

// The exception types, created by BindExceptions.
void BindExceptions(py::module_& m);

// A float64, C-contiguous copy (or view) of `object`, which must be
// array-like with numbers (bool, integer or float): TypeError otherwise,
// naming `function` and `argument`.
py::array_t<double> ReadDoubles(py::handle object, const char* function,
                                const char* argument);

// `array` has shape `item` (single is set) or (N, *item) (batched); a
// ValueError naming the function, the argument and both shapes otherwise.
// Returns the number of items (1 when single).
py::ssize_t CheckItemShape(const py::array& array,
                           const std::vector<py::ssize_t>& item,
                           const char* function, const char* argument,
                           bool* single);

// "(3,)", "(N, 3, 3)" …: `batched` puts an N first.
std::string ShapeText(const std::vector<py::ssize_t>& shape, bool batched);

// While alive, on Python's main thread, SIGINT (Ctrl-C) sets *cancel
// instead of running Python's handler, so that a computation running
// without the GIL stops at its next check; the previous handler is restored
// on destruction. On other threads (where Python never sees SIGINT) it
// installs nothing.
class InterruptScope {
 public:
  explicit InterruptScope(CancelFlag* cancel);
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
  // Whether SIGINT arrived while the scope was alive.
  bool interrupted() const;

 private:
  bool installed_ = false;
  struct sigaction previous_ {};
};

void BindLie(py::module_& m);
void BindGraphs(py::module_& m);
void BindSolve(py::module_& m);

}  // namespace python
}  // namespace liegraph

#endif  // LIEGRAPH_PYTHON_BINDINGS_H_
