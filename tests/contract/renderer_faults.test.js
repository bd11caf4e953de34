// The renderer failing (docs/reliability.md): servers whose Mesa cannot give the renderer
// a usable GL context. Runs, block streams and campaigns keep working; every plot request gets a
// 503 problem+json naming the reason, with Retry-After; the failed creation is logged once and
// retried only after the back-off (5 s, then 10 s, ...). Two real failure modes:
//  - GALLIUM_DRIVER=softpipe: Mesa's non-LLVM rasterizer gives OpenGL 3.3 core but
//    GL_MAX_SAMPLES = 1, too few for the renderer's 4x multisample framebuffer (render/ refuses
//    the context at construction; before, every plot was a 500 "framebuffer incomplete");
//  - MESA_GL_VERSION_OVERRIDE=3.2: Mesa offers no 3.3 core context, OSMesaCreateContextAttribs
//    returns null.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';

import { call, loadContract, readStream } from './lib/contract.js';
import { repoRoot, startServer } from './lib/server.js';

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
let contract;

before(async () => {
  contract = await loadContract(fs.readFileSync(path.join(repoRoot, 'api', 'openapi.json'), 'utf8'));
});

const RUN = { scenario: { maneuver: { duration_s: 60 }, faults: [{ kind: 'stern_plane_jam', time_s: 30 }] } };
const SWEEP = { base: { scenario: { maneuver: { duration_s: 300 } } }, sweep: { first_fault_s: 100, last_fault_s: 110, step_s: 10 } };

async function waitFinal(server, kind, id) {
  const template = kind === 'run' ? '/v1/runs/{id}' : '/v1/campaigns/{id}';
  const start = Date.now();
  for (;;) {
    const r = await call(contract, server.base, 'GET', `/v1/${kind}s/${id}`, { template, expect: 200 });
    if (!['queued', 'running'].includes(r.json.state)) return r.json;
    assert.ok(Date.now() - start < 60000, `${id} did not finish`);
    await sleep(50);
  }
}

/// The renderer_unavailable log lines so far (stderr arrives asynchronously: wait for `atLeast`).
async function failureLogs(server, atLeast = 0) {
  for (let i = 0; ; ++i) {
    const lines = server.logs.map((l) => JSON.parse(l)).filter((e) => e.event === 'renderer_unavailable');
    if (lines.length >= atLeast || i >= 40) return lines;
    await sleep(25);
  }
}

async function plot(server, path, template) {
  const r = await call(contract, server.base, 'GET', path, { template, expect: 503 });
  assert.ok(r.contentType.startsWith('application/problem+json'), r.contentType);
  assert.equal(r.json.status, 503);
  return { ...r, retryAfterS: Number(r.headers.get('retry-after')) };
}

for (const fault of [
  { name: 'softpipe (GL_MAX_SAMPLES = 1)', env: { GALLIUM_DRIVER: 'softpipe' }, reason: /softpipe.*GL_MAX_SAMPLES = 1: the renderer needs at least 4/ },
  { name: 'no OpenGL 3.3 core context', env: { MESA_GL_VERSION_OVERRIDE: '3.2' }, reason: /OSMesa cannot create an OpenGL 3\.3 core context/ },
]) {
  describe(`renderer failure: ${fault.name}`, () => {
    let S;
    let runId;
    let campaignId;

    before(async () => {
      S = await startServer(['--workers', '2'], fault.env);
    });
    after(async () => {
      if (S) assert.equal((await S.stop()).code, 0);
    });

    test('a run succeeds and its block stream completes', async () => {
      const r = await call(contract, S.base, 'POST', '/v1/runs', { body: RUN, expect: 201 });
      runId = r.json.id;
      const s = await readStream(contract, S.base, runId);
      assert.equal(s.status, 200);
      assert.ok(s.items.filter((i) => i.type === 'block').length > 0, 'blocks were streamed');
      assert.equal(s.items.at(-1).type, 'end');
      assert.equal(s.items.at(-1).state, 'succeeded');
      assert.equal((await waitFinal(S, 'run', runId)).state, 'succeeded');
      await call(contract, S.base, 'GET', `/v1/runs/${runId}/samples`, { template: '/v1/runs/{id}/samples', expect: 200 });
    });

    test('a small campaign succeeds', async () => {
      const c = await call(contract, S.base, 'POST', '/v1/campaigns', { body: SWEEP, expect: 201 });
      campaignId = c.json.id;
      const done = await waitFinal(S, 'campaign', campaignId);
      assert.equal(done.state, 'succeeded');
      assert.equal(done.summary.total, 2);
      const rec = await call(contract, S.base, 'GET', `/v1/campaigns/${campaignId}/records`, { template: '/v1/campaigns/{id}/records', expect: 200 });
      assert.equal(rec.json.runs.length, 2);
    });

    test('plots answer 503 problem+json with the reason; the failure is logged once per attempt', async () => {
      assert.equal((await failureLogs(S)).length, 0, 'nothing tried before the first plot');
      const first = await plot(S, `/v1/runs/${runId}/plots/statistics.png`, '/v1/runs/{id}/plots/{figure}');
      assert.match(first.json.detail, fault.reason);
      assert.equal(first.retryAfterS, 5, 'Retry-After is the back-off after the first failure');
      // Within the back-off: no new attempt, no new log line, the same reason at once.
      const others = [
        [`/v1/runs/${runId}/plots/trajectory.png`, '/v1/runs/{id}/plots/{figure}'],
        [`/v1/runs/${runId}/plots/timeseries.png`, '/v1/runs/{id}/plots/{figure}'],
        [`/v1/runs/${runId}/plots/statistics.png`, '/v1/runs/{id}/plots/{figure}'],
        [`/v1/campaigns/${campaignId}/plots/sweep.png`, '/v1/campaigns/{id}/plots/{figure}'],
      ];
      for (const [p, template] of others) {
        const r = await plot(S, p, template);
        assert.match(r.json.detail, fault.reason);
        assert.match(r.json.detail, /next attempt in [1-5] s/);
        assert.ok(r.retryAfterS >= 1 && r.retryAfterS <= 5, `Retry-After ${r.retryAfterS}`);
      }
      await sleep(200);
      const logs = await failureLogs(S, 1);
      assert.equal(logs.length, 1, 'one log line for one creation attempt');
      assert.match(logs[0].error, fault.reason);
      assert.equal(logs[0].consecutive_failures, 1);
      // A figure a job does not have is still 404, an unknown job still 404: only rendering is out.
      await call(contract, S.base, 'GET', `/v1/campaigns/${campaignId}/plots/study.png`, { template: '/v1/campaigns/{id}/plots/{figure}', expect: 404 });
    });

    test('/healthz and /readyz stay 200; new runs are still accepted and finish', async () => {
      await call(contract, S.base, 'GET', '/healthz', { expect: 200 });
      const ready = await call(contract, S.base, 'GET', '/readyz', { expect: 200 });
      assert.equal(ready.json.status, 'ready');
      assert.equal(ready.json.rendering, 'unavailable', 'readyz tells that plots cannot be drawn');
      const r = await call(contract, S.base, 'POST', '/v1/runs', { body: RUN, expect: 201 });
      assert.equal((await waitFinal(S, 'run', r.json.id)).state, 'succeeded');
    });
  });
}

describe('renderer failure: retry after the back-off', () => {
  let S;
  before(async () => {
    S = await startServer([], { GALLIUM_DRIVER: 'softpipe' });
  });
  after(async () => {
    if (S) assert.equal((await S.stop()).code, 0);
  });

  test('once Retry-After has passed the next plot request tries again, and the back-off doubles', async () => {
    const r = await call(contract, S.base, 'POST', '/v1/runs', { body: RUN, expect: 201 });
    assert.equal((await waitFinal(S, 'run', r.json.id)).state, 'succeeded');
    const p = `/v1/runs/${r.json.id}/plots/trajectory.png`;
    const template = '/v1/runs/{id}/plots/{figure}';
    const first = await plot(S, p, template);
    assert.equal(first.retryAfterS, 5);
    await sleep(first.retryAfterS * 1000 + 300);
    const second = await plot(S, p, template);
    assert.doesNotMatch(second.json.detail, /next attempt in/, 'this request made a fresh attempt');
    assert.equal(second.retryAfterS, 10);
    const logs = await failureLogs(S, 2);
    assert.equal(logs.length, 2);
    assert.deepEqual(logs.map((l) => l.consecutive_failures), [1, 2]);
    assert.deepEqual(logs.map((l) => l.retry_in_s), [5, 10]);
  });
});
