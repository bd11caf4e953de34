// Starts subfdc-server on a free loopback port and stops it with SIGTERM.
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import net from 'node:net';
import os from 'node:os';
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

/// A fresh data directory (jobs database, plot files), removed when the test process exits.
export function freshDataDir() {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'subfdc-test-'));
  process.once('exit', () => fs.rmSync(dir, { recursive: true, force: true }));
  return dir;
}

/// Starts the server with extra arguments and environment; resolves once /healthz answers.
/// Each server gets a data directory of its own unless `args` name one (--data-dir), so servers
/// of parallel tests never share a database. `port` reuses a port (a restart).
export async function startServer(args = [], env = {}, port = undefined) {
  port ??= await freePort();
  const dataDir = args.includes('--data-dir') ? [] : ['--data-dir', freshDataDir()];
  const proc = spawn(serverBinary, ['--port', String(port), ...dataDir, ...args], {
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
  // 'close', not 'exit': by then stderr is read to its end, so `logs` holds the last words.
  const exited = new Promise((resolve) => proc.once('close', (code, signal) => resolve({ code, signal })));
  const base = `http://127.0.0.1:${port}`;
  for (let i = 0; i < 200; ++i) {
    try {
      const res = await fetch(`${base}/healthz`);
      if (res.ok) break;
    } catch {
      // not listening yet
    }
    if (proc.exitCode !== null) {
      await exited;
      throw new Error(`server exited early: ${logs.join('\n')}`);
    }
    await sleep(50);
  }
  return {
    base,
    port,
    proc,
    logs,
    exited,
    /// SIGKILL, as a crash would; resolves to {code, signal}.
    async kill() {
      if (proc.exitCode === null) proc.kill('SIGKILL');
      return exited;
    },
    /// SIGTERM; resolves to {code, signal, seconds}.
    async stop() {
      const start = Date.now();
      if (proc.exitCode === null) proc.kill('SIGTERM');
      const result = await exited;
      return { ...result, seconds: (Date.now() - start) / 1000 };
    },
  };
}
