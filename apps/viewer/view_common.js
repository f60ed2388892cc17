// What the viewer's pages share (docs/viewer.md): the three.js stage (renderer, lights, camera,
// orbit controls, rendering on demand), a scene's obstacles (instanced primitives, merged meshes,
// names on hover), backbone tubes and axes. three.js r111 (Debian's libjs-three); units are the
// scene's millimetres, z up. A page's own script comes after this one and uses `arcikView`.
var arcikView = (function () {
  'use strict';

  var AXES = [0xff2020, 0x10b010, 0x2040ff];  // x, y, z
  var INSTANCE_DETAIL_LIMIT = 1000;  // above this many spheres / capsules a type gets coarser geometry

  function hex(c) { return '#' + ('000000' + c.toString(16)).slice(-6); }
  function v3(a) { return new THREE.Vector3(a[0], a[1], a[2]); }
  function fixed(x, digits) { return (x === null || x === undefined) ? '-' : Number(x).toFixed(digits); }
  function parseHash() {
    var out = {};
    (window.location.hash || '').replace(/^#/, '').split('&').forEach(function (kv) {
      var i = kv.indexOf('=');
      if (i > 0) out[decodeURIComponent(kv.slice(0, i))] = decodeURIComponent(kv.slice(i + 1));
    });
    return out;
  }
  // A rotation given as a list of rows, as a THREE.Matrix4.
  function rotation4(r) {
    var m = new THREE.Matrix4();
    if (!r) return m;
    m.set(r[0][0], r[0][1], r[0][2], 0, r[1][0], r[1][1], r[1][2], 0, r[2][0], r[2][1], r[2][2], 0, 0, 0, 0, 1);
    return m;
  }

  // --- renderer, camera, controls, rendering on demand ------------------------------------------
  // data-rendered counts the renders on #arcik-report; data-ready is set once the first frame has
  // been composited (one animation frame after the first render).
  function stage(container, background) {
    var report = document.getElementById('arcik-report');
    var renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.setClearColor(background, 1);
    container.appendChild(renderer.domElement);
    var scene = new THREE.Scene();
    scene.add(new THREE.AmbientLight(0xffffff, 0.62));
    var sun = new THREE.DirectionalLight(0xffffff, 0.5);
    sun.position.set(1, -1.5, 2);
    scene.add(sun);
    var camera = new THREE.PerspectiveCamera(40, 1, 0.1, 1e7);
    camera.up.set(0, 0, 1);
    var controls = new THREE.OrbitControls(camera, renderer.domElement);
    controls.enableDamping = false;
    controls.screenSpacePanning = true;
    var s = { renderer: renderer, scene: scene, camera: camera, controls: controls, rendered: 0 };
    var queued = false;
    s.requestRender = function () {
      if (queued) return;
      queued = true;
      requestAnimationFrame(function () { queued = false; s.renderNow(); });
    };
    s.renderNow = function () {
      renderer.render(scene, camera);
      s.rendered += 1;
      report.setAttribute('data-rendered', String(s.rendered));
      if (s.rendered === 1) requestAnimationFrame(function () { report.setAttribute('data-ready', '1'); });
    };
    s.resize = function () {
      var w = Math.max(1, container.clientWidth), h = Math.max(1, container.clientHeight);
      renderer.setSize(w, h);
      camera.aspect = w / h;
      camera.updateProjectionMatrix();
      s.requestRender();
    };
    // The camera on `center` from elevation / azimuth (degrees, as matplotlib's view_init), far
    // enough for a box of diagonal `size` with a margin.
    s.look = function (center, size, view) {
      var elev = view[0] * Math.PI / 180, azim = view[1] * Math.PI / 180;
      var dist = 1.25 * size / (2 * Math.tan(camera.fov * Math.PI / 360));
      camera.position.set(center.x + dist * Math.cos(elev) * Math.cos(azim), center.y + dist * Math.cos(elev) * Math.sin(azim),
                          center.z + dist * Math.sin(elev));
      camera.near = Math.max(0.01, dist / 1000);
      camera.far = dist * 100;
      camera.updateProjectionMatrix();
      controls.target.copy(center);
      controls.update();
      s.requestRender();
    };
    controls.addEventListener('change', s.requestRender);
    window.addEventListener('resize', s.resize);
    return s;
  }

  // The base plane (z = 0): a grid of 10 or 100 mm squares around `center`, for depth and scale.
  function basePlane(size, center) {
    var step = size > 2000 ? 100 : 10, half = Math.ceil(0.6 * size / step) * step;
    var grid = new THREE.GridHelper(2 * half, 2 * half / step, 0xc8c8c8, 0xe6e6e6);
    grid.rotation.x = Math.PI / 2;
    grid.position.set(Math.round(center.x / step) * step, Math.round(center.y / step) * step, 0);
    return grid;
  }

  // --- obstacles -------------------------------------------------------------------------------
  // The obstacles of a result's JSON (plan_scene's "obstacles"), `bounds` (a THREE.Box3) grown
  // around them, what the display left out said in `notes`. Primitives of one type share one
  // THREE.InstancedMesh (one draw call for 10,000 obstacles); every mesh obstacle is one merged
  // BufferGeometry (decimated by the writer when large, see "display").
  function obstacles(list, color, bounds, notes) {
    var group = new THREE.Group();
    var material = new THREE.MeshLambertMaterial({ color: color, transparent: true, opacity: 0.6, side: THREE.DoubleSide });
    var pickables = [];  // {center, radius, index} bounding spheres of primitives; meshes below
    var pickMeshes = [];
    var byType = { sphere: [], box: [], cylinder: [], capsule: [], mesh: [] };
    var meshTrianglesDrawn = 0;
    list.forEach(function (o, i) { (byType[o.type] || (byType[o.type] = [])).push(i); });

    function placed(o) {
      var m = rotation4(o.rotation);
      var c = o.center || o.position;
      m.setPosition(c[0], c[1], c[2]);
      return m;
    }
    function instanced(geometry, entries, transform) {
      if (!entries.length) return;
      var mesh = new THREE.InstancedMesh(geometry, material.clone(), entries.length);
      var m = new THREE.Matrix4();
      entries.forEach(function (entry, k) { transform(entry, m); mesh.setMatrixAt(k, m); });
      mesh.instanceMatrix.needsUpdate = true;
      group.add(mesh);
    }
    function addPick(center, radius, index) {
      pickables.push({ center: center, radius: radius, index: index });
      bounds.expandByPoint(center.clone().addScalar(radius));
      bounds.expandByPoint(center.clone().addScalar(-radius));
    }
    var fine = function (n) { return n <= INSTANCE_DETAIL_LIMIT; };
    var unitSphere = function (n) { return fine(n) ? new THREE.SphereBufferGeometry(1, 24, 16) : new THREE.SphereBufferGeometry(1, 8, 5); };
    // three.js's cylinder runs along y; scene cylinders and capsules along their local z.
    var unitCylinder = function (n) { return new THREE.CylinderBufferGeometry(1, 1, 1, fine(n) ? 24 : 8).rotateX(Math.PI / 2); };

    instanced(unitSphere(byType.sphere.length), byType.sphere, function (i, m) {
      var o = list[i];
      m.makeScale(o.radius, o.radius, o.radius).setPosition(o.center[0], o.center[1], o.center[2]);
      addPick(v3(o.center), o.radius, i);
    });
    instanced(new THREE.BoxBufferGeometry(1, 1, 1), byType.box, function (i, m) {
      var o = list[i];
      m.copy(placed(o)).multiply(new THREE.Matrix4().makeScale(o.size[0], o.size[1], o.size[2]));
      addPick(v3(o.center), 0.5 * Math.hypot(o.size[0], o.size[1], o.size[2]), i);
    });
    instanced(unitCylinder(byType.cylinder.length), byType.cylinder, function (i, m) {
      var o = list[i];
      m.copy(placed(o)).multiply(new THREE.Matrix4().makeScale(o.radius, o.radius, o.length));
      addPick(v3(o.center), Math.hypot(o.radius, 0.5 * o.length), i);
    });
    instanced(unitCylinder(byType.capsule.length), byType.capsule, function (i, m) {
      var o = list[i];
      m.copy(placed(o)).multiply(new THREE.Matrix4().makeScale(o.radius, o.radius, o.length));
      addPick(v3(o.center), o.radius + 0.5 * o.length, i);
    });
    var caps = [];
    byType.capsule.forEach(function (i) { caps.push([i, 0.5]); caps.push([i, -0.5]); });
    instanced(unitSphere(caps.length), caps, function (entry, m) {
      var o = list[entry[0]];
      var end = new THREE.Vector3(0, 0, entry[1] * o.length).applyMatrix4(placed(o));
      m.makeScale(o.radius, o.radius, o.radius).setPosition(end.x, end.y, end.z);
    });
    // Every mesh obstacle in one geometry (one draw call for thousands), its vertices placed; a
    // hit's triangle index tells the obstacle (meshStarts: each one's first triangle).
    var meshStarts = [];
    (function () {
      var meshes = byType.mesh;
      if (!meshes.length) return;
      var nv = 0, nt = 0;
      meshes.forEach(function (i) { nv += list[i].vertices.length; nt += list[i].triangles.length; });
      var positions = new Float32Array(nv * 3), index = new Uint32Array(nt * 3), p = new THREE.Vector3();
      var v0 = 0, t0 = 0;
      meshes.forEach(function (i) {
        var o = list[i], m = placed(o);
        meshStarts.push([t0, i]);
        o.vertices.forEach(function (v, k) {
          p.set(v[0], v[1], v[2]).applyMatrix4(m);
          positions[3 * (v0 + k)] = p.x; positions[3 * (v0 + k) + 1] = p.y; positions[3 * (v0 + k) + 2] = p.z;
          bounds.expandByPoint(p);
        });
        o.triangles.forEach(function (t, k) {
          index[3 * (t0 + k)] = v0 + t[0]; index[3 * (t0 + k) + 1] = v0 + t[1]; index[3 * (t0 + k) + 2] = v0 + t[2];
        });
        v0 += o.vertices.length;
        t0 += o.triangles.length;
        if (o.display && o.display.decimated_from_triangles)
          notes.push('Mesh "' + o.name + '" is drawn decimated for display: ' + o.display.triangles + ' of its ' +
                     o.display.decimated_from_triangles + ' triangles (vertex clustering); collisions were checked on the full mesh.');
      });
      var g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.BufferAttribute(positions, 3));
      g.setIndex(new THREE.BufferAttribute(index, 1));
      g.computeVertexNormals();
      // A material of its own: three.js r111 compiles one program per material, and instanced
      // meshes need another one.
      var mesh = new THREE.Mesh(g, material.clone());
      group.add(mesh);
      pickMeshes.push(mesh);
      meshTrianglesDrawn = nt;
      if (meshes.length > 1) notes.push(meshes.length + ' mesh obstacles are drawn as one merged geometry (' + nt + ' triangles).');
    })();
    function meshObstacleOf(faceIndex) {
      var lo = 0, hi = meshStarts.length - 1;
      while (lo < hi) { var mid = (lo + hi + 1) >> 1; if (meshStarts[mid][0] <= faceIndex) lo = mid; else hi = mid - 1; }
      return meshStarts[lo][1];
    }
    var primitives = list.length - byType.mesh.length;
    if (primitives > INSTANCE_DETAIL_LIMIT)
      notes.push(primitives + ' primitive obstacles are drawn instanced (one draw call per shape type), spheres and cylinders with coarser facets.');
    return { group: group, byType: byType, meshTriangles: meshTrianglesDrawn, pickables: pickables, pickMeshes: pickMeshes,
             meshObstacleOf: meshObstacleOf, list: list };
  }
  function typeCounts(drawn) {
    var counts = {};
    Object.keys(drawn.byType).forEach(function (k) { counts[k] = drawn.byType[k].length; });
    return counts;
  }

  // Obstacle names on hover: the nearest obstacle under the mouse, in #tooltip.
  function hoverNames(st, drawn) {
    var tooltip = document.getElementById('tooltip'), raycaster = new THREE.Raycaster(), mouse = new THREE.Vector2();
    var pending = null, canvas = st.renderer.domElement;
    function describe(o) {
      var dims = o.type === 'sphere' ? 'r ' + o.radius : o.type === 'box' ? o.size.join(' x ') :
                 o.type === 'mesh' ? o.triangles.length + ' triangles shown' : 'r ' + o.radius + ', length ' + o.length;
      return (o.name || 'obstacle') + ' (' + o.type + ', ' + dims + ' mm)';
    }
    function pick(ev) {
      var rect = canvas.getBoundingClientRect();
      mouse.set((ev.clientX - rect.left) / rect.width * 2 - 1, -(ev.clientY - rect.top) / rect.height * 2 + 1);
      raycaster.setFromCamera(mouse, st.camera);
      var best = null, bestT = Infinity, ray = raycaster.ray, hit = new THREE.Vector3();
      if (drawn.group.visible) {
        drawn.pickables.forEach(function (p) {
          if (ray.intersectSphere(new THREE.Sphere(p.center, p.radius), hit)) {
            var t = hit.distanceTo(ray.origin);
            if (t < bestT) { bestT = t; best = p.index; }
          }
        });
        raycaster.intersectObjects(drawn.pickMeshes).forEach(function (h) {
          if (h.distance < bestT) { bestT = h.distance; best = drawn.meshObstacleOf(h.faceIndex); }
        });
      }
      if (best === null) { tooltip.hidden = true; return; }
      tooltip.textContent = describe(drawn.list[best]);
      tooltip.style.left = (ev.clientX + 12) + 'px';
      tooltip.style.top = (ev.clientY + 12) + 'px';
      tooltip.hidden = false;
    }
    canvas.addEventListener('mousemove', function (ev) {
      if (pending === null) pending = requestAnimationFrame(function () { pending = null; pick(ev); });
    });
    canvas.addEventListener('mouseleave', function () { tooltip.hidden = true; });
  }

  // --- the robot ------------------------------------------------------------------------------
  // A backbone as tubes of the sections' real radii (a section's samples: per_section + 1
  // points, the joint shared with the next).
  function sectionsOf(points, nSections) {
    var per = (points.length - 1) / nSections, out = [];
    for (var k = 0; k < nSections; ++k) out.push(points.slice(Math.round(k * per), Math.round((k + 1) * per) + 1));
    return out;
  }
  function tubeGroup(frame, material) {
    var group = new THREE.Group();
    var radii = frame.section_radius;
    sectionsOf(frame.backbone, radii.length).forEach(function (pts, k) {
      var curve = new THREE.CatmullRomCurve3(pts.map(v3));
      group.add(new THREE.Mesh(new THREE.TubeBufferGeometry(curve, pts.length * 3, radii[k], 16, false), material));
    });
    return group;
  }
  function disposeGroup(group) {
    group.traverse(function (o) { if (o.geometry) o.geometry.dispose(); });
    if (group.parent) group.parent.remove(group);
  }
  function polyline(points, color) {
    var g = new THREE.BufferGeometry().setFromPoints(points.map(v3));
    return new THREE.Line(g, new THREE.LineBasicMaterial({ color: color }));
  }
  // A frame's x, y, z axes (red, green, blue) as arrows of `length`: `rows` its rotation by rows.
  function axes(origin, rows, length, opacity) {
    var group = new THREE.Group(), o = v3(origin);
    AXES.forEach(function (c, k) {
      var dir = new THREE.Vector3(rows[0][k], rows[1][k], rows[2][k]);
      var arrow = new THREE.ArrowHelper(dir, o, length, c, 0.25 * length, 0.12 * length);
      if (opacity < 1) arrow.traverse(function (m) { if (m.material) { m.material.transparent = true; m.material.opacity = opacity; } });
      group.add(arrow);
    });
    return group;
  }

  return { AXES: AXES, hex: hex, v3: v3, fixed: fixed, parseHash: parseHash, rotation4: rotation4, stage: stage,
           basePlane: basePlane, obstacles: obstacles, typeCounts: typeCounts, hoverNames: hoverNames,
           tubeGroup: tubeGroup, disposeGroup: disposeGroup, polyline: polyline, axes: axes };
})();
