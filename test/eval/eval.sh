#!/usr/bin/env bash
# cdsr-eval end to end on the dataset (truth maps): exit codes, the JSON
# shape issue 9 gives, one CSV row per comparison, the chosen column equal
# to what the query path answers, figures, --targets with a world library
# and with a case library (cdsr-library's), whose results must agree, and
# the same results whether or not the target world holds group lines.
source "$(dirname "$0")/../integration/lib.sh"
trap finish EXIT
cd "$ROOT"
E=$BIN/cdsr-eval
D=$CDSR_RUN_DIR

"$E" --help > "$D/help.txt"; check "--help exits 0 and names the sources" \
  bash -c "[ $? = 0 ] && grep -q 'truth|pipeline' '$D/help.txt'"
"$E" --source nowhere 2> /dev/null; check "a bad --source is a usage error (2)" test $? = 2
"$E" --library x 2> /dev/null; check "--library without --targets is a usage error (2)" test $? = 2

"$E" --quiet --check-chosen --json "$D/t.json" --csv "$D/t.csv" --figures "$D/figs" > "$D/t.txt"
check "a truth run on data/worlds exits 0" test $? = 0
sed -n '1,8p' "$D/t.txt" | sed 's/^/# /'
check "it prints both tables with the paper's numbers" \
  bash -c "grep -q '^Table 1' '$D/t.txt' && grep -q '^Table 2' '$D/t.txt' && grep -q 'p=.47 σ=.37, r=.46 σ=.38' '$D/t.txt'"
check "the chosen and combined columns are what the query path answers" \
  grep -q "agrees with the chosen and combined columns on \([0-9]*\) of \1 instances" "$D/t.txt"
python3 - "$D/t.json" "$D/t.csv" > "$D/shape.txt" <<'PY'
import csv, json, sys
j = json.load(open(sys.argv[1]))
rows = list(csv.DictReader(open(sys.argv[2])))
keys = ("p", "p_sd", "r", "r_sd", "n")
ok = j["source"] == "truth" and all(all(k in j[kind] for k in keys) for kind in ("transferred", "chosen", "combined", "manual", "room", "person"))
ok = ok and all(all(k in v[kind] for k in keys) for v in j["by_type"].values() for kind in ("transferred", "manual", "room"))
print("shape", int(ok))
n = sum(j[k]["n"] for k in ("transferred", "chosen", "combined", "manual", "room", "person"))
print("rows", int(n == len(rows) and n > 0))
tr = [r for r in rows if r["kind"] == "transferred"]
mean = sum(float(r["p"]) for r in tr) / len(tr)
print("mean", int(abs(mean - j["transferred"]["p"]) < 1e-5))
inst = {(r["room"], r["region_type"]) for r in rows}
print("instances", int(len(inst) == j["instances"]))
print("bounded", int(all(0 <= float(r["p"]) <= 1 and 0 <= float(r["r"]) <= 1 for r in rows)))
PY
val() { sed -n "s/^$1 //p" "$D/shape.txt"; }
check "the JSON has the issue's shape" test "$(val shape)" = 1
check "the CSV has one row per comparison the JSON counts" test "$(val rows)" = 1
check "the JSON's transferred p is the CSV's mean" test "$(val mean)" = 1
check "instances are distinct (room, type) pairs" test "$(val instances)" = 1
check "every p and r lies in [0, 1]" test "$(val bounded)" = 1
check "one figure per instance" test "$(ls "$D/figs"/*.png | wc -l)" = "$(python3 -c "import json;print(json.load(open('$D/t.json'))['instances'])")"

# --targets: one room without its taught regions, the dataset as library.
w=$(ls data/worlds/*.world | head -1); name=$(basename "$w" .world)
mkdir -p "$D/targets"
grep -v '^\(region\|boundary\) ' "$w" > "$D/targets/$name.world"
CDSR_TYPES=$ROOT/data/types.txt "$E" --quiet --targets "$D/targets" --json "$D/tg.json" --csv "$D/tg.csv" > "$D/tg.txt"
check "--targets with the world library exits 0" test $? = 0
check "--targets: transfers but no manual rows (the target teaches nothing)" python3 -c "
import json; j = json.load(open('$D/tg.json'))
assert j['transferred']['n'] > 0 and j['chosen']['n'] > 0 and j['manual']['n'] == 0"
check "--targets: the room never transfers from itself" bash -c "! grep -q ',transferred,$name,' '$D/tg.csv'"
check "--targets gives the dataset run's rows for that room" python3 -c "
import csv
a = [r for r in csv.DictReader(open('$D/t.csv')) if r['room'] == '$name' and r['kind'] in ('transferred', 'chosen')]
b = [r for r in csv.DictReader(open('$D/tg.csv')) if r['kind'] in ('transferred', 'chosen')]
key = lambda r: (r['region_type'], r['kind'], r['base'], r['annotator'])
assert sorted(map(key, a)) == sorted(map(key, b)), 'different comparisons'
# a base teaches each type twice (by hand and from drawings): rows repeat a key
scored = lambda rows: sorted(key(r) + (r['p'], r['r']) for r in rows)
assert scored(a) == scored(b), 'different scores'"

# The target is known only through perception: without its world's group
# lines (and with them, above) the results are the same, row for row.
mkdir -p "$D/nogroups"
grep -v '^group ' "$D/targets/$name.world" > "$D/nogroups/$name.world"
check "the target room has group lines to remove" bash -c "grep -q '^group ' '$D/targets/$name.world'"
CDSR_TYPES=$ROOT/data/types.txt "$E" --quiet --targets "$D/nogroups" --csv "$D/ng.csv" > "$D/ng.txt"
check "--targets without the target's group lines gives identical results" cmp -s "$D/tg.csv" "$D/ng.csv"

# --library of .case files, as cdsr-library writes them (each type taught by
# hand and from the drawings, as the evaluation's bases are by default).
"$BIN/cdsr-library" --out "$D/lib" --with-annotations data/worlds/*.world > /dev/null 2>&1
CDSR_TYPES=$ROOT/data/types.txt "$E" --quiet --targets "$D/targets" --library "$D/lib" --json "$D/tl.json" --csv "$D/tl.csv" > "$D/tl.txt"
check "--targets with a case library exits 0" test $? = 0
check "the case library gives the same transfers as the world library" python3 -c "
import csv
key = lambda r: (r['region_type'], r['kind'], r['base'], r['annotator'], r['p'], r['r'])
a = sorted(map(key, csv.DictReader(open('$D/tg.csv'))))
b = sorted(map(key, csv.DictReader(open('$D/tl.csv'))))
assert a == b, (len(a), len(b))"

# --bases-out keeps the evaluation's bases as a case library: the rooms
# cdsr-library makes, and, given back as --library, the same transfers.
CDSR_TYPES=$ROOT/data/types.txt "$E" --quiet --targets "$D/targets" --bases-out "$D/bases" --csv "$D/tb.csv" > /dev/null
check "--bases-out exits 0" test $? = 0
check "--bases-out keeps one case per taught room, as cdsr-library's" \
  test "$(cd "$D/bases" && ls *.case | tr '\n' ' ')" = "$(cd "$D/lib" && ls *.case | tr '\n' ' ')"
CDSR_TYPES=$ROOT/data/types.txt "$E" --quiet --targets "$D/targets" --library "$D/bases" --csv "$D/tk.csv" > /dev/null
check "the kept bases, as --library, give the run's transfers" cmp -s "$D/tb.csv" "$D/tk.csv"
"$E" --quiet --targets "$D/targets" --bases-out "$D/bases" > /dev/null 2> "$D/bo.err"
check "--bases-out into a directory with cases is a usage error (2) that says so" \
  bash -c "[ $? = 2 ] && grep -q 'holds .case files' '$D/bo.err'"
