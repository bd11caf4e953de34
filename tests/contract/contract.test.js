// Contract tests of subfdc-server against api/openapi.json: every documented path, method and
// status is exercised (the last test checks the coverage), every response body, NDJSON line and
// SSE event is validated against its schema, and bad input gets its documented error while the
// server keeps serving. Two servers: one with default-like limits, one with tiny limits to reach
// 429, 409 and the stop sequence.
import assert from 'node:assert/strict';
import crypto from 'node:crypto';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';

import { call, loadContract, readStream } from './lib/contract.js';
import { slowRun } from './lib/slow_work.js';
import { repoRoot, startServer } from './lib/server.js';

const specText = fs.readFileSync(path.join(repoRoot, 'api', 'openapi.json'), 'utf8');
let contract;
let S;  // the main server
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const PNG_SIGNATURE = Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);

async function waitFinal(server, kind, id, timeoutMs = 60000) {
  const template = kind === 'run' ? '/v1/runs/{id}' : '/v1/campaigns/{id}';
  const start = Date.now();
  for (;;) {
    const r = await call(contract, server.base, 'GET', `/v1/${kind}s/${id}`, { template, expect: 200 });
    if (!['queued', 'running'].includes(r.json.state)) return r.json;
    assert.ok(Date.now() - start < timeoutMs, `${id} did not finish`);
    await sleep(50);
  }
}

async function waitState(server, kind, id, state) {
  const template = kind === 'run' ? '/v1/runs/{id}' : '/v1/campaigns/{id}';
  for (let i = 0; i < 400; ++i) {
    const r = await call(contract, server.base, 'GET', `/v1/${kind}s/${id}`, { template, expect: 200 });
    if (r.json.state === state) return r.json;
    await sleep(25);
  }
  assert.fail(`${id} never reached ${state}`);
}

function sternJamRun(durationS = 400, faultS = 250) {
  return {
    scenario: { maneuver: { duration_s: durationS }, faults: [{ kind: 'stern_plane_jam', time_s: faultS }] },
  };
}

// Monitor data: two smooth columns and a third that departs from the basis after row 60.
function monitorDocument() {
  const basis = [];
  const fresh = [];
  for (let i = 0; i < 120; ++i) {
    const t = i * 0.125;
    const row = [Math.sin(t), Math.cos(0.7 * t), 0.5 * Math.sin(0.3 * t) + 0.01 * Math.cos(5 * t)];
    basis.push(row);
    fresh.push(i < 60 ? [...row] : [row[0], row[1] + 0.5 * (i - 60) * 0.125, row[2]]);
  }
  return {
    columns: ['a_m', 'b_m', 'c_deg'],
    basis,
    new: fresh,
    detector: { n_obsv: 17, n_var: 2, alpha: 0.05, groups: [{ name: 'all', fault_class: 'drift', columns: ['a_m', 'b_m', 'c_deg'] }] },
  };
}

before(async () => {
  contract = await loadContract(specText);
  S = await startServer(['--max-body-bytes', '1048576']);
});

after(async () => {
  if (S) {
    const { code } = await S.stop();
    assert.equal(code, 0, 'main server exits 0 on SIGTERM');
  }
});

describe('service', () => {
  test('a browser\'s Accept-Encoding gets gzip, never Brotli', async () => {
    const r = await call(contract, S.base, 'GET', '/v1/scenarios/paper', {
      headers: { 'Accept-Encoding': 'gzip, deflate, br' }, expect: 200,
    });
    assert.equal(r.headers.get('content-encoding'), 'gzip');
    assert.equal(r.json.scenario.name, 'paper');
  });

  test('openapi.json is served as built and is a valid OpenAPI 3.1 document', async () => {
    const r = await call(contract, S.base, 'GET', '/openapi.json', { expect: 200 });
    assert.deepEqual(r.json, JSON.parse(specText));
    assert.equal(r.json.openapi, '3.1.0');
    // The route is a literal path: its '.' matches no other character.
    const near = await fetch(`${S.base}/openapixjson`);
    assert.equal(near.status, 404);
  });

  test('healthz, readyz and metrics', async () => {
    await call(contract, S.base, 'GET', '/healthz', { expect: 200 });
    const ready = await call(contract, S.base, 'GET', '/readyz', { expect: 200 });
    assert.equal(ready.json.status, 'ready');
    assert.equal(ready.json.jobs_durable, true);
    assert.ok(['ready', 'warming', 'unavailable'].includes(ready.json.rendering));
    const m = await call(contract, S.base, 'GET', '/metrics', { expect: 200 });
    assert.match(m.contentType, /^text\/plain/);
    for (const name of ['subfdc_http_requests_total', 'subfdc_queue_length', 'subfdc_run_duration_seconds', 'subfdc_open_streams']) {
      assert.ok(m.text.includes(name), `metrics lack ${name}`);
    }
  });

  test('the paper scenario spells out every field of the schema', async () => {
    const r = await call(contract, S.base, 'GET', '/v1/scenarios/paper', { expect: 200 });
    const schemas = contract.deref.components.schemas;
    // Optional alternatives the paper does not use (calibration_id names a stored calibration;
    // recovery, off by default, is written only when set, so that scenario documents and the
    // scenario hash of calibrations stay as they were before it existed).
    const alternatives = new Set([
      'parallel_analysis', 'angle_deg', '/scenario/model_mismatch/seed', 'calibration_id',
      '/scenario/recovery']);
    const complete = (schema, value, where) => {
      if (schema.type !== 'object' || !schema.properties) return;
      for (const [key, sub] of Object.entries(schema.properties)) {
        if (alternatives.has(key) || alternatives.has(`${where}/${key}`)) continue;
        assert.ok(key in value, `${where}/${key} missing from the paper document`);
        complete(sub, value[key], `${where}/${key}`);
      }
    };
    complete(schemas.RunRequest, r.json, '');
    assert.equal(r.json.scenario.maneuver.speed_kn, 12);
    assert.equal(r.json.scenario.maneuver.depth.final_ft, 600);
    assert.deepEqual(r.json.scenario.model_mismatch, { coefficient_fraction: 0, weight_offset_fraction: 0 });
  });

  test('the realistic preset: a sensor on every channel, 5 % mismatch, the paper otherwise', async () => {
    const paper = await call(contract, S.base, 'GET', '/v1/scenarios/paper', { expect: 200 });
    const r = await call(contract, S.base, 'GET', '/v1/scenarios/realistic', { expect: 200 });
    const s = r.json.scenario;
    assert.equal(s.name, 'realistic');
    assert.deepEqual(s.noise.variables.map((v) => v.variable),
      ['depth', 'pitch', 'depth_rate', 'pitch_rate', 'roll', 'yaw', 'roll_rate', 'yaw_rate']);
    assert.equal(s.noise.variables[0].amplitude_ft, 0.224);
    assert.equal(s.model_mismatch.coefficient_fraction, 0.05);
    assert.deepEqual(s.maneuver, paper.json.scenario.maneuver);
    assert.deepEqual(r.json.detector, paper.json.detector);
    const doc = r.json;
    doc.scenario.maneuver.duration_s = 120;
    const posted = await call(contract, S.base, 'POST', '/v1/runs', { body: doc, expect: 201 });
    assert.deepEqual(posted.json.request, doc);
    assert.equal((await waitFinal(S, 'run', posted.json.id)).state, 'succeeded');
  });
});

describe('runs', () => {
  let run;  // the stern plane jam run

  test('POST a stern plane jam: 201 with Location and the status at once', async () => {
    const body = sternJamRun(400, 250);
    contract.assertValid('RunRequest', body, 'request');
    const r = await call(contract, S.base, 'POST', '/v1/runs', { body, expect: 201 });
    assert.equal(r.headers.get('location'), `/v1/runs/${r.json.id}`);
    assert.ok(['queued', 'running', 'succeeded'].includes(r.json.state));
    run = r.json;
  });

  test('the NDJSON stream has every block in order and ends with the decision', async () => {
    const s = await readStream(contract, S.base, run.id);
    assert.match(s.contentType, /^application\/x-ndjson/);
    const end = s.items.at(-1);
    assert.equal(end.type, 'end');
    assert.equal(end.state, 'succeeded');
    const blocks = s.items.slice(0, -1);
    assert.equal(blocks.length, end.blocks);
    blocks.forEach((b, i) => assert.equal(b.index, i));
    assert.equal(end.record.outcome, 'correct');
    assert.equal(end.detection.fault_class, 'stern_plane_jam');
    assert.ok(end.detection.t_s >= 250);
    // The decision so far: null before the detecting block, the detection from it on.
    const k = end.detection.block_index;
    assert.equal(blocks[k - 1].detection, null);
    assert.deepEqual(blocks[k].detection, end.detection);
    assert.deepEqual(blocks.at(-1).detection, end.detection);
  });

  test('SSE has event ids, and Last-Event-ID resumes after that block', async () => {
    const all = await readStream(contract, S.base, run.id, { sse: true });
    assert.match(all.contentType, /^text\/event-stream/);
    const n = all.items.length - 1;
    all.ids.slice(0, n).forEach((id, i) => assert.equal(id, String(i)));
    assert.equal(all.eventTypes.at(-1), 'end');
    const resumed = await readStream(contract, S.base, run.id, { sse: true, lastEventId: 100 });
    assert.equal(resumed.items[0].index, 101);
    assert.equal(resumed.items.length, n - 101 + 1);
  });

  test('a late joiner of a live run gets the blocks so far, then live ones', async () => {
    const r = await call(contract, S.base, 'POST', '/v1/runs', { body: sternJamRun(2000, 1500), expect: 201 });
    await sleep(150);
    const s = await readStream(contract, S.base, r.json.id);
    const end = s.items.at(-1);
    assert.equal(end.type, 'end');
    s.items.slice(0, -1).forEach((b, i) => assert.equal(b.index, i));
    assert.equal(s.items.length - 1, end.blocks);
  });

  test('status, list, samples (JSON and CSV) and plots', async () => {
    const st = await call(contract, S.base, 'GET', `/v1/runs/${run.id}`, { template: '/v1/runs/{id}', expect: 200 });
    assert.equal(st.json.state, 'succeeded');
    assert.equal(st.json.summary.record.outcome, 'correct');
    assert.equal(st.json.progress.fraction, 1);
    const list = await call(contract, S.base, 'GET', '/v1/runs', { expect: 200 });
    assert.ok(list.json.runs.some((x) => x.id === run.id));

    const sj = await call(contract, S.base, 'GET', `/v1/runs/${run.id}/samples`, { template: '/v1/runs/{id}/samples', expect: 200 });
    assert.equal(sj.json.rows.length, st.json.progress.samples_total);
    assert.equal(sj.json.columns[0], 't_s');
    const depth = sj.json.columns.indexOf('real_depth_ft');
    assert.ok(depth > 0);
    assert.equal(sj.json.rows[0][depth], 200);  // starts at the paper's 200 ft
    const csv = await call(contract, S.base, 'GET', `/v1/runs/${run.id}/samples`, {
      template: '/v1/runs/{id}/samples', headers: { Accept: 'text/csv' }, expect: 200 });
    assert.match(csv.contentType, /^text\/csv/);
    const lines = csv.text.trim().split('\n');
    assert.equal(lines.length, sj.json.rows.length + 1);
    assert.equal(lines[0], sj.json.columns.join(','));
    const q = await call(contract, S.base, 'GET', `/v1/runs/${run.id}/samples?format=csv`, { template: '/v1/runs/{id}/samples', expect: 200 });
    assert.equal(q.text, csv.text);
    await call(contract, S.base, 'GET', `/v1/runs/${run.id}/samples?format=xml`, { template: '/v1/runs/{id}/samples', expect: 422 });

    for (const figure of ['trajectory.png', 'statistics.png', 'timeseries.png']) {
      const t0 = Date.now();
      const p = await call(contract, S.base, 'GET', `/v1/runs/${run.id}/plots/${figure}`, { template: '/v1/runs/{id}/plots/{figure}', expect: 200 });
      const first = Date.now() - t0;
      assert.equal(p.contentType, 'image/png');
      assert.deepEqual(p.buffer.subarray(0, 8), PNG_SIGNATURE);
      const again = await call(contract, S.base, 'GET', `/v1/runs/${run.id}/plots/${figure}`, { template: '/v1/runs/{id}/plots/{figure}', expect: 200 });
      assert.ok(again.buffer.equals(p.buffer), 'cached plot is the same PNG');
      console.log(`# ${figure}: first request ${first} ms`);
    }
    await call(contract, S.base, 'GET', `/v1/runs/${run.id}/plots/nope.png`, { template: '/v1/runs/{id}/plots/{figure}', expect: 404 });
  });

  test('a run of a scenario run before reads its basis from the cache: the same samples as a server without one', async () => {
    const lookups = async (server) => {
      const m = await call(contract, server.base, 'GET', '/metrics', { expect: 200 });
      const count = (result) => Number((m.text.match(new RegExp(`subfdc_basis_cache_lookups_total\\{result="${result}"\\} (\\d+)`)) ?? [0, 0])[1]);
      return { hit: count('hit'), miss: count('miss') };
    };
    // A first run of the scenario records its basis (if no earlier test did).
    const first = await call(contract, S.base, 'POST', '/v1/runs', { body: sternJamRun(400, 250), expect: 201 });
    assert.equal((await waitFinal(S, 'run', first.json.id)).state, 'succeeded');
    const before = await lookups(S);
    // The same scenario with a rudder jam and the paper's depth noise: only the real vehicle
    // differs, so the basis comes from the record.
    const body = sternJamRun(400, 250);
    body.scenario.faults = [{ kind: 'rudder_jam', time_s: 180 }];
    body.scenario.noise = { seed: 5, variables: [{ variable: 'depth', distribution: 'uniform', amplitude_ft: 0.224 }] };
    const samplesOf = async (server) => {
      const r = await call(contract, server.base, 'POST', '/v1/runs', { body, expect: 201 });
      const final = await waitFinal(server, 'run', r.json.id);
      assert.equal(final.state, 'succeeded');
      const sj = await call(contract, server.base, 'GET', `/v1/runs/${r.json.id}/samples`, { template: '/v1/runs/{id}/samples', expect: 200 });
      return { status: final, rows: sj.json.rows };
    };
    const cached = await samplesOf(S);
    const after = await lookups(S);
    assert.equal(after.hit, before.hit + 1);
    assert.equal(after.miss, before.miss);
    const plain = await startServer(['--basis-cache-bytes', '0', '--persist', 'off', '--warm-renderers', 'off']);
    try {
      const uncached = await samplesOf(plain);
      assert.deepEqual(cached.rows, uncached.rows);
      assert.deepEqual(cached.status.summary, uncached.status.summary);
      assert.deepEqual(await lookups(plain), { hit: 0, miss: 0 });
    } finally {
      await plain.stop();
    }
  });

  test('posting the paper document back reproduces its request', async () => {
    const paper = await call(contract, S.base, 'GET', '/v1/scenarios/paper', { expect: 200 });
    const doc = paper.json;
    doc.scenario.maneuver.duration_s = 300;
    const r = await call(contract, S.base, 'POST', '/v1/runs', { body: doc, expect: 201 });
    assert.deepEqual(r.json.request, doc);
    const done = await waitFinal(S, 'run', r.json.id);
    assert.equal(done.state, 'succeeded');
    assert.equal(done.summary.record.fault_time_s, null);
  });

  test('unknown runs are 404 everywhere; DELETE of a finished run removes it (204)', async () => {
    for (const [method, suffix, template] of [
      ['GET', '', '/v1/runs/{id}'], ['DELETE', '', '/v1/runs/{id}'], ['GET', '/samples', '/v1/runs/{id}/samples'],
      ['GET', '/plots/trajectory.png', '/v1/runs/{id}/plots/{figure}'],
    ]) {
      await call(contract, S.base, method, `/v1/runs/r-999999${suffix}`, { template, expect: 404 });
    }
    const s = await readStream(contract, S.base, 'r-999999');
    assert.equal(s.status, 404);
    await call(contract, S.base, 'DELETE', `/v1/runs/${run.id}`, { template: '/v1/runs/{id}', expect: 204 });
    await call(contract, S.base, 'GET', `/v1/runs/${run.id}`, { template: '/v1/runs/{id}', expect: 404 });
  });
});

describe('campaigns', () => {
  const base = { scenario: { maneuver: { duration_s: 400 } } };

  test('a small sweep: progress, records (JSON, CSV), summary and sweep.png', async () => {
    const body = { base, sweep: { fault_kind: 'stern_plane_jam', first_fault_s: 200, last_fault_s: 260, step_s: 20 } };
    contract.assertValid('CampaignRequest', body, 'request');
    const r = await call(contract, S.base, 'POST', '/v1/campaigns', { body, expect: 201 });
    assert.equal(r.headers.get('location'), `/v1/campaigns/${r.json.id}`);
    assert.equal(r.json.progress.runs_total, 4);
    const done = await waitFinal(S, 'campaign', r.json.id);
    assert.equal(done.state, 'succeeded');
    assert.equal(done.summary.total, 4);
    const id = r.json.id;
    const rec = await call(contract, S.base, 'GET', `/v1/campaigns/${id}/records`, { template: '/v1/campaigns/{id}/records', expect: 200 });
    assert.deepEqual(rec.json.runs.map((x) => x.fault_time_s), [200, 220, 240, 260]);
    const csv = await call(contract, S.base, 'GET', `/v1/campaigns/${id}/records?format=csv`, { template: '/v1/campaigns/{id}/records', expect: 200 });
    assert.equal(csv.text.trim().split('\n').length, 5);
    await call(contract, S.base, 'GET', `/v1/campaigns/${id}/records?format=yaml`, { template: '/v1/campaigns/{id}/records', expect: 422 });
    const sum = await call(contract, S.base, 'GET', `/v1/campaigns/${id}/summary`, { template: '/v1/campaigns/{id}/summary', expect: 200 });
    assert.equal(sum.json.total, 4);
    const png = await call(contract, S.base, 'GET', `/v1/campaigns/${id}/plots/sweep.png`, { template: '/v1/campaigns/{id}/plots/{figure}', expect: 200 });
    assert.deepEqual(png.buffer.subarray(0, 8), PNG_SIGNATURE);
    await call(contract, S.base, 'GET', `/v1/campaigns/${id}/plots/study.png`, { template: '/v1/campaigns/{id}/plots/{figure}', expect: 404 });
    const list = await call(contract, S.base, 'GET', '/v1/campaigns', { expect: 200 });
    assert.ok(list.json.campaigns.some((x) => x.id === id));
    await call(contract, S.base, 'DELETE', `/v1/campaigns/${id}`, { template: '/v1/campaigns/{id}', expect: 204 });
  });

  test('a parameter study gives study.png; a noise study has no plot', async () => {
    const study = await call(contract, S.base, 'POST', '/v1/campaigns', {
      body: { base, parameter_study: { fault_time_s: 250, n_var: [2], n_obsv_minus_n_var: [15, 20], alpha: [0.05] } }, expect: 201 });
    const noise = await call(contract, S.base, 'POST', '/v1/campaigns', {
      body: {
        base: { scenario: { maneuver: { duration_s: 400 }, noise: { seed: 1, variables: [{ variable: 'depth', amplitude_ft: 0.224 }] } } },
        noise_study: { seeds: 2, fault_time_s: 250, cases: ['stern_plane_jam', 'none'] },
      }, expect: 201 });
    assert.equal((await waitFinal(S, 'campaign', study.json.id)).state, 'succeeded');
    const done = await waitFinal(S, 'campaign', noise.json.id);
    assert.equal(done.state, 'succeeded');
    assert.equal(done.summary.total, 4);
    const png = await call(contract, S.base, 'GET', `/v1/campaigns/${study.json.id}/plots/study.png`, { template: '/v1/campaigns/{id}/plots/{figure}', expect: 200 });
    assert.deepEqual(png.buffer.subarray(0, 8), PNG_SIGNATURE);
    await call(contract, S.base, 'GET', `/v1/campaigns/${noise.json.id}/plots/sweep.png`, { template: '/v1/campaigns/{id}/plots/{figure}', expect: 404 });
  });

  test('unknown campaigns are 404 everywhere', async () => {
    for (const [method, suffix, template] of [
      ['GET', '', '/v1/campaigns/{id}'], ['DELETE', '', '/v1/campaigns/{id}'],
      ['GET', '/records', '/v1/campaigns/{id}/records'], ['GET', '/summary', '/v1/campaigns/{id}/summary'],
      ['GET', '/plots/sweep.png', '/v1/campaigns/{id}/plots/{figure}'],
    ]) {
      await call(contract, S.base, method, `/v1/campaigns/c-999999${suffix}`, { template, expect: 404 });
    }
  });

  test('bad campaigns: 422 with the pointer', async () => {
    const cases = [
      [{}, ''],
      [{ sweep: {}, noise_study: {} }, ''],
      [{ sweep: { step_s: 0.001 } }, '/sweep/step_s'],  // more runs than max_campaign_runs
      [{ sweep: { fault_kind: 'hull_breach' } }, '/sweep/fault_kind'],
      [{ noise_study: { seeds: 2 } }, '/base/scenario/noise/variables'],
      [{ base: { detector: { n_obsv: 2 } }, sweep: { step_s: 100 } }, '/base/detector/n_obsv'],
      [{ base: { scenario: { maneuver: { duration_s: 5000 } } }, sweep: { step_s: 100 } }, '/base/scenario/maneuver/duration_s'],
    ];
    for (const [body, pointer] of cases) {
      const r = await call(contract, S.base, 'POST', '/v1/campaigns', { body, expect: 422 });
      assert.ok(r.json.errors.some((e) => e.pointer === pointer), `${JSON.stringify(body)}: ${r.text}`);
    }
    await call(contract, S.base, 'POST', '/v1/campaigns', { rawBody: '{"sweep": ', headers: { 'Content-Type': 'application/json' }, expect: 400 });
    await call(contract, S.base, 'POST', '/v1/campaigns', { rawBody: 'sweep', headers: { 'Content-Type': 'text/plain' }, expect: 415 });
    await call(contract, S.base, 'POST', '/v1/campaigns', { rawBody: `{"x":"${'a'.repeat(1100000)}"}`, headers: { 'Content-Type': 'application/json' }, expect: 413 });
  });
});

describe('cancelled campaigns', () => {
  test('cancelling mid-way frees the workers; the finished runs stay readable, marked partial', async () => {
    const body = { base: { scenario: { maneuver: { duration_s: 2000 } } }, sweep: { first_fault_s: 100, last_fault_s: 1900, step_s: 1 } };
    const r = await call(contract, S.base, 'POST', '/v1/campaigns', { body, expect: 201 });
    const id = r.json.id;
    for (let i = 0; ; ++i) {
      const s = await call(contract, S.base, 'GET', `/v1/campaigns/${id}`, { template: '/v1/campaigns/{id}', expect: 200 });
      if (s.json.progress.runs_done >= 2) break;
      assert.ok(i < 1200, 'the campaign made no progress');
      await sleep(25);
    }
    await call(contract, S.base, 'DELETE', `/v1/campaigns/${id}`, { template: '/v1/campaigns/{id}', expect: 202 });
    const start = Date.now();
    const done = await waitFinal(S, 'campaign', id);
    assert.equal(done.state, 'cancelled');
    assert.ok(Date.now() - start < 3000, `cancel took ${Date.now() - start} ms`);
    // The worker returns right after publishing the final state (and storing it); allow it
    // that moment, bounded, on a busy two-core machine.
    const cancelledAt = Date.now();
    for (;;) {
      const ready = await call(contract, S.base, 'GET', '/readyz', { expect: 200 });
      if (ready.json.running_jobs === 0) break;
      assert.ok(Date.now() - cancelledAt < 1000, 'the workers are not free 1 s after the campaign was cancelled');
      await sleep(10);
    }
    const rec = await call(contract, S.base, 'GET', `/v1/campaigns/${id}/records`, { template: '/v1/campaigns/{id}/records', expect: 200 });
    assert.equal(rec.json.partial, true);
    assert.ok(rec.json.runs.length >= 2 && rec.json.runs.length < 1801, `${rec.json.runs.length} runs`);
    const csv = await call(contract, S.base, 'GET', `/v1/campaigns/${id}/records?format=csv`, { template: '/v1/campaigns/{id}/records', expect: 200 });
    assert.equal(csv.headers.get('x-subfdc-partial'), 'true');
    assert.equal(csv.text.trim().split('\n').length, rec.json.runs.length + 1);
    await call(contract, S.base, 'GET', `/v1/campaigns/${id}/summary`, { template: '/v1/campaigns/{id}/summary', expect: 409 });
  });
});

describe('monitor', () => {
  test('the detector on client data finds the drift', async () => {
    const body = monitorDocument();
    contract.assertValid('MonitorRequest', body, 'request');
    const r = await call(contract, S.base, 'POST', '/v1/monitor', { body, expect: 200 });
    assert.equal(r.json.samples, 120);
    assert.equal(r.json.blocks.length, 7);
    assert.equal(r.json.detection.fault_class, 'drift');
    assert.ok(r.json.detection.t_s >= 60);
  });

  test('bad monitor documents', async () => {
    const noGroups = monitorDocument();
    delete noGroups.detector.groups;
    let r = await call(contract, S.base, 'POST', '/v1/monitor', { body: noGroups, expect: 422 });
    assert.equal(r.json.errors[0].pointer, '/detector/groups');
    const ragged = monitorDocument();
    ragged.new[5] = [1, 2];
    r = await call(contract, S.base, 'POST', '/v1/monitor', { body: ragged, expect: 422 });
    assert.equal(r.json.errors[0].pointer, '/new/5');
    await call(contract, S.base, 'POST', '/v1/monitor', { rawBody: '[1,', headers: { 'Content-Type': 'application/json' }, expect: 400 });
    await call(contract, S.base, 'POST', '/v1/monitor', { rawBody: 'a,b', headers: { 'Content-Type': 'text/csv' }, expect: 415 });
    await call(contract, S.base, 'POST', '/v1/monitor', { rawBody: `[${'1,'.repeat(600000)}1]`, headers: { 'Content-Type': 'application/json' }, expect: 413 });
  });
});

describe('bad run requests get their documented error and the server keeps serving', () => {
  const paperWith = (mutate) => {
    const doc = sternJamRun(400, 250);
    mutate(doc);
    return doc;
  };
  const cases = [
    ['wrong type', paperWith((d) => { d.scenario.maneuver.speed_kn = 'fast'; }), '/scenario/maneuver/speed_kn', true],
    ['missing fault kind', paperWith((d) => { d.scenario.faults = [{ time_s: 250 }]; }), '/scenario/faults/0/kind', true],
    ['negative duration', paperWith((d) => { d.scenario.maneuver.duration_s = -1; }), '/scenario/maneuver/duration_s', true],
    ['huge duration', paperWith((d) => { d.scenario.maneuver.duration_s = 1e12; }), '/scenario/maneuver/duration_s', true],
    ['duration over the server limit', paperWith((d) => { d.scenario.maneuver.duration_s = 5000; }), '/scenario/maneuver/duration_s', false],
    ['n_obsv <= n_var', paperWith((d) => { d.detector = { n_obsv: 2, n_var: 2 }; }), '/detector/n_obsv', false],
    ['unknown fault kind', paperWith((d) => { d.scenario.faults[0].kind = 'periscope_jam'; }), '/scenario/faults/0/kind', true],
    ['unknown field', paperWith((d) => { d.scenario.maneuver.depth = { initial_m: 60 }; }), '/scenario/maneuver/depth/initial_m', true],
    ['alpha out of (0, 1)', paperWith((d) => { d.detector = { alpha: 1 }; }), '/detector/alpha', true],
    ['fault after the run', paperWith((d) => { d.scenario.faults[0].time_s = 450; }), '/scenario/faults/0/time_s', false],
    ['coefficient mismatch over 0.5', paperWith((d) => { d.scenario.model_mismatch = { coefficient_fraction: 0.7 }; }), '/scenario/model_mismatch/coefficient_fraction', true],
    ['weight offset over 1 %', paperWith((d) => { d.scenario.model_mismatch = { weight_offset_fraction: -0.02 }; }), '/scenario/model_mismatch/weight_offset_fraction', true],
    ['sensor without noise, step or bias', paperWith((d) => { d.scenario.noise = { variables: [{ variable: 'yaw' }] }; }), '/scenario/noise/variables/0/amplitude_deg', true],
    ['negative quantization', paperWith((d) => { d.scenario.noise = { variables: [{ variable: 'depth', quantization_ft: -1 }] }; }), '/scenario/noise/variables/0/quantization_ft', true],
    ['not an object', [1, 2], '', true],
  ];
  for (const [name, body, pointer, schemaRejects] of cases) {
    test(`${name} -> 422 at ${pointer || '(root)'}`, async () => {
      if (schemaRejects) assert.equal(contract.isValid('RunRequest', body), false, 'the schema rejects it too');
      const r = await call(contract, S.base, 'POST', '/v1/runs', { body, expect: 422 });
      assert.equal(r.contentType, 'application/problem+json');
      assert.ok(r.json.errors.some((e) => e.pointer === pointer && e.rule.length > 0), r.text);
    });
  }

  const raw = [
    ['malformed JSON', '{"scenario": {', 400],
    ['NaN', '{"detector": {"alpha": NaN}}', 400],
    ['Infinity', '{"scenario": {"maneuver": {"speed_kn": Infinity}}}', 400],
    ['overflowing number', '{"scenario": {"maneuver": {"speed_kn": 1e999}}}', 400],
    ['empty body', '', 400],
  ];
  for (const [name, text, status] of raw) {
    test(`${name} -> ${status}`, async () => {
      const r = await call(contract, S.base, 'POST', '/v1/runs', { rawBody: text, headers: { 'Content-Type': 'application/json' }, expect: status });
      assert.ok(r.json.detail.length > 0);
    });
  }

  test('wrong content type -> 415, oversized body -> 413', async () => {
    await call(contract, S.base, 'POST', '/v1/runs', { rawBody: 'scenario=1', headers: { 'Content-Type': 'application/x-www-form-urlencoded' }, expect: 415 });
    await call(contract, S.base, 'POST', '/v1/runs', { rawBody: `{"scenario":{"name":"${'x'.repeat(2 << 20)}"}}`, headers: { 'Content-Type': 'application/json' }, expect: 413 });
  });

  test('every numeric bound of the RunRequest schema is enforced at its pointer', async () => {
    // Walk the schema; for each bounded number, post the first value beyond the bound.
    const probes = [];
    const walk = (schema, pointer, setter) => {
      if (schema.type === 'object' && schema.properties) {
        for (const [key, sub] of Object.entries(schema.properties)) {
          walk(sub, `${pointer}/${key}`, (doc, v) => {
            const parent = setter(doc, undefined, true);
            parent[key] = v === undefined ? (parent[key] ?? {}) : v;
            return parent[key];
          });
        }
      } else if (schema.type === 'number' || schema.type === 'integer') {
        const beyond = [];
        if (schema.maximum !== undefined) beyond.push(schema.maximum + Math.max(1, Math.abs(schema.maximum)));
        if (schema.exclusiveMaximum !== undefined) beyond.push(schema.exclusiveMaximum);
        if (schema.minimum !== undefined) beyond.push(schema.minimum - Math.max(1, Math.abs(schema.minimum)));
        if (schema.exclusiveMinimum !== undefined) beyond.push(schema.exclusiveMinimum);
        for (const v of beyond) probes.push({ pointer, value: v, setter });
      }
    };
    const root = (doc) => doc;
    walk(contract.deref.components.schemas.RunRequest, '', (doc) => root(doc));
    assert.ok(probes.length > 50, `only ${probes.length} probes`);
    for (const { pointer, value, setter } of probes) {
      const doc = {};
      setter(doc, value);
      assert.equal(contract.isValid('RunRequest', doc), false, `schema accepts ${pointer} = ${value}`);
      const r = await call(contract, S.base, 'POST', '/v1/runs', { body: doc, expect: 422 });
      assert.ok(r.json.errors.some((e) => e.pointer === pointer), `${pointer} = ${value}: ${r.text}`);
    }
  });

  test('methods not in the document get 405 with Allow; CORS preflight answers', async () => {
    for (const [method, p] of [['PUT', '/v1/runs'], ['PATCH', '/healthz'], ['POST', '/v1/scenarios/paper'], ['DELETE', '/v1/monitor']]) {
      const res = await fetch(S.base + p, { method, body: method === 'GET' ? undefined : '{}', headers: { 'Content-Type': 'application/json' } });
      assert.equal(res.status, 405, `${method} ${p}`);
      assert.ok(res.headers.get('allow'));
      contract.assertValid('Problem', await res.json(), `${method} ${p}`);
    }
    const pre = await fetch(`${S.base}/v1/runs`, { method: 'OPTIONS', headers: { Origin: 'http://example.org', 'Access-Control-Request-Method': 'POST' } });
    assert.equal(pre.status, 204);
    assert.equal(pre.headers.get('access-control-allow-origin'), '*');
    assert.match(pre.headers.get('access-control-allow-methods'), /POST/);
    const nf = await fetch(`${S.base}/no/such/path`);
    assert.equal(nf.status, 404);
    contract.assertValid('Problem', await nf.json(), '404');
  });

  test('still serving', async () => {
    await call(contract, S.base, 'GET', '/healthz', { expect: 200 });
    const r = await call(contract, S.base, 'POST', '/v1/runs', { body: sternJamRun(60, 30), expect: 201 });
    assert.equal((await waitFinal(S, 'run', r.json.id)).state, 'succeeded');
  });

  test('one structured log line per request and per job state change', () => {
    const lines = S.logs.map((l) => JSON.parse(l));
    assert.ok(lines.filter((l) => l.event === 'request').length > 50);
    assert.ok(lines.every((l) => typeof l.ts === 'string' && typeof l.event === 'string'));
    assert.ok(lines.some((l) => l.event === 'job' && l.to === 'succeeded'));
    const req = lines.find((l) => l.event === 'request');
    for (const key of ['method', 'path', 'route', 'status', 'duration_ms']) assert.ok(key in req, key);
  });
});

// A short noisy scenario and a small calibration: seconds, not minutes.
const calScenario = {
  maneuver: { duration_s: 200 },
  noise: { variables: [{ variable: 'depth', distribution: 'uniform', amplitude_ft: 0.224 }] },
};
const calRequest = (extra = {}) => ({
  scenario: calScenario,
  calibration: { model_runs: 20, threshold_runs: 10, false_alarm_per_run: 0.01, ...extra },
});

async function waitJob(server, collection, id, states = ['succeeded', 'failed', 'cancelled'], timeoutMs = 120000) {
  const start = Date.now();
  for (;;) {
    const r = await call(contract, server.base, 'GET', `/v1/${collection}/${id}`, { template: `/v1/${collection}/{id}`, expect: 200 });
    if (states.includes(r.json.state)) return r.json;
    assert.ok(Date.now() - start < timeoutMs, `${id} stayed ${r.json.state}`);
    await sleep(50);
  }
}

describe('calibrations and evaluations', () => {
  let cal;
  let ev;

  test('a calibration runs as a job and serves its summary and model', async () => {
    const r = await call(contract, S.base, 'POST', '/v1/calibrations', { body: calRequest(), expect: 201 });
    cal = r.json.id;
    assert.equal(r.headers.get('location'), `/v1/calibrations/${cal}`);
    // The default methods include some that remove run effects: the 20 model runs are simulated
    // twice (the run-effect model, then the whitening of the corrected residual).
    assert.equal(r.json.progress.runs_total, 2 * 20 + 10);
    const done = await waitJob(S, 'calibrations', cal);
    assert.equal(done.state, 'succeeded', done.error);
    assert.equal(done.progress.runs_done, 2 * 20 + 10);
    assert.equal(done.summary.runs, 30);
    assert.ok(done.summary.methods.some((m) => m.remove_run_effects));
    assert.equal(done.summary.scenario_hash, done.scenario_hash);
    assert.ok(done.summary.methods.length >= 1);
    for (const m of done.summary.methods) {
      assert.equal(m.maxima_count, 10);
      assert.ok(Number.isFinite(m.threshold) && m.threshold > 0);
    }
    const model = await call(contract, S.base, 'GET', `/v1/calibrations/${cal}/model`, { template: '/v1/calibrations/{id}/model', expect: 200 });
    assert.equal(model.json.scenario_hash, done.scenario_hash);
    assert.deepEqual(model.json.methods.map((m) => m.threshold), done.summary.methods.map((m) => m.threshold));
    assert.equal(model.json.whitening[0].segments.length, 201);  // 1601 samples of 0.125 s, 8 a segment
    assert.equal(model.json.run_effects.length, 2);
    assert.equal(model.json.run_effects[0].scale.length, 201);
    assert.equal(model.json.run_effects[0].variances.length, 16);  // min(run_effect_modes, 20 - 2)
    assert.equal(model.json.run_effects[0].corrected_whitening.segments.length, 201);
    const list = await call(contract, S.base, 'GET', '/v1/calibrations', { expect: 200 });
    assert.ok(list.json.calibrations.some((c) => c.id === cal));
    const metrics = await call(contract, S.base, 'GET', '/metrics', { expect: 200 });
    assert.match(metrics.text, /subfdc_jobs\{kind="calibration",state="succeeded"\} [1-9]/);
  });

  test('an evaluation of it serves summaries and runs as JSON and CSV', async () => {
    const body = { calibration_id: cal, evaluation: { first_seed: 5001, seeds: 2, fault_seeds: 1, kinds: ['rudder_jam'], first_fault_s: 80, last_fault_s: 120 } };
    const r = await call(contract, S.base, 'POST', '/v1/evaluations', { body, expect: 201 });
    ev = r.json.id;
    assert.equal(r.headers.get('location'), `/v1/evaluations/${ev}`);
    const done = await waitJob(S, 'evaluations', ev);
    assert.equal(done.state, 'succeeded', done.error);
    const methods = done.summary.methods;
    assert.equal(methods.at(-1).name, 'paper');
    for (const m of methods) {
      assert.equal(m.no_fault_runs, 2);
      assert.equal(m.kinds[0].kind, 'rudder_jam');
      assert.equal(m.kinds[0].runs, 1);
    }
    const json = await call(contract, S.base, 'GET', `/v1/evaluations/${ev}/runs`, { template: '/v1/evaluations/{id}/runs', expect: 200 });
    assert.equal(json.json.runs.length, 3 * methods.length);  // 2 no-fault runs and 1 jam, each by every method
    const csv = await call(contract, S.base, 'GET', `/v1/evaluations/${ev}/runs`, { template: '/v1/evaluations/{id}/runs', headers: { Accept: 'text/csv' }, expect: 200 });
    assert.match(csv.contentType, /^text\/csv/);
    const lines = csv.text.trim().split('\n');
    assert.equal(lines.length, 1 + json.json.runs.length);
    assert.deepEqual(lines[0].split(',').sort(), Object.keys(json.json.runs[0]).sort());
    await call(contract, S.base, 'GET', `/v1/evaluations/${ev}/runs?format=xml`, { template: '/v1/evaluations/{id}/runs', expect: 422 });
    const list = await call(contract, S.base, 'GET', '/v1/evaluations', { expect: 200 });
    assert.ok(list.json.evaluations.some((e) => e.id === ev));
  });

  test('a run names the calibration and gets its residual detection', async () => {
    const body = { scenario: { ...calScenario, faults: [{ kind: 'rudder_jam', time_s: 100 }], noise: { ...calScenario.noise, seed: 777 } }, detector: { calibration_id: cal } };
    const r = await call(contract, S.base, 'POST', '/v1/runs', { body, expect: 201 });
    assert.equal(r.json.request.detector.calibration_id, cal);
    const done = await waitFinal(S, 'run', r.json.id);
    assert.equal(done.state, 'succeeded', done.error);
    const first = done.residual_detection[0];
    assert.equal(first.detected_class, 'rudder_jam');
    assert.equal(first.outcome, 'correct');
    assert.ok(first.detection_time_s > 100 && first.jam_time_s <= first.detection_time_s);
    assert.equal(done.residual_detection.at(-1).method, 'paper');
    // Another scenario than the calibrated one: 422 at /scenario.
    const other = await call(contract, S.base, 'POST', '/v1/runs', { body: { scenario: { maneuver: { duration_s: 150 } }, detector: { calibration_id: cal } }, expect: 422 });
    assert.equal(other.json.errors[0].pointer, '/scenario');
    const missing = await call(contract, S.base, 'POST', '/v1/runs', { body: { detector: { calibration_id: 'cal-999' } }, expect: 404 });
    assert.equal(missing.json.errors[0].pointer, '/detector/calibration_id');
    const bad = await call(contract, S.base, 'POST', '/v1/runs', { body: { detector: { calibration_id: 7 } }, expect: 422 });
    assert.equal(bad.json.errors[0].pointer, '/detector/calibration_id');
  });

  test('the monitor judges a record the client brings by the calibration, as the run that made it', async () => {
    const body = { scenario: { ...calScenario, faults: [{ kind: 'stern_plane_jam', time_s: 120 }], noise: { ...calScenario.noise, seed: 778 } }, detector: { calibration_id: cal } };
    const r = await call(contract, S.base, 'POST', '/v1/runs', { body, expect: 201 });
    const done = await waitFinal(S, 'run', r.json.id);
    assert.equal(done.state, 'succeeded', done.error);
    const samples = await call(contract, S.base, 'GET', `/v1/runs/${r.json.id}/samples`, { template: '/v1/runs/{id}/samples', expect: 200 });
    const columns = ['bow_plane_command_deg', 'depth_ft', 'pitch_deg', 'depth_rate_ft_s', 'pitch_rate_deg_s', 'roll_deg', 'yaw_deg', 'roll_rate_deg_s', 'yaw_rate_deg_s', 'rudder_command_deg', 'stern_plane_command_deg'];
    const at = columns.map((c) => samples.json.columns.indexOf(`real_${c}`));
    assert.ok(at.every((i) => i >= 0), 'the samples carry every column the monitor needs');
    const record = samples.json.rows.map((row) => at.map((i) => row[i]));
    const m = await call(contract, S.base, 'POST', '/v1/monitor', { body: { calibration_id: cal, columns, new: record }, expect: 200 });
    assert.equal(m.json.samples, record.length);
    assert.deepEqual(m.json.residual_detection.map((v) => v.method), done.residual_detection.map((v) => v.method));
    for (let j = 0; j < done.residual_detection.length; ++j) {
      assert.equal(m.json.residual_detection[j].detected_class, done.residual_detection[j].detected_class);
      assert.equal(m.json.residual_detection[j].alarm_time_s, done.residual_detection[j].alarm_time_s);
    }
    assert.equal(m.json.residual_detection[0].detected_class, 'stern_plane_jam');
    // Problems name their field.
    const cases = [
      [{ calibration_id: cal, columns: columns.slice(1), new: record }, '/columns'],
      [{ calibration_id: cal, columns: [...columns.slice(1), 'depth_m'], new: record }, '/columns/10'],
      [{ calibration_id: cal, columns, new: record, basis: record }, '/basis'],
      [{ calibration_id: cal, columns, new: [...record, ...record] }, '/new'],
      [{ calibration_id: cal, columns, new: [record[0].slice(1)] }, '/new/0'],
    ];
    for (const [bad, pointer] of cases) {
      const e = await call(contract, S.base, 'POST', '/v1/monitor', { body: bad, expect: 422 });
      assert.equal(e.json.errors[0].pointer, pointer, JSON.stringify(e.json));
    }
    const missing = await call(contract, S.base, 'POST', '/v1/monitor', { body: { calibration_id: 'cal-999', columns, new: record.slice(0, 3) }, expect: 404 });
    assert.equal(missing.json.errors[0].pointer, '/calibration_id');
  });

  test('a campaign names the calibration and every run gets its residual detection', async () => {
    const body = { base: { scenario: calScenario, detector: { calibration_id: cal } }, noise_study: { seeds: 2, first_seed: 6001, fault_time_s: 100, cases: ['rudder_jam', 'none'] } };
    const r = await call(contract, S.base, 'POST', '/v1/campaigns', { body, expect: 201 });
    assert.equal(r.json.request.base.detector.calibration_id, cal);
    const done = await waitJob(S, 'campaigns', r.json.id);
    assert.equal(done.state, 'succeeded', done.error);
    const summary = await call(contract, S.base, 'GET', `/v1/campaigns/${r.json.id}/summary`, { template: '/v1/campaigns/{id}/summary', expect: 200 });
    const methods = summary.json.residual_detection;
    assert.ok(methods.length >= 1);
    for (const m of methods) {
      assert.equal(m.no_fault_runs, 2);
      assert.equal(m.kinds.length, 1);
      assert.equal(m.kinds[0].kind, 'rudder_jam');
      assert.equal(m.kinds[0].runs, 2);
    }
    const records = await call(contract, S.base, 'GET', `/v1/campaigns/${r.json.id}/records`, { template: '/v1/campaigns/{id}/records', expect: 200 });
    assert.equal(records.json.runs.length, 4);
    assert.deepEqual(records.json.residual_detection.map((x) => x.index), [0, 1, 2, 3]);
    for (const x of records.json.residual_detection) {
      assert.deepEqual(x.verdicts.map((v) => v.method), methods.map((m) => m.name));
    }
    // The rudder jams (runs 0 and 2) as the summary counts them.
    const correct = records.json.residual_detection.filter((x) => x.index % 2 === 0 && x.verdicts[0].outcome === 'correct').length;
    assert.equal(correct, methods[0].kinds[0].correct);
    const other = await call(contract, S.base, 'POST', '/v1/campaigns', { body: { ...body, base: { scenario: { maneuver: { duration_s: 150 }, noise: calScenario.noise }, detector: { calibration_id: cal } } }, expect: 422 });
    assert.equal(other.json.errors[0].pointer, '/base/scenario');
    const missing = await call(contract, S.base, 'POST', '/v1/campaigns', { body: { ...body, base: { scenario: calScenario, detector: { calibration_id: 'cal-999' } } }, expect: 404 });
    assert.equal(missing.json.errors[0].pointer, '/base/detector/calibration_id');
    const bad = await call(contract, S.base, 'POST', '/v1/campaigns', { body: { ...body, base: { detector: { calibration_id: '' } } }, expect: 422 });
    assert.equal(bad.json.errors[0].pointer, '/base/detector/calibration_id');
  });

  test('bad requests: 400, 413, 415, 422 with pointers, 404 and 409', async () => {
    const cases = [
      [calRequest({ model_runs: 5 }), '/calibration/model_runs'],
      [calRequest({ channels: ['depth_ft'] }), '/calibration/channels/0'],
      [calRequest({ methods: [{ name: 'm', chart: { kind: 'mewma', window: 4 } }] }), '/calibration/methods/0/chart/window'],
      [calRequest({ model_runs: 6000, threshold_runs: 6000 }), '/calibration/model_runs'],  // over max_calibration_runs
      [{ ...calRequest(), extra: 1 }, '/extra'],
      [{ scenario: { maneuver: { duration_s: 5000 } } }, '/scenario/maneuver/duration_s'],
    ];
    for (const [body, pointer] of cases) {
      const r = await call(contract, S.base, 'POST', '/v1/calibrations', { body, expect: 422 });
      assert.ok(r.json.errors.some((e) => e.pointer === pointer), `${JSON.stringify(body)}: ${r.text}`);
    }
    for (const path of ['/v1/calibrations', '/v1/evaluations']) {
      await call(contract, S.base, 'POST', path, { rawBody: '{"scenario": ', headers: { 'Content-Type': 'application/json' }, expect: 400 });
      await call(contract, S.base, 'POST', path, { rawBody: 'x', headers: { 'Content-Type': 'text/plain' }, expect: 415 });
      await call(contract, S.base, 'POST', path, { rawBody: `{"x":"${'a'.repeat(1100000)}"}`, headers: { 'Content-Type': 'application/json' }, expect: 413 });
    }
    const noId = await call(contract, S.base, 'POST', '/v1/evaluations', { body: { evaluation: { seeds: 2 } }, expect: 422 });
    assert.equal(noId.json.errors[0].pointer, '/calibration_id');
    const overlap = await call(contract, S.base, 'POST', '/v1/evaluations', { body: { calibration_id: cal, evaluation: { first_seed: 25, seeds: 2 } }, expect: 422 });
    assert.equal(overlap.json.errors[0].pointer, '/evaluation/first_seed');
    const unknown = await call(contract, S.base, 'POST', '/v1/evaluations', { body: { calibration_id: 'cal-999' }, expect: 404 });
    assert.equal(unknown.json.errors[0].pointer, '/calibration_id');
    for (const [p, template] of [['/v1/calibrations/cal-999', '/v1/calibrations/{id}'], ['/v1/calibrations/cal-999/model', '/v1/calibrations/{id}/model'],
      ['/v1/evaluations/ev-999', '/v1/evaluations/{id}'], ['/v1/evaluations/ev-999/runs', '/v1/evaluations/{id}/runs']]) {
      await call(contract, S.base, 'GET', p, { template, expect: 404 });
    }
    await call(contract, S.base, 'DELETE', '/v1/calibrations/cal-999', { template: '/v1/calibrations/{id}', expect: 404 });
    await call(contract, S.base, 'DELETE', '/v1/evaluations/ev-999', { template: '/v1/evaluations/{id}', expect: 404 });
  });

  test('cancelled by DELETE (202); results of unfinished jobs are 409; finished ones are removed (204)', async () => {
    const big = await call(contract, S.base, 'POST', '/v1/calibrations', { body: calRequest({ model_runs: 3000, threshold_runs: 3000 }), expect: 201 });
    const id = big.json.id;
    // An evaluation and a run that name it before it succeeded: 409.
    const early = await call(contract, S.base, 'POST', '/v1/evaluations', { body: { calibration_id: id }, expect: 409 });
    assert.equal(early.json.errors[0].pointer, '/calibration_id');
    await call(contract, S.base, 'POST', '/v1/runs', { body: { scenario: calScenario, detector: { calibration_id: id } }, expect: 409 });
    await call(contract, S.base, 'POST', '/v1/campaigns', { body: { base: { scenario: calScenario, detector: { calibration_id: id } }, noise_study: { seeds: 1, fault_time_s: 100 } }, expect: 409 });
    await call(contract, S.base, 'POST', '/v1/monitor', { body: { calibration_id: id, columns: ['depth_ft', 'pitch_deg', 'depth_rate_ft_s', 'pitch_rate_deg_s', 'roll_deg', 'yaw_deg', 'roll_rate_deg_s', 'yaw_rate_deg_s', 'rudder_command_deg', 'stern_plane_command_deg', 'bow_plane_command_deg'], new: [Array(11).fill(0)] }, expect: 409 });
    const gone = await call(contract, S.base, 'DELETE', `/v1/calibrations/${id}`, { template: '/v1/calibrations/{id}', expect: 202 });
    assert.equal(gone.json.id, id);
    const done = await waitJob(S, 'calibrations', id);
    assert.equal(done.state, 'cancelled');
    assert.ok(done.progress.runs_done < done.progress.runs_total);
    await call(contract, S.base, 'GET', `/v1/calibrations/${id}/model`, { template: '/v1/calibrations/{id}/model', expect: 409 });
    await call(contract, S.base, 'DELETE', `/v1/calibrations/${id}`, { template: '/v1/calibrations/{id}', expect: 204 });
    // An evaluation cancelled while it runs.
    const e = await call(contract, S.base, 'POST', '/v1/evaluations', { body: { calibration_id: cal, evaluation: { first_seed: 9001, seeds: 2000 } }, expect: 201 });
    await call(contract, S.base, 'DELETE', `/v1/evaluations/${e.json.id}`, { template: '/v1/evaluations/{id}', expect: 202 });
    const stopped = await waitJob(S, 'evaluations', e.json.id);
    assert.equal(stopped.state, 'cancelled');
    await call(contract, S.base, 'GET', `/v1/evaluations/${e.json.id}/runs`, { template: '/v1/evaluations/{id}/runs', expect: 409 });
    await call(contract, S.base, 'DELETE', `/v1/evaluations/${e.json.id}`, { template: '/v1/evaluations/{id}', expect: 204 });
    await call(contract, S.base, 'DELETE', `/v1/evaluations/${ev}`, { template: '/v1/evaluations/{id}', expect: 204 });
    await call(contract, S.base, 'GET', `/v1/evaluations/${ev}`, { template: '/v1/evaluations/{id}', expect: 404 });
  });
});

describe('limits, conflicts and the stop sequence (tiny limits)', () => {
  let L;
  let longRun;
  let queuedCampaign;

  before(async () => {
    L = await startServer(['--workers', '1', '--max-queued-jobs', '1', '--max-streams', '1', '--http-threads', '4',
      '--max-run-duration-s', '20000', '--shutdown-grace-s', '1', '--render', 'off']);
  });
  after(async () => {
    if (L && L.proc.exitCode === null) await L.stop();
  });

  test('a full queue answers 429 with Retry-After', async () => {
    // A calibration to evaluate while the queue is full.
    const c = await call(contract, L.base, 'POST', '/v1/calibrations', { body: calRequest(), expect: 201 });
    assert.equal((await waitJob(L, 'calibrations', c.json.id)).state, 'succeeded');
    const a = await call(contract, L.base, 'POST', '/v1/runs', { body: slowRun(), expect: 201 });
    longRun = a.json.id;
    await waitState(L, 'run', longRun, 'running');
    const k = await call(contract, L.base, 'POST', '/v1/campaigns', { body: { base: { scenario: { maneuver: { duration_s: 300 } } }, sweep: { first_fault_s: 100, last_fault_s: 120, step_s: 10 } }, expect: 201 });
    queuedCampaign = k.json.id;
    assert.equal(k.json.state, 'queued');
    await call(contract, L.base, 'POST', '/v1/runs', { body: sternJamRun(60, 30), expect: 429 });
    await call(contract, L.base, 'POST', '/v1/campaigns', { body: { sweep: { step_s: 100 } }, expect: 429 });
    await call(contract, L.base, 'POST', '/v1/monitor', { body: monitorDocument(), expect: 429 });
    await call(contract, L.base, 'POST', '/v1/calibrations', { body: calRequest(), expect: 429 });
    await call(contract, L.base, 'POST', '/v1/evaluations', { body: { calibration_id: c.json.id }, expect: 429 });
  });

  test('results of unfinished jobs are 409', async () => {
    await call(contract, L.base, 'GET', `/v1/runs/${longRun}/samples`, { template: '/v1/runs/{id}/samples', expect: 409 });
    await call(contract, L.base, 'GET', `/v1/runs/${longRun}/plots/trajectory.png`, { template: '/v1/runs/{id}/plots/{figure}', expect: 409 });
    for (const [suffix, template] of [['/records', '/v1/campaigns/{id}/records'], ['/summary', '/v1/campaigns/{id}/summary'], ['/plots/sweep.png', '/v1/campaigns/{id}/plots/{figure}']]) {
      await call(contract, L.base, 'GET', `/v1/campaigns/${queuedCampaign}${suffix}`, { template, expect: 409 });
    }
  });

  test('streams are capped (429); cancelling ends the open stream with the final state', async () => {
    const first = readStream(contract, L.base, longRun);
    await sleep(300);
    const second = await readStream(contract, L.base, longRun);
    assert.equal(second.status, 429);
    assert.match(second.headers.get('retry-after'), /^[0-9]+$/);
    const c = await call(contract, L.base, 'DELETE', `/v1/campaigns/${queuedCampaign}`, { template: '/v1/campaigns/{id}', expect: 202 });
    assert.equal(c.json.state, 'cancelled', 'a queued job is cancelled at once');
    const d = await call(contract, L.base, 'DELETE', `/v1/runs/${longRun}`, { template: '/v1/runs/{id}', expect: 202 });
    assert.ok(['running', 'cancelled'].includes(d.json.state));
    const s = await first;
    assert.ok(s.items.length > 1);
    assert.equal(s.items.at(-1).type, 'end');
    assert.equal(s.items.at(-1).state, 'cancelled');
    assert.equal((await waitFinal(L, 'campaign', queuedCampaign)).state, 'cancelled');
    await call(contract, L.base, 'GET', `/v1/campaigns/${queuedCampaign}/summary`, { template: '/v1/campaigns/{id}/summary', expect: 409 });
  });

  test('without a GL context plots answer 503 with Retry-After', async () => {
    const r = await call(contract, L.base, 'POST', '/v1/runs', { body: sternJamRun(60, 30), expect: 201 });
    assert.equal((await waitFinal(L, 'run', r.json.id)).state, 'succeeded');
    await call(contract, L.base, 'GET', `/v1/runs/${r.json.id}/plots/statistics.png`, { template: '/v1/runs/{id}/plots/{figure}', expect: 503 });
    const c = await call(contract, L.base, 'POST', '/v1/campaigns', { body: { base: { scenario: { maneuver: { duration_s: 300 } } }, sweep: { first_fault_s: 100, last_fault_s: 110, step_s: 10 } }, expect: 201 });
    assert.equal((await waitFinal(L, 'campaign', c.json.id)).state, 'succeeded');
    await call(contract, L.base, 'GET', `/v1/campaigns/${c.json.id}/plots/sweep.png`, { template: '/v1/campaigns/{id}/plots/{figure}', expect: 503 });
  });

  test('a job over max_job_wall_s fails with that reason', async () => {
    const W = await startServer(['--max-run-duration-s', '20000', '--max-job-wall-s', '0.5']);
    try {
      const r = await call(contract, W.base, 'POST', '/v1/runs', { body: slowRun(), expect: 201 });
      const done = await waitFinal(W, 'run', r.json.id);
      assert.equal(done.state, 'failed');
      assert.match(done.error, /max_job_wall_s/);
      assert.ok(done.progress.samples_done < done.progress.samples_total);
    } finally {
      assert.equal((await W.stop()).code, 0);
    }
  });

  test('SIGTERM: not ready, refuses new work (503), cancels the running job, exits 0 in time', async () => {
    const r = await call(contract, L.base, 'POST', '/v1/runs', { body: slowRun(), expect: 201 });
    await waitState(L, 'run', r.json.id, 'running');
    const start = Date.now();
    L.proc.kill('SIGTERM');
    await sleep(150);
    await call(contract, L.base, 'GET', '/readyz', { expect: 503 });
    await call(contract, L.base, 'POST', '/v1/runs', { body: sternJamRun(60, 30), expect: 503 });
    await call(contract, L.base, 'POST', '/v1/campaigns', { body: { sweep: { step_s: 100 } }, expect: 503 });
    await call(contract, L.base, 'POST', '/v1/monitor', { body: monitorDocument(), expect: 503 });
    await call(contract, L.base, 'POST', '/v1/calibrations', { body: calRequest(), expect: 503 });
    await call(contract, L.base, 'POST', '/v1/evaluations', { body: { calibration_id: 'cal-1' }, expect: 503 });
    const { code } = await L.exited;
    const seconds = (Date.now() - start) / 1000;
    assert.equal(code, 0);
    assert.ok(seconds < 1 + 3, `stopped after ${seconds} s`);
    const lines = L.logs.map((l) => JSON.parse(l));
    assert.ok(lines.some((l) => l.event === 'job' && l.id === r.json.id && l.to === 'cancelled'));
    assert.equal(lines.at(-1).event, 'stopped');
  });
});

describe('access control (servers with a token)', () => {
  const token = `tok-${crypto.randomBytes(16).toString('hex')}`;
  const auth = { Authorization: `Bearer ${token}` };
  const origin = 'https://ops.example';
  let dir;
  let T;  // token from a file, one CORS origin
  let P;  // token from the environment, --protect-reads
  before(async () => {
    dir = fs.mkdtempSync(path.join(os.tmpdir(), 'subfdc-token-'));
    fs.writeFileSync(path.join(dir, 'token'), `${token}\n`, { mode: 0o600 });
    T = await startServer(['--token-file', path.join(dir, 'token'), '--cors-origin', origin]);
    P = await startServer(['--protect-reads'], { SUBFDC_TOKEN: token });
  });
  after(async () => {
    for (const server of [T, P]) if (server) assert.equal((await server.stop()).code, 0);
    fs.rmSync(dir, { recursive: true, force: true });
  });

  function assertUnauthorized(r) {
    assert.equal(r.status, 401);
    assert.match(r.headers.get('www-authenticate') ?? '', /^Bearer\b/);
    assert.ok(!r.text.includes(token), 'the token is not in the body');
  }

  test('POST and DELETE need the token (401 problem+json, WWW-Authenticate); reads stay open', async () => {
    const opts = { cors: null };
    for (const headers of [{}, { Authorization: `Bearer ${token.slice(0, -1)}x` }, { Authorization: `Bearer ${token.slice(0, 8)}` },
      { Authorization: `Bearer ${token}x` }, { Authorization: `Basic ${Buffer.from(`u:${token}`).toString('base64')}` }, { Authorization: token }]) {
      assertUnauthorized(await call(contract, T.base, 'POST', '/v1/runs', { ...opts, body: sternJamRun(60, 30), headers, expect: 401 }));
    }
    assertUnauthorized(await call(contract, T.base, 'POST', '/v1/campaigns', { ...opts, body: { sweep: { step_s: 100 } }, expect: 401 }));
    assertUnauthorized(await call(contract, T.base, 'POST', '/v1/monitor', { ...opts, body: monitorDocument(), expect: 401 }));
    const r = await call(contract, T.base, 'POST', '/v1/runs', { ...opts, body: sternJamRun(60, 30), headers: { Authorization: `bearer ${token}` }, expect: 201 });
    const id = r.json.id;
    await call(contract, T.base, 'GET', `/v1/runs/${id}`, { ...opts, template: '/v1/runs/{id}', expect: 200 });
    await call(contract, T.base, 'GET', '/v1/runs', { ...opts, expect: 200 });
    assertUnauthorized(await call(contract, T.base, 'DELETE', `/v1/runs/${id}`, { ...opts, template: '/v1/runs/{id}', expect: 401 }));
    for (let i = 0; i < 400; ++i) {
      const s = await call(contract, T.base, 'GET', `/v1/runs/${id}`, { ...opts, template: '/v1/runs/{id}', expect: 200 });
      if (!['queued', 'running'].includes(s.json.state)) break;
      await sleep(50);
    }
    await call(contract, T.base, 'DELETE', `/v1/runs/${id}`, { ...opts, template: '/v1/runs/{id}', headers: auth, expect: 204 });
  });

  test('CORS: only the configured origin is named; preflights need no token', async () => {
    const ok = await fetch(`${T.base}/v1/runs`, { headers: { Origin: origin } });
    assert.equal(ok.headers.get('access-control-allow-origin'), origin);
    assert.match(ok.headers.get('vary') ?? '', /Origin/);
    const other = await fetch(`${T.base}/v1/runs`, { headers: { Origin: 'https://elsewhere.example' } });
    assert.equal(other.headers.get('access-control-allow-origin'), null);
    const pre = await fetch(`${T.base}/v1/runs`, { method: 'OPTIONS', headers: { Origin: origin, 'Access-Control-Request-Method': 'POST' } });
    assert.equal(pre.status, 204);
    assert.match(pre.headers.get('access-control-allow-headers'), /Authorization/);
    const none = await fetch(`${P.base}/healthz`, { headers: { Origin: origin } });
    assert.equal(none.headers.get('access-control-allow-origin'), null, 'no origin by default with a token');
  });

  test('--protect-reads: every documented 401 is answered; the probes stay open', async () => {
    const keys = contract.documented().filter((k) => k.endsWith(' 401'));
    assert.ok(keys.length >= 10, `${keys.length} operations document 401`);
    for (const key of keys) {
      const [method, template] = key.split(' ');
      const p = template.replace('{id}', 'r1').replace('{figure}', 'statistics.png');
      const body = method === 'POST' ? {} : undefined;
      assertUnauthorized(await call(contract, P.base, method, p, { template, body, cors: null, expect: 401 }));
    }
    await call(contract, P.base, 'GET', '/healthz', { cors: null, expect: 200 });
    await call(contract, P.base, 'GET', '/readyz', { cors: null, expect: 200 });
    await call(contract, P.base, 'GET', '/v1/runs', { cors: null, headers: auth, expect: 200 });
    await call(contract, P.base, 'GET', '/metrics', { cors: null, headers: auth, expect: 200 });
  });

  test('the token appears in no log line and no error body', async () => {
    // Requests that carry it wrongly, or in the query string.
    const wrong = await fetch(`${T.base}/v1/runs/r1`, { method: 'DELETE', headers: { Authorization: `Bearer ${token}0` } });
    assert.ok(!(await wrong.text()).includes(token));
    await fetch(`${T.base}/v1/nothing?token=${token}`);
    await fetch(`${P.base}/v1/runs?token=${token}`);
    await sleep(100);
    assert.ok(T.logs.length > 5 && P.logs.length > 5);
    for (const line of [...T.logs, ...P.logs]) assert.ok(!line.includes(token), `the token leaked: ${line.slice(0, 200)}`);
    const listening = JSON.parse(T.logs.find((l) => l.includes('"listening"')));
    assert.equal(listening.token, true);
  });
});

describe('coverage', () => {
  test('every documented path, method and status was exercised', () => {
    const missing = contract.documented().filter((k) => !contract.covered.has(k));
    console.log(`# contract coverage: ${contract.covered.size} of ${contract.documented().length} (method, path, status)`);
    assert.deepEqual(missing, []);
  });
});
