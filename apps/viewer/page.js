// arcik's scene viewer (docs/viewer.md): draws the embedded result (the JSON plan_scene wrote,
// plus the "viewer" block of per-waypoint geometry) with three.js r111 (Debian's libjs-three).
// Units are the scene's millimetres, z up. What was drawn is reported on #arcik-report.
(function () {
  'use strict';

  var COLORS = {
    obstacle: 0x7f93ad, robot: 0xe8731a, start: 0x9a9a9a, runFree: 0x2ca02c, runColliding: 0xd62728,
    goal: 0xd01fc0, path: 0x1f5fd4, tendon: 0x5b3a29, capsule: 0x17becf,
    axisX: arcikView.AXES[0], axisY: arcikView.AXES[1], axisZ: arcikView.AXES[2], background: 0xffffff
  };
  var report = document.getElementById('arcik-report');
  var D = JSON.parse(document.getElementById('arcik-data').textContent);
  var V = D.viewer || {};
  var frames = V.frames || [];
  var hash = arcikView.parseHash();

  var hex = arcikView.hex, v3 = arcikView.v3, fixed = arcikView.fixed;
  var axes = arcikView.axes, tubeGroup = arcikView.tubeGroup, disposeGroup = arcikView.disposeGroup, polyline = arcikView.polyline;

  // --- renderer, camera, controls -------------------------------------------------------------
  var container = document.getElementById('view');
  var stage = arcikView.stage(container, COLORS.background);
  var renderer = stage.renderer, scene = stage.scene, camera = stage.camera, requestRender = stage.requestRender;

  var bounds = new THREE.Box3();
  function grow(p) { bounds.expandByPoint(p); }

  // --- obstacles -------------------------------------------------------------------------------
  var obstacles = D.obstacles || [], notes = [];
  var drawnObstacles = arcikView.obstacles(obstacles, COLORS.obstacle, bounds, notes);
  var obstacleGroup = drawnObstacles.group;
  scene.add(obstacleGroup);
  if (V.runs_left_out)
    notes.push('The page draws the first ' + (D.runs || []).length + ' of the ' + V.runs_in_file + ' run records in the JSON.');

  // --- the robot ------------------------------------------------------------------------------
  function capsuleGroup(capsules, opacity) {
    var group = new THREE.Group();
    var material = new THREE.MeshLambertMaterial({ color: COLORS.capsule, transparent: true, opacity: opacity, depthWrite: false });
    var cyl = new THREE.CylinderBufferGeometry(1, 1, 1, 16).rotateX(Math.PI / 2), sph = new THREE.SphereBufferGeometry(1, 16, 10);
    capsules.forEach(function (c) {
      var a = v3(c[0]), b = v3(c[1]), r = c[2], len = a.distanceTo(b);
      if (len > 1e-9) {
        var body = new THREE.Mesh(cyl, material);
        body.position.copy(a).add(b).multiplyScalar(0.5);
        body.quaternion.setFromUnitVectors(new THREE.Vector3(0, 0, 1), b.clone().sub(a).normalize());
        body.scale.set(r, r, len);
        group.add(body);
      }
      [a, b].forEach(function (p) { var s = new THREE.Mesh(sph, material); s.position.copy(p); s.scale.set(r, r, r); group.add(s); });
    });
    return group;
  }

  var startFrame = V.start;
  var startGroup = new THREE.Group();
  scene.add(startGroup);
  if (startFrame) {
    startGroup.add(tubeGroup(startFrame, new THREE.MeshLambertMaterial({ color: COLORS.start, transparent: true, opacity: 0.45, depthWrite: false })));
    startFrame.backbone.forEach(function (p) { grow(v3(p)); });
  }

  // --- IK runs (as the paper's Fig. 5: collision-free and colliding told apart) --------------------
  var runs = D.runs || [];
  var runGroup = new THREE.Group(), runFrameGroup = new THREE.Group();
  scene.add(runGroup);
  scene.add(runFrameGroup);
  var runCounts = { free: 0, colliding: 0, drawn: 0 };
  (function () {
    var segs = { free: [], colliding: [] }, tips = { free: [], colliding: [] };
    runs.forEach(function (r) {
      var kind = r.collision_free ? 'free' : 'colliding';
      runCounts[kind] += 1;
      runCounts.drawn += 1;
      tips[kind].push(r.tip[0], r.tip[1], r.tip[2]);
      grow(v3(r.tip));
      var b = r.backbone || [];
      for (var k = 1; k < b.length; ++k) segs[kind].push(b[k - 1][0], b[k - 1][1], b[k - 1][2], b[k][0], b[k][1], b[k][2]);
      b.forEach(function (p) { grow(v3(p)); });
    });
    [['free', COLORS.runFree], ['colliding', COLORS.runColliding]].forEach(function (kc) {
      var kind = kc[0];
      if (segs[kind].length) {
        var g = new THREE.BufferGeometry();
        g.setAttribute('position', new THREE.Float32BufferAttribute(segs[kind], 3));
        runGroup.add(new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: kc[1] })));
      }
      if (tips[kind].length) {
        var pg = new THREE.BufferGeometry();
        pg.setAttribute('position', new THREE.Float32BufferAttribute(tips[kind], 3));
        runGroup.add(new THREE.Points(pg, new THREE.PointsMaterial({ color: kc[1], size: 6, sizeAttenuation: false })));
      }
    });
  })();

  // --- goal -----------------------------------------------------------------------------------
  var goal = D.goal;
  var goalGroup = new THREE.Group();
  scene.add(goalGroup);
  if (goal) {
    grow(v3(goal.position));
  }

  // --- the motion -----------------------------------------------------------------------------
  var traj = D.trajectory && typeof D.trajectory === 'object' ? D.trajectory : null;
  var pathGroup = new THREE.Group();
  scene.add(pathGroup);
  if (traj && traj.waypoints && traj.waypoints.length > 1) pathGroup.add(polyline(traj.waypoints.map(function (w) { return w.tip; }), COLORS.path));
  frames.forEach(function (f) { f.backbone.forEach(function (p) { grow(v3(p)); }); });
  (D.targets || []).forEach(function (p) { grow(v3(p)); });
  // What the robot shows without a motion: the best run, else the start.
  var shownFrames = frames.length ? frames : (V.best ? [V.best] : (startFrame ? [startFrame] : []));

  if (bounds.isEmpty()) bounds.set(new THREE.Vector3(-100, -100, 0), new THREE.Vector3(100, 100, 200));
  var size = bounds.getSize(new THREE.Vector3()).length() || 100;
  var center0 = bounds.getCenter(new THREE.Vector3());
  if (goal) {
    // Drawn over everything, after the translucent obstacles (no depth test, last in the
    // transparent pass): the goal is often inside or behind an obstacle.
    var gm = new THREE.MeshBasicMaterial({ color: COLORS.goal, depthTest: false, transparent: true, opacity: 1 });
    var marker = new THREE.Mesh(new THREE.SphereBufferGeometry(Math.max(0.014 * size, goal.tolerance || 0), 20, 14), gm);
    marker.renderOrder = 10;
    marker.position.copy(v3(goal.position));
    goalGroup.add(marker);
    var len = 0.12 * size;
    if (goal.direction) goalGroup.add(new THREE.ArrowHelper(v3(goal.direction).normalize(), v3(goal.position), len, COLORS.goal, 0.25 * len, 0.12 * len));
    if (goal.rotation) goalGroup.add(axes(goal.position, goal.rotation, len, 0.45));
  }
  // Several targets (paper_experiments' line; a trajectory's waypoints): dots in the goal's colour.
  var targets = (D.targets || []).concat(traj && traj.targets && traj.targets.length > 1 ? traj.targets.slice(0, -1) : []);
  if (targets.length) {
    var tg = new THREE.BufferGeometry();
    tg.setAttribute('position', new THREE.Float32BufferAttribute([].concat.apply([], targets), 3));
    goalGroup.add(new THREE.Points(tg, new THREE.PointsMaterial({ color: COLORS.goal, size: 7, sizeAttenuation: false })));
  }

  scene.add(arcikView.basePlane(size, center0));

  var robotMaterial = new THREE.MeshPhongMaterial({ color: COLORS.robot, shininess: 30, transparent: true, opacity: 0.82 });
  var robotGroup = null, tendonGroup = null, tipFrameGroup = null, capsGroup = null, drawnTip = null;
  var current = 0;

  function drawFrame(i) {
    if (!shownFrames.length) return;
    current = Math.max(0, Math.min(shownFrames.length - 1, i));
    var f = shownFrames[current];
    [robotGroup, tendonGroup, tipFrameGroup, capsGroup].forEach(function (g) { if (g) disposeGroup(g); });
    robotGroup = tubeGroup(f, robotMaterial);
    scene.add(robotGroup);
    tendonGroup = new THREE.Group();
    (f.tendons || []).forEach(function (t) {
      if (t.length > 1) {
        var line = polyline(t, COLORS.tendon);
        line.renderOrder = 2;
        tendonGroup.add(line);
      }
    });
    tendonGroup.visible = checked('t-tendons');
    scene.add(tendonGroup);
    tipFrameGroup = axes(f.tip, f.tip_rotation, 0.08 * size, 1);
    tipFrameGroup.visible = checked('t-frames');
    scene.add(tipFrameGroup);
    capsGroup = capsuleGroup(f.capsules || [], 0.35);
    capsGroup.visible = checked('t-capsules');
    scene.add(capsGroup);
    // The tip as drawn: the end of the last tube's curve.
    var last = robotGroup.children[robotGroup.children.length - 1];
    drawnTip = last.geometry.parameters.path.getPoint(1);
    document.getElementById('scrub').value = String(current);
    showValues(f);
    updateReport();
    requestRender();
  }

  function showValues(f) {
    var label = document.getElementById('frame-label');
    if (frames.length) {
      label.textContent = 'waypoint ' + (current + 1) + ' of ' + frames.length;
    } else {
      label.textContent = V.best ? 'no planned motion: the best IK run is shown' : 'no planned motion: the start is shown';
    }
    var rows = '<table><tr><th>section</th><th>&theta; rad</th><th>&phi; rad</th><th>length mm</th></tr>';
    for (var k = 0; k < f.section_theta.length; ++k)
      rows += '<tr><td>' + (k + 1) + '</td><td>' + fixed(f.section_theta[k], 4) + '</td><td>' + fixed(f.section_phi[k], 4) +
              '</td><td>' + fixed(f.section_length[k], 2) + '</td></tr>';
    rows += '</table>';
    if (f.tendon_displacements_mm) {
      rows += '<table><tr><th>tendon</th><th>displacement mm</th></tr>';
      f.tendon_displacements_mm.forEach(function (d, t) { rows += '<tr><td>' + (t + 1) + '</td><td>' + fixed(d, 3) + '</td></tr>'; });
      rows += '</table>';
    }
    rows += '<table><tr><td>clearance</td><td>' + (f.clearance_mm === null ? 'none (nothing to collide with)' : fixed(f.clearance_mm, 3) + ' mm') +
            '</td></tr><tr><td>tip mm</td><td>' + f.tip.map(function (x) { return fixed(x, 2); }).join(', ') + '</td></tr></table>';
    document.getElementById('values').innerHTML = rows;
  }

  // --- panel, legend, toggles -----------------------------------------------------------------
  function checked(id) { var e = document.getElementById(id); return !!(e && e.checked); }
  function bindToggle(id, target) {
    var e = document.getElementById(id);
    var apply = function () { var g = typeof target === 'function' ? target() : target; if (g) g.visible = e.checked; requestRender(); };
    e.addEventListener('change', apply);
    if (hash[id.replace(/^t-/, '')] !== undefined) e.checked = hash[id.replace(/^t-/, '')] === '1';
    apply();
  }
  var s = D.summary || {};
  document.getElementById('summary').innerHTML =
      '<div>' + obstacles.length + ' obstacles, ' + (s.runs !== undefined ? s.runs : runs.length) + ' IK run(s): ' +
      runCounts.free + ' collision-free and ' + runCounts.colliding + ' colliding drawn</div>' +
      (traj ? '<div>motion: ' + traj.status + ' (' + traj.planner + '), ' + frames.length + ' waypoints, min clearance ' +
              fixed(traj.min_clearance_mm, 2) + ' mm</div>' : '<div>no planned motion in this result</div>');
  document.getElementById('notes').innerHTML = notes.map(function (n) { return '<p>' + n.replace(/</g, '&lt;') + '</p>'; }).join('');
  var legend = [
    ['obstacle', COLORS.obstacle], ['robot (backbone tube, real radius)', COLORS.robot], ['start', COLORS.start],
    ['IK run, collision-free (' + runCounts.free + ')', COLORS.runFree], ['IK run, colliding (' + runCounts.colliding + ')', COLORS.runColliding],
    ['goal' + (goal && goal.direction ? ' and its direction' : goal && goal.rotation ? ' and its orientation' : ''), COLORS.goal],
    ['planned tip path', COLORS.path], ['tendons', COLORS.tendon], ['capsule chain (collision model)', COLORS.capsule],
    ['tip frame x', COLORS.axisX], ['tip frame y', COLORS.axisY], ['tip frame z', COLORS.axisZ]];
  document.getElementById('legend').innerHTML = '<b>Legend</b>' + legend.map(function (l) {
    return '<div><i style="background:' + hex(l[1]) + '"></i>' + l[0] + '</div>';
  }).join('');

  bindToggle('t-obstacles', obstacleGroup);
  bindToggle('t-runs', runGroup);
  bindToggle('t-start', startGroup);
  bindToggle('t-path', pathGroup);
  bindToggle('t-tendons', function () { return tendonGroup; });
  bindToggle('t-frames', function () { return tipFrameGroup; });
  bindToggle('t-capsules', function () { return capsGroup; });
  bindToggle('t-run-frames', runFrameGroup);
  runs.forEach(function (r) { if (r.tip_rotation) runFrameGroup.add(axes(r.tip, r.tip_rotation, 0.04 * size, 0.8)); });

  // --- camera: fit everything, from elevation / azimuth (degrees, as matplotlib's view_init) -------
  var center = bounds.getCenter(new THREE.Vector3());
  var view = (hash.view || '22,-60').split(',').map(Number);
  function resetView() { stage.look(center, size, view); }
  document.getElementById('reset').addEventListener('click', resetView);

  // --- animation ------------------------------------------------------------------------------
  var scrub = document.getElementById('scrub'), play = document.getElementById('play');
  var playing = false, lastTime = 0, carry = 0;
  // The whole motion in about 4 s, at most 60 waypoints a second.
  var perSecond = Math.min(60, Math.max(1, frames.length / 4));
  scrub.max = String(Math.max(0, shownFrames.length - 1));
  if (frames.length < 2) document.getElementById('motion-controls').hidden = true;
  scrub.addEventListener('input', function () { setPlaying(false); drawFrame(Number(scrub.value)); });
  play.addEventListener('click', function () { setPlaying(!playing); });
  function setPlaying(on) {
    if (on && current >= frames.length - 1) drawFrame(0);
    playing = on && frames.length > 1;
    play.textContent = playing ? 'Pause' : 'Play';
    lastTime = 0;
    carry = 0;
    report.setAttribute('data-playing', playing ? '1' : '0');
    if (playing) requestAnimationFrame(tick);
  }
  function tick(t) {
    if (!playing) return;
    if (lastTime) {
      carry += (t - lastTime) / 1000 * perSecond;
      var steps = Math.floor(carry);
      if (steps > 0) {
        carry -= steps;
        drawFrame(current + steps);
        if (current >= frames.length - 1) { setPlaying(false); return; }
      }
    }
    lastTime = t;
    requestAnimationFrame(tick);
  }

  arcikView.hoverNames(stage, drawnObstacles);

  // What the page drew, for tests and readers (docs/viewer.md "What the page reports").
  function updateReport() {
    report.setAttribute('data-obstacles', String(obstacles.length));
    report.setAttribute('data-obstacle-types', JSON.stringify(arcikView.typeCounts(drawnObstacles)));
    report.setAttribute('data-mesh-triangles', String(drawnObstacles.meshTriangles));
    report.setAttribute('data-runs', String(runCounts.drawn));
    report.setAttribute('data-runs-free', String(runCounts.free));
    report.setAttribute('data-runs-colliding', String(runCounts.colliding));
    report.setAttribute('data-waypoints', String(frames.length));
    report.setAttribute('data-frame', String(current));
    report.setAttribute('data-tip', drawnTip ? [drawnTip.x, drawnTip.y, drawnTip.z].map(function (x) { return x.toFixed(4); }).join(',') : '');
    report.setAttribute('data-three', THREE.REVISION);
    report.setAttribute('data-webgl', renderer.getContext().getParameter(renderer.getContext().VERSION));
  }

  document.getElementById('about').textContent = 'Drawn with three.js r' + THREE.REVISION +
      ' (inlined: this file works offline). ' + (D.program || 'plan_scene') + ': ' + (D.command_line || '');
  stage.resize();
  resetView();
  // #frame=N (0-based), last or mid; followed when the fragment changes too.
  function frameFromHash() {
    var f = hash.frame;
    var n = f === 'last' ? shownFrames.length - 1 : f === 'mid' ? Math.floor((shownFrames.length - 1) / 2) : Number(f || 0);
    drawFrame(isFinite(n) ? n : 0);
  }
  window.addEventListener('hashchange', function () { hash = arcikView.parseHash(); frameFromHash(); });
  frameFromHash();
  updateReport();
  if (hash.play === '1') setPlaying(true);
  stage.renderNow();
  window.arcikViewer = { drawFrame: drawFrame, setPlaying: setPlaying, resetView: resetView, frames: shownFrames.length };
})();
