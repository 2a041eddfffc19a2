"""The perturbation floor: a simulator against itself, the cube changed by a hair."""

import dataclasses

import numpy as np
import pytest

from cc_drake.fidelity.recording import load_recording
from cc_drake.studies.perturbation_floor import floor_figures, floor_study, format_floor


def _Shipped():
    return load_recording().select(sets=[1, 6], plans=[0, 1, 2, 3])


def test_a_recording_against_itself_has_no_joint_difference_and_ranks_alike():
    base = _Shipped()
    figures = floor_figures(base, base)
    assert all(value == 0.0 for s in figures["sets"] for value in s["joint_rms"].values())
    assert all(s["displacement_spearman"] == pytest.approx(1.0) for s in figures["sets"])


def test_recordings_of_other_plans_or_other_sets_are_refused():
    base = _Shipped()
    other_plans = dataclasses.replace(base, plans=np.clip(base.plans + 0.1, -1, 1))
    with pytest.raises(ValueError, match="different plans"):
        floor_figures(base, other_plans)
    with pytest.raises(ValueError, match="2 factor sets against 1"):
        floor_figures(base, base.select(sets=[0]))


@pytest.mark.slow
def test_our_scene_departs_from_itself_under_a_one_percent_heavier_cube():
    base = load_recording().select(sets=[1], plans=[0, 1, 2])
    heavier = dataclasses.replace(base, factor_sets=(base.factor_sets[0].replace(mass=0.101),))
    study = floor_study(base, heavier)
    assert study["perturbation"] == [{"mass": (0.1, 0.101)}]
    ours = study["ours_floor"]["sets"][0]["joint_rms"]
    against = study["ours_vs_original"]["sets"][0]["joint_rms"]
    # a 1 % heavier cube moves the fingers far less than the other simulator does
    assert 0.0 <= ours["lower"] < against["lower"]
    assert "our scene against the original" in format_floor(study)
    timeline = study["lower_joint_timeline"]["ours_vs_original"]
    assert set(timeline["frames"]) == {"10", "25", "50", "100", "150", "197"}
    assert timeline["still_plans"] + (timeline["moved_plans_median_rms"] is not None) >= 1


def test_the_timeline_reads_when_the_lower_joints_part():
    from cc_drake.studies.perturbation_floor import lower_joint_timeline

    base = _Shipped()
    later = base.q.copy()
    later[..., 100:, 2::3] += 0.3  # every lower joint 0.3 rad off from frame 100 on
    timeline = lower_joint_timeline(dataclasses.replace(base, q=later), base)
    assert timeline["frames"]["50"]["median"] == 0.0
    assert timeline["frames"]["150"]["median"] == pytest.approx(0.3)
    assert timeline["still_plans"] + (timeline["moved_plans_median_rms"] is not None) >= 1
