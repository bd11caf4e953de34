// The page at / in headless Chromium and Firefox (Debian's chromium and firefox-esr, driven by
// puppeteer-core): the paper's scenario with a stern plane jam at 250 s goes through the form,
// the chart receives every block of the stream, the decision and the three figures show, a 422
// shows beside its field, a sweep finishes with its summary and figure, a noise study is
// cancelled, two runs show side by side; in Chromium also: /docs renders the document by tag, and
// with a token and --protect-reads the page asks for it. No console error and no request outside
// the server's origin anywhere. Chromium writes a screenshot after the run to
// SUBFDC_PAGE_SCREENSHOT (when set) and prints the page's size and first paint.
// Run: SUBFDC_SERVER_BIN=build/bin/subfdc-server node --test browser/page.js (CTest does; Firefox
// runs when SUBFDC_FIREFOX names it).
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { after, before, describe, test } from 'node:test';
import puppeteer from 'puppeteer-core';

import { startServer } from '../lib/server.js';

const chromiumPath = process.env.SUBFDC_CHROMIUM ?? '/usr/bin/chromium';
const firefoxPath = process.env.SUBFDC_FIREFOX;
let S;
const browsers = [];

/// A browser of the test's own: the tests run at once, and a page in a background tab of a shared
/// browser would not paint.
async function launch(kind) {
  const browser = kind === 'firefox'
    ? await puppeteer.launch({ browser: 'firefox', executablePath: firefoxPath, headless: true })
    : await puppeteer.launch({
      executablePath: chromiumPath,
      headless: true,
      // Root in CI: Chromium's sandbox needs an unprivileged user.
      args: ['--no-sandbox', '--disable-gpu', '--no-first-run', '--disable-extensions'],
    });
  browser.kind = kind;
  browsers.push(browser);
  return browser;
}

before(async () => {
  S = await startServer();
});

after(async () => {
  for (const b of browsers) await b.close();
  if (S) assert.equal((await S.stop()).code, 0);
});

/// A page that records console errors (with the step they came in) and every request that
/// leaves `origin`.
async function openPage(browser, origin) {
  const page = await browser.newPage();
  await page.setViewport({ width: 1280, height: 800 });
  const watch = { step: 'load', errors: [], outside: [], pageFiles: [] };
  page.on('console', (msg) => {
    if (msg.type() === 'error') watch.errors.push({ step: watch.step, text: msg.text() });
  });
  page.on('pageerror', (e) => watch.errors.push({ step: watch.step, text: String(e) }));
  page.on('request', (req) => {
    const url = req.url();
    if (!url.startsWith(`${origin}/`) && !url.startsWith('blob:') && !url.startsWith('data:')) watch.outside.push(url);
  });
  if (browser.kind === 'chromium') page.on('response', async (res) => {
    const { pathname } = new URL(res.url());
    if (res.url().startsWith(origin) && (pathname === '/' || pathname.startsWith('/ui/'))) {
      // Sent size (gzip when the browser accepts it) and decoded size.
      const sent = Number(res.headers()['content-length']);
      watch.pageFiles.push({ pathname, sent, bytes: (await res.buffer()).length });
    }
  });
  return { page, watch };
}

/// Sets a generated field (by its JSON pointer) as typing would, then leaves it.
async function setField(page, pointer, value) {
  const selector = `[data-pointer="${pointer}"]`;
  await page.waitForSelector(selector);
  const tag = await page.$eval(selector, (el) => el.tagName);
  if (tag === 'SELECT') {
    await page.select(selector, String(value));
    return;
  }
  await page.$eval(selector, (el) => { el.value = ''; });
  await page.type(selector, String(value));
  await page.keyboard.press('Tab');
}

async function json(base, path) {
  const res = await fetch(base + path);
  assert.equal(res.status, 200, path);
  return res.json();
}

function onlyExpectedErrors(watch, expected) {
  const unexpected = watch.errors.filter((e) => !(expected[e.step] && expected[e.step].test(e.text)));
  assert.deepEqual(unexpected, [], 'console errors');
  assert.deepEqual(watch.outside, [], 'requests outside the server');
}

/// The page's whole walk in a browser of `kind`, on a server of its own (the runs list starts
/// empty).
async function walkThrough(t, kind) {
  const browser = await launch(kind);
  const S = await startServer();
  try {
    await walk(t, browser, S);
  } finally {
    assert.equal((await S.stop()).code, 0);
  }
}

async function walk(t, browser, S) {
  const { page, watch } = await openPage(browser, S.base);
  await page.goto(`${S.base}/`, { waitUntil: 'load' });
  await page.waitForSelector('body[data-ready="true"]', { timeout: 15000 });

  // The form holds the paper's values, each with its unit.
  const paper = await json(S.base, '/v1/scenarios/paper');
  const length = await page.$eval('[data-pointer="/scenario/vehicle/length_m"]', (el) => ({ value: el.value, label: el.labels[0].textContent }));
  assert.equal(Number(length.value), paper.scenario.vehicle.length_m);
  assert.match(length.label, /\(m\)/);

  watch.step = 'run';
  await page.click('button[data-add="/scenario/faults"]');
  await setField(page, '/scenario/faults/0/kind', 'stern_plane_jam');
  await setField(page, '/scenario/faults/0/time_s', 250);
  await page.focus('#run-submit');
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => document.querySelector('#decision').dataset.state !== undefined, { timeout: 30000 });
  const decision = await page.$eval('#decision', (el) => el.textContent);
  assert.match(decision, /stern plane jam at 254\.875 s/);
  const runId = await page.$eval('#chart', (el) => el.dataset.run);
  const run = await json(S.base, `/v1/runs/${runId}`);
  assert.equal(run.state, 'succeeded');
  assert.deepEqual(run.request.scenario.faults, [{ kind: 'stern_plane_jam', time_s: 250 }]);
  const charted = await page.$eval('#chart', (el) => Number(el.dataset.blocks));
  assert.equal(charted, run.summary.blocks, 'the chart has every block of the run');
  assert.ok(charted > 0);
  await page.waitForFunction(() => {
    const imgs = [...document.querySelectorAll('#plots img')];
    return imgs.length === 3 && imgs.every((i) => i.complete && i.naturalWidth > 0);
  }, { timeout: 30000 });
  if (browser.kind === 'chromium' && process.env.SUBFDC_PAGE_SCREENSHOT) {
    await page.evaluate(() => window.scrollTo(0, 0));
    await page.screenshot({ path: process.env.SUBFDC_PAGE_SCREENSHOT, fullPage: true });
  }

  // A bad value: the server's 422 shows beside the field its pointer names.
  watch.step = '422';
  await setField(page, '/scenario/faults/0/time_s', -5);
  await page.click('#run-submit');
  const slot = '[data-error-for="/scenario/faults/0/time_s"]';
  await page.waitForFunction((s) => document.querySelector(s).textContent !== '', {}, slot);
  const shown = await page.$eval(slot, (el) => ({
    text: el.textContent,
    besideInput: el.parentElement.querySelector('[data-pointer="/scenario/faults/0/time_s"]')?.getAttribute('aria-invalid'),
  }));
  assert.match(shown.text, /-5/);
  assert.equal(shown.besideInput, 'true');
  await setField(page, '/scenario/faults/0/time_s', 250);

  // A sweep runs to its summary and figure.
  watch.step = 'campaigns';
  await page.select('#campaign-kind', 'sweep');
  await page.click('#campaign-submit');
  await page.waitForFunction(() => document.querySelector('#campaign-view').dataset.state === 'succeeded', { timeout: 30000 });
  await page.waitForFunction(() => {
    const img = document.querySelector('#campaign-view img');
    return img && img.complete && img.naturalWidth > 0 && document.querySelector('#campaign-view table');
  }, { timeout: 30000 });

  // A noise study (the base gets the paper's depth noise) is cancelled from the page.
  await page.click('button[data-add="/scenario/noise/variables"]');
  // A noise variable's fields carry its unit: choosing pitch renames them, keeping the level.
  await page.select('[data-pointer="/scenario/noise/variables/0/variable"]', 'pitch');
  await page.waitForSelector('[data-pointer="/scenario/noise/variables/0/amplitude_deg"]');
  assert.equal(await page.$eval('[data-pointer="/scenario/noise/variables/0/amplitude_deg"]', (el) => el.value), '0.224');
  // The default integrator finishes such a study in about a second: a slow one (CVODE BDF at
  // 1e-12) keeps it running until the page cancels it.
  await setField(page, '/scenario/integrator/method', 'bdf');
  await setField(page, '/scenario/integrator/relative_tolerance', 1e-12);
  await page.select('#campaign-kind', 'noise_study');
  await setField(page, '/noise_study/seeds', 500);
  await page.click('#campaign-submit');
  await page.waitForSelector('button[data-cancel-campaign]', { timeout: 10000 });
  // Found and clicked in one task: the view is redrawn every 300 ms while the campaign runs.
  const campaignId = await page.evaluate(() => {
    const cancel = document.querySelector('button[data-cancel-campaign]');
    cancel.click();
    return cancel.dataset.cancelCampaign;
  });
  await page.waitForFunction(() => document.querySelector('#campaign-view').dataset.state === 'cancelled', { timeout: 20000 });
  const campaign = await json(S.base, `/v1/campaigns/${campaignId}`);
  assert.equal(campaign.state, 'cancelled');
  assert.ok(campaign.progress.runs_done < campaign.progress.runs_total);
  await setField(page, '/scenario/integrator/method', 'rk3_fixed');

  // A second run (a rudder jam), then the two side by side.
  watch.step = 'compare';
  await setField(page, '/scenario/faults/0/kind', 'rudder_jam');
  await page.click('#run-submit');
  await page.waitForFunction((first) => document.querySelector('#chart').dataset.run !== first && document.querySelector('#decision').dataset.state !== undefined, { timeout: 30000 }, runId);
  // Clicked from within the page: on a loaded CI machine Firefox's clickable-point lookup once
  // failed for this button ("Node is either not clickable or not an Element") while the new
  // run's figures above it may still have been loading and moving it.
  await page.evaluate(() => document.querySelector('#runs-refresh').click());
  await page.waitForFunction(() => document.querySelectorAll('#runs-table tbody input[type=checkbox]').length === 2);
  // In one task: the list may be redrawn between two clicks.
  await page.evaluate(() => {
    for (const box of document.querySelectorAll('#runs-table tbody input[type=checkbox]')) box.click();
    document.querySelector('#runs-compare').click();
  });
  await page.waitForFunction(() => {
    const imgs = [...document.querySelectorAll('#compare img')];
    return imgs.length === 4 && imgs.every((i) => i.complete && i.naturalWidth > 0);
  }, { timeout: 30000 });
  const columns = await page.$$eval('#compare > div p', (ps) => ps.map((p) => p.textContent));
  assert.match(columns.join('\n'), /rudder jam at 250 s/);
  assert.match(columns.join('\n'), /stern plane jam at 254\.875 s/);

  onlyExpectedErrors(watch, { 422: /status of 422/ });
  await page.close();
}

// Alone, before the others start: the page's own files (bodies as sent, and decoded) and its
// first contentful paint on a cold load.
test('the page\'s size and first paint', async (t) => {
  const { page, watch } = await openPage(await launch('chromium'), S.base);
  await page.goto(`${S.base}/`, { waitUntil: 'load' });
  await page.waitForSelector('body[data-ready="true"]', { timeout: 15000 });
  const paint = await page.evaluate(() => performance.getEntriesByName('first-contentful-paint')[0]?.startTime);
  const sum = (key) => watch.pageFiles.reduce((n, f) => n + f[key], 0);
  const load = { files: watch.pageFiles.length, bytes_sent: sum('sent'), bytes: sum('bytes'), first_contentful_paint_ms: paint };
  t.diagnostic(`page: ${JSON.stringify(load)}`);
  assert.equal(load.files, 5, 'the page loads its five files');
  assert.ok(load.bytes > load.bytes_sent && load.first_contentful_paint_ms > 0);
  onlyExpectedErrors(watch, {});
  await page.close();
});

// The four at once: each mostly waits for the server (runs, figures), so together they take
// little more than the longest.
describe('the page', { concurrency: true }, () => {
  test('Chromium: the page runs the paper scenario, shows 422s, runs, compares and cancels', (t) => walkThrough(t, 'chromium'));
  test('Firefox: the same', { skip: !firefoxPath && 'SUBFDC_FIREFOX is not set' }, (t) => walkThrough(t, 'firefox'));

  test('/docs renders the document grouped by tag, from this server only', async () => {
    const { page, watch } = await openPage(await launch('chromium'), S.base);
    await page.goto(`${S.base}/docs`, { waitUntil: 'load' });
    await page.waitForSelector('.opblock-tag', { timeout: 15000 });
    const tags = await page.$$eval('.opblock-tag', (els) => els.map((e) => e.dataset.tag));
    const spec = await json(S.base, '/openapi.json');
    assert.deepEqual(tags, spec.tags.map((tg) => tg.name));
    onlyExpectedErrors(watch, {});
    await page.close();
  });

  test('with a token and --protect-reads the page asks for it once and sends it everywhere', async () => {
    const tokenFile = `${fs.mkdtempSync('/tmp/subfdc-page-')}/token`;
    fs.writeFileSync(tokenFile, 'page-secret\n');
    const T = await startServer(['--token-file', tokenFile, '--protect-reads']);
    try {
      const { page, watch } = await openPage(await launch('chromium'), T.base);
      await page.goto(`${T.base}/`, { waitUntil: 'load' });
      await page.waitForSelector('#token-dialog[open]', { timeout: 10000 });
      watch.step = 'token';
      await page.type('#token-input', 'page-secret');
      await page.keyboard.press('Enter');
      await page.waitForSelector('body[data-ready="true"]', { timeout: 15000 });
      assert.ok(await page.$('[data-pointer="/scenario/vehicle/length_m"]'));
      // The stream, the status and the figures all carry the token.
      await page.click('button[data-add="/scenario/faults"]');
      await page.click('#run-submit');
      await page.waitForFunction(() => document.querySelector('#decision').dataset.state === 'succeeded', { timeout: 30000 });
      assert.match(await page.$eval('#decision', (el) => el.textContent), /stern plane jam at 254\.875 s/);
      await page.waitForFunction(() => {
        const imgs = [...document.querySelectorAll('#plots img')];
        return imgs.length === 3 && imgs.every((i) => i.complete && i.naturalWidth > 0);
      }, { timeout: 30000 });
      assert.equal(await page.$('#token-dialog[open]'), null, 'asked once');
      onlyExpectedErrors(watch, { load: /status of 401/ });
      await page.close();
    } finally {
      await T.stop();
    }
  });
});
