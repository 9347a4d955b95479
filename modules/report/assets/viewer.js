// ropecage result viewer: draws the data of #rc-data with three.js (r111).
// The page contract (what is drawn, what #rc-status reports) is in
// modules/report/include/ropecage/report/page.hpp.
(function () {
  'use strict';
  var data = JSON.parse(document.getElementById('rc-data').textContent);
  // URL fragment flags, joined by &: still (the figure), rejected (every grasp of every component shown),
  // bare, grasps=MODE, select=ring:C:I or select=grasp:C:I (as clicking that row), probe (hover ring 0).
  var flags = location.hash.slice(1).split('&');
  var still = flags.indexOf('still') >= 0;
  if (still) document.body.classList.add('still');
  var everything = flags.indexOf('rejected') >= 0;
  if (everything) {  // every grasp of every component shown (and so built)
    document.getElementById('rc-show-rejected').checked = true;
    document.getElementById('rc-grasp-mode').value = 'all';
  }
  // #bare: no legend and no figure labels (the browser tests count colours in the drawing only).
  if (flags.indexOf('bare') >= 0) document.body.classList.add('bare');
  // #grasps=top|best|all|none: which accepted grasps show at first.
  flags.forEach(function (f) {
    var m = /^grasps=(top|best|all|none)$/.exec(f);
    if (m) document.getElementById('rc-grasp-mode').value = m[1];
  });

  var COLORS = { linked: 0x28c83c, waist: 0xff8c00, none: 0x909090, accepted: 0x1f6fe0, rejected: 0xdc2828,
                 selected: 0xffc400, mesh: 0xd9d4cc, points: 0x33415c, plane: 0xeeeeee, grid: 0xc8c8c8 };
  var $ = function (id) { return document.getElementById(id); };
  var status = $('rc-status');
  function fmt(x, digits) { return x === null || x === undefined ? '—' : Number(x).toFixed(digits === undefined ? 4 : digits); }
  function plural(n, word) { return n + ' ' + word + (n === 1 ? '' : 's'); }
  function fmtM(x) { return x === null || x === undefined ? '—' : fmt(x, 4) + ' m'; }

  function bytes(b64) {
    var bin = atob(b64), n = bin.length, u = new Uint8Array(n);
    for (var i = 0; i < n; ++i) u[i] = bin.charCodeAt(i);
    return u.buffer;
  }
  function floats(b64) { return new Float32Array(bytes(b64)); }
  function v3(a, i) { i = i || 0; return new THREE.Vector3(a[i], a[i + 1], a[i + 2]); }

  // ---- scene extent and framing ----------------------------------------
  var up = v3(data.up).normalize();
  var lo = v3(data.bbox.min), hi = v3(data.bbox.max);
  var centre = lo.clone().add(hi).multiplyScalar(0.5);
  var radius = Math.max(hi.clone().sub(lo).length() * 0.5, 1e-6);
  if (!(radius > 1e-6)) radius = 1;
  // A horizontal direction: the world axis least aligned with up, made orthogonal to it.
  var axes = [new THREE.Vector3(1, 0, 0), new THREE.Vector3(0, 1, 0), new THREE.Vector3(0, 0, 1)];
  axes.sort(function (a, b) { return Math.abs(a.dot(up)) - Math.abs(b.dot(up)); });
  var side = axes[0].clone().sub(up.clone().multiplyScalar(axes[0].dot(up))).normalize();
  var side2 = new THREE.Vector3().crossVectors(up, side);
  function viewDirection(azimuth, elevation) {
    return side.clone().multiplyScalar(Math.cos(azimuth)).add(side2.clone().multiplyScalar(Math.sin(azimuth)))
      .multiplyScalar(Math.cos(elevation)).add(up.clone().multiplyScalar(Math.sin(elevation))).normalize();
  }
  var homeDirection = viewDirection(-0.6, 0.45);

  // ---- renderer ---------------------------------------------------------
  var view = $('rc-view');
  var renderer = null;
  try {
    var canvas = document.createElement('canvas');
    var context = canvas.getContext('webgl', { antialias: true, preserveDrawingBuffer: true });
    if (context) renderer = new THREE.WebGLRenderer({ canvas: canvas, context: context, antialias: true, preserveDrawingBuffer: true });
  } catch (e) { renderer = null; }
  if (!renderer) {
    window.__rcRecord('WebGL is not available in this browser: nothing can be drawn');
    $('rc-message').hidden = false;
    $('rc-message').textContent = 'WebGL is not available: the 3D view cannot be drawn (the tables still list everything).';
  } else {
    renderer.setPixelRatio(1);
    renderer.setClearColor(0xffffff, 1);
    view.insertBefore(renderer.domElement, view.firstChild);
  }
  var scene = new THREE.Scene();
  var camera = new THREE.PerspectiveCamera(30, 1, radius * 0.01, radius * 100);
  camera.up.copy(up);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8a8a, 0.65));
  var headlight = new THREE.DirectionalLight(0xffffff, 0.55);
  camera.add(headlight);
  headlight.position.set(0.5, 1, 0.2);
  scene.add(camera);
  scene.add(headlight.target);
  var controls = renderer ? new THREE.OrbitControls(camera, renderer.domElement) : null;

  // ---- meshes -----------------------------------------------------------
  var meshObjects = [], triangles = 0;
  // Two-sided: the soup may face either way (and a decimated one both).
  var meshMaterial = new THREE.MeshPhongMaterial({ color: COLORS.mesh, specular: 0x111111, shininess: 12, side: THREE.DoubleSide,
                                                    polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1 });
  data.meshes.forEach(function (m) {
    if (m.triangles === 0) return;
    var g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(floats(m.positions), 3));
    var idx = m.index_bytes === 2 ? new Uint16Array(bytes(m.indices)) : new Uint32Array(bytes(m.indices));
    g.setIndex(new THREE.BufferAttribute(idx, 1));
    g.computeVertexNormals();
    var mesh = new THREE.Mesh(g, meshMaterial);
    mesh.userData = { kind: 'mesh', component: m.component };
    scene.add(mesh);
    meshObjects.push(mesh);
    triangles += idx.length / 3;
  });

  // ---- input points -----------------------------------------------------
  var pointsObject = null;
  if (data.points) {
    var pg = new THREE.BufferGeometry();
    pg.setAttribute('position', new THREE.BufferAttribute(floats(data.points.positions), 3));
    pointsObject = new THREE.Points(pg, new THREE.PointsMaterial({ color: COLORS.points, size: 2, sizeAttenuation: false }));
    scene.add(pointsObject);
  } else {
    $('rc-points-box').style.display = 'none';
  }

  // ---- support plane ----------------------------------------------------
  var planeGroup = null;
  if (data.ground !== null) {
    planeGroup = new THREE.Group();
    var size = radius * 2.6;
    var onPlane = centre.clone().sub(up.clone().multiplyScalar(centre.dot(up) - data.ground));
    var turn = new THREE.Quaternion().setFromUnitVectors(new THREE.Vector3(0, 1, 0), up);
    var grid = new THREE.GridHelper(size, 20, COLORS.grid, COLORS.grid);
    grid.quaternion.copy(turn);
    grid.position.copy(onPlane).add(up.clone().multiplyScalar(radius * 1e-3));
    var plane = new THREE.Mesh(new THREE.PlaneBufferGeometry(size, size),
                               new THREE.MeshBasicMaterial({ color: COLORS.plane, side: THREE.DoubleSide, transparent: true, opacity: 0.6,
                                                             depthWrite: false }));
    plane.quaternion.copy(new THREE.Quaternion().setFromUnitVectors(new THREE.Vector3(0, 0, 1), up));
    plane.position.copy(onPlane);
    planeGroup.add(plane);
    planeGroup.add(grid);
    scene.add(planeGroup);
  }

  // ---- rings: tubes along the closed polylines --------------------------
  // Frames by projection transport, with the closing twist spread evenly.
  // `loops`: [{pts, r}, …], closed polylines drawn as one geometry.
  function tubesGeometry(loops, sides) {
    var parts = loops.map(function (l) { return tubeGeometry(l.pts, l.r, sides); });
    if (parts.length === 1) return parts[0];
    var count = 0, indices = 0;
    parts.forEach(function (g) { count += g.attributes.position.count; indices += g.index.count; });
    var pos = new Float32Array(3 * count), nor = new Float32Array(3 * count), index = new Uint32Array(indices);
    var v = 0, w = 0;
    parts.forEach(function (g) {
      pos.set(g.attributes.position.array, 3 * v);
      nor.set(g.attributes.normal.array, 3 * v);
      for (var k = 0; k < g.index.count; ++k) index[w + k] = v + g.index.array[k];
      v += g.attributes.position.count;
      w += g.index.count;
    });
    var m = new THREE.BufferGeometry();
    m.setAttribute('position', new THREE.BufferAttribute(pos, 3));
    m.setAttribute('normal', new THREE.BufferAttribute(nor, 3));
    m.setIndex(new THREE.BufferAttribute(index, 1));
    return m;
  }
  // A ring too small to see at the scene's scale (the femur's 5 mm loops)
  // gets a halo: a circle of fixed size round it, in its plane (Newell's
  // normal) and colour, drawn, picked and hidden with it.
  function haloLoop(pts, size) {
    var c = new THREE.Vector3(), nrm = new THREE.Vector3(), i;
    pts.forEach(function (p) { c.add(p); });
    c.multiplyScalar(1 / pts.length);
    for (i = 0; i < pts.length; ++i) {
      var a = pts[i], b = pts[(i + 1) % pts.length];
      nrm.x += (a.y - b.y) * (a.z + b.z); nrm.y += (a.z - b.z) * (a.x + b.x); nrm.z += (a.x - b.x) * (a.y + b.y);
    }
    if (nrm.lengthSq() < 1e-30) nrm.set(0, 0, 1);
    nrm.normalize();
    var u = new THREE.Vector3().crossVectors(nrm, Math.abs(nrm.x) < 0.9 ? new THREE.Vector3(1, 0, 0) : new THREE.Vector3(0, 1, 0)).normalize();
    var w = new THREE.Vector3().crossVectors(nrm, u), out = [];
    for (i = 0; i < 48; ++i) {
      var t = 2 * Math.PI * i / 48;
      out.push(c.clone().add(u.clone().multiplyScalar(size * Math.cos(t))).add(w.clone().multiplyScalar(size * Math.sin(t))));
    }
    return out;
  }
  function tubeGeometry(pts, r, sides) {
    var n = pts.length, T = [], N = [], i, k;
    for (i = 0; i < n; ++i) T.push(pts[(i + 1) % n].clone().sub(pts[(i + n - 1) % n]).normalize());
    var seed = Math.abs(T[0].x) < 0.9 ? new THREE.Vector3(1, 0, 0) : new THREE.Vector3(0, 1, 0);
    N.push(seed.sub(T[0].clone().multiplyScalar(seed.dot(T[0]))).normalize());
    for (i = 1; i <= n; ++i) {
      var t = T[i % n], prev = N[i - 1];
      var nn = prev.clone().sub(t.clone().multiplyScalar(prev.dot(t)));
      if (nn.lengthSq() < 1e-12) nn = new THREE.Vector3().crossVectors(t, Math.abs(t.x) < 0.9 ? new THREE.Vector3(1, 0, 0) : new THREE.Vector3(0, 1, 0));
      N.push(nn.normalize());
    }
    var twist = Math.atan2(new THREE.Vector3().crossVectors(N[0], N[n]).dot(T[0]), N[0].dot(N[n]));
    var pos = new Float32Array(n * sides * 3), nor = new Float32Array(n * sides * 3), index = [];
    for (i = 0; i < n; ++i) {
      var Ni = N[i].clone().applyAxisAngle(T[i], -twist * i / n), Bi = new THREE.Vector3().crossVectors(T[i], Ni);
      for (k = 0; k < sides; ++k) {
        var a = 2 * Math.PI * k / sides, c = Math.cos(a), s = Math.sin(a), o = 3 * (i * sides + k);
        var dx = c * Ni.x + s * Bi.x, dy = c * Ni.y + s * Bi.y, dz = c * Ni.z + s * Bi.z;
        pos[o] = pts[i].x + r * dx; pos[o + 1] = pts[i].y + r * dy; pos[o + 2] = pts[i].z + r * dz;
        nor[o] = dx; nor[o + 1] = dy; nor[o + 2] = dz;
      }
    }
    for (i = 0; i < n; ++i) {
      var j = (i + 1) % n;
      for (k = 0; k < sides; ++k) {
        var k2 = (k + 1) % sides, a0 = i * sides + k, a1 = i * sides + k2, b0 = j * sides + k, b1 = j * sides + k2;
        index.push(a0, b0, a1, a1, b0, b1);
      }
    }
    var g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
    g.setAttribute('normal', new THREE.BufferAttribute(nor, 3));
    g.setIndex(index);
    return g;
  }
  // hiddenMaterials: the parts of a ring behind the mesh (a waist under a
  // flange, the far side of a handle), drawn faded over it: only where the
  // ring is farther than what is drawn there (GreaterDepth), after
  // everything opaque.
  var ringMaterials = {}, hiddenMaterials = {};
  ['linked', 'waist', 'none', 'selected'].forEach(function (kind) {
    var lit = { color: COLORS[kind], emissive: COLORS[kind], emissiveIntensity: 0.25 };
    ringMaterials[kind] = new THREE.MeshLambertMaterial(lit);
    hiddenMaterials[kind] = new THREE.MeshLambertMaterial(Object.assign({ transparent: true, opacity: 0.55, depthWrite: false,
                                                                          depthFunc: THREE.GreaterDepth }, lit));
  });
  ringMaterials.dim = new THREE.MeshLambertMaterial({ color: 0xbbbbbb, transparent: true, opacity: 0.35 });
  var rings = [], ringsByComponent = [];
  var tubeRadius = radius * (still ? 0.013 : 0.009);
  var haloBelow = radius * 0.04, haloRadius = radius * 0.05;  // a ring smaller than this (its box's diagonal) gets a halo
  data.components.forEach(function (comp, ci) {
    ringsByComponent.push([]);
    comp.rings.forEach(function (ring, ri) {
      var f = floats(ring.points), pts = [];
      for (var i = 0; i < f.length; i += 3) pts.push(v3(f, i));
      var r = Math.min(tubeRadius, Math.max(ring.length, 1e-9) / 30);
      var box = new THREE.Box3().setFromPoints(pts), loops = [{ pts: pts, r: r }];
      var small = box.getSize(new THREE.Vector3()).length() < haloBelow;
      if (small) {
        var halo = haloLoop(pts, haloRadius);
        loops.push({ pts: halo, r: tubeRadius * 0.6 });
        box.union(new THREE.Box3().setFromPoints(halo));
      }
      var mesh = new THREE.Mesh(tubesGeometry(loops, 8), ringMaterials[ring.cage]);
      mesh.userData = { kind: 'ring', component: ci, index: ri, ring: ring, box: box };
      var hidden = new THREE.Mesh(mesh.geometry, hiddenMaterials[ring.cage]);
      hidden.renderOrder = 1;  // after the opaque mesh, whose depth it tests against
      mesh.add(hidden);        // shown with the ring; picking tests the ring itself only
      scene.add(mesh);
      var entry = { mesh: mesh, hidden: hidden, component: ci, index: ri, ring: ring, box: box, row: null };
      rings.push(entry);
      ringsByComponent[ci].push(entry);
    });
  });

  // ---- grasps: palm, fingers (closed-finger model), approach arrow -------
  var gripper = data.gripper;
  var unitBox = new THREE.BoxBufferGeometry(1, 1, 1);
  var graspMaterials = {
    accepted: new THREE.MeshLambertMaterial({ color: COLORS.accepted }),
    rejected: new THREE.MeshLambertMaterial({ color: COLORS.rejected, transparent: true, opacity: 0.55 }),
    selected: new THREE.MeshLambertMaterial({ color: COLORS.selected, emissive: COLORS.selected, emissiveIntensity: 0.3 }),
    figure: new THREE.MeshLambertMaterial({ color: COLORS.accepted, transparent: true, opacity: 0.72 })
  };
  var lineMaterials = {
    accepted: new THREE.LineBasicMaterial({ color: COLORS.accepted }),
    rejected: new THREE.LineBasicMaterial({ color: COLORS.rejected }),
    selected: new THREE.LineBasicMaterial({ color: 0xb08000 })
  };
  function boxMesh(centreV, ex, ey, ez, sx, sy, sz, material) {
    var m = new THREE.Mesh(unitBox, material);
    m.matrixAutoUpdate = false;
    m.matrix.makeBasis(ex.clone().multiplyScalar(sx), ey.clone().multiplyScalar(sy), ez.clone().multiplyScalar(sz)).setPosition(centreV);
    return m;
  }
  function segmentBox(a, b, zAxis, thickness, width, material) {
    var d = b.clone().sub(a), len = d.length();
    if (!(len > 1e-12)) return null;
    var ex = d.divideScalar(len);
    var ez = zAxis.clone().sub(ex.clone().multiplyScalar(zAxis.dot(ex)));
    if (ez.lengthSq() < 1e-12) ez = new THREE.Vector3().crossVectors(ex, Math.abs(ex.x) < 0.9 ? new THREE.Vector3(1, 0, 0) : new THREE.Vector3(0, 1, 0));
    ez.normalize();
    var ey = new THREE.Vector3().crossVectors(ez, ex);
    return boxMesh(a.clone().add(b).multiplyScalar(0.5), ex, ey, ez, len, thickness, width, material);
  }
  function polyline(points, closed, material) {
    var g = new THREE.BufferGeometry().setFromPoints(points);
    return closed ? new THREE.LineLoop(g, material) : new THREE.Line(g, material);
  }
  var grasps = [], graspsByComponent = [], undrawn = 0;
  function buildGrasp(gr, state) {
    var group = new THREE.Group(), solids = [], lines = [];
    var pg = v3(gr.position), pr = v3(gr.ring_point);
    var x = v3(gr.axes, 0), y = v3(gr.axes, 3), z = v3(gr.axes, 6);
    var tips = [v3(gr.fingertips[0]), v3(gr.fingertips[1])];
    var mat = graspMaterials[state], lmat = lineMaterials[state];
    var back = pg.clone();
    if (gripper && gripper.palm) {  // a two-finger hand: its palm; the fingers are the hand loop
      var palm = gripper.palm;
      var pc = pg.clone().sub(x.clone().multiplyScalar(0.5 * palm[0]));
      solids.push(boxMesh(pc, x, y, z, palm[0], palm[1], palm[2], mat));
      back = pg.clone().sub(x.clone().multiplyScalar(palm[0]));
    }
    if (gr.hand_loop && gr.hand_loop.length > 1) {
      lines.push(polyline(gr.hand_loop.map(function (p) { return v3(p); }), true, lmat));
    } else {
      lines.push(polyline([tips[0], pg, tips[1]], false, lmat));
      lines.push(polyline([pg, pr], false, lmat));
    }
    var arrowLength = gripper && gripper.finger_length ? gripper.finger_length * 0.6
                      : gripper && gripper.reach ? gripper.reach * 0.6 : radius * 0.12;
    var arrow = new THREE.ArrowHelper(x, back.clone().sub(x.clone().multiplyScalar(arrowLength)), arrowLength,
                                      state === 'accepted' ? COLORS.accepted : COLORS.rejected, arrowLength * 0.35, arrowLength * 0.2);
    solids.forEach(function (s) { group.add(s); });
    lines.forEach(function (l) { group.add(l); });
    group.add(arrow);
    var box = new THREE.Box3().setFromObject(group);
    return { group: group, solids: solids, lines: lines, arrow: arrow, box: box };
  }
  data.components.forEach(function (comp, ci) {
    graspsByComponent.push([]);
    comp.grasps.forEach(function (gr, gi) {
      // Built when first shown (rejected ones are many and hidden at first).
      var entry = { component: ci, index: gi, grasp: gr, drawable: gr.sample >= 0, drawn: null, row: null, bestOfRing: false,
                    figure: false };
      if (!entry.drawable) ++undrawn;
      grasps.push(entry);
      graspsByComponent[ci].push(entry);
    });
  });
  // The figure's grasps: the best accepted grasp of each of the FIGURE_GRASPS
  // best rings that have one (grasps come best first, so do these).
  // The page's default: the best accepted grasp of every ring.
  var FIGURE_GRASPS = 3, figureGrasps = [], figureRings = {}, bestRings = {};
  grasps.forEach(function (e) {
    var key = e.component + ':' + e.grasp.ring;
    if (!e.drawable || !e.grasp.accepted || bestRings[key]) return;
    bestRings[key] = true;
    e.bestOfRing = true;
    if (figureGrasps.length < FIGURE_GRASPS) {
      figureRings[key] = true;
      e.figure = true;
      figureGrasps.push(e);
    }
  });
  var built = 0;
  function ensureBuilt(entry) {
    if (entry.drawn || !entry.drawable) return entry.drawn;
    entry.drawn = buildGrasp(entry.grasp, entry.grasp.accepted ? 'accepted' : 'rejected');
    entry.drawn.group.userData = { kind: 'grasp', entry: entry };
    entry.drawn.solids.forEach(function (s) { s.userData = { kind: 'grasp', entry: entry }; });
    scene.add(entry.drawn.group);
    ++built;
    return entry.drawn;
  }
  function setGraspState(entry, state) {
    if (!entry.drawn) return;
    entry.drawn.solids.forEach(function (s) { s.material = graspMaterials[state]; });
    entry.drawn.lines.forEach(function (l) { l.material = lineMaterials[state === 'figure' ? 'accepted' : state]; });
    entry.drawn.arrow.setColor(new THREE.Color(state === 'selected' ? 0xb08000 : state === 'rejected' ? COLORS.rejected : COLORS.accepted));
  }

  // ---- panel: summary, tables, controls -----------------------------------
  var counts = { linked: 0, waist: 0, none: 0 };
  rings.forEach(function (r) { counts[r.ring.cage]++; });
  var accepted = grasps.filter(function (g) { return g.grasp.accepted; }).length;
  $('rc-title').textContent = data.title;
  var summary = plural(rings.length, 'ring') + ' (' + counts.linked + ' linked, ' + counts.waist + ' waist, ' + counts.none +
                ' no cage); ' + plural(grasps.length, 'grasp candidate') + ', ' + accepted + ' accepted';
  data.components.forEach(function (c) {
    if (c.status === 'error') summary += '; component ' + c.index + (c.label ? ' (' + c.label + ')' : '') + ' failed: ' + (c.error || 'error');
  });
  $('rc-summary').textContent = summary + '.';
  // The legend names only what there is.
  var legend = $('rc-legend');
  [['linked', 'linked cage', counts.linked], ['waist', 'waist', counts.waist], ['none', 'no cage', counts.none],
   ['accepted', 'grasp', accepted], ['rejected', 'rejected grasp', still ? 0 : grasps.length - accepted]].forEach(function (e) {
    if (!e[2]) return;
    var sw = document.createElement('span');
    sw.className = 'sw ' + e[0];
    legend.appendChild(sw);
    legend.appendChild(document.createTextNode(e[1]));
  });
  if (!legend.childNodes.length) legend.style.display = 'none';
  var selection = null;  // {kind: 'ring'|'grasp', entry}
  var ringBody = $('rc-rings').tBodies[0], graspBody = $('rc-grasps').tBodies[0];
  function cell(row, textValue, cls) {
    var td = row.insertCell(-1);
    td.textContent = textValue;
    if (cls) td.className = cls;
    return td;
  }
  rings.forEach(function (r) {
    var row = ringBody.insertRow(-1);
    cell(row, r.component);
    cell(row, r.ring.rank);
    cell(row, r.ring.cage);
    cell(row, fmt(r.ring.length));
    cell(row, r.ring.cage === 'waist' ? fmt(r.ring.escape_margin) : '—');
    cell(row, r.ring.residual === undefined || r.ring.residual === null ? '—' : Number(r.ring.residual).toExponential(1));
    row.addEventListener('click', function () { select({ kind: 'ring', entry: r }, true); });
    r.row = row;
  });
  grasps.forEach(function (g) {
    var row = graspBody.insertRow(-1);
    cell(row, g.index + 1);
    cell(row, g.component);
    cell(row, g.grasp.ring + 1);
    cell(row, fmt(g.grasp.score, 3));
    var what = g.grasp.accepted ? 'accepted' : (g.grasp.reason || 'rejected');
    if (!g.drawable) what += ' (not drawn)';
    var td = cell(row, what, 'reason');
    td.title = what;
    cell(row, g.grasp.clearance === undefined || g.grasp.clearance === null ? '—' : fmt(g.grasp.clearance));
    if (!g.grasp.accepted) row.className = 'rejected';
    row.addEventListener('click', function () { select({ kind: 'grasp', entry: g }, true); });
    g.row = row;
  });
  var componentSelect = $('rc-component');
  var perComponentMeshes = data.meshes.length > 1 && data.meshes.every(function (m) { return m.component >= 0; });
  if (data.components.length > 1) {
    var all = document.createElement('option');
    all.value = 'all'; all.textContent = 'all';
    componentSelect.appendChild(all);
    data.components.forEach(function (c, ci) {
      var o = document.createElement('option');
      o.value = String(ci); o.textContent = c.label ? ci + ': ' + c.label : String(ci);
      componentSelect.appendChild(o);
    });
    // Meshes of different objects (e.g. frames of a pipeline run) overlap: show one at a time.
    componentSelect.value = perComponentMeshes && !everything ? '0' : 'all';
  } else {
    $('rc-component-box').style.display = 'none';
  }
  function currentComponent() { return componentSelect.value === '' || componentSelect.value === 'all' ? -1 : Number(componentSelect.value); }
  function inComponent(ci) { var c = currentComponent(); return c < 0 || c === ci; }

  // ---- visibility and selection -------------------------------------------
  var figurePanel = null;  // 'rings' | 'grasps' while drawing the still figure
  function applyVisibility() {
    var showMesh = $('rc-show-mesh').checked, showRings = $('rc-show-rings').checked, showHidden = $('rc-show-hidden').checked;
    var mode = $('rc-grasp-mode').value, showRejected = $('rc-show-rejected').checked;
    meshObjects.forEach(function (m) { m.visible = showMesh && (m.userData.component < 0 || inComponent(m.userData.component)); });
    // The figure leaves the input points out: they hide the rings.
    if (pointsObject) pointsObject.visible = $('rc-show-points').checked && !still;
    if (planeGroup) planeGroup.visible = $('rc-show-plane').checked;
    rings.forEach(function (r) {
      // The figure's grasp panel shows only the rings its grasps hold.
      r.mesh.visible = showRings && inComponent(r.component) && (figurePanel !== 'grasps' || !!figureRings[r.component + ':' + r.index]);
      var sel = selection && selection.kind === 'ring' && selection.entry === r;
      var dim = selection && selection.kind === 'ring' && !sel;
      if (selection && selection.kind === 'grasp') dim = !(selection.entry.component === r.component && selection.entry.grasp.ring === r.index);
      r.mesh.material = sel ? ringMaterials.selected : dim ? ringMaterials.dim : ringMaterials[r.ring.cage];
      r.hidden.material = sel ? hiddenMaterials.selected : hiddenMaterials[r.ring.cage];
      r.hidden.visible = showHidden && !dim;  // a dimmed ring is not drawn through the mesh
      r.row.style.display = inComponent(r.component) ? '' : 'none';
    });
    grasps.forEach(function (g) {
      var sel = selection && selection.kind === 'grasp' && selection.entry === g;
      var shown = g.grasp.accepted ? mode === 'all' || (mode === 'best' && g.bestOfRing) || (mode === 'top' && g.figure) : showRejected;
      // A selected grasp is shown alone.
      var visible = inComponent(g.component) && (sel || (shown && !(selection && selection.kind === 'grasp')));
      if (figurePanel === 'rings') visible = false;
      if (figurePanel === 'grasps') visible = g.figure;
      if (visible) ensureBuilt(g);
      if (g.drawn) {
        g.drawn.group.visible = visible;
        setGraspState(g, sel ? 'selected' : figurePanel === 'grasps' ? 'figure' : g.grasp.accepted ? 'accepted' : 'rejected');
      }
      g.row.style.display = inComponent(g.component) && (g.grasp.accepted || showRejected || sel) ? '' : 'none';
    });
    ringBody.querySelectorAll('tr.selected').forEach(function (tr) { tr.classList.remove('selected'); });
    graspBody.querySelectorAll('tr.selected').forEach(function (tr) { tr.classList.remove('selected'); });
    if (selection) selection.entry.row.classList.add('selected');
    status.setAttribute('data-selected', selection ? selection.kind + ':' + selection.entry.component + ':' + selection.entry.index : '');
    var hidden = 0;
    grasps.forEach(function (g) { if (inComponent(g.component) && g.row.style.display === 'none') ++hidden; });
    $('rc-grasps-note').textContent = !grasps.length ? 'no grasp candidates in this result' :
      hidden ? plural(hidden, 'rejected candidate') + ' not listed: tick "rejected grasps"' : '';
    status.setAttribute('data-grasps-drawn', String(built));
    status.setAttribute('data-view-component', String(currentComponent()));
  }
  // Puts the camera on `direction` from the box's centre, as close as lets
  // every corner of the box fill at most 90 % of the view.
  function frame(box, direction) {
    if (!box || box.isEmpty()) box = new THREE.Box3(lo.clone(), hi.clone());
    var c = box.getCenter(new THREE.Vector3());
    var r = Math.max(box.getSize(new THREE.Vector3()).length() * 0.5, radius * 0.02);
    var dir = (direction || (controls ? camera.position.clone().sub(controls.target) : homeDirection)).clone().normalize();
    var half = camera.fov * Math.PI / 360, fit = Math.min(Math.tan(half), Math.tan(half) * (camera.aspect || 1));
    var d = r / Math.sin(Math.atan(fit)), corners = [];
    for (var i = 0; i < 8; ++i)
      corners.push(new THREE.Vector3(i & 1 ? box.max.x : box.min.x, i & 2 ? box.max.y : box.min.y, i & 4 ? box.max.z : box.min.z));
    for (var it = 0; it < 4; ++it) {
      camera.position.copy(c).add(dir.clone().multiplyScalar(d));
      camera.near = d * 0.01; camera.far = d * 100;
      camera.updateProjectionMatrix();
      camera.lookAt(c);
      camera.updateMatrixWorld(true);
      var m = 0;
      corners.forEach(function (p) { var q = p.clone().project(camera); m = Math.max(m, Math.abs(q.x), Math.abs(q.y)); });
      if (!(m > 0)) break;
      d = Math.max(d * m / 0.9, r * 1.05);
    }
    camera.position.copy(c).add(dir.clone().multiplyScalar(d));
    camera.near = d * 0.01; camera.far = d * 100;
    camera.updateProjectionMatrix();
    camera.lookAt(c);
    headlight.target.position.copy(c);
    if (controls) { controls.target.copy(c); controls.update(); }
  }
  function select(sel, doFrame) {
    selection = sel;
    if (sel && sel.kind === 'grasp' && ensureBuilt(sel.entry)) {
      var box = sel.entry.drawn.box.clone();
      var ring = ringsByComponent[sel.entry.component][sel.entry.grasp.ring];
      if (ring) box.union(ring.box);
      if (doFrame) frame(box);
    } else if (sel && sel.kind === 'ring' && doFrame) {
      frame(sel.entry.box);
    }
    applyVisibility();
    render();
  }

  // ---- drawing ----------------------------------------------------------
  var labels = $('rc-figure-labels');
  function resize() {
    if (!renderer) return;
    var w = Math.max(view.clientWidth, 1), h = Math.max(view.clientHeight, 1);
    renderer.setSize(w, h, true);
    camera.aspect = (still && twoPanels ? w / 2 : w) / h;
    camera.updateProjectionMatrix();
  }
  var twoPanels = still && figureGrasps.length > 0;
  // What the camera frames: the meshes, rings and points, and the grasps the
  // figure (or, at first, the page) shows — not every far-off rejected candidate.
  var homeBox = new THREE.Box3();
  meshObjects.forEach(function (m) { m.geometry.computeBoundingBox(); homeBox.union(m.geometry.boundingBox); });
  rings.forEach(function (r) { homeBox.union(r.box); });
  if (pointsObject && !still) { pointsObject.geometry.computeBoundingBox(); homeBox.union(pointsObject.geometry.boundingBox); }
  figureGrasps.forEach(function (g) { homeBox.union(ensureBuilt(g).box); });
  if (homeBox.isEmpty()) homeBox = null;
  function render() {
    if (!renderer) return;
    var w = Math.max(view.clientWidth, 1), h = Math.max(view.clientHeight, 1);
    if (!twoPanels) {
      if (still) figurePanel = 'rings';
      if (still) applyVisibility();
      renderer.setScissorTest(false);
      renderer.setViewport(0, 0, w, h);
      renderer.render(scene, camera);
      return;
    }
    renderer.setScissorTest(true);
    [['rings', 0], ['grasps', Math.floor(w / 2)]].forEach(function (p) {
      figurePanel = p[0];
      applyVisibility();
      renderer.setViewport(p[1], 0, Math.floor(w / 2), h);
      renderer.setScissor(p[1], 0, Math.floor(w / 2), h);
      renderer.render(scene, camera);
    });
    figurePanel = null;
  }
  if (still) {
    var left = document.createElement('div');
    left.textContent = data.title + ' — ' + plural(rings.length, 'ring') + ': ' + counts.linked + ' linked, ' + counts.waist + ' waist' +
                       (counts.none ? ', ' + counts.none + ' no cage' : '');
    left.style.left = '0';
    labels.appendChild(left);
    if (twoPanels) {
      var right = document.createElement('div');
      right.textContent = 'the ' + (figureGrasps.length > 1 ? figureGrasps.length + ' best grasps on distinct rings' : 'best grasp') +
                          ' (' + accepted + ' of ' + plural(grasps.length, 'candidate') + ' accepted)';
      right.style.left = '50%';
      labels.appendChild(right);
    } else if (grasps.length) {
      var note = document.createElement('div');
      note.textContent = 'no grasp accepted (' + plural(grasps.length, 'candidate') + ' rejected)';
      note.style.top = '30px';
      labels.appendChild(note);
    }
  }

  // ---- hover --------------------------------------------------------------
  var tip = $('rc-tip'), raycaster = new THREE.Raycaster(), mouse = new THREE.Vector2(), hoverPending = null;
  function describe(obj) {
    var u = obj.userData;
    if (u.kind === 'ring') {
      var r = u.ring;
      return 'ring ' + r.rank + (data.components.length > 1 ? ' of component ' + u.component : '') + ' — ' + r.cage +
             (r.cage === 'linked' ? ' (topological cage)' : r.cage === 'waist' ? ' (separating)' : ' (not simple: no cage claimed)') +
             '\nlength ' + fmtM(r.length) + (r.initial_length !== undefined ? ' (initial ' + fmtM(r.initial_length) + ')' : '') +
             '\nrank ' + r.rank + ' of ' + data.components[u.component].rings.length +
             '\nescape margin ' + (r.cage === 'waist' ? fmtM(r.escape_margin) : '— (any rope length)');
    }
    var g = u.entry.grasp;
    return 'grasp ' + (u.entry.index + 1) + ' on ring ' + (g.ring + 1) + ' — ' + (g.accepted ? 'accepted' : 'rejected: ' + (g.reason || '')) +
           '\nscore ' + fmt(g.score, 3) + (g.clearance !== undefined && g.clearance !== null ? ', clearance ' + fmtM(g.clearance) : '');
  }
  function hover() {
    hoverPending = null;
    var width = renderer.domElement.clientWidth, height = renderer.domElement.clientHeight;
    raycaster.setFromCamera(mouse, camera);
    raycaster.params.Line = { threshold: radius * 0.004 };
    var targets = rings.filter(function (r) { return r.mesh.visible; }).map(function (r) { return r.mesh; });
    grasps.forEach(function (g) { if (g.drawn && g.drawn.group.visible) Array.prototype.push.apply(targets, g.drawn.solids); });
    var hit = raycaster.intersectObjects(targets, false)[0];
    if (!hit) { tip.hidden = true; return; }
    tip.textContent = describe(hit.object);
    tip.hidden = false;
    var px = (mouse.x + 1) / 2 * width, py = (1 - mouse.y) / 2 * height;
    tip.style.left = Math.min(px + 14, Math.max(width - tip.offsetWidth - 4, 0)) + 'px';
    tip.style.top = Math.min(py + 14, Math.max(height - tip.offsetHeight - 4, 0)) + 'px';
  }
  if (renderer && !still) {
    renderer.domElement.addEventListener('mousemove', function (e) {
      var rect = renderer.domElement.getBoundingClientRect();
      mouse.set((e.clientX - rect.left) / rect.width * 2 - 1, -((e.clientY - rect.top) / rect.height) * 2 + 1);
      if (!hoverPending) hoverPending = requestAnimationFrame(hover);
    });
    renderer.domElement.addEventListener('mouseleave', function () { tip.hidden = true; });
    renderer.domElement.addEventListener('dblclick', function () {
      raycaster.setFromCamera(mouse, camera);
      var hit = raycaster.intersectObjects(rings.map(function (r) { return r.mesh; }), false)[0];
      if (hit) select({ kind: 'ring', entry: rings.filter(function (r) { return r.mesh === hit.object; })[0] }, true);
    });
    controls.addEventListener('change', render);
  }
  ['rc-show-mesh', 'rc-show-rings', 'rc-show-hidden', 'rc-grasp-mode', 'rc-show-rejected', 'rc-show-plane', 'rc-show-points', 'rc-component']
    .forEach(function (id) { $(id).addEventListener('change', function () { if (id === 'rc-component') selection = null; applyVisibility(); render(); }); });
  $('rc-reset').addEventListener('click', function () { selection = null; applyVisibility(); frame(homeBox, homeDirection); render(); });
  window.addEventListener('resize', function () { resize(); render(); });

  resize();
  applyVisibility();
  frame(homeBox, homeDirection);
  render();
  // The figure is a still: hand the browser a plain 2D canvas with the
  // pixels instead of the live WebGL one, so the screenshot reads the WebGL
  // canvas back once (here) instead of twice (a read-back costs more than
  // the drawing on SwiftShader), and without encoding an image.
  if (still && renderer) {
    var gl = renderer.getContext(), cw = gl.drawingBufferWidth, ch = gl.drawingBufferHeight;
    var px = new Uint8Array(cw * ch * 4);
    gl.readPixels(0, 0, cw, ch, gl.RGBA, gl.UNSIGNED_BYTE, px);
    var flat = document.createElement('canvas');
    flat.id = 'rc-picture';
    flat.width = cw;
    flat.height = ch;
    var ctx = flat.getContext('2d'), image = ctx.createImageData(cw, ch);
    for (var row = 0; row < ch; ++row) image.data.set(px.subarray((ch - 1 - row) * cw * 4, (ch - row) * cw * 4), row * cw * 4);
    ctx.putImageData(image, 0, 0);
    renderer.domElement.replaceWith(flat);
  }

  // #select=…: as if that table row was clicked; #probe: as if the mouse rested on the first ring.
  flags.forEach(function (f) {
    var m = /^select=(ring|grasp):(\d+):(\d+)$/.exec(f);
    if (!m) return;
    var list = (m[1] === 'ring' ? ringsByComponent : graspsByComponent)[Number(m[2])];
    var entry = list && list[Number(m[3])];
    if (!entry) { window.__rcRecord('#' + f + ': no such ' + m[1]); return; }
    select({ kind: m[1], entry: entry }, true);
  });
  if (flags.indexOf('probe') >= 0 && renderer && rings.length) {
    var first = floats(rings[0].ring.points), onScreen = v3(first, 0).project(camera);
    mouse.set(onScreen.x, onScreen.y);
    hover();
    status.setAttribute('data-hover', tip.hidden ? '' : tip.textContent.split('\n')[0]);
  }

  status.setAttribute('data-components', String(data.components.length));
  status.setAttribute('data-rings', String(rings.length));
  status.setAttribute('data-rings-linked', String(counts.linked));
  status.setAttribute('data-rings-waist', String(counts.waist));
  status.setAttribute('data-rings-none', String(counts.none));
  status.setAttribute('data-grasps', String(grasps.length));
  status.setAttribute('data-grasps-drawable', String(grasps.length - undrawn));
  status.setAttribute('data-grasps-drawn', String(built));
  status.setAttribute('data-grasps-undrawn', String(undrawn));
  status.setAttribute('data-grasps-accepted', String(accepted));
  status.setAttribute('data-triangles', String(triangles));
  status.setAttribute('data-points', String(data.points ? data.points.count : 0));
  status.setAttribute('data-webgl', renderer ? '1' : '0');
  status.setAttribute('data-errors', String(window.__rcErrors.length));
  status.setAttribute('data-ready', '1');
})();
