// The subfdc page: a run form generated from the paper's scenario and the OpenAPI schemas, the
// live T2_sum chart fed by the block stream (SSE read with fetch, so that the bearer token can
// be sent), the figures and downloads of a run, the runs and campaigns lists, and campaigns.
// It talks only to this server's API (docs/api.md).
/* global uPlot */
'use strict';

(() => {
  const FINAL = new Set(['succeeded', 'failed', 'cancelled']);
  const RUN_FIGURES = ['trajectory', 'statistics', 'timeseries'];
  const COLORS = ['#1f5fa8', '#b35900', '#2e7d32', '#7b1fa2', '#00838f', '#5d4037', '#c2185b', '#455a64'];
  // Unit of a field from the suffix of its name (longest suffix first).
  const UNITS = [
    ['_deg_s', '°/s'], ['_ft_s', 'ft/s'], ['_per_m3', '1/m³'], ['_per_m2', '1/m²'],
    ['_per_m', '1/m'], ['_ft', 'ft'], ['_deg', '°'], ['_kn', 'kn'], ['_s', 's'], ['_m', 'm'],
  ];
  // New array items: what "Add" puts in (the paper's fault and noise case).
  const NEW_ITEMS = {
    faults: () => ({ kind: 'stern_plane_jam', time_s: 250 }),
    groups: () => ({ name: '', fault_class: '', variables: [] }),
    variables: () => ({ variable: 'depth', distribution: 'uniform', amplitude_ft: 0.224 }),
  };
  const CAMPAIGNS = {
    sweep: { schema: 'Sweep', value: () => ({ fault_kind: 'stern_plane_jam', first_fault_s: 100, last_fault_s: 500, step_s: 20 }) },
    parameter_study: {
      schema: 'ParameterStudy',
      value: () => ({ fault_kind: 'stern_plane_jam', fault_time_s: 250, n_var: [1, 2, 3], n_obsv_minus_n_var: [5, 10, 15], alpha: [0.05] }),
    },
    noise_study: {
      schema: 'NoiseStudy',
      value: () => ({ seeds: 20, first_seed: 1, fault_time_s: 250, cases: ['stern_plane_jam', 'rudder_jam', 'none'] }),
    },
  };

  const $ = (selector) => document.querySelector(selector);
  const state = {
    token: sessionStorage.getItem('subfdc-token') ?? '',
    spec: null,
    paper: null,
    doc: null,
    campaignKind: 'sweep',
    campaign: null,
    chart: null,
    series: null,
    marks: { faults: [], detection: null },
    objectUrls: [],
    streamRun: null,
    campaignTimer: null,
  };
  let fieldCount = 0;

  // --- HTTP ------------------------------------------------------------------------------

  let tokenPrompt = null;
  /// Asks for the token (once at a time) in the dialog; resolves when one is given.
  function askToken() {
    tokenPrompt ??= new Promise((resolve) => {
      const dialog = $('#token-dialog');
      const form = $('#token-form');
      form.addEventListener('submit', () => {
        state.token = $('#token-input').value.trim();
        sessionStorage.setItem('subfdc-token', state.token);
        tokenPrompt = null;
        resolve();
      }, { once: true });
      dialog.showModal();
      $('#token-input').focus();
    });
    return tokenPrompt;
  }

  /// fetch() on this server with the bearer token; a 401 asks for the token and tries again.
  async function api(path, options = {}) {
    for (;;) {
      const headers = { ...(options.headers ?? {}) };
      if (state.token) headers.Authorization = `Bearer ${state.token}`;
      const res = await fetch(path, { ...options, headers });
      if (res.status !== 401) return res;
      await askToken();
    }
  }

  async function apiJson(path, options = {}) {
    const res = await api(path, options);
    const body = await res.json();
    return { status: res.status, ok: res.ok, headers: res.headers, body };
  }

  function postJson(path, body) {
    return apiJson(path, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body) });
  }

  /// An image of this server shown from memory (an <img src> could not carry the token).
  async function imageFrom(path, alt) {
    const img = document.createElement('img');
    img.alt = alt;
    const res = await api(path);
    if (!res.ok) {
      const p = document.createElement('p');
      p.className = 'error';
      p.textContent = `${alt}: ${(await res.json()).detail ?? res.status}`;
      return p;
    }
    const url = URL.createObjectURL(await res.blob());
    state.objectUrls.push(url);
    img.src = url;
    return img;
  }

  async function download(path, accept, name) {
    const res = await api(path, { headers: { Accept: accept } });
    const url = URL.createObjectURL(await res.blob());
    const a = document.createElement('a');
    a.href = url;
    a.download = name;
    document.body.append(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(url), 1000);
  }

  // --- JSON pointers and schemas -----------------------------------------------------------

  const escapeToken = (key) => String(key).replaceAll('~', '~0').replaceAll('/', '~1');
  const unescapeToken = (token) => token.replaceAll('~1', '/').replaceAll('~0', '~');
  const tokens = (pointer) => (pointer === '' ? [] : pointer.slice(1).split('/').map(unescapeToken));

  function getAt(root, pointer) {
    let node = root;
    for (const t of tokens(pointer)) {
      if (node === undefined || node === null) return undefined;
      node = node[t];
    }
    return node;
  }

  function setAt(root, pointer, value) {
    const path = tokens(pointer);
    let node = root;
    for (const t of path.slice(0, -1)) {
      node[t] ??= {};
      node = node[t];
    }
    const last = path[path.length - 1];
    if (value === undefined) delete node[last];
    else node[last] = value;
  }

  /// The document without empty objects (a field left empty keeps the paper's value).
  function pruned(value) {
    if (Array.isArray(value)) return value.map(pruned);
    if (value === null || typeof value !== 'object') return value;
    const out = {};
    for (const [k, v] of Object.entries(value)) {
      const p = pruned(v);
      if (p !== undefined && !(typeof p === 'object' && !Array.isArray(p) && p !== null && Object.keys(p).length === 0)) out[k] = p;
    }
    return out;
  }

  function resolve(schema) {
    let s = schema ?? {};
    while (s.$ref) s = getAt(state.spec, s.$ref.slice(1));
    return s;
  }

  /// The branch of a oneOf whose `variable` enum holds the item's variable (noise variables),
  /// with every branch's variable offered, so that the item can change branch.
  function branch(schema, value) {
    if (!schema.oneOf) return schema;
    const options = schema.oneOf.map(resolve);
    const chosen = options.find((o) => o.properties?.variable?.enum?.includes(value?.variable)) ?? options[0];
    if (!chosen.properties?.variable) return chosen;
    const variables = options.flatMap((o) => o.properties?.variable?.enum ?? []);
    return { ...chosen, properties: { ...chosen.properties, variable: { ...chosen.properties.variable, enum: variables } } };
  }

  const unitOf = (key) => UNITS.find(([suffix]) => String(key).endsWith(suffix))?.[1] ?? '';

  // --- Forms generated from a document and its schema ---------------------------------------

  function errorSlot(pointer) {
    const out = document.createElement('output');
    out.className = 'field-error';
    out.dataset.errorFor = pointer;
    out.id = `err-${++fieldCount}`;
    return out;
  }

  function describe(schema) {
    const parts = [];
    if (schema.minimum !== undefined) parts.push(`≥ ${schema.minimum}`);
    if (schema.exclusiveMinimum !== undefined) parts.push(`> ${schema.exclusiveMinimum}`);
    if (schema.maximum !== undefined) parts.push(`≤ ${schema.maximum}`);
    if (schema.exclusiveMaximum !== undefined) parts.push(`< ${schema.exclusiveMaximum}`);
    return parts.join(', ');
  }

  /// One scalar field: label with its unit, the input, the paper's value, the error slot.
  function scalarField(model, pointer, key, schema, paperValue, onChange) {
    const wrap = document.createElement('div');
    wrap.className = 'field';
    const id = `f-${++fieldCount}`;
    const label = document.createElement('label');
    label.htmlFor = id;
    const unit = unitOf(key);
    label.textContent = key;
    if (unit) {
      const u = document.createElement('span');
      u.className = 'unit';
      u.textContent = ` (${unit})`;
      label.append(u);
    }
    const value = getAt(model, pointer);
    let input;
    const enumValues = schema.enum ?? (schema.const !== undefined ? [schema.const] : null);
    if (enumValues) {
      input = document.createElement('select');
      for (const v of enumValues) input.add(new Option(String(v), String(v)));
      input.value = value ?? enumValues[0];
      if (value === undefined) setAt(model, pointer, enumValues[0]);
    } else if (schema.type === 'boolean') {
      input = document.createElement('input');
      input.type = 'checkbox';
      input.checked = Boolean(value);
    } else {
      input = document.createElement('input');
      const numeric = schema.type === 'number' || schema.type === 'integer';
      input.type = numeric ? 'number' : 'text';
      if (numeric) input.step = schema.type === 'integer' ? '1' : 'any';
      input.value = value ?? '';
    }
    input.id = id;
    input.dataset.pointer = pointer;
    const hint = document.createElement('small');
    hint.id = `${id}-hint`;
    const notes = [];
    if (paperValue !== undefined) notes.push(`paper: ${JSON.stringify(paperValue)}`);
    else notes.push('optional');
    const range = describe(schema);
    if (range) notes.push(range);
    hint.textContent = notes.join('; ');
    if (schema.description) hint.title = schema.description;
    const err = errorSlot(pointer);
    input.setAttribute('aria-describedby', `${hint.id} ${err.id}`);
    input.addEventListener('change', () => {
      let v;
      if (input.type === 'checkbox') v = input.checked;
      else if (input.value === '') v = undefined;
      else if (input.type === 'number') v = Number(input.value);
      else v = input.value;
      setAt(model, pointer, v);
      onChange?.();
    });
    wrap.append(label, input, hint, err);
    return wrap;
  }

  /// An array of numbers as one comma-separated text field.
  function numberListField(model, pointer, key, paperValue) {
    const wrap = scalarField(model, pointer, key, { type: 'string' }, paperValue);
    const input = wrap.querySelector('input');
    input.value = (getAt(model, pointer) ?? []).join(', ');
    input.addEventListener('change', () => {
      const items = input.value.split(',').map((s) => s.trim()).filter((s) => s !== '');
      setAt(model, pointer, items.map((s) => (Number.isFinite(Number(s)) ? Number(s) : s)));
    });
    wrap.querySelector('small').textContent += ' (comma-separated)';
    return wrap;
  }

  /// An array of enum values as checkboxes.
  function enumListField(model, pointer, key, values) {
    const box = document.createElement('fieldset');
    box.className = 'checks';
    const legend = document.createElement('legend');
    legend.textContent = key;
    box.append(legend);
    const chosen = new Set(getAt(model, pointer) ?? []);
    for (const v of values) {
      const label = document.createElement('label');
      const input = document.createElement('input');
      input.type = 'checkbox';
      input.value = v;
      input.checked = chosen.has(v);
      input.dataset.pointer = pointer;
      input.addEventListener('change', () => {
        const all = [...box.querySelectorAll('input[type=checkbox]')].filter((i) => i.checked).map((i) => i.value);
        setAt(model, pointer, all);
      });
      label.append(input, ` ${v}`);
      box.append(label);
    }
    box.append(errorSlot(pointer));
    return box;
  }

  /// A field, fieldset or list for `key` at `pointer`, following the schema.
  function node(model, paper, pointer, key, schemaIn) {
    const value = getAt(model, pointer);
    const schema = branch(resolve(schemaIn), value);
    const paperValue = getAt(paper, pointer);
    if (schema.type === 'array') {
      const items = resolve(schema.items);
      if (items.enum) return enumListField(model, pointer, key, items.enum);
      if (items.type === 'number' || items.type === 'integer') return numberListField(model, pointer, key, paperValue);
      return objectList(model, paper, pointer, key, schema);
    }
    if (schema.type === 'object' || schema.properties) {
      const box = document.createElement('fieldset');
      const legend = document.createElement('legend');
      legend.textContent = key;
      if (schema.description) legend.title = schema.description;
      box.append(legend);
      for (const [k, s] of Object.entries(schema.properties ?? {})) {
        box.append(node(model, paper, `${pointer}/${escapeToken(k)}`, k, s));
      }
      box.append(errorSlot(pointer));
      return box;
    }
    const onChange = key === 'variable' ? () => rerenderItem(model, paper, pointer) : undefined;
    return scalarField(model, pointer, key, schema, paperValue, onChange);
  }

  /// A noise variable's fields carry its unit: changing the variable renames them.
  function rerenderItem(model, paper, variablePointer) {
    const itemPointer = variablePointer.slice(0, variablePointer.lastIndexOf('/'));
    const item = getAt(model, itemPointer);
    const unit = (k) => k.replace(/^(amplitude|quantization|bias)_.*$/, '$1');
    const kept = Object.fromEntries(Object.entries(item).filter(([k]) => k !== 'variable' && k !== 'distribution').map(([k, v]) => [unit(k), v]));
    const schema = branch(resolve({ $ref: '#/components/schemas/NoiseVariable' }), item);
    const fresh = { variable: item.variable, distribution: item.distribution };
    for (const k of Object.keys(schema.properties)) {
      if (kept[unit(k)] !== undefined && k !== 'variable' && k !== 'distribution') fresh[k] = kept[unit(k)];
    }
    setAt(model, itemPointer, fresh);
    renderRunForm();
  }

  /// An array of objects: one fieldset per item with Remove, and Add.
  function objectList(model, paper, pointer, key, schema) {
    const box = document.createElement('fieldset');
    box.className = 'list';
    const legend = document.createElement('legend');
    legend.textContent = key;
    box.append(legend);
    const list = getAt(model, pointer) ?? [];
    list.forEach((_, i) => {
      const item = node(model, paper, `${pointer}/${i}`, `${key}[${i}]`, schema.items);
      const remove = document.createElement('button');
      remove.type = 'button';
      remove.textContent = `Remove ${key}[${i}]`;
      remove.addEventListener('click', () => {
        getAt(model, pointer).splice(i, 1);
        rerender(model);
      });
      item.append(remove);
      box.append(item);
    });
    const add = document.createElement('button');
    add.type = 'button';
    add.textContent = `Add ${key.replace(/s$/, '')}`;
    add.dataset.add = pointer;
    add.addEventListener('click', () => {
      if (!getAt(model, pointer)) setAt(model, pointer, []);
      getAt(model, pointer).push((NEW_ITEMS[key] ?? (() => ({})))());
      rerender(model);
      document.querySelector(`[data-pointer="${pointer}/${getAt(model, pointer).length - 1}/${key === 'faults' ? 'time_s' : 'name'}"]`)?.focus();
    });
    box.append(add, errorSlot(pointer));
    return box;
  }

  function rerender(model) {
    if (model === state.doc) renderRunForm();
    else renderCampaignForm();
  }

  function renderRunForm() {
    const root = $('#run-fields');
    const schema = resolve({ $ref: '#/components/schemas/RunRequest' });
    root.replaceChildren(
      node(state.doc, state.paper, '/scenario', 'scenario', schema.properties.scenario),
      node(state.doc, state.paper, '/detector', 'detector', schema.properties.detector),
    );
  }

  function renderCampaignForm() {
    const kind = CAMPAIGNS[state.campaignKind];
    const pointer = `/${state.campaignKind}`;
    $('#campaign-fields').replaceChildren(node(state.campaign, {}, pointer, state.campaignKind, { $ref: `#/components/schemas/${kind.schema}` }));
  }

  /// Shows a problem document's errors beside the fields their pointers name (the nearest
  /// enclosing fieldset when no field has that pointer). `prefix` is cut from each pointer first.
  function showProblem(form, formError, problem, prefix = '') {
    const lines = [];
    for (const e of problem.errors ?? []) {
      let pointer = e.pointer.startsWith(prefix) ? e.pointer.slice(prefix.length) : e.pointer;
      const text = `${e.rule} (value ${JSON.stringify(e.value)})`;
      let slot = null;
      while (!slot) {
        slot = form.querySelector(`[data-error-for="${CSS.escape(pointer)}"]`);
        if (slot || pointer === '') break;
        pointer = pointer.slice(0, pointer.lastIndexOf('/'));
      }
      if (!slot) {
        lines.push(`${e.pointer}: ${text}`);
        continue;
      }
      slot.textContent = text;
      const input = form.querySelector(`[data-pointer="${CSS.escape(pointer)}"]`);
      input?.setAttribute('aria-invalid', 'true');
    }
    formError.textContent = lines.length > 0 ? lines.join('; ') : (problem.errors ? 'The request was refused; see the fields marked.' : problem.detail);
    form.querySelector('[aria-invalid="true"]')?.focus();
  }

  function clearProblems(form, formError) {
    for (const o of form.querySelectorAll('.field-error')) o.textContent = '';
    for (const i of form.querySelectorAll('[aria-invalid]')) i.removeAttribute('aria-invalid');
    formError.textContent = '';
  }

  // --- The live chart -----------------------------------------------------------------------

  function drawMarks(u) {
    const { ctx } = u;
    const top = u.bbox.top;
    const bottom = top + u.bbox.height;
    const line = (t, color) => {
      if (t === null || t === undefined) return;
      const x = u.valToPos(t, 'x', true);
      if (x < u.bbox.left || x > u.bbox.left + u.bbox.width) return;
      ctx.save();
      ctx.strokeStyle = color;
      ctx.lineWidth = 2 * devicePixelRatio;
      ctx.beginPath();
      ctx.moveTo(x, top);
      ctx.lineTo(x, bottom);
      ctx.stroke();
      ctx.restore();
    };
    for (const t of state.marks.faults) line(t, '#c62828');
    line(state.marks.detection, '#2e7d32');
  }

  function makeChart(groups) {
    const el = $('#chart');
    state.chart?.destroy();
    const series = [{ label: 't (s)' }];
    groups.forEach((g, i) => {
      const color = COLORS[i % COLORS.length];
      series.push({ label: `${g} T²_sum`, stroke: color, width: 2, spanGaps: false });
      series.push({ label: `${g} threshold`, stroke: color, width: 1, dash: [6, 4] });
    });
    const log = $('#log-scale').checked;
    state.chart = new uPlot({
      width: Math.max(280, el.clientWidth),
      height: 320,
      series,
      scales: { x: { time: false }, y: log ? { distr: 4, log: 10, asinh: 1 } : {} },
      axes: [{ label: 't (s)' }, { label: 'T²_sum' }],
      hooks: { draw: [drawMarks] },
    }, state.series.data, el);
  }

  let redraw = 0;
  function scheduleRedraw() {
    if (redraw) return;
    redraw = requestAnimationFrame(() => {
      redraw = 0;
      state.chart?.setData(state.series.data);
      $('#chart').dataset.blocks = String(state.series.data[0].length);
    });
  }

  function addBlock(block) {
    if (!state.series) {
      const groups = block.groups.map((g) => g.name);
      state.series = { groups, data: [[], ...groups.flatMap(() => [[], []])] };
      makeChart(groups);
    }
    const d = state.series.data;
    d[0].push(block.t_end_s);
    block.groups.forEach((g, i) => {
      d[1 + 2 * i].push(g.t2_sum);
      d[2 + 2 * i].push(g.threshold);
    });
    if (block.detection && state.marks.detection === null) state.marks.detection = block.detection.t_s;
    scheduleRedraw();
  }

  // --- Runs ---------------------------------------------------------------------------------

  const kindText = (k) => String(k).replaceAll('_', ' ');
  const faultsText = (request) => (request?.scenario?.faults ?? []).map((f) => `${kindText(f.kind)} at ${f.time_s} s${f.angle_deg !== undefined ? ` (${f.angle_deg}°)` : ''}`).join(', ') || 'none';

  function decisionText(record) {
    if (!record) return '';
    if (record.detection_time_s === null) return `Decision: no fault detected by the end (${record.run_end_s} s); outcome ${record.outcome}`;
    const delay = record.delay_s !== null ? ` (${record.delay_s} s after the fault)` : '';
    return `Decision: ${kindText(record.detected_class)} at ${record.detection_time_s} s${delay}; outcome ${record.outcome}`;
  }

  /// Reads the run's block stream as Server-Sent Events, resuming with Last-Event-ID if the
  /// connection drops before the end item.
  async function streamBlocks(runId, onItem) {
    let lastId;
    for (let attempt = 0; attempt < 5; ++attempt) {
      const headers = { Accept: 'text/event-stream' };
      if (lastId !== undefined) headers['Last-Event-ID'] = lastId;
      const res = await api(`/v1/runs/${runId}/blocks`, { headers });
      if (!res.ok) throw new Error((await res.json()).detail);
      const reader = res.body.getReader();
      const decoder = new TextDecoder();
      let text = '';
      for (;;) {
        const { done, value } = await reader.read();
        if (done) break;
        text += decoder.decode(value, { stream: true });
        let end;
        while ((end = text.indexOf('\n\n')) >= 0) {
          const raw = text.slice(0, end);
          text = text.slice(end + 2);
          const fields = {};
          for (const line of raw.split('\n')) {
            if (line.startsWith(':')) continue;
            const colon = line.indexOf(':');
            fields[line.slice(0, colon)] = (fields[line.slice(0, colon)] ?? '') + line.slice(colon + 1).trimStart();
          }
          if (fields.data === undefined) continue;
          if (fields.id !== undefined) lastId = fields.id;
          const item = JSON.parse(fields.data);
          onItem(item);
          if (item.type === 'end') return item;
        }
      }
    }
    throw new Error('the block stream ended without its end item');
  }

  function showRunState(run) {
    const p = run.progress;
    $('#run-state').textContent = `${run.id}: ${run.state}, ${p.blocks} blocks, ${p.samples_done} of ${p.samples_total} samples`;
    $('#run-state').dataset.state = run.state;
    $('#run-progress').value = p.fraction;
  }

  /// Shows a run: its stream on the chart, then its decision, figures and downloads.
  async function watchRun(runId) {
    state.streamRun = runId;
    for (const url of state.objectUrls.splice(0)) URL.revokeObjectURL(url);
    state.series = null;
    state.chart?.destroy();
    state.chart = null;
    $('#chart').dataset.blocks = '0';
    $('#chart').dataset.run = runId;
    $('#decision').textContent = '';
    delete $('#decision').dataset.state;
    $('#plots').replaceChildren();
    $('#downloads').replaceChildren();
    const first = await apiJson(`/v1/runs/${runId}`);
    state.marks = { faults: (first.body.request?.scenario?.faults ?? []).map((f) => f.time_s), detection: null };
    showRunState(first.body);
    const poll = setInterval(async () => {
      const r = await apiJson(`/v1/runs/${runId}`);
      if (state.streamRun === runId) showRunState(r.body);
      if (FINAL.has(r.body.state)) clearInterval(poll);
    }, 500);
    let end;
    try {
      end = await streamBlocks(runId, (item) => {
        if (state.streamRun === runId && item.type !== 'end') addBlock(item);
      });
    } finally {
      clearInterval(poll);
    }
    if (state.streamRun !== runId) return;
    if (state.chart) {
      state.chart.setData(state.series.data);
      $('#chart').dataset.blocks = String(state.series.data[0].length);
    }
    const run = (await apiJson(`/v1/runs/${runId}`)).body;
    showRunState(run);
    $('#decision').textContent = end.state === 'succeeded' ? decisionText(end.record) : `The run ${end.state}${end.error ? `: ${end.error}` : ''}`;
    $('#decision').dataset.state = end.state;
    refreshRuns();
    if (end.state !== 'succeeded') return;
    const downloads = [
      ['samples.csv', `/v1/runs/${runId}/samples`, 'text/csv'],
      ['samples.json', `/v1/runs/${runId}/samples`, 'application/json'],
      ['blocks.ndjson', `/v1/runs/${runId}/blocks`, 'application/x-ndjson'],
    ];
    $('#downloads').replaceChildren(...downloads.map(([name, path, accept]) => {
      const b = document.createElement('button');
      b.type = 'button';
      b.textContent = `Download ${name}`;
      b.addEventListener('click', () => download(path, accept, `${runId}-${name}`));
      return b;
    }));
    const images = await Promise.all(RUN_FIGURES.map((f) => imageFrom(`/v1/runs/${runId}/plots/${f}.png`, `${f} of ${runId}`)));
    if (state.streamRun === runId) $('#plots').replaceChildren(...images.map((img) => figure(img)));
  }

  function figure(content, caption) {
    const f = document.createElement('figure');
    f.append(content);
    if (caption) {
      const c = document.createElement('figcaption');
      c.textContent = caption;
      f.append(c);
    }
    return f;
  }

  async function submitRun() {
    const form = $('#run-form');
    clearProblems(form, $('#run-form-error'));
    $('#page-error').textContent = '';
    const r = await postJson('/v1/runs', pruned(state.doc));
    if (r.status !== 201) {
      showProblem(form, $('#run-form-error'), r.body);
      return;
    }
    $('#live').scrollIntoView({ block: 'start' });
    await watchRun(r.body.id);
  }

  /// An event handler that reports a failure (a dropped connection, a server gone) on the page
  /// instead of leaving it to the console.
  const safely = (handler) => (event) => {
    Promise.resolve(handler(event)).catch((e) => {
      $('#page-error').textContent = `Something failed: ${e.message}`;
    });
  };

  function button(text, onClick, data = {}) {
    const b = document.createElement('button');
    b.type = 'button';
    b.textContent = text;
    Object.assign(b.dataset, data);
    b.addEventListener('click', safely(onClick));
    return b;
  }

  function cell(row, content) {
    const td = document.createElement('td');
    td.append(...[content].flat());
    row.append(td);
  }

  async function refreshRuns() {
    const { body } = await apiJson('/v1/runs');
    const rows = body.runs.map((run) => {
      const tr = document.createElement('tr');
      const check = document.createElement('input');
      check.type = 'checkbox';
      check.value = run.id;
      check.setAttribute('aria-label', `compare ${run.id}`);
      cell(tr, check);
      cell(tr, run.id);
      cell(tr, run.state);
      cell(tr, faultsText(run.request));
      const rec = run.summary?.record;
      cell(tr, rec ? (rec.detection_time_s === null ? 'none' : `${kindText(rec.detected_class)} at ${rec.detection_time_s} s`) : '');
      cell(tr, rec?.outcome ?? '');
      const actions = [button('View', () => watchRun(run.id), { view: run.id })];
      if (!FINAL.has(run.state)) actions.push(button('Cancel', () => cancel(`/v1/runs/${run.id}`, refreshRuns), { cancel: run.id }));
      cell(tr, actions);
      return tr;
    });
    $('#runs-table tbody').replaceChildren(...rows);
  }

  async function cancel(path, then) {
    await api(path, { method: 'DELETE' });
    await then();
  }

  async function compareRuns() {
    const ids = [...document.querySelectorAll('#runs-table tbody input:checked')].map((i) => i.value);
    const view = $('#compare');
    if (ids.length !== 2) {
      view.textContent = 'Check exactly two runs to compare them.';
      return;
    }
    const columns = await Promise.all(ids.map(async (id) => {
      const run = (await apiJson(`/v1/runs/${id}`)).body;
      const col = document.createElement('div');
      const h = document.createElement('h3');
      h.textContent = `${id}: ${run.state}`;
      const facts = document.createElement('p');
      facts.textContent = `Faults: ${faultsText(run.request)}. ${decisionText(run.summary?.record)}`;
      col.append(h, facts);
      if (run.state === 'succeeded') {
        for (const f of ['statistics', 'trajectory']) col.append(figure(await imageFrom(`/v1/runs/${id}/plots/${f}.png`, `${f} of ${id}`)));
      }
      return col;
    }));
    view.replaceChildren(...columns);
  }

  // --- Campaigns ----------------------------------------------------------------------------

  async function submitCampaign() {
    const form = $('#campaign-form');
    clearProblems(form, $('#campaign-form-error'));
    clearProblems($('#run-form'), $('#run-form-error'));
    const body = { base: pruned(state.doc), [state.campaignKind]: pruned(state.campaign)[state.campaignKind] ?? {} };
    const r = await postJson('/v1/campaigns', body);
    if (r.status !== 201) {
      // Errors in the base belong to the run form above.
      const base = (r.body.errors ?? []).filter((e) => e.pointer.startsWith('/base'));
      if (base.length > 0) showProblem($('#run-form'), $('#run-form-error'), { ...r.body, errors: base }, '/base');
      showProblem(form, $('#campaign-form-error'), { ...r.body, errors: (r.body.errors ?? []).filter((e) => !e.pointer.startsWith('/base')) });
      return;
    }
    await refreshCampaigns();
    watchCampaign(r.body.id);
  }

  async function refreshCampaigns() {
    const { body } = await apiJson('/v1/campaigns');
    const rows = body.campaigns.map((c) => {
      const tr = document.createElement('tr');
      cell(tr, c.id);
      cell(tr, kindText(c.kind));
      cell(tr, c.state);
      cell(tr, `${c.progress.runs_done} / ${c.progress.runs_total}`);
      const actions = [button('View', () => watchCampaign(c.id), { view: c.id })];
      if (!FINAL.has(c.state)) actions.push(button('Cancel', () => cancel(`/v1/campaigns/${c.id}`, refreshCampaigns), { cancel: c.id }));
      cell(tr, actions);
      return tr;
    });
    $('#campaigns-table tbody').replaceChildren(...rows);
  }

  function summaryTable(summary) {
    const table = document.createElement('table');
    const head = document.createElement('tr');
    for (const h of ['outcome', 'count', 'rate', 'mean delay (s)', 'median delay (s)', 'max delay (s)']) {
      const th = document.createElement('th');
      th.scope = 'col';
      th.textContent = h;
      head.append(th);
    }
    table.append(head);
    for (const [outcome, count] of Object.entries(summary.counts)) {
      const tr = document.createElement('tr');
      const d = summary.delays?.[outcome];
      for (const v of [kindText(outcome), count, summary.rates[outcome].toFixed(3), d?.mean_s?.toFixed(3) ?? '', d?.median_s?.toFixed(3) ?? '', d?.max_s?.toFixed(3) ?? '']) cell(tr, String(v));
      table.append(tr);
    }
    return table;
  }

  /// Shows a campaign's progress until it is final, then its summary and figure.
  async function watchCampaign(id) {
    clearTimeout(state.campaignTimer);
    const view = $('#campaign-view');
    const c = (await apiJson(`/v1/campaigns/${id}`)).body;
    view.dataset.campaign = id;
    view.dataset.state = c.state;
    const h = document.createElement('h3');
    h.textContent = `${id} (${kindText(c.kind)}): ${c.state}`;
    const progress = document.createElement('progress');
    progress.max = 1;
    progress.value = c.progress.fraction;
    progress.setAttribute('aria-label', `${id} progress`);
    const text = document.createElement('p');
    text.textContent = `${c.progress.runs_done} of ${c.progress.runs_total} runs done${c.error ? `; ${c.error}` : ''}`;
    const parts = [h, progress, text];
    if (!FINAL.has(c.state)) {
      parts.push(button('Cancel this campaign', () => cancel(`/v1/campaigns/${id}`, () => watchCampaign(id)), { cancelCampaign: id }));
      view.replaceChildren(...parts);
      state.campaignTimer = setTimeout(() => {
        if (view.dataset.campaign === id) watchCampaign(id);
      }, 300);
      return;
    }
    if (c.state === 'succeeded' && c.summary) {
      parts.push(summaryTable(c.summary));
      if (c.kind !== 'noise_study') {
        const name = c.kind === 'sweep' ? 'sweep' : 'study';
        parts.push(figure(await imageFrom(`/v1/campaigns/${id}/plots/${name}.png`, `${name} figure of ${id}`)));
      }
    }
    if (view.dataset.campaign === id) view.replaceChildren(...parts);
    refreshCampaigns();
  }

  // --- Start --------------------------------------------------------------------------------

  async function start() {
    const [spec, paper] = await Promise.all([apiJson('/openapi.json'), apiJson('/v1/scenarios/paper')]);
    state.spec = spec.body;
    state.paper = paper.body;
    state.doc = structuredClone(paper.body);
    state.campaign = { [state.campaignKind]: CAMPAIGNS[state.campaignKind].value() };
    renderRunForm();
    renderCampaignForm();
    $('#run-form').addEventListener('submit', (event) => {
      event.preventDefault();
      safely(submitRun)(event);
    });
    $('#run-reset').addEventListener('click', () => {
      state.doc = structuredClone(state.paper);
      clearProblems($('#run-form'), $('#run-form-error'));
      renderRunForm();
    });
    $('#campaign-kind').addEventListener('change', () => {
      state.campaignKind = $('#campaign-kind').value;
      state.campaign = { [state.campaignKind]: CAMPAIGNS[state.campaignKind].value() };
      renderCampaignForm();
    });
    $('#campaign-form').addEventListener('submit', (event) => {
      event.preventDefault();
      safely(submitCampaign)(event);
    });
    $('#runs-refresh').addEventListener('click', safely(refreshRuns));
    $('#runs-compare').addEventListener('click', safely(compareRuns));
    $('#campaigns-refresh').addEventListener('click', safely(refreshCampaigns));
    $('#log-scale').addEventListener('change', () => {
      if (state.series) makeChart(state.series.groups);
    });
    addEventListener('resize', () => state.chart?.setSize({ width: Math.max(280, $('#chart').clientWidth), height: 320 }));
    await Promise.all([refreshRuns(), refreshCampaigns()]);
    document.body.dataset.ready = 'true';
  }

  start().catch((e) => {
    $('#run-form-error').textContent = `The page could not start: ${e.message}`;
  });
})();
