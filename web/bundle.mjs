// A minimal linker for ES modules of a known shape, so that the report page
// can carry its viewer in one inline <script> (no network, no module loader).
// Each module becomes a function scope returning its exports; an import
// becomes a destructuring of the module it names. Only these forms are
// accepted, one statement per line:
//   import { a, b as c } from './x.js';     import * as NS from 'x';
//   export { a, b as c };                    export { a, b } from './x.js';
//   export function f / export const x / export class C / export let x
// Anything else that looks like module syntax (import.meta, dynamic import,
// export default, a multi-line import) fails the build instead of the page.

import { readFileSync } from 'node:fs';
import path from 'node:path';

const IMPORT_NAMED = /^import\s*\{([^}]*)\}\s*from\s*['"]([^'"]+)['"];?\s*$/;
const IMPORT_STAR = /^import\s*\*\s*as\s+(\w+)\s+from\s*['"]([^'"]+)['"];?\s*$/;
const EXPORT_LIST = /^export\s*\{([^}]*)\}\s*(?:from\s*['"]([^'"]+)['"])?;?\s*$/;
const EXPORT_DECL = /^export\s+(async\s+function\*?|function\*?|const|let|var|class)\s+(\w+)/;

// "a, b as c" -> [['a', 'a'], ['b', 'c']] (local name, exported or imported-as name).
export function parseSpecifiers(list) {
  return list
    .split(',')
    .map((s) => s.trim())
    .filter((s) => s.length > 0)
    .map((s) => {
      const m = /^(\w+)(?:\s+as\s+(\w+))?$/.exec(s);
      if (!m) throw new Error(`bundle: cannot read the specifier '${s}'`);
      return [m[1], m[2] ?? m[1]];
    });
}

// Splits one module's text into its body (module syntax removed), its
// imports and its exports.
export function parseModule(text, name) {
  const imports = [];  // {from, star: NS | null, names: [[imported, local]]}
  const exports = [];  // {local, exported, from | null}
  const body = [];
  for (const line of text.split('\n')) {
    let m;
    if ((m = IMPORT_NAMED.exec(line))) {
      imports.push({ from: m[2], star: null, names: parseSpecifiers(m[1]) });
      body.push('');
    } else if ((m = IMPORT_STAR.exec(line))) {
      imports.push({ from: m[2], star: m[1], names: [] });
      body.push('');
    } else if ((m = EXPORT_LIST.exec(line))) {
      for (const [local, exported] of parseSpecifiers(m[1]))
        exports.push({ local, exported, from: m[2] ?? null });
      body.push('');
    } else if ((m = EXPORT_DECL.exec(line))) {
      exports.push({ local: m[2], exported: m[2], from: null });
      body.push(line.replace(/^export\s+/, ''));
    } else {
      if (/^\s*(import|export)\b/.test(line) || /\bimport\.meta\b/.test(line) ||
          /\bimport\s*\(/.test(line))
        throw new Error(`bundle: ${name}: unsupported module syntax: ${line.slice(0, 120)}`);
      body.push(line);
    }
  }
  return { body: body.join('\n'), imports, exports };
}

// Removes documentation comments laid out the usual way (a line "/**",
// lines that do not close it, a line "*/"), except licence notices: half of
// three.core.js is JSDoc, which the page would parse on every load. A block
// in any other layout is kept as it is.
export function stripDocComments(text) {
  const lines = text.split('\n');
  const out = [];
  for (let i = 0; i < lines.length; ++i) {
    if (/^\s*\/\*\*\s*$/.test(lines[i])) {
      let j = i + 1;
      while (j < lines.length && !lines[j].includes('*/')) ++j;
      const block = lines.slice(i, j + 1);
      if (j < lines.length && /^\s*\*\/\s*$/.test(lines[j]) && !block.some((l) => l.includes('@license'))) {
        i = j;
        continue;
      }
    }
    out.push(lines[i]);
  }
  return out.join('\n');
}

// Bundles the module graph from `entry`; `aliases` maps bare specifiers
// ('three') to files. Returns the text of one classic script.
export function bundle(entry, aliases = {}) {
  const modules = new Map();  // file -> {id, parsed, deps}
  const order = [];
  const resolve = (spec, from) =>
    aliases[spec] ?? (spec.startsWith('.') ? path.resolve(path.dirname(from), spec) : null);
  const visit = (file, stack) => {
    if (modules.has(file)) return;
    if (stack.includes(file)) throw new Error(`bundle: import cycle through ${file}`);
    const parsed = parseModule(stripDocComments(readFileSync(file, 'utf8')), file);
    const deps = [];
    for (const spec of [...parsed.imports.map((i) => i.from),
                        ...parsed.exports.filter((e) => e.from).map((e) => e.from)]) {
      const dep = resolve(spec, file);
      if (!dep) throw new Error(`bundle: ${file}: cannot resolve '${spec}'`);
      deps.push([spec, dep]);
      visit(dep, [...stack, file]);
    }
    modules.set(file, { id: `__m${modules.size}`, parsed, deps: new Map(deps) });
    order.push(file);
  };
  visit(path.resolve(entry), []);
  let out = '"use strict";\n';
  for (const file of order) {
    const { id, parsed, deps } = modules.get(file);
    const head = parsed.imports.map((i) => {
      const dep = modules.get(deps.get(i.from)).id;
      if (i.star) return `const ${i.star} = ${dep};`;
      return `const { ${i.names.map(([a, b]) => (a === b ? a : `${a}: ${b}`)).join(', ')} } = ${dep};`;
    });
    const fields = parsed.exports.map((e) =>
      e.from ? `${e.exported}: ${modules.get(deps.get(e.from)).id}.${e.local}`
             : `${e.exported}: ${e.local}`);
    out += `// ${path.basename(file)}\nconst ${id} = (function () {\n"use strict";\n` +
           `${head.join('\n')}\n${parsed.body}\nreturn Object.freeze({ ${fields.join(', ')} });\n})();\n`;
  }
  return out;
}
