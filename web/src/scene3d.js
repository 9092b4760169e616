// The 3D view: vehicle with its rotor layout, thrust arrow, reference and flown paths.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { nedToThree, quatNedToThree } from './frames.js';

const PATH_POINTS = 4000;
const STOPS = [[0.267, 0.005, 0.329], [0.229, 0.322, 0.545], [0.128, 0.567, 0.551],
  [0.369, 0.789, 0.383], [0.993, 0.906, 0.144]];  // viridis, 5 stops

/// Speed colour: u in [0, 1] -> [r, g, b] in [0, 1].
export function speedColor(u) {
  const x = Math.min(Math.max(u, 0), 1) * (STOPS.length - 1);
  const i = Math.min(Math.floor(x), STOPS.length - 2);
  const f = x - i;
  return STOPS[i].map((c, k) => c + (STOPS[i + 1][k] - c) * f);
}

export function speedGradientCss() {
  return 'linear-gradient(to right, ' +
    STOPS.map((c, i) => `rgb(${c.map((v) => Math.round(v * 255)).join(',')}) ${(100 * i) / (STOPS.length - 1)}%`).join(', ') + ')';
}

function textSprite(lines, color) {
  const canvas = document.createElement('canvas');
  canvas.width = 256; canvas.height = 128;
  const tex = new THREE.CanvasTexture(canvas);
  tex.colorSpace = THREE.SRGBColorSpace;
  const mat = new THREE.SpriteMaterial({ map: tex, depthTest: false, transparent: true });
  const sprite = new THREE.Sprite(mat);
  sprite.renderOrder = 10;
  sprite.userData.draw = (ls, col) => {
    const g = canvas.getContext('2d');
    g.clearRect(0, 0, canvas.width, canvas.height);
    g.font = 'bold 44px DejaVu Sans, Arial, sans-serif';
    g.textAlign = 'center';
    g.textBaseline = 'middle';
    g.lineWidth = 8;
    g.strokeStyle = 'rgba(0,0,0,0.85)';
    g.fillStyle = col;
    ls.forEach((l, k) => {
      const y = canvas.height / 2 + (k - (ls.length - 1) / 2) * 50;
      g.strokeText(l, canvas.width / 2, y);
      g.fillText(l, canvas.width / 2, y);
    });
    tex.needsUpdate = true;
  };
  sprite.userData.draw(lines, color);
  return sprite;
}

function makeLine(points, material) {
  const geo = new THREE.BufferGeometry();
  geo.setAttribute('position', new THREE.BufferAttribute(points, 3));
  const line = new THREE.Line(geo, material);
  line.frustumCulled = false;
  return line;
}

export class Scene3D {
  constructor(canvas, flight) {
    this.canvas = canvas;
    this.flight = flight;
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0x1b2230);
    this.scene.add(new THREE.HemisphereLight(0xdfe8ff, 0x30343a, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.8);
    sun.position.set(3, 8, 4);
    this.scene.add(sun);

    this.camera = new THREE.PerspectiveCamera(45, 1, 0.02, 2000);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.enableDamping = false;
    this.controls.addEventListener('change', () => { this.dirty = true; });
    this.mode = 'follow';
    this.dirty = true;

    this.buildWorld();
    this.buildVehicle();
    this.resize();
  }

  buildWorld() {
    const { cols, rows } = this.flight;
    // The paths keep at most PATH_POINTS points (every stride-th row, and the last).
    const stride = Math.max(1, Math.ceil(rows / PATH_POINTS));
    const idx = [];
    for (let i = 0; i < rows; i += stride) idx.push(i);
    if (idx[idx.length - 1] !== rows - 1) idx.push(rows - 1);
    this.pathStride = stride;
    this.pathPoints = idx.length;
    const flown = new Float32Array(idx.length * 3);
    const box = new THREE.Box3();
    const v = new THREE.Vector3();
    idx.forEach((i, k) => {
      const p = nedToThree(cols.x_m[i], cols.y_m[i], cols.z_m[i]);
      flown.set(p, k * 3);
      if (p.every(Number.isFinite)) box.expandByPoint(v.set(p[0], p[1], p[2]));
    });
    if (this.flight.hasReference) {
      const ref = new Float32Array(idx.length * 3);
      idx.forEach((i, k) => {
        const p = nedToThree(cols.x_ref_m[i], cols.y_ref_m[i], cols.z_ref_m[i]);
        ref.set(p, k * 3);
        if (p.every(Number.isFinite)) box.expandByPoint(v.set(p[0], p[1], p[2]));
      });
      const refLine = makeLine(ref, new THREE.LineDashedMaterial({ color: 0x7fd4ff, dashSize: 0.15, gapSize: 0.1 }));
      refLine.computeLineDistances();
      this.scene.add(refLine);
    }
    box.expandByPoint(v.set(box.min.x, 0, box.min.z));  // keep the ground in view
    this.box = box;
    this.flownAll = makeLine(flown, new THREE.LineBasicMaterial({ color: 0xff9d5c, transparent: true, opacity: 0.28 }));
    this.flownPast = makeLine(flown, new THREE.LineBasicMaterial({ color: 0xff9d5c }));
    this.scene.add(this.flownAll, this.flownPast);

    const size = box.getSize(new THREE.Vector3());
    const centre = box.getCenter(new THREE.Vector3());
    const extent = Math.max(size.x, size.z, 2);
    const gridSize = Math.ceil(extent * 1.6 + 2);
    const grid = new THREE.GridHelper(gridSize, gridSize, 0x4c5666, 0x2e3744);
    grid.position.set(Math.round(centre.x), 0, Math.round(centre.z));
    this.scene.add(grid);
    // North and east axes at the origin, on the ground.
    const north = new THREE.ArrowHelper(new THREE.Vector3(0, 0, -1), new THREE.Vector3(0, 0.001, 0), 1, 0xff6b6b, 0.15, 0.08);
    const east = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(0, 0.001, 0), 1, 0x6bff8f, 0.15, 0.08);
    const n = textSprite(['N'], '#ff8b8b'); n.position.set(0, 0.05, -1.2); n.scale.set(0.4, 0.2, 1);
    const e = textSprite(['E'], '#8bffa5'); e.position.set(1.2, 0.05, 0); e.scale.set(0.4, 0.2, 1);
    this.scene.add(north, east, n, e);
    this.extent = Math.max(size.x, size.y, size.z, 1);
    this.centre = centre;
  }

  buildVehicle() {
    const meta = this.flight.meta;
    const rotors = meta.rotors;
    this.vehicle = new THREE.Group();
    this.body = new THREE.Group();
    this.vehicle.add(this.body);
    this.scene.add(this.vehicle);
    let maxArm = 0, minPair = Infinity;
    const hubs = rotors.map((r) => {
      const [x, y, z] = r.position_m;
      maxArm = Math.max(maxArm, Math.hypot(x, y));
      return new THREE.Vector3(...nedToThree(x, y, z));
    });
    for (let a = 0; a < hubs.length; a++)
      for (let b = a + 1; b < hubs.length; b++) minPair = Math.min(minPair, hubs[a].distanceTo(hubs[b]));
    if (!Number.isFinite(minPair)) minPair = 2 * maxArm;
    const armLen = Math.max(maxArm, 0.05);
    const radius = Math.max(Math.min(0.42 * minPair, 0.5 * armLen + 0.02), 0.03);
    this.rotorRadius = radius;
    this.armLength = armLen;
    const bodyMat = new THREE.MeshStandardMaterial({ color: 0x9aa4b2, metalness: 0.3, roughness: 0.6 });
    const hubSize = Math.max(0.25 * armLen, 0.04);
    const core = new THREE.Mesh(new THREE.BoxGeometry(hubSize, 0.3 * hubSize, hubSize * 1.3), bodyMat);
    this.body.add(core);
    const nose = new THREE.Mesh(new THREE.ConeGeometry(0.18 * hubSize, 0.6 * hubSize, 12),
      new THREE.MeshStandardMaterial({ color: 0xff4d4d }));
    nose.rotation.x = -Math.PI / 2;  // point along -Z = forward (x_B)
    nose.position.set(0, 0, -0.95 * hubSize);
    this.body.add(nose);

    this.rotorMeshes = [];
    this.rotorRings = [];
    this.rotorLabels = [];
    const armMat = new THREE.MeshStandardMaterial({ color: 0x59616d, metalness: 0.2, roughness: 0.7 });
    const up = new THREE.Vector3(0, 1, 0);
    hubs.forEach((h, k) => {
      const len = Math.hypot(h.x, h.z);
      if (len > 1e-6) {
        const arm = new THREE.Mesh(new THREE.CylinderGeometry(0.012 * armLen / 0.25, 0.012 * armLen / 0.25, len, 8), armMat);
        arm.quaternion.setFromUnitVectors(up, new THREE.Vector3(h.x, 0, h.z).normalize());
        arm.position.set(h.x / 2, h.y, h.z / 2);
        this.body.add(arm);
      }
      const disc = new THREE.Mesh(new THREE.CylinderGeometry(radius, radius, 0.012, 40),
        new THREE.MeshStandardMaterial({ color: 0x808080, transparent: true, opacity: 0.85, roughness: 0.5 }));
      disc.position.set(h.x, h.y + 0.025, h.z);
      disc.name = `rotor${k + 1}`;
      this.body.add(disc);
      // Spin direction: an arc with an arrowhead on the disc, turning as the rotor turns seen
      // from above. The arc is built in the XY plane (counter-clockwise from +X); turning it by
      // -90 deg about X lays it flat with +Y -> -Z (north), i.e. counter-clockwise from above.
      const spinArc = new THREE.Group();
      const arc = 0.6 * Math.PI, ar = 0.62 * radius;
      const arrowMat = new THREE.MeshBasicMaterial({ color: 0xf4f6f8, transparent: true, opacity: 0.8 });
      spinArc.add(new THREE.Mesh(new THREE.TorusGeometry(ar, 0.05 * radius, 6, 24, arc), arrowMat));
      const head = new THREE.Mesh(new THREE.ConeGeometry(0.14 * radius, 0.3 * radius, 10), arrowMat);
      head.position.set(ar * Math.cos(arc), ar * Math.sin(arc), 0);
      head.rotation.z = arc;
      spinArc.add(head);
      spinArc.rotation.x = (rotors[k].spin === 'cw' ? 1 : -1) * Math.PI / 2;
      spinArc.position.set(h.x, h.y + 0.033, h.z);
      this.body.add(spinArc);
      const ring = new THREE.Mesh(new THREE.TorusGeometry(radius * 1.08, radius * 0.07, 8, 48),
        new THREE.MeshBasicMaterial({ color: 0xff3030 }));
      ring.rotation.x = Math.PI / 2;
      ring.position.copy(disc.position);
      ring.visible = false;
      this.body.add(ring);
      const label = textSprite([`${k + 1}`], '#ffffff');
      label.position.set(h.x * 1.15, h.y + 0.06 + 0.3 * radius, h.z * 1.15);
      const ls = 0.5 * Math.max(armLen, 0.15);
      label.scale.set(ls * 2, ls, 1);
      label.userData.text = '';
      this.body.add(label);
      this.rotorMeshes.push(disc);
      this.rotorRings.push(ring);
      this.rotorLabels.push(label);
    });
    this.thrustArrow = new THREE.ArrowHelper(new THREE.Vector3(0, 1, 0), new THREE.Vector3(0, 0, 0), 0.4, 0xffe066,
      0.08 * armLen / 0.25, 0.05 * armLen / 0.25);
    this.thrustArrow.visible = this.flight.hasThrust;
    this.body.add(this.thrustArrow);
    // Thrust scale: the median thrust draws as 1.6 arm lengths.
    if (this.flight.hasThrust) {
      const th = Array.from(this.flight.cols.thrust_N).filter(Number.isFinite).sort((a, b) => a - b);
      this.thrustRef = th.length ? Math.max(th[th.length >> 1], 1e-6) : 1;
    }
  }

  setVehicleScale(s) {
    this.body.scale.setScalar(s);
    this.dirty = true;
  }

  resize() {
    const w = this.canvas.clientWidth || 1, h = this.canvas.clientHeight || 1;
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.dirty = true;
  }

  /// Put the vehicle in the state `s` (from data.sampleAt).
  update(s) {
    const { meta } = this.flight;
    const p = nedToThree(s.pos[0], s.pos[1], s.pos[2]);
    const prev = this.vehicle.position.clone();
    this.vehicle.position.set(p[0], p[1], p[2]);
    const q = quatNedToThree(s.q[0], s.q[1], s.q[2], s.q[3]);
    this.vehicle.quaternion.set(q[0], q[1], q[2], q[3]);
    const lo = meta.rpm_min, hi = meta.rpm_max;
    for (let k = 0; k < this.rotorMeshes.length; k++) {
      const u = hi > lo ? (s.rpm[k] - lo) / (hi - lo) : 0.5;
      const c = speedColor(u);
      this.rotorMeshes[k].material.color.setRGB(c[0], c[1], c[2], THREE.SRGBColorSpace);
      const loss = s.loss[k];
      const faulty = loss > 1e-6;
      this.rotorRings[k].visible = faulty;
      const text = faulty ? `${k + 1}: e=${(1 - loss).toFixed(2)}` : `${k + 1}`;
      const label = this.rotorLabels[k];
      if (label.userData.text !== text) {
        label.userData.text = text;
        label.userData.draw(faulty ? [`${k + 1}`, `e=${(1 - loss).toFixed(2)}`] : [`${k + 1}`], faulty ? '#ff8080' : '#ffffff');
      }
    }
    if (this.flight.hasThrust && Number.isFinite(s.thrust)) {
      this.thrustArrow.setLength(Math.max(1.6 * this.armLength * s.thrust / this.thrustRef, 1e-3),
        0.25 * this.armLength, 0.12 * this.armLength);
    }
    this.flownPast.geometry.setDrawRange(0, Math.min(Math.floor(s.index / this.pathStride) + 1, this.pathPoints));
    if (this.mode === 'follow') {
      const d = this.vehicle.position.clone().sub(prev);
      if (this.followed) this.camera.position.add(d);
      this.followed = true;
      this.controls.target.copy(this.vehicle.position);
      this.controls.update();
    }
    this.dirty = true;
  }

  setCameraMode(mode) {
    this.mode = mode;
    const c = this.centre, ext = this.extent;
    if (mode === 'follow') {
      const d = Math.max(6 * this.armLength, 1.5);
      const p = this.vehicle.position;
      this.camera.position.set(p.x + 0.9 * d, p.y + 0.6 * d, p.z + 1.1 * d);
      this.controls.target.copy(p);
      this.followed = true;
    } else if (mode === 'overview') {
      this.camera.position.set(c.x + 0.9 * ext, c.y + 0.75 * ext + 1, c.z + 1.25 * ext + 1);
      this.controls.target.copy(c);
    } else if (mode === 'top') {
      this.camera.position.set(c.x, c.y + 2.2 * ext + 2, c.z + 0.001);
      this.controls.target.copy(c);
    }
    this.controls.update();
    this.dirty = true;
  }

  render() {
    this.renderer.render(this.scene, this.camera);
    this.dirty = false;
  }

  /// CSS-pixel position, in the page, of a point given in the vehicle's body frame (FRD).
  screenOfBody(bx, by, bz) {
    const v = new THREE.Vector3(...nedToThree(bx, by, bz));
    this.body.updateMatrixWorld(true);
    v.multiplyScalar(this.body.scale.x).applyQuaternion(this.vehicle.quaternion).add(this.vehicle.position);
    return this.screenOfThree(v);
  }

  screenOfThree(v) {
    const p = v.clone().project(this.camera);
    const r = this.canvas.getBoundingClientRect();
    return { x: r.left + (p.x + 1) / 2 * r.width, y: r.top + (1 - p.y) / 2 * r.height, visible: Math.abs(p.z) <= 1 };
  }
}
