#!/usr/bin/env bash
# Every .mrk.json the commands write (ddvnb-sim airway, generated and imported; ddvnb-infer track) is valid against
# 3D Slicer's own markups JSON schema (read where shared/ keeps it, with Slicer's licence beside it), with Debian's
# python3-jsonschema, and holds what it should: a curve per branch on the centreline's points, and the estimated
# and true trajectories on the poses.
set -u
config=$3
schema=$4
source "$(dirname "$0")/cli_test_lib.sh"
sim=$(bounded "$1")
infer=$(bounded "$2")
python=/usr/bin/python3  # Debian's, which has python3-jsonschema (scripts/install-deps.sh)
[ -f "$schema" ] || { fail "Slicer's markups schema is not at $schema (shared/peers/slicer)"; finish; }

small_sequence "$sim" 12
"$sim" ct-surface --airway "$work/airway" --out "$work/ct.stl" 2>/dev/null || fail "ct-surface"
"$sim" airway --mesh "$work/ct.stl" --out "$work/imported" 2>/dev/null || fail "airway --mesh"
"$infer" track --config "$config" --set image_size=64 --airway "$work/airway/airway.ply" --camera "$work/camera.yaml" \
  --frames "$work/seq/rgb" --mode r --depth-source gt --gt-depth "$work/seq/depth" --init-pose "$work/seq/poses.txt" \
  --out "$work/track.txt" >/dev/null 2>&1 || fail "track"

"$python" - "$schema" "$work" <<'PY' || fail "a written .mrk.json is not what Slicer reads"
import json, sys, jsonschema
schema = json.load(open(sys.argv[1]))
work = sys.argv[2]
ok = True
def check(cond, what):
    global ok
    if not cond: print('  ' + what); ok = False
def load(path):
    document = json.load(open(path))
    try:
        jsonschema.validate(document, schema)
    except jsonschema.ValidationError as error:
        check(False, f'{path}: {error.message} at {list(error.absolute_path)}')
    for markup in document['markups']:
        check(markup['type'] == 'Curve' and markup['coordinateSystem'] in ('LPS', 'RAS'), f'{path}: {markup["name"]}')
    return document
def centreline(folder):
    import re
    # centerline.yaml's branches: one curve each, through the branch's polyline or its two ends.
    text = open(f'{folder}/centerline.yaml').read()
    return len(re.findall(r'^  - id:', text, re.M))
for folder in ('airway', 'imported'):
    document = load(f'{work}/{folder}/centerline.mrk.json')
    check(len(document['markups']) == centreline(f'{work}/{folder}'),
          f'{folder}: {len(document["markups"])} curves for {centreline(f"{work}/{folder}")} branches')
    check(document['markups'][0]['name'].startswith('branch 0 trachea'), f'{folder}: first curve {document["markups"][0]["name"]}')
    check(all(len(m['controlPoints']) >= 2 for m in document['markups']), f'{folder}: a branch with under 2 points')
track = load(f'{work}/track_markups.mrk.json')
names = [m['name'] for m in track['markups']]
check(names == ['estimate', 'truth'], f'track curves {names}')
for markup, file in zip(track['markups'], ('track.txt', 'seq/poses.txt')):
    poses = [list(map(float, l.split())) for l in open(f'{work}/{file}') if l.strip() and not l.startswith('#')]
    points = [p['position'] for p in markup['controlPoints']]
    check(len(points) == len(poses) == 12, f'{markup["name"]}: {len(points)} points for {len(poses)} poses')
    check(all(abs(a - b) < 1e-6 * max(1, abs(b)) for p, q in zip(points, poses) for a, b in zip(p, q[1:4])),
          f'{markup["name"]}: points are not the poses')
sys.exit(0 if ok else 1)
PY
finish
