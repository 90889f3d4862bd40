// The interactive 3-D view of a grasplan plan (schema grasplan-view/1).
//
// Renderer: Canvas 2D with depth-sorted primitives (painter's algorithm) and Lambert shading,
// smooth (Gouraud) within creases of 40°.
// Canvas 2D draws the same picture with or without a GPU (headless browsers, remote desktops,
// old laptops) and needs no shader compilation; the scenes are small (a few thousand
// triangles), which a sort per frame handles at interactive rates.
//
// Frames: the data is in the object frame F_O; the camera orbits a target point with +z of
// F_O up on the screen (turntable). Contact normals in the data point into the object; the
// normal arrow is drawn outside the object, pointing at the contact, and the friction cone
// (half-angle cone_half_angle) opens outwards from the contact, around the line the finger
// pushes along.
(function () {
  'use strict';

  var SCHEMA = 'grasplan-view/1';

  // Soft colours for the object's parts, in part order (cycled).
  var PART_COLORS = ['#8fb8de', '#e8c07d', '#9cc9a4', '#d9a0b5', '#b7a6d9', '#e6a98f', '#8fcfcf',
    '#c9c48f'];
  var COLORS = {
    background: '#eef0f3',
    palm: '#8a93a0',
    link: '#4a5462',
    tip: '#59626f',
    contact: '#d64541',
    normal: '#b03a2e',
    cone: '#e0643c',
    label: '#1f2630'
  };
  var FOV = 35 * Math.PI / 180; // vertical field of view
  var AMBIENT = 0.38;
  var DIFFUSE = 0.62;
  var CONE_ALPHA = 0.3;
  var TIP_ALPHA = 0.72;
  var SEE_THROUGH_ALPHA = 0.38;
  var CIRCLE_SEGMENTS = 24;
  var CREASE_ANGLE = 40 * Math.PI / 180; // sharper edges between triangles stay sharp
  var LINE_PIECES = 8; // pieces a line is cut into, so that it sorts well among triangles

  function $(id) {
    return document.getElementById(id);
  }

  // ---------------------------------------------------------------- vectors

  function sub(a, b) { return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]; }
  function add(a, b) { return [a[0] + b[0], a[1] + b[1], a[2] + b[2]]; }
  function scale(a, s) { return [a[0] * s, a[1] * s, a[2] * s]; }
  function dot(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
  function cross(a, b) {
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  }
  function length(a) { return Math.sqrt(dot(a, a)); }
  function normalize(a) {
    var l = length(a);
    return l > 0 ? scale(a, 1 / l) : null;
  }
  // Two unit vectors orthogonal to the unit vector n and to each other.
  function orthonormalPair(n) {
    var helper = Math.abs(n[0]) < 0.9 ? [1, 0, 0] : [0, 1, 0];
    var u = normalize(cross(n, helper));
    return [u, cross(n, u)];
  }

  function hexToRgb(hex) {
    var v = parseInt(hex.slice(1), 16);
    return [(v >> 16) & 255, (v >> 8) & 255, v & 255];
  }

  // ---------------------------------------------------------------- the data, checked

  var problems = [];
  function problem(message) {
    problems.push(message);
    console.error('view data: ' + message);
  }
  function isNumber(x) { return typeof x === 'number' && isFinite(x); }
  function isVec3(v) {
    return Array.isArray(v) && v.length === 3 && isNumber(v[0]) && isNumber(v[1]) && isNumber(v[2]);
  }
  function checkVec3(v, where) {
    if (!isVec3(v)) {
      problem(where + ' must be three finite numbers (got ' + JSON.stringify(v) + ')');
      return false;
    }
    return true;
  }
  function asArray(v, where) {
    if (!Array.isArray(v)) {
      problem(where + ' must be a list (got ' + JSON.stringify(v) + ')');
      return [];
    }
    return v;
  }

  function showFatal(message) {
    $('scene-name').textContent = 'grasplan view';
    var notice = $('no-grasp');
    notice.textContent = message;
    notice.hidden = false;
    $('grasp-info').hidden = true;
  }

  var data;
  try {
    data = JSON.parse($('grasplan-view-data').textContent);
  } catch (err) {
    console.error('view data: the embedded JSON does not parse: ' + err.message);
    showFatal('The embedded scene data does not parse.');
    return;
  }
  if (!data || data.schema !== SCHEMA) {
    var got = data && data.schema !== undefined ? JSON.stringify(data.schema) : 'none';
    console.error('view data: schema must be "' + SCHEMA + '" (got ' + got + ')');
    showFatal('This view needs scene data of schema ' + SCHEMA + ' (got ' + got + ').');
    return;
  }

  // A mesh made ready to draw: flat vertex array, per-triangle unit normals, and whether its
  // back faces may be culled: closed and consistently oriented (its orientation made outward
  // by the sign of its volume), or, for a piece of the object's surface (`surface`: the
  // object's parts are cut to the surface of their union, so they are open), consistently
  // oriented, as the schema's counter-clockwise-from-outside triangles are.
  function prepareMesh(mesh, where, surface) {
    var vertices = asArray(mesh && mesh.vertices, where + '.vertices');
    var triangles = asArray(mesh && mesh.triangles, where + '.triangles');
    var n = vertices.length;
    var pos = new Float64Array(3 * n);
    for (var i = 0; i < n; i += 1) {
      if (!checkVec3(vertices[i], where + '.vertices[' + i + ']')) {
        return null;
      }
      pos[3 * i] = vertices[i][0];
      pos[3 * i + 1] = vertices[i][1];
      pos[3 * i + 2] = vertices[i][2];
    }
    var idx = [];
    for (var t = 0; t < triangles.length; t += 1) {
      var tri = triangles[t];
      var ok = Array.isArray(tri) && tri.length === 3;
      for (var k = 0; ok && k < 3; k += 1) {
        ok = Number.isInteger(tri[k]) && tri[k] >= 0 && tri[k] < n;
      }
      if (!ok) {
        problem(where + '.triangles[' + t + '] must be three vertex indices below ' + n +
          ' (got ' + JSON.stringify(tri) + ')');
        return null;
      }
      idx.push(tri[0], tri[1], tri[2]);
    }
    // Consistently oriented: every directed edge once; closed: its reverse present too.
    var edges = new Set();
    var oriented = idx.length > 0;
    for (var e = 0; oriented && e < idx.length; e += 3) {
      for (var s = 0; s < 3; s += 1) {
        var key = idx[e + s] * n + idx[e + (s + 1) % 3];
        if (edges.has(key)) {
          oriented = false;
          break;
        }
        edges.add(key);
      }
    }
    var closed = oriented;
    if (closed) {
      edges.forEach(function (key) {
        var a = Math.floor(key / n);
        var b = key - a * n;
        if (!edges.has(b * n + a)) {
          closed = false;
        }
      });
    }
    var normals = new Float64Array(idx.length);
    var volume = 0;
    for (var f = 0; f < idx.length; f += 3) {
      var p = vertex(pos, idx[f]);
      var q = vertex(pos, idx[f + 1]);
      var r = vertex(pos, idx[f + 2]);
      var nn = normalize(cross(sub(q, p), sub(r, p))) || [0, 0, 0];
      normals[f] = nn[0];
      normals[f + 1] = nn[1];
      normals[f + 2] = nn[2];
      volume += dot(p, cross(q, r));
    }
    if (closed && volume < 0) {
      for (var m = 0; m < normals.length; m += 1) {
        normals[m] = -normals[m];
      }
    }
    return { pos: pos, idx: idx, normals: normals, corners: cornerNormals(idx, normals, pos, n),
      cull: closed || (surface === true && oriented), count: n };
  }

  // Smooth shading: the normal at each triangle corner, the area-weighted mean of the normals
  // of the triangles about that vertex that meet this one at less than CREASE_ANGLE (so that
  // a rim or a cap keeps its edge).
  function cornerNormals(idx, normals, pos, n) {
    var faces = idx.length / 3;
    var area = new Float64Array(faces);
    var around = [];
    for (var v = 0; v < n; v += 1) {
      around.push([]);
    }
    for (var f = 0; f < faces; f += 1) {
      var p = vertex(pos, idx[3 * f]);
      area[f] = length(cross(sub(vertex(pos, idx[3 * f + 1]), p), sub(vertex(pos, idx[3 * f + 2]), p)));
      for (var k = 0; k < 3; k += 1) {
        around[idx[3 * f + k]].push(f);
      }
    }
    var minCos = Math.cos(CREASE_ANGLE);
    var out = new Float64Array(3 * idx.length);
    for (var g = 0; g < faces; g += 1) {
      var own = [normals[3 * g], normals[3 * g + 1], normals[3 * g + 2]];
      for (var c = 0; c < 3; c += 1) {
        var sum = [0, 0, 0];
        var list = around[idx[3 * g + c]];
        for (var j = 0; j < list.length; j += 1) {
          var h = list[j];
          var other = [normals[3 * h], normals[3 * h + 1], normals[3 * h + 2]];
          if (dot(own, other) >= minCos) {
            sum = add(sum, scale(other, area[h]));
          }
        }
        var mean = normalize(sum) || own;
        out[9 * g + 3 * c] = mean[0];
        out[9 * g + 3 * c + 1] = mean[1];
        out[9 * g + 3 * c + 2] = mean[2];
      }
    }
    return out;
  }

  function vertex(pos, i) {
    return [pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]];
  }

  // Generated meshes: a cone's lateral surface (open) and a closed cone (arrow head).
  function coneMesh(apex, axis, height, radius, closedBase) {
    var pair = orthonormalPair(axis);
    var vertices = [apex];
    var base = add(apex, scale(axis, height));
    for (var i = 0; i < CIRCLE_SEGMENTS; i += 1) {
      var a = 2 * Math.PI * i / CIRCLE_SEGMENTS;
      vertices.push(add(base, add(scale(pair[0], radius * Math.cos(a)),
        scale(pair[1], radius * Math.sin(a)))));
    }
    var triangles = [];
    for (var j = 0; j < CIRCLE_SEGMENTS; j += 1) {
      var b = 1 + j;
      var c = 1 + (j + 1) % CIRCLE_SEGMENTS;
      triangles.push([0, c, b]);
    }
    if (closedBase) {
      vertices.push(base);
      var centre = vertices.length - 1;
      for (var k = 0; k < CIRCLE_SEGMENTS; k += 1) {
        triangles.push([centre, 1 + k, 1 + (k + 1) % CIRCLE_SEGMENTS]);
      }
    }
    return prepareMesh({ vertices: vertices, triangles: triangles }, 'generated cone');
  }

  var scene = String(data.scene === undefined ? '' : data.scene);
  var unit = String(data.length_unit === undefined ? '' : data.length_unit);
  var objectParts = asArray(data.object, 'object').map(function (mesh, i) {
    return {
      name: String(mesh && mesh.name !== undefined ? mesh.name : 'part ' + (i + 1)),
      color: PART_COLORS[i % PART_COLORS.length],
      mesh: prepareMesh(mesh, 'object[' + i + ']', true)
    };
  });
  var tasks = asArray(data.tasks, 'tasks');
  tasks.forEach(function (task, i) {
    if (!task || typeof task !== 'object') {
      problem('tasks[' + i + '] must be a task');
      tasks[i] = { name: 'task ' + (i + 1), kind: '', grasps: [] };
    } else {
      task.grasps = asArray(task.grasps, 'tasks[' + i + '].grasps');
    }
  });

  // The ball every camera fit uses: from the data, or from the vertices when it is unusable.
  var home = { center: [0, 0, 0], radius: 1 };
  (function fitBall() {
    if (isVec3(data.center) && isNumber(data.radius) && data.radius > 0) {
      home.center = data.center.slice();
      home.radius = data.radius;
      return;
    }
    problem('center and radius must be a point and a positive length (got ' +
      JSON.stringify(data.center) + ', ' + JSON.stringify(data.radius) + ')');
    var lo = [Infinity, Infinity, Infinity];
    var hi = [-Infinity, -Infinity, -Infinity];
    objectParts.forEach(function (part) {
      if (!part.mesh) {
        return;
      }
      for (var i = 0; i < part.mesh.count; i += 1) {
        for (var k = 0; k < 3; k += 1) {
          lo[k] = Math.min(lo[k], part.mesh.pos[3 * i + k]);
          hi[k] = Math.max(hi[k], part.mesh.pos[3 * i + k]);
        }
      }
    });
    if (lo[0] <= hi[0]) {
      home.center = scale(add(lo, hi), 0.5);
      home.radius = Math.max(length(sub(hi, lo)) / 2, 1e-9);
    }
  })();

  // What one grasp draws, prepared once when it is selected.
  function prepareGrasp(grasp, where) {
    var out = { meshes: [], lines: [], points: [], labels: [] };
    var hand = grasp && grasp.hand;
    if (!hand) {
      problem(where + '.hand is missing');
      return out;
    }
    var linkRadius = isNumber(hand.link_radius) && hand.link_radius > 0 ? hand.link_radius
      : 0.01 * home.radius;
    var palm = prepareMesh(hand.palm, where + '.hand.palm');
    if (palm) {
      out.meshes.push({ mesh: palm, color: COLORS.palm, group: 'hand', alpha: 1, disc: true });
      // A flat palm (the disc of grasplan's view data) splits the drawing (see render): its
      // plane, from its first triangle.
      if (palm.idx.length >= 3) {
        var a0 = vertex(palm.pos, palm.idx[0]);
        var n0 = normalize(cross(sub(vertex(palm.pos, palm.idx[1]), a0),
          sub(vertex(palm.pos, palm.idx[2]), a0)));
        var flat = n0 !== null;
        for (var v = 0; flat && v < palm.count; v += 1) {
          flat = Math.abs(dot(n0, sub(vertex(palm.pos, v), a0))) <= 1e-4 * home.radius;
        }
        if (flat) {
          out.plane = { point: a0, normal: n0, center: a0,
            rim: Array.prototype.slice.call(palm.idx).map(function (i) { return vertex(palm.pos, i); }) };
        }
      }
    }
    if (isVec3(hand.axle && hand.axle[0]) && isVec3(hand.axle[1])) {
      out.lines.push({ a: hand.axle[0], b: hand.axle[1], width: 2.4 * linkRadius,
        color: COLORS.link, group: 'hand' });
    } else {
      problem(where + '.hand.axle must be two points');
    }
    asArray(hand.links, where + '.hand.links').forEach(function (chain, f) {
      var points = asArray(chain, where + '.hand.links[' + f + ']');
      for (var i = 0; i + 1 < points.length; i += 1) {
        if (checkVec3(points[i], where + '.hand.links[' + f + '][' + i + ']') &&
            checkVec3(points[i + 1], where + '.hand.links[' + f + '][' + (i + 1) + ']')) {
          out.lines.push({ a: points[i], b: points[i + 1], width: 2 * linkRadius,
            color: COLORS.link, group: 'hand' });
        }
      }
    });
    asArray(hand.tips, where + '.hand.tips').forEach(function (tip, f) {
      var mesh = prepareMesh(tip, where + '.hand.tips[' + f + ']');
      if (mesh) {
        out.meshes.push({ mesh: mesh, color: COLORS.tip, group: 'hand', alpha: TIP_ALPHA });
      }
    });
    if (hand.bodies !== undefined) {
      asArray(hand.bodies, where + '.hand.bodies').forEach(function (body, b) {
        var mesh = prepareMesh(body, where + '.hand.bodies[' + b + ']');
        if (mesh) {
          out.meshes.push({ mesh: mesh, color: COLORS.link, group: 'hand', alpha: 1 });
        }
      });
    }
    asArray(grasp.contacts, where + '.contacts').forEach(function (c, i) {
      var at = where + '.contacts[' + i + ']';
      if (!c || !checkVec3(c.position, at + '.position') || !checkVec3(c.normal, at + '.normal')) {
        return;
      }
      var n = normalize(c.normal);
      var len = c.arrow_length;
      if (!n) {
        problem(at + '.normal must not be zero');
        return;
      }
      if (!(isNumber(len) && len > 0)) {
        problem(at + '.arrow_length must be a positive length (got ' + JSON.stringify(len) + ')');
        return;
      }
      var p = c.position;
      var out_ = scale(n, -1); // outward from the object
      var head = 0.28 * len;
      // Layered by a point outside the object, on its normal (the contact is on the surface).
      out.points.push({ p: p, color: COLORS.contact, group: 'contacts',
        ref: add(p, scale(out_, 0.5 * len)) });
      out.lines.push({ a: add(p, scale(out_, len)), b: add(p, scale(out_, head)),
        width: 0.045 * len, color: COLORS.normal, group: 'contacts' });
      var headMesh = coneMesh(p, out_, head, 0.11 * len, true);
      if (headMesh) {
        out.meshes.push({ mesh: headMesh, color: COLORS.normal, group: 'contacts', alpha: 1 });
      }
      var half = c.cone_half_angle;
      if (!(isNumber(half) && half >= 0 && half < Math.PI / 2)) {
        problem(at + '.cone_half_angle must be in [0, π/2) rad (got ' + JSON.stringify(half) + ')');
      } else if (half > 0) {
        var slant = 0.85 * len;
        var cone = coneMesh(p, out_, slant * Math.cos(half), slant * Math.sin(half), false);
        if (cone) {
          out.meshes.push({ mesh: cone, color: COLORS.cone, group: 'cones', alpha: CONE_ALPHA });
        }
      }
      out.labels.push({ p: add(p, scale(out_, 1.08 * len)), at: p, outward: out_,
        text: String(c.by), group: 'contacts' });
    });
    return out;
  }

  // ---------------------------------------------------------------- selection

  var state = { task: 0, grasp: 0, prepared: null };

  function formatQ(q) {
    if (q === null || q === undefined) {
      return 'cannot hold';
    }
    if (!isNumber(q)) {
      return String(q);
    }
    return q === 0 || Math.abs(q) >= 1e-3 ? q.toFixed(4) : q.toExponential(3);
  }
  function qText(q) {
    return q === null || q === undefined ? 'cannot hold' : 'Q = ' + formatQ(q);
  }

  function currentTask() { return tasks[state.task]; }
  function currentGrasp() {
    var task = currentTask();
    return task && task.grasps.length > 0 ? task.grasps[state.grasp] : null;
  }

  function select(taskIndex, graspIndex) {
    state.task = Math.max(0, Math.min(tasks.length - 1, taskIndex));
    var task = currentTask();
    var count = task ? task.grasps.length : 0;
    state.grasp = count > 0 ? Math.max(0, Math.min(count - 1, graspIndex)) : 0;
    var grasp = currentGrasp();
    state.prepared = grasp
      ? prepareGrasp(grasp, 'tasks[' + state.task + '].grasps[' + state.grasp + ']')
      : null;
    updatePanel();
    if (task && window.history && window.history.replaceState) {
      var hash = '#task=' + (state.task + 1) + (grasp ? '&grasp=' + (state.grasp + 1) : '');
      try {
        window.history.replaceState(null, '', hash);
      } catch (err) {
        // Some browsers refuse replaceState on file: pages; the view works without it.
      }
    }
    document.body.dataset.task = task ? String(state.task + 1) : '0';
    document.body.dataset.grasp = grasp ? String(state.grasp + 1) : '0';
    requestRender();
  }

  function updatePanel() {
    var task = currentTask();
    var grasp = currentGrasp();
    var list = $('grasp-list');
    while (list.firstChild) {
      list.removeChild(list.firstChild);
    }
    $('task-select').value = String(state.task);
    if (!task) {
      $('task-kind').textContent = 'This scene has no task.';
      $('grasp-info').hidden = true;
      $('no-grasp').hidden = true;
      return;
    }
    $('task-kind').textContent = (task.kind ? task.kind + ' task; ' : '') +
      (task.grasps.length === 0 ? 'no grasp' : task.grasps.length === 1 ? 'the best grasp'
        : 'the best ' + task.grasps.length + ' grasps, best first');
    task.grasps.forEach(function (g, i) {
      var button = document.createElement('button');
      button.type = 'button';
      button.setAttribute('role', 'option');
      button.setAttribute('aria-selected', i === state.grasp ? 'true' : 'false');
      var left = document.createElement('span');
      left.textContent = '#' + (g.rank !== undefined ? g.rank : i + 1) + '  grasp ' + g.id;
      var right = document.createElement('span');
      right.className = g.q === null || g.q === undefined ? 'q cannot' : 'q';
      right.textContent = g.q === null || g.q === undefined ? 'cannot hold' : formatQ(g.q);
      button.appendChild(left);
      button.appendChild(right);
      button.addEventListener('click', function () { select(state.task, i); });
      list.appendChild(button);
    });
    var noGrasp = $('no-grasp');
    if (!grasp) {
      noGrasp.textContent = 'No grasp holds task \u201c' + task.name + '\u201d: no feasible ' +
        'grasp balances all of its wrenches. The object is shown alone.';
      noGrasp.hidden = false;
      $('grasp-info').hidden = true;
      return;
    }
    noGrasp.hidden = true;
    $('grasp-info').hidden = false;
    $('grasp-q').textContent = qText(grasp.q);
    $('grasp-q').className = grasp.q === null || grasp.q === undefined ? 'cannot' : '';
    $('grasp-title').textContent = 'rank ' + grasp.rank + ' under task \u201c' + task.name +
      '\u201d, grasp ' + grasp.id + ' of the report' +
      (grasp.rank === 1 && isNumber(grasp.q) ? ' (the optimum)' : '');
    $('grasp-placement').textContent = String(grasp.placement === undefined ? '' : grasp.placement);
  }

  function buildPanel() {
    $('scene-name').textContent = scene;
    document.title = 'grasplan \u2014 ' + scene;
    $('scene-sub').textContent = objectParts.length + ' object part' +
      (objectParts.length === 1 ? '' : 's') + ', ' + tasks.length + ' task' +
      (tasks.length === 1 ? '' : 's') + '; lengths in ' + unit + ', object frame';
    var selectBox = $('task-select');
    tasks.forEach(function (task, i) {
      var option = document.createElement('option');
      option.value = String(i);
      var best = task.grasps.length > 0 ? qText(task.grasps[0].q) : 'no grasp';
      option.textContent = String(task.name) + ' \u2014 ' + best;
      selectBox.appendChild(option);
    });
    selectBox.disabled = tasks.length === 0;
    selectBox.addEventListener('change', function () {
      select(parseInt(selectBox.value, 10), 0);
    });
    var legend = $('legend');
    function entry(color, text, alpha) {
      var li = document.createElement('li');
      var swatch = document.createElement('span');
      swatch.className = 'swatch';
      swatch.style.background = color;
      swatch.style.opacity = alpha === undefined ? '1' : String(Math.max(alpha, 0.45));
      var label = document.createElement('span');
      label.textContent = text;
      li.appendChild(swatch);
      li.appendChild(label);
      legend.appendChild(li);
    }
    objectParts.forEach(function (part) { entry(part.color, 'object part ' + part.name); });
    entry(COLORS.palm, 'palm; axle and links');
    entry(COLORS.tip, 'fingertips', TIP_ALPHA);
    entry(COLORS.contact, 'contact point; inward normal');
    entry(COLORS.cone, 'friction cone (half-angle atan \u03bc)', CONE_ALPHA);
    document.body.dataset.partColors = objectParts.map(function (p) { return p.color; }).join(',');
    ['show-hand', 'show-contacts', 'show-cones', 'see-through'].forEach(function (id) {
      $(id).addEventListener('change', requestRender);
    });
    $('reset-view').addEventListener('click', function () { resetCamera(); requestRender(); });
    $('panel-toggle').addEventListener('click', togglePanel);
  }

  // Folds the panel to its title (for small windows), or unfolds it.
  function togglePanel() {
    var panel = $('panel');
    var collapsed = panel.classList.toggle('collapsed');
    var button = $('panel-toggle');
    button.textContent = collapsed ? '+' : '\u2212';
    button.title = collapsed ? 'Show the panel (P)' : 'Hide the panel (P)';
    button.setAttribute('aria-expanded', collapsed ? 'false' : 'true');
    requestRender();
  }

  // The selection asked for by the page's address: #task=N&grasp=M (both from 1; the task
  // may also be given by name). A bad request leaves the default and says why.
  function selectionFromAddress() {
    var text = window.location.hash.replace(/^#/, '') || window.location.search.replace(/^\?/, '');
    var want = { task: 0, grasp: 0 };
    var notes = [];
    text.split('&').forEach(function (pair) {
      if (!pair) {
        return;
      }
      var eq = pair.indexOf('=');
      var key = decodeURIComponent(eq < 0 ? pair : pair.slice(0, eq));
      var value = eq < 0 ? '' : decodeURIComponent(pair.slice(eq + 1).replace(/\+/g, ' '));
      var number = /^[0-9]+$/.test(value) ? parseInt(value, 10) : NaN;
      if (key === 'task') {
        var byName = -1;
        tasks.forEach(function (t, i) { if (byName < 0 && String(t.name) === value) { byName = i; } });
        if (byName >= 0) {
          want.task = byName;
        } else if (number >= 1 && number <= tasks.length) {
          want.task = number - 1;
        } else {
          notes.push('the link asks for task \u201c' + value + '\u201d; the tasks are 1 to ' +
            tasks.length + ' or their names');
        }
      } else if (key === 'grasp') {
        if (number >= 1) {
          want.grasp = number - 1;
        } else {
          notes.push('the link asks for grasp \u201c' + value + '\u201d; grasps are ranks from 1');
        }
      }
    });
    var task = tasks[want.task];
    if (task && want.grasp > 0 && want.grasp >= task.grasps.length) {
      notes.push('the link asks for grasp ' + (want.grasp + 1) + ' of task \u201c' + task.name +
        '\u201d, which shows ' + task.grasps.length);
      want.grasp = 0;
    }
    var notice = $('link-notice');
    notice.textContent = notes.length > 0 ? 'Note: ' + notes.join('; ') + '.' : '';
    notice.hidden = notes.length === 0;
    return want;
  }

  // ---------------------------------------------------------------- camera

  var canvas = $('view');
  var ctx = canvas.getContext('2d');
  var camera = {};

  // The home view: the whole scene, from 22° above, three-quarters from the side the selected
  // grasp's hand comes from (so the palm and fingers are in front); from −x, −y without one.
  function resetCamera() {
    camera.target = home.center.slice();
    camera.yaw = -125 * Math.PI / 180;
    camera.pitch = 22 * Math.PI / 180;
    var grasp = currentGrasp();
    var axle = grasp && grasp.hand && grasp.hand.axle;
    if (axle && isVec3(axle[0]) && isVec3(axle[1])) {
      var back = sub(axle[0], axle[1]); // from the palm towards the hand's origin
      if (Math.sqrt(back[0] * back[0] + back[1] * back[1]) > 0.2 * length(back)) {
        camera.yaw = Math.atan2(back[1], back[0]) + 50 * Math.PI / 180;
      }
    }
    camera.distance = fitDistance();
  }

  // The distance at which the home ball fills the free part of the window.
  function fitDistance() {
    var view = viewport();
    var vertical = FOV;
    var horizontal = 2 * Math.atan(Math.tan(FOV / 2) * view.freeWidth / view.height);
    var angle = Math.min(vertical, horizontal);
    return 1.08 * home.radius / Math.sin(angle / 2);
  }

  // The canvas size in CSS pixels, and the part of it the panel does not cover.
  function viewport() {
    var width = Math.max(canvas.clientWidth, 1);
    var height = Math.max(canvas.clientHeight, 1);
    var panel = $('panel');
    var covered = width > 640 && !panel.classList.contains('collapsed')
      ? panel.offsetLeft + panel.offsetWidth : 0;
    return { width: width, height: height, left: covered, freeWidth: Math.max(width - covered, 1) };
  }

  function cameraFrame() {
    var view = viewport();
    var cp = Math.cos(camera.pitch);
    var back = [cp * Math.cos(camera.yaw), cp * Math.sin(camera.yaw), Math.sin(camera.pitch)];
    var eye = add(camera.target, scale(back, camera.distance));
    var forward = scale(back, -1);
    var right = normalize(cross(forward, [0, 0, 1])) || [1, 0, 0];
    var up = cross(right, forward);
    return {
      eye: eye, right: right, up: up, forward: forward,
      focal: (view.height / 2) / Math.tan(FOV / 2),
      cx: view.left + view.freeWidth / 2, cy: view.height / 2,
      near: 1e-3 * home.radius,
      view: view
    };
  }

  // ---------------------------------------------------------------- drawing

  var renderQueued = false;
  var frames = 0;
  // While the view moves, a scene whose smooth frame takes longer than SMOOTH_BUDGET_MS is
  // drawn flat-shaded, and smooth again once it rests for SETTLE_MS.
  var SMOOTH_BUDGET_MS = 30;
  var SETTLE_MS = 150;
  var smoothMs = 0;
  var moving = false;
  var settleTimer = null;
  function requestRender() {
    if (renderQueued || !started) {
      return;
    }
    renderQueued = true;
    window.requestAnimationFrame(function () {
      renderQueued = false;
      render();
    });
  }
  function requestMotionRender() {
    moving = true;
    if (settleTimer !== null) {
      window.clearTimeout(settleTimer);
    }
    settleTimer = window.setTimeout(function () {
      settleTimer = null;
      moving = false;
      requestRender();
    }, SETTLE_MS);
    requestRender();
  }

  function shadeColor(rgb, intensity, alpha) {
    var r = Math.round(Math.min(255, rgb[0] * intensity));
    var g = Math.round(Math.min(255, rgb[1] * intensity));
    var b = Math.round(Math.min(255, rgb[2] * intensity));
    return alpha >= 1 ? 'rgb(' + r + ',' + g + ',' + b + ')'
      : 'rgba(' + r + ',' + g + ',' + b + ',' + alpha + ')';
  }

  function lambert(cosine) {
    return AMBIENT + DIFFUSE * Math.max(0, cosine);
  }

  // The fill of a triangle with intensities i0, i1, i2 at its corners: Gouraud shading. The
  // intensity is linear over the triangle, I(x) = I_min + g·(x − x_min), so a linear gradient
  // from the darkest corner along g, spanning I_min to I_max, is exact.
  function triangleFill(pr) {
    var lo = Math.min(pr.i0, pr.i1, pr.i2);
    var hi = Math.max(pr.i0, pr.i1, pr.i2);
    if (hi - lo < 0.004) {
      return shadeColor(pr.rgb, (pr.i0 + pr.i1 + pr.i2) / 3, pr.alpha);
    }
    var e1x = pr.x1 - pr.x0;
    var e1y = pr.y1 - pr.y0;
    var e2x = pr.x2 - pr.x0;
    var e2y = pr.y2 - pr.y0;
    var det = e1x * e2y - e1y * e2x;
    if (Math.abs(det) < 1e-9) {
      return shadeColor(pr.rgb, (pr.i0 + pr.i1 + pr.i2) / 3, pr.alpha);
    }
    var d1 = pr.i1 - pr.i0;
    var d2 = pr.i2 - pr.i0;
    var gx = (d1 * e2y - d2 * e1y) / det;
    var gy = (e1x * d2 - e2x * d1) / det;
    var gg = gx * gx + gy * gy;
    var ax = pr.x0;
    var ay = pr.y0;
    if (lo === pr.i1) {
      ax = pr.x1;
      ay = pr.y1;
    } else if (lo === pr.i2) {
      ax = pr.x2;
      ay = pr.y2;
    }
    var reach = (hi - lo) / gg;
    var gradient = ctx.createLinearGradient(ax, ay, ax + gx * reach, ay + gy * reach);
    gradient.addColorStop(0, shadeColor(pr.rgb, lo, pr.alpha));
    gradient.addColorStop(1, shadeColor(pr.rgb, hi, pr.alpha));
    return gradient;
  }

  var rgbCache = {};
  function rgbOf(hex) {
    if (!rgbCache[hex]) {
      rgbCache[hex] = hexToRgb(hex);
    }
    return rgbCache[hex];
  }

  function render() {
    var begun = window.performance ? window.performance.now() : Date.now();
    var smooth = !moving || smoothMs <= SMOOTH_BUDGET_MS;
    var cam = cameraFrame();
    var view = cam.view;
    var dpr = window.devicePixelRatio || 1;
    var w = Math.round(view.width * dpr);
    var h = Math.round(view.height * dpr);
    if (canvas.width !== w || canvas.height !== h) {
      canvas.width = w;
      canvas.height = h;
    }
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.fillStyle = COLORS.background;
    ctx.fillRect(0, 0, view.width, view.height);

    // The light comes from the upper left, slightly behind the viewer; its direction moves
    // with the camera so the side in view is always lit.
    var light = normalize(add(add(scale(cam.right, -0.45), scale(cam.up, 0.6)),
      scale(cam.forward, -0.65)));

    var show = {
      hand: $('show-hand').checked,
      contacts: $('show-contacts').checked,
      cones: $('show-cones').checked
    };
    var objectAlpha = $('see-through').checked ? SEE_THROUGH_ALPHA : 1;
    var meshes = [];
    objectParts.forEach(function (part) {
      if (part.mesh) {
        meshes.push({ mesh: part.mesh, color: part.color, group: 'object', alpha: objectAlpha });
      }
    });
    var g = state.prepared || { meshes: [], lines: [], points: [], labels: [] };
    function shown(item) { return item.group === 'object' || show[item.group]; }
    g.meshes.forEach(function (m) { if (shown(m)) { meshes.push(m); } });

    // Layers: what lies beyond the palm disc's plane (seen from the eye) is drawn first, then
    // the disc, then what lies on the eye's side, triangles crossing the plane cut in two
    // (exact for the disc, which touches the object at the palm contact, where sorting by
    // depth alone puts object faces in front of it); labels last.
    var plane = null;
    if (g.plane && show.hand) {
      var eyeSide = dot(g.plane.normal, sub(cam.eye, g.plane.point));
      if (Math.abs(eyeSide) > 1e-9 * home.radius) {
        plane = { point: g.plane.point, normal: eyeSide > 0 ? g.plane.normal
          : scale(g.plane.normal, -1), tol: 1e-4 * home.radius };
      }
    }
    function sideOf(p) { return plane ? dot(plane.normal, sub(p, plane.point)) : 0; }
    function layerOf(p) { return plane && sideOf(p) > plane.tol ? 2 : 0; }

    var prims = [];
    var triangles = 0;
    function pushTriangle(layer, v, item, rgb) {
      prims.push({
        kind: 0,
        layer: layer,
        z: (v[0].z + v[1].z + v[2].z) / 3,
        x0: v[0].x, y0: v[0].y, x1: v[1].x, y1: v[1].y, x2: v[2].x, y2: v[2].y,
        i0: v[0].i, i1: v[1].i, i2: v[2].i,
        rgb: rgb,
        alpha: item.alpha
      });
      triangles += 1;
    }
    // The point where the edge from corner u to corner w (signed distances su, sw to the
    // plane, of opposite signs) crosses the plane, projected, its shade interpolated.
    function cutCorner(pos, u, w, su, sw) {
      var f = su / (su - sw);
      var pu = vertex(pos, u.vi);
      var pj = project(add(pu, scale(sub(vertex(pos, w.vi), pu), f)));
      return { x: pj.x, y: pj.y, z: pj.z, i: u.i + (w.i - u.i) * f };
    }
    meshes.forEach(function (item) {
      var mesh = item.mesh;
      var n = mesh.count;
      var sx = new Float64Array(n);
      var sy = new Float64Array(n);
      var sz = new Float64Array(n);
      // Each vertex's signed distance to the palm disc's plane (eye side positive), when the
      // plane splits this mesh.
      var cutting = plane && !item.disc;
      var sd = cutting ? new Float64Array(n) : null;
      for (var i = 0; i < n; i += 1) {
        var d = [mesh.pos[3 * i] - cam.eye[0], mesh.pos[3 * i + 1] - cam.eye[1],
          mesh.pos[3 * i + 2] - cam.eye[2]];
        var z = dot(d, cam.forward);
        sz[i] = z;
        sx[i] = cam.cx + cam.focal * dot(d, cam.right) / z;
        sy[i] = cam.cy - cam.focal * dot(d, cam.up) / z;
        if (cutting) {
          sd[i] = sideOf(vertex(mesh.pos, i));
        }
      }
      var rgb = rgbOf(item.color);
      for (var t = 0; t < mesh.idx.length; t += 3) {
        var a = mesh.idx[t];
        var b = mesh.idx[t + 1];
        var c = mesh.idx[t + 2];
        if (sz[a] < cam.near || sz[b] < cam.near || sz[c] < cam.near) {
          continue;
        }
        var nrm = [mesh.normals[t], mesh.normals[t + 1], mesh.normals[t + 2]];
        var toEye = sub(cam.eye, [mesh.pos[3 * a], mesh.pos[3 * a + 1], mesh.pos[3 * a + 2]]);
        var facing = dot(nrm, toEye) >= 0;
        if (!facing && mesh.cull) {
          continue;
        }
        var side = facing ? 1 : -1;
        var cn = mesh.corners;
        var q = 3 * t;
        var corner = [a, b, c].map(function (vi, k) {
          return { vi: vi, x: sx[vi], y: sy[vi], z: sz[vi],
            i: lambert(side * (cn[q + 3 * k] * light[0] + cn[q + 3 * k + 1] * light[1] +
              cn[q + 3 * k + 2] * light[2])) };
        });
        if (!plane || item.disc) {
          pushTriangle(plane ? 1 : 0, corner, item, rgb);
          continue;
        }
        var tol = plane.tol;
        if (sd[a] <= tol && sd[b] <= tol && sd[c] <= tol) {
          pushTriangle(0, corner, item, rgb);
          continue;
        }
        if (sd[a] >= -tol && sd[b] >= -tol && sd[c] >= -tol) {
          pushTriangle(2, corner, item, rgb);
          continue;
        }
        // One corner alone on its side: a triangle there, a quadrilateral on the other.
        var lone = 0;
        for (var l = 0; l < 3; l += 1) {
          var sl = sd[corner[l].vi];
          var sj = sd[corner[(l + 1) % 3].vi];
          var sk = sd[corner[(l + 2) % 3].vi];
          if ((sl > tol && sj <= tol && sk <= tol) || (sl < -tol && sj >= -tol && sk >= -tol)) {
            lone = l;
          }
        }
        var vi0 = corner[lone];
        var vj = corner[(lone + 1) % 3];
        var vk = corner[(lone + 2) % 3];
        var cj = cutCorner(mesh.pos, vi0, vj, sd[vi0.vi], sd[vj.vi]);
        var ck = cutCorner(mesh.pos, vi0, vk, sd[vi0.vi], sd[vk.vi]);
        var loneLayer = sd[vi0.vi] > 0 ? 2 : 0;
        pushTriangle(loneLayer, [vi0, cj, ck], item, rgb);
        pushTriangle(2 - loneLayer, [cj, vj, vk], item, rgb);
        pushTriangle(2 - loneLayer, [cj, vk, ck], item, rgb);
      }
    });

    function project(p) {
      var d = sub(p, cam.eye);
      var z = dot(d, cam.forward);
      return { x: cam.cx + cam.focal * dot(d, cam.right) / z,
        y: cam.cy - cam.focal * dot(d, cam.up) / z, z: z };
    }

    g.lines.forEach(function (line) {
      if (!shown(line)) {
        return;
      }
      var axis = normalize(sub(line.b, line.a));
      // A tube lit by the light: brightest when it lies across the light.
      var across = axis ? Math.sqrt(Math.max(0, 1 - Math.pow(dot(axis, light), 2))) : 1;
      var stroke = shadeColor(rgbOf(line.color), AMBIENT + DIFFUSE * across, 1);
      var prev = project(line.a);
      for (var i = 1; i <= LINE_PIECES; i += 1) {
        var next = project(add(line.a, scale(sub(line.b, line.a), i / LINE_PIECES)));
        if (prev.z > cam.near && next.z > cam.near) {
          var z = (prev.z + next.z) / 2;
          var mid = add(line.a, scale(sub(line.b, line.a), (i - 0.5) / LINE_PIECES));
          prims.push({ kind: 1, layer: layerOf(mid), z: z, x0: prev.x, y0: prev.y,
            x1: next.x, y1: next.y, width: Math.max(1.5, line.width * cam.focal / z),
            stroke: stroke });
        }
        prev = next;
      }
    });

    var bias = 0.02 * home.radius;
    g.points.forEach(function (point) {
      if (!shown(point)) {
        return;
      }
      var s = project(point.p);
      if (s.z > cam.near) {
        prims.push({ kind: 2, layer: layerOf(point.ref || point.p), z: s.z - bias, x0: s.x,
          y0: s.y, fill: point.color });
      }
    });

    // Labels go on top; the name of a contact on the far side of the object is faint.
    g.labels.forEach(function (label) {
      if (!shown(label)) {
        return;
      }
      var s = project(label.p);
      if (s.z > cam.near) {
        var facing = dot(label.outward, sub(cam.eye, label.at)) > 0;
        prims.push({ kind: 3, layer: 3, z: -Infinity, x0: s.x, y0: s.y, text: label.text,
          alpha: facing ? 1 : 0.35 });
      }
    });

    prims.sort(function (p, q) { return (p.layer - q.layer) || (q.z - p.z); });

    ctx.lineJoin = 'round';
    for (var k = 0; k < prims.length; k += 1) {
      var pr = prims[k];
      if (pr.kind === 0) {
        ctx.beginPath();
        ctx.moveTo(pr.x0, pr.y0);
        ctx.lineTo(pr.x1, pr.y1);
        ctx.lineTo(pr.x2, pr.y2);
        ctx.closePath();
        var fill = smooth ? triangleFill(pr)
          : shadeColor(pr.rgb, (pr.i0 + pr.i1 + pr.i2) / 3, pr.alpha);
        ctx.fillStyle = fill;
        ctx.fill();
        if (pr.alpha >= 1) {
          // Covers the hairline seams that anti-aliasing leaves between neighbours.
          ctx.strokeStyle = fill;
          ctx.lineWidth = 0.7;
          ctx.stroke();
        }
      } else if (pr.kind === 1) {
        ctx.beginPath();
        ctx.moveTo(pr.x0, pr.y0);
        ctx.lineTo(pr.x1, pr.y1);
        ctx.strokeStyle = pr.stroke;
        ctx.lineWidth = pr.width;
        ctx.lineCap = 'round';
        ctx.stroke();
      } else if (pr.kind === 3) {
        ctx.font = '12px system-ui, sans-serif';
        ctx.textAlign = 'center';
        ctx.textBaseline = 'middle';
        ctx.lineWidth = 3;
        ctx.globalAlpha = pr.alpha;
        ctx.strokeStyle = 'rgba(238,240,243,0.9)';
        ctx.strokeText(pr.text, pr.x0, pr.y0);
        ctx.fillStyle = COLORS.label;
        ctx.fillText(pr.text, pr.x0, pr.y0);
        ctx.globalAlpha = 1;
      } else {
        ctx.beginPath();
        ctx.arc(pr.x0, pr.y0, 4.5, 0, 2 * Math.PI);
        ctx.fillStyle = pr.fill;
        ctx.fill();
        ctx.lineWidth = 1.5;
        ctx.strokeStyle = '#ffffff';
        ctx.stroke();
      }
    }

    drawTriad(cam, view);
    if (!currentGrasp() && currentTask()) {
      ctx.font = '600 15px system-ui, sans-serif';
      ctx.textAlign = 'center';
      ctx.fillStyle = '#8a4b12';
      ctx.fillText('No grasp holds task \u201c' + currentTask().name + '\u201d',
        cam.cx, view.height - 36);
    }

    frames += 1;
    var took = (window.performance ? window.performance.now() : Date.now()) - begun;
    if (smooth) {
      smoothMs = took;
    }
    document.body.dataset.frameMs = took.toFixed(1);
    document.body.dataset.frames = String(frames);
    document.body.dataset.triangles = String(triangles);
    // For tests: the flat palm's centre on the page and its smallest projected radius (CSS
    // pixels), when it splits the drawing.
    if (plane) {
      var pc = project(g.plane.center);
      var reach = g.plane.rim.reduce(function (m, p) {
        var s = project(p);
        var d = Math.hypot(s.x - pc.x, s.y - pc.y);
        return d > 0 && d < m ? d : m;
      }, Infinity);
      document.body.dataset.palmDisc = [pc.x, pc.y, reach].map(function (v) {
        return v.toFixed(1);
      }).join(',');
    } else {
      delete document.body.dataset.palmDisc;
    }
    document.body.dataset.rendered = '1';
  }

  // The axes of F_O, in the lower right corner, turning with the view.
  function drawTriad(cam, view) {
    var size = 34;
    var ox = view.width - 58;
    var oy = view.height - 58;
    var axes = [
      { e: [1, 0, 0], name: 'x', color: '#c8463c' },
      { e: [0, 1, 0], name: 'y', color: '#3f9a4a' },
      { e: [0, 0, 1], name: 'z', color: '#3b6fc4' }
    ];
    axes.sort(function (a, b) { return dot(b.e, cam.forward) - dot(a.e, cam.forward); });
    ctx.beginPath();
    ctx.arc(ox, oy, size + 14, 0, 2 * Math.PI);
    ctx.fillStyle = 'rgba(255,255,255,0.7)';
    ctx.fill();
    ctx.font = '600 12px system-ui, sans-serif';
    ctx.textAlign = 'center';
    ctx.textBaseline = 'middle';
    axes.forEach(function (axis) {
      var x = ox + size * dot(axis.e, cam.right);
      var y = oy - size * dot(axis.e, cam.up);
      ctx.beginPath();
      ctx.moveTo(ox, oy);
      ctx.lineTo(x, y);
      ctx.strokeStyle = axis.color;
      ctx.lineWidth = 3;
      ctx.lineCap = 'round';
      ctx.stroke();
      ctx.fillStyle = axis.color;
      ctx.fillText(axis.name, ox + (size + 9) * dot(axis.e, cam.right),
        oy - (size + 9) * dot(axis.e, cam.up));
    });
    ctx.fillStyle = '#5b6573';
    ctx.font = '11px system-ui, sans-serif';
    ctx.fillText('F_O', ox - size - 2, oy + size + 4);
  }

  // ---------------------------------------------------------------- interaction

  var pointers = new Map();
  var gesture = null;

  function orbit(dx, dy) {
    camera.yaw -= dx * 0.008;
    camera.pitch = Math.max(-1.55, Math.min(1.55, camera.pitch + dy * 0.008));
  }
  function pan(dx, dy) {
    var cam = cameraFrame();
    var perPixel = camera.distance / cam.focal;
    camera.target = add(camera.target, add(scale(cam.right, -dx * perPixel),
      scale(cam.up, dy * perPixel)));
  }
  function zoom(factor) {
    var min = 0.05 * home.radius;
    var max = 50 * home.radius;
    camera.distance = Math.max(min, Math.min(max, camera.distance * factor));
  }

  function pinchState() {
    var pts = Array.from(pointers.values());
    var dx = pts[1].x - pts[0].x;
    var dy = pts[1].y - pts[0].y;
    return { span: Math.max(Math.sqrt(dx * dx + dy * dy), 1), x: (pts[0].x + pts[1].x) / 2,
      y: (pts[0].y + pts[1].y) / 2 };
  }

  canvas.addEventListener('pointerdown', function (event) {
    try {
      canvas.setPointerCapture(event.pointerId);
    } catch (err) {
      // A pointer the browser no longer tracks (or a synthetic one): drag without capture.
    }
    pointers.set(event.pointerId, { x: event.clientX, y: event.clientY });
    canvas.classList.add('dragging');
    if (pointers.size === 2) {
      gesture = { kind: 'pinch', last: pinchState() };
    } else if (pointers.size === 1) {
      var panning = event.button === 2 || event.shiftKey || event.ctrlKey;
      gesture = { kind: panning ? 'pan' : 'orbit', x: event.clientX, y: event.clientY };
    }
    event.preventDefault();
  });
  canvas.addEventListener('pointermove', function (event) {
    if (!pointers.has(event.pointerId) || !gesture) {
      return;
    }
    pointers.set(event.pointerId, { x: event.clientX, y: event.clientY });
    if (gesture.kind === 'pinch' && pointers.size >= 2) {
      var now = pinchState();
      zoom(gesture.last.span / now.span);
      pan(now.x - gesture.last.x, now.y - gesture.last.y);
      gesture.last = now;
    } else if (gesture.kind !== 'pinch') {
      var dx = event.clientX - gesture.x;
      var dy = event.clientY - gesture.y;
      gesture.x = event.clientX;
      gesture.y = event.clientY;
      if (gesture.kind === 'pan') {
        pan(dx, dy);
      } else {
        orbit(dx, dy);
      }
    }
    requestMotionRender();
  });
  function release(event) {
    pointers.delete(event.pointerId);
    if (pointers.size === 0) {
      gesture = null;
      canvas.classList.remove('dragging');
    } else if (pointers.size === 1) {
      var rest = Array.from(pointers.values())[0];
      gesture = { kind: 'orbit', x: rest.x, y: rest.y };
    }
  }
  canvas.addEventListener('pointerup', release);
  canvas.addEventListener('pointercancel', release);
  canvas.addEventListener('contextmenu', function (event) { event.preventDefault(); });
  canvas.addEventListener('wheel', function (event) {
    event.preventDefault();
    var lines = event.deltaMode === 1 ? 16 : event.deltaMode === 2 ? 400 : 1;
    zoom(Math.exp(event.deltaY * lines * 0.0015));
    requestMotionRender();
  }, { passive: false });
  canvas.addEventListener('dblclick', function () { resetCamera(); requestRender(); });

  window.addEventListener('keydown', function (event) {
    var tag = event.target && event.target.tagName;
    if (tag === 'SELECT' || tag === 'INPUT' || event.altKey || event.ctrlKey || event.metaKey) {
      return;
    }
    var task = currentTask();
    var handled = true;
    switch (event.key) {
      case 'r':
      case 'R':
        resetCamera();
        break;
      case 'ArrowRight':
        if (task) { select(state.task, (state.grasp + 1) % Math.max(task.grasps.length, 1)); }
        break;
      case 'ArrowLeft':
        if (task) {
          var count = Math.max(task.grasps.length, 1);
          select(state.task, (state.grasp + count - 1) % count);
        }
        break;
      case 'ArrowDown':
        if (tasks.length > 0) { select((state.task + 1) % tasks.length, 0); }
        break;
      case 'ArrowUp':
        if (tasks.length > 0) { select((state.task + tasks.length - 1) % tasks.length, 0); }
        break;
      case 'p':
      case 'P':
        togglePanel();
        break;
      case '+':
      case '=':
        zoom(1 / 1.15);
        break;
      case '-':
        zoom(1.15);
        break;
      default:
        handled = false;
    }
    if (handled) {
      event.preventDefault();
      requestRender();
    }
  });
  window.addEventListener('resize', requestRender);
  window.addEventListener('hashchange', function () {
    var want = selectionFromAddress();
    if (want.task !== state.task || want.grasp !== state.grasp) {
      select(want.task, want.grasp);
    }
  });

  // ---------------------------------------------------------------- start

  var started = false;
  buildPanel();
  var want = selectionFromAddress();
  select(want.task, want.grasp);
  resetCamera();
  started = true;
  render(); // the first frame at once, so that a page load ends with the scene drawn
  if (problems.length > 0) {
    var notice = $('link-notice');
    notice.textContent = 'The scene data has ' + problems.length + ' problem' +
      (problems.length === 1 ? '' : 's') + '; the first: ' + problems[0];
    notice.hidden = false;
  }
})();
