"""cdpr.workspace: at the identity orientation each model's dX is model_compare's (papers/000 Section VI's
comparison, the C++ tool), and feasibility follows the tension bounds."""
import json

import numpy as np
import pytest

import cdpr
import cdpr.workspace
from conftest import run_cli


@pytest.mark.parametrize("pose", [(1.0, 0.5, 1.5), (-2.0, 1.0, 2.5)])
def test_dx_of_each_model_equals_model_compare_at_identity_orientation(cogiro, pose):
    row = cdpr.workspace.evaluate_pose(cogiro, pose, (0.0, 0.0, 0.0), 500.0)
    assert row["feasible_catenary"] and row["status"] == "ok"
    out = run_cli("model_compare", ["--mass", "500", "--pose", ",".join(str(v) for v in pose), "--json"])
    expected = {j["model"]: j["poses"][0]["dX_m"] * 1e3 for j in map(json.loads, out.strip().splitlines())}
    assert set(expected) == set(cdpr.workspace.MODELS)
    for model, dx_mm in expected.items():
        # Both stop the plant's Newton at the same force tolerance from nearby starts: the reached poses agree
        # to far below 1e-4 mm (r3's dX itself is about 1e-3 mm).
        assert row[f"dX_{model}_mm"] == pytest.approx(dx_mm, abs=1e-4), model


def test_a_pose_outside_the_tension_bounds_is_infeasible_with_its_status(cogiro):
    # Far beyond the exit points' box, no distribution keeps every cable within [tension_min, tension_max].
    exits = np.asarray(cogiro.exit_points)
    corner = exits.max(axis=0) * np.array([0.98, 0.98, 0.9])
    row = cdpr.workspace.evaluate_pose(cogiro, corner, (0.0, 0.0, 0.0), 500.0)
    assert not row["feasible_catenary"] and row["catenary_status"] != "ok"
    assert np.isnan(row["dX_r3_mm"])
