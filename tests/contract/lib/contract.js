// The OpenAPI document as a test oracle: validates the document itself, compiles the schema of
// every documented response, checks live responses (status documented, content type
// documented, body valid; each NDJSON line and SSE event too) and records which
// (method, path, status) triples the tests exercised.
import assert from 'node:assert/strict';
import OpenAPIParser from '@readme/openapi-parser';
import Ajv2020 from 'ajv/dist/2020.js';
import addFormats from 'ajv-formats';

export async function loadContract(specText) {
  const spec = JSON.parse(specText);
  // Version 2 of the parser (the last that runs on Debian 12's Node.js 18) throws with every
  // schema error of the document, each with its line.
  await OpenAPIParser.validate(structuredClone(spec)).catch((e) => {
    assert.fail(`openapi.json is not a valid OpenAPI document: ${e.message}`);
  });
  const deref = await OpenAPIParser.dereference(structuredClone(spec));
  return new Contract(spec, deref);
}

const METHODS = ['get', 'post', 'put', 'patch', 'delete'];

export class Contract {
  constructor(spec, deref) {
    this.spec = spec;
    this.deref = deref;
    this.ajv = new Ajv2020({ strict: false, allErrors: true });
    addFormats(this.ajv);
    this.validators = new Map();
    this.covered = new Set();
  }

  /// Every documented "METHOD template status".
  documented() {
    const out = [];
    for (const [template, item] of Object.entries(this.deref.paths)) {
      for (const method of METHODS) {
        if (!item[method]) continue;
        for (const status of Object.keys(item[method].responses)) {
          out.push(`${method.toUpperCase()} ${template} ${status}`);
        }
      }
    }
    return out;
  }

  operation(method, template) {
    const item = this.deref.paths[template];
    assert.ok(item, `path ${template} is not documented`);
    const op = item[method.toLowerCase()];
    assert.ok(op, `${method} ${template} is not documented`);
    return op;
  }

  validator(schema) {
    const key = JSON.stringify(schema);
    if (!this.validators.has(key)) this.validators.set(key, this.ajv.compile(schema));
    return this.validators.get(key);
  }

  /// Asserts `value` is valid against a component schema (by name) or a schema object.
  assertValid(schemaOrName, value, what) {
    const schema =
      typeof schemaOrName === 'string' ? this.deref.components.schemas[schemaOrName] : schemaOrName;
    const check = this.validator(schema);
    assert.ok(check(value), `${what}: ${this.ajv.errorsText(check.errors)}\n${JSON.stringify(value).slice(0, 600)}`);
  }

  isValid(name, value) {
    return this.validator(this.deref.components.schemas[name])(value);
  }

  /// Checks a response against the document and records coverage. Returns the response schema.
  checkResponse(method, template, status, contentType) {
    const op = this.operation(method, template);
    const response = op.responses[String(status)];
    assert.ok(response, `${method} ${template} answered ${status}, which is not documented`);
    this.covered.add(`${method.toUpperCase()} ${template} ${status}`);
    if (!response.content) return null;
    const media = (contentType ?? '').split(';')[0].trim();
    const entry = response.content[media];
    assert.ok(entry, `${method} ${template} ${status}: content type '${media}' is not documented`);
    return entry.schema;
  }
}

/// Calls the server and checks the answer against the contract. `template` is the OpenAPI path.
/// `cors`: the Access-Control-Allow-Origin the answer must carry (null: none).
export async function call(contract, base, method, path, { template, body, rawBody, headers = {}, expect, cors = '*' } = {}) {
  const init = { method, headers: { ...headers } };
  if (body !== undefined) {
    init.body = JSON.stringify(body);
    init.headers['Content-Type'] ??= 'application/json';
  } else if (rawBody !== undefined) {
    init.body = rawBody;
  }
  const res = await fetch(base + path, init);
  const contentType = res.headers.get('content-type') ?? '';
  const buffer = Buffer.from(await res.arrayBuffer());
  const out = { status: res.status, headers: res.headers, contentType, buffer, text: buffer.toString() };
  if (expect !== undefined) {
    assert.equal(res.status, expect, `${method} ${path}: expected ${expect}, got ${res.status}: ${out.text.slice(0, 400)}`);
  }
  assert.equal(res.headers.get('access-control-allow-origin'), cors, `${method} ${path}: CORS header`);
  const schema = contract.checkResponse(method, template ?? path, res.status, contentType);
  if (contentType.startsWith('application/json') || contentType.startsWith('application/problem+json')) {
    out.json = JSON.parse(out.text);
    if (schema) contract.assertValid(schema, out.json, `${method} ${path} ${res.status}`);
  }
  if (res.status === 429 || res.status === 503) {
    if (contentType.startsWith('application/problem+json')) {
      assert.match(res.headers.get('retry-after') ?? '', /^[0-9]+$/, `${method} ${path} ${res.status}: no Retry-After`);
    }
  }
  return out;
}

/// Reads a block stream to its end (or `limit` items) and validates every item as StreamItem.
/// Returns {items, ids (SSE), status, contentType}.
export async function readStream(contract, base, runId, { sse = false, lastEventId, limit } = {}) {
  const headers = {};
  if (sse) headers.Accept = 'text/event-stream';
  if (lastEventId !== undefined) headers['Last-Event-ID'] = String(lastEventId);
  const controller = new AbortController();
  const res = await fetch(`${base}/v1/runs/${runId}/blocks`, { headers, signal: controller.signal });
  const contentType = res.headers.get('content-type') ?? '';
  const schema = contract.checkResponse('GET', '/v1/runs/{id}/blocks', res.status, contentType);
  if (res.status !== 200) {
    const json = JSON.parse(await res.text());
    contract.assertValid(schema, json, `blocks ${res.status}`);
    return { status: res.status, json, headers: res.headers, items: [] };
  }
  const items = [];
  const ids = [];
  const eventTypes = [];
  const decoder = new TextDecoder();
  let text = '';
  const itemSchema = contract.deref.components.schemas.StreamItem;
  const takeNdjson = () => {
    let nl;
    while ((nl = text.indexOf('\n')) >= 0) {
      const line = text.slice(0, nl);
      text = text.slice(nl + 1);
      if (line.length === 0) continue;
      const item = JSON.parse(line);
      contract.assertValid(itemSchema, item, `NDJSON line ${items.length}`);
      items.push(item);
    }
  };
  const takeSse = () => {
    let end;
    while ((end = text.indexOf('\n\n')) >= 0) {
      const raw = text.slice(0, end);
      text = text.slice(end + 2);
      if (raw.startsWith(':')) continue;  // comment (keep-alive)
      const fields = {};
      for (const line of raw.split('\n')) {
        const colon = line.indexOf(':');
        fields[line.slice(0, colon)] = line.slice(colon + 1).trimStart();
      }
      const item = JSON.parse(fields.data);
      contract.assertValid(itemSchema, item, `SSE event ${items.length}`);
      assert.equal(fields.event, item.type, 'SSE event name is the item type');
      items.push(item);
      ids.push(fields.id);
      eventTypes.push(fields.event);
    }
  };
  for await (const chunk of res.body) {
    text += decoder.decode(chunk, { stream: true });
    if (sse) takeSse();
    else takeNdjson();
    if (limit !== undefined && items.length >= limit) {
      controller.abort();
      break;
    }
  }
  return { status: 200, contentType, items, ids, eventTypes };
}
