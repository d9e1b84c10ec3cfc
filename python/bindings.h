// What the binding files share: the status → exception translation, the
// array readers that check shape and dtype and name the argument, and the
// Bind* entry points liegraph_module.cc calls.
#ifndef LIEGRAPH_PYTHON_BINDINGS_H_
#define LIEGRAPH_PYTHON_BINDINGS_H_

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <csignal>
#include <cstdint>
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

// While alive, SIGINT (Ctrl-C) sets *cancel instead of running Python's
// handler, so that a computation running without the GIL stops at its next
// check; a second SIGINT before the first is honoured kills the process by
// SIGINT, as the tools do. Only where Python would raise KeyboardInterrupt
// (its default handler, on the main thread): elsewhere, or with SIGINT
// ignored or handled by the program, it changes nothing. Scopes nest (a
// solve started from a callback): the innermost one's flag is set, and
// the outer ones' when it ends. The outermost restores Python's handler.
// Constructed and destroyed with the GIL held.
class InterruptScope {
 public:
  explicit InterruptScope(CancelFlag* cancel);
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
  // Whether SIGINT arrived while the scope was alive.
  bool interrupted() const;

 private:
  CancelFlag* previous_target_ = nullptr;
  bool previous_seen_ = false;
};

// `path` (str, bytes or os.PathLike) as a file name; a TypeError naming the
// function and argument otherwise.
std::string PathOf(const py::object& path, const char* function,
                   const char* argument);

// Keyword values, checked (`what` names the argument in the message): an
// integer (int or numpy integer, not bool) in [low, high], else TypeError or
// InvalidArgumentError; a real number (int, float, numpy number; not bool
// or str); a bool (or numpy.bool_).
int64_t ReadInteger(py::handle value, const std::string& what, int64_t low,
                    int64_t high);
double ReadReal(py::handle value, const std::string& what);
bool ReadBool(py::handle value, const std::string& what);

void BindLie(py::module_& m);
void BindGraphs(py::module_& m);
void BindSolve(py::module_& m);

}  // namespace python
}  // namespace liegraph

#endif  // LIEGRAPH_PYTHON_BINDINGS_H_
