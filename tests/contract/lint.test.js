// Linters: ESLint's recommended rules on the page's scripts (web/*.js, browser globals), and
// Spectral's OpenAPI ruleset (spectral:oas) on api/openapi.json, with no finding of any severity.
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath } from 'node:url';
import js from '@eslint/js';
import { ESLint } from 'eslint';
import globals from 'globals';

import { repoRoot } from './lib/server.js';

const here = path.dirname(fileURLToPath(import.meta.url));

test('the page scripts pass ESLint', async () => {
  const eslint = new ESLint({
    cwd: repoRoot,
    overrideConfigFile: true,
    overrideConfig: [
      js.configs.recommended,
      { files: ['web/**/*.js'], languageOptions: { ecmaVersion: 2023, sourceType: 'script', globals: globals.browser } },
    ],
  });
  const results = await eslint.lintFiles(['web/*.js']);
  assert.ok(results.length >= 2, 'the page has scripts');
  const messages = results.flatMap((r) => r.messages.map((m) => `${path.relative(repoRoot, r.filePath)}:${m.line}:${m.column} ${m.ruleId}: ${m.message}`));
  assert.deepEqual(messages, []);
});

test('api/openapi.json passes Spectral spectral:oas with no finding', () => {
  const spectral = path.join(here, 'node_modules', '.bin', 'spectral');
  const out = spawnSync(spectral, ['lint', path.join(repoRoot, 'api', 'openapi.json'), '--ruleset', path.join(here, 'spectral.yaml'), '--format', 'json', '--quiet'], { encoding: 'utf8' });
  assert.equal(out.error, undefined);
  const findings = JSON.parse(out.stdout || '[]').map((f) => `${f.code} at ${f.path.join('.')}: ${f.message}`);
  assert.deepEqual(findings, []);
});
