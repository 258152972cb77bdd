"""The model and pipeline without Qt."""

import numpy as np
import pytest

from subdivstudio.app.model import Session
from subdivstudio.app.pipeline import Pipeline
from subdivstudio.app.session_io import DEFAULT_SESSION, read_session


@pytest.fixture
def session():
    s = Session()
    s.load_dict(read_session(DEFAULT_SESSION))
    return s


def test_default_session_loads(session):
    assert session.scheme_name == "kappa" and session.levels == 6 and len(session.points) == 8


def test_edits_emit_and_undo_restores_exactly(session):
    seen = []
    session.changed.connect(seen.append)
    P0 = session.points
    session.begin_drag()
    for t in np.linspace(0, 1, 10):
        session.move_point(2, P0[2] + [t, -t])
    session.end_drag()
    assert not np.array_equal(session.points, P0) and "points" in seen
    session.undo()  # one drag = one undo step
    assert np.array_equal(session.points, P0)
    session.redo()
    assert np.allclose(session.points[2], P0[2] + [1, -1])
    session.insert_point(0, [0.5, 0.5])
    assert len(session.points) == 9 and np.allclose(session.points[1], [0.5, 0.5])
    session.delete_point(1)
    assert np.array_equal(session.points[2], P0[2] + [1, -1])
    session.set_scheme("C", {"k": 3})
    session.set_levels(4)
    session.undo()
    session.undo()
    assert session.scheme_name == "kappa" and session.levels == 6


def test_bad_settings_change_nothing(session):
    before = session.to_dict()
    with pytest.raises(ValueError):
        session.set_scheme("C", {"k": -1})
    with pytest.raises(ValueError):
        session.set_scheme("nope")
    with pytest.raises(ValueError):
        session.set_levels(99)
    assert session.to_dict() == before


def test_roundtrip_dict(session):
    session.set_view(show_comb=True, comb_scale=0.5)
    d = session.to_dict()
    other = Session()
    other.load_dict(d)
    assert other.to_dict() == d


def test_pipeline_caches_scheme_analyses(session):
    session.set_scheme("C", {"k": 2})
    pipe = Pipeline()
    r1 = pipe.compute(session)
    assert len(r1.curve.Q) == 8 * 2**6
    session.move_point(0, [0.1, 0.2])
    r2 = pipe.compute(session)
    assert r2.scheme is r1.scheme  # basis/shrinkage not recomputed on a point move
    assert not np.array_equal(r1.curve.Q, r2.curve.Q)
    session.set_view(overlay_k=True)
    r3 = pipe.compute(session)
    assert r3.curve is r2.curve and sorted(r3.overlays) == [0, 2, 4, 8]


def test_pipeline_keeps_last_good_curve_on_error(session):
    pipe = Pipeline()
    good = pipe.compute(session)
    P = session.points
    P[3] = P[2]  # coincident points: kappa rejects them
    session.set_points(P)
    bad = pipe.compute(session)
    assert "coincide" in bad.error and bad.curve is good.curve


def test_smoothing_sweep_runs_on_first_use_once_with_figure_10_values(session, monkeypatch):
    """``compute`` does not run the c/sqrt(a) sweep itself (it would run on the GUI thread at the end of
    every drag): the first reader of ``ratios`` does, once, with the values of a direct computation."""
    import threading

    from subdivstudio import schemes
    from subdivstudio.analysis import curves
    from subdivstudio.app import pipeline

    calls = []
    real = curves.smoothing_ratios
    monkeypatch.setattr(
        curves, "smoothing_ratios", lambda *a, **k: (calls.append(threading.current_thread().name), real(*a, **k))[1]
    )
    res = Pipeline().compute(session)
    assert calls == []
    readers = [threading.Thread(target=lambda: res.ratios, name=f"reader{i}") for i in range(4)]
    for t in readers:
        t.start()
    for t in readers:
        t.join()
    assert len(calls) == 1 and calls[0].startswith("reader")
    expected = real(session.points, schemes.make("kappa", k=2), pipeline.SMOOTHING_STAGES)
    assert np.array_equal(res.ratios, expected) and res.ratios_reason == ""
    assert len(calls) == 1
    session.set_closed(False)
    opened = Pipeline().compute(session)
    assert opened.ratios is None and "closed planar polygon" in opened.ratios_reason and len(calls) == 1


def test_a_drag_frame_carries_the_sweep_of_the_polygon_it_shows(session):
    """The panels drawn when the pointer rests mid-drag use the drag frame's results (computed with
    ``panels=False``): their c/sqrt(a) sweep (Figure 10) is of the dragged polygon, not the one before
    the drag (the ratio panel showed the old curve's ratios until release)."""
    from subdivstudio import schemes
    from subdivstudio.analysis import curves
    from subdivstudio.app import pipeline

    pipe = Pipeline()
    before = pipe.compute(session).ratios
    session.begin_drag()
    session.move_point(1, session.points[1] + [0.4, -0.5])
    frame = pipe.compute(session, panels=False)
    expected = curves.smoothing_ratios(session.points, schemes.make("kappa", k=2), pipeline.SMOOTHING_STAGES)
    assert not np.allclose(before, expected)
    assert np.array_equal(frame.ratios, expected)


def test_a_failing_sweep_gives_a_reason_instead_of_raising_in_the_reader(session, monkeypatch):
    from subdivstudio.analysis import curves

    def broken(*a, **k):
        raise ZeroDivisionError("boom")

    monkeypatch.setattr(curves, "smoothing_ratios", broken)
    res = Pipeline().compute(session)
    assert res.ratios is None and "ZeroDivisionError: boom" in res.ratios_reason
