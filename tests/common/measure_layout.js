// Loaded by tests/suite/book.rs into a harness page next to the built book: opens every page
// of PAGES in an iframe of a 1280 px wide window (the book's column is then 750 px),
// and writes what it found as JSON into a pre element with id MEASURE.
// - wide: display formulas whose content is wider than their box (scrollWidth >
//   clientWidth; the box has overflow-x: auto) or whose box is wider than the column;
// - bad_scripts: msup/msub/msubsup elements without exactly one base and their scripts,
//   or whose base is a space (what a misplaced operator name gives);
// - operator_powers: the width of every operator-name base (cos, sin, ...) of a script;
// - figures: every robot figure (svg.dynbook-robot): its size, its margins to the column,
//   the pairs of its labels whose rendered boxes (getBBox, the real font) overlap by more
//   than 1 px, and the labels outside its viewBox.
(async () => {
  const out = { pages: 0, formulas: 0, max_width: 0, column: 0, wide: [], bad_scripts: [], operator_powers: [], figures: [] };
  for (const p of PAGES) {
    const f = document.createElement('iframe');
    f.style.width = '1280px';
    f.style.height = '1000px';
    await new Promise((r) => { f.onload = r; f.src = p; document.body.appendChild(f); });
    const d = f.contentDocument;
    if (d.fonts) { await d.fonts.ready; }
    out.pages++;
    const main = d.querySelector('main');
    const column = main ? main.clientWidth : 0;
    out.column = Math.max(out.column, column);
    d.querySelectorAll('math[display="block"]').forEach((m, i) => {
      out.formulas++;
      const w = m.scrollWidth;
      out.max_width = Math.max(out.max_width, w);
      if (w > m.clientWidth + 1 || m.clientWidth > column + 1) {
        out.wide.push({ page: p, index: i, width: w, column: column, text: m.textContent.slice(0, 60) });
      }
    });
    d.querySelectorAll('msup, msub, msubsup').forEach((s) => {
      const want = s.localName === 'msubsup' ? 3 : 2;
      const base = s.firstElementChild;
      if (s.children.length !== want || (base && base.localName === 'mspace')) {
        out.bad_scripts.push({ page: p, text: s.textContent.slice(0, 40), children: s.children.length });
      } else if (base.localName === 'mi' && base.textContent.length > 1 && /^[a-z]+$/.test(base.textContent)) {
        out.operator_powers.push({ page: p, base: base.textContent, width: base.getBoundingClientRect().width });
      }
    });
    const col = main ? main.getBoundingClientRect() : { left: 0, right: 0 };
    d.querySelectorAll('svg.dynbook-robot').forEach((s, i) => {
      const r = s.getBoundingClientRect();
      const vb = s.viewBox.baseVal;
      const boxes = [...s.querySelectorAll('text')].map((t) => {
        const b = t.getBBox();
        return { id: t.id, x: b.x, y: b.y, w: b.width, h: b.height };
      });
      const overlaps = [];
      for (let a = 0; a < boxes.length; a++) {
        for (let b = a + 1; b < boxes.length; b++) {
          const p = boxes[a], q = boxes[b];
          if (p.x + 1 < q.x + q.w && q.x + 1 < p.x + p.w && p.y + 1 < q.y + q.h && q.y + 1 < p.y + p.h) {
            overlaps.push([p.id, q.id]);
          }
        }
      }
      const outside = boxes.filter((t) => t.x < vb.x - 0.5 || t.y < vb.y - 0.5
        || t.x + t.w > vb.x + vb.width + 0.5 || t.y + t.h > vb.y + vb.height + 0.5).map((t) => t.id);
      out.figures.push({ page: p, index: i, width: r.width, height: r.height, left: r.left - col.left,
        right: col.right - r.right, labels: boxes.length, overlaps, outside });
    });
    f.remove();
  }
  const pre = document.createElement('pre');
  pre.id = 'MEASURE';
  pre.textContent = JSON.stringify(out);
  document.body.appendChild(pre);
})();
