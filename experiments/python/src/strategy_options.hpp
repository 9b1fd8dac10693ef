// Strategy options between Python and the registry (strategy_options.cpp).
#pragma once

#include <pybind11/pybind11.h>

#include <vector>

#include "lcform/core/params.hpp"

namespace lcform::python {

namespace py = pybind11;

/// A declared option's value as Python sees it (an integer as int, a point as a tuple).
py::object value_to_python(const ParamInfo& info, const ParamValue& value);
/// The declarations of lcform.Option.declaration(), as the registry keeps them.
std::vector<ParamInfo> param_infos(const py::list& options);
/// Validated values (defaults filled in) as the dict a Python strategy's constructor receives.
py::dict options_dict(const std::vector<ParamInfo>& infos, const ParamValues& values);
/// Every registered strategy with its declared options (lcform.strategies()).
py::dict strategies_dict();

}  // namespace lcform::python
