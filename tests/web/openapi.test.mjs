// Every answer of the C++ API test suites validates against the OpenAPI document, so the
// document cannot drift from the server: the suites run with PREFPUSH_API_RECORD set, and each
// recorded answer is checked with Ajv (JSON Schema 2020-12, the dialect of OpenAPI 3.1) against
// the schema of its route, method and status. Object schemas are closed for the check, so an
// undocumented field fails as well as a missing or mistyped one.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import Ajv2020 from 'ajv/dist/2020.js';

const root = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
const doc = JSON.parse(readFileSync(join(root, 'server/http/openapi.json'), 'utf8'));
const suites = ['test_server_api', 'test_server_lifecycle', 'test_server_analysis_api', 'test_server_robot_api'].map((n) =>
  join(root, 'build/release/tests/server', n));

// Closes every object schema that lists its properties (additionalProperties: false).
function closed(schema) {
  if (Array.isArray(schema)) return schema.map(closed);
  if (!schema || typeof schema !== 'object') return schema;
  const out = {};
  for (const [k, v] of Object.entries(schema)) out[k] = closed(v);
  if (out.properties && !('additionalProperties' in out)) out.additionalProperties = false;
  return out;
}

const components = closed(doc.components);
const routes = Object.entries(doc.paths).map(([tmpl, ops]) => ({
  tmpl,
  ops,
  re: new RegExp('^' + tmpl.replace(/[.*+?^$()|[\]\\]/g, '\\$&').replace(/\{id\}/g, '\\d+') + '$'),
}));

test('every recorded API answer validates against the OpenAPI document', () => {
  for (const s of suites) assert.ok(existsSync(s), `${s} is not built`);
  const file = join(mkdtempSync(join(tmpdir(), 'prefpush-openapi-')), 'answers.jsonl');
  for (const s of suites)
    execFileSync(s, [], { env: { ...process.env, PREFPUSH_API_RECORD: file }, stdio: 'ignore' });
  const answers = readFileSync(file, 'utf8').trim().split('\n').map((l) => JSON.parse(l));
  assert.ok(answers.length > 300, `only ${answers.length} answers recorded`);
  const ajv = new Ajv2020({ strict: false, allErrors: true, validateFormats: false });
  const compiled = new Map();
  const problems = [];
  const seen = new Set();
  for (const a of answers) {
    const path = a.path.split('?')[0];
    const route = routes.find((r) => r.re.test(path));
    if (!route) {
      if (a.status !== 404) problems.push(`${a.method} ${path}: no such path in the document`);
      continue;
    }
    const op = route.ops[a.method.toLowerCase()];
    if (!op) {
      if (a.status !== 405) problems.push(`${a.method} ${route.tmpl}: method not documented`);
      continue;
    }
    const response = op.responses[String(a.status)];
    if (!response) {
      problems.push(`${a.method} ${route.tmpl}: status ${a.status} not documented`);
      continue;
    }
    const schema = response.content?.['application/json']?.schema;
    if (!schema) continue;
    const key = `${a.method} ${route.tmpl} ${a.status}`;
    seen.add(key);
    if (!compiled.has(key)) compiled.set(key, ajv.compile({ ...closed(schema), components }));
    const validate = compiled.get(key);
    if (!validate(a.body))
      problems.push(`${key}: ${ajv.errorsText(validate.errors)} in ${JSON.stringify(a.body).slice(0, 300)}`);
  }
  // The check itself can fail: an answer with a field the document does not list is refused.
  const campaign = answers.find((a) => a.method === 'GET' && /^\/api\/v1\/campaigns\/\d+$/.test(a.path) && a.status === 200);
  assert.ok(campaign, 'no campaign answer recorded');
  const check = compiled.get('GET /api/v1/campaigns/{id} 200');
  assert.equal(check(campaign.body), true);
  assert.equal(check({ ...campaign.body, undocumented: 1 }), false);
  const unique = [...new Set(problems)];
  assert.deepEqual(unique.slice(0, 25), [], `${unique.length} answers do not match the document`);
  assert.ok(seen.size > 40, `only ${seen.size} (route, status) pairs were checked`);
});
