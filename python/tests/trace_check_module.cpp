// mrpp_trace_check: the independent trace validator of the C++ tests
// (tests/support/trace_validator.hpp) for the Python tests, so every trace they make is checked
// by the same rules. Test-only; not part of the mrpp package.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "support/trace_validator.hpp"

namespace py = pybind11;

PYBIND11_MODULE(mrpp_trace_check, m) {
  m.doc() = "validate(text) -> list of violations of the mrpp-trace/1 contract (empty: valid).";
  m.def(
      "validate",
      [](const std::string& text) {
        const auto report = mrpp::trace_check::validate_trace(text);
        py::dict out;
        out["violations"] = report.violations;
        out["throughput"] = report.metrics.throughput;
        out["plan_calls"] = report.metrics.plan_calls;
        out["departs"] = report.metrics.departs;
        out["completes"] = report.metrics.completes;
        return out;
      },
      py::arg("text"),
      "The validator's verdict on a whole trace: {'violations': [...], 'throughput', "
      "'plan_calls', 'departs', 'completes'} as it recomputed them.");
}
