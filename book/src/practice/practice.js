// dynbook practice pages: checks answers in the browser, offline.
//
// The page embeds, per answer slot, the key's values at the random points of
// `dynbook grade` (never the key's formula). This script parses an answer with the
// grammar of `dynbook expr` (src/symbolic/parse.rs), evaluates it at the same points and
// accepts it when |answer - key| <= tol * scale at every point, as the grader does.
//
//   expr    := term (('+' | '-') term)*
//   term    := unary (('*' | '/') unary)*        division only by a nonzero constant
//   unary   := ('-' | '+') unary | power
//   power   := primary ('^' integer)?            0 <= integer <= 64
//   primary := number | symbol | ('sin' | 'cos') '(' angle ')' | '(' expr ')'
//   angle   := sum of k*q_i (k integer, |k| <= 64) and r*pi, r a multiple of 1/2
//
// Test hook (used by tests/suite/practice.rs): a location hash `#dynbook-test=<JSON>` with
// a list of {slot, values: [[text]]} types each answer into the slot's boxes, fires
// `input` events and writes the verdicts and check times into <pre id="dynbook-test-results">.
(function () {
  "use strict";
  var MAX_DEPTH = 200, MAX_EXPONENT = 64, MAX_MULTIPLE = 64, MAX_JOINT = 1 << 20;

  function ParseError(column, expected) {
    this.column = column;
    this.expected = expected;
  }

  // ---------------------------------------------------------------- lexer
  function lex(src) {
    var ch = Array.from(src), toks = [], i = 0, digit = /[0-9]/, ident = /[A-Za-z0-9_]/;
    while (i < ch.length) {
      var c = ch[i], col = i + 1;
      if (/\s/.test(c)) { i++; continue; }
      if (digit.test(c) || (c === "." && i + 1 < ch.length && digit.test(ch[i + 1]))) {
        var start = i;
        while (i < ch.length && digit.test(ch[i])) i++;
        if (i < ch.length && ch[i] === ".") { i++; while (i < ch.length && digit.test(ch[i])) i++; }
        var expBody = "";
        if (i < ch.length && (ch[i] === "e" || ch[i] === "E")) {
          var j = i + 1;
          if (j < ch.length && (ch[j] === "+" || ch[j] === "-")) j++;
          if (j < ch.length && digit.test(ch[j])) {
            var b = j;
            i = j;
            while (i < ch.length && digit.test(ch[i])) i++;
            expBody = ch.slice(b, i).join("");
          }
        }
        var text = ch.slice(start, i).join("");
        var mant = text.split(/[eE]/)[0];
        if (mant.replace(".", "").length === 0 || expBody.length > 6 || (expBody && parseInt(expBody, 10) > 1000)) {
          throw new ParseError(col, "a number with a decimal exponent of at most 1000");
        }
        toks.push({ t: "num", v: parseFloat(text), text: text, col: col });
      } else if (/[A-Za-z_]/.test(c)) {
        var s0 = i;
        while (i < ch.length && ident.test(ch[i])) i++;
        toks.push({ t: "id", v: ch.slice(s0, i).join(""), col: col });
      } else if ("+-*/^()".indexOf(c) >= 0) {
        toks.push({ t: "op", v: c, col: col });
        i++;
      } else {
        throw new ParseError(col, "a number, symbol, operator or parenthesis");
      }
    }
    toks.push({ t: "end", col: ch.length + 1 });
    return toks;
  }

  // ---------------------------------------------------------------- parser
  // Nodes: {k:"num",v} {k:"sym",s:"q"|"qd"|"qdd"|"p",i,name} {k:"pi"}
  // {k:"add",a,b,neg} {k:"mul",a,b} {k:"div",a,b} {k:"neg",a} {k:"pow",a,n}
  // {k:"trig",cos,a}
  function jointName(s) {
    var m = /^(qdd|qd|q)([0-9]+)$/.exec(s);
    if (!m) return null;
    var i = parseInt(m[2], 10);
    return { s: m[1], i: i, ok: i >= 1 && i <= MAX_JOINT && m[2].length < 10 };
  }

  function hasSymbols(n) {
    switch (n.k) {
      case "num": return false;
      case "pi": return false;
      case "sym": return true;
      case "neg": case "pow": case "trig": return hasSymbols(n.a);
      default: return hasSymbols(n.a) || hasSymbols(n.b);
    }
  }

  // The linear form {q: {i: k}, pi, c} of an angle, or null.
  function linear(n) {
    switch (n.k) {
      case "num": return { q: {}, pi: 0, c: n.v };
      case "pi": return { q: {}, pi: 1, c: 0 };
      case "sym":
        if (n.s === "q") { var q = {}; q[n.i] = 1; return { q: q, pi: 0, c: 0 }; }
        return null;
      case "neg": return scale(linear(n.a), -1);
      case "add": {
        var a = linear(n.a), b = linear(n.b);
        if (!a || !b) return null;
        return addLin(a, scale(b, n.neg ? -1 : 1));
      }
      case "mul": {
        var x = linear(n.a), y = linear(n.b);
        if (!x || !y) return null;
        if (isConst(x)) return scale(y, x.c);
        if (isConst(y)) return scale(x, y.c);
        return null;
      }
      case "div": {
        var u = linear(n.a);
        return u ? scale(u, 1 / evaluate(n.b, null)) : null;
      }
      case "pow": {
        if (n.n === 0) return { q: {}, pi: 0, c: 1 };
        var w = linear(n.a);
        if (!w) return null;
        if (n.n === 1) return w;
        return isConst(w) ? { q: {}, pi: 0, c: Math.pow(w.c, n.n) } : null;
      }
      default: return null;
    }
  }
  function isConst(l) { return l.pi === 0 && Object.keys(l.q).every(function (k) { return l.q[k] === 0; }); }
  function scale(l, f) {
    if (!l) return null;
    var q = {};
    Object.keys(l.q).forEach(function (k) { q[k] = l.q[k] * f; });
    return { q: q, pi: l.pi * f, c: l.c * f };
  }
  function addLin(a, b) {
    var q = {};
    Object.keys(a.q).forEach(function (k) { q[k] = a.q[k]; });
    Object.keys(b.q).forEach(function (k) { q[k] = (q[k] || 0) + b.q[k]; });
    return { q: q, pi: a.pi + b.pi, c: a.c + b.c };
  }
  function nearInt(x) { return Math.abs(x - Math.round(x)) < 1e-9; }
  function validAngle(l) {
    if (!l || Math.abs(l.c) > 1e-12) return false;
    var keys = Object.keys(l.q);
    for (var j = 0; j < keys.length; j++) {
      var k = l.q[keys[j]];
      if (Math.abs(k) < 1e-12) continue;
      if (!nearInt(k) || Math.abs(Math.round(k)) > MAX_MULTIPLE) return false;
    }
    return nearInt(2 * l.pi);
  }

  function parse(src) {
    var toks = lex(src), pos = 0, depth = 0, inAngle = false;
    function peek() { return toks[pos]; }
    function col() { return toks[pos].col; }
    function isOp(c) { return toks[pos].t === "op" && toks[pos].v === c; }
    function eat(c) { if (isOp(c)) { pos++; return true; } return false; }
    function fail(expected, column) { throw new ParseError(column || col(), expected); }
    function enter() { depth++; if (depth > MAX_DEPTH) fail("at most 200 nested operations"); }
    function expr() {
      enter();
      var acc = term();
      for (;;) {
        var neg;
        if (eat("+")) neg = false; else if (eat("-")) neg = true; else break;
        acc = { k: "add", a: acc, b: term(), neg: neg };
      }
      depth--;
      return acc;
    }
    function term() {
      var acc = unary();
      for (;;) {
        if (eat("*")) {
          acc = { k: "mul", a: acc, b: unary() };
        } else if (isOp("/")) {
          pos++;
          var c = col(), d = unary();
          var dv = evaluate(d, null);
          if (hasSymbols(d) || !isFinite(dv) || Math.abs(dv) < 1e-12) {
            fail("a nonzero constant divisor", c);
          }
          acc = { k: "div", a: acc, b: d };
        } else {
          return acc;
        }
      }
    }
    function unary() {
      enter();
      var e;
      if (eat("-")) e = { k: "neg", a: unary() };
      else if (eat("+")) e = unary();
      else e = power();
      depth--;
      return e;
    }
    function power() {
      var base = primary();
      if (!eat("^")) return base;
      var t = peek(), expected = "an integer exponent from 0 to 64";
      if (t.t === "num" && Number.isInteger(t.v) && t.v >= 0 && t.v <= MAX_EXPONENT) {
        pos++;
        return { k: "pow", a: base, n: t.v };
      }
      return fail(expected);
    }
    function primary() {
      var t = peek(), c = col();
      if (t.t === "num") { pos++; return { k: "num", v: t.v }; }
      if (t.t === "op" && t.v === "(") {
        pos++;
        var e = expr();
        if (!eat(")")) fail("')'");
        return e;
      }
      if (t.t === "id") {
        pos++;
        var name = t.v;
        if (name === "sin" || name === "cos") return trig(name === "cos");
        if (name === "pi") {
          if (inAngle) return { k: "pi" };
          fail("a number, symbol or '(' (pi is allowed only inside sin and cos)", c);
        }
        var j = jointName(name);
        if (j) {
          if (!j.ok) fail("a joint index from 1 to 1048576", c);
          return { k: "sym", s: j.s, i: j.i, name: name };
        }
        return { k: "sym", s: "p", name: name };
      }
      return fail("a number, symbol or '('");
    }
    function trig(cos) {
      if (!eat("(")) fail("'(' after sin or cos");
      var c = col(), saved = inAngle;
      inAngle = true;
      var arg;
      try { arg = expr(); } finally { inAngle = saved; }
      if (!eat(")")) fail("')'");
      if (!validAngle(linear(arg))) {
        fail("an angle: integer multiples of joint angles q_i (at most 64) plus a multiple of pi/2", c);
      }
      return { k: "trig", cos: cos, a: arg };
    }
    var e = expr();
    if (peek().t !== "end") fail("an operator or the end of the expression");
    return e;
  }

  // ---------------------------------------------------------------- evaluation
  // `pt` is {q: [..], qd: [..], params: [[name, value], ..]} or null (constants only).
  function evaluate(n, pt) {
    switch (n.k) {
      case "num": return n.v;
      case "pi": return Math.PI;
      case "sym": {
        if (!pt) return NaN;
        if (n.s === "q") return pt.q[n.i - 1];
        if (n.s === "qd") return pt.qd[n.i - 1];
        if (n.s === "qdd") return NaN;
        for (var j = 0; j < pt.params.length; j++) if (pt.params[j][0] === n.name) return pt.params[j][1];
        return NaN;
      }
      case "neg": return -evaluate(n.a, pt);
      case "add": return n.neg ? evaluate(n.a, pt) - evaluate(n.b, pt) : evaluate(n.a, pt) + evaluate(n.b, pt);
      case "mul": return evaluate(n.a, pt) * evaluate(n.b, pt);
      case "div": return evaluate(n.a, pt) / evaluate(n.b, pt);
      case "pow": return Math.pow(evaluate(n.a, pt), n.n);
      case "trig": return n.cos ? Math.cos(evaluate(n.a, pt)) : Math.sin(evaluate(n.a, pt));
    }
    return NaN;
  }

  function symbolsOf(n, out) {
    if (n.k === "sym") out.push(n);
    if (n.a) symbolsOf(n.a, out);
    if (n.b) symbolsOf(n.b, out);
    return out;
  }

  // The verdict of one expression entry: {v: "correct"|"wrong"|"did-not-parse", msg, ast}.
  function checkEntry(slot, index, text) {
    var ast;
    try { ast = parse(text); } catch (e) {
      if (e instanceof ParseError) return { v: "did-not-parse", msg: "column " + e.column + ": expected " + e.expected };
      throw e;
    }
    var syms = symbolsOf(ast, []);
    for (var j = 0; j < syms.length; j++) {
      var s = syms[j], ok;
      if (s.s === "p") ok = slot.symbols.indexOf(s.name) >= 0;
      else if (s.s === "qdd") ok = false;
      else ok = slot.dof > 0 && s.i <= slot.dof;
      if (!ok) return { v: "wrong", msg: "unexpected symbol " + s.name, ast: ast };
    }
    var vals = slot.values[index], scales = slot.scales[index];
    for (var k = 0; k < slot.points.length; k++) {
      var a = vals[k], b = evaluate(ast, slot.points[k]);
      if (a === null || !isFinite(b) || !(Math.abs(a - b) <= slot.tol * scales[k])) {
        return { v: "wrong", msg: "not equal to the key", ast: ast };
      }
    }
    return { v: "correct", msg: "", ast: ast };
  }

  function checkNumber(slot, text) {
    var ast;
    try { ast = parse(text); } catch (e) {
      if (e instanceof ParseError) return { v: "did-not-parse", msg: "column " + e.column + ": expected " + e.expected };
      throw e;
    }
    var x = evaluate(ast, null);
    if (!isFinite(x)) return { v: "wrong", msg: "expected a number", ast: ast };
    if (Math.abs(x - slot.value) <= slot.tol) return { v: "correct", msg: "", ast: ast };
    return { v: "wrong", msg: "not within " + slot.tol.toPrecision(3) + " of the key", ast: ast };
  }

  function checkChoice(slot, text) {
    var a = text.trim().toLowerCase();
    if (a === slot.answer) return { v: "correct", msg: "" };
    if (slot.options.indexOf(a) >= 0) return { v: "wrong", msg: "" };
    return { v: "did-not-parse", msg: "expected one of " + slot.options.join(", ") };
  }

  function checkJoints(slot, text) {
    var items = text.split(",").map(function (x) { return x.trim(); }).filter(function (x) { return x; });
    var set = [];
    for (var j = 0; j < items.length; j++) {
      if (items[j].toLowerCase() === "none") continue;
      var m = /^q([0-9]+)$/.exec(items[j]);
      if (!m) return { v: "did-not-parse", msg: "'" + items[j] + "' is not a joint variable q<i>" };
      var i = parseInt(m[1], 10);
      if (set.indexOf(i) < 0) set.push(i);
    }
    var want = slot.answer === "none" ? [] : slot.answer.split(",").map(function (x) { return parseInt(x.trim().slice(1), 10); });
    var same = set.length === want.length && want.every(function (i) { return set.indexOf(i) >= 0; });
    return { v: same ? "correct" : "wrong", msg: "" };
  }

  // ---------------------------------------------------------------- MathML preview
  var NS = "http://www.w3.org/1998/Math/MathML";
  function el(tag, kids, text) {
    var e = document.createElementNS(NS, tag);
    if (text !== undefined) e.textContent = text;
    (kids || []).forEach(function (k) { e.appendChild(k); });
    return e;
  }
  function row(kids) { return el("mrow", kids); }
  function mo(t) { return el("mo", [], t); }
  function ident(name) {
    var j = jointName(name);
    if (j) {
      var base = el("mi", [], "q");
      if (j.s === "qd") base = el("mover", [base, mo("\u02d9")]);
      if (j.s === "qdd") base = el("mover", [base, mo("\u00a8")]);
      return el("msub", [base, el("mn", [], String(j.i))]);
    }
    var u = name.indexOf("_"), b, sub;
    if (u > 0) { b = name.slice(0, u); sub = name.slice(u + 1); }
    else { var m = /^([A-Za-z]+)([0-9]+)$/.exec(name); if (m) { b = m[1]; sub = m[2]; } }
    if (!sub) return el("mi", [], name);
    // I_c1yy: the index of the body, then the axes (I_{c1,yy}).
    var ax = /^(c[0-9]+)([xyz]{2})$/.exec(sub);
    if (ax) sub = ax[1] + "," + ax[2];
    return el("msub", [el("mi", [], b), el("mi", [], sub)]);
  }
  var PREC = { add: 1, neg: 2, mul: 3, div: 3, pow: 4 };
  function prec(n) { return PREC[n.k] || 5; }
  function paren(m) { return row([mo("("), m, mo(")")]); }
  function math(n, minPrec) {
    var m;
    switch (n.k) {
      case "num": m = el("mn", [], String(n.v)); break;
      case "pi": m = el("mi", [], "\u03c0"); break;
      case "sym": m = ident(n.name); break;
      case "neg": m = row([mo("\u2212"), math(n.a, 3)]); break;
      case "add": m = row([math(n.a, 1), mo(n.neg ? "\u2212" : "+"), math(n.b, 2)]); break;
      case "mul": m = row([math(n.a, 3), mo(n.a.k === "num" && n.b.k === "num" ? "\u00b7" : "\u2062"), math(n.b, 4)]); break;
      case "div": m = el("mfrac", [math(n.a, 0), math(n.b, 0)]); break;
      case "pow": m = el("msup", [math(n.a, 5), el("mn", [], String(n.n))]); break;
      case "trig": m = row([el("mi", [], n.cos ? "cos" : "sin"), mo("\u2061"), paren(math(n.a, 0))]); break;
    }
    return prec(n) < minPrec ? paren(m) : m;
  }

  // ---------------------------------------------------------------- the page
  var slots = {};

  // Slots of every practice block of the page, by "block/slot id".
  function slotKey(box) {
    return (box.getAttribute("data-practice") || "0") + "/" + box.getAttribute("data-slot");
  }

  function checkSlot(box) {
    var slot = slots[slotKey(box)];
    var inputs = box.querySelectorAll("input");
    var preview = box.querySelector(".dynbook-preview"), verdict = box.querySelector(".dynbook-verdict");
    var results = [], anyEmpty = false, rows = [];
    for (var j = 0; j < inputs.length; j++) {
      var inp = inputs[j], text = inp.value, r = +inp.getAttribute("data-r"), c = +inp.getAttribute("data-c");
      var res;
      if (text.trim() === "") { anyEmpty = true; res = { v: "missing", msg: "" }; }
      else if (slot.type === "expr" || slot.type === "matrix") res = checkEntry(slot, r * slot.cols + c, text);
      else if (slot.type === "number") res = checkNumber(slot, text);
      else if (slot.type === "choice") res = checkChoice(slot, text);
      else if (slot.type === "joints") res = checkJoints(slot, text);
      else throw new Error("dynbook practice: unknown answer type " + slot.type);
      res.r = r; res.c = c;
      inp.className = res.v === "correct" || res.v === "missing" ? "" : res.v;
      results.push(res);
      if (!rows[r]) rows[r] = [];
      rows[r][c] = res.ast ? math(res.ast, 0) : el("mi", [], "\u2026");
    }
    // The parsed formula as math (a matrix as a table).
    while (preview.firstChild) preview.removeChild(preview.firstChild);
    if (results.some(function (x) { return x.ast; })) {
      var body = rows.length === 1 && rows[0].length === 1 ? rows[0][0]
        : row([mo("("), el("mtable", rows.map(function (rw) { return el("mtr", rw.map(function (x) { return el("mtd", [x]); })); })), mo(")")]);
      preview.appendChild(el("math", [body]));
    }
    var label = function (x) { return slot.type === "matrix" ? "(" + (x.r + 1) + "," + (x.c + 1) + ")" : ""; };
    var bad = results.filter(function (x) { return x.v === "did-not-parse"; });
    var wrong = results.filter(function (x) { return x.v === "wrong"; });
    var v, msg;
    if (bad.length) {
      v = "did-not-parse";
      msg = "does not parse" + (label(bad[0]) ? ": entry " + label(bad[0]) : "") + (bad[0].msg ? ", " + bad[0].msg : "");
    } else if (wrong.length) {
      v = "wrong";
      msg = "not equal" + (slot.type === "matrix" ? ": entr" + (wrong.length > 1 ? "ies " : "y ") + wrong.map(label).join(", ") : "") + (wrong[0].msg && wrong[0].msg !== "not equal to the key" ? " (" + wrong[0].msg + ")" : "");
    } else if (anyEmpty) {
      v = "missing";
      msg = results.length > 1 && results.some(function (x) { return x.v !== "missing"; }) ? "so far correct; fill in every entry" : "";
    } else {
      v = "correct";
      msg = "correct";
    }
    box.setAttribute("data-verdict", v);
    verdict.textContent = msg;
    return v;
  }

  function runTests(cases) {
    var out = [];
    cases.forEach(function (tc) {
      var box = document.querySelector('.dynbook-slot[data-slot="' + tc.slot + '"]');
      if (!box) { out.push({ slot: tc.slot, verdict: "no-such-slot" }); return; }
      var inputs = box.querySelectorAll("input");
      for (var j = 0; j < inputs.length; j++) {
        var r = +inputs[j].getAttribute("data-r"), c = +inputs[j].getAttribute("data-c");
        inputs[j].value = (tc.values[r] && tc.values[r][c] !== undefined) ? tc.values[r][c] : "";
      }
      // The time of a check: the first, and the best of three.
      var times = [];
      for (var k = 0; k < 3; k++) {
        var t0 = performance.now();
        inputs[inputs.length - 1].dispatchEvent(new Event("input", { bubbles: true }));
        times.push(performance.now() - t0);
      }
      out.push({ slot: tc.slot, verdict: box.getAttribute("data-verdict"), message: box.querySelector(".dynbook-verdict").textContent, ms: Math.min.apply(null, times), first: times[0], math: box.querySelector(".dynbook-preview").innerHTML.length > 0 });
    });
    var pre = document.createElement("pre");
    pre.id = "dynbook-test-results";
    pre.textContent = JSON.stringify(out);
    document.body.appendChild(pre);
  }

  function init() {
    // Two practice directives in one chapter load this script twice: set up once.
    if (window.dynbookPracticeReady) return;
    window.dynbookPracticeReady = true;
    var blocks = document.querySelectorAll("script.dynbook-practice-data");
    if (!blocks.length) return;
    for (var b = 0; b < blocks.length; b++) {
      var block = blocks[b].getAttribute("data-practice") || "0";
      JSON.parse(blocks[b].textContent).forEach(function (s) { slots[block + "/" + s.id] = s; });
    }
    var boxes = document.querySelectorAll(".dynbook-slot");
    for (var j = 0; j < boxes.length; j++) {
      (function (box) {
        if (!slots[slotKey(box)]) return;
        box.addEventListener("input", function () { checkSlot(box); });
      })(boxes[j]);
    }
    var h = location.hash;
    if (h.indexOf("#dynbook-test=") === 0) runTests(JSON.parse(decodeURIComponent(h.slice(14))));
  }

  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", init);
  else init();
})();
