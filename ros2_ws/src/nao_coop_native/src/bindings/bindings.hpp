// The parts of the Python module nao_coop_native, one translation unit each (module.cpp calls
// them in this order: the enums first, since the results' fields read as their members).
#pragma once

#include <pybind11/pybind11.h>

namespace nao_coop {

void bind_enums(pybind11::module_ & m);         // bind_enums.cpp
void bind_closure(pybind11::module_ & m);       // bind_closure.cpp: Closure and its results
void bind_chain(pybind11::module_ & m);         // bind_chain.cpp: Chain and its results
void bind_distribution(pybind11::module_ & m);  // bind_distribution.cpp: distribute
void bind_pair(pybind11::module_ & m);          // bind_pair.cpp: PairPath and its outcome

}  // namespace nao_coop
