// Checks the project's copy of Foxglove's message schemas
// (recording/schemas/foxglove/*.proto) against the published definitions in
// @foxglove/schemas: every message and enum we define must exist there with
// the same fields (name, number, type, repeated) or values. Prints what
// differs and exits 1 when anything does.
//
//   node tools/node/check_schemas.mjs recording/schemas
import fs from "node:fs";
import path from "node:path";
import { createRequire } from "node:module";
import protobuf from "protobufjs";

const require = createRequire(import.meta.url);
const { generateProto } = require("@foxglove/schemas/dist/internal/generateProto");
const { foxgloveMessageSchemas, foxgloveEnumSchemas } = require("@foxglove/schemas/dist/internal/schemas");

const root = process.argv[2];
if (!root) {
  console.error("usage: check_schemas.mjs SCHEMA_DIR");
  process.exit(2);
}

// Our files, parsed as protoc would (keeping field names as written).
function ours() {
  const dir = path.join(root, "foxglove");
  const parsed = new protobuf.Root();
  for (const file of fs.readdirSync(dir).filter((f) => f.endsWith(".proto"))) {
    protobuf.parse(fs.readFileSync(path.join(dir, file), "utf8"), parsed, { keepCase: true });
  }
  return parsed.lookup("foxglove");
}

// One published message, as generateProto writes it.
function theirs(name) {
  const schema = foxgloveMessageSchemas[name];
  if (!schema) return null;
  const nested = Object.values(foxgloveEnumSchemas).filter((e) => e.parentSchemaName === name);
  const parsed = protobuf.parse(generateProto(schema, nested), { keepCase: true }).root;
  return parsed.lookup(`foxglove.${name}`);
}

const shortType = (type) => type.replace(/^\.?foxglove\./, "").replace(/^.*\./, (m) => m);
const problems = [];
let checkedMessages = 0;
let checkedFields = 0;

function compareEnums(where, a, b) {
  const av = JSON.stringify(Object.entries(a.values).sort());
  const bv = JSON.stringify(Object.entries(b.values).sort());
  if (av !== bv) problems.push(`${where}: enum values ${av} vs published ${bv}`);
}

function compareMessage(name, mine) {
  const published = theirs(name);
  if (!published) {
    problems.push(`${name}: not a published Foxglove schema`);
    return;
  }
  ++checkedMessages;
  const mineFields = mine.fieldsArray;
  const theirFields = published.fieldsArray;
  if (mineFields.length !== theirFields.length) {
    problems.push(`${name}: ${mineFields.length} fields, published ${theirFields.length}`);
  }
  for (const field of theirFields) {
    const m = mine.fields[field.name];
    if (!m) {
      problems.push(`${name}.${field.name}: missing`);
      continue;
    }
    ++checkedFields;
    if (m.id !== field.id) problems.push(`${name}.${field.name}: number ${m.id}, published ${field.id}`);
    if (shortType(m.type) !== shortType(field.type)) problems.push(`${name}.${field.name}: type ${m.type}, published ${field.type}`);
    if (m.repeated !== field.repeated) problems.push(`${name}.${field.name}: repeated ${m.repeated}, published ${field.repeated}`);
  }
  for (const nested of mine.nestedArray) {
    if (nested instanceof protobuf.Enum) {
      const theirEnum = published.nested && published.nested[nested.name];
      if (!theirEnum) problems.push(`${name}.${nested.name}: no such published enum`);
      else compareEnums(`${name}.${nested.name}`, nested, theirEnum);
    }
  }
}

const namespace = ours();
for (const nested of namespace.nestedArray) {
  if (nested instanceof protobuf.Type) compareMessage(nested.name, nested);
}
console.log(JSON.stringify({ messages: checkedMessages, fields: checkedFields, problems }, null, 1));
process.exit(problems.length === 0 && checkedMessages > 0 ? 0 : 1);
