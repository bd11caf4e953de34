// docker/Dockerfile: lint (dockerfile-utils; no container engine runs in CTest), its shape, the
// build stage's packages in step with scripts/install-deps.sh and its build flags with
// scripts/test.sh. tests/container/ builds and runs the image.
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
  const build = dockerfile.slice(0, dockerfile.indexOf('AS runtime'));
  assert.match(build, /ctest --test-dir build[^&]*\$SUBFDC_CTEST_ARGS/);
  // By default the image build runs a smoke test, not CI's whole suite a second time: the
  // contract tests, the one run of them on Debian's Node.js 18.
  assert.match(build, /^ARG SUBFDC_CTEST_ARGS="-R \^contract_tests\$"$/m);
  // and builds only the binaries `cmake --install` installs, each of them (a missing one fails
  // the install step).
  const targets = build.match(/^ARG SUBFDC_BUILD_TARGETS="([^"]*)"$/m)[1].split(' ');
  const installed = fs.readdirSync(repoRoot)
    .map((dir) => path.join(repoRoot, dir, 'CMakeLists.txt'))
    .filter((file) => fs.existsSync(file))
    .flatMap((file) => [...fs.readFileSync(file, 'utf8').matchAll(/install\(TARGETS (\S+)/g)])
    .map((m) => m[1]);
  assert.deepEqual(targets.sort(), installed.sort());
  assert.match(build, /cmake --build build[^&]*--target \$SUBFDC_BUILD_TARGETS/);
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

test('the build stage configures as scripts/test.sh (CI) does and installs stripped', () => {
  const script = fs.readFileSync(path.join(repoRoot, 'scripts', 'test.sh'), 'utf8');
  const ci = script.match(/^cmake -S \. -B build (.*)$/m)[1].trim().split(/\s+/);
  const build = dockerfile.slice(0, dockerfile.indexOf('AS runtime'));
  const image = build.match(/cmake -S \. -B build ([^&]*)&&/)[1].split(/[\s\\]+/).filter(Boolean);
  assert.deepEqual(ci.filter((flag) => !image.includes(flag)), [], 'flags CI builds with');
  // Beyond CI's flags the image may only leave the benchmarks out (it does not ship them).
  assert.deepEqual(image.filter((flag) => !ci.includes(flag)), ['-DSUBFDC_BUILD_BENCHMARKS=OFF']);
  assert.match(build, /cmake --install build --prefix \S+ --strip/);
});
