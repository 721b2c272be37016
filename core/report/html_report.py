"""report.html: the report as one self-contained page, with a 3D replay of the recorded episodes.

The page holds what report.md holds (its tables, and the figures inlined as SVG, or as PNG data
when no SVG was drawn) and, for every recorded episode (a run's compare stage; each case a bench
recorded traces for), a replay drawn with three.js from Debian's libjs-three package, inlined into
the page: nothing is fetched when it is opened, from disk or anywhere else.

The replay is built from the run's own model, not from numbers of the study's robot:

- the URDF named by the plant's `model` parameter is parsed here (links, joints, origins, axes and
  the box / cylinder / sphere geometry of each link's visual elements, or of its collision
  elements when it has no primitive visual); the page rebuilds the kinematic tree from it, so any
  URDF the plant accepts replays;
- the root link is placed on the trace's `base_x`, `base_y`, `base_yaw` (when the plant records
  them), each channel (a URDF joint name) on its true angle `q_true.<joint>` when recorded, else
  on the measured `<joint>.q`; the reference pose `<joint>.q_ref` is drawn as a translucent ghost;
- the link whose inertial and shape the plant replaces (`payload.link`) is drawn as the plant's
  box: `payload.size` edges centred on `payload.com`.

Traces are resampled for the page at REPLAY_RATE_HZ (the recorded sample nearest each 20 ms
instant; the page interpolates linearly between them; the tracking error keeps each 20 ms bin's
minimum and maximum) and rounded to 1e-5 (rad, m), which keeps a 25 s episode of two controller
sets near 0.5 MB of page data.
"""

import base64
import bisect
import html
import json
import math
import os
import re
import xml.parsers.expat

REPLAY_RATE_HZ = 50.0
DECIMALS = 5
HERE = os.path.dirname(os.path.abspath(__file__))
# Debian's libjs-three (scripts/setup.sh); SIMTUNE_THREE_JS_DIR points elsewhere on other systems.
THREE_JS_DIR = "/usr/share/javascript/three"
THREE_JS_FILES = ("build/three.min.js", "examples/js/controls/OrbitControls.js")
SUPPORTED_JOINT_TYPES = ("revolute", "continuous", "fixed")


class ModelError(Exception):
    """The URDF cannot be drawn: the message names the file, the line and what is wrong."""


# ----------------------------------------------------------------------------------------------
# URDF


def _parse_xml_with_lines(path):
    """The XML file as nested dicts {tag, attrib, children, line}; expat keeps line numbers
    (ElementTree does not)."""
    root = {"tag": None, "attrib": {}, "children": [], "line": 0}
    stack = [root]
    parser = xml.parsers.expat.ParserCreate()

    def start(tag, attrib):
        node = {"tag": tag, "attrib": attrib, "children": [], "line": parser.CurrentLineNumber}
        stack[-1]["children"].append(node)
        stack.append(node)

    def end(_tag):
        stack.pop()

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    try:
        with open(path, "rb") as f:
            parser.ParseFile(f)
    except OSError as e:
        raise ModelError(f"cannot read the model '{path}': {e.strerror}") from None
    except xml.parsers.expat.ExpatError as e:
        raise ModelError(f"{path}:{e.lineno}:{e.offset + 1}: invalid XML: "
                         f"{xml.parsers.expat.ErrorString(e.code)}") from None
    if not root["children"]:
        raise ModelError(f"{path}: no XML element")
    return root["children"][0]


def _children(node, tag):
    return [c for c in node["children"] if c["tag"] == tag]


def _numbers(path, node, key, count, default):
    text = node["attrib"].get(key)
    if text is None:
        return list(default)
    try:
        values = [float(v) for v in text.split()]
    except ValueError:
        values = []
    if len(values) != count or not all(math.isfinite(v) for v in values):
        raise ModelError(f"{path}:{node['line']}: <{node['tag']} {key}=\"{text}\">: expected "
                         f"{count} finite number{'s' if count > 1 else ''}")
    return values


def _origin(path, node):
    origins = _children(node, "origin")
    if not origins:
        return [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
    return (_numbers(path, origins[0], "xyz", 3, (0, 0, 0)),
            _numbers(path, origins[0], "rpy", 3, (0, 0, 0)))


def _shape(path, element):
    """A visual or collision element's primitive shape, or the name of an unsupported geometry."""
    geometries = _children(element, "geometry")
    if not geometries or not geometries[0]["children"]:
        raise ModelError(f"{path}:{element['line']}: <{element['tag']}> has no geometry")
    g = geometries[0]["children"][0]
    xyz, rpy = _origin(path, element)
    shape = {"xyz": xyz, "rpy": rpy}
    if g["tag"] == "box":
        shape.update(type="box", size=_numbers(path, g, "size", 3, ()))
    elif g["tag"] == "cylinder":
        shape.update(type="cylinder", radius=_numbers(path, g, "radius", 1, ())[0],
                     length=_numbers(path, g, "length", 1, ())[0])
    elif g["tag"] == "sphere":
        shape.update(type="sphere", radius=_numbers(path, g, "radius", 1, ())[0])
    else:
        return g["tag"]
    return shape


def load_urdf(path):
    """The kinematic tree and primitive shapes of a URDF, in the form the page draws:
    {name, file, root, links: {link: [shape]}, joints: [joint in tree order], notes: [...]}.
    Joint: {name, type, parent, child, xyz, rpy, axis}; shape: {type, xyz, rpy, size | radius,
    length}. Raises ModelError with the file and line of what cannot be drawn."""
    robot = _parse_xml_with_lines(path)
    if robot["tag"] != "robot":
        raise ModelError(f"{path}:{robot['line']}: the root element is <{robot['tag']}>; a URDF "
                         "has <robot>")
    links, notes = {}, []
    for link in _children(robot, "link"):
        name = link["attrib"].get("name")
        if not name:
            raise ModelError(f"{path}:{link['line']}: <link> without a name")
        shapes = {"visual": [], "collision": []}
        for kind in shapes:
            for element in _children(link, kind):
                shape = _shape(path, element)
                if isinstance(shape, str):
                    notes.append(f"{path}:{element['line']}: link '{name}': {kind} <{shape}> is "
                                 "not drawn (the replay draws boxes, cylinders and spheres)")
                else:
                    shapes[kind].append(shape)
        # The visual geometry when there is one; the collision shapes otherwise.
        links[name] = shapes["visual"] or shapes["collision"]
    joints, children = {}, set()
    for joint in _children(robot, "joint"):
        name, kind = joint["attrib"].get("name"), joint["attrib"].get("type")
        where = f"{path}:{joint['line']}: joint '{name}'"
        if not name:
            raise ModelError(f"{path}:{joint['line']}: <joint> without a name")
        if kind not in SUPPORTED_JOINT_TYPES:
            raise ModelError(f"{where} has type '{kind}'; the replay supports "
                             f"{', '.join(SUPPORTED_JOINT_TYPES)} (as the plant does)")
        ends = {}
        for end in ("parent", "child"):
            nodes = _children(joint, end)
            ends[end] = nodes[0]["attrib"].get("link") if nodes else None
            if ends[end] not in links:
                raise ModelError(f"{where}: {end} link '{ends[end]}' is not a <link> of the file")
        if ends["child"] in children:
            raise ModelError(f"{where}: link '{ends['child']}' is the child of two joints")
        children.add(ends["child"])
        xyz, rpy = _origin(path, joint)
        axis_nodes = _children(joint, "axis")
        axis = _numbers(path, axis_nodes[0], "xyz", 3, (1, 0, 0)) if axis_nodes else [1.0, 0, 0]
        if kind != "fixed" and math.hypot(*axis) < 1e-12:
            raise ModelError(f"{where}: axis is zero")
        joints[name] = {"name": name, "type": kind, "parent": ends["parent"],
                        "child": ends["child"], "xyz": xyz, "rpy": rpy, "axis": axis}
    roots = [name for name in links if name not in children]
    if len(roots) != 1:
        raise ModelError(f"{path}: expected one root link (a link that is no joint's child), "
                         f"found {len(roots)}: {', '.join(roots) or 'none (a cycle)'}")
    # Tree order (depth first from the root, file order among siblings): every joint after the
    # joint that moves its parent link.
    by_parent = {}
    for j in joints.values():
        by_parent.setdefault(j["parent"], []).append(j)
    tree = []

    def visit(link):  # terminates: every link is the child of at most one joint
        for j in by_parent.get(link, []):
            tree.append(j)
            visit(j["child"])

    visit(roots[0])
    if len(tree) != len(joints):
        stray = sorted(set(joints) - {j["name"] for j in tree})
        raise ModelError(f"{path}: joints not connected to the root link '{roots[0]}' (a "
                         f"cycle): {', '.join(stray)}")
    return {"name": robot["attrib"].get("name", ""), "file": path, "root": roots[0],
            "links": links, "joints": tree, "notes": notes}


def apply_payload(model, plant_parameters):
    """Draws the payload link as the plant builds it: a `payload.size` box centred on
    `payload.com`, replacing the URDF's shapes of `payload.link` (no box when an edge is 0)."""
    link = plant_parameters.get("payload.link")
    size, com = plant_parameters.get("payload.size"), plant_parameters.get("payload.com")
    if not isinstance(link, str) or link not in model["links"]:
        return
    if not (isinstance(size, list) and len(size) == 3 and isinstance(com, list) and len(com) == 3):
        return
    model["links"][link] = ([{"type": "box", "size": size, "xyz": com, "rpy": [0.0, 0.0, 0.0]}]
                            if all(s > 0 for s in size) else [])


def flange_link(model, channels):
    """The end effector: the child link of the deepest actuated joint (the last in tree order
    among equals), i.e. the UR5's wrist_3_link (its flange frame)."""
    depth = {model["root"]: 0}
    best, best_depth = None, -1
    for j in model["joints"]:
        depth[j["child"]] = depth[j["parent"]] + 1
        if j["name"] in channels and depth[j["child"]] >= best_depth:
            best, best_depth = j["child"], depth[j["child"]]
    return best


# ----------------------------------------------------------------------------------------------
# Episodes


def _rounded(values):
    return [round(v, DECIMALS) if math.isfinite(v) else None for v in values]


def resample(trace, rate=REPLAY_RATE_HZ):
    """Row indices of the samples nearest to t0, t0 + 1/rate, ... up to the last sample."""
    time = trace["time"]
    if not time:
        return []
    t0, t1 = time[0], time[-1]
    rows = []
    for k in range(int(math.floor((t1 - t0) * rate + 1e-9)) + 1):
        t = t0 + k / rate
        i = bisect.bisect_left(time, t)
        if i > 0 and (i == len(time) or t - time[i - 1] <= time[i] - t):
            i -= 1
        rows.append(i)
    return rows


def episode_set(name, colour, trace, channels, result):
    """One controller set's samples for the page."""
    rows = resample(trace)

    def column(key):
        values = trace.get(key)
        return _rounded([values[i] for i in rows]) if values is not None else None

    angle_source = "q_true" if all(f"q_true.{ch}" in trace for ch in channels) else "q"
    entry = {"name": name, "colour": colour, "angles": angle_source,
             "t0": trace["time"][0] if trace["time"] else 0.0,
             "frames": len(rows), "base": {}, "q": {}, "q_ref": {}, "error_min": {},
             "error_max": {}}
    # Each frame's error band: the extremes of the recorded samples nearest to that frame, so
    # that chatter faster than the page's rate shows as a band instead of an aliased wave.
    bounds = [0] + [(a + b + 1) // 2 for a, b in zip(rows, rows[1:])] + \
        [rows[-1] + 1 if rows else 0]
    for key, column_name in (("x", "base_x"), ("y", "base_y"), ("yaw", "base_yaw")):
        values = column(column_name)
        if values is not None:
            entry["base"][key] = values
    for ch in channels:
        entry["q"][ch] = column(f"q_true.{ch}" if angle_source == "q_true" else f"{ch}.q")
        entry["q_ref"][ch] = column(f"{ch}.q_ref")
        # As in the tracking-error figure: q_ref - q, q as the controller measured it.
        ref, q = trace[f"{ch}.q_ref"], trace[f"{ch}.q"]
        lows, highs = [], []
        for lo, hi in zip(bounds, bounds[1:]):
            errors = [ref[i] - q[i] for i in range(lo, hi) if math.isfinite(ref[i] - q[i])]
            lows.append(min(errors) if errors else math.nan)
            highs.append(max(errors) if errors else math.nan)
        entry["error_min"][ch], entry["error_max"][ch] = _rounded(lows), _rounded(highs)
    if isinstance(result, dict):
        entry["ok"] = bool(result.get("ok", True))
        entry["cost"] = result.get("cost")
        if not entry["ok"]:
            entry["failure"] = f"{result.get('reason', '')}: {result.get('message', '')}"
    return entry


def build_episode(title, plant_parameters, traces, results, colours, events, notes, problems):
    """The page's data for one episode, or None: why goes to notes (nothing to draw) or problems
    (a model that cannot be read)."""
    if not traces:
        return None
    model_path = (plant_parameters or {}).get("model")
    if not isinstance(model_path, str) or not model_path:
        notes.append(f"{title}: no 3D replay: the plant has no URDF (no plant parameter 'model' "
                     "in the summary)")
        return None
    try:
        model = load_urdf(model_path)
    except ModelError as e:
        problems.append(f"{title}: no 3D replay: {e}")
        return None
    apply_payload(model, plant_parameters or {})
    notes.extend(model.pop("notes"))
    joint_names = {j["name"] for j in model["joints"] if j["type"] != "fixed"}
    channels = []
    for trace in traces.values():
        for name in trace:
            if name.endswith(".q") and name[:-2] + ".q_ref" in trace and name[:-2] not in channels:
                channels.append(name[:-2])
    unknown = [ch for ch in channels if ch not in joint_names]
    if unknown:
        notes.append(f"{title}: no 3D replay: trace channel{'s' if len(unknown) > 1 else ''} "
                     f"{', '.join(unknown)} {'are' if len(unknown) > 1 else 'is'} not a moving "
                     f"joint of {model_path}")
        return None
    if not all("base_x" in t and "base_y" in t and "base_yaw" in t for t in traces.values()):
        notes.append(f"{title}: the traces have no base_x, base_y, base_yaw: the root link stays "
                     "at the origin")
    sets = [episode_set(name, colours[i % len(colours)], trace,
                        [ch for ch in channels if f"{ch}.q" in trace], (results or {}).get(name))
            for i, (name, trace) in enumerate(traces.items())]
    duration = max((s["frames"] - 1) / REPLAY_RATE_HZ for s in sets)
    return {"title": title, "rate": REPLAY_RATE_HZ, "duration": duration, "model": model,
            "flange": flange_link(model, channels), "channels": channels,
            "events": [{"time": t, "label": label} for t, label in events], "sets": sets}


def run_episodes(summary, traces, colours, notes, problems):
    """The compare stage of a run: one episode, every set's traces/compare_<set>.csv."""
    plant = summary.get("plant") or {}
    names = list(traces)
    episode = build_episode("compare: " + " vs ".join(names), plant.get("parameters"), traces,
                            summary.get("compare"), colours, _events(plant.get("events")), notes,
                            problems)
    return [episode] if episode else []


def _events(items):
    return [(float(e["time"]), str(e.get("label") or "")) for e in items or []
            if isinstance(e, dict) and isinstance(e.get("time"), (int, float))]


BENCH_TRACE_INDEX = os.path.join("traces", "index.json")


def bench_episodes(run_dir, load_trace, colours, notes, problems):
    """Every case `simtune bench --traces` recorded (traces/index.json, written by the bench
    command: per case its name, plant parameters, events, and one trace file per set)."""
    path = os.path.join(run_dir, BENCH_TRACE_INDEX)
    if not os.path.isfile(path):
        notes.append(f"no {BENCH_TRACE_INDEX}: the bench recorded no traces, so there is no 3D "
                     "replay (`simtune bench --traces CASES` records them)")
        return []
    try:
        with open(path, encoding="utf-8") as f:
            index = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        problems.append(f"cannot read {path}: {e}")
        return []
    episodes = []
    for i, case in enumerate(index.get("episodes") or []):
        if not isinstance(case, dict) or not isinstance(case.get("traces"), dict):
            problems.append(f"{path}: episodes[{i}]: expected an object with 'traces'")
            continue
        title = f"case {case.get('case_index', i)}: {case.get('case', '?')}"
        traces = {}
        for set_name, file in case["traces"].items():
            try:
                traces[set_name] = load_trace(os.path.join(run_dir, "traces", file))
            except (OSError, ValueError) as e:
                problems.append(f"{title}: trace of '{set_name}' skipped: {e}")
        episode = build_episode(title, case.get("plant_parameters"), traces, case.get("results"),
                                colours, _events(case.get("events")), notes, problems)
        if episode:
            episodes.append(episode)
    return episodes


# ----------------------------------------------------------------------------------------------
# report.md -> HTML (the subset report.md uses)


def _inline(text):
    """Inline Markdown: backslash escapes, `code`, **bold**, *italic*, [text](link); everything
    else escaped for HTML."""
    out, pos = [], 0
    pattern = re.compile(r"\\([!-/:-@\[-`{-~])|`([^`]+)`|\*\*(.+?)\*\*|\*(.+?)\*|"
                         r"\[([^\]]+)\]\(([^)\s]+)\)")
    for m in pattern.finditer(text):
        out.append(html.escape(text[pos:m.start()]))
        if m.group(1) is not None:
            out.append(html.escape(m.group(1)))
        elif m.group(2) is not None:
            out.append(f"<code>{html.escape(m.group(2))}</code>")
        elif m.group(3) is not None:
            out.append(f"<strong>{_inline(m.group(3))}</strong>")
        elif m.group(4) is not None:
            out.append(f"<em>{_inline(m.group(4))}</em>")
        else:
            out.append(f"<a href=\"{html.escape(m.group(6))}\">{_inline(m.group(5))}</a>")
        pos = m.end()
    out.append(html.escape(text[pos:]))
    return "".join(out)


def _table_cells(line):
    cells = re.split(r"(?<!\\)\|", line.strip().strip("|"))
    return [c.strip() for c in cells]  # "\\|" stays escaped for _inline


def inline_figure(run_dir, target):
    """A figure of report.md as inline SVG (preferred) or a PNG data URI."""
    stem = os.path.splitext(target)[0]
    svg = os.path.join(run_dir, stem + ".svg")
    if os.path.isfile(svg):
        with open(svg, encoding="utf-8") as f:
            text = f.read()
        start = text.find("<svg")
        if start >= 0:
            return f"<div class=\"figure\">{text[start:]}</div>"
    for ext, mime in ((".png", "image/png"), (".svg", "image/svg+xml")):
        path = os.path.join(run_dir, stem + ext)
        if os.path.isfile(path):
            with open(path, "rb") as f:
                data = base64.b64encode(f.read()).decode("ascii")
            return f"<div class=\"figure\"><img alt=\"{html.escape(stem)}\" " \
                   f"src=\"data:{mime};base64,{data}\"></div>"
    return f"<p class=\"missing\">figure {html.escape(target)} is missing</p>"


# Lines report.md writes as HTML (its <details> blocks), and lines that start a block.
RAW_HTML = re.compile(r"</?(details|summary)\b")
BLOCK_START = re.compile(r"#{1,6}\s|\||```|- |!\[|</?(details|summary)\b")


def markdown_to_html(text, run_dir):
    """report.md's Markdown (headings, tables, lists, code blocks, figures, <details> blocks,
    paragraphs) as HTML; figures inlined."""
    lines, out, i = text.split("\n"), [], 0
    while i < len(lines):
        line = lines[i]
        stripped = line.strip()
        if not stripped:
            i += 1
        elif stripped.startswith("```"):
            block, i = [], i + 1
            while i < len(lines) and not lines[i].strip().startswith("```"):
                block.append(lines[i])
                i += 1
            out.append("<pre><code>" + html.escape("\n".join(block)) + "</code></pre>")
            i += 1
        elif m := re.match(r"(#{1,6})\s+(.*)", stripped):
            level = len(m.group(1))
            out.append(f"<h{level}>{_inline(m.group(2))}</h{level}>")
            i += 1
        elif RAW_HTML.match(stripped):
            out.append(stripped)  # report.md's own collapsible blocks
            i += 1
        elif m := re.fullmatch(r"!\[[^\]]*\]\(([^)]+)\)", stripped):
            out.append(inline_figure(run_dir, m.group(1)))
            i += 1
        elif stripped.startswith("|"):
            rows = []
            while i < len(lines) and lines[i].strip().startswith("|"):
                rows.append(_table_cells(lines[i]))
                i += 1
            body = [r for r in rows[1:] if not all(re.fullmatch(r":?-+:?", c) for c in r)]
            head = "".join(f"<th>{_inline(c)}</th>" for c in rows[0])
            out.append("<table><thead><tr>" + head + "</tr></thead><tbody>" +
                       "".join("<tr>" + "".join(f"<td>{_inline(c)}</td>" for c in r) + "</tr>"
                               for r in body) + "</tbody></table>")
        elif stripped.startswith("- "):
            items = []
            while i < len(lines) and lines[i].strip().startswith("- "):
                items.append(f"<li>{_inline(lines[i].strip()[2:])}</li>")
                i += 1
            out.append("<ul>" + "".join(items) + "</ul>")
        else:
            paragraph = [stripped]
            i += 1
            while i < len(lines) and lines[i].strip() and not BLOCK_START.match(lines[i].strip()):
                paragraph.append(lines[i].strip())
                i += 1
            out.append(f"<p>{_inline(' '.join(paragraph))}</p>")
    return "\n".join(out)


# ----------------------------------------------------------------------------------------------
# The page


def three_js_sources():
    """The inlined three.js and its orbit control, or raises OSError naming what is missing."""
    directory = os.environ.get("SIMTUNE_THREE_JS_DIR") or THREE_JS_DIR
    sources = []
    for name in THREE_JS_FILES:
        path = os.path.join(directory, name)
        try:
            with open(path, encoding="utf-8") as f:
                sources.append(f.read())
        except OSError as e:
            raise OSError(f"cannot read {path} ({e.strerror}): install libjs-three "
                          "(scripts/setup.sh) or set SIMTUNE_THREE_JS_DIR") from None
    return sources


def _script(source):
    # Inline scripts end at the first "</script"; a JSON or JS text must not contain one.
    return "<script>\n" + re.sub(r"</(script)", r"<\\/\1", source, flags=re.IGNORECASE) + \
        "\n</script>"


def _finite(value):
    """`value` with every NaN or infinite float replaced by None (JSON's null)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_finite(v) for v in value]
    return value


def write_html(run_dir, title, report_markdown, episodes, notes):
    """Writes DIR/report.html; returns (path, problems). A replay that cannot be drawn (no
    three.js) is a problem; the rest of the page is still written."""
    problems = []
    # The page has its own title above the replay; report.md's first heading is that title.
    body = markdown_to_html(re.sub(r"\A# [^\n]*\n", "", report_markdown), run_dir)
    replay = ""
    if episodes:
        try:
            three, orbit = three_js_sources()
            with open(os.path.join(HERE, "replay.js"), encoding="utf-8") as f:
                replay_js = f.read()
            # JSON has no NaN or infinity: a non-finite number (a failed episode's cost) is null,
            # which the replay shows as NaN.
            data = json.dumps({"episodes": _finite(episodes)}, separators=(",", ":"),
                              allow_nan=False)
            data = data.replace("<", "\\u003c")
            replay = ("<h2 id=\"replay\">3D replay</h2>\n<div id=\"simtune-replay\"></div>\n"
                      f"<script type=\"application/json\" id=\"simtune-replay-data\">{data}"
                      "</script>\n" + _script(three) + "\n" + _script(orbit) + "\n" +
                      _script(replay_js))
        except OSError as e:
            problems.append(f"3D replay skipped: {e}")
    if notes:
        body += "\n<h2>Replay notes</h2>\n<ul>" + "".join(
            f"<li>{html.escape(n)}</li>" for n in notes) + "</ul>"
    for p in problems:
        body += f"\n<p class=\"missing\">{html.escape(p)}</p>"
    with open(os.path.join(HERE, "report_template.html"), encoding="utf-8") as f:
        template = f.read()
    parts = {"title": html.escape(title), "replay": replay, "body": body}
    page = re.sub(r"\{\{(title|replay|body)\}\}", lambda m: parts[m.group(1)], template)
    path = os.path.join(run_dir, "report.html")
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(page)
    os.replace(tmp, path)
    return path, problems
