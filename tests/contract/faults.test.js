// Slow and vanishing clients (docs/reliability.md): a client that sends its request one
// byte a second is cut off by the read timeout, a stream client that vanishes or never reads
// gives its stream slot back, and meanwhile /healthz answers within 100 ms and other clients
// are served. One server with short timeouts.
import assert from 'node:assert/strict';
import net from 'node:net';
import { after, before, describe, test } from 'node:test';

import { startServer } from './lib/server.js';
import { slowRun } from './lib/slow_work.js';

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const READ_TIMEOUT_S = 0.5;
const HEADER_TIMEOUT_S = 2;
let S;

before(async () => {
  S = await startServer(['--read-timeout-s', String(READ_TIMEOUT_S), '--write-timeout-s', '1',
    '--header-timeout-s', String(HEADER_TIMEOUT_S),
    '--max-streams', '2', '--http-threads', '10', '--max-run-duration-s', '20000']);
});

after(async () => {
  if (S) assert.equal((await S.stop()).code, 0);
});

/// Probes /healthz every 20 ms until `stop()`; resolves to the latencies in ms.
/// The tests require 90 % of the probes under 100 ms and print the worst: on a shared two-core CI
/// machine a compiler next door can stall any process for longer (tests/load asserts the max).
// Probes /healthz every 20 ms until stopped, and at least `minimum` times, so that the share of
// slow probes assertFast judges is taken over enough of them (one slow probe of two is noise on
// a busy 2-core machine; a held slot shows as many).
function probeHealth(minimum = 20) {
  let running = true;
  const latencies = [];
  const done = (async () => {
    while (running) {
      const start = performance.now();
      const r = await fetch(`${S.base}/healthz`);
      await r.arrayBuffer();
      assert.equal(r.status, 200);
      latencies.push(performance.now() - start);
      await sleep(20);
    }
    return latencies;
  })();
  return {
    stop: async () => {
      while (latencies.length < minimum) await sleep(20);
      running = false;
      return done;
    },
  };
}

function assertFast(latencies) {
  const slow = latencies.filter((ms) => ms >= 100).length;
  assert.ok(slow <= 0.1 * latencies.length, `${slow} of ${latencies.length} /healthz probes took 100 ms or more`);
}

async function openStreams() {
  const text = await (await fetch(`${S.base}/metrics`)).text();
  const m = text.match(/^subfdc_open_streams\s+(\S+)$/m);
  assert.ok(m, 'subfdc_open_streams is in /metrics');
  return Number(m[1]);
}

async function waitOpenStreams(n, timeoutMs) {
  const start = Date.now();
  for (;;) {
    if ((await openStreams()) === n) return Date.now() - start;
    assert.ok(Date.now() - start < timeoutMs, `open streams did not become ${n} within ${timeoutMs} ms`);
    await sleep(50);
  }
}

/// Sends `text` one byte every `intervalMs`; resolves when the server closes the connection.
function tricklingClient(text, intervalMs) {
  return new Promise((resolve) => {
    const start = Date.now();
    const socket = net.connect(S.port, '127.0.0.1');
    let sent = 0;
    let received = '';
    const timer = setInterval(() => {
      if (sent < text.length && !socket.destroyed) socket.write(text[sent++]);
    }, intervalMs);
    socket.on('data', (d) => { received += d.toString(); });
    socket.on('error', () => {});
    socket.on('close', () => {
      clearInterval(timer);
      resolve({ ms: Date.now() - start, sent, received });
    });
  });
}

/// A raw stream request; resolves with the socket once the first bytes arrived.
function rawStream(id, { read = true } = {}) {
  return new Promise((resolve, reject) => {
    const socket = net.connect(S.port, '127.0.0.1', () => {
      socket.write(`GET /v1/runs/${id}/blocks HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n`);
      if (!read) {
        socket.pause();  // never read: the kernel buffers fill, then the server's writes wait
        resolve(socket);
      }
    });
    socket.on('error', () => {});
    if (read) socket.once('data', () => resolve(socket));
    setTimeout(() => reject(new Error('no stream data')), 10000);
  });
}

async function startLongRun() {
  const body = slowRun();
  const r = await fetch(`${S.base}/v1/runs`, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body) });
  assert.equal(r.status, 201);
  const { id } = await r.json();
  for (let i = 0; i < 400; ++i) {
    const s = await (await fetch(`${S.base}/v1/runs/${id}`)).json();
    if (s.state === 'running' && s.progress.samples_done > 0) return id;
    await sleep(25);
  }
  assert.fail('the long run never started');
}

async function cancel(id) {
  const r = await fetch(`${S.base}/v1/runs/${id}`, { method: 'DELETE' });
  assert.ok([202, 204].includes(r.status));
}

describe('slow and vanishing clients', () => {
  test('clients sending one byte a second are cut off at the header deadline (408); /healthz stays fast', async () => {
    const probe = probeHealth();
    const request = 'GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n';
    const results = await Promise.all([0, 1, 2, 3, 4, 5].map(() => tricklingClient(request, 1000)));
    const latencies = await probe.stop();
    for (const r of results) {
      assert.ok(r.sent < request.length, `a trickling client got to send all ${r.sent} bytes`);
      assert.ok(r.received.startsWith('HTTP/1.1 408'), `a trickled request got ${r.received.slice(0, 40)}`);
      // The whole head is due header_timeout_s after the connection opened, however it trickles.
      assert.ok(r.ms >= HEADER_TIMEOUT_S * 1000 && r.ms < HEADER_TIMEOUT_S * 1000 + 1000, `cut off after ${r.ms} ms`);
    }
    const worst = Math.max(...latencies);
    console.log(`# trickling: cut off after ${results.map((r) => r.ms).join(', ')} ms; /healthz worst ${worst.toFixed(1)} ms over ${latencies.length} probes`);
    assert.ok(latencies.length >= 10);
    assertFast(latencies);
  });

  test('a stream client that vanishes mid-stream gives its slot back', async () => {
    const id = await startLongRun();
    const probe = probeHealth();
    const socket = await rawStream(id);
    assert.equal(await openStreams(), 1);
    socket.destroy();
    const ms = await waitOpenStreams(0, 3000);
    const latencies = await probe.stop();
    console.log(`# vanished stream: slot back after ${ms} ms; /healthz worst ${Math.max(...latencies).toFixed(1)} ms`);
    assertFast(latencies);
    await cancel(id);
  });

  test('a stream client that never reads does not hold its slot beyond the job, nor slow others', async () => {
    const id = await startLongRun();
    const probe = probeHealth();
    const stuck = await rawStream(id, { read: false });
    await sleep(200);
    assert.equal(await openStreams(), 1);
    // A second stream of the same run is served while the first one is stuck.
    const other = await rawStream(id);
    other.destroy();
    await sleep(1500);
    await cancel(id);
    const ms = await waitOpenStreams(0, 3000);
    const latencies = await probe.stop();
    stuck.destroy();
    console.log(`# never-reading stream: slot back ${ms} ms after the cancel; /healthz worst ${Math.max(...latencies).toFixed(1)} ms`);
    assertFast(latencies);
  });
});
