// nao_coop_native.PairPath and its outcome (pair_path.hpp): the study's path of any described
// pair at run-time sizes, called through nao_coop_dynamics.study.pair_path_kernel; and
// nao_coop_native.PairControlCycle (pair_control.hpp), the controller's cycle, called through
// nao_coop_dynamics.control.pair_control_kernel. Never directly.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "../core/pair_control.hpp"
#include "../core/pair_path.hpp"
#include "../core/scheme_minors.hpp"
#include "bindings.hpp"
#include "fields.hpp"
#include "numpy_io.hpp"

namespace py = pybind11;

namespace nao_coop {

namespace {

using namespace numpy_io;

Eigen::VectorXd vector(const Array & a, const char * name) {
  if (a.ndim() != 1) throw std::invalid_argument(std::string(name) + ": expected a vector");
  return Eigen::Map<const Eigen::VectorXd>(a.data(), a.shape(0));
}

}  // namespace

void bind_pair(py::module_ & m) {
  m.def(
      "scheme_torques",
      [](const Array & basis, const Array & g, const std::vector<std::vector<int>> & rows,
         const std::vector<std::vector<int>> & sub, const std::vector<std::vector<double>> & sign,
         const std::vector<int> & det_index, const std::vector<int> & numerators, const std::vector<double> & signs) {
        if (basis.ndim() != 3 || g.ndim() != 2 || g.shape(0) != basis.shape(0) || g.shape(1) != basis.shape(2)) {
          throw std::invalid_argument("basis (samples, n, m) and g (samples, m) expected");
        }
        const int samples = static_cast<int>(basis.shape(0)), n = static_cast<int>(basis.shape(1));
        const int mm = static_cast<int>(basis.shape(2)), count = static_cast<int>(det_index.size());
        if (rows.size() != sub.size() || rows.size() != sign.size()) throw std::invalid_argument("levels: rows, sub, sign");
        std::vector<MinorLevel> levels(rows.size());
        for (std::size_t i = 0; i < rows.size(); ++i) {
          levels[i].k = static_cast<int>(sign[i].size());
          levels[i].rows = rows[i];
          levels[i].sub = sub[i];
          levels[i].sign = sign[i];
          if (levels[i].rows.size() != levels[i].sub.size() || levels[i].rows.size() % levels[i].k != 0) {
            throw std::invalid_argument("levels: a level's tables do not match its k");
          }
        }
        py::array_t<double> tau({count, mm, samples}), det({count, samples});
        const double * b = basis.data();
        const double * gd = g.data();
        double * t = tau.mutable_data();
        double * d = det.mutable_data();
        {
          py::gil_scoped_release release;
          scheme_torques(b, gd, samples, n, mm, levels, det_index, numerators, signs, t, d);
        }
        return py::make_tuple(tau, det);
      },
      py::arg("basis"), py::arg("g"), py::arg("rows"), py::arg("sub"), py::arg("sign"), py::arg("det_index"),
      py::arg("numerators"), py::arg("signs"),
      "Every scheme's torques (S, m, samples) and det N_A (S, samples) by the expansion of minors.");
  using fields::Struct;
  Struct<PairPathOutcome>(m, "PairPathOutcome", "One path of a described pair (PairPath.evaluate).")
      .field("status", &PairPathOutcome::status, "a PathStatus")
      .field("failed_sample", &PairPathOutcome::failed_sample, "where the path failed, else -1")
      .field("out_of_range", &PairPathOutcome::out_of_range, "a joint left its range")
      .field("eta", &PairPathOutcome::eta, "the power loss (eq. 48), NaN unless ok")
      .field("peak_ratio", &PairPathOutcome::peak_ratio, "largest |tau_j| / peak_j, NaN unless ok")
      .optional("q", &PairPathOutcome::q, "(samples, N) with keep_samples, else None")
      .optional("qd", &PairPathOutcome::qd, "(samples, N) with keep_samples, else None")
      .optional("qdd", &PairPathOutcome::qdd, "(samples, N) with keep_samples, else None")
      .optional("tau", &PairPathOutcome::tau, "(samples, N) with keep_samples, else None")
      .done();
  py::class_<PairPath>(m, "PairPath", "The compiled path of a described pair: closure, rates and CLIDM.")
      .def(py::init([](const std::string & text, const std::vector<int> & q_index, const std::vector<int> & v_index,
                       int second, int grasp, const Array & neutral, double length_scale, const Array & lower,
                       const Array & upper, const Array & peak, const Array & weights) {
             return std::make_unique<PairPath>(text, q_index, v_index, second, grasp, vector(neutral, "neutral"),
                                               length_scale, vector(lower, "lower"), vector(upper, "upper"),
                                               vector(peak, "peak"), vector(weights, "weights"));
           }),
           py::arg("model_text"), py::arg("q_index"), py::arg("v_index"), py::arg("second_tip_frame"),
           py::arg("grasp_frame"), py::arg("neutral"), py::arg("length_scale"), py::arg("lower"), py::arg("upper"),
           py::arg("peak"), py::arg("weights"))
      .def_property_readonly("joints", &PairPath::joints)
      .def(
          "evaluate",
          [](PairPath & p, const Array & q_start, const Array & q_end, const std::vector<int> & actuated,
             const Array & profile, double branch_jump, double end_tolerance, double range_tolerance,
             bool keep_samples) {
            PairPathSettings s;
            s.branch_jump = branch_jump;
            s.end_tolerance = end_tolerance;
            s.range_tolerance = range_tolerance;
            s.keep_samples = keep_samples;
            const Eigen::VectorXd start = vector(q_start, "q_start"), end = vector(q_end, "q_end");
            const RowMatrix rows = in_rows(profile, 4, "profile", 2);
            py::gil_scoped_release release;
            return p.evaluate(start, end, actuated, rows, s);
          },
          py::arg("q_start"), py::arg("q_end"), py::arg("actuated"), py::arg("profile"), py::arg("branch_jump"),
          py::arg("end_tolerance"), py::arg("range_tolerance"), py::arg("keep_samples") = false)
      .def(
          "inverse_path",
          [](PairPath & p, const Array & q, const Array & qd, const Array & qdd, const std::vector<int> & actuated) {
            const int n = p.joints();
            const RowMatrix rq = in_rows(q, n, "q", 1), rqd = in_rows(qd, n, "qd", 1), rqdd = in_rows(qdd, n, "qdd", 1);
            RowMatrix tau;
            {
              py::gil_scoped_release release;
              tau = p.inverse_path(rq, rqd, rqdd, actuated, PairPathSettings{});
            }
            return out(tau);
          },
          py::arg("q"), py::arg("qd"), py::arg("qdd"), py::arg("actuated"),
          "The CLIDM alone at closed states (samples, N): tau (samples, N), NaN rows where N_A is singular.");
  Struct<PairCommandOutcome>(m, "PairCommandOutcome", "One cycle of a described pair's controller.")
      .field("tau", &PairCommandOutcome::tau, "every joint's torque [N m], clamped, zero off the scheme")
      .field("saturated", &PairCommandOutcome::saturated, "a clamp acted")
      .field("clamped", &PairCommandOutcome::clamped, "which joints the clamp cut (booleans)")
      .field("tracking_error", &PairCommandOutcome::tracking_error, "|q_ref - q| over the actuated joints [rad]")
      .field("status", &PairCommandOutcome::status, "a DynamicsStatus (SINGULAR: no torque)")
      .field("special", &PairCommandOutcome::special, "J_c's rank is not N - m here (no torque)")
      .field("sigma", &PairCommandOutcome::sigma, "N_A's smallest singular value, 0 where singular")
      .done();
  py::class_<PairControlCycle>(m, "PairControlCycle", "The compiled control cycle of a described pair.")
      .def(py::init([](const std::string & text, const std::vector<int> & q_index, const std::vector<int> & v_index,
                       int second, int grasp, const Array & neutral, double length_scale, const Array & peak,
                       double admissible_sigma, double near_singular_sigma) {
             return std::make_unique<PairControlCycle>(text, q_index, v_index, second, grasp, vector(neutral, "neutral"),
                                                       length_scale, vector(peak, "peak"), admissible_sigma,
                                                       near_singular_sigma);
           }),
           py::arg("model_text"), py::arg("q_index"), py::arg("v_index"), py::arg("second_tip_frame"),
           py::arg("grasp_frame"), py::arg("neutral"), py::arg("length_scale"), py::arg("peak"),
           py::arg("admissible_sigma"), py::arg("near_singular_sigma"))
      .def_property_readonly("joints", &PairControlCycle::joints)
      .def(
          "command",
          [](PairControlCycle & c, const Array & q, const Array & qd, const Array & q_ref, const Array & qd_ref,
             const Array & qdd_ref, const std::vector<int> & actuated, double kp, double kd, const Array & accel_extra,
             const Array & gamma_extra) {
            return c.command(vector(q, "q"), vector(qd, "qd"), vector(q_ref, "q_ref"), vector(qd_ref, "qd_ref"),
                             vector(qdd_ref, "qdd_ref"), actuated, kp, kd, vector(accel_extra, "accel_extra"),
                             vector(gamma_extra, "gamma_extra"));
          },
          py::arg("q"), py::arg("qd"), py::arg("q_ref"), py::arg("qd_ref"), py::arg("qdd_ref"), py::arg("actuated"),
          py::arg("kp"), py::arg("kd"), py::arg("accel_extra"), py::arg("gamma_extra"),
          "One cycle: the torques at the measured state for the reference (pair_control.hpp).");
}

}  // namespace nao_coop
