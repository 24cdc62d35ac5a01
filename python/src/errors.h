// What both native modules of the Python package do with covey's errors: an InputError (bad
// input, with covey's message naming the field and value) becomes a ValueError.
#pragma once

#include <exception>

#include <pybind11/pybind11.h>

#include "covey/core/error.h"

namespace covey::python {

inline void translate_input_errors() {
  pybind11::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
}

}  // namespace covey::python
