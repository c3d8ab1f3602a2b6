// The page of `sqe edit`: draws the mesh with three.js, picks handle regions, drags them and
// asks the program for each new state. At most one frame request is in flight: drags that arrive
// meanwhile coalesce into the next one (the latest motion wins). When the mouse rests the page
// asks for a settle: the program solves the state as `sqe deform` would.
'use strict';
(function () {
  const token = document.querySelector('meta[name="sqe-token"]').content;
  const $ = (id) => document.getElementById(id);
  let page = '';  // this page's editing id (from /api/open)

  // ---- talking to the program ----
  async function request(path, body, binary) {
    const init = { method: body === undefined ? 'GET' : 'POST', headers: { 'X-Sqe-Token': token, 'X-Sqe-Page': page } };
    if (body !== undefined) { init.body = JSON.stringify(body); init.headers['Content-Type'] = 'application/json'; }
    const res = await fetch(path, init);
    const type = res.headers.get('Content-Type') || '';
    if (type.startsWith('application/json')) {
      const json = await res.json();
      if (!res.ok || json.error) throw new Error(json.error || ('HTTP ' + res.status));
      return json;
    }
    if (!res.ok) throw new Error((await res.text()) || ('HTTP ' + res.status));
    if (!binary) return res.text();
    return parseBinary(await res.arrayBuffer());
  }

  // [u32 length][json][pad to 8][arrays]: the header and the offset of the arrays.
  function parseBinary(buffer) {
    const length = new DataView(buffer).getUint32(0, true);
    const header = JSON.parse(new TextDecoder().decode(new Uint8Array(buffer, 4, length)));
    const offset = Math.ceil((4 + length) / 8) * 8;
    return { header, buffer, offset };
  }

  let ended = false;  // Quit: the page's elements are gone, replies still arriving are dropped
  function showError(e) { if (!ended) $('error').textContent = e ? String(e.message || e) : ''; }

  // ---- the scene ----
  const canvas = $('canvas');
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(0xfafafa);
  const scene = new THREE.Scene();
  let camera, controls;
  let state = null;         // /api/state
  let rest = null;          // Float64Array |V| x 3
  let triangles = null;     // Uint32Array |F| x 3 (displayed)
  let triangleElement = null;
  let shown = null;         // Float64Array |V| x d: the positions drawn
  let mesh = null, points = null, geometry = null, edges = null, edgePairs = null;
  let planar = false, diagonal = 1;
  let lastField = null, lastFlipped = new Set();

  function resize() {
    const w = canvas.parentElement.clientWidth, h = canvas.parentElement.clientHeight;
    renderer.setSize(w, h, false);
    if (!camera) return;
    if (camera.isOrthographicCamera) {
      const aspect = w / h, half = camera.userData.half;
      camera.left = -half * aspect; camera.right = half * aspect; camera.top = half; camera.bottom = -half;
    } else {
      camera.aspect = w / h;
    }
    camera.updateProjectionMatrix();
    draw();
  }

  function setUpCamera(lo, hi) {
    const centre = new THREE.Vector3((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2);
    diagonal = Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) || 1;
    if (planar) {
      camera = new THREE.OrthographicCamera(-1, 1, 1, -1, -10 * diagonal, 10 * diagonal);
      camera.userData.half = 0.65 * diagonal;
      camera.position.set(centre.x, centre.y, diagonal);
    } else {
      camera = new THREE.PerspectiveCamera(35, 1, diagonal / 1000, diagonal * 100);
      camera.position.set(centre.x + 1.2 * diagonal, centre.y + 0.8 * diagonal, centre.z + 1.6 * diagonal);
    }
    camera.lookAt(centre);
    controls = new THREE.OrbitControls(camera, canvas);
    controls.target.copy(centre);
    controls.update();  // the constructor aimed at the origin
    controls.enableRotate = !planar;
    controls.screenSpacePanning = true;
    controls.addEventListener('change', draw);
    scene.add(camera);
    const light = new THREE.DirectionalLight(0xffffff, 0.55);
    light.position.set(0.3, 0.6, 1);
    camera.add(light);
    scene.add(new THREE.AmbientLight(0xffffff, 0.6));
    resize();
  }

  function buildGeometry() {
    const nf = triangles.length / 3;
    geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(nf * 9), 3));
    geometry.setAttribute('color', new THREE.BufferAttribute(new Float32Array(nf * 9), 3));
    const material = planar
      ? new THREE.MeshBasicMaterial({ vertexColors: THREE.VertexColors, side: THREE.DoubleSide })
      : new THREE.MeshLambertMaterial({ vertexColors: THREE.VertexColors, side: THREE.DoubleSide });
    mesh = new THREE.Mesh(geometry, material);
    scene.add(mesh);
    if (planar && nf <= 200000) {
      // The mesh's edges, each once (a pair of vertex indices), drawn as lines over the faces.
      const seen = new Set(), pairs = [], n = shown.length / 2;
      for (let f = 0; f < nf; ++f)
        for (let k = 0; k < 3; ++k) {
          const a = triangles[3 * f + k], b = triangles[3 * f + (k + 1) % 3];
          const key = Math.min(a, b) * n + Math.max(a, b);
          if (!seen.has(key)) { seen.add(key); pairs.push(a, b); }
        }
      edgePairs = Uint32Array.from(pairs);
      const lines = new THREE.BufferGeometry();
      lines.setAttribute('position', new THREE.BufferAttribute(new Float32Array(edgePairs.length * 3), 3));
      edges = new THREE.LineSegments(lines, new THREE.LineBasicMaterial({ color: 0x000000, transparent: true, opacity: 0.15 }));
      edges.frustumCulled = false;
      scene.add(edges);
    }
  }

  // Writes `shown` into the displayed triangles (a 2D mesh in z = 0).
  function updatePositions() {
    const p = geometry.attributes.position.array, d = planar ? 2 : 3;
    for (let f = 0, k = 0; f < triangles.length; ++f) {
      const v = triangles[f] * d;
      p[k++] = shown[v]; p[k++] = shown[v + 1]; p[k++] = d === 3 ? shown[v + 2] : 0;
    }
    geometry.attributes.position.needsUpdate = true;
    if (!planar) geometry.computeVertexNormals();
    geometry.computeBoundingSphere();
    if (edges) {
      const q = edges.geometry.attributes.position.array;
      for (let i = 0; i < edgePairs.length; ++i) {
        const v = edgePairs[i] * 2;
        q[3 * i] = shown[v]; q[3 * i + 1] = shown[v + 1]; q[3 * i + 2] = 0;
      }
      edges.geometry.attributes.position.needsUpdate = true;
    }
  }

  // A perceptual ramp (viridis, 5 stops); flipped elements red.
  const ramp = [[0.267, 0.005, 0.329], [0.229, 0.322, 0.546], [0.128, 0.567, 0.551], [0.369, 0.789, 0.383], [0.993, 0.906, 0.144]];
  function rampColour(t) {
    t = Math.min(1, Math.max(0, t)) * (ramp.length - 1);
    const i = Math.min(ramp.length - 2, Math.floor(t)), s = t - i;
    return [0, 1, 2].map((c) => ramp[i][c] * (1 - s) + ramp[i + 1][c] * s);
  }
  let scale = [0, 1];
  function updateColours() {
    const c = geometry.attributes.color.array;
    if (!lastField) { c.fill(0.8); geometry.attributes.color.needsUpdate = true; return; }
    const sorted = Float32Array.from(lastField).filter(Number.isFinite).sort();
    const lo = sorted.length ? sorted[Math.floor(0.02 * (sorted.length - 1))] : 0;
    const hi = sorted.length ? sorted[Math.floor(0.98 * (sorted.length - 1))] : 1;
    scale = [lo, hi > lo ? hi : lo + 1e-12 + Math.abs(lo) * 1e-9];
    for (let f = 0, k = 0; f < triangleElement.length; ++f) {
      const e = triangleElement[f];
      const rgb = lastFlipped.has(e) ? [0.85, 0.05, 0.05] : rampColour((lastField[e] - scale[0]) / (scale[1] - scale[0]));
      for (let j = 0; j < 3; ++j) { c[k++] = rgb[0]; c[k++] = rgb[1]; c[k++] = rgb[2]; }
    }
    geometry.attributes.color.needsUpdate = true;
    drawColourBar();
  }

  function drawColourBar() {
    const bar = $('colorbar'), g = bar.getContext('2d');
    g.clearRect(0, 0, bar.width, bar.height);
    for (let x = 0; x < bar.width; ++x) {
      const rgb = rampColour(x / (bar.width - 1));
      g.fillStyle = `rgb(${rgb.map((v) => Math.round(255 * v)).join(',')})`;
      g.fillRect(x, 0, 1, 16);
    }
    g.fillStyle = '#222';
    g.font = '11px system-ui, sans-serif';
    g.textAlign = 'left'; g.fillText(scale[0].toPrecision(3), 0, 30);
    g.textAlign = 'right'; g.fillText('\u2265 ' + scale[1].toPrecision(3), bar.width, 30);
    g.textAlign = 'center'; g.fillText($('field').selectedOptions[0].textContent + ' (2-98 %), flips red', bar.width / 2, 42);
  }

  // Handle vertices as points coloured by group: fixed blue, moved orange, the dragged one darker.
  function updateHandles() {
    if (points) { scene.remove(points); points.geometry.dispose(); }
    if (!state || !state.groups.length) { points = null; return; }
    const list = [], colours = [];
    state.groups.forEach((g, i) => {
      const rgb = g.moved ? (i === dragging?.group ? [0.7, 0.3, 0] : [1, 0.55, 0.1]) : [0.15, 0.35, 0.9];
      for (const v of g.vertices) { list.push(v); colours.push(...rgb); }
    });
    const p = new Float32Array(list.length * 3), d = planar ? 2 : 3;
    list.forEach((v, i) => { p[3 * i] = shown[v * d]; p[3 * i + 1] = shown[v * d + 1]; p[3 * i + 2] = d === 3 ? shown[v * d + 2] : 0.001 * diagonal; });
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(p, 3));
    g.setAttribute('color', new THREE.BufferAttribute(new Float32Array(colours), 3));
    points = new THREE.Points(g, new THREE.PointsMaterial({ size: 6, sizeAttenuation: false, vertexColors: THREE.VertexColors, depthTest: planar }));
    scene.add(points);
  }

  let drawPending = false, afterDraw = [];
  function draw(then) {
    if (then) afterDraw.push(then);
    if (drawPending) return;
    drawPending = true;
    requestAnimationFrame(() => {
      drawPending = false;
      renderer.render(scene, camera);
      const done = afterDraw;
      afterDraw = [];
      for (const f of done) f();
    });
  }

  // ---- the panel ----
  function fillSelect(select, names, value) {
    select.innerHTML = '';
    for (const n of names) { const o = document.createElement('option'); o.value = o.textContent = n; select.appendChild(o); }
    select.value = value;
  }

  function showState(s) {
    state = s;
    $('mesh-info').textContent = `${s.kind}: ${s.vertices} vertices, ${s.elements} elements`;
    fillSelect($('energy'), s.energies, s.energy);
    fillSelect($('solver'), s.solvers.concat(s.solvers.includes(s.solver) ? [] : [s.solver]), s.solver);
    $('beta').value = $('beta-value').value = s.beta;
    $('steps').value = s.steps_per_frame;
    $('undo').disabled = !s.can_undo; $('redo').disabled = !s.can_redo;
    const ul = $('groups');
    ul.innerHTML = '';
    s.groups.forEach((g, i) => {
      const li = document.createElement('li');
      li.innerHTML = `<span class="swatch" style="background:${g.moved ? '#ff8c1a' : '#2659e6'}"></span>` +
        `<span class="name" title="${escapeHtml(g.source)}">${i}: ${g.vertices.length} v, ${escapeHtml(g.source)}</span>`;
      const toggle = document.createElement('button');
      toggle.textContent = g.moved ? 'fix' : 'move';
      toggle.onclick = () => act('/api/group', { group: i, op: g.moved ? 'fixed' : 'moved' });
      const remove = document.createElement('button');
      remove.textContent = '\u00d7';
      remove.title = 'remove';
      remove.onclick = () => act('/api/group', { group: i, op: 'remove' });
      li.append(toggle, remove);
      ul.appendChild(li);
    });
    updateHandles();
    draw();
  }

  function escapeHtml(text) {
    return String(text).replace(/[&<>"']/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&#39;' }[c]));
  }

  // An edit of the state (handles, settings, undo): its new state, then a frame.
  async function act(path, body) {
    try {
      showError(null);
      showState(await request(path, body));
      motions.clear();
      requestFrame();
    } catch (e) { showError(e); }
  }

  function showStats(h, trip) {
    const fmt = (x) => (Math.abs(x) < 1e-3 || Math.abs(x) >= 1e5) ? x.toExponential(4) : x.toPrecision(6);
    $('ep').textContent = fmt(h.E_P); $('er').textContent = fmt(h.E_R);
    $('flips').textContent = h.flipped; $('iterations').textContent = h.iterations;
    $('solve-ms').textContent = (1000 * h.seconds).toFixed(1) + ' ms';
    $('trip-ms').textContent = trip.toFixed(1) + ' ms';
    $('settled').textContent = h.settled ? 'settled (as sqe deform)' : 'preview';
    $('undo').disabled = !h.can_undo; $('redo').disabled = !h.can_redo;
  }

  function takeFrame(reply, started, moved) {
    if (ended) return;
    const h = reply.header;
    const n = h.vertices * h.dimension;
    shown = new Float64Array(reply.buffer.slice(reply.offset, reply.offset + 8 * n));
    let at = reply.offset + 8 * n;
    lastField = new Float32Array(reply.buffer.slice(at, at + 4 * h.field_size));
    at += 4 * h.field_size;
    lastFlipped = new Set(new Uint32Array(reply.buffer.slice(at, at + 4 * h.flipped)));
    updatePositions(); updateColours(); updateHandles();
    // The latency of a drag: from the pointer event of the motion this frame answers to the
    // mesh drawn with it.
    draw(() => { if (moved) latencies.push(performance.now() - moved); });
    frameCount += 1;
    lastSettled = h.settled;
    showStats(h, performance.now() - started);
  }

  // ---- frames: one in flight, the latest motion wins, a settle when the mouse rests ----
  const motions = new Map();  // group -> {rotation, translation} not yet sent
  let movedAt = 0;            // the time of the oldest pointer event those motions hold
  const latencies = [];
  let inFlight = false, wanted = false, commitWanted = false, settleTimer = 0, lastSettled = false, frameCount = 0;
  let settling = false;

  function requestFrame(commit) {
    wanted = true;
    if (commit) commitWanted = true;
    clearTimeout(settleTimer);
    if (!inFlight) sendFrame();
  }

  async function sendFrame() {
    inFlight = true;
    while (wanted) {
      wanted = false;
      const body = { field: $('field').value, motions: [...motions.entries()].map(([group, m]) => ({ group, ...m })) };
      if (commitWanted) { body.commit = true; commitWanted = false; }
      motions.clear();
      const started = performance.now(), moved = movedAt;
      movedAt = 0;
      try {
        const reply = await request('/api/frame', body, true);
        if (reply.header) { showError(null); takeFrame(reply, started, moved); }
      } catch (e) { showError(e); lastSettled = true; }
    }
    inFlight = false;
    if (!dragging && !lastSettled) settleTimer = setTimeout(settle, 250);
  }

  async function settle() {
    if (ended || inFlight || dragging || lastSettled) return;
    settling = true;
    const started = performance.now();
    $('settled').textContent = 'settling…';
    try {
      const reply = await request('/api/settle', { field: $('field').value }, true);
      if (reply.header && !inFlight && !dragging && !wanted) takeFrame(reply, started);
    } catch (e) { showError(e); }
    settling = false;
  }

  // ---- picking and dragging ----
  function screenOf(v) {
    const d = planar ? 2 : 3;
    const p = new THREE.Vector3(shown[v * d], shown[v * d + 1], d === 3 ? shown[v * d + 2] : 0).project(camera);
    const r = canvas.getBoundingClientRect();
    return { x: r.left + (p.x + 1) / 2 * r.width, y: r.top + (1 - p.y) / 2 * r.height, z: p.z };
  }

  // Vertices whose image is inside `inside(x, y)`; on surfaces only those in front (within a
  // band behind the surface point under the cursor, when there is one).
  function verticesWhere(inside, cursor) {
    const d = planar ? 2 : 3, count = shown.length / d, r = canvas.getBoundingClientRect();
    const m = new THREE.Matrix4().multiplyMatrices(camera.projectionMatrix, camera.matrixWorldInverse);
    const e = m.elements, out = [];
    let depthLimit = Infinity;
    if (!planar && cursor) {
      const hit = raycast(cursor.x, cursor.y);
      if (hit) depthLimit = hit.distance + 0.05 * diagonal;
    }
    const eye = camera.position;
    for (let v = 0; v < count; ++v) {
      const x = shown[v * d], y = shown[v * d + 1], z = d === 3 ? shown[v * d + 2] : 0;
      const w = e[3] * x + e[7] * y + e[11] * z + e[15];
      const sx = r.left + ((e[0] * x + e[4] * y + e[8] * z + e[12]) / w + 1) / 2 * r.width;
      const sy = r.top + (1 - (e[1] * x + e[5] * y + e[9] * z + e[13]) / w) / 2 * r.height;
      if (!inside(sx, sy)) continue;
      if (depthLimit < Infinity && Math.hypot(x - eye.x, y - eye.y, z - eye.z) > depthLimit) continue;
      out.push(v);
    }
    return out;
  }

  function raycast(x, y) {
    const r = canvas.getBoundingClientRect();
    const ray = new THREE.Raycaster();
    ray.setFromCamera(new THREE.Vector2((x - r.left) / r.width * 2 - 1, -((y - r.top) / r.height) * 2 + 1), camera);
    const hits = ray.intersectObject(mesh);
    return hits.length ? hits[0] : null;
  }

  // The point under (x, y) on the plane through `centre` facing the camera.
  function onViewPlane(x, y, centre) {
    const r = canvas.getBoundingClientRect();
    const ray = new THREE.Raycaster();
    ray.setFromCamera(new THREE.Vector2((x - r.left) / r.width * 2 - 1, -((y - r.top) / r.height) * 2 + 1), camera);
    const normal = new THREE.Vector3();
    camera.getWorldDirection(normal);
    const plane = new THREE.Plane().setFromNormalAndCoplanarPoint(normal, centre);
    const point = new THREE.Vector3();
    return ray.ray.intersectPlane(plane, point) ? point : centre.clone();
  }

  function nearestMovedGroup(x, y) {
    let best = null, bestDistance = 14;
    state.groups.forEach((g, i) => {
      if (!g.moved) return;
      for (const v of g.vertices) {
        const s = screenOf(v), dist = Math.hypot(s.x - x, s.y - y);
        if (dist < bestDistance) { bestDistance = dist; best = i; }
      }
    });
    return best;
  }

  function groupCentre(g) {
    const c = g.centre, t = g.translation;
    return new THREE.Vector3(c[0] + t[0], c[1] + t[1], (c.length > 2 ? c[2] : 0) + t[2]);
  }

  let dragging = null, stroke = null, boxStart = null;
  const tool = () => document.querySelector('input[name="tool"]:checked').value;

  canvas.addEventListener('pointerdown', (ev) => {
    if (!state || ev.button !== 0) return;
    const t = tool();
    if (t === 'drag') {
      const group = nearestMovedGroup(ev.clientX, ev.clientY);
      if (group === null) return;
      const g = state.groups[group];
      const centre = groupCentre(g);
      dragging = { group, start: onViewPlane(ev.clientX, ev.clientY, centre), centre,
                   startScreen: [ev.clientX, ev.clientY], rotation: g.rotation.slice(), translation: g.translation.slice() };
      controls.enabled = false;
    } else if (t === 'brush') {
      stroke = new Set();
      controls.enabled = false;
      brushAt(ev.clientX, ev.clientY);
    } else {
      boxStart = [ev.clientX, ev.clientY];
      controls.enabled = false;
    }
    canvas.setPointerCapture(ev.pointerId);
    ev.preventDefault();
  });

  function brushAt(x, y) {
    const radius = +$('radius').value;
    for (const v of verticesWhere((sx, sy) => Math.hypot(sx - x, sy - y) <= radius, { x, y })) stroke.add(v);
  }

  canvas.addEventListener('pointermove', (ev) => {
    const b = $('brush'), r = canvas.getBoundingClientRect(), radius = +$('radius').value;
    if (tool() === 'brush') {
      b.style.display = 'block';
      b.style.left = (ev.clientX - r.left - radius) + 'px'; b.style.top = (ev.clientY - r.top - radius) + 'px';
      b.style.width = b.style.height = (2 * radius) + 'px';
    } else b.style.display = 'none';
    if (dragging) {
      const g = state.groups[dragging.group];
      if (ev.shiftKey) {
        // Rotation about the group's centroid, about the view axis, by the angle the cursor turned.
        const c = screenOfPoint(dragging.centre);
        const a0 = Math.atan2(dragging.startScreen[1] - c.y, dragging.startScreen[0] - c.x);
        const a1 = Math.atan2(ev.clientY - c.y, ev.clientX - c.x);
        const axis = new THREE.Vector3();
        camera.getWorldDirection(axis);
        const turn = new THREE.Matrix4().makeRotationAxis(axis, a1 - a0);  // screen y points down
        const start = new THREE.Matrix4().set(...dragging.rotation.slice(0, 3), 0, ...dragging.rotation.slice(3, 6), 0,
          ...dragging.rotation.slice(6, 9), 0, 0, 0, 0, 1);
        const m = turn.multiply(start).elements;  // column-major
        let rotation = [m[0], m[4], m[8], m[1], m[5], m[9], m[2], m[6], m[10]];
        if (planar) { const c0 = rotation[0], s0 = rotation[3]; const n = Math.hypot(c0, s0); rotation = [c0 / n, -s0 / n, 0, s0 / n, c0 / n, 0, 0, 0, 1]; }
        g.rotation = rotation;
        g.translation = dragging.translation.slice();
      } else {
        const p = onViewPlane(ev.clientX, ev.clientY, dragging.centre);
        const delta = p.sub(dragging.start);
        g.translation = [dragging.translation[0] + delta.x, dragging.translation[1] + delta.y, planar ? 0 : dragging.translation[2] + delta.z];
        g.rotation = dragging.rotation.slice();
      }
      motions.set(dragging.group, { rotation: g.rotation, translation: g.translation });
      if (!movedAt) movedAt = ev.timeStamp || performance.now();
      requestFrame();
    } else if (stroke) {
      brushAt(ev.clientX, ev.clientY);
    } else if (boxStart) {
      const box = $('box');
      box.style.display = 'block';
      box.style.left = (Math.min(boxStart[0], ev.clientX) - r.left) + 'px';
      box.style.top = (Math.min(boxStart[1], ev.clientY) - r.top) + 'px';
      box.style.width = Math.abs(ev.clientX - boxStart[0]) + 'px';
      box.style.height = Math.abs(ev.clientY - boxStart[1]) + 'px';
    }
  });

  function screenOfPoint(p) {
    const q = p.clone().project(camera), r = canvas.getBoundingClientRect();
    return { x: r.left + (q.x + 1) / 2 * r.width, y: r.top + (1 - q.y) / 2 * r.height };
  }

  canvas.addEventListener('pointerup', (ev) => {
    controls.enabled = true;
    if (dragging) {
      dragging = null;
      requestFrame(true);
    } else if (stroke) {
      const vertices = [...stroke];
      stroke = null;
      if (vertices.length) act('/api/select', { vertices, moved: $('new-mode').value === 'moved', source: 'brush' });
    } else if (boxStart) {
      const [x0, y0] = boxStart, x1 = ev.clientX, y1 = ev.clientY;
      boxStart = null;
      $('box').style.display = 'none';
      const lx = Math.min(x0, x1), hx = Math.max(x0, x1), ly = Math.min(y0, y1), hy = Math.max(y0, y1);
      const vertices = verticesWhere((x, y) => x >= lx && x <= hx && y >= ly && y <= hy, null);
      if (vertices.length) act('/api/select', { vertices, moved: $('new-mode').value === 'moved', source: 'box' });
      else showError('the box selected no vertex');
    }
  });

  // ---- the panel's controls ----
  $('add-region').onclick = () => act('/api/select', { region: $('region').value });
  $('region').addEventListener('keydown', (e) => { if (e.key === 'Enter') $('add-region').click(); });
  $('energy').onchange = () => act('/api/settings', { energy: $('energy').value });
  $('solver').onchange = () => act('/api/settings', { solver: $('solver').value });
  $('steps').onchange = () => act('/api/settings', { steps_per_frame: +$('steps').value });
  $('field').onchange = () => requestFrame();
  let betaTimer = 0;
  $('beta').oninput = () => {
    $('beta-value').value = $('beta').value;
    clearTimeout(betaTimer);
    betaTimer = setTimeout(() => act('/api/settings', { beta: +$('beta').value }), 120);
  };
  $('beta-value').onchange = () => { $('beta').value = $('beta-value').value; act('/api/settings', { beta: +$('beta-value').value }); };
  $('beta-auto').onclick = () => act('/api/settings', { beta: 'auto' });
  $('undo').onclick = () => act('/api/undo', {});
  $('redo').onclick = () => act('/api/redo', {});
  document.addEventListener('keydown', (e) => {
    if (e.target.tagName === 'INPUT' && e.target.type === 'text') return;
    if ((e.ctrlKey || e.metaKey) && e.key.toLowerCase() === 'z') { e.preventDefault(); act(e.shiftKey ? '/api/redo' : '/api/undo', {}); }
    if ((e.ctrlKey || e.metaKey) && e.key.toLowerCase() === 'y') { e.preventDefault(); act('/api/redo', {}); }
  });
  $('save').onclick = async () => {
    try {
      showError(null);
      renderer.render(scene, camera);
      const reply = await request('/api/save', { png: canvas.toDataURL('image/png') });
      $('saved').textContent = 'saved: ' + reply.written.join(', ');
      lastSaved = reply.written;
    } catch (e) { showError(e); }
  };
  $('quit').onclick = async () => {
    ended = true;
    clearTimeout(settleTimer);
    try { await request('/api/quit', {}); } catch (e) { /* the server is gone */ }
    document.body.innerHTML = '<p style="padding:2em">sqe edit has ended.</p>';
  };
  let lastSaved = null;

  // What a test (or a user's console) can ask of the page.
  window.sqeEditor = {
    positions: () => (shown ? Array.from(shown) : null),
    state: () => state,
    screenOf,
    busy: () => inFlight || wanted,
    latencies: () => latencies.slice(),
    idle: () => !inFlight && !wanted && !settling && !dragging && !stroke && lastSettled,
    frames: () => frameCount,
    saved: () => lastSaved,
    error: () => $('error').textContent,
  };

  // ---- start ----
  async function start() {
    try {
      const s = await request('/api/open', {});
      page = s.page;
      const reply = await request('/api/mesh', undefined, true);
      const n = reply.header.vertices, nf = reply.header.triangles;
      rest = new Float64Array(reply.buffer.slice(reply.offset, reply.offset + 24 * n));
      let at = reply.offset + 24 * n;
      triangles = new Uint32Array(reply.buffer.slice(at, at + 12 * nf));
      at += 12 * nf;
      triangleElement = new Uint32Array(reply.buffer.slice(at, at + 4 * nf));
      planar = s.dimension === 2;
      shown = planar ? Float64Array.from({ length: 2 * n }, (_, i) => rest[3 * (i >> 1) + (i & 1)]) : rest.slice();
      const lo = [0, 1, 2].map((c) => (c < s.dimension ? s.bounding_box[c][0] : 0));
      const hi = [0, 1, 2].map((c) => (c < s.dimension ? s.bounding_box[c][1] : 0));
      setUpCamera(lo, hi);
      buildGeometry();
      updatePositions(); updateColours();
      showState(s);
      if (s.groups.length) requestFrame(); else lastSettled = true;
    } catch (e) { showError(e); }
  }
  window.addEventListener('resize', resize);
  start();
})();
