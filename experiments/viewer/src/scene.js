// The 3D scene: terrain, one articulated figure per motion (rigid body meshes placed at
// their world poses), contact markers, penetration tint. motionopt is Z-up; so is the scene.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

const PENETRATION_FULL_RED = 0.05;  // metres of penetration that tint a body fully red

function bufferGeometry(mesh) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(mesh.positions, 3));
  geometry.setIndex(mesh.indices);
  geometry.computeVertexNormals();
  geometry.computeBoundingSphere();
  return geometry;
}

function terrainObject(terrain) {
  // Flat shaded, coloured by height.
  const geometry = bufferGeometry(terrain).toNonIndexed();
  geometry.computeVertexNormals();
  const position = geometry.getAttribute('position');
  // Colour range: 30th to 98th percentile height of the upward faces (a closed mesh also
  // has walls and a floor, and deep pits would wash out the rest).
  const normal = geometry.getAttribute('normal');
  const tops = [];
  for (let i = 0; i < position.count; ++i) if (normal.getZ(i) > 0.5) tops.push(position.getZ(i));
  tops.sort((a, b) => a - b);
  const zmin = tops.length ? tops[Math.floor(0.3 * (tops.length - 1))] : 0;
  const zmax = tops.length ? tops[Math.floor(0.98 * (tops.length - 1))] : 0;
  const low = new THREE.Color('#5f7f9f'), high = new THREE.Color('#e8dcc0');
  const colors = new Float32Array(position.count * 3);
  const color = new THREE.Color();
  for (let i = 0; i < position.count; ++i) {
    const s = zmax > zmin ? Math.min(Math.max((position.getZ(i) - zmin) / (zmax - zmin), 0), 1) : 0;
    color.copy(low).lerp(high, s);
    color.toArray(colors, 3 * i);
  }
  geometry.setAttribute('color', new THREE.BufferAttribute(colors, 3));
  const material = new THREE.MeshStandardMaterial({
    vertexColors: true, flatShading: true, roughness: 0.95, side: THREE.DoubleSide });
  const object = new THREE.Mesh(geometry, material);
  object.name = 'terrain';
  return object;
}

export class MotionScene {
  constructor(container, data) {
    this.data = data;
    this.bodies = data.body_names.length;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    container.appendChild(this.renderer.domElement);
    this.container = container;

    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color('#eef2f6');
    this.camera = new THREE.PerspectiveCamera(45, 1, 0.02, 500);
    this.camera.up.set(0, 0, 1);
    this.scene.add(new THREE.HemisphereLight('#ffffff', '#556677', 0.9));
    const sun = new THREE.DirectionalLight('#ffffff', 1.3);
    sun.position.set(3, -2, 6);
    this.scene.add(sun);
    this.sun = sun;

    if (data.terrain) {
      this.scene.add(terrainObject(data.terrain));
    } else {  // no terrain given: a 1 m grid under the motion for scale (see frameCamera)
      this.grid = new THREE.GridHelper(40, 40, '#8899aa', '#c5ced8');
      this.grid.rotation.x = Math.PI / 2;
      this.scene.add(this.grid);
    }

    const geometries = data.body_meshes.map((mesh) =>
      mesh.indices.length ? bufferGeometry(mesh) : null);
    // Contact markers are drawn on top of everything so a foot cannot hide its own marker.
    const markerGeometry = new THREE.SphereGeometry(0.045, 16, 10);
    const markerMaterial = new THREE.MeshBasicMaterial({
      color: '#ff2020', transparent: true, opacity: 0.85, depthTest: false });
    this.figures = data.motions.map((motion) => {
      const group = new THREE.Group();
      group.name = motion.label;
      const base = new THREE.Color(motion.color);
      const parts = geometries.map((geometry, b) => {
        const material = new THREE.MeshStandardMaterial({ color: base.clone(), roughness: 0.6 });
        const body = new THREE.Group();
        if (geometry) body.add(new THREE.Mesh(geometry, material));
        const marker = new THREE.Mesh(markerGeometry, markerMaterial);
        if (geometry) marker.position.copy(geometry.boundingSphere.center);
        marker.visible = false;
        marker.renderOrder = 10;
        body.add(marker);
        group.add(body);
        return { body, material, marker };
      });
      this.scene.add(group);
      return { motion, group, parts, base };
    });

    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener('change', () => this.render());
    this.frameCamera();
    window.addEventListener('resize', () => this.resize());
    this.resize();
  }

  // Looks at the first motion's root path from the side, far enough to see all of it.
  frameCamera() {
    const motion = this.data.motions[0];
    const box = new THREE.Box3();
    for (let t = 0; t < motion.frames; ++t) {
      const i = t * this.bodies * 3;
      box.expandByPoint(new THREE.Vector3(motion.pos[i], motion.pos[i + 1], motion.pos[i + 2]));
    }
    const centre = box.getCenter(new THREE.Vector3());
    if (this.grid) {
      let lowest = Infinity;  // of any body origin; feet origins sit a little above the soles
      for (let i = 2; i < motion.pos.length; i += 3) lowest = Math.min(lowest, motion.pos[i]);
      this.grid.position.set(Math.round(centre.x), Math.round(centre.y), lowest - 0.08);
    }
    const size = Math.max(box.getSize(new THREE.Vector3()).length(), 2.0);
    this.controls.target.copy(centre);
    this.camera.position.set(centre.x + 0.9 * size, centre.y - 1.1 * size, centre.z + 0.6 * size);
    this.sun.position.set(centre.x + 3, centre.y - 2, centre.z + 6);
    this.sun.target.position.copy(centre);
    this.scene.add(this.sun.target);
    this.controls.update();
  }

  resize() {
    const width = this.container.clientWidth || 640, height = this.container.clientHeight || 480;
    this.renderer.setSize(width, height);
    this.camera.aspect = width / height;
    this.camera.updateProjectionMatrix();
    this.render();
  }

  setVisible(index, visible) {
    this.figures[index].group.visible = visible;
    this.render();
  }

  // Poses every figure at frame t (clamped to each motion's length).
  setFrame(t) {
    const threshold = this.data.contact_threshold;
    const red = new THREE.Color('#ff1010');
    for (const figure of this.figures) {
      const motion = figure.motion;
      const f = Math.min(Math.max(t, 0), motion.frames - 1);
      figure.parts.forEach((part, b) => {
        const k = f * this.bodies + b;
        part.body.position.fromArray(motion.pos, 3 * k);
        part.body.quaternion.fromArray(motion.rot, 4 * k);  // x, y, z, w as three.js
        part.marker.visible = !!motion.contacts && motion.contacts[k] >= threshold;
        const depth = motion.penetration ? motion.penetration[k] : 0;
        part.material.color.copy(figure.base).lerp(red, Math.min(depth / PENETRATION_FULL_RED, 1));
      });
    }
    this.render();
  }

  render() {
    this.renderer.render(this.scene, this.camera);
  }
}
