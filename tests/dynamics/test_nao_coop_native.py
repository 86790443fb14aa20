"""The compiled kernel's Python face (the module ``nao_coop_native``): its status enums are the
Python cores' (same names, one code each), and every result struct has named fields and
survives a pickle round trip (results travel through Dask)."""

from __future__ import annotations

import pickle

import nao_coop_native
import numpy as np
import pytest
from kinematics.robots import pair

from nao_coop_dynamics.control.pair_control_kernel import PairControlKernel
from nao_coop_dynamics.distribution.torque_distribution import BOUNDED, FREE, INFEASIBLE, SKIPPED
from nao_coop_dynamics.distribution.torque_distribution_kernel import STATUS_NAMES
from nao_coop_dynamics.kernel import DYNAMICS_STATUS, PATH_STATUS, Kernel
from nao_coop_dynamics.model.clidm import DynamicsStatus
from nao_coop_dynamics.model.objects import random_object
from nao_coop_dynamics.model.path_status import PathStatus
from nao_coop_dynamics.study.pair_path_kernel import PairPathKernel
from nao_coop_dynamics.study.pair_trajectory import pair_case
from nao_coop_kinematics.analysis.pair_census import pair_census
from nao_coop_kinematics.closure.closure import ClosureStatus
from nao_coop_kinematics.closure.closure_kernel import CLOSURE_STATUS, status_table
from nao_coop_kinematics.closure.sampling import random_grasp
from nao_coop_kinematics.model.arm_pair import peak_torques
from nao_coop_kinematics.model.model import with_grasp
from nao_coop_kinematics.planning.reference import quintic
from nao_coop_kinematics.schemes import parse_mask

# native member -> its code -> the Python core's status (the string written to CSV)
ENUMS = [
    (nao_coop_native.ClosureStatus.OK, 0, ClosureStatus.OK, "ok"),
    (nao_coop_native.ClosureStatus.SINGULAR, 1, ClosureStatus.SINGULAR, "singular"),
    (nao_coop_native.ClosureStatus.UNREACHABLE, 2, ClosureStatus.UNREACHABLE, "unreachable"),
    (nao_coop_native.DynamicsStatus.OK, 0, DynamicsStatus.OK, "ok"),
    (nao_coop_native.DynamicsStatus.NEAR_SINGULAR, 1, DynamicsStatus.NEAR_SINGULAR, "near_singular"),
    (nao_coop_native.DynamicsStatus.SINGULAR, 2, DynamicsStatus.SINGULAR, "singular"),
    (nao_coop_native.PathStatus.OK, 0, PathStatus.OK, "ok"),
    (nao_coop_native.PathStatus.CLOSURE_FAILURE, 1, PathStatus.CLOSURE_FAILURE, "closure_failure"),
    (nao_coop_native.PathStatus.BRANCH_JUMP, 2, PathStatus.BRANCH_JUMP, "branch_jump"),
    (nao_coop_native.DistributionStatus.FREE, 0, FREE, "ok"),
    (nao_coop_native.DistributionStatus.BOUNDED, 1, BOUNDED, "bounded"),
    (nao_coop_native.DistributionStatus.INFEASIBLE, 2, INFEASIBLE, "infeasible"),
    (nao_coop_native.DistributionStatus.SKIPPED, 3, SKIPPED, "skipped"),
]
TABLES = {
    nao_coop_native.ClosureStatus: CLOSURE_STATUS,
    nao_coop_native.DynamicsStatus: DYNAMICS_STATUS,
    nao_coop_native.PathStatus: PATH_STATUS,
    nao_coop_native.DistributionStatus: tuple(STATUS_NAMES),
}
PYTHON_ENUMS = {
    nao_coop_native.ClosureStatus: ClosureStatus,
    nao_coop_native.DynamicsStatus: DynamicsStatus,
    nao_coop_native.PathStatus: PathStatus,
}


@pytest.mark.parametrize("member, code, status, text", ENUMS, ids=lambda x: str(x))
def test_each_native_status_is_the_python_cores(member, code, status, text):
    assert int(member) == code and type(member)(code) is member
    assert TABLES[type(member)][code] == status == text


@pytest.mark.parametrize("native_enum", list(TABLES), ids=lambda e: e.__name__)
def test_the_table_covers_every_native_status(native_enum):
    assert len(TABLES[native_enum]) == len(native_enum) == sum(type(m) is native_enum for m, *_ in ENUMS)
    if native_enum in PYTHON_ENUMS:  # the same names both sides
        assert [m.name for m in native_enum] == [m.name for m in PYTHON_ENUMS[native_enum]]


def test_a_status_missing_on_the_python_side_is_caught():
    with pytest.raises(KeyError):
        status_table(nao_coop_native.ClosureStatus, {"OK": "ok", "SINGULAR": "singular"})


@pytest.fixture(scope="module")
def setting(config, model):
    rng = np.random.default_rng(7)
    q = random_grasp(config.lower_mdh, config.upper_mdh, rng)
    grasped = random_object(model, q, (0.05, 0.5), (0.03, 0.15), rng)
    kernel = Kernel(with_grasp(model, q, grasped))
    scheme = parse_mask("10100-10001")
    q_end = kernel.solve_positions(scheme, q[scheme.actuated] + 0.05, q).q
    return kernel, scheme, q, q_end, grasped, config


def pair_path_outcome():
    """A described pair's path with its samples (nao_coop_native.PairPath)."""
    p = pair("so101_pair")
    admissible = [v.actuated for v in pair_census(p).admissible]
    case = pair_case(p, admissible, p.description.study, np.random.default_rng(0))
    kernel = PairPathKernel(p, case, peak_torques(p))
    t = np.linspace(0.0, 1.0, 20)
    profile = np.column_stack([t, *quintic(t, 1.0)])
    return kernel.native.evaluate(case.q_start, case.q_end, list(case.end_scheme), profile, 0.2, 1e-6, 1e-9, True)


def pair_command_outcome():
    """A described pair's control cycle (nao_coop_native.PairControlCycle)."""
    p = pair("so101_pair")
    kernel = PairControlKernel(p, p.model, peak_torques(p))
    q, z = p.q_initial, np.zeros(p.n)
    actuated = list(pair_census(p).admissible[0].actuated)
    return kernel.native.command(q, z, q + 0.01, z, z, actuated, 100.0, 20.0, z, z)


def results(setting) -> dict[str, object]:
    """One native result of each kind, straight from nao_coop_native (the wrappers' inputs)."""
    kernel, scheme, q, q_end, grasped, config = setting
    chain, act, zeros = kernel.native, list(scheme.actuated), np.zeros(10)
    closure = chain.closure
    path_act = q[act] + np.linspace(0.0, 0.2, 5)[:, None] * np.ones(4)
    limits = (config.lower_mdh, config.upper_mdh, config.peak_torque, config.nominal_torque, config.speed_limit)
    body = grasped.as_pinocchio()
    inertia = (body.mass, np.asarray(body.lever, float), np.asarray(body.inertia, float))
    path = chain.evaluate_path(q, q_end, act, 1.0, 20, 0.0, 0.0, 1e-3, 0.2, *limits, True, True, True, inertia)
    states = np.repeat(q[None], 3, 0)
    n_act = np.tile(np.vstack([np.eye(4), np.ones((1, 4))]).ravel(), (3, 1))
    return {
        "solution": closure.solve_positions(act, q[act], q, 1e-12, 50),
        "state": closure.closure_state(act, q[act], np.ones(4), q, 1e-12, 50),
        "rates": closure.rates(q, act, np.ones(4), np.zeros(4)),
        "path_closure": closure.solve_path(act, path_act, None, None, q, 0.01, 1e-12, 50),
        "path_closure_rates": closure.solve_path(act, path_act, np.ones((5, 4)), np.zeros((5, 4)), q, 0.01, 1e-12, 50),
        "inertia": chain.inertia(1),
        "clidm": chain.clidm(q, zeros, zeros, act, 0.0, 0.0, 1e-3),
        "clidm_path": chain.clidm_path(states, 0 * states, 0 * states, act, 0.0, 0.0, 1e-3),
        "kkt": chain.kkt(q, zeros, zeros, [False] * 10, 0.0, 0.0),
        "project": chain.project(q + 1e-3, zeros, 1e-13, 10),
        "step": chain.step(q, zeros, zeros, 0.001, [False] * 10, 0.0, 0.0, 2),
        "control": chain.control_cycle(
            q, zeros, q + 0.01, zeros, zeros, act, 100.0, 20.0, config.peak_torque, 1e-3, zeros
        ),
        "path": path,
        "path_failed": chain.evaluate_path(q, q_end, act, 1.0, 20, 0.0, 0.0, 1e-3, 1e-9, *limits, True, True, True),
        "redundant": chain.redundant_path_arrays(states, 0 * states, 0 * states, act, False, None),
        "pair_path": pair_path_outcome(),
        "pair_command": pair_command_outcome(),
        "distribution": nao_coop_native.distribute(
            n_act, np.ones((3, 4)), np.ones(5), None, None, None, None, None, False, 3, True, np.ones(6),
            1e-10, 1e-14, 300, 1e-7, 1e-6,
        ),
    }  # fmt: skip


def assert_same(a, b, where: str):
    if hasattr(type(a), "_fields"):
        assert type(a) is type(b), where
        for name in type(a)._fields:
            assert_same(getattr(a, name), getattr(b, name), f"{where}.{name}")
    elif isinstance(a, np.ndarray):
        assert a.dtype == b.dtype and a.shape == b.shape, where
        np.testing.assert_array_equal(a, b, err_msg=where)
    else:
        assert type(a) is type(b) and (a == b or a != a and b != b), where


def test_every_result_pickles_and_reads_by_name(setting):
    found = results(setting)
    kinds = {type(r).__name__ for r in found.values()}
    bound = {n for n in dir(nao_coop_native) if hasattr(getattr(nao_coop_native, n), "_fields")}
    assert kinds == bound, bound ^ kinds  # every bound result is tried
    for name, result in found.items():
        copy = pickle.loads(pickle.dumps(result))
        assert_same(result, copy, name)
        assert repr(copy) == repr(result) and all(f"{f}=" in repr(result) for f in type(result)._fields)


def test_optional_fields_read_none_when_absent(setting):
    found = results(setting)
    assert found["path_closure"].qd is None and found["path_closure_rates"].qd.shape == (5, 10)
    assert found["path"].q.shape == (20, 10) and found["path"].redundant.left_map.shape == (20, 60)
    failed = found["path_failed"]
    assert failed.status == nao_coop_native.PathStatus.BRANCH_JUMP and failed.q is None
    assert failed.redundant.basis.size == 0 and failed.redundant.offset is None
    assert found["redundant"].offset is None and found["redundant"].left_map is None


def test_a_state_of_another_layout_is_refused(setting):
    solution = results(setting)["solution"]
    state = solution.__getstate__()
    with pytest.raises(ValueError, match="another layout"):
        type(solution).__new__(type(solution)).__setstate__(state[:-1])
    with pytest.raises(ValueError, match="wrong shape"):
        type(solution).__new__(type(solution)).__setstate__((np.zeros(3),) + state[1:])
