// nao_coop_native: the compiled kernel of the closed two-arm chain, one module for both Python
// packages. Called through their typed wrappers (nao_coop_kinematics.closure.closure_kernel,
// nao_coop_dynamics.kernel, nao_coop_dynamics.distribution.torque_distribution_kernel), never
// directly.
#include "bindings.hpp"

PYBIND11_MODULE(nao_coop_native, m) {
  m.doc() = "Compiled kernel of the closed two-arm chain: closure, dynamics, study paths, control cycle, "
            "integrator, torque distribution and the path of any described pair (see nao_coop_dynamics.kernel).";
  nao_coop::bind_enums(m);
  nao_coop::bind_closure(m);
  nao_coop::bind_chain(m);
  nao_coop::bind_distribution(m);
  nao_coop::bind_pair(m);
}
