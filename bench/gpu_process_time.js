// CPU time (ms) used so far by Chromium's GPU process (SwiftShader rasterises there): unlike
// wall time it hardly depends on what else the machine runs. Linux only; null elsewhere.
// rootPid: a process Chromium runs below (this node process).
import { readFileSync, readdirSync } from 'node:fs';

export function gpuProcessCpuMs(rootPid) {
  try {
    const tick = 10; // USER_HZ = 100 on Linux
    const procs = new Map();
    for (const d of readdirSync('/proc')) {
      if (!/^\d+$/.test(d)) continue;
      try {
        const st = readFileSync(`/proc/${d}/stat`, 'utf8');
        const f = st.slice(st.lastIndexOf(')') + 2).split(' ');
        procs.set(Number(d), { ppid: Number(f[1]), cpu: (Number(f[11]) + Number(f[12])) * tick });
      } catch { /* gone */ }
    }
    let total = 0, found = false;
    for (const [pid, info] of procs) {
      let p = info.ppid, below = false;
      for (let k = 0; k < 8 && p; k++) { if (p === rootPid) { below = true; break; } p = procs.get(p)?.ppid; }
      if (!below) continue;
      if (readFileSync(`/proc/${pid}/cmdline`, 'utf8').includes('--type=gpu-process')) { total += info.cpu; found = true; }
    }
    return found ? total : null;
  } catch {
    return null;
  }
}
