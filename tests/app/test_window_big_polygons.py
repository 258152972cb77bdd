"""Big control polygons never freeze the window (item 7 of issue 30): the polygon and its point markers
are drawn decimated, a pick costs no VTK call per point, a big session is read (and a big autosave
written) in a child process, a big CSV by a worker thread, and the undo history is bounded in bytes.
Run here at sizes of seconds, with the thresholds lowered; bench/big_polygons.py runs the full sizes and
measures the stalls."""

import threading

import numpy as np
import pytest

pytest.importorskip("pytestqt")
import pyvista as pv  # noqa: E402

from subdivstudio.app import autosave, session_child, session_io  # noqa: E402
from subdivstudio.app.decimate import MARKER_BUDGET, marker_indices, polygon_indices  # noqa: E402
from subdivstudio.app.model import Session  # noqa: E402
from subdivstudio.app.qt import files as files_module  # noqa: E402
from tests.app.window_helpers import settle, win  # noqa: E402,F401


def ring(n, seed=0):
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    r = 1 + 0.25 * np.sin(5 * t) + 0.01 * np.random.default_rng(seed).random(n)
    return np.c_[r * np.cos(t), r * np.sin(t)]


def drawn(win, name):
    return pv.wrap(win.viewport.scene.actors[name].mapper.GetInput()).points[:, :2]


def test_polygon_and_marker_indices_keep_the_extent_and_the_selected_point():
    P = ring(200_000)
    idx = polygon_indices(P, budget=6000, keep=123_457)
    assert len(idx) <= 6000 + 3 and np.all(np.diff(idx) > 0)
    assert {123_456, 123_457, 123_458, 0, len(P) - 1} <= set(idx.tolist())
    for j in (0, 1):  # the polygon's extent survives exactly
        assert {int(P[:, j].argmin()), int(P[:, j].argmax())} <= set(idx.tolist())
    assert np.array_equal(polygon_indices(P[:5000], budget=6000), np.arange(5000))
    m = marker_indices(len(P), keep=77_777)
    assert len(m) <= MARKER_BUDGET + 1 and 77_777 in m and np.all(np.diff(m) > 0)
    assert np.array_equal(marker_indices(MARKER_BUDGET), np.arange(MARKER_BUDGET))
    assert 0 in polygon_indices(P, budget=6000, keep=len(P) - 1)  # a closed polygon's neighbour wraps


def test_a_big_polygon_is_drawn_decimated_and_picked_exactly(win, qtbot):
    n = 20_000
    P = ring(n)
    win.session.set_levels(0)
    win.session.set_points(P)
    settle(qtbot, win)
    marks = drawn(win, "points")
    assert len(marks) <= MARKER_BUDGET + 1  # not 20,000 sphere markers
    assert np.array_equal(marks, P[marker_indices(n)])  # a subset of the true points
    assert np.array_equal(drawn(win, "polygon"), P)  # under POLYGON_BUDGET: every vertex
    vp = win.viewport
    i = 4321  # not a marker's point: picked all the same, as the exact projection finds it
    x, y = vp.world_to_display(P[i : i + 1])[0]
    exact = np.linalg.norm(vp.world_to_display(P) - [x, y], axis=1)
    assert vp.pick_point(x, y) == int(np.argmin(exact)) == i
    vp.selected = i
    vp.refresh_polygon()
    assert any(np.array_equal(q, P[i]) for q in drawn(win, "points"))  # the selected point is drawn
    mid = (P[i] + P[i + 1]) / 2
    hit = vp.pick_edge(*vp.world_to_display(mid[None])[0])
    assert hit is not None and hit[0] == i and np.allclose(hit[1], mid, atol=1e-9)


def test_a_big_session_is_read_in_a_child_and_the_window_stays_live(win, qtbot, tmp_path, monkeypatch):
    P = ring(3000, seed=1)
    s = Session()
    s.set_points(P)
    s.set_levels(2)
    path = tmp_path / "big.json"
    session_io.write_session(path, s.to_dict())
    monkeypatch.setattr(session_child, "CHILD_BYTES", 1000)  # this file is "big"
    parsed_here = []
    real = session_io.parse_session
    monkeypatch.setattr(session_io, "parse_session", lambda *a: parsed_here.append(1) or real(*a))
    beats = []
    timer = qtbot_timer(qtbot, beats)
    assert win.load(path) is True
    assert win._loading is not None and "loading big.json" in win.status.text()
    qtbot.waitUntil(lambda: win._loading is None, timeout=60000)
    timer.stop()
    settle(qtbot, win)
    assert parsed_here == []  # parsed and validated in the child, not in the studio's process
    assert len(beats) > 1  # the GUI thread ran its timer while the child read
    assert np.array_equal(win.session.points, P) and win.session.levels == 2 and win.session.path == path
    assert not win.session.dirty and win.results.curve is not None and len(win.results.curve.Q) == 4 * 3000


def qtbot_timer(qtbot, beats):
    from qtpy.QtCore import QTimer

    t = QTimer(interval=5)
    t.timeout.connect(lambda: beats.append(1))
    t.start()
    return t


def test_a_big_damaged_session_is_one_line_and_the_window_keeps_its_session(win, qtbot, tmp_path, monkeypatch):
    before = win.session.points
    path = tmp_path / "bad.json"
    text = session_io.session_text(
        {"format": session_io.FORMAT, "version": 1, "points": ring(3000).tolist(), "closed": True}
    )
    path.write_text(text.replace("[", '["x", ', 3))
    monkeypatch.setattr(session_child, "CHILD_BYTES", 1000)
    assert win.load(path) is True
    qtbot.waitUntil(lambda: win._loading is None, timeout=60000)
    banner = win.viewport.banner.text()
    assert banner.startswith("The session was not opened:") and "points[0]" in banner and "\n" not in banner
    assert "Traceback" not in banner and "SessionError" not in banner
    assert np.array_equal(win.session.points, before)


def test_a_later_load_supersedes_a_big_one_being_read(win, qtbot, tmp_path, monkeypatch):
    s = Session()
    s.set_points(ring(3000))
    big = tmp_path / "big.json"
    session_io.write_session(big, s.to_dict())
    monkeypatch.setattr(session_child, "CHILD_BYTES", 1000)
    assert win.load(big)
    win.load(session_io.DEFAULT_SESSION)  # small: opened at once
    n_default = len(win.session.points)
    win.runner.wait(60000)
    qtbot.wait(100)
    assert len(win.session.points) == n_default != 3000 and win._loading is None


def test_a_big_autosave_is_written_off_the_gui_thread_and_offered_back(win, qtbot, monkeypatch):
    monkeypatch.setattr(session_child, "CHILD_POINTS", 500)
    threads = []
    real = session_child.write_session
    monkeypatch.setattr(
        session_child, "write_session", lambda *a: threads.append(threading.current_thread()) or real(*a)
    )
    P = ring(2000, seed=2)
    win.session.set_levels(1)
    win.session.set_points(P)
    settle(qtbot, win)
    assert win.autosave_now() and win.autosaving()
    win.session.move_point(5, [9.0, 9.0])  # edited meanwhile: the autosave is of the snapshot
    assert win.wait_for_autosave(60)
    assert threads and threading.main_thread() not in threads
    state, info = autosave.read()
    assert np.array_equal(np.array(state["points"]), P) and state["levels"] == 1
    autosave.resolve()


def test_a_big_csv_is_read_by_a_worker(win, qtbot, tmp_path, monkeypatch):
    P = ring(4000, seed=3)
    path = tmp_path / "pts.csv"
    session_io.write_points_csv(path, P)
    monkeypatch.setattr(files_module, "CSV_THREAD_BYTES", 100)
    threads = []
    real = files_module.read_points_csv
    monkeypatch.setattr(
        files_module, "read_points_csv", lambda *a, **k: threads.append(threading.current_thread()) or real(*a, **k)
    )
    win.import_csv(path)
    qtbot.waitUntil(lambda: win._importing is None, timeout=60000)
    assert threads and threading.main_thread() not in threads
    assert np.array_equal(win.session.points, P)
    bad = tmp_path / "bad.csv"
    bad.write_text("0,0\n" * 100 + "1,x\n")
    before = win.session.points
    win.import_csv(bad)
    qtbot.waitUntil(lambda: win._importing is None, timeout=60000)
    assert "line 101" in win.viewport.banner.text() and "Error:" not in win.viewport.banner.text()
    assert np.array_equal(win.session.points, before)


def test_the_undo_history_is_bounded_in_bytes_and_shares_the_arrays(monkeypatch):
    monkeypatch.setattr(Session, "MAX_UNDO_BYTES", 10 * 16 * 10_000)  # ten arrays of 10,000 2-D points
    s = Session()
    P = ring(10_000)
    s.set_points(P)
    states = [s.points]
    for i in range(30):
        s.move_point(i, [float(i), -1.0])
        states.append(s.points)
    held = {id(u[0]) for u in s._undo}
    assert len(s._undo) == 10 and sum(u[0].nbytes for u in s._undo) <= Session.MAX_UNDO_BYTES
    assert len(held) == len(s._undo)  # one array a step, not a copy and its copy
    for k in range(10):  # undo walks back through the ten newest states exactly
        s.undo()
        assert np.array_equal(s.points, states[-2 - k])
    assert not s.can_undo
    with pytest.raises(ValueError):
        s._undo_probe = s.to_dict(arrays=True)["points"]
        s._undo_probe[0, 0] = 1.0  # the shared array is read-only: no edit can reach a snapshot


def test_the_polygon_decimation_follows_single_point_moves_bin_by_bin(monkeypatch):
    from subdivstudio.app import decimate

    rng = np.random.default_rng(4)
    P = ring(100_003)  # the last bin shorter than the others
    view = decimate.PolygonDecimation(budget=6000)
    assert np.array_equal(view.indices(P, keep=5), polygon_indices(P, budget=6000, keep=5))
    full = []
    real = decimate.PolygonDecimation._all
    monkeypatch.setattr(decimate.PolygonDecimation, "_all", lambda self, Q: full.append(1) or real(self, Q))
    for _ in range(40):  # moves that make and unmake a bin's extreme, at either end too
        P = P.copy()
        i = int(rng.choice([0, len(P) - 1, int(rng.integers(len(P)))]))
        P[i] = rng.normal(scale=1.5, size=2)
        assert np.array_equal(view.indices(P, keep=i), polygon_indices(P, budget=6000, keep=i))
    assert full == []  # never all bins anew for one moved point
    Q = ring(100_003, seed=9)
    assert np.array_equal(view.indices(Q), polygon_indices(Q, budget=6000)) and full == [1]
