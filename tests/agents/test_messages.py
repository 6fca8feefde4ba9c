"""The radio encoding of a StateReport with and without the frontier UGV's known layer."""

import numpy as np

from sos_mj.agents.messages import StateReport, decode, encode


def report(known=None) -> StateReport:
    rng = np.random.default_rng(3)
    return StateReport(
        "ugv",
        12.5,
        rng.normal(size=11),
        rng.normal(size=10),
        np.array([0.4, -0.2]),
        rng.normal(size=(3, 2)),
        rng.random((37, 53)) < 0.1,
        known,
    )


def test_the_known_layer_survives_the_round_trip():
    known = np.random.default_rng(4).random((37, 53)) < 0.6
    sent = report(known)
    got = decode(encode(sent))
    np.testing.assert_array_equal(got.obstacles, sent.obstacles)
    np.testing.assert_array_equal(got.known, known)
    np.testing.assert_array_equal(got.waypoints, sent.waypoints)


def test_a_report_without_the_layer_decodes_without_it_and_adds_no_bytes():
    plain = encode(report())
    assert decode(plain).known is None
    with_layer = encode(report(np.ones((37, 53), bool)))
    assert with_layer.startswith(plain) and len(with_layer) > len(plain)
