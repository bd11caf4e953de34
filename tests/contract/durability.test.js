// Durable jobs: a server is killed with SIGKILL while a campaign runs and a run waits,
// and a new server on the same data directory must give back every finished job with the very
// same bytes (status, block stream, samples, records, summary, plots), the interrupted ones as
// failed "interrupted by restart", and new ids after the old ones. Also: the data directory is
// locked against a second server, and the age limit removes finished jobs and counts them.
import assert from 'node:assert/strict';
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { after, describe, test } from 'node:test';

import { call, loadContract, readStream } from './lib/contract.js';
import { freshDataDir, repoRoot, startServer } from './lib/server.js';
import { slowIntegrator, slowRun } from './lib/slow_work.js';

const contract = await loadContract(fs.readFileSync(path.join(repoRoot, 'api', 'openapi.json'), 'utf8'));
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const servers = [];
after(async () => {
  for (const s of servers) await s.kill();
});

async function start(args) {
  const s = await startServer(args);
  servers.push(s);
  return s;
}

async function post(server, kind, body) {
  const r = await call(contract, server.base, 'POST', `/v1/${kind}s`, { body, expect: 201 });
  return r.json.id;
}

async function status(server, kind, id) {
  return call(contract, server.base, 'GET', `/v1/${kind}s/${id}`, { template: `/v1/${kind}s/{id}`, expect: 200 });
}

async function waitState(server, kind, id, states, timeoutMs = 60000) {
  const begin = Date.now();
  for (;;) {
    const r = await status(server, kind, id);
    if (states.includes(r.json.state)) return r.json;
    assert.ok(Date.now() - begin < timeoutMs, `${id} stayed ${r.json.state}`);
    await sleep(25);
  }
}

// Everything a client can read of a finished run or campaign, as bytes.
async function runDocuments(server, id) {
  const get = (p, template, headers = {}) =>
    call(contract, server.base, 'GET', p, { template, headers, expect: 200 }).then((r) => r.buffer);
  const stream = await readStream(contract, server.base, id);
  return {
    status: (await status(server, 'run', id)).text,
    blocks: JSON.stringify(stream.items),
    samplesCsv: await get(`/v1/runs/${id}/samples`, '/v1/runs/{id}/samples', { Accept: 'text/csv' }),
    samplesJson: await get(`/v1/runs/${id}/samples`, '/v1/runs/{id}/samples'),
    trajectory: await get(`/v1/runs/${id}/plots/trajectory.png`, '/v1/runs/{id}/plots/{figure}'),
  };
}

async function campaignDocuments(server, id, withPlot) {
  const get = (p, template, headers = {}) =>
    call(contract, server.base, 'GET', p, { template, headers, expect: 200 }).then((r) => r.buffer);
  const docs = {
    status: (await status(server, 'campaign', id)).text,
    records: await get(`/v1/campaigns/${id}/records`, '/v1/campaigns/{id}/records'),
    recordsCsv: await get(`/v1/campaigns/${id}/records?format=csv`, '/v1/campaigns/{id}/records'),
    summary: await get(`/v1/campaigns/${id}/summary`, '/v1/campaigns/{id}/summary'),
  };
  if (withPlot) docs.plot = await get(`/v1/campaigns/${id}/plots/sweep.png`, '/v1/campaigns/{id}/plots/{figure}');
  return docs;
}

function assertSameDocuments(before, after, what) {
  for (const key of Object.keys(before)) {
    assert.ok(Buffer.from(before[key]).equals(Buffer.from(after[key])), `${what}: ${key} differs after the restart`);
  }
}

const sweep = (kind, durationS) => ({
  sweep: { fault_kind: kind, first_fault_s: 100, last_fault_s: 500, step_s: 20 },
  base: { scenario: { maneuver: { duration_s: durationS } } },
});

describe('restart after SIGKILL', () => {
  test('finished jobs come back byte for byte, interrupted ones as failed', async () => {
    const dataDir = freshDataDir();
    const args = ['--data-dir', dataDir, '--workers', '1', '--campaign-threads', '1'];
    const first = await start(args);
    const run = await post(first, 'run', { scenario: { faults: [{ kind: 'stern_plane_jam', time_s: 250 }] } });
    const shortSweep = await post(first, 'campaign', sweep('rudder_jam', 600));
    const plottedSweep = await post(first, 'campaign', sweep('stern_plane_jam', 600));
    await waitState(first, 'run', run, ['succeeded']);
    for (const id of [shortSweep, plottedSweep]) await waitState(first, 'campaign', id, ['succeeded']);
    const cancelled = await post(first, 'run', slowRun(2000, 1900));
    await call(contract, first.base, 'DELETE', `/v1/runs/${cancelled}`, { template: '/v1/runs/{id}' });
    await waitState(first, 'run', cancelled, ['cancelled']);

    const runBefore = await runDocuments(first, run);
    const cancelledBefore = (await status(first, 'run', cancelled)).text;
    // The short sweep's plot is never asked for before the kill: after it, the server must
    // regenerate the campaign (and check it against the stored records) to draw it.
    const sweepBefore = await campaignDocuments(first, shortSweep, false);
    const sweepPlotReference = await campaignDocuments(first, plottedSweep, true);

    // One worker: a long campaign occupies it, a run waits in the queue.
    const longCampaign = await post(first, 'campaign', {
      sweep: { fault_kind: 'rudder_jam', first_fault_s: 100, last_fault_s: 1900, step_s: 1 },
      base: { scenario: { maneuver: { duration_s: 2000 }, integrator: slowIntegrator } },
    });
    await waitState(first, 'campaign', longCampaign, ['running']);
    const waiting = await post(first, 'run', { scenario: { maneuver: { duration_s: 600 } } });
    assert.equal((await status(first, 'run', waiting)).json.state, 'queued');
    const killed = await first.kill();
    assert.equal(killed.signal, 'SIGKILL');

    const second = await start(args);
    assertSameDocuments(runBefore, await runDocuments(second, run), run);
    assert.equal((await status(second, 'run', cancelled)).text, cancelledBefore);
    assertSameDocuments(sweepBefore, await campaignDocuments(second, shortSweep, false), shortSweep);
    assertSameDocuments(sweepPlotReference, await campaignDocuments(second, plottedSweep, true), plottedSweep);
    const regeneratedPlot = await call(contract, second.base, 'GET', `/v1/campaigns/${shortSweep}/plots/sweep.png`,
      { template: '/v1/campaigns/{id}/plots/{figure}', expect: 200 });
    assert.equal(regeneratedPlot.contentType, 'image/png');

    for (const [kind, id] of [['campaign', longCampaign], ['run', waiting]]) {
      const s = (await status(second, kind, id)).json;
      assert.equal(s.state, 'failed', `${id} after the restart`);
      assert.equal(s.error, 'interrupted by restart');
      assert.ok(s.times.finished_at, `${id} has a finish time`);
    }
    const metrics = await (await fetch(`${second.base}/metrics`)).text();
    assert.match(metrics, /^subfdc_jobs_interrupted_total 2$/m);

    // New ids follow the old ones: nothing is overwritten.
    const next = await post(second, 'run', { scenario: { maneuver: { duration_s: 60 } } });
    assert.equal(Number(next.slice(2)), Number(waiting.slice(2)) + 1);
    await waitState(second, 'run', next, ['succeeded']);

    // A removed job stays removed across a restart.
    await call(contract, second.base, 'DELETE', `/v1/runs/${run}`, { template: '/v1/runs/{id}', expect: 204 });
    assert.equal((await second.stop()).code, 0);
    const third = await start(args);
    await call(contract, third.base, 'GET', `/v1/runs/${run}`, { template: '/v1/runs/{id}', expect: 404 });
    assert.equal((await status(third, 'run', next)).json.state, 'succeeded');

    // Stored results that a regeneration does not reproduce are never served as samples: change
    // one stored block of the run and restart (the regeneration happens on the first samples
    // request, as the run's samples were never read).
    assert.equal((await third.stop()).code, 0);
    const edit = spawnSync('/usr/bin/python3', ['-c', `
import sqlite3, sys
db = sqlite3.connect(sys.argv[1])
(blocks,) = db.execute("SELECT blocks FROM jobs WHERE id = ?", (sys.argv[2],)).fetchone()
changed = blocks.replace('"index":0,', '"index":0,"edited":true,', 1)
assert changed != blocks
db.execute("UPDATE jobs SET blocks = ? WHERE id = ?", (changed, sys.argv[2]))
db.commit()`, path.join(dataDir, 'jobs.sqlite3'), next], { encoding: 'utf8' });
    assert.equal(edit.status, 0, edit.stderr);
    const fourth = await start(args);
    assert.equal((await status(fourth, 'run', next)).json.state, 'succeeded');
    const samples = await fetch(`${fourth.base}/v1/runs/${next}/samples`);
    assert.equal(samples.status, 500);
    assert.equal(samples.headers.get('content-type'), 'application/problem+json');
    assert.match((await samples.json()).detail, new RegExp(`run ${next} regenerated from its request`));
  });

  test('a finished calibration and evaluation come back byte for byte and are reused after it', async () => {
    const dataDir = freshDataDir();
    const args = ['--data-dir', dataDir, '--workers', '1', '--campaign-threads', '2'];
    const first = await start(args);
    const scenario = { maneuver: { duration_s: 200 }, noise: { variables: [{ variable: 'depth', distribution: 'uniform', amplitude_ft: 0.224 }] } };
    const cal = await post(first, 'calibration', { scenario, calibration: { model_runs: 20, threshold_runs: 10, false_alarm_per_run: 0.01 } });
    await waitState(first, 'calibration', cal, ['succeeded']);
    const evaluation = { calibration_id: cal, evaluation: { first_seed: 5001, seeds: 2, fault_seeds: 1, kinds: ['stern_plane_jam'], first_fault_s: 80, last_fault_s: 120 } };
    const ev = await post(first, 'evaluation', evaluation);
    await waitState(first, 'evaluation', ev, ['succeeded']);
    const campaign = await post(first, 'campaign', { base: { scenario, detector: { calibration_id: cal } }, noise_study: { seeds: 1, fault_time_s: 100 } });
    await waitState(first, 'campaign', campaign, ['succeeded']);
    const get = (server, p, template, headers = {}) =>
      call(contract, server.base, 'GET', p, { template, headers, expect: 200 }).then((r) => r.buffer);
    const documents = async (server) => ({
      calibration: (await status(server, 'calibration', cal)).text,
      model: await get(server, `/v1/calibrations/${cal}/model`, '/v1/calibrations/{id}/model'),
      evaluation: (await status(server, 'evaluation', ev)).text,
      runs: await get(server, `/v1/evaluations/${ev}/runs`, '/v1/evaluations/{id}/runs'),
      runsCsv: await get(server, `/v1/evaluations/${ev}/runs?format=csv`, '/v1/evaluations/{id}/runs'),
      campaign: (await status(server, 'campaign', campaign)).text,
      campaignSummary: await get(server, `/v1/campaigns/${campaign}/summary`, '/v1/campaigns/{id}/summary'),
      campaignRecords: await get(server, `/v1/campaigns/${campaign}/records`, '/v1/campaigns/{id}/records'),
    });
    const before = await documents(first);
    // A calibration still running when the server dies.
    const running = await post(first, 'calibration', { scenario, calibration: { model_runs: 3000, threshold_runs: 3000 } });
    await waitState(first, 'calibration', running, ['running']);
    assert.equal((await first.kill()).signal, 'SIGKILL');

    const second = await start(args);
    assertSameDocuments(before, await documents(second), cal);
    const interrupted = (await status(second, 'calibration', running)).json;
    assert.equal(interrupted.state, 'failed');
    assert.equal(interrupted.error, 'interrupted by restart');
    // The restored calibration (read back from its stored model) evaluates the same seeds to the
    // same runs, bit for bit.
    const again = await post(second, 'evaluation', evaluation);
    assert.equal(Number(again.slice(3)), Number(ev.slice(3)) + 1);
    await waitState(second, 'evaluation', again, ['succeeded']);
    const runsAgain = await get(second, `/v1/evaluations/${again}/runs?format=csv`, '/v1/evaluations/{id}/runs');
    assert.ok(Buffer.from(runsAgain).equals(Buffer.from(before.runsCsv)), 'the reloaded calibration judges otherwise');
    assert.equal((await second.stop()).code, 0);
  });

  test('a second server on the same data directory refuses to start', async () => {
    const dataDir = freshDataDir();
    await start(['--data-dir', dataDir]);
    await assert.rejects(startServer(['--data-dir', dataDir]), /in use by another subfdc-server/);
  });
});

describe('storage failure', () => {
  test('a job that cannot be stored is refused with 503, not accepted and lost', async () => {
    const dataDir = freshDataDir();
    const s = await start(['--data-dir', dataDir]);
    // Another process holds the database's write lock (BEGIN EXCLUSIVE) for longer than the
    // server's 5 s busy timeout; its "locked" line says when it has it.
    const holder = spawn('/usr/bin/python3', ['-c', `
import sqlite3, sys, time
db = sqlite3.connect(sys.argv[1], isolation_level=None)
db.execute("BEGIN EXCLUSIVE")
print("locked", flush=True)
time.sleep(7)
db.execute("COMMIT")`, path.join(dataDir, 'jobs.sqlite3')], { stdio: ['ignore', 'pipe', 'inherit'] });
    const released = new Promise((resolve) => holder.once('close', resolve));
    await new Promise((resolve) => holder.stdout.once('data', resolve));
    const refused = await call(contract, s.base, 'POST', '/v1/runs', { body: { scenario: { maneuver: { duration_s: 60 } } }, expect: 503 });
    assert.match(refused.json.detail, /could not be stored/);
    const list = await call(contract, s.base, 'GET', '/v1/runs', { expect: 200 });
    assert.equal(list.json.runs.length, 0, 'the refused run is not listed');
    assert.equal(await released, 0);
    const id = await post(s, 'run', { scenario: { maneuver: { duration_s: 60 } } });
    await waitState(s, 'run', id, ['succeeded']);
  });
});

describe('retention by age', () => {
  test('finished jobs older than the limit are removed and counted', async () => {
    const s = await start(['--max-retained-age-s', '1']);
    const id = await post(s, 'run', { scenario: { maneuver: { duration_s: 60 } } });
    await waitState(s, 'run', id, ['succeeded']);
    const begin = Date.now();
    for (;;) {
      const r = await call(contract, s.base, 'GET', `/v1/runs/${id}`, { template: '/v1/runs/{id}' });
      if (r.status === 404) break;
      assert.ok(Date.now() - begin < 5000, 'the run outlived its age limit by 4 s');
      await sleep(50);
    }
    // The janitor counts the removal just after the job leaves the store (and its row the database).
    const counted = /^subfdc_jobs_evicted_total\{kind="run",reason="age"\} 1$/m;
    for (const removedAt = Date.now(); ;) {
      if (counted.test(await (await fetch(`${s.base}/metrics`)).text())) break;
      assert.ok(Date.now() - removedAt < 1000, 'the removal by age was not counted in /metrics');
      await sleep(20);
    }
  });
});
