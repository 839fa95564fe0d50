// motionopt report page: 3D view of the motions on the terrain, transport controls, per-frame
// penetration and contact plots, and the loss curve. Exposes window.motionopt for tests.
import { readData, maxPenetrationPerFrame, contactsPerFrame } from './data.js';
import { drawFramePlot, drawLossPlot } from './plots.js';
import { MotionScene } from './scene.js';

const CSS = `
html, body, #motionopt-app { margin: 0; height: 100%; font: 13px sans-serif; color: #222; }
#mo-root { display: flex; height: 100%; }
#mo-view { flex: 1; position: relative; min-width: 0; }
#mo-view canvas { display: block; }
#mo-side { width: 360px; padding: 8px 10px; box-sizing: border-box; overflow-y: auto;
           border-left: 1px solid #ccc; background: #fafafa; }
#mo-side h1 { font-size: 15px; margin: 2px 0 8px; }
#mo-transport { display: flex; gap: 6px; align-items: center; margin-bottom: 6px; }
#mo-transport input[type=range] { flex: 1; }
#mo-side canvas { width: 100%; height: 130px; background: #fff; border: 1px solid #ddd;
                  margin-top: 6px; }
.mo-swatch { display: inline-block; width: 12px; height: 12px; margin-right: 4px;
             vertical-align: middle; border: 1px solid #555; }
#mo-status { margin-top: 6px; white-space: pre-line; color: #444; }
#mo-error { position: absolute; top: 10px; left: 10px; right: 10px; color: #a00; }
`;

function element(tag, attributes = {}, children = []) {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(attributes)) {
    if (key === 'text') node.textContent = value; else node.setAttribute(key, value);
  }
  for (const child of children) node.appendChild(child);
  return node;
}

function main() {
  const style = document.createElement('style');
  style.textContent = CSS;
  document.head.appendChild(style);
  const data = readData();
  const bodies = data.body_names.length;
  const frames = Math.max(...data.motions.map((m) => m.frames));

  const app = document.getElementById('motionopt-app') || document.body;
  const view = element('div', { id: 'mo-view' });
  const side = element('div', { id: 'mo-side' });
  app.appendChild(element('div', { id: 'mo-root' }, [view, side]));

  side.appendChild(element('h1', { text: data.title }));
  const playButton = element('button', { id: 'mo-play', text: 'Play' });
  const slider = element('input', { id: 'mo-frame', type: 'range', min: '0',
                                     max: String(frames - 1), value: '0', step: '1' });
  const label = element('span', { id: 'mo-frame-label' });
  side.appendChild(element('div', { id: 'mo-transport' }, [playButton, slider, label]));

  const legend = element('div', { id: 'mo-legend' });
  side.appendChild(legend);
  const penetrationCanvas = element('canvas', { id: 'mo-penetration' });
  const contactCanvas = element('canvas', { id: 'mo-contacts' });
  side.appendChild(penetrationCanvas);
  side.appendChild(contactCanvas);
  const lossCanvas = element('canvas', { id: 'mo-loss' });
  if (data.loss) side.appendChild(lossCanvas);
  const status = element('div', { id: 'mo-status' });
  side.appendChild(status);

  let scene = null;
  try {
    scene = new MotionScene(view, data);
  } catch (error) {
    view.appendChild(element('div', { id: 'mo-error',
                                      text: `3D view unavailable (WebGL): ${error.message}` }));
  }

  data.motions.forEach((motion, i) => {
    const box = element('input', { type: 'checkbox', checked: '' });
    box.addEventListener('change', () => scene && scene.setVisible(i, box.checked));
    legend.appendChild(element('label', {}, [
      box, element('span', { class: 'mo-swatch', style: `background:${motion.color}` }),
      document.createTextNode(`${motion.label} (${motion.frames} frames)  `)]));
  });

  const penetration = data.motions.map((m) => maxPenetrationPerFrame(m, bodies));
  const contacts = data.motions.map((m) => contactsPerFrame(m, bodies, data.contact_threshold));

  const state = { frame: 0, playing: false, last: 0, accumulated: 0, renders: 0 };
  function setFrame(i) {
    const f = Math.min(Math.max(Math.round(Number(i)) || 0, 0), frames - 1);
    state.frame = f;
    slider.value = String(f);
    label.textContent = `${f + 1} / ${frames}  (${(f / data.fps).toFixed(2)} s)`;
    if (scene) { scene.setFrame(f); state.renders += 1; }
    const penSeries = [], contactSeries = [];
    const lines = [];
    data.motions.forEach((m, k) => {
      const g = Math.min(f, m.frames - 1);
      if (penetration[k]) {
        penSeries.push({ label: m.label, color: m.color, values: penetration[k] });
        let deepest = 0, which = -1;
        for (let b = 0; b < bodies; ++b) {
          const d = m.penetration[g * bodies + b];
          if (d > deepest) { deepest = d; which = b; }
        }
        lines.push(`${m.label}: penetration ${(100 * deepest).toFixed(1)} cm` +
                   (which >= 0 ? ` (${data.body_names[which]})` : ''));
      }
      if (contacts[k]) {
        contactSeries.push({ label: m.label, color: m.color, values: contacts[k] });
        const names = data.body_names.filter((_, b) =>
          m.contacts[g * bodies + b] >= data.contact_threshold);
        lines.push(`${m.label}: contacts ${names.length ? names.join(', ') : 'none'}`);
      }
    });
    if (penSeries.length) {
      drawFramePlot(penetrationCanvas, 'max penetration', 'm', penSeries, f);
    } else {
      penetrationCanvas.style.display = 'none';
    }
    if (contactSeries.length) {
      drawFramePlot(contactCanvas, 'bodies in contact', 'count', contactSeries, f);
    } else {
      contactCanvas.style.display = 'none';
    }
    status.textContent = lines.join('\n');
    window.motionopt.frame = f;
  }

  function tick(now) {
    if (!state.playing) return;
    state.accumulated += (now - state.last) / 1000;
    state.last = now;
    const step = Math.floor(state.accumulated * data.fps);
    if (step > 0) {
      state.accumulated -= step / data.fps;
      setFrame((state.frame + step) % frames);
    }
    requestAnimationFrame(tick);
  }
  function play() {
    if (state.playing) return;
    state.playing = true;
    state.last = performance.now();
    state.accumulated = 0;
    playButton.textContent = 'Pause';
    requestAnimationFrame(tick);
  }
  function pause() {
    state.playing = false;
    playButton.textContent = 'Play';
  }
  playButton.addEventListener('click', () => (state.playing ? pause() : play()));
  slider.addEventListener('input', () => { pause(); setFrame(slider.value); });
  window.addEventListener('keydown', (event) => {
    if (event.key === ' ') { event.preventDefault(); state.playing ? pause() : play(); }
    if (event.key === 'ArrowRight') { pause(); setFrame(state.frame + 1); }
    if (event.key === 'ArrowLeft') { pause(); setFrame(state.frame - 1); }
  });

  window.motionopt = {
    frames, bodies, motions: data.motions.length, frame: 0,
    webgl: scene !== null, lossTerms: data.loss ? data.loss.terms.length : 0,
    setFrame, play, pause, renders: () => state.renders,
  };
  if (data.loss) drawLossPlot(lossCanvas, data.loss);
  setFrame(0);
  window.motionopt.ready = true;
}

try {
  main();
} catch (error) {
  document.body.appendChild(element('pre', { id: 'mo-error', text: String(error.stack || error) }));
  window.motionopt = { ready: false, error: String(error) };
}
