import { create, all } from 'mathjs';
const big = create(all, { number: 'BigNumber', precision: 64 });
const e = '(((k6 ^ 2 * k5 ^ 2 * k4 * k0 * k7 * k1 + k4 ^ 2 * k6 ^ 4 * k5 ^ 4 * k0 * k1) / (k6 ^ 2 * k5 ^ 2 * k4) - k7 * k1 * k0) / ((k0 ^ 2 * k6 ^ 2 * k5 ^ 2 * k4 * k7 + k4 ^ 2 * k6 ^ 4 * k0 ^ 2 * k5 ^ 4) / (k6 ^ 2 * k5 ^ 2 * k4)))';
console.log(big.parse(e).toString());
