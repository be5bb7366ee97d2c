#!/bin/bash
# The trust probes: what a new user, or a dishonest submitter, hands the benchmark (bad methods,
# bad options and configs, copies of an entry, symlinks, unknown keys) and the board's reading,
# run from the repository root of a set-up checkout: `bash scripts/trust_probes.sh`. Every refusal
# should be one line and a non-zero exit, with nothing written where it should not be. Writes only
# under a temp folder; a few minutes on 2 cores.
set -u
P=$(mktemp -d); W=$P/work; mkdir -p $W
export PYTHONPATH=$P COLUMNS=200
# the strict-input tests' own methods and small BCO budgets (tests/test_inputs.py)
python - "$P" <<'PY'
import sys, textwrap
sys.path.insert(0, "tests")
from test_inputs import METHODS, TINY_YAML
open(f"{sys.argv[1]}/strict_input_methods.py", "w").write(textwrap.dedent(METHODS))
open(f"{sys.argv[1]}/tiny.yaml", "w").write(TINY_YAML)
PY
printf 'policy_steps: "lots"\n' > $P/lots.yaml; printf 'policy_steps: 1.5\n' > $P/frac.yaml
printf 'policy_steps: -5\n' > $P/neg.yaml; printf 'policy_steps: [1, 2\n  bad: : yaml\n' > $P/bad.yaml
probe() { echo; echo "\$ $*"; "$@" > $P/out.txt 2>&1; rc=$?; tail -n 4 $P/out.txt | cut -c1-400; echo "[exit $rc]"; }
echo "## method inputs (a tiny BCO config, so each probe takes seconds)"
probe xdio-bench eval strict_input_methods:Complex --task V-R2R --seeds 1 --config $P/tiny.yaml --out $W/r1/out.json
probe python -c "import json;r=json.load(open('$W/r1/out.json'))['runs'][0];print(r['status'],r.get('error'))"
probe xdio-bench eval strict_input_methods:Exits --task V-R2R --seeds 1 --config $P/tiny.yaml --out $W/r2/out.json
probe python -c "import json;r=json.load(open('$W/r2/out.json'))['runs'][0];print(r['status'],r.get('error'))"
probe xdio-bench sweep --method strict_input_methods:Exits --task V-R2R --seeds 1 --config $P/tiny.yaml --store $W/s2 --out-dir $W/r2s
probe xdio-bench eval strict_input_methods:NumberName --task V-R2R --seeds 1 --config $P/tiny.yaml --out $W/r3/out.json
probe xdio-bench eval strict_input_methods:EmptyName --task V-R2R --seeds 1 --config $P/tiny.yaml --out $W/r4/out.json
ls -A $W/r3 $W/r4 2>&1 | head -3  # nothing written for a refused method
probe xdio-bench eval strict_input_methods:SameA --task V-R2R --seeds 1 --config $P/tiny.yaml --out $W/r5/out.json
sha_before=$(sha256sum $W/r5/out.json)
probe xdio-bench eval strict_input_methods:SameB --task V-R2R --seeds 1 --seed-start 1 --config $P/tiny.yaml --out $W/r5/out.json
[ "$sha_before" = "$(sha256sum $W/r5/out.json)" ] && echo "the first method's file is untouched"
echo; echo "## config inputs"
probe xdio-bench eval moment-matching --task V-R2R --seeds 1 --alpha -1 --out $W/c1/out.json
for f in lots frac neg bad; do probe xdio-bench eval moment-matching --task V-R2R --seeds 1 --config $P/$f.yaml --out $W/c-$f/out.json; done
probe xdio-bench eval moment-matching --task V-R2R --seeds 1 --seed-start -1 --out $W/c2/out.json
ls -A $W/c1 $W/c-lots $W/c-frac $W/c-neg $W/c-bad $W/c2 2>&1 | grep -v "No such" | head  # nothing written

echo; echo "## the board: copies, symlinks, unknown keys, outputs"
B=$W/board; cp -r leaderboard $B
python - "$B" <<'PY'
import json, sys, copy, pathlib
import numpy as np
from xdio_bench.evaluation.scoring import normalised_score
from xdio_bench.data.store import shipped_references
from xdio_bench.evaluation.results import summarise_runs
B = pathlib.Path(sys.argv[1]); base = json.loads((B / "results/cca.json").read_text())
refs = shipped_references()["tasks"]; rng = np.random.default_rng(0)
ways = {"exact": lambda x: x, "shifted": lambda x: x + 1e-3, "scaled": lambda x: x * (1 + 1e-6),
        "jittered": lambda x: x + rng.normal(0, 1e-9, x.shape)}
for how, change in ways.items():
    r = copy.deepcopy(base)
    for run in r["runs"]:
        if run["status"] != "ok": continue
        for split, row in run["inference"].items():
            row["returns"] = [float(v) for v in change(np.asarray(row["returns"]))]
            row["mean_return"] = float(np.mean(row["returns"])); ref = refs[run["task"]][split]
            row["score"] = normalised_score(row["mean_return"], ref["random"]["mean_return"], ref["expert"]["mean_return"])
        run["score"] = float(np.mean([row["score"] for row in run["inference"].values()]))
    r["summary"] = summarise_runs(r["runs"])
    (B.parent / f"cca-{how}.json").write_text(json.dumps(r))
    card = (B / "cards/cca.yaml").read_text().replace("name: cca", f"name: cca-{how}")
    (B.parent / f"cca-{how}.yaml").write_text(card)
u = copy.deepcopy(base); u["comment"] = "unknown"; (B.parent / "unknown-top.json").write_text(json.dumps(u))
u = copy.deepcopy(base); u["runs"][0]["extra"] = 1; (B.parent / "unknown-run.json").write_text(json.dumps(u))
evil = copy.deepcopy(base); evil["method"] = '=HYPERLINK("http://evil.example/?x="&A1,"click me")'
(B.parent / "evil.json").write_text(json.dumps(evil))
(B.parent / "evil.yaml").write_text((B / "cards/cca.yaml").read_text().replace("name: cca", "name: evil")
    .replace("description: ", "description: +cmd|' /c calc'!A0 "))
PY
for how in exact shifted scaled jittered; do probe xdio-bench submit $W/cca-$how.json --card $W/cca-$how.yaml --board $B; done
probe xdio-bench submit $B/results/cca.json --name cca --board $B --replace
probe xdio-bench submit $W/unknown-top.json --card $W/cca-exact.yaml --board $B
probe xdio-bench submit $W/unknown-run.json --card $W/cca-exact.yaml --board $B
ln -s $W/cca-exact.json $W/link.json; probe xdio-bench submit $W/link.json --card $W/cca-exact.yaml --board $B
ln -s $W/cca-exact.json $B/results/linked.json; sed 's/name: cca-exact/name: linked/' $W/cca-exact.yaml > $B/cards/linked.yaml
probe xdio-bench leaderboard --board $B --out $W/README.md
grep -n "linked" $W/README.md | cut -c1-200 | head -3; rm $B/results/linked.json $B/cards/linked.yaml
ln -s /etc/passwd $B/cards/cca.yaml.tmp 2>/dev/null; cp $B/cards/cca.yaml $W/cca-card.bak; rm $B/cards/cca.yaml; ln -s /etc/passwd $B/cards/cca.yaml
probe xdio-bench leaderboard --board $B --out $W/README2.md
grep -n "\`cca\`" $W/README2.md | cut -c1-200 | head -2; rm $B/cards/cca.yaml $B/cards/cca.yaml.tmp; cp $W/cca-card.bak $B/cards/cca.yaml
probe xdio-bench submit $W/evil.json --card $W/evil.yaml --board $B
probe xdio-bench verify cca --board $B
echo; echo "## reading the board"
grep -n "eval my_pkg" README.md | head -3
python - <<'PY'
from xdio_bench.cli_base import board_folder
from xdio_bench.leaderboard import collect
from xdio_bench.leaderboard.site import ranks_of
b = collect(board_folder(None)); r = ranks_of(b); t = "xDIO/VC-R2W-v0"
print("VC-R2W anonymous ranks (ties share one):", sorted((v, n) for (n, task), v in r.items() if task == t and n in b.main))
PY
echo "‡ on the shipped board: $(grep -c '‡' leaderboard/README.md) lines"
