// Small 2D canvas line plots: per-frame series with a cursor, and the loss curve.

const PALETTE = ['#222222', '#d62728', '#1f77b4', '#2ca02c', '#9467bd', '#8c564b',
                 '#e377c2', '#7f7f7f', '#bcbd22', '#17becf'];

function setupCanvas(canvas) {
  const ratio = window.devicePixelRatio || 1;
  const width = canvas.clientWidth, height = canvas.clientHeight;
  canvas.width = Math.round(width * ratio);
  canvas.height = Math.round(height * ratio);
  const ctx = canvas.getContext('2d');
  ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
  ctx.clearRect(0, 0, width, height);
  ctx.font = '11px sans-serif';
  return { ctx, width, height };
}

function formatNumber(v) {
  if (v === 0) return '0';
  const a = Math.abs(v);
  if (a >= 1e4 || a < 1e-3) return v.toExponential(1);
  return v.toPrecision(3).replace(/\.?0+$/, '');
}

// series: [{label, color, values (array)}]; x is the index. cursor: index or -1.
export function drawFramePlot(canvas, title, unit, series, cursor) {
  const { ctx, width, height } = setupCanvas(canvas);
  const left = 44, right = 8, top = 16, bottom = 18;
  let xmax = 1, ymax = 0;
  for (const s of series) {
    xmax = Math.max(xmax, s.values.length - 1);
    for (const v of s.values) ymax = Math.max(ymax, v);
  }
  if (ymax <= 0) ymax = 1e-3;
  const X = (i) => left + (width - left - right) * i / xmax;
  const Y = (v) => top + (height - top - bottom) * (1 - v / ymax);
  ctx.strokeStyle = '#bbb';
  ctx.strokeRect(left, top, width - left - right, height - top - bottom);
  ctx.fillStyle = '#333';
  ctx.fillText(`${title} (${unit})`, left, 11);
  ctx.fillText(formatNumber(ymax), 2, top + 8);
  ctx.fillText('0', 2, height - bottom);
  ctx.fillText('frame', width - right - 30, height - 4);
  for (const s of series) {
    ctx.strokeStyle = s.color;
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    s.values.forEach((v, i) => (i ? ctx.lineTo(X(i), Y(v)) : ctx.moveTo(X(i), Y(v))));
    ctx.stroke();
  }
  if (cursor >= 0) {
    ctx.strokeStyle = '#000';
    ctx.lineWidth = 1;
    ctx.beginPath();
    ctx.moveTo(X(cursor), top);
    ctx.lineTo(X(cursor), height - bottom);
    ctx.stroke();
  }
}

// loss: {terms, iterations, values[k][i] (null where absent)}; log-scale y.
export function drawLossPlot(canvas, loss) {
  const { ctx, width, height } = setupCanvas(canvas);
  const left = 44, right = 110, top = 16, bottom = 18;
  ctx.fillStyle = '#333';
  ctx.fillText('loss (log scale) vs iteration', left, 11);
  const iterations = loss.iterations;
  let lo = Infinity, hi = -Infinity;
  for (const row of loss.values) {
    for (const v of row) if (v !== null && v > 0) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
  }
  if (!isFinite(lo) || iterations.length === 0) {
    ctx.fillText('no positive loss values logged', left, height / 2);
    return;
  }
  const llo = Math.floor(Math.log10(lo)), lhi = Math.max(llo + 1, Math.ceil(Math.log10(hi)));
  const x0 = iterations[0], x1 = Math.max(iterations[iterations.length - 1], x0 + 1);
  const X = (x) => left + (width - left - right) * (x - x0) / (x1 - x0);
  const Y = (v) => top + (height - top - bottom) * (1 - (Math.log10(v) - llo) / (lhi - llo));
  ctx.strokeStyle = '#bbb';
  ctx.strokeRect(left, top, width - left - right, height - top - bottom);
  ctx.fillText(`1e${lhi}`, 2, top + 8);
  ctx.fillText(`1e${llo}`, 2, height - bottom);
  ctx.fillText(String(x0), left, height - 4);
  ctx.fillText(String(x1), width - right - 20, height - 4);
  loss.terms.forEach((term, k) => {
    const color = PALETTE[k % PALETTE.length];
    ctx.strokeStyle = color;
    ctx.lineWidth = term === 'TOTAL' ? 2.5 : 1.2;
    ctx.beginPath();
    let pen = false;
    loss.values[k].forEach((v, i) => {
      if (v === null || !(v > 0)) { pen = false; return; }
      const x = X(iterations[i]), y = Y(v);
      if (pen) ctx.lineTo(x, y); else ctx.moveTo(x, y);
      pen = true;
    });
    ctx.stroke();
    ctx.fillStyle = color;
    ctx.fillText(term, width - right + 6, top + 10 + 12 * k);
  });
}
