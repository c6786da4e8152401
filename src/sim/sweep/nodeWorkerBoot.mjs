// A worker thread's entry: TypeScript through tsx's loader (workers do not inherit a parent's
// module hooks), then the worker itself (nodeWorker.ts).
import { register } from 'tsx/esm/api';

register();
await import('./nodeWorker.ts');
