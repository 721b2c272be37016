#!/usr/bin/python3
"""Tests of html_report.py (report.html) without a browser: the URDF reader, the resampling of
traces for the page, report.md's Markdown as HTML, and the self-contained page.

Run with Debian's interpreter: /usr/bin/python3 core/report/tests/test_html_report.py
(the browser test is test_report_html_browser.py).
"""

import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

sys.dont_write_bytecode = True
HERE = os.path.dirname(os.path.abspath(__file__))
REPORT_DIR = os.path.dirname(HERE)
ROOT = os.path.dirname(os.path.dirname(REPORT_DIR))
sys.path.insert(0, REPORT_DIR)
import html_report  # noqa: E402

STUDY_URDF = os.path.join(ROOT, "models", "robots", "mir100_ur5_bh282.urdf")
THREE_INSTALLED = os.path.isfile(os.path.join(html_report.THREE_JS_DIR, "build", "three.min.js"))


def write(path, text):
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
    return path


def line_of(text, fragment):
    """1-based line of the first line holding fragment."""
    return next(i for i, line in enumerate(text.split("\n"), start=1) if fragment in line)


TWO_LINK = """<?xml version="1.0"?>
<robot name="two_link">
  <link name="base">
    <visual><origin xyz="0 0 0.1"/><geometry><box size="0.4 0.3 0.2"/></geometry></visual>
    <collision><geometry><box size="9 9 9"/></geometry></collision>
  </link>
  <link name="arm">
    <visual><geometry><mesh filename="arm.stl"/></geometry></visual>
    <collision><origin xyz="0.25 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.03" length="0.5"/></geometry></collision>
  </link>
  <link name="tip"><visual><geometry><sphere radius="0.05"/></geometry></visual></link>
  <joint name="tip_mount" type="fixed">
    <parent link="arm"/><child link="tip"/><origin xyz="0.5 0 0"/>
  </joint>
  <joint name="swing" type="continuous">
    <parent link="base"/><child link="arm"/><origin xyz="0 0 0.2" rpy="0 0 0.5"/>
    <axis xyz="0 0 2"/>
  </joint>
</robot>
"""


class UrdfReader(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="simtune-html-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_study_robot_tree_and_shapes(self):
        model = html_report.load_urdf(STUDY_URDF)
        self.assertEqual(model["root"], "mir_base")
        moving = [j["name"] for j in model["joints"] if j["type"] != "fixed"]
        self.assertEqual(moving, ["shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2",
                                  "wrist_3"])
        # Tree order: every joint's parent link is the root or an earlier joint's child.
        placed = {model["root"]}
        for j in model["joints"]:
            self.assertIn(j["parent"], placed, j["name"])
            placed.add(j["child"])
        # No visual elements in the study's URDF: the collision shapes are drawn.
        self.assertEqual(model["links"]["mir_base"],
                         [{"type": "box", "size": [0.9, 0.586, 0.302], "xyz": [0.038, 0, 0.201],
                           "rpy": [0, 0, 0]}])
        self.assertEqual(model["links"]["upper_arm_link"][0]["type"], "cylinder")
        self.assertEqual(html_report.flange_link(model, moving), "wrist_3_link")

    def test_visual_preferred_mesh_falls_back_to_collision_with_a_note(self):
        model = html_report.load_urdf(write(os.path.join(self.tmp, "r.urdf"), TWO_LINK))
        self.assertEqual(model["links"]["base"][0]["size"], [0.4, 0.3, 0.2])
        self.assertEqual(model["links"]["arm"][0]["type"], "cylinder")
        self.assertEqual(model["links"]["tip"][0], {"type": "sphere", "radius": 0.05,
                                                    "xyz": [0, 0, 0], "rpy": [0, 0, 0]})
        self.assertEqual(len(model["notes"]), 1)
        self.assertRegex(model["notes"][0], rf"r\.urdf:{line_of(TWO_LINK, '<mesh')}: link 'arm': "
                         r"visual <mesh> is not drawn")
        # The fixed joint comes first in the file but after its parent's joint in tree order.
        self.assertEqual([j["name"] for j in model["joints"]], ["swing", "tip_mount"])
        self.assertEqual(html_report.flange_link(model, ["swing"]), "arm")

    def test_errors_name_file_line_and_what_is_allowed(self):
        joint_line = line_of(TWO_LINK, '<joint name="swing"')
        origin_line = line_of(TWO_LINK, 'rpy="0 0 0.5"')
        cases = [
            (TWO_LINK.replace('type="continuous"', 'type="prismatic"'),
             rf"r\.urdf:{joint_line}: joint 'swing' has type 'prismatic'; the replay supports "
             r"revolute, continuous, fixed"),
            (TWO_LINK.replace('<parent link="base"/>', '<parent link="nowhere"/>'),
             rf"r\.urdf:{joint_line}: joint 'swing': parent link 'nowhere' is not a <link>"),
            (TWO_LINK.replace('xyz="0 0 0.2" rpy', 'xyz="0 0.2" rpy'),
             rf"r\.urdf:{origin_line}: <origin xyz=\"0 0.2\">: expected 3 finite numbers"),
            (TWO_LINK.replace("</robot>", "<robot>"), r"r\.urdf:\d+:\d+: invalid XML"),
            (TWO_LINK.replace('<child link="arm"/>', '<child link="base"/>'),
             r"joints not connected to the root link 'arm' \(a cycle\): swing"),
            (TWO_LINK.replace('<child link="tip"/>', '<child link="arm"/>'),
             r"link 'arm' is the child of two joints"),
        ]
        for text, message in cases:
            path = write(os.path.join(self.tmp, "r.urdf"), text)
            with self.assertRaisesRegex(html_report.ModelError, message):
                html_report.load_urdf(path)

    def test_payload_box_replaces_the_payload_link(self):
        model = html_report.load_urdf(STUDY_URDF)
        html_report.apply_payload(model, {"payload.link": "payload", "payload.size": [0.1, 0.2,
                                                                                     0.3],
                                          "payload.com": [0.0, 0.01, 0.15]})
        self.assertEqual(model["links"]["payload"], [{"type": "box", "size": [0.1, 0.2, 0.3],
                                                      "xyz": [0.0, 0.01, 0.15],
                                                      "rpy": [0.0, 0.0, 0.0]}])
        html_report.apply_payload(model, {"payload.link": "payload", "payload.size": [0, 0, 0],
                                          "payload.com": [0, 0, 0]})
        self.assertEqual(model["links"]["payload"], [])


def synthetic_trace(duration, dt, channels, phase):
    n = int(round(duration / dt)) + 1
    time = [k * dt for k in range(n)]
    trace = {"time": time, "base_x": [0.4 * t for t in time], "base_y": [0.0] * n,
             "base_yaw": [0.05 * t for t in time]}
    for i, ch in enumerate(channels):
        trace[f"{ch}.q_ref"] = [math.sin(0.5 * t + i) for t in time]
        trace[f"{ch}.q"] = [math.sin(0.5 * t + i) + 0.01 * math.sin(3 * t + phase) for t in time]
        trace[f"q_true.{ch}"] = [v + 1e-6 for v in trace[f"{ch}.q"]]
    return trace


class Episodes(unittest.TestCase):
    CHANNELS = ["shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"]

    def test_resample_picks_the_nearest_sample_every_20_ms(self):
        trace = {"time": [k * 0.001 for k in range(2501)]}
        rows = html_report.resample(trace)
        self.assertEqual(len(rows), 126)  # 0, 0.02, ..., 2.5 s
        self.assertEqual(rows[:3], [0, 20, 40])
        self.assertEqual(rows[-1], 2500)
        jittered = {"time": [0.0, 0.013, 0.021, 0.03, 0.041]}
        self.assertEqual(html_report.resample(jittered), [0, 2, 4])

    def test_a_25_s_two_set_episode_is_small_and_exact_at_the_samples(self):
        traces = {name: synthetic_trace(25.0, 0.001, self.CHANNELS, phase)
                  for name, phase in (("baseline", 0.0), ("tuned", 1.0))}
        notes, problems = [], []
        episode = html_report.build_episode(
            "compare", {"model": STUDY_URDF}, traces, {"tuned": {"ok": True, "cost": 2.0}},
            ["#1f77b4", "#ff7f0e"], [(2.0, "base_start")], notes, problems)
        self.assertEqual(problems, [])
        self.assertEqual(episode["duration"], 25.0)
        self.assertEqual([s["name"] for s in episode["sets"]], ["baseline", "tuned"])
        self.assertEqual([s["colour"] for s in episode["sets"]], ["#1f77b4", "#ff7f0e"])
        tuned = episode["sets"][1]
        self.assertEqual(tuned["angles"], "q_true")
        self.assertEqual(tuned["frames"], 1251)
        # t = 12.34 s is frame 617, recorded sample 12340, rounded to 1e-5.
        self.assertAlmostEqual(tuned["q"]["elbow"][617], traces["tuned"]["q_true.elbow"][12340],
                               delta=5e-6)
        # Frame 617's error band spans the samples 12330..12349 (the ones nearest to it).
        error = [traces["tuned"]["elbow.q_ref"][i] - traces["tuned"]["elbow.q"][i]
                 for i in range(12330, 12350)]
        self.assertAlmostEqual(tuned["error_min"]["elbow"][617], min(error), delta=5e-6)
        self.assertAlmostEqual(tuned["error_max"]["elbow"][617], max(error), delta=5e-6)
        self.assertLess(tuned["error_min"]["elbow"][617], tuned["error_max"]["elbow"][617])
        self.assertEqual(tuned["base"]["x"][617], round(0.4 * 12.34, 5))
        size = len(json.dumps({"episodes": [episode]}, separators=(",", ":")))
        self.assertLess(size, 1_500_000, "the page data of a 25 s two-set episode")

    def test_channels_that_are_not_joints_of_the_model_give_no_replay(self):
        traces = {"a": synthetic_trace(1.0, 0.01, ["x1"], 0.0)}
        notes, problems = [], []
        self.assertIsNone(html_report.build_episode("compare", {"model": STUDY_URDF}, traces, {},
                                                    ["#000"], [], notes, problems))
        self.assertRegex(notes[-1], r"trace channel x1 is not a moving joint of .*\.urdf")
        self.assertIsNone(html_report.build_episode("compare", {}, traces, {}, ["#000"], [],
                                                    notes, problems))
        self.assertRegex(notes[-1], r"no plant parameter 'model'")
        self.assertIsNone(html_report.build_episode("compare", {"model": "/nonexistent.urdf"},
                                                    traces, {}, ["#000"], [], notes, problems))
        self.assertRegex(problems[-1], r"cannot read the model '/nonexistent.urdf'")


class Markdown(unittest.TestCase):
    def test_subset_of_report_md(self):
        text = "\n".join([
            "## Comparison", "", "| metric | a | b |", "|---|---|---|", "| cost | 1 | 2 \\| 3 |",
            "", "<details><summary>all metrics</summary>", "", "```json", "{\"a\": \"<x>\"}",
            "```", "", "</details>", "", "Plugin: `pid` and *italic* [link](figures/x.png)",
            "continued", "", "- one", "- two", "", "## set \\<b\\> \\`x\\` a\\\\b \\*"])
        out = html_report.markdown_to_html(text, "/nonexistent")
        self.assertIn("<h2>Comparison</h2>", out)
        self.assertIn("<tr><td>cost</td><td>1</td><td>2 | 3</td></tr>", out)
        self.assertNotIn("---", out)
        self.assertIn("<details><summary>all metrics</summary>", out)
        self.assertIn("<pre><code>{&quot;a&quot;: &quot;&lt;x&gt;&quot;}</code></pre>", out)
        self.assertIn("<p>Plugin: <code>pid</code> and <em>italic</em> "
                      "<a href=\"figures/x.png\">link</a> continued</p>", out)
        self.assertIn("<ul><li>one</li><li>two</li></ul>", out)
        # report.md's backslash escapes of names (md_text) are literal characters.
        self.assertIn("<h2>set &lt;b&gt; `x` a\\b *</h2>", out)

    def test_figures_are_inlined(self):
        tmp = tempfile.mkdtemp(prefix="simtune-html-")
        try:
            os.makedirs(os.path.join(tmp, "figures"))
            write(os.path.join(tmp, "figures", "a.svg"),
                  "<?xml version=\"1.0\"?>\n<!DOCTYPE svg>\n<svg id=\"s\"></svg>\n")
            with open(os.path.join(tmp, "figures", "b.png"), "wb") as f:
                f.write(b"\x89PNG\r\n\x1a\n")
            out = html_report.markdown_to_html("![a](figures/a.png)\n\n![b](figures/b.png)\n\n"
                                               "![c](figures/c.png)", tmp)
            self.assertIn("<div class=\"figure\"><svg id=\"s\"></svg>", out)
            self.assertNotIn("<?xml", out)
            self.assertIn("src=\"data:image/png;base64,iVBORw0KGgo=\"", out)
            self.assertIn("figure figures/c.png is missing", out)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


@unittest.skipUnless(THREE_INSTALLED, "libjs-three is not installed")
class Page(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="simtune-html-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_page_is_self_contained_and_scripts_cannot_be_closed_by_data(self):
        traces = {"</script><b>": synthetic_trace(2.0, 0.01, Episodes.CHANNELS, 0.0)}
        episode = html_report.build_episode("e", {"model": STUDY_URDF}, traces, {}, ["#123456"],
                                            [], [], [])
        path, problems = html_report.write_html(self.tmp, "t <1>", "# t\n\nbody text\n",
                                                [episode], ["a note"])
        self.assertEqual(problems, [])
        with open(path, encoding="utf-8") as f:
            page = f.read()
        self.assertNotRegex(page, r"<(script|img|link|iframe)[^>]*\s(src|href)=\"(?!data:)")
        self.assertIn("default-src 'none'", page)  # the page may load nothing, by policy
        self.assertEqual(page.count("<script"), page.count("</script>"))
        self.assertEqual(page.count("</script>"), 4)  # data, three.js, OrbitControls, replay
        data = re.search(r"<script type=\"application/json\" id=\"simtune-replay-data\">(.*?)"
                         r"</script>", page, re.S).group(1)
        self.assertEqual(json.loads(data)["episodes"][0]["sets"][0]["name"], "</script><b>")
        self.assertIn("<title>t &lt;1&gt;</title>", page)
        self.assertIn("<p>body text</p>", page)
        self.assertIn("<li>a note</li>", page)

    def test_missing_three_js_writes_the_page_without_the_replay_and_says_why(self):
        episode = html_report.build_episode(
            "e", {"model": STUDY_URDF}, {"a": synthetic_trace(1.0, 0.01, Episodes.CHANNELS, 0)},
            {}, ["#000"], [], [], [])
        os.environ["SIMTUNE_THREE_JS_DIR"] = self.tmp
        try:
            path, problems = html_report.write_html(self.tmp, "t", "# t\n", [episode], [])
        finally:
            del os.environ["SIMTUNE_THREE_JS_DIR"]
        self.assertEqual(len(problems), 1)
        self.assertRegex(problems[0], r"3D replay skipped: cannot read .*three\.min\.js .*"
                                      r"install libjs-three")
        with open(path, encoding="utf-8") as f:
            self.assertIn("install libjs-three", f.read())

    def test_report_script_exit_code_1_when_the_replay_cannot_be_drawn(self):
        run_dir = os.path.join(self.tmp, "run")
        os.makedirs(os.path.join(run_dir, "traces"))
        trace = synthetic_trace(1.0, 0.01, Episodes.CHANNELS, 0)
        header = list(trace)
        rows = zip(*(trace[h] for h in header))
        write(os.path.join(run_dir, "traces", "compare_a.csv"),
              ",".join(header) + "\n" + "\n".join(",".join(repr(v) for v in r) for r in rows))
        write(os.path.join(run_dir, "summary.json"), json.dumps(
            {"kind": "run", "name": "x", "plant": {"parameters": {"model": STUDY_URDF}},
             "stages": [{"index": 0, "stage": "compare", "controllers": ["a"]}],
             "compare": {"a": {"ok": True, "cost": 1.0, "metrics": {}}}}))
        env = dict(os.environ, SIMTUNE_THREE_JS_DIR=self.tmp, MPLBACKEND="Agg")
        script = os.path.join(REPORT_DIR, "simtune_report.py")
        result = subprocess.run([sys.executable, script, run_dir, "--formats", "svg"], env=env,
                                capture_output=True, text=True, timeout=300)
        self.assertEqual(result.returncode, 1, result.stderr)
        self.assertIn("3D replay skipped", result.stderr)
        self.assertTrue(os.path.isfile(os.path.join(run_dir, "report.html")))
        env.pop("SIMTUNE_THREE_JS_DIR")
        result = subprocess.run([sys.executable, script, run_dir, "--formats", "svg"], env=env,
                                capture_output=True, text=True, timeout=300)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn(os.path.join(run_dir, "report.html"), result.stdout)


if __name__ == "__main__":
    unittest.main()
