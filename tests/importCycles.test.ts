/**
 * No import cycles in src/: every static import and re-export (type-only ones too, since a cycle
 * of types still ties two modules into one concept) between the project's own files, as the
 * TypeScript parser reads them, forms a graph without a cycle. Tarjan's strongly connected
 * components, O(files + imports); a failure names every file of each cycle.
 */
import { readdirSync, readFileSync } from 'node:fs';
import { dirname, join, relative, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import ts from 'typescript';
import { describe, expect, it } from 'vitest';

const root = fileURLToPath(new URL('..', import.meta.url));

function sourceFiles(dir: string): string[] {
  return readdirSync(dir, { withFileTypes: true }).flatMap((d) => {
    const p = join(dir, d.name);
    if (d.isDirectory()) return sourceFiles(p);
    return /\.tsx?$/.test(d.name) && !d.name.endsWith('.d.ts') ? [p] : [];
  });
}

/** The project files a module imports statically (import … from, export … from). */
export function staticImports(file: string, text: string): string[] {
  const sf = ts.createSourceFile(file, text, ts.ScriptTarget.Latest, false);
  const out: string[] = [];
  for (const st of sf.statements) {
    const spec = (ts.isImportDeclaration(st) || ts.isExportDeclaration(st)) && st.moduleSpecifier && ts.isStringLiteral(st.moduleSpecifier) ? st.moduleSpecifier.text : undefined;
    if (spec?.startsWith('.')) out.push(resolve(dirname(file), spec));
  }
  return out;
}

/** The strongly connected components with more than one file, or a file importing itself. */
export function cycles(graph: Map<string, string[]>): string[][] {
  let index = 0;
  const idx = new Map<string, number>(), low = new Map<string, number>(), onStack = new Set<string>(), stack: string[] = [];
  const found: string[][] = [];
  // Iterative, so a long chain of imports cannot overflow the call stack.
  for (const start of graph.keys()) {
    if (idx.has(start)) continue;
    const visit = (v: string) => {
      idx.set(v, index);
      low.set(v, index++);
      stack.push(v);
      onStack.add(v);
    };
    const work: { v: string; k: number }[] = [{ v: start, k: 0 }];
    visit(start);
    while (work.length) {
      const top = work[work.length - 1];
      const next = (graph.get(top.v) ?? []).filter((w) => graph.has(w));
      if (top.k < next.length) {
        const w = next[top.k++];
        if (!idx.has(w)) {
          visit(w);
          work.push({ v: w, k: 0 });
        } else if (onStack.has(w)) low.set(top.v, Math.min(low.get(top.v)!, idx.get(w)!));
        continue;
      }
      work.pop();
      if (work.length) low.set(work[work.length - 1].v, Math.min(low.get(work[work.length - 1].v)!, low.get(top.v)!));
      if (low.get(top.v) === idx.get(top.v)) {
        const scc: string[] = [];
        let w: string;
        do {
          w = stack.pop()!;
          onStack.delete(w);
          scc.push(w);
        } while (w !== top.v);
        if (scc.length > 1 || (graph.get(top.v) ?? []).includes(top.v)) found.push(scc.sort());
      }
    }
  }
  return found;
}

describe('import cycles', () => {
  it('finds a cycle where there is one, and none in a chain', () => {
    const g = new Map([['a', ['b']], ['b', ['c']], ['c', ['a', 'd']], ['d', []], ['e', ['e']]]);
    expect(cycles(g)).toEqual([['a', 'b', 'c'], ['e']]);
    expect(cycles(new Map([['a', ['b']], ['b', ['c']], ['c', []]]))).toEqual([]);
    expect(staticImports('/p/x.ts', "import type { T } from './t.ts';\nexport { u } from '../u.ts';\nimport 'pkg';\nconst s = \"import './no.ts'\";")).toEqual(['/p/t.ts', '/u.ts']);
  });

  it('src/ has none', () => {
    const files = sourceFiles(join(root, 'src'));
    const graph = new Map(files.map((f) => [f, staticImports(f, readFileSync(f, 'utf8'))]));
    expect(graph.size).toBeGreaterThan(100);
    expect(cycles(graph).map((c) => c.map((f) => relative(root, f)).join(' → '))).toEqual([]);
  });
});
