// The _liegraph extension module: its exceptions, the array readers the
// binding files share (bindings.h), and the submodules. The Python package
// liegraph (liegraph/__init__.py) re-exports it.
#include <atomic>
#include <sstream>

#include "liegraph/python/bindings.h"

namespace liegraph {
namespace python {
namespace {

// The exception types, owned by the module (module attributes keep them).
PyObject* invalid_input_error = nullptr;
PyObject* invalid_argument_error = nullptr;
PyObject* io_error = nullptr;
PyObject* numerical_failure_error = nullptr;

PyObject* NewException(py::module_& m, const char* name, PyObject* base,
                       const char* doc) {
  const std::string qualified = std::string("liegraph.") + name;
  PyObject* type =
      PyErr_NewExceptionWithDoc(qualified.c_str(), doc, base, nullptr);
  if (type == nullptr) throw py::error_already_set();
  m.attr(name) = py::reinterpret_borrow<py::object>(type);
  return type;
}

// What SIGINT sets while InterruptScopes are alive: the innermost scope's
// flag. The outermost scope installs the handler and restores Python's.
std::atomic<bool> sigint_seen{false};
std::atomic<CancelFlag*> sigint_target{nullptr};
bool sigint_installed = false;  // these two under the GIL
int scope_depth = 0;
struct sigaction python_sigint {};

extern "C" void OnSigint(int) {
  if (sigint_seen.exchange(true)) {
    // A second Ctrl-C while the first is not yet honoured (a long phase
    // without checks): die by SIGINT at once, as the tools do.
    signal(SIGINT, SIG_DFL);
    raise(SIGINT);
    return;
  }
  CancelFlag* target = sigint_target.load();
  if (target != nullptr) target->store(true);
}

// Whether SIGINT is Python's to raise KeyboardInterrupt from (its default
// handler, on the main thread): only then does Ctrl-C become a cancel flag.
bool PythonHandlesSigint() {
  const py::module_ threading = py::module_::import("threading");
  if (!threading.attr("current_thread")().is(threading.attr("main_thread")()))
    return false;
  const py::module_ signal_module = py::module_::import("signal");
  return signal_module.attr("getsignal")(signal_module.attr("SIGINT"))
      .is(signal_module.attr("default_int_handler"));
}

}  // namespace

InterruptScope::InterruptScope(CancelFlag* cancel) {
  if (scope_depth == 0) {
    sigint_installed = false;
    if (PythonHandlesSigint()) {
      sigint_seen.store(false);
      sigint_target.store(nullptr);
      struct sigaction action {};
      action.sa_handler = OnSigint;
      action.sa_flags = SA_RESTART;
      sigemptyset(&action.sa_mask);
      sigint_installed = sigaction(SIGINT, &action, &python_sigint) == 0;
    }
  }
  ++scope_depth;
  previous_target_ = sigint_target.exchange(cancel);
  previous_seen_ = sigint_seen.exchange(false);
}

InterruptScope::~InterruptScope() {
  const bool seen = sigint_seen.load();
  sigint_target.store(previous_target_);
  sigint_seen.store(previous_seen_ || seen);
  if (seen && previous_target_ != nullptr) previous_target_->store(true);
  if (--scope_depth == 0 && sigint_installed) {
    sigaction(SIGINT, &python_sigint, nullptr);
    sigint_installed = false;
  }
}

bool InterruptScope::interrupted() const {
  return sigint_installed && sigint_seen.load();
}

std::string PathOf(const py::object& path, const char* function,
                   const char* argument) {
  try {
    const py::object text = py::module_::import("os").attr("fsdecode")(path);
    return text.cast<std::string>();
  } catch (const py::error_already_set&) {
    throw py::type_error(
        std::string(function) + ": " + argument +
        " must be a path (str or os.PathLike), not " +
        std::string(py::str(py::type::of(path).attr("__name__"))));
  }
}

namespace {
bool IsBoolean(py::handle value) {
  if (PyBool_Check(value.ptr())) return true;
  return py::isinstance(value, py::module_::import("numpy").attr("bool_"));
}
std::string TypeName(py::handle value) {
  return py::str(py::type::of(value).attr("__name__"));
}
}  // namespace

int64_t ReadInteger(py::handle value, const std::string& what, int64_t low,
                    int64_t high) {
  PyObject* index = IsBoolean(value) ? nullptr : PyNumber_Index(value.ptr());
  if (index == nullptr) {
    PyErr_Clear();
    throw py::type_error(what + " must be an int (got " + TypeName(value) +
                         ")");
  }
  int overflow = 0;
  const long long number = PyLong_AsLongLongAndOverflow(index, &overflow);
  const std::string text = py::str(index);
  Py_DECREF(index);
  if (overflow != 0 || number < low || number > high)
    ThrowIfError(InvalidArgumentError(
        what + " must be in [" + std::to_string(low) + ", " +
        std::to_string(high) + "] (got " + text + ")"));
  return number;
}

double ReadReal(py::handle value, const std::string& what) {
  if (IsBoolean(value) || PyUnicode_Check(value.ptr()) ||
      PyBytes_Check(value.ptr()) || !PyNumber_Check(value.ptr()))
    throw py::type_error(what + " must be a number (got " + TypeName(value) +
                         ")");
  const double number = PyFloat_AsDouble(value.ptr());
  if (number == -1.0 && PyErr_Occurred()) {
    PyErr_Clear();
    throw py::type_error(what + " must be a real number (got " +
                         TypeName(value) + ")");
  }
  return number;
}

bool ReadBool(py::handle value, const std::string& what) {
  if (!IsBoolean(value))
    throw py::type_error(what + " must be a bool (got " + TypeName(value) +
                         ")");
  return py::bool_(py::reinterpret_borrow<py::object>(value));
}

void BindExceptions(py::module_& m) {
  invalid_input_error = NewException(
      m, "InvalidInputError", PyExc_ValueError,
      "Data liegraph cannot use: a file that cannot be read or parsed "
      "('file:line: reason'), a graph that breaks a rule of the model or that "
      "the solver cannot solve.");
  invalid_argument_error =
      NewException(m, "InvalidArgumentError", PyExc_ValueError,
                   "An option outside its range, or an unknown option value.");
  io_error = NewException(m, "IoError", PyExc_OSError,
                          "An output could not be written.");
  numerical_failure_error =
      NewException(m, "NumericalFailureError", PyExc_ArithmeticError,
                   "A computation failed on valid input.");
}

void ThrowIfError(const Status& status) {
  if (status.ok()) return;
  PyObject* type = invalid_input_error;
  switch (status.code()) {
    case StatusCode::kInvalidArgument:
      type = invalid_argument_error;
      break;
    case StatusCode::kIoError:
      type = io_error;
      break;
    case StatusCode::kNumericalFailure:
      type = numerical_failure_error;
      break;
    case StatusCode::kCancelled:
      type = PyExc_KeyboardInterrupt;
      break;
    default:
      break;
  }
  std::string message = status.message();
  const std::string& option = status.suggested_option();
  if (!option.empty()) {
    // The library's "name=true" becomes Python's name=True.
    std::string keyword = option;
    const size_t equals = keyword.find('=');
    if (equals != std::string::npos) {
      const std::string value = keyword.substr(equals + 1);
      if (value == "true" || value == "false")
        keyword = keyword.substr(0, equals + 1) +
                  (value == "true" ? "True" : "False");
      else
        keyword = keyword.substr(0, equals + 1) + "'" + value + "'";
    }
    message += "; pass " + keyword;
  }
  PyErr_SetString(type, message.c_str());
  throw py::error_already_set();
}

py::array_t<double> ReadDoubles(py::handle object, const char* function,
                                const char* argument) {
  py::array array = py::array::ensure(object);
  if (!array) {
    PyErr_Clear();
    throw py::type_error(
        std::string(function) + ": " + argument +
        " must be an array of numbers (got " +
        std::string(py::str(py::type::of(object).attr("__name__"))) + ")");
  }
  const char kind = array.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u' && kind != 'b')
    throw py::type_error(std::string(function) + ": " + argument +
                         " must be an array of numbers (got dtype " +
                         std::string(py::str(array.dtype())) + ")");
  return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(
      array);
}

std::string ShapeText(const std::vector<py::ssize_t>& shape, bool batched) {
  std::ostringstream text;
  text << "(";
  if (batched) text << "N" << (shape.empty() ? ",)" : ", ");
  for (size_t k = 0; k < shape.size(); ++k) text << (k ? ", " : "") << shape[k];
  if (!batched && shape.size() == 1) text << ",";
  if (!(batched && shape.empty())) text << ")";
  return text.str();
}

py::ssize_t CheckItemShape(const py::array& array,
                           const std::vector<py::ssize_t>& item,
                           const char* function, const char* argument,
                           bool* single) {
  const py::ssize_t ndim = array.ndim();
  const py::ssize_t item_ndim = static_cast<py::ssize_t>(item.size());
  bool matches = ndim == item_ndim || ndim == item_ndim + 1;
  const py::ssize_t offset = ndim - item_ndim;
  for (py::ssize_t k = 0; matches && k < item_ndim; ++k)
    matches = array.shape(offset + k) == item[k];
  if (!matches) {
    std::vector<py::ssize_t> got(array.shape(), array.shape() + ndim);
    throw py::value_error(std::string(function) + ": " + argument +
                          " must have shape " + ShapeText(item, false) +
                          " or " + ShapeText(item, true) + " (got " +
                          ShapeText(got, false) + ")");
  }
  *single = offset == 0;
  return *single ? 1 : array.shape(0);
}

}  // namespace python
}  // namespace liegraph

PYBIND11_MODULE(_liegraph, m) {
  namespace lp = liegraph::python;
  m.doc() =
      "liegraph's C++ core (use the package liegraph, which re-exports it).";
  lp::BindExceptions(m);
  lp::BindLie(m);
  lp::BindGraphs(m);
  lp::BindSolve(m);
}
