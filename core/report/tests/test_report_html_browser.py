#!/usr/bin/python3
"""report.html in a real browser: headless Chromium opens it from file:// with the network off.

Runs a short study (two PID sets on the mobile manipulator, a 13 s manoeuvre with a base start,
an abrupt stop, a sharp turn and arm moves) and a two-case bench with `simtune bench --traces`,
writes their reports with `simtune report`, and checks in the browser that

- the page loads with no console error, no uncaught exception and no request but its own file;
- the 3D canvas shows a drawing (many distinct colours, not one flat fill) at t = 0 and t = 12 s,
  and the two differ (the robot moved);
- the end effector drawn at three instants is where the forward kinematics of the recorded trace
  puts it (to 1 mm), computed here with numpy from the URDF, independently of the page's three.js
  scene graph and of the report's URDF reader;
- set names, scenario events and the bench's recorded cases come from the run;
- Play advances the clock.

Usage: /usr/bin/python3 test_report_html_browser.py SIMTUNE_BINARY REPOSITORY_ROOT
"""

import csv
import io
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
import unittest
import xml.etree.ElementTree as ET

import numpy as np
from PIL import Image

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from browser import Browser  # noqa: E402

SIMTUNE, ROOT = None, None
REPORT_SCRIPT = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                             "simtune_report.py")
URDF = "models/robots/mir100_ur5_bh282.urdf"
ARM = ["shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"]

SCENARIO = """scenario_version: 1
name: replay_test
description: base start, abrupt stop and a sharp turn while the arm pulls in and stretches out
duration: 13.0
base:
  start: {x: 0.5, y: -0.3, yaw: 0.2}
  ramp: 0.01
  segments:
    - {type: hold, duration: 1.0}
    - {type: accelerate, duration: 2.0, acceleration: 0.4}
    - {type: cruise, duration: 1.0}
    - {type: stop, duration: 0.5}
    - {type: hold, duration: 0.5}
    - {type: turn, duration: 2.2, angle: 1.5708}
    - {type: hold, duration: 5.8}
joints:
  initial: {shoulder_pan: 0.0, shoulder_lift: -0.2, elbow: 0.3, wrist_1: -1.67, wrist_2: -1.5708,
            wrist_3: 0.0}
  moves:
    - {time: 0.5, duration: 2.5, event: arm_pull_in,
       target: {shoulder_lift: -1.8, elbow: 2.0, wrist_1: -1.77}}
    - {time: 8.0, duration: 2.0, event: arm_stretch,
       target: {shoulder_pan: 0.8, shoulder_lift: -0.3, elbow: 0.5, wrist_3: 0.6}}
"""

BENCH_SCENARIO = """scenario_version: 1
name: replay_bench
description: a short drive with an arm move
duration: 3.0
base:
  start: {x: 0.0, y: 0.0, yaw: 0.0}
  ramp: 0.01
  segments:
    - {type: accelerate, duration: 1.0, acceleration: 0.5}
    - {type: stop, duration: 0.5}
    - {type: hold, duration: 1.5}
joints:
  initial: {shoulder_pan: 0.0, shoulder_lift: -1.8, elbow: 2.0, wrist_1: -1.77, wrist_2: -1.5708,
            wrist_3: 0.0}
  moves:
    - {time: 0.5, duration: 1.5, event: arm_swing, target: {shoulder_pan: 0.6}}
"""

PLANT = """  plugin: simbody.mobile_manipulator
  model: {model}
  scenario: {scenario}
  control_rate: 500
  integrator: {{method: rk3, accuracy: 1.0e-4}}
  actuator: {{effort_limit: [150, 150, 150, 28, 28, 28], lag: 0.003}}
"""

# Two fixed-gain PID sets (no calibration: the test stays short); the names are not the study's.
CONTROLLERS = """controllers:
  stiff:
    - {plugin: pid, joints: all, kp: [4000, 4000, 3000, 400, 400, 200],
       ki: [2000, 2000, 1500, 100, 100, 50], kd: [120, 120, 90, 8, 8, 4]}
  soft:
    - {plugin: pid, joints: all, kp: [1500, 1500, 1200, 150, 150, 80],
       ki: [500, 500, 400, 30, 30, 15], kd: [60, 60, 45, 4, 4, 2]}
"""

SPEC = """spec_version: 1
name: replay-test
seed: 5
plant:
{plant}{controllers}objective: {{plugin: quadratic_cost, p: 1.0, q: 0.5}}
study:
  - {{stage: compare, controllers: [stiff, soft]}}
"""

SUITE = """suite_version: 1
name: replay-bench
seed: 11
seeds: 1
plant:
{plant}objective: {{plugin: quadratic_cost, p: 1.0, q: 0.5}}
grid:
  payload.mass: [1.0, 3.0]
  sensor.noise_std: [2.0e-4]   # seeded noise: a traced re-run must use the bench seed
"""


# A robot that is not the study's: skewed, unnormalised axes, rotated joint origins, a fixed joint
# in the middle of the chain, channels not in file order. The page must draw it from the file.
OTHER_URDF = """<?xml version="1.0"?>
<robot name="skewed_arm">
  <link name="cart"><visual><origin xyz="0 0 0.1"/><geometry><box size="0.6 0.4 0.2"/></geometry>
  </visual></link>
  <link name="l1"><visual><geometry><cylinder radius="0.04" length="0.3"/></geometry></visual>
  </link>
  <link name="l2"><collision><origin xyz="0.2 0 0" rpy="0 1.5708 0"/>
    <geometry><cylinder radius="0.03" length="0.4"/></geometry></collision></link>
  <link name="bracket"><visual><geometry><sphere radius="0.05"/></geometry></visual></link>
  <link name="l3"><visual><geometry><box size="0.05 0.05 0.3"/></geometry></visual></link>
  <joint name="bend" type="revolute">
    <parent link="l1"/><child link="l2"/><origin xyz="0.05 0 0.3" rpy="0.3 -0.2 0.4"/>
    <axis xyz="0 2 0"/><limit lower="-3" upper="3" effort="50" velocity="2"/>
  </joint>
  <joint name="turn" type="revolute">
    <parent link="cart"/><child link="l1"/><origin xyz="0.1 -0.05 0.2" rpy="0 0 0.7"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="50" velocity="2"/>
  </joint>
  <joint name="mount" type="fixed">
    <parent link="l2"/><child link="bracket"/><origin xyz="0.4 0 0" rpy="1.0 0 -0.5"/>
  </joint>
  <joint name="twist" type="continuous">
    <parent link="bracket"/><child link="l3"/><origin xyz="0 0.02 0.05" rpy="0 0.6 0"/>
    <axis xyz="1 1 1"/>
  </joint>
</robot>
"""
OTHER_JOINTS = ["turn", "bend", "twist"]


def write_other_robot_run(directory):
    """A run directory, as `simtune run` writes it, of a robot the plant never simulated here:
    summary.json naming its URDF and one compare trace (the page reads nothing else)."""
    os.makedirs(os.path.join(directory, "traces"))
    model = os.path.join(directory, "skewed_arm.urdf")
    with open(model, "w", encoding="utf-8") as f:
        f.write(OTHER_URDF)
    header = ["time"] + [f"{j}.{s}" for j in OTHER_JOINTS for s in ("q", "q_ref", "qd", "effort")]
    header += ["base_x", "base_y", "base_yaw"] + [f"q_true.{j}" for j in OTHER_JOINTS]
    for name, samples in (("only", 4001), ("failed", 2001)):
        write_other_trace(os.path.join(directory, "traces", f"compare_{name}.csv"), header,
                          samples)
    with open(os.path.join(directory, "summary.json"), "w", encoding="utf-8") as f:
        json.dump({"kind": "run", "name": "skewed", "plant": {
            "plugin": "simbody.mobile_manipulator", "parameters": {"model": model},
            "events": [{"time": 1.5, "label": "halfway"}]},
            "stages": [{"index": 0, "stage": "compare", "controllers": ["only", "failed"]}],
            "compare": {"only": {"ok": True, "cost": 1.0, "metrics": {}},
                        "failed": {"ok": False, "cost": None, "reason": "joint_limit",
                                   "message": "bend far outside its range", "metrics": {}}}},
                  f)
    return model


def write_other_trace(path, header, samples):
    with open(path, "w", encoding="utf-8") as f:
        f.write(",".join(header) + "\n")
        for k in range(samples):
            t = k * 0.001
            row = [t]
            for i, j in enumerate(OTHER_JOINTS):
                row += [math.sin(0.9 * t + i), math.sin(0.9 * t + i) + 0.1, 0.0, 0.0]
            row += [0.3 * t, -0.2 * t * t, 0.4 * t]
            row += [1.1 * math.sin(0.9 * t + i) + 0.2 for i in range(3)]
            f.write(",".join(f"{v:.10g}" for v in row) + "\n")


# ----------------------------------------------------------------------------------------------
# Forward kinematics from the URDF, with numpy (independent of the page and of html_report.py)


def rotation_rpy(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), \
        math.sin(y)
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    return rz @ ry @ rx


def rotation_axis_angle(axis, angle):
    k = np.asarray(axis, float) / np.linalg.norm(axis)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(angle) * kx + (1 - math.cos(angle)) * kx @ kx


def transform(rotation, translation):
    t = np.eye(4)
    t[:3, :3] = rotation
    t[:3, 3] = translation
    return t


def urdf_chain(path, tip):
    """The joints from the root link to `tip`, root first: (name, type, xyz, rpy, axis)."""
    robot = ET.parse(path).getroot()
    by_child = {}
    for j in robot.findall("joint"):
        origin = j.find("origin")
        axis = j.find("axis")
        by_child[j.find("child").get("link")] = (
            j.get("name"), j.get("type"), j.find("parent").get("link"),
            [float(v) for v in (origin.get("xyz", "0 0 0") if origin is not None
                                else "0 0 0").split()],
            [float(v) for v in (origin.get("rpy", "0 0 0") if origin is not None
                                else "0 0 0").split()],
            [float(v) for v in (axis.get("xyz") if axis is not None else "1 0 0").split()])
    chain, link = [], tip
    while link in by_child:
        name, kind, parent, xyz, rpy, axis = by_child[link]
        chain.append((name, kind, xyz, rpy, axis))
        link = parent
    return list(reversed(chain))


def flange_position(chain, base, q):
    x, y, yaw = base
    t = transform(rotation_axis_angle([0, 0, 1], yaw), [x, y, 0.0])
    for name, kind, xyz, rpy, axis in chain:
        t = t @ transform(rotation_rpy(*rpy), xyz)
        if kind != "fixed":
            t = t @ transform(rotation_axis_angle(axis, q[name]), [0, 0, 0])
    return t[:3, 3]


def trace_row(path, time_s):
    """The CSV row (as a dict) whose time is nearest to time_s."""
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.DictReader(f)
        best = None
        for row in reader:
            t = float(row["time"])
            if best is None or abs(t - time_s) < abs(float(best["time"]) - time_s):
                best = row
            elif t > time_s + 1:
                break
    return {k: float(v) for k, v in best.items()}


def row_pose(row):
    return ((row["base_x"], row["base_y"], row["base_yaw"]),
            {j: row[f"q_true.{j}"] for j in ARM})


# ----------------------------------------------------------------------------------------------


def run(args, cwd):
    result = subprocess.run([SIMTUNE] + args, cwd=cwd, capture_output=True, text=True,
                            timeout=900)
    return result


def canvas_pixels(browser):
    image = Image.open(io.BytesIO(browser.screenshot(".replay-canvas"))).convert("RGB")
    return np.asarray(image).astype(int)


class ReportHtmlInBrowser(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="simtune-report-html-")
        model = os.path.join(ROOT, URDF)
        for name, text in (("replay_test.yaml", SCENARIO), ("replay_bench.yaml", BENCH_SCENARIO)):
            with open(os.path.join(cls.tmp, name), "w", encoding="utf-8") as f:
                f.write(text)
        with open(os.path.join(cls.tmp, "spec.yaml"), "w", encoding="utf-8") as f:
            f.write(SPEC.format(plant=PLANT.format(model=model, scenario="replay_test.yaml"),
                                controllers=CONTROLLERS))
        with open(os.path.join(cls.tmp, "suite.yaml"), "w", encoding="utf-8") as f:
            f.write(SUITE.format(plant=PLANT.format(model=model, scenario="replay_bench.yaml")))
        cls.run_dir = os.path.join(cls.tmp, "run")
        cls.bench_dir = os.path.join(cls.tmp, "bench")
        for args in (["run", "spec.yaml", "--out", cls.run_dir],
                     ["report", cls.run_dir],
                     ["bench", "suite.yaml", "--controllers", "spec.yaml", "--out",
                      cls.bench_dir, "--traces", "all"],
                     ["report", cls.bench_dir]):
            result = run(args, cls.tmp)
            if result.returncode != 0:
                raise AssertionError(f"simtune {' '.join(args)}: exit {result.returncode}\n"
                                     f"{result.stdout}\n{result.stderr}")
        with open(os.path.join(cls.run_dir, "summary.json"), encoding="utf-8") as f:
            cls.summary = json.load(f)
        cls.other_dir = os.path.join(cls.tmp, "other")
        cls.other_model = write_other_robot_run(cls.other_dir)
        result = subprocess.run([sys.executable, REPORT_SCRIPT, cls.other_dir, "--formats", "svg"],
                                capture_output=True, text=True, timeout=600)
        if result.returncode != 0:
            raise AssertionError(f"report of the skewed arm: exit {result.returncode}\n"
                                 f"{result.stderr}")
        cls.browser = Browser()

    @classmethod
    def tearDownClass(cls):
        cls.browser.close()
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def open(self, directory):
        page = os.path.join(directory, "report.html")
        self.browser.open("file://" + page)
        deadline = time.monotonic() + 120
        while not self.browser.evaluate("window.simtuneReplayReady === true"):
            self.assertFalse(self.browser.errors, self.browser.errors)
            self.assertLess(time.monotonic(), deadline, "the replay never became ready")
            time.sleep(0.2)
        return page

    def assert_clean(self, page):
        self.assertEqual(self.browser.errors, [], "console errors or exceptions")
        foreign = [u for u in self.browser.requests if u != "file://" + page]
        self.assertEqual(foreign, [], "the page requested something besides itself")

    def test_run_replay_draws_the_robot_at_0_and_12_s(self):
        page = self.open(self.run_dir)
        drawn = []
        for t in (0.0, 12.0):
            state = self.browser.evaluate(f"simtuneReplay.seek({t})")
            self.assertAlmostEqual(state["time"], t)
            pixels = canvas_pixels(self.browser)
            colours = np.unique(pixels.reshape(-1, 3), axis=0)
            self.assertGreater(len(colours), 100, f"t = {t}: the canvas is nearly flat")
            self.assertGreater(pixels.std(), 10.0, f"t = {t}: the canvas is nearly uniform")
            # Each set is drawn in its own colour (matplotlib's tab:blue and tab:orange, as in the
            # figures): both hues are on the canvas, in their own halves side by side.
            half = pixels.shape[1] // 2
            for region, (r, g, b) in ((pixels[:, :half], (31, 119, 180)),
                                      (pixels[:, half:], (255, 127, 14))):
                hue = np.abs(region - np.array([r, g, b])).sum(axis=2) < 90
                self.assertGreater(hue.sum(), 500, f"t = {t}: set colour {r, g, b} not drawn")
            drawn.append(pixels)
        self.assertGreater(np.abs(drawn[0] - drawn[1]).mean(), 1.0,
                           "the view at 12 s is the view at 0 s")
        self.assert_clean(page)

    def test_drawn_flange_matches_the_forward_kinematics_of_the_trace(self):
        page = self.open(self.run_dir)
        model = self.summary["plant"]["parameters"]["model"]
        chain = urdf_chain(model, "wrist_3_link")
        self.assertEqual([c[0] for c in chain if c[1] != "fixed"], ARM)
        positions = []
        for t in (2.0, 6.5, 12.0):
            state = self.browser.evaluate(f"simtuneReplay.seek({t})")
            self.assertEqual(state["flange_link"], "wrist_3_link")
            self.assertEqual([s["name"] for s in state["sets"]], ["stiff", "soft"])
            for s in state["sets"]:
                row = trace_row(os.path.join(self.run_dir, "traces", f"compare_{s['name']}.csv"), t)
                self.assertAlmostEqual(row["time"], t, places=6)
                base, q = row_pose(row)
                expected = flange_position(chain, base, q)
                error = np.linalg.norm(np.array(s["flange"]) - expected)
                self.assertLess(error, 1e-3, f"{s['name']} at t = {t}: drawn {s['flange']}, "
                                f"forward kinematics {expected.tolist()}")
                positions.append(expected)
        # The instants are far apart: the base drove and turned, the arm moved.
        self.assertGreater(np.linalg.norm(positions[0] - positions[-1]), 0.5)
        self.assert_clean(page)

    def test_any_urdf_is_drawn_from_its_own_kinematics(self):
        page = self.open(self.other_dir)
        chain = urdf_chain(self.other_model, "l3")
        self.assertEqual([c[0] for c in chain], ["turn", "bend", "mount", "twist"])
        for t in (0.0, 1.5, 3.98):
            state = self.browser.evaluate(f"simtuneReplay.seek({t})")
            self.assertEqual(state["flange_link"], "l3")
            self.assertEqual([s["name"] for s in state["sets"]], ["only", "failed"])
            # The failed set's trace ends at 2 s: after that it holds its last recorded pose.
            for s, name, at in zip(state["sets"], ("only", "failed"), (t, min(t, 2.0))):
                row = trace_row(os.path.join(self.other_dir, "traces", f"compare_{name}.csv"),
                                at)
                expected = flange_position(chain, (row["base_x"], row["base_y"],
                                                   row["base_yaw"]),
                                           {j: row[f"q_true.{j}"] for j in OTHER_JOINTS})
                drawn = np.array(s["flange"])
                self.assertLess(np.linalg.norm(drawn - expected), 1e-3,
                                f"{name}, t = {t}: drawn {drawn.tolist()}, expected "
                                f"{expected.tolist()}")
        labels = self.browser.evaluate(
            "[...document.querySelectorAll('.replay-label')].map(l => l.textContent)")
        self.assertEqual(labels, ["only", "failed \u2014 ended at 2.00 s (joint_limit: bend far "
                                          "outside its range)"])
        self.assertGreater(canvas_pixels(self.browser).std(), 10.0)
        self.assert_clean(page)

    def test_event_marks_come_from_the_scenario(self):
        page = self.open(self.run_dir)
        labels = self.browser.evaluate(
            "[...document.querySelectorAll('.replay-mark')].map(m => m.textContent)")
        expected = [e["label"] for e in sorted(self.summary["plant"]["events"],
                                               key=lambda e: e["time"])]
        self.assertIn("arm_pull_in", expected)
        self.assertEqual(labels, expected)
        self.assert_clean(page)

    def test_play_advances_the_clock_and_overlay_still_draws(self):
        page = self.open(self.run_dir)
        self.browser.evaluate("simtuneReplay.seek(0); document.querySelector('.replay-controls "
                              "button').click(); true")
        deadline = time.monotonic() + 120  # liveness only: any positive advance passes
        while self.browser.evaluate("simtuneReplay.state().time") <= 0.0:
            self.assertLess(time.monotonic(), deadline, "Play did not advance the clock")
            time.sleep(0.2)
        self.browser.evaluate("(() => { const r = simtuneReplay; r.setPlaying(false); "
                              "const m = document.querySelector('.replay-controls select:nth-of-type(2)');"
                              "m.value = 'overlay'; m.dispatchEvent(new Event('change')); "
                              "return r.seek(12).mode; })()")
        self.assertEqual(self.browser.evaluate("simtuneReplay.state().mode"), "overlay")
        pixels = canvas_pixels(self.browser)
        self.assertGreater(pixels.std(), 10.0)
        self.assert_clean(page)

    def test_bench_replays_every_recorded_case(self):
        with open(os.path.join(self.bench_dir, "traces", "index.json"), encoding="utf-8") as f:
            index = json.load(f)
        self.assertEqual([e["case_index"] for e in index["episodes"]], [0, 1])
        with open(os.path.join(self.bench_dir, "summary.json"), encoding="utf-8") as f:
            results = json.load(f)["results"]
        for episode in index["episodes"]:  # re-run with the bench's seed: the bench's result
            for set_name, traced in episode["results"].items():
                bench = [r for r in results if r["case"] == episode["case"] and
                         r["controller_set"] == set_name and r["seed_index"] == 0]
                self.assertEqual(len(bench), 1)
                self.assertEqual(traced["cost"], bench[0]["cost"], set_name)
        page = self.open(self.bench_dir)
        options = self.browser.evaluate(
            "[...document.querySelectorAll('#replay-episode option')].map(o => o.textContent)")
        self.assertEqual(len(options), 2)
        for i, episode in enumerate(index["episodes"]):
            self.assertIn(episode["case"], options[i])
            self.browser.evaluate(f"simtuneReplay.load({i}); true")
            state = self.browser.evaluate("simtuneReplay.seek(2.5)")
            chain = urdf_chain(episode["plant_parameters"]["model"], state["flange_link"])
            for s in state["sets"]:
                row = trace_row(os.path.join(self.bench_dir, "traces", episode["traces"][s["name"]]),
                                2.5)
                base, q = row_pose(row)
                error = np.linalg.norm(np.array(s["flange"]) - flange_position(chain, base, q))
                self.assertLess(error, 1e-3, f"case {i}, {s['name']}")
        self.assert_clean(page)


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    SIMTUNE, ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    unittest.main(argv=sys.argv[:1] + sys.argv[3:])
