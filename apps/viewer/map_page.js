// arcik's workspace-map page (docs/workspace.md "The interactive page"): the map's reachable cells
// as a point cloud coloured by best error, clearance or dexterity fraction, kept or cut by a
// plane per axis; the scene's obstacles, the robot at its start and its base frame. Built on
// arcikView (view_common.js). What was drawn is reported on #arcik-report.
(function () {
  'use strict';

  var COLORS = { obstacle: 0x7f93ad, robot: 0x9a9a9a, box: 0xb0b0b0, none: 0xc8c8c8, background: 0xffffff };
  // matplotlib's viridis at 0, 1/8, ..., 1 (linear in between), as the map's PNG figures use.
  var VIRIDIS = [0x440154, 0x472d7b, 0x3b528b, 0x2c728e, 0x21918c, 0x28ae80, 0x5ec962, 0xaddc30, 0xfde725];
  var MODES = [['all', 'all'], ['le', '\u2264'], ['ge', '\u2265'], ['eq', '=']];

  var report = document.getElementById('arcik-report');
  var D = JSON.parse(document.getElementById('arcik-data').textContent);
  var V = D.viewer || {};
  var W = D.workspace;
  var hash = arcikView.parseHash();
  var v3 = arcikView.v3, fixed = arcikView.fixed, hex = arcikView.hex;

  var st = arcikView.stage(document.getElementById('view'), COLORS.background);
  var scene = st.scene;
  var bounds = new THREE.Box3(), notes = [];

  var drawnObstacles = arcikView.obstacles(D.obstacles || [], COLORS.obstacle, bounds, notes);
  scene.add(drawnObstacles.group);

  var robotGroup = new THREE.Group();
  scene.add(robotGroup);
  if (V.start) {
    robotGroup.add(arcikView.tubeGroup(V.start, new THREE.MeshLambertMaterial({ color: COLORS.robot, transparent: true, opacity: 0.7 })));
    V.start.backbone.forEach(function (p) { bounds.expandByPoint(v3(p)); });
  }

  // --- the cells -------------------------------------------------------------------------------
  // W.cells: the flat (C-order) grid indices of the cells drawn, (i * ny + k) * nz + l.
  var axes = [W.x, W.y, W.z], shape = W.shape, cells = W.cells, n = cells.length;
  var index = [new Int32Array(n), new Int32Array(n), new Int32Array(n)];
  for (var c = 0; c < n; ++c) {
    var j = cells[c];
    index[2][c] = j % shape[2];
    index[1][c] = Math.floor(j / shape[2]) % shape[1];
    index[0][c] = Math.floor(j / (shape[1] * shape[2]));
  }
  var half = W.step.map(function (s) { return 0.5 * s; });
  var gridBox = new THREE.Box3(new THREE.Vector3(W.x[0] - half[0], W.y[0] - half[1], W.z[0] - half[2]),
                               new THREE.Vector3(W.x[shape[0] - 1] + half[0], W.y[shape[1] - 1] + half[1], W.z[shape[2] - 1] + half[2]));
  var boxHelper = new THREE.Box3Helper(gridBox, COLORS.box);
  scene.add(boxHelper);
  var cellBox = new THREE.Box3();
  for (c = 0; c < n; ++c) cellBox.expandByPoint(new THREE.Vector3(W.x[index[0][c]], W.y[index[1][c]], W.z[index[2][c]]));
  bounds.union(cellBox.isEmpty() ? gridBox : cellBox);

  // Colour schemes: what the map has (error always; clearance in a scene; fraction in a dexterity map).
  function range(values, lo) {
    var a = Infinity, b = -Infinity;
    values.forEach(function (v) { if (v !== null) { a = Math.min(a, v); b = Math.max(b, v); } });
    if (!isFinite(a)) { a = 0; b = 1; }
    if (lo !== undefined) a = Math.min(a, lo);
    return [a, b > a ? b : a + 1];
  }
  var schemes = [];
  schemes.push({ key: 'error_mm', label: 'best position error (mm)', values: W.values.error_mm, range: [0, W.tolerance_mm] });
  if (W.values.clearance_mm) schemes.push({ key: 'clearance_mm', label: 'clearance (mm)', values: W.values.clearance_mm, range: range(W.values.clearance_mm, 0) });
  if (W.values.fraction) {
    // Small fractions stay visible: the scale ends at the largest fraction (as the slice figures).
    var top = range(W.values.fraction, 0)[1];
    schemes.push({ key: 'fraction', label: 'fraction of ' + W.directions + ' directions reached', values: W.values.fraction,
                   range: [0, top > 0 && top <= 1 ? top : 1] });
  }
  var schemeByKey = {};
  schemes.forEach(function (s) { schemeByKey[s.key] = s; });
  var colourBy = document.getElementById('colour-by');
  schemes.forEach(function (s) { var o = document.createElement('option'); o.value = s.key; o.textContent = s.label; colourBy.appendChild(o); });
  colourBy.value = schemeByKey[hash.colour] ? hash.colour : schemes[schemes.length - 1].key;

  function viridis(t, out) {
    t = Math.max(0, Math.min(1, t)) * (VIRIDIS.length - 1);
    var k = Math.min(VIRIDIS.length - 2, Math.floor(t)), f = t - k, a = VIRIDIS[k], b = VIRIDIS[k + 1];
    out[0] = (((a >> 16) & 255) * (1 - f) + ((b >> 16) & 255) * f) / 255;
    out[1] = (((a >> 8) & 255) * (1 - f) + ((b >> 8) & 255) * f) / 255;
    out[2] = ((a & 255) * (1 - f) + (b & 255) * f) / 255;
  }
  var none = [((COLORS.none >> 16) & 255) / 255, ((COLORS.none >> 8) & 255) / 255, (COLORS.none & 255) / 255];

  var positions = new Float32Array(3 * Math.max(1, n)), colours = new Float32Array(3 * Math.max(1, n));
  var geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  geometry.setAttribute('color', new THREE.BufferAttribute(colours, 3));
  // Points in world units (a fraction of the drawn cell spacing), shaded by nothing: square dots.
  var spacing = Math.min.apply(null, W.step) * W.stride;
  var material = new THREE.PointsMaterial({ size: 0.8 * spacing, sizeAttenuation: true, vertexColors: THREE.VertexColors });
  var cloud = new THREE.Points(geometry, material);
  cloud.frustumCulled = false;
  scene.add(cloud);

  // --- slices ----------------------------------------------------------------------------------
  var names = ['x', 'y', 'z'], mode = [], plane = [];
  names.forEach(function (a, k) {
    var select = document.getElementById('mode-' + a), slider = document.getElementById('plane-' + a);
    MODES.forEach(function (m) { var o = document.createElement('option'); o.value = m[0]; o.textContent = m[1]; select.appendChild(o); });
    slider.max = String(shape[k] - 1);
    slider.value = String(Math.floor((shape[k] - 1) / 2));
    // #y=eq:12 : mode and plane index from the fragment.
    var h = (hash[a] || '').split(':');
    if (MODES.some(function (m) { return m[0] === h[0]; })) select.value = h[0];
    if (h.length > 1 && isFinite(Number(h[1]))) slider.value = String(Number(h[1]));
    mode.push(select.value);
    plane.push(Number(slider.value));
    select.addEventListener('change', function () { mode[k] = select.value; update(); });
    slider.addEventListener('input', function () { plane[k] = Number(slider.value); update(); });
  });
  var freeOnly = document.getElementById('t-free-only');
  if (!W.in_scene) document.getElementById('free-only-label').hidden = true;
  freeOnly.addEventListener('change', update);

  function kept(c) {
    for (var k = 0; k < 3; ++k) {
      var i = index[k][c], p = plane[k], m = mode[k];
      if ((m === 'le' && i > p) || (m === 'ge' && i < p) || (m === 'eq' && i !== p)) return false;
    }
    return !(freeOnly.checked && W.collision_free && !W.collision_free[c]);
  }
  var visible = 0;
  function update() {
    var s = schemeByKey[colourBy.value], lo = s.range[0], span = s.range[1] - s.range[0], rgb = [0, 0, 0];
    visible = 0;
    for (var c = 0; c < n; ++c) {
      if (!kept(c)) continue;
      positions[3 * visible] = W.x[index[0][c]];
      positions[3 * visible + 1] = W.y[index[1][c]];
      positions[3 * visible + 2] = W.z[index[2][c]];
      var v = s.values[c];
      if (v === null) { rgb[0] = none[0]; rgb[1] = none[1]; rgb[2] = none[2]; } else viridis((v - lo) / span, rgb);
      colours[3 * visible] = rgb[0]; colours[3 * visible + 1] = rgb[1]; colours[3 * visible + 2] = rgb[2];
      visible += 1;
    }
    geometry.setDrawRange(0, visible);
    geometry.attributes.position.needsUpdate = true;
    geometry.attributes.color.needsUpdate = true;
    names.forEach(function (a, k) {
      document.getElementById('at-' + a).textContent = mode[k] === 'all' ? '' : fixed(axes[k][plane[k]], 1) + ' mm';
      document.getElementById('plane-' + a).disabled = mode[k] === 'all';
    });
    document.getElementById('visible-label').textContent = visible + ' of ' + n + ' drawn cells shown';
    colourBar(s);
    updateReport();
    st.requestRender();
  }

  function colourBar(s) {
    var canvas = document.getElementById('colour-bar'), g = canvas.getContext('2d'), rgb = [0, 0, 0];
    for (var x = 0; x < canvas.width; ++x) {
      viridis(x / (canvas.width - 1), rgb);
      g.fillStyle = 'rgb(' + Math.round(255 * rgb[0]) + ',' + Math.round(255 * rgb[1]) + ',' + Math.round(255 * rgb[2]) + ')';
      g.fillRect(x, 0, 1, canvas.height);
    }
    var digits = s.range[1] - s.range[0] < 1 ? 3 : 1, ticks = [];
    for (var t = 0; t <= 4; ++t) ticks.push('<span>' + fixed(s.range[0] + t / 4 * (s.range[1] - s.range[0]), digits) + '</span>');
    document.getElementById('colour-ticks').innerHTML = ticks.join('');
  }

  // --- panel -----------------------------------------------------------------------------------
  var size = bounds.getSize(new THREE.Vector3()).length() || 100;
  var center = bounds.getCenter(new THREE.Vector3());
  scene.add(arcikView.basePlane(size, center));
  var base = W.base;  // the robot's base pose, 4 x 4 by rows
  var baseGroup = arcikView.axes([base[0][3], base[1][3], base[2][3]], base, 0.12 * size, 1);
  scene.add(baseGroup);

  function ordinal(k) {
    var t = k % 100;
    return k + (t >= 11 && t <= 13 ? 'th' : (['th', 'st', 'nd', 'rd'][k % 10] || 'th'));
  }
  if (W.stride > 1)
    notes.push('Drawn: ' + n + ' of the ' + W.shown_from + ' cells, every ' + ordinal(W.stride) + ' cell along each axis ' +
               '(the page draws at most ' + W.max_points + ' points; the .npz holds every cell).');
  if (W.partial) notes.push('Partial map (interrupted): ' + W.complete_cells + ' of ' + W.cells_total + ' cells were computed.');
  var kind = (W.in_scene ? 'collision-aware ' : '') + (W.values.fraction ? 'dexterity' : 'reachability') + ' map';
  var lines = ['<div>' + W.name + ': ' + kind + ', ' + shape.join(' x ') + ' = ' + W.cells_total + ' cells of ' +
               W.step.map(function (s) { return fixed(s, 1); }).join(' x ') + ' mm</div>',
               '<div>' + W.reachable_cells + ' reachable (' + fixed(W.reachable_volume_mm3 / 1e6, 3) + ' L, error within ' +
               W.tolerance_mm + ' mm)' + (W.in_scene ? ', ' + W.collision_free_cells + ' collision-free' : '') + '</div>'];
  if (W.dexterous_volume_mm3 !== undefined && W.dexterous_volume_mm3 !== null)
    lines.push('<div>dexterous (fraction \u2265 ' + W.threshold + '): ' + fixed(W.dexterous_volume_mm3 / 1e6, 3) + ' L</div>');
  lines.push('<div>' + (D.obstacles || []).length + ' obstacles; drawn: the ' + W.shown + ' cells</div>');
  document.getElementById('summary').innerHTML = lines.join('');
  document.getElementById('notes').innerHTML = notes.map(function (t) { return '<p>' + t.replace(/</g, '&lt;') + '</p>'; }).join('');
  var legend = [['obstacle', COLORS.obstacle], ['robot at its start', COLORS.robot], ['grid box', COLORS.box],
                ['base frame x', arcikView.AXES[0]], ['base frame y', arcikView.AXES[1]], ['base frame z', arcikView.AXES[2]]];
  if (W.values.fraction) legend.push(['no direction measured (not collision-free)', COLORS.none]);
  document.getElementById('legend').innerHTML = '<b>Legend</b>' + legend.map(function (l) {
    return '<div><i style="background:' + hex(l[1]) + '"></i>' + l[0] + '</div>';
  }).join('') + '<div>cells: the colour bar above</div>';

  function bindToggle(id, group) {
    var e = document.getElementById(id);
    var apply = function () { group.visible = e.checked; st.requestRender(); };
    e.addEventListener('change', apply);
    apply();
  }
  bindToggle('t-obstacles', drawnObstacles.group);
  bindToggle('t-robot', robotGroup);
  bindToggle('t-box', boxHelper);
  var pointSize = document.getElementById('point-size');
  pointSize.addEventListener('input', function () { material.size = Number(pointSize.value) * spacing; st.requestRender(); });
  colourBy.addEventListener('change', update);
  arcikView.hoverNames(st, drawnObstacles);

  var view = (hash.view || '22,-60').split(',').map(Number);
  function resetView() { st.look(center, size, view); }
  document.getElementById('reset').addEventListener('click', resetView);

  // What the page drew, for tests and readers (docs/workspace.md "The interactive page").
  function updateReport() {
    report.setAttribute('data-cells', String(W.cells_total));
    report.setAttribute('data-reachable', String(W.reachable_cells));
    report.setAttribute('data-points', String(n));
    report.setAttribute('data-visible', String(visible));
    report.setAttribute('data-stride', String(W.stride));
    report.setAttribute('data-colour', colourBy.value);
    report.setAttribute('data-slices', names.map(function (a, k) { return a + '=' + mode[k] + ':' + plane[k]; }).join(','));
    report.setAttribute('data-obstacles', String((D.obstacles || []).length));
    report.setAttribute('data-obstacle-types', JSON.stringify(arcikView.typeCounts(drawnObstacles)));
    report.setAttribute('data-three', THREE.REVISION);
  }

  document.getElementById('about').textContent = 'Drawn with three.js r' + THREE.REVISION +
      ' (inlined: this file works offline). ' + (W.command_line || '');
  st.resize();
  resetView();
  update();
  st.renderNow();
  // For tests and the console: set a plane (axis 'x' | 'y' | 'z', mode 'all' | 'le' | 'ge' | 'eq',
  // the plane's cell index) or the colour, and read how many cells are shown.
  window.arcikMap = {
    setSlice: function (axis, m, i) {
      var k = names.indexOf(axis);
      document.getElementById('mode-' + axis).value = m;
      document.getElementById('plane-' + axis).value = String(i);
      mode[k] = m;
      plane[k] = Number(document.getElementById('plane-' + axis).value);
      update();
      return visible;
    },
    setColour: function (key) { colourBy.value = key; update(); return colourBy.value; },
    visible: function () { return visible; }
  };
})();
