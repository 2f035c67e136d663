"""case_diff.py A B: how two case files (lib/case.h text) differ.

Prints one "key value" line a figure (facts_a, facts_b, only_a, only_b,
max_strength_diff, anchors_missing, max_anchor_diff), then up to five
"# only in A/B:" facts each. Exit 0 when the two hold the same facts with
the same strengths and the same anchor points (each within 1e-9), and at
least one fact; 1 otherwise. A fact is a whole parenthesised expression on
one line (what cdsr-qsr writes); its optional number after it is the
strength (1 when absent)."""
import sys


def read(path):
    facts, anchors = {}, {}
    for line in open(path):
        line = line.rstrip("\n")
        if line.startswith(";@anchor "):
            _, ent, fn, x, y = line.split()
            anchors[(ent, fn)] = (float(x), float(y))
        elif line.startswith("("):
            depth, end = 0, 0
            for i, ch in enumerate(line):
                depth += ch == "("
                depth -= ch == ")"
                if depth == 0:
                    end = i + 1
                    break
            rest = line[end:].strip()
            facts[line[:end]] = float(rest) if rest else 1.0
    return facts, anchors


(fa, aa), (fb, ab) = read(sys.argv[1]), read(sys.argv[2])
common = set(fa) & set(fb)
ds = max([abs(fa[k] - fb[k]) for k in common] or [0])
ka = set(aa) & set(ab)
da = max([max(abs(aa[k][0] - ab[k][0]), abs(aa[k][1] - ab[k][1])) for k in ka] or [0])
missing = len(set(aa) ^ set(ab))
for key, v in (("facts_a", len(fa)), ("facts_b", len(fb)), ("only_a", len(set(fa) - set(fb))),
               ("only_b", len(set(fb) - set(fa))), ("max_strength_diff", ds),
               ("anchors_missing", missing), ("max_anchor_diff", da)):
    print(key, v)
for k in sorted(set(fa) - set(fb))[:5]:
    print("# only in A:", k)
for k in sorted(set(fb) - set(fa))[:5]:
    print("# only in B:", k)
same = set(fa) == set(fb) and ds <= 1e-9 and missing == 0 and da <= 1e-9 and len(fa) > 0
sys.exit(0 if same else 1)
