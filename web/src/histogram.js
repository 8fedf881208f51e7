// Angle histograms as SVG (degrees, with the paper's 30 and 120 degree
// marks) and the Table 1 row as cells: pure functions returning text.

// Sums `counts` (bins of `width` degrees each, from 0) into bins of `factor`
// times that width.
export function rebin(counts, factor) {
  const out = new Array(Math.ceil(counts.length / factor)).fill(0);
  counts.forEach((c, i) => { out[Math.floor(i / factor)] += c; });
  return out;
}

// Percentage of the counts in bins entirely below `degrees` (1-degree bins).
export function percentBelow(counts, degrees) {
  const total = counts.reduce((a, b) => a + b, 0);
  const below = counts.slice(0, degrees).reduce((a, b) => a + b, 0);
  return total === 0 ? 0 : (100 * below) / total;
}

const escapeXml = (s) => String(s).replace(/[<>&"]/g, (c) => ({ '<': '&lt;', '>': '&gt;', '&': '&amp;', '"': '&quot;' })[c]);

// One histogram: `counts` in 1-degree bins over [0, 180), drawn in 2-degree
// bars; vertical marks at 30 and 120 degrees.
export function histogramSvg(counts, { title = '', width = 360, height = 150, color = '#4a7ab5' } = {}) {
  const bars = rebin(counts, 2);
  const left = 34, bottom = 22, top = 18;
  const plotW = width - left - 8, plotH = height - bottom - top;
  const peak = Math.max(1, ...bars);
  const x = (deg) => left + (deg / 180) * plotW;
  const parts = [`<svg xmlns="http://www.w3.org/2000/svg" class="hist" width="${width}" height="${height}" viewBox="0 0 ${width} ${height}">`,
    `<text x="${left}" y="12" font-size="11">${escapeXml(title)}</text>`];
  bars.forEach((c, i) => {
    if (c === 0) return;
    const h = (c / peak) * plotH;
    parts.push(`<rect class="bar" x="${x(2 * i).toFixed(1)}" y="${(top + plotH - h).toFixed(1)}" width="${(plotW / bars.length).toFixed(2)}" height="${h.toFixed(1)}" fill="${color}"/>`);
  });
  for (const deg of [30, 120]) {
    parts.push(`<line class="mark" x1="${x(deg)}" y1="${top}" x2="${x(deg)}" y2="${top + plotH}" stroke="#c00" stroke-dasharray="3,2"/>`);
    parts.push(`<text x="${x(deg) + 2}" y="${top + 9}" font-size="9" fill="#c00">${deg}°</text>`);
  }
  parts.push(`<line x1="${left}" y1="${top + plotH}" x2="${left + plotW}" y2="${top + plotH}" stroke="#333"/>`);
  for (const deg of [0, 60, 90, 180])
    parts.push(`<text x="${x(deg) - (deg === 180 ? 16 : 6)}" y="${height - 6}" font-size="9">${deg}°</text>`);
  parts.push('</svg>');
  return parts.join('');
}

// A Markdown table (header, separator, rows) -> {header: [...], rows: [[...]]}.
export function parseMarkdownTable(text) {
  const cells = (line) => line.trim().replace(/^\|/, '').replace(/\|$/, '').split('|').map((c) => c.trim());
  const lines = text.split('\n').filter((l) => l.trim().startsWith('|'));
  if (lines.length < 2) return { header: [], rows: [] };
  return { header: cells(lines[0]), rows: lines.slice(2).map(cells) };
}

export { escapeXml };
