// The grasp report's viewer (docs/report.md): the object, its table, the grasps of both lists
// with their fingertips (or posed hand), normals and forces, and the weakest mode of each
// stiffness model animated as a small oscillation of the object about the reference point.
// Everything it shows is read from the embedded data (#grasp-report-data): the plan JSON of
// grasp-plan, the mesh and the hand's link meshes as base64 arrays, and per grasp the link
// poses. Lengths are metres in the object frame O; the scale bar is in millimetres.
//
// Location hash (for links and the browser test): #grasp=LIST:RANK selects a grasp
// (LIST "grasps" or "frictional_grasps"), &mode=frictionless|frictional animates that
// model's weakest mode, &phase=P (0..1) freezes the animation there, &selftest runs the
// page's self-check and writes its result to #selftest.
(function () {
  'use strict';
  const report = {errors: []};
  window.__report = report;
  window.addEventListener('error', (e) => report.errors.push(String(e.message || e)));
  // three.js reports shader and WebGL failures on the console: count them as errors too.
  const consoleError = console.error.bind(console);
  console.error = (...args) => { report.errors.push(args.map(String).join(' ')); consoleError(...args); };

  function decode(b64, Type) {
    const bytes = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
    if (bytes.length % Type.BYTES_PER_ELEMENT !== 0) throw new Error('embedded array has a partial element');
    return new Type(bytes.buffer);
  }
  function fmt(x, digits) {
    if (x === null || x === undefined) return '—';
    if (typeof x !== 'number') return String(x);
    return Math.abs(x) >= 1e4 || (Math.abs(x) < 1e-3 && x !== 0) ? x.toExponential(2) : x.toFixed(digits === undefined ? 2 : digits);
  }
  function el(tag, attrs, children) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (k === 'text') e.textContent = v; else e.setAttribute(k, v);
    }
    for (const c of children || []) e.appendChild(typeof c === 'string' ? document.createTextNode(c) : c);
    return e;
  }

  const data = JSON.parse(document.getElementById('grasp-report-data').textContent);
  const plan = data.plan;
  const positions = decode(data.mesh.positions, Float32Array);
  const indices = decode(data.mesh.indices, Uint32Array);
  if (positions.length % 3 || indices.length % 3) throw new Error('mesh arrays are not triples');
  for (let i = 0; i < indices.length; ++i)
    if (indices[i] >= positions.length / 3) throw new Error('mesh index ' + indices[i] + ' out of range');
  report.triangles = indices.length / 3;

  // ---- scene ------------------------------------------------------------------------
  const view = document.getElementById('view');
  const renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(0xf4f5f7);
  view.appendChild(renderer.domElement);
  report.webgl = !!renderer.getContext();
  const scene = new THREE.Scene();
  scene.add(new THREE.HemisphereLight(0xffffff, 0x8090a0, 0.75));
  const sun = new THREE.DirectionalLight(0xffffff, 0.55);
  scene.add(sun);

  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  geometry.setIndex(new THREE.BufferAttribute(indices, 1));
  geometry.computeVertexNormals();
  geometry.computeBoundingBox();
  const box = geometry.boundingBox;
  const size = box.getSize(new THREE.Vector3());
  const diag = size.length();
  const center = box.getCenter(new THREE.Vector3());
  const pRef = new THREE.Vector3().fromArray(plan.reference_point);

  // The object and what moves with it in a mode animation, about the reference point.
  const objectPivot = new THREE.Group();
  objectPivot.position.copy(pRef);
  scene.add(objectPivot);
  const objectBody = new THREE.Group();
  objectBody.position.copy(pRef).negate();
  objectPivot.add(objectBody);
  objectBody.add(new THREE.Mesh(geometry, new THREE.MeshPhongMaterial({color: 0xc9ccd2, specular: 0x222222, shininess: 20, side: THREE.DoubleSide})));
  // While a mode is shown, the object at rest stays as a ghost, so that a still picture shows
  // the motion too.
  const ghost = new THREE.Mesh(geometry, new THREE.MeshBasicMaterial({color: 0x2d5fa8, transparent: true, opacity: 0.18, depthWrite: false}));
  ghost.visible = false;
  ghost.name = 'rest-pose';
  scene.add(ghost);
  const refMarker = new THREE.Mesh(new THREE.SphereBufferGeometry(diag * 0.008, 12, 8), new THREE.MeshBasicMaterial({color: 0x7a3fc0}));
  refMarker.position.copy(pRef);
  objectBody.add(refMarker);

  const up = new THREE.Vector3(0, 0, 1);
  const table = plan.hand && plan.hand.table;
  if (table) {
    up.fromArray(table.normal).normalize();
    const plane = new THREE.Mesh(new THREE.PlaneBufferGeometry(diag * 2.5, diag * 2.5),
      new THREE.MeshPhongMaterial({color: 0xa88a62, transparent: true, opacity: 0.45, side: THREE.DoubleSide}));
    plane.quaternion.setFromUnitVectors(new THREE.Vector3(0, 0, 1), up);
    // the point of the plane n·x = offset nearest the object's centre
    plane.position.copy(center).addScaledVector(up, table.offset - up.dot(center));
    plane.name = 'table';
    scene.add(plane);
  }

  // Scale bar: a round length in mm along the object's box, below it, with end ticks.
  const barMm = (() => {
    const target = diag * 1000 / 3;
    const p = Math.pow(10, Math.floor(Math.log10(target)));
    return [1, 2, 5, 10].map((m) => m * p).filter((v) => v <= target).pop() || p;
  })();
  const barLen = barMm / 1000;
  const side = new THREE.Vector3(1, 0, 0);
  if (Math.abs(side.dot(up)) > 0.9) side.set(0, 1, 0);
  side.addScaledVector(up, -side.dot(up)).normalize();
  // in front of the object (towards the camera), at its foot
  const front = side.clone().cross(up).negate();
  const barStart = center.clone().addScaledVector(up, -0.5 * Math.abs(size.dot(up)) - 0.02 * diag)
    .addScaledVector(side, -0.5 * barLen).addScaledVector(front, 0.6 * Math.abs(size.dot(front)) + 0.05 * diag);
  const tick = up.clone().multiplyScalar(0.03 * diag);
  const barPoints = [barStart, barStart.clone().addScaledVector(side, barLen)];
  const barGeometry = new THREE.BufferGeometry().setFromPoints([
    barPoints[0], barPoints[1], barPoints[0].clone().sub(tick), barPoints[0].clone().add(tick),
    barPoints[1].clone().sub(tick), barPoints[1].clone().add(tick)]);
  scene.add(new THREE.LineSegments(barGeometry, new THREE.LineBasicMaterial({color: 0x111111})));
  const label = document.createElement('canvas');
  label.width = 256; label.height = 64;
  const ctx = label.getContext('2d');
  ctx.font = '40px sans-serif'; ctx.fillStyle = '#111'; ctx.textAlign = 'center'; ctx.textBaseline = 'middle';
  ctx.fillText(barMm + ' mm', 128, 32);
  const sprite = new THREE.Sprite(new THREE.SpriteMaterial({map: new THREE.CanvasTexture(label), depthTest: false}));
  sprite.scale.set(barLen * 0.9, barLen * 0.225, 1);
  sprite.position.copy(barStart).addScaledVector(side, 0.5 * barLen).addScaledVector(up, -0.08 * diag);
  scene.add(sprite);
  document.getElementById('scale-note').textContent = 'scale bar: ' + barMm + ' mm';

  const camera = new THREE.PerspectiveCamera(40, 1, diag * 0.01, diag * 20);
  camera.up.copy(up);
  camera.position.copy(center).addScaledVector(front, 1.6 * diag).addScaledVector(up, 0.6 * diag).addScaledVector(side, 0.5 * diag);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.target.copy(center);
  controls.update();

  // ---- the hand's link meshes, built once ---------------------------------------------
  const handBodies = (data.hand && data.hand.bodies || []).map((b) => {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(decode(b.positions, Float32Array), 3));
    g.setIndex(new THREE.BufferAttribute(decode(b.indices, Uint32Array), 1));
    g.computeVertexNormals();
    return {link: b.link, geometry: g};
  });
  const handMaterial = new THREE.MeshPhongMaterial({color: 0x3d6fb0, transparent: true, opacity: 0.55, side: THREE.DoubleSide});

  // ---- a grasp ------------------------------------------------------------------------
  // See-through fingers, so that the normals and forces at the contacts show.
  const tipMaterial = new THREE.MeshPhongMaterial({color: 0xe07a1f, transparent: true, opacity: 0.6});
  const linkMaterial = new THREE.MeshPhongMaterial({color: 0x7b8794, transparent: true, opacity: 0.35});
  function onTop(arrow) {  // arrows drawn over everything
    for (const part of [arrow.line, arrow.cone]) { part.material.depthTest = false; part.renderOrder = 10; }
    return arrow;
  }
  let graspGroup = null;
  let selected = null;

  function graspOf(list, rank) { return (plan[list] || [])[rank - 1]; }

  function showGrasp(list, rank) {
    if (graspGroup) scene.remove(graspGroup);
    const g = graspOf(list, rank);
    selected = g ? {list: list, rank: rank} : null;
    graspGroup = new THREE.Group();
    graspGroup.name = 'grasp';
    if (!g) { scene.add(graspGroup); return; }
    const hand = plan.hand;
    const grip = g.grip_force || hand.grip_force || 1;
    const poses = data.hand && data.hand.poses && data.hand.poses[list] && data.hand.poses[list][rank - 1];
    if (poses) {
      handBodies.forEach((b, i) => {
        const m = new THREE.Mesh(b.geometry, handMaterial);
        m.matrixAutoUpdate = false;
        m.matrix.fromArray(poses.slice(16 * i, 16 * i + 16));
        m.name = 'link:' + b.link;
        graspGroup.add(m);
      });
    }
    g.contacts.forEach((c, i) => {
      const tip = new THREE.Vector3().fromArray(g.fingertip_centers[i]);
      if (!poses) {
        const sphere = new THREE.Mesh(new THREE.SphereBufferGeometry(hand.tip_radius, 24, 16), tipMaterial);
        sphere.position.copy(tip);
        sphere.name = 'fingertip';
        graspGroup.add(sphere);
        // the finger link: a cylinder from the tip centre against the approach
        const out = new THREE.Vector3().fromArray(g.approach_directions[i]).negate();
        const len = hand.link_length || 0;
        if (len > 0) {
          const cyl = new THREE.Mesh(new THREE.CylinderBufferGeometry(hand.link_radius, hand.link_radius, len, 16), linkMaterial);
          cyl.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), out);
          cyl.position.copy(tip).addScaledVector(out, len / 2);
          cyl.name = 'finger-link';
          graspGroup.add(cyl);
        }
      } else {
        const dot = new THREE.Mesh(new THREE.SphereBufferGeometry(diag * 0.006, 12, 8), tipMaterial);
        dot.position.copy(tip);
        dot.name = 'fingertip';
        graspGroup.add(dot);
      }
      const p = new THREE.Vector3().fromArray(c.position);
      const n = new THREE.Vector3().fromArray(c.normal);
      const normal = onTop(new THREE.ArrowHelper(n, p, 0.15 * diag, 0x1f9d55, 0.03 * diag, 0.015 * diag));
      normal.name = 'normal';
      graspGroup.add(normal);
      // The force the finger exerts on the object, ending at the contact; its length is
      // 0.25 diag per grip force.
      const f = new THREE.Vector3().fromArray(c.force);
      const flen = 0.25 * diag * f.length() / grip;
      if (flen > 0) {
        const dir = f.clone().normalize();
        const force = onTop(new THREE.ArrowHelper(dir, p.clone().addScaledVector(dir, -flen), flen, 0xc0392b, Math.min(0.04 * diag, 0.5 * flen), Math.min(0.02 * diag, 0.25 * flen)));
        force.name = 'force';
        graspGroup.add(force);
      }
    });
    scene.add(graspGroup);
    for (const row of document.querySelectorAll('#grasps tbody tr'))
      row.classList.toggle('selected', row.dataset.list === list && Number(row.dataset.rank) === rank);
    showDetails(g, list);
  }

  // A posture's joints in the hand's order (plan.hand.joint_order: each finger root to tip);
  // JSON keeps an object's keys sorted as strings (joint_1.0, joint_10.0, ...). Older plans
  // without the order: names compared with their numbers as numbers (joint_2.0 before joint_10.0).
  function jointOrder(joints) {
    const order = plan.hand.joint_order;
    if (order) return order.filter((k) => k in joints);
    return Object.keys(joints).sort((a, b) => a.localeCompare(b, undefined, {numeric: true}));
  }

  // A request value as text: a nested object (robustness) as its own "key value" pairs.
  function requestValue(v) {
    if (v === null) return '—';
    if (Array.isArray(v)) return v.map(requestValue).join(' ');
    if (typeof v === 'object') return '(' + Object.entries(v).map(([k, x]) => k + ' ' + requestValue(x)).join(', ') + ')';
    return String(v);
  }

  function showDetails(g, list) {
    const d = document.getElementById('details');
    d.innerHTML = '';
    const model = list === 'grasps' ? g.frictionless : g.frictional;
    const range = model && model.force_range;
    d.appendChild(el('h3', {text: (list === 'grasps' ? 'frictionless' : 'frictional') + ' grasp ' + g.rank + ' (' + g.family + ')'}));
    const lines = [
      'verdict: ' + (g.spin_mode && g.verdict_excluding_spin ? g.verdict_excluding_spin + ' (apart from the spin about the fingers\' line)' : g.verdict),
      'λ_min H^s: ' + fmt(g.frictionless.ranking_value) + ' N/m · λ_min H^r: ' + fmt(g.frictional.ranking_value) + ' N/m',
      'Ferrari–Canny ε' + (plan.hand.friction !== null && plan.hand.friction !== undefined ? ' (μ ' + fmt(plan.hand.friction) + ')' : ' (needs μ)') + ': ' + fmt(g.ferrari_canny_epsilon, 3),
      'normal forces (N): ' + g.normal_forces.map((x) => fmt(x)).join(', ') + ' (grip force ' + fmt(g.grip_force) + ' N)',
      'stable grip-force range (N): ' + (range && range.stable_ranges ? range.stable_ranges.map((r) => '[' + fmt(r.lower) + ', ' + (r.upper === null ? '∞' : fmt(r.upper)) + ']').join(' ') || 'none' : '—') +
        (range && range.optimal_grip_force !== undefined && range.optimal_grip_force !== null ? ', optimum ' + fmt(range.optimal_grip_force) + ' N' : ''),
    ];
    if (g.joint_positions) lines.push('joints: ' + jointOrder(g.joint_positions).map((k) => k + ' ' + fmt(g.joint_positions[k], 3)).join(', '));
    for (const w of g.warnings || []) lines.push('warning: ' + w);
    for (const line of lines) d.appendChild(el('div', {text: line}));
  }

  // ---- the weakest mode -----------------------------------------------------------------
  let mode = null;       // 'frictionless' or 'frictional'
  let frozenPhase = null;
  const L = plan.characteristic_length;
  function modeVector() {
    if (!selected || !mode) return null;
    const g = graspOf(selected.list, selected.rank);
    const m = g && g[mode] && g[mode].weakest_mode;
    return m && m.length === 6 ? m : null;
  }
  function applyMode(phase) {
    const m = modeVector();
    objectPivot.position.copy(pRef);
    objectPivot.quaternion.set(0, 0, 0, 1);
    ghost.visible = !!m;
    if (!m) return;
    // The mode is ε = [δp (m); δθ (rad)] per metre of motion, normalised as ‖[δp; L δθ]‖ = 1
    // (stability::ModalAnalysis::weakest_mode); shown as a sin(2π phase) ε with a up to 6 % of
    // the object's size: a point at distance L from the reference point moves by about a.
    const a = 0.06 * diag * Math.sin(2 * Math.PI * phase);
    objectPivot.position.add(new THREE.Vector3(m[0], m[1], m[2]).multiplyScalar(a));
    const rot = new THREE.Vector3(m[3], m[4], m[5]).multiplyScalar(a);
    const angle = rot.length();
    if (angle > 0) objectPivot.quaternion.setFromAxisAngle(rot.normalize(), angle);
  }
  function setMode(m) {
    mode = m;
    for (const b of document.querySelectorAll('#modes button')) b.classList.toggle('on', (b.dataset.mode || null) === (m || null) || (!m && !b.dataset.mode));
    document.getElementById('mode-note').textContent = m ? (modeVector() ? 'the object oscillates along the weakest mode of ' + (m === 'frictionless' ? 'H^s' : 'H^r') + ' (amplitude exaggerated)' : 'this grasp has no weakest mode of that model') : '';
  }

  // ---- tables ---------------------------------------------------------------------------
  const recommended = new Set((plan.recommended || []).map((r) => r.list + ':' + r.rank));
  const tbody = document.querySelector('#grasps tbody');
  let rows = 0;
  for (const list of ['grasps', 'frictional_grasps']) {
    for (const g of plan[list] || []) {
      const range = (list === 'grasps' ? g.frictionless : g.frictional).force_range;
      const r = el('tr', {'data-list': list, 'data-rank': String(g.rank)}, [
        el('td', {text: (recommended.has(list + ':' + g.rank) ? '★ ' : '') + (list === 'grasps' ? 'frictionless' : 'frictional')}),
        el('td', {text: String(g.rank)}), el('td', {text: g.family}),
        el('td', {text: fmt(g.frictionless.ranking_value)}), el('td', {text: fmt(g.frictional.ranking_value)}),
        el('td', {text: g.spin_mode && g.verdict_excluding_spin ? g.verdict_excluding_spin + ' *' : g.verdict}),
        el('td', {text: fmt(g.ferrari_canny_epsilon, 3)}),
        el('td', {text: range && range.stable_ranges ? range.stable_ranges.map((x) => fmt(x.lower) + '–' + (x.upper === null ? '∞' : fmt(x.upper))).join(', ') : '—'}),
        el('td', {text: range ? fmt(range.optimal_grip_force) : '—'}),
        el('td', {text: String((g.warnings || []).length), title: (g.warnings || []).join('\n')}),
      ]);
      r.addEventListener('click', () => { showGrasp(list, g.rank); setMode(mode); });
      tbody.appendChild(r);
      ++rows;
    }
  }
  report.rows = rows;

  // the run's summary
  const s = plan.stats || {};
  const summary = document.getElementById('summary');
  const rejected = Object.entries(Object.assign({}, s.candidates_rejected || {})).sort((a, b) => b[1] - a[1]);
  const frejected = Object.entries(Object.assign({}, s.frictional_candidates_rejected || {})).sort((a, b) => b[1] - a[1]);
  const items = [
    ['status', plan.status + (plan.message ? ': ' + plan.message : '')],
    ['mesh', plan.mesh.file + ' · ' + plan.mesh.triangles + ' triangles · ' + fmt(plan.mesh.surface_area * 1e4, 1) + ' cm² · ' +
      (plan.mesh.volume ? fmt(plan.mesh.volume * 1e6, 1) + ' cm³' : 'no volume') + (plan.mesh.watertight ? ' · watertight' : ' · open')],
    ['hand', (plan.hand.urdf ? 'URDF ' + plan.hand.hand_file + ' · ' : '') + plan.hand.fingers + ' fingers · tip radius ' + fmt(plan.hand.tip_radius * 1000, 1) + ' mm · grip ' + fmt(plan.hand.grip_force) + ' N · μ ' + fmt(plan.hand.friction) + (table ? ' · table' : '')],
    ['request', Object.entries(plan.request).map(([k, v]) => k + ' ' + requestValue(v)).join(' · ')],
    ['reference point, L', plan.reference_point.map((x) => fmt(x * 1000, 1)).join(', ') + ' mm · L ' + fmt(L * 1000, 1) + ' mm'],
    ['candidates', 'ranked ' + s.candidates_ranked + ', stable ' + s.candidates_stable + (s.frictional_ran ? '; with friction ranked ' + s.frictional_candidates_ranked + ', stable ' + s.frictional_candidates_stable : '')],
    ['rejected', rejected.map(([k, v]) => k + ' ' + v).join(' · ') || 'none'],
    ['rejected (friction)', frejected.map(([k, v]) => k + ' ' + v).join(' · ') || 'none'],
    ['stage seconds', Object.entries(s.seconds || {}).map(([k, v]) => k + ' ' + fmt(v, 3)).join(' · ')],
    ['warnings', (plan.warnings || []).join(' · ') || 'none'],
  ];
  for (const [k, v] of items) summary.appendChild(el('tr', {}, [el('th', {text: k}), el('td', {text: v})]));

  for (const b of document.querySelectorAll('#modes button')) b.addEventListener('click', () => setMode(b.dataset.mode || null));

  // ---- state from the hash, render loop ----------------------------------------------
  const params = new URLSearchParams(location.hash.slice(1));
  const first = (plan.recommended || [])[0] || (plan.grasps.length ? {list: 'grasps', rank: 1} : plan.frictional_grasps.length ? {list: 'frictional_grasps', rank: 1} : null);
  const pick = params.get('grasp') ? {list: params.get('grasp').split(':')[0], rank: Number(params.get('grasp').split(':')[1])} : first;
  if (pick) showGrasp(pick.list, pick.rank);
  setMode(params.get('mode'));
  if (params.get('phase') !== null) frozenPhase = Number(params.get('phase'));

  function resize() {
    const w = view.clientWidth || 800, h = view.clientHeight || 600;
    renderer.setSize(w, h, false);
    renderer.domElement.style.width = '100%';
    renderer.domElement.style.height = '100%';
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
  }
  window.addEventListener('resize', resize);
  resize();
  const start = performance.now();
  function frame() {
    sun.position.copy(camera.position);
    applyMode(frozenPhase !== null ? frozenPhase : (performance.now() - start) / 2000);
    renderer.render(scene, camera);
  }
  renderer.setAnimationLoop(frame);

  // ---- self-check (#selftest): what the browser test reads ----------------------------
  // The rendered image's pixels (RGBA), drawn now.
  function canvasPixels() {
    frame();
    const gl = renderer.getContext();
    const px = new Uint8Array(4 * gl.drawingBufferWidth * gl.drawingBufferHeight);
    gl.readPixels(0, 0, gl.drawingBufferWidth, gl.drawingBufferHeight, gl.RGBA, gl.UNSIGNED_BYTE, px);
    return px;
  }
  function imageHash() {
    let h = 0;
    for (const v of canvasPixels()) h = (h * 31 + v) >>> 0;
    return h;
  }
  // The fraction of pixels away from the background colour (0xf4f5f7).
  function drawnPixels() {
    const px = canvasPixels();
    let n = 0;
    for (let i = 0; i < px.length; i += 4) if (Math.abs(px[i] - 0xf4) + Math.abs(px[i + 1] - 0xf5) + Math.abs(px[i + 2] - 0xf7) > 24) ++n;
    return n / (px.length / 4);
  }
  if (params.has('selftest')) {
    const checks = [];
    report.drawn_fraction = drawnPixels();
    for (const row of document.querySelectorAll('#grasps tbody tr')) {
      row.click();
      const g = graspOf(row.dataset.list, Number(row.dataset.rank));
      const count = (name) => graspGroup.children.filter((c) => c.name === name).length;
      checks.push({grasp: row.dataset.list + ':' + row.dataset.rank, contacts: g.contacts.length, fingertips: count('fingertip'),
        normals: count('normal'), forces: count('force'), links: graspGroup.children.filter((c) => c.name.startsWith('link:')).length});
    }
    report.grasp_checks = checks;
    // What the summary says (no nested object shown as "[object Object]"), and the joint
    // names of the first grasp's details in the order shown.
    report.summary_text = summary.textContent;
    if (document.querySelectorAll('#grasps tbody tr').length) {
      document.querySelectorAll('#grasps tbody tr')[0].click();
      const line = [...document.querySelectorAll('#details div')].map((d) => d.textContent).find((t) => t.startsWith('joints: '));
      report.joints_shown = line ? line.slice('joints: '.length).split(', ').map((item) => item.split(' ')[0]) : null;
    }
    // Clicking the second row changes the picture and the values shown.
    const rowsShown = document.querySelectorAll('#grasps tbody tr');
    if (rowsShown.length >= 2) {
      rowsShown[0].click();
      const image0 = imageHash(), text0 = document.getElementById('details').textContent;
      rowsShown[1].click();
      report.second_row_changes_image = imageHash() !== image0;
      report.second_row_changes_values = document.getElementById('details').textContent !== text0;
    }
    // The weakest mode moves the object: pixels change between two phases.
    if (pick) showGrasp(pick.list, pick.rank);
    setMode(pick && pick.list === 'frictional_grasps' ? 'frictional' : 'frictionless');
    frozenPhase = 0; const a = drawnPixels();
    frozenPhase = 0.25; const b = drawnPixels();
    report.mode_moves = modeVector() ? Math.abs(a - b) > 1e-4 : null;
    // How far the box's corners move at the largest amplitude, per object size (about 0.06
    // for a point at distance L; a mode read in the wrong units moves them much further).
    applyMode(0.25);
    objectPivot.updateMatrixWorld(true);
    let motion = 0;
    for (let k = 0; k < 8; ++k) {
      const corner = new THREE.Vector3(k & 1 ? box.max.x : box.min.x, k & 2 ? box.max.y : box.min.y, k & 4 ? box.max.z : box.min.z);
      motion = Math.max(motion, corner.clone().applyMatrix4(objectBody.matrixWorld).distanceTo(corner));
    }
    report.mode_motion = modeVector() ? motion / diag : null;
    frozenPhase = params.get('phase') !== null ? Number(params.get('phase')) : null;
    setMode(params.get('mode'));
    if (pick) showGrasp(pick.list, pick.rank);
    report.resources = performance.getEntriesByType('resource').map((r) => r.name);
    report.table = !!scene.getObjectByName('table');
    report.ok = report.errors.length === 0 && report.webgl && report.drawn_fraction > 0.02 && report.resources.length === 0;
    document.getElementById('selftest').textContent = JSON.stringify(report);
  }
})();
