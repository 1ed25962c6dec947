"""study.paper.calibration.route_parameters: the (alpha, rho) of a named route, or a named error."""
import json

import pytest

from study.paper.calibration import route_parameters


def test_route_parameters_reads_the_route_and_names_a_missing_one(tmp_path):
    path = tmp_path / "calibration.json"
    path.write_text(json.dumps({"estimator": "line_modes",
                                "admissible": {"alpha": 0.41, "density": 18600.0},
                                "one_parameter": {"alpha": 0.11, "density": 2400.0}}))
    assert route_parameters(path, "one_parameter", "dispersion.calibration") == (0.11, 2400.0)
    with pytest.raises(ValueError) as err:
        route_parameters(path, "two_paramter", "dispersion.calibration")
    msg = str(err.value)
    assert "dispersion.calibration" in msg and "two_paramter" in msg
    assert "admissible" in msg and "one_parameter" in msg and "estimator" not in msg.split("allowed:")[1]
