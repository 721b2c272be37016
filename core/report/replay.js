// simtune report: the 3D replay of recorded episodes (inlined into report.html by html_report.py,
// after three.js and its OrbitControls from Debian's libjs-three).
//
// The page data (script#simtune-replay-data) holds, per episode, the robot model parsed from the
// run's URDF (links with primitive shapes, joints in tree order with origin, axis and type) and
// per controller set the trace resampled at `rate` Hz: base x, y, yaw, joint angles, references
// and tracking errors. Everything drawn is computed from those: no robot is built in here.
//
// Test hook: window.simtuneReplay (load(i), seek(t), state()) and window.simtuneReplayReady.
(function () {
  "use strict";

  const SPEEDS = [0.1, 0.25, 0.5, 1, 2, 4];
  const Z_UP = new THREE.Vector3(0, 0, 1);
  const CAMERA_TARGET_HEIGHT = 0.7; // m above the base origin: about the arm's shoulder

  const data = JSON.parse(document.getElementById("simtune-replay-data").textContent);

  function element(tag, attributes, parent, text) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attributes || {})) e.setAttribute(k, v);
    if (text !== undefined) e.textContent = text;
    if (parent) parent.appendChild(e);
    return e;
  }

  // URDF rpy is a fixed-axis roll, pitch, yaw: R = Rz(yaw) Ry(pitch) Rx(roll), which is three's
  // Euler order "ZYX".
  function rpyQuaternion(rpy) {
    return new THREE.Quaternion().setFromEuler(new THREE.Euler(rpy[0], rpy[1], rpy[2], "ZYX"));
  }

  function shapeMesh(shape, material) {
    let geometry;
    if (shape.type === "box") {
      geometry = new THREE.BoxBufferGeometry(shape.size[0], shape.size[1], shape.size[2]);
    } else if (shape.type === "cylinder") {
      geometry = new THREE.CylinderBufferGeometry(shape.radius, shape.radius, shape.length, 32);
      geometry.rotateX(Math.PI / 2); // three's cylinder runs along y, URDF's along z
    } else {
      geometry = new THREE.SphereBufferGeometry(shape.radius, 24, 16);
    }
    const mesh = new THREE.Mesh(geometry, material);
    mesh.position.fromArray(shape.xyz);
    mesh.quaternion.copy(rpyQuaternion(shape.rpy));
    return mesh;
  }

  // The robot as a three.js scene graph: link groups, each joint an origin group (fixed) with a
  // motion group (the joint's rotation about its axis) holding the child link.
  function buildRobot(model, materialForLink) {
    const links = {};
    const motions = {};
    const root = new THREE.Group();
    links[model.root] = root;
    const addShapes = (link, group, index) => {
      for (const shape of model.links[link] || []) group.add(shapeMesh(shape, materialForLink(index)));
    };
    addShapes(model.root, root, 0);
    model.joints.forEach((joint, index) => {
      const origin = new THREE.Group();
      origin.position.fromArray(joint.xyz);
      origin.quaternion.copy(rpyQuaternion(joint.rpy));
      const motion = new THREE.Group();
      const link = new THREE.Group();
      links[joint.parent].add(origin);
      origin.add(motion);
      motion.add(link);
      links[joint.child] = link;
      addShapes(joint.child, link, index + 1);
      if (joint.type !== "fixed")
        motions[joint.name] = { group: motion, axis: new THREE.Vector3().fromArray(joint.axis).normalize() };
    });
    return {
      root,
      links,
      setPose(base, angles) {
        root.position.set(base.x, base.y, 0);
        root.quaternion.setFromAxisAngle(Z_UP, base.yaw);
        for (const [name, q] of Object.entries(angles))
          if (motions[name] && Number.isFinite(q)) motions[name].group.quaternion.setFromAxisAngle(motions[name].axis, q);
      },
    };
  }

  // Linear interpolation in a resampled series at fractional frame f (held after the last frame).
  function sample(series, f) {
    if (!series || series.length === 0) return 0;
    if (f <= 0) return series[0];
    const last = series.length - 1;
    if (f >= last) return series[last];
    const i = Math.floor(f);
    const a = series[i];
    const b = series[i + 1];
    if (a === null || b === null) return a === null ? b : a;
    return a + (b - a) * (f - i);
  }

  // A 1 m grid on the floor (z = 0) made of 1 m segments: a long line that passes behind the
  // camera is dropped whole by some software rasterisers (SwiftShader), a short one is not.
  function floorGrid(centre, size) {
    const points = [];
    const x0 = centre[0] - size / 2, y0 = centre[1] - size / 2;
    for (let i = 0; i <= size; ++i)
      for (let k = 0; k < size; ++k) {
        points.push(x0 + i, y0 + k, 0.001, x0 + i, y0 + k + 1, 0.001);
        points.push(x0 + k, y0 + i, 0.001, x0 + k + 1, y0 + i, 0.001);
      }
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute("position", new THREE.Float32BufferAttribute(points, 3));
    return new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ color: 0x8d96a0 }));
  }

  function formatTime(t) {
    return t.toFixed(2) + " s";
  }

  class Replay {
    constructor(host, episodes) {
      this.host = host;
      this.episodes = episodes;
      this.time = 0;
      this.playing = false;
      this.speed = 1;
      this.mode = "side";
      this.follow = true;
      this.showGhost = true;
      this.lastFrame = null;
      this.dirty = true;
      this.buildDom();
      this.renderer = new THREE.WebGLRenderer({ canvas: this.canvas, antialias: true, preserveDrawingBuffer: true });
      this.renderer.setPixelRatio(window.devicePixelRatio || 1);
      this.camera = new THREE.PerspectiveCamera(40, 1, 0.05, 500);
      this.camera.up.copy(Z_UP);
      this.controls = new THREE.OrbitControls(this.camera, this.canvas);
      this.controls.enableDamping = false;
      this.controls.addEventListener("change", () => { this.dirty = true; });
      window.addEventListener("resize", () => { this.resize(); });
      this.load(0);
      const loop = (now) => {
        if (this.playing && this.lastFrame !== null) {
          this.time += ((now - this.lastFrame) / 1000) * this.speed;
          if (this.time >= this.episode.duration) {
            this.time = this.episode.duration;
            this.setPlaying(false);
          }
          this.dirty = true;
        }
        this.lastFrame = now;
        if (this.dirty) this.update();
        requestAnimationFrame(loop);
      };
      requestAnimationFrame(loop);
    }

    buildDom() {
      const host = this.host;
      if (this.episodes.length > 1) {
        const row = element("div", { class: "replay-row" }, host);
        element("label", { for: "replay-episode" }, row, "Episode ");
        this.episodeSelect = element("select", { id: "replay-episode" }, row);
        this.episodes.forEach((e, i) => element("option", { value: String(i) }, this.episodeSelect, e.title));
        this.episodeSelect.addEventListener("change", () => this.load(Number(this.episodeSelect.value)));
      }
      this.titleLine = element("div", { class: "replay-title" }, host);
      const view = element("div", { class: "replay-view" }, host);
      this.canvas = element("canvas", { class: "replay-canvas" }, view);
      this.labels = element("div", { class: "replay-labels" }, view);

      const bar = element("div", { class: "replay-row replay-controls" }, host);
      this.playButton = element("button", { type: "button" }, bar, "Play");
      this.playButton.addEventListener("click", () => {
        if (!this.playing && this.time >= this.episode.duration) this.time = 0;
        this.setPlaying(!this.playing);
      });
      element("label", {}, bar, " speed ");
      this.speedSelect = element("select", {}, bar);
      for (const s of SPEEDS) {
        const o = element("option", { value: String(s) }, this.speedSelect, s + "\u00d7");
        if (s === 1) o.selected = true;
      }
      this.speedSelect.addEventListener("change", () => { this.speed = Number(this.speedSelect.value); });
      this.timeLabel = element("span", { class: "replay-time" }, bar);
      element("label", {}, bar, " view ");
      this.modeSelect = element("select", {}, bar);
      element("option", { value: "side" }, this.modeSelect, "side by side");
      element("option", { value: "overlay" }, this.modeSelect, "overlaid");
      this.modeSelect.addEventListener("change", () => { this.mode = this.modeSelect.value; this.updateLabels(); this.dirty = true; });
      const followLabel = element("label", {}, bar);
      this.followBox = element("input", { type: "checkbox", checked: "" }, followLabel);
      followLabel.appendChild(document.createTextNode(" follow the base"));
      this.followBox.addEventListener("change", () => { this.follow = this.followBox.checked; this.dirty = true; });
      const ghostLabel = element("label", {}, bar);
      this.ghostBox = element("input", { type: "checkbox", checked: "" }, ghostLabel);
      ghostLabel.appendChild(document.createTextNode(" reference pose (ghost)"));
      this.ghostBox.addEventListener("change", () => { this.showGhost = this.ghostBox.checked; this.dirty = true; });

      const timeline = element("div", { class: "replay-timeline" }, host);
      this.marks = element("div", { class: "replay-marks" }, timeline);
      this.slider = element("input", { type: "range", min: "0", max: "1", step: "0.02", value: "0" }, timeline);
      this.slider.addEventListener("input", () => { this.time = Number(this.slider.value); this.dirty = true; });

      this.strip = element("canvas", { class: "replay-strip" }, host);
      this.strip.addEventListener("click", (ev) => {
        const r = this.strip.getBoundingClientRect();
        const x = (ev.clientX - r.left) / r.width;
        const left = this.stripLayout.left / this.stripLayout.width;
        this.seek(((x - left) / (1 - left)) * this.episode.duration);
      });
      this.legend = element("div", { class: "replay-legend" }, host);
    }

    setPlaying(playing) {
      this.playing = playing;
      this.playButton.textContent = playing ? "Pause" : "Play";
    }

    load(index) {
      this.episode = this.episodes[index];
      const ep = this.episode;
      this.time = 0;
      this.setPlaying(false);
      this.scene = new THREE.Scene();
      this.scene.background = new THREE.Color(0xf4f6f8);
      this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8f96, 0.75));
      const sun = new THREE.DirectionalLight(0xffffff, 0.6);
      sun.position.set(3, -4, 8);
      this.scene.add(sun);

      // The floor and a 1 m grid covering every base position of the episode.
      let lo = [0, 0], hi = [0, 0];
      for (const s of ep.sets)
        for (const key of ["x", "y"]) {
          const k = key === "x" ? 0 : 1;
          for (const v of s.base[key] || []) {
            if (v === null) continue;
            lo[k] = Math.min(lo[k], v);
            hi[k] = Math.max(hi[k], v);
          }
        }
      const size = 2 * Math.ceil(Math.max(hi[0] - lo[0], hi[1] - lo[1]) / 2 + 3);
      const centre = [Math.round((lo[0] + hi[0]) / 2), Math.round((lo[1] + hi[1]) / 2)];
      // The floor is pushed back in depth so that the grid and the path on it always win.
      const floor = new THREE.Mesh(new THREE.PlaneBufferGeometry(size, size),
        new THREE.MeshLambertMaterial({ color: 0xdfe3e8, polygonOffset: true, polygonOffsetFactor: 2, polygonOffsetUnits: 2 }));
      floor.position.set(centre[0], centre[1], 0);
      this.scene.add(floor);
      this.scene.add(floorGrid(centre, size));
      // The first set's recorded base path, drawn on the floor.
      const first = ep.sets[0];
      if (first.base.x && first.base.y) {
        const points = [];
        first.base.x.forEach((x, k) => {
          const y = first.base.y[k];
          if (x !== null && y !== null) points.push(new THREE.Vector3(x, y, 0.002));
        });
        const path = new THREE.Line(new THREE.BufferGeometry().setFromPoints(points),
          new THREE.LineBasicMaterial({ color: 0x8a6d3b }));
        this.scene.add(path);
      }

      // One robot per controller set in its colour, one reference ghost per set.
      this.robots = ep.sets.map((s) => {
        const base = new THREE.Color(s.colour);
        const materials = [];
        return buildRobot(ep.model, (i) => {
          if (!materials[i % 2]) {
            const c = base.clone().offsetHSL(0, 0, i % 2 ? 0.12 : 0);
            materials[i % 2] = new THREE.MeshStandardMaterial({ color: c, roughness: 0.6, metalness: 0.1 });
          }
          return materials[i % 2];
        });
      });
      const ghostMaterial = new THREE.MeshBasicMaterial({ color: 0x5a6470, transparent: true, opacity: 0.22, depthWrite: false });
      this.ghosts = ep.sets.map(() => buildRobot(ep.model, () => ghostMaterial));
      for (const r of this.robots) this.scene.add(r.root);
      for (const g of this.ghosts) this.scene.add(g.root);

      this.slider.max = String(ep.duration);
      this.slider.step = String(1 / ep.rate);
      this.titleLine.title = ep.model.file;
      this.titleLine.textContent = ep.title + " \u2014 " + ep.model.name + " (" + ep.model.file.split("/").pop() + "), drawn on " +
        ep.sets.map((s) => s.name).join(", ") + "; the end effector is " + ep.flange + ".";
      this.buildMarks();
      this.buildLegend();
      this.updateLabels();
      this.resize();
      this.update();
      const b = this.basePose(0, 0);
      this.camera.position.set(b.x - 1.3, b.y - 1.7, 1.5);
      this.controls.target.set(b.x, b.y, CAMERA_TARGET_HEIGHT);
      this.controls.update();
      this.dirty = true;
    }

    // The scenario's events above the slider; labels go to the first row where they do not
    // overlap the previous label.
    buildMarks() {
      this.marks.textContent = "";
      const d = this.episode.duration || 1;
      const width = this.marks.clientWidth || 1000;
      const rowEnds = [];
      const events = [...this.episode.events].sort((a, b) => a.time - b.time);
      for (const e of events) {
        const m = element("div", { class: "replay-mark", title: e.label + " at " + formatTime(e.time) }, this.marks);
        m.style.left = (100 * e.time) / d + "%";
        element("span", {}, m, e.label);
        m.addEventListener("click", () => this.seek(e.time));
        const left = (width * e.time) / d;
        let row = rowEnds.findIndex((end) => end < left);
        if (row < 0) row = rowEnds.push(0) - 1;
        rowEnds[row] = left + m.offsetWidth + 6;
        m.dataset.row = String(row);
      }
      const rows = Math.max(1, rowEnds.length);
      for (const m of this.marks.children) {
        const row = Number(m.dataset.row);
        m.style.top = row * 14 + "px";
        m.style.height = (rows - row) * 14 + 4 + "px";
      }
      this.marks.style.height = rows * 14 + 4 + "px";
      this.marks.parentElement.style.paddingTop = rows * 14 + 6 + "px";
    }

    buildLegend() {
      this.legend.textContent = "";
      for (const s of this.episode.sets) {
        const item = element("span", { class: "replay-legend-item" }, this.legend);
        const swatch = element("span", { class: "replay-swatch" }, item);
        swatch.style.background = s.colour;
        let text = " " + s.name;
        if (typeof s.cost === "number") text += " (J = " + s.cost.toPrecision(4) + ")";
        if (s.failure) text += " \u2014 failed: " + s.failure;
        item.appendChild(document.createTextNode(text));
      }
      const ghost = element("span", { class: "replay-legend-item" }, this.legend);
      element("span", { class: "replay-swatch replay-ghost" }, ghost);
      ghost.appendChild(document.createTextNode(" reference pose"));
    }

    updateLabels() {
      this.labels.textContent = "";
      const sets = this.episode.sets;
      const n = this.mode === "side" ? sets.length : 1;
      this.viewLabels = [];
      for (let v = 0; v < n; ++v) {
        const l = element("div", { class: "replay-label" }, this.labels);
        l.style.left = (100 * v) / n + "%";
        l.style.width = 100 / n + "%";
        if (this.mode === "side") l.style.color = sets[v].colour;
        this.viewLabels.push(l);
      }
      this.updateLabelText();
    }

    // A set whose episode ended early (a failed trial) holds its last pose; its label says so.
    updateLabelText() {
      const sets = this.episode.sets;
      const text = (s) => {
        const end = s.t0 + (s.frames - 1) / this.episode.rate;
        return s.failure && this.time > end + 1e-9 ? s.name + " \u2014 ended at " + formatTime(end) + " (" + s.failure + ")" : s.name;
      };
      if (this.mode === "side") this.viewLabels.forEach((l, v) => { l.textContent = text(sets[v]); });
      else this.viewLabels[0].textContent = sets.map(text).join(" + ");
    }

    resize() {
      const width = Math.max(200, this.canvas.clientWidth);
      const height = Math.max(150, this.canvas.clientHeight);
      this.renderer.setSize(width, height, false);
      this.drawStripBackground();
      this.dirty = true;
    }

    frameOf(set, t) {
      return Math.max(0, (t - set.t0) * this.episode.rate);
    }

    basePose(setIndex, t) {
      const s = this.episode.sets[setIndex];
      const f = this.frameOf(s, t);
      return { x: sample(s.base.x, f), y: sample(s.base.y, f), yaw: sample(s.base.yaw, f) };
    }

    angles(set, key, t) {
      const f = this.frameOf(set, t);
      const out = {};
      for (const ch of this.episode.channels) if (set[key][ch]) out[ch] = sample(set[key][ch], f);
      return out;
    }

    update() {
      const ep = this.episode;
      this.time = Math.min(Math.max(this.time, 0), ep.duration);
      ep.sets.forEach((s, i) => {
        const base = this.basePose(i, this.time);
        this.robots[i].setPose(base, this.angles(s, "q", this.time));
        this.ghosts[i].setPose(base, this.angles(s, "q_ref", this.time));
      });
      if (this.follow) {
        const b = this.basePose(0, this.time);
        const target = new THREE.Vector3(b.x, b.y, CAMERA_TARGET_HEIGHT);
        this.camera.position.add(target.clone().sub(this.controls.target));
        this.controls.target.copy(target);
        this.controls.update();
      }
      this.updateLabelText();
      this.slider.value = String(this.time);
      this.timeLabel.textContent = " " + formatTime(this.time) + " / " + formatTime(ep.duration) + " ";
      this.render();
      this.drawStripCursor();
      this.dirty = false;
    }

    render() {
      const sets = this.episode.sets;
      const size = this.renderer.getSize(new THREE.Vector2());
      const views = this.mode === "side" ? sets.length : 1;
      this.renderer.setScissorTest(true);
      for (let v = 0; v < views; ++v) {
        const x0 = Math.floor((v * size.x) / views);
        const x1 = Math.floor(((v + 1) * size.x) / views);
        this.renderer.setViewport(x0, 0, x1 - x0, size.y);
        this.renderer.setScissor(x0, 0, x1 - x0, size.y);
        this.camera.aspect = (x1 - x0) / size.y;
        this.camera.updateProjectionMatrix();
        // Side by side, each view follows its own set's base (they part when a set's episode
        // ended early): the shared camera is shifted by that base's offset from the first.
        const shift = new THREE.Vector3();
        if (this.follow && this.mode === "side" && v > 0) {
          const a = this.basePose(0, this.time), b = this.basePose(v, this.time);
          shift.set(b.x - a.x, b.y - a.y, 0);
        }
        this.camera.position.add(shift);
        this.camera.updateMatrixWorld();
        sets.forEach((s, i) => {
          this.robots[i].root.visible = this.mode === "overlay" || i === v;
          // Overlaid, one ghost: the sets share the scenario's reference.
          this.ghosts[i].root.visible = this.showGhost && (this.mode === "overlay" ? i === 0 : i === v);
        });
        this.renderer.render(this.scene, this.camera);
        this.camera.position.sub(shift);
        this.camera.updateMatrixWorld();
      }
      this.renderer.setScissorTest(false);
    }

    // The joint-error strip chart: one row per channel, one line per set, the cursor at `time`.
    drawStripBackground() {
      const ep = this.episode;
      const ratio = window.devicePixelRatio || 1;
      const rowHeight = 46;
      const width = Math.max(300, this.strip.clientWidth);
      const height = rowHeight * ep.channels.length + 22;
      this.strip.style.height = height + "px";
      this.strip.width = Math.round(width * ratio);
      this.strip.height = Math.round(height * ratio);
      const left = 128;
      this.stripLayout = { left, width, height, rowHeight };
      const g = document.createElement("canvas");
      g.width = this.strip.width;
      g.height = this.strip.height;
      const c = g.getContext("2d");
      c.scale(ratio, ratio);
      c.fillStyle = "#ffffff";
      c.fillRect(0, 0, width, height);
      const xOf = (t) => left + ((width - left - 8) * t) / (ep.duration || 1);
      c.font = "11px sans-serif";
      ep.channels.forEach((ch, row) => {
        const top = row * rowHeight + 4;
        const mid = top + (rowHeight - 8) / 2;
        let peak = 1e-6;
        for (const s of ep.sets)
          for (const key of ["error_min", "error_max"])
            for (const v of s[key][ch] || []) if (v !== null) peak = Math.max(peak, Math.abs(v));
        const yOf = (v) => mid - ((rowHeight - 10) / 2) * (v / peak);
        c.strokeStyle = "#d0d4da";
        c.strokeRect(left, top, width - left - 8, rowHeight - 8);
        c.beginPath();
        c.moveTo(left, mid);
        c.lineTo(width - 8, mid);
        c.stroke();
        c.fillStyle = "#333";
        c.fillText(ch, 4, mid - 2);
        c.fillStyle = "#777";
        c.fillText("\u00b1" + peak.toPrecision(2) + " rad", 4, mid + 12);
        // Each set's error band (per frame the extremes of the recorded samples), translucent so
        // that overlapping bands stay visible.
        for (const s of ep.sets) {
          const lo = s.error_min[ch], hi = s.error_max[ch];
          if (!lo || !hi) continue;
          c.strokeStyle = s.colour;
          c.globalAlpha = 0.75;
          c.lineWidth = 1;
          c.beginPath();
          lo.forEach((v, k) => {
            if (v === null || hi[k] === null) return;
            const x = xOf((k / ep.rate) + s.t0);
            c.moveTo(x, yOf(v) + 0.5);
            c.lineTo(x, yOf(hi[k]) - 0.5);
          });
          c.stroke();
          c.globalAlpha = 1;
        }
      });
      c.setLineDash([4, 3]);
      c.strokeStyle = "#999";
      c.lineWidth = 1;
      for (const e of ep.events) {
        c.beginPath();
        c.moveTo(xOf(e.time), 2);
        c.lineTo(xOf(e.time), height - 20);
        c.stroke();
      }
      c.setLineDash([]);
      c.fillStyle = "#555";
      c.fillText("error q_ref \u2212 q", 4, height - 6);
      c.textAlign = "center";
      for (let t = 0; t <= ep.duration + 1e-9; t += ep.duration > 30 ? 10 : 5) {
        const label = t.toFixed(0) + " s";
        const half = c.measureText(label).width / 2;
        c.fillText(label, Math.min(xOf(t), width - 2 - half), height - 6);
      }
      this.stripBackground = g;
    }

    drawStripCursor() {
      if (!this.stripBackground) return;
      const c = this.strip.getContext("2d");
      const ratio = window.devicePixelRatio || 1;
      const { left, width, height } = this.stripLayout;
      c.setTransform(1, 0, 0, 1, 0, 0);
      c.drawImage(this.stripBackground, 0, 0);
      c.scale(ratio, ratio);
      const x = left + ((width - left - 8) * this.time) / (this.episode.duration || 1);
      c.strokeStyle = "#d62728";
      c.lineWidth = 1.5;
      c.beginPath();
      c.moveTo(x, 0);
      c.lineTo(x, height - 18);
      c.stroke();
    }

    // Test hook and deep link: shows time t now (rendered before it returns).
    seek(t) {
      this.time = Number(t);
      this.update();
      return this.state();
    }

    // What is drawn: per set the base pose, the joint angles, and the world position of the end
    // effector's link frame read from the scene graph that was rendered.
    state() {
      const v = new THREE.Vector3();
      return {
        episode: this.episode.title,
        time: this.time,
        mode: this.mode,
        flange_link: this.episode.flange,
        sets: this.episode.sets.map((s, i) => {
          const robot = this.robots[i];
          robot.root.updateMatrixWorld(true);
          robot.links[this.episode.flange].getWorldPosition(v);
          return { name: s.name, base: this.basePose(i, this.time), q: this.angles(s, "q", this.time), flange: [v.x, v.y, v.z] };
        }),
      };
    }
  }

  const host = document.getElementById("simtune-replay");
  window.simtuneReplay = new Replay(host, data.episodes);
  window.simtuneReplayReady = true;
})();
