// The curl walkthrough of README.md ("The HTTP server"): every ```sh block, in order, in one bash, against a freshly
// started server (its URL substituted for http://127.0.0.1:8080), so the examples cannot rot.
import assert from 'node:assert/strict';
import { execFile } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { promisify } from 'node:util';
import { after, before, test } from 'node:test';

import { repoRoot, startServer } from './lib/server.js';

let server;
before(async () => {
  server = await startServer();
});
after(async () => {
  assert.equal((await server.stop()).code, 0);
});

test('the README curl examples run and give what the text says', async () => {
  const markdown = fs.readFileSync(path.join(repoRoot, 'README.md'), 'utf8');
  const blocks = [...markdown.matchAll(/```sh\n([\s\S]*?)```/g)].map((m) => m[1]);
  assert.ok(blocks.length >= 5, 'the walkthrough has its blocks');
  const script = ['set -euo pipefail', ...blocks].join('\n').replaceAll('http://127.0.0.1:8080', server.base);
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'subfdc-docs-'));
  const start = Date.now();
  const { stdout } = await promisify(execFile)('bash', ['-c', script], { cwd: dir, timeout: 120000 });
  const seconds = (Date.now() - start) / 1000;
  console.log(`# docs walkthrough took ${seconds.toFixed(2)} s`);
  assert.match(stdout, /^\/v1\/runs\/r-1$/m);
  const end = JSON.parse(stdout.split('\n').find((l) => l.startsWith('{"blocks"')));
  assert.equal(end.type, 'end');
  assert.equal(end.detection.fault_class, 'stern_plane_jam');
  assert.match(stdout, /^id: 131$/m, 'SSE resumed after block 130');
  assert.match(stdout, /"outcome":"correct"/);
  assert.match(stdout, /"total":21/);
  assert.match(stdout, /"pointer":"\/scenario\/maneuver\/duration_s"/);
  for (const png of ['trajectory.png', 'statistics.png', 'timeseries.png', 'sweep.png']) {
    const bytes = fs.readFileSync(path.join(dir, png));
    assert.equal(bytes.subarray(1, 4).toString(), 'PNG', png);
  }
  assert.match(fs.readFileSync(path.join(dir, 'samples.csv'), 'utf8'), /^t_s,reference_depth_ft,/);
  fs.rmSync(dir, { recursive: true, force: true });
});
