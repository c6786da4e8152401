/**
 * A law's syntax tree (src/sim/rules) written as Python or GNU Octave source. Variables become
 * `v_<name>` so no name can collide with a keyword of either language; functions map onto each
 * language's own (sat and clamp as min/max, if as a conditional expression in Python and a helper in
 * Octave, which evaluates both branches: the rules language's functions are total where they are
 * used, so the eager evaluation changes no value). Powers use math.pow in Python, which raises
 * where the rules evaluator refuses (a negative base with a fractional exponent) instead of
 * silently turning complex.
 */
import type { ExprNode } from '../../rules/index.ts';

export type Language = 'python' | 'octave';

export const varName = (name: string) => `v_${name}`;

export function numberLiteral(v: number): string {
  if (!Number.isFinite(v)) throw new Error(`cannot write ${v} as a literal`);
  const s = String(v);
  return /[.eE]/.test(s) ? s : `${s}.0`;
}

export function exprCode(node: ExprNode, lang: Language): string {
  const py = lang === 'python';
  const go = (n: ExprNode) => exprCode(n, lang);
  switch (node.k) {
    case 'num':
      return numberLiteral(node.value);
    case 'bool':
      return py ? (node.value ? 'True' : 'False') : node.value ? 'true' : 'false';
    case 'var':
      return varName(node.name);
    case 'neg':
      return `(-${go(node.arg)})`;
    case 'not':
      return py ? `(not ${go(node.arg)})` : `(~${go(node.arg)})`;
    case 'arith':
      return `(${[go(node.first), ...node.rest.map((r) => `${r.op} ${go(r.arg)}`)].join(' ')})`;
    case 'pow':
      return py ? `math.pow(${go(node.base)}, ${go(node.exponent)})` : `(${go(node.base)} ^ ${go(node.exponent)})`;
    case 'cmp': {
      const op = (o: string) => (o === '!=' && !py ? '~=' : o);
      if (py) return `(${[go(node.args[0]), ...node.ops.map((o, i) => `${o} ${go(node.args[i + 1])}`)].join(' ')})`;
      return `(${node.ops.map((o, i) => `(${go(node.args[i])} ${op(o)} ${go(node.args[i + 1])})`).join(' && ')})`;
    }
    case 'logic':
      return `(${node.args.map(go).join(py ? ` ${node.op} ` : node.op === 'and' ? ' && ' : ' || ')})`;
    case 'call': {
      const a = node.args.map(go);
      switch (node.fn) {
        case 'min':
        case 'max':
          return py ? `${node.fn}(${a.join(', ')})` : a.slice(1).reduce((acc, x) => `${node.fn}(${acc}, ${x})`, a[0]);
        case 'abs':
          return `abs(${a[0]})`;
        case 'sign':
          return py ? `_sign(${a[0]})` : `sign(${a[0]})`;
        case 'sqrt':
        case 'exp':
        case 'log':
        case 'tanh':
          return py ? `math.${node.fn}(${a[0]})` : `${node.fn}(${a[0]})`;
        case 'clamp':
          return `min(max(${a[0]}, ${a[1]}), ${a[2]})`;
        case 'sat':
          return `min(max(${a[0]}, -(${a[1]})), ${a[1]})`;
        case 'if':
          return py ? `(${a[1]} if ${a[0]} else ${a[2]})` : `ifelse_(${a[0]}, ${a[1]}, ${a[2]})`;
        default:
          throw new Error(`no ${lang} form for the function ${node.fn}`);
      }
    }
  }
}
