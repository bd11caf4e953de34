// docker/Dockerfile: lint (dockerfile-utils; no Docker engine runs here), the shape the issue asks
// for, and the build stage's packages in step with scripts/install-deps.sh.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { test } from 'node:test';
import { validate } from 'dockerfile-utils';

import { repoRoot } from './lib/server.js';

const dockerfile = fs.readFileSync(path.join(repoRoot, 'docker', 'Dockerfile'), 'utf8');

test('the Dockerfile lints clean', () => {
  const problems = validate(dockerfile);
  assert.deepEqual(problems.map((p) => `${p.range.start.line + 1}: ${p.message}`), []);
});

test('multi-stage on bookworm, non-root, HEALTHCHECK through the binary, STOPSIGNAL', () => {
  const froms = [...dockerfile.matchAll(/^FROM\s+(\S+)\s+AS\s+(\S+)/gm)].map((m) => [m[1], m[2]]);
  assert.deepEqual(froms, [['debian:bookworm', 'build'], ['debian:bookworm-slim', 'runtime']]);
  const runtime = dockerfile.slice(dockerfile.indexOf('AS runtime'));
  assert.match(runtime, /^USER\s+subfdc$/m);
  assert.match(runtime, /^HEALTHCHECK[\s\S]*CMD \["subfdc-server", "--healthcheck"\]/m);
  assert.match(runtime, /^STOPSIGNAL\s+SIGTERM$/m);
  assert.doesNotMatch(runtime, /-dev\b/, 'no -dev packages in the runtime stage');
  assert.match(dockerfile.slice(0, dockerfile.indexOf('AS runtime')), /ctest --test-dir build/);
  const compose = fs.readFileSync(path.join(repoRoot, 'docker', 'compose.yaml'), 'utf8');
  assert.match(compose, /dockerfile: docker\/Dockerfile/);
  assert.ok(fs.existsSync(path.join(repoRoot, '.dockerignore')));
});

test('the build stage installs what scripts/install-deps.sh installs', () => {
  const script = fs.readFileSync(path.join(repoRoot, 'scripts', 'install-deps.sh'), 'utf8');
  const list = script.slice(script.indexOf('packages=('), script.indexOf('\n)', script.indexOf('packages=(')));
  const wanted = list.split('\n').slice(1).map((l) => l.replace(/#.*/, '').trim()).join(' ').split(/\s+/).filter(Boolean);
  wanted.push('nodejs', 'npm');  // install-deps adds them when no Node.js is present
  const build = dockerfile.slice(0, dockerfile.indexOf('AS runtime'));
  const installed = new Set(build.match(/apt-get install[^&]*/)[0].split(/[\s\\]+/));
  assert.deepEqual(wanted.filter((p) => !installed.has(p)), []);
});
