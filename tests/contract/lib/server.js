// Starts subfdc-server on a free loopback port and stops it with SIGTERM.
import { spawn } from 'node:child_process';
import net from 'node:net';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
export const repoRoot = path.resolve(here, '..', '..', '..');
export const serverBinary =
  process.env.SUBFDC_SERVER_BIN ?? path.join(repoRoot, 'build', 'bin', 'subfdc-server');

export function freePort() {
  return new Promise((resolve, reject) => {
    const probe = net.createServer();
    probe.once('error', reject);
    probe.listen(0, '127.0.0.1', () => {
      const { port } = probe.address();
      probe.close(() => resolve(port));
    });
  });
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/// Starts the server with extra arguments and environment; resolves once /healthz answers.
export async function startServer(args = [], env = {}) {
  const port = await freePort();
  const proc = spawn(serverBinary, ['--port', String(port), ...args], {
    stdio: ['ignore', 'ignore', 'pipe'],
    env: { ...process.env, ...env },
  });
  const logs = [];
  let buffered = '';
  proc.stderr.on('data', (chunk) => {
    buffered += chunk.toString();
    const lines = buffered.split('\n');
    buffered = lines.pop();
    logs.push(...lines.filter((l) => l.length > 0));
  });
  const exited = new Promise((resolve) => proc.once('exit', (code, signal) => resolve({ code, signal })));
  const base = `http://127.0.0.1:${port}`;
  for (let i = 0; i < 200; ++i) {
    try {
      const res = await fetch(`${base}/healthz`);
      if (res.ok) break;
    } catch {
      // not listening yet
    }
    if (proc.exitCode !== null) throw new Error(`server exited early: ${logs.join('\n')}`);
    await sleep(50);
  }
  return {
    base,
    port,
    proc,
    logs,
    exited,
    /// SIGTERM; resolves to {code, signal, seconds}.
    async stop() {
      const start = Date.now();
      if (proc.exitCode === null) proc.kill('SIGTERM');
      const result = await exited;
      return { ...result, seconds: (Date.now() - start) / 1000 };
    },
  };
}
