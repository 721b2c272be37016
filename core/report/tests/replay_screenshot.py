#!/usr/bin/python3
"""A PNG of report.html's 3D replay at one instant, taken with headless Chromium as the browser
test drives it (no network, software WebGL). Used for docs/figures/paper/replay_sharp_turn.png:

  /usr/bin/python3 core/report/tests/replay_screenshot.py out/paper/report.html \\
      docs/figures/paper/replay_sharp_turn.png 12.0
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from browser import Browser  # noqa: E402


def main(argv):
    if len(argv) != 4:
        print(__doc__, file=sys.stderr)
        return 2
    page, png, time_s = os.path.abspath(argv[1]), argv[2], float(argv[3])
    browser = Browser(width=1300, height=1200)
    try:
        browser.open("file://" + page)
        state = browser.evaluate(f"simtuneReplay.seek({time_s})")
        with open(png, "wb") as f:
            f.write(browser.screenshot("#simtune-replay"))
        if browser.errors:
            print("\n".join(browser.errors), file=sys.stderr)
            return 1
        print(f"{png}: {state['episode']} at {state['time']} s")
        return 0
    finally:
        browser.close()


if __name__ == "__main__":
    sys.exit(main(sys.argv))
