// The recovery fields of a run (api/openapi.json, Recovery and RecoveryOutcome): a stern plane jam
// flown with the reconfigured autopilot returns a recovery section that validates against the
// contract and names the switch, a run without recovery has none, a sweep flown with recovery
// carries the figures per run, in its summary and in its plots, and bad recovery values (and
// recovery in a calibrated campaign) get a 422 problem at their pointer.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';

import { call, loadContract } from './lib/contract.js';
import { repoRoot, startServer } from './lib/server.js';

const specText = fs.readFileSync(path.join(repoRoot, 'api', 'openapi.json'), 'utf8');
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
let contract;
let S;

before(async () => {
  contract = await loadContract(specText);
  S = await startServer();
});

after(async () => {
  if (S) assert.equal((await S.stop()).code, 0);
});

async function runToEnd(body) {
  const post = await call(contract, S.base, 'POST', '/v1/runs', { body, expect: 201 });
  const id = post.json.id;
  for (let i = 0; i < 1200; ++i) {
    const r = await call(contract, S.base, 'GET', `/v1/runs/${id}`, { template: '/v1/runs/{id}', expect: 200 });
    if (!['queued', 'running'].includes(r.json.state)) return r.json;
    await sleep(50);
  }
  assert.fail(`${id} did not finish`);
}

function sternJam(recovery) {
  const scenario = { maneuver: { duration_s: 400 }, faults: [{ kind: 'stern_plane_jam', time_s: 250 }] };
  if (recovery) scenario.recovery = recovery;
  return { scenario };
}

describe('recovery', () => {
  test('a recovered stern plane jam reports its switch and its figures', async () => {
    const done = await runToEnd(sternJam({ enabled: true, delay_s: 10, speed_kn_after: 8, ramp_kn_per_s: 0.5 }));
    assert.equal(done.state, 'succeeded');
    const rec = done.summary.recovery;
    assert.ok(rec, 'summary.recovery is present');
    assert.equal(rec.controller, 'stern_plane_jam');
    const detection = done.summary.record.detection_time_s;
    assert.ok(rec.switch_t_s >= detection + 10 && rec.switch_t_s < detection + 10 + 0.125 + 1e-9,
      `switch at ${rec.switch_t_s} for a detection at ${detection}`);
    assert.equal(rec.from_t_s, 250);
    assert.equal(rec.band_ft, 50);
    assert.ok(Math.abs(rec.speed_kn_after - 8) < 1e-9, `speed after ${rec.speed_kn_after}`);
    assert.ok(rec.peak_depth_excursion_ft > 0);
  });

  test('a run without recovery has no recovery section', async () => {
    const done = await runToEnd(sternJam());
    assert.equal(done.state, 'succeeded');
    assert.equal(done.summary.recovery, undefined);
  });

  test('a sweep flown with recovery: every run to the end, recovery records, summary and plots', async () => {
    const body = { base: sternJam({ enabled: true }), sweep: { fault_kind: 'stern_plane_jam', first_fault_s: 100, last_fault_s: 140, step_s: 20 } };
    const post = await call(contract, S.base, 'POST', '/v1/campaigns', { body, expect: 201 });
    const id = post.json.id;
    let done;
    for (let i = 0; i < 1200 && !done; ++i) {
      const r = await call(contract, S.base, 'GET', `/v1/campaigns/${id}`, { template: '/v1/campaigns/{id}', expect: 200 });
      if (!['queued', 'running'].includes(r.json.state)) done = r.json;
      else await sleep(50);
    }
    assert.equal(done.state, 'succeeded');
    assert.equal(done.links.recovery_depth_plot, `/v1/campaigns/${id}/plots/recovery_depth.png`);
    const rec = done.summary.recovery;
    assert.equal(rec.runs, 3);
    assert.ok(rec.switched >= 1 && rec.switched <= 3, `switched ${rec.switched}`);
    assert.ok(rec.peak_depth_excursion_ft.max >= rec.depth_excursion_before_switch_ft.max);
    const records = await call(contract, S.base, 'GET', `/v1/campaigns/${id}/records`, { template: '/v1/campaigns/{id}/records', expect: 200 });
    const runs = records.json.runs;
    assert.equal(runs.length, 3);
    for (const run of runs) {
      assert.ok(run.recovery, `run ${run.index} has a recovery section`);
      assert.equal(run.recovery.from_t_s, run.fault_time_s);
      // A recovery run flies the whole maneuver: its record ends at the run's end, not at the detection.
      assert.equal(run.record.run_end_s, 400);
    }
    const csv = await call(contract, S.base, 'GET', `/v1/campaigns/${id}/records`, { template: '/v1/campaigns/{id}/records', headers: { Accept: 'text/csv' }, expect: 200 });
    const header = csv.text.split('\n')[0].split(',');
    for (const column of ['switch_t_s', 'controller', 'peak_depth_excursion_ft', 'depth_excursion_before_switch_ft', 'return_within_band_s']) {
      assert.ok(header.includes(column), `CSV column ${column} in ${header}`);
    }
    for (const figure of ['recovery_depth.png', 'recovery_heading.png']) {
      const png = await call(contract, S.base, 'GET', `/v1/campaigns/${id}/plots/${figure}`, { template: '/v1/campaigns/{id}/plots/{figure}', expect: 200 });
      assert.equal(png.contentType, 'image/png');
      assert.equal(png.buffer.subarray(1, 4).toString(), 'PNG');
    }
  });

  test('a campaign without recovery has no recovery plots', async () => {
    const body = { base: sternJam(), sweep: { fault_kind: 'stern_plane_jam', first_fault_s: 100, last_fault_s: 120, step_s: 20 } };
    const post = await call(contract, S.base, 'POST', '/v1/campaigns', { body, expect: 201 });
    const id = post.json.id;
    for (let i = 0; i < 1200; ++i) {
      const r = await call(contract, S.base, 'GET', `/v1/campaigns/${id}`, { template: '/v1/campaigns/{id}', expect: 200 });
      if (!['queued', 'running'].includes(r.json.state)) break;
      await sleep(50);
    }
    await call(contract, S.base, 'GET', `/v1/campaigns/${id}/plots/recovery_depth.png`, { template: '/v1/campaigns/{id}/plots/{figure}', expect: 404 });
  });

  test('a calibrated campaign with recovery -> 422 at its pointer', async () => {
    const base = sternJam({ enabled: true });
    base.detector = { calibration_id: 'cal-1' };
    const body = { base, sweep: { fault_kind: 'stern_plane_jam', first_fault_s: 100, last_fault_s: 140, step_s: 20 } };
    const r = await call(contract, S.base, 'POST', '/v1/campaigns', { body, expect: 422 });
    assert.ok(r.json.errors.some((e) => e.pointer === '/base/scenario/recovery/enabled'), r.text);
  });

  const bad = [
    [{ enabled: 'yes' }, '/scenario/recovery/enabled'],
    [{ enabled: true, delay_s: -1 }, '/scenario/recovery/delay_s'],
    [{ enabled: true, speed_kn_after: 1 }, '/scenario/recovery/speed_kn_after'],
    [{ enabled: true, ramp_kn_per_s: 0 }, '/scenario/recovery/ramp_kn_per_s'],
    [{ enabled: true, speed_after_kn: 6 }, '/scenario/recovery/speed_after_kn'],
  ];
  for (const [recovery, pointer] of bad) {
    test(`${JSON.stringify(recovery)} -> 422 at ${pointer}`, async () => {
      const r = await call(contract, S.base, 'POST', '/v1/runs', { body: sternJam(recovery), expect: 422 });
      assert.ok(r.json.errors.some((e) => e.pointer === pointer && e.rule.length > 0), r.text);
    });
  }
});
