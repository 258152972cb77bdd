"""Regenerate the stored reference images: ``make references`` (look at them before committing)."""

import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

REF = Path(__file__).parent / "reference"


def main():
    (REF / "figures").mkdir(parents=True, exist_ok=True)
    (REF / "window").mkdir(parents=True, exist_ok=True)
    if "--window-only" not in sys.argv:
        figures()
    window()


def figures():
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([sys.executable, "-m", "subdivstudio", "figures", "--out", tmp], check=True)
        for p in Path(tmp).glob("*.png"):
            shutil.copy(p, REF / "figures" / p.name)


def window():
    from qtpy.QtWidgets import QApplication
    from subdivstudio.app.qt.main_window import MainWindow
    from subdivstudio.app.session_io import DEFAULT_SESSION

    app = QApplication.instance() or QApplication([])
    w = MainWindow(ask_on_close=False)
    w.load(DEFAULT_SESSION)
    w.show()
    for _ in range(50):
        app.processEvents()
    import time

    time.sleep(0.3)
    app.processEvents()
    w.viewport.fit(w.results)
    app.processEvents()
    w.viewport.save_png(REF / "window" / "viewport.png")
    for name in ("CurvaturePanel", "RatioPanel"):
        w.panels[name].save(REF / "window" / f"{name}.png", size=(5, 3.5), dpi=100)
    w.runner.wait(10000)
    w.close()
    print(f"references written to {REF}")


if __name__ == "__main__":
    main()
