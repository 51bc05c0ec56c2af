// Run under Node.js: loads a Kinevo export with three.js's GLTFLoader (parsed
// from an ArrayBuffer: no DOM, no fetch) and plays every clip with an
// AnimationMixer, comparing every joint's world position at every frame with
// Kinevo's FK (interop_fk JSON).
// usage: node threejs_check.mjs NODE_MODULES EXPORT.glb FK.json MAX_MM
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const [modules, glb, fkPath, maxMmText] = process.argv.slice(2);
const maxMm = Number(maxMmText);
const THREE = await import(pathToFileURL(path.join(modules, 'three/build/three.module.js')));
const { GLTFLoader } =
    await import(pathToFileURL(path.join(modules, 'three/examples/jsm/loaders/GLTFLoader.js')));
const threeVersion = JSON.parse(
    fs.readFileSync(path.join(modules, 'three/package.json'), 'utf8')).version;

const fk = JSON.parse(fs.readFileSync(fkPath, 'utf8'));
const bytes = fs.readFileSync(glb);
const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
const gltf = await new Promise((resolve, reject) =>
    new GLTFLoader().parse(buffer, '', resolve, reject));
const json = gltf.parser.json;
const failures = [];

// Objects by glTF node index (three.js makes names unique scene-wide by
// appending _1, _2: joints are found by index, their glTF names checked).
const byNode = new Map();
gltf.scene.traverse((o) => {
  const a = gltf.parser.associations.get(o);
  if (a && a.nodes !== undefined && !byNode.has(a.nodes)) byNode.set(a.nodes, o);
});
const roots = {};
const jointObjects = {};
for (const [name, character] of Object.entries(fk.characters)) {
  const rootIndex = json.scenes[json.scene].nodes.find((n) => json.nodes[n].name === name);
  if (rootIndex === undefined) {
    failures.push(`no root node named ${name}`);
    continue;
  }
  roots[name] = byNode.get(rootIndex);
  const p = new THREE.Vector3();
  roots[name].getWorldPosition(p);
  const d = Math.hypot(p.x - character.position[0], p.y - character.position[1],
                       p.z - character.position[2]) * 1000;
  if (d > 0.1) failures.push(`${name} placed ${d.toFixed(3)} mm from the project's placement`);
  // The joints are the root's descendants with the joint names.
  const found = {};
  const walk = (index) => {
    for (const c of json.nodes[index].children || []) {
      found[json.nodes[c].name] = byNode.get(c);
      walk(c);
    }
  };
  walk(rootIndex);
  jointObjects[name] = character.joints.map((j) => found[j]);
  const missing = character.joints.filter((j) => !found[j]);
  if (missing.length) failures.push(`${name}: joints missing under its root: ${missing}`);
}

const names = gltf.animations.map((a) => a.name).sort();
const wanted = fk.clips.map((c) => c.name).sort();
if (JSON.stringify(names) !== JSON.stringify(wanted))
  failures.push(`animations ${names}, expected the clips ${wanted}`);

const mixer = new THREE.AnimationMixer(gltf.scene);
const v = new THREE.Vector3();
let overall = 0;
for (const clip of fk.clips) {
  const animation = gltf.animations.find((a) => a.name === clip.name);
  const joints = jointObjects[clip.character];
  if (!animation || !joints) continue;
  if (Math.abs(animation.duration - clip.duration) > 1e-3)
    failures.push(`${clip.name}: lasts ${animation.duration} s in three.js, ${clip.duration} s in Kinevo`);
  mixer.stopAllAction();
  const action = mixer.clipAction(animation);
  action.setLoop(THREE.LoopOnce, 1);
  action.clampWhenFinished = true;
  action.play();
  let worst = 0, at = '';
  clip.times.forEach((t, f) => {
    mixer.setTime(t);
    gltf.scene.updateMatrixWorld(true);
    joints.forEach((o, j) => {
      if (!o) return;
      o.getWorldPosition(v);
      const want = clip.positions[f][j];
      const e = Math.hypot(v.x - want[0], v.y - want[1], v.z - want[2]) * 1000;
      if (e > worst) {
        worst = e;
        at = `t=${t.toFixed(3)} s, ${fk.characters[clip.character].joints[j]}`;
      }
    });
  });
  mixer.uncacheAction(animation);
  overall = Math.max(overall, worst);
  console.log(`three.js: ${clip.name.padEnd(14)} ${clip.character.padEnd(9)} ` +
              `${String(clip.times.length).padStart(3)} frames  max ${worst.toFixed(4)} mm (${at})`);
  if (worst > maxMm) failures.push(`${clip.name}: ${at} is ${worst.toFixed(3)} mm from Kinevo's FK`);
}
console.log(`three.js ${threeVersion}: ${Object.keys(roots).length} character roots, ` +
            `${gltf.animations.length} clips, largest error ${overall.toFixed(4)} mm`);
if (failures.length) {
  for (const f of failures) console.log('FAIL: ' + f);
  process.exit(1);
}
