#!/usr/bin/env bash
# The scene-key reference: `--list-keys` (the same on every stage that reads a scene) lists every
# key declared in common/scene_schema.cpp exactly once, with the default written in the source,
# a unit that agrees with the one its meaning states, and docs/scenes.md holds exactly that output.
# With a third argument --update, rewrites the generated part of docs/scenes.md instead.
set -euo pipefail
source "$(dirname "$0")/../pipelines/lib.sh" "$@"
DOC="$SRC/docs/scenes.md"
BEGIN='<!-- BEGIN simulate --list-keys: generated, do not edit by hand -->'
END='<!-- END simulate --list-keys -->'

"$BIN/simulate" --list-keys >"$WORK/simulate.md"
if [[ ${3:-} == --update ]]; then
  { sed "/^$BEGIN\$/q" "$DOC"; cat "$WORK/simulate.md"; echo "$END"; } >"$WORK/scenes.md"
  cp "$WORK/scenes.md" "$DOC"
  echo "updated $DOC"
  exit 0
fi

for stage in mrsim average; do
  "$BIN/$stage" --list-keys >"$WORK/$stage.md"
  diff <(tail -n +2 "$WORK/simulate.md") <(tail -n +2 "$WORK/$stage.md") >/dev/null ||
    fail "$stage --list-keys differs from simulate --list-keys"
done

sed -n "/^$BEGIN\$/,/^$END\$/p" "$DOC" | sed '1d;$d' >"$WORK/doc.md"
diff -u "$WORK/doc.md" "$WORK/simulate.md" >"$WORK/doc.diff" ||
  fail "docs/scenes.md is not the output of simulate --list-keys (run: $0 BUILD SRC --update): $(head -20 "$WORK/doc.diff")"

$PY - "$SRC/common/scene_schema.cpp" "$WORK/simulate.md" <<'PYEOF'
import re, sys

source = open(sys.argv[1]).read()
# Declarations as written in the schema: kind("table.key", default, ...
declared = re.findall(r'\b(real|integer|boolean|choice|text)\(\s*"([a-z0-9_.]+)"\s*,\s*([^,]+?)\s*,', source)
assert len(declared) > 50, f"found only {len(declared)} key declarations in {sys.argv[1]}"

rows = {}
for line in open(sys.argv[2]):
    if line.startswith("| `"):
        cells = [c.strip() for c in re.split(r"(?<!\\)\|", line.strip())[1:-1]]
        key = cells[0].strip("`")
        assert key not in rows, f"{key} listed twice"
        rows[key] = cells

kinds = {"real": "real", "integer": "integer", "boolean": "boolean", "choice": "text", "text": "text"}
units = {"m", "m/s", "s", "Pa", "kg/m^3", "m/s^2", "1/s", "K", "Pa s", "kg/mol", "T/m"}
errors = []
for kind, key, default in declared:
    if key not in rows:
        errors.append(f"{key}: declared in scene_schema.cpp, missing from --list-keys")
        continue
    _, type_, unit, shown, allowed, meaning = rows[key]
    if type_ != kinds[kind]:
        errors.append(f"{key}: type {type_}, declared {kind}")
    if default == "std::nullopt":
        if shown not in ("(required)", "(unset)"):
            errors.append(f"{key}: no default in the source, --list-keys shows {shown}")
    elif kind in ("real", "integer"):
        if float(shown) != float(default):
            errors.append(f"{key}: default {shown}, the source says {default}")
    elif shown != default:
        errors.append(f"{key}: default {shown}, the source says {default}")
    # The unit from the key's name against the one its meaning ends with ("..., m/s").
    stated = re.search(r",\s*([^,()]+?)(\s*\(.*\))?\s*$", meaning)
    stated = stated.group(1) if stated and stated.group(1) in units else None
    if kind == "real" and unit != "1" and stated != unit:
        errors.append(f"{key}: unit {unit} from its name, its meaning states {stated}")
    if stated is not None and stated != unit:
        errors.append(f"{key}: its meaning states {stated}, the unit column says {unit}")
extra = set(rows) - {key for _, key, _ in declared}
errors += [f"{key}: listed by --list-keys but not declared in scene_schema.cpp" for key in sorted(extra)]
if errors:
    sys.exit("FAIL:\n  " + "\n  ".join(errors))
print(f"{len(declared)} keys: listed once each, defaults and units agree with the source")
PYEOF
echo "PASS scene_keys"
