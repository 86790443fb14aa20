"""sim/pair_tracking.py with the MuJoCo plant of a described pair (sim/mujoco/pair_plant.py) and
its computed torque (control/pair_computed_torque.py): a study path is tracked within 5 mrad
rms at 100 Hz on every kind of shipped arm, and Baxter's URDF damping needs the law's friction
feed-forward to get there."""

from __future__ import annotations

import functools

import numpy as np
import pytest
from kinematics.robots import pair

from nao_coop_dynamics.control.pair_computed_torque import PairComputedTorque, joint_friction
from nao_coop_dynamics.model.pair_dynamics import PairDynamics
from nao_coop_dynamics.sim.mujoco.mujoco_io import load_mujoco_settings
from nao_coop_dynamics.sim.mujoco.pair_plant import PairMujocoPlant
from nao_coop_dynamics.sim.pair_tracking import track
from nao_coop_dynamics.study.pair_study import motion_within_peaks
from nao_coop_kinematics.analysis.pair_census import pair_census
from nao_coop_kinematics.closure.pair_closure import PairClosure, closed_initial
from nao_coop_kinematics.model.arm_pair import peak_torques

KP = 400.0  # the suite's gains (config/suite.yaml)
KD = 40.0


@functools.cache
def reference(name: str):
    p = closed_initial(pair(name))
    motion = motion_within_peaks(p, [v.actuated for v in pair_census(p).admissible], 100.0)
    assert motion is not None, f"{name}: no study path within the peak torques"
    return p, motion


def run(name: str, losses: bool, feed_forward: bool, ki: float = 0.0):
    p, motion = reference(name)
    model, path, scheme = motion.case.model, motion.path, motion.case.end_scheme
    plant = PairMujocoPlant(p, model, scheme, load_mujoco_settings(), losses)
    friction = joint_friction(p) if feed_forward else None
    law = PairComputedTorque(
        PairDynamics(p, model), PairClosure(p, model), KP, KD, peak_torques(p), len(scheme), friction, ki
    )
    return track(plant, law, scheme, path.t, path.q, path.qd, path.qdd)


@pytest.mark.parametrize("name", ["so101_pair", "ur5_pair", "baxter", "g1"])
def test_a_study_path_is_tracked_within_5_mrad(name):
    p, motion = reference(name)
    assert np.max(np.abs(motion.path.tau) / peak_torques(p)) <= 1.0  # motion_within_peaks' promise
    result = run(name, losses=False, feed_forward=False)
    assert result.rms <= 5e-3 and result.residual < 1e-3, result
    assert result.periods == round(100 * reference(name)[0].description.study.t_final)


def test_baxters_damping_needs_the_feed_forward():
    without = run("baxter", losses=True, feed_forward=False)
    with_it = run("baxter", losses=True, feed_forward=True)
    assert with_it.rms <= 5e-3 < without.rms, (with_it, without)


def test_the_integral_takes_out_what_dry_friction_leaves():
    fed = run("talos", losses=True, feed_forward=True)  # 1 N m of dry friction on every joint
    integral = run("talos", losses=True, feed_forward=True, ki=2000.0)
    assert integral.rms < 0.7 * fed.rms, (integral, fed)


def test_a_reference_of_one_sample_is_refused():
    with pytest.raises(ValueError, match="tracking needs two at least"):
        track(None, None, (0, 1, 2, 3), np.zeros(1), np.zeros((1, 10)), np.zeros((1, 10)), np.zeros((1, 10)))
