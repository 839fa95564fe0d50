// Reads the data JSON the C++ side inlined (io/export/viewer_page.h documents its layout).
export function readData() {
  const element = document.getElementById('motionopt-data');
  if (!element) throw new Error('motionopt viewer: no <script id="motionopt-data"> in the page');
  const data = JSON.parse(element.textContent);
  const bodies = data.body_names.length;
  for (const motion of data.motions) {
    if (motion.pos.length !== motion.frames * bodies * 3 ||
        motion.rot.length !== motion.frames * bodies * 4) {
      throw new Error(`motionopt viewer: motion '${motion.label}' has arrays that do not ` +
                      `match ${motion.frames} frames x ${bodies} bodies`);
    }
  }
  return data;
}

// Deepest penetration over bodies, per frame (metres), or null without penetration data.
export function maxPenetrationPerFrame(motion, bodies) {
  if (!motion.penetration) return null;
  const out = new Float64Array(motion.frames);
  for (let t = 0; t < motion.frames; ++t) {
    let deepest = 0;
    for (let b = 0; b < bodies; ++b) deepest = Math.max(deepest, motion.penetration[t * bodies + b]);
    out[t] = deepest;
  }
  return out;
}

// Number of bodies labelled in contact, per frame.
export function contactsPerFrame(motion, bodies, threshold) {
  if (!motion.contacts) return null;
  const out = new Float64Array(motion.frames);
  for (let t = 0; t < motion.frames; ++t) {
    let count = 0;
    for (let b = 0; b < bodies; ++b) if (motion.contacts[t * bodies + b] >= threshold) ++count;
    out[t] = count;
  }
  return out;
}
