// motif's viewer: builds a three.js scene from a motif-scene/1 file (docs/viewer.md) and plays
// its frames. A classic script on the global THREE, so that the page also works from file://,
// where browsers refuse ES modules.
//
// Query parameters: scene=URL (load it), frame=K (show frame K, paused), top=x0,x1,y0,y1 (an
// orthographic view straight down onto that rectangle, +x right and +y up), highlight=1 (the
// followed body drawn flat magenta over everything: the browser test finds it), test=1 (no
// panel). The page sets #status data-state to "ready" once a frame is drawn, "error" on failure.
(function () {
  'use strict';
  const params = new URLSearchParams(window.location.search);
  const status = document.getElementById('status');
  const setStatus = (state, text) => {
    status.dataset.state = state;
    status.textContent = text;
  };
  if (typeof THREE === 'undefined') {
    setStatus('error', 'three.js is missing: run scripts/vendor_three.sh');
    return;
  }
  if (params.get('test') === '1') document.body.classList.add('test');
  const highlight = params.get('highlight') === '1';

  const container = document.getElementById('view');
  const renderer = new THREE.WebGLRenderer({ antialias: !highlight, preserveDrawingBuffer: true });
  renderer.setPixelRatio(highlight ? 1 : window.devicePixelRatio);
  container.appendChild(renderer.domElement);
  const world = new THREE.Scene();
  world.background = new THREE.Color(0xffffff);
  world.add(new THREE.HemisphereLight(0xffffff, 0x8090a0, 1.6));
  const sun = new THREE.DirectionalLight(0xffffff, 1.4);
  sun.position.set(2, -3, 5);
  world.add(sun);

  // Cameras: a perspective orbit (drag to turn, wheel to zoom) or the test's top view.
  const perspective = new THREE.PerspectiveCamera(45, 1, 0.01, 100);
  perspective.up.set(0, 0, 1);
  let top = null;
  if (params.get('top')) {
    const v = params.get('top').split(',').map(Number);
    if (v.length === 4 && v.every(Number.isFinite) && v[1] > v[0] && v[3] > v[2]) top = v;
    else setStatus('error', 'top must be x0,x1,y0,y1');
  }
  const ortho = top ? new THREE.OrthographicCamera(top[0], top[1], top[3], top[2], 0.01, 100) : null;
  if (ortho) {
    ortho.position.set(0, 0, 50);
    ortho.up.set(0, 1, 0);
    ortho.lookAt(0, 0, 0);
  }
  const orbit = { azimuth: -2.2, elevation: 0.45, distance: 2.5, target: new THREE.Vector3() };
  const placeCamera = () => {
    const c = Math.cos(orbit.elevation);
    perspective.position.set(orbit.target.x + orbit.distance * c * Math.cos(orbit.azimuth),
                             orbit.target.y + orbit.distance * c * Math.sin(orbit.azimuth),
                             orbit.target.z + orbit.distance * Math.sin(orbit.elevation));
    perspective.lookAt(orbit.target);
  };
  let drag = null;
  renderer.domElement.addEventListener('pointerdown', (e) => { drag = { x: e.clientX, y: e.clientY }; });
  window.addEventListener('pointerup', () => { drag = null; });
  window.addEventListener('pointermove', (e) => {
    if (!drag) return;
    orbit.azimuth -= 0.01 * (e.clientX - drag.x);
    orbit.elevation = Math.min(1.5, Math.max(-0.2, orbit.elevation + 0.01 * (e.clientY - drag.y)));
    drag = { x: e.clientX, y: e.clientY };
    draw();
  });
  renderer.domElement.addEventListener('wheel', (e) => {
    orbit.distance = Math.min(50, Math.max(0.1, orbit.distance * Math.exp(0.001 * e.deltaY)));
    e.preventDefault();
    draw();
  }, { passive: false });
  const resize = () => {
    renderer.setSize(container.clientWidth, container.clientHeight);
    perspective.aspect = container.clientWidth / Math.max(1, container.clientHeight);
    perspective.updateProjectionMatrix();
    draw();
  };
  window.addEventListener('resize', resize);

  // One scene at a time.
  let loaded = null;  // {data, root, bodies: [Group], overlays: [{spec, object}], follow}
  let frame = 0, playing = params.get('frame') === null, clock = 0, last = null;
  const slider = document.getElementById('frame');
  const timeLabel = document.getElementById('time');
  const playButton = document.getElementById('play');
  const followBox = document.getElementById('follow');

  const colour = (c) => new THREE.Color(c[0], c[1], c[2]);
  const material = (c, flat) => flat
    ? new THREE.MeshBasicMaterial({ color: 0xff00ff, depthTest: false })
    : new THREE.MeshLambertMaterial({ color: colour(c), transparent: c[3] < 1, opacity: c[3] });
  const quaternion = (q) => new THREE.Quaternion(q[1], q[2], q[3], q[0]);  // file: w x y z

  function heightfield(s) {
    const g = new THREE.BufferGeometry();
    const pos = new Float32Array(3 * s.rows * s.cols);
    for (let r = 0; r < s.rows; ++r)
      for (let c = 0; c < s.cols; ++c) {
        const i = r * s.cols + c;
        pos[3 * i] = s.origin[0] + c * s.cell[0];
        pos[3 * i + 1] = s.origin[1] + r * s.cell[1];
        pos[3 * i + 2] = s.heights[i];
      }
    const index = [];
    for (let r = 0; r + 1 < s.rows; ++r)
      for (let c = 0; c + 1 < s.cols; ++c) {
        const a = r * s.cols + c, b = a + 1, d = a + s.cols, e = d + 1;
        index.push(a, b, e, a, e, d);
      }
    g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
    g.setIndex(index);
    g.computeVertexNormals();
    return g;
  }

  function mesh(s, flat) {
    let g;
    switch (s.type) {
      case 'box': g = new THREE.BoxGeometry(s.size[0], s.size[1], s.size[2]); break;
      case 'sphere': g = new THREE.SphereGeometry(s.radius, 20, 12); break;
      case 'ellipsoid': g = new THREE.SphereGeometry(1, 20, 12); g.scale(s.size[0], s.size[1], s.size[2]); break;
      case 'capsule': g = new THREE.CapsuleGeometry(s.radius, s.length, 6, 16); g.rotateX(Math.PI / 2); break;
      case 'cylinder': g = new THREE.CylinderGeometry(s.radius, s.radius, s.length, 20); g.rotateX(Math.PI / 2); break;
      case 'heightfield': g = heightfield(s); break;
      default: throw new Error('unknown shape type ' + s.type);
    }
    const m = new THREE.Mesh(g, material(s.color, flat));
    if (flat) m.renderOrder = 10;
    m.position.set(s.position[0], s.position[1], s.position[2]);
    m.quaternion.copy(quaternion(s.rotation));
    return m;
  }

  function overlayObject(o) {
    const group = new THREE.Group();
    group.userData.spec = o;
    return group;
  }

  // Overlays are rebuilt per frame from their points (few points: cheap).
  function drawOverlay(group, points) {
    const o = group.userData.spec;
    group.clear();
    if (!points || points.length === 0) return;
    const c = colour(o.color);
    if (o.kind === 'points') {
      const g = new THREE.SphereGeometry(Math.max(o.radius, 1e-3), 12, 8);
      const m = new THREE.MeshBasicMaterial({ color: c });
      for (const p of points) {
        const s = new THREE.Mesh(g, m);
        s.position.set(p[0], p[1], p[2]);
        group.add(s);
      }
      return;
    }
    const v = points.map((p) => new THREE.Vector3(p[0], p[1], p[2]));
    const g = new THREE.BufferGeometry().setFromPoints(v);
    const m = new THREE.LineBasicMaterial({ color: c });
    if (o.kind === 'segments') group.add(new THREE.LineSegments(g, m));
    else group.add(o.kind === 'loop' && v.length > 2 ? new THREE.LineLoop(g, m) : new THREE.Line(g, m));
  }

  function validate(d) {
    if (d.format !== 'motif-scene/1') throw new Error('not a motif-scene/1 file (format ' + d.format + ')');
    for (const k of ['fixed', 'bodies', 'times', 'frames', 'overlays'])
      if (!Array.isArray(d[k])) throw new Error('scene field ' + k + ' is missing');
    if (d.frames.length !== d.times.length) throw new Error('frames and times differ in length');
    d.frames.forEach((f, k) => {
      if (f.length !== 7 * d.bodies.length) throw new Error('frame ' + k + ' has ' + f.length / 7 + ' poses');
    });
  }

  function load(d) {
    validate(d);
    if (loaded) world.remove(loaded.root);
    const root = new THREE.Group();
    for (const s of d.fixed) root.add(mesh(s, false));
    const bodies = d.bodies.map((b) => {
      const g = new THREE.Group();
      const flat = highlight && b.name === d.follow;
      for (const s of b.shapes) g.add(mesh(s, flat));
      root.add(g);
      return g;
    });
    const overlays = d.overlays.map((o) => {
      const g = overlayObject(o);
      root.add(g);
      if (o.frames.length === 1) drawOverlay(g, o.frames[0]);
      return g;
    });
    world.add(root);
    loaded = { data: d, root, bodies, overlays, follow: d.bodies.findIndex((b) => b.name === d.follow) };
    document.getElementById('title').textContent = d.title;
    document.title = 'motif viewer: ' + d.title;
    slider.max = Math.max(0, d.frames.length - 1);
    const legend = document.getElementById('legend');
    legend.innerHTML = '';
    overlays.forEach((g) => {
      const o = g.userData.spec;
      const label = document.createElement('label');
      const box = document.createElement('input');
      box.type = 'checkbox';
      box.checked = true;
      box.addEventListener('change', () => { g.visible = box.checked; draw(); });
      const swatch = document.createElement('span');
      swatch.className = 'swatch';
      swatch.style.background = '#' + colour(o.color).getHexString();
      label.append(box, swatch, o.name);
      legend.appendChild(label);
    });
    // Frame the moving part (the bodies and the fixed overlays, not a floor of metres) once;
    // then the camera follows the followed body if asked.
    setFrame(Math.min(Number(params.get('frame') || 0), Math.max(0, d.frames.length - 1)));
    const box = new THREE.Box3();
    for (const g of bodies) box.expandByObject(g);
    for (const g of overlays) if (g.userData.spec.frames.length === 1) box.expandByObject(g);
    if (!box.isEmpty()) {
      box.getCenter(orbit.target);
      orbit.distance = Math.max(0.5, 1.6 * box.getSize(new THREE.Vector3()).length());
    }
    if (d.camera && d.camera.distance > 0) {
      orbit.distance = d.camera.distance;
      if (loaded.follow >= 0) orbit.target.copy(bodies[loaded.follow].position);
    }
    resize();
    setStatus('ready', d.frames.length + ' frames, ' + d.bodies.length + ' bodies');
  }

  function setFrame(k) {
    if (!loaded) return;
    const d = loaded.data;
    frame = Math.max(0, Math.min(k, d.frames.length - 1));
    if (d.frames.length > 0) {
      const f = d.frames[frame];
      loaded.bodies.forEach((g, b) => {
        g.position.set(f[7 * b], f[7 * b + 1], f[7 * b + 2]);
        g.quaternion.set(f[7 * b + 4], f[7 * b + 5], f[7 * b + 6], f[7 * b + 3]);
      });
      loaded.overlays.forEach((g) => {
        const o = g.userData.spec;
        if (o.frames.length > 1) drawOverlay(g, o.frames[frame]);
      });
      timeLabel.textContent = d.times[frame].toFixed(2) + ' s';
      if (followBox.checked && loaded.follow >= 0) {
        const p = loaded.bodies[loaded.follow].position;
        orbit.target.lerp(p, 0.2);
      }
    }
    slider.value = frame;
    draw();
  }

  function draw() {
    if (!ortho) placeCamera();
    renderer.render(world, ortho || perspective);
  }

  function tick(now) {
    if (playing && loaded && loaded.data.frames.length > 1) {
      if (last !== null) clock += (now - last) / 1000;
      const t = loaded.data.times;
      if (clock > t[t.length - 1] - t[0]) clock = 0;
      let k = frame;
      while (k + 1 < t.length && t[k + 1] - t[0] <= clock) ++k;
      if (t[k] - t[0] > clock) k = 0;
      if (k !== frame) setFrame(k);
    }
    last = now;
    requestAnimationFrame(tick);
  }

  playButton.textContent = playing ? 'pause' : 'play';
  playButton.addEventListener('click', () => {
    playing = !playing;
    playButton.textContent = playing ? 'pause' : 'play';
    if (playing && loaded) clock = loaded.data.times[frame] - loaded.data.times[0];
  });
  slider.addEventListener('input', () => {
    playing = false;
    playButton.textContent = 'play';
    setFrame(Number(slider.value));
  });
  const fail = (e) => setStatus('error', String(e && e.message ? e.message : e));
  document.getElementById('file').addEventListener('change', (e) => {
    const f = e.target.files[0];
    if (!f) return;
    f.text().then((text) => load(JSON.parse(text))).catch(fail);
  });
  window.addEventListener('error', (e) => fail(e.error || e.message));

  resize();
  requestAnimationFrame(tick);
  const url = params.get('scene');
  if (url) {
    setStatus('loading', 'loading ' + url);
    fetch(url)
      .then((r) => { if (!r.ok) throw new Error(url + ': HTTP ' + r.status); return r.json(); })
      .then(load)
      .catch((e) => fail(window.location.protocol === 'file:'
        ? 'a page opened from a file cannot fetch ' + url + '; pick the file above, or serve with python3 -m http.server'
        : e));
  }
})();
