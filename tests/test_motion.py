"""The one motion-states type and the one gravity constant (layout_opt.model.motion, model.constants)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

import layout_opt.model.constants as constants
import layout_opt.model.indices as indices
import layout_opt.model.motion as motion
import layout_opt.sensitivity as sensitivity

ROOT = Path(__file__).resolve().parents[1]


def test_one_gravity_constant_standard_gravity():
    assert constants.G0 == 9.80665
    assert indices.G0 is constants.G0 and sensitivity.G0 is constants.G0
    st = motion.with_gravity(motion.constant_states([((0, 0, 0), (0, 0, 0))]))
    np.testing.assert_array_equal(st.specific_force, [[0.0, 0.0, 9.80665]])


def test_no_other_gravity_value_in_the_package():
    """9.81 (the rounded value this package used to add as gravity) appears nowhere in the sources."""
    hits = []
    for f in sorted((ROOT / "layout_opt").rglob("*.py")):
        for k, line in enumerate(f.read_text(encoding="utf-8").splitlines(), 1):
            if re.search(r"(?<![\d.])9\.81(?!\d)", line):
                hits.append(f"{f.relative_to(ROOT)}:{k}: {line.strip()}")
    assert not hits, "\n".join(hits)


def test_sensitivity_uses_the_core_motion_type():
    assert sensitivity.MotionStates is motion.MotionStates
    for name in ("constant_states", "sinusoidal_states", "with_gravity", "concatenate_states"):
        assert getattr(sensitivity, name) is getattr(motion, name)


def test_harmonic_states_reproduce_the_fdi_excitation():
    """harmonic_states is what redundancy.Motion samples (so that redundancy can use the core type)."""
    from layout_opt.redundancy import Motion

    for kw in ({}, {"w1": (0.0, 0.0, 0.0), "a1": (0.0, 0.0, 0.0)}, {"freq": 0.5, "rate": 50.0, "w0": (1, 2, 3)}):
        st = motion.harmonic_states(37, **kw)
        f, alpha, w = Motion(**kw).sample(37)
        np.testing.assert_array_equal(st.specific_force, f)
        np.testing.assert_array_equal(st.angular_acceleration, alpha)
        np.testing.assert_array_equal(st.angular_velocity, w)
        np.testing.assert_allclose(st.times, np.arange(37) / kw.get("rate", 200.0))
    # alpha is the derivative of w
    st = motion.harmonic_states(4001, rate=4000.0)
    np.testing.assert_allclose(np.gradient(st.angular_velocity, st.times, axis=0)[1:-1],
                               st.angular_acceleration[1:-1], atol=1e-4)
    with pytest.raises(ValueError, match="rate > 0"):
        motion.harmonic_states(3, rate=0.0)
    with pytest.raises(ValueError, match="w0 must be three finite numbers"):
        motion.harmonic_states(3, w0=(1.0, 2.0))


def test_concatenate_states():
    a = motion.constant_states([((1, 2, 3), (4, 5, 6), (7, 8, 9))])
    b = motion.sinusoidal_states(steps=3)
    c = motion.concatenate_states([a, b])
    assert c.n == 4 and c.label == "constant + sinusoid 1 Hz" and c.times is None
    np.testing.assert_array_equal(c.specific_force[1:], b.specific_force)
    np.testing.assert_array_equal(c.angular_velocity[0], [7, 8, 9])
    assert motion.concatenate_states([b]) is b
    with pytest.raises(ValueError, match="at least one"):
        motion.concatenate_states([])
